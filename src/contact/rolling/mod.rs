//! Rolling resistance: a wrapper that adds a rolling torque to any contact law.
//!
//! Source: J. Ai, J.-F. Chen, J. M. Rotter, J. Y. Ooi, "Assessment of rolling resistance
//! models in discrete element simulations", Powder Technology 206 (2011) 269-282, model types
//! A and C (equations cross-checked against LIGGGHTS `rolling_friction epsd`, which
//! implements model C from that paper). Equations, derivations and measurements:
//! `docs/rolling.md`.
//!
//! With `R_r = R_eff` the effective rolling radius and `w_r` the rolling spin
//! ([`RollingKinematics::rolling_spin`]), both models bound the torque by the full
//! mobilisation torque `M_m = mu_r R_r F_N` (with `F_N` clamped at zero, so an attractive
//! dashpot force never turns the torque around):
//! - [`ConstantTorque`] (model type A): `M_r = -(w_r / |w_r|) mu_r R_r F_N`, zero when
//!   `w_r = 0`;
//! - [`ElasticPlastic`] (model type C): `M_r = M_k + M_d`, a rotational spring
//!   `dM_k = -k_r w_r dt` with `k_r = 2.25 k_n mu_r^2 R_r^2` capped at `|M_k| <= M_m`, and a
//!   dashpot `M_d = -C_r w_r`, `C_r = eta_r 2 sqrt(I_r k_r)`, switched off while the spring
//!   is at the cap (Ai et al.'s factor `f` taken as 0, the choice of LIGGGHTS `epsd`).

mod constant;
mod elastic_plastic;

pub use constant::ConstantTorque;
pub use elastic_plastic::ElasticPlastic;

use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale, RollingKinematics};
use crate::dim::Dim;
use crate::error::ConfigError;

/// A rolling-resistance model: the torque on `i` from the rotational kinematics, the
/// contact's normal force and the model's own per-contact state.
pub trait RollingModel<D: Dim>: Clone + Send + Sync + std::fmt::Debug {
    /// Per-contact state (`()` for memoryless models), reset when the contact opens.
    type State: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq;

    /// Rolling torque on `i` (force x length) for the contact `g` with kinematics `k` and
    /// normal force `normal_force` (force; the torque is bounded by
    /// `mu_r R_eff max(F_N, 0)`).
    fn torque(
        &self,
        g: &ContactGeometry<D>,
        k: &RollingKinematics<D>,
        state: &mut Self::State,
        normal_force: f64,
    ) -> D::Angular;

    /// Elastic energy stored in the model's rotational spring (energy). Defaults to zero.
    #[inline]
    fn stored_energy(&self, _g: &ContactGeometry<D>, _state: &Self::State) -> f64 {
        0.0
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] naming the bad parameter.
    fn validate(&self) -> Result<(), ConfigError>;
}

fn non_negative(name: &'static str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::InvalidParameter {
            name,
            value,
            expected: "a finite number >= 0",
        })
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::InvalidParameter {
            name,
            value,
            expected: "a finite number > 0",
        })
    }
}

/// Any contact law `L` with the rolling resistance model `M` added: the forces are `L`'s,
/// the torque is `L`'s own (if any) plus `M`'s, with `M`'s cap on the final normal force.
///
/// # Examples
/// The paper's law with the elastic-plastic rolling resistance of Ai et al. (2011):
/// ```
/// use grist::prelude::*;
/// use grist::contact::{ElasticPlastic, RollingResistance};
///
/// let law = PaperLaw::default();
/// let rolling = ElasticPlastic::new(0.1, 0.3, law.stiffness)?;
/// let law = RollingResistance::new(law, rolling)?;
/// assert!(<RollingResistance<PaperLaw, ElasticPlastic> as ContactLaw<D2>>::HAS_TORQUE);
/// assert!(ElasticPlastic::new(-0.1, 0.3, 8e6).is_err());
/// # let _ = law;
/// # Ok::<(), grist::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RollingResistance<L, M> {
    /// The wrapped law (forces).
    pub law: L,
    /// The rolling resistance model (torque).
    pub model: M,
}

/// Per-contact state of [`RollingResistance`]: the wrapped law's history and the rolling
/// model's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RollingState<H, S> {
    /// The wrapped law's history.
    pub inner: H,
    /// The rolling model's state (the spring torque of [`ElasticPlastic`]).
    pub rolling: S,
}

impl<L, M> RollingResistance<L, M> {
    /// Wraps `law` with the rolling model `model`, both validated (through their 2D
    /// implementations; the crate's laws and models check the same parameters in 2D and 3D).
    /// A user law implemented for 3D only can be wrapped with the struct literal
    /// `RollingResistance { law, model }`: the simulation builder validates it too.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] from the law's or the model's checks.
    pub fn new(law: L, model: M) -> Result<Self, ConfigError>
    where
        L: ContactLaw<crate::dim::D2>,
        M: RollingModel<crate::dim::D2>,
    {
        law.validate()?;
        model.validate()?;
        Ok(Self { law, model })
    }
}

impl<D: Dim, L: ContactLaw<D>, M: RollingModel<D>> ContactLaw<D> for RollingResistance<L, M> {
    type History = RollingState<L::History, M::State>;
    const HAS_TORQUE: bool = true;

    #[inline(always)]
    fn force(&self, g: &ContactGeometry<D>, h: &mut Self::History) -> ContactForce<D> {
        self.law.force(g, &mut h.inner)
    }

