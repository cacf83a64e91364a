//! The composed simulation: particle store, pair list, law, integrator, boundaries and
//! breakage, statically dispatched.
//!
//! # Stage order of one step ([`Simulation::step`])
//! 1. **predict**: the integrator advances free particles to `t + dt` from the forces of `t`;
//! 2. **drive**: driven groups are placed by their motion law at `t + dt`;
//! 3. **broad phase**: the Verlet list is rebuilt if some particle moved more than half the
//!    skin (or the scene was edited); the serial loop tests the displacements in the same
//!    pass that resets the forces to gravity, and that pass also finds the largest speed
//!    for the step guard ([`StepError::TooFast`]: no particle may move more than half the
//!    smallest radius per step; about 2.9 % more instructions, `docs/reliability.md`);
//! 4. **forces**: gravity, then for every listed pair the narrow phase (overlap, normal,
//!    slip), the contact law and the breakage model's force hook, applied as action and
//!    reaction with torques on both partners; then analytic walls;
//! 5. **correct**: the integrator completes the step with the new forces and reports whether
//!    the state stayed finite ([`Integrator::correct_and_check`]);
//! 6. **breakage**: the breakage model decides fractures and edits the scene;
//! 7. **check**: any non-finite state stops the run with [`StepError::NonFinite`] (all
//!    particles are scanned again when step 6 inserted or removed any).
//!
//! The simulation owns all state; its only other fields are reusable scratch buffers.

mod builder;
mod edit;
mod kernel;
#[cfg(feature = "parallel")]
mod owned;

pub use crate::scene::WallContact;
pub use builder::{SimulationBuilder, DEFAULT_MAX_DT_REDUCTION, DEFAULT_STEPS_PER_CONTACT};

use crate::boundary::{DrivenGroup, WallShape};
use crate::breakage::{Breakage, NoBreakage};
use crate::contact::{
    pair_geometry, wall_geometry, ContactForce, ContactGeometry, ContactLaw, LeverArm,
    RollingKinematics,
};
use crate::dim::{Dim, VectorOps};
use crate::error::{positive, ConfigError, StepError};
use crate::frame::{Frame, FrameContact, Partner};
use crate::integrate::Integrator;
use crate::neighbor::NeighborList;
use crate::particles::{ParticleId, Particles};

/// The contact whose effective mass sets the contact part of the time-step bound
/// ([`Simulation::limiting_contact`], named by [`ConfigError::TimeStepTooLarge`]): the
/// lightest contact the scene can form. Walls and driven particles have infinite mass, so a
/// free particle on one has `m_eff = m`; two free particles have `m_a m_b / (m_a + m_b)`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum LimitingContact {
    /// The two lightest free particles (ids), `m_eff = m_a m_b / (m_a + m_b)`.
    Pair(ParticleId, ParticleId),
    /// The only free particle (id) on a wall or a driven particle, `m_eff = m`.
    Wall(ParticleId),
    /// Two particles of the smallest radius (length) the scene declared
    /// ([`SimulationBuilder::min_radius`] or [`Breakage::min_radius`]) at the lowest
    /// density, `m_eff = m_r / 2`.
    SmallestRadius(f64),
    /// Two copies of the lightest free particle (id), `m_eff = m / 2`: the breakage model
    /// may insert particles ([`Breakage::may_insert`]) and states no smallest radius.
    UnstatedFragments(ParticleId),
    /// No free particle: no contact bounds the time step.
    None,
}

impl std::fmt::Display for LimitingContact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Pair(a, b) => write!(f, "pair {}-{}", a.0, b.0),
            Self::Wall(i) => write!(f, "particle {} on a wall", i.0),
            Self::SmallestRadius(r) => write!(
                f,
                "two particles of the smallest declared radius {r} (min_radius or breakage model)"
            ),
            Self::UnstatedFragments(i) => write!(
                f,
                "two copies of particle {} (the breakage model states no smallest fragment)",
                i.0
            ),
            Self::None => write!(f, "no free particle"),
        }
    }
}

