//! One task: build the mill, relax until the run's own series are stationary, measure, and
//! write the small results (JSON, CSV) into the task's folder; a checkpoint every few
//! blocks lets a killed task continue where it was ([`crate::resume`]).

use crate::files;
use crate::resume::{self, Spent};
use crate::study::{mill_variant, Protocol, TaskSpec};
use grist::analysis::{
    Bins, ChainParams, ForceChains, FragmentDistribution, Grid, Observables, ObservablesConfig,
    Pressures, SizeMeasure, StationarityTest,
};
use grist::assemblies::ball_mill::{BallMill, Mill};
use grist::breakage::WeibullBreakage;
use grist::checkpoint::CheckpointPart;
use grist::frame::{Frame, Partner};
use grist::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

pub type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// Number of radial bins of the fracture-location histogram (`r / R_in`).
pub const RADIAL_BINS: usize = 10;
/// Interval between samples of the fragment mass distribution (s).
const FRAGMENT_SAMPLE_EVERY: f64 = 0.25;
/// Grid cells per side of the lab-frame maps (Figs. 7, 12, 13).
pub const GRID_CELLS: usize = 40;

/// One block of the run's series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Block {
    /// End of the block (s).
    pub t: f64,
    /// `relax` or `measure`.
    pub phase: String,
    /// Fractures in the block.
    pub fractures: u64,
    /// Free particles at the block's end.
    pub particles: u64,
    /// Mean power drawn by the drum (erg/s).
    pub power: f64,
    /// Mean torque on the drum (dyn cm).
    pub torque: f64,
}

impl Block {
    /// The block that just ended in `mill` (`f0`: the fracture count at its start).
    fn ended<I: Integrator<D2>, B: Book>(
        mill: &Mill<I, B>,
        phase: &str,
        f0: u64,
        power: f64,
        torque: f64,
    ) -> Self {
        Self {
            t: mill.sim.time(),
            phase: phase.into(),
            fractures: mill.sim.breakage().fractures() - f0,
            particles: mill.grain_count() as u64,
            power,
            torque,
        }
    }
}

/// A mean with its standard error.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Mean.
    pub mean: f64,
    /// Standard error (from block means, which are treated as independent).
    pub se: f64,
}

impl Estimate {
    pub fn of(x: &[f64]) -> Self {
        let n = x.len() as f64;
        if x.is_empty() {
            return Self {
                mean: f64::NAN,
                se: f64::NAN,
            };
        }
        let m = x.iter().sum::<f64>() / n;
        let v = if x.len() > 1 {
            x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0)
        } else {
            f64::NAN
        };
        Self {
            mean: m,
            se: (v / n).sqrt(),
        }
    }
}

/// What a finished task measured (`result.json`). Timing is kept apart ([`Timing`]) so that
/// the physics of two runs of the same task can be compared byte for byte.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskResult {
    pub key: String,
    pub spec: TaskSpec,
    pub drum_radius: f64,
    pub inner_radius: f64,
    pub critical_speed: f64,
    pub omega: f64,
    pub grains_initial: u64,
    pub wall_particles: u64,
    pub fill: f64,
    pub dt: f64,
    pub breakage: bool,
    /// Relaxation actually used (s) and whether the stationarity test passed in it.
    pub relax_time: f64,
    pub stationary: bool,
    /// Largest z (window difference or trend, 0 where the relative floor passed) of the
    /// stationarity test at the end of the relaxation, per series (fractures, particles,
    /// power).
    pub stationarity_z: [f64; 3],
    pub measured_time: f64,
    pub fractures: u64,
    /// Fracture rate (1/s) with the standard error of the block means.
    pub fracture_rate: Estimate,
    pub particles: Estimate,
    pub power: Estimate,
    pub torque: Estimate,
    pub frames: u64,
    /// Mean over frames of the 99th percentile and of the maximum of the grains' largest
    /// normal force (dyn; Fig. 4).
    pub max_force_p99: f64,
    pub max_force_max: f64,
    /// Mean local pressure `P_i` of the grains (dyn).
    pub mean_pressure: f64,
    /// Fraction of fractures at `r > 0.75 R_in` (near the wall), and the histogram of
    /// `r / R_in` in [`RADIAL_BINS`] bins.
    pub fractures_near_wall: f64,
    pub fracture_radial: Vec<u64>,
    /// Fracture events in the lower half of the drum (`y < 0`).
    pub fractures_lower_half: f64,
    /// Eq. 33's exponential rate `a` fitted to the pressures above the chain threshold.
    pub fitted_a: Option<f64>,
    pub fitted_a_se: Option<f64>,
    pub uniform_p_m: f64,
    pub chains_per_frame: f64,
    pub member_fraction: f64,
    pub max_chain_length: u64,
    /// Chain members' `P_i` over the mean `P_j` of their non-member neighbours: 99th
    /// percentile and maximum over all frames.
    pub chain_contrast_p99: f64,
    pub chain_contrast_max: f64,
    pub mass_error: f64,
    pub steps: u64,
    pub free_particle_steps: u64,
}

