//! Force chains in a settling bed of disks: the section-5 observables on a scene that is
//! not a mill (any scene works, since the analysis reads frames).
//!
//! Polydisperse disks (radii uniform in [0.05, 0.11] cm, the paper's section-5 grains) rain
//! into a box with a floor of driven (grey) disks and settle under gravity. While they
//! settle, frames are sampled: pressures `P_i` (Eq. 21), force chains (threshold and
//! angle as options), chain statistics with the Eq. 25 / Eq. 33 baselines, the Fig. 11
//! profile and the Fig. 12/13 grid fields; the last frame is drawn as a Fig. 9-style
//! snapshot and every 0.05 s a VTK file is written.
//!
//! ```text
//! cargo run --release --example force_chains -- [--grains 600] [--duration 0.4]
//!     [--threshold 1000] [--angle 150] [--chains linear|network] [--scale 5000] [--seed 1]
//!     [--out DIR]
//! ```

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};
use glam::DVec2;
use grist::analysis::{ChainParams, ChainTopology, Grid, Observables, ObservablesConfig};
use grist::io::csv::CsvWriter;
use grist::io::picture::{ColorScale, Snapshot};
use grist::io::report::{write_observables, ReportOptions};
use grist::io::vtk::VtkSeries;
use grist::prelude::*;
use progress::Progress;
use rand::{Rng, SeedableRng};
use std::path::PathBuf;
use std::time::Instant;

#[path = "common/progress.rs"]
mod progress;

/// Force chains in a settling bed of disks (CGS units).
#[derive(Parser, Debug)]
#[command(
    name = "force_chains",
    override_usage = "cargo run --release --example force_chains -- [OPTIONS]",
    after_help = "stderr: progress. stdout: one JSON line with grains, driven, frames, \
chain_topology, chains, members, max_chain_length, mean_chain_length, fitted_a, \
profile_chains, profile_bottom_over_top, sim_time, steps, wall_seconds, outputs."
)]
struct Opts {
    /// Number of grains (1 to 20000)
    #[arg(long, value_name = "N", default_value_t = 600,
          value_parser = clap::value_parser!(u64).range(1..=20_000))]
    grains: u64,
    /// Simulated time in s (sampling starts at T/2)
    #[arg(long, value_name = "T", default_value_t = 0.4, value_parser = positive,
          allow_negative_numbers = true)]
    duration: f64,
    /// Chain pressure threshold in g cm s^-2 (the paper's)
    #[arg(long, value_name = "P", default_value_t = 1000.0, value_parser = finite,
          allow_negative_numbers = true)]
    threshold: f64,
    /// Minimal angle i-j-k in degrees (the paper's)
    #[arg(long, value_name = "DEG", default_value_t = 150.0, value_parser = finite,
          allow_negative_numbers = true)]
    angle: f64,
    /// How triples are joined: linear (non-branching chains, the paper's reading) or
    /// network (connected sets of triples)
    #[arg(long = "chains", value_name = "T", default_value = "linear",
          value_parser = parse_chains)]
    topology: ChainTopology,
    /// Upper end of the snapshot's colour scale in g cm s^-2
    #[arg(long, value_name = "P", default_value_t = 5000.0, value_parser = positive,
          allow_negative_numbers = true)]
    scale: f64,
    /// Random seed of radii and places
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Output folder
    #[arg(long, value_name = "DIR", default_value = "target/force_chains")]
    out: PathBuf,
}

fn finite(v: &str) -> Result<f64, String> {
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| "not a finite number".into())
}

fn positive(v: &str) -> Result<f64, String> {
    finite(v).and_then(|x| {
        if x > 0.0 {
            Ok(x)
        } else {
            Err("must be > 0".into())
        }
    })
}

fn parse_chains(v: &str) -> Result<ChainTopology, String> {
    ChainTopology::from_name(v).ok_or_else(|| "not linear or network".into())
}

