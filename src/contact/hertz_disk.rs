//! The 2D Hertz law of the paper's Eq. 8, implicit in the force ([`HertzDisk`]).

use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale, NormalMode};
use crate::dim::Dim;
use crate::error::{non_negative, positive, ConfigError};

/// `e^(-1/3)`: the largest reduced overlap `z = xi / (4 S)` for which Eq. 8 is invertible
/// (`xi(F)` has its maximum there).
pub const DISK_MAX_REDUCED_OVERLAP: f64 = 0.716_531_310_573_789_3;

/// Elastic force of Eq. 8 by inversion, with the dashpot of Eq. 4 and the friction of Eq. 5.
///
/// Eq. 8 (two disks, i.e. parallel cylinders of thickness `L`, after Engel 1976) gives the
/// overlap as a function of the force. The paper writes it as a proportionality; the crate
/// reads it as
///
/// ```text
/// xi = (F_el / Y_r) (2/3 + ln(4 S Y_r / F_el)),   S = R_i + R_j,   Y_r = E_r L,
/// ```
///
/// so that the "line modulus" `Y_r` (force / length, like the paper's `Y`) absorbs the
/// proportionality constant and the thickness. The normal force is
/// `F_N = F_el(xi) - m_eff gamma_N (v_ij . n)` (the paper's dashpot, Eq. 4), optionally clamped
/// at 0 ([`NormalMode`]); the tangential force is the paper's capped viscous friction (Eq. 5).
///
/// # Inversion
/// With `z = xi / (4 S)` and `y = F_el / (4 S Y_r)`, Eq. 8 is `y (2/3 - ln y) = z`. Writing
/// `y = z / s` turns it into `s - ln s = c` with `c = 2/3 - ln z`, whose root on the physical
/// branch is `s = -W_(-1)(-z e^(-2/3)) > 1` (Lambert W). Newton's method on
/// `s - ln s - c` from `s_0 = c + ln c` (or `1 + sqrt(2 (c - 1))` near `c = 1`) reaches full
/// double precision in a few iterations for `z` from 1e-12 to 0.1 (tested against a
/// bracketing bisection run to adjacent floats). The
/// relation is invertible up to `z = e^(-1/3)` (`xi = 2.87 S`, far beyond any physical
/// overlap); larger overlaps get the force at that maximum.
///
/// # Why the paper chose the linear law
/// The secant stiffness `F_el / xi = Y_r / (2/3 + ln(4 S Y_r / F_el))` changes only
/// logarithmically with the force: with `Y_r = 7e7 g s^-2` and two R = 0.1 cm disks it is
/// 5.0e6, 7.1e6 and 1.0e7 g s^-2 at 100, 5600 and 1e5 dyn, so over three decades of load a
/// constant `Y = 8e6` is within a factor 1.6 (the paper: "a good approximation in the force
/// interval of interest").
///
/// # Walls
/// Against an analytic wall (`radius_j` infinite) the logarithm of Eq. 8 diverges (the 2D
/// half-plane has no finite compliance); the law then uses the mirror disk, `S = 2 R_i`.
///
/// # In 3D
/// The law has no meaning for spheres; use [`super::Hertz`].
///
/// Units: `line_modulus` in force / length (g s^-2), rates in 1 / time, radii in length,
/// speed in length / time.
///
/// # Examples
/// ```
/// use grist::contact::HertzDisk;
/// let law = HertzDisk::default();
/// let s = 0.2; // two disks of radius 0.1 cm
/// let f = law.elastic_force(7e-4, s);
/// // Eq. 8 recovers the overlap from the force.
/// let xi = f / law.line_modulus * (2.0 / 3.0 + (4.0 * s * law.line_modulus / f).ln());
/// assert!((xi / 7e-4 - 1.0).abs() < 1e-14);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HertzDisk {
    /// Line modulus `Y_r = E_r L` (force / length).
    pub line_modulus: f64,
    /// Normal damping rate `gamma_N` (1 / time), multiplied by `m_eff`.
    pub gamma_n: f64,
    /// Tangential damping rate `gamma_T` (1 / time), multiplied by `m_eff`.
    pub gamma_t: f64,
    /// Coulomb friction coefficient `mu`.
    pub mu: f64,
    /// Attractive-dashpot handling.
    pub normal_mode: NormalMode,
    /// Radius sum `S = R_i + R_j` at which [`ContactLaw::timescale`] evaluates the contact
    /// (length); the smallest radius sum is conservative.
    pub reference_radius_sum: f64,
    /// Impact speed at which [`ContactLaw::timescale`] evaluates the contact
    /// (length / time): the largest expected impact speed.
    pub reference_speed: f64,
}