/// Cost of a task (`timing.json`). Wall time depends on what else the machine ran; the CPU
/// time of the task's thread (Linux `/proc/self/schedstat`) does not.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    pub wall_seconds: f64,
    /// CPU seconds of the task's thread (`None` where the system does not say).
    #[serde(default)]
    pub cpu_seconds: Option<f64>,
    /// Integrated (free) particle-steps per CPU second (per wall second without CPU time).
    pub particle_steps_per_s: f64,
    /// CPU (else wall) seconds per simulated second.
    #[serde(alias = "cpu_seconds_per_sim_second")]
    pub seconds_per_sim_second: f64,
    pub host_threads: usize,
    /// How many times the task was resumed from its checkpoint.
    #[serde(default)]
    pub resumes: u32,
}

/// CPU time of the calling thread (s), from `/proc/self/schedstat` (nanoseconds on CPU).
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// What the run loop needs of a breakage model.
pub trait Book: Breakage<D2> {
    fn fractures(&self) -> u64;
    /// Positions of the fractures from index `from` on.
    fn fracture_positions(&self, from: usize) -> Vec<glam::DVec2>;
    fn booked_mass(&self) -> f64;
    fn sieve_radius(&self) -> Option<f64>;
}

impl Book for NoBreakage {
    fn fractures(&self) -> u64 {
        0
    }
    fn fracture_positions(&self, _from: usize) -> Vec<glam::DVec2> {
        Vec::new()
    }
    fn booked_mass(&self) -> f64 {
        0.0
    }
    fn sieve_radius(&self) -> Option<f64> {
        None
    }
}

impl Book for WeibullBreakage<D2> {
    fn fractures(&self) -> u64 {
        self.log().totals().fractures
    }
    fn fracture_positions(&self, from: usize) -> Vec<glam::DVec2> {
        self.log()
            .fractures()
            .skip(from)
            .map(|f| f.position)
            .collect()
    }
    fn booked_mass(&self) -> f64 {
        WeibullBreakage::booked_mass(self)
    }
    fn sieve_radius(&self) -> Option<f64> {
        Some(WeibullBreakage::sieve_radius(self))
    }
}

/// The time step the current code gives the task's mill (s): a finished task whose
/// recorded step differs ran under another time-step bound and is stale.
pub fn time_step(spec: &TaskSpec) -> Res<f64> {
    let (desc, breakage) = mill_variant(&spec.mill)?;
    let desc = desc.with_speed_fraction(spec.speed).with_seed(spec.seed);
    Ok(if breakage {
        let model = desc.paper_breakage()?.with_rule(spec.decision_rule());
        desc.build_with(Gear6::new(), model)?.sim.dt()
    } else {
        desc.build_with(Gear6::new(), NoBreakage)?.sim.dt()
    })
}

/// How a task saves its progress.
#[derive(Clone, Copy, Debug)]
pub struct Checkpointing {
    /// Simulated time between checkpoints (s), rounded to whole blocks; 0 = never.
    pub every: f64,
    /// Stop, as if killed, at the first checkpoint after this many blocks (tests).
    pub stop_after_blocks: Option<usize>,
}

