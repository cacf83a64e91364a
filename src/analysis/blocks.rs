//! Standard error of a time average from non-overlapping block means (Flyvbjerg & Petersen
//! 1989): the series is cut into consecutive blocks of `len` samples, each block's weighted
//! mean is one sample of a [`Running`] mean, and the standard error of the average is
//! `s_B / sqrt(n_B)` with `s_B` the standard deviation of the `n_B` block means. For blocks
//! much longer than the series' correlation time the block means are independent and the
//! error is right; shorter blocks underestimate it (for uncorrelated samples any length is
//! right). A trailing incomplete block is left out.
//!
//! ```
//! use grist::analysis::BlockAverage;
//! // Blocks of 2 samples with means 1, 2, 3: standard error sd(1, 2, 3) / sqrt(3).
//! let mut b = BlockAverage::new(2);
//! for x in [0.5, 1.5, 2.0, 2.0, 2.0, 4.0] {
//!     b.push(x, 1.0);
//! }
//! let e = b.estimate().unwrap();
//! assert_eq!((e.blocks, e.mean), (3, 2.0));
//! assert!((e.std_error - (1.0f64 / 3.0).sqrt()).abs() < 1e-15);
//! ```

use super::stats::Running;

/// The block estimate of a mean: [`BlockAverage::estimate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockEstimate {
    /// Mean of the block means (the weighted mean of the complete blocks' samples when all
    /// blocks carry the same weight).
    pub mean: f64,
    /// Standard error of [`Self::mean`]: the block means' standard deviation over
    /// `sqrt(blocks)`.
    pub std_error: f64,
    /// Number of complete blocks.
    pub blocks: u64,
}

/// Non-overlapping block means of a weighted series (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockAverage {
    len: u64,
    in_block: u64,
    sum: f64,
    weight: f64,
    means: Running,
}

impl BlockAverage {
    /// Blocks of `len` samples (at least 1).
    #[must_use]
    pub fn new(len: u64) -> Self {
        Self {
            len: len.max(1),
            in_block: 0,
            sum: 0.0,
            weight: 0.0,
            means: Running::default(),
        }
    }
    /// Samples per block.
    #[must_use]
    pub fn block_len(&self) -> u64 {
        self.len
    }
    /// Adds sample `x` with weight `w` (say the time interval it stands for; 1 for plain
    /// samples). A block whose weights sum to 0 is skipped.
    pub fn push(&mut self, x: f64, w: f64) {
        self.sum += x * w;
        self.weight += w;
        self.in_block += 1;
        if self.in_block == self.len {
            if self.weight > 0.0 {
                self.means.add(self.sum / self.weight);
            }
            (self.in_block, self.sum, self.weight) = (0, 0.0, 0.0);
        }
    }
    /// Mean and standard error from the complete blocks; `None` with fewer than two.
    #[must_use]
    pub fn estimate(&self) -> Option<BlockEstimate> {
        (self.means.count() >= 2).then(|| BlockEstimate {
            mean: self.means.mean(),
            std_error: self.means.std_err(),
            blocks: self.means.count(),
        })
    }
    /// Forgets all samples (the block length is kept).
    pub fn clear(&mut self) {
        *self = Self::new(self.len);
    }
}
