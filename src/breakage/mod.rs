//! Breakage models, composed statically into the simulation.
//!
//! A scene without breakage uses [`NoBreakage`] (the default type parameter): its per-pair
//! state is `()` and its hooks are empty inline functions, so the step loop pays nothing.
//!
//! The hooks: [`Breakage::modify_force`] runs per touching pair (and per wall contact) inside
//! the force loop (the twin-fragment transient of Eq. 19-20 lives there);
//! [`Breakage::after_step`] runs once per step after the integrator's correction, with the
//! whole simulation, and may split, remove and insert particles through the simulation's
//! edit methods; [`Breakage::min_radius`] tells the builder the smallest radius the model
//! will create, so the time step is chosen for it.
//!
//! Implementors:
//! - [`NoBreakage`]: nothing breaks.
//! - [`WeibullBreakage`]: the paper's model: Weibull fracture probability per contact site
//!   ([`Weibull`], Eq. 11-15) with a time-step independent conditional draw, two-fragment
//!   splitting ([`Fragmenter`], default [`RosinRammler`], Eq. 18), the twin transient
//!   ([`TwinTransient`], Eq. 19-20), a sieve and an optional feed ([`FeedRecipe`],
//!   section 3.2) and an [`EventLog`].
//!
//! Statistical helpers used by the tests and the `compression_test` example live in
//! [`stats`]. The model, the time-step independent scheme and the measured figures are
//! described in `docs/breakage.md`.

pub mod compression;
pub mod decision;
pub mod events;
pub mod fragment;
pub mod milling;
mod model;
pub mod stats;
pub mod twin;
pub mod weibull;

pub use decision::DecisionRule;
pub use events::{
    Balance, BreakageEvent, EventLog, Fracture, Fragment, Insertion, Removal, RemovalReason, Totals,
};
pub use fragment::{second_radius, Fragmenter, RosinRammler};
pub use milling::{FeedRecipe, FeedRegion};
pub use model::{WeibullBreakage, DEFAULT_SIEVE_RADIUS_CGS};
pub use twin::{BreakPairState, TwinCompression, TwinTransient, DEFAULT_EPSILON_CGS};
pub use weibull::Weibull;

use crate::contact::{ContactForce, ContactGeometry, ContactLaw};
use crate::dim::Dim;
use crate::error::StepError;
use crate::integrate::Integrator;
use crate::sim::Simulation;

/// A breakage model. See the [module docs](self).
pub trait Breakage<D: Dim>: Sized + Send + Sync + std::fmt::Debug {
    /// Per-pair state kept in the pair list (peak force, twin flag, ...); reset to `Default`
    /// when the pair stops touching.
    type PairState: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq;

    /// Adjusts the law's force for a touching pair (`i`, `j` as in the pair list) or a wall
    /// contact.
    #[inline]
    fn modify_force(
        &self,
        _state: &mut Self::PairState,
        _g: &ContactGeometry<D>,
        _force: &mut ContactForce<D>,
    ) {
    }

    /// `true` when a pair in this state may overlap by more than the smaller radius without
    /// stopping the run (twin fragments created inside their parent do).
    #[inline]
    fn allows_deep_overlap(&self, _state: &Self::PairState) -> bool {
        false
    }

    /// The smallest radius this model will ever put into the scene (length), if any. The
    /// builder chooses the time step for it (together with
    /// [`SimulationBuilder::min_radius`](crate::SimulationBuilder::min_radius)).
    #[inline]
    fn min_radius(&self) -> Option<f64> {
        None
    }

    /// Whether the model may put particles into the scene (fragments, feed). A model that
    /// may and states no [`Self::min_radius`] makes the time step assume a pair of two
    /// copies of the lightest free particle (`m_eff = m_min / 2`), since its fragments'
    /// masses are unknown. Default `true`; [`NoBreakage`] returns `false`.
    #[inline]
    fn may_insert(&self) -> bool {
        true
    }

    /// Checks the model against the scene at [`SimulationBuilder::build`](crate::SimulationBuilder::build)
    /// time: `materials` is the number of materials the scene defines (a model that
    /// inserts particles of a material must find it there).
    ///
    /// # Errors
    /// A [`ConfigError`](crate::ConfigError) naming the parameter.
    #[inline]
    fn validate_scene(&self, _materials: usize) -> Result<(), crate::ConfigError> {
        Ok(())
    }

    /// Runs after every step; may edit the scene.
    ///
    /// # Errors
    /// A [`StepError`] stops the run.
    #[inline]
    fn after_step<L: ContactLaw<D>, I: Integrator<D>>(
        _sim: &mut Simulation<D, L, I, Self>,
    ) -> Result<(), StepError> {
        Ok(())
    }
}

/// No breakage: particles never break. Costs nothing in the step loop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NoBreakage;

impl<D: Dim> Breakage<D> for NoBreakage {
    type PairState = ();
    #[inline]
    fn may_insert(&self) -> bool {
        false
    }
}