impl Default for Checkpointing {
    /// Every 0.5 s of simulated time (about 30 CPU seconds of a section-4 task).
    fn default() -> Self {
        Self {
            every: 0.5,
            stop_after_blocks: None,
        }
    }
}

/// How [`run`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// `result.json` written.
    Finished,
    /// Stopped at a checkpoint ([`Checkpointing::stop_after_blocks`]).
    Stopped,
}

/// Runs a task and writes its folder, resuming from the folder's checkpoint when there is a
/// usable one. `progress` gets `(simulated time, planned time, phase)` every few seconds.
pub fn run(
    spec: &TaskSpec,
    dir: &Path,
    ck: Checkpointing,
    mut progress: impl FnMut(f64, f64, &str),
) -> Res<Outcome> {
    let (desc, breakage) = mill_variant(&spec.mill)?;
    let desc = desc.with_speed_fraction(spec.speed).with_seed(spec.seed);
    std::fs::create_dir_all(dir)?;
    if breakage {
        let build = || -> Res<_> {
            let model = desc.paper_breakage()?.with_rule(spec.decision_rule());
            Ok(desc.build_with(Gear6::new(), model)?)
        };
        drive(spec, &desc, build, dir, ck, &mut progress)
    } else {
        let build = || -> Res<_> { Ok(desc.build_with(Gear6::new(), NoBreakage)?) };
        drive(spec, &desc, build, dir, ck, &mut progress)
    }
}

/// The measurement accumulators of one run.
#[derive(Debug, Serialize, Deserialize)]
pub struct Measure {
    obs: Observables<D2>,
    sizes: FragmentDistribution,
    p99: Vec<f64>,
    pmax: Vec<f64>,
    pmean: Vec<f64>,
    contrast: Vec<f64>,
    radial: Vec<u64>,
    lower: u64,
    events: u64,
    inner: f64,
}

impl Measure {
    fn frame(&mut self, frame: &Frame<D2>) {
        let chains = self.obs.sample(frame).clone();
        let p = self.obs.pressures();
        let mut f: Vec<f64> = (0..frame.positions.len())
            .filter(|&i| !frame.flags[i].is_driven())
            .map(|i| p.max_normal_force[i])
            .collect();
        f.sort_by(f64::total_cmp);
        if let Some(&m) = f.last() {
            self.p99
                .push(f[(0.99 * (f.len() - 1) as f64).round() as usize]);
            self.pmax.push(m);
        }
        let grains: Vec<f64> = (0..frame.positions.len())
            .filter(|&i| !frame.flags[i].is_driven())
            .map(|i| p.pressure[i])
            .collect();
        if !grains.is_empty() {
            self.pmean
                .push(grains.iter().sum::<f64>() / grains.len() as f64);
        }
        chain_contrast(frame, p, &chains, &mut self.contrast);
    }

    fn event(&mut self, x: glam::DVec2) {
        self.obs.record_event(x);
        let r = x.length() / self.inner;
        let k = ((r * RADIAL_BINS as f64) as usize).min(RADIAL_BINS - 1);
        self.radial[k] += 1;
        self.events += 1;
        if x.y < 0.0 {
            self.lower += 1;
        }
    }
}

/// Appends, for every chain member, its `P_i` over the mean `P_j` of its grain neighbours
/// that belong to no chain (members without such neighbours are skipped).
fn chain_contrast(frame: &Frame<D2>, p: &Pressures, chains: &ForceChains, out: &mut Vec<f64>) {
    let n = frame.positions.len();
    let mut sum = vec![0.0; n];
    let mut count = vec![0u32; n];
    for c in &frame.contacts {
        let Partner::Particle(b) = c.b else { continue };
        let a = c.a;
        if frame.flags[a].is_driven() || frame.flags[b].is_driven() {
            continue;
        }
        for (m, o) in [(a, b), (b, a)] {
            if chains.is_member(m) && !chains.is_member(o) {
                sum[m] += p.pressure[o];
                count[m] += 1;
            }
        }
    }
    for i in 0..n {
        if count[i] > 0 && sum[i] > 0.0 {
            out.push(p.pressure[i] / (sum[i] / f64::from(count[i])));
        }
    }
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[(q * (v.len() - 1) as f64).round() as usize]
}

