//! [`WeibullBreakage`]: the paper's breakage model composed from a Weibull strength, a
//! fragmenter, the twin transient, a sieve and an optional feed.

use super::decision::{DecisionRule, ParticlePeaks};
use super::events::{
    Balance, BreakageEvent, EventLog, Fracture, Fragment, Insertion, Removal, RemovalReason,
};
use super::fragment::{mass_fraction, second_radius, Fragmenter, RosinRammler};
use super::milling::{is_free, FeedRecipe};
use super::twin::{BreakPairState, TwinTransient};
use super::weibull::Weibull;
use super::Breakage;
use crate::contact::{pair_geometry, wall_geometry, ContactForce, ContactGeometry, ContactLaw};
use crate::dim::{Dim, VectorOps};
use crate::error::{positive, ConfigError, StepError};
use crate::integrate::Integrator;
use crate::particles::{ParticleId, ParticleSpec};
use crate::sim::Simulation;
use rand::Rng;

/// Default sieve radius in CGS (cm): fragments below 0.02 cm (a fifth of the paper's
/// grain radius, 4 % of its mass) are removed as dust.
pub const DEFAULT_SIEVE_RADIUS_CGS: f64 = 0.02;

/// A contact whose rising force broke a particle this step.
#[derive(Clone, Copy, Debug)]
struct Candidate<D: Dim> {
    id: ParticleId,
    force: f64,
    normal: D::Vector,
}

/// The paper's breakage model (sections 2.2, 3, 3.1, 3.2).
///
/// - **Decision** (MODEL.md section 4; the paper's reading (b), [`DecisionRule::PerContact`],
///   the default; [`Self::with_rule`] selects reading (a), one draw per particle at the
///   largest force acting on it, see [`DecisionRule`]): every touching contact (particle pairs and walls) is
///   an independent stress source. Each contact keeps the peak normal force it reached
///   ([`BreakPairState::peak`]); when its force rises from `F_peak` to `F`, each breakable
///   partner of radius `R` breaks with the conditional probability
///   `1 - (1 - P(R, F)) / (1 - P(R, F_peak))` ([`Weibull::conditional_probability`]). The
///   probability to break during a contact whose force reaches `F_max` is then `P(R, F_max)`
///   for any time step. A new contact starts from `F_peak = 0`. Driven and unbreakable
///   particles never break. The mutual contact of twin fragments is not a stress source
///   (its overlap is an artefact of the placement). The force is the law's normal force
///   including its dashpot. A particle chosen by several contacts in one step breaks once,
///   at the largest of their forces.
/// - **Fragments** (section 3.1): the parent of radius `R` is replaced by two disks
///   (spheres): `R_1 = x R` with `x` from the [`Fragmenter`] (default: Eq. 18), `R_2` from
///   area (volume) conservation. They are placed **across the loading direction** `n` of the
///   breaking contact: along an axis `t` perpendicular to `n` (2D: `n` rotated by +-90
///   degrees, the sign drawn at random; 3D: a random direction perpendicular to `n`), each
///   touching the parent's rim on opposite sides: `x_1 = x + t (R - R_1)`,
///   `x_2 = x - t (R - R_2)`. This is how a disk splits in diametral compression (the crack
///   runs along the loading axis) and it relieves the breaking contact.
/// - **Conservation**: the larger fragment gets mass `m x_k^2` (`x_k^3` in 3D), the smaller
///   `m` minus that (an exact floating-point subtraction, Sterbenz), so the masses sum to the
///   parent's exactly. Both fragments get the parent's velocity: linear momentum and
///   translational kinetic energy are conserved (to rounding of `m_k v`). Both keep the
///   parent's spin: the rotational energy and spin angular momentum shrink by the factor
///   `(m_1 R_1^2 + m_2 R_2^2) / (m R^2)`; the loss is in the event's balance. The centre of
///   mass moves by `|m_1 (R - R_1) - m_2 (R - R_2)| / m` along `t` (at most `R/4`).
/// - **Twin transient** (Eq. 19-20, [`TwinTransient`]) between the two fragments until
///   their first complete separation. When a fragment breaks again before that, its
///   fragments inherit the twin relation with the old partner (they lie inside the broken
///   fragment, so they overlap the partner just as artificially).
/// - **Sieve**: a fragment with `R_k <` [`Self::sieve_radius`] is not inserted; its mass is
///   booked as dust (a [`Removal`] event). The sieve radius is reported to the builder as
///   the scene's smallest radius, so the time step is chosen for the stiffest fragments.
/// - **Feed** (optional, [`FeedRecipe`]): when the booked mass reaches a raw particle's
///   mass, a raw particle is inserted at a free place and its mass debited. Mass in the
///   scene plus booked mass is constant to rounding.
/// - **Event log** ([`EventLog`]): every fracture, removal and insertion with its balance.
///
/// # Examples
/// ```
/// use grist::prelude::*;
/// use grist::breakage::WeibullBreakage;
/// use glam::DVec2;
///
/// let model = WeibullBreakage::<D2>::paper_cgs();
/// let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
///     .breakage(model)
///     .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
///     .build()?;
/// // The sieve radius (0.02 cm) sets the time step, not the 0.1 cm grain.
/// assert!(sim.dt() < 1e-6);
/// let ev = WeibullBreakage::fracture(&mut sim, grist::ParticleId(0), DVec2::Y, 0.0)?;
/// assert_eq!(ev.balance.mass, 0.0);
/// assert_eq!(sim.breakage().log().totals().fractures, 1);
/// # Ok::<(), grist::Error>(())
/// ```
#[derive(Clone, Debug)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound(
        serialize = "F: serde::Serialize",
        deserialize = "F: serde::Deserialize<'de>"
    ))
)]
pub struct WeibullBreakage<D: Dim, F: Fragmenter = RosinRammler> {
    strength: Weibull,
    fragmenter: F,
    twin: TwinTransient,
    sieve_radius: f64,
    feed: Option<FeedRecipe<D>>,
    log: EventLog<D>,
    booked_mass: f64,
    failed_feed_steps: u64,
    /// Scratch of the step's decision (cleared before use).
    #[cfg_attr(feature = "serde", serde(skip))]
    candidates: Vec<Candidate<D>>,
    /// Twin relations seeded since the last step's decision (not yet in the pair list).
    seeded: Vec<(ParticleId, ParticleId)>,
    rule: DecisionRule,
    /// Reading (a) only: per-particle peaks (state: saved in checkpoints).
    particle_peaks: ParticlePeaks,
    /// Reading (a) only: this step's largest force per particle and its normal (scratch).
    #[cfg_attr(feature = "serde", serde(skip))]
    load: Vec<(f64, D::Vector)>,
}

