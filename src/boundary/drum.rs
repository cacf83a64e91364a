//! Drum parts made of particles (2D): a rough rim of wall disks and lifter bars.
//!
//! Both builders return [`ParticleSpec`]s of kind [`Kind::Driven`], marked unbreakable. Add
//! them to a [`SimulationBuilder`](crate::SimulationBuilder) with
//! [`push_particle`](crate::SimulationBuilder::push_particle) and make all of them one rigid
//! group rotating with the drum with
//! [`driven_group`](crate::SimulationBuilder::driven_group) and a
//! [`Motion::Rotation`](super::Motion::Rotation) about the drum centre (the paper's
//! section 3.2; [`crate::assemblies::ball_mill`] does exactly this).

use crate::dim::D2;
use crate::error::{positive, ConfigError};
use crate::particles::{Kind, ParticleSpec};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use std::f64::consts::TAU;

/// Relative gap left between neighbouring wall disks, so that touching disks never overlap
/// by rounding (the builder refuses initial overlaps).
const GAP: f64 = 1e-9;

fn driven(position: DVec2, radius: f64) -> ParticleSpec<D2> {
    let mut s = ParticleSpec::new(position, radius);
    s.kind = Kind::Driven;
    s.unbreakable = true;
    s
}

/// A closed ring of `count` wall disks whose centres lie on the circle of `radius` `M`
/// about `centre` (the paper's drum of section 3.2, Fig. 3).
///
/// Roughness: the radii are `s (1 + roughness u_k)` with `u_k` uniform in `[-1, 1]` (seeded),
/// and the common scale `s` is chosen so that each disk touches both neighbours and the ring
/// closes exactly (the angular step between disks `k`, `k+1` is
/// `2 asin((r_k + r_{k+1}) / (2 M))`, summing to `2 pi`); a relative gap of `1e-9` keeps them
/// from overlapping. So no gap lets even the smallest fragment through, and the inner
/// surface undulates between `M - r_max` and `M - r_min`. With `roughness = 0` all radii are
/// `M sin(pi / count)` and the disks are evenly spaced. Mean radius for the paper's
/// `M = 4 cm`, 500 disks: `~0.0251 cm`.
///
/// # Examples
/// ```
/// use grist::boundary::DrumRim;
/// use glam::DVec2;
/// let rim = DrumRim::new(DVec2::ZERO, 4.0, 500).with_seed(7).build()?;
/// assert_eq!(rim.len(), 500);
/// assert!(rim.iter().all(|s| (s.position.length() - 4.0).abs() < 1e-12));
/// # Ok::<(), grist::ConfigError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrumRim {
    /// Drum centre (length).
    pub centre: DVec2,
    /// Radius `M` of the circle through the disk centres (length).
    pub radius: f64,
    /// Number of wall disks (the paper: about 500).
    pub count: usize,
    /// Relative half-width of the uniform radius variation, in `[0, 1)` (default 0.2).
    pub roughness: f64,
    /// Polar angle of the first disk (rad, default `-pi / 2`: the bottom).
    pub angle: f64,
    /// Seed of the radius variation.
    pub seed: u64,
}

impl DrumRim {
    /// A rim of `count` disks on the circle of `radius` about `centre`, roughness 0.2,
    /// seed 0, first disk at the bottom.
    #[must_use]
    pub fn new(centre: DVec2, radius: f64, count: usize) -> Self {
        Self {
            centre,
            radius,
            count,
            roughness: 0.2,
            angle: -std::f64::consts::FRAC_PI_2,
            seed: 0,
        }
    }
    /// Sets the roughness (relative half-width of the radius variation, in `[0, 1)`).
    #[must_use]
    pub fn with_roughness(mut self, roughness: f64) -> Self {
        self.roughness = roughness;
        self
    }
    /// Sets the seed of the radius variation.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Sets the polar angle of the first disk (rad).
    #[must_use]
    pub fn with_angle(mut self, angle: f64) -> Self {
        self.angle = angle;
        self
    }

