//! Statistical tests of the breakage model (fixed seeds, stated levels).
//!
//! Levels: binomial checks use +-4.5 standard deviations (two-sided p = 7e-6 each under the
//! null); Kolmogorov-Smirnov tests reject at alpha = 0.01; the fitted Weibull slope must lie
//! within 3 standard errors (p = 0.003).

use grist::breakage::compression::CompressionTest;
use grist::breakage::stats::{ks_p_value, ks_statistic, ks_two_sample};
use grist::breakage::{
    BreakageEvent, DecisionRule, Fragmenter, RosinRammler, Weibull, WeibullBreakage,
};
use grist::prelude::*;
use rand::{Rng, SeedableRng};

/// Number of grains broken out of `trials` when each grain's single contact force rises
/// linearly from 0 to `f_max` in `steps` equal steps (the model's decision function).
fn broken_fraction(
    w: &Weibull,
    r: f64,
    f_max: f64,
    steps: usize,
    trials: usize,
    seed: u64,
) -> usize {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut broken = 0;
    for _ in 0..trials {
        let mut peak = 0.0;
        for k in 1..=steps {
            let f = f_max * k as f64 / steps as f64;
            if w.breaks_on_rise::<D2, _>(r, peak, f, &mut rng) {
                broken += 1;
                break;
            }
            peak = f;
        }
    }
    broken
}

#[test]
fn fraction_broken_matches_p_for_any_step_count() {
    let w = Weibull::paper_cgs();
    let r = 0.1;
    let n = 20_000;
    for (k, f) in [2500.0, 5000.0, 6500.0].into_iter().enumerate() {
        let p = w.probability::<D2>(r, f);
        let sd = (n as f64 * p * (1.0 - p)).sqrt();
        for (s, steps) in [1usize, 7, 200].into_iter().enumerate() {
            let got = broken_fraction(&w, r, f, steps, n, 100 + 10 * k as u64 + s as u64);
            let z = (got as f64 - n as f64 * p) / sd;
            assert!(
                z.abs() < 4.5,
                "F = {f}, {steps} steps: {got} of {n}, P = {p}, z = {z}"
            );
        }
    }
    // Power: drawing P(F) afresh at every step (the dt-dependent scheme) is rejected.
    let mut rng = rand_pcg::Pcg64::seed_from_u64(9);
    let (f, steps) = (2500.0, 50);
    let p = w.probability::<D2>(r, f);
    let mut naive = 0;
    for _ in 0..n {
        if (1..=steps)
            .any(|k| rng.random::<f64>() < w.probability::<D2>(r, f * k as f64 / steps as f64))
        {
            naive += 1;
        }
    }
    let z = (naive as f64 - n as f64 * p) / (n as f64 * p * (1.0 - p)).sqrt();
    assert!(
        z > 4.5,
        "the naive scheme should break far more often: z = {z}"
    );
}

#[test]
fn fragment_ratio_follows_eq18_ks() {
    let rr = RosinRammler::paper();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(2024);
    let n = 20_000;
    let mut xs: Vec<f64> = (0..n).map(|_| rr.sample_ratio(&mut rng)).collect();
    let eq18 = |x: f64| ((1.0 - (-x).exp()) / (1.0 - (-0.75f64).exp())).clamp(0.0, 1.0);
    let d = ks_statistic(&mut xs, eq18);
    let p = ks_p_value(d, n as f64);
    eprintln!("KS sampler: D = {d:.5}, p = {p:.3} (n = {n})");
    assert!(p > 0.01, "D = {d}, p = {p}");
    // Power: the untruncated law (cap 1) is rejected by the same test.
    let d_wrong = ks_statistic(&mut xs, |x| {
        ((1.0 - (-x).exp()) / (1.0 - (-1.0f64).exp())).clamp(0.0, 1.0)
    });
    assert!(ks_p_value(d_wrong, n as f64) < 0.01);
}

/// The crushing test's fit: Weibull slope 4 (z = 2 in 2D) within 3 standard errors, the
/// constant per stress source within 3 relative standard errors `1 / sqrt(n)` (slope fixed),
/// and the mass conserved to rounding.
fn assert_slope_4_and_constant_c(
    t: &CompressionTest,
    r: &grist::breakage::compression::CompressionResult,
) {
    let fit = r.fit.unwrap();
    assert!(
        (fit.slope_mle - 4.0).abs() < 3.0 * fit.slope_mle_se,
        "{:?}: {fit:?}",
        t.rule
    );
    let rel = 1.0 / (t.n as f64).sqrt();
    assert!(
        (r.fitted_c / r.strength.c - 1.0).abs() < 3.0 * rel,
        "{:?}: c per source {} vs {}",
        t.rule,
        r.fitted_c,
        r.strength.c
    );
    assert!(r.mass_error.abs() < 1e-13, "{}", r.mass_error);
}