impl<D: Dim> WeibullBreakage<D, RosinRammler> {
    /// The paper's model with the crate's CGS defaults: [`Weibull::paper_cgs`] (Eq. 15,
    /// `z = 2`, 63 % failure of a 0.1 cm grain at 5000 dyn), [`RosinRammler::paper`]
    /// (Eq. 18), [`TwinTransient::paper_cgs`] (`Y = 8e6`, `gamma_N = 800`,
    /// `epsilon = 0.1 dyn`), sieve radius [`DEFAULT_SIEVE_RADIUS_CGS`] (0.02 cm), no feed.
    #[must_use]
    pub fn paper_cgs() -> Self {
        Self::from_valid_parts(
            Weibull::paper_cgs(),
            RosinRammler::paper(),
            TwinTransient::paper_cgs(),
            DEFAULT_SIEVE_RADIUS_CGS,
        )
    }
}

impl<D: Dim, F: Fragmenter> WeibullBreakage<D, F> {
    /// A model from its parts; `sieve_radius` (length) is the smallest fragment kept.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] naming the bad parameter of the strength
    /// (`weibull c`, `weibull z`), the fragmenter, the twin transient, or `sieve radius`
    /// (not finite and > 0).
    pub fn new(
        strength: Weibull,
        fragmenter: F,
        twin: TwinTransient,
        sieve_radius: f64,
    ) -> Result<Self, ConfigError> {
        Weibull::new(strength.c, strength.z)?;
        fragmenter.validate()?;
        twin.validate()?;
        positive("sieve radius", sieve_radius)?;
        Ok(Self::from_valid_parts(
            strength,
            fragmenter,
            twin,
            sieve_radius,
        ))
    }