/// A DEM simulation generic over dimension `D`, contact law `L`, integrator `I` and
/// breakage model `B`. Build one with [`Simulation::builder`].
///
/// # Examples
/// A disk dropped on a plane comes to rest with the overlap `m g / Y`.
/// ```
/// use grist::prelude::*;
/// use glam::DVec2;
///
/// let law = PaperLaw::default();
/// let mut sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
///     .gravity(DVec2::new(0.0, -981.0))
///     .wall(Plane::new(DVec2::ZERO, DVec2::Y)?)
///     .particle(ParticleSpec::new(DVec2::new(0.0, 0.1), 0.1))
///     .build()?;
/// sim.run_for(0.05)?;
/// let m = sim.particles().mass[0];
/// let overlap = 0.1 - sim.particles().pos[0].y;
/// assert!((overlap - m * 981.0 / 8.0e6).abs() < 1e-3 * overlap);
/// # Ok::<(), grist::Error>(())
/// ```
#[derive(Debug)]
pub struct Simulation<D: Dim, L: ContactLaw<D>, I: Integrator<D>, B: Breakage<D> = NoBreakage> {
    pub(crate) particles: Particles<D>,
    pub(crate) law: L,
    pub(crate) integrator: I,
    pub(crate) breakage: B,
    pub(crate) walls: Vec<WallShape<D>>,
    pub(crate) groups: Vec<DrivenGroup<D>>,
    pub(crate) neighbor: NeighborList<D, L::History, B::PairState>,
    pub(crate) wall_contacts: Vec<WallContact<L::History, B::PairState>>,
    pub(crate) wall_scratch: Vec<WallContact<L::History, B::PairState>>,
    pub(crate) gravity: D::Vector,
    pub(crate) dt: f64,
    pub(crate) time: f64,
    pub(crate) step: u64,
    pub(crate) lever_arm: LeverArm,
    pub(crate) rng: rand_pcg::Pcg64,
    pub(crate) densities: Vec<f64>,
    pub(crate) thickness: f64,
    pub(crate) min_radius_hint: Option<f64>,
    pub(crate) structure_changed: bool,
    /// Insertions plus removals so far: a step whose breakage model edited the store
    /// checks all particles for finiteness, not only those the integrator corrected.
    pub(crate) edits: u64,
    /// Dense indices of the driven groups' members (see `drive`) and the edit count they
    /// were looked up at.
    pub(crate) drive_index: Vec<u32>,
    pub(crate) drive_index_edits: Option<u64>,
    pub(crate) pending_error: Option<StepError>,
    /// Cross-pair slots of the parallel force loop (see `owned`).
    #[cfg(feature = "parallel")]
    pub(crate) owned: owned::Scratch<D>,
    /// Whether [`Simulation::insert`] accepts overlapping particles (from
    /// [`SimulationBuilder::allow_initial_overlap`]).
    pub(crate) allow_overlap: bool,
}

impl<D: Dim, L: ContactLaw<D>, I: Integrator<D>> Simulation<D, L, I, NoBreakage> {
    /// Starts a builder with a contact law and an integrator (no breakage, no gravity,
    /// density 2.5, thickness 1, 50 steps per contact).
    #[must_use]
    pub fn builder(law: L, integrator: I) -> SimulationBuilder<D, L, I, NoBreakage> {
        SimulationBuilder::new(law, integrator)
    }
}

impl<D: Dim, L: ContactLaw<D>, I: Integrator<D>, B: Breakage<D>> Simulation<D, L, I, B> {
    // ----------------------------------------------------------------- accessors

