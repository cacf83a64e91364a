//! Contact geometry (narrow phase) and contact laws.
//!
//! A contact law is a pure function of a [`ContactGeometry`] and its own per-contact
//! history ([`ContactLaw::History`], `()` for memoryless laws). It returns the force on
//! particle `i`; the engine applies the opposite force to `j` and the torques to both, so a
//! law cannot break action = reaction.
//!
//! Implementors:
//! - [`PaperLaw`]: the paper's linear spring-dashpot with viscous, Coulomb-capped tangential
//!   friction (Eq. 4-5), optionally clamped at `F_N >= 0` ([`NormalMode`]).
//! - [`CundallStrack`]: linear spring-dashpot with a tangential spring and history
//!   (LAMMPS `gran/hooke/history`), Coulomb-capped.
//! - [`Hertz`]: Hertz spheres (`F_N ~ xi^(3/2)`) with the `sqrt(xi)` viscoelastic damping
//!   of Brilliantov et al. 1996 and the paper's capped viscous friction.
//! - [`HertzMindlin`]: [`Hertz`] with a Mindlin tangential spring (`k_t = 8 G* sqrt(R_eff xi)`)
//!   and history, Coulomb-capped.
//! - [`HertzDisk`]: the 2D Hertz law of Eq. 8 (implicit in `F`, inverted by Newton) with the
//!   paper's dashpot and friction.
//! - [`TouchResolved`]: a wrapper for any law that resolves touch and release inside the
//!   time step (second-order restitution with dissipative laws).
//! - [`RollingResistance`]: a wrapper that adds a rolling torque to any law, with the
//!   constant directional torque ([`ConstantTorque`], type A) or the elastic-plastic
//!   spring-dashpot ([`ElasticPlastic`], type C) of Ai et al. 2011 (`docs/rolling.md`).
//!
//! Sign conventions (MODEL.md section 1): `n = (r_i - r_j)/|r_i - r_j|` points from `j` to
//! `i`; the slip of `i` relative to `j` at the contact point is
//! `v_s = (v_i - v_j) - (R_i w_i + R_j w_j) x n` (2D: `w x n = w t` with `t` = `n` rotated by
//! +90 degrees), and its tangential part is [`ContactGeometry::slip`]. With `F_T` the
//! tangential force on `i`, the torques are `tau_i = -a_i n x F_T` and `tau_j = -a_j n x F_T`
//! (same sign), `a` being the lever arm ([`LeverArm`]). A law with
//! [`ContactLaw::HAS_TORQUE`] adds a couple: `M` ([`ContactLaw::torque`]) on `i`, `-M` on `j`.

mod geometry;
mod hertz;
mod hertz_disk;
mod history;
mod mindlin;
mod paper;
mod rolling;
mod touch;

pub(crate) use geometry::touching_geometry;
pub use geometry::{pair_geometry, wall_geometry, ContactGeometry, LeverArm, RollingKinematics};
pub use hertz::{
    effective_modulus, Hertz, CONTACT_TIME_CONSTANT, CONTACT_TIME_FACTOR, RESTITUTION_C1,
};
pub use hertz_disk::{HertzDisk, DISK_MAX_REDUCED_OVERLAP};
pub use history::CundallStrack;
pub use mindlin::{HertzMindlin, MindlinHistory};
pub use paper::{NormalMode, PaperLaw};
pub use rolling::{ConstantTorque, ElasticPlastic, RollingModel, RollingResistance, RollingState};
pub use touch::{TouchHistory, TouchResolved};

use crate::dim::{Dim, VectorOps};
use crate::error::ConfigError;

/// Force returned by a contact law: normal magnitude (positive = repulsive, along `n` on `i`)
/// and tangential force vector on `i` (perpendicular to `n`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce<D: Dim> {
    /// Normal force `F_N` (force units); the force on `i` is `F_N n`.
    pub normal: f64,
    /// Tangential force on `i` (force units), perpendicular to `n`.
    pub tangential: D::Vector,
}

/// Time scales of a contact with a given effective mass, used for time-step selection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactTimescale {
    /// Duration of a head-on contact (time units).
    pub contact_time: f64,
    /// Undamped angular frequency `sqrt(k / m_eff)` of the normal spring (rad / time).
    pub omega0: f64,
}

/// A contact law: forces from geometry plus per-contact history.
///
/// # Examples
/// A user-defined law: a pure linear spring without friction.
/// ```
/// use grist::prelude::*;
///
/// #[derive(Clone, Debug)]
/// struct Spring { k: f64 }
///
/// impl<D: Dim> ContactLaw<D> for Spring {
///     type History = ();
///     fn force(&self, g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
///         ContactForce { normal: self.k * g.overlap, tangential: D::Vector::ZERO }
///     }
///     fn timescale(&self, m_eff: f64) -> ContactTimescale {
///         let omega0 = (self.k / m_eff).sqrt();
///         ContactTimescale { contact_time: std::f64::consts::PI / omega0, omega0 }
///     }
/// }
/// let f = <Spring as ContactLaw<D2>>::timescale(&Spring { k: 4.0 }, 1.0);
/// assert!((f.omega0 - 2.0).abs() < 1e-15);
/// ```
pub trait ContactLaw<D: Dim>: Clone + Send + Sync + std::fmt::Debug {
    /// Per-contact state carried over the life of a contact (`()` for memoryless laws).
    /// Reset to `Default` when the contact opens.
    type History: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq;

