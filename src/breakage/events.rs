//! The breakage event log: fractures, removals (sieve), insertions (feed), and their totals.

use crate::dim::{Dim, VectorOps};
use crate::particles::ParticleId;

/// One fragment of a fracture.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Fragment<D: Dim> {
    /// Id in the scene, or `None` when the fragment fell below the sieve radius and was
    /// booked as dust instead of being inserted.
    pub id: Option<ParticleId>,
    /// Radius (length).
    pub radius: f64,
    /// Mass (mass units).
    pub mass: f64,
    /// Centre (length).
    pub position: D::Vector,
}

/// The balance of one fracture: fragments (both, including sieved dust) minus parent.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Balance<D: Dim> {
    /// Change of mass (mass units; zero up to rounding, exactly zero by construction).
    pub mass: f64,
    /// Change of linear momentum (mass length / time).
    pub momentum: D::Vector,
    /// Change of kinetic energy, translation plus rotation (energy units; the rotational
    /// energy shrinks because both fragments keep the parent's spin).
    pub kinetic_energy: f64,
    /// Elastic energy of the parent's contacts minus that of the fragments' contacts with
    /// the same partners (energy units): the energy the replacement released (the twins'
    /// mutual overlap is not counted, it is handled by the transient).
    pub released_elastic_energy: f64,
}

/// A fracture: one parent replaced by two fragments.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Fracture<D: Dim> {
    /// Simulated time (time).
    pub time: f64,
    /// Parent's centre (length).
    pub position: D::Vector,
    /// Parent's id.
    pub parent: ParticleId,
    /// Parent's radius (length).
    pub parent_radius: f64,
    /// Parent's mass (mass units).
    pub parent_mass: f64,
    /// Normal force of the breaking contact (force units); the peak it just reached.
    pub peak_force: f64,
    /// Unit loading direction of the breaking contact (from the partner to the parent).
    pub loading_normal: D::Vector,
    /// The two fragments (first: Rosin-Rammler draw, second: area/volume conservation).
    pub fragments: [Fragment<D>; 2],
    /// Number of twins the parent had not yet separated from when it broke (> 0: a
    /// fragment breaking again before separation, the paper's multiple fragmentation).
    pub unseparated_twins: u32,
    /// The event's own balance.
    pub balance: Balance<D>,
}

/// Why a particle left the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RemovalReason {
    /// A fragment below the sieve radius (booked as dust).
    Sieve,
}

/// A particle (or a fragment that was never inserted) removed with its mass booked.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Removal<D: Dim> {
    /// Simulated time (time).
    pub time: f64,
    /// Id, `None` for a fragment sieved at birth.
    pub id: Option<ParticleId>,
    /// Radius (length).
    pub radius: f64,
    /// Mass booked (mass units).
    pub mass: f64,
    /// Centre (length).
    pub position: D::Vector,
    /// Momentum that left with it (mass length / time).
    pub momentum: D::Vector,
    /// Why.
    pub reason: RemovalReason,
}

/// A raw (feed) particle inserted with its mass debited from the booked mass.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Insertion<D: Dim> {
    /// Simulated time (time).
    pub time: f64,
    /// Id of the new particle.
    pub id: ParticleId,
    /// Radius (length).
    pub radius: f64,
    /// Mass (mass units).
    pub mass: f64,
    /// Centre (length).
    pub position: D::Vector,
    /// Placement attempts used (>= 1).
    pub attempts: usize,
}

/// One entry of the event log.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub enum BreakageEvent<D: Dim> {
    /// See [`Fracture`].
    Fracture(Fracture<D>),
    /// See [`Removal`].
    Removal(Removal<D>),
    /// See [`Insertion`].
    Insertion(Insertion<D>),
}

/// Running totals over all events since the model was created (not cleared by
/// [`EventLog::drain`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Totals<D: Dim> {
    /// Number of fractures.
    pub fractures: u64,
    /// Number of removals.
    pub removals: u64,
    /// Number of insertions.
    pub insertions: u64,
    /// Sum of the fractures' mass changes (mass units).
    pub mass_change: f64,
    /// Sum of the fractures' momentum changes.
    pub momentum_change: D::Vector,
    /// Sum of `|momentum change|` over fractures.
    pub momentum_change_abs: f64,
    /// Sum of `|parent momentum|` over fractures (a scale for `momentum_change_abs`).
    pub parent_momentum_abs: f64,
    /// Sum of the fractures' kinetic energy changes (energy units).
    pub kinetic_energy_change: f64,
    /// Sum of the fractures' released elastic energies (energy units).
    pub released_elastic_energy: f64,
    /// Mass removed by the sieve (mass units).
    pub removed_mass: f64,
    /// Mass inserted by the feed (mass units).
    pub inserted_mass: f64,
}

impl<D: Dim> Default for Totals<D> {
    fn default() -> Self {
        Self {
            fractures: 0,
            removals: 0,
            insertions: 0,
            mass_change: 0.0,
            momentum_change: D::Vector::ZERO,
            momentum_change_abs: 0.0,
            parent_momentum_abs: 0.0,
            kinetic_energy_change: 0.0,
            released_elastic_energy: 0.0,
            removed_mass: 0.0,
            inserted_mass: 0.0,
        }
    }
}

/// The event log of a breakage model: a list of events (readable by any observer, drained
/// by long runs) plus running [`Totals`].
#[derive(Clone, Debug)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct EventLog<D: Dim> {
    events: Vec<BreakageEvent<D>>,
    totals: Totals<D>,
    enabled: bool,
}

impl<D: Dim> Default for EventLog<D> {
    fn default() -> Self {
        Self {
            events: Vec::new(),
            totals: Totals::default(),
            enabled: true,
        }
    }
}

impl<D: Dim> EventLog<D> {
    /// Events recorded since the last [`Self::drain`], oldest first.
    #[must_use]
    pub fn events(&self) -> &[BreakageEvent<D>] {
        &self.events
    }
    /// Running totals over all events ever recorded.
    #[must_use]
    pub fn totals(&self) -> &Totals<D> {
        &self.totals
    }
    /// Removes and returns the recorded events (totals are kept).
    pub fn drain(&mut self) -> Vec<BreakageEvent<D>> {
        std::mem::take(&mut self.events)
    }
    /// Keeps (default) or stops keeping the list of events; totals are always updated.
    pub fn set_recording(&mut self, enabled: bool) {
        self.enabled = enabled;
    }
    /// The fractures among the recorded events.
    pub fn fractures(&self) -> impl Iterator<Item = &Fracture<D>> {
        self.events.iter().filter_map(|e| match e {
            BreakageEvent::Fracture(f) => Some(f),
            _ => None,
        })
    }

    pub(crate) fn push(&mut self, event: BreakageEvent<D>) {
        let t = &mut self.totals;
        match &event {
            BreakageEvent::Fracture(f) => {
                t.fractures += 1;
                t.mass_change += f.balance.mass;
                t.momentum_change += f.balance.momentum;
                t.momentum_change_abs += f.balance.momentum.length();
                t.kinetic_energy_change += f.balance.kinetic_energy;
                t.released_elastic_energy += f.balance.released_elastic_energy;
            }
            BreakageEvent::Removal(r) => {
                t.removals += 1;
                t.removed_mass += r.mass;
            }
            BreakageEvent::Insertion(i) => {
                t.insertions += 1;
                t.inserted_mass += i.mass;
            }
        }
        if self.enabled {
            self.events.push(event);
        }
    }

    pub(crate) fn add_parent_momentum(&mut self, p: f64) {
        self.totals.parent_momentum_abs += p;
    }
}
