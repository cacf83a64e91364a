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
//!   is at the cap (`f = 0` in Ai et al.; as in LIGGGHTS `epsd`).

use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale, RollingKinematics};
use crate::dim::{Dim, VectorOps};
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

/// `R_i R_j / (R_i + R_j)` written so that a wall (`R_j = inf`) gives `R_i`.
#[inline]
fn radius_eff<D: Dim>(g: &ContactGeometry<D>) -> f64 {
    1.0 / (1.0 / g.radius_i + 1.0 / g.radius_j)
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

/// Model type A of Ai et al. (2011), the constant directional torque:
/// `M_r = -(w_r / |w_r|) mu_r R_eff F_N`.
///
/// Memoryless. Its torque does not vanish as `w_r -> 0`, so a body whose rolling has
/// stopped keeps flipping the torque's sign step by step (the spin jitters by about
/// `M_m dt / I_r`, and with velocity Verlet the two-step cycle leaves a creep of order
/// `mu_r g dt`: 1.7e-3 cm/s measured at dt = 1e-5 s, `tests/rolling.rs`);
/// [`ElasticPlastic`] comes to a true rest.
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
