//! Options of one run of the `ball_mill` example, in a testable form: [`RunOptions`] holds
//! the preset and the protocol (speed, seed, strength, relaxation and measured time,
//! integrator, breakage, outputs), [`RunOptions::validate`] checks every value and names the
//! bad one ([`OptionsError`]), and [`RunOptions::mill`] is the mill they describe. The
//! example reads them from its command line (clap) and, with the `serde` feature, from a
//! TOML file (`--config`), and writes them back next to its outputs.

use super::{BallMill, Preset};
use crate::analysis::ChainTopology;
use std::path::PathBuf;

/// Integrator chosen on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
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
    /// Name as used on the command line and in files: `gear6`, `verlet`, `euler`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Gear6 => "gear6",
            Self::Verlet => "verlet",
            Self::Euler => "euler",
        }
    }
}

/// Options of one run. With the `serde` feature they (de)serialise as a table whose keys
/// are the field names; `out` and `resume` are not written (where a run's outputs go and
/// what it resumes from are not part of what it computes).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct RunOptions {
    /// Which of the paper's mills.
    pub preset: Preset,
    /// Drum speed as a fraction of `n_c`, in `(0, 3]`.
    pub speed: f64,
    /// Measured simulated time after relaxation (s), in `(0, 1000]`.
    pub duration: f64,
    /// Relaxation time (s), in `[0, 1000]`; the drum speed ramps up over its first 0.1 s.
    pub relax: f64,
    /// Seed of every random choice, at most `i64::MAX` (the largest TOML integer).
    pub seed: u64,
    /// Output folder (not serialised).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub out: PathBuf,
    /// Breakage on or off.
    pub breakage: bool,
    /// Integrator.
    pub integrator: IntegratorChoice,
    /// Number of snapshot frames, at most 1000.
    pub snapshots: usize,
    /// Characteristic fracture force of a 0.1 cm grain (force units), in `(0, 1e12]`, see
    /// [`super::BallMill::fracture_force`].
    pub strength: f64,
    /// How force-chain triples are joined (see [`crate::analysis::chains`]).
    pub chains: ChainTopology,
    /// Interval of simulated time between checkpoints (s), in `(0, 1000]`, if any.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub checkpoint_every: Option<f64>,
    /// Checkpoint file to resume from, if any (not serialised).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub resume: Option<PathBuf>,
}

impl Default for RunOptions {
    /// The section-4 mill at 0.64 `n_c`, seed 1, 0.15 s relaxation and 0.3 s measured, Gear 6,
    /// breakage on, 4 snapshots, output under `target/ball_mill/`.
    fn default() -> Self {
        Self::for_preset(Preset::Section4)
    }
}

impl RunOptions {
    /// The defaults with `preset`: breakage on for section 4, off for section 5.
    #[must_use]
    pub fn for_preset(preset: Preset) -> Self {
        let mut o = Self {
            preset,
            speed: 0.64,
            duration: 0.3,
            relax: 0.15,
            seed: 1,
            out: PathBuf::new(),
            breakage: preset == Preset::Section4,
            integrator: IntegratorChoice::Gear6,
            snapshots: 4,
            strength: super::DEFAULT_FRACTURE_FORCE,
            chains: ChainTopology::default(),
            checkpoint_every: None,
            resume: None,
        };
        o.out = o.default_out();
        o
    }

    /// The default output folder: `target/ball_mill/<preset>-<speed>nc-s<seed>`.
    ///
    /// ```
    /// use grist::assemblies::ball_mill::options::RunOptions;
    /// let o = RunOptions::default();
    /// assert_eq!(o.default_out(), std::path::Path::new("target/ball_mill/section4-0.64nc-s1"));
    /// ```
    #[must_use]
    pub fn default_out(&self) -> PathBuf {
        PathBuf::from(format!(
            "target/ball_mill/{}-{:.2}nc-s{}",
            self.preset.name(),
            self.speed,
            self.seed
        ))
    }

