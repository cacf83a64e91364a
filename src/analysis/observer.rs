//! One object that samples every force-chain observable of section 5 from a stream of
//! frames: pressures and chains of the current frame, chain statistics (Fig. 10), the
//! force profile along chains (Fig. 11), the exponential fit of the pressure tail
//! (Eq. 26, 33), the grid fields (Figs. 12, 13) and the fracture-location field (Fig. 7).
//! [`crate::io::report::write_observables`] writes all of it as CSV and pictures.

use crate::dim::{Dim, VectorOps};
use crate::error::ConfigError;
use crate::frame::Frame;

use super::chains::{ChainFinder, ChainParams, ForceChains};
use super::fields::{Grid, GridField, PressureFields};
use super::pressure::{PressureOptions, Pressures};
use super::stats::{ChainProfile, ChainStatistics, ExponentialFitter, Running};

/// Settings of an [`Observables`] sampler.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct ObservablesConfig<D: Dim> {
    /// Chain criterion (threshold 1000 g cm s^-2, 150 degrees by default).
    pub chains: ChainParams,
    /// Which contacts enter `P_i`.
    pub pressure: PressureOptions,
    /// Lab-frame grid of the fields; `None` skips the fields.
    pub grid: Option<Grid>,
    /// Threshold of the Fig. 13 counts (force units; 3000 in the paper).
    pub count_threshold: f64,
    /// Chain length of the Fig. 11 profile (8 in the paper).
    pub profile_length: usize,
    /// The upward direction for the profile's ranking (`-g`).
    pub up: D::Vector,
}

impl<D: Dim> Default for ObservablesConfig<D> {
    /// The paper's settings, no grid, up = the last axis (y in 2D, z in 3D).
    fn default() -> Self {
        Self {
            chains: ChainParams::default(),
            pressure: PressureOptions::default(),
            grid: None,
            count_threshold: 3000.0,
            profile_length: 8,
            up: D::unit(D::N - 1),
        }
    }
}

impl<D: Dim> ObservablesConfig<D> {
    /// Sets the grid of the fields.
    #[must_use]
    pub fn with_grid(mut self, grid: Grid) -> Self {
        self.grid = Some(grid);
        self
    }
    /// Sets the chain criterion.
    #[must_use]
    pub fn with_chains(mut self, chains: ChainParams) -> Self {
        self.chains = chains;
        self
    }
}

/// Samples the section-5 observables frame after frame. See the [module docs](self).
///
/// ```
/// use grist::analysis::{Grid, Observables, ObservablesConfig};
/// # let frames: Vec<grist::Frame<grist::D2>> = Vec::new();
/// let config = ObservablesConfig::default().with_grid(Grid::around([0.0, 0.0], 4.0, 40)?);
/// let mut obs = Observables::new(config)?;
/// for f in &frames {
///     let chains = obs.sample(f);
///     println!("{} chains at t = {}", chains.len(), f.time);
/// }
/// println!("a = {:?}", obs.fit().map(|f| f.a));
/// # Ok::<(), grist::ConfigError>(())
/// ```
#[derive(Clone, Debug)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Observables<D: Dim> {
    config: ObservablesConfig<D>,
    finder: ChainFinder,
    pressures: Pressures,
    chains: ForceChains,
    stats: ChainStatistics,
    profile: ChainProfile<D>,
    fitter: ExponentialFitter,
    grain_pressure: Running,
    fields: Option<PressureFields>,
    events: Option<GridField>,
    frames: u64,
    member_fraction: Running,
}