    /// A model from parts already validated, without feed and with an empty log.
    fn from_valid_parts(
        strength: Weibull,
        fragmenter: F,
        twin: TwinTransient,
        sieve_radius: f64,
    ) -> Self {
        Self {
            strength,
            fragmenter,
            twin,
            sieve_radius,
            feed: None,
            log: EventLog::default(),
            booked_mass: 0.0,
            failed_feed_steps: 0,
            candidates: Vec::new(),
            seeded: Vec::new(),
            rule: DecisionRule::default(),
            particle_peaks: ParticlePeaks::default(),
            load: Vec::new(),
        }
    }

    /// Replaces the strength law.
    ///
    /// # Errors
    /// As [`Weibull::new`].
    pub fn with_strength(mut self, strength: Weibull) -> Result<Self, ConfigError> {
        self.strength = Weibull::new(strength.c, strength.z)?;
        Ok(self)
    }

    /// Replaces the fragmenter.
    ///
    /// # Errors
    /// The fragmenter's own validation error.
    pub fn with_fragmenter<F2: Fragmenter>(
        self,
        fragmenter: F2,
    ) -> Result<WeibullBreakage<D, F2>, ConfigError> {
        fragmenter.validate()?;
        Ok(WeibullBreakage {
            strength: self.strength,
            fragmenter,
            twin: self.twin,
            sieve_radius: self.sieve_radius,
            feed: self.feed,
            log: self.log,
            booked_mass: self.booked_mass,
            failed_feed_steps: self.failed_feed_steps,
            candidates: Vec::new(),
            seeded: Vec::new(),
            rule: self.rule,
            particle_peaks: self.particle_peaks,
            load: Vec::new(),
        })
    }

    /// Sets the reading of the fracture rule ([`DecisionRule`]; default
    /// [`DecisionRule::PerContact`]).
    #[must_use]
    pub fn with_rule(mut self, rule: DecisionRule) -> Self {
        self.rule = rule;
        self
    }

    /// The reading of the fracture rule in use.
    #[must_use]
    pub fn rule(&self) -> DecisionRule {
        self.rule
    }

    /// Replaces the twin-transient parameters.
    ///
    /// # Errors
    /// As [`TwinTransient::validate`].
    pub fn with_twin(mut self, twin: TwinTransient) -> Result<Self, ConfigError> {
        twin.validate()?;
        self.twin = twin;
        Ok(self)
    }

    /// Sets the sieve radius (length): fragments below it are removed and booked.
    ///
    /// # Errors
    /// `sieve radius` not finite and > 0, or not below the feed radius.
    pub fn with_sieve(mut self, sieve_radius: f64) -> Result<Self, ConfigError> {
        positive("sieve radius", sieve_radius)?;
        if let Some(feed) = &self.feed {
            feed.validate(sieve_radius)?;
        }
        self.sieve_radius = sieve_radius;
        Ok(self)
    }

    /// Enables continuous operation: sieve radius plus feed recipe.
    ///
    /// # Errors
    /// As [`FeedRecipe::validate`] (e.g. `sieve radius` not below the feed radius).
    pub fn with_milling(
        mut self,
        sieve_radius: f64,
        feed: FeedRecipe<D>,
    ) -> Result<Self, ConfigError> {
        positive("sieve radius", sieve_radius)?;
        feed.validate(sieve_radius)?;
        self.sieve_radius = sieve_radius;
        self.feed = Some(feed);
        Ok(self)
    }

    /// The strength law.
    #[must_use]
    pub fn strength(&self) -> &Weibull {
        &self.strength
    }
    /// The fragmenter.
    #[must_use]
    pub fn fragmenter(&self) -> &F {
        &self.fragmenter
    }
    /// The twin-transient parameters.
    #[must_use]
    pub fn twin(&self) -> &TwinTransient {
        &self.twin
    }
    /// The sieve radius (length).
    #[must_use]
    pub fn sieve_radius(&self) -> f64 {
        self.sieve_radius
    }
    /// The feed recipe, if continuous operation is on.
    #[must_use]
    pub fn feed(&self) -> Option<&FeedRecipe<D>> {
        self.feed.as_ref()
    }
    /// Mass removed by the sieve and not yet replaced by the feed (mass units).
    #[must_use]
    pub fn booked_mass(&self) -> f64 {
        self.booked_mass
    }
    /// The event log.
    #[must_use]
    pub fn log(&self) -> &EventLog<D> {
        &self.log
    }
    /// The event log, mutable (to drain it).
    pub fn log_mut(&mut self) -> &mut EventLog<D> {
        &mut self.log
    }