fn main() {
    let opts = Opts::parse();
    if let Err(e) = ChainParams::default()
        .with_threshold(opts.threshold)
        .with_min_angle_deg(opts.angle)
        .validate()
    {
        Opts::command()
            .error(ErrorKind::ValueValidation, e.to_string())
            .exit();
    }
    match run(&opts) {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

fn run(o: &Opts) -> Result<String, Box<dyn std::error::Error>> {
    // The output folder first: an unwritable one fails before the scene is built and run.
    std::fs::create_dir_all(&o.out)?;
    let params = ChainParams::default()
        .with_threshold(o.threshold)
        .with_min_angle_deg(o.angle)
        .with_topology(o.topology);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(o.seed);
    // Box of width 6 cm; a floor of driven disks of radius 0.1 cm at y = 0.1.
    let (half, r_max) = (3.0, 0.11);
    let mut b = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -981.0))
        .wall(Plane::new(DVec2::new(-half, 0.0), DVec2::X)?)
        .wall(Plane::new(DVec2::new(half, 0.0), -DVec2::X)?)
        .min_radius(0.05);
    let floor = 30;
    for k in 0..floor {
        let x = -half + 0.1 + (2.0 * half - 0.2) * k as f64 / (floor - 1) as f64;
        b = b.particle(ParticleSpec::new(DVec2::new(x, 0.1), 0.1).driven());
    }
    // Grains on a loose lattice above the floor, radii uniform in [0.05, 0.11] cm.
    let per_row = ((2.0 * half) / (2.0 * r_max + 0.01)).floor() as usize;
    for k in 0..o.grains as usize {
        let (ix, iy) = (k % per_row, k / per_row);
        let jitter = rng.random_range(-0.004..0.004);
        let x = -half + r_max + 0.005 + ix as f64 * (2.0 * r_max + 0.01) + jitter;
        let y = 0.35 + iy as f64 * (2.0 * r_max + 0.01);
        let r = rng.random_range(0.05..=r_max);
        b = b.particle(ParticleSpec::new(DVec2::new(x, y), r));
    }
    let mut sim = b.build()?;
    let height = 0.35 + (o.grains as usize / per_row + 1) as f64 * (2.0 * r_max + 0.01);
    let grid = Grid::new([-half, 0.0], [half, 0.5 * height + 1.0], 30, 20)?;
    let config = ObservablesConfig::default()
        .with_chains(params)
        .with_grid(grid);
    let mut obs = Observables::new(config)?;
    std::fs::create_dir_all(&o.out)?;
    let mut vtk = VtkSeries::new(o.out.join("vtk"), "bed", 0.05)?.with_contacts(true);
    let mut series = CsvWriter::create(
        o.out.join("series.csv"),
        &[
            "time",
            "kinetic_energy",
            "chains",
            "members",
            "mean_pressure",
        ],
    )?;
    let dt = sim.dt();
    let steps = (o.duration / dt).ceil() as u64;
    let sample_every = ((0.005 / dt).round() as u64).max(1);
    let start = steps / 2;
    eprintln!(
        "force_chains: {} grains, {} floor disks, dt = {dt:.3e} s, {steps} steps, sampling every {sample_every} from step {start}",
        o.grains, floor
    );
    let wall = Instant::now();
    let mut progress = Progress::new("force_chains", steps);
    for k in 1..=steps {
        sim.step()?;
        if k >= start && k % sample_every == 0 {
            let f = sim.frame();
            obs.sample(&f);
            vtk.maybe_write(&f, Some(obs.pressures()), Some(obs.chains()))?;
            let grains = f.flags.iter().filter(|fl| !fl.is_driven()).count().max(1);
            let mean_p = obs
                .pressures()
                .pressure
                .iter()
                .zip(&f.flags)
                .filter(|(_, fl)| !fl.is_driven())
                .map(|(p, _)| p)
                .sum::<f64>()
                / grains as f64;
            series.row(&[
                f.time,
                sim.particles().kinetic_energy(),
                obs.chains().len() as f64,
                obs.chains().member_count() as f64,
                mean_p,
            ])?;
        }
        progress.set(k, || {
            let secs = wall.elapsed().as_secs_f64();
            format!("t = {:.3} s, {:.0} steps/s", sim.time(), k as f64 / secs)
        });
    }
    progress.finish();
    let secs = wall.elapsed().as_secs_f64();
    let frame = sim.frame();
    let chains = obs.sample(&frame).clone();
    let mut outputs: Vec<PathBuf> = vec![series.finish()?];
    let scale = ColorScale::linear(0.0, o.scale)?;
    let title = format!(
        "t = {:.3} s, {} chains, P_i on [0, {}]",
        frame.time,
        chains.len(),
        o.scale
    );
    let snap = Snapshot::new(&frame, &obs.pressures().pressure, scale)
        .chains(&chains)
        .size(900, 560)
        .caption("P_i")
        .title(title);
    let png = o.out.join("snapshot.png");
    snap.render_png(&png)?;
    outputs.push(png);
    let svg = o.out.join("snapshot.svg");
    snap.render_svg(&svg)?;
    outputs.push(svg);
    outputs.push(vtk.finish()?);
    outputs.extend(vtk.written().iter().map(|(p, _)| p.clone()));
    outputs.extend(write_observables(
        o.out.join("observables"),
        &obs,
        &ReportOptions::default(),
    )?);
    let rows = obs.statistics().rows();
    let counted: u64 = rows.iter().map(|r| r.1).sum();
    let mean_len =
        rows.iter().map(|r| r.0 as f64 * r.1 as f64).sum::<f64>() / counted.max(1) as f64;
    let ratio = obs
        .profile()
        .normalised_to_top()
        .and_then(|v| v.last().copied())
        .filter(|x| x.is_finite());
    let list: Vec<String> = outputs
        .iter()
        .map(|p| p.display().to_string().replace('\\', "/"))
        .collect();
    Ok(serde_json::json!({
        "example": "force_chains",
        "grains": o.grains,
        "driven": floor,
        "frames": obs.frames(),
        "chain_topology": o.topology.name(),
        "chains": chains.len(),
        "members": chains.member_count(),
        "max_chain_length": obs.statistics().max_length(),
        "mean_chain_length": mean_len,
        "fitted_a": obs.fit().map(|f| f.a),
        "profile_chains": obs.profile().chains(),
        "profile_bottom_over_top": ratio,
        "sim_time": sim.time(),
        "steps": sim.steps(),
        "wall_seconds": secs,
        "outputs": list,
    })
    .to_string())
}
