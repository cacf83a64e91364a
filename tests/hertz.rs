//! The Hertz law ([`grist::contact::Hertz`]) in the engine, against its closed forms:
//! elastic head-on contact time and largest overlap of 3D spheres (pair and wall) with
//! Gear 6 and velocity Verlet over four resolutions and the measured convergence order;
//! energy of the elastic law; the viscoelastic restitution's `v^(1/5)` law at small damping
//! (leading term of Ramírez et al. 1999, exponent from a fit over two decades of speed);
//! the 2D law of Eq. 8 ([`grist::contact::HertzDisk`]) against its closed forms; the
//! property kit on both laws.
//!
//! `cargo test --release --all-features --test hertz -- --nocapture` prints the tables.
mod common;

use common::Partner;
use common::*;
use grist::contact::Hertz;
use grist::prelude::*;

const NS: [f64; 4] = [25.0, 50.0, 100.0, 200.0];

/// Elastic law of the tests: `E* = 1e10 dyn/cm^2`.
fn elastic() -> Hertz {
    Hertz::elastic(1.0e10)
}

fn effective_radius(imp: &Impact) -> f64 {
    match imp.partner {
        Partner::Disk => imp.r1 * imp.r2 / (imp.r1 + imp.r2),
        Partner::Wall => imp.r1,
    }
}

/// The impact with `spc` steps per closed-form contact time, the law's time-step reference
/// set to the impact.
fn setup(law: Hertz, mut imp: Impact, spc: f64) -> (Hertz, Impact, f64, f64) {
    let m = impact::effective_mass::<D3>(&imp);
    let r = effective_radius(&imp);
    let tc = law.contact_time(m, r, imp.speed);
    let xi = law.max_overlap(m, r, imp.speed);
    imp.dt = tc / spc;
    (law.with_reference(r, imp.speed), imp, tc, xi)
}

fn run3(law: Hertz, integ: Integ, imp: &Impact) -> Outcome {
    run::<D3, _>(law, integ, imp)
}

/// Relative errors of `(t_c, xi_max, e_n)` of the elastic law.
fn elastic_errors(imp: Impact, integ: Integ, spc: f64) -> (f64, f64, f64) {
    let (law, imp, tc, xi) = setup(elastic(), imp, spc);
    let out = run3(law, integ, &imp);
    (
        out.t_contact / tc - 1.0,
        out.max_overlap / xi - 1.0,
        out.e_n - 1.0,
    )
}

