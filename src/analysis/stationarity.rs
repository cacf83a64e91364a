//! When has a transient died out? A test on a run's own series of block means.
//!
//! The paper measures "after transients had died out" without saying how it decided. A run
//! of the mill produces series (fracture count, particle count, drawn power) sampled in
//! consecutive blocks of equal length. [`StationarityTest`] compares the means of the last
//! two windows of `w` blocks each: a series is stationary when the later window's mean
//! differs from the earlier one's by less than `z` standard errors of the difference, or by
//! less than a relative tolerance of the mean (a floor for series whose block noise is tiny,
//! such as a particle count that changes by one grain at a time). A run is stationary when
//! every series is.
//!
//! A window comparison alone misses a steady climb whose early blocks are noisy (the
//! spread of the windows then hides the difference), so a series must also show no
//! significant linear trend over the last `2 w` blocks: the least-squares slope must lie
//! within `z` of its standard errors, or change the series by less than the relative
//! tolerance over the `2 w` blocks.
//!
//! The standard errors treat the block means as independent, which holds when a block is
//! longer than the series' correlation time (for the mill, a block of 0.1 s holds a few
//! lifter passages). A slow drift over both windows, `d` per block, shifts the later mean by
//! `w d`, so the test catches a drift of `z sqrt(2 / w) s / w` per block for block noise `s`.
//!
//! ```
//! use grist::analysis::stationarity::StationarityTest;
//! let test = StationarityTest::new(5, 2.0, 0.02)?;
//! let rising: Vec<f64> = (0..10).map(|k| 100.0 + 10.0 * k as f64).collect();
//! assert!(!test.series(&rising).unwrap().stationary);
//! let flat = [100.0, 102.0, 98.0, 101.0, 99.0, 100.0, 101.0, 99.0, 102.0, 98.0];
//! assert!(test.series(&flat).unwrap().stationary);
//! # Ok::<(), grist::ConfigError>(())
//! ```

use crate::error::{positive, ConfigError};

/// The two-window test. See the [module docs](self).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StationarityTest {
    window: usize,
    z: f64,
    rel_tol: f64,
}

/// The verdict on one series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesVerdict {
    /// Mean of the earlier window.
    pub earlier: f64,
    /// Mean of the later window.
    pub later: f64,
    /// `|later - earlier|` over the standard error of the difference (infinite when the
    /// windows differ and both are noiseless).
    pub z: f64,
    /// `|later - earlier| / max(|earlier|, |later|)` (0 when both are 0).
    pub relative: f64,
    /// Least-squares slope over the `2 w` blocks in its standard errors (infinite for an
    /// exact non-zero trend, 0 for none).
    pub trend_z: f64,
    /// The fitted change over the `2 w` blocks relative to the mean magnitude.
    pub trend_relative: f64,
    /// Whether the series passed.
    pub stationary: bool,
}

impl StationarityTest {
    /// A test over the last `2 window` blocks, passing below `z` standard errors or below
    /// `rel_tol` relative change.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] for a window below 2 blocks, a non-positive `z` or
    /// a negative or non-finite `rel_tol`.
    pub fn new(window: usize, z: f64, rel_tol: f64) -> Result<Self, ConfigError> {
        if window < 2 {
            return Err(ConfigError::InvalidParameter {
                name: "stationarity window",
                value: window as f64,
                expected: "at least 2 blocks",
            });
        }
        positive("stationarity z", z)?;
        if !(rel_tol.is_finite() && rel_tol >= 0.0) {
            return Err(ConfigError::InvalidParameter {
                name: "stationarity rel_tol",
                value: rel_tol,
                expected: "a finite value >= 0",
            });
        }
        Ok(Self { window, z, rel_tol })
    }

    /// Window length in blocks.
    #[must_use]
    pub fn window(&self) -> usize {
        self.window
    }

    /// Tests the last `2 window` block means of `blocks`; `None` while there are fewer.
    #[must_use]
    pub fn series(&self, blocks: &[f64]) -> Option<SeriesVerdict> {
        let w = self.window;
        if blocks.len() < 2 * w {
            return None;
        }
        let tail = &blocks[blocks.len() - 2 * w..];
        let (m1, v1) = mean_var(&tail[..w]);
        let (m2, v2) = mean_var(&tail[w..]);
        let diff = (m2 - m1).abs();
        let se = ((v1 + v2) / w as f64).sqrt();
        let z = if diff == 0.0 { 0.0 } else { diff / se };
        let scale = m1.abs().max(m2.abs());
        let relative = if scale > 0.0 { diff / scale } else { 0.0 };
        let finite = m1.is_finite() && m2.is_finite();
        let (trend_z, trend_relative) = trend(tail);
        let windows = z <= self.z || relative <= self.rel_tol;
        let sloped = trend_z <= self.z || trend_relative <= self.rel_tol;
        Some(SeriesVerdict {
            earlier: m1,
            later: m2,
            z,
            relative,
            trend_z,
            trend_relative,
            stationary: finite && windows && sloped,
        })
    }

    /// Tests every series (each a slice of block means of equal length); `None` while they
    /// are too short, else the verdicts in order. The run is stationary when all pass.
    #[must_use]
    pub fn all(&self, series: &[&[f64]]) -> Option<Vec<SeriesVerdict>> {
        series.iter().map(|s| self.series(s)).collect()
    }
}

