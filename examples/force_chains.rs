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

use glam::DVec2;
use grist::analysis::{ChainParams, ChainTopology, Grid, Observables, ObservablesConfig};
use grist::io::csv::CsvWriter;
use grist::io::picture::{ColorScale, Snapshot};
use grist::io::report::{write_observables, ReportOptions};
use grist::io::vtk::VtkSeries;
use grist::prelude::*;
use rand::{Rng, SeedableRng};
use std::path::PathBuf;
use std::time::Instant;

const HELP: &str = "force_chains: force chains in a settling bed of disks (CGS units)

Options:
  --grains N        number of grains (default 600)
  --duration T      simulated time in s (default 0.4; sampling starts at T/2)
  --threshold P     chain pressure threshold in g cm s^-2 (default 1000, the paper's)
  --angle DEG       minimal angle i-j-k in degrees (default 150, the paper's)
  --chains T        how triples are joined: linear (non-branching chains, the paper's
                    reading; default) or network (connected sets of triples)
  --scale P         upper end of the snapshot's colour scale in g cm s^-2 (default 5000)
  --seed S          random seed of radii and places (default 1)
  --out DIR         output folder (default target/force_chains)
  --help            this text

stderr: progress. stdout: one JSON line with grains, driven, frames, chain_topology,
chains, members, max_chain_length, mean_chain_length, fitted_a, profile_chains,
profile_bottom_over_top, sim_time, steps, wall_seconds, outputs.";

struct Opts {
    grains: usize,
    duration: f64,
    threshold: f64,
    angle: f64,
    topology: ChainTopology,
    scale: f64,
    seed: u64,
    out: PathBuf,
}

fn parse() -> Result<Option<Opts>, String> {
    let mut o = Opts {
        grains: 600,
        duration: 0.4,
        threshold: 1000.0,
        angle: 150.0,
        topology: ChainTopology::Linear,
        scale: 5000.0,
        seed: 1,
        out: PathBuf::from("target/force_chains"),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--help" || a == "-h" {
            return Ok(None);
        }
        const KNOWN: [&str; 8] = [
            "--grains",
            "--duration",
            "--threshold",
            "--angle",
            "--chains",
            "--scale",
            "--seed",
            "--out",
        ];
        if !KNOWN.contains(&a.as_str()) {
            return Err(format!("unknown option {a} (see --help)"));
        }
        let v = args
            .next()
            .ok_or_else(|| format!("option {a} needs a value (see --help)"))?;
        let num = |v: &str| -> Result<f64, String> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("{a}: {v:?} is not a finite number"))
        };
        match a.as_str() {
            "--grains" => {
                o.grains = v
                    .parse()
                    .ok()
                    .filter(|n| (1..=20_000).contains(n))
                    .ok_or_else(|| format!("--grains: {v:?} is not a count in 1..=20000"))?;
            }
            "--duration" => o.duration = num(&v)?,
            "--threshold" => o.threshold = num(&v)?,
            "--angle" => o.angle = num(&v)?,
            "--chains" => {
                o.topology = ChainTopology::from_name(&v)
                    .ok_or_else(|| format!("--chains: {v:?} is not linear or network"))?;
            }
            "--scale" => o.scale = num(&v)?,
            "--seed" => {
                o.seed = v
                    .parse()
                    .map_err(|_| format!("--seed: {v:?} is not an unsigned integer"))?;
            }
            "--out" => o.out = PathBuf::from(v),
            _ => return Err(format!("unknown option {a} (see --help)")),
        }
    }
    if o.duration <= 0.0 {
        return Err(format!("--duration: {} must be > 0", o.duration));
    }
    if o.scale <= 0.0 {
        return Err(format!("--scale: {} must be > 0", o.scale));
    }
    ChainParams::default()
        .with_threshold(o.threshold)
        .with_min_angle_deg(o.angle)
        .validate()
        .map_err(|e| e.to_string())?;
    Ok(Some(o))
}

fn main() {
    let opts = match parse() {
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
    for k in 0..o.grains {
        let (ix, iy) = (k % per_row, k / per_row);
        let jitter = rng.random_range(-0.004..0.004);
        let x = -half + r_max + 0.005 + ix as f64 * (2.0 * r_max + 0.01) + jitter;
        let y = 0.35 + iy as f64 * (2.0 * r_max + 0.01);
        let r = rng.random_range(0.05..=r_max);
        b = b.particle(ParticleSpec::new(DVec2::new(x, y), r));
    }
    let mut sim = b.build()?;
    let height = 0.35 + (o.grains / per_row + 1) as f64 * (2.0 * r_max + 0.01);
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
    let mut last = Instant::now();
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
        if last.elapsed().as_secs_f64() > 2.0 {
            last = Instant::now();
            let secs = wall.elapsed().as_secs_f64();
            eprintln!(
                "  t = {:.3} s ({:.0} %), {:.0} steps/s, ETA {:.0} s",
                sim.time(),
                100.0 * k as f64 / steps as f64,
                k as f64 / secs,
                (steps - k) as f64 * secs / k as f64
            );
        }
    }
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
    let fit = obs
        .fit()
        .map_or("null".to_string(), |f| format!("{:e}", f.a));
    let rows = obs.statistics().rows();
    let counted: u64 = rows.iter().map(|r| r.1).sum();
    let mean_len =
        rows.iter().map(|r| r.0 as f64 * r.1 as f64).sum::<f64>() / counted.max(1) as f64;
    let ratio = obs
        .profile()
        .normalised_to_top()
        .and_then(|v| v.last().copied())
        .filter(|x| x.is_finite())
        .map_or("null".to_string(), |x| format!("{x:.4}"));
    let list = outputs
        .iter()
        .map(|p| format!("\"{}\"", p.display().to_string().replace('\\', "/")))
        .collect::<Vec<_>>()
        .join(",");
    Ok(format!(
        "{{\"example\":\"force_chains\",\"grains\":{},\"driven\":{floor},\"frames\":{},\"chain_topology\":\"{}\",\"chains\":{},\"members\":{},\"max_chain_length\":{},\"mean_chain_length\":{mean_len:.3},\"fitted_a\":{fit},\"profile_chains\":{},\"profile_bottom_over_top\":{ratio},\"sim_time\":{:.6},\"steps\":{},\"wall_seconds\":{secs:.2},\"outputs\":[{list}]}}",
        o.grains,
        obs.frames(),
        o.topology.name(),
        chains.len(),
        chains.member_count(),
        obs.statistics().max_length(),
        obs.profile().chains(),
        sim.time(),
        sim.steps()
    ))
}