impl Default for HertzDisk {
    /// `Y_r = 7e7 g s^-2` (secant stiffness 7.1e6 g s^-2 at the 5600 dyn peak load of two
    /// R = 0.1 cm disks meeting at 10 cm/s with the paper's law, close to its `Y = 8e6`), the
    /// paper's `gamma_N = 800 s^-1`, `gamma_T = 3000 s^-1`, `mu = 0.5`, literal normal force;
    /// time-step reference `S = 0.1 cm` (two disks of the smallest radius of section 5) at
    /// 200 cm/s.
    fn default() -> Self {
        Self {
            line_modulus: 7.0e7,
            gamma_n: 800.0,
            gamma_t: 3000.0,
            mu: 0.5,
            normal_mode: NormalMode::Literal,
            reference_radius_sum: 0.1,
            reference_speed: 200.0,
        }
    }
}

/// Root `s > 1` of `s - ln s = c` (`c > 1`) by Newton's method; returns the root and the
/// number of iterations.
#[inline]
pub(crate) fn solve_s(c: f64) -> (f64, u32) {
    if c <= 1.0 {
        return (1.0, 0);
    }
    let mut s = if c > 1.5 {
        c + c.ln()
    } else {
        1.0 + (2.0 * (c - 1.0)).sqrt()
    };
    for k in 1..=60 {
        let phi = s - s.ln() - c;
        let d = 1.0 - 1.0 / s;
        let step = phi / d;
        let next = (s - step).max(1.0 + 0.5 * (s - 1.0));
        if (next - s).abs() <= 4.0 * f64::EPSILON * next {
            return (next, k);
        }
        s = next;
    }
    (s, 60)
}

impl HertzDisk {
    /// The elastic, frictionless law with line modulus `line_modulus` (force / length).
    #[must_use]
    pub fn elastic(line_modulus: f64) -> Self {
        Self {
            line_modulus,
            gamma_n: 0.0,
            gamma_t: 0.0,
            mu: 0.0,
            ..Self::default()
        }
    }

    /// Sets the normal mode.
    #[must_use]
    pub fn with_normal_mode(mut self, mode: NormalMode) -> Self {
        self.normal_mode = mode;
        self
    }

    /// Sets the time-step reference: radius sum (length) and impact speed (length / time).
    #[must_use]
    pub fn with_reference(mut self, radius_sum: f64, speed: f64) -> Self {
        self.reference_radius_sum = radius_sum;
        self.reference_speed = speed;
        self
    }

    /// The radius sum `S` of Eq. 8 for radii `R_i`, `R_j` (`2 R_i` against a wall).
    #[inline]
    #[must_use]
    pub fn radius_sum(radius_i: f64, radius_j: f64) -> f64 {
        if radius_j.is_finite() {
            radius_i + radius_j
        } else {
            2.0 * radius_i
        }
    }

    /// Overlap (length) under the elastic force `f` (force), Eq. 8, for radius sum `s`.
    #[must_use]
    pub fn overlap(&self, f: f64, s: f64) -> f64 {
        if f <= 0.0 {
            return 0.0;
        }
        f / self.line_modulus * (2.0 / 3.0 + (4.0 * s * self.line_modulus / f).ln())
    }

