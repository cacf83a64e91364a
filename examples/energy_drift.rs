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

use clap::Parser;
use glam::DVec2;
use grist::prelude::*;
use progress::Progress;
use rand::{Rng, SeedableRng};

#[path = "common/progress.rs"]
mod progress;

/// Energy error of a conservative 2D scene per integrator.
#[derive(Parser, Debug)]
#[command(
    name = "energy_drift",
    override_usage = "cargo run --release --example energy_drift -- [OPTIONS]"
)]
struct Opts {
    /// Steps per integrator (at most 1e10)
    #[arg(long, value_name = "N", default_value = "1e6", value_parser = count(1e10))]
    steps: u64,
    /// Disks (1 to 10000)
    #[arg(long, value_name = "N", default_value = "16", value_parser = count(1e4))]
    n: u64,
    /// Steps between energy samples
    #[arg(long, value_name = "K", default_value = "100", value_parser = count(1e10))]
    every: u64,
    /// Seed of radii, places and velocities
    #[arg(long, value_name = "S", default_value = "3", value_parser = count(1e15))]
    seed: u64,
    /// Integrator
    #[arg(long, value_name = "NAME", default_value = "all", value_parser = ["verlet", "gear6", "euler", "all"])]
    integrator: String,
}

/// A whole number in `[1, max]`, also written as `1e6`.
fn count(max: f64) -> impl Fn(&str) -> Result<u64, String> + Clone + Send + Sync + 'static {
    move |v: &str| {
        v.parse::<f64>()
            .ok()
            .filter(|x| x.fract() == 0.0 && *x >= 1.0 && *x <= max)
            .map(|x| x as u64)
            .ok_or_else(|| format!("not a whole number in [1, {max:e}]"))
    }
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
    let (specs, half) = scene(o.n as usize, o.seed);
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
    let mut progress = Progress::new(&format!("energy_drift {name}"), o.steps);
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
        progress.set(done, || format!("t = {t:.4} s, max |dE|/E0 = {max:.2e}"));
    }
    progress.finish();
    let end = (sim.total_energy() - e0) / e0;
    let slope = (k * ste - st * se) / (k * stt - st * st);
    Ok(serde_json::json!({
        "example": "energy_drift",
        "integrator": name,
        "n": o.n,
        "steps": o.steps,
        "dt": sim.dt(),
        "duration": sim.time(),
        "relative_change": end,
        "max_relative_error": max,
        "drift": slope * sim.time(),
        "seconds": start.elapsed().as_secs_f64(),
    })
    .to_string())
}

fn main() {
    let o = Opts::parse();
    let names: Vec<&str> = match o.integrator.as_str() {
        "all" => vec!["verlet", "gear6", "euler"],
        one => vec![one],
    };
    for name in names {
        let line = match name {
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
