//! Chain statistics (Figs. 10, 11) and the order-statistics baselines (Eq. 22-33).
//!
//! The maximal pressure in a chain grows with the chain length `L` already by chance: the
//! largest of `L` samples of any distribution grows with `L`. The paper weighs the
//! measured `<P_max(L)>` against two baselines: for pressures uniform in `[0, P_m]`,
//! `<P_max(L)> = L/(L+1) P_m` (Eq. 25); for exponential pressures `rho(P) = a exp(-a P)`,
//! `<P_max(L)> = sum_{i=1..L} 1/(a i)` (Eq. 32), and, for the pressures above a threshold
//! `P_0` (all chain members are), `sum_{i=1..L} 1/(a i) + P_0` (Eq. 33), with `a` fitted
//! from the measured pressure distribution above the threshold ([`ExponentialFit`]).

use crate::dim::{Dim, VectorOps};
use crate::frame::Frame;

use super::chains::{ChainTopology, ForceChains};
use super::pressure::Pressures;

/// Mean of the largest of `l` samples uniform in `[0, p_m]`: `L/(L+1) P_m` (Eq. 25).
#[must_use]
pub fn uniform_max_baseline(l: usize, p_m: f64) -> f64 {
    let l = l as f64;
    l / (l + 1.0) * p_m
}

/// Mean of the largest of `l` samples of the exponential distribution `a exp(-a (P - P_0))`
/// on `P > P_0`: `sum_{i=1..L} 1/(a i) + P_0` (Eq. 32 for `P_0 = 0`, Eq. 33 otherwise).
/// `a` has units of inverse force.
#[must_use]
pub fn exponential_max_baseline(l: usize, a: f64, threshold: f64) -> f64 {
    (1..=l).map(|i| 1.0 / (a * i as f64)).sum::<f64>() + threshold
}

/// Standard deviation of the largest of `l` exponential samples of rate `a`:
/// `sqrt(sum_{i=1..L} 1/(a i)^2)` (the maximum is a sum of independent exponential
/// spacings of rates `a i`). Use it for error bars on the Eq. 32-33 baseline.
#[must_use]
pub fn exponential_max_std(l: usize, a: f64) -> f64 {
    (1..=l)
        .map(|i| {
            let s = 1.0 / (a * i as f64);
            s * s
        })
        .sum::<f64>()
        .sqrt()
}

/// Standard deviation of the largest of `l` samples uniform in `[0, p_m]`:
/// `P_m sqrt(L / ((L+1)^2 (L+2)))`.
#[must_use]
pub fn uniform_max_std(l: usize, p_m: f64) -> f64 {
    let l = l as f64;
    p_m * (l / ((l + 1.0) * (l + 1.0) * (l + 2.0))).sqrt()
}

/// Maximum-likelihood fit of the exponential tail `rho(P) = a exp(-a (P - P_0))` of the
/// pressures above the threshold `P_0` (Eq. 26 shifted to `P_0`, as used in Eq. 33).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExponentialFit {
    /// Fitted rate `a = n / sum (P - P_0)` (inverse force units).
    pub a: f64,
    /// Asymptotic standard error of `a`: `a / sqrt(n)`.
    pub std_err: f64,
    /// Number of samples above the threshold.
    pub samples: u64,
    /// The threshold `P_0` (force units).
    pub threshold: f64,
}

/// Accumulates pressures above a threshold for an [`ExponentialFit`], over any number of
/// frames, without storing them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExponentialFitter {
    threshold: f64,
    sum_excess: f64,
    samples: u64,
}

