//! Head-on impacts against the closed forms of MODEL.md section 2, for equal and unequal
//! pairs and a body on the wall, literal and clamped normal force, 2D and 3D, with every
//! integrator; the elastic law; the resting overlap `m g / Y`.
//!
//! # The first-order error of the restitution, derived
//! The dashpot makes `F_N` jump by `m_eff gamma_N v` when the bodies touch (and, for the
//! literal law, jump back from `-m_eff gamma_N v_out` to 0 when they separate). A fixed-step
//! integrator samples the force at the grid instants, so the impulse of each jump is misplaced
//! by up to half a step: with `phi_t` (`phi_r`) the fraction of a step at which the touch
//! (release) falls, the relative restitution error is, to first order in `h`,
//!
//! ```text
//! clamped:  de/e = gamma_N h (1/2 - phi_t)
//! literal:  de/e = gamma_N h [(1/2 - phi_t) + (phi_r - 1/2)]
//! ```
//!
//! so `|de/e| <= gamma_N h / 2` (clamped) and `<= gamma_N h` (literal), i.e. about
//! `0.088 / n` and `0.176 / n` for the paper's 2D disks at `n` steps per contact
//! (MODEL.md: "roughly 0.1 / n"). The tests check the measured error against this formula at
//! 50 steps per contact within `0.25 gamma_N h` (2D; the second-order remainder, measured up
//! to 0.18 gamma_N h; a 2 % error in the dashpot coefficient, 0.5 gamma_N h, or the wrong
//! effective mass fails), and the measured order over
//! 25/50/100/200 steps per contact. The elastic law has no jump and converges at second
//! order. `cargo test --release --all-features --test closed_forms -- --nocapture` prints
//! the tables.
mod common;

use common::Partner;
use common::*;
use grist::prelude::*;

const NS: [f64; 4] = [25.0, 50.0, 100.0, 200.0];

#[derive(Clone, Copy, Debug)]
struct Case {
    dim: usize,
    partner: Partner,
    r2: f64,
    normal: NormalMode,
}

fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    for dim in [2, 3] {
        for (partner, r2) in [
            (Partner::Disk, 0.1),
            (Partner::Disk, 0.05),
            (Partner::Wall, 0.1),
        ] {
            for normal in [NormalMode::Literal, NormalMode::Clamped] {
                v.push(Case {
                    dim,
                    partner,
                    r2,
                    normal,
                });
            }
        }
    }
    v
}

fn impact(c: Case, phase: f64) -> Impact {
    let mut imp = Impact::new(1.0);
    imp.partner = c.partner;
    imp.r2 = c.r2;
    imp.touch_phase = phase;
    imp
}

/// Relative errors `(e_n, t_c)` and the step `h` for `spc` steps per contact.
fn errs(c: Case, law: PaperLaw, integ: Integ, spc: f64, phase: f64) -> (f64, f64, f64) {
    let imp = impact(c, phase);
    let (de, dt) = if c.dim == 2 {
        rel_errors::<D2>(law, integ, imp, spc)
    } else {
        rel_errors::<D3>(law, integ, imp, spc)
    };
    let tc = if c.dim == 2 {
        closed::<D2>(&law, &impact_for::<D2>(&law, imp, spc)).0
    } else {
        closed::<D3>(&law, &impact_for::<D3>(&law, imp, spc)).0
    };
    (de, dt, tc / spc)
}

/// The derived first-order restitution error (module docs) for touch phase `phi_t` and
/// release phase `phi_r` (fractions of a step).
fn predicted(law: &PaperLaw, h: f64, phi_t: f64, phi_r: f64) -> f64 {
    let touch = 0.5 - phi_t;
    match law.normal_mode {
        NormalMode::Clamped => law.gamma_n * h * touch,
        NormalMode::Literal => law.gamma_n * h * (touch + phi_r - 0.5),
    }
}

/// Release phase from the touch phase and the measured contact time `spc (1 + dt_rel)`
/// steps (the discrete contact time differs slightly from the closed form).
fn release_phase(phi_t: f64, spc: f64, dt_rel: f64) -> f64 {
    (phi_t + spc * (1.0 + dt_rel)).fract()
}