    /// The wall disks, in order of increasing polar angle.
    ///
    /// # Errors
    /// [`ConfigError::TooMany`] for more than [`MAX_PARTICLES`](crate::MAX_PARTICLES)
    /// disks; [`ConfigError::InvalidParameter`] for a non-positive radius, fewer than 3 disks, a
    /// roughness outside `[0, 1)`, a non-finite centre or angle, or radii so uneven that no
    /// touching ring closes.
    pub fn build(&self) -> Result<Vec<ParticleSpec<D2>>, ConfigError> {
        positive("rim radius", self.radius)?;
        crate::particles::check_count("rim count", self.count)?;
        if self.count < 3 {
            return Err(ConfigError::InvalidParameter {
                name: "rim count",
                value: self.count as f64,
                expected: "at least 3 disks",
            });
        }
        if !(0.0..1.0).contains(&self.roughness) {
            return Err(ConfigError::InvalidParameter {
                name: "rim roughness",
                value: self.roughness,
                expected: "a value in [0, 1)",
            });
        }
        if !self.centre.is_finite() || !self.angle.is_finite() {
            return Err(ConfigError::InvalidParameter {
                name: "rim centre/angle",
                value: f64::NAN,
                expected: "finite values",
            });
        }
        let n = self.count;
        let m = self.radius;
        let mut rng = rand_pcg::Pcg64::seed_from_u64(self.seed);
        let q: Vec<f64> = (0..n)
            .map(|_| 1.0 + self.roughness * rng.random_range(-1.0..=1.0))
            .collect();
        let pair = |k: usize| q[k] + q[(k + 1) % n];
        let max_pair = (0..n).map(pair).fold(0.0, f64::max);
        let total = |s: f64| -> f64 {
            (0..n)
                .map(|k| 2.0 * (s * pair(k) / (2.0 * m)).min(1.0).asin())
                .sum()
        };
        let mut hi = 2.0 * m / max_pair;
        if total(hi) < TAU {
            return Err(ConfigError::InvalidParameter {
                name: "rim roughness",
                value: self.roughness,
                expected: "radii even enough for a closed ring of touching disks",
            });
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if total(mid) < TAU {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let s = lo;
        let mut theta = self.angle;
        let mut specs = Vec::with_capacity(n);
        for (k, qk) in q.iter().enumerate() {
            let r = s * qk * (1.0 - GAP);
            let pos = self.centre + DVec2::new(theta.cos(), theta.sin()) * m;
            specs.push(driven(pos, r));
            theta += 2.0 * (s * pair(k) / (2.0 * m)).asin();
        }
        Ok(specs)
    }
}

/// `count` evenly spaced lifter bars, each a block of rigid disks standing on the inner
/// surface of a rim and reaching `height` towards the centre, `width` wide (the paper's 16
/// "tool-bars", section 3.2).
///
/// Each bar is `round(width / 2r)` columns by `round(height / 2r)` rows (at least 1 x 1) of
/// touching disks of radius `r` (default `width / 2`: one column). Bar `i` is centred on the
/// ray at polar angle `angle + 2 pi i / count`; each column sits as far out as the rim allows
/// (touching the rim disks below it) and the rows stack inward from there.
///
/// # Examples
/// ```
/// use grist::boundary::{DrumRim, Lifters};
/// use glam::DVec2;
/// let rim = DrumRim::new(DVec2::ZERO, 4.0, 500).build()?;
/// let bars = Lifters::new(16, 0.3, 0.1).build(&rim, DVec2::ZERO, 4.0)?;
/// assert_eq!(bars.len(), 16);
/// assert!(bars.iter().all(|b| b.len() == 3)); // 1 column x 3 rows of r = 0.05
/// # Ok::<(), grist::ConfigError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Lifters {
    /// Number of bars (the paper: 16); 0 for none.
    pub count: usize,
    /// Radial extent of a bar (length).
    pub height: f64,
    /// Tangential extent of a bar (length).
    pub width: f64,
    /// Radius of the bar's disks (length); `None` for `width / 2`.
    pub particle_radius: Option<f64>,
    /// Polar angle of the first bar (rad, default 0).
    pub angle: f64,
}

impl Lifters {
    /// `count` bars of the given `height` and `width` (length), disks of radius `width / 2`.
    #[must_use]
    pub fn new(count: usize, height: f64, width: f64) -> Self {
        Self {
            count,
            height,
            width,
            particle_radius: None,
            angle: 0.0,
        }
    }
    /// Sets the radius of the bars' disks.
    #[must_use]
    pub fn with_particle_radius(mut self, r: f64) -> Self {
        self.particle_radius = Some(r);
        self
    }
    /// Sets the polar angle of the first bar (rad).
    #[must_use]
    pub fn with_angle(mut self, angle: f64) -> Self {
        self.angle = angle;
        self
    }
    /// Radius of the bars' disks (length).
    #[must_use]
    pub fn disk_radius(&self) -> f64 {
        self.particle_radius.unwrap_or(0.5 * self.width)
    }
    /// Columns and rows of one bar (each saturates at `usize::MAX` for absurd ratios of
    /// size to disk radius; [`Self::build`] refuses more than
    /// [`MAX_PARTICLES`](crate::MAX_PARTICLES) disks in all).
    #[must_use]
    pub fn grid(&self) -> (usize, usize) {
        let (cols, rows) = self.grid_f64();
        (cols as usize, rows as usize)
    }