    /// The particle store (read-only).
    #[must_use]
    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }
    /// The contact law.
    #[must_use]
    pub fn law(&self) -> &L {
        &self.law
    }
    /// The integrator.
    #[must_use]
    pub fn integrator(&self) -> &I {
        &self.integrator
    }
    /// The breakage model.
    #[must_use]
    pub fn breakage(&self) -> &B {
        &self.breakage
    }
    /// Mutable breakage model (its parameters and logs).
    pub fn breakage_mut(&mut self) -> &mut B {
        &mut self.breakage
    }
    /// The analytic walls.
    #[must_use]
    pub fn walls(&self) -> &[WallShape<D>] {
        &self.walls
    }
    /// The driven groups.
    #[must_use]
    pub fn driven_groups(&self) -> &[DrivenGroup<D>] {
        &self.groups
    }
    /// The driven group of handle `id` (from
    /// [`SimulationBuilder::push_driven_group`]); `None` for an unknown handle.
    #[must_use]
    pub fn driven_group(&self, id: crate::boundary::DrivenGroupId) -> Option<&DrivenGroup<D>> {
        self.groups.get(id.0)
    }
    /// The Verlet pair list with per-pair state.
    #[must_use]
    pub fn neighbor_list(&self) -> &NeighborList<D, L::History, B::PairState> {
        &self.neighbor
    }
    /// Current wall contacts.
    #[must_use]
    pub fn wall_contacts(&self) -> &[WallContact<L::History, B::PairState>] {
        &self.wall_contacts
    }
    /// Time step (time).
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Simulated time (time).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.step
    }
    /// Gravity (length / time^2).
    #[must_use]
    pub fn gravity(&self) -> D::Vector {
        self.gravity
    }
    /// Lever arm in use.
    #[must_use]
    pub fn lever_arm(&self) -> LeverArm {
        self.lever_arm
    }
    /// The simulation's random generator (seeded by the builder).
    pub fn rng_mut(&mut self) -> &mut rand_pcg::Pcg64 {
        &mut self.rng
    }
    /// Density of material `m`.
    #[must_use]
    pub fn density(&self, material: u16) -> Option<f64> {
        self.densities.get(material as usize).copied()
    }
    /// Disk thickness (2D; length).
    #[must_use]
    pub fn thickness(&self) -> f64 {
        self.thickness
    }
    /// Mass a particle of `radius` and `material` would have; `None` for a material the
    /// scene does not define.
    #[must_use]
    pub fn mass_of(&self, radius: f64, material: u16) -> Option<f64> {
        self.densities
            .get(material as usize)
            .map(|rho| rho * D::volume(radius, self.thickness))
    }

    /// Heap memory held by the simulation's per-particle and per-pair stores (particle
    /// columns, pair list and its scratch space, integrator state, wall contacts), in bytes
    /// by capacity.
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        self.particles.heap_bytes()
            + self.neighbor.heap_bytes()
            + self.integrator.heap_bytes()
            + self.parallel_heap_bytes()
            + (self.wall_contacts.capacity() + self.wall_scratch.capacity())
                * std::mem::size_of::<WallContact<L::History, B::PairState>>()
            + self
                .groups
                .iter()
                .map(|g| {
                    g.members.capacity() * std::mem::size_of::<ParticleId>()
                        + g.start.capacity() * std::mem::size_of::<D::Vector>()
                })
                .sum::<usize>()
    }

    #[cfg(feature = "parallel")]
    fn parallel_heap_bytes(&self) -> usize {
        self.owned.heap_bytes()
    }
    #[cfg(not(feature = "parallel"))]
    fn parallel_heap_bytes(&self) -> usize {
        0
    }

    // ---------------------------------------------------------------- time step

    /// Smallest effective mass a contact of this scene can have, and the contact that has
    /// it ([`LimitingContact`]). Wall partners (planes, cylinders, driven particles) have
    /// infinite mass, so a free particle on a wall has `m_eff = m`; a free pair has
    /// `m_a m_b / (m_a + m_b)`, smallest for the two lightest free particles:
    ///
    /// - two or more free particles: the pair of the two lightest;
    /// - a single free particle: that particle on a wall;
    /// - with the [`SimulationBuilder::min_radius`] hint or a breakage model's
    ///   [`Breakage::min_radius`] (fragments, insertions): also two particles of that radius
    ///   at the lowest density, whichever is lighter;
    /// - a breakage model that may insert particles ([`Breakage::may_insert`]) but states no
    ///   smallest radius: two copies of the lightest free particle (`m_min / 2`), as the scene
    ///   cannot know how light its fragments will be.
    ///
    /// `None` for a scene without free particles.
    fn lightest_contact(&self) -> Option<(f64, LimitingContact)> {
        let p = &self.particles;
        // The two lightest free particles (dense indices).
        let (mut a, mut b): (Option<usize>, Option<usize>) = (None, None);
        for i in (0..p.len()).filter(|&i| !p.flags[i].is_driven()) {
            if a.map_or(true, |k| p.mass[i] < p.mass[k]) {
                (a, b) = (Some(i), a);
            } else if b.map_or(true, |k| p.mass[i] < p.mass[k]) {
                b = Some(i);
            }
        }
        let reduced = |x: f64, y: f64| x * y / (x + y);
        let mut best = match (a, b) {
            (Some(i), Some(j)) => (
                reduced(p.mass[i], p.mass[j]),
                LimitingContact::Pair(p.id[i], p.id[j]),
            ),
            (Some(i), None) => (p.mass[i], LimitingContact::Wall(p.id[i])),
            _ => (f64::INFINITY, LimitingContact::None),
        };
        if let Some(r) = self.min_radius_hint {
            let rho_min = self.densities.iter().copied().fold(f64::INFINITY, f64::min);
            let m = 0.5 * (rho_min * D::volume(r, self.thickness));
            if m < best.0 {
                best = (m, LimitingContact::SmallestRadius(r));
            }
        } else if let (Some(i), true) = (a, self.breakage.may_insert()) {
            if 0.5 * p.mass[i] < best.0 {
                best = (0.5 * p.mass[i], LimitingContact::UnstatedFragments(p.id[i]));
            }
        }
        best.0.is_finite().then_some(best)
    }

    /// Time scales of the stiffest contact the scene can have.
    pub(crate) fn stiffest(&self) -> Option<crate::contact::ContactTimescale> {
        self.lightest_contact().map(|(m, _)| self.law.timescale(m))
    }

    /// The contact whose effective mass sets the contact part of
    /// [`Self::stability_limit`] (the lightest contact the scene can form; see
    /// [`LimitingContact`]). [`LimitingContact::None`] for a scene without free particles.
    #[must_use]
    pub fn limiting_contact(&self) -> LimitingContact {
        self.lightest_contact()
            .map_or(LimitingContact::None, |(_, c)| c)
    }

    fn check_damping(&self) -> Result<(), ConfigError> {
        // The heaviest contact has the lowest frequency: it is the first to be overdamped.
        let p = &self.particles;
        let mut m_max: f64 = 0.0;
        for i in 0..p.len() {
            if !p.flags[i].is_driven() {
                m_max = m_max.max(p.mass[i]);
            }
        }
        if m_max > 0.0 {
            let t = self.law.timescale(m_max);
            if !t.contact_time.is_finite() {
                return Err(ConfigError::InvalidParameter {
                    name: "gamma_n",
                    value: self.law.damping_rates()[0],
                    expected:
                        "damping below critical for the heaviest contact (omega0 > gamma_n / 2)",
                });
            }
        }
        Ok(())
    }

    /// Largest stable time step: the integrator's bound on the stiffest contact, and at most
    /// a tenth of the smallest radius per step at the fastest wall speed.
    ///
    /// The contact bound covers the law's dashpots ([`ContactLaw::damping_rates`]): the
    /// normal mode (spring and dashpot together) gets `1 / (1 / h_spring + 1 / h_damping)`,
    /// a conservative combination of [`Integrator::stability_limit`] and
    /// [`Integrator::damping_limit`] (measured in `tests/hard_cases.rs`); the viscous slip
    /// mode gets [`Integrator::damping_limit`] of its rate. A boundary speed that is not a
    /// number (a user wall's [`Wall::max_speed`](crate::Wall::max_speed), say) gives 0: no
    /// time step is stable.
    #[must_use]
    pub fn stability_limit(&self) -> f64 {
        self.stability_bound().0
    }

    /// [`Self::stability_limit`] and the bound that sets it.
    pub(crate) fn stability_bound(&self) -> (f64, Bound) {
        let [rate_n, rate_t] = self.law.damping_rates();
        let damping = |rate: f64| {
            if rate > 0.0 {
                self.integrator.damping_limit(rate)
            } else {
                f64::INFINITY
            }
        };
        let (mut limit, mut bound) = (f64::INFINITY, Bound::Spring);
        if let Some(t) = self.stiffest() {
            let spring = self.integrator.stability_limit(t.omega0);
            let (dn, dt) = (damping(rate_n), damping(rate_t));
            limit = 1.0 / (1.0 / spring + 1.0 / dn);
            if dn < spring {
                bound = Bound::GammaN;
            }
            if dt < limit {
                (limit, bound) = (dt, Bound::GammaT);
            }
        }
        let speed = self.max_boundary_speed();
        if speed.is_nan() {
            return (0.0, Bound::Boundary);
        }
        if speed > 0.0 {
            let b = 0.1 * self.min_radius() / speed;
            if b < limit {
                (limit, bound) = (b, Bound::Boundary);
            }
        }
        (limit, bound)
    }

    /// Recommended time step: the stiffest contact's duration divided by
    /// [`DEFAULT_STEPS_PER_CONTACT`] (50), within [`Self::stability_limit`].
    #[must_use]
    pub fn recommended_dt(&self) -> f64 {
        self.recommended_dt_for(DEFAULT_STEPS_PER_CONTACT)
    }

    pub(crate) fn recommended_dt_for(&self, steps_per_contact: f64) -> f64 {
        let tc = self.stiffest().map_or(f64::INFINITY, |t| t.contact_time);
        let dt = (tc / steps_per_contact).min(self.stability_limit());
        if dt.is_finite() {
            dt
        } else {
            1e-6
        }
    }

    /// Changes the time step.
    ///
    /// # Errors
    /// [`ConfigError::TimeStepTooLarge`] above [`Self::stability_limit`].
    pub fn set_dt(&mut self, dt: f64) -> Result<(), ConfigError> {
        positive("dt", dt)?;
        let (limit, bound) = self.stability_bound();
        if dt > limit {
            return Err(ConfigError::TimeStepTooLarge {
                dt,
                limit,
                reason: bound.reason(),
                contact: bound.contact(self),
            });
        }
        self.integrator.on_dt_change(self.dt, dt);
        self.dt = dt;
        Ok(())
    }

    fn min_radius(&self) -> f64 {
        self.particles
            .radius
            .iter()
            .copied()
            .chain(self.min_radius_hint)
            .fold(f64::INFINITY, f64::min)
    }

    fn max_boundary_speed(&self) -> f64 {
        let mut v: f64 = self
            .walls
            .iter()
            .map(WallShape::max_speed)
            .fold(0.0, f64::max);
        for g in &self.groups {
            if let crate::boundary::Motion::Rotation { centre, .. } = g.motion {
                let reach = g
                    .start
                    .iter()
                    .map(|x| (*x - centre).length())
                    .fold(0.0, f64::max);
                v = v.max(g.motion.max_speed(reach));
            } else {
                v = v.max(g.motion.max_speed(0.0));
            }
        }
        v
    }

    // ---------------------------------------------------------------- stepping

    pub(crate) fn initialise(&mut self) {
        self.drive(0.0);
        self.neighbor.invalidate();
        self.compute_forces();
        self.pending_error = None;
        self.integrator.setup(&self.particles, self.dt);
    }

    fn drive(&mut self, t: f64) {
        let p = &mut self.particles;
        // Dense indices of all members, group after group (`u32::MAX`: removed), looked
        // up again only after insertions or removals.
        if self.drive_index_edits != Some(self.edits) {
            self.drive_index.clear();
            for g in &self.groups {
                self.drive_index.extend(
                    g.members
                        .iter()
                        .map(|id| p.index(*id).map_or(u32::MAX, |i| i as u32)),
                );
            }
            self.drive_index_edits = Some(self.edits);
        }
        let mut rest = &self.drive_index[..];
        for g in &self.groups {
            let placement = g.motion.at(t);
            let (index, tail) = rest.split_at(g.members.len());
            rest = tail;
            for (&i, start) in index.iter().zip(&g.start) {
                if i == u32::MAX {
                    continue;
                }
                let (x, v, w) = placement.place(*start);
                let i = i as usize;
                p.pos[i] = x;
                p.vel[i] = v;
                p.spin[i] = w;
            }
        }
    }

    /// Advances the simulation by one time step (see the [module docs](self) for the
    /// stage order).
    ///
    /// # Errors
    /// [`StepError::NonFinite`] naming the first particle whose state became non-finite,
    /// [`StepError::Interpenetration`] when two particles overlap by more than the smaller
    /// radius, [`StepError::WallPenetration`] when a particle penetrates a wall by more than
    /// its radius, [`StepError::TooFast`] when a particle moves more than half the smallest
    /// radius in one step, [`StepError::TimeOverflow`] when `t + dt` is not finite, or an
    /// error of the breakage model.
    pub fn step(&mut self) -> Result<(), StepError> {
        let t_new = self.time + self.dt;
        if !t_new.is_finite() {
            return Err(StepError::TimeOverflow {
                step: self.step,
                time: self.time,
                dt: self.dt,
            });
        }
        self.integrator.predict(&mut self.particles, self.dt);
        self.drive(t_new);
        self.time = t_new;
        self.step += 1;
        self.compute_forces();
        let finite = self
            .integrator
            .correct_and_check(&mut self.particles, self.dt);
        if let Some(b) = self.neighbor.periodic().copied() {
            wrap_positions(&b, &mut self.particles);
        }
        if let Some(e) = self.pending_error.take() {
            return Err(e);
        }
        let edits = self.edits;
        let (model, mut scene) = self.scene_and_model();
        model.after_step(&mut scene)?;
        if !finite {
            self.find_non_finite()
        } else if self.edits != edits {
            // The model inserted or removed particles: check them all.
            self.check_finite()
        } else {
            Ok(())
        }
    }

    /// Takes `n` steps.
    ///
    /// # Errors
    /// The first [`StepError`].
    pub fn run_steps(&mut self, n: u64) -> Result<(), StepError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Runs for (at least) `duration` of simulated time: `ceil(duration / dt)` steps.
    ///
    /// # Errors
    /// [`StepError::InvalidDuration`] for a duration that is not a number, negative, or
    /// longer than [`MAX_RUN_STEPS`] steps (2^53: beyond it neither the step count nor the
    /// time sum `t + dt` is exact, and the run would not end in any useful time); then no
    /// step is taken. Otherwise the first [`StepError`] of the run.
    pub fn run_for(&mut self, duration: f64) -> Result<(), StepError> {
        let bad = |expected| StepError::InvalidDuration {
            duration,
            dt: self.dt,
            expected,
        };
        if duration.is_nan() {
            return Err(bad("a number"));
        }
        if duration < 0.0 {
            return Err(bad("a duration >= 0"));
        }
        let n = (duration / self.dt).ceil();
        if n.is_nan() || n > MAX_RUN_STEPS as f64 {
            return Err(bad("at most 2^53 steps (see Simulation::run_for)"));
        }
        self.run_steps(n as u64)
    }

    fn check_finite(&self) -> Result<(), StepError> {
        let p = &self.particles;
        if p.all_finite() {
            return Ok(());
        }
        self.find_non_finite()
    }

    /// The first particle whose position, velocity, spin or force is not finite (`Ok` when
    /// none is: a finiteness sum can overflow on finite values).
    fn find_non_finite(&self) -> Result<(), StepError> {
        let p = &self.particles;
        for i in 0..p.len() {
            let quantity = if !p.pos[i].is_finite() {
                "position"
            } else if !p.vel[i].is_finite() {
                "velocity"
            } else if !p.spin[i].is_finite() {
                "spin"
            } else if !p.force[i].is_finite() {
                "force"
            } else {
                continue;
            };
            return Err(StepError::NonFinite {
                particle: p.id[i],
                step: self.step,
                time: self.time,
                quantity,
            });
        }
        Ok(())
    }

    /// Brings the pair list up to date and evaluates all forces and torques at the current
    /// state (stages 3 and 4).
    pub(crate) fn compute_forces(&mut self) {
        // Serial build: one pass in list order; `parallel`: owner chunks, the same bits for
        // any number of threads (see `owned`).
        let deep = self.pair_forces_serial();
        let p = &self.particles;
        if let (Some((i, j, overlap)), None) = (deep, &self.pending_error) {
            self.pending_error = Some(StepError::Interpenetration {
                a: p.id[i],
                b: p.id[j],
                step: self.step,
                time: self.time,
                overlap,
            });
        }
        if !self.walls.is_empty() {
            self.wall_forces();
        }
    }

    /// Gravity, the pair list's update and pair forces; returns the first pair (in list
    /// order) that overlaps by more than the smaller radius.
    ///
    /// The pass that resets forces to gravity also runs the list's half-skin displacement
    /// test, so the positions are streamed once for both.
    fn pair_forces_serial(&mut self) -> Option<(usize, usize, f64)> {
        let p = &mut self.particles;
        let n = p.len();
        let gravity = self.gravity;
        let rows = p.force[..n]
            .iter_mut()
            .zip(&mut p.torque[..n])
            .zip(&p.mass[..n])
            .zip(&p.flags[..n]);
        let reset = |(((f, t), m), flags): ResetRow<'_, D>| {
            *f = if flags.is_driven() {
                D::Vector::ZERO
            } else {
                gravity * *m
            };
            *t = D::Angular::ZERO;
        };
        // The same pass finds the largest squared speed for the step guard
        // (`StepError::TooFast`): one more column streamed, no extra sweep.
        let vel = &p.vel[..n];
        let mut v2max: f64 = 0.0;
        // With a periodic box the displacement test is a pass of its own (minimum images:
        // a particle that wrapped has not jumped), so that this loop stays as it is.
        let periodic = self.neighbor.periodic().is_some();
        let fused = if periodic {
            None
        } else {
            self.neighbor.displacement_reference(n)
        };
        let mut moved = match fused {
            Some((reference, limit)) => {
                let mut moved = false;
                for ((row, (x, r)), v) in rows.zip(p.pos[..n].iter().zip(reference)).zip(vel) {
                    reset(row);
                    moved |= (*x - *r).length_squared() > limit;
                    v2max = max_plain(v2max, v.length_squared());
                }
                moved
            }
            None => {
                for (row, v) in rows.zip(vel) {
                    reset(row);
                    v2max = max_plain(v2max, v.length_squared());
                }
                true
            }
        };
        if periodic {
            moved = self.neighbor.needs_rebuild(p);
        }
        if moved {
            self.neighbor.rebuild(p);
        }
        let reach = 0.5 * self.neighbor.min_radius();
        if v2max * self.dt * self.dt > reach * reach {
            self.note_too_fast(reach);
        }
        #[cfg(feature = "parallel")]
        return self.pair_forces_owned();
        #[cfg(not(feature = "parallel"))]
        if periodic {
            self.pair_forces_list_order::<true>()
        } else {
            self.pair_forces_list_order::<false>()
        }
    }

    /// The serial build's pair loop: one pass in list order, each contribution added to both
    /// partners at once (5-7 % fewer instructions than the owner-chunk loop of the
    /// `parallel` feature, whose sums are ordered differently, so the two builds agree to
    /// rounding, not to the bit).
    #[cfg(not(feature = "parallel"))]
    fn pair_forces_list_order<const PERIODIC: bool>(&mut self) -> Option<(usize, usize, f64)> {
        let p = &mut self.particles;
        let n = p.len();
        let cols = kernel::columns!(p, n);
        // `None` in the non-periodic loop: the field is then dead code.
        let periodic = if PERIODIC {
            self.neighbor.periodic().copied()
        } else {
            None
        };
        let ctx = kernel::Context {
            law: &self.law,
            breakage: &self.breakage,
            dt: self.dt,
            lever_arm: self.lever_arm,
            periodic: periodic.as_ref(),
        };
        let mut deep = None;
        let (force, torque) = (&mut p.force[..n], &mut p.torque[..n]);
        for e in self.neighbor.pairs_mut() {
            if let Some(out) = kernel::pair::<D, L, B, PERIODIC>(e, &cols, &ctx) {
                let (i, j) = (e.i as usize, e.j as usize);
                if out.deep {
                    note_first(&mut deep, (i, j, out.overlap));
                }
                force[i] += out.force;
                force[j] -= out.force;
                torque[i] += out.torque_i;
                torque[j] += out.torque_j;
            }
        }
        deep
    }

    /// Records [`StepError::TooFast`] for the first particle that moves more than `limit`
    /// per step (the rare path of the guard in [`Self::pair_forces_serial`]).
    #[cold]
    #[inline(never)]
    fn note_too_fast(&mut self, limit: f64) {
        let p = &self.particles;
        let Some(i) = (0..p.len()).find(|&i| p.vel[i].length() * self.dt > limit) else {
            return;
        };
        let speed = p.vel[i].length();
        self.pending_error = Some(StepError::TooFast {
            particle: p.id[i],
            speed,
            displacement: speed * self.dt,
            limit,
            step: self.step,
            time: self.time,
        });
    }

    fn wall_forces(&mut self) {
        if self.structure_changed {
            // Dense indices moved: translate stored contacts through their ids.
            let p = &self.particles;
            self.wall_contacts.retain_mut(|c| match p.index(c.id) {
                Some(i) => {
                    c.particle = i as u32;
                    true
                }
                None => false,
            });
            self.wall_contacts.sort_by_key(|c| (c.particle, c.wall));
            self.structure_changed = false;
        }
        std::mem::swap(&mut self.wall_contacts, &mut self.wall_scratch);
        self.wall_contacts.clear();
        let mut old = 0usize;
        let p = &mut self.particles;
        let t = self.time;
        // First wall contact deeper than the particle's radius (unresolved: see
        // `StepError::WallPenetration`).
        let mut deep: Option<(usize, usize, f64)> = None;
        for i in 0..p.len() {
            if p.flags[i].is_driven() {
                continue;
            }
            for (w, wall) in self.walls.iter().enumerate() {
                let Some(touch) = wall.touch(t, p.pos[i], p.radius[i]) else {
                    continue;
                };
                if touch.overlap > p.radius[i] && deep.is_none() {
                    deep = Some((i, w, touch.overlap));
                }
                let key = (i as u32, w as u32);
                while old < self.wall_scratch.len()
                    && (self.wall_scratch[old].particle, self.wall_scratch[old].wall) < key
                {
                    old += 1;
                }
                let (mut history, mut state) = (L::History::default(), B::PairState::default());
                if old < self.wall_scratch.len()
                    && (self.wall_scratch[old].particle, self.wall_scratch[old].wall) == key
                {
                    history = self.wall_scratch[old].history;
                    state = self.wall_scratch[old].state;
                }
                let g: ContactGeometry<D> = wall_geometry::<D>(
                    touch.normal,
                    touch.overlap,
                    (p.vel[i], p.spin[i]),
                    touch.surface_velocity,
                    p.radius[i],
                    p.mass[i],
                    self.dt,
                );
                let mut f: ContactForce<D> = self.law.force(&g, &mut history);
                self.breakage.modify_force(&mut state, &g, &mut f);
                p.force[i] += g.normal * f.normal + f.tangential;
                p.torque[i] -=
                    D::cross(g.normal, f.tangential) * self.lever_arm.length(g.radius_i, g.overlap);
                if L::HAS_TORQUE {
                    // The couple's reaction -M acts on the wall (see `boundary::wall_load`).
                    let k = RollingKinematics::wall(
                        p.spin[i],
                        p.radius[i],
                        p.mass[i],
                        wall.angular_velocity(t),
                    );
                    p.torque[i] += self.law.torque(&g, &k, &mut history, &f);
                }
                self.wall_contacts.push(WallContact {
                    particle: i as u32,
                    wall: w as u32,
                    history,
                    state,
                    normal_force: f.normal,
                    id: p.id[i],
                });
            }
        }
        if let Some((i, wall, overlap)) = deep {
            if self.pending_error.is_none() {
                self.pending_error = Some(StepError::WallPenetration {
                    particle: p.id[i],
                    wall,
                    step: self.step,
                    time: self.time,
                    overlap,
                });
            }
        }
    }

    // ---------------------------------------------------------------- observers

    /// Elastic energy stored in all touching contacts (particle pairs and walls).
    #[must_use]
    pub fn elastic_energy(&self) -> f64 {
        let mut e = 0.0;
        let p = &self.particles;
        self.for_each_contact(|_, _, g, h, _| {
            e += self.law.stored_energy(g, h);
        });
        let _ = p;
        e
    }

    /// Gravitational potential energy `-sum m g . x` of free particles.
    #[must_use]
    pub fn gravitational_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .filter(|&i| !p.flags[i].is_driven())
            .map(|i| -p.mass[i] * self.gravity.dot(p.pos[i]))
            .sum()
    }

    /// Kinetic plus elastic plus gravitational energy.
    #[must_use]
    pub fn total_energy(&self) -> f64 {
        self.particles.kinetic_energy() + self.elastic_energy() + self.gravitational_energy()
    }

    /// `(x_i, x_j)` with `x_j` replaced by its image nearest to `x_i` in a periodic box.
    #[inline]
    fn image_pair(&self, xi: D::Vector, xj: D::Vector) -> (D::Vector, D::Vector) {
        match self.neighbor.periodic() {
            Some(b) => (xi, xi - b.min_image(xi - xj)),
            None => (xi, xj),
        }
    }

    /// The periodic box ([`SimulationBuilder::periodic`]); `None` without periodic axes.
    #[must_use]
    pub fn periodic(&self) -> Option<&crate::periodic::PeriodicBox<D>> {
        self.neighbor.periodic()
    }

    /// Calls `f(a, partner, geometry, history)` for every touching contact at the current
    /// state, with the stored history (read-only).
    fn for_each_contact(
        &self,
        mut f: impl FnMut(usize, Partner, &ContactGeometry<D>, &L::History, &B::PairState),
    ) {
        let p = &self.particles;
        if !self.neighbor.needs_rebuild(p) {
            for e in self.neighbor.pairs() {
                let (i, j) = (e.i as usize, e.j as usize);
                if let Some(g) = pair_geometry::<D>(
                    self.image_pair(p.pos[i], p.pos[j]),
                    (p.vel[i], p.vel[j]),
                    (p.spin[i], p.spin[j]),
                    (p.radius[i], p.radius[j]),
                    (p.inv_mass[i], p.inv_mass[j]),
                    self.dt,
                ) {
                    f(i, Partner::Particle(j), &g, &e.history, &e.state);
                }
            }
        } else {
            // The stored list is stale (an edit, or a move beyond half the skin since the
            // last rebuild): list the pairs afresh and find their stored history by ids.
            let key = |a: ParticleId, b: ParticleId| {
                (u64::from(a.0.min(b.0)) << 32) | u64::from(a.0.max(b.0))
            };
            let mut stored: Vec<(u64, L::History, B::PairState)> = self
                .neighbor
                .pairs()
                .iter()
                .filter(|e| e.touching)
                .filter_map(|e| {
                    self.neighbor
                        .ids_of(e)
                        .map(|(a, b)| (key(a, b), e.history, e.state))
                })
                .collect();
            stored.sort_by_key(|s| s.0);
            let mut list: NeighborList<D, (), ()> =
                NeighborList::new(0.0).with_periodic(self.neighbor.periodic().copied());
            list.rebuild(p);
            for e in list.pairs() {
                let (i, j) = (e.i as usize, e.j as usize);
                if let Some(g) = pair_geometry::<D>(
                    self.image_pair(p.pos[i], p.pos[j]),
                    (p.vel[i], p.vel[j]),
                    (p.spin[i], p.spin[j]),
                    (p.radius[i], p.radius[j]),
                    (p.inv_mass[i], p.inv_mass[j]),
                    self.dt,
                ) {
                    let (h, st) = stored
                        .binary_search_by_key(&key(p.id[i], p.id[j]), |s| s.0)
                        .map_or_else(
                            |_| (L::History::default(), B::PairState::default()),
                            |k| (stored[k].1, stored[k].2),
                        );
                    f(i, Partner::Particle(j), &g, &h, &st);
                }
            }
        }
        for c in &self.wall_contacts {
            // Dense indices of wall contacts are stale after an edit: go through the id.
            let Some(i) = p.index(c.id) else {
                continue;
            };
            if let Some(touch) = self.walls[c.wall as usize].touch(self.time, p.pos[i], p.radius[i])
            {
                let g = wall_geometry::<D>(
                    touch.normal,
                    touch.overlap,
                    (p.vel[i], p.spin[i]),
                    touch.surface_velocity,
                    p.radius[i],
                    p.mass[i],
                    self.dt,
                );
                f(i, Partner::Wall(c.wall as usize), &g, &c.history, &c.state);
            }
        }
    }

    /// A snapshot of the current state with every touching contact and its forces
    /// (recomputed from the stored history and breakage state without changing them, with
    /// the breakage model's force hook applied as in the step, so that twin fragments report
    /// their Eq. 19-20 force and not the spring force of their artificial overlap).
    #[must_use]
    pub fn frame(&self) -> Frame<D> {
        let p = &self.particles;
        let mut contacts = Vec::new();
        self.for_each_contact(|a, b, g, h, st| {
            let (mut h, mut st) = (*h, *st);
            let mut f = self.law.force(g, &mut h);
            self.breakage.modify_force(&mut st, g, &mut f);
            contacts.push(FrameContact {
                a,
                b,
                normal: g.normal,
                overlap: g.overlap,
                normal_force: f.normal,
                tangential_force: f.tangential,
            });
        });
        Frame {
            time: self.time,
            ids: p.id.clone(),
            positions: p.pos.clone(),
            velocities: p.vel.clone(),
            spins: p.spin.clone(),
            radii: p.radius.clone(),
            masses: p.mass.clone(),
            flags: p.flags.clone(),
            contacts,
        }
    }
}

