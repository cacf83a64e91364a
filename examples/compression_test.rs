//! Virtual single-particle crushing test (issue 3, item 8): many independent disks of one
//! radius are loaded between two plates whose gap closes slowly; each disk's breaking force
//! is recorded. Prints the Weibull plot (`ln F`, `ln ln 1/(1-P)`) and a final JSON line.
//!
//! ```text
//! cargo run --release --example compression_test -- [--radius 0.1] [--z 2] [--n 1000]
//!     [--c C] [--speed 1] [--steps-per-contact 50] [--seed 1] [--no-plot]
//! ```

use clap::Parser;
use grist::breakage::compression::CompressionTest;
use grist::breakage::stats::weibull_plot;
use progress::Progress;
use std::process::ExitCode;

#[path = "common/progress.rs"]
mod progress;

/// Virtual single-particle crushing test (Weibull statistics), CGS units; the defaults are
/// the paper's case.
#[derive(Parser, Debug)]
#[command(
    name = "compression_test",
    override_usage = "cargo run --release --example compression_test -- [OPTIONS]",
    after_help = "stdout: '# ln_F ln_ln_1_over_1_minus_P' lines (Weibull plot), then one JSON line \
with fitted_slope (least squares on the plot), fitted_slope_mle and its standard error, \
expected_slope (2z), fitted_c (per contact site, slope fixed at 2z; each disk has two plate \
contacts), fitted_c_free (free two-parameter fit), c, n_particles, n_broken, mass_error, \
momentum_error, fractures, dt, steps, wall_seconds. Exit code 2 on bad options or values \
the test refuses."
)]
struct Cli {
    /// Disk radius in cm
    #[arg(
        long,
        value_name = "R",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    radius: f64,
    /// Weibull exponent z (2: P = 1 - exp(-c R^-3 F^4), Eq. 15)
    #[arg(
        long,
        value_name = "Z",
        default_value_t = 2.0,
        allow_negative_numbers = true
    )]
    z: f64,
    /// Weibull constant c [default: 63 % failure of R = 0.1 cm at 5000 dyn]
    #[arg(long, value_name = "C", allow_negative_numbers = true)]
    c: Option<f64>,
    /// Number of disks
    #[arg(long, value_name = "N", default_value_t = 1000)]
    n: usize,
    /// Closing speed of the gap in cm/s
    #[arg(
        long,
        value_name = "V",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    speed: f64,
    /// Time steps per contact of the sieve-sized fragments
    #[arg(
        long,
        value_name = "K",
        default_value_t = 50.0,
        allow_negative_numbers = true
    )]
    steps_per_contact: f64,
    /// Random seed
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Do not print the Weibull plot lines
    #[arg(long)]
    no_plot: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let test = CompressionTest {
        radius: cli.radius,
        z: cli.z,
        c: cli.c,
        n: cli.n,
        speed: cli.speed,
        steps_per_contact: cli.steps_per_contact,
        seed: cli.seed,
        ..CompressionTest::default()
    };
    let plot = !cli.no_plot;
    let start = std::time::Instant::now();
    let mut progress = Progress::new("compression_test", test.n as u64);
    let result = test.run(|done, n| progress.set(done as u64, || format!("broken {done} / {n}")));
    progress.finish();
    let r = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let wall = start.elapsed().as_secs_f64();
    if plot {
        println!("# ln_F ln_ln_1_over_1_minus_P");
        let mut f = r.forces.clone();
        for (x, y) in weibull_plot(&mut f) {
            println!("{x:.6} {y:.6}");
        }
    }
    let (slope, mle, se) = r.fit.map_or((f64::NAN, f64::NAN, f64::NAN), |f| {
        (f.slope_lsq, f.slope_mle, f.slope_mle_se)
    });
    let (_, b) = r.strength.exponents::<grist::D2>();
    // Non-finite values (no fit) are written as null.
    let summary = serde_json::json!({
        "example": "compression_test",
        "radius": test.radius,
        "z": test.z,
        "c": r.strength.c,
        "expected_slope": b,
        "fitted_slope": slope,
        "fitted_slope_mle": mle,
        "slope_mle_se": se,
        "fitted_c": r.fitted_c,
        "fitted_c_free": r.fitted_c_free,
        "n_particles": r.n_particles,
        "n_broken": r.forces.len(),
        "mass_error": r.mass_error,
        "momentum_error": r.momentum_error,
        "fractures": r.fractures,
        "kinetic_energy_change": r.kinetic_energy_change,
        "released_elastic_energy": r.released_elastic_energy,
        "dt": r.dt,
        "steps": r.steps,
        "wall_seconds": wall,
    });
    println!("{summary}");
    ExitCode::SUCCESS
}
