//! The Chung & Ooi (2011) benchmark suite of particle impacts ("Benchmark tests for verifying
//! discrete element modelling codes at particle impact level", Granular Matter 13, 643-656),
//! tests 1-8, for `Hertz`, `HertzMindlin` and `CundallStrack` (3D, and 2D disks for
//! `CundallStrack`), SI units. Materials: `examples/chung_ooi/suite.rs`.
//!
//! Comparisons:
//! - with closed forms where they exist: Hertz contact time and peak overlap (tests 1-2), the
//!   restitution of the clamped linear dashpot (test 3), the rigid-body gross-sliding impulse
//!   `mu (1 + e_n) m v_n` (tests 4-8 where the contact slides throughout);
//! - otherwise with a converged reference of the same continuous law
//!   (`examples/chung_ooi/reference.rs`: the contact reduced to overlap and slip, 100 000 steps
//!   per contact, the Coulomb limit as a projection; its error, from the run at 200 000
//!   steps, is below 4e-6 of the impact speed), which in the sticking regime is the
//!   tangential-compliance (Mindlin, Maw-Barber-Fawcett) solution computed numerically.
//!
//! Each case is run at 25, 50 and 100 steps per contact (velocity Verlet and Gear 6, touch at
//! 0.3 of a step). The tolerances are `1.5 C n^-p` with the order `p` and constant `C`
//! measured on this suite (`cargo test --release --all-features --test chung_ooi --
//! --nocapture` prints them) and written below; the fitted order must also stay within 0.3
//! of the measured one. A wrong sign or coefficient (e.g. the rigid-rolling values the old
//! Coulomb reset converged to) is 10 to 1000 times the tolerances.

#[path = "../examples/chung_ooi/reference.rs"]
mod reference;
#[path = "../examples/chung_ooi/shot.rs"]
mod shot;
#[path = "../examples/chung_ooi/suite.rs"]
mod suite;

use grist::prelude::*;
use suite::*;

const STEPS: [f64; 3] = [25.0, 50.0, 100.0];
const REF_STEPS: u32 = 100_000;

/// Least-squares order of `err ~ C n^-p`.
fn order(ns: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|n| n.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.abs().max(1e-300).ln()).collect();
    let k = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

/// Checks `errs[k] <= 1.5 C n_k^-p` and the fitted order within 0.3 of `p`, with `C` and `p`
/// of case `what` from [`BOUNDS`]; prints the measured values (a line of [`BOUNDS`]);
/// failures are collected in `fails`.
fn check(fails: &mut Vec<String>, what: &str, errs: &[f64]) {
    let p = order(&STEPS, errs);
    let pr = (p * 20.0).round() / 20.0;
    let c = STEPS
        .iter()
        .zip(errs)
        .map(|(n, e)| e * n.powf(pr))
        .fold(0.0, f64::max);
    println!(
        "    (\"{what}\", {c:.3e}, {pr:.2}), // {:.2e} / {:.2e} / {:.2e}",
        errs[0], errs[1], errs[2]
    );
    let Some(&(_, bc, bp)) = BOUNDS.iter().find(|b| b.0 == what) else {
        fails.push(format!("{what}: no bound"));
        return;
    };
    for (n, e) in STEPS.iter().zip(errs) {
        let tol = 1.5 * bc * n.powf(-bp);
        if !(e.is_finite() && *e <= tol) {
            fails.push(format!("{what}: error {e:.3e} at {n} steps > {tol:.3e}"));
        }
    }
    if (p - bp).abs() > 0.3 {
        fails.push(format!("{what}: order {p:.2}, measured {bp}"));
    }
}