struct Clock {
    start: Instant,
    last: Instant,
}

impl Clock {
    fn due(&mut self) -> bool {
        if self.last.elapsed().as_secs_f64() >= 3.0 {
            self.last = Instant::now();
            true
        } else {
            false
        }
    }
}

/// Runs `steps` steps as one block: returns the block's mean power and torque, and adds the
/// free particle-steps.
fn block<I: Integrator<D2>, B: Book>(
    mill: &mut Mill<I, B>,
    steps: u64,
    free_steps: &mut u64,
    mut each: impl FnMut(&mut Mill<I, B>, u64) -> Res<()>,
) -> Res<(f64, f64)> {
    let mut meter = mill.power_meter().keep_series(false);
    for k in 0..steps {
        mill.sim.step()?;
        meter.sample(&mill.sim);
        *free_steps += mill.sim.particles().free_count() as u64;
        each(mill, k)?;
    }
    Ok((
        meter.mean_power().unwrap_or(f64::NAN),
        meter.mean_torque().unwrap_or(f64::NAN),
    ))
}

/// The driver's state between blocks: with the simulation's checkpoint, all a killed task
/// needs to continue on the same trajectory to the same result ([`crate::resume`]).
#[derive(Debug, Serialize, Deserialize)]
pub struct RunState {
    blocks: Vec<Block>,
    /// The stationarity test's z per series at the end of the relaxation.
    verdict_z: [f64; 3],
    stationary: bool,
    free_steps: u64,
    /// Free plus booked mass at the start (g).
    mass0: f64,
    /// `None` while relaxing.
    measuring: Option<Measuring>,
}

/// The measurement phase's state.
#[derive(Debug, Serialize, Deserialize)]
pub struct Measuring {
    meas: Measure,
    relax_time: f64,
    f_start: u64,
    t_start: f64,
    step_no: u64,
    seen: u64,
}

/// The per-task constants of the driver.
struct Plan {
    proto: Protocol,
    block_steps: u64,
    frame_every: u64,
    sizes_every: u64,
    measure_blocks: usize,
    checkpoint_blocks: usize,
}

impl Plan {
    fn new(spec: &TaskSpec, dt: f64, ck: Checkpointing) -> Self {
        let proto: Protocol = spec.params();
        Self {
            proto,
            block_steps: ((proto.block / dt).round() as u64).max(1),
            frame_every: ((proto.frame_every / dt).round() as u64).max(1),
            // Every this many frames (not steps: the two step counts need not divide).
            sizes_every: ((FRAGMENT_SAMPLE_EVERY / proto.frame_every).round() as u64).max(1),
            measure_blocks: ((proto.measure / proto.block).round() as usize).max(1),
            checkpoint_blocks: if ck.every > 0.0 {
                ((ck.every / proto.block).round() as usize).max(1)
            } else {
                usize::MAX
            },
        }
    }

    fn done(&self, st: &RunState) -> bool {
        st.measuring.is_some()
            && st.blocks.iter().filter(|b| b.phase == "measure").count() >= self.measure_blocks
    }
}

