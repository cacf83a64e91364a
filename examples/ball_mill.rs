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
//! fracture events, a VTK series and (feature `serde`) the fully resolved `config.toml`.
//! Exit code 2 on bad options, 1 when the run fails. See `docs/ball-mill.md`.
//!
//! Configuration files (feature `serde`): `--config FILE` loads a `[run]` table (the
//! options) and optionally a full `[mill]`; options given on the command line override it.
//! `--config <out>/config.toml` reruns a run bit for bit.
//!
//! ```text
//! cargo run --release --features serde --example ball_mill -- --config examples/configs/section5.toml
//! ```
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

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};
use grist::analysis::ChainTopology;
use grist::analysis::{
    Bins, ChainParams, ForceChains, FragmentDistribution, Grid, Observables, ObservablesConfig,
    Pressures, SizeMeasure,
};
use grist::assemblies::ball_mill::options::{IntegratorChoice, RunOptions};
use grist::assemblies::ball_mill::{BallMill, Mill, Preset};
use grist::breakage::{WeibullBreakage, DEFAULT_SIEVE_RADIUS_CGS};
use grist::io::picture::{ColorScale, LinePlot, Series, Snapshot};
use grist::io::report::{write_fragments, write_observables, ReportOptions};
use grist::io::vtk::VtkSeries;
use grist::prelude::*;
use grist::ParticleId;
use progress::Progress;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[path = "common/progress.rs"]
mod progress;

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

/// Runs the paper's 2D ball mill (Buchholtz, Freund & Poeschel 2000) and writes pictures,
/// CSV time series and VTK files into a folder; prints one JSON summary line on stdout and
/// progress on stderr.
#[derive(Parser, Debug)]
#[command(
    name = "ball_mill",
    override_usage = "cargo run --release --example ball_mill -- [OPTIONS]",
    after_help = "Every run writes its fully resolved configuration to <out>/config.toml (feature \
`serde`); `--config <out>/config.toml` reruns it bit for bit. Exit code 2 on bad options, 1 \
when the run fails."
)]
struct Cli {
    /// TOML file with a [run] table (these options, by their long names with `_`) and
    /// optionally a full [mill] description, e.g. examples/configs/section4.toml or a run's
    /// config.toml; options given here override it (needs the `serde` feature)
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// section4 (breakage mill, ~940 grains, 40 % fill; default) or section5 (800 grains,
    /// force chains, no breakage); replaces a config file's [mill]
    #[arg(long, value_name = "NAME", value_parser = parse_preset)]
    preset: Option<Preset>,
    /// Drum speed as a fraction of the critical speed n_c, in (0, 3] [default: 0.64]
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Simulated time measured after relaxation, in s [default: 0.3]
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Relaxation time before measuring, in s (the drum speed ramps up over the first 0.1 s)
    /// [default: 0.15]
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    relax: Option<f64>,
    /// Seed of every random choice [default: 1]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(..=i64::MAX as u64))]
    seed: Option<u64>,
    /// Output folder [default: target/ball_mill/<preset>-<speed>nc-s<seed>]
    #[arg(long, value_name = "DIR", value_parser = clap::builder::NonEmptyStringValueParser::new())]
    out: Option<String>,
    /// Fracture grains: on|off [default: on for section4, off for section5]
    #[arg(long, value_name = "on|off", value_parser = parse_on_off)]
    breakage: Option<bool>,
    /// Force in dyn at which a 0.1 cm grain breaks with 63 % probability (Weibull, Eq. 15)
    /// [default: 50000]
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    strength: Option<f64>,
    /// gear6 (the paper's, default), verlet or euler
    #[arg(long, value_name = "NAME", value_parser = parse_integrator)]
    integrator: Option<IntegratorChoice>,
    /// Number of snapshot frames (PNG + VTK) written, at most 1000 [default: 4]
    #[arg(long, value_name = "N")]
    snapshots: Option<usize>,
    /// How force-chain triples are joined: linear (non-branching chains, the paper's
    /// reading; default) or network (connected sets of triples)
    #[arg(long, value_name = "TOPOLOGY", value_parser = parse_chains)]
    chains: Option<ChainTopology>,
    /// Write a checkpoint every T s of simulated time (and at the end) to
    /// <out>/checkpoint.ckpt, atomically (needs the `serde` feature)
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    checkpoint_every: Option<f64>,
    /// Continue the run saved in FILE (a checkpoint of this example with the same preset,
    /// speed, seed, strength, breakage and integrator; other options are refused by name);
    /// the trajectory is bit-identical to an uninterrupted run, the series, pictures and
    /// summary cover the part after the resume
    #[arg(long, value_name = "FILE", value_parser = clap::builder::NonEmptyStringValueParser::new())]
    resume: Option<String>,
}