/// Measured error laws `(case, C, p)`: error `~ C n^-p` at `n` steps per contact (the
/// order fitted over 25 / 50 / 100 rounded to 0.05, `C` the largest `err n^p`; the comment
/// lists the errors at 25 / 50 / 100), from
/// `cargo test --release --all-features --test chung_ooi -- --nocapture --test-threads 1`.
const BOUNDS: &[(&str, f64, f64)] = &[
    ("test 1 glass gear6: t_c", 4.397e-2, 2.35), // 2.16e-5 / 4.47e-6 / 8.33e-7
    ("test 1 glass gear6: xi_max", 3.541e-1, 2.50), // 1.13e-4 / 2.00e-5 / 3.51e-6
    ("test 1 glass verlet: t_c", 5.016e-1, 2.00), // 7.89e-4 / 1.99e-4 / 5.02e-5
    ("test 1 glass verlet: xi_max", 3.306e-1, 1.95), // 6.11e-4 / 1.61e-4 / 4.16e-5
    ("test 1 limestone gear6: t_c", 4.397e-2, 2.35), // 2.16e-5 / 4.47e-6 / 8.33e-7
    ("test 1 limestone gear6: xi_max", 3.541e-1, 2.50), // 1.13e-4 / 2.00e-5 / 3.51e-6
    ("test 1 limestone verlet: t_c", 5.016e-1, 2.00), // 7.89e-4 / 1.99e-4 / 5.02e-5
    ("test 1 limestone verlet: xi_max", 3.306e-1, 1.95), // 6.11e-4 / 1.61e-4 / 4.16e-5
    ("test 2 Al alloy gear6: t_c", 4.397e-2, 2.35), // 2.16e-5 / 4.47e-6 / 8.33e-7
    ("test 2 Al alloy gear6: xi_max", 3.541e-1, 2.50), // 1.13e-4 / 2.00e-5 / 3.51e-6
    ("test 2 Al alloy verlet: t_c", 5.016e-1, 2.00), // 7.89e-4 / 1.99e-4 / 5.02e-5
    ("test 2 Al alloy verlet: xi_max", 3.306e-1, 1.95), // 6.11e-4 / 1.61e-4 / 4.16e-5
    ("test 2 Mg alloy gear6: t_c", 4.397e-2, 2.35), // 2.16e-5 / 4.47e-6 / 8.33e-7
    ("test 2 Mg alloy gear6: xi_max", 3.541e-1, 2.50), // 1.13e-4 / 2.00e-5 / 3.51e-6
    ("test 2 Mg alloy verlet: t_c", 5.016e-1, 2.00), // 7.89e-4 / 1.99e-4 / 5.02e-5
    ("test 2 Mg alloy verlet: xi_max", 3.306e-1, 1.95), // 6.11e-4 / 1.61e-4 / 4.16e-5
    ("test 3 Hertz Al oxide gear6: e_n", 7.568e-1, 2.40), // 2.67e-4 / 6.33e-5 / 9.35e-6
    ("test 3 Hertz Al oxide verlet: e_n", 1.895e0, 2.50), // 4.88e-4 / 1.07e-4 / 1.58e-5
    ("test 3 Hertz glass gear6: e_n", 7.568e-1, 2.40), // 2.67e-4 / 6.33e-5 / 9.35e-6
    ("test 3 Hertz glass verlet: e_n", 1.895e0, 2.50), // 4.88e-4 / 1.07e-4 / 1.58e-5
    ("test 3 Hertz limestone gear6: e_n", 7.568e-1, 2.40), // 2.67e-4 / 6.33e-5 / 9.35e-6
    ("test 3 Hertz limestone verlet: e_n", 1.895e0, 2.50), // 4.88e-4 / 1.07e-4 / 1.58e-5
    ("test 3 linear 2D e_n 0.5 gear6", 2.773e-1, 1.00), // 1.11e-2 / 5.55e-3 / 2.77e-3
    ("test 3 linear 2D e_n 0.5 verlet", 8.458e-2, 0.75), // 6.87e-3 / 4.50e-3 / 2.51e-3
    ("test 3 linear 2D e_n 0.8 gear6", 8.929e-2, 1.00), // 3.57e-3 / 1.79e-3 / 8.93e-4
    ("test 3 linear 2D e_n 0.8 verlet", 1.781e-2, 0.65), // 2.02e-3 / 1.40e-3 / 7.97e-4
    ("test 3 linear 2D e_n 0.98 gear6", 8.081e-3, 1.00), // 3.23e-4 / 1.62e-4 / 8.08e-5
    ("test 3 linear 2D e_n 0.98 verlet", 6.933e-4, 0.45), // 1.28e-4 / 1.19e-4 / 7.10e-5
    ("test 3 linear 3D e_n 0.5 gear6", 2.773e-1, 1.00), // 1.11e-2 / 5.55e-3 / 2.77e-3
    ("test 3 linear 3D e_n 0.5 verlet", 8.458e-2, 0.75), // 6.87e-3 / 4.50e-3 / 2.51e-3
    ("test 3 linear 3D e_n 0.8 gear6", 8.929e-2, 1.00), // 3.57e-3 / 1.79e-3 / 8.93e-4
    ("test 3 linear 3D e_n 0.8 verlet", 1.781e-2, 0.65), // 2.02e-3 / 1.40e-3 / 7.97e-4
    ("test 3 linear 3D e_n 0.98 gear6", 8.081e-3, 1.00), // 3.23e-4 / 1.62e-4 / 8.08e-5
    ("test 3 linear 3D e_n 0.98 verlet", 6.933e-4, 0.45), // 1.28e-4 / 1.19e-4 / 7.10e-5
    ("test 4 CundallStrack 2D gear6", 1.589e-1, 1.00), // 6.36e-3 / 3.17e-3 / 1.57e-3
    ("test 4 CundallStrack 2D verlet", 1.557e-1, 1.00), // 6.17e-3 / 3.11e-3 / 1.56e-3
    ("test 4 CundallStrack 3D gear6", 2.590e-1, 1.00), // 1.00e-2 / 5.13e-3 / 2.59e-3
    ("test 4 CundallStrack 3D verlet", 2.589e-1, 1.00), // 1.01e-2 / 5.14e-3 / 2.59e-3
    ("test 4 Hertz 3D gear6", 9.267e-4, 0.95),   // 3.28e-5 / 2.25e-5 / 8.50e-6
    ("test 4 Hertz 3D verlet", 4.190e-3, 1.30),  // 4.84e-5 / 2.59e-5 / 8.01e-6
    ("test 4 HertzMindlin 3D gear6", 1.864e-1, 0.95), // 8.57e-3 / 4.48e-3 / 2.35e-3
    ("test 4 HertzMindlin 3D verlet", 3.204e-1, 1.05), // 1.09e-2 / 5.06e-3 / 2.54e-3
    ("test 5 CundallStrack 2D gear6", 1.129e-1, 1.00), // 4.46e-3 / 2.26e-3 / 1.12e-3
    ("test 5 CundallStrack 2D verlet", 1.117e-1, 1.00), // 4.38e-3 / 2.23e-3 / 1.12e-3
    ("test 5 CundallStrack 3D gear6", 3.833e-1, 1.00), // 1.52e-2 / 7.67e-3 / 3.76e-3
    ("test 5 CundallStrack 3D verlet", 3.841e-1, 1.00), // 1.53e-2 / 7.68e-3 / 3.76e-3
    ("test 5 Hertz 3D gear6", 3.365e-3, 1.30),   // 4.13e-5 / 2.08e-5 / 6.75e-6
    ("test 5 Hertz 3D verlet", 1.014e-2, 1.55),  // 5.41e-5 / 2.36e-5 / 6.48e-6
    ("test 5 HertzMindlin 3D gear6", 2.317e-1, 0.95), // 1.04e-2 / 5.63e-3 / 2.80e-3
    ("test 5 HertzMindlin 3D verlet", 3.835e-1, 1.05), // 1.31e-2 / 6.24e-3 / 2.97e-3
    ("test 6 CundallStrack 2D gear6", 2.881e-2, 0.90), // 1.59e-3 / 4.86e-4 / 4.50e-4
    ("test 6 CundallStrack 2D verlet", 7.589e-3, 0.60), // 1.08e-3 / 6.01e-4 / 4.79e-4
    ("test 6 CundallStrack 3D gear6", 3.833e-1, 1.00), // 1.52e-2 / 7.67e-3 / 3.76e-3
    ("test 6 CundallStrack 3D verlet", 3.841e-1, 1.00), // 1.53e-2 / 7.68e-3 / 3.76e-3
    ("test 6 Hertz 3D gear6", 2.129e-2, 1.80),   // 4.13e-5 / 1.86e-5 / 3.44e-6
    ("test 6 Hertz 3D verlet", 3.988e-2, 1.90),  // 5.41e-5 / 2.36e-5 / 3.99e-6
    ("test 6 HertzMindlin 3D gear6", 2.317e-1, 0.95), // 1.04e-2 / 5.63e-3 / 2.80e-3
    ("test 6 HertzMindlin 3D verlet", 3.835e-1, 1.05), // 1.31e-2 / 6.24e-3 / 2.97e-3
    ("test 7 CundallStrack 2D gear6", 1.752e-2, 0.95), // 8.02e-4 / 2.38e-4 / 2.21e-4
    ("test 7 CundallStrack 2D verlet", 3.790e-3, 0.60), // 5.49e-4 / 2.95e-4 / 2.35e-4
    ("test 7 CundallStrack 3D gear6", 1.898e-1, 1.00), // 7.56e-3 / 3.80e-3 / 1.85e-3
    ("test 7 CundallStrack 3D verlet", 1.903e-1, 1.00), // 7.61e-3 / 3.80e-3 / 1.84e-3
    ("test 7 Hertz 3D gear6", 1.873e-3, 1.45),   // 1.57e-5 / 6.44e-6 / 2.16e-6
    ("test 7 Hertz 3D verlet", 4.654e-3, 1.60),  // 2.26e-5 / 8.90e-6 / 2.45e-6
    ("test 7 HertzMindlin 3D gear6", 1.149e-1, 0.95), // 5.16e-3 / 2.79e-3 / 1.38e-3
    ("test 7 HertzMindlin 3D verlet", 2.313e-1, 1.10), // 6.50e-3 / 3.10e-3 / 1.46e-3
    ("test 8 CundallStrack 2D gear6", 8.969e-2, 1.00), // 3.55e-3 / 1.79e-3 / 8.84e-4
    ("test 8 CundallStrack 2D verlet", 8.872e-2, 1.00), // 3.49e-3 / 1.77e-3 / 8.78e-4
    ("test 8 CundallStrack 3D gear6", 3.374e-1, 1.00), // 1.35e-2 / 6.75e-3 / 3.27e-3
    ("test 8 CundallStrack 3D verlet", 3.386e-1, 1.00), // 1.35e-2 / 6.76e-3 / 3.27e-3
    ("test 8 Hertz 3D gear6", 9.042e-4, 1.00),   // 3.51e-5 / 1.43e-5 / 9.04e-6
    ("test 8 Hertz 3D verlet", 6.526e-3, 1.45),  // 6.13e-5 / 1.77e-5 / 7.94e-6
    ("test 8 HertzMindlin 3D gear6", 2.043e-1, 0.95), // 9.16e-3 / 4.97e-3 / 2.45e-3
    ("test 8 HertzMindlin 3D verlet", 4.116e-1, 1.10), // 1.15e-2 / 5.51e-3 / 2.60e-3
];

