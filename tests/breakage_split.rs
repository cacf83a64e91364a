//! Splitting: exact mass and momentum conservation, fragments inside the parent, twin
//! bookkeeping, the sieve, and the time step chosen for the sieve radius.

use glam::DVec2;
use grist::breakage::WeibullBreakage;
use grist::prelude::*;
use grist::ParticleId;

fn sim_with(
    specs: Vec<ParticleSpec<D2>>,
    seed: u64,
) -> Simulation<D2, PaperLaw, Gear6<D2>, WeibullBreakage<D2>> {
    Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
        .breakage(WeibullBreakage::paper_cgs())
        .particles(specs)
        .seed(seed)
        .build()
        .unwrap()
}

#[test]
fn split_conserves_mass_and_momentum_exactly_and_stays_inside() {
    for seed in 0..200 {
        let v = DVec2::new(3.0, -7.5);
        let spec = ParticleSpec::new(DVec2::new(0.3, -0.2), 0.1)
            .with_velocity(v)
            .with_spin(40.0);
        let mut sim = sim_with(vec![spec], seed);
        let m = sim.particles().mass[0];
        let p0 = sim.particles().momentum();
        let n = DVec2::new(1.0, 2.0).normalize();
        let ev = sim.fracture(ParticleId(0), n, 123.0).unwrap();
        assert_eq!(ev.balance.mass, 0.0, "seed {seed}");
        let [a, b] = ev.fragments;
        // Exact: the two masses sum to the parent's mass in floating point.
        assert_eq!(a.mass + b.mass, m, "seed {seed}");
        // Area conservation.
        assert!((a.radius.powi(2) + b.radius.powi(2) - 0.01).abs() < 1e-16);
        assert!(a.radius / 0.1 <= 0.75 + 1e-15);
        for f in [a, b] {
            // Inside the parent (touching its rim).
            let reach = (f.position - spec.position).length() + f.radius;
            assert!(reach <= 0.1 * (1.0 + 1e-12), "seed {seed}: {reach}");
            // Across the loading direction.
            assert!((f.position - spec.position).dot(n).abs() < 1e-15);
        }
        let live = sim.particles().len();
        let kept: Vec<_> = ev.fragments.iter().filter_map(|f| f.id).collect();
        assert_eq!(live, kept.len());
        let scene_mass = sim.particles().free_mass() + sim.breakage().booked_mass();
        assert!((scene_mass - m).abs() <= 1e-16 * m, "seed {seed}");
        let p1 = sim.particles().momentum() + v * (m - sim.particles().free_mass());
        assert!((p1 - p0).length() <= 1e-15 * p0.length(), "seed {seed}");
        assert!(ev.balance.momentum.length() <= 1e-15 * p0.length());
        // Translation energy kept, rotation energy reduced by the documented factor.
        let (x1, x2) = (a.radius / 0.1, b.radius / 0.1);
        let factor = x1.powi(4) + x2.powi(4);
        let e_rot = 0.25 * m * 0.01 * 1600.0;
        assert!((ev.balance.kinetic_energy + e_rot * (1.0 - factor)).abs() < 1e-12 * e_rot);
        // Fragments keep the parent's velocity and spin.
        for id in kept {
            let i = sim.particles().index(id).unwrap();
            assert_eq!(sim.particles().vel[i], v);
            assert_eq!(sim.particles().spin[i], 40.0);
        }
    }
}

