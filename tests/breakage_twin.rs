//! The twin transient (Eq. 19-20): fresh fragments separate, the transient ends, the energy
//! injected by epsilon is bounded; a fragment breaking again before separation.

use glam::DVec2;
use grist::breakage::{TwinTransient, WeibullBreakage, DEFAULT_EPSILON_CGS};
use grist::prelude::*;
use grist::ParticleId;

type Sim = Simulation<D2, PaperLaw, Gear6<D2>, WeibullBreakage<D2>>;

fn single(seed: u64, epsilon: f64) -> Sim {
    let model = WeibullBreakage::paper_cgs()
        .with_twin(TwinTransient::paper_cgs().with_epsilon(epsilon))
        .unwrap();
    Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
        .breakage(model)
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .seed(seed)
        .build()
        .unwrap()
}

fn touching_twins(sim: &Sim) -> usize {
    sim.neighbor_list()
        .pairs()
        .iter()
        .filter(|e| e.state.twin && e.touching)
        .count()
}

fn overlap(sim: &Sim, a: ParticleId, b: ParticleId) -> f64 {
    let p = sim.particles();
    let (i, j) = (p.index(a).unwrap(), p.index(b).unwrap());
    p.radius[i] + p.radius[j] - (p.pos[i] - p.pos[j]).length()
}

/// Both fragments kept, first one at least `min_ratio` of the parent.
fn split_keeping_both(epsilon: f64, min_ratio: f64) -> (Sim, ParticleId, ParticleId) {
    split_from_seed(epsilon, min_ratio, 0)
}

fn split_from_seed(epsilon: f64, min_ratio: f64, first: u64) -> (Sim, ParticleId, ParticleId) {
    (first..first + 200)
        .find_map(|seed| {
            let mut sim = single(seed, epsilon);
            let ev = sim.fracture(ParticleId(0), DVec2::Y, 0.0).unwrap();
            let (a, b) = (ev.fragments[0].id?, ev.fragments[1].id?);
            (ev.fragments[0].radius >= min_ratio * 0.1).then_some((sim, a, b))
        })
        .unwrap()
}

/// Runs until no twin pair touches; returns the steps taken.
fn run_until_separated(sim: &mut Sim, max_steps: u64) -> u64 {
    for s in 1..=max_steps {
        sim.step().unwrap();
        if touching_twins(sim) == 0 {
            return s;
        }
    }
    panic!("twins did not separate within {max_steps} steps");
}

#[test]
fn fresh_twins_separate_and_injected_energy_is_bounded() {
    let eps = DEFAULT_EPSILON_CGS;
    let (mut sim, a, b) = split_keeping_both(eps, 0.3);
    let xi0 = overlap(&sim, a, b);
    assert!(xi0 > 0.0);
    sim.step().unwrap();
    assert_eq!(touching_twins(&sim), 1);
    let steps = run_until_separated(&mut sim, 2_000_000);
    let t_sep = steps as f64 * sim.dt();
    sim.run_steps(10).unwrap();
    // After separation the pair interacts normally: no twin state left anywhere.
    assert!(sim.neighbor_list().pairs().iter().all(|e| !e.state.twin));
    assert!(overlap(&sim, a, b) < 0.0);
    // Starting from rest with no other force, only epsilon did work: E = epsilon * xi0.
    let e_inj = sim.particles().kinetic_energy();
    let ratio = e_inj / (eps * xi0);
    let m_parent = 2.5 * std::f64::consts::PI * 0.01;
    let ke_scale = 0.5 * m_parent * 10.0 * 10.0; // a 0.1 cm grain at 10 cm/s
    eprintln!(
        "epsilon {eps} dyn, xi0 {xi0:.4} cm: injected {e_inj:.3e} erg = {ratio:.4} eps xi0 = {:.2e} of KE scale {ke_scale:.3} erg; separation after {t_sep:.4} s ({steps} steps)",
        e_inj / ke_scale
    );
    assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
    assert!(e_inj / ke_scale < 5e-3);
    // Momentum stays zero (the transient acts between the twins only).
    assert!(sim.particles().momentum().length() < 1e-12 * (2.0 * e_inj * m_parent).sqrt());
}

#[test]
fn without_epsilon_resting_twins_stay_put() {
    // Control for the energy test: with epsilon = 0 nothing does work on resting twins (the
    // Eq. 19 branch for approach is unit-tested in `breakage::twin`).
    let (mut sim, a, b) = split_keeping_both(0.0, 0.3);
    sim.step().unwrap();
    let e0 = sim.particles().kinetic_energy();
    assert_eq!(e0, 0.0);
    // With epsilon = 0 and no approach nothing pushes them apart.
    sim.run_steps(100).unwrap();
    assert_eq!(touching_twins(&sim), 1);
    assert!(sim.particles().kinetic_energy() < 1e-20);
    let _ = (a, b);
}

#[test]
fn fragment_breaks_again_before_separation() {
    let eps = DEFAULT_EPSILON_CGS;
    // The first seed whose re-break keeps both kids.
    for first in 0..50 {
        if rebreak_case(eps, first) {
            return;
        }
    }
    panic!("no seed kept both kids");
}

