//! Fragment sizes: the [`Fragmenter`] trait and the truncated Rosin-Rammler law (Eq. 16-18).

use crate::dim::Dim;
use crate::error::{positive, ConfigError};
use rand::Rng;

/// Chooses the size of the first fragment of a breaking grain; the second follows from
/// conserving area (2D) or volume (3D), see [`second_radius`].
pub trait Fragmenter: Clone + Send + Sync + std::fmt::Debug {
    /// Draws the ratio `x = R_1 / R` of the first fragment's radius to the parent's, in
    /// `(0, 1)`.
    fn sample_ratio<G: Rng + ?Sized>(&self, rng: &mut G) -> f64;

    /// Cumulative distribution `Q(x)` of the ratio drawn by [`Self::sample_ratio`].
    fn cdf(&self, x: f64) -> f64;

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] naming the bad parameter.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

/// The truncated Rosin-Rammler law (Eq. 17-18): the first fragment's ratio `x = R_1 / R`
/// has the distribution
/// `Q(x) = (1 - exp(-(x / kappa)^beta)) / (1 - exp(-(cap / kappa)^beta))` on `[0, cap]`,
/// with `kappa = k / R`. The paper uses `k = R` (`kappa = 1`), `beta = 1` and `cap = 3/4`
/// (Eq. 18). Sampled by inverting `Q`:
/// `x = kappa (-ln(1 - u (1 - exp(-(cap / kappa)^beta))))^(1 / beta)`, `u` uniform in [0, 1).
///
/// # Examples
/// ```
/// use grist::breakage::{Fragmenter, RosinRammler};
/// let rr = RosinRammler::paper();
/// assert!((rr.cdf(0.75) - 1.0).abs() < 1e-15);
/// let q = (1.0 - (-0.5f64).exp()) / (1.0 - (-0.75f64).exp());
/// assert!((rr.cdf(0.5) - q).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RosinRammler {
    /// Exponent `beta` (> 0; paper: 1).
    pub beta: f64,
    /// Size parameter relative to the parent's radius, `kappa = k / R` (> 0; paper: 1).
    pub k_ratio: f64,
    /// Largest first fragment relative to the parent, in (0, 1) (paper: 3/4).
    pub cap: f64,
}

impl RosinRammler {
    /// The paper's law (Eq. 18): `beta = 1`, `k = R`, cap `3/4`.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            beta: 1.0,
            k_ratio: 1.0,
            cap: 0.75,
        }
    }

    /// A truncated Rosin-Rammler law with explicit parameters.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] named `rosin-rammler beta`, `rosin-rammler k`
    /// (not finite and > 0) or `rosin-rammler cap` (outside the open interval (0, 1)).
    pub fn new(beta: f64, k_ratio: f64, cap: f64) -> Result<Self, ConfigError> {
        let rr = Self { beta, k_ratio, cap };
        rr.check()?;
        Ok(rr)
    }

    fn check(&self) -> Result<(), ConfigError> {
        positive("rosin-rammler beta", self.beta)?;
        positive("rosin-rammler k", self.k_ratio)?;
        if !(self.cap > 0.0 && self.cap < 1.0) {
            return Err(ConfigError::InvalidParameter {
                name: "rosin-rammler cap",
                value: self.cap,
                expected: "a value in the open interval (0, 1)",
            });
        }
        Ok(())
    }

    /// Normalisation `1 - exp(-(cap / kappa)^beta)`.
    fn norm(&self) -> f64 {
        -(-(self.cap / self.k_ratio).powf(self.beta)).exp_m1()
    }

    /// Inverse of [`Fragmenter::cdf`]: the ratio with `Q(x) = u`, `u` in [0, 1].
    #[must_use]
    pub fn quantile(&self, u: f64) -> f64 {
        let s = -(-u * self.norm()).ln_1p();
        (self.k_ratio * s.powf(1.0 / self.beta)).min(self.cap)
    }
}

impl Default for RosinRammler {
    /// [`RosinRammler::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

impl Fragmenter for RosinRammler {
    fn sample_ratio<G: Rng + ?Sized>(&self, rng: &mut G) -> f64 {
        // u in (0, 1): avoid the degenerate zero-size fragment.
        let mut u: f64 = rng.random();
        while u == 0.0 {
            u = rng.random();
        }
        self.quantile(u)
    }

    fn cdf(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return 0.0;
        }
        if x >= self.cap {
            return 1.0;
        }
        -(-(x / self.k_ratio).powf(self.beta)).exp_m1() / self.norm()
    }

    fn validate(&self) -> Result<(), ConfigError> {
        self.check()
    }
}

/// Radius of the second fragment conserving the parent's area (2D: `sqrt(R^2 - R_1^2)`) or
/// volume (3D: `cbrt(R^3 - R_1^3)`).
#[must_use]
pub fn second_radius<D: Dim>(radius: f64, first: f64) -> f64 {
    if D::N == 2 {
        ((radius - first) * (radius + first)).sqrt()
    } else {
        (radius.powi(3) - first.powi(3)).cbrt()
    }
}

/// Fraction of the parent's mass carried by a fragment of radius ratio `x` (`x^2` in 2D,
/// `x^3` in 3D).
#[must_use]
pub fn mass_fraction<D: Dim>(x: f64) -> f64 {
    if D::N == 2 {
        x * x
    } else {
        x * x * x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::{D2, D3};
    use rand::SeedableRng;

    #[test]
    fn quantile_inverts_cdf() {
        let rr = RosinRammler::new(1.7, 0.6, 0.8).unwrap();
        for k in 1..100 {
            let u = f64::from(k) / 100.0;
            assert!((rr.cdf(rr.quantile(u)) - u).abs() < 1e-12);
        }
        assert!((rr.quantile(1.0) - 0.8).abs() < 1e-12);
        assert_eq!(rr.quantile(0.0), 0.0);
    }

    #[test]
    fn samples_stay_in_range() {
        let rr = RosinRammler::paper();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        for _ in 0..10_000 {
            let x = rr.sample_ratio(&mut rng);
            assert!(x > 0.0 && x <= 0.75);
        }
    }

    #[test]
    fn conservation_of_area_and_volume() {
        let (r, r1) = (0.1, 0.06);
        let r2 = second_radius::<D2>(r, r1);
        assert!((r1 * r1 + r2 * r2 - r * r).abs() < 1e-17);
        let r2 = second_radius::<D3>(r, r1);
        assert!((r1.powi(3) + r2.powi(3) - r.powi(3)).abs() < 1e-18);
    }

    #[test]
    fn bad_parameters_are_named() {
        let cases = [
            (0.0, 1.0, 0.75, "rosin-rammler beta"),
            (1.0, -1.0, 0.75, "rosin-rammler k"),
            (1.0, 1.0, 0.0, "rosin-rammler cap"),
            (1.0, 1.0, 1.0, "rosin-rammler cap"),
            (1.0, 1.0, f64::NAN, "rosin-rammler cap"),
        ];
        for (b, k, cap, name) in cases {
            match RosinRammler::new(b, k, cap) {
                Err(ConfigError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("expected {name} error, got {other:?}"),
            }
        }
    }
}
