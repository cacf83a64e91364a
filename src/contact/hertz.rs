//! Hertz contact of elastic spheres with viscoelastic damping ([`Hertz`]).
//!
//! MODEL.md section 2: "3D Hertz (F ~ xi^(3/2)) with the sqrt(xi) viscoelastic damping that
//! the paper says 3D needs". The paper (end of section 2) cites Brilliantov, Spahn, Hertzsch
//! & Pöschel, Phys. Rev. E 53, 5382 (1996) for that damping.

use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale, NormalMode};
use crate::dim::Dim;
use crate::error::{non_negative, positive, ConfigError};

/// `2 int_0^1 du / sqrt(1 - u^(5/2)) = (4/5) B(2/5, 1/2)`: the elastic Hertz contact time in
/// units of `xi_max / v`.
pub const CONTACT_TIME_FACTOR: f64 = 2.943_275_184_324_704_6;

/// `(5/4)^(2/5) CONTACT_TIME_FACTOR`: the elastic Hertz contact time in units of
/// `(m_eff / K)^(2/5) v^(-1/5)` with `K = k_h sqrt(R_eff)`. (The often quoted 2.868 is the
/// same constant in units of `(m_eff^2 / (R_eff E*^2 v))^(1/5)`: `3.2181 (9/16)^(1/5)`.)
pub const CONTACT_TIME_CONSTANT: f64 = 3.218_065_459_719_043;

/// `C_1 = (4/5) (5/4)^(3/5) B(3/5, 3/2) = 1.15345`: the leading coefficient of the
/// viscoelastic restitution, `1 - e_n = C_1 (3/2) A (K / m_eff)^(2/5) v^(1/5) + O(A^2)`
/// (Ramírez, Pöschel, Brilliantov & Schwager, Phys. Rev. E 60, 4465 (1999), their
/// `C_1 = 1.15344`; here derived as the dissipated work of the damping force along the
/// elastic trajectory).
pub const RESTITUTION_C1: f64 = 1.153_448_858_095_288_8;

