//! Work-precision sweep: error against CPU time per simulated second for every integrator
//! (Gear 6, velocity Verlet, semi-implicit Euler, each also with the touch-resolving
//! [`TouchResolved`] wrapper) and every law (paper law literal and clamped, Cundall-Strack)
//! on reference problems with known answers. See `docs/accuracy.md`.
//!
//! ```text
//! cargo run --release --example work_precision -- [--quick] [--out DIR]
//! ```
//! Writes `DIR/work_precision.csv`, the log-log panels as `DIR/work_precision.svg` and
//! `.png` (`grist::io::picture`) and the table as `DIR/work_precision.txt`; prints the table
//! on stderr and one JSON summary line on stdout.

use clap::Parser;
use glam::DVec2;
use grist::contact::{closed_form, TouchResolved};
use grist::io::picture::{Canvas, LinePlot, Rgb, Series, Style};
use grist::prelude::*;
use std::fmt::Write as _;

const RADIUS: f64 = 0.1;
/// Steps of free flight after a release before rebound velocities are read (Gear 6 carries
/// a transient of its higher derivatives for a few steps after a force jump).
const SETTLE_STEPS: u64 = 20;
const SPEED: f64 = 10.0;

// ------------------------------------------------------------------ CPU time

#[cfg(target_os = "linux")]
fn cpu_seconds() -> f64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clk: i32, ts: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the call only writes into it.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
    } else {
        wall_seconds()
    }
}

#[cfg(not(target_os = "linux"))]
fn cpu_seconds() -> f64 {
    wall_seconds()
}

fn wall_seconds() -> f64 {
    use std::sync::OnceLock;
    static START: OnceLock<std::time::Instant> = OnceLock::new();
    START
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_secs_f64()
}

// ------------------------------------------------------------------ options

/// Error against CPU time per simulated second, for every integrator and law.
#[derive(Parser, Debug)]
#[command(
    name = "work_precision",
    override_usage = "cargo run --release --example work_precision -- [OPTIONS]"
)]
struct Options {
    /// Fewer time steps and shorter runs (about 20 s)
    #[arg(long)]
    quick: bool,
    /// Output directory for work_precision.csv, .svg, .png and .txt
    #[arg(long, value_name = "DIR", default_value = "target/work_precision")]
    out: std::path::PathBuf,
}

// ------------------------------------------------------------------ laws and integrators

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum LawKind {
    Literal,
    Clamped,
    Cundall,
}

