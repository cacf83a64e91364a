//! Coarse-grained, time-averaged fields on a lab-frame grid (Figs. 7, 12, 13).
//!
//! The plane of the x and y components is cut into `nx` x `ny` square-or-rectangular cells
//! (3D frames are projected onto it). For every sampled frame each particle is mapped to
//! the cell that holds its centre and its value is added there; dividing by the number of
//! frames gives the time average of the per-cell sum, which is what the paper shows
//! ("the resulting instantaneous local pressure was added to its related cell").
//! Point events (fracture locations) are counted per cell and shown as the fraction of
//! all events (Fig. 7).

use crate::dim::{Dim, VectorOps};
use crate::error::ConfigError;
use crate::frame::Frame;

use super::chains::ForceChains;
use super::pressure::Pressures;

/// A rectangular lab-frame grid over the x-y plane. Cell `(ix, iy)` covers
/// `[x0 + ix dx, x0 + (ix+1) dx) x [y0 + iy dy, y0 + (iy+1) dy)`; its flat index is
/// `iy * nx + ix` (row 0 at the bottom).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Grid {
    /// Lower-left corner (length).
    pub origin: [f64; 2],
    /// Cell size along x and y (length).
    pub cell: [f64; 2],
    /// Number of cells along x.
    pub nx: usize,
    /// Number of cells along y.
    pub ny: usize,
}

/// The most cells a [`Grid`] may have (1e8).
pub const MAX_GRID_CELLS: usize = 100_000_000;

impl Grid {
    /// A grid from its lower-left corner `lo`, upper-right corner `hi` and cell counts.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] for non-finite corners, `hi <= lo`, an infinite
    /// extent `hi - lo` or zero counts; [`ConfigError::TooMany`] for more than
    /// [`MAX_GRID_CELLS`] cells.
    pub fn new(lo: [f64; 2], hi: [f64; 2], nx: usize, ny: usize) -> Result<Self, ConfigError> {
        for k in 0..2 {
            if !(lo[k].is_finite() && hi[k].is_finite() && hi[k] > lo[k]) {
                let (name, value) = if lo[k].is_finite() {
                    ("grid upper corner", hi[k])
                } else {
                    ("grid lower corner", lo[k])
                };
                return Err(ConfigError::InvalidParameter {
                    name,
                    value,
                    expected: "finite corners with hi > lo on both axes",
                });
            }
        }
        if nx == 0 || ny == 0 {
            return Err(ConfigError::InvalidParameter {
                name: "grid cells",
                value: nx.min(ny) as f64,
                expected: "at least one cell along each axis",
            });
        }
        // Bounded before anything is allocated (`nx * ny` overflowed for huge counts).
        let cells = nx as f64 * ny as f64;
        if cells > MAX_GRID_CELLS as f64 {
            return Err(ConfigError::TooMany {
                what: "grid cells",
                count: nx.saturating_mul(ny),
                limit: MAX_GRID_CELLS,
            });
        }
        for k in 0..2 {
            if !(hi[k] - lo[k]).is_finite() {
                return Err(ConfigError::InvalidParameter {
                    name: "grid extent",
                    value: hi[k] - lo[k],
                    expected: "corners whose difference is finite",
                });
            }
        }
        Ok(Self {
            origin: lo,
            cell: [(hi[0] - lo[0]) / nx as f64, (hi[1] - lo[1]) / ny as f64],
            nx,
            ny,
        })
    }

    /// A square grid of `n` x `n` cells covering the disk of `radius` about `centre` (a
    /// drum).
    ///
    /// # Errors
    /// As [`Grid::new`].
    pub fn around(centre: [f64; 2], radius: f64, n: usize) -> Result<Self, ConfigError> {
        Self::new(
            [centre[0] - radius, centre[1] - radius],
            [centre[0] + radius, centre[1] + radius],
            n,
            n,
        )
    }

    /// Number of cells.
    #[must_use]
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// `false` (a grid has at least one cell).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Upper-right corner.
    #[must_use]
    pub fn upper(&self) -> [f64; 2] {
        [
            self.origin[0] + self.cell[0] * self.nx as f64,
            self.origin[1] + self.cell[1] * self.ny as f64,
        ]
    }

    /// Flat index of the cell holding the point `(x, y)`, `None` outside the grid.
    #[must_use]
    pub fn cell_of(&self, x: f64, y: f64) -> Option<usize> {
        let fx = (x - self.origin[0]) / self.cell[0];
        let fy = (y - self.origin[1]) / self.cell[1];
        if !(fx >= 0.0 && fy >= 0.0) {
            return None;
        }
        let (ix, iy) = (fx as usize, fy as usize);
        (ix < self.nx && iy < self.ny).then_some(iy * self.nx + ix)
    }

    /// Flat index of the cell holding a position vector (its x and y components).
    #[must_use]
    pub fn cell_of_vector<V: VectorOps>(&self, p: V) -> Option<usize> {
        self.cell_of(p.component(0), p.component(1))
    }

