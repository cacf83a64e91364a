//! Hertz normal force with a Mindlin tangential spring ([`HertzMindlin`]).

use super::history::{capped_spring, rotate_into_tangent_plane};
use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale, Hertz};
use crate::dim::{Dim, VectorOps};
use crate::error::{positive, ConfigError};

/// [`Hertz`] normal force with a no-slip Mindlin tangential spring (Mindlin 1949), viscous
/// tangential damping and the Coulomb cap:
///
/// - `F_N` as [`Hertz`] (elastic `K xi^(3/2)`, viscoelastic damping,
///   [`NormalMode`](super::NormalMode));
/// - `k_t = 8 G* sqrt(R_eff xi)`, `delta <- rotate_into_tangent_plane(delta) + v_t dt`,
///   `F_T = -k_t delta - m_eff gamma_t v_t`, capped at `mu |F_N|` with the Coulomb reset of
///   [`super::CundallStrack`] (force and displacement scaled by the same factor; without
///   tangential damping the reset onto the Coulomb limit, which keeps the spring's energy
///   down to the cap when an unloading contact's slip reverses);
/// - the stiffness follows the overlap. When the overlap grows, `delta` is scaled by
///   `sqrt(xi_old / xi)` so that the spring force `k_t delta` is unchanged; when it shrinks,
///   `delta` is kept and the spring force falls with `k_t` (Mindlin-Deresiewicz: unloading
///   releases the tangential load with the normal one). Either way the stored tangential
///   energy `k_t |delta|^2 / 2` never rises without work (a spring of fixed `delta` would gain
///   energy on loading, which the property kit's dissipation check catches).
///
/// `G*` is the effective shear modulus, `1 / G* = (2 - nu_i) / G_i + (2 - nu_j) / G_j`,
/// `G* = G / (2 (2 - nu))` for one material ([`HertzMindlin::from_material`]). This is the
/// "no-slip" Mindlin stiffness used by most DEM codes (LAMMPS `granular` `mindlin`), not the
/// full Mindlin-Deresiewicz partial-slip hysteresis. The history (`delta`, length, and the
/// overlap of the last evaluation) is reset when the contact opens. Unlike [`Hertz`] this law
/// sticks: a contact that stops slipping keeps the tangential force `k_t delta` (up to the
/// cap) instead of relaxing it, so static tangential loads are carried without creep.
///
/// # Time step
/// The contact time is that of [`Hertz`]. The reported `omega0` is the larger of the normal
/// tangent frequency and the tangential one, `sqrt(3.5 k_t / m_eff)` at the largest overlap
/// (3.5 = 1 + m R^2 / I for a solid sphere: the contact point also moves by rolling).
///
/// Units: `shear_modulus` in force / area; the rest as [`Hertz`].
///
/// # Examples
/// ```
/// use grist::contact::HertzMindlin;
/// // Glass: E = 63 GPa, nu = 0.24 (CGS).
/// let law = HertzMindlin::from_material(6.3e11, 0.24).unwrap();
/// let g = 6.3e11 / (2.0 * 1.24);
/// assert!((law.shear_modulus - g / (2.0 * 1.76)).abs() < 1e-3 * law.shear_modulus);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HertzMindlin {
    /// Normal force, damping, `gamma_t`, `mu`, normal mode and time-step reference.
    pub hertz: Hertz,
    /// Effective shear modulus `G*` (force / area).
    pub shear_modulus: f64,
}

/// Per-contact state of [`HertzMindlin`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MindlinHistory<V> {
    /// Tangential displacement `delta` (length), in the tangent plane.
    pub displacement: V,
    /// Overlap at the last evaluation (length); 0 before the first.
    pub overlap: f64,
}

impl Default for HertzMindlin {
    /// [`Hertz::default`] with `G* = 0.4 E*` (a Poisson ratio of about 0.25).
    fn default() -> Self {
        let hertz = Hertz::default();
        Self {
            shear_modulus: 0.4 * hertz.modulus,
            hertz,
        }
    }
}