/// Hertz normal force of elastic spheres with viscoelastic damping (Hertz 1882;
/// Kuwabara & Kono 1987; Brilliantov, Spahn, Hertzsch & Pöschel 1996), and the paper's
/// viscous tangential friction capped by Coulomb (Eq. 5):
///
/// - `F_N = K xi^(3/2) + (3/2) A K sqrt(xi) xi_dot`, with `K = k_h sqrt(R_eff)`,
///   `k_h = (4/3) E*`, `R_eff = R_i R_j / (R_i + R_j)` (`R_eff = R_i` against an analytic
///   wall, whose `radius_j` is infinite) and `xi_dot = -(v_ij . n)`; optionally clamped at
///   `F_N >= 0` ([`NormalMode`]);
/// - `F_T = -v_t / |v_t| min(m_eff gamma_t |v_t|, mu |F_N|)`, exactly as [`super::PaperLaw`].
///
/// `E*` is the effective modulus, `1 / E* = (1 - nu_i^2) / E_i + (1 - nu_j^2) / E_j`
/// ([`effective_modulus`]), `E* = E / (2 (1 - nu^2))` for one material
/// ([`Hertz::from_material`]). `A` is the dissipative constant of Brilliantov et al. (a time,
/// a function of the material's viscosities) in their convention, damping term
/// `(3/2) A K sqrt(xi) xi_dot`, so published values of `A` can be used as they are. (Written
/// as `A' k_h sqrt(R_eff) sqrt(xi) xi_dot`, the damping constant is `A' = (3/2) A`.)
///
/// The damping force is proportional to `sqrt(xi)`: it vanishes at the first touch, so the
/// normal force is continuous (unlike the linear dashpot of Eq. 4, whose jump limits every
/// fixed-step integrator to first order in the restitution). The restitution depends on the
/// impact speed, `1 - e_n = C_1 (3/2) A (K / m_eff)^(2/5) v^(1/5) + O(A^2 v^(2/5))`
/// ([`RESTITUTION_C1`], [`Hertz::restitution_first_order`]). With [`NormalMode::Literal`] the
/// damping makes `F_N` attractive at the end of the contact (when `xi < (3/2) A |xi_dot|`);
/// [`NormalMode::Clamped`] ends the contact when `F_N` returns to 0, as the surfaces then
/// recover more slowly than they separate (Schwager & Pöschel, Phys. Rev. E 78, 051304
/// (2008)). Both modes have the same leading term; they differ at order `A^(5/2)`.
///
/// The elastic head-on contact (`A = 0`) at approach speed `v` lasts
/// `t_c = 3.2181 (m_eff / K)^(2/5) v^(-1/5)` ([`CONTACT_TIME_CONSTANT`],
/// [`Hertz::contact_time`]) and reaches `xi_max = (5 m_eff v^2 / (4 K))^(2/5)`
/// ([`Hertz::max_overlap`]); the stored energy is `(2/5) K xi^(5/2)`.
///
/// # Tangential force
/// No tangential spring: like [`super::PaperLaw`] the friction is viscous with a Coulomb cap,
/// so the law never sticks (a slipping contact creeps instead of holding a static load).
/// [`super::HertzMindlin`] adds a Mindlin spring (`k_t = 8 G* sqrt(R_eff xi)`) with history.
///
/// # Time step
/// The contact time depends on the impact speed (and on `R_eff`), which
/// [`ContactLaw::timescale`] does not receive. It is evaluated at
/// [`Hertz::reference_radius`] and [`Hertz::reference_speed`]: set the radius to the effective
/// radius of the scene's lightest contact and the speed to the largest impact speed expected
/// (`t_c ~ v^(-1/5)`, so an impact twice as fast as assumed still has 87 % of the steps per
/// contact). The engine asks about its lightest contact: the pair of its two lightest free
/// particles (`m_eff = m_min / 2` for two equal ones, `R_eff = R_min / 2` for equal spheres),
/// or `m_eff = m_min` in a scene with a single free particle and no
/// [`min_radius`](crate::SimulationBuilder::min_radius) hint, whose only contacts are with
/// walls (`R_eff = R`). The smallest particle radius is always safe (`t_c` falls with `R_eff`
/// at fixed `m_eff`: 15 % short for a pair of equal spheres).
/// The angular frequency reported is that of the tangent stiffness at the largest overlap,
/// `omega0 = sqrt((3/2) K sqrt(xi_max) / m_eff)`, the stiffest instant of the contact
/// (`omega0 t_c = 4.03` for every Hertz impact: Gear 6's bound `omega0 h <= 0.32` needs 12.6
/// steps per contact, `docs/hertz.md`).
///
/// # In 2D
/// The force law is that of spheres; in a 2D simulation it acts between the engine's disks
/// (mass `rho pi R^2 L`), i.e. it models spheres moving in a plane with disk masses, a
/// phenomenological `xi^(3/2)` law. It is not the 2D (cylinder) Hertz law of the paper's
/// Eq. 8, which is nearly linear in `xi`.
///
/// Units: `modulus` in force / area (dyn cm^-2 = g cm^-1 s^-2 in CGS), `damping` A in time,
/// `gamma_t` in 1 / time, radii in length, speed in length / time, `mu` dimensionless.
///
/// # Examples
/// ```
/// use grist::contact::Hertz;
/// use grist::prelude::*;
/// // Two glass beads of radius 1 mm (E = 63 GPa, nu = 0.24) meeting at 10 cm/s.
/// let law = Hertz::from_material(6.3e11, 0.24).unwrap();
/// let m = 2.5 * 4.0 / 3.0 * std::f64::consts::PI * 0.1f64.powi(3);
/// let tc = law.contact_time(0.5 * m, 0.05, 10.0);
/// assert!((tc - 9.90e-6).abs() < 0.01e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Hertz {
    /// Effective modulus `E*` (force / area); `k_h = (4/3) E*`.
    pub modulus: f64,
    /// Dissipative constant `A` of Brilliantov et al. (time); 0 for the elastic law.
    pub damping: f64,
    /// Tangential damping rate `gamma_T` (1 / time), multiplied by `m_eff`.
    pub gamma_t: f64,
    /// Coulomb friction coefficient `mu`.
    pub mu: f64,
    /// Attractive-damping handling.
    pub normal_mode: NormalMode,
    /// Effective radius at which [`ContactLaw::timescale`] evaluates the contact (length):
    /// the smallest particle radius is conservative (type docs).
    pub reference_radius: f64,
    /// Impact speed at which [`ContactLaw::timescale`] evaluates the contact
    /// (length / time): the largest expected impact speed.
    pub reference_speed: f64,
}