impl LawKind {
    const ALL: [LawKind; 3] = [LawKind::Literal, LawKind::Clamped, LawKind::Cundall];
    fn name(self) -> &'static str {
        match self {
            LawKind::Literal => "paper-literal",
            LawKind::Clamped => "paper-clamped",
            LawKind::Cundall => "cundall-strack",
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum IntegKind {
    Gear,
    Verlet,
    Euler,
}

impl IntegKind {
    const ALL: [IntegKind; 3] = [IntegKind::Gear, IntegKind::Verlet, IntegKind::Euler];
    fn name(self) -> &'static str {
        match self {
            IntegKind::Gear => "gear6",
            IntegKind::Verlet => "verlet",
            IntegKind::Euler => "euler",
        }
    }
}

/// One integrator curve: an integrator, with or without the touch-resolving wrapper.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
struct Method {
    integ: IntegKind,
    touch: bool,
}

impl Method {
    fn name(self) -> String {
        if self.touch {
            format!("{}+touch", self.integ.name())
        } else {
            self.integ.name().to_string()
        }
    }
    fn all() -> Vec<Method> {
        let mut v = Vec::new();
        for touch in [false, true] {
            for integ in IntegKind::ALL {
                v.push(Method { integ, touch });
            }
        }
        v
    }
}

/// Parameters of a law in the paper's CGS units.
#[derive(Clone, Copy, Debug)]
struct LawParams {
    stiffness: f64,
    gamma_n: f64,
    gamma_t: f64,
    mu: f64,
}

const PAPER: LawParams = LawParams {
    stiffness: 8.0e6,
    gamma_n: 800.0,
    gamma_t: 3000.0,
    mu: 0.5,
};

/// Something that runs a scene generically: the problem's code.
trait Scene {
    type Output;
    fn run<L: ContactLaw<D2>, I: Integrator<D2>>(
        &self,
        law: L,
        integ: I,
    ) -> Result<Self::Output, grist::Error>;
}

fn dispatch_integ<S: Scene, L: ContactLaw<D2>>(
    scene: &S,
    law: L,
    m: Method,
) -> Result<S::Output, grist::Error> {
    macro_rules! go {
        ($i:expr) => {{
            let integ = $i;
            if m.touch {
                let l = TouchResolved::for_integrator::<D2, _>(law, &integ);
                scene.run(l, integ)
            } else {
                scene.run(law, integ)
            }
        }};
    }
    match m.integ {
        IntegKind::Gear => go!(Gear6::<D2>::new()),
        IntegKind::Verlet => go!(VelocityVerlet::<D2>::new()),
        IntegKind::Euler => go!(SymplecticEuler),
    }
}

fn dispatch<S: Scene>(
    scene: &S,
    law: LawKind,
    p: LawParams,
    m: Method,
) -> Result<S::Output, grist::Error> {
    match law {
        LawKind::Literal | LawKind::Clamped => {
            let mode = if law == LawKind::Literal {
                NormalMode::Literal
            } else {
                NormalMode::Clamped
            };
            let l = PaperLaw {
                stiffness: p.stiffness,
                gamma_n: p.gamma_n,
                gamma_t: p.gamma_t,
                mu: p.mu,
                normal_mode: mode,
            };
            dispatch_integ(scene, l, m)
        }
        LawKind::Cundall => {
            let l = CundallStrack {
                stiffness: p.stiffness,
                tangential_stiffness: p.stiffness * 2.0 / 7.0,
                gamma_n: p.gamma_n,
                gamma_t: p.gamma_n * 0.5,
                mu: p.mu,
                normal_mode: NormalMode::Literal,
            };
            dispatch_integ(scene, l, m)
        }
    }
}

fn disk_mass() -> f64 {
    2.5 * std::f64::consts::PI * RADIUS * RADIUS
}

// ------------------------------------------------------------------ head-on collision

/// Two equal disks approach head-on at `SPEED`; the touch happens at fraction `phase` of a
/// step after the first step.
struct HeadOn {
    steps_per_contact: f64,
    phase: f64,
    clamped: bool,
}

struct HeadOnResult {
    restitution: f64,
    contact_time: f64,
    sim_time: f64,
}

impl HeadOn {
    fn reference(p: LawParams, clamped: bool) -> (f64, f64) {
        let m_eff = 0.5 * disk_mass();
        if clamped {
            (
                closed_form::restitution_clamped(p.stiffness, p.gamma_n, m_eff),
                closed_form::contact_time_clamped(p.stiffness, p.gamma_n, m_eff),
            )
        } else {
            (
                closed_form::restitution_literal(p.stiffness, p.gamma_n, m_eff),
                closed_form::contact_time_literal(p.stiffness, p.gamma_n, m_eff),
            )
        }
    }
}

impl Scene for HeadOn {
    type Output = HeadOnResult;
    fn run<L: ContactLaw<D2>, I: Integrator<D2>>(
        &self,
        law: L,
        integ: I,
    ) -> Result<HeadOnResult, grist::Error> {
        let m_eff = 0.5 * disk_mass();
        let (_, tc) = HeadOn::reference(PAPER, self.clamped);
        let dt = tc / self.steps_per_contact;
        let gap = SPEED * dt * (1.0 + self.phase);
        let x = RADIUS + 0.5 * gap;
        let mut sim = Simulation::<D2, _, _>::builder(law, integ)
            .dt(dt)
            .particle(
                ParticleSpec::new(DVec2::new(-x, 0.0), RADIUS)
                    .with_velocity(DVec2::new(0.5 * SPEED, 0.0)),
            )
            .particle(
                ParticleSpec::new(DVec2::new(x, 0.0), RADIUS)
                    .with_velocity(DVec2::new(-0.5 * SPEED, 0.0)),
            )
            .build()?;
        let state = |sim: &Simulation<D2, L, I>| {
            let p = sim.particles();
            let gap = (p.pos[1].x - p.pos[0].x) - 2.0 * RADIUS;
            let vrel = p.vel[1].x - p.vel[0].x; // > 0: separating
            (gap, vrel)
        };
        let mut t_touch = f64::NAN;
        let (mut gap_prev, mut v_prev) = state(&sim);
        let mut t_prev = 0.0;
        let max_steps = (10.0 * self.steps_per_contact) as u64 + 100;
        for _ in 0..max_steps {
            sim.step()?;
            let (gap, vrel) = state(&sim);
            if t_touch.is_nan() && gap < 0.0 {
                // Free flight before the touch is exact: extrapolate from the last
                // separated state.
                t_touch = t_prev + gap_prev / (-v_prev);
            }
            if !t_touch.is_nan() && gap > 0.0 {
                // Free flight after the release: extrapolate back to gap 0 (literal) or to
                // the overlap where the clamped force vanished, xi_1 = m gamma v / Y.
                let xi1 = if self.clamped {
                    m_eff * PAPER.gamma_n * vrel / PAPER.stiffness
                } else {
                    0.0
                };
                let t_release = sim.time() - (gap + xi1) / vrel;
                // Velocities after the integrator's transient has settled (free flight).
                sim.run_steps(SETTLE_STEPS)?;
                let (_, vrel) = state(&sim);
                return Ok(HeadOnResult {
                    restitution: vrel / SPEED,
                    contact_time: t_release - t_touch,
                    sim_time: sim.time(),
                });
            }
            gap_prev = gap;
            v_prev = vrel;
            t_prev = sim.time();
        }
        Ok(HeadOnResult {
            restitution: f64::NAN,
            contact_time: f64::NAN,
            sim_time: sim.time(),
        })
    }
}

// ------------------------------------------------------------------ oblique impact on a wall

/// A disk hits the plane y = 0 with velocity `(vt, -vn)`; touch at fraction `phase`.
/// `phase < 0` starts exactly at touch (used for the reference).
struct Oblique {
    steps_per_contact: f64,
    phase: f64,
    vt: f64,
    vn: f64,
}

struct ObliqueResult {
    vx: f64,
    spin: f64,
    sim_time: f64,
}

impl Scene for Oblique {
    type Output = ObliqueResult;
    fn run<L: ContactLaw<D2>, I: Integrator<D2>>(
        &self,
        law: L,
        integ: I,
    ) -> Result<ObliqueResult, grist::Error> {
        let tc = law.timescale(disk_mass()).contact_time;
        let dt = tc / self.steps_per_contact;
        let y = if self.phase < 0.0 {
            RADIUS - 1e-15
        } else {
            RADIUS + self.vn * dt * (1.0 + self.phase)
        };
        // The reference runs (`phase < 0`) start in contact, 1e-15 cm deep: allowed
        // explicitly since the builder refuses initial wall overlaps (issue 10).
        let mut sim = Simulation::<D2, _, _>::builder(law, integ)
            .dt(dt)
            .allow_initial_overlap(self.phase < 0.0)
            .wall(Plane::new(DVec2::ZERO, DVec2::Y)?)
            .particle(
                ParticleSpec::new(DVec2::new(0.0, y), RADIUS)
                    .with_velocity(DVec2::new(self.vt, -self.vn)),
            )
            .build()?;
        let mut touched = self.phase < 0.0;
        let max_steps = (10.0 * self.steps_per_contact) as u64 + 100;
        for _ in 0..max_steps {
            sim.step()?;
            let p = sim.particles();
            let gap = p.pos[0].y - RADIUS;
            if gap < 0.0 {
                touched = true;
            } else if touched {
                sim.run_steps(SETTLE_STEPS)?;
                let p = sim.particles();
                return Ok(ObliqueResult {
                    vx: p.vel[0].x,
                    spin: p.spin[0],
                    sim_time: sim.time(),
                });
            }
        }
        Ok(ObliqueResult {
            vx: f64::NAN,
            spin: f64::NAN,
            sim_time: sim.time(),
        })
    }
}

// ------------------------------------------------------------------ dense elastic bed

/// 100 polydisperse frictionless elastic disks in a box under gravity with random
/// velocities, run for `duration`: relative energy drift.
struct ElasticBed {
    steps_per_contact: f64,
    duration: f64,
}

struct BedResult {
    final_drift: f64,
    max_drift: f64,
    sim_time: f64,
}

fn bed_specs(seed: u64) -> Vec<ParticleSpec<D2>> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut v = Vec::new();
    for row in 0..10 {
        for col in 0..10 {
            let r = rng.random_range(0.08..0.12);
            let x = 0.125 + 0.25 * col as f64;
            let y = 0.125 + 0.25 * row as f64;
            let vel = DVec2::new(rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0));
            v.push(ParticleSpec::new(DVec2::new(x, y), r).with_velocity(vel));
        }
    }
    v
}