#[test]
fn sieve_books_small_fragments_and_sets_the_time_step() {
    let mut sim = sim_with(vec![ParticleSpec::new(DVec2::ZERO, 0.1)], 1);
    // The time step is that of two sieve-sized (0.02 cm) fragments in contact.
    let m_sieve = 2.5 * std::f64::consts::PI * 0.02f64.powi(2);
    let tc = grist::contact::closed_form::contact_time_literal(8e6, 800.0, 0.5 * m_sieve);
    assert!(
        (sim.dt() - tc / 50.0).abs() < 1e-9 * sim.dt(),
        "{}",
        sim.dt()
    );
    let mut booked = 0;
    let mut id = ParticleId(0);
    // Break the largest fragment repeatedly: small ones fall under the sieve.
    for _ in 0..40 {
        let ev = sim.fracture(id, DVec2::Y, 0.0).unwrap();
        for f in ev.fragments {
            if f.id.is_none() {
                assert!(f.radius < 0.02);
                booked += 1;
            } else {
                assert!(f.radius >= 0.02);
            }
        }
        let big = ev
            .fragments
            .iter()
            .filter(|f| f.id.is_some())
            .max_by(|a, b| a.radius.total_cmp(&b.radius));
        match big {
            Some(f) => id = f.id.unwrap(),
            None => break,
        }
    }
    assert!(booked > 0);
    let m0 = 2.5 * std::f64::consts::PI * 0.01;
    let total = sim.particles().free_mass() + sim.breakage().booked_mass();
    assert!((total - m0).abs() < 1e-15 * m0);
    assert_eq!(sim.breakage().log().totals().removals, booked);
}