fn parse_preset(s: &str) -> Result<Preset, String> {
    match s {
        "section4" | "4" => Ok(Preset::Section4),
        "section5" | "5" => Ok(Preset::Section5),
        _ => Err("expected section4 or section5".into()),
    }
}

fn parse_on_off(s: &str) -> Result<bool, String> {
    match s {
        "on" | "true" | "yes" => Ok(true),
        "off" | "false" | "no" => Ok(false),
        _ => Err("expected on or off".into()),
    }
}

fn parse_integrator(s: &str) -> Result<IntegratorChoice, String> {
    match s {
        "gear6" | "gear" => Ok(IntegratorChoice::Gear6),
        "verlet" => Ok(IntegratorChoice::Verlet),
        "euler" => Ok(IntegratorChoice::Euler),
        _ => Err("expected gear6, verlet or euler".into()),
    }
}

fn parse_chains(s: &str) -> Result<ChainTopology, String> {
    ChainTopology::from_name(s).ok_or_else(|| "expected linear or network".into())
}

/// What the run computes: its options, the mill and, from a config file, the time step
/// that file was written with.
struct Resolved {
    opts: RunOptions,
    mill: BallMill,
    file_dt: Option<f64>,
}

/// The options of `cli` over those of its config file over the defaults; a bad value or
/// file exits with code 2 (clap's usage-error code).
fn resolve(cli: Cli) -> Resolved {
    let usage = |kind, msg: String| -> ! { Cli::command().error(kind, msg).exit() };
    let (mut o, mut file_mill, file_dt) = match &cli.config {
        Some(path) => config::load(path)
            .unwrap_or_else(|e| usage(ErrorKind::ValueValidation, format!("--config: {e}"))),
        None => (RunOptions::default(), None, None),
    };
    if let Some(p) = cli.preset {
        // A preset replaces the file's mill, and with it the preset's breakage default.
        o.preset = p;
        o.breakage = p == Preset::Section4;
        file_mill = None;
    }
    o.speed = cli.speed.unwrap_or(o.speed);
    o.duration = cli.duration.unwrap_or(o.duration);
    o.relax = cli.relax.unwrap_or(o.relax);
    o.seed = cli.seed.unwrap_or(o.seed);
    o.breakage = cli.breakage.unwrap_or(o.breakage);
    o.strength = cli.strength.unwrap_or(o.strength);
    o.integrator = cli.integrator.unwrap_or(o.integrator);
    o.snapshots = cli.snapshots.unwrap_or(o.snapshots);
    o.chains = cli.chains.unwrap_or(o.chains);
    o.checkpoint_every = cli.checkpoint_every.or(o.checkpoint_every);
    o.resume = cli.resume.map(PathBuf::from);
    o.out = cli.out.map_or_else(|| o.default_out(), PathBuf::from);
    if let Err(e) = o.validate() {
        usage(ErrorKind::ValueValidation, e.to_string());
    }
    let mill = file_mill.map_or_else(
        || o.mill(),
        |m| {
            m.with_speed_fraction(o.speed)
                .with_seed(o.seed)
                .with_fracture_force(o.strength)
        },
    );
    Resolved {
        opts: o,
        mill,
        file_dt,
    }
}

