//! Long dissipative drum run (issue 5, part B): 100 disks in a rotating analytic cylinder
//! (radius 1 cm, 0.8 of the critical speed, paper law, Gear 6 by default) for 1e6 steps.
//! Checks at every sample: particle count and total mass exactly constant, no non-finite
//! state, every centre inside the drum, kinetic energy below a fixed bound (4 x the energy
//! the wall can give each grain plus the potential energy of the drum height). The short
//! version is `tests/hard_cases.rs::dissipative_drum_short_run`.
//!
//! ```text
//! cargo run --release --example long_run -- [--steps N] [--integrator gear6|verlet|euler]
//! ```
//! Progress on stderr, one JSON summary line on stdout; exit code 1 if a check fails, 2 on
//! bad options.

use clap::{Parser, ValueEnum};
use glam::DVec2;
use grist::prelude::*;
use grist::Cylinder;
use progress::Progress;
use rand::{Rng, SeedableRng};

#[path = "common/progress.rs"]
mod progress;

/// 1e6-step dissipative drum: checks mass, finiteness and an energy bound.
#[derive(Parser, Debug)]
#[command(
    name = "long_run",
    override_usage = "cargo run --release --example long_run -- [OPTIONS]"
)]
struct Cli {
    /// Steps to run
    #[arg(long, value_name = "N", default_value_t = 1_000_000, value_parser = clap::value_parser!(u64).range(1..))]
    steps: u64,
    /// Integrator
    #[arg(long, value_enum, default_value_t = Integ::Gear6)]
    integrator: Integ,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Integ {
    Gear6,
    Verlet,
    Euler,
}

const G: f64 = 981.0;
const BIG: f64 = 1.0;

fn specs() -> Vec<ParticleSpec<D2>> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    let mut specs: Vec<ParticleSpec<D2>> = Vec::new();
    while specs.len() < 100 {
        let r = rng.random_range(0.04..0.06);
        let x = DVec2::new(rng.random_range(-0.9..0.9), rng.random_range(-0.9..0.2));
        if x.length() + r < BIG - 0.01
            && specs
                .iter()
                .all(|s| (s.position - x).length() > s.radius + r + 1e-3)
        {
            specs.push(ParticleSpec::new(x, r));
        }
    }
    specs
}

fn run<I: Integrator<D2>>(integ: I, steps: u64) -> Result<String, String> {
    let omega = 0.8 * (G / BIG).sqrt();
    let drum = Cylinder::<D2>::new(DVec2::ZERO, BIG)
        .and_then(|c| c.rotating(omega, 0.05))
        .map_err(|e| e.to_string())?;
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), integ)
        .gravity(DVec2::new(0.0, -G))
        .wall(drum)
        .particles(specs())
        .build()
        .map_err(|e| e.to_string())?;
    let (n0, m0) = (sim.particles().len(), sim.particles().free_mass());
    let m = m0 / n0 as f64;
    let bound = 4.0 * n0 as f64 * 0.5 * m * (omega * BIG).powi(2)
        + sim.particles().kinetic_energy()
        + m0 * G * 2.0 * BIG;
    let t0 = std::time::Instant::now();
    let chunk = 10_000u64.min(steps.max(1));
    let mut done = 0u64;
    let mut progress = Progress::new("long_run", steps);
    let (mut ke_max, mut ke_sum, mut samples) = (0.0f64, 0.0, 0u64);
    while done < steps {
        let k = chunk.min(steps - done);
        sim.run_steps(k).map_err(|e| format!("step error: {e}"))?;
        done += k;
        let p = sim.particles();
        let ke = p.kinetic_energy();
        if !(ke.is_finite() && ke < bound) {
            return Err(format!(
                "kinetic energy {ke} outside [0, {bound}) at step {done}"
            ));
        }
        if p.len() != n0 || p.free_mass() != m0 {
            return Err(format!(
                "mass drift at step {done}: {} particles, mass {} (was {n0}, {m0})",
                p.len(),
                p.free_mass()
            ));
        }
        if let Some(x) = p.pos.iter().find(|x| x.length() >= BIG + 1e-9) {
            return Err(format!("particle outside the drum at step {done}: {x:?}"));
        }
        ke_max = ke_max.max(ke);
        ke_sum += ke;
        samples += 1;
        progress.set(done, || {
            format!("t = {:.4} s, KE = {ke:.4e} erg", sim.time())
        });
    }
    progress.finish();
    Ok(serde_json::json!({
        "example": "long_run",
        "integrator": sim.integrator().name(),
        "steps": steps,
        "dt": sim.dt(),
        "sim_time": sim.time(),
        "particles": n0,
        "mass": m0,
        "mass_drift": 0,
        "ke_mean": ke_sum / samples.max(1) as f64,
        "ke_max": ke_max,
        "ke_bound": bound,
        "wall_s": t0.elapsed().as_secs_f64(),
        "ok": true,
    })
    .to_string())
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.integrator {
        Integ::Gear6 => run(Gear6::<D2>::new(), cli.steps),
        Integ::Verlet => run(VelocityVerlet::<D2>::new(), cli.steps),
        Integ::Euler => run(SymplecticEuler, cli.steps),
    };
    match result {
        Ok(json) => println!("{json}"),
        Err(e) => {
            let summary = serde_json::json!({"example": "long_run", "ok": false, "error": e});
            println!("{summary}");
            std::process::exit(1);
        }
    }
}