fn fmt(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:+.2e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn impacts() -> Vec<(&'static str, Impact)> {
    let mut pair = Impact::new(1.0);
    pair.r2 = 0.1;
    let mut unequal = Impact::new(1.0);
    unequal.r2 = 0.05;
    let mut wall = Impact::new(1.0);
    wall.partner = Partner::Wall;
    let mut v = Vec::new();
    for (name, mut imp) in [("pair", pair), ("unequal", unequal), ("wall", wall)] {
        imp.touch_phase = 0.3;
        v.push((name, imp));
    }
    v
}

#[test]
fn elastic_contact_time_and_max_overlap_converge() {
    for (name, imp) in impacts() {
        for integ in [Integ::Gear6, Integ::Verlet] {
            let (mut t, mut x, mut e) = (Vec::new(), Vec::new(), Vec::new());
            for n in NS {
                let (dt, dx, de) = elastic_errors(imp, integ, n + 0.5);
                t.push(dt);
                x.push(dx);
                e.push(de);
            }
            let (pt, px, pe) = (order(&NS, &t), order(&NS, &x), order(&NS, &e));
            println!(
                "{name} {integ:?}: t_c {} (order {pt:.2}) | xi_max {} (order {px:.2}) | e_n {} (order {pe:.2})",
                fmt(&t),
                fmt(&x),
                fmt(&e)
            );
            // Measured (all three cases alike: the dimensionless problem is the same):
            // Gear 6 orders 2.26 (t_c), 2.48 (xi_max, e_n): the force ~ (t - t_touch)^(3/2)
            // at the touch caps Gear's order near 5/2; Verlet 1.98, 1.93, 2.34.
            // At 50 steps per contact: Gear 6 3.9e-6, -2.0e-5, -7.4e-6; Verlet -2.0e-4,
            // 1.6e-4, -6.2e-6.
            let (ot, ox, b) = match integ {
                Integ::Gear6 => ((2.0, 2.6), (2.2, 2.8), [6e-6, 3e-5, 1.2e-5]),
                _ => ((1.8, 2.2), (1.8, 2.2), [3e-4, 2.4e-4, 1e-5]),
            };
            assert!(
                (ot.0..=ot.1).contains(&pt),
                "{name} {integ:?}: t_c order {pt:.2}"
            );
            assert!(
                (ox.0..=ox.1).contains(&px),
                "{name} {integ:?}: xi_max order {px:.2}"
            );
            assert!(
                (2.0..=2.8).contains(&pe),
                "{name} {integ:?}: e_n order {pe:.2}"
            );
            assert!(
                t[1].abs() < b[0] && x[1].abs() < b[1] && e[1].abs() < b[2],
                "{name} {integ:?} at 50 steps: t_c {:.2e}, xi_max {:.2e}, e_n {:.2e}",
                t[1],
                x[1],
                e[1]
            );
            // Second order: the error at 200 steps is at least 10x below that at 25.
            assert!(t[3].abs() < 0.1 * t[0].abs() && x[3].abs() < 0.1 * x[0].abs());
        }
    }
}

/// In 2D the law acts between disks with the engine's disk masses: the same closed forms
/// with `m_eff` from `rho pi R^2 L`.
#[test]
fn elastic_contact_in_2d_uses_disk_masses() {
    let (_, imp) = impacts()[1];
    let m = impact::effective_mass::<D2>(&imp);
    let r = effective_radius(&imp);
    let law = elastic();
    let (tc, xi) = (
        law.contact_time(m, r, imp.speed),
        law.max_overlap(m, r, imp.speed),
    );
    let mut imp2 = imp;
    imp2.dt = tc / 100.5;
    let out = run::<D2, _>(law.with_reference(r, imp.speed), Integ::Gear6, &imp2);
    let (dt, dx) = (out.t_contact / tc - 1.0, out.max_overlap / xi - 1.0);
    println!("2D unequal Gear6 at 100 steps: t_c {dt:+.2e}, xi_max {dx:+.2e}");
    // The 3D errors at 100 steps per contact: 7.8e-7 and -3.5e-6 (scale-free problem).
    assert!(dt.abs() < 1.5e-6 && dx.abs() < 7e-6, "{dt:e} {dx:e}");
}

#[test]
fn elastic_energy_is_conserved() {
    let (_, imp) = impacts()[0];
    for integ in [Integ::Gear6, Integ::Verlet] {
        let (mut peak, mut out) = (Vec::new(), Vec::new());
        for n in NS {
            let (law, imp, _, _) = setup(elastic(), imp, n + 0.5);
            let o = run3(law, integ, &imp);
            peak.push(o.energy_max / o.energy_in - 1.0);
            out.push(o.energy_out / o.energy_in - 1.0);
        }
        let (pp, po) = (order(&NS, &peak), order(&NS, &out));
        println!(
            "energy {integ:?}: peak (E_kin + E_stored) {} (order {pp:.2}) | after {} (order {po:.2})",
            fmt(&peak),
            fmt(&out)
        );
        // Measured: Gear 6 peak 1.2e-5 at 50 steps (order 2.48), after -7.4e-6 (2.48);
        // Verlet peak 2.0e-4 (1.93), after -6.2e-6 (2.34). The peak is the largest
        // excursion of E_kin + (2/5) K xi^(5/2) during the contact: a wrong stored energy
        // (or a force that is not its derivative) leaves an O(1) excursion.
        let (op, bp) = match integ {
            Integ::Gear6 => ((2.2, 2.8), 2e-5),
            _ => ((1.8, 2.2), 2.5e-4),
        };
        assert!((op.0..=op.1).contains(&pp), "{integ:?}: peak order {pp:.2}");
        assert!((2.0..=2.8).contains(&po), "{integ:?}: final order {po:.2}");
        assert!(
            peak[1].abs() < bp && out[1].abs() < 1e-5,
            "{integ:?}: {peak:?} {out:?}"
        );
        assert!(peak.iter().chain(&out).all(|e| e.abs() < 1e-3));
    }
}

/// `1 - e_n` of a head-on impact of two R = 0.1 cm spheres at speed `v` with damping `a`,
/// Gear 6 at 200 steps per contact.
fn one_minus_e(a: f64, mode: NormalMode, v: f64) -> (f64, f64) {
    let mut imp = impacts()[0].1;
    imp.speed = v;
    let law = elastic().with_damping(a).with_normal_mode(mode);
    let (law, imp, _, _) = setup(law, imp, 200.5);
    let out = run3(law, Integ::Gear6, &imp);
    let m = impact::effective_mass::<D3>(&imp);
    let pred = 1.0 - law.restitution_first_order(m, effective_radius(&imp), v);
    (1.0 - out.e_n, pred)
}

#[test]
fn restitution_follows_the_one_fifth_law() {
    let speeds: Vec<f64> = (0..5).map(|k| 10f64.powf(0.5 * f64::from(k))).collect();
    for mode in [NormalMode::Literal, NormalMode::Clamped] {
        for a in [2e-8, 7e-8, 3e-7] {
            let (mut meas, mut rel) = (Vec::new(), Vec::new());
            for &v in &speeds {
                let (d, p) = one_minus_e(a, mode, v);
                meas.push(d);
                rel.push(d / p - 1.0);
            }
            let slope = -order(&speeds, &meas);
            println!(
                "{mode:?} A = {a:.1e}: 1 - e_n {} | /leading - 1 {} | slope {slope:.4}",
                fmt(&meas),
                fmt(&rel)
            );
            // The exponent: 1/5 up to the second-order term, which lowers the local slope by
            // about 0.2 * 0.6 (1 - e_n) (measured 0.1996 and 0.1989 for the two small
            // dampings, 0.195 for the largest). A linear dashpot on the Hertz spring would
            // give -1/5, a sqrt(xi) damping with the wrong power of xi another exponent.
            if a < 1e-7 {
                assert!(
                    (slope - 0.2).abs() < 0.002,
                    "{mode:?} A = {a}: slope {slope}"
                );
            } else {
                assert!(
                    (slope - 0.2).abs() < 0.008,
                    "{mode:?} A = {a}: slope {slope}"
                );
            }
            // The coefficient: the leading term p = C_1 (3/2) A (K / m)^(2/5) v^(1/5) with
            // Ramírez et al.'s second-order correction, 1 - e_n = p - (C_2 / C_1^2) p^2,
            // C_2 = 0.79826 (C_2 / C_1^2 = 0.6000). Residual measured up to 2e-4 + 0.02 p
            // (the A^(5/2) difference between the modes and O(p^3)); a 3 % error in the
            // damping coefficient exceeds the bound below for every case.
            let c = 0.79826 / (grist::contact::RESTITUTION_C1 * grist::contact::RESTITUTION_C1);
            for (k, &v) in speeds.iter().enumerate() {
                let p = meas[k] / (1.0 + rel[k]);
                let r = rel[k] + c * p;
                assert!(
                    r.abs() <= 0.1 * p + 2e-4,
                    "{mode:?} A = {a} v = {v}: 1 - e_n = {:.4e}, leading {p:.4e}, residual {r:.2e}",
                    meas[k]
                );
            }
        }
    }
}

/// The instantaneous checks of the property kit (Coulomb cap, action = reaction,
/// objectivity, dissipation; no force without overlap) on `cases` configurations from the
/// fixed proptest seed `seed`.
#[cfg(feature = "testing")]
fn kit_instantaneous<D: Dim, L: ContactLaw<D>>(law: &L, cases: u32, seed: u64) {
    use grist::testing::*;
    use proptest::test_runner::{Config, RngSeed, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    });
    runner
        .run(
            &(touching_pair::<D>(Scales::default()), rigid_motion::<D>()),
            |(c, m)| {
                check_coulomb_cap(law, &c)?;
                check_action_reaction(law, &c)?;
                check_objectivity(law, &c, &m)?;
                check_dissipation(law, &c)?;
                check_unloading_continuity(law, &c)?;
                Ok(())
            },
        )
        .unwrap();
    runner
        .run(&separated_pair::<D>(Scales::default()), |c| {
            check_zero_force_without_overlap(law, &c)
        })
        .unwrap();
}

