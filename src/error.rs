//! Errors, split by phase: [`ConfigError`] when a scene is built, [`StepError`] while it runs,
//! unified in [`Error`].

use crate::particles::ParticleId;

/// A scene description that cannot be simulated. Returned by builders and validators.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A scalar parameter is out of its admissible range (or not finite).
    #[error("invalid parameter `{name}` = {value}: expected {expected}")]
    InvalidParameter {
        /// Parameter name as spelled in the API.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What would have been accepted.
        expected: &'static str,
    },
    /// A particle property is out of range (negative or NaN radius, mass, non-finite state).
    #[error("particle {index}: invalid {quantity} = {value}: expected {expected}")]
    InvalidParticle {
        /// Position of the particle in the order it was added.
        index: usize,
        /// Which property (`"radius"`, `"position"`, ...).
        quantity: &'static str,
        /// The rejected value (first non-finite component for vectors).
        value: f64,
        /// What would have been accepted.
        expected: &'static str,
    },
    /// Two particles overlap in the initial state and overlap was not allowed.
    #[error("particles {a} and {b} overlap by {overlap} in the initial state")]
    InitialOverlap {
        /// First particle (insertion order).
        a: usize,
        /// Second particle (insertion order).
        b: usize,
        /// Overlap `R_a + R_b - |r_a - r_b|` (length units).
        overlap: f64,
    },
    /// The time step exceeds the stability bound of the integrator on the stiffest contact.
    #[error(
        "time step dt = {dt} s exceeds the stability limit {limit} s ({reason}{})",
        .contact.map_or(String::new(), |c| format!(", set by {c}"))
    )]
    TimeStepTooLarge {
        /// Requested time step.
        dt: f64,
        /// Largest admissible time step.
        limit: f64,
        /// Which constraint set the limit.
        reason: &'static str,
        /// The contact whose effective mass sets the limit, when the limit depends on one
        /// (the spring and normal dashpot bounds; `None` for the tangential dashpot and the
        /// boundary-speed bounds).
        contact: Option<crate::sim::LimitingContact>,
    },
    /// The scene has no particles where some are needed.
    #[error("the scene is empty: {what}")]
    Empty {
        /// What was needed.
        what: &'static str,
    },
    /// A particle id does not exist (never created, or removed).
    #[error("unknown particle id {0:?}")]
    UnknownParticle(ParticleId),
    /// A referenced material index does not exist.
    #[error("particle {index} uses material {material}, but only {count} materials exist")]
    UnknownMaterial {
        /// Particle (insertion order).
        index: usize,
        /// Requested material index.
        material: usize,
        /// Number of materials defined.
        count: usize,
    },
    /// A particle inserted during the run would overlap a particle or a wall
    /// ([`crate::Simulation::insert`]; allowed only when overlaps were allowed).
    #[error("inserted particle would overlap {} by {overlap}", match (particle, wall) {
        (Some(p), _) => format!("particle {p:?}"),
        (None, Some(w)) => format!("wall {w}"),
        _ => "something".to_string(),
    })]
    InsertionOverlap {
        /// The particle it would overlap, if any.
        particle: Option<ParticleId>,
        /// The wall it would overlap, if any.
        wall: Option<usize>,
        /// Overlap (length units).
        overlap: f64,
    },
    /// A particle overlaps an analytic wall in the initial state and overlap was not allowed
    /// ([`crate::SimulationBuilder::allow_initial_overlap`], the same opt-out as for
    /// particle overlaps and for [`crate::Simulation::insert`]).
    #[error("particle {particle} overlaps wall {wall} by {overlap} in the initial state")]
    InitialWallOverlap {
        /// The particle (insertion order).
        particle: usize,
        /// Index of the wall (order of [`crate::SimulationBuilder::wall`] calls).
        wall: usize,
        /// Penetration depth (length units).
        overlap: f64,
    },
    /// An analytic wall's parameter is not finite or out of range (its fields are public, so
    /// the builder checks them again).
    #[error("wall {wall}: invalid {quantity} = {value}: expected {expected}")]
    InvalidWall {
        /// Index of the wall.
        wall: usize,
        /// Which parameter (`"point"`, `"normal"`, `"velocity"`, `"max_speed"`, ...).
        quantity: &'static str,
        /// The rejected value (first non-finite component for vectors).
        value: f64,
        /// What would have been accepted.
        expected: &'static str,
    },
    /// A count is above what the crate can hold (particle ids and pair indices are `u32`;
    /// see [`crate::MAX_PARTICLES`]).
    #[error("too many {what}: {count} (at most {limit})")]
    TooMany {
        /// What was counted, as spelled in the API (`"grain count"`, `"rim count"`, ...).
        what: &'static str,
        /// The requested count (saturated to `usize::MAX` when it does not fit).
        count: usize,
        /// The largest accepted count.
        limit: usize,
    },
    /// The automatically chosen time step collapsed far below the stiffest contact's own
    /// step because another bound (a tangential dashpot, a fast boundary) dominates: the run
    /// would crawl, most likely because of a typo. Lift the bound with
    /// [`crate::SimulationBuilder::max_dt_reduction`] or set the time step explicitly.
    #[error(
        "the time step {dt} s set by {cause} is {} times below the contact's own step {contact_dt} s (accepted: {max_reduction}x; lift with SimulationBuilder::max_dt_reduction or set dt)",
        contact_dt / dt
    )]
    TimeStepCollapsed {
        /// The time step the bound allows (time).
        dt: f64,
        /// The stiffest contact's duration divided by the steps per contact (time).
        contact_dt: f64,
        /// What set the bound: `"gamma_t"`, `"gamma_n"` or `"boundary speed"`.
        cause: &'static str,
        /// The largest accepted ratio `contact_dt / dt`.
        max_reduction: f64,
    },
    /// No free place was found for an insertion.
    #[error("no free place found for a particle of radius {radius} after {attempts} attempts")]
    NoFreePlace {
        /// Radius of the particle to insert.
        radius: f64,
        /// Attempts made.
        attempts: usize,
    },
}