fn no_failures(fails: &[String]) {
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

/// What [`sweep_errors`] compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Measure {
    /// `v_n |Delta e_n|`.
    Normal,
    /// `max(|Delta v_t1|, R_1 |Delta w_1|)`.
    Tangential,
}

/// Steps per contact of the engine reference of pair impacts (velocity Verlet).
const PAIR_REF_STEPS: f64 = 6400.0;

/// The reference of one impact: the reduced continuous law on the plane; for a pair the
/// engine itself at [`PAIR_REF_STEPS`] (the normal turns while the bodies slide past each
/// other by about `v_t t_c`, which the reduced reference ignores: `e_n` 0.9831 against 0.9860
/// at `v_t = v_n`, `R_2 = 2 R_1`).
fn reference_of<D: Dim>(law: &Law, b: &Bodies, ap: &Approach) -> Result2 {
    let r = reference::<D>(law, b, ap, REF_STEPS);
    if b.r2.is_none() {
        return r;
    }
    let mut g = engine::<D>(law, Integ::Verlet, b, ap, r.t_contact, PAIR_REF_STEPS).unwrap();
    g.t_contact = r.t_contact;
    g
}

/// Largest error (normal restitution or rebound velocity and spin of body 1), normalised by
/// the approach speed `v_n + |v_t| + R_1 |w_1|`, over the approaches, at each resolution.
fn sweep_errors<D: Dim>(
    law: &Law,
    integ: Integ,
    b: &Bodies,
    aps: &[Approach],
    what: Measure,
) -> Vec<f64> {
    let refs: Vec<Result2> = aps.iter().map(|ap| reference_of::<D>(law, b, ap)).collect();
    STEPS
        .iter()
        .map(|&n| {
            aps.iter()
                .zip(&refs)
                .map(|(ap, r)| {
                    let g = engine::<D>(law, integ, b, ap, r.t_contact, n)
                        .unwrap_or_else(|e| panic!("{law:?} {integ:?} {ap:?} at {n}: {e}"));
                    let scale = ap.vn + ap.vt.abs() + b.r1 * ap.spin.0.abs();
                    let err = match what {
                        Measure::Normal => ap.vn * (g.e_n - r.e_n).abs(),
                        Measure::Tangential => {
                            (g.vt1 - r.vt1).abs().max(b.r1 * (g.spin - r.spin).abs())
                        }
                    };
                    err / scale
                })
                .fold(0.0, f64::max)
        })
        .collect()
}

