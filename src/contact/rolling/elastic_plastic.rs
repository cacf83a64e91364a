//! Model type C of Ai et al. (2011): the elastic-plastic spring-dashpot.

use super::{non_negative, positive, RollingModel};
use crate::contact::{ContactGeometry, RollingKinematics};
use crate::dim::{Dim, VectorOps};
use crate::error::ConfigError;

/// `R_i R_j / (R_i + R_j)` written so that a wall (`R_j = inf`) gives `R_i`.
#[inline]
fn radius_eff<D: Dim>(g: &ContactGeometry<D>) -> f64 {
    1.0 / (1.0 / g.radius_i + 1.0 / g.radius_j)
}

/// Model type C of Ai et al. (2011), the elastic-plastic spring-dashpot (LIGGGHTS `epsd`).
///
/// Per step, with the rolling spin `w_r` and the time step `dt`:
/// - spring: `M_k <- M_k - k_r w_r dt`, `k_r = stiffness_factor k_n mu_r^2 R_eff^2`
///   (`stiffness_factor` = 2.25 in Ai et al., derived for spheres; its 2D analogue is not
///   given there, so 2D uses the same default: see `docs/rolling.md`);
/// - cap: `|M_k| <= M_m = mu_r R_eff max(F_N, 0)`, the spring's torque rescaled onto it
///   (full mobilisation);
/// - dashpot below the cap: `M_d = -C_r w_r`, `C_r = eta_r 2 sqrt(I_r k_r)` with `I_r` of
///   [`RollingKinematics::inertia`]; none at the cap.
///
/// In 3D the stored `M_k` is projected onto the plane perpendicular to the current normal
/// before each update, so it stays a rolling (not a twisting) torque.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ElasticPlastic {
    /// Rolling friction coefficient `mu_r` (dimensionless).
    pub mu_r: f64,
    /// Rolling damping ratio `eta_r` (dimensionless; 0 = no dashpot, 1 = critical).
    pub eta_r: f64,
    /// Normal stiffness `k_n` the rolling stiffness is scaled from (force / length; `Y` of
    /// [`crate::contact::PaperLaw`], `k_n` of [`crate::contact::CundallStrack`], a
    /// representative tangent stiffness for Hertz laws).
    pub normal_stiffness: f64,
    /// Prefactor of `k_r = factor k_n mu_r^2 R_eff^2` (2.25 in Ai et al.).
    pub stiffness_factor: f64,
}

impl ElasticPlastic {
    /// Ai et al.'s prefactor of the rolling stiffness, `k_r = 2.25 k_n mu_r^2 R_eff^2`.
    pub const STIFFNESS_FACTOR: f64 = 2.25;

    /// Model C with rolling friction `mu_r`, damping ratio `eta_r` and normal stiffness
    /// `k_n` (force / length), prefactor [`Self::STIFFNESS_FACTOR`].
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] naming `mu_r` or `eta_r` (negative or not finite)
    /// or `normal_stiffness` (not positive and finite).
    pub fn new(mu_r: f64, eta_r: f64, normal_stiffness: f64) -> Result<Self, ConfigError> {
        let m = Self {
            mu_r,
            eta_r,
            normal_stiffness,
            stiffness_factor: Self::STIFFNESS_FACTOR,
        };
        <Self as RollingModel<crate::dim::D2>>::validate(&m)?;
        Ok(m)
    }

    /// The same model with another prefactor of the rolling stiffness.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] named `stiffness_factor` unless positive and finite.
    pub fn with_stiffness_factor(mut self, factor: f64) -> Result<Self, ConfigError> {
        positive("stiffness_factor", factor)?;
        self.stiffness_factor = factor;
        Ok(self)
    }

    /// Rolling stiffness `k_r = factor k_n mu_r^2 R_eff^2` (force x length / rad).
    #[inline]
    #[must_use]
    pub fn rolling_stiffness(&self, radius_eff: f64) -> f64 {
        let m = self.mu_r * radius_eff;
        self.stiffness_factor * self.normal_stiffness * m * m
    }
}

impl<D: Dim> RollingModel<D> for ElasticPlastic {
    type State = D::Angular;

    #[inline]
    fn torque(
        &self,
        g: &ContactGeometry<D>,
        k: &RollingKinematics<D>,
        spring: &mut D::Angular,
        normal_force: f64,
    ) -> D::Angular {
        let w = k.rolling_spin(g.normal);
        let k_r = self.rolling_stiffness(k.radius_eff);
        let cap = self.mu_r * k.radius_eff * normal_force.max(0.0);
        let mut m_k = *spring - D::twist_part(*spring, g.normal) - w * (k_r * g.dt);
        let len = m_k.length();
        if len >= cap {
            if len > 0.0 {
                m_k = m_k * (cap / len);
            }
            *spring = m_k;
            return m_k;
        }
        *spring = m_k;
        let c_r = self.eta_r * 2.0 * (k.inertia * k_r).sqrt();
        m_k - w * c_r
    }

    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, spring: &D::Angular) -> f64 {
        let k_r = self.rolling_stiffness(radius_eff(g));
        if k_r > 0.0 {
            0.5 * spring.length_squared() / k_r
        } else {
            0.0
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        non_negative("mu_r", self.mu_r)?;
        non_negative("eta_r", self.eta_r)?;
        positive("normal_stiffness", self.normal_stiffness)?;
        positive("stiffness_factor", self.stiffness_factor)
    }
}