fn drive<I, B>(
    spec: &TaskSpec,
    desc: &BallMill,
    build: impl Fn() -> Res<Mill<I, B>>,
    dir: &Path,
    ck: Checkpointing,
    progress: &mut impl FnMut(f64, f64, &str),
) -> Res<Outcome>
where
    I: Integrator<D2> + CheckpointPart,
    B: Book + CheckpointPart,
    B::PairState: Serialize + serde::de::DeserializeOwned,
{
    let mut mill = build()?;
    let path = dir.join(resume::FILE);
    let (mut st, before) = match resume::load(&path, spec, &mut mill.sim) {
        Ok(Some((st, spent))) => {
            eprintln!(
                "{}: resumed from its checkpoint at t = {:.3} s (resume {})",
                spec.key(),
                mill.sim.time(),
                spent.resumes
            );
            (st, spent)
        }
        Ok(None) => (RunState::fresh(&mill), Spent::default()),
        Err(e) => {
            eprintln!("{}: checkpoint not used ({e}); starting again", spec.key());
            if matches!(e, resume::LoadError::SimChanged(_)) {
                mill = build()?;
            }
            (RunState::fresh(&mill), Spent::default())
        }
    };
    let plan = Plan::new(spec, mill.sim.dt(), ck);
    let test = StationarityTest::new(plan.proto.window, 2.0, 0.02)?;
    let cpu0 = thread_cpu_seconds().unwrap_or(0.0);
    let mut clock = Clock {
        start: Instant::now(),
        last: Instant::now(),
    };
    let spent = |clock: &Clock| Spent {
        cpu: before.cpu + (thread_cpu_seconds().unwrap_or(0.0) - cpu0),
        wall: before.wall + clock.start.elapsed().as_secs_f64(),
        resumes: before.resumes,
    };
    while !plan.done(&st) {
        if st.measuring.is_none() {
            relax_block(
                spec, desc, &mut mill, &mut st, &plan, &test, &mut clock, progress,
            )?;
        } else {
            measure_block(&mut mill, &mut st, &plan, &mut clock, progress)?;
        }
        if st.blocks.len() % plan.checkpoint_blocks == 0 && !plan.done(&st) {
            resume::save(&path, spec, &mill.sim, &st, spent(&clock))?;
            if ck.stop_after_blocks.is_some_and(|n| st.blocks.len() >= n) {
                return Ok(Outcome::Stopped);
            }
        }
    }
    finish(spec, desc, &mill, st, &plan, dir, spent(&clock))?;
    let _ = std::fs::remove_file(&path);
    Ok(Outcome::Finished)
}

impl RunState {
    fn fresh<I: Integrator<D2>, B: Book>(mill: &Mill<I, B>) -> Self {
        Self {
            blocks: Vec::new(),
            verdict_z: [f64::NAN; 3],
            stationary: false,
            free_steps: 0,
            mass0: mill.sim.particles().free_mass() + mill.sim.breakage().booked_mass(),
            measuring: None,
        }
    }
}

/// One relaxation block; ends the relaxation when the series pass the stationarity test
/// or the longest relaxation is reached.
#[allow(clippy::too_many_arguments)]
fn relax_block<I: Integrator<D2>, B: Book>(
    spec: &TaskSpec,
    desc: &BallMill,
    mill: &mut Mill<I, B>,
    st: &mut RunState,
    plan: &Plan,
    test: &StationarityTest,
    clock: &mut Clock,
    progress: &mut impl FnMut(f64, f64, &str),
) -> Res<()> {
    let proto = &plan.proto;
    let f0 = mill.sim.breakage().fractures();
    let (power, torque) = block(mill, plan.block_steps, &mut st.free_steps, |m, _| {
        if clock.due() {
            progress(m.sim.time(), proto.relax_max + proto.measure, "relax");
        }
        Ok(())
    })?;
    st.blocks
        .push(Block::ended(mill, "relax", f0, power, torque));
    let t = mill.sim.time();
    let mut end = t >= proto.relax_max - 0.5 * proto.block;
    if t >= proto.relax_min - 0.5 * proto.block {
        let series = series_of(&st.blocks);
        let refs: Vec<&[f64]> = series.iter().map(Vec::as_slice).collect();
        if let Some(v) = test.all(&refs) {
            for (z, v) in st.verdict_z.iter_mut().zip(&v) {
                let windows = if v.relative <= 0.02 { 0.0 } else { v.z };
                let trend = if v.trend_relative <= 0.02 {
                    0.0
                } else {
                    v.trend_z
                };
                *z = windows.max(trend);
            }
            if v.iter().all(|v| v.stationary) {
                st.stationary = true;
                end = true;
            }
        }
    }
    if end {
        eprintln!(
            "{}: relaxed {:.2} s ({}), measuring {} s",
            spec.key(),
            t,
            if st.stationary {
                "stationary"
            } else {
                "NOT stationary"
            },
            proto.measure
        );
        st.measuring = Some(Measuring::start(desc, mill)?);
    }
    Ok(())
}