/// A run that cannot continue. Returned by [`crate::Simulation::step`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// A particle's state became non-finite (NaN or infinite): the run went unstable.
    #[error("step {step} (t = {time} s): particle {particle:?} has non-finite {quantity}")]
    NonFinite {
        /// The first offending particle.
        particle: ParticleId,
        /// Step counter at which it was detected.
        step: u64,
        /// Simulated time at which it was detected.
        time: f64,
        /// Which quantity (`"position"`, `"velocity"`, `"spin"`, `"force"`).
        quantity: &'static str,
    },
    /// Two particles overlap by more than their smaller radius: the contact is unresolved
    /// (time step too large for the impact speed, or a bad insertion).
    #[error(
        "step {step} (t = {time} s): particles {a:?} and {b:?} overlap by {overlap}, more than the smaller radius"
    )]
    Interpenetration {
        /// First particle.
        a: ParticleId,
        /// Second particle.
        b: ParticleId,
        /// Step counter.
        step: u64,
        /// Simulated time.
        time: f64,
        /// Overlap (length units).
        overlap: f64,
    },
    /// A particle penetrates an analytic wall by more than its radius: the contact is
    /// unresolved (time step beyond the stability limit, or an impact too fast for it).
    #[error(
        "step {step} (t = {time} s): particle {particle:?} penetrates wall {wall} by {overlap}, more than its radius"
    )]
    WallPenetration {
        /// The particle.
        particle: ParticleId,
        /// Index of the wall.
        wall: usize,
        /// Step counter.
        step: u64,
        /// Simulated time.
        time: f64,
        /// Penetration depth (length units).
        overlap: f64,
    },
    /// A free particle moves more than half the smallest radius in one step: contacts would
    /// be missed (two disks could pass through each other without touching). The time step
    /// is too large for this speed, or the speed is wrong.
    #[error(
        "step {step} (t = {time} s): particle {particle:?} moves {displacement} per step at speed {speed}, more than {limit} (half the smallest radius)"
    )]
    TooFast {
        /// The fastest particle.
        particle: ParticleId,
        /// Its speed (length / time).
        speed: f64,
        /// Its displacement in one step, `speed * dt` (length).
        displacement: f64,
        /// The largest accepted displacement per step: half the smallest radius (length).
        limit: f64,
        /// Step counter.
        step: u64,
        /// Simulated time.
        time: f64,
    },
    /// [`crate::Simulation::run_for`] was given a duration it cannot run: not a number,
    /// negative, or more steps than a step counter and a time sum can follow.
    #[error("cannot run for {duration} s at dt = {dt} s: expected {expected}")]
    InvalidDuration {
        /// The requested duration (time).
        duration: f64,
        /// The time step (time).
        dt: f64,
        /// What would have been accepted.
        expected: &'static str,
    },
    /// The simulated time `t + dt` is not finite (a huge `dt` in a scene without a
    /// stability bound, such as an empty one); no step was taken.
    #[error("step {step}: time t = {time} s + dt = {dt} s is not finite")]
    TimeOverflow {
        /// Step counter.
        step: u64,
        /// Simulated time before the step.
        time: f64,
        /// The time step.
        dt: f64,
    },
    /// A scene edit during the run failed (for example an insertion found no free place).
    #[error("scene edit failed during step {step}: {source}")]
    Edit {
        /// Step counter.
        step: u64,
        /// The underlying configuration error.
        #[source]
        source: ConfigError,
    },
}

/// Any grist error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// See [`ConfigError`].
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// See [`StepError`].
    #[error(transparent)]
    Step(#[from] StepError),
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::InvalidParameter {
            name,
            value,
            expected: "a finite value > 0",
        })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::InvalidParameter {
            name,
            value,
            expected: "a finite value >= 0",
        })
    }
}