    /// Breaks particle `id` now, as if a contact with unit loading direction
    /// `loading_normal` (from the partner to the particle) had reached `peak_force`;
    /// returns the logged fracture. Used by the step's decision, and available for scripted
    /// breaks. Works on unbreakable particles too (the caller decides).
    ///
    /// # Errors
    /// [`ConfigError::UnknownParticle`] for an id that is not live,
    /// [`ConfigError::InvalidParameter`] for a driven particle.
    pub fn fracture<L: ContactLaw<D>, I: Integrator<D>>(
        sim: &mut Simulation<D, L, I, Self>,
        id: ParticleId,
        loading_normal: D::Vector,
        peak_force: f64,
    ) -> Result<Fracture<D>, ConfigError> {
        let idx = sim
            .particles
            .index(id)
            .ok_or(ConfigError::UnknownParticle(id))?;
        if sim.particles.flags[idx].is_driven() {
            return Err(ConfigError::InvalidParameter {
                name: "fracture particle",
                value: f64::from(id.0),
                expected: "a free (not driven) particle",
            });
        }
        let p = &sim.particles;
        let (x, v, w) = (p.pos[idx], p.vel[idx], p.spin[idx]);
        let (r, m, material) = (p.radius[idx], p.mass[idx], p.material[idx]);
        let normal = unit_or_fallback::<D>(loading_normal);

        // Sizes and masses.
        let ratio = sim.breakage.fragmenter.sample_ratio(&mut sim.rng);
        let r1 = ratio * r;
        let r2 = second_radius::<D>(r, r1);
        let (m1, m2) = if r1 >= r2 {
            let m1 = m * mass_fraction::<D>(ratio);
            (m1, m - m1)
        } else {
            let m2 = m * mass_fraction::<D>(r2 / r);
            (m - m2, m2)
        };
        let t = across::<D, _>(normal, &mut sim.rng);
        let x1 = x + t * (r - r1);
        let x2 = x - t * (r - r2);

        // Contacts of the parent before the edit: partners, their law history, twin flags.
        let mut partners: Vec<(usize, L::History, bool)> = Vec::new();
        let mut twins: Vec<ParticleId> = Vec::new();
        for e in sim.neighbor.pairs() {
            let Some((a, b)) = sim.neighbor.ids_of(e) else {
                continue;
            };
            let other = if a == id {
                b
            } else if b == id {
                a
            } else {
                continue;
            };
            if e.state.twin {
                twins.push(other);
            }
            if let Some(j) = sim.particles.index(other) {
                partners.push((j, e.history, e.state.twin));
            }
        }
        // Twin relations seeded since the last rebuild (fractures earlier in this step or
        // scripted ones) are not in the pair list yet.
        for &(a, b) in &sim.breakage.seeded {
            if a == id {
                twins.push(b);
            } else if b == id {
                twins.push(a);
            }
        }
        twins.sort_unstable();
        twins.dedup();
        let p = &sim.particles;
        let law = &sim.law;
        let dt = sim.dt;
        let geom = |xa: D::Vector, ra: f64, ma: f64, j: usize| -> Option<ContactGeometry<D>> {
            pair_geometry::<D>(
                (xa, p.pos[j]),
                (v, p.vel[j]),
                (w, p.spin[j]),
                (ra, p.radius[j]),
                (1.0 / ma, p.inv_mass[j]),
                dt,
            )
        };
        let mut e_before = 0.0;
        let mut e_after = 0.0;
        for j in 0..p.len() {
            if j == idx {
                continue;
            }
            let Some(g) = geom(x, r, m, j) else {
                continue;
            };
            let known = partners.iter().find(|q| q.0 == j);
            if known.is_some_and(|q| q.2) {
                continue; // twin overlap: not elastic energy of the model
            }
            let h = known.map_or_else(L::History::default, |q| q.1);
            e_before += law.stored_energy(&g, &h);
            for (xk, rk, mk) in [(x1, r1, m1), (x2, r2, m2)] {
                if let Some(gk) = geom(xk, rk, mk, j) {
                    e_after += law.stored_energy(&gk, &L::History::default());
                }
            }
        }
        for (wi, wall) in sim.walls.iter().enumerate() {
            let h = sim
                .wall_contacts
                .iter()
                .find(|c| c.id == id && c.wall as usize == wi)
                .map_or_else(L::History::default, |c| c.history);
            let wg = |xa: D::Vector, ra: f64, ma: f64| {
                wall.touch(sim.time, xa, ra).map(|touch| {
                    wall_geometry::<D>(
                        touch.normal,
                        touch.overlap,
                        (v, w),
                        touch.surface_velocity,
                        ra,
                        ma,
                        dt,
                    )
                })
            };
            if let Some(g) = wg(x, r, m) {
                e_before += law.stored_energy(&g, &h);
            }
            for (xk, rk, mk) in [(x1, r1, m1), (x2, r2, m2)] {
                if let Some(gk) = wg(xk, rk, mk) {
                    e_after += law.stored_energy(&gk, &L::History::default());
                }
            }
        }

        // Balance.
        let inertia = |mass: f64, radius: f64| D::INERTIA_FACTOR * mass * radius * radius;
        let ke = |mass: f64, radius: f64| {
            0.5 * mass * v.length_squared() + 0.5 * inertia(mass, radius) * w.length_squared()
        };
        let balance = Balance {
            mass: (m1 + m2) - m,
            momentum: (v * m1 + v * m2) - v * m,
            kinetic_energy: (ke(m1, r1) + ke(m2, r2)) - ke(m, r),
            released_elastic_energy: e_before - e_after,
        };

        // Edit the scene.
        let time = sim.time;
        sim.remove(id)?;
        let sieve = sim.breakage.sieve_radius;
        let mut fragments = [(x1, r1, m1), (x2, r2, m2)].map(|(xk, rk, mk)| Fragment {
            id: None,
            radius: rk,
            mass: mk,
            position: xk,
        });
        for f in &mut fragments {
            if f.radius >= sieve {
                let spec = ParticleSpec::new(f.position, f.radius)
                    .with_velocity(v)
                    .with_spin(w)
                    .with_material(material);
                f.id = Some(sim.insert_with_mass(spec, f.mass)?);
            }
        }
        let live: Vec<ParticleId> = fragments.iter().filter_map(|f| f.id).collect();
        let mut seeds: Vec<(ParticleId, ParticleId)> = Vec::new();
        if let [a, b] = live[..] {
            seeds.push((a, b));
        }
        for q in &twins {
            if sim.particles.index(*q).is_some() {
                for f in &live {
                    seeds.push((*f, *q));
                }
            }
        }
        for &(a, b) in &seeds {
            sim.seed_pair_state(a, b, BreakPairState::fresh_twin());
        }
        sim.breakage.seeded.extend(seeds);
        let event = Fracture {
            time,
            position: x,
            parent: id,
            parent_radius: r,
            parent_mass: m,
            peak_force,
            loading_normal: normal,
            fragments,
            unseparated_twins: twins
                .iter()
                .filter(|q| sim.particles.index(**q).is_some())
                .count() as u32,
            balance,
        };
        let model = &mut sim.breakage;
        model.log.add_parent_momentum((v * m).length());
        model.log.push(BreakageEvent::Fracture(event));
        for f in &fragments {
            if f.id.is_none() {
                model.booked_mass += f.mass;
                model.log.push(BreakageEvent::Removal(Removal {
                    time,
                    id: None,
                    radius: f.radius,
                    mass: f.mass,
                    position: f.position,
                    momentum: v * f.mass,
                    reason: RemovalReason::Sieve,
                }));
            }
        }
        Ok(event)
    }