    /// Elastic force `F_el(xi)` (force) for overlap `xi` (length) and radius sum `s`, the
    /// inverse of Eq. 8 (type docs).
    #[inline]
    #[must_use]
    pub fn elastic_force(&self, xi: f64, s: f64) -> f64 {
        if xi <= 0.0 {
            return 0.0;
        }
        let z = (xi / (4.0 * s)).min(DISK_MAX_REDUCED_OVERLAP);
        let (root, _) = solve_s(2.0 / 3.0 - z.ln());
        4.0 * s * self.line_modulus * z / root
    }

    /// Elastic energy `U = F^2 / (2 Y_r) (ln(4 S Y_r / F) + 1/6)` stored at overlap `xi`
    /// (energy), `F = F_el(xi)`: the integral of `F dxi` along Eq. 8.
    #[must_use]
    pub fn energy(&self, xi: f64, s: f64) -> f64 {
        let f = self.elastic_force(xi, s);
        if f <= 0.0 {
            return 0.0;
        }
        f * f / (2.0 * self.line_modulus) * ((4.0 * s * self.line_modulus / f).ln() + 1.0 / 6.0)
    }

    /// Tangent stiffness `dF_el/dxi = Y_r / (ln(4 S Y_r / F) - 1/3)` (force / length) at the
    /// elastic force `f`.
    #[must_use]
    pub fn tangent_stiffness(&self, f: f64, s: f64) -> f64 {
        self.line_modulus / ((4.0 * s * self.line_modulus / f).ln() - 1.0 / 3.0)
    }

    /// Largest elastic force (force) of a head-on elastic impact at speed `v` for effective
    /// mass `m_eff`: the root of `U(F) = m_eff v^2 / 2` (bisection on `ln F`).
    #[must_use]
    pub fn max_force(&self, m_eff: f64, s: f64, v: f64) -> f64 {
        let target = 0.5 * m_eff * v * v;
        let u = |f: f64| {
            f * f / (2.0 * self.line_modulus) * ((4.0 * s * self.line_modulus / f).ln() + 1.0 / 6.0)
        };
        // U(F) rises with F up to F = 4 S Y_r e^(-1/3) (the end of the invertible branch).
        let (mut lo, mut hi) = (
            1e-300f64.ln(),
            (4.0 * s * self.line_modulus).ln() - 1.0 / 3.0,
        );
        if u(hi.exp()) <= target {
            return hi.exp();
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if u(mid.exp()) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (0.5 * (lo + hi)).exp()
    }

    /// Elastic head-on contact time (time) at speed `v`,
    /// `t_c = 2 int_0^xi_max dxi / sqrt(v^2 - 2 U(xi) / m_eff)` by the midpoint rule on
    /// `xi = xi_max (1 - u^2)` with 4000 points (relative error 3e-9 against 64000).
    #[must_use]
    pub fn contact_time(&self, m_eff: f64, s: f64, v: f64) -> f64 {
        self.contact_time_with(m_eff, s, v, 4000)
    }

    fn contact_time_with(&self, m_eff: f64, s: f64, v: f64, n: u32) -> f64 {
        let xi_max = self.max_overlap(m_eff, s, v);
        let h = 1.0 / f64::from(n);
        let mut sum = 0.0;
        for k in 0..n {
            let u = (f64::from(k) + 0.5) * h;
            let xi = xi_max * (1.0 - u * u);
            let w2 = (v * v - 2.0 * self.energy(xi, s) / m_eff).max(0.0);
            sum += 2.0 * xi_max * u / w2.sqrt() * h;
        }
        2.0 * sum
    }

    /// Largest overlap of the elastic head-on impact at speed `v` (length).
    #[must_use]
    pub fn max_overlap(&self, m_eff: f64, s: f64, v: f64) -> f64 {
        self.overlap(self.max_force(m_eff, s, v), s)
    }
}

impl<D: Dim> ContactLaw<D> for HertzDisk {
    type History = ();

