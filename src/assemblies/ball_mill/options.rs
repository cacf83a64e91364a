//! Command-line options of the `ball_mill` example, parsed by hand (no dependency), in a
//! testable form: [`parse`] turns arguments into a [`Command`] or an [`OptionsError`] whose
//! message names the bad option; the example prints it with [`USAGE`] and exits with code 2.

use super::Preset;
use crate::analysis::ChainTopology;
use std::path::PathBuf;

/// Usage text of the `ball_mill` example.
pub const USAGE: &str = "\
Usage: cargo run --release --example ball_mill -- [OPTIONS]

Runs the paper's 2D ball mill (Buchholtz, Freund & Poeschel 2000) and writes pictures, CSV
time series and VTK files into a folder; prints one JSON summary line on stdout and progress
on stderr.

Options:
  --preset NAME        section4 (breakage mill, ~940 grains, 40 % fill; default) or
                       section5 (800 grains, force chains, no breakage)
  --speed F            drum speed as a fraction of the critical speed n_c (default 0.64)
  --duration T         simulated time measured after relaxation, in s (default 0.3)
  --relax T            relaxation time before measuring, in s (default 0.15; the drum
                       speed ramps up over the first 0.1 s)
  --seed N             seed of every random choice (default 1)
  --out DIR            output folder (default target/ball_mill/<preset>-<speed>-s<seed>)
  --breakage on|off    fracture grains (default: on for section4, off for section5)
  --strength F         force in dyn at which a 0.1 cm grain breaks with 63 % probability
                       (Weibull, Eq. 15; default 50000)
  --integrator NAME    gear6 (the paper's, default), verlet or euler
  --snapshots N        number of snapshot frames (PNG + VTK) written (default 4)
  --chains TOPOLOGY    how force-chain triples are joined: linear (non-branching
                       chains, the paper's reading; default) or network (connected
                       sets of triples)
  --checkpoint-every T write a checkpoint every T s of simulated time (and at the end)
                       to <out>/checkpoint.ckpt, atomically (needs the `serde` feature)
  --resume FILE        continue the run saved in FILE (a checkpoint of this example
                       with the same preset, speed, seed, strength, breakage and
                       integrator; other options are refused by name); the trajectory
                       is bit-identical to an uninterrupted run, the series, pictures
                       and summary cover the part after the resume
  -h, --help           print this help and exit
";

/// Integrator chosen on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IntegratorChoice {
    /// [`crate::Gear6`] (default).
    #[default]
    Gear6,
    /// [`crate::VelocityVerlet`].
    Verlet,
    /// [`crate::SymplecticEuler`].
    Euler,
}

impl IntegratorChoice {
    /// Name as used on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Gear6 => "gear6",
            Self::Verlet => "verlet",
            Self::Euler => "euler",
        }
    }
}

/// Options of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// Which of the paper's mills.
    pub preset: Preset,
    /// Drum speed as a fraction of `n_c`.
    pub speed: f64,
    /// Measured simulated time after relaxation (s).
    pub duration: f64,
    /// Relaxation time (s).
    pub relax: f64,
    /// Seed.
    pub seed: u64,
    /// Output folder.
    pub out: PathBuf,
    /// Breakage on or off.
    pub breakage: bool,
    /// Integrator.
    pub integrator: IntegratorChoice,
    /// Number of snapshot frames.
    pub snapshots: usize,
    /// Characteristic fracture force of a 0.1 cm grain (force units), see
    /// [`super::BallMill::fracture_force`].
    pub strength: f64,
    /// How force-chain triples are joined (see [`crate::analysis::chains`]).
    pub chains: ChainTopology,
    /// Interval of simulated time between checkpoints (s), if any.
    pub checkpoint_every: Option<f64>,
    /// Checkpoint file to resume from, if any.
    pub resume: Option<PathBuf>,
}

/// What the command line asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Print [`USAGE`] and exit 0.
    Help,
    /// Run with these options.
    Run(RunOptions),
}

/// A bad command line; the message names the option.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// An option that does not exist.
    #[error("unknown option `{0}` (see --help)")]
    Unknown(String),
    /// An option given without its value.
    #[error("option `{0}` needs a value (see --help)")]
    MissingValue(String),
    /// A value that cannot be used.
    #[error("invalid value `{value}` for `{option}`: expected {expected}")]
    InvalidValue {
        /// The option.
        option: String,
        /// The value given.
        value: String,
        /// What is accepted.
        expected: &'static str,
    },
}

fn number(option: &str, value: &str, min_exclusive: f64, max: f64) -> Result<f64, OptionsError> {
    let bad = || OptionsError::InvalidValue {
        option: option.to_string(),
        value: value.to_string(),
        expected: match option {
            "--speed" => "a number in (0, 3]",
            "--strength" => "a positive force in dyn",
            "--checkpoint-every" => "a positive number of seconds (at most 1000)",
            _ => "a positive number of seconds (at most 1000)",
        },
    };
    let x: f64 = value.parse().map_err(|_| bad())?;
    if x.is_finite() && x > min_exclusive && x <= max {
        Ok(x)
    } else {
        Err(bad())
    }
}