    /// Draws the fracture decisions of this step (see the type's docs and
    /// [`DecisionRule`]) into `candidates`: one break per particle, at the largest force;
    /// deterministic order by id.
    fn decide<L: ContactLaw<D>, I: Integrator<D>>(sim: &mut Simulation<D, L, I, Self>) {
        sim.breakage.candidates.clear();
        match sim.breakage.rule {
            DecisionRule::PerContact => Self::decide_per_contact(sim),
            DecisionRule::PerParticleMax => Self::decide_per_particle(sim),
        }
        let model = &mut sim.breakage;
        model.candidates.sort_by(|a, b| {
            a.id.cmp(&b.id).then(
                b.force
                    .partial_cmp(&a.force)
                    .unwrap_or(std::cmp::Ordering::Equal),
            )
        });
        model.candidates.dedup_by_key(|c| c.id);
    }

    /// Reading (a): each grain's largest normal force `F_i` against its episode peak.
    fn decide_per_particle<L: ContactLaw<D>, I: Integrator<D>>(
        sim: &mut Simulation<D, L, I, Self>,
    ) {
        let model = &mut sim.breakage;
        let p = &sim.particles;
        let load = &mut model.load;
        load.clear();
        load.resize(p.len(), (0.0, D::fallback_normal()));
        let mut raise = |a: usize, f: f64, n: D::Vector| {
            if f > load[a].0 {
                load[a] = (f, n);
            }
        };
        for e in sim.neighbor.pairs() {
            if e.touching && !e.state.twin && e.normal_force > 0.0 {
                let (i, j) = (e.i as usize, e.j as usize);
                let n = unit_or_fallback::<D>(p.pos[i] - p.pos[j]);
                raise(i, e.normal_force, n);
                raise(j, e.normal_force, -n);
            }
        }
        for c in &sim.wall_contacts {
            if c.normal_force > 0.0 {
                let i = c.particle as usize;
                let n = sim.walls[c.wall as usize]
                    .touch(sim.time, p.pos[i], p.radius[i])
                    .map_or_else(D::fallback_normal, |t| t.normal);
                raise(i, c.normal_force, n);
            }
        }
        model.particle_peaks.align(&p.id);
        let strength = model.strength;
        let rng = &mut sim.rng;
        for (a, (peak, &(force, normal))) in model
            .particle_peaks
            .peaks_mut()
            .iter_mut()
            .zip(load.iter())
            .enumerate()
        {
            if force <= 0.0 {
                *peak = 0.0;
                continue;
            }
            if force <= *peak {
                continue;
            }
            if p.flags[a].is_breakable()
                && strength.breaks_on_rise::<D, _>(p.radius[a], *peak, force, rng)
            {
                model.candidates.push(Candidate {
                    id: p.id[a],
                    force,
                    normal,
                });
            }
            *peak = force;
        }
    }