/// The longest run [`Simulation::run_for`] accepts, in steps (2^53, the largest count an
/// `f64` represents exactly).
pub const MAX_RUN_STEPS: u64 = 1 << 53;

/// What sets the stability limit (see [`Simulation::stability_limit`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Bound {
    /// The integrator's bound on the stiffest contact's spring.
    Spring,
    /// The normal dashpot.
    GammaN,
    /// The tangential (slip) dashpot.
    GammaT,
    /// A tenth of the smallest radius per step at the fastest boundary.
    Boundary,
}

impl Bound {
    /// The reason of [`ConfigError::TimeStepTooLarge`].
    pub(crate) fn reason(self) -> &'static str {
        match self {
            Self::Spring => "integrator stability on the stiffest contact",
            Self::GammaN => "integrator stability of the normal dashpot (gamma_n)",
            Self::GammaT => "integrator stability of the tangential dashpot (gamma_t)",
            Self::Boundary => "boundary speed: at most a tenth of the smallest radius per step",
        }
    }
    /// The contact that sets the bound, for the bounds that depend on a contact's mass
    /// (the spring, alone or with the normal dashpot); `None` for the others.
    pub(crate) fn contact<D: Dim, L: ContactLaw<D>, I: Integrator<D>, B: Breakage<D>>(
        self,
        sim: &Simulation<D, L, I, B>,
    ) -> Option<LimitingContact> {
        matches!(self, Self::Spring | Self::GammaN).then(|| sim.limiting_contact())
    }
    /// The cause of [`ConfigError::TimeStepCollapsed`].
    pub(crate) fn cause(self) -> &'static str {
        match self {
            Self::Spring => "the stiffest contact",
            Self::GammaN => "gamma_n",
            Self::GammaT => "gamma_t",
            Self::Boundary => "boundary speed",
        }
    }
}