impl ExponentialFitter {
    /// A fitter for pressures above `threshold` (force units).
    #[must_use]
    pub fn new(threshold: f64) -> Self {
        Self {
            threshold,
            sum_excess: 0.0,
            samples: 0,
        }
    }
    /// Adds one value (ignored unless it exceeds the threshold).
    pub fn add(&mut self, p: f64) {
        if p > self.threshold && p.is_finite() {
            self.sum_excess += p - self.threshold;
            self.samples += 1;
        }
    }
    /// Adds the pressures of all free (non-driven) particles of a frame.
    pub fn add_frame<D: Dim>(&mut self, frame: &Frame<D>, pressures: &Pressures) {
        for (i, &p) in pressures.pressure.iter().enumerate() {
            if !frame.flags.get(i).is_some_and(|f| f.is_driven()) {
                self.add(p);
            }
        }
    }
    /// The fit, or `None` without samples (or when all sit exactly at the threshold).
    #[must_use]
    pub fn fit(&self) -> Option<ExponentialFit> {
        if self.samples == 0 || self.sum_excess <= 0.0 {
            return None;
        }
        let a = self.samples as f64 / self.sum_excess;
        Some(ExponentialFit {
            a,
            std_err: a / (self.samples as f64).sqrt(),
            samples: self.samples,
            threshold: self.threshold,
        })
    }
}

/// Running mean and variance (Welford), for error bars.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Running {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Running {
    /// Adds a sample.
    pub fn add(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }
    /// Number of samples.
    #[must_use]
    pub fn count(&self) -> u64 {
        self.n
    }
    /// Sample mean (0 without samples).
    #[must_use]
    pub fn mean(&self) -> f64 {
        self.mean
    }
    /// Unbiased sample variance (NaN, undefined, for fewer than two samples).
    #[must_use]
    pub fn variance(&self) -> f64 {
        if self.n < 2 {
            f64::NAN
        } else {
            self.m2 / (self.n - 1) as f64
        }
    }
    /// Standard error of the mean (NaN, undefined, for fewer than two samples).
    #[must_use]
    pub fn std_err(&self) -> f64 {
        if self.n < 2 {
            f64::NAN
        } else {
            (self.variance() / self.n as f64).sqrt()
        }
    }
}

/// Chain statistics over many frames (Fig. 10): how often a chain of length `L` occurs,
/// and the mean of the maximal pressure inside chains of length `L`.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ChainStatistics {
    /// `by_length[L]`: running statistics of `max_{i in chain} P_i` over chains of length
    /// `L` (force units); its count is the chain-length histogram.
    by_length: Vec<Running>,
    frames: u64,
}

impl ChainStatistics {
    /// Empty statistics.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the chains of one frame.
    pub fn add(&mut self, chains: &ForceChains, pressures: &Pressures) {
        self.frames += 1;
        for c in chains.iter() {
            let l = c.len();
            if self.by_length.len() <= l {
                self.by_length.resize(l + 1, Running::default());
            }
            let pmax = c
                .iter()
                .map(|&i| pressures.pressure[i])
                .fold(f64::NEG_INFINITY, f64::max);
            self.by_length[l].add(pmax);
        }
    }

    /// Number of frames added.
    #[must_use]
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Longest chain length seen (0 without chains).
    #[must_use]
    pub fn max_length(&self) -> usize {
        self.by_length
            .iter()
            .rposition(|r| r.count() > 0)
            .unwrap_or(0)
    }

    /// Chain-length histogram: `histogram()[L]` chains of length `L` in all frames.
    #[must_use]
    pub fn histogram(&self) -> Vec<u64> {
        self.by_length.iter().map(Running::count).collect()
    }

    /// Statistics of the maximal pressure in chains of length `l` (`None` if none seen).
    #[must_use]
    pub fn max_pressure(&self, l: usize) -> Option<&Running> {
        self.by_length.get(l).filter(|r| r.count() > 0)
    }

    /// Rows `(L, count, mean P_max, std error)` for every length seen, increasing `L`.
    #[must_use]
    pub fn rows(&self) -> Vec<(usize, u64, f64, f64)> {
        self.by_length
            .iter()
            .enumerate()
            .filter(|(_, r)| r.count() > 0)
            .map(|(l, r)| (l, r.count(), r.mean(), r.std_err()))
            .collect()
    }
}

