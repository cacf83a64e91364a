//! Fragment size/mass distribution over time (Fig. 5) and the fracture rate (Fig. 6).

use crate::dim::Dim;
use crate::error::ConfigError;
use crate::frame::Frame;

/// Bin edges (increasing), linear or logarithmic.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bins {
    edges: Vec<f64>,
    log: bool,
}

impl Bins {
    /// `n` bins of equal width on `[lo, hi)`.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] unless `lo < hi` are finite and `n >= 1`.
    pub fn linear(lo: f64, hi: f64, n: usize) -> Result<Self, ConfigError> {
        check(lo, hi, n, false)?;
        let w = (hi - lo) / n as f64;
        let mut edges: Vec<f64> = (0..=n).map(|k| lo + w * k as f64).collect();
        edges[n] = hi;
        Ok(Self { edges, log: false })
    }

    /// `n` bins of equal width in `ln x` on `[lo, hi)`: suited to masses spanning decades
    /// (from the sieve mass to the raw-grain mass in Fig. 5).
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] unless `0 < lo < hi` are finite and `n >= 1`.
    pub fn log(lo: f64, hi: f64, n: usize) -> Result<Self, ConfigError> {
        check(lo, hi, n, true)?;
        let ratio = hi / lo;
        let mut edges: Vec<f64> = (0..=n)
            .map(|k| lo * ratio.powf(k as f64 / n as f64))
            .collect();
        edges[0] = lo;
        edges[n] = hi;
        Ok(Self { edges, log: true })
    }

    /// Number of bins.
    #[must_use]
    pub fn len(&self) -> usize {
        self.edges.len() - 1
    }

    /// `false` (there is at least one bin).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// `true` for logarithmic bins ([`Self::log`]).
    #[must_use]
    pub fn is_log(&self) -> bool {
        self.log
    }

    /// The `len() + 1` edges.
    #[must_use]
    pub fn edges(&self) -> &[f64] {
        &self.edges
    }

    /// Bin centres (geometric means for logarithmic bins).
    #[must_use]
    pub fn centres(&self) -> Vec<f64> {
        self.edges
            .windows(2)
            .map(|w| {
                if self.log {
                    (w[0] * w[1]).sqrt()
                } else {
                    0.5 * (w[0] + w[1])
                }
            })
            .collect()
    }

    /// Index of the bin holding `x` (`[edge_k, edge_k+1)`), `None` outside.
    #[must_use]
    pub fn bin_of(&self, x: f64) -> Option<usize> {
        let n = self.len();
        if !(x >= self.edges[0] && x < self.edges[n]) {
            return None;
        }
        // partition_point: first edge > x, minus one.
        Some(
            self.edges
                .partition_point(|e| *e <= x)
                .saturating_sub(1)
                .min(n - 1),
        )
    }
}

fn check(lo: f64, hi: f64, n: usize, log: bool) -> Result<(), ConfigError> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) || (log && lo <= 0.0) {
        return Err(ConfigError::InvalidParameter {
            name: "bins upper edge",
            value: hi,
            expected: if log {
                "finite edges with 0 < lo < hi"
            } else {
                "finite edges with lo < hi"
            },
        });
    }
    if n == 0 {
        return Err(ConfigError::InvalidParameter {
            name: "bins count",
            value: 0.0,
            expected: "at least one bin",
        });
    }
    Ok(())
}

/// What a fragment distribution bins particles by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SizeMeasure {
    /// Particle mass (mass units), as in Fig. 5.
    #[default]
    Mass,
    /// Particle radius (length).
    Radius,
}

/// The differential fragment distribution sampled over time (Fig. 5): for every sampled
/// frame, the mass fraction of the free (non-driven) particles whose size falls in each
/// bin. Masses below the first or above the last edge are booked as `under` / `over`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FragmentDistribution {
    bins: Bins,
    measure: SizeMeasure,
    times: Vec<f64>,
    rows: Vec<Vec<f64>>,
    under_over: Vec<[f64; 2]>,
    counts: Vec<Vec<u32>>,
}

impl FragmentDistribution {
    /// An empty distribution over `bins` of `measure`.
    #[must_use]
    pub fn new(bins: Bins, measure: SizeMeasure) -> Self {
        Self {
            bins,
            measure,
            times: Vec::new(),
            rows: Vec::new(),
            under_over: Vec::new(),
            counts: Vec::new(),
        }
    }

    /// The bins.
    #[must_use]
    pub fn bins(&self) -> &Bins {
        &self.bins
    }

    /// What the bins measure.
    #[must_use]
    pub fn measure(&self) -> SizeMeasure {
        self.measure
    }

