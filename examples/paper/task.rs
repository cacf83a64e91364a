//! One task: build the mill, relax until the run's own series are stationary, measure, and
//! write the small results (JSON, CSV) into the task's folder.

use crate::study::{mill_variant, Protocol, TaskSpec};
use grist::analysis::{
    Bins, ChainParams, ForceChains, FragmentDistribution, Grid, Observables, ObservablesConfig,
    Pressures, SizeMeasure, StationarityTest,
};
use grist::assemblies::ball_mill::{BallMill, Mill};
use grist::breakage::WeibullBreakage;
use grist::frame::{Frame, Partner};
use grist::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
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

/// Runs a task and writes its folder. `progress` gets `(simulated time, planned time,
/// phase)` every few seconds.
pub fn run(spec: &TaskSpec, dir: &Path, mut progress: impl FnMut(f64, f64, &str)) -> Res<()> {
    let (desc, breakage) = mill_variant(&spec.mill)?;
    let desc = desc.with_speed_fraction(spec.speed).with_seed(spec.seed);
    std::fs::create_dir_all(dir)?;
    if breakage {
        let model = desc.paper_breakage()?.with_rule(spec.decision_rule());
        let mill = desc.build_with(Gear6::new(), model)?;
        drive(spec, &desc, mill, dir, &mut progress)
    } else {
        let mill = desc.build_with(Gear6::new(), NoBreakage)?;
        drive(spec, &desc, mill, dir, &mut progress)
    }
}

