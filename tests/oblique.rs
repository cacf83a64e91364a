//! Tangential physics: index swap (MODEL.md section 1's sign trap), rolling without slip,
//! and the oblique gross-sliding impact on the wall against its closed form.
//!
//! # Gross sliding on the wall, derived
//! A body of mass `m`, radius `R`, `I = k m R^2` (`k` = 1/2 disk, 2/5 sphere) hits the wall
//! with normal speed `v_n` and enough tangential speed that it slides during the whole
//! contact. Then `|F_T| = mu |F_N|` throughout, so with `J = int |F_N| dt`:
//! `Delta v_t = -mu J / m` and, with the lever arm `R`, `Delta omega = -mu J R / I
//! = Delta v_t / (k R)`: `2 mu c v_n / R` for a disk, `5/2 mu c v_n / R` for a sphere, where
//! `c = J / (m v_n)`.
//! - Clamped law: `F_N >= 0`, so `J = int F_N dt = m (1 + e_n) v_n`: `c = 1 + e_n`.
//! - Literal law: `F_N = -m xi''` turns negative at `t_1` (where the clamped contact would
//!   end, separation speed `e_cl v_n`) and stays negative until `xi = 0` at `t_c`
//!   (separation speed `e_lit v_n`). The attractive part has `int_{t_1}^{t_c} F_N dt
//!   = -m v_n (e_cl - e_lit)`, hence `J = m v_n (1 + e_lit) + 2 m v_n (e_cl - e_lit)`:
//!   `c = 1 + 2 e_cl - e_lit` (1.8884 against 1 + e_lit = 1.8828 for the paper's disk).
//!
//! Sliding lasts through the contact when the final slip `v_t - (1 + 1/k) mu c v_n` stays
//! positive: `tan(angle) > 3 mu c` (disk, about 71 degrees) or `3.5 mu c` (sphere), and the
//! paper's law is at its Coulomb cap (not in its viscous branch) throughout when
//! `gamma_T |v_slip| > mu F_N,max / m ~ mu v_n omega_0`: for the paper's parameters at 10 cm/s
//! this holds from about 75 degrees for the R = 0.1 cm disk and 83 degrees for the sphere.
mod common;

use common::Partner;
use common::*;
use glam::{DVec2, DVec3};
use grist::contact::closed_form;
use grist::prelude::*;
use proptest::prelude::*;

fn gross_sliding<D: Dim>(integ: Integ, normal: NormalMode, angle: f64) {
    let law = PaperLaw::default().with_normal_mode(normal);
    let mut imp = Impact::new(1.0);
    imp.partner = Partner::Wall;
    imp.angle_deg = angle;
    imp.touch_phase = 0.3;
    let imp = impact_for::<D>(&law, imp, 400.0);
    let out = run::<D, _>(law, integ, &imp);
    let m = impact::effective_mass::<D>(&imp);
    let (y, g) = (law.stiffness, law.gamma_n);
    let e_lit = closed_form::restitution_literal(y, g, m);
    let e_cl = closed_form::restitution_clamped(y, g, m);
    let c = match normal {
        NormalMode::Clamped => 1.0 + e_cl,
        NormalMode::Literal => 1.0 + 2.0 * e_cl - e_lit,
    };
    let vn = -out.vn_in;
    let k = D::INERTIA_FACTOR;
    let dvt = out.vt_out - out.vt_in;
    let dw = out.omega_out;
    let expect_vt = -law.mu * c * vn;
    let expect_w = -law.mu * c * vn / (k * imp.r1);
    let ctx = format!("{}D {integ:?} {normal:?} {angle} deg", D::N);
    // still sliding at the end
    assert!(out.vt_out + imp.r1 * dw > 0.0, "{ctx}: slip reversed");
    // 400 steps per contact: e_n errors <= gamma_N h = 4.4e-4; c to about 2e-4 relative.
    let tol = 3e-4;
    assert!(
        (dvt / expect_vt - 1.0).abs() < tol,
        "{ctx}: Delta v_t {dvt:.6} expected {expect_vt:.6} (c = {c:.5})"
    );
    assert!(
        (dw / expect_w - 1.0).abs() < tol,
        "{ctx}: Delta omega {dw:.4} expected {expect_w:.4}"
    );
    if normal == NormalMode::Literal && D::N == 2 {
        // The naive c = 1 + e_n is off by 2 (e_cl - e_lit) / c = 0.3 % for the disk (0.03 %
        // for the stiffer sphere, below the tolerance): it must fail.
        let naive = -law.mu * (1.0 + e_lit) * vn;
        assert!(
            (dvt / naive - 1.0).abs() > 3.0 * tol,
            "{ctx}: cannot tell c apart"
        );
    } else if normal == NormalMode::Clamped {
        // The discrete normal impulse gives the measured e_n: Delta v_t = mu (1 + e_n) v_n
        // up to the integrator's spreading of the impulses.
        let measured = -law.mu * (1.0 + out.e_n) * vn;
        assert!(
            (dvt / measured - 1.0).abs() < 1e-4,
            "{ctx}: {dvt} vs {measured}"
        );
    }
}