    /// Centre of cell `k` (length).
    #[must_use]
    pub fn centre(&self, k: usize) -> [f64; 2] {
        let (ix, iy) = (k % self.nx, k / self.nx);
        [
            self.origin[0] + (ix as f64 + 0.5) * self.cell[0],
            self.origin[1] + (iy as f64 + 0.5) * self.cell[1],
        ]
    }
}

/// One accumulated field: per-cell sums over frames.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GridField {
    grid: Grid,
    sum: Vec<f64>,
    frames: u64,
    outside: f64,
}

impl GridField {
    /// An empty field on `grid`.
    #[must_use]
    pub fn new(grid: Grid) -> Self {
        Self {
            grid,
            sum: vec![0.0; grid.len()],
            frames: 0,
            outside: 0.0,
        }
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Adds `value` to the cell holding `(x, y)`; returns `false` (and books the value as
    /// outside) when the point is off the grid.
    pub fn add(&mut self, x: f64, y: f64, value: f64) -> bool {
        match self.grid.cell_of(x, y) {
            Some(k) => {
                self.sum[k] += value;
                true
            }
            None => {
                self.outside += value;
                false
            }
        }
    }

    /// Marks the end of one sampled frame (the divisor of [`Self::mean_per_frame`]).
    pub fn end_frame(&mut self) {
        self.frames += 1;
    }

    /// Number of frames ended.
    #[must_use]
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Raw per-cell sums (flat, see [`Grid`]).
    #[must_use]
    pub fn sums(&self) -> &[f64] {
        &self.sum
    }

    /// Total of the values that fell outside the grid.
    #[must_use]
    pub fn outside(&self) -> f64 {
        self.outside
    }

    /// Time average of the per-cell sum: `sum / frames` (all zeros before any frame).
    #[must_use]
    pub fn mean_per_frame(&self) -> Vec<f64> {
        let n = self.frames.max(1) as f64;
        self.sum.iter().map(|s| s / n).collect()
    }

    /// Per-cell share of the total (inside and outside the grid): for event counts, the
    /// fraction of all events in each cell (Fig. 7). All zeros when the total is 0.
    #[must_use]
    pub fn fraction(&self) -> Vec<f64> {
        let total: f64 = self.sum.iter().sum::<f64>() + self.outside;
        if total == 0.0 {
            return vec![0.0; self.sum.len()];
        }
        self.sum.iter().map(|s| s / total).collect()
    }

    /// Clears the sums and the frame count.
    pub fn reset(&mut self) {
        self.sum.iter_mut().for_each(|s| *s = 0.0);
        self.frames = 0;
        self.outside = 0.0;
    }
}

/// The paper's pressure fields accumulated together from frames: the time-averaged local
/// pressure per cell (Fig. 12), and the time-averaged number of grains with
/// `P_i > threshold`, split into chain members and the others (Fig. 13, bottom and top
/// row; 3000 g cm s^-2 in the paper). Driven particles are left out.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PressureFields {
    /// Sum of `P_i` over the grains of each cell (force units), per frame.
    pub pressure: GridField,
    /// Number of grains with `P_i > threshold` that belong to a force chain, per frame.
    pub above_in_chain: GridField,
    /// Number of grains with `P_i > threshold` outside every chain, per frame.
    pub above_free: GridField,
    /// Number of grains per cell, per frame (for a mean pressure per grain).
    pub grains: GridField,
    threshold: f64,
}

impl PressureFields {
    /// Empty fields on `grid` with the count threshold (force units).
    #[must_use]
    pub fn new(grid: Grid, threshold: f64) -> Self {
        Self {
            pressure: GridField::new(grid),
            above_in_chain: GridField::new(grid),
            above_free: GridField::new(grid),
            grains: GridField::new(grid),
            threshold,
        }
    }

    /// The count threshold.
    #[must_use]
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// Adds one frame. Without `chains` every grain above the threshold counts as free.
    pub fn accumulate<D: Dim>(
        &mut self,
        frame: &Frame<D>,
        pressures: &Pressures,
        chains: Option<&ForceChains>,
    ) {
        for (i, pos) in frame.positions.iter().enumerate() {
            if frame.flags.get(i).is_some_and(|f| f.is_driven()) {
                continue;
            }
            let (x, y) = (pos.component(0), pos.component(1));
            let p = pressures.pressure.get(i).copied().unwrap_or(0.0);
            self.pressure.add(x, y, p);
            self.grains.add(x, y, 1.0);
            if p > self.threshold {
                if chains.is_some_and(|c| c.is_member(i)) {
                    self.above_in_chain.add(x, y, 1.0);
                } else {
                    self.above_free.add(x, y, 1.0);
                }
            }
        }
        self.pressure.end_frame();
        self.above_in_chain.end_frame();
        self.above_free.end_frame();
        self.grains.end_frame();
    }

    /// Mean local pressure per grain in each cell (sum of `P_i` over sum of grains; 0 in
    /// cells never visited).
    #[must_use]
    pub fn mean_pressure_per_grain(&self) -> Vec<f64> {
        self.pressure
            .sums()
            .iter()
            .zip(self.grains.sums())
            .map(|(p, n)| if *n > 0.0 { p / n } else { 0.0 })
            .collect()
    }
}
