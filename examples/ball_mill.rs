//! The paper's 2D ball mill (Buchholtz, Freund & Pöschel 2000): by default the section-4
//! breakage mill (about 930 grains, 40 % fill, 500 rough rim disks, 16 lifters, Weibull
//! breakage with sieve and feed) at 0.64 of the critical speed; `--preset section5` is the
//! force-chain mill (800 grains, no breakage).
//!
//! ```text
//! cargo run --release --example ball_mill                 # about a minute on 2 cores
//! cargo run --release --example ball_mill -- --help
//! ```
//!
//! Progress goes to stderr, one JSON summary line to stdout, files into the output folder
//! (under `target/` by default): snapshots coloured by the local pressure `P_i` with force
//! chains (Figs. 4, 9), heat maps of the lab-frame fields (Figs. 7, 12, 13), chain statistics
//! (Figs. 10, 11), the fragment size distribution over time (Fig. 5), a drawn-power plot,
//! CSV time series (drum torque and drawn power, grains, fractures, kinetic energy), the
//! fracture events and a VTK series. Exit code 2 on bad
//! options, 1 when the run fails. See `docs/ball-mill.md`.
//!
//! Checkpoints (feature `serde`): `--checkpoint-every T` writes `<out>/checkpoint.ckpt`
//! every `T` s of simulated time and at the end; `--resume FILE` continues such a run on
//! the bit-identical trajectory (the run plan, relaxation plus measured time, counts from
//! the start of the original run; the series, pictures and summary cover the part after
//! the resume). See `docs/checkpoint.md`.
//!
//! ```text
//! cargo run --release --features serde --example ball_mill -- --checkpoint-every 0.05
//! cargo run --release --features serde --example ball_mill -- \
//!     --resume target/ball_mill/section4-0.64nc-s1/checkpoint.ckpt
//! ```

use grist::analysis::{
    Bins, ChainParams, ForceChains, FragmentDistribution, Grid, Observables, ObservablesConfig,
    Pressures, SizeMeasure,
};
use grist::assemblies::ball_mill::options::{self, Command, IntegratorChoice, RunOptions};
use grist::assemblies::ball_mill::{BallMill, Mill};
use grist::breakage::{WeibullBreakage, DEFAULT_SIEVE_RADIUS_CGS};
use grist::io::picture::{ColorScale, LinePlot, Series, Snapshot};
use grist::io::report::{write_fragments, write_observables, ReportOptions};
use grist::io::vtk::VtkSeries;
use grist::prelude::*;
use grist::ParticleId;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// What a checkpoint needs of the integrator and the breakage model (nothing without the
/// `serde` feature, where `--checkpoint-every` and `--resume` are refused).
#[cfg(feature = "serde")]
use grist::checkpoint::CheckpointPart as Persist;
/// What a checkpoint needs of the integrator and the breakage model (nothing without the
/// `serde` feature, where `--checkpoint-every` and `--resume` are refused).
#[cfg(not(feature = "serde"))]
trait Persist {}
#[cfg(not(feature = "serde"))]
impl<T> Persist for T {}

/// Saves and restores the mill's simulation (one body for both breakage models).
macro_rules! checkpoint_methods {
    () => {
        fn save<I: Integrator<D2> + Persist>(sim: &Sim<I, Self>, path: &Path) -> Res<()> {
            #[cfg(feature = "serde")]
            {
                sim.save_checkpoint_to(path)?;
                Ok(())
            }
            #[cfg(not(feature = "serde"))]
            {
                let _ = (sim, path);
                Err(NO_SERDE.into())
            }
        }
        fn restore<I: Integrator<D2> + Persist>(sim: &mut Sim<I, Self>, path: &Path) -> Res<()> {
            #[cfg(feature = "serde")]
            {
                sim.restore_from_path(path)
                    .map_err(|e| format!("resuming from {}: {e}", path.display()))?;
                Ok(())
            }
            #[cfg(not(feature = "serde"))]
            {
                let _ = (sim, path);
                Err(NO_SERDE.into())
            }
        }
    };
}

#[cfg(not(feature = "serde"))]
const NO_SERDE: &str =
    "--checkpoint-every and --resume need the `serde` feature (cargo run --features serde)";

