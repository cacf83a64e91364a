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

use pile::{run, PileSpec};

const HELP: &str = "\
repose: angle of repose of a 2D heap poured on a rough floor, against mu_r

USAGE: cargo run --release --example repose -- [OPTIONS]

OPTIONS:
  --quick          100 grains, mu_r = 0 and 0.3, 0.7 s (the form tests/rolling_pile.rs runs)
  --n N            number of grains (default 200; 20 to 2000)
  --mu-r LIST      comma-separated rolling friction coefficients (default 0,0.1,0.3;
                   each in [0, 1])
  --duration T     simulated time in s (default 1.5; 0.2 to 20)
  --seed S         seed of radii and jitter (default 1)
  --help           this text

OUTPUT: one JSON line: n, duration, dt, and per mu_r the angle (degrees), both flanks, the
heap height (cm) and the final kinetic energy per grain over m g d (settling check).";

struct Options {
    n: usize,
    mu_r: Vec<f64>,
    duration: f64,
    seed: u64,
}

fn number(name: &str, v: Option<&String>, lo: f64, hi: f64) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("option {name} needs a value"))?;
    let x: f64 = v
        .parse()
        .map_err(|_| format!("option {name}: {v:?} is not a number"))?;
    if !(lo..=hi).contains(&x) {
        return Err(format!("option {name}: {x} is outside [{lo}, {hi}]"));
    }
    Ok(x)
}

fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut o = Options {
        n: 200,
        mu_r: vec![0.0, 0.1, 0.3],
        duration: 1.5,
        seed: 1,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--quick" => {
                o.n = 100;
                o.mu_r = vec![0.0, 0.3];
                o.duration = 0.7;
            }
            "--n" => o.n = number("--n", it.next(), 20.0, 2000.0)? as usize,
            "--duration" => o.duration = number("--duration", it.next(), 0.2, 20.0)?,
            "--seed" => o.seed = number("--seed", it.next(), 0.0, 1e15)? as u64,
            "--mu-r" => {
                let v = it.next().ok_or("option --mu-r needs a value")?;
                o.mu_r = v
                    .split(',')
                    .map(|s| number("--mu-r", Some(&s.to_string()), 0.0, 1.0))
                    .collect::<Result<_, _>>()?;
            }
            other => return Err(format!("unknown option {other:?} (see --help)")),
        }
    }
    Ok(Some(o))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = match parse(&args) {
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
        rows.push(format!(
            "{{\"mu_r\":{mu_r},\"angle_deg\":{:.3},\"left_deg\":{:.3},\"right_deg\":{:.3},\"height_cm\":{:.4},\"kinetic_ratio\":{:.3e}}}",
            res.angle_deg, res.flanks_deg.0, res.flanks_deg.1, res.height, res.kinetic_ratio
        ));
    }
    println!(
        "{{\"n\":{},\"duration\":{},\"dt\":{dt:e},\"steps\":{steps},\"seed\":{},\"piles\":[{}]}}",
        o.n,
        o.duration,
        o.seed,
        rows.join(",")
    );
}
