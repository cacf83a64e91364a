//! Step 2 of `docs/guide.md`: a contact law of your own. A linear spring with a
//! constant-restitution dashpot and capped viscous (Coulomb) friction implements
//! `ContactLaw`, passes the property kit (`grist::testing`, feature `testing`), its
//! restitution is checked against the closed form, a variant with the wrong dashpot sign is
//! caught by the kit, and the law runs the hopper of step 1.
//!
//! ```text
//! cargo run --release --features testing --example guide_2_own_law -- [--cases 64]
//! ```

#[path = "cli.rs"]
mod cli;
#[path = "hopper.rs"]
mod hopper;

use glam::DVec2;
use grist::prelude::*;
use grist::testing::*;
use serde_json::json;

const HELP: &str = "guide_2_own_law: step 2 of docs/guide.md, a contact law of your own

Options:
  --cases N    property-kit cases per check (default 64)
  --help       this text

stderr: progress. stdout: one JSON line with the kit's verdicts on the law and on its
broken variant, the measured restitution of two collisions against the set one, and the
law's hopper discharge rate (g/s).";

// ANCHOR: law
/// A linear spring `F_N = k xi - c v_n` whose dashpot `c = 2 zeta sqrt(k m_eff)` gives the
/// same normal restitution `e` for every pair of masses, with viscous friction
/// `m_eff gamma_t |v_t|` capped at `mu |F_N|` against the slip.
#[derive(Clone, Debug)]
struct LinearRestitution {
    /// Spring stiffness (force / length).
    k: f64,
    /// Damping ratio `zeta`, from the restitution (see `new`).
    zeta: f64,
    /// Tangential damping rate (1 / time) and friction coefficient.
    gamma_t: f64,
    mu: f64,
    /// +1: the dashpot resists the motion. -1: the deliberate bug of the broken variant.
    dashpot_sign: f64,
}

impl LinearRestitution {
    /// The law with restitution `e` in (0, 1]: `zeta = -ln e / sqrt(pi^2 + ln^2 e)`, so
    /// that `e = exp(-zeta pi / sqrt(1 - zeta^2))` (the literal head-on collision).
    fn new(k: f64, e: f64, gamma_t: f64, mu: f64) -> Self {
        let l = e.ln();
        let zeta = -l / (std::f64::consts::PI.powi(2) + l * l).sqrt();
        Self {
            k,
            zeta,
            gamma_t,
            mu,
            dashpot_sign: 1.0,
        }
    }
    /// Dashpot rate `c / m_eff = 2 zeta omega_0` (1 / time) of a contact of mass `m_eff`.
    fn gamma_n(&self, m_eff: f64) -> f64 {
        2.0 * self.zeta * (self.k / m_eff).sqrt()
    }
}

impl<D: Dim> ContactLaw<D> for LinearRestitution {
    type History = ();

    fn force(&self, g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
        let dashpot = self.dashpot_sign * g.m_eff * self.gamma_n(g.m_eff) * g.normal_velocity;
        let normal = self.k * g.overlap - dashpot;
        let s = g.slip.length();
        let tangential = if s > 0.0 {
            g.slip * (-(g.m_eff * self.gamma_t * s).min(self.mu * normal.abs()) / s)
        } else {
            D::Vector::ZERO
        };
        ContactForce { normal, tangential }
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let gamma = self.gamma_n(m_eff);
        ContactTimescale {
            contact_time: grist::contact::closed_form::contact_time_literal(self.k, gamma, m_eff),
            omega0: (self.k / m_eff).sqrt(),
        }
    }
    fn stored_energy(&self, g: &ContactGeometry<D>, _h: &()) -> f64 {
        0.5 * self.k * g.overlap * g.overlap
    }
    fn friction_coefficient(&self) -> Option<f64> {
        Some(self.mu)
    }
    fn damping_rates(&self) -> [f64; 2] {
        // The normal rate depends on m_eff, which this hook does not get; with e = 0.9 it is
        // 0.07 omega_0, far inside the spring's bound. The slip mode: (1 + 1 / I) gamma_t.
        [0.0, (1.0 + 1.0 / D::INERTIA_FACTOR) * self.gamma_t]
    }
}
// ANCHOR_END: law