impl Scene for ElasticBed {
    type Output = BedResult;
    fn run<L: ContactLaw<D2>, I: Integrator<D2>>(
        &self,
        law: L,
        integ: I,
    ) -> Result<BedResult, grist::Error> {
        let specs = bed_specs(7);
        let r_min = specs.iter().map(|s| s.radius).fold(f64::INFINITY, f64::min);
        let m_min = 2.5 * std::f64::consts::PI * r_min * r_min;
        let dt = law.timescale(0.5 * m_min).contact_time / self.steps_per_contact;
        let mut sim = Simulation::<D2, _, _>::builder(law, integ)
            .dt(dt)
            .gravity(DVec2::new(0.0, -981.0))
            .wall(Plane::new(DVec2::ZERO, DVec2::Y)?)
            .wall(Plane::new(DVec2::ZERO, DVec2::X)?)
            .wall(Plane::new(DVec2::new(2.5, 0.0), -DVec2::X)?)
            .particles(specs)
            .build()?;
        let e0 = sim.total_energy();
        let scale = sim.particles().kinetic_energy() + sim.elastic_energy();
        let n = (self.duration / sim.dt()).ceil() as u64;
        let sample = (n / 50).max(1);
        let mut max_drift: f64 = 0.0;
        for k in 1..=n {
            sim.step()?;
            if k % sample == 0 || k == n {
                let d = (sim.total_energy() - e0).abs() / scale;
                max_drift = max_drift.max(d);
            }
        }
        Ok(BedResult {
            final_drift: (sim.total_energy() - e0).abs() / scale,
            max_drift,
            sim_time: sim.time(),
        })
    }
}