/// Least-squares slope of `y` against its index: `(|slope| / se, |slope| (n - 1) / mean|y|)`.
fn trend(y: &[f64]) -> (f64, f64) {
    let n = y.len() as f64;
    let mx = (n - 1.0) / 2.0;
    let my = y.iter().sum::<f64>() / n;
    let sxx: f64 = (0..y.len()).map(|k| (k as f64 - mx).powi(2)).sum();
    let sxy: f64 = y
        .iter()
        .enumerate()
        .map(|(k, v)| (k as f64 - mx) * (v - my))
        .sum();
    let slope = sxy / sxx;
    let rss: f64 = y
        .iter()
        .enumerate()
        .map(|(k, v)| (v - my - slope * (k as f64 - mx)).powi(2))
        .sum();
    let se = (rss / (n - 2.0) / sxx).sqrt();
    let z = if slope == 0.0 { 0.0 } else { slope.abs() / se };
    let scale = y.iter().map(|v| v.abs()).sum::<f64>() / n;
    let rel = if scale > 0.0 {
        slope.abs() * (n - 1.0) / scale
    } else {
        0.0
    };
    (z, rel)
}

fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
    (m, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn noise(n: usize, mean: f64, sd: f64, trend: f64, seed: u64) -> Vec<f64> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        (0..n)
            .map(|k| {
                // Sum of 12 uniforms: near-Gaussian with unit variance.
                let g: f64 = (0..12).map(|_| rng.random::<f64>()).sum::<f64>() - 6.0;
                mean + sd * g + trend * k as f64
            })
            .collect()
    }

    #[test]
    fn stationary_noise_passes_at_the_nominal_rate() {
        // Each of the two criteria alone passes about 92 % of stationary Gaussian series at
        // z = 2 (t-distributions with 8 degrees of freedom); together, correlated, about
        // 85 %. 400 seeds give a binomial spread of 1.8 %: the band is +-3 spreads. A test
        // that ignored the noise (z -> 0) or never rejected would fall outside.
        let test = StationarityTest::new(5, 2.0, 0.0).unwrap();
        let passed = (0..400)
            .filter(|&s| {
                test.series(&noise(10, 50.0, 3.0, 0.0, s))
                    .unwrap()
                    .stationary
            })
            .count();
        assert!((318..=362).contains(&passed), "{passed} of 400 passed");
    }

    #[test]
    fn a_drift_of_a_few_standard_errors_fails() {
        // Drift 1 per block with noise 1: the later mean is 5 above; the windows' spread holds
        // the drift too (variance 2.5 + 1), so z is about 4.2.
        let test = StationarityTest::new(5, 2.0, 0.0).unwrap();
        let failed = (0..200)
            .filter(|&s| {
                !test
                    .series(&noise(10, 50.0, 1.0, 1.0, s))
                    .unwrap()
                    .stationary
            })
            .count();
        assert!(failed >= 195, "{failed} of 200 drifting series caught");
    }

    #[test]
    fn a_noisy_climb_fails_on_its_trend() {
        // The mill's drawn power during the speed ramp (erg/s, blocks of 0.05 s): the
        // window means differ by only 1.7 of their standard errors, the trend by 4.8.
        let test = StationarityTest::new(3, 2.0, 0.02).unwrap();
        let power = [
            342_571.0,
            1_278_985.0,
            588_112.0,
            952_057.0,
            1_396_992.0,
            1_842_903.0,
        ];
        let v = test.series(&power).unwrap();
        assert!(v.z < 2.0, "{v:?}");
        assert!(v.trend_z > 2.0 && !v.stationary, "{v:?}");
    }

    #[test]
    fn relative_floor_passes_noiseless_small_changes_only() {
        let test = StationarityTest::new(2, 2.0, 0.02).unwrap();
        // One grain more in 1000 with no block noise: infinite z, 0.1 % change.
        let v = test.series(&[1000.0, 1000.0, 1001.0, 1001.0]).unwrap();
        assert!(v.z.is_infinite() && v.stationary);
        // 5 % more: fails.
        let v = test.series(&[1000.0, 1000.0, 1050.0, 1050.0]).unwrap();
        assert!(!v.stationary);
        assert!((v.relative - 50.0 / 1050.0).abs() < 1e-15);
    }

    #[test]
    fn only_the_last_two_windows_count() {
        let test = StationarityTest::new(3, 2.0, 0.0).unwrap();
        let mut s = vec![0.0, 500.0, 1000.0];
        s.extend(noise(6, 10.0, 1.0, 0.0, 7));
        assert!(test.series(&s).unwrap().stationary);
        assert!(test.series(&s[..5]).is_none());
        assert!(test.all(&[&s, &s[..4]]).is_none());
    }

    #[test]
    fn nan_never_passes_and_bad_settings_are_named() {
        let test = StationarityTest::new(2, 2.0, 1.0).unwrap();
        assert!(!test.series(&[1.0, f64::NAN, 1.0, 1.0]).unwrap().stationary);
        for (w, z, tol, name) in [
            (1, 2.0, 0.0, "stationarity window"),
            (3, 0.0, 0.0, "stationarity z"),
            (3, 2.0, -1.0, "stationarity rel_tol"),
            (3, 2.0, f64::NAN, "stationarity rel_tol"),
        ] {
            match StationarityTest::new(w, z, tol) {
                Err(ConfigError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{other:?}"),
            }
        }
    }
}