impl Measuring {
    /// The accumulators at the start of the measurement (one fragment sample taken).
    fn start<I: Integrator<D2>, B: Book>(desc: &BallMill, mill: &Mill<I, B>) -> Res<Self> {
        let m = desc.drum_radius;
        let config = ObservablesConfig::default()
            .with_chains(ChainParams::default())
            .with_grid(Grid::around([0.0, 0.0], m, GRID_CELLS)?);
        let mass = |r: f64| desc.density * std::f64::consts::PI * r * r * desc.thickness;
        let m_sieve = mass(
            mill.sim
                .breakage()
                .sieve_radius()
                .unwrap_or(desc.grain_radius.min()),
        );
        let m_raw = mass(desc.grain_radius.max());
        let mut meas = Measure {
            obs: Observables::<D2>::new(config)?,
            sizes: FragmentDistribution::new(
                Bins::log(m_sieve, m_raw * (1.0 + 1e-9), 12)?,
                SizeMeasure::Mass,
            ),
            p99: Vec::new(),
            pmax: Vec::new(),
            pmean: Vec::new(),
            contrast: Vec::new(),
            radial: vec![0; RADIAL_BINS],
            lower: 0,
            events: 0,
            inner: mill.layout.inner_radius,
        };
        meas.sizes.sample(&mill.sim.frame());
        let f_start = mill.sim.breakage().fractures();
        Ok(Self {
            meas,
            relax_time: mill.sim.time(),
            f_start,
            t_start: mill.sim.time(),
            step_no: 0,
            seen: f_start,
        })
    }
}

/// One measurement block: fracture events as they happen, a frame every `frame_every`
/// steps, a fragment sample every `sizes_every` frames.
fn measure_block<I: Integrator<D2>, B: Book>(
    mill: &mut Mill<I, B>,
    st: &mut RunState,
    plan: &Plan,
    clock: &mut Clock,
    progress: &mut impl FnMut(f64, f64, &str),
) -> Res<()> {
    let Some(ms) = st.measuring.as_mut() else {
        return Err("measure_block before the measurement".into());
    };
    let planned = ms.relax_time + plan.proto.measure;
    let f0 = mill.sim.breakage().fractures();
    let (power, torque) = block(mill, plan.block_steps, &mut st.free_steps, |m, _| {
        ms.step_no += 1;
        let fr = m.sim.breakage().fractures();
        if fr > ms.seen {
            for x in m.sim.breakage().fracture_positions(ms.seen as usize) {
                ms.meas.event(x);
            }
            ms.seen = fr;
        }
        if ms.step_no % plan.frame_every == 0 {
            let frame = m.sim.frame();
            ms.meas.frame(&frame);
            if ms.meas.obs.frames() % plan.sizes_every == 0 {
                ms.meas.sizes.sample(&frame);
            }
        }
        if clock.due() {
            progress(m.sim.time(), planned, "measure");
        }
        Ok(())
    })?;
    st.blocks
        .push(Block::ended(mill, "measure", f0, power, torque));
    Ok(())
}