/// Parses the arguments after the program name.
///
/// # Errors
/// [`OptionsError`] naming the first bad option.
///
/// # Examples
/// ```
/// use grist::assemblies::ball_mill::options::{parse, Command};
/// let Command::Run(o) = parse(["--speed", "0.8", "--breakage", "off"])? else { panic!() };
/// assert_eq!(o.speed, 0.8);
/// assert!(!o.breakage);
/// assert!(parse(["--speed", "fast"]).is_err());
/// # Ok::<(), grist::assemblies::ball_mill::options::OptionsError>(())
/// ```
pub fn parse<S: AsRef<str>>(args: impl IntoIterator<Item = S>) -> Result<Command, OptionsError> {
    let args: Vec<String> = args.into_iter().map(|s| s.as_ref().to_string()).collect();
    let mut preset = Preset::Section4;
    let mut speed = 0.64;
    let mut duration = 0.3;
    let mut relax = 0.15;
    let mut seed = 1u64;
    let mut out: Option<PathBuf> = None;
    let mut breakage: Option<bool> = None;
    let mut integrator = IntegratorChoice::Gear6;
    let mut snapshots = 4usize;
    let mut strength = super::DEFAULT_FRACTURE_FORCE;
    let mut chains = ChainTopology::default();
    let mut checkpoint_every = None;
    let mut resume = None;
    let mut k = 0;
    while k < args.len() {
        let arg = args[k].as_str();
        // Accept `--opt=value` as well as `--opt value`.
        let (name, inline) = match arg.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n, Some(v.to_string())),
            _ => (arg, None),
        };
        if name == "-h" || name == "--help" {
            return Ok(Command::Help);
        }
        let known = [
            "--preset",
            "--speed",
            "--duration",
            "--relax",
            "--seed",
            "--out",
            "--breakage",
            "--integrator",
            "--snapshots",
            "--strength",
            "--chains",
            "--checkpoint-every",
            "--resume",
        ];
        if !known.contains(&name) {
            return Err(OptionsError::Unknown(arg.to_string()));
        }
        let value = match inline {
            Some(v) => v,
            None => {
                k += 1;
                match args.get(k) {
                    Some(v) if !v.starts_with("--") => v.clone(),
                    _ => return Err(OptionsError::MissingValue(name.to_string())),
                }
            }
        };
        let invalid = |expected| OptionsError::InvalidValue {
            option: name.to_string(),
            value: value.clone(),
            expected,
        };
        match name {
            "--preset" => {
                preset = match value.as_str() {
                    "section4" | "4" => Preset::Section4,
                    "section5" | "5" => Preset::Section5,
                    _ => return Err(invalid("section4 or section5")),
                }
            }
            "--speed" => speed = number(name, &value, 0.0, 3.0)?,
            "--duration" => duration = number(name, &value, 0.0, 1000.0)?,
            "--relax" => {
                relax = if value == "0" {
                    0.0
                } else {
                    number(name, &value, 0.0, 1000.0)?
                }
            }
            "--strength" => strength = number(name, &value, 0.0, 1e12)?,
            "--seed" => seed = value.parse().map_err(|_| invalid("an integer >= 0"))?,
            "--out" => {
                if value.is_empty() {
                    return Err(invalid("a folder path"));
                }
                out = Some(PathBuf::from(value));
            }
            "--breakage" => {
                breakage = Some(match value.as_str() {
                    "on" | "true" | "yes" => true,
                    "off" | "false" | "no" => false,
                    _ => return Err(invalid("on or off")),
                })
            }
            "--integrator" => {
                integrator = match value.as_str() {
                    "gear6" | "gear" => IntegratorChoice::Gear6,
                    "verlet" => IntegratorChoice::Verlet,
                    "euler" => IntegratorChoice::Euler,
                    _ => return Err(invalid("gear6, verlet or euler")),
                }
            }
            "--snapshots" => {
                snapshots = value
                    .parse()
                    .ok()
                    .filter(|n| *n <= 1000)
                    .ok_or_else(|| invalid("an integer in [0, 1000]"))?;
            }
            "--chains" => {
                chains =
                    ChainTopology::from_name(&value).ok_or_else(|| invalid("linear or network"))?;
            }
            "--checkpoint-every" => {
                checkpoint_every = Some(number(name, &value, 0.0, 1000.0)?);
            }
            "--resume" => {
                if value.is_empty() {
                    return Err(invalid("a checkpoint file"));
                }
                resume = Some(PathBuf::from(value));
            }
            _ => unreachable!("checked against the known options"),
        }
        k += 1;
    }
    let breakage = breakage.unwrap_or(preset == Preset::Section4);
    let out = out.unwrap_or_else(|| {
        PathBuf::from(format!(
            "target/ball_mill/{}-{:.2}nc-s{}",
            preset.name(),
            speed,
            seed
        ))
    });
    Ok(Command::Run(RunOptions {
        preset,
        speed,
        duration,
        relax,
        seed,
        out,
        breakage,
        integrator,
        snapshots,
        strength,
        chains,
        checkpoint_every,
        resume,
    }))
}