/// The property kit's energy check over whole contacts (relative tolerance `1e-6`) on
/// `cases` impacts from the fixed proptest seed `seed`.
#[cfg(feature = "testing")]
fn kit_energy<D: Dim, L: ContactLaw<D>>(law: &L, cases: u32, seed: u64) {
    use grist::testing::*;
    use proptest::test_runner::{Config, RngSeed, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    });
    runner
        .run(&impact::<D>(Scales::default()), |i| {
            check_energy_over_contact(law, &i, 1e-6)
        })
        .unwrap();
}

/// The property kit of `grist::testing` on the Hertz law, 2D and 3D, both normal modes, the
/// default (dissipative) law and the elastic one.
#[cfg(feature = "testing")]
#[test]
fn hertz_passes_the_property_kit() {
    for mode in [NormalMode::Literal, NormalMode::Clamped] {
        let law = Hertz::default().with_normal_mode(mode);
        kit_instantaneous::<D2, _>(&law, 128, 101);
        kit_instantaneous::<D3, _>(&law, 128, 101);
        kit_energy::<D2, _>(&law, 12, 102);
        kit_energy::<D3, _>(&law, 12, 102);
    }
    let elastic = Hertz {
        mu: 0.5,
        gamma_t: 3000.0,
        ..Hertz::elastic(1.0e10)
    };
    kit_instantaneous::<D3, _>(&elastic, 128, 101);
    kit_energy::<D3, _>(&elastic, 12, 102);
}