// ------------------------------------------------------------------ settling column

/// A column of `N_COLUMN` disks standing on the floor under gravity, released from half
/// their static overlaps, run
/// for `duration`: error of the resting overlaps against the static solution
/// `xi_k = k m g / Y` and the time when the excess energy `E - E_static` first falls below
/// `REST_FRACTION` of its initial value.
struct Column {
    steps_per_contact: f64,
    duration: f64,
}

const N_COLUMN: usize = 4;
const REST_FRACTION: f64 = 1e-6;
const G: f64 = 981.0;

struct ColumnResult {
    overlap_error: f64,
    rest_time: f64,
    sim_time: f64,
}

impl Column {
    /// Static overlaps, bottom (floor) contact first, and the static total energy.
    fn static_solution(stiffness: f64) -> (Vec<f64>, f64) {
        let m = disk_mass();
        let xi: Vec<f64> = (0..N_COLUMN)
            .map(|k| (N_COLUMN - k) as f64 * m * G / stiffness)
            .collect();
        // Heights of the centres.
        let mut y = RADIUS - xi[0];
        let mut e = 0.5 * stiffness * xi[0] * xi[0] + m * G * y;
        for x in &xi[1..] {
            y += 2.0 * RADIUS - x;
            e += 0.5 * stiffness * x * x + m * G * y;
        }
        (xi, e)
    }
}

impl Scene for Column {
    type Output = ColumnResult;
    fn run<L: ContactLaw<D2>, I: Integrator<D2>>(
        &self,
        law: L,
        integ: I,
    ) -> Result<ColumnResult, grist::Error> {
        // Start from half the static overlaps at rest: the column then oscillates about
        // its static state without ever opening a contact (no touch or release events).
        let stiffness = law.timescale(1.0).omega0.powi(2);
        let (xi0, _) = Column::static_solution(stiffness);
        let mut y = RADIUS - 0.5 * xi0[0];
        let mut specs = Vec::new();
        for (k, xi) in xi0.iter().enumerate() {
            if k > 0 {
                y += 2.0 * RADIUS - 0.5 * xi;
            }
            specs.push(ParticleSpec::new(DVec2::new(0.0, y), RADIUS));
        }
        let dt = law.timescale(0.5 * disk_mass()).contact_time / self.steps_per_contact;
        let mut sim = Simulation::<D2, _, _>::builder(law, integ)
            .dt(dt)
            .gravity(DVec2::new(0.0, -G))
            .wall(Plane::new(DVec2::ZERO, DVec2::Y)?)
            .allow_initial_overlap(true)
            .particles(specs)
            .build()?;
        let (xi_static, e_static) = Column::static_solution(stiffness);
        let excess0 = sim.total_energy() - e_static;
        let n = (self.duration / sim.dt()).ceil() as u64;
        let mut rest_time = f64::NAN;
        let (mut t_prev, mut x_prev) = (0.0, excess0);
        for _ in 0..n {
            sim.step()?;
            if rest_time.is_nan() {
                let x = sim.total_energy() - e_static;
                if x < REST_FRACTION * excess0 {
                    // Log-linear interpolation of the crossing.
                    let target = (REST_FRACTION * excess0).ln();
                    let (a, b) = (x_prev.max(1e-300).ln(), x.max(1e-300).ln());
                    let f = if a > b { (a - target) / (a - b) } else { 1.0 };
                    rest_time = t_prev + f.clamp(0.0, 1.0) * (sim.time() - t_prev);
                }
                t_prev = sim.time();
                x_prev = x;
            }
        }
        let p = sim.particles();
        let mut order: Vec<usize> = (0..p.len()).collect();
        order.sort_by(|&a, &b| p.pos[a].y.total_cmp(&p.pos[b].y));
        let mut err: f64 = 0.0;
        let mut below = 0.0;
        for (k, &i) in order.iter().enumerate() {
            let xi = if k == 0 {
                RADIUS - p.pos[i].y
            } else {
                2.0 * RADIUS - (p.pos[i].y - below)
            };
            below = p.pos[i].y;
            err = err.max((xi - xi_static[k]).abs() / xi_static[k]);
        }
        Ok(ColumnResult {
            overlap_error: err,
            rest_time,
            sim_time: sim.time(),
        })
    }
}

// ------------------------------------------------------------------ measurement driver

/// One row of the results.
#[derive(Clone, Debug)]
struct Row {
    problem: &'static str,
    law: &'static str,
    method: String,
    steps_per_contact: f64,
    error: f64,
    cpu_per_sim_s: f64,
    status: &'static str,
}