    /// Reading (b): each contact's force against its own peak.
    fn decide_per_contact<L: ContactLaw<D>, I: Integrator<D>>(sim: &mut Simulation<D, L, I, Self>) {
        let model = &mut sim.breakage;
        let p = &sim.particles;
        let rng = &mut sim.rng;
        let strength = model.strength;
        let mut consider = |state: &mut BreakPairState,
                            force: f64,
                            a: usize,
                            normal: D::Vector,
                            out: &mut Vec<Candidate<D>>| {
            if p.flags[a].is_breakable()
                && strength.breaks_on_rise::<D, _>(p.radius[a], state.peak, force, rng)
            {
                out.push(Candidate {
                    id: p.id[a],
                    force,
                    normal,
                });
            }
        };
        for e in sim.neighbor.pairs_mut() {
            if !e.touching || e.state.twin || e.normal_force <= e.state.peak {
                continue;
            }
            let (i, j) = (e.i as usize, e.j as usize);
            let f = e.normal_force;
            let n = unit_or_fallback::<D>(p.pos[i] - p.pos[j]);
            consider(&mut e.state, f, i, n, &mut model.candidates);
            consider(&mut e.state, f, j, -n, &mut model.candidates);
            e.state.peak = f;
        }
        for c in &mut sim.wall_contacts {
            if c.normal_force <= c.state.peak {
                continue;
            }
            let i = c.particle as usize;
            let f = c.normal_force;
            let n = sim.walls[c.wall as usize]
                .touch(sim.time, p.pos[i], p.radius[i])
                .map_or_else(D::fallback_normal, |t| t.normal);
            consider(&mut c.state, f, i, n, &mut model.candidates);
            c.state.peak = f;
        }
    }

