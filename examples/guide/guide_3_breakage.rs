//! Step 3 of `docs/guide.md`: a breakage model on your own grains. A bed of disks in a box
//! is crushed by a piston (a moving plane wall); `WeibullBreakage` with your own Weibull
//! constant breaks them. Prints the fracture events, the fragment size distribution and the
//! mass book, which balances exactly.
//!
//! ```text
//! cargo run --release --example guide_3_breakage -- [--force 20000] [--seed 1]
//! ```

#[path = "cli.rs"]
mod cli;

use glam::DVec2;
use grist::analysis::{Bins, FragmentDistribution, SizeMeasure};
use grist::breakage::{BreakageEvent, Weibull, WeibullBreakage};
use grist::prelude::*;
use rand::{Rng, SeedableRng};
use serde_json::json;

const HELP: &str = "guide_3_breakage: step 3 of docs/guide.md, a piston crushing a bed of grains

Options:
  --force F    characteristic force of the grains in dyn: a grain of radius 0.15 cm fails
               with probability 63 % at F (default 20000)
  --seed S     seed of the grain radii and of the fracture draws (default 1)
  --help       this text

stderr: progress, the first fractures, the fragment size distribution. stdout: one JSON
line with the Weibull constant c, fractures, sieved fragments, the mass fractions per
radius bin and the mass book (initial, in the scene, sieved, error).";

/// The grains: radius 0.15 cm (+- 10 %), in a box 3 cm wide, 6 rows.
const RADIUS: f64 = 0.15;
const WIDTH: f64 = 3.0;
const ROWS: usize = 6;
/// Fragments below this radius leave the scene as dust, their mass booked (cm).
const SIEVE: f64 = 0.03;
/// Piston: starting gap above the bed (cm), speed (cm / s; slow, so that the grains break
/// under the bed's load and not on the piston's impact) and travel (cm).
const GAP: f64 = 0.1;
const PISTON_SPEED: f64 = 5.0;
const TRAVEL: f64 = 0.6;

fn main() -> std::process::ExitCode {
    cli::main_with(HELP, &[("force", "20000"), ("seed", "1")], |opts| {
        let force: f64 = opts.get("force")?;
        let seed: u64 = opts.get("seed")?;
        // ANCHOR: model
        // Your grains' strength: 63 % of the grains of radius 0.15 cm fail at `force`
        // (Eq. 15, z = 2: P = 1 - exp(-c R^-3 F^4)).
        let strength = Weibull::from_characteristic_force::<D2>(RADIUS, force, 2.0)?;
        let model = WeibullBreakage::<D2>::paper_cgs()
            .with_strength(strength)?
            .with_sieve(SIEVE)?;
        // ANCHOR_END: model
        // ANCHOR: scene
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let pitch = 2.0 * RADIUS * 1.1 + 0.01;
        let columns = (WIDTH / pitch) as usize;
        let bed_top = ROWS as f64 * pitch;
        let piston_start = bed_top + GAP;
        let grains = (0..ROWS * columns).map(|k| {
            let (i, j) = (k % columns, k / columns);
            let centre = DVec2::new(
                -0.5 * WIDTH + (i as f64 + 0.5) * pitch,
                (j as f64 + 0.5) * pitch,
            );
            ParticleSpec::new(centre, RADIUS * (1.0 + rng.random_range(-0.1..0.1)))
        });
        let piston = Plane::new(DVec2::new(0.0, piston_start), -DVec2::Y)?
            .with_velocity(DVec2::new(0.0, -PISTON_SPEED))?;
        // No gravity: the grains' weight (170 dyn) is nothing beside the piston's load, and
        // the lattice would otherwise settle first, with impacts that break grains.
        let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
            .breakage(model)
            .wall(Plane::new(DVec2::ZERO, DVec2::Y)?) // floor
            .wall(Plane::new(DVec2::new(-0.5 * WIDTH, 0.0), DVec2::X)?)
            .wall(Plane::new(DVec2::new(0.5 * WIDTH, 0.0), -DVec2::X)?)
            .wall(piston)
            .particles(grains)
            .seed(seed)
            .build()?;
        let initial_mass: f64 = sim.particles().mass.iter().sum();
        eprintln!(
            "{} grains, {initial_mass:.4} g, Weibull c = {:.3e}, dt = {:.2e} s",
            sim.particles().len(),
            strength.c,
            sim.dt()
        );
        sim.run_for(TRAVEL / PISTON_SPEED)?;
        // ANCHOR_END: scene
        // ANCHOR: events
        let log = sim.breakage().log();
        for f in log.fractures().take(3) {
            let depth = PISTON_SPEED * f.time - GAP;
            eprintln!("piston {depth:.3} cm into the bed: grain {} (R = {:.3} cm) broke at {:.0} dyn into R = {:.3} and {:.3}",
                f.parent.0, f.parent_radius, f.peak_force, f.fragments[0].radius, f.fragments[1].radius);
        }
        let totals = *log.totals();
        for e in log.events() {
            if let BreakageEvent::Fracture(f) = e {
                // Each fracture conserves mass exactly (fragment masses sum to the parent's
                // in floating point) and the area: R_1^2 + R_2^2 = R^2.
                assert_eq!(f.balance.mass, 0.0);
                let area = f.fragments[0].radius.powi(2) + f.fragments[1].radius.powi(2);
                assert!((area / f.parent_radius.powi(2) - 1.0).abs() < 1e-12);
                assert!(f.fragments[0].radius <= 0.75 * f.parent_radius); // Eq. 18's cap
            }
        }
        eprintln!(
            "{} fractures, {} fragments sieved",
            totals.fractures, totals.removals
        );
        assert!(totals.fractures >= 10, "the piston should crush grains");
        // ANCHOR_END: events
        // ANCHOR: distribution
        let mut sizes =
            FragmentDistribution::new(Bins::log(SIEVE, 1.2 * RADIUS, 6)?, SizeMeasure::Radius);
        sizes.sample(&sim.frame());
        let (edges, fractions) = (sizes.bins().edges(), &sizes.rows()[0]);
        for (k, f) in fractions.iter().enumerate() {
            eprintln!(
                "R in [{:.3}, {:.3}) cm: {:5.1} % of the mass",
                edges[k],
                edges[k + 1],
                100.0 * f
            );
        }
        // ANCHOR_END: distribution
        // ANCHOR: book
        // The mass book: what is in the scene plus what the sieve booked is what we started with.
        let in_scene: f64 = sim.particles().mass.iter().sum();
        let sieved = sim.breakage().booked_mass();
        let error = (in_scene + sieved - initial_mass) / initial_mass;
        eprintln!("mass: {initial_mass:.6} g = {in_scene:.6} in the scene + {sieved:.6} sieved (relative error {error:.1e})");
        assert!(error.abs() < 1e-13, "mass book off by {error:e}");
        assert_eq!(totals.mass_change, 0.0);
        // ANCHOR_END: book
        Ok(json!({
            "example": "guide_3_breakage", "weibull_c": strength.c, "fractures": totals.fractures,
            "sieved": totals.removals, "particles": sim.particles().len(),
            "radius_bin_edges": edges, "mass_fractions": fractions,
            "mass_initial": initial_mass, "mass_in_scene": in_scene, "mass_sieved": sieved,
            "mass_relative_error": error, "steps": sim.steps(),
        }))
    })
}