// ANCHOR: kit
/// Runs the property kit on `law` in 2D and 3D: the instantaneous checks on touching and
/// separated pairs, then whole impacts. Returns the first violation.
fn kit<L: ContactLaw<D2> + ContactLaw<D3>>(law: &L, cases: u32) -> Result<(), String> {
    let touching = (touching_pair::<D2>(Scales::default()), rigid_motion::<D2>());
    deterministic_runner(cases, 1)
        .run(&touching, |(c, m)| {
            check_coulomb_cap(law, &c)?;
            check_action_reaction(law, &c)?;
            check_objectivity(law, &c, &m)?;
            check_dissipation(law, &c)?;
            check_unloading_continuity(law, &c)
        })
        .map_err(|e| format!("2D pairs: {e}"))?;
    deterministic_runner(cases, 2)
        .run(&touching_pair::<D3>(Scales::default()), |c| {
            check_action_reaction(law, &c)?;
            check_dissipation(law, &c)
        })
        .map_err(|e| format!("3D pairs: {e}"))?;
    deterministic_runner(cases, 3)
        .run(&separated_pair::<D2>(Scales::default()), |c| {
            check_zero_force_without_overlap(law, &c)
        })
        .map_err(|e| format!("separated pairs: {e}"))?;
    deterministic_runner(cases / 8 + 1, 4)
        .run(&impact::<D2>(Scales::default()), |i| {
            check_energy_over_contact(law, &i, 1e-6)
        })
        .map_err(|e| format!("impacts: {e}"))
}
// ANCHOR_END: kit

// ANCHOR: restitution
/// Normal restitution of a head-on collision of disks of radii `r1`, `r2` at 10 cm/s:
/// separation speed over approach speed once they part.
fn restitution(law: &LinearRestitution, r1: f64, r2: f64) -> Result<f64, Error> {
    let gap = 1e-3;
    let mut sim = Simulation::<D2, _, _>::builder(law.clone(), VelocityVerlet::new())
        .steps_per_contact(400.0)
        .particle(
            ParticleSpec::new(DVec2::new(-r1 - gap, 0.0), r1).with_velocity(DVec2::new(5.0, 0.0)),
        )
        .particle(
            ParticleSpec::new(DVec2::new(r2 + gap, 0.0), r2).with_velocity(DVec2::new(-5.0, 0.0)),
        )
        .build()?;
    let p = sim.particles();
    let approach = p.vel[0].x - p.vel[1].x;
    let (x0, x1) = (p.pos[0].x, p.pos[1].x);
    // Run until they are farther apart than at the start (well after the contact).
    while sim.particles().pos[1].x - sim.particles().pos[0].x <= x1 - x0 {
        sim.run_steps(100)?;
    }
    let p = sim.particles();
    Ok((p.vel[1].x - p.vel[0].x) / approach)
}
// ANCHOR_END: restitution

fn main() -> std::process::ExitCode {
    cli::main_with(HELP, &[("cases", "64")], |opts| {
        let cases = opts.count("cases", 1)? as u32;
        // ANCHOR: run
        let e = 0.9;
        let law = LinearRestitution::new(8.0e6, e, 3000.0, 0.5);
        kit(&law, cases)?;
        eprintln!("the law passes the kit ({cases} cases per check)");

        // The same restitution for a light pair and a heavy, unequal one.
        let e_light = restitution(&law, 0.05, 0.05)?;
        let e_heavy = restitution(&law, 0.2, 0.1)?;
        eprintln!("restitution: set {e}, measured {e_light:.5} and {e_heavy:.5}");
        for measured in [e_light, e_heavy] {
            assert!(
                (measured - e).abs() < 1e-4,
                "restitution {measured} instead of {e}"
            );
        }

        // The broken variant: the dashpot pushes along the motion, creating energy.
        let broken = LinearRestitution {
            dashpot_sign: -1.0,
            ..law.clone()
        };
        let caught = kit(&broken, cases).expect_err("the kit must reject the wrong dashpot sign");
        let caught = caught.lines().next().unwrap_or_default().to_string();
        eprintln!("the broken variant is caught: {caught}");
        assert!(caught.contains("dissipation") || caught.contains("energy rose"));

        // Step 1's hopper with this law.
        let hopper = hopper::Hopper {
            width: 4.0,
            orifice: 1.0,
            slope_deg: 30.0,
            grains: 160,
            radius: 0.1,
            spread: 0.1,
            seed: 1,
        };
        let mut sim = hopper.build(law)?;
        hopper.fill(&mut sim)?;
        let out = hopper::discharge(&mut sim, 2.0)?;
        let rate = out
            .steady_rate()
            .ok_or("too few grains discharged for a rate")?;
        eprintln!(
            "hopper with the law: {} grains out, steady rate {rate:.3} g/s",
            out.times.len()
        );
        assert!(out.times.len() == hopper.grains && (10.0..100.0).contains(&rate));
        // ANCHOR_END: run
        Ok(json!({
            "example": "guide_2_own_law", "kit_cases": cases, "kit": "passed",
            "broken_variant": caught, "restitution_set": e,
            "restitution_measured": [e_light, e_heavy], "hopper_rate": rate,
            "hopper_discharged": out.times.len(),
        }))
    })
}
