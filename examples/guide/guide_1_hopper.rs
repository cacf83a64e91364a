//! Step 1 of `docs/guide.md`: a hopper of your own. A 2D bin with two plane side walls over
//! a funnel made of a user wall type (`Segment`, in `examples/guide/hopper.rs`), filled by
//! insertion, discharged under gravity through two orifice widths; the mass flow rates are
//! compared with Beverloo's law in its 2D form, `W = C rho_b sqrt(g) (D - k d)^(3/2)`.
//!
//! ```text
//! cargo run --release --example guide_1_hopper -- [--grains 160] [--seed 1]
//! ```

#[path = "cli.rs"]
mod cli;
#[path = "hopper.rs"]
mod hopper;

use grist::prelude::*;
use hopper::{discharge, Hopper, GRAVITY};
use serde_json::json;

const HELP: &str = "guide_1_hopper: step 1 of docs/guide.md, a hopper discharging under gravity

Options:
  --grains N   grains poured into the hopper (default 160)
  --seed S     seed of the grain radii (default 1)
  --help       this text

stderr: progress. stdout: one JSON line with, per orifice width D (cm), the grains
discharged, the steady mass flow rate (g/s) and the Beverloo constant C for k = 1.5;
and the k fitted from the two rates with the exponent 3/2.";

/// Beverloo's exponent in 2D, and the usual `k` of the empty annulus (in grain diameters).
const EXPONENT: f64 = 1.5;
const K_BEVERLOO: f64 = 1.5;
/// Areal density of the grains (g / cm^2: density 2.5 g/cm^3 times the thickness 1 cm)
/// times an assumed packing fraction of 0.8: the bulk density `rho_b` of the 2D law.
const BULK_DENSITY: f64 = 2.5 * 0.8;

fn main() -> std::process::ExitCode {
    cli::main_with(HELP, &[("grains", "160"), ("seed", "1")], |opts| {
        // ANCHOR: run
        let base = Hopper {
            width: 4.0,
            orifice: 1.0,
            slope_deg: 30.0,
            grains: opts.count("grains", 50)?,
            radius: 0.1,
            spread: 0.1,
            seed: opts.get("seed")?,
        };
        let d = 2.0 * base.radius;
        let mut runs = Vec::new();
        for orifice in [5.0 * d, 7.0 * d] {
            let hopper = Hopper { orifice, ..base };
            let mut sim = hopper.build(PaperLaw::default())?;
            let opened = hopper.fill(&mut sim)?;
            eprintln!(
                "D = {orifice:.2} cm: {} grains poured, gate opens at {opened:.3} s",
                sim.particles().len()
            );
            let out = discharge(&mut sim, 2.0)?;
            let rate = out
                .steady_rate()
                .ok_or("too few grains discharged for a rate")?;
            // Beverloo's constant for this rate with the usual k.
            let c =
                rate / (BULK_DENSITY * GRAVITY.sqrt() * (orifice - K_BEVERLOO * d).powf(EXPONENT));
            eprintln!(
                "  {} grains out, steady rate {rate:.3} g/s, C = {c:.3}",
                out.times.len()
            );
            runs.push((orifice, out.times.len(), sim.particles().len(), rate, c));
        }
        // ANCHOR_END: run
        // ANCHOR: beverloo
        // k from the two rates with the exponent 3/2: (W1 / W2)^(2/3) = (D1 - k d) / (D2 - k d).
        let (d1, d2) = (runs[0].0, runs[1].0);
        let q = (runs[0].3 / runs[1].3).powf(1.0 / EXPONENT);
        let k_fit = (d1 - q * d2) / (d * (1.0 - q));
        eprintln!("k fitted from the two rates: {k_fit:.2} grain diameters");
        // Loose sanity checks: the wider orifice is faster, C and k are of the usual order
        // (2D experiments: C about 0.5-1.2, k about 1-2.5).
        assert!(
            runs[1].3 > runs[0].3,
            "the wider orifice must discharge faster"
        );
        for &(orifice, out, left, _, c) in &runs {
            assert!(
                out >= 9 * (out + left) / 10,
                "D = {orifice}: {left} grains stuck"
            );
            assert!(
                (0.3..3.0).contains(&c),
                "D = {orifice}: Beverloo C = {c} is implausible"
            );
        }
        assert!(
            (-1.0..4.0).contains(&k_fit),
            "Beverloo k = {k_fit} is implausible"
        );
        // ANCHOR_END: beverloo
        let per_width: Vec<_> = runs
            .iter()
            .map(|&(orifice, out, left, rate, c)| {
                json!({"orifice": orifice, "discharged": out, "left": left, "rate": rate, "beverloo_c": c})
            })
            .collect();
        Ok(json!({"example": "guide_1_hopper", "runs": per_width, "k_fit": k_fit}))
    })
}