fn al_oxide_wall() -> Bodies {
    Bodies {
        r1: 0.0025,
        r2: None,
        density: AL_OXIDE.density,
    }
}

/// Test 4's `HertzMindlin`: clamped, no tangential damping, `e_n = 0.98` at 3.9 m/s head-on.
fn mindlin_test4(mat: &Material, b: &Bodies) -> Law {
    let a = damping_for::<D3>(mat, b, 0.98, 3.9);
    Law::HertzMindlin(hertz_mindlin(mat, b.r2.is_none(), a, 0.092, b.r1, 3.9))
}

fn angles(list: &[f64]) -> Vec<Approach> {
    list.iter().map(|&d| Approach::angle(3.9, d)).collect()
}

// ------------------------------------------------------------------ tests 1-2: elastic Hertz

/// Relative errors of the contact time and peak overlap against Hertz's closed forms.
fn hertz_elastic_errors(mat: &Material, b: &Bodies, v: f64, integ: Integ) -> (Vec<f64>, Vec<f64>) {
    let wall = b.r2.is_none();
    let h = hertz(mat, wall, 0.0, 0.0, 0.0, b.r1, v);
    let (m, r) = (b.m_eff::<D3>(), b.r_eff());
    let (tc, xi) = (h.contact_time(m, r, v), h.max_overlap(m, r, v));
    let ap = Approach {
        vn: v,
        vt: 0.0,
        spin: (0.0, 0.0),
    };
    let law = Law::Hertz(h);
    let mut et = Vec::new();
    let mut ex = Vec::new();
    for n in STEPS {
        let g = engine::<D3>(&law, integ, b, &ap, tc, n).unwrap();
        assert!(
            (g.e_n - 1.0).abs() < 1e-3,
            "{} elastic e_n {}",
            mat.name,
            g.e_n
        );
        et.push((g.t_contact / tc - 1.0).abs());
        ex.push((g.max_overlap / xi - 1.0).abs());
    }
    (et, ex)
}