/// Picture format: PNG with the default `png` feature, SVG without.
#[cfg(feature = "png")]
const PICTURE: &str = "png";
#[cfg(not(feature = "png"))]
const PICTURE: &str = "svg";

/// Renders a picture (`Snapshot`, `Heatmap`, `LinePlot`) in the [`PICTURE`] format.
macro_rules! save {
    ($pic:expr, $path:expr) => {{
        #[cfg(feature = "png")]
        $pic.render_png($path)?;
        #[cfg(not(feature = "png"))]
        $pic.render_svg($path)?;
    }};
}

fn main() {
    let cmd = match options::parse(std::env::args().skip(1)) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}\n\n{}", options::USAGE);
            std::process::exit(2);
        }
    };
    let opts = match cmd {
        Command::Help => {
            print!("{}", options::USAGE);
            return;
        }
        Command::Run(o) => o,
    };
    // An unwritable output folder fails now, not after the mill was built and run.
    if let Err(e) = probe_output(&opts.out) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    let result = match opts.integrator {
        IntegratorChoice::Gear6 => with_breakage(&opts, Gear6::new()),
        IntegratorChoice::Verlet => with_breakage(&opts, VelocityVerlet::new()),
        IntegratorChoice::Euler => with_breakage(&opts, SymplecticEuler),
    };
    match result {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

/// Creates `dir` and a probe file in it (removed again): fails early on an unwritable folder.
fn probe_output(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let probe = dir.join(".write_probe");
    std::fs::File::create(&probe).map_err(|e| format!("cannot write {}: {e}", probe.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// What the run loop needs to know about a breakage model.
trait BreakageReport: Breakage<D2> {
    /// Fractures so far.
    fn fractures(&self) -> u64;
    /// Mass sieved out and not yet fed back (mass).
    fn booked_mass(&self) -> f64;
    /// Fracture events from index `from` on: (time, position, parent radius, peak force,
    /// fragment radii).
    fn fracture_rows(&self, from: usize) -> Vec<[f64; 7]>;
    /// Ids of every fragment ever inserted, sorted (a live particle with one of these ids
    /// is a fragment; fragments that broke again are gone from the scene).
    fn fragment_ids(&self) -> Vec<ParticleId>;
    /// Sieve radius (length), below which fragments are booked as dust.
    fn sieve_radius(&self) -> f64;
    /// Writes a checkpoint of `sim` to `path` atomically.
    fn save<I: Integrator<D2> + Persist>(sim: &Sim<I, Self>, path: &Path) -> Res<()>;
    /// Restores `sim` (built from the same options) from the checkpoint at `path`.
    fn restore<I: Integrator<D2> + Persist>(sim: &mut Sim<I, Self>, path: &Path) -> Res<()>;
}

impl BreakageReport for NoBreakage {
    fn fractures(&self) -> u64 {
        0
    }
    fn booked_mass(&self) -> f64 {
        0.0
    }
    fn fracture_rows(&self, _from: usize) -> Vec<[f64; 7]> {
        Vec::new()
    }
    fn fragment_ids(&self) -> Vec<ParticleId> {
        Vec::new()
    }
    fn sieve_radius(&self) -> f64 {
        DEFAULT_SIEVE_RADIUS_CGS
    }
    checkpoint_methods!();
}

impl BreakageReport for WeibullBreakage<D2> {
    fn fractures(&self) -> u64 {
        self.log().totals().fractures
    }
    fn booked_mass(&self) -> f64 {
        WeibullBreakage::booked_mass(self)
    }
    fn fracture_rows(&self, from: usize) -> Vec<[f64; 7]> {
        self.log()
            .fractures()
            .skip(from)
            .map(|f| {
                [
                    f.time,
                    f.position.x,
                    f.position.y,
                    f.parent_radius,
                    f.peak_force,
                    f.fragments[0].radius,
                    f.fragments[1].radius,
                ]
            })
            .collect()
    }
    fn fragment_ids(&self) -> Vec<ParticleId> {
        let mut ids: Vec<ParticleId> = self
            .log()
            .fractures()
            .flat_map(|f| f.fragments.iter().filter_map(|x| x.id))
            .collect();
        ids.sort_unstable();
        ids
    }
    fn sieve_radius(&self) -> f64 {
        WeibullBreakage::sieve_radius(self)
    }
    checkpoint_methods!();
}

fn with_breakage<I: Integrator<D2> + Persist>(opts: &RunOptions, integrator: I) -> Res<String> {
    let desc: BallMill = opts
        .preset
        .mill()
        .with_speed_fraction(opts.speed)
        .with_seed(opts.seed)
        .with_fracture_force(opts.strength);
    if opts.breakage {
        let model = desc.paper_breakage()?;
        drive(opts, &desc, desc.build_with(integrator, model)?)
    } else {
        drive(opts, &desc, desc.build_with(integrator, NoBreakage)?)
    }
}

type Sim<I, B> = Simulation<D2, PaperLaw, I, B>;

/// Relaxes, measures, writes the outputs and returns the JSON summary line.
fn drive<I: Integrator<D2> + Persist, B: BreakageReport>(
    opts: &RunOptions,
    desc: &BallMill,
    mut mill: Mill<I, B>,
) -> Res<String> {
    let out = opts.out.as_path();
    std::fs::create_dir_all(out)?;
    let dt = mill.sim.dt();
    let relax_steps = (opts.relax / dt).ceil() as u64;
    let total = relax_steps + (opts.duration / dt).ceil() as u64;
    // Checkpoints every `every` steps of the run (counted from its start, so that a resumed
    // run writes them at the same steps), and at the end.
    let checkpoint = opts.checkpoint_every.map(|t| {
        (
            ((t / dt).round() as u64).max(1),
            out.join("checkpoint.ckpt"),
        )
    });
    let save_checkpoint = |sim: &Sim<I, B>| -> Res<()> {
        if let Some((every, path)) = &checkpoint {
            if sim.steps() % every == 0 || sim.steps() == total {
                B::save(sim, path)?;
            }
        }
        Ok(())
    };
    if let Some(path) = &opts.resume {
        B::restore(&mut mill.sim, path)?;
        eprintln!(
            "ball_mill: resumed from {} at step {} (t = {:.6} s)",
            path.display(),
            mill.sim.steps(),
            mill.sim.time()
        );
        if mill.sim.steps() >= total {
            return Err(format!(
                "the checkpoint is at step {}, at or past the end of this run ({total} steps): \
                 give a longer --duration",
                mill.sim.steps()
            )
            .into());
        }
    } else if checkpoint.is_some() {
        // Fail on an unusable checkpoint path now, not after the first interval.
        save_checkpoint(&mill.sim)?;
    }
    let resumed_at = mill.sim.steps();
    let relax_left = relax_steps.saturating_sub(resumed_at);
    let measure_steps = total - resumed_at - relax_left;
    let mass0 = mill.sim.particles().free_mass() + mill.sim.breakage().booked_mass();
    eprintln!(
        "ball_mill: {}, {} grains, {} wall particles ({} lifters), fill {:.3}, speed {} n_c \
         (omega = {:.3} rad/s, n_c = {:.3} /s), breakage {}, dt = {:.3e} s, {} relaxation + {} \
         measured steps -> {}",
        opts.preset.name(),
        mill.layout.grains.len(),
        mill.layout.wall_particles(),
        mill.layout.lifters.len(),
        mill.layout.fill,
        opts.speed,
        mill.layout.omega,
        mill.layout.critical_speed,
        if opts.breakage { "on" } else { "off" },
        dt,
        relax_left,
        measure_steps,
        out.display()
    );
    let clock = Instant::now();
    let mut last_report = Instant::now();
    let mut free_steps: u64 = 0;
    let left = relax_left + measure_steps;
    let mut report = |sim: &Sim<I, B>, done: u64, free_steps: u64| {
        if last_report.elapsed().as_secs_f64() < 3.0 && done < left {
            return;
        }
        last_report = Instant::now();
        let secs = clock.elapsed().as_secs_f64();
        let rate = done as f64 / secs;
        eprintln!(
            "  t = {:.4} s ({:5.1} %), {:6} grains, {} fractures, {:.0} steps/s, {:.2e} \
             particle-steps/s, ETA {:.0} s",
            sim.time(),
            100.0 * done as f64 / left as f64,
            sim.particles().free_count(),
            sim.breakage().fractures(),
            rate,
            free_steps as f64 / secs,
            (left - done) as f64 / rate.max(1e-9)
        );
    };

    // Relaxation: the placed bed settles while the drum ramps up.
    for k in 0..relax_left {
        mill.sim.step()?;
        save_checkpoint(&mill.sim)?;
        free_steps += mill.sim.particles().free_count() as u64;
        report(&mill.sim, k + 1, free_steps);
    }

    // Measurement.
    // Every step enters the averages; the kept series is thinned to about 5000 samples.
    let mut meter = mill
        .power_meter()
        .series_stride((measure_steps / 5000).max(1));
    let fractures0 = mill.sim.breakage().fractures();
    let t0 = mill.sim.time();
    let m = desc.drum_radius;
    // Frames for the observables every 5 ms (about 60 frames per drum revolution at 0.64 n_c).
    let frame_every = ((0.005 / dt).round() as u64).clamp(1, measure_steps.max(1));
    let frames_total = measure_steps / frame_every;
    let snapshot_every = if opts.snapshots == 0 {
        u64::MAX
    } else {
        (frames_total / opts.snapshots as u64).max(1)
    };
    let sample_every = (measure_steps / 2000).max(1);
    let config = ObservablesConfig::default()
        .with_chains(ChainParams::default().with_topology(opts.chains))
        .with_grid(Grid::around([0.0, 0.0], m, 40)?);
    let mut obs = Observables::<D2>::new(config)?;
    // Fig. 5: mass fraction per logarithmic mass bin from the sieve mass to the raw-grain
    // mass (upper edge nudged up by 1e-9 so that raw grains fall in the last bin).
    let material0 = |r: f64| {
        mill.sim
            .mass_of(r, 0)
            .ok_or("the mill defines no material 0")
    };
    let m_sieve = material0(mill.sim.breakage().sieve_radius())?;
    let m_raw = material0(desc.grain_radius.max())?;
    let mut sizes = FragmentDistribution::new(
        Bins::log(m_sieve, m_raw * (1.0 + 1e-9), 12)?,
        SizeMeasure::Mass,
    );
    sizes.sample(&mill.sim.frame());
    let mut vtk = VtkSeries::new(out.join("vtk"), "mill", 0.0)?.with_contacts(false);
    let mut series =
        String::from("time,drum_angle,grains,kinetic_energy,torque,power,fractures,booked_mass\n");
    let mut outputs: Vec<String> = Vec::new();
    let mut snapshot = 0usize;
    let mut fractures_seen = fractures0;
    for k in 1..=measure_steps {
        mill.sim.step()?;
        save_checkpoint(&mill.sim)?;
        free_steps += mill.sim.particles().free_count() as u64;
        let load = meter.sample(&mill.sim);
        if k % sample_every == 0 {
            let _ = writeln!(
                series,
                "{:e},{:e},{},{:e},{:e},{:e},{},{:e}",
                mill.sim.time(),
                mill.drum_angle(),
                mill.grain_count(),
                mill.sim.particles().kinetic_energy(),
                load.torque,
                load.power,
                mill.sim.breakage().fractures() - fractures0,
                mill.sim.breakage().booked_mass()
            );
        }
        if k % frame_every == 0 {
            let frame = mill.sim.frame();
            obs.sample(&frame);
            sizes.sample(&frame);
            if obs.frames() % snapshot_every == 0 && snapshot < opts.snapshots {
                snapshot += 1;
                let (p, chains) = (obs.pressures(), obs.chains());
                outputs.push(write_snapshot(
                    out, snapshot, &mill, desc, &frame, p, chains,
                )?);
                outputs.push(
                    vtk.write(&frame, Some(p), Some(chains))?
                        .display()
                        .to_string(),
                );
            }
        }
        let fractures = mill.sim.breakage().fractures();
        if fractures > fractures_seen {
            for r in mill.sim.breakage().fracture_rows(fractures_seen as usize) {
                obs.record_event(glam::DVec2::new(r[1], r[2]));
            }
            fractures_seen = fractures;
        }
        report(&mill.sim, relax_left + k, free_steps);
    }
    let secs = clock.elapsed().as_secs_f64();
    let sim_time = mill.sim.time() - t0;

    if !vtk.written().is_empty() {
        outputs.push(vtk.finish()?.display().to_string());
    }
    let path = out.join("series.csv");
    std::fs::write(&path, &series)?;
    outputs.push(path.display().to_string());
    let path = out.join("drum_load.csv");
    std::fs::write(&path, meter.to_csv())?;
    outputs.push(path.display().to_string());
    if opts.breakage {
        let mut csv = String::from("time,x,y,parent_radius,peak_force,r1,r2\n");
        for row in mill.sim.breakage().fracture_rows(fractures0 as usize) {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            let _ = writeln!(csv, "{}", cells.join(","));
        }
        let path = out.join("fractures.csv");
        std::fs::write(&path, csv)?;
        outputs.push(path.display().to_string());
    }
    let report_opts = ReportOptions {
        outline: Some(([0.0, 0.0], m)),
        ..ReportOptions::default()
    };
    for path in write_observables(out, &obs, &report_opts)? {
        outputs.push(path.display().to_string());
    }
    outputs.extend(write_power_plot(out, &meter)?);
    for path in write_fragments(out, &sizes, &report_opts)? {
        outputs.push(path.display().to_string());
    }
    let frag = fragment_summary(&mill.sim.frame(), &mill.sim.breakage().fragment_ids());
    let chain = chain_summary(&obs);

    let fractures = mill.sim.breakage().fractures() - fractures0;
    let mass_now = mill.sim.particles().free_mass() + mill.sim.breakage().booked_mass();
    let mass_error = (mass_now - mass0) / mass0;
    let mut json = String::new();
    write!(
        json,
        "{{\"example\":\"ball_mill\",\"preset\":\"{}\",\"grains\":{},\"grains_initial\":{},\
         \"wall_particles\":{},\"lifters\":{},\"fill\":{:.4},\"speed_fraction\":{},\
         \"omega\":{:.4},\"critical_speed\":{:.4},\"integrator\":\"{}\",\"breakage\":{},\
         \"seed\":{},\"strength\":{},\"dt\":{:e},\"relax_time\":{},\"sim_time\":{:.6},\"steps\":{},\"resumed_from_step\":{},\
         \"fractures\":{},\"fracture_rate\":{:.4},\"mass_error\":{:e},\"wall_seconds\":{:.2},\
         \"particle_steps_per_s\":{:.4e},\"power\":{:.6e},\"torque\":{:.6e},\
         \"power_unit\":\"erg/s\",\"frames\":{},\"chain_member_fraction\":{:.4},\
         {chain},{frag},\"outputs\":[{}]}}",
        opts.preset.name(),
        mill.grain_count(),
        mill.layout.grains.len(),
        mill.layout.wall_particles(),
        mill.layout.lifters.len(),
        mill.layout.fill,
        opts.speed,
        mill.layout.omega,
        mill.layout.critical_speed,
        opts.integrator.name(),
        opts.breakage,
        opts.seed,
        opts.strength,
        dt,
        opts.relax,
        sim_time,
        mill.sim.steps(),
        resumed_at,
        fractures,
        fractures as f64 / sim_time,
        mass_error,
        secs,
        free_steps as f64 / secs,
        meter.mean_power().unwrap_or(0.0),
        meter.mean_torque().unwrap_or(0.0),
        obs.frames(),
        obs.member_fraction().mean(),
        outputs
            .iter()
            .map(|o| format!("\"{}\"", o.replace('\\', "/")))
            .collect::<Vec<_>>()
            .join(",")
    )?;
    Ok(json)
}

/// Writes snapshot `k`: disks coloured by the local pressure `P_i` (Eq. 21) on the fixed
/// scale 0..5000 g cm s^-2, force chains (threshold 1000, angle 150 degrees) as segments,
/// rim and lifters grey (Figs. 4, 9).
fn write_snapshot<I: Integrator<D2>, B: BreakageReport>(
    out: &Path,
    k: usize,
    mill: &Mill<I, B>,
    desc: &BallMill,
    frame: &grist::Frame<D2>,
    p: &Pressures,
    chains: &ForceChains,
) -> Res<String> {
    let m = desc.drum_radius;
    let snap = Snapshot::new(frame, &p.pressure, ColorScale::linear(0.0, 5000.0)?)
        .chains(chains)
        .size(600, 600)
        .bounds([-m * 1.02, -m * 1.02], [m * 1.02, m * 1.02])
        .caption("P (g cm/s^2)")
        .title(format!(
            "t = {:.3} s  {:.2} n_c  {} chains",
            mill.sim.time(),
            mill.layout.speed_fraction,
            chains.len()
        ));
    let path = out.join(format!("snapshot_{k:03}.{PICTURE}"));
    save!(snap, &path);
    Ok(path.display().to_string())
}

/// Drawn power of the drum against time.
fn write_power_plot(out: &Path, meter: &grist::boundary::PowerMeter<D2>) -> Res<Vec<String>> {
    let s = meter.series();
    let stride = (s.len() / 2000).max(1);
    let t: Vec<f64> = s.iter().step_by(stride).map(|x| x.time).collect();
    let p: Vec<f64> = s
        .iter()
        .step_by(stride)
        .map(|x| x.load.power * 1e-7)
        .collect();
    let plot = LinePlot::new()
        .title("power drawn by the drum")
        .x_label("t (s)")
        .y_label("P (W per cm of drum length)")
        .size(800, 400)
        .series(Series::line("P", t, p));
    let path = out.join(format!("power.{PICTURE}"));
    save!(plot, &path);
    let mut written = vec![path.display().to_string()];
    if PICTURE == "png" {
        let path = out.join("power.svg");
        plot.render_svg(&path)?;
        written.push(path.display().to_string());
    }
    Ok(written)
}

/// JSON fields on the fragments at the end of the run: `fragments` (live particles that
/// came out of a fracture), their share of the free mass and their median radius (cm).
fn fragment_summary(frame: &grist::Frame<D2>, fragment_ids: &[ParticleId]) -> String {
    let (mut free_mass, mut frag_mass) = (0.0, 0.0);
    let mut radii = Vec::new();
    for i in 0..frame.positions.len() {
        if frame.flags[i].is_driven() {
            continue;
        }
        free_mass += frame.masses[i];
        if fragment_ids.binary_search(&frame.ids[i]).is_ok() {
            frag_mass += frame.masses[i];
            radii.push(frame.radii[i]);
        }
    }
    radii.sort_by(f64::total_cmp);
    let median = match radii.len() {
        0 => "null".to_string(),
        n if n % 2 == 1 => format!("{:.5}", radii[n / 2]),
        n => format!("{:.5}", 0.5 * (radii[n / 2 - 1] + radii[n / 2])),
    };
    format!(
        "\"fragments\":{},\"fragment_mass_fraction\":{:.4},\"fragment_median_radius\":{median}",
        radii.len(),
        frag_mass / free_mass.max(f64::MIN_POSITIVE)
    )
}

/// JSON fields on the force chains over all frames: topology, Eq. 33's fitted `a`, chains
/// per frame, mean and largest length, and the Fig. 11 profile (chains of length 8: their
/// number and the mean maximal force at the bottom over that at the top).
fn chain_summary(obs: &Observables<D2>) -> String {
    let rows = obs.statistics().rows();
    let chains: u64 = rows.iter().map(|r| r.1).sum();
    let grains: u64 = rows.iter().map(|r| r.0 as u64 * r.1).sum();
    let frames = obs.frames().max(1) as f64;
    let fit = obs
        .fit()
        .map_or("null".to_string(), |f| format!("{:.4e}", f.a));
    let profile = obs.profile();
    let ratio = profile
        .normalised_to_top()
        .and_then(|v| v.last().copied())
        .filter(|x| x.is_finite())
        .map_or("null".to_string(), |x| format!("{x:.4}"));
    format!(
        "\"chain_topology\":\"{}\",\"fitted_a\":{fit},\"chains_per_frame\":{:.2},\
         \"mean_chain_length\":{:.3},\"max_chain_length\":{},\"profile_length\":{},\
         \"profile_chains\":{},\"profile_bottom_over_top\":{ratio}",
        obs.config().chains.topology.name(),
        chains as f64 / frames,
        grains as f64 / (chains.max(1)) as f64,
        obs.statistics().max_length(),
        profile.length(),
        profile.chains()
    )
}