    /// Samples one frame (its time is [`Frame::time`]).
    pub fn sample<D: Dim>(&mut self, frame: &Frame<D>) {
        let n = self.bins.len();
        let mut row = vec![0.0; n];
        let mut counts = vec![0u32; n];
        let mut uo = [0.0; 2];
        let mut total = 0.0;
        for (i, &m) in frame.masses.iter().enumerate() {
            if frame.flags.get(i).is_some_and(|f| f.is_driven()) {
                continue;
            }
            total += m;
            let x = match self.measure {
                SizeMeasure::Mass => m,
                SizeMeasure::Radius => frame.radii.get(i).copied().unwrap_or(0.0),
            };
            match self.bins.bin_of(x) {
                Some(k) => {
                    row[k] += m;
                    counts[k] += 1;
                }
                None if x < self.bins.edges()[0] => uo[0] += m,
                None => uo[1] += m,
            }
        }
        if total > 0.0 {
            row.iter_mut().for_each(|v| *v /= total);
            uo.iter_mut().for_each(|v| *v /= total);
        }
        self.times.push(frame.time);
        self.rows.push(row);
        self.counts.push(counts);
        self.under_over.push(uo);
    }

    /// Sample times.
    #[must_use]
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Mass fractions per bin, one row per sample.
    #[must_use]
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// Particle counts per bin, one row per sample.
    #[must_use]
    pub fn counts(&self) -> &[Vec<u32>] {
        &self.counts
    }

    /// Mass fractions below the first and above the last edge, one pair per sample.
    #[must_use]
    pub fn under_over(&self) -> &[[f64; 2]] {
        &self.under_over
    }

    /// Mean mass fraction per bin over all samples (the solid lines of Fig. 5).
    #[must_use]
    pub fn mean(&self) -> Vec<f64> {
        let mut m = vec![0.0; self.bins.len()];
        for r in &self.rows {
            for (a, b) in m.iter_mut().zip(r) {
                *a += b;
            }
        }
        let n = self.rows.len().max(1) as f64;
        m.iter_mut().for_each(|v| *v /= n);
        m
    }
}

/// A rate with its Poisson standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateEstimate {
    /// Events per unit time (1 / time).
    pub rate: f64,
    /// Standard error `sqrt(events) / duration` (Poisson counting).
    pub std_err: f64,
    /// Events counted.
    pub events: u64,
    /// Length of the window (time).
    pub duration: f64,
}

impl RateEstimate {
    /// The rate normalised by `amount` (for example per grain, or per gram in the mill).
    #[must_use]
    pub fn per(self, amount: f64) -> Self {
        Self {
            rate: self.rate / amount,
            std_err: self.std_err / amount,
            ..self
        }
    }
}

/// A log of fracture event times, for the comminution (fracture) rate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FractureLog {
    times: Vec<f64>,
    sorted: bool,
}

impl FractureLog {
    /// An empty log.
    #[must_use]
    pub fn new() -> Self {
        Self {
            times: Vec::new(),
            sorted: true,
        }
    }

    /// Records `count` events at time `t`.
    pub fn record(&mut self, t: f64, count: usize) {
        if self.times.last().is_some_and(|&l| t < l) {
            self.sorted = false;
        }
        self.times.extend(std::iter::repeat(t).take(count));
    }

    /// Number of events recorded.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// `true` without events.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Event times in increasing order.
    pub fn times(&mut self) -> &[f64] {
        if !self.sorted {
            self.times.sort_by(f64::total_cmp);
            self.sorted = true;
        }
        &self.times
    }

    /// Events per unit time in `[t0, t1)`.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] unless `t0 < t1`, both finite.
    pub fn rate(&mut self, t0: f64, t1: f64) -> Result<RateEstimate, ConfigError> {
        if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
            return Err(ConfigError::InvalidParameter {
                name: "rate window end",
                value: t1,
                expected: "finite times with t1 > t0",
            });
        }
        let t = self.times();
        let lo = t.partition_point(|&x| x < t0);
        let hi = t.partition_point(|&x| x < t1);
        let events = (hi - lo) as u64;
        let d = t1 - t0;
        Ok(RateEstimate {
            rate: events as f64 / d,
            std_err: (events as f64).sqrt() / d,
            events,
            duration: d,
        })
    }

    /// Rates in consecutive windows of length `window` from `t0` up to `t1` (the last,
    /// partial window is dropped), as `(window centre, estimate)`.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] for a non-positive window or `t1 <= t0`.
    pub fn series(
        &mut self,
        t0: f64,
        t1: f64,
        window: f64,
    ) -> Result<Vec<(f64, RateEstimate)>, ConfigError> {
        crate::error::positive("rate window", window)?;
        let n = ((t1 - t0) / window).floor();
        if n.is_nan() || n < 1.0 {
            return Err(ConfigError::InvalidParameter {
                name: "rate window",
                value: window,
                expected: "a window no longer than t1 - t0",
            });
        }
        (0..n as usize)
            .map(|k| {
                let a = t0 + window * k as f64;
                self.rate(a, a + window).map(|r| (a + 0.5 * window, r))
            })
            .collect()
    }
}

/// Divides every value by the largest one (Fig. 6 normalises the comminution rate to its
/// maximum). Returns the input unchanged when the maximum is not positive.
#[must_use]
pub fn normalise_to_max(values: &[f64]) -> Vec<f64> {
    let m = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if m > 0.0 {
        values.iter().map(|v| v / m).collect()
    } else {
        values.to_vec()
    }
}