#[test]
fn crushing_test_slope_ratio_and_conservation() {
    let t = CompressionTest::default();
    let r = t.run(|_, _| {}).unwrap();
    assert_eq!(r.forces.len(), t.n, "every disk broke");
    let fit = r.fit.unwrap();
    eprintln!(
        "slope MLE {:.3} +- {:.3}, LSQ {:.3}, c {:.3e} (true {:.3e}), mass error {:e}",
        fit.slope_mle, fit.slope_mle_se, fit.slope_lsq, r.fitted_c, r.strength.c, r.mass_error
    );
    assert_slope_4_and_constant_c(&t, &r);
    assert!(r.momentum_error < 1e-13, "{}", r.momentum_error);
    // z = 1.5: slope 3.
    let t15 = CompressionTest {
        z: 1.5,
        n: 600,
        seed: 5,
        ..CompressionTest::default()
    };
    let r15 = t15.run(|_, _| {}).unwrap();
    let f15 = r15.fit.unwrap();
    assert!(
        (f15.slope_mle - 3.0).abs() < 3.0 * f15.slope_mle_se,
        "{f15:?}"
    );
}

#[test]
fn fragment_ratios_in_the_simulation_follow_eq18() {
    // Through the simulation's fracture path: the first fragment of every fracture.
    // 3000 scripted breaks of separate grains (the step's decision calls the same function).
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
        .breakage(WeibullBreakage::paper_cgs())
        .particles((0..3000).map(|k| ParticleSpec::new(glam::DVec2::new(0.5 * k as f64, 0.0), 0.1)))
        .seed(77)
        .build()
        .unwrap();
    let mut xs = Vec::new();
    for k in 0..3000u32 {
        let ev = sim
            .fracture(grist::ParticleId(k), glam::DVec2::Y, 0.0)
            .unwrap();
        xs.push(ev.fragments[0].radius / ev.parent_radius);
    }
    let n = xs.len() as f64;
    let d = ks_statistic(&mut xs, |x| RosinRammler::paper().cdf(x));
    let p = ks_p_value(d, n);
    eprintln!("KS simulation: D = {d:.5}, p = {p:.3} (n = {n})");
    assert!(p > 0.01, "D = {d}, p = {p}");
    assert!(sim.breakage().log().events().iter().all(|e| match e {
        BreakageEvent::Fracture(f) => f.balance.mass == 0.0,
        _ => true,
    }));
}

/// Two-sample KS p-value of the breaking forces at `base`'s time step against half of it
/// (and another seed).
fn dt_halving_p_value(base: CompressionTest) -> f64 {
    let fine = CompressionTest {
        steps_per_contact: 2.0 * base.steps_per_contact,
        seed: base.seed + 1,
        ..base
    };
    let a = base.run(|_, _| {}).unwrap();
    let b = fine.run(|_, _| {}).unwrap();
    assert!((b.dt / a.dt - 0.5).abs() < 1e-9);
    let (mut fa, mut fb) = (a.forces.clone(), b.forces.clone());
    let d = ks_two_sample(&mut fa, &mut fb);
    let n_eff = (fa.len() * fb.len()) as f64 / (fa.len() + fb.len()) as f64;
    let p = ks_p_value(d, n_eff);
    eprintln!(
        "{:?}, dt vs dt/2: two-sample KS D = {d:.4}, p = {p:.3}",
        base.rule
    );
    p
}

#[test]
fn halving_dt_leaves_breaking_forces_unchanged() {
    let p = dt_halving_p_value(CompressionTest {
        n: 1000,
        seed: 1,
        ..CompressionTest::default()
    });
    assert!(p > 0.01, "dt vs dt/2: p = {p}");
}

/// Reading (a) of the fracture rule (`DecisionRule::PerParticleMax`): a disk between two
/// plates draws once at the larger of its two (equal) contact forces, so its breaking forces
/// follow `P(R, F)` itself: constant `c`, not the `2 c` of two independent contact sites. A
/// model that drew at both contacts would be off by a factor 2 (30 standard errors here).
#[test]
fn per_particle_rule_draws_once_at_the_largest_force() {
    let t = CompressionTest {
        rule: DecisionRule::PerParticleMax,
        seed: 11,
        ..CompressionTest::default()
    };
    let r = t.run(|_, _| {}).unwrap();
    assert_eq!(r.forces.len(), t.n, "every disk broke");
    assert_slope_4_and_constant_c(&t, &r);
    // Median breaking forces: one source breaks at 2^(1/4) = 1.19 times the force of two.
    let median = |mut f: Vec<f64>| {
        f.sort_by(f64::total_cmp);
        f[f.len() / 2]
    };
    let two = CompressionTest {
        seed: 12,
        ..CompressionTest::default()
    }
    .run(|_, _| {})
    .unwrap();
    let ratio = median(r.forces.clone()) / median(two.forces);
    assert!(
        (ratio - 2f64.powf(0.25)).abs() < 0.04,
        "median ratio {ratio}"
    );
}

#[test]
fn per_particle_rule_is_independent_of_dt() {
    let p = dt_halving_p_value(CompressionTest {
        n: 1000,
        rule: DecisionRule::PerParticleMax,
        seed: 21,
        ..CompressionTest::default()
    });
    assert!(p > 0.01, "dt vs dt/2 under reading (a): p = {p}");
}