/// Tests 1 and 2: elastic normal impacts of two identical spheres (glass, limestone; R = 10 mm,
/// 10 m/s each, i.e. 20 m/s relative) and of a sphere on a rigid plane (Al and Mg alloy;
/// R = 0.1 m, 0.2 m/s). The peak overlap is the largest sample (an O(h^2) underestimate).
#[test]
fn tests_1_2_elastic_normal_impacts_match_hertz() {
    let mut fails = Vec::new();
    for integ in [Integ::Verlet, Integ::Gear6] {
        for mat in [GLASS, LIMESTONE] {
            let b = Bodies {
                r1: 0.010,
                r2: Some(0.010),
                density: mat.density,
            };
            let (et, ex) = hertz_elastic_errors(&mat, &b, 20.0, integ);
            check(
                &mut fails,
                &format!("test 1 {} {}: t_c", mat.name, integ.name()),
                &et,
            );
            check(
                &mut fails,
                &format!("test 1 {} {}: xi_max", mat.name, integ.name()),
                &ex,
            );
        }
        for mat in [AL_ALLOY_T2, MG_ALLOY] {
            let b = Bodies {
                r1: 0.10,
                r2: None,
                density: mat.density,
            };
            let (et, ex) = hertz_elastic_errors(&mat, &b, 0.2, integ);
            check(
                &mut fails,
                &format!("test 2 {} {}: t_c", mat.name, integ.name()),
                &et,
            );
            check(
                &mut fails,
                &format!("test 2 {} {}: xi_max", mat.name, integ.name()),
                &ex,
            );
        }
    }
    no_failures(&fails);
}

// ------------------------------------------------------------------ test 3: damped normal impacts

