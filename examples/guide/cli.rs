//! The guide examples' command line (shared by `examples/guide/guide_*.rs`): `--help`,
//! `--name value` options with defaults, exit code 2 on a bad option, 1 on a failed run,
//! the run's one-line JSON summary on stdout.

// Each guide example uses the parts it needs.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::error::Error;
use std::process::ExitCode;

/// A bad option value (exit code 2).
#[derive(Debug)]
pub struct OptionError(String);

impl std::fmt::Display for OptionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl Error for OptionError {}

/// Parsed options: every known option has a value (its default unless given).
pub struct Options(BTreeMap<&'static str, String>);

impl Options {
    /// The value of `--name` parsed as `T`.
    pub fn get<T: std::str::FromStr>(&self, name: &str) -> Result<T, OptionError> {
        let raw = &self.0[name];
        raw.parse()
            .map_err(|_| OptionError(format!("option --{name}: '{raw}' is not a valid value")))
    }
    /// The value of `--name` as a count of at least `min`.
    pub fn count(&self, name: &str, min: usize) -> Result<usize, OptionError> {
        let n: usize = self.get(name)?;
        if n < min {
            return Err(OptionError(format!(
                "option --{name}: expected at least {min}"
            )));
        }
        Ok(n)
    }
}

/// Runs `body` with the options `known` (`(name, default)` pairs) read from the command
/// line; prints `help` for `--help`. `body` returns the JSON summary printed on stdout.
pub fn main_with(
    help: &str,
    known: &[(&'static str, &str)],
    body: impl FnOnce(&Options) -> Result<serde_json::Value, Box<dyn Error>>,
) -> ExitCode {
    let mut opts: BTreeMap<&'static str, String> =
        known.iter().map(|(k, v)| (*k, v.to_string())).collect();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--help" || a == "-h" {
            println!("{help}");
            return ExitCode::SUCCESS;
        }
        let Some(key) = a
            .strip_prefix("--")
            .and_then(|k| known.iter().find(|o| o.0 == k))
        else {
            eprintln!("error: unknown option {a} (see --help)");
            return ExitCode::from(2);
        };
        let Some(value) = args.next() else {
            eprintln!("error: option {a} needs a value");
            return ExitCode::from(2);
        };
        opts.insert(key.0, value);
    }
    match body(&Options(opts)) {
        Ok(summary) => {
            println!("{summary}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is::<OptionError>() { 2 } else { 1 })
        }
    }
}