    #[inline]
    fn force(&self, g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
        let s = Self::radius_sum(g.radius_i, g.radius_j);
        let f_n = self
            .normal_mode
            .apply(self.elastic_force(g.overlap, s) - g.m_eff * self.gamma_n * g.normal_velocity);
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

    /// Elastic contact time at [`HertzDisk::reference_radius_sum`] and
    /// [`HertzDisk::reference_speed`] (damping ignored), and the tangent frequency at the
    /// largest overlap, `sqrt(dF/dxi / m_eff)`.
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let (s, v) = (self.reference_radius_sum, self.reference_speed);
        let f = self.max_force(m_eff, s, v);
        ContactTimescale {
            contact_time: self.contact_time(m_eff, s, v),
            omega0: (self.tangent_stiffness(f, s) / m_eff).sqrt(),
        }
    }

    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, _h: &()) -> f64 {
        self.energy(g.overlap, Self::radius_sum(g.radius_i, g.radius_j))
    }

    fn friction_coefficient(&self) -> Option<f64> {
        Some(self.mu)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive("line_modulus", self.line_modulus)?;
        non_negative("gamma_n", self.gamma_n)?;
        non_negative("gamma_t", self.gamma_t)?;
        non_negative("mu", self.mu)?;
        positive("reference_radius_sum", self.reference_radius_sum)?;
        positive("reference_speed", self.reference_speed)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;

    /// `y (2/3 - ln y) = z` on `(0, e^(-1/3))` by bisection to adjacent floats.
    fn bisect(z: f64) -> f64 {
        let g = |y: f64| y * (2.0 / 3.0 - y.ln()) - z;
        let (mut lo, mut hi) = (0.0f64, (-1.0f64 / 3.0).exp());
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return if g(lo).abs() < g(hi).abs() { lo } else { hi };
            }
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }

    #[test]
    fn inversion_matches_bisection_to_rounding() {
        let law = HertzDisk::elastic(1.0);
        let mut worst: f64 = 0.0;
        let mut most = 0;
        for k in 0..=240 {
            // z from 1e-12 to 0.7 on a log grid.
            let z = 1e-12 * (0.7e12f64).powf(f64::from(k) / 240.0);
            let y_ref = bisect(z);
            let y = law.elastic_force(4.0 * z, 1.0) / 4.0;
            let rel = (y / y_ref - 1.0).abs();
            worst = worst.max(rel);
            let (_, it) = solve_s(2.0 / 3.0 - z.ln());
            if z < 0.1 {
                most = most.max(it);
            }
        }
        println!("inversion: worst relative error {worst:e}, Newton iterations <= {most}");
        assert!(worst < 1e-14, "worst relative error {worst:e}");
        assert!(most <= 5, "Newton iterations up to {most}");
    }

    #[test]
    fn force_is_the_derivative_of_the_energy() {
        let law = HertzDisk::default();
        for (xi, s) in [(1e-6, 0.2), (7e-4, 0.2), (3e-3, 0.15)] {
            let h = 1e-5 * xi;
            let de = (law.energy(xi + h, s) - law.energy(xi - h, s)) / (2.0 * h);
            let f = law.elastic_force(xi, s);
            assert!((de / f - 1.0).abs() < 1e-7, "xi {xi}: {de} vs {f}");
            let k = law.tangent_stiffness(f, s);
            let dk = (law.elastic_force(xi + h, s) - law.elastic_force(xi - h, s)) / (2.0 * h);
            assert!((dk / k - 1.0).abs() < 1e-7, "xi {xi}: {dk} vs {k}");
        }
    }

