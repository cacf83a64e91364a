//! What a checkpoint costs: the section-4 ball mill (about 930 grains and 550 rim and lifter
//! disks, Gear 6, Weibull breakage with sieve and feed) after 0.02 s of running; times the
//! encoding (`checkpoint_bytes`), the atomic write to a file (`save_checkpoint_to`,
//! including `fsync`) and the load, against the cost of one time step.
//!
//! ```text
//! cargo run --release --features serde --example checkpoint_cost [-- OUT_DIR]
//! ```
//!
//! Prints one JSON line: bytes and nanoseconds per particle, and how many time steps one
//! checkpoint costs. The figures are in `docs/performance.md`.

use clap::Parser;
use grist::assemblies::ball_mill::Preset;
use grist::prelude::*;
use std::time::Instant;

/// What a checkpoint of the section-4 ball mill costs, against one time step.
#[derive(Parser, Debug)]
#[command(
    name = "checkpoint_cost",
    override_usage = "cargo run --release --features serde --example checkpoint_cost [-- OUT_DIR]"
)]
struct Cli {
    /// Folder for the temporary checkpoint file
    #[arg(value_name = "OUT_DIR", default_value = "target")]
    out: std::path::PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = Cli::parse().out;
    std::fs::create_dir_all(&out)?;
    let desc = Preset::Section4.mill();
    let model = desc.paper_breakage()?;
    let mut mill = desc.build_with(Gear6::new(), model)?;
    let sim = &mut mill.sim;
    let warm = (0.02 / sim.dt()).ceil() as u64;
    let clock = Instant::now();
    sim.run_steps(warm)?;
    let per_step = clock.elapsed().as_secs_f64() / warm as f64;
    let n = sim.particles().len();
    let pairs = sim.neighbor_list().pairs().len();

    let reps = 50;
    let clock = Instant::now();
    let mut bytes = Vec::new();
    for _ in 0..reps {
        bytes = sim.checkpoint_bytes()?;
    }
    let encode = clock.elapsed().as_secs_f64() / f64::from(reps);

    let clock = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(grist::checkpoint::checksum(std::hint::black_box(&bytes)));
    }
    let checksum = clock.elapsed().as_secs_f64() / f64::from(reps);

    let path = out.join("checkpoint_cost.ckpt");
    let clock = Instant::now();
    for _ in 0..reps {
        sim.save_checkpoint_to(&path)?;
    }
    let write = clock.elapsed().as_secs_f64() / f64::from(reps);

    let (law, integrator, breakage) =
        (*sim.law(), sim.integrator().clone(), sim.breakage().clone());
    let clock = Instant::now();
    for _ in 0..reps {
        let loaded = Simulation::load_checkpoint(
            &mut bytes.as_slice(),
            law,
            integrator.clone(),
            breakage.clone(),
        )?;
        std::hint::black_box(&loaded);
    }
    let load = clock.elapsed().as_secs_f64() / f64::from(reps);
    std::fs::remove_file(&path)?;

    let ns = |s: f64| s * 1e9 / n as f64;
    let summary = serde_json::json!({
        "example": "checkpoint_cost",
        "particles": n,
        "pairs": pairs,
        "events": sim.breakage().log().events().len(),
        "bytes": bytes.len(),
        "bytes_per_particle": bytes.len() as f64 / n as f64,
        "encode_ns_per_particle": ns(encode),
        "checksum_ns_per_particle": ns(checksum),
        "write_ns_per_particle": ns(write),
        "load_ns_per_particle": ns(load),
        "step_ns_per_particle": ns(per_step),
        "write_in_steps": write / per_step,
    });
    println!("{summary}");
    Ok(())
}
