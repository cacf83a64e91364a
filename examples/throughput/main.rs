//! Throughput benchmark: mobile particle-steps per second on a settled 2D bed.
//!
//! ```text
//! cargo run --release --example throughput -- --scene drum --n 10000 --steps 20000
//! ```
//!
//! `--scene box`: a dense bed of N polydisperse disks (radii uniform in [0.05, 0.11] cm)
//! settled under gravity in a box of analytic plane walls. `--scene drum`: the LAMMPS
//! reference scene of `benches/lammps/` (N mobile disks inside a rigidly rotating ring of
//! `round(500 sqrt(N/1000))` wall disks, `PaperLaw` clamped at `F_N >= 0`, dt = 2e-6 s,
//! skin 0.02 cm), settled like `in.drum_prep` or read from its data file (`--lammps-data`).
//! Progress goes to stderr; the last stdout line is one JSON object.

mod scenes;

use grist::contact::TouchResolved;
use grist::prelude::*;
use grist::Integrator;
use scenes::Scene;
use std::time::Instant;

const HELP: &str = "\
throughput: mobile particle-steps per second of a settled 2D bed (grist vs. LAMMPS scene)

USAGE: cargo run --release --example throughput -- [OPTIONS]

OPTIONS:
  --scene box|drum       box: bed in a box of plane walls; drum: the LAMMPS drum (default drum)
  --n N                  number of mobile disks (default 1000; 2 to 1e7)
  --steps S              timed steps (default 1e8 / N, at least 1000; at most 1e12)
  --warm W               untimed warm-up steps at the production dt (default 2000; at
                         most 1e12)
  --integrator NAME      verlet | gear6 | euler (default verlet)
  --threads T            worker threads (> 1 needs the `parallel` feature; default 1; at
                         most 1024)
  --lammps-data FILE     drum only: start from a LAMMPS write_data file (in.drum_prep)
                         instead of settling in grist
  --touch                wrap the law in TouchResolved (touch and release resolved)
  --help                 this text

OUTPUT: one JSON line with n, steps, seconds, particle_steps_per_s, contacts_per_particle,
bytes_per_particle, integrator, threads (and scene details).";

/// Largest `--n` accepted.
const MAX_N: usize = 10_000_000;
/// Largest `--steps` / `--warm` accepted.
const MAX_STEPS: u64 = 1_000_000_000_000;
/// Largest `--threads` accepted.
const MAX_THREADS: usize = 1024;

#[derive(Clone, Debug)]
struct Options {
    scene: String,
    n: usize,
    steps: Option<u64>,
    warm: u64,
    integrator: String,
    threads: usize,
    lammps_data: Option<String>,
    touch: bool,
}

/// `v` when at most `max`, else the error naming the option and the bound (checked before
/// the value is cast, so that `--n 1e30` is reported as 1e30).
fn bounded(name: &str, v: f64, max: f64) -> Result<f64, String> {
    if v > max {
        Err(format!("option {name}: {v:e} is above the bound {max:e}"))
    } else {
        Ok(v)
    }
}

fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut o = Options {
        scene: "drum".into(),
        n: 1000,
        steps: None,
        warm: 2000,
        integrator: "verlet".into(),
        threads: 1,
        lammps_data: None,
        touch: false,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("option {name} needs a value"))
        };
        let num = |name: &str, v: String| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0 && x.fract() == 0.0)
                .ok_or_else(|| format!("option {name}: `{v}` is not a non-negative integer"))
        };
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--touch" => o.touch = true,
            "--scene" => {
                o.scene = value(a)?;
                if o.scene != "box" && o.scene != "drum" {
                    return Err(format!("--scene must be box or drum, not `{}`", o.scene));
                }
            }
            "--n" => o.n = bounded(a, num(a, value(a)?)?, MAX_N as f64)? as usize,
            "--steps" => o.steps = Some(bounded(a, num(a, value(a)?)?, MAX_STEPS as f64)? as u64),
            "--warm" => o.warm = bounded(a, num(a, value(a)?)?, MAX_STEPS as f64)? as u64,
            "--integrator" => {
                o.integrator = value(a)?;
                if !["verlet", "gear6", "euler"].contains(&o.integrator.as_str()) {
                    return Err(format!(
                        "--integrator must be verlet, gear6 or euler, not `{}`",
                        o.integrator
                    ));
                }
            }
            "--threads" => {
                o.threads = bounded(a, num(a, value(a)?)?, MAX_THREADS as f64)? as usize;
            }
            "--lammps-data" => o.lammps_data = Some(value(a)?),
            other => return Err(format!("unknown option `{other}` (see --help)")),
        }
    }
    if o.n < 2 {
        return Err("--n must be at least 2".into());
    }
    // Bounds checked before anything is allocated or run: `--n 1e30` used to run out of
    // memory after a long silence, `--steps 1e30` to saturate to a run that never ends.
    if o.n > MAX_N {
        return Err(format!(
            "--n {} is above the bound {MAX_N} (about 3 GB of particle and pair storage)",
            o.n
        ));
    }
    for (name, v) in [("--steps", o.steps.unwrap_or(0)), ("--warm", o.warm)] {
        if v > MAX_STEPS {
            return Err(format!("{name} {v} is above the bound {MAX_STEPS}"));
        }
    }
    if o.threads == 0 {
        return Err("--threads must be at least 1".into());
    }
    if o.threads > MAX_THREADS {
        return Err(format!(
            "--threads {} is above the bound {MAX_THREADS}",
            o.threads
        ));
    }
    if o.threads > 1 && !cfg!(feature = "parallel") {
        return Err("--threads > 1 needs the `parallel` feature (--features parallel)".into());
    }
    if o.lammps_data.is_some() && o.scene != "drum" {
        return Err("--lammps-data applies to --scene drum only".into());
    }
    Ok(Some(o))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let opts = match parse(&args) {
        Ok(Some(o)) => o,
        Ok(None) => {
            println!("{HELP}");
            return;
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    if let Err(e) = run_with_threads(&opts) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

#[cfg(feature = "parallel")]
fn run_with_threads(opts: &Options) -> Result<(), String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| run(opts))
}