/// Test 3, normal impacts with damping at several speeds and materials. `HertzMindlin`'s
/// viscoelastic normal force (Al oxide, glass, limestone on a rigid plane, `A` set for
/// `e_n = 0.98` at 3.9 m/s) at 0.39, 1, 3.9 and 10 m/s against the reference of the same law
/// and against the restitution series `1 - e_n = p - 0.6 p^2` (Ramirez et al. 1999, `p` the
/// leading term; checked to `2e-4 + 0.02 p` as in `docs/hertz.md`); `CundallStrack`'s linear
/// dashpot (clamped, 3D and 2D, `e_n` = 0.5, 0.8, 0.98) against its closed form.
#[test]
fn test_3_damped_normal_impacts() {
    let mut fails = Vec::new();
    let speeds = [0.39, 1.0, 3.9, 10.0];
    for mat in [AL_OXIDE, GLASS, LIMESTONE] {
        let b = Bodies {
            r1: 0.0025,
            r2: None,
            density: mat.density,
        };
        let law = mindlin_test4(&mat, &b);
        let Law::HertzMindlin(hm) = law else {
            unreachable!()
        };
        let aps: Vec<Approach> = speeds
            .iter()
            .map(|&v| Approach {
                vn: v,
                vt: 0.0,
                spin: (0.0, 0.0),
            })
            .collect();
        for ap in &aps {
            let r = reference::<D3>(&law, &b, ap, REF_STEPS);
            let p = 1.0
                - hm.hertz
                    .restitution_first_order(b.m_eff::<D3>(), b.r1, ap.vn);
            let series = 1.0 - (p - 0.6 * p * p);
            if (r.e_n - series).abs() > 2e-4 + 0.02 * p {
                fails.push(format!(
                    "{} {} m/s: reference e_n {} vs series {series}",
                    mat.name, ap.vn, r.e_n
                ));
            }
        }
        for integ in [Integ::Verlet, Integ::Gear6] {
            let errs = sweep_errors::<D3>(&law, integ, &b, &aps, Measure::Normal);
            check(
                &mut fails,
                &format!("test 3 Hertz {} {}: e_n", mat.name, integ.name()),
                &errs,
            );
        }
    }
    // The linear dashpot: first order (its force jumps at the touch), |de/e| <= gamma_n h / 2.
    fn linear<D: Dim>(fails: &mut Vec<String>, integ: Integ, e_target: f64) {
        let b = al_oxide_wall();
        let tc = 1e-5;
        let cs = cundall_strack::<D>(&b, tc, e_target, 0.0);
        let m = b.m_eff::<D>();
        let e = grist::contact::closed_form::restitution_clamped(cs.stiffness, cs.gamma_n, m);
        let t = grist::contact::closed_form::contact_time_clamped(cs.stiffness, cs.gamma_n, m);
        let law = Law::CundallStrack(cs);
        let ap = Approach {
            vn: 3.9,
            vt: 0.0,
            spin: (0.0, 0.0),
        };
        let errs: Vec<f64> = STEPS
            .iter()
            .map(|&n| {
                let g = engine::<D>(&law, integ, &b, &ap, t, n).unwrap();
                let rel = (g.e_n / e - 1.0).abs();
                let h = t / n;
                if rel > 0.5 * cs.gamma_n * h {
                    fails.push(format!(
                        "{}D e {e_target} {n}: |de/e| {rel:e} > gamma_n h / 2",
                        D::N
                    ));
                }
                rel
            })
            .collect();
        check(
            fails,
            &format!("test 3 linear {}D e_n {e_target} {}", D::N, integ.name()),
            &errs,
        );
    }
    for integ in [Integ::Verlet, Integ::Gear6] {
        for e in [0.5, 0.8, 0.98] {
            linear::<D3>(&mut fails, integ, e);
            linear::<D2>(&mut fails, integ, e);
        }
    }
    no_failures(&fails);
}

// ------------------------------------------------------------------ tests 4-8: oblique impacts

/// The sets of tests 4-8 on the plane or a partner, for one dimension and one law builder.
struct Set {
    name: &'static str,
    bodies: Bodies,
    approaches: Vec<Approach>,
}