/// The measurement accumulators of one run.
struct Measure {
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

fn drive<I: Integrator<D2>, B: Book>(
    spec: &TaskSpec,
    desc: &BallMill,
    mut mill: Mill<I, B>,
    dir: &Path,
    progress: &mut impl FnMut(f64, f64, &str),
) -> Res<()> {
    let proto: Protocol = spec.params();
    let dt = mill.sim.dt();
    let block_steps = ((proto.block / dt).round() as u64).max(1);
    let test = StationarityTest::new(proto.window, 2.0, 0.02)?;
    let mass0 = mill.sim.particles().free_mass() + mill.sim.breakage().booked_mass();
    let cpu0 = thread_cpu_seconds().unwrap_or(0.0);
    let mut clock = Clock {
        start: Instant::now(),
        last: Instant::now(),
    };
    let mut free_steps = 0u64;
    let mut blocks: Vec<Block> = Vec::new();
    let planned = |relax: f64| relax + proto.measure;

    // Relaxation, block by block, until the series pass the stationarity test.
    let mut verdict_z = [f64::NAN; 3];
    let mut stationary = false;
    loop {
        let f0 = mill.sim.breakage().fractures();
        let (power, torque) = block(&mut mill, block_steps, &mut free_steps, |m, _| {
            if clock.due() {
                progress(m.sim.time(), planned(proto.relax_max), "relax");
            }
            Ok(())
        })?;
        blocks.push(Block {
            t: mill.sim.time(),
            phase: "relax".into(),
            fractures: mill.sim.breakage().fractures() - f0,
            particles: mill.grain_count() as u64,
            power,
            torque,
        });
        let t = mill.sim.time();
        if t >= proto.relax_min - 0.5 * proto.block {
            let series = series_of(&blocks);
            let refs: Vec<&[f64]> = series.iter().map(Vec::as_slice).collect();
            if let Some(v) = test.all(&refs) {
                for (z, v) in verdict_z.iter_mut().zip(&v) {
                    let windows = if v.relative <= 0.02 { 0.0 } else { v.z };
                    let trend = if v.trend_relative <= 0.02 {
                        0.0
                    } else {
                        v.trend_z
                    };
                    *z = windows.max(trend);
                }
                if v.iter().all(|v| v.stationary) {
                    stationary = true;
                    break;
                }
            }
        }
        if t >= proto.relax_max - 0.5 * proto.block {
            break;
        }
    }
    let relax_time = mill.sim.time();
    eprintln!(
        "{}: relaxed {:.2} s ({}), measuring {} s",
        spec.key(),
        relax_time,
        if stationary {
            "stationary"
        } else {
            "NOT stationary"
        },
        proto.measure
    );

    // Measurement.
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
    let frame_every = ((proto.frame_every / dt).round() as u64).max(1);
    // Every this many frames (not steps: the two step counts need not divide).
    let sizes_every = ((FRAGMENT_SAMPLE_EVERY / proto.frame_every).round() as u64).max(1);
    let measure_blocks = ((proto.measure / proto.block).round() as u64).max(1);
    let f_start = mill.sim.breakage().fractures();
    let t_start = mill.sim.time();
    meas.sizes.sample(&mill.sim.frame());
    let mut step_no = 0u64;
    let mut seen = f_start;
    for _ in 0..measure_blocks {
        let f0 = mill.sim.breakage().fractures();
        let (power, torque) = block(&mut mill, block_steps, &mut free_steps, |m, _| {
            step_no += 1;
            let fr = m.sim.breakage().fractures();
            if fr > seen {
                for x in m.sim.breakage().fracture_positions(seen as usize) {
                    meas.event(x);
                }
                seen = fr;
            }
            if step_no % frame_every == 0 {
                let frame = m.sim.frame();
                meas.frame(&frame);
                if meas.obs.frames() % sizes_every == 0 {
                    meas.sizes.sample(&frame);
                }
            }
            if clock.due() {
                progress(m.sim.time(), relax_time + proto.measure, "measure");
            }
            Ok(())
        })?;
        blocks.push(Block {
            t: mill.sim.time(),
            phase: "measure".into(),
            fractures: mill.sim.breakage().fractures() - f0,
            particles: mill.grain_count() as u64,
            power,
            torque,
        });
    }
    let measured = mill.sim.time() - t_start;
    let wall = clock.start.elapsed().as_secs_f64();
    let last = mill.sim.frame();

    // Files.
    write_blocks(dir, &blocks)?;
    write_fields(dir, &meas.obs)?;
    write_chains(dir, &meas.obs)?;
    write_fragments(dir, &meas.sizes)?;
    write_snapshot(dir, &last)?;

    let mblocks: Vec<&Block> = blocks.iter().filter(|b| b.phase == "measure").collect();
    let est =
        |f: &dyn Fn(&Block) -> f64| Estimate::of(&mblocks.iter().map(|b| f(b)).collect::<Vec<_>>());
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let rows = meas.obs.statistics().rows();
    let chains: u64 = rows.iter().map(|r| r.1).sum();
    let fit = meas.obs.fit();
    let fractures = mill.sim.breakage().fractures() - f_start;
    let mass_now = mill.sim.particles().free_mass() + mill.sim.breakage().booked_mass();
    let result = TaskResult {
        key: spec.key(),
        spec: spec.clone(),
        drum_radius: m,
        inner_radius: mill.layout.inner_radius,
        critical_speed: mill.layout.critical_speed,
        omega: mill.layout.omega,
        grains_initial: mill.layout.grains.len() as u64,
        wall_particles: mill.layout.wall_particles() as u64,
        fill: mill.layout.fill,
        dt,
        breakage: mill.sim.breakage().sieve_radius().is_some(),
        relax_time,
        stationary,
        stationarity_z: verdict_z,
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
        mass_error: (mass_now - mass0) / mass0,
        steps: mill.sim.steps(),
        free_particle_steps: free_steps,
    };
    let cpu = thread_cpu_seconds().map(|c| c - cpu0);
    let busy = cpu.unwrap_or(wall);
    let timing = Timing {
        wall_seconds: wall,
        cpu_seconds: cpu,
        particle_steps_per_s: free_steps as f64 / busy,
        seconds_per_sim_second: busy / mill.sim.time(),
        host_threads: std::thread::available_parallelism().map_or(1, usize::from),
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

/// Numbers as Rust prints them: the shortest text that reads back to the same `f64`.
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn write_blocks(dir: &Path, blocks: &[Block]) -> Res<()> {
    let mut s = String::from("t,phase,fractures,particles,power,torque\n");
    for b in blocks {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            num(b.t),
            b.phase,
            b.fractures,
            b.particles,
            num(b.power),
            num(b.torque)
        );
    }
    std::fs::write(dir.join("blocks.csv"), s)?;
    Ok(())
}

/// Per cell, per frame: fracture events (whole run), sum of `P_i`, grains, grains above
/// the Fig. 13 threshold in and outside chains.
fn write_fields(dir: &Path, obs: &Observables<D2>) -> Res<()> {
    let (Some(fields), Some(events)) = (obs.fields(), obs.events()) else {
        return Ok(());
    };
    let grid = *events.grid();
    let p = fields.pressure.mean_per_frame();
    let g = fields.grains.mean_per_frame();
    let c = fields.above_in_chain.mean_per_frame();
    let f = fields.above_free.mean_per_frame();
    let mut s = String::from("cell,x,y,events,pressure,grains,above_chain,above_free\n");
    for k in 0..grid.len() {
        let [x, y] = grid.centre(k);
        let _ = writeln!(
            s,
            "{k},{},{},{},{},{},{},{}",
            num(x),
            num(y),
            events.sums()[k],
            num(p[k]),
            num(g[k]),
            num(c[k]),
            num(f[k])
        );
    }
    std::fs::write(dir.join("fields.csv"), s)?;
    Ok(())
}

/// Fig. 10 (chain frequency and maximal pressure against length) and Fig. 11 (mean maximal
/// force along chains of the profile length).
fn write_chains(dir: &Path, obs: &Observables<D2>) -> Res<()> {
    let mut s = String::from("length,count,mean_p_max,se_p_max\n");
    for (l, n, mean, se) in obs.statistics().rows() {
        let _ = writeln!(s, "{l},{n},{},{}", num(mean), num(se));
    }
    std::fs::write(dir.join("chains.csv"), s)?;
    let prof = obs.profile();
    let mut s = String::from("position,mean_max_force,se,chains\n");
    for (k, (m, e)) in prof.mean().iter().zip(prof.std_err()).enumerate() {
        let _ = writeln!(s, "{},{},{},{}", k + 1, num(*m), num(e), prof.chains());
    }
    std::fs::write(dir.join("profile.csv"), s)?;
    Ok(())
}

/// Fig. 5: mass fraction per logarithmic mass bin, one row per sample time.
fn write_fragments(dir: &Path, d: &FragmentDistribution) -> Res<()> {
    let edges = d.bins().edges();
    let mut s = String::from("time,bin,lo,hi,mass_fraction,count\n");
    for ((t, row), counts) in d.times().iter().zip(d.rows()).zip(d.counts()) {
        for k in 0..row.len() {
            let _ = writeln!(
                s,
                "{},{k},{},{},{},{}",
                num(*t),
                num(edges[k]),
                num(edges[k + 1]),
                num(row[k]),
                counts[k]
            );
        }
    }
    std::fs::write(dir.join("fragments.csv"), s)?;
    Ok(())
}

/// The last frame (Figs. 4, 9): particles and particle contacts, enough to recompute the
/// pressures and chains when drawing.
fn write_snapshot(dir: &Path, frame: &Frame<D2>) -> Res<()> {
    let mut s = format!("# time {}\nx,y,radius,mass,driven\n", num(frame.time));
    for i in 0..frame.positions.len() {
        let p = frame.positions[i];
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            num(p.x),
            num(p.y),
            num(frame.radii[i]),
            num(frame.masses[i]),
            u8::from(frame.flags[i].is_driven())
        );
    }
    std::fs::write(dir.join("snapshot_particles.csv"), s)?;
    let mut s = String::from("a,b,nx,ny,overlap,normal_force\n");
    for c in &frame.contacts {
        let b = match c.b {
            Partner::Particle(b) => b as i64,
            Partner::Wall(w) => -1 - w as i64,
        };
        let _ = writeln!(
            s,
            "{},{b},{},{},{},{}",
            c.a,
            num(c.normal.x),
            num(c.normal.y),
            num(c.overlap),
            num(c.normal_force)
        );
    }
    std::fs::write(dir.join("snapshot_contacts.csv"), s)?;
    Ok(())
}