/// Writes the task's files, `result.json` last.
fn finish<I: Integrator<D2>, B: Book>(
    spec: &TaskSpec,
    desc: &BallMill,
    mill: &Mill<I, B>,
    st: RunState,
    plan: &Plan,
    dir: &Path,
    spent: Spent,
) -> Res<()> {
    let Some(mut ms) = st.measuring else {
        return Err("finish before the measurement".into());
    };
    let proto = &plan.proto;
    let meas = &mut ms.meas;
    let blocks = &st.blocks;
    let measured = mill.sim.time() - ms.t_start;
    let last = mill.sim.frame();
    files::write_blocks(dir, blocks)?;
    files::write_fields(dir, &meas.obs)?;
    files::write_chains(dir, &meas.obs)?;
    files::write_fragments(dir, &meas.sizes)?;
    files::write_snapshot(dir, &last)?;

    let mblocks: Vec<&Block> = blocks.iter().filter(|b| b.phase == "measure").collect();
    let est =
        |f: &dyn Fn(&Block) -> f64| Estimate::of(&mblocks.iter().map(|b| f(b)).collect::<Vec<_>>());
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let rows = meas.obs.statistics().rows();
    let chains: u64 = rows.iter().map(|r| r.1).sum();
    let fit = meas.obs.fit();
    let fractures = mill.sim.breakage().fractures() - ms.f_start;
    let mass_now = mill.sim.particles().free_mass() + mill.sim.breakage().booked_mass();
    let result = TaskResult {
        key: spec.key(),
        spec: spec.clone(),
        drum_radius: desc.drum_radius,
        inner_radius: mill.layout.inner_radius,
        critical_speed: mill.layout.critical_speed,
        omega: mill.layout.omega,
        grains_initial: mill.layout.grains.len() as u64,
        wall_particles: mill.layout.wall_particles() as u64,
        fill: mill.layout.fill,
        dt: mill.sim.dt(),
        breakage: mill.sim.breakage().sieve_radius().is_some(),
        relax_time: ms.relax_time,
        stationary: st.stationary,
        stationarity_z: st.verdict_z,
        measured_time: measured,
        fractures,
        fracture_rate: est(&|b| b.fractures as f64 / proto.block),
        particles: est(&|b| b.particles as f64),
        power: est(&|b| b.power),
        torque: est(&|b| b.torque),
        frames: meas.obs.frames(),
        max_force_p99: mean(&meas.p99),
        max_force_max: mean(&meas.pmax),
        mean_pressure: mean(&meas.pmean),
        fractures_near_wall: meas.radial[(RADIAL_BINS * 3 / 4)..].iter().sum::<u64>() as f64
            / meas.events.max(1) as f64,
        fracture_radial: meas.radial.clone(),
        fractures_lower_half: meas.lower as f64 / meas.events.max(1) as f64,
        fitted_a: fit.map(|f| f.a),
        fitted_a_se: fit.map(|f| f.std_err),
        uniform_p_m: meas.obs.uniform_p_m(),
        chains_per_frame: chains as f64 / meas.obs.frames().max(1) as f64,
        member_fraction: meas.obs.member_fraction().mean(),
        max_chain_length: meas.obs.statistics().max_length() as u64,
        chain_contrast_p99: quantile(&mut meas.contrast, 0.99),
        chain_contrast_max: meas.contrast.last().copied().unwrap_or(f64::NAN),
        mass_error: (mass_now - st.mass0) / st.mass0,
        steps: mill.sim.steps(),
        free_particle_steps: st.free_steps,
    };
    let busy = if spent.cpu > 0.0 {
        spent.cpu
    } else {
        spent.wall
    };
    let timing = Timing {
        wall_seconds: spent.wall,
        cpu_seconds: thread_cpu_seconds().map(|_| spent.cpu),
        particle_steps_per_s: st.free_steps as f64 / busy,
        seconds_per_sim_second: busy / mill.sim.time(),
        host_threads: std::thread::available_parallelism().map_or(1, usize::from),
        resumes: spent.resumes,
    };
    std::fs::write(
        dir.join("timing.json"),
        serde_json::to_string_pretty(&timing)? + "\n",
    )?;
    // result.json last, atomically: its presence marks the task finished.
    let tmp = dir.join("result.json.tmp");
    std::fs::write(&tmp, serde_json::to_string_pretty(&result)? + "\n")?;
    std::fs::rename(&tmp, dir.join("result.json"))?;
    Ok(())
}