#[cfg(not(feature = "parallel"))]
fn run_with_threads(opts: &Options) -> Result<(), String> {
    run(opts)
}

fn run(opts: &Options) -> Result<(), String> {
    let t0 = Instant::now();
    let scene = prepare(opts)?;
    let prep_seconds = t0.elapsed().as_secs_f64();
    match opts.integrator.as_str() {
        "gear6" => bench(opts, &scene, Gear6::new(), prep_seconds),
        "euler" => bench(opts, &scene, SymplecticEuler, prep_seconds),
        _ => bench(opts, &scene, VelocityVerlet::new(), prep_seconds),
    }
}

fn prepare(opts: &Options) -> Result<Scene, String> {
    let geo = scenes::DrumGeometry::new(opts.n);
    if let Some(path) = &opts.lammps_data {
        eprintln!("reading the settled drum from {path}");
        let scene = scenes::read_lammps_data(path, geo.omega)?;
        if scene.disks.len() != opts.n || scene.wall_disks.len() != geo.n_wall {
            return Err(format!(
                "{path} holds {} mobile and {} wall disks, expected {} and {}",
                scene.disks.len(),
                scene.wall_disks.len(),
                opts.n,
                geo.n_wall
            ));
        }
        return Ok(scene);
    }
    let initial = if opts.scene == "drum" {
        scenes::drum_initial(opts.n)?
    } else {
        scenes::box_initial(opts.n)
    };
    scenes::settle(&initial, |phase, steps| {
        eprintln!("{phase}: {steps} steps at dt = {} s", scenes::DT_PREP);
    })
}

fn bench<I: Integrator<D2>>(
    opts: &Options,
    scene: &Scene,
    integrator: I,
    prep_seconds: f64,
) -> Result<(), String> {
    if opts.touch {
        let law = TouchResolved::for_integrator::<D2, _>(scenes::production_law(), &integrator);
        bench_law(opts, scene, law, integrator, prep_seconds)
    } else {
        bench_law(
            opts,
            scene,
            scenes::production_law(),
            integrator,
            prep_seconds,
        )
    }
}

fn bench_law<L: ContactLaw<D2>, I: Integrator<D2>>(
    opts: &Options,
    scene: &Scene,
    law: L,
    integrator: I,
    prep_seconds: f64,
) -> Result<(), String> {
    let mut sim = scenes::build(scene, law, integrator, scene.omega, scenes::DT)
        .map_err(|e| e.to_string())?;
    let n_free = sim.particles().free_count();
    let steps = opts
        .steps
        .unwrap_or_else(|| (1.0e8 / n_free as f64).round().max(1000.0) as u64);
    eprintln!(
        "{} scene: {} mobile + {} wall disks, {} warm-up + {} timed steps ({})",
        opts.scene,
        n_free,
        sim.particles().len() - n_free,
        opts.warm,
        steps,
        sim.integrator().name()
    );
    sim.run_steps(opts.warm).map_err(|e| e.to_string())?;
    let rebuilds0 = sim.neighbor_list().rebuilds();
    let t = Instant::now();
    sim.run_steps(steps).map_err(|e| e.to_string())?;
    let seconds = t.elapsed().as_secs_f64();
    let rebuilds = sim.neighbor_list().rebuilds() - rebuilds0;
    let rate = n_free as f64 * steps as f64 / seconds;
    let hash = state_hash(&sim);
    eprintln!("{seconds:.3} s, {rate:.4e} mobile particle-steps/s, {rebuilds} rebuilds");
    // Contact statistics (not timed): 10 samples over 1000 steps, as in.drum_bench.
    let mut z = 0.0;
    for _ in 0..10 {
        sim.run_steps(100).map_err(|e| e.to_string())?;
        z += scenes::contacts_per_particle(&sim) / 10.0;
    }
    let bytes = sim.heap_bytes() as f64 / sim.particles().len() as f64;
    println!(
        "{{\"scene\":\"{}\",\"n\":{},\"n_wall\":{},\"steps\":{},\"seconds\":{:.6},\
         \"particle_steps_per_s\":{:.6e},\"contacts_per_particle\":{:.4},\
         \"bytes_per_particle\":{:.1},\"integrator\":\"{}\",\"touch\":{},\"threads\":{},\"dt\":{:e},\
         \"rebuilds\":{},\"prep_seconds\":{:.3},\"state_hash\":\"{:016x}\"}}",
        opts.scene,
        n_free,
        sim.particles().len() - n_free,
        steps,
        seconds,
        rate,
        z,
        bytes,
        sim.integrator().name(),
        opts.touch,
        opts.threads,
        sim.dt(),
        rebuilds,
        prep_seconds,
        hash
    );
    Ok(())
}

/// FNV-1a hash of every bit of the positions, velocities and spins in id order after the
/// timed run: equal hashes mean bit-identical trajectories (serial build against the
/// `parallel` feature, or one thread count against another).
fn state_hash<L: ContactLaw<D2>, I: Integrator<D2>>(sim: &Simulation<D2, L, I>) -> u64 {
    let p = sim.particles();
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&i| p.id[i]);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for i in order {
        for x in [p.pos[i].x, p.pos[i].y, p.vel[i].x, p.vel[i].y, p.spin[i]] {
            for b in x.to_bits().to_le_bytes() {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    h
}