/// Effective modulus `E* = 1 / ((1 - nu_i^2) / E_i + (1 - nu_j^2) / E_j)` of two materials
/// (force / area).
///
/// # Errors
/// [`ConfigError::InvalidParameter`] for a non-positive modulus (`young_i`, `young_j`) or a
/// Poisson ratio outside `(-1, 0.5]` (`poisson_i`, `poisson_j`).
pub fn effective_modulus(
    (young_i, poisson_i): (f64, f64),
    (young_j, poisson_j): (f64, f64),
) -> Result<f64, ConfigError> {
    positive("young_i", young_i)?;
    positive("young_j", young_j)?;
    poisson("poisson_i", poisson_i)?;
    poisson("poisson_j", poisson_j)?;
    Ok(1.0 / ((1.0 - poisson_i * poisson_i) / young_i + (1.0 - poisson_j * poisson_j) / young_j))
}

fn poisson(name: &'static str, nu: f64) -> Result<(), ConfigError> {
    if nu.is_finite() && nu > -1.0 && nu <= 0.5 {
        Ok(())
    } else {
        Err(ConfigError::InvalidParameter {
            name,
            value: nu,
            expected: "a Poisson ratio in (-1, 0.5]",
        })
    }
}

impl Default for Hertz {
    /// Illustrative, not a calibrated material (CGS): `E* = 1e10 dyn cm^-2` (1 GPa, a
    /// polymer), `A = 7e-7 s` (restitution about 0.9 for two 1 mm spheres of density 2.5 at
    /// 10 cm/s), the paper's `gamma_T = 3000 s^-1` and `mu = 0.5`, literal normal force, time
    /// step reference `R = 0.05 cm` (the smallest grain of the paper's section 5) at
    /// `v = 200 cm/s` (above the fastest impacts in the paper's 4 cm drum).
    fn default() -> Self {
        Self {
            modulus: 1.0e10,
            damping: 7.0e-7,
            gamma_t: 3000.0,
            mu: 0.5,
            normal_mode: NormalMode::Literal,
            reference_radius: 0.05,
            reference_speed: 200.0,
        }
    }
}

impl Hertz {
    /// The elastic, frictionless law with effective modulus `modulus` (`E*`, force / area),
    /// other fields as in [`Default`].
    #[must_use]
    pub fn elastic(modulus: f64) -> Self {
        Self {
            modulus,
            damping: 0.0,
            gamma_t: 0.0,
            mu: 0.0,
            ..Self::default()
        }
    }

    /// The law for two bodies of one material with Young's modulus `young` (force / area)
    /// and Poisson ratio `poisson`: `E* = young / (2 (1 - poisson^2))`; other fields as in
    /// [`Default`].
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] naming `young_i` / `poisson_i` when out of range.
    pub fn from_material(young: f64, poisson: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            modulus: effective_modulus((young, poisson), (young, poisson))?,
            ..Self::default()
        })
    }

    /// Sets the dissipative constant `A` (time).
    #[must_use]
    pub fn with_damping(mut self, damping: f64) -> Self {
        self.damping = damping;
        self
    }

    /// Sets the normal mode.
    #[must_use]
    pub fn with_normal_mode(mut self, mode: NormalMode) -> Self {
        self.normal_mode = mode;
        self
    }

    /// Sets the time-step reference: effective radius (length) and impact speed
    /// (length / time) at which [`ContactLaw::timescale`] evaluates the contact.
    #[must_use]
    pub fn with_reference(mut self, radius: f64, speed: f64) -> Self {
        self.reference_radius = radius;
        self.reference_speed = speed;
        self
    }

    /// `k_h = (4/3) E*` (force / area).
    #[must_use]
    pub fn k_h(&self) -> f64 {
        4.0 / 3.0 * self.modulus
    }

    /// Effective radius `R_i R_j / (R_i + R_j)` (length), `R_i` for an infinite `R_j`.
    #[inline]
    #[must_use]
    pub fn effective_radius(radius_i: f64, radius_j: f64) -> f64 {
        1.0 / (1.0 / radius_i + 1.0 / radius_j)
    }

    /// Hertz stiffness `K = k_h sqrt(R_eff)` (force / length^(3/2)).
    #[inline]
    #[must_use]
    pub fn stiffness(&self, r_eff: f64) -> f64 {
        self.k_h() * r_eff.sqrt()
    }

    /// Elastic head-on contact time `t_c = 3.2181 (m_eff / K)^(2/5) v^(-1/5)` (time) for
    /// effective mass `m_eff`, effective radius `r_eff` and approach speed `v`.
    #[must_use]
    pub fn contact_time(&self, m_eff: f64, r_eff: f64, v: f64) -> f64 {
        CONTACT_TIME_FACTOR * self.max_overlap(m_eff, r_eff, v) / v
    }

    /// Largest overlap of the elastic head-on contact, `xi_max = (5 m_eff v^2 / (4 K))^(2/5)`
    /// (length).
    #[must_use]
    pub fn max_overlap(&self, m_eff: f64, r_eff: f64, v: f64) -> f64 {
        (1.25 * m_eff * v * v / self.stiffness(r_eff)).powf(0.4)
    }

    /// Leading-order restitution of a head-on impact,
    /// `e_n = 1 - C_1 (3/2) A (K / m_eff)^(2/5) v^(1/5)` (valid while `1 - e_n` is small).
    #[must_use]
    pub fn restitution_first_order(&self, m_eff: f64, r_eff: f64, v: f64) -> f64 {
        1.0 - RESTITUTION_C1
            * 1.5
            * self.damping
            * (self.stiffness(r_eff) / m_eff).powf(0.4)
            * v.powf(0.2)
    }

    /// Normal force `F_N` (force units; positive = repulsive) for overlap `xi` (length),
    /// normal relative velocity `v_n = (v_i - v_j) . n` (length / time) and effective radius.
    #[inline]
    #[must_use]
    pub fn normal_force(&self, xi: f64, normal_velocity: f64, r_eff: f64) -> f64 {
        if xi <= 0.0 {
            return 0.0;
        }
        let k = self.stiffness(r_eff);
        let s = xi.sqrt();
        self.normal_mode
            .apply(k * s * (xi - 1.5 * self.damping * normal_velocity))
    }
}