impl HertzMindlin {
    /// The law for two bodies of one material (Young's modulus `young`, force / area, and
    /// Poisson ratio `poisson`): `E* = young / (2 (1 - nu^2))`,
    /// `G* = G / (2 (2 - nu))` with `G = young / (2 (1 + nu))`; other fields as
    /// [`Hertz::default`].
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] naming `young_i` / `poisson_i` when out of range.
    pub fn from_material(young: f64, poisson: f64) -> Result<Self, ConfigError> {
        let hertz = Hertz::from_material(young, poisson)?;
        let g = young / (2.0 * (1.0 + poisson));
        Ok(Self {
            hertz,
            shear_modulus: g / (2.0 * (2.0 - poisson)),
        })
    }

    /// Tangential stiffness `k_t = 8 G* sqrt(R_eff xi)` (force / length).
    #[inline]
    #[must_use]
    pub fn tangential_stiffness(&self, r_eff: f64, xi: f64) -> f64 {
        8.0 * self.shear_modulus * (r_eff * xi.max(0.0)).sqrt()
    }
}

impl<D: Dim> ContactLaw<D> for HertzMindlin {
    type History = MindlinHistory<D::Vector>;

    #[inline]
    fn force(&self, g: &ContactGeometry<D>, h: &mut Self::History) -> ContactForce<D> {
        let r_eff = Hertz::effective_radius(g.radius_i, g.radius_j);
        let f_n = self.hertz.normal_force(g.overlap, g.normal_velocity, r_eff);
        let xi = g.overlap.max(0.0);
        let kt = self.tangential_stiffness(r_eff, xi);
        let mut delta = rotate_into_tangent_plane::<D>(h.displacement, g.normal);
        // Loading: keep the spring force k_t delta (k_t ~ sqrt(xi)).
        if xi > h.overlap && h.overlap > 0.0 {
            delta = delta * (h.overlap / xi).sqrt();
        }
        delta += g.slip * g.dt;
        let ft = capped_spring::<D>(
            &mut delta,
            kt,
            g.slip,
            g.m_eff * self.hertz.gamma_t,
            self.hertz.mu * f_n.abs(),
        );
        *h = MindlinHistory {
            displacement: delta,
            overlap: xi,
        };
        ContactForce {
            normal: f_n,
            tangential: ft,
        }
    }

    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let t = <Hertz as ContactLaw<D>>::timescale(&self.hertz, m_eff);
        let (r, v) = (self.hertz.reference_radius, self.hertz.reference_speed);
        let xi_max = self.hertz.max_overlap(m_eff, r, v);
        let omega_t = (3.5 * self.tangential_stiffness(r, xi_max) / m_eff).sqrt();
        ContactTimescale {
            contact_time: t.contact_time,
            omega0: t.omega0.max(omega_t),
        }
    }

    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, h: &Self::History) -> f64 {
        let r_eff = Hertz::effective_radius(g.radius_i, g.radius_j);
        <Hertz as ContactLaw<D>>::stored_energy(&self.hertz, g, &())
            + 0.5 * self.tangential_stiffness(r_eff, g.overlap) * h.displacement.length_squared()
    }

    fn friction_coefficient(&self) -> Option<f64> {
        Some(self.hertz.mu)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        <Hertz as ContactLaw<D>>::validate(&self.hertz)?;
        positive("shear_modulus", self.shear_modulus)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::wall_geometry;
    use crate::dim::D3;
    use glam::DVec3;

    fn geom(xi: f64, slip: DVec3) -> ContactGeometry<D3> {
        wall_geometry::<D3>(
            DVec3::Y,
            xi,
            (slip, DVec3::ZERO),
            DVec3::ZERO,
            0.1,
            1.0,
            1e-6,
        )
    }

    #[test]
    fn spring_has_the_mindlin_stiffness_and_follows_the_overlap() {
        let law = HertzMindlin {
            hertz: Hertz {
                gamma_t: 0.0,
                ..Hertz::default()
            },
            ..HertzMindlin::default()
        };
        let mut h = MindlinHistory::default();
        let xi = 1e-4;
        let f = <HertzMindlin as ContactLaw<D3>>::force(&law, &geom(xi, DVec3::X * 1e-3), &mut h);
        let kt = 8.0 * 0.4e10 * (0.1f64 * xi).sqrt();
        assert!((h.displacement.x - 1e-9).abs() < 1e-22);
        assert!((f.tangential.x + kt * 1e-9).abs() < 1e-9 * kt * 1e-9);
        // Loading at zero slip: the spring force is kept.
        let f2 =
            <HertzMindlin as ContactLaw<D3>>::force(&law, &geom(4.0 * xi, DVec3::ZERO), &mut h);
        assert!((f2.tangential.x / f.tangential.x - 1.0).abs() < 1e-12);
        // Unloading: the displacement is kept, the force falls with k_t ~ sqrt(xi).
        let f3 = <HertzMindlin as ContactLaw<D3>>::force(&law, &geom(xi, DVec3::ZERO), &mut h);
        assert!((f3.tangential.x / f2.tangential.x - 0.5).abs() < 1e-12);
        assert_eq!(h.overlap, xi);
        // Stored energy: Hertz plus k_t delta^2 / 2.
        let e = <HertzMindlin as ContactLaw<D3>>::stored_energy(&law, &geom(xi, DVec3::ZERO), &h);
        let en = <Hertz as ContactLaw<D3>>::stored_energy(&law.hertz, &geom(xi, DVec3::ZERO), &());
        let d = h.displacement.length();
        assert!((e - en - 0.5 * kt * d * d).abs() < 1e-12 * e);
    }

    #[test]
    fn holds_a_static_tangential_load() {
        let law = HertzMindlin::default();
        let mut h = MindlinHistory::default();
        for _ in 0..100 {
            let _ =
                <HertzMindlin as ContactLaw<D3>>::force(&law, &geom(1e-4, DVec3::X * 1e-2), &mut h);
        }
        // The slip stops: the spring keeps its force, the viscous Hertz law drops to zero.
        let f = <HertzMindlin as ContactLaw<D3>>::force(&law, &geom(1e-4, DVec3::ZERO), &mut h);
        let kt = law.tangential_stiffness(0.1, 1e-4);
        assert!((f.tangential.x + kt * 100.0 * 1e-8).abs() < 1e-9 * kt * 1e-6);
        let fh = <Hertz as ContactLaw<D3>>::force(&law.hertz, &geom(1e-4, DVec3::ZERO), &mut ());
        assert_eq!(fh.tangential, DVec3::ZERO);
    }

    #[test]
    fn capped_at_coulomb() {
        let law = HertzMindlin::default();
        let mut h = MindlinHistory::default();
        let g = geom(1e-4, DVec3::X * 50.0);
        let mut f = <HertzMindlin as ContactLaw<D3>>::force(&law, &g, &mut h);
        for _ in 0..1000 {
            f = <HertzMindlin as ContactLaw<D3>>::force(&law, &g, &mut h);
        }
        assert!((f.tangential.length() - 0.5 * f.normal).abs() < 1e-9 * f.normal);
        assert!(f.tangential.x < 0.0);
    }

    #[test]
    fn validate_names_the_shear_modulus() {
        let mut law = HertzMindlin::default();
        assert!(<HertzMindlin as ContactLaw<D3>>::validate(&law).is_ok());
        law.shear_modulus = 0.0;
        assert!(matches!(
            <HertzMindlin as ContactLaw<D3>>::validate(&law),
            Err(ConfigError::InvalidParameter {
                name: "shear_modulus",
                ..
            })
        ));
        law.shear_modulus = 1.0;
        law.hertz.modulus = -1.0;
        assert!(matches!(
            <HertzMindlin as ContactLaw<D3>>::validate(&law),
            Err(ConfigError::InvalidParameter {
                name: "modulus",
                ..
            })
        ));
    }
}