/// Histogram of chain lengths of one frame: `result[L]` chains of `L` grains.
#[must_use]
pub fn chain_length_histogram(chains: &ForceChains) -> Vec<u64> {
    let mut h = Vec::new();
    for l in chains.lengths() {
        if h.len() <= l {
            h.resize(l + 1, 0);
        }
        h[l] += 1;
    }
    h
}

/// Mean maximal normal force vs position along chains of one length (Fig. 11).
///
/// The paper: "The top particle of a chain, corresponding to the maximal y-coordinate, was
/// defined as position 1." Heights are coordinates along `up`. For
/// [`ChainTopology::Linear`] chains the positions
/// follow the chain from its higher end (position 1) to its lower end (ties between the two
/// ends keep the listed order; a closed chain starts at its highest grain towards the higher
/// of its two neighbours). A [`ChainTopology::Network`]
/// has no order along it: its members are ranked by height, highest first (ties by index).
/// The quantity averaged at each position is the grain's maximal normal force
/// ([`Pressures::max_normal_force`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct ChainProfile<D: Dim> {
    length: usize,
    up: D::Vector,
    by_position: Vec<Running>,
    order: Vec<(f64, usize)>,
}

impl<D: Dim> ChainProfile<D> {
    /// A profile over chains of `length` grains, heights measured along `up` (need not be
    /// normalised; for gravity `g` use `-g`).
    #[must_use]
    pub fn new(length: usize, up: D::Vector) -> Self {
        Self {
            length,
            up,
            by_position: vec![Running::default(); length],
            order: Vec::with_capacity(length),
        }
    }

    /// The chain length this profile collects.
    #[must_use]
    pub fn length(&self) -> usize {
        self.length
    }

    /// Adds the chains of one frame that have exactly the profile's length.
    pub fn add(&mut self, frame: &Frame<D>, chains: &ForceChains, pressures: &Pressures) {
        let linear = chains.topology() == ChainTopology::Linear;
        for (c, members) in chains.iter().enumerate() {
            if members.len() != self.length {
                continue;
            }
            self.order.clear();
            self.order.extend(
                members
                    .iter()
                    .map(|&i| (frame.positions[i].dot(self.up), i)),
            );
            let n = self.order.len();
            if !linear {
                // Highest first; ties by index for determinism.
                self.order
                    .sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            } else if chains.is_closed(c) {
                let top = (0..n)
                    .min_by(|&a, &b| self.order[b].0.total_cmp(&self.order[a].0))
                    .unwrap_or(0);
                self.order.rotate_left(top);
                if n > 2 && self.order[n - 1].0 > self.order[1].0 {
                    self.order[1..].reverse();
                }
            } else if n > 1 && self.order[n - 1].0 > self.order[0].0 {
                self.order.reverse();
            }
            for (pos, &(_, i)) in self.order.iter().enumerate() {
                self.by_position[pos].add(pressures.max_normal_force[i]);
            }
        }
    }

    /// Number of chains added.
    #[must_use]
    pub fn chains(&self) -> u64 {
        self.by_position.first().map_or(0, Running::count)
    }

    /// Mean maximal force at positions 1..=L (index 0 is the top grain; force units).
    #[must_use]
    pub fn mean(&self) -> Vec<f64> {
        self.by_position.iter().map(Running::mean).collect()
    }

    /// Standard errors of [`Self::mean`].
    #[must_use]
    pub fn std_err(&self) -> Vec<f64> {
        self.by_position.iter().map(Running::std_err).collect()
    }

    /// [`Self::mean`] divided by its value at the top grain (top = 1), or `None` when the
    /// top mean is not positive.
    #[must_use]
    pub fn normalised_to_top(&self) -> Option<Vec<f64>> {
        let m = self.mean();
        let top = *m.first()?;
        (top > 0.0).then(|| m.iter().map(|x| x / top).collect())
    }
}