/// `a.max(b)` without `f64::max`'s NaN handling (one `maxsd`; a NaN `b` is skipped, and
/// the non-finite check of the step catches NaN velocities anyway). Measured with
/// cachegrind on the drum scene: `f64::max` in the force-reset pass cost 3.6 % of all
/// instructions.
#[inline(always)]
fn max_plain(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// Wraps the free particles' positions into the periodic box (driven particles follow their
/// motion law). The integrators' other per-particle state (Gear 6 derivatives, Verlet
/// half-step velocities) does not depend on the origin, so only the position moves.
fn wrap_positions<D: Dim>(b: &crate::periodic::PeriodicBox<D>, p: &mut Particles<D>) {
    for (x, flags) in p.pos.iter_mut().zip(&p.flags) {
        if !flags.is_driven() && !b.contains(*x) {
            *x = b.wrap(*x);
        }
    }
}

/// Keeps the first of a rare event (a deep overlap) out of the force loop's hot path.
#[cold]
#[inline(never)]
fn note_first<T>(first: &mut Option<T>, event: T) {
    if first.is_none() {
        *first = Some(event);
    }
}

/// One particle's force, torque, mass and flags in the force reset of the serial loop.
type ResetRow<'a, D> = (
    (
        (&'a mut <D as Dim>::Vector, &'a mut <D as Dim>::Angular),
        &'a f64,
    ),
    &'a crate::particles::Flags,
);

#[allow(dead_code)]
fn assert_send_sync() {
    fn check<T: Send + Sync>() {}
    check::<Simulation<crate::D2, crate::PaperLaw, crate::Gear6<crate::D2>>>();
    check::<Simulation<crate::D3, crate::CundallStrack, crate::VelocityVerlet<crate::D3>>>();
}