#[test]
fn oblique_gross_sliding_impact_on_the_wall() {
    for integ in INTEGRATORS {
        for normal in [NormalMode::Literal, NormalMode::Clamped] {
            for angle in [80.0, 85.0] {
                gross_sliding::<D2>(integ, normal, angle);
            }
            // The stiffer sphere contact needs flatter incidence for the viscous force to
            // exceed the Coulomb cap throughout (module docs).
            for angle in [85.0, 88.0] {
                gross_sliding::<D3>(integ, normal, angle);
            }
        }
    }
}

/// Below the gross-sliding angle the disk leaves rolling-ish: the formula must not hold
/// (guards against a test that cannot fail).
#[test]
fn gross_sliding_formula_fails_when_sticking() {
    let law = PaperLaw::default();
    let mut imp = Impact::new(1.0);
    imp.partner = Partner::Wall;
    imp.angle_deg = 30.0;
    let imp = impact_for::<D2>(&law, imp, 200.0);
    let out = run::<D2, _>(law, Integ::Verlet, &imp);
    let vn = -out.vn_in;
    let expect_vt = -law.mu * 1.9 * vn;
    assert!((out.vt_out - out.vt_in - expect_vt).abs() > 0.1 * expect_vt.abs());
}

fn rolling<D: Dim, L: ContactLaw<D>, I: Integrator<D>>(law: L, integ: I, lever: LeverArm) {
    // A body rolling without slip on the floor under gravity, at the equilibrium overlap.
    let (r, v) = (0.1, 10.0);
    let up = D::unit(1);
    let x = D::unit(0);
    let m = 2.5 * D::volume(r, 1.0);
    let xi = m * 981.0 / 8.0e6;
    // spin with w x (-R up) = -v x, i.e. rolling to +x: 2D w = -v/R; 3D w = -v/R z.
    let spin = D::Angular::from_components(&[0.0, 0.0, -v / r][3 - D::Angular::COMPONENTS..]);
    let mut sim = Simulation::<D, _, _>::builder(law, integ)
        .gravity(up * -981.0)
        .lever_arm(lever)
        .wall(Plane::new(D::Vector::ZERO, up).unwrap())
        .allow_initial_overlap(true) // resting at its static overlap on purpose
        .particle(
            ParticleSpec::new(up * (r - xi), r)
                .with_velocity(x * v)
                .with_spin(spin),
        )
        .build()
        .unwrap();
    sim.run_for(0.02).unwrap();
    let p = sim.particles();
    let dv = p.vel[0].dot(x) - v;
    // Full Coulomb braking would take mu g t = 9.8 cm/s off in 0.02 s.
    assert!(
        dv.abs() < 1e-6 * v,
        "{}D {}: rolling disk braked by {dv:.3e} cm/s",
        D::N,
        sim.integrator().name()
    );
}

#[test]
fn rolling_body_is_not_braked() {
    for lever in [LeverArm::Radius, LeverArm::ContactPoint] {
        rolling::<D2, _, _>(PaperLaw::default(), Gear6::new(), lever);
        rolling::<D2, _, _>(PaperLaw::default(), VelocityVerlet::new(), lever);
        rolling::<D2, _, _>(PaperLaw::default(), SymplecticEuler, lever);
        rolling::<D3, _, _>(PaperLaw::default(), Gear6::new(), lever);
        rolling::<D3, _, _>(PaperLaw::default(), VelocityVerlet::new(), lever);
        rolling::<D2, _, _>(CundallStrack::default(), VelocityVerlet::new(), lever);
        rolling::<D3, _, _>(CundallStrack::default(), Gear6::new(), lever);
    }
}