/// The property kit on the 2D law of Eq. 8.
#[cfg(feature = "testing")]
#[test]
fn disk_law_passes_the_property_kit() {
    use grist::contact::HertzDisk;
    for mode in [NormalMode::Literal, NormalMode::Clamped] {
        let law = HertzDisk::default().with_normal_mode(mode);
        kit_instantaneous::<D2, _>(&law, 128, 103);
        kit_energy::<D2, _>(&law, 12, 104);
    }
}

/// The 2D Hertz law of Eq. 8 (`HertzDisk`, elastic): 2D disks head-on, contact time and
/// largest overlap against the quadrature and the inversion, Gear 6 and Verlet.
#[test]
fn disk_law_of_eq8_converges_to_its_closed_forms() {
    use grist::contact::HertzDisk;
    let law = HertzDisk::elastic(7.0e7);
    let mut wall = Impact::new(1.0);
    wall.partner = Partner::Wall;
    for (name, mut imp) in [("pair", Impact::new(1.0)), ("wall", wall)] {
        imp.touch_phase = 0.3;
        let m = impact::effective_mass::<D2>(&imp);
        let s = match imp.partner {
            Partner::Disk => imp.r1 + imp.r2,
            Partner::Wall => 2.0 * imp.r1,
        };
        let tc = law.contact_time(m, s, imp.speed);
        let xi = law.max_overlap(m, s, imp.speed);
        let law = law.with_reference(s, imp.speed);
        for integ in [Integ::Gear6, Integ::Verlet] {
            let (mut t, mut x, mut e) = (Vec::new(), Vec::new(), Vec::new());
            for n in NS {
                let mut i = imp;
                i.dt = tc / (n + 0.5);
                let out = run::<D2, _>(law, integ, &i);
                t.push(out.t_contact / tc - 1.0);
                x.push(out.max_overlap / xi - 1.0);
                e.push(out.e_n - 1.0);
            }
            let (pt, px, pe) = (order(&NS, &t), order(&NS, &x), order(&NS, &e));
            println!(
                "Eq. 8 {name} {integ:?}: t_c {} (order {pt:.2}) | xi_max {} (order {px:.2}) | e_n {} (order {pe:.2})",
                fmt(&t),
                fmt(&x),
                fmt(&e)
            );
            // Measured: Verlet orders 1.99 / 1.93 / 1.96; Gear 6 2.07 (xi_max), 2.05 (e_n):
            // F ~ xi / ln(1/xi) at the touch has unbounded higher derivatives, so Gear 6 is
            // second order here. Gear's t_c error changes sign between 25 and 50 steps
            // (-1.6e-5, -3e-8, +4.3e-7, +1.6e-7): bounded instead of fitted.
            for (q, p) in [("xi_max", px), ("e_n", pe)] {
                assert!((p - 2.0).abs() <= 0.2, "{name} {integ:?}: {q} order {p:.2}");
            }
            match integ {
                Integ::Gear6 => {
                    assert!(t[0].abs() < 2.5e-5 && t[1..].iter().all(|d| d.abs() < 1e-6));
                }
                _ => assert!(
                    (pt - 2.0).abs() <= 0.2,
                    "{name} {integ:?}: t_c order {pt:.2}"
                ),
            }
            // 50 steps per contact (measured xi_max 6.7e-5 / 9.9e-5, e_n 6.5e-5 / 5.8e-5).
            assert!(x[1].abs() < 1.3e-4 && e[1].abs() < 1e-4, "{name} {integ:?}");
        }
    }
}