    /// Checks every value against the range in its field's documentation.
    ///
    /// # Errors
    /// [`OptionsError::InvalidValue`] naming the first bad field.
    ///
    /// ```
    /// use grist::assemblies::ball_mill::options::RunOptions;
    /// let mut o = RunOptions::default();
    /// assert!(o.validate().is_ok());
    /// o.duration = -1.0;
    /// assert!(o.validate().unwrap_err().to_string().contains("duration"));
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        let within = |name, v: f64, lo: f64, lo_open: bool, hi: f64, expected| {
            let above_lo = if lo_open { v > lo } else { v >= lo };
            if v.is_finite() && above_lo && v <= hi {
                Ok(())
            } else {
                Err(OptionsError::InvalidValue {
                    option: name,
                    value: v.to_string(),
                    expected,
                })
            }
        };
        let seconds = "a positive number of seconds (at most 1000)";
        within("speed", self.speed, 0.0, true, 3.0, "a number in (0, 3]")?;
        within("duration", self.duration, 0.0, true, 1000.0, seconds)?;
        within(
            "relax",
            self.relax,
            0.0,
            false,
            1000.0,
            "0 or a positive number of seconds (at most 1000)",
        )?;
        within(
            "strength",
            self.strength,
            0.0,
            true,
            1e12,
            "a positive force in dyn",
        )?;
        if let Some(t) = self.checkpoint_every {
            within("checkpoint_every", t, 0.0, true, 1000.0, seconds)?;
        }
        let count = |name, v: u64, max: u64, expected| {
            if v <= max {
                Ok(())
            } else {
                Err(OptionsError::InvalidValue {
                    option: name,
                    value: v.to_string(),
                    expected,
                })
            }
        };
        count(
            "seed",
            self.seed,
            i64::MAX as u64,
            "an integer in [0, 2^63 - 1]",
        )?;
        count(
            "snapshots",
            self.snapshots as u64,
            1000,
            "an integer in [0, 1000]",
        )?;
        if self.out.as_os_str().is_empty() {
            return Err(OptionsError::InvalidValue {
                option: "out",
                value: String::new(),
                expected: "a folder path",
            });
        }
        Ok(())
    }

    /// The mill of these options: the preset's with this speed, seed and strength.
    #[must_use]
    pub fn mill(&self) -> BallMill {
        self.preset
            .mill()
            .with_speed_fraction(self.speed)
            .with_seed(self.seed)
            .with_fracture_force(self.strength)
    }

    /// `mill` (a full description, e.g. read from a file) checked against these options:
    /// its speed, seed and fracture force must be this run's `speed`, `seed` and
    /// `strength`, since both say the same thing.
    ///
    /// # Errors
    /// [`OptionsError::Conflict`] naming the first field that differs.
    pub fn check_mill(&self, mill: &BallMill) -> Result<(), OptionsError> {
        let pairs = [
            ("speed_fraction", mill.speed_fraction, "speed", self.speed),
            ("seed", mill.seed as f64, "seed", self.seed as f64),
            (
                "fracture_force",
                mill.fracture_force,
                "strength",
                self.strength,
            ),
        ];
        for (field, m, option, o) in pairs {
            if m.to_bits() != o.to_bits() {
                return Err(OptionsError::Conflict {
                    field,
                    mill: m,
                    option,
                    value: o,
                });
            }
        }
        Ok(())
    }
}

/// A bad option value; the message names the option.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// A value out of its range.
    #[error("invalid value `{value}` for `{option}`: expected {expected}")]
    InvalidValue {
        /// The option (its field name, also the command-line flag without `--`).
        option: &'static str,
        /// The value given.
        value: String,
        /// What is accepted.
        expected: &'static str,
    },
    /// A mill description that disagrees with the run's options.
    #[error("the mill's `{field}` is {mill} but the run's `{option}` is {value}: give one value")]
    Conflict {
        /// The [`BallMill`] field.
        field: &'static str,
        /// Its value.
        mill: f64,
        /// The [`RunOptions`] field that says the same.
        option: &'static str,
        /// Its value.
        value: f64,
    },
}