/// Forces and torques of the initial state with the two bodies added in either order.
fn swap_check<D: Dim, L: ContactLaw<D>>(law: L, a: ParticleSpec<D>, b: ParticleSpec<D>) {
    let build = |first: ParticleSpec<D>, second: ParticleSpec<D>| {
        Simulation::<D, _, _>::builder(law.clone(), VelocityVerlet::new())
            .particle(first)
            .particle(second)
            .allow_initial_overlap(true)
            .lever_arm(LeverArm::Radius)
            .build()
            .unwrap()
    };
    let ab = build(a, b);
    let ba = build(b, a);
    let (p, q) = (ab.particles(), ba.particles());
    let scale = p.force[0].length().max(1e-300);
    let close = |x: D::Vector, y: D::Vector| (x - y).length() <= 1e-12 * scale;
    // Same physical force on each body whichever is i.
    assert!(
        close(p.force[0], q.force[1]),
        "{:?} vs {:?}",
        p.force[0],
        q.force[1]
    );
    assert!(close(p.force[1], q.force[0]));
    // Action = reaction.
    assert!(close(p.force[0], -p.force[1]));
    // Torques: same sign on both, tau / R equal (lever arm R).
    let ta = p.torque[0] / a.radius;
    let tb = p.torque[1] / b.radius;
    let tscale = ta.length().max(1e-300);
    assert!((ta - tb).length() <= 1e-12 * tscale, "{ta:?} vs {tb:?}");
    assert!((p.torque[0] - q.torque[1]).length() <= 1e-12 * tscale * a.radius);
    // The frame reports the same F_N and |F_T|.
    let (fa, fb) = (ab.frame(), ba.frame());
    assert_eq!(fa.contacts.len(), 1);
    let (ca, cb) = (fa.contacts[0], fb.contacts[0]);
    assert!((ca.normal_force - cb.normal_force).abs() <= 1e-12 * ca.normal_force.abs());
    let (ta, tb) = (ca.tangential_force.length(), cb.tangential_force.length());
    assert!((ta - tb).abs() <= 1e-12 * scale);
}

fn spec2(x: [f64; 2], v: [f64; 2], w: f64, r: f64) -> ParticleSpec<D2> {
    ParticleSpec::new(DVec2::from(x), r)
        .with_velocity(DVec2::from(v))
        .with_spin(w)
}

fn spec3(x: [f64; 3], v: [f64; 3], w: [f64; 3], r: f64) -> ParticleSpec<D3> {
    ParticleSpec::new(DVec3::from(x), r)
        .with_velocity(DVec3::from(v))
        .with_spin(DVec3::from(w))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        rng_seed: proptest::test_runner::RngSeed::Fixed(12),
        ..ProptestConfig::default()
    })]

    #[test]
    fn index_swap_2d(
        dir in 0.0f64..std::f64::consts::TAU, depth in 0.01f64..0.3,
        ra in 0.05f64..0.2, rb in 0.05f64..0.2,
        va in prop::array::uniform2(-20.0f64..20.0), vb in prop::array::uniform2(-20.0f64..20.0),
        wa in -300.0f64..300.0, wb in -300.0f64..300.0,
    ) {
        let d = (ra + rb) * (1.0 - depth);
        let b = [d * dir.cos(), d * dir.sin()];
        let a = spec2([0.0, 0.0], va, wa, ra);
        let b = spec2(b, vb, wb, rb);
        swap_check::<D2, _>(PaperLaw::default(), a, b);
        swap_check::<D2, _>(PaperLaw::default().with_normal_mode(NormalMode::Clamped), a, b);
        swap_check::<D2, _>(CundallStrack::default(), a, b);
    }

    #[test]
    fn index_swap_3d(
        dir in prop::array::uniform3(-1.0f64..1.0), depth in 0.01f64..0.3,
        ra in 0.05f64..0.2, rb in 0.05f64..0.2,
        va in prop::array::uniform3(-20.0f64..20.0), vb in prop::array::uniform3(-20.0f64..20.0),
        wa in prop::array::uniform3(-300.0f64..300.0), wb in prop::array::uniform3(-300.0f64..300.0),
    ) {
        let n = DVec3::from(dir);
        prop_assume!(n.length() > 0.1);
        let x = n.normalize() * ((ra + rb) * (1.0 - depth));
        let a = spec3([0.0; 3], va, wa, ra);
        let b = spec3(x.into(), vb, wb, rb);
        swap_check::<D3, _>(PaperLaw::default(), a, b);
        swap_check::<D3, _>(CundallStrack::default(), a, b);
    }
}