    #[test]
    fn secant_stiffness_changes_only_logarithmically() {
        let law = HertzDisk::default();
        let k = |f: f64| f / law.overlap(f, 0.2);
        let (a, b, c) = (k(100.0), k(5600.0), k(1e5));
        // Eq. 8: F / xi = Y_r / (2/3 + ln(4 S Y_r / F)).
        assert!((b - 7e7 / (2.0 / 3.0 + (0.8 * 7e7 / 5600.0f64).ln())).abs() < 1e-6 * b);
        assert!(a < b && b < c && c / a < 2.1, "{a} {b} {c}");
        assert!(
            (a / 5.04e6 - 1.0).abs() < 0.01 && (c / 1.0e7 - 1.0).abs() < 0.01,
            "{a} {c}"
        );
    }

    #[test]
    fn elastic_contact_time_quadrature_is_converged() {
        let law = HertzDisk::elastic(7e7);
        let m = 0.5 * 2.5 * std::f64::consts::PI * 0.01;
        let t = law.contact_time(m, 0.2, 10.0);
        // Close to the linear law with the secant stiffness at the peak (the Eq. 8 force is
        // softer at small overlap, so the contact lasts a little longer).
        let f = law.max_force(m, 0.2, 10.0);
        let k_sec = f / law.overlap(f, 0.2);
        let t_lin = std::f64::consts::PI * (m / k_sec).sqrt();
        println!("t_c {t:e}, linear with the peak secant stiffness {t_lin:e}");
        assert!(t > t_lin && t < 1.2 * t_lin, "{t} {t_lin}");
        // Energy at the peak equals the kinetic energy.
        let xi = law.max_overlap(m, 0.2, 10.0);
        assert!((law.energy(xi, 0.2) / (0.5 * m * 100.0) - 1.0).abs() < 1e-12);
        // The quadrature is converged (against 16x finer: measured -3.2e-9).
        let fine = law.contact_time_with(m, 0.2, 10.0, 64_000);
        println!("quadrature: 4000 vs 64000 points {:e}", t / fine - 1.0);
        assert!((t / fine - 1.0).abs() < 1e-8);
        let ts = <HertzDisk as ContactLaw<D2>>::timescale(&law.with_reference(0.2, 10.0), m);
        assert!((ts.contact_time / t - 1.0).abs() < 1e-15);
    }

    #[test]
    fn walls_use_the_mirror_disk_and_nothing_is_nan() {
        assert_eq!(HertzDisk::radius_sum(0.1, f64::INFINITY), 0.2);
        let law = HertzDisk::default();
        assert_eq!(law.elastic_force(0.0, 0.2), 0.0);
        assert_eq!(law.elastic_force(-1e-3, 0.2), 0.0);
        // Beyond the invertible branch: the force at its end, finite.
        let f = law.elastic_force(10.0, 0.2);
        assert!(f.is_finite() && f > 0.0);
        assert!(law.energy(1e-300, 0.2).is_finite());
    }

    #[test]
    fn validate_names_the_bad_parameter() {
        let bad = |law: HertzDisk| match <HertzDisk as ContactLaw<D2>>::validate(&law) {
            Err(ConfigError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let d = HertzDisk::default();
        assert!(<HertzDisk as ContactLaw<D2>>::validate(&d).is_ok());
        assert_eq!(
            bad(HertzDisk {
                line_modulus: -1.0,
                ..d
            }),
            "line_modulus"
        );
        assert_eq!(
            bad(HertzDisk {
                gamma_n: f64::NAN,
                ..d
            }),
            "gamma_n"
        );
        assert_eq!(bad(HertzDisk { gamma_t: -1.0, ..d }), "gamma_t");
        assert_eq!(bad(HertzDisk { mu: -0.1, ..d }), "mu");
        assert_eq!(
            bad(HertzDisk {
                reference_radius_sum: 0.0,
                ..d
            }),
            "reference_radius_sum"
        );
        assert_eq!(
            bad(HertzDisk {
                reference_speed: f64::INFINITY,
                ..d
            }),
            "reference_speed"
        );
    }
}