    /// Columns and rows as `f64` (no overflow in their product).
    fn grid_f64(&self) -> (f64, f64) {
        let r = self.disk_radius();
        let cols = (self.width / (2.0 * r)).round().max(1.0);
        let rows = (self.height / (2.0 * r)).round().max(1.0);
        (cols, rows)
    }

    /// The bars' disks, one `Vec` per bar, standing on `rim` (the rim's disks; may be empty
    /// for a smooth drum of inner radius `drum_radius`) about `centre`.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] for non-positive sizes, a disk radius not below the
    /// drum radius, a non-finite angle, more than
    /// [`MAX_PARTICLES`](crate::MAX_PARTICLES) disks in all (`lifter disks`), or a bar that
    /// would reach the drum centre; [`ConfigError::TooMany`] for more bars than that.
    pub fn build(
        &self,
        rim: &[ParticleSpec<D2>],
        centre: DVec2,
        drum_radius: f64,
    ) -> Result<Vec<Vec<ParticleSpec<D2>>>, ConfigError> {
        if self.count == 0 {
            return Ok(Vec::new());
        }
        positive("lifter height", self.height)?;
        positive("lifter width", self.width)?;
        positive("lifter particle radius", self.disk_radius())?;
        positive("drum radius", drum_radius)?;
        crate::particles::check_count("lifter count", self.count)?;
        if self.disk_radius() >= drum_radius {
            return Err(ConfigError::InvalidParameter {
                name: "lifter particle radius",
                value: self.disk_radius(),
                expected: "a radius below the drum radius",
            });
        }
        if !self.angle.is_finite() {
            return Err(ConfigError::InvalidParameter {
                name: "lifter angle",
                value: self.angle,
                expected: "a finite angle",
            });
        }
        let (c, r) = self.grid_f64();
        let disks = c * r * self.count as f64;
        if disks.is_nan() || disks > crate::particles::MAX_PARTICLES as f64 {
            return Err(ConfigError::InvalidParameter {
                name: "lifter disks",
                value: disks,
                expected: "at most MAX_PARTICLES disks in all bars (a disk radius not far below the bar size)",
            });
        }
        let r = self.disk_radius();
        let (cols, rows) = self.grid();
        let step = 2.0 * r * (1.0 + GAP);
        let mut bars = Vec::with_capacity(self.count);
        for i in 0..self.count {
            let theta = self.angle + TAU * i as f64 / self.count as f64;
            let e = DVec2::new(theta.cos(), theta.sin());
            let e_perp = e.perp();
            let mut bar = Vec::with_capacity(cols * rows);
            for c in 0..cols {
                let o = (c as f64 - 0.5 * (cols as f64 - 1.0)) * step;
                // Largest rho with the disk at rho e + o e_perp clear of every rim disk.
                let mut rho = drum_radius - r;
                for w in rim {
                    let d = w.position - centre;
                    let (a, b) = (e.dot(d), e_perp.dot(d));
                    let reach = w.radius + r;
                    let disc = reach * reach - (o - b) * (o - b);
                    if a > 0.0 && disc > 0.0 {
                        rho = rho.min(a - disc.sqrt());
                    }
                }
                rho -= GAP * r;
                for k in 0..rows {
                    let rk = rho - step * k as f64;
                    if rk < r {
                        return Err(ConfigError::InvalidParameter {
                            name: "lifter height",
                            value: self.height,
                            expected: "bars that do not reach the drum centre",
                        });
                    }
                    bar.push(driven(centre + e * rk + e_perp * o, r));
                }
            }
            bars.push(bar);
        }
        Ok(bars)
    }
}