fn sets() -> Vec<Set> {
    let wall = al_oxide_wall();
    let r = wall.r1;
    let vn = 3.9 * 20f64.to_radians().cos();
    vec![
        // Test 4: 3.9 m/s at 5-85 degrees (sticking below about 32 degrees).
        Set {
            name: "test 4",
            bodies: wall,
            approaches: angles(&[5.0, 10.0, 20.0, 25.0, 30.0, 40.0, 60.0, 85.0]),
        },
        // Test 5: constant normal velocity, tangential velocity 0.1-4 v_n.
        Set {
            name: "test 5",
            bodies: wall,
            approaches: [0.1, 0.3, 0.6, 1.0, 2.0, 4.0]
                .iter()
                .map(|&k| Approach {
                    vn,
                    vt: k * vn,
                    spin: (0.0, 0.0),
                })
                .collect(),
        },
        // Test 6: constant normal velocity, no tangential velocity, spin -4..4 v_n / R.
        Set {
            name: "test 6",
            bodies: wall,
            approaches: [-4.0, -1.0, -0.3, 0.3, 1.0, 4.0]
                .iter()
                .map(|&k| Approach {
                    vn,
                    vt: 0.0,
                    spin: (k * vn / r, 0.0),
                })
                .collect(),
        },
        // Test 7: two identical spheres, constant normal velocity, spins of body 1.
        Set {
            name: "test 7",
            bodies: Bodies {
                r2: Some(r),
                ..wall
            },
            approaches: [-4.0, -1.0, 0.3, 1.0, 4.0]
                .iter()
                .map(|&k| Approach {
                    vn,
                    vt: 0.0,
                    spin: (k * vn / r, 0.0),
                })
                .collect(),
        },
        // Test 8: spheres of different sizes (R_2 = 2 R_1), constant normal velocity,
        // tangential velocity 0.1-4 v_n.
        Set {
            name: "test 8",
            bodies: Bodies {
                r2: Some(2.0 * r),
                ..wall
            },
            approaches: [0.1, 0.3, 1.0, 4.0]
                .iter()
                .map(|&k| Approach {
                    vn,
                    vt: k * vn,
                    spin: (0.0, 0.0),
                })
                .collect(),
        },
    ]
}

fn oblique<D: Dim>(fails: &mut Vec<String>, law_name: &str, make: impl Fn(&Bodies) -> Law) {
    for set in &sets() {
        let law = make(&set.bodies);
        for integ in [Integ::Verlet, Integ::Gear6] {
            let errs = sweep_errors::<D>(
                &law,
                integ,
                &set.bodies,
                &set.approaches,
                Measure::Tangential,
            );
            check(
                fails,
                &format!("{} {law_name} {}D {}", set.name, D::N, integ.name()),
                &errs,
            );
        }
    }
}

/// Tests 4-8 with `HertzMindlin` (Al oxide, mu = 0.092, `e_n = 0.98`, no tangential
/// damping) against the reference of the continuous law.
#[test]
fn tests_4_8_hertz_mindlin_oblique_impacts() {
    let mut fails = Vec::new();
    let make = |b: &Bodies| mindlin_test4(&AL_OXIDE, b);
    oblique::<D3>(&mut fails, "HertzMindlin", make);
    no_failures(&fails);
}

/// Tests 4-8 with `CundallStrack` (contact time and `e_n` of the Al oxide impact, `k_t = 2/7
/// k_n`, no tangential damping), 3D spheres and 2D disks.
#[test]
fn tests_4_8_cundall_strack_oblique_impacts() {
    let mut fails = Vec::new();
    fn make<D: Dim>(b: &Bodies) -> Law {
        Law::CundallStrack(cundall_strack::<D>(b, 1e-5, 0.98, 0.092))
    }
    oblique::<D3>(&mut fails, "CundallStrack", make::<D3>);
    oblique::<D2>(&mut fails, "CundallStrack", make::<D2>);
    no_failures(&fails);
}

/// Tests 4-8 with `Hertz` (viscous friction, `gamma_t` = 3000 1/s, no spring).
#[test]
fn tests_4_8_hertz_viscous_oblique_impacts() {
    let mut fails = Vec::new();
    let make = |b: &Bodies| {
        let Law::HertzMindlin(hm) = mindlin_test4(&AL_OXIDE, b) else {
            unreachable!()
        };
        Law::Hertz(Hertz {
            gamma_t: 3000.0,
            ..hm.hertz
        })
    };
    oblique::<D3>(&mut fails, "Hertz", make);
    no_failures(&fails);
}

// ------------------------------------------------------------------ closed forms of tests 4-8