    /// `true` when the law returns a rolling or twisting torque from [`Self::torque`]. The
    /// engine tests this constant, so for a law without torques (the default) the call and
    /// the [`RollingKinematics`] it needs are compiled out of the force loop.
    const HAS_TORQUE: bool = false;

    /// Force on particle `i` for a touching pair (`g.overlap > 0`).
    fn force(&self, g: &ContactGeometry<D>, history: &mut Self::History) -> ContactForce<D>;

    /// Rolling and twisting torque `M` on particle `i` (force x length), for laws with
    /// [`Self::HAS_TORQUE`]. The engine calls it after [`Self::force`] and after the
    /// breakage model's force hook, with the final force `f` (so a cap `mu_r R_eff F_N` uses
    /// the force that acts), and applies `M` to `i` and `-M` to `j` or to the wall: a
    /// couple, no force. `k` carries the relative spin (see [`RollingKinematics`]); the law
    /// may update its history here too. Defaults to zero.
    #[inline]
    fn torque(
        &self,
        _g: &ContactGeometry<D>,
        _k: &RollingKinematics<D>,
        _history: &mut Self::History,
        _f: &ContactForce<D>,
    ) -> D::Angular {
        D::Angular::ZERO
    }

    /// Time scales of the normal contact for effective mass `m_eff`.
    fn timescale(&self, m_eff: f64) -> ContactTimescale;

    /// Elastic energy stored in the contact (normal and tangential springs).
    /// Defaults to zero.
    #[inline]
    fn stored_energy(&self, _g: &ContactGeometry<D>, _history: &Self::History) -> f64 {
        0.0
    }

    /// Friction coefficient bounding `|F_T| <= mu |F_N|`, if the law has one (for the
    /// property kit).
    #[inline]
    fn friction_coefficient(&self) -> Option<f64> {
        None
    }

    /// Relaxation rates of the law's dashpots (1 / time), for the time-step bound:
    /// `[normal, tangential]`. `normal` is the rate of the normal dashpot on the relative
    /// coordinate (`gamma_N`, acting together with the spring); `tangential` that of the
    /// viscous slip mode (`(1 + 1 / INERTIA_FACTOR) gamma_T`: 3 `gamma_T` for disks, 3.5
    /// `gamma_T` for spheres). Default: no dashpots.
    #[inline]
    fn damping_rates(&self) -> [f64; 2] {
        [0.0, 0.0]
    }

    /// Checks the parameters. Called by the simulation builder.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] naming the bad parameter.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

/// Closed forms of the linear spring-dashpot head-on collision (MODEL.md section 2).
pub mod closed_form {
    /// Damped angular frequency `omega = sqrt(Y / m_eff - (gamma_N / 2)^2)`.
    /// Returns NaN when the contact is overdamped.
    #[must_use]
    pub fn omega(stiffness: f64, gamma_n: f64, m_eff: f64) -> f64 {
        let beta = 0.5 * gamma_n;
        (stiffness / m_eff - beta * beta).sqrt()
    }
    /// Contact time of the literal law (contact while `xi > 0`): `t_c = pi / omega`.
    #[must_use]
    pub fn contact_time_literal(stiffness: f64, gamma_n: f64, m_eff: f64) -> f64 {
        std::f64::consts::PI / omega(stiffness, gamma_n, m_eff)
    }
    /// Contact time of the clamped law (ends when `F_N` returns to 0):
    /// `t_c = (pi - 2 atan(beta / omega)) / omega` (Schwager & Pöschel 2007).
    #[must_use]
    pub fn contact_time_clamped(stiffness: f64, gamma_n: f64, m_eff: f64) -> f64 {
        let w = omega(stiffness, gamma_n, m_eff);
        (std::f64::consts::PI - 2.0 * (0.5 * gamma_n / w).atan()) / w
    }
    /// Normal restitution of the literal law: `exp(-beta pi / omega)`.
    #[must_use]
    pub fn restitution_literal(stiffness: f64, gamma_n: f64, m_eff: f64) -> f64 {
        (-0.5 * gamma_n * contact_time_literal(stiffness, gamma_n, m_eff)).exp()
    }
    /// Normal restitution of the clamped law: `exp(-beta t_c)` with the clamped `t_c`.
    #[must_use]
    pub fn restitution_clamped(stiffness: f64, gamma_n: f64, m_eff: f64) -> f64 {
        (-0.5 * gamma_n * contact_time_clamped(stiffness, gamma_n, m_eff)).exp()
    }
    /// Largest overlap of the literal law's head-on collision at approach speed `v`:
    /// `xi(t) = (v / omega) exp(-beta t) sin(omega t)` at its maximum.
    #[must_use]
    pub fn max_overlap(stiffness: f64, gamma_n: f64, m_eff: f64, v: f64) -> f64 {
        let w = omega(stiffness, gamma_n, m_eff);
        let beta = 0.5 * gamma_n;
        let t = (w / beta).atan() / w;
        let t = if beta == 0.0 {
            std::f64::consts::FRAC_PI_2 / w
        } else {
            t
        };
        v / w * (-beta * t).exp() * (w * t).sin()
    }
}