impl<D: Dim> ContactLaw<D> for Hertz {
    type History = ();

    #[inline]
    fn force(&self, g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
        let r_eff = Self::effective_radius(g.radius_i, g.radius_j);
        let f_n = self.normal_force(g.overlap, g.normal_velocity, r_eff);
        let ft = D::capped_viscous(
            g.slip,
            g.normal,
            g.m_eff * self.gamma_t,
            self.mu * f_n.abs(),
        );
        ContactForce {
            normal: f_n,
            tangential: ft,
        }
    }

    /// Elastic contact time and tangent frequency at the largest overlap, evaluated at
    /// [`Hertz::reference_radius`] and [`Hertz::reference_speed`] (type docs).
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let (r, v) = (self.reference_radius, self.reference_speed);
        let xi_max = self.max_overlap(m_eff, r, v);
        let omega0 = (1.5 * self.stiffness(r) * xi_max.sqrt() / m_eff).sqrt();
        ContactTimescale {
            contact_time: CONTACT_TIME_FACTOR * xi_max / v,
            omega0,
        }
    }

    /// `(2/5) K xi^(5/2)`.
    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, _h: &()) -> f64 {
        let xi = g.overlap.max(0.0);
        let r_eff = Self::effective_radius(g.radius_i, g.radius_j);
        0.4 * self.stiffness(r_eff) * xi * xi * xi.sqrt()
    }

    fn friction_coefficient(&self) -> Option<f64> {
        Some(self.mu)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive("modulus", self.modulus)?;
        non_negative("damping", self.damping)?;
        non_negative("gamma_t", self.gamma_t)?;
        non_negative("mu", self.mu)?;
        positive("reference_radius", self.reference_radius)?;
        positive("reference_speed", self.reference_speed)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{pair_geometry, wall_geometry};
    use crate::dim::D3;
    use glam::DVec3;

    /// `int_0^1 f(u) du` by the midpoint rule on `u = 1 - s^2` (removes the endpoint
    /// square-root singularities of the integrands below).
    fn quad(f: impl Fn(f64) -> f64) -> f64 {
        let n = 200_000;
        let h = 1.0 / n as f64;
        (0..n)
            .map(|k| {
                let s = (k as f64 + 0.5) * h;
                f(1.0 - s * s) * 2.0 * s * h
            })
            .sum()
    }

    #[test]
    fn constants_match_their_integrals() {
        // t_c = 2 (xi_max / v) int_0^1 du / sqrt(1 - u^(5/2)).
        let tc = 2.0 * quad(|u| 1.0 / (1.0 - u.powf(2.5)).sqrt());
        assert!((tc - CONTACT_TIME_FACTOR).abs() < 1e-6, "{tc}");
        assert!((CONTACT_TIME_CONSTANT - 1.25f64.powf(0.4) * CONTACT_TIME_FACTOR).abs() < 1e-15);
        // The 2.868 of the literature with E* instead of k_h.
        let with_e = CONTACT_TIME_CONSTANT * (9.0f64 / 16.0).powf(0.2);
        assert!((with_e - 2.868).abs() < 5e-4, "{with_e}");
        // C_1 from the work of the damping force along the elastic trajectory:
        // Delta E = (3/2) A K 2 v xi_max^(3/2) I, I = int_0^1 sqrt(u) sqrt(1 - u^(5/2)) du,
        // and 1 - e_n = Delta E / (m_eff v^2), so C_1 = 2 (5/4)^(3/5) I.
        let i = quad(|u| u.sqrt() * (1.0 - u.powf(2.5)).sqrt());
        let c1 = 2.0 * 1.25f64.powf(0.6) * i;
        assert!((c1 - RESTITUTION_C1).abs() < 1e-6, "{c1}");
        assert!((RESTITUTION_C1 - 1.15344).abs() < 2e-5);
    }

    fn geom(xi: f64, vn: f64, r: (f64, f64)) -> ContactGeometry<D3> {
        pair_geometry::<D3>(
            (DVec3::new(0.0, r.0 + r.1 - xi, 0.0), DVec3::ZERO),
            (DVec3::new(0.3, vn, 0.0), DVec3::ZERO),
            (DVec3::ZERO, DVec3::ZERO),
            r,
            (1.0, 1.0),
            1e-6,
        )
        .unwrap()
    }

    #[test]
    fn normal_force_is_hertz_plus_viscoelastic_damping() {
        let law = Hertz {
            damping: 1e-6,
            ..Hertz::default()
        };
        let (xi, vn) = (1e-4, -20.0);
        let g = geom(xi, vn, (0.1, 0.05));
        let f = <Hertz as ContactLaw<D3>>::force(&law, &g, &mut ());
        let r_eff = 0.1 * 0.05 / 0.15;
        let k = 4.0 / 3.0 * 1e10 * f64::sqrt(r_eff);
        let expect = k * xi.powf(1.5) + 1.5 * 1e-6 * k * xi.sqrt() * 20.0;
        assert!(
            (f.normal - expect).abs() < 1e-6 * expect,
            "{} {expect}",
            f.normal
        );
        // Viscous tangential friction on the slip (0.3 along x), m_eff = 1/2.
        let ft = f.tangential;
        assert!((ft.x + (0.5 * 3000.0 * 0.3f64).min(0.5 * expect)).abs() < 1e-9 * expect);
        // A wall contact uses R_eff = R_i.
        let w = wall_geometry::<D3>(
            DVec3::Y,
            xi,
            (DVec3::ZERO, DVec3::ZERO),
            DVec3::ZERO,
            0.1,
            1.0,
            1e-6,
        );
        let fw = <Hertz as ContactLaw<D3>>::force(&Hertz::elastic(1e10), &w, &mut ());
        let kw = 4.0 / 3.0 * 1e10 * f64::sqrt(0.1);
        assert!((fw.normal - kw * xi.powf(1.5)).abs() < 1e-12 * fw.normal);
        assert!(fw.normal.is_finite());
    }

    #[test]
    fn force_is_the_derivative_of_the_stored_energy() {
        let law = Hertz::elastic(3e9);
        for (xi, r) in [
            (1e-5, (0.1, 0.1)),
            (3e-4, (0.2, 0.05)),
            (2e-3, (0.1, f64::INFINITY)),
        ] {
            let e = |x: f64| {
                let mut g = if r.1.is_finite() {
                    geom(x, 0.0, r)
                } else {
                    wall_geometry::<D3>(
                        DVec3::Y,
                        x,
                        (DVec3::ZERO, DVec3::ZERO),
                        DVec3::ZERO,
                        r.0,
                        1.0,
                        1e-6,
                    )
                };
                g.overlap = x;
                <Hertz as ContactLaw<D3>>::stored_energy(&law, &g, &())
            };
            let h = 1e-4 * xi;
            let de = (e(xi + h) - e(xi - h)) / (2.0 * h);
            let mut g = geom(xi, 0.0, (0.1, 0.1));
            g.radius_i = r.0;
            g.radius_j = r.1;
            g.overlap = xi;
            let f = <Hertz as ContactLaw<D3>>::force(&law, &g, &mut ()).normal;
            assert!((de / f - 1.0).abs() < 1e-7, "xi {xi}: dU/dxi {de} F {f}");
        }
    }

    #[test]
    fn clamped_mode_never_attracts() {
        let law = Hertz::default().with_normal_mode(NormalMode::Clamped);
        // Separating fast at a small overlap: xi < (3/2) A v_n.
        let g = geom(1e-7, 1.0, (0.1, 0.1));
        let f = <Hertz as ContactLaw<D3>>::force(&law, &g, &mut ());
        assert_eq!(f.normal, 0.0);
        assert_eq!(f.tangential, DVec3::ZERO);
        let lit = <Hertz as ContactLaw<D3>>::force(&Hertz::default(), &g, &mut ());
        assert!(lit.normal < 0.0);
        // The crossing is at xi = (3/2) A v_n.
        let xi0 = 1.5 * 7e-7 * 1.0;
        assert!(Hertz::default().normal_force(0.99 * xi0, 1.0, 0.05) < 0.0);
        assert!(Hertz::default().normal_force(1.01 * xi0, 1.0, 0.05) > 0.0);
    }

    #[test]
    fn timescale_matches_the_closed_forms() {
        let law = Hertz::elastic(1e10).with_reference(0.05, 50.0);
        let m = 0.01;
        let t = <Hertz as ContactLaw<D3>>::timescale(&law, m);
        let k = 4.0 / 3.0 * 1e10 * 0.05f64.sqrt();
        let tc = CONTACT_TIME_CONSTANT * (m / k).powf(0.4) * 50.0f64.powf(-0.2);
        assert!((t.contact_time / tc - 1.0).abs() < 1e-14);
        let xi = (1.25 * m * 2500.0 / k).powf(0.4);
        assert!((t.omega0 - (1.5 * k * xi.sqrt() / m).sqrt()).abs() < 1e-9 * t.omega0);
        // Faster impacts are shorter: t_c ~ v^(-1/5).
        let fast = law.contact_time(m, 0.05, 50.0 * 32.0);
        assert!((fast / tc - 0.5).abs() < 1e-12);
    }

    #[test]
    fn validate_names_the_bad_parameter() {
        let bad = |law: Hertz| match <Hertz as ContactLaw<D3>>::validate(&law) {
            Err(ConfigError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let d = Hertz::default();
        assert!(<Hertz as ContactLaw<D3>>::validate(&d).is_ok());
        assert_eq!(bad(Hertz { modulus: 0.0, ..d }), "modulus");
        assert_eq!(
            bad(Hertz {
                modulus: f64::NAN,
                ..d
            }),
            "modulus"
        );
        assert_eq!(
            bad(Hertz {
                damping: -1e-7,
                ..d
            }),
            "damping"
        );
        assert_eq!(bad(Hertz { gamma_t: -1.0, ..d }), "gamma_t");
        assert_eq!(
            bad(Hertz {
                mu: f64::INFINITY,
                ..d
            }),
            "mu"
        );
        assert_eq!(
            bad(Hertz {
                reference_radius: 0.0,
                ..d
            }),
            "reference_radius"
        );
        assert_eq!(
            bad(Hertz {
                reference_speed: -3.0,
                ..d
            }),
            "reference_speed"
        );
        let e = Hertz::from_material(1e10, 0.7).unwrap_err();
        assert!(matches!(
            e,
            ConfigError::InvalidParameter {
                name: "poisson_i",
                ..
            }
        ));
        let e = Hertz::from_material(-1.0, 0.3).unwrap_err();
        assert!(matches!(
            e,
            ConfigError::InvalidParameter {
                name: "young_i",
                ..
            }
        ));
        let e = effective_modulus((1e10, 0.3), (1e10, f64::NAN)).unwrap_err();
        assert!(matches!(
            e,
            ConfigError::InvalidParameter {
                name: "poisson_j",
                ..
            }
        ));
        // One material: E* = E / (2 (1 - nu^2)).
        let h = Hertz::from_material(2e10, 0.5).unwrap();
        assert!((h.modulus - 2e10 / 1.5).abs() < 1e-3);
    }

    #[test]
    fn no_force_and_no_nan_at_zero_overlap() {
        let mut g = geom(1e-6, -1.0, (0.1, 0.1));
        g.overlap = 0.0;
        let f = <Hertz as ContactLaw<D3>>::force(&Hertz::default(), &g, &mut ());
        assert_eq!(f.normal, 0.0);
        assert!(f.tangential.length() == 0.0);
        g.overlap = -1e-9;
        assert_eq!(
            <Hertz as ContactLaw<D3>>::stored_energy(&Hertz::default(), &g, &()),
            0.0
        );
    }
}