    #[inline(always)]
    fn torque(
        &self,
        g: &ContactGeometry<D>,
        k: &RollingKinematics<D>,
        h: &mut Self::History,
        f: &ContactForce<D>,
    ) -> D::Angular {
        let rolling = self.model.torque(g, k, &mut h.rolling, f.normal);
        if L::HAS_TORQUE {
            rolling + self.law.torque(g, k, &mut h.inner, f)
        } else {
            rolling
        }
    }

    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        self.law.timescale(m_eff)
    }

    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, h: &Self::History) -> f64 {
        self.law.stored_energy(g, &h.inner) + self.model.stored_energy(g, &h.rolling)
    }

    fn friction_coefficient(&self) -> Option<f64> {
        self.law.friction_coefficient()
    }

    fn damping_rates(&self) -> [f64; 2] {
        self.law.damping_rates()
    }

    fn validate(&self) -> Result<(), ConfigError> {
        self.law.validate()?;
        self.model.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::wall_geometry;
    use crate::dim::{D2, D3};
    use glam::{DVec2, DVec3};

    fn wall_contact(spin: f64, dt: f64) -> (ContactGeometry<D2>, RollingKinematics<D2>) {
        let g = wall_geometry::<D2>(
            DVec2::Y,
            1e-3,
            (DVec2::ZERO, spin),
            DVec2::ZERO,
            0.5,
            2.0,
            dt,
        );
        (g, RollingKinematics::wall(spin, 0.5, 2.0, 0.0))
    }

    #[test]
    fn constant_torque_opposes_the_rolling_spin_at_the_cap() {
        let m = ConstantTorque::new(0.2).unwrap();
        let (g, k) = wall_contact(-3.0, 1e-6);
        let t = RollingModel::<D2>::torque(&m, &g, &k, &mut (), 10.0);
        assert!((t - 0.2 * 0.5 * 10.0).abs() < 1e-15); // +M_m against w < 0
        let (g0, k0) = wall_contact(0.0, 1e-6);
        assert_eq!(RollingModel::<D2>::torque(&m, &g0, &k0, &mut (), 10.0), 0.0);
        // An attractive normal force gives no torque (not a reversed one).
        assert_eq!(RollingModel::<D2>::torque(&m, &g, &k, &mut (), -1.0), 0.0);
        // 3D: the twist part of the spin is ignored.
        let g3 = wall_geometry::<D3>(
            DVec3::Z,
            1e-3,
            (DVec3::ZERO, DVec3::new(0.0, 2.0, 5.0)),
            DVec3::ZERO,
            0.5,
            2.0,
            1e-6,
        );
        let k3 = RollingKinematics::<D3>::wall(DVec3::new(0.0, 2.0, 5.0), 0.5, 2.0, DVec3::ZERO);
        let t3 = RollingModel::<D3>::torque(&m, &g3, &k3, &mut (), 10.0);
        assert!((t3 - DVec3::new(0.0, -1.0, 0.0)).length() < 1e-15);
    }

    #[test]
    fn elastic_plastic_spring_dashpot_and_cap() {
        let m = ElasticPlastic::new(0.2, 0.5, 1e6).unwrap();
        let dt = 1e-5;
        let (g, k) = wall_contact(-3.0, dt);
        let k_r = 2.25 * 1e6 * (0.2 * 0.5f64).powi(2);
        assert!((m.rolling_stiffness(0.5) - k_r).abs() < 1e-9 * k_r);
        let mut s = 0.0;
        let t = RollingModel::<D2>::torque(&m, &g, &k, &mut s, 10.0);
        // Below the cap: spring k_r w dt plus the dashpot eta 2 sqrt(I_r k_r) w.
        let c_r = 0.5 * 2.0 * (1.5 * 2.0 * 0.25 * k_r).sqrt();
        assert!((s - k_r * 3.0 * dt).abs() < 1e-12 * k_r);
        assert!((t - (k_r * 3.0 * dt + c_r * 3.0)).abs() < 1e-12 * t);
        let e = RollingModel::<D2>::stored_energy(&m, &g, &s);
        assert!((e - 0.5 * s * s / k_r).abs() < 1e-15);
        // Many steps: the spring reaches M_m = mu_r R F_N and the dashpot switches off.
        for _ in 0..10_000 {
            let _ = RollingModel::<D2>::torque(&m, &g, &k, &mut s, 10.0);
        }
        let t = RollingModel::<D2>::torque(&m, &g, &k, &mut s, 10.0);
        assert!((t - 1.0).abs() < 1e-14 && (s - 1.0).abs() < 1e-14);
        // Unloading shrinks the spring onto the new cap.
        let t = RollingModel::<D2>::torque(&m, &g, &k, &mut s, 4.0);
        assert!((t - 0.4).abs() < 1e-14);
    }

    #[test]
    fn constructors_name_the_bad_parameter() {
        let name = |e: ConfigError| match e {
            ConfigError::InvalidParameter { name, .. } => name,
            other => panic!("unexpected {other:?}"),
        };
        assert_eq!(name(ConstantTorque::new(f64::NAN).unwrap_err()), "mu_r");
        assert_eq!(
            name(ElasticPlastic::new(0.1, -1.0, 1.0).unwrap_err()),
            "eta_r"
        );
        assert_eq!(
            name(ElasticPlastic::new(0.1, 0.3, 0.0).unwrap_err()),
            "normal_stiffness"
        );
        let m = ElasticPlastic::new(0.1, 0.3, 1.0).unwrap();
        assert_eq!(
            name(m.with_stiffness_factor(f64::INFINITY).unwrap_err()),
            "stiffness_factor"
        );
        let bad = crate::contact::PaperLaw {
            stiffness: -1.0,
            ..Default::default()
        };
        assert!(RollingResistance::new(bad, m).is_err());
    }
}
