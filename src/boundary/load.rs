//! The mechanical load grains put on a boundary: force, torque and the power its drive draws.
//!
//! # Sign conventions
//! - `force` is the total force the grains exert **on the boundary**;
//! - `torque` is the torque of those forces about a chosen `centre` (for a driven group the
//!   reaction torques on its members' spins are included): `T = sum (r_j - c) x F_j + tau_j`;
//! - `power` is the power the boundary's drive **draws**, i.e. minus the rate of work of the
//!   grains' forces on the moving boundary: `P = -sum (F_j . v_j + tau_j . w_j)`. For a rigid
//!   rotation with angular velocity `omega` about `c` this is `P = -omega . T`. `P > 0` when the
//!   drive works on the grains (a mill lifting its charge: the grains' torque opposes the
//!   rotation), `P < 0` when the grains drive the boundary.
//!
//! For a driven group the forces are the reactions accumulated in
//! [`Particles::force`](crate::Particles) / `torque` of its members at the last force
//! evaluation (the state at [`Simulation::time`]); for an analytic wall they are recomputed
//! from the stored wall contacts with the scene's law (and breakage hook), without changing
//! any history.

use super::DrivenGroupId;
use crate::analysis::{BlockAverage, BlockEstimate};
use crate::breakage::Breakage;
use crate::contact::{wall_geometry, ContactLaw, RollingKinematics};
use crate::dim::{Dim, VectorOps};
use crate::integrate::Integrator;
use crate::sim::Simulation;

/// Load on a boundary at one instant: `force` and `torque` are those the grains exert on
/// the boundary, `power` the power its drive draws, `P = -sum (F_j . v_j + tau_j . w_j)`
/// (`= -omega . T` for a rigid rotation; `P > 0` when the drive works on the grains).
/// The sign conventions are detailed in the [`boundary`](crate::boundary) module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Load<D: Dim> {
    /// Total force of the grains on the boundary (force units; g cm s^-2 in CGS).
    pub force: D::Vector,
    /// Torque of the grains on the boundary about the chosen centre (force x length).
    pub torque: D::Angular,
    /// Power drawn by the boundary's drive (energy / time; erg/s in CGS, 1e-7 W).
    pub power: f64,
}

impl<D: Dim> Default for Load<D> {
    fn default() -> Self {
        Self {
            force: D::Vector::ZERO,
            torque: D::Angular::ZERO,
            power: 0.0,
        }
    }
}

impl<D: Dim> std::ops::Add for Load<D> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            force: self.force + o.force,
            torque: self.torque + o.torque,
            power: self.power + o.power,
        }
    }
}

/// Load ([`Load`]) the grains put on driven group `group` (its [`DrivenGroupId`] from
/// [`SimulationBuilder::push_driven_group`](crate::SimulationBuilder::push_driven_group),
/// or its index into [`Simulation::driven_groups`]), torque about `centre`. `None` for an unknown group.
///
/// # Examples
/// A disk resting on a fixed rigid bar of driven disks loads it with its weight.
/// ```
/// use grist::prelude::*;
/// use grist::boundary::group_load;
/// use glam::DVec2;
///
/// let mut b = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
///     .gravity(DVec2::new(0.0, -981.0));
/// let bar: Vec<usize> = (0..5)
///     .map(|k| b.push_particle(ParticleSpec::new(DVec2::new(0.2 * k as f64 - 0.4, 0.0), 0.1)))
///     .collect();
/// let bar = b.push_driven_group(bar, Motion::Fixed);
/// let mut sim = b.particle(ParticleSpec::new(DVec2::new(0.3, 0.2), 0.1)).build()?;
/// sim.run_for(0.1)?;
/// let load = group_load(&sim, bar, DVec2::ZERO).unwrap();
/// let w = sim.particles().mass[5] * 981.0;
/// assert!((load.force.y + w).abs() < 1e-3 * w); // pushed down by the weight
/// assert!((load.torque + 0.3 * w).abs() < 1e-2 * 0.3 * w); // x F_y about the origin
/// assert_eq!(load.power, 0.0); // a fixed bar draws no power
/// # Ok::<(), grist::Error>(())
/// ```
#[must_use]
pub fn group_load<D: Dim, L: ContactLaw<D>, I: Integrator<D>, B: Breakage<D>>(
    sim: &Simulation<D, L, I, B>,
    group: impl Into<DrivenGroupId>,
    centre: D::Vector,
) -> Option<Load<D>> {
    let g = sim.driven_groups().get(group.into().0)?;
    let p = sim.particles();
    let mut load = Load::<D>::default();
    for id in &g.members {
        let Some(j) = p.index(*id) else { continue };
        let (f, tau) = (p.force[j], p.torque[j]);
        load.force += f;
        load.torque += D::cross(p.pos[j] - centre, f) + tau;
        load.power -= f.dot(p.vel[j]) + tau.dot(p.spin[j]);
    }
    Some(load)
}

