//! Cundall-Strack law with a tangential spring (LAMMPS `gran/hooke/history`).

use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale, NormalMode};
use crate::dim::{Dim, VectorOps};
use crate::error::{non_negative, positive, ConfigError};

/// Linear spring-dashpot normal force plus a tangential spring-dashpot on the accumulated
/// tangential displacement, capped by Coulomb (Cundall & Strack 1979; LAMMPS
/// `pair_style gran/hooke/history`):
///
/// - `F_N = k_n xi - m_eff gamma_n (v_ij . n)` (optionally clamped at 0);
/// - `delta <- rotate_into_tangent_plane(delta) + v_t dt`;
///   `F_T = -k_t delta - m_eff gamma_t v_t`; if `|F_T| > mu |F_N|`, `F_T` is scaled to the
///   cap by `s = mu |F_N| / |F_T| < 1` (as LAMMPS) and `delta` by the same `s`: without
///   tangential damping this is the reset onto the Coulomb limit (`k_t |delta| = mu |F_N|`);
///   with damping it never creates energy (derivation at the private `capped_spring`
///   helper and in `docs/accuracy.md`). It departs from LAMMPS's reset,
///   `delta = -(F_T + m_eff gamma_t v_t) / k_t`, by `O(dt)` where the damping force is below
///   the cap, and where it is above (typical at the first touch of an oblique impact), where
///   LAMMPS's reset makes the spring push along the slip with energy no work supplied.
///
/// The history `delta` (length) is reset when the contact opens. Unlike [`super::PaperLaw`]
/// this law can stick: a static contact holds a tangential load up to `mu |F_N|` with zero
/// slip, and a disk rolling down an incline below `tan(theta) = 3 mu` rolls without any slip
/// (with [`super::PaperLaw`] it creeps). Without rolling resistance a round particle still
/// rolls down any incline.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CundallStrack {
    /// Normal stiffness `k_n` (force / length).
    pub stiffness: f64,
    /// Tangential stiffness `k_t` (force / length); LAMMPS defaults to `2/7 k_n`.
    pub tangential_stiffness: f64,
    /// Normal damping rate (1 / time), multiplied by `m_eff`.
    pub gamma_n: f64,
    /// Tangential damping rate (1 / time), multiplied by `m_eff`.
    pub gamma_t: f64,
    /// Coulomb coefficient.
    pub mu: f64,
    /// Attractive-dashpot handling.
    pub normal_mode: NormalMode,
}

impl Default for CundallStrack {
    /// The paper's normal parameters, `k_t = 2/7 k_n`, `gamma_t = gamma_n / 2`, `mu = 0.5`,
    /// literal normal force.
    fn default() -> Self {
        Self {
            stiffness: 8.0e6,
            tangential_stiffness: 8.0e6 * 2.0 / 7.0,
            gamma_n: 800.0,
            gamma_t: 400.0,
            mu: 0.5,
            normal_mode: NormalMode::Literal,
        }
    }
}

impl CundallStrack {
    /// Sets the normal mode.
    #[must_use]
    pub fn with_normal_mode(mut self, mode: NormalMode) -> Self {
        self.normal_mode = mode;
        self
    }
}

/// `delta` turned into the tangent plane of the unit `normal`, its length kept (zero when
/// `delta` is along the normal): the stored tangential displacement follows the contact's
/// rotation.
#[inline]
pub(super) fn rotate_into_tangent_plane<D: Dim>(delta: D::Vector, normal: D::Vector) -> D::Vector {
    let old_len2 = delta.length_squared();
    if old_len2 == 0.0 {
        return delta;
    }
    let projected = delta - normal * delta.dot(normal);
    let new_len2 = projected.length_squared();
    if new_len2 > 0.0 {
        projected * (old_len2 / new_len2).sqrt()
    } else {
        D::Vector::ZERO
    }
}