/// The property kit on the Hertz-Mindlin law, and the kit catching the naive variant whose
/// spring keeps its displacement when the overlap grows (it gains energy without work).
#[cfg(feature = "testing")]
#[test]
fn mindlin_passes_the_property_kit_and_its_naive_variant_fails() {
    use grist::contact::{HertzMindlin, MindlinHistory};
    use grist::testing::*;
    use proptest::test_runner::{Config, RngSeed, TestRunner};

    #[derive(Clone, Debug)]
    struct Naive(HertzMindlin);
    impl<D: Dim> ContactLaw<D> for Naive {
        type History = MindlinHistory<D::Vector>;
        fn force(&self, g: &ContactGeometry<D>, h: &mut Self::History) -> ContactForce<D> {
            // Forget the last overlap: no rescaling on loading.
            h.overlap = 0.0;
            self.0.force(g, h)
        }
        fn timescale(&self, m_eff: f64) -> ContactTimescale {
            <HertzMindlin as ContactLaw<D>>::timescale(&self.0, m_eff)
        }
        fn stored_energy(&self, g: &ContactGeometry<D>, h: &Self::History) -> f64 {
            self.0.stored_energy(g, h)
        }
        fn friction_coefficient(&self) -> Option<f64> {
            Some(self.0.hertz.mu)
        }
    }

    let config = |cases: u32, seed: u64| Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    };
    for mode in [NormalMode::Literal, NormalMode::Clamped] {
        let mut law = HertzMindlin::default();
        law.hertz.normal_mode = mode;
        kit_instantaneous::<D3, _>(&law, 128, 201);
        kit_energy::<D3, _>(&law, 12, 202);
    }
    let naive = Naive(HertzMindlin::default());
    let mut runner = TestRunner::new(config(256, 203));
    let caught = runner.run(&touching_pair::<D3>(Scales::default()), |c| {
        check_dissipation(&naive, &c)
    });
    if let Err(e) = &caught {
        println!(
            "naive Mindlin spring caught: {}",
            e.to_string().lines().next().unwrap_or("")
        );
    }
    assert!(
        matches!(&caught, Err(e) if e.to_string().contains("negative dissipation")),
        "the dissipation check missed the naive Mindlin spring: {caught:?}"
    );
}