/// Runs `f` until at least `min_cpu` seconds of CPU were spent; returns the output of the
/// first run and the smallest CPU seconds of one call per simulated second (the minimum
/// over repeats is robust against other jobs sharing the machine).
fn timed<T>(
    min_cpu: f64,
    min_calls: u32,
    mut f: impl FnMut() -> Result<(T, f64), grist::Error>,
) -> Result<(T, f64), grist::Error> {
    let start = cpu_seconds();
    let (first, sim_time) = f()?;
    let mut best = cpu_seconds() - start;
    let mut calls = 1u32;
    while (cpu_seconds() - start < min_cpu || calls < min_calls) && calls < 1000 {
        let t = cpu_seconds();
        f()?;
        best = best.min(cpu_seconds() - t);
        calls += 1;
    }
    Ok((first, best / sim_time))
}

fn status_of(e: &grist::Error) -> &'static str {
    match e {
        grist::Error::Config(ConfigError::TimeStepTooLarge { .. }) => "refused:dt-too-large",
        grist::Error::Step(StepError::NonFinite { .. }) => "stopped:non-finite",
        grist::Error::Step(StepError::Interpenetration { .. }) => "stopped:interpenetration",
        _ => "error",
    }
}

fn log_spaced(lo: f64, hi: f64, k: usize) -> Vec<f64> {
    (0..k)
        .map(|i| {
            let f = i as f64 / (k - 1) as f64;
            // Non-integer resolutions: with t_c / dt an integer the release would always
            // happen at the same place in the step as the touch, and their first-order
            // errors would partly cancel.
            (lo.ln() + f * (hi.ln() - lo.ln())).exp() * 1.0137
        })
        .collect()
}

const PHASES: [f64; 4] = [0.05, 0.3, 0.55, 0.8];

/// Runs the scene built by `scene_at` at every touch phase of [`PHASES`] and hands each
/// result to `record`; returns the CPU seconds per simulated second of the first phase
/// (timed for at least `min_cpu`) and the status (`"ok"`, or why the first failing run
/// stopped, after which the remaining phases are skipped).
fn over_phases<S: Scene>(
    scene_at: impl Fn(f64) -> S,
    law: LawKind,
    m: Method,
    min_cpu: f64,
    sim_time: impl Fn(&S::Output) -> f64,
    mut record: impl FnMut(&S::Output),
) -> (f64, &'static str) {
    let mut cpu = 0.0;
    for (k, &phase) in PHASES.iter().enumerate() {
        let scene = scene_at(phase);
        let budget = if k == 0 { min_cpu } else { 0.0 };
        match timed(budget, 1, || {
            dispatch(&scene, law, PAPER, m).map(|r| {
                let s = sim_time(&r);
                (r, s)
            })
        }) {
            Ok((r, c)) => {
                if k == 0 {
                    cpu = c;
                }
                record(&r);
            }
            Err(e) => return (cpu, status_of(&e)),
        }
    }
    (cpu, "ok")
}

fn sweep_head_on(rows: &mut Vec<Row>, ns: &[f64], min_cpu: f64) {
    for law in LawKind::ALL {
        let clamped = law == LawKind::Clamped;
        let (e_ref, tc_ref) = HeadOn::reference(PAPER, clamped);
        for m in Method::all() {
            for &n in ns {
                let mut e_err: f64 = 0.0;
                let mut t_err: f64 = 0.0;
                let scene_at = |phase| HeadOn {
                    steps_per_contact: n,
                    phase,
                    clamped,
                };
                let (cpu, status) = over_phases(
                    scene_at,
                    law,
                    m,
                    min_cpu,
                    |r| r.sim_time,
                    |r| {
                        e_err = e_err.max((r.restitution / e_ref - 1.0).abs());
                        t_err = t_err.max((r.contact_time / tc_ref - 1.0).abs());
                    },
                );
                for (problem, err) in [("head-on e_n", e_err), ("head-on t_c", t_err)] {
                    rows.push(Row {
                        problem,
                        law: law.name(),
                        method: m.name(),
                        steps_per_contact: n,
                        error: if status == "ok" { err } else { f64::NAN },
                        cpu_per_sim_s: cpu,
                        status,
                    });
                }
            }
        }
    }
}

/// Reference rebound of an oblique impact: Verlet with the touch wrapper started exactly at
/// touch at `n_ref` steps per contact; returns the reference and its estimated error (the
/// difference to the run at `n_ref / 2`).
fn oblique_reference(law: LawKind, vt: f64, vn: f64, n_ref: f64) -> ((f64, f64), f64) {
    let m = Method {
        integ: IntegKind::Verlet,
        touch: true,
    };
    let run = |n| {
        let r = dispatch(
            &Oblique {
                steps_per_contact: n,
                phase: -1.0,
                vt,
                vn,
            },
            law,
            PAPER,
            m,
        )
        .expect("reference run");
        (r.vx, r.spin)
    };
    let a = run(n_ref);
    let b = run(0.5 * n_ref);
    let speed = (vt * vt + vn * vn).sqrt();
    let err = (a.0 - b.0).abs().max(RADIUS * (a.1 - b.1).abs()) / speed;
    (a, err)
}