/// The three stationarity series of the relaxation blocks: fractures, particles, power.
fn series_of(blocks: &[Block]) -> [Vec<f64>; 3] {
    let r = blocks.iter().filter(|b| b.phase == "relax");
    [
        r.clone().map(|b| b.fractures as f64).collect(),
        r.clone().map(|b| b.particles as f64).collect(),
        r.map(|b| b.power).collect(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Study;

    /// Every file of a task folder but its timing, log and progress, by name.
    fn physics_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                let n = p.file_name().unwrap().to_string_lossy();
                !matches!(n.as_ref(), "timing.json" | "log.txt" | "progress.json")
            })
            .map(|p| {
                let bytes = std::fs::read(&p).unwrap();
                (p.file_name().unwrap().to_string_lossy().into_owned(), bytes)
            })
            .collect();
        v.sort();
        v
    }

    /// A task stopped at a checkpoint in its relaxation and again in its measurement, and
    /// resumed each time in a fresh mill, writes the same files byte for byte as the task
    /// run straight; a checkpoint of another spec is not used.
    #[test]
    fn stopped_and_resumed_task_gives_the_same_files() {
        let spec = &Study::Smoke.tasks(false)[0];
        let root = std::env::temp_dir().join(format!("grist-paper-resume-{}", std::process::id()));
        let (straight, resumed) = (root.join("straight"), root.join("resumed"));
        let _ = std::fs::remove_dir_all(&root);
        let quiet = |_: f64, _: f64, _: &str| {};
        let ck = |stop| Checkpointing {
            every: 0.01,
            stop_after_blocks: stop,
        };
        assert_eq!(
            run(spec, &straight, ck(None), quiet).unwrap(),
            Outcome::Finished
        );
        assert!(!straight.join(resume::FILE).exists());
        // Smoke: relaxation of 2-4 blocks of 0.01 s, then 3 measured blocks.
        assert_eq!(
            run(spec, &resumed, ck(Some(1)), quiet).unwrap(),
            Outcome::Stopped
        );
        assert!(resumed.join(resume::FILE).exists());
        assert_eq!(
            run(spec, &resumed, ck(Some(5)), quiet).unwrap(),
            Outcome::Stopped
        );
        assert_eq!(
            run(spec, &resumed, ck(None), quiet).unwrap(),
            Outcome::Finished
        );
        let timing: Timing =
            serde_json::from_str(&std::fs::read_to_string(resumed.join("timing.json")).unwrap())
                .unwrap();
        assert_eq!(timing.resumes, 2);
        let (a, b) = (physics_files(&straight), physics_files(&resumed));
        assert_eq!(
            a.iter().map(|f| &f.0).collect::<Vec<_>>(),
            b.iter().map(|f| &f.0).collect::<Vec<_>>()
        );
        for (fa, fb) in a.iter().zip(&b) {
            assert!(fa.1 == fb.1, "{} differs after resuming", fa.0);
        }

        // Another task's checkpoint in this folder: refused, the task starts again.
        let other = &Study::Smoke.tasks(false)[1];
        let foreign = root.join("foreign");
        assert_eq!(
            run(other, &foreign, ck(Some(1)), quiet).unwrap(),
            Outcome::Stopped
        );
        std::fs::copy(foreign.join(resume::FILE), straight.join(resume::FILE)).unwrap();
        let (desc, _) = mill_variant(&spec.mill).unwrap();
        let mut mill = desc
            .with_speed_fraction(spec.speed)
            .with_seed(spec.seed)
            .build_with(Gear6::new(), NoBreakage)
            .unwrap();
        let err = resume::load(&straight.join(resume::FILE), spec, &mut mill.sim).unwrap_err();
        assert!(err.to_string().contains("another task"), "{err}");
        // A corrupt one likewise.
        let mut bytes = std::fs::read(foreign.join(resume::FILE)).unwrap();
        let k = bytes.len() / 2;
        bytes[k] ^= 1;
        std::fs::write(straight.join(resume::FILE), &bytes).unwrap();
        let err = resume::load(&straight.join(resume::FILE), spec, &mut mill.sim).unwrap_err();
        assert!(err.to_string().contains("checksum"), "{err}");
        let _ = std::fs::remove_dir_all(&root);
    }
}
