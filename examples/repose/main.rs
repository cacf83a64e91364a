//! Angle of repose of a small 2D heap against the rolling friction coefficient `mu_r`
//! (elastic-plastic rolling resistance, Ai et al. 2011 model C; `docs/rolling.md`).
//!
//! ```text
//! cargo run --release --example repose            # 200 grains, mu_r = 0, 0.1, 0.3, 1.5 s
//! cargo run --release --example repose -- --quick # 100 grains, mu_r = 0 and 0.3, 0.7 s
//! ```
//!
//! Progress goes to stderr; the last stdout line is one JSON object with the angles.

mod pile;

use clap::Parser;
use pile::{run, PileSpec};

/// Angle of repose of a 2D heap poured on a rough floor, against the rolling friction
/// coefficient mu_r.
#[derive(Parser, Debug)]
#[command(
    name = "repose",
    override_usage = "cargo run --release --example repose -- [OPTIONS]",
    after_help = "Output: one JSON line: n, duration, dt, and per mu_r the angle (degrees), both \
flanks, the heap height (cm) and the final kinetic energy per grain over m g d (settling \
check). Exit code 2 on bad options, 1 when a run fails."
)]
struct Cli {
    /// 100 grains, mu_r = 0 and 0.3, 0.7 s (the form tests/rolling_pile.rs runs); overrides
    /// --n, --mu-r and --duration
    #[arg(long)]
    quick: bool,
    /// Number of grains (20 to 2000)
    #[arg(long, value_name = "N", default_value_t = 200,
          value_parser = clap::value_parser!(u16).range(20..=2000))]
    n: u16,
    /// Comma-separated rolling friction coefficients, each in [0, 1]
    #[arg(long = "mu-r", value_name = "LIST", value_delimiter = ',',
          default_value = "0,0.1,0.3", value_parser = unit_interval)]
    mu_r: Vec<f64>,
    /// Simulated time in s (0.2 to 20)
    #[arg(long, value_name = "T", default_value_t = 1.5, value_parser = duration)]
    duration: f64,
    /// Seed of radii and jitter
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
}

fn in_range(v: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let x: f64 = v.parse().map_err(|_| format!("{v:?} is not a number"))?;
    if (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{x} is outside [{lo}, {hi}]"))
    }
}

fn unit_interval(v: &str) -> Result<f64, String> {
    in_range(v, 0.0, 1.0)
}

fn duration(v: &str) -> Result<f64, String> {
    in_range(v, 0.2, 20.0)
}

struct Options {
    n: usize,
    mu_r: Vec<f64>,
    duration: f64,
    seed: u64,
}

fn options() -> Options {
    let cli = Cli::parse();
    if cli.quick {
        Options {
            n: 100,
            mu_r: vec![0.0, 0.3],
            duration: 0.7,
            seed: cli.seed,
        }
    } else {
        Options {
            n: usize::from(cli.n),
            mu_r: cli.mu_r,
            duration: cli.duration,
            seed: cli.seed,
        }
    }
}

fn main() {
    let o = options();
    let mut rows = Vec::new();
    let (mut dt, mut steps) = (0.0, 0);
    for &mu_r in &o.mu_r {
        let spec = PileSpec {
            n: o.n,
            mu_r,
            duration: o.duration,
            seed: o.seed,
        };
        let res = match run(spec, |t| eprint!("\rmu_r = {mu_r}: t = {t:.1} s")) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("\nerror: mu_r = {mu_r}: {e}");
                std::process::exit(1);
            }
        };
        eprintln!(
            "\rmu_r = {mu_r}: angle {:.1} deg (flanks {:.1}, {:.1}), height {:.2} cm, KE ratio {:.1e}",
            res.angle_deg, res.flanks_deg.0, res.flanks_deg.1, res.height, res.kinetic_ratio
        );
        (dt, steps) = (res.dt, res.steps);
        rows.push(serde_json::json!({
            "mu_r": mu_r,
            "angle_deg": res.angle_deg,
            "left_deg": res.flanks_deg.0,
            "right_deg": res.flanks_deg.1,
            "height_cm": res.height,
            "kinetic_ratio": res.kinetic_ratio,
        }));
    }
    println!(
        "{}",
        serde_json::json!({
            "n": o.n,
            "duration": o.duration,
            "dt": dt,
            "steps": steps,
            "seed": o.seed,
            "piles": rows,
        })
    );
}