fn main() {
    let run = resolve(Cli::parse());
    let opts = &run.opts;
    // An unwritable output folder fails now, not after the mill was built and run.
    if let Err(e) = probe_output(&opts.out) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    let result = match opts.integrator {
        IntegratorChoice::Gear6 => with_breakage(&run, Gear6::new()),
        IntegratorChoice::Verlet => with_breakage(&run, VelocityVerlet::new()),
        IntegratorChoice::Euler => with_breakage(&run, SymplecticEuler),
    };
    match result {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

/// The run's configuration as TOML (feature `serde`): `[run]` ([`RunOptions`]), `[mill]`
/// (the full [`BallMill`]) and `[derived]` (what follows from them, for the reader; its
/// `dt` is compared on load).
mod config {
    use super::{BallMill, RunOptions};
    use std::path::Path;

    /// What `[derived]` holds.
    #[derive(serde::Serialize, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Derived {
        /// grist version that wrote the file.
        pub grist: String,
        /// Time step (s).
        pub dt: f64,
        /// Critical speed n_c (1/s).
        pub critical_speed: f64,
        /// Signed drum angular velocity (rad/s).
        pub omega: f64,
        /// Relaxation steps.
        pub relax_steps: u64,
        /// Measured steps.
        pub measured_steps: u64,
        /// Grains placed.
        pub grains: usize,
        /// Rim and lifter disks.
        pub wall_particles: usize,
    }

    #[cfg(feature = "serde")]
    #[derive(serde::Serialize, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        run: RunOptions,
        mill: Option<BallMill>,
        derived: Option<Derived>,
    }

    /// Reads a config file: the options (output folder: none), the mill if the file has
    /// one (checked against the options) and the file's time step.
    #[cfg(feature = "serde")]
    pub fn load(path: &Path) -> Result<(RunOptions, Option<BallMill>, Option<f64>), String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let f: File = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if let Some(m) = &f.mill {
            f.run
                .check_mill(m)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        Ok((f.run, f.mill, f.derived.map(|d| d.dt)))
    }

    /// Without `serde`: refused.
    #[cfg(not(feature = "serde"))]
    pub fn load(_: &Path) -> Result<(RunOptions, Option<BallMill>, Option<f64>), String> {
        Err("config files need the `serde` feature \
             (cargo run --release --features serde --example ball_mill -- --config FILE)"
            .into())
    }

    /// Writes `<out>/config.toml` and returns its path; `None` without `serde`.
    #[cfg(feature = "serde")]
    pub fn write(
        out: &Path,
        run: &RunOptions,
        mill: &BallMill,
        derived: Derived,
    ) -> Result<Option<String>, String> {
        let file = File {
            run: run.clone(),
            mill: Some(*mill),
            derived: Some(derived),
        };
        let body = toml::to_string(&file).map_err(|e| format!("config.toml: {e}"))?;
        let text = format!(
            "# ball_mill run configuration, fully resolved. Rerun it bit for bit with\n\
             #   cargo run --release --features serde --example ball_mill -- --config {}\n\
             # (options given there override this file; [derived] is informative, its dt is\n\
             # compared on load).\n\n{body}",
            out.join("config.toml").display()
        );
        let path = out.join("config.toml");
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Some(path.display().to_string()))
    }

    /// Without `serde`: nothing written.
    #[cfg(not(feature = "serde"))]
    pub fn write(
        _: &Path,
        _: &RunOptions,
        _: &BallMill,
        _: Derived,
    ) -> Result<Option<String>, String> {
        Ok(None)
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

fn with_breakage<I: Integrator<D2> + Persist>(run: &Resolved, integrator: I) -> Res<String> {
    let desc = &run.mill;
    if run.opts.breakage {
        let model = desc.paper_breakage()?;
        drive(run, desc.build_with(integrator, model)?)
    } else {
        drive(run, desc.build_with(integrator, NoBreakage)?)
    }
}

type Sim<I, B> = Simulation<D2, PaperLaw, I, B>;

/// Relaxes, measures, writes the outputs and returns the JSON summary line.
fn drive<I: Integrator<D2> + Persist, B: BreakageReport>(
    run: &Resolved,
    mut mill: Mill<I, B>,
) -> Res<String> {
    let (opts, desc) = (&run.opts, &run.mill);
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
    if let Some(file_dt) = run.file_dt {
        if file_dt.to_bits() != dt.to_bits() {
            eprintln!(
                "ball_mill: warning: the config file was written with dt = {file_dt:e} s, this \
                 build gives {dt:e} s: the run will not be bit-identical to the file's"
            );
        }
    }
    let derived = config::Derived {
        grist: env!("CARGO_PKG_VERSION").to_string(),
        dt,
        critical_speed: mill.layout.critical_speed,
        omega: mill.layout.omega,
        relax_steps,
        measured_steps: total - relax_steps,
        grains: mill.layout.grains.len(),
        wall_particles: mill.layout.wall_particles(),
    };
    let config_file = config::write(out, opts, desc, derived)?;
    if config_file.is_none() {
        eprintln!("ball_mill: config.toml not written (needs the `serde` feature)");
    }
    let clock = Instant::now();
    let mut free_steps: u64 = 0;
    let left = relax_left + measure_steps;
    let mut progress = Progress::new("ball_mill", left);
    let mut report = |sim: &Sim<I, B>, done: u64, free_steps: u64| {
        progress.set(done, || {
            let secs = clock.elapsed().as_secs_f64();
            format!(
                "t = {:.4} s, {} grains, {} fractures, {:.0} steps/s, {:.2e} particle-steps/s",
                sim.time(),
                sim.particles().free_count(),
                sim.breakage().fractures(),
                done as f64 / secs,
                free_steps as f64 / secs,
            )
        });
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
    progress.finish();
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
    outputs.extend(config_file);
    let fractures = mill.sim.breakage().fractures() - fractures0;
    let mass_now = mill.sim.particles().free_mass() + mill.sim.breakage().booked_mass();
    let mass_error = (mass_now - mass0) / mass0;
    let mut json = serde_json::json!({
        "example": "ball_mill",
        "preset": opts.preset.name(),
        "grains": mill.grain_count(),
        "grains_initial": mill.layout.grains.len(),
        "wall_particles": mill.layout.wall_particles(),
        "lifters": mill.layout.lifters.len(),
        "fill": mill.layout.fill,
        "speed_fraction": opts.speed,
        "omega": mill.layout.omega,
        "critical_speed": mill.layout.critical_speed,
        "integrator": opts.integrator.name(),
        "breakage": opts.breakage,
        "seed": opts.seed,
        "strength": opts.strength,
        "dt": dt,
        "relax_time": opts.relax,
        "sim_time": sim_time,
        "steps": mill.sim.steps(),
        "resumed_from_step": resumed_at,
        "fractures": fractures,
        "fracture_rate": fractures as f64 / sim_time,
        "mass_error": mass_error,
        "wall_seconds": secs,
        "particle_steps_per_s": free_steps as f64 / secs,
        "power": meter.mean_power().unwrap_or(0.0),
        "torque": meter.mean_torque().unwrap_or(0.0),
        "power_unit": "erg/s",
        "frames": obs.frames(),
        "chain_member_fraction": obs.member_fraction().mean(),
    });
    let fields = json.as_object_mut().ok_or("summary is an object")?;
    fields.extend(chain_summary(&obs));
    fields.extend(fragment_summary(
        &mill.sim.frame(),
        &mill.sim.breakage().fragment_ids(),
    ));
    let outputs: Vec<String> = outputs.iter().map(|o| o.replace('\\', "/")).collect();
    fields.insert("outputs".into(), outputs.into());
    Ok(json.to_string())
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
/// came out of a fracture), their share of the free mass and their median radius (cm;
/// `null` without fragments).
fn fragment_summary(frame: &grist::Frame<D2>, fragment_ids: &[ParticleId]) -> Fields {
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
        0 => None,
        n if n % 2 == 1 => Some(radii[n / 2]),
        n => Some(0.5 * (radii[n / 2 - 1] + radii[n / 2])),
    };
    fields(serde_json::json!({
        "fragments": radii.len(),
        "fragment_mass_fraction": frag_mass / free_mass.max(f64::MIN_POSITIVE),
        "fragment_median_radius": median,
    }))
}

/// JSON fields on the force chains over all frames: topology, Eq. 33's fitted `a`, chains
/// per frame, mean and largest length, and the Fig. 11 profile (chains of length 8: their
/// number and the mean maximal force at the bottom over that at the top; `null` when
/// undefined).
fn chain_summary(obs: &Observables<D2>) -> Fields {
    let rows = obs.statistics().rows();
    let chains: u64 = rows.iter().map(|r| r.1).sum();
    let grains: u64 = rows.iter().map(|r| r.0 as u64 * r.1).sum();
    let frames = obs.frames().max(1) as f64;
    let profile = obs.profile();
    let ratio = profile
        .normalised_to_top()
        .and_then(|v| v.last().copied())
        .filter(|x| x.is_finite());
    fields(serde_json::json!({
        "chain_topology": obs.config().chains.topology.name(),
        "fitted_a": obs.fit().map(|f| f.a),
        "chains_per_frame": chains as f64 / frames,
        "mean_chain_length": grains as f64 / (chains.max(1)) as f64,
        "max_chain_length": obs.statistics().max_length(),
        "profile_length": profile.length(),
        "profile_chains": profile.chains(),
        "profile_bottom_over_top": ratio,
    }))
}

/// Fields of a JSON summary, in order.
type Fields = serde_json::Map<String, serde_json::Value>;

/// The fields of a `json!` object.
fn fields(v: serde_json::Value) -> Fields {
    match v {
        serde_json::Value::Object(m) => m,
        _ => Fields::new(),
    }
}