fn sweep_oblique(
    rows: &mut Vec<Row>,
    ns: &[f64],
    min_cpu: f64,
    n_ref: f64,
    notes: &mut Vec<String>,
) {
    for (problem, vt, vn) in [
        ("oblique sliding", 20.0, 5.0),
        ("oblique sticking", 1.0, 5.0),
    ] {
        for law in LawKind::ALL {
            let ((vx_ref, w_ref), ref_err) = oblique_reference(law, vt, vn, n_ref);
            notes.push(format!(
                "{problem} {}: reference v_x = {vx_ref:.9} cm/s, spin = {w_ref:.9} rad/s, estimated reference error {ref_err:.1e} (of |v|)",
                law.name()
            ));
            let speed = (vt * vt + vn * vn).sqrt();
            for m in Method::all() {
                for &n in ns {
                    let mut err: f64 = 0.0;
                    let scene_at = |phase| Oblique {
                        steps_per_contact: n,
                        phase,
                        vt,
                        vn,
                    };
                    let (cpu, status) = over_phases(
                        scene_at,
                        law,
                        m,
                        min_cpu,
                        |r| r.sim_time,
                        |r| {
                            let e =
                                (r.vx - vx_ref).abs().max(RADIUS * (r.spin - w_ref).abs()) / speed;
                            err = err.max(e);
                        },
                    );
                    rows.push(Row {
                        problem,
                        law: law.name(),
                        method: m.name(),
                        steps_per_contact: n,
                        error: if status == "ok" { err } else { f64::NAN },
                        cpu_per_sim_s: cpu,
                        status,
                    });
                }
            }
        }
    }
}

fn sweep_bed(rows: &mut Vec<Row>, ns: &[f64], duration: f64, repeats: u32) {
    let elastic = LawParams {
        stiffness: 8.0e6,
        gamma_n: 0.0,
        gamma_t: 0.0,
        mu: 0.0,
    };
    for m in Method::all().into_iter().filter(|m| !m.touch) {
        for &n in ns {
            let scene = ElasticBed {
                steps_per_contact: n,
                duration,
            };
            let res = timed(0.0, repeats, || {
                dispatch(&scene, LawKind::Literal, elastic, m).map(|r| {
                    let s = r.sim_time;
                    (r, s)
                })
            });
            let (final_drift, max_drift, cpu, status) = match res {
                Ok((r, c)) => (r.final_drift, r.max_drift, c, "ok"),
                Err(e) => (f64::NAN, f64::NAN, 0.0, status_of(&e)),
            };
            for (problem, err) in [
                ("elastic bed final drift", final_drift),
                ("elastic bed max drift", max_drift),
            ] {
                rows.push(Row {
                    problem,
                    law: "elastic-frictionless",
                    method: m.name(),
                    steps_per_contact: n,
                    error: err,
                    cpu_per_sim_s: cpu,
                    status,
                });
            }
            eprint!(".");
        }
    }
}

fn sweep_column(
    rows: &mut Vec<Row>,
    ns: &[f64],
    duration: f64,
    repeats: u32,
    n_ref: f64,
    notes: &mut Vec<String>,
) {
    for law in LawKind::ALL {
        let reference = |n| {
            dispatch(
                &Column {
                    steps_per_contact: n,
                    duration,
                },
                law,
                PAPER,
                Method {
                    integ: IntegKind::Verlet,
                    touch: true,
                },
            )
            .expect("reference column")
            .rest_time
        };
        let t_ref = reference(n_ref);
        let t_ref2 = reference(0.5 * n_ref);
        notes.push(format!(
            "settling column {}: reference time to rest {t_ref:.6e} s (difference to half resolution {:.1e} relative)",
            law.name(),
            (t_ref / t_ref2 - 1.0).abs()
        ));
        for m in Method::all() {
            for &n in ns {
                let scene = Column {
                    steps_per_contact: n,
                    duration,
                };
                let res = timed(0.0, repeats, || {
                    dispatch(&scene, law, PAPER, m).map(|r| {
                        let s = r.sim_time;
                        (r, s)
                    })
                });
                let (ov, rest, cpu, status) = match res {
                    Ok((r, c)) => (r.overlap_error, (r.rest_time / t_ref - 1.0).abs(), c, "ok"),
                    Err(e) => (f64::NAN, f64::NAN, 0.0, status_of(&e)),
                };
                for (problem, err) in [("column rest overlaps", ov), ("column time to rest", rest)]
                {
                    rows.push(Row {
                        problem,
                        law: law.name(),
                        method: m.name(),
                        steps_per_contact: n,
                        error: err,
                        cpu_per_sim_s: cpu,
                        status,
                    });
                }
                eprint!(".");
            }
        }
    }
}

// ------------------------------------------------------------------ analysis and output

