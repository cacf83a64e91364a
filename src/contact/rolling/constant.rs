//! Model type A of Ai et al. (2011): the constant directional torque.

use super::{non_negative, RollingModel};
use crate::contact::{ContactGeometry, RollingKinematics};
use crate::dim::{Dim, VectorOps};
use crate::error::ConfigError;

/// Model type A of Ai et al. (2011), the constant directional torque:
/// `M_r = -(w_r / |w_r|) mu_r R_eff F_N`.
///
/// Memoryless. Its torque does not vanish as `w_r -> 0`, so a body whose rolling has
/// stopped keeps flipping the torque's sign step by step (the spin jitters by about
/// `M_m dt / I_r`, and with velocity Verlet the two-step cycle leaves a creep of order
/// `mu_r g dt`: 1.7e-3 cm/s measured at dt = 1e-5 s, `tests/rolling.rs`);
/// [`ElasticPlastic`](super::ElasticPlastic) comes to a true rest.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConstantTorque {
    /// Rolling friction coefficient `mu_r` (dimensionless).
    pub mu_r: f64,
}

impl ConstantTorque {
    /// Model A with rolling friction coefficient `mu_r`.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] named `mu_r` when it is negative or not finite.
    pub fn new(mu_r: f64) -> Result<Self, ConfigError> {
        let m = Self { mu_r };
        <Self as RollingModel<crate::dim::D2>>::validate(&m)?;
        Ok(m)
    }
}

impl<D: Dim> RollingModel<D> for ConstantTorque {
    type State = ();

    #[inline]
    fn torque(
        &self,
        g: &ContactGeometry<D>,
        k: &RollingKinematics<D>,
        _state: &mut (),
        normal_force: f64,
    ) -> D::Angular {
        let w = k.rolling_spin(g.normal);
        let len = w.length();
        if len > 0.0 {
            w * (-self.mu_r * k.radius_eff * normal_force.max(0.0) / len)
        } else {
            D::Angular::ZERO
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        non_negative("mu_r", self.mu_r)
    }
}