#[test]
fn fresh_fragments_are_twins_and_rebreak_inherits_the_relation() {
    // The first seed whose first split keeps both fragments and whose re-split of the
    // first fragment keeps at least one.
    let (mut sim, a, b) = (0..100)
        .find_map(|seed| {
            let mut sim = sim_with(vec![ParticleSpec::new(DVec2::ZERO, 0.1)], seed);
            let ev = sim.fracture(ParticleId(0), DVec2::Y, 0.0).unwrap();
            let (a, b) = (ev.fragments[0].id?, ev.fragments[1].id?);
            (ev.fragments[0].radius > 0.05).then_some((sim, a, b))
        })
        .unwrap();
    sim.step().unwrap();
    let twin_pairs = |sim: &Simulation<D2, PaperLaw, Gear6<D2>, WeibullBreakage<D2>>| {
        let nl = sim.neighbor_list();
        nl.pairs()
            .iter()
            .filter(|e| e.state.twin && e.touching)
            .map(|e| nl.ids_of(e).unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(twin_pairs(&sim), vec![(a.min(b), a.max(b))]);
    // Break `a` before the twins separated: its fragments are twins of each other and of `b`.
    let ev2 = sim.fracture(a, DVec2::X, 0.0).unwrap();
    sim.step().unwrap();
    let kids: Vec<ParticleId> = ev2.fragments.iter().filter_map(|f| f.id).collect();
    let twins = twin_pairs(&sim);
    for k in &kids {
        let with_b = (*k.min(&b), *k.max(&b));
        // Every kid that overlaps b is a twin of b (no normal-law explosion).
        let (ik, ib) = (
            sim.particles().index(*k).unwrap(),
            sim.particles().index(b).unwrap(),
        );
        let p = sim.particles();
        let overlap = p.radius[ik] + p.radius[ib] - (p.pos[ik] - p.pos[ib]).length();
        if overlap > 0.0 {
            assert!(twins.contains(&with_b), "{twins:?} lacks {with_b:?}");
        }
    }
    if let [k1, k2] = kids[..] {
        assert!(twins.contains(&(k1.min(k2), k1.max(k2))));
    }
    // The scene keeps running without an interpenetration error and conserves mass.
    sim.run_steps(200).unwrap();
    let m0 = 2.5 * std::f64::consts::PI * 0.01;
    let total = sim.particles().free_mass() + sim.breakage().booked_mass();
    assert!((total - m0).abs() < 1e-15 * m0);
}

#[test]
fn driven_and_unbreakable_particles_never_break() {
    // A particle squeezed between a driven particle and a plate, with a strength that breaks
    // anything breakable at once; the control run (breakable) must break it.
    for unbreakable in [true, false] {
        let weak = grist::breakage::Weibull::new(1e30, 2.0).unwrap();
        let model = WeibullBreakage::paper_cgs().with_strength(weak).unwrap();
        let r = 0.1;
        let mut grain = ParticleSpec::new(DVec2::new(0.0, 0.0), r);
        if unbreakable {
            grain = grain.unbreakable();
        }
        let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
            .breakage(model)
            .particle(grain)
            .particle(ParticleSpec::new(DVec2::new(0.0, 2.0 * r - 1e-4), r).driven())
            .wall(Plane::new(DVec2::new(0.0, -r + 1e-4), DVec2::Y).unwrap())
            .allow_initial_overlap(true)
            .build()
            .unwrap();
        sim.run_steps(20).unwrap();
        let fractures = sim.breakage().log().totals().fractures;
        if unbreakable {
            assert_eq!(fractures, 0);
            assert_eq!(sim.particles().len(), 2);
        } else {
            assert!(fractures >= 1);
            // The driven particle is still there and unbroken.
            assert!(sim.particles().index(ParticleId(1)).is_some());
        }
    }
}

#[test]
fn split_in_3d_conserves_volume_mass_and_momentum() {
    use glam::DVec3;
    for seed in 0..100 {
        let v = DVec3::new(1.0, -2.0, 0.5);
        let spec = ParticleSpec::new(DVec3::new(0.1, 0.2, 0.3), 0.1).with_velocity(v);
        let mut sim = Simulation::<D3, _, _>::builder(PaperLaw::default(), Gear6::new())
            .breakage(WeibullBreakage::<D3>::paper_cgs())
            .particle(spec)
            .seed(seed)
            .build()
            .unwrap();
        let m = sim.particles().mass[0];
        let n = DVec3::new(0.3, -1.0, 2.0).normalize();
        let ev = sim.fracture(ParticleId(0), n, 0.0).unwrap();
        let [a, b] = ev.fragments;
        assert_eq!(a.mass + b.mass, m);
        assert!((a.radius.powi(3) + b.radius.powi(3) - 1e-3).abs() < 1e-17);
        assert!(ev.balance.momentum.length() <= 1e-15 * (v * m).length());
        for f in [a, b] {
            let d = f.position - spec.position;
            assert!(d.length() + f.radius <= 0.1 * (1.0 + 1e-12));
            assert!(d.dot(n).abs() < 1e-15, "across the loading direction");
        }
        // Mass fraction in 3D is x^3.
        let big = if a.radius >= b.radius { a } else { b };
        assert!((big.mass / m - (big.radius / 0.1).powi(3)).abs() < 1e-14);
    }
}

#[test]
fn released_elastic_energy_matches_the_plate_contacts() {
    // A grain squeezed between two plates with overlap xi each; split across the load.
    let (r, xi, y) = (0.1, 1e-3, 8e6);
    for seed in 0..50 {
        let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
            .breakage(WeibullBreakage::paper_cgs())
            .particle(ParticleSpec::new(DVec2::ZERO, r))
            .wall(Plane::new(DVec2::new(0.0, -r + xi), DVec2::Y).unwrap())
            .wall(Plane::new(DVec2::new(0.0, r - xi), -DVec2::Y).unwrap())
            .allow_initial_overlap(true)
            .seed(seed)
            .build()
            .unwrap();
        let ev = sim.fracture(ParticleId(0), DVec2::Y, 0.0).unwrap();
        let before = 2.0 * 0.5 * y * xi * xi;
        let after: f64 = ev
            .fragments
            .iter()
            .map(|f| {
                let ov = (f.radius - (r - xi)).max(0.0);
                2.0 * 0.5 * y * ov * ov
            })
            .sum();
        let got = ev.balance.released_elastic_energy;
        assert!(
            (got - (before - after)).abs() < 1e-9 * before,
            "seed {seed}: {got} vs {}",
            before - after
        );
        assert!(got > 0.0);
    }
}