fn fmt(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:+.2e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn restitution_error_at_50_steps_matches_the_derived_first_order_term() {
    let mut worst: f64 = 0.0;
    for c in cases() {
        let law = PaperLaw::default().with_normal_mode(c.normal);
        for integ in INTEGRATORS {
            for phi in [0.1, 0.3, 0.7, 0.9] {
                for d in [0.0, 0.25, 0.5] {
                    let spc = 50.0 + d;
                    let (de, dt, h) = errs(c, law, integ, spc, phi);
                    let pred = predicted(&law, h, phi, release_phase(phi, spc, dt));
                    let gh = law.gamma_n * h;
                    // 2D: the derived first-order bounds; 3D (second-order terms of the
                    // same size): gamma_N h for both modes (measured up to 0.81 gamma_N h).
                    let bound = match (c.dim, c.normal) {
                        (2, NormalMode::Clamped) => 0.5 * gh,
                        _ => gh,
                    };
                    // In 3D the stiffer contact makes gamma_N h small against the
                    // second-order terms (omega0 h)^2 of the force kink at the release
                    // (gamma_N t_c = 0.06 against 0.18 in 2D): there only the bound is checked.
                    let model = c.dim == 2;
                    if model {
                        worst = worst.max((de - pred).abs() / gh);
                    }
                    assert!(
                        !model || (de - pred).abs() <= 0.25 * gh,
                        "{c:?} {integ:?} phase {phi} offset {d}: e_n error {de:.3e}, \
                         first-order prediction {pred:.3e} (gamma h = {gh:.3e})"
                    );
                    assert!(
                        de.abs() <= 1.1 * bound,
                        "{c:?} {integ:?}: {de:.3e} > {bound:.3e}"
                    );
                }
            }
        }
    }
    println!("largest |measured - predicted| e_n error at 50 steps: {worst:.3} gamma_N h");
}

/// Worst relative errors over a grid of touch and release phases at `n + d` steps.
fn worst(c: Case, law: PaperLaw, integ: Integ, n: f64) -> (f64, f64) {
    let (mut we, mut wt) = (0.0f64, 0.0f64);
    for phi in [0.1, 0.4, 0.7] {
        for d in [0.0, 0.33, 0.67] {
            let (de, dt, _) = errs(c, law, integ, n + d, phi);
            we = we.max(de.abs());
            wt = wt.max(dt.abs());
        }
    }
    (we, wt)
}

#[test]
fn convergence_orders_dissipative() {
    // At each resolution the worst error over touch and release phases (the error of a
    // single phase pair can change sign between resolutions).
    for c in cases() {
        let law = PaperLaw::default().with_normal_mode(c.normal);
        for integ in INTEGRATORS {
            let (mut e, mut t) = (Vec::new(), Vec::new());
            for n in NS {
                let (we, wt) = worst(c, law, integ, n);
                e.push(we);
                t.push(wt);
            }
            let (pe, pt) = (order(&NS, &e), order(&NS, &t));
            println!(
                "{}D {:?} r2={} {:?} {:?}: worst e_n {} (order {pe:.2}) | worst t_c {} (order {pt:.2})",
                c.dim,
                c.partner,
                c.r2,
                c.normal,
                integ,
                fmt(&e),
                fmt(&t)
            );
            // 2D: first order. 3D: first order plus a comparable (omega0 h)^2 term.
            let e_ok = if c.dim == 2 {
                (pe - 1.0).abs() <= 0.25
            } else {
                (0.9..=1.6).contains(&pe)
            };
            assert!(e_ok, "{c:?} {integ:?}: e_n order {pe:.2}");
            // Worst t_c error at 50 steps per contact (measured 1.2e-5, 1.7e-4, 1.4e-3).
            let t_bound = match integ {
                Integ::Gear6 => 1.5e-5,
                Integ::Verlet => 2.0e-4,
                Integ::Euler => 1.7e-3,
            };
            assert!(
                t[1] <= t_bound,
                "{c:?} {integ:?}: t_c error {:.2e} at 50",
                t[1]
            );
            match integ {
                Integ::Gear6 => assert!((1.9..=3.2).contains(&pt), "{c:?} Gear t_c order {pt}"),
                Integ::Verlet => assert!((pt - 2.0).abs() <= 0.15, "{c:?} Verlet t_c order {pt}"),
                Integ::Euler => {
                    // First order, its coefficient is proportional to gamma_N t_c, which is
                    // small for the stiffer 3D contacts: mixed 1st/2nd order there.
                    let ok = if c.dim == 2 {
                        (pt - 1.0).abs() <= 0.25
                    } else {
                        (0.9..=1.6).contains(&pt)
                    };
                    assert!(ok, "{c:?} Euler t_c order {pt}");
                }
            }
        }
    }
}

#[test]
fn elastic_law_converges_at_second_order() {
    let law = PaperLaw::elastic(8.0e6);
    for dim in [2, 3] {
        for partner in [Partner::Disk, Partner::Wall] {
            let c = Case {
                dim,
                partner,
                r2: 0.1,
                normal: NormalMode::Literal,
            };
            for integ in INTEGRATORS {
                let (mut e, mut t) = (Vec::new(), Vec::new());
                for n in NS {
                    let (de, dt, _) = errs(c, law, integ, n + 0.5, 0.3);
                    e.push(de);
                    t.push(dt);
                }
                let (pe, pt) = (order(&NS, &e), order(&NS, &t));
                println!(
                    "elastic {dim}D {partner:?} {integ:?}: e_n {} (order {pe:.2}) | t_c {} (order {pt:.2})",
                    fmt(&e),
                    fmt(&t)
                );
                assert!(
                    (pe - 2.0).abs() <= 0.2,
                    "{c:?} {integ:?}: e_n order {pe:.2}"
                );
                let expect_t = if integ == Integ::Gear6 { 3.0 } else { 2.0 };
                assert!(
                    (pt - expect_t).abs() <= 0.2,
                    "{c:?} {integ:?}: t_c order {pt:.2}"
                );
                // 50 steps per contact: |de| < 1.5e-4, |dt| < 2.5e-4 (measured 0.9e-4, 1.6e-4).
                assert!(
                    e[1].abs() < 1.5e-4 && t[1].abs() < 2.5e-4,
                    "{c:?} {integ:?}"
                );
            }
        }
    }
}

/// The paper's case (2D, two R = 0.1 cm disks, literal law): the worst relative e_n and t_c
/// errors over touch and release phases, per integrator and resolution.
#[test]
fn worst_case_table_paper_disks() {
    let c = cases()[0];
    let law = PaperLaw::default();
    for integ in INTEGRATORS {
        let mut row_e = Vec::new();
        let mut row_t = Vec::new();
        for n in NS {
            let (mut we, mut wt) = (0.0f64, 0.0f64);
            for k in 0..5 {
                for m in 0..5 {
                    let phi = 0.02 + 0.96 * f64::from(k) / 4.0;
                    let d = f64::from(m) / 5.0;
                    let (de, dt, h) = errs(c, law, integ, n + d, phi);
                    let gh = law.gamma_n * h;
                    assert!(
                        de.abs() <= 1.1 * gh,
                        "{integ:?} n={n} phase {phi} d {d}: {de}"
                    );
                    we = we.max(de.abs());
                    wt = wt.max(dt.abs());
                }
            }
            row_e.push(we);
            row_t.push(wt);
        }
        println!(
            "paper disks {integ:?}: worst |e_n error| {} (order {:.2}); worst |t_c error| {} (order {:.2})",
            fmt(&row_e),
            order(&NS, &row_e),
            fmt(&row_t),
            order(&NS, &row_t)
        );
    }
}

/// A law with a wrong dashpot coefficient must fail the 50-step check.
#[test]
fn mutated_laws_and_coefficients_fail() {
    let c = cases()[0];
    let phi = 0.3;
    // touch and release at the same phase: the first-order terms cancel (module docs)
    let check = |de: f64, h: f64, law: &PaperLaw| {
        (de - predicted(law, h, phi, phi)).abs() <= 0.25 * law.gamma_n * h
    };
    let law = PaperLaw::default();
    let (de, _, h) = errs(c, law, Integ::Verlet, 50.0, phi);
    assert!(check(de, h, &law));
    // 2 % too much damping, measured against the correct closed form:
    let imp = impact_for::<D2>(&law, impact(c, phi), 50.0);
    let (_, en) = closed::<D2>(&law, &imp);
    let mut wrong = law;
    wrong.gamma_n *= 1.02;
    let out = run::<D2, _>(wrong, Integ::Verlet, &imp);
    assert!(
        !check(out.e_n / en - 1.0, h, &law),
        "2 % dashpot error not detected"
    );
    // The mass instead of the effective mass in the dashpot (factor 2 for equal disks):
    wrong.gamma_n = 2.0 * law.gamma_n;
    let out = run::<D2, _>(wrong, Integ::Verlet, &imp);
    assert!(!check(out.e_n / en - 1.0, h, &law));
    // Gear with a corrector coefficient lost to integer division (11/18 -> 0):
    let mut coef = grist::integrate::GEAR6_CORRECTOR;
    coef[3] = 0.0;
    let r = common::impact::run::<D2, _, _>(law, Gear6::with_coefficients(coef), &imp);
    let bad = match r {
        Ok(out) => !check(out.e_n / en - 1.0, h, &law),
        Err(_) => true,
    };
    assert!(bad, "Gear with c3 = 0 not detected");
}

/// A body resting on the plane under gravity settles to the overlap `m g / Y` (the
/// discrete equilibrium is exact for every integrator).
#[test]
fn resting_overlap_is_mg_over_y() {
    fn settle<D: Dim, I: Integrator<D>>(integ: I, normal: NormalMode) -> f64 {
        let law = PaperLaw::default().with_normal_mode(normal);
        let up = D::unit(1);
        let mut sim = Simulation::<D, _, _>::builder(law, integ)
            .gravity(up * -981.0)
            .wall(Plane::new(D::Vector::ZERO, up).unwrap())
            .particle(ParticleSpec::new(up * 0.1005, 0.1))
            .build()
            .unwrap();
        sim.run_for(0.3).unwrap();
        let m = sim.particles().mass[0];
        let overlap = 0.1 - sim.particles().pos[0].dot(up);
        let expect = m * 981.0 / law.stiffness;
        assert!(sim.particles().vel[0].length() < 1e-6);
        overlap / expect - 1.0
    }
    for normal in [NormalMode::Literal, NormalMode::Clamped] {
        for err in [
            settle::<D2, _>(Gear6::new(), normal),
            settle::<D2, _>(VelocityVerlet::new(), normal),
            settle::<D2, _>(SymplecticEuler, normal),
            settle::<D3, _>(Gear6::new(), normal),
            settle::<D3, _>(VelocityVerlet::new(), normal),
            settle::<D3, _>(SymplecticEuler, normal),
        ] {
            assert!(
                err.abs() < 1e-9,
                "{normal:?}: relative overlap error {err:.2e}"
            );
        }
    }
}

/// `CundallStrack` shares the normal law: head-on it must meet the same closed forms and
/// the same first-order error model (its tangential spring plays no part head-on).
#[test]
fn cundall_strack_head_on_meets_the_closed_forms() {
    for normal in [NormalMode::Literal, NormalMode::Clamped] {
        let paper = PaperLaw::default().with_normal_mode(normal);
        let law = CundallStrack::default().with_normal_mode(normal);
        for integ in INTEGRATORS {
            for (phi, d) in [(0.1, 0.5), (0.7, 0.25)] {
                let spc = 50.0 + d;
                let imp = impact_for::<D2>(&paper, impact(cases()[0], phi), spc);
                let (tc, en) = closed::<D2>(&paper, &imp);
                let out = run::<D2, _>(law, integ, &imp);
                let (de, dt) = (out.e_n / en - 1.0, out.t_contact / tc - 1.0);
                let h = imp.dt;
                let pred = predicted(&paper, h, phi, release_phase(phi, spc, dt));
                assert!(
                    (de - pred).abs() <= 0.25 * paper.gamma_n * h,
                    "{normal:?} {integ:?}: e_n error {de:.3e}, predicted {pred:.3e}"
                );
                assert!(
                    dt.abs() < 1.7e-3,
                    "{normal:?} {integ:?}: t_c error {dt:.2e}"
                );
                assert!(out.vt_out.abs() < 1e-12 && out.omega_out.abs() < 1e-9);
            }
        }
    }
}
