//! Observables of the paper (sections 4-5), computed on a [`crate::Frame`], so they run on
//! any scene, on a stored run, or on another code's dump:
//!
//! - [`pressure`]: local pressure `P_i` (Eq. 21) and the maximal normal force per particle;
//! - [`chains`]: force chains by the paper's three conditions: by default non-branching
//!   linear chains ([`ChainTopology::Linear`]; chains may cross at a shared grain), or the
//!   connected sets of qualifying triples ([`ChainTopology::Network`]);
//! - [`stats`]: chain-length histogram, maximal pressure vs chain length with the
//!   order-statistics baselines (Eq. 25, 32-33), force profile along chains (Fig. 11);
//! - [`coordination`]: contacts per grain (coordination number), its distribution and the
//!   rattlers;
//! - [`blocks`]: standard errors of time averages from non-overlapping block means;
//! - [`fields`]: coarse-grained time-averaged lab-frame grid fields (Figs. 7, 12, 13);
//! - [`fragments`]: fragment mass distribution over time (Fig. 5), fracture rate (Fig. 6);
//! - [`observer`]: [`Observables`] samples all of section 5 from a stream of frames;
//! - [`stationarity`]: when a run's transient has died out (a two-window test on its own
//!   series).
//!
//! ```
//! use grist::analysis::{ChainParams, ForceChains, Pressures};
//! # let frame = grist::Frame::<grist::D2>::default();
//! let p = Pressures::from_frame(&frame);
//! let chains = ForceChains::find(&frame, &p, &ChainParams::default())?;
//! for c in chains.iter() {
//!     println!("chain of {} grains", c.len());
//! }
//! # Ok::<(), grist::ConfigError>(())
//! ```

pub mod blocks;
pub mod chains;
pub mod coordination;
pub mod fields;
pub mod fragments;
pub mod observer;
pub mod pressure;
pub mod stationarity;
pub mod stats;

pub use blocks::{BlockAverage, BlockEstimate};
pub use chains::{ChainFinder, ChainParams, ChainTopology, ForceChains};
pub use coordination::{Coordination, RATTLER_BELOW};
pub use fields::{Grid, GridField, PressureFields, MAX_GRID_CELLS};
pub use fragments::{
    normalise_to_max, Bins, FractureLog, FragmentDistribution, RateEstimate, SizeMeasure,
};
pub use observer::{Observables, ObservablesConfig};
pub use pressure::{PressureOptions, Pressures};
pub use stationarity::{SeriesVerdict, StationarityTest};
pub use stats::{
    chain_length_histogram, exponential_max_baseline, exponential_max_std, uniform_max_baseline,
    uniform_max_std, ChainProfile, ChainStatistics, ExponentialFit, ExponentialFitter, Running,
};