/// Load the grains put on analytic wall `wall` (index into [`Simulation::walls`]), torque
/// about `centre`, from the current wall contacts. Each contact's reaction acts on the wall
/// at `x_i - n a_i`, with `a_i` the particle's lever arm ([`crate::contact::LeverArm`]), so that particle and
/// wall together conserve angular momentum; the drawn power is `F_i . v_s` with `v_s` the
/// wall's surface velocity at the contact. A law's rolling couple `M`
/// ([`ContactLaw::torque`]) puts `-M` on the wall and draws the power `M . w_wall`. `None`
/// for an unknown wall.
#[must_use]
pub fn wall_load<D: Dim, L: ContactLaw<D>, I: Integrator<D>, B: Breakage<D>>(
    sim: &Simulation<D, L, I, B>,
    wall: usize,
    centre: D::Vector,
) -> Option<Load<D>> {
    let shape = sim.walls().get(wall)?;
    let p = sim.particles();
    let mut load = Load::<D>::default();
    for c in sim.wall_contacts() {
        let i = c.particle as usize;
        if c.wall as usize != wall || i >= p.len() || p.id[i] != c.id {
            continue;
        }
        let Some(touch) = shape.touch(sim.time(), p.pos[i], p.radius[i]) else {
            continue;
        };
        let g = wall_geometry::<D>(
            touch.normal,
            touch.overlap,
            (p.vel[i], p.spin[i]),
            touch.surface_velocity,
            p.radius[i],
            p.mass[i],
            sim.dt(),
        );
        let mut history = c.history;
        let mut state = c.state;
        let mut f = sim.law().force(&g, &mut history);
        sim.breakage().modify_force(&mut state, &g, &mut f);
        let on_particle = g.normal * f.normal + f.tangential;
        // The reaction acts where the particle's tangential force acts (its lever arm), so
        // that particle plus wall conserve angular momentum with either lever arm.
        let lever = sim.lever_arm().length(p.radius[i], g.overlap);
        let point = p.pos[i] - g.normal * lever;
        load.force -= on_particle;
        load.torque -= D::cross(point - centre, on_particle);
        load.power += on_particle.dot(touch.surface_velocity);
        if L::HAS_TORQUE {
            // The law's couple M on the particle: -M on the wall, drawing power M . w_wall.
            let w = shape.angular_velocity(sim.time());
            let k = RollingKinematics::wall(p.spin[i], p.radius[i], p.mass[i], w);
            let m = sim.law().torque(&g, &k, &mut history, &f);
            load.torque -= m;
            load.power += m.dot(w);
        }
    }
    Some(load)
}

/// One sample of a [`PowerMeter`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadSample<D: Dim> {
    /// Simulated time (time).
    pub time: f64,
    /// The summed load of the meter's boundaries.
    pub load: Load<D>,
}

/// Measures the summed load of some driven groups and analytic walls (say a drum's rim and
/// lifters) as a time series, with time averages of torque and power.
///
/// Each sample stands for the interval since the previous one (since `start` for the first):
/// the drive's work is `W = sum_k P_k (t_k - t_(k-1))`, the mean power `W / (t_last - start)`
/// and the mean torque likewise, so the averages are proper time averages for any sampling
/// interval (exact to the step when sampling every step).
///
/// # Examples
/// ```
/// use grist::boundary::PowerMeter;
/// use grist::D2;
/// use glam::DVec2;
/// let meter = PowerMeter::<D2>::new(DVec2::ZERO, 0.0).with_group(0);
/// assert!(meter.mean_power().is_none()); // nothing sampled yet
/// ```
#[derive(Clone, Debug)]
pub struct PowerMeter<D: Dim> {
    groups: Vec<DrivenGroupId>,
    walls: Vec<usize>,
    centre: D::Vector,
    start: f64,
    last: f64,
    work: f64,
    torque_integral: D::Angular,
    samples: Vec<LoadSample<D>>,
    keep_series: bool,
    stride: u64,
    booked: u64,
    power_blocks: BlockAverage,
}

/// Default of [`PowerMeter::with_block_samples`]: booked samples per block of the power's
/// standard error.
pub const DEFAULT_POWER_BLOCK_SAMPLES: u64 = 1000;

impl<D: Dim> PowerMeter<D> {
    /// A meter with torques about `centre`, averaging from time `start`; add boundaries with
    /// [`Self::with_group`] and [`Self::with_wall`].
    #[must_use]
    pub fn new(centre: D::Vector, start: f64) -> Self {
        Self {
            groups: Vec::new(),
            walls: Vec::new(),
            centre,
            start,
            last: start,
            work: 0.0,
            torque_integral: D::Angular::ZERO,
            samples: Vec::new(),
            keep_series: true,
            stride: 1,
            booked: 0,
            power_blocks: BlockAverage::new(DEFAULT_POWER_BLOCK_SAMPLES),
        }
    }
    /// Adds driven group `g` (a [`DrivenGroupId`] or its index).
    #[must_use]
    pub fn with_group(mut self, g: impl Into<DrivenGroupId>) -> Self {
        self.groups.push(g.into());
        self
    }
    /// Adds analytic wall `w`.
    #[must_use]
    pub fn with_wall(mut self, w: usize) -> Self {
        self.walls.push(w);
        self
    }
    /// Keeps (default) or drops the per-sample series (the averages are kept either way).
    #[must_use]
    pub fn keep_series(mut self, keep: bool) -> Self {
        self.keep_series = keep;
        self
    }