/// Returns `false` (test not applicable) when a kid fell under the sieve.
fn rebreak_case(eps: f64, first: u64) -> bool {
    let (mut sim, a, b) = split_from_seed(eps, 0.5, first * 1000);
    let m0 = sim.particles().free_mass() + sim.breakage().booked_mass();
    let mut overlaps = overlap(&sim, a, b);
    sim.run_steps(2000).unwrap();
    assert_eq!(touching_twins(&sim), 1, "still overlapping at the re-break");
    let ke_before = sim.particles().kinetic_energy();
    // Break the larger twin across the twin axis.
    let (big, other) = {
        let p = sim.particles();
        let (ia, ib) = (p.index(a).unwrap(), p.index(b).unwrap());
        if p.radius[ia] >= p.radius[ib] {
            (a, b)
        } else {
            (b, a)
        }
    };
    let axis = {
        let p = sim.particles();
        (p.pos[p.index(big).unwrap()] - p.pos[p.index(other).unwrap()]).normalize()
    };
    let ev = sim.fracture(big, axis, 0.0).unwrap();
    assert_eq!(ev.unseparated_twins, 1);
    let kids: Vec<ParticleId> = ev.fragments.iter().filter_map(|f| f.id).collect();
    if kids.len() < 2 {
        return false;
    }
    // Overlaps of all new twin pairs at their birth bound epsilon's work.
    for k in &kids {
        overlaps += overlap(&sim, *k, other).max(0.0);
    }
    if let [k1, k2] = kids[..] {
        overlaps += overlap(&sim, k1, k2).max(0.0);
    }
    sim.step().unwrap();
    let twins_now = touching_twins(&sim);
    assert!(twins_now >= 1, "the kids inherited the twin relation");
    run_until_separated(&mut sim, 4_000_000);
    sim.run_steps(10).unwrap();
    // Mass is conserved and no state is left behind.
    let m1 = sim.particles().free_mass() + sim.breakage().booked_mass();
    assert!((m1 - m0).abs() < 1e-15 * m0);
    assert!(sim.neighbor_list().pairs().iter().all(|e| !e.state.twin));
    // All pairs apart, injected energy bounded by epsilon times the summed birth overlaps.
    let e_inj = sim.particles().kinetic_energy() - ke_before;
    eprintln!(
        "re-break: {} kids, injected {e_inj:.3e} erg <= eps * sum xi0 = {:.3e} erg",
        kids.len(),
        eps * overlaps
    );
    assert!(
        e_inj <= 1.01 * eps * overlaps,
        "{e_inj} vs {}",
        eps * overlaps
    );
    let p = sim.particles();
    for i in 0..p.len() {
        for j in (i + 1)..p.len() {
            let gap = (p.pos[i] - p.pos[j]).length() - p.radius[i] - p.radius[j];
            assert!(gap > 0.0, "{i} {j} still overlap");
        }
    }
    true
}

/// Fraction of touching pairs that are unseparated twins, sampled every 1000 steps, and the
/// largest twin overlap relative to the smaller radius, in a box where raw grains fall, break
/// and are fed back (sieve 0.04 cm, strength: 63 % failure of a 0.1 cm grain at 30000 dyn).
fn twin_persistence(compression: grist::breakage::TwinCompression) -> (f64, f64, u64) {
    use grist::breakage::{FeedRecipe, FeedRegion, Weibull};
    let (w, h, r) = (2.0, 3.0, 0.1);
    let region = FeedRegion::Box {
        lo: DVec2::new(r, h - 4.0 * r),
        hi: DVec2::new(w - r, h - r),
    };
    let strength = Weibull::from_characteristic_force::<D2>(0.1, 30000.0, 2.0).unwrap();
    let model = WeibullBreakage::paper_cgs()
        .with_strength(strength)
        .unwrap()
        .with_twin(TwinTransient::paper_cgs().with_compression(compression))
        .unwrap()
        .with_milling(0.04, FeedRecipe::new(r, region))
        .unwrap();
    let grains = (0..24).map(|k| {
        let x = r + 0.15 + 0.3 * (k % 6) as f64;
        let y = 1.2 + 0.3 * (k / 6) as f64;
        ParticleSpec::new(DVec2::new(x, y), r)
    });
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
        .breakage(model)
        .gravity(DVec2::new(0.0, -981.0))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::new(0.0, h), -DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::ZERO, DVec2::X).unwrap())
        .wall(Plane::new(DVec2::new(w, 0.0), -DVec2::X).unwrap())
        .particles(grains)
        .seed(42)
        .build()
        .unwrap();
    let (mut twins, mut touching, mut worst) = (0usize, 0usize, 0.0f64);
    for s in 0..300_000 {
        sim.step().unwrap();
        if s % 1000 == 0 {
            let p = sim.particles();
            for e in sim.neighbor_list().pairs().iter().filter(|e| e.touching) {
                touching += 1;
                if e.state.twin {
                    twins += 1;
                    let (i, j) = (e.i as usize, e.j as usize);
                    let ov = p.radius[i] + p.radius[j] - (p.pos[i] - p.pos[j]).length();
                    worst = worst.max(ov / p.radius[i].min(p.radius[j]));
                }
            }
        }
    }
    let fractures = sim.breakage().log().totals().fractures;
    (twins as f64 / touching as f64, worst, fractures)
}

#[test]
fn under_gravity_the_ratchet_ends_the_transient_sooner() {
    use grist::breakage::TwinCompression;
    let (f_lit, w_lit, n_lit) = twin_persistence(TwinCompression::LastStep);
    let (f_rat, w_rat, n_rat) = twin_persistence(TwinCompression::SinceWidest);
    eprintln!(
        "twin share of touching pairs: Eq. 20 literal {f_lit:.3} (max overlap {w_lit:.2} r_min, {n_lit} fractures), ratchet {f_rat:.3} (max {w_rat:.2} r_min, {n_rat} fractures)"
    );
    assert!(n_lit > 50 && n_rat > 50);
    assert!(f_rat < 0.5 * f_lit, "{f_rat} vs {f_lit}");
}