/// Tangential spring-dashpot `F_T = -k_t delta - damping v_t` (force) on the displacement
/// `delta` (length, already advanced by `v_t dt`) with stiffness `kt` (force / length) and
/// damping `m_eff gamma_t` (mass / time), capped at `|F_T| <= cap` (force).
///
/// When capped, the force is LAMMPS's, `F_T = s F_trial` with `s = cap / |F_trial| < 1`, and
/// the displacement is scaled by the same factor, `delta <- s delta` (the spring and the
/// dashpot each carry their share of the cap). Without damping this is the reset onto the
/// Coulomb limit, `k_t |delta| = cap`, along the trial displacement (a radial return: the
/// spring is shortened, never lengthened, never turned). Derivation (`docs/accuracy.md`,
/// "The Coulomb reset of the tangential spring"): with `a` the displacement before the step,
/// `b = a + v_t dt` the trial one and `h = v_t dt`, the energy the contact dissipates in the
/// step, `D = -F_T . h - k_t (|s b|^2 - |a|^2) / 2`, is
/// `k_t [s |b|^2 - s a . b - s^2 |b|^2 / 2 + |a|^2 / 2] + s damping |v_t|^2 dt`, whose
/// minimum over `a` (at `a = s b`) is `k_t s (1 - s) |b|^2 >= 0`: the reset never creates
/// energy, whatever the damping, the direction of the slip or the history. The rule it
/// replaces zeroed `delta` whenever the capped spring force pointed along the slip: that is
/// the normal state of an unloading contact whose slip has reversed (the spring gives back
/// the energy stored in loading), and zeroing threw that energy away. LAMMPS's reset,
/// `delta = -(F_T + damping v_t) / k_t`, gives the same `delta` to `O(dt)` where the
/// damping force is below the cap, and stores energy no work supplied where it is above
/// (the first touch of an oblique impact): there the scaled spring relaxes towards 0.
/// Without stiffness (`kt = 0`) a capped `delta` is zeroed.
#[inline]
pub(super) fn capped_spring<D: Dim>(
    delta: &mut D::Vector,
    kt: f64,
    slip: D::Vector,
    damping: f64,
    cap: f64,
) -> D::Vector {
    let ft = -(*delta * kt) - slip * damping;
    let ft2 = ft.length_squared();
    if ft2 <= cap * cap {
        return ft;
    }
    let scale = cap / ft2.sqrt();
    *delta = if kt > 0.0 {
        *delta * scale
    } else {
        D::Vector::ZERO
    };
    ft * scale
}

impl<D: Dim> ContactLaw<D> for CundallStrack {
    /// Accumulated tangential displacement `delta` (length), kept in the tangent plane.
    type History = D::Vector;

    #[inline]
    fn force(&self, g: &ContactGeometry<D>, delta: &mut D::Vector) -> ContactForce<D> {
        let f_n = self
            .normal_mode
            .apply(self.stiffness * g.overlap - g.m_eff * self.gamma_n * g.normal_velocity);
        *delta = rotate_into_tangent_plane::<D>(*delta, g.normal) + g.slip * g.dt;
        let ft = capped_spring::<D>(
            delta,
            self.tangential_stiffness,
            g.slip,
            g.m_eff * self.gamma_t,
            self.mu * f_n.abs(),
        );
        ContactForce {
            normal: f_n,
            tangential: ft,
        }
    }

    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        self.normal_mode
            .linear_timescale(self.stiffness, self.gamma_n, m_eff)
    }

    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, delta: &D::Vector) -> f64 {
        0.5 * self.stiffness * g.overlap * g.overlap
            + 0.5 * self.tangential_stiffness * delta.length_squared()
    }

    fn friction_coefficient(&self) -> Option<f64> {
        Some(self.mu)
    }

    /// `[gamma_n, (1 + 1 / INERTIA_FACTOR) gamma_t]`: the normal dashpot, and the
    /// tangential dashpot on the slip mode (3 `gamma_t` for disks, 3.5 `gamma_t` for
    /// spheres), as [`super::PaperLaw`].
    fn damping_rates(&self) -> [f64; 2] {
        [self.gamma_n, (1.0 + 1.0 / D::INERTIA_FACTOR) * self.gamma_t]
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive("stiffness", self.stiffness)?;
        non_negative("tangential_stiffness", self.tangential_stiffness)?;
        non_negative("gamma_n", self.gamma_n)?;
        non_negative("gamma_t", self.gamma_t)?;
        non_negative("mu", self.mu)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::wall_geometry;
    use crate::dim::D2;
    use glam::DVec2;

    #[test]
    fn spring_accumulates_and_caps() {
        let law = CundallStrack::default();
        let mut delta = DVec2::ZERO;
        let g = wall_geometry::<D2>(
            DVec2::Y,
            1e-4,
            (DVec2::new(1e-3, 0.0), 0.0),
            DVec2::ZERO,
            0.1,
            0.1,
            1e-6,
        );
        let f1 = <CundallStrack as ContactLaw<D2>>::force(&law, &g, &mut delta);
        assert!((delta.x - 1e-9).abs() < 1e-20);
        assert!(f1.tangential.x < 0.0);
        // Large slip for a long time: capped at mu F_N, delta consistent with the cap
        // (k_t delta reaches mu F_N = 400 after 1.75e5 steps).
        for _ in 0..200_000 {
            <CundallStrack as ContactLaw<D2>>::force(&law, &g, &mut delta);
        }
        let f = <CundallStrack as ContactLaw<D2>>::force(&law, &g, &mut delta);
        assert!((f.tangential.length() - 0.5 * f.normal).abs() < 1e-9 * f.normal);
    }
}
