//! Energy drift of a conservative scene over a long run, per integrator (issue 10; the
//! figures are in `docs/reliability.md`).
//!
//! The scene: `--n` disks (default 16, radii uniform in [0.05, 0.11] cm, seeded) on a
//! jittered grid in a box of four plane walls, random velocities of up to 50 cm/s and
//! spins, the elastic law (`PaperLaw::elastic(8e6)`: no dashpot, no friction), no gravity,
//! at the recommended time step (50 steps per contact). The total energy (kinetic plus
//! elastic) is sampled every `--every` steps.
//!
//! ```text
//! cargo run --release --example energy_drift -- [--steps 1e6] [--integrator all]
//! ```
//! One JSON line per integrator on stdout: the relative change `(E_end - E0) / E0`, the
//! largest `|E - E0| / E0` seen, and the least-squares drift (slope of `(E - E0) / E0`
//! against time, times the duration).

use glam::DVec2;
use grist::prelude::*;
use rand::{Rng, SeedableRng};

const HELP: &str = "energy_drift: energy error of a conservative 2D scene per integrator\n\
\n\
USAGE: cargo run --release --example energy_drift -- [OPTIONS]\n\
\n\
OPTIONS:\n\
  --steps N          steps per integrator (default 1e6; at most 1e10)\n\
  --n N              disks (default 16; 1 to 10000)\n\
  --every K          steps between energy samples (default 100)\n\
  --seed S           seed of radii, places and velocities (default 3)\n\
  --integrator NAME  verlet | gear6 | euler | all (default all)\n\
  --help             this text\n";

struct Opts {
    steps: u64,
    n: usize,
    every: u64,
    seed: u64,
    integrators: Vec<String>,
}

fn parse() -> Result<Option<Opts>, String> {
    let mut o = Opts {
        steps: 1_000_000,
        n: 16,
        every: 100,
        seed: 3,
        integrators: vec!["verlet".into(), "gear6".into(), "euler".into()],
    };
    let mut args = std::env::args().skip(1);
    let count = |name: &str, v: Option<String>, max: f64| -> Result<f64, String> {
        let v = v.ok_or_else(|| format!("{name} needs a value"))?;
        v.parse::<f64>()
            .ok()
            .filter(|x| x.fract() == 0.0 && *x >= 1.0 && *x <= max)
            .ok_or_else(|| format!("{name}: `{v}` is not a whole number in [1, {max:e}]"))
    };
    while let Some(a) = args.next() {
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--steps" => o.steps = count("--steps", args.next(), 1e10)? as u64,
            "--n" => o.n = count("--n", args.next(), 1e4)? as usize,
            "--every" => o.every = count("--every", args.next(), 1e10)? as u64,
            "--seed" => o.seed = count("--seed", args.next(), 1e15)? as u64,
            "--integrator" => {
                let v = args.next().ok_or("--integrator needs a value")?;
                o.integrators = match v.as_str() {
                    "all" => o.integrators,
                    "verlet" | "gear6" | "euler" => vec![v],
                    _ => {
                        return Err(format!(
                            "--integrator: `{v}` is not verlet, gear6, euler or all"
                        ))
                    }
                };
            }
            other => return Err(format!("unknown option `{other}` (see --help)")),
        }
    }
    Ok(Some(o))
}

/// The scene's disks and the half width of its box.
fn scene(n: usize, seed: u64) -> (Vec<ParticleSpec<D2>>, f64) {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let side = (n as f64).sqrt().ceil() as usize;
    let spacing = 0.3;
    let half = 0.5 * side as f64 * spacing;
    let specs = (0..n)
        .map(|k| {
            let (i, j) = (k % side, k / side);
            let x = DVec2::new(
                -half + (i as f64 + 0.5) * spacing + rng.random_range(-0.02..0.02),
                -half + (j as f64 + 0.5) * spacing + rng.random_range(-0.02..0.02),
            );
            let v = DVec2::new(rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0));
            ParticleSpec::new(x, rng.random_range(0.05..0.11))
                .with_velocity(v)
                .with_spin(rng.random_range(-100.0..100.0))
        })
        .collect();
    (specs, half)
}

fn run<I: Integrator<D2>>(name: &str, integ: I, o: &Opts) -> Result<String, Error> {
    let (specs, half) = scene(o.n, o.seed);
    let mut b = Simulation::<D2, _, _>::builder(PaperLaw::elastic(8.0e6), integ).particles(specs);
    for e in [DVec2::X, DVec2::Y] {
        b = b
            .wall(Plane::new(e * -half, e)?)
            .wall(Plane::new(e * half, -e)?);
    }
    let mut sim = b.build()?;
    let e0 = sim.total_energy();
    let (mut max, mut k) = (0.0f64, 0.0);
    let (mut st, mut se, mut stt, mut ste) = (0.0, 0.0, 0.0, 0.0);
    let start = std::time::Instant::now();
    let mut done = 0;
    while done < o.steps {
        let chunk = o.every.min(o.steps - done);
        sim.run_steps(chunk)?;
        done += chunk;
        let err = (sim.total_energy() - e0) / e0;
        let t = sim.time();
        max = max.max(err.abs());
        st += t;
        se += err;
        stt += t * t;
        ste += t * err;
        k += 1.0;
    }
    let end = (sim.total_energy() - e0) / e0;
    let slope = (k * ste - st * se) / (k * stt - st * st);
    Ok(format!(
        "{{\"example\":\"energy_drift\",\"integrator\":\"{name}\",\"n\":{},\"steps\":{},\"dt\":{:e},\"duration\":{:e},\"relative_change\":{:e},\"max_relative_error\":{:e},\"drift\":{:e},\"seconds\":{:.2}}}",
        o.n,
        o.steps,
        sim.dt(),
        sim.time(),
        end,
        max,
        slope * sim.time(),
        start.elapsed().as_secs_f64()
    ))
}

fn main() {
    let o = match parse() {
        Ok(Some(o)) => o,
        Ok(None) => {
            print!("{HELP}");
            return;
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    for name in &o.integrators {
        let line = match name.as_str() {
            "verlet" => run(name, VelocityVerlet::new(), &o),
            "gear6" => run(name, Gear6::new(), &o),
            _ => run(name, SymplecticEuler, &o),
        };
        match line {
            Ok(l) => println!("{l}"),
            Err(e) => {
                eprintln!("error ({name}): {e}");
                std::process::exit(1);
            }
        }
    }
}