/// Least-squares slope of `-log(err)` against `log(n)` over finite, positive errors above
/// `floor` (the observed order).
fn observed_order(points: &[(f64, f64)], floor: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(_, e)| e.is_finite() && *e > floor)
        .map(|(n, e)| (n.ln(), e.ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let k = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(-sxy / sxx)
}

fn groups(rows: &[Row]) -> Vec<(&'static str, &'static str, String)> {
    let mut g: Vec<(&'static str, &'static str, String)> = Vec::new();
    for r in rows {
        let key = (r.problem, r.law, r.method.clone());
        if !g.contains(&key) {
            g.push(key);
        }
    }
    g
}

fn write_csv(rows: &[Row], path: &std::path::Path) -> std::io::Result<()> {
    let mut s = String::from("problem,law,method,steps_per_contact,error,cpu_s_per_sim_s,status\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{:.6e},{:.6e},{}",
            r.problem, r.law, r.method, r.steps_per_contact, r.error, r.cpu_per_sim_s, r.status
        );
    }
    std::fs::write(path, s)
}

/// Colour of an integrator's curves; the touch-resolving variants are dashed.
fn colour(method: &str) -> (Rgb, Style) {
    let c = if method.starts_with("gear6") {
        Rgb(31, 119, 180)
    } else if method.starts_with("verlet") {
        Rgb(214, 39, 40)
    } else {
        Rgb(44, 160, 44)
    };
    let style = if method.ends_with("+touch") {
        Style::Dashed
    } else {
        Style::LineMarkers
    };
    (c, style)
}

/// Pixel size of one panel.
const PANEL: (u32, u32) = (460, 340);
/// Panels per row.
const COLUMNS: u32 = 3;

/// One log-log panel (error against CPU s per simulated s) of a (problem, law) pair, one
/// curve per method; the problem is the title, the law is named on the y axis, the legend
/// only on the first panel.
fn panel(rows: &[Row], problem: &str, law: &str, legend: bool) -> Option<LinePlot> {
    let mut plot = LinePlot::new()
        .title(problem)
        .x_label("CPU s per simulated s")
        .y_label(format!("error ({law})"))
        .log_x(true)
        .log_y(true)
        .size(PANEL.0, PANEL.1);
    let mut any = false;
    for m in Method::all() {
        let name = m.name();
        let mut line: Vec<&Row> = rows
            .iter()
            .filter(|r| {
                r.problem == problem
                    && r.law == law
                    && r.method == name
                    && r.error.is_finite()
                    && r.error > 0.0
                    && r.cpu_per_sim_s > 0.0
            })
            .collect();
        if line.is_empty() {
            continue;
        }
        line.sort_by(|a, b| a.steps_per_contact.total_cmp(&b.steps_per_contact));
        let (c, style) = colour(&name);
        let x = line.iter().map(|r| r.cpu_per_sim_s).collect();
        let y = line.iter().map(|r| r.error.max(1e-16)).collect();
        let label = if legend { name } else { String::new() };
        plot = plot.series(Series::line(label, x, y).style(style).color(c));
        any = true;
    }
    any.then_some(plot)
}

/// A grid of [`panel`]s, one per (problem, law), drawn by `grist::io::picture`.
fn figure(rows: &[Row]) -> Result<Canvas, grist::io::OutputError> {
    let mut panels: Vec<(&str, &str)> = Vec::new();
    for r in rows {
        if !panels.contains(&(r.problem, r.law)) {
            panels.push((r.problem, r.law));
        }
    }
    let plots: Vec<LinePlot> = panels
        .iter()
        .enumerate()
        .filter_map(|(k, (problem, law))| panel(rows, problem, law, k == 0))
        .collect();
    let n = plots.len().max(1) as u32;
    let cols = COLUMNS.min(n);
    let mut canvas = Canvas::new(PANEL.0 * cols, PANEL.1 * n.div_ceil(cols))?;
    for (k, plot) in plots.iter().enumerate() {
        let k = k as u32;
        let (dx, dy) = (f64::from(k % cols * PANEL.0), f64::from(k / cols * PANEL.1));
        canvas.draw_at(plot.to_canvas()?, dx, dy);
    }
    Ok(canvas)
}

/// Writes the figure as SVG and, with the `png` feature, PNG.
fn write_figure(rows: &[Row], svg: &std::path::Path, png: &std::path::Path) -> Result<(), String> {
    let canvas = figure(rows).map_err(|e| e.to_string())?;
    canvas.write_svg(svg).map_err(|e| e.to_string())?;
    #[cfg(feature = "png")]
    canvas.write_png(png).map_err(|e| e.to_string())?;
    #[cfg(not(feature = "png"))]
    let _ = png;
    Ok(())
}

/// The output names inside `dir`.
const OUTPUTS: [&str; 4] = [
    "work_precision.csv",
    "work_precision.svg",
    "work_precision.png",
    "work_precision.txt",
];