/// Test 4 against theory. Gross sliding (40-85 degrees for Al oxide, `tan(angle) > 3.5 mu
/// (1 + e_n)`): the reference and the engine (`HertzMindlin` and `CundallStrack`, Verlet at
/// 100 steps per contact) give the rigid-body impulse `mu (1 + e_n) m v_n`. In the sticking
/// range the tangential compliance of the spring makes the contact point turn back: at 20 /
/// 25 / 30 degrees `e_t` = 0.620 / 0.638 / 0.684 and rebound angles -6.96 / -7.20 / -3.52
/// degrees for `HertzMindlin` (the values LAMMPS's `mindlin_rescale/force` gives for the
/// same law, issue 13), far from the rigid-rolling `e_t = 5/7`, rebound angle 0 (the values
/// the zeroing Coulomb reset converged to).
#[test]
fn test_4_gross_sliding_and_tangential_compliance() {
    let b = al_oxide_wall();
    let hm = mindlin_test4(&AL_OXIDE, &b);
    let cs = Law::CundallStrack(cundall_strack::<D3>(&b, 1e-5, 0.98, 0.092));
    for law in [hm, cs] {
        for deg in [40.0, 60.0, 85.0] {
            let ap = Approach::angle(3.9, deg);
            let r = reference::<D3>(&law, &b, &ap, REF_STEPS);
            let th = rigid::<D3>(0.092, &b, &ap, r.e_n);
            assert!(
                (r.vt1 - th.vt1).abs() < 1e-5 * 3.9 && (r.spin - th.spin).abs() * b.r1 < 1e-5 * 3.9,
                "{law:?} {deg}: reference {r:?} vs rigid {th:?}"
            );
            let g = engine::<D3>(&law, Integ::Verlet, &b, &ap, r.t_contact, 100.0).unwrap();
            let th = rigid::<D3>(0.092, &b, &ap, g.e_n);
            assert!(
                (g.vt1 - th.vt1).abs() < 1e-4 * 3.9 && (g.spin - th.spin).abs() * b.r1 < 1e-4 * 3.9,
                "{law:?} {deg}: engine {g:?} vs rigid {th:?}"
            );
        }
    }
    let expect = [
        (20.0, 0.6204, -6.958),
        (25.0, 0.6384, -7.204),
        (30.0, 0.6844, -3.524),
    ];
    for (deg, e_t, rebound) in expect {
        let ap = Approach::angle(3.9, deg);
        let r = reference::<D3>(&hm, &b, &ap, REF_STEPS);
        let rolling = rigid::<D3>(0.092, &b, &ap, r.e_n);
        assert!((rolling.e_t - 5.0 / 7.0).abs() < 1e-12 && rolling.rebound_deg.abs() < 1e-9);
        assert!(
            (r.e_t - e_t).abs() < 2e-4 && (r.rebound_deg - rebound).abs() < 5e-3,
            "{deg} deg: reference e_t {} rebound {}",
            r.e_t,
            r.rebound_deg
        );
        // The engine at 100 steps per contact, within the measured first-order error.
        let g = engine::<D3>(&hm, Integ::Verlet, &b, &ap, r.t_contact, 100.0).unwrap();
        assert!(
            (g.e_t - e_t).abs() < 5e-3 && (g.rebound_deg - rebound).abs() < 0.3,
            "{deg} deg: engine e_t {} rebound {}",
            g.e_t,
            g.rebound_deg
        );
        assert!((g.e_t - rolling.e_t).abs() > 0.02 && g.rebound_deg < -3.0);
    }
}

/// Issue 13, item 3: Gear 6 runs the sphere-wall impact at 25 steps per contact (the
/// stiffest contact of a scene with one free sphere is its wall contact), and a second free
/// sphere of the same size brings back the (stiffer, `m_eff = m / 2`) pair bound.
#[test]
fn gear6_accepts_25_steps_per_wall_contact() {
    let b = al_oxide_wall();
    let Law::HertzMindlin(hm) = mindlin_test4(&AL_OXIDE, &b) else {
        unreachable!()
    };
    let ap = Approach::angle(3.9, 0.0);
    let tc = reference::<D3>(&Law::HertzMindlin(hm), &b, &ap, REF_STEPS).t_contact;
    let build = |second: bool| {
        let mut s = Simulation::<D3, _, _>::builder(hm, Gear6::new())
            .density(b.density)
            .dt(tc / 25.0)
            .wall(Plane::new(glam::DVec3::ZERO, glam::DVec3::Y).unwrap())
            .particle(ParticleSpec::new(glam::DVec3::Y * 0.01, b.r1));
        if second {
            s = s.particle(ParticleSpec::new(glam::DVec3::new(0.1, 0.01, 0.0), b.r1));
        }
        s.build()
    };
    let one = build(false).expect("Gear 6 at 25 steps per wall contact");
    // omega0 h of the wall contact: 7.03 / 25 = 0.28 < 0.32.
    let limit = one.stability_limit();
    assert!(
        (tc / 25.0 / limit - 0.28 / 0.32).abs() < 0.03,
        "dt / limit = {}",
        tc / 25.0 / limit
    );
    assert!(matches!(
        build(true),
        Err(ConfigError::TimeStepTooLarge { .. })
    ));
}