    /// Keeps only every `stride`-th booked sample in the series (default 1: all), to bound
    /// its size on long runs; the averages still use every sample.
    #[must_use]
    pub fn series_stride(mut self, stride: u64) -> Self {
        self.stride = stride.max(1);
        self
    }

    /// Booked samples per block of [`Self::power_error`] (default
    /// [`DEFAULT_POWER_BLOCK_SAMPLES`], at least 1; clears the blocks booked so far). Take
    /// blocks much longer than the power's correlation time (for a mill, several
    /// avalanches).
    #[must_use]
    pub fn with_block_samples(mut self, samples: u64) -> Self {
        self.power_blocks = BlockAverage::new(samples);
        self
    }

    /// Restarts the averages (and the series) at time `start`.
    pub fn reset(&mut self, start: f64) {
        self.start = start;
        self.last = start;
        self.work = 0.0;
        self.torque_integral = D::Angular::ZERO;
        self.samples.clear();
        self.booked = 0;
        self.power_blocks.clear();
    }

    /// Measures the load at the simulation's current state, books it and returns it.
    /// Samples at or before the last sampled time are returned but not booked.
    pub fn sample<L: ContactLaw<D>, I: Integrator<D>, B: Breakage<D>>(
        &mut self,
        sim: &Simulation<D, L, I, B>,
    ) -> Load<D> {
        let mut load = Load::<D>::default();
        for &g in &self.groups {
            if let Some(l) = group_load(sim, g, self.centre) {
                load = load + l;
            }
        }
        for &w in &self.walls {
            if let Some(l) = wall_load(sim, w, self.centre) {
                load = load + l;
            }
        }
        self.book(sim.time(), load);
        load
    }

    /// Books a load measured at time `t` (what [`Self::sample`] does after measuring): it
    /// stands for the interval since the last booked time. A time at or before it is not
    /// booked.
    pub fn book(&mut self, t: f64, load: Load<D>) {
        let dt = t - self.last;
        if dt > 0.0 {
            self.power_blocks.push(load.power, dt);
            self.work += load.power * dt;
            self.torque_integral += load.torque * dt;
            self.last = t;
            self.booked += 1;
            if self.keep_series && self.booked % self.stride == 0 {
                self.samples.push(LoadSample { time: t, load });
            }
        }
    }

    /// The samples kept in the series (every [`Self::series_stride`]-th booked one).
    #[must_use]
    pub fn series(&self) -> &[LoadSample<D>] {
        &self.samples
    }
    /// Averaged time span `t_last - start` (time).
    #[must_use]
    pub fn elapsed(&self) -> f64 {
        self.last - self.start
    }
    /// Work done by the drive on the grains since `start` (energy).
    #[must_use]
    pub fn work(&self) -> f64 {
        self.work
    }
    /// Time-averaged drawn power (energy / time); `None` before the first booked sample.
    #[must_use]
    pub fn mean_power(&self) -> Option<f64> {
        let e = self.elapsed();
        (e > 0.0).then(|| self.work / e)
    }
    /// Mean drawn power with its standard error from non-overlapping blocks of
    /// [`Self::with_block_samples`] booked samples (each block's time average is one
    /// sample; [`BlockAverage`]); `None` before two complete blocks. Its mean covers the
    /// complete blocks only, so it can differ from [`Self::mean_power`] by the tail.
    #[must_use]
    pub fn power_error(&self) -> Option<BlockEstimate> {
        self.power_blocks.estimate()
    }
    /// Time-averaged torque of the grains on the boundaries (force x length); `None` before
    /// the first booked sample.
    #[must_use]
    pub fn mean_torque(&self) -> Option<D::Angular> {
        let e = self.elapsed();
        (e > 0.0).then(|| self.torque_integral / e)
    }

    /// The series as CSV text: `time,force_x,force_y[,force_z],torque[_x,_y,_z],power`.
    #[must_use]
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let axes = ["x", "y", "z"];
        let mut s = String::from("time");
        for a in axes.iter().take(D::Vector::COMPONENTS) {
            let _ = write!(s, ",force_{a}");
        }
        if D::Angular::COMPONENTS == 1 {
            s.push_str(",torque");
        } else {
            for a in axes.iter().take(D::Angular::COMPONENTS) {
                let _ = write!(s, ",torque_{a}");
            }
        }
        s.push_str(",power\n");
        for x in &self.samples {
            let _ = write!(s, "{:e}", x.time);
            for k in 0..D::Vector::COMPONENTS {
                let _ = write!(s, ",{:e}", x.load.force.component(k));
            }
            for k in 0..D::Angular::COMPONENTS {
                let _ = write!(s, ",{:e}", x.load.torque.component(k));
            }
            let _ = writeln!(s, ",{:e}", x.load.power);
        }
        s
    }
}