/// Creates `dir` and each output file (empty; overwritten at the end), so that an
/// unwritable folder fails before the sweeps.
fn check_outputs(dir: &std::path::Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for name in OUTPUTS {
        let p = dir.join(name);
        std::fs::File::create(&p).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}

fn main() {
    let opts = Options::parse();
    // Check the outputs before computing (an unwritable --out used to fail only after the
    // sweeps, 14 s of work and more).
    if let Err(e) = check_outputs(&opts.out) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    let wall0 = wall_seconds();
    let (ns, min_cpu, bed_t, col_t, n_ref) = if opts.quick {
        (log_spaced(5.0, 200.0, 5), 0.0, 0.005, 0.3, 4000.0)
    } else {
        (log_spaced(5.0, 200.0, 9), 0.02, 0.03, 0.6, 20000.0)
    };
    // Bed and column runs are timed as the fastest of `repeats` calls.
    let repeats = if opts.quick { 1 } else { 3 };
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    eprintln!("head-on collisions ...");
    sweep_head_on(&mut rows, &ns, min_cpu);
    eprintln!("oblique impacts ...");
    sweep_oblique(&mut rows, &ns, min_cpu, n_ref, &mut notes);
    eprintln!("elastic bed ...");
    sweep_bed(&mut rows, &ns, bed_t, repeats);
    eprintln!("\nsettling column ...");
    sweep_column(
        &mut rows,
        &ns,
        col_t,
        repeats,
        n_ref.min(4000.0),
        &mut notes,
    );
    eprintln!();

    // Table: error at a few resolutions, CPU at 50 steps per contact, observed order.
    let show: Vec<f64> = ns
        .iter()
        .copied()
        .filter(|n| {
            [5.0, 12.0, 50.0, 200.0]
                .iter()
                .any(|m| (n / m).ln().abs() < 0.1)
        })
        .collect();
    let mut table = String::new();
    let _ = write!(table, "{:<26} {:<21} {:<13}", "problem", "law", "method");
    for n in &show {
        let _ = write!(table, " {:>10}", format!("err@{n:.1}"));
    }
    let _ = writeln!(table, " {:>8} {:>12}", "order", "cpu/sim-s@50");
    let mut orders = Vec::new();
    for (problem, law, method) in groups(&rows) {
        let g: Vec<&Row> = rows
            .iter()
            .filter(|r| r.problem == problem && r.law == law && r.method == method)
            .collect();
        let _ = write!(table, "{problem:<26} {law:<21} {method:<13}");
        for n in &show {
            match g.iter().find(|r| r.steps_per_contact == *n) {
                Some(r) if r.status == "ok" => {
                    let _ = write!(table, " {:>10.2e}", r.error);
                }
                Some(r) => {
                    let _ = write!(table, " {:>10}", r.status.split(':').next().unwrap_or("-"));
                }
                None => {
                    let _ = write!(table, " {:>10}", "-");
                }
            }
        }
        let pts: Vec<(f64, f64)> = g
            .iter()
            .filter(|r| r.steps_per_contact >= 10.0)
            .map(|r| (r.steps_per_contact, r.error))
            .collect();
        let order = observed_order(&pts, 1e-12);
        let cpu = g
            .iter()
            .min_by(|a, b| {
                (a.steps_per_contact - 50.0)
                    .abs()
                    .total_cmp(&(b.steps_per_contact - 50.0).abs())
            })
            .map_or(f64::NAN, |r| r.cpu_per_sim_s);
        let _ = writeln!(
            table,
            " {:>8} {:>12.3e}",
            order.map_or("-".to_string(), |o| format!("{o:.2}")),
            cpu
        );
        orders.push(serde_json::json!({
            "problem": problem,
            "law": law,
            "method": method,
            "order": order,
        }));
    }
    eprint!("{table}");
    for n in &notes {
        eprintln!("note: {n}");
    }
    if let Err(e) = std::fs::create_dir_all(&opts.out) {
        eprintln!("error: cannot create {}: {e}", opts.out.display());
        std::process::exit(1);
    }
    let csv = opts.out.join("work_precision.csv");
    let svg = opts.out.join("work_precision.svg");
    let png = opts.out.join("work_precision.png");
    let txt = opts.out.join("work_precision.txt");
    let mut notes_txt = table.clone();
    for n in &notes {
        notes_txt.push_str(&format!("note: {n}\n"));
    }
    if let Err(e) = write_csv(&rows, &csv)
        .map_err(|e| e.to_string())
        .and_then(|()| write_figure(&rows, &svg, &png))
        .and_then(|()| std::fs::write(&txt, notes_txt).map_err(|e| e.to_string()))
    {
        eprintln!("error: writing output: {e}");
        std::process::exit(1);
    }
    let summary = serde_json::json!({
        "example": "work_precision",
        "quick": opts.quick,
        "rows": rows.len(),
        "csv": csv.display().to_string(),
        "svg": svg.display().to_string(),
        "wall_s": wall_seconds() - wall0,
        "orders": orders,
    });
    println!("{summary}");
}