    /// Inserts raw particles while the booked mass covers one.
    fn feed_step<L: ContactLaw<D>, I: Integrator<D>>(
        sim: &mut Simulation<D, L, I, Self>,
    ) -> Result<(), StepError> {
        let Some(feed) = sim.breakage.feed else {
            return Ok(());
        };
        // Checked at build time (`validate_scene`); a scene cannot lose materials.
        let Some(m_raw) = sim.mass_of(feed.radius, feed.material) else {
            return Err(StepError::Edit {
                step: sim.step,
                source: ConfigError::UnknownMaterial {
                    index: sim.particles.len(),
                    material: feed.material as usize,
                    count: sim.densities.len(),
                },
            });
        };
        while sim.breakage.booked_mass >= m_raw {
            let mut found = None;
            for attempt in 1..=feed.max_attempts {
                let x = feed.region.sample(&mut sim.rng);
                if is_free(&sim.particles, &sim.walls, sim.time, x, feed.radius) {
                    found = Some((x, attempt));
                    break;
                }
            }
            let Some((x, attempts)) = found else {
                sim.breakage.failed_feed_steps += 1;
                if sim.breakage.failed_feed_steps > feed.max_failed_steps {
                    return Err(StepError::Edit {
                        step: sim.step,
                        source: ConfigError::NoFreePlace {
                            radius: feed.radius,
                            attempts: feed.max_attempts * sim.breakage.failed_feed_steps as usize,
                        },
                    });
                }
                return Ok(());
            };
            let spec = ParticleSpec::new(x, feed.radius)
                .with_velocity(feed.velocity)
                .with_material(feed.material);
            let step = sim.step;
            let id = sim
                .insert_with_mass(spec, m_raw)
                .map_err(|source| StepError::Edit { step, source })?;
            let time = sim.time;
            let model = &mut sim.breakage;
            model.failed_feed_steps = 0;
            model.booked_mass -= m_raw;
            model.log.push(BreakageEvent::Insertion(Insertion {
                time,
                id,
                radius: feed.radius,
                mass: m_raw,
                position: x,
                attempts,
            }));
        }
        Ok(())
    }
}

impl<D: Dim, F: Fragmenter> Breakage<D> for WeibullBreakage<D, F> {
    type PairState = BreakPairState;

    #[inline]
    fn modify_force(
        &self,
        state: &mut BreakPairState,
        g: &ContactGeometry<D>,
        force: &mut ContactForce<D>,
    ) {
        if state.twin {
            self.twin.apply(state, g, force);
        }
    }

    #[inline]
    fn allows_deep_overlap(&self, state: &BreakPairState) -> bool {
        state.twin
    }

    fn min_radius(&self) -> Option<f64> {
        Some(self.sieve_radius)
    }

    fn validate_scene(&self, materials: usize) -> Result<(), ConfigError> {
        match self.feed {
            Some(feed) if feed.material as usize >= materials => {
                Err(ConfigError::InvalidParameter {
                    name: "feed material",
                    value: f64::from(feed.material),
                    expected: "a material index the scene defines (SimulationBuilder::material)",
                })
            }
            _ => Ok(()),
        }
    }

    fn after_step<L: ContactLaw<D>, I: Integrator<D>>(
        sim: &mut Simulation<D, L, I, Self>,
    ) -> Result<(), StepError> {
        // The pair list was rebuilt before this step's forces: seeded twins are in it now.
        sim.breakage.seeded.clear();
        Self::decide(sim);
        if !sim.breakage.candidates.is_empty() {
            let candidates = std::mem::take(&mut sim.breakage.candidates);
            for c in &candidates {
                if sim.particles.index(c.id).is_none() {
                    continue;
                }
                let step = sim.step;
                Self::fracture(sim, c.id, c.normal, c.force)
                    .map_err(|source| StepError::Edit { step, source })?;
            }
            sim.breakage.candidates = candidates;
        }
        Self::feed_step(sim)
    }
}

/// `v / |v|`, or the dimension's fallback normal for a zero or non-finite vector.
fn unit_or_fallback<D: Dim>(v: D::Vector) -> D::Vector {
    let l = v.length();
    if l > 0.0 && l.is_finite() {
        v / l
    } else {
        D::fallback_normal()
    }
}

/// A unit vector perpendicular to the unit `n`: in 2D `n` rotated by +-90 degrees (random
/// sign), in 3D a uniformly random direction in the plane perpendicular to `n`.
fn across<D: Dim, G: Rng + ?Sized>(n: D::Vector, rng: &mut G) -> D::Vector {
    if D::N == 2 {
        let t = D::Vector::from_components(&[-n.component(1), n.component(0)]);
        if rng.random::<bool>() {
            t
        } else {
            -t
        }
    } else {
        loop {
            let mut c = [0.0; 3];
            for ck in &mut c {
                *ck = 2.0 * rng.random::<f64>() - 1.0;
            }
            let u = D::Vector::from_components(&c);
            let u = u - n * u.dot(n);
            let l = u.length();
            if l > 1e-3 {
                return u / l;
            }
        }
    }
}