impl<D: Dim> Observables<D> {
    /// A sampler.
    ///
    /// # Errors
    /// Invalid chain parameters, a non-finite count threshold or a zero profile length.
    pub fn new(config: ObservablesConfig<D>) -> Result<Self, ConfigError> {
        if !config.count_threshold.is_finite() {
            return Err(ConfigError::InvalidParameter {
                name: "count_threshold",
                value: config.count_threshold,
                expected: "a finite pressure",
            });
        }
        if config.profile_length == 0 {
            return Err(ConfigError::InvalidParameter {
                name: "profile_length",
                value: 0.0,
                expected: "a chain length >= 1",
            });
        }
        if !(config.up.is_finite() && config.up.length_squared() > 0.0) {
            return Err(ConfigError::InvalidParameter {
                name: "up",
                value: config.up.length(),
                expected: "a finite non-zero direction",
            });
        }
        Ok(Self {
            finder: ChainFinder::new(config.chains)?,
            pressures: Pressures::default(),
            chains: ForceChains::default(),
            stats: ChainStatistics::new(),
            profile: ChainProfile::new(config.profile_length, config.up),
            fitter: ExponentialFitter::new(config.chains.threshold),
            grain_pressure: Running::default(),
            fields: config
                .grid
                .map(|g| PressureFields::new(g, config.count_threshold)),
            events: config.grid.map(GridField::new),
            frames: 0,
            member_fraction: Running::default(),
            config,
        })
    }

    /// Samples one frame: computes its pressures and chains (kept until the next call)
    /// and adds them to every accumulator. Returns the frame's chains.
    pub fn sample(&mut self, frame: &Frame<D>) -> &ForceChains {
        self.pressures.compute_into(frame, self.config.pressure);
        self.finder
            .find_into(frame, &self.pressures, &mut self.chains);
        self.stats.add(&self.chains, &self.pressures);
        self.profile.add(frame, &self.chains, &self.pressures);
        self.fitter.add_frame(frame, &self.pressures);
        let mut grains = 0usize;
        for (i, p) in self.pressures.pressure.iter().enumerate() {
            if !frame.flags.get(i).is_some_and(|f| f.is_driven()) {
                self.grain_pressure.add(*p);
                grains += 1;
            }
        }
        if grains > 0 {
            self.member_fraction
                .add(self.chains.member_count() as f64 / grains as f64);
        }
        if let Some(f) = &mut self.fields {
            f.accumulate(frame, &self.pressures, Some(&self.chains));
        }
        self.frames += 1;
        &self.chains
    }

    /// Records a point event (a fracture) at `position` for the Fig. 7 field.
    pub fn record_event(&mut self, position: D::Vector) {
        if let Some(e) = &mut self.events {
            e.add(position.component(0), position.component(1), 1.0);
        }
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &ObservablesConfig<D> {
        &self.config
    }
    /// Frames sampled.
    #[must_use]
    pub fn frames(&self) -> u64 {
        self.frames
    }
    /// Pressures of the last sampled frame.
    #[must_use]
    pub fn pressures(&self) -> &Pressures {
        &self.pressures
    }
    /// Chains of the last sampled frame.
    #[must_use]
    pub fn chains(&self) -> &ForceChains {
        &self.chains
    }
    /// Chain statistics over all frames (Fig. 10).
    #[must_use]
    pub fn statistics(&self) -> &ChainStatistics {
        &self.stats
    }
    /// Force profile along chains of the configured length (Fig. 11).
    #[must_use]
    pub fn profile(&self) -> &ChainProfile<D> {
        &self.profile
    }
    /// Maximum-likelihood fit of the pressure tail above the chain threshold (Eq. 33's `a`).
    #[must_use]
    pub fn fit(&self) -> Option<super::stats::ExponentialFit> {
        self.fitter.fit()
    }
    /// Running statistics of the grains' `P_i` over all frames (force units).
    #[must_use]
    pub fn grain_pressure(&self) -> &Running {
        &self.grain_pressure
    }
    /// The moment estimate `P_m = 2 <P>` of the upper end of a uniform pressure
    /// distribution on `[0, P_m]`, for the Eq. 25 baseline (0 before any frame).
    #[must_use]
    pub fn uniform_p_m(&self) -> f64 {
        2.0 * self.grain_pressure.mean()
    }
    /// Mean fraction of the grains that are chain members.
    #[must_use]
    pub fn member_fraction(&self) -> &Running {
        &self.member_fraction
    }
    /// Grid fields (Figs. 12, 13), if a grid was configured.
    #[must_use]
    pub fn fields(&self) -> Option<&PressureFields> {
        self.fields.as_ref()
    }
    /// Event field (Fig. 7), if a grid was configured.
    #[must_use]
    pub fn events(&self) -> Option<&GridField> {
        self.events.as_ref()
    }
}
