//! Rolling resistance (Ai et al. 2011, models A and C) against closed forms: a disk (2D) or
//! sphere (3D) rolling on a plane wall, on the flat and on a slope.
//!
//! # The closed forms, derived (`docs/rolling.md`)
//! A body of mass `m`, radius `R` and moment of inertia `I = k m R^2` (`k` = 1/2 for a disk,
//! 2/5 for a sphere) rolls without slip along `+x` on a plane of slope `theta` (gravity
//! `g (sin theta, -cos theta)`): spin `w = -v / R` about `z`. The friction force `-F x` at
//! the contact point `-R y` has the torque `-R F z`; the rolling torque at full mobilisation
//! opposes the spin, `+mu_r R F_N z` with `F_N = m g cos theta` (`R_eff = R` on a wall):
//!
//! ```text
//! m a = m g sin(theta) - F,    k m R^2 (-a / R) = -R F + mu_r R m g cos(theta)
//! =>  a = g (sin(theta) - mu_r cos(theta)) / (1 + k)
//! ```
//!
//! On the flat the body decelerates at `mu_r g / (1 + k)` (`2/3 mu_r g` for a disk,
//! `5/7 mu_r g` for a sphere) and stops after `s = (1 + k) v0^2 / (2 mu_r g)`. On a slope
//! it stays at rest when `tan(theta) <= mu_r` (model C holds it; the torque needed,
//! `R m g sin(theta)`, is below the cap) and rolls with the acceleration above otherwise.
//! The tolerances (1 % on distances and accelerations) reject the other body's factor
//! (1 + 2/5 against 1 + 1/2 is 7 %) and a missing or doubled torque.
use grist::contact::{ConstantTorque, ElasticPlastic, RollingResistance};
use grist::prelude::*;

const G: f64 = 981.0;
const R: f64 = 0.1;
const RHO: f64 = 2.5;
const DT: f64 = 1e-5;

/// Spin `w` about `z` (a scalar in 2D).
fn z_spin<D: Dim>(w: f64) -> D::Angular {
    if D::Angular::COMPONENTS == 1 {
        D::Angular::from_components(&[w])
    } else {
        D::Angular::from_components(&[0.0, 0.0, w])
    }
}

/// A body resting on the plane `y = 0` (at its static overlap) with speed `v0` along `+x`,
/// rolling without slip, under gravity tilted by `atan(tan_theta)` towards `+x`.
fn rolling_body<D: Dim, L: ContactLaw<D>>(
    law: L,
    v0: f64,
    tan_theta: f64,
) -> Simulation<D, L, VelocityVerlet<D>> {
    let theta = tan_theta.atan();
    let (x, y) = (D::unit(0), D::unit(1));
    let m = RHO * D::volume(R, 1.0);
    let overlap = m * G * theta.cos() / 8.0e6;
    Simulation::<D, _, _>::builder(law, VelocityVerlet::new())
        .density(RHO)
        .thickness(1.0)
        .gravity(x * (G * theta.sin()) - y * (G * theta.cos()))
        .dt(DT)
        .allow_initial_overlap(true)
        .wall(Plane::new(D::Vector::ZERO, y).unwrap())
        .particle(
            ParticleSpec::new(y * (R - overlap), R)
                .with_velocity(x * v0)
                .with_spin(z_spin::<D>(-v0 / R)),
        )
        .build()
        .unwrap()
}

fn position_x<D: Dim, L: ContactLaw<D>>(sim: &Simulation<D, L, VelocityVerlet<D>>) -> f64 {
    sim.particles().pos[0].component(0)
}

fn velocity_x<D: Dim, L: ContactLaw<D>>(sim: &Simulation<D, L, VelocityVerlet<D>>) -> f64 {
    sim.particles().vel[0].component(0)
}

/// Runs until the body's speed along `x` first drops below `1e-3 v0`; returns the distance
/// and the time. (Model A never comes to a true rest: `sign(w)` flips the torque every
/// step once the spin has stopped, and with velocity Verlet the two-step cycle leaves a
/// creep of the order of `mu_r g dt`, measured 1.6e-3 cm/s at dt = 1e-5 s.)
fn stop<D: Dim, L: ContactLaw<D>>(
    sim: &mut Simulation<D, L, VelocityVerlet<D>>,
    v0: f64,
) -> (f64, f64) {
    let x0 = position_x(sim);
    while velocity_x(sim) > 1e-3 * v0 {
        sim.step().unwrap();
        assert!(sim.time() < 2.0, "the body never stopped");
    }
    (position_x(sim) - x0, sim.time())
}

/// `(1 + k) v0^2 / (2 mu_r g)`.
fn stopping_distance<D: Dim>(v0: f64, mu_r: f64) -> f64 {
    (1.0 + D::INERTIA_FACTOR) * v0 * v0 / (2.0 * mu_r * G)
}

fn paper_a(mu_r: f64) -> RollingResistance<PaperLaw, ConstantTorque> {
    RollingResistance::new(PaperLaw::default(), ConstantTorque::new(mu_r).unwrap()).unwrap()
}

fn check_type_a_stopping<D: Dim>() {
    let (v0, mu_r) = (10.0, 0.1);
    let mut sim = rolling_body::<D, _>(paper_a(mu_r), v0, 0.0);
    let (s, t) = stop(&mut sim, v0);
    let want = stopping_distance::<D>(v0, mu_r);
    let t_want = v0 * (1.0 + D::INERTIA_FACTOR) / (mu_r * G);
    println!(
        "{}D type A: s = {s:.5} cm (closed form {want:.5}, {:+.2e}), t = {t:.5} s ({t_want:.5})",
        D::N,
        s / want - 1.0
    );
    assert!((s / want - 1.0).abs() < 0.01, "s = {s}, want {want}");
    assert!((t / t_want - 1.0).abs() < 0.01, "t = {t}, want {t_want}");
    // The residual creep of model A stays below 1e-3 v0 (it is O(mu_r g dt)).
    let x1 = position_x(&sim);
    sim.run_for(0.1).unwrap();
    let creep = (position_x(&sim) - x1) / 0.1;
    println!("{}D type A: residual creep {creep:.2e} cm/s", D::N);
    assert!(creep.abs() < 1e-3 * v0, "creep {creep}");
    // Without rolling resistance the same body keeps rolling.
    let mut free = rolling_body::<D, _>(PaperLaw::default(), v0, 0.0);
    free.run_for(t).unwrap();
    assert!(velocity_x(&free) > 0.99 * v0);
}

#[test]
fn type_a_disk_stops_at_the_closed_form_distance() {
    check_type_a_stopping::<D2>();
}

#[test]
fn type_a_sphere_stops_at_the_closed_form_distance() {
    check_type_a_stopping::<D3>();
}

#[test]
fn type_c_disk_stops_near_the_closed_form_distance_and_rests() {
    let (v0, mu_r) = (10.0, 0.1);
    let law = PaperLaw::default();
    let model = ElasticPlastic::new(mu_r, 0.3, law.stiffness).unwrap();
    let mut sim = rolling_body::<D2, _>(RollingResistance::new(law, model).unwrap(), v0, 0.0);
    let (s, _) = stop(&mut sim, v0);
    let want = stopping_distance::<D2>(v0, mu_r);
    println!("2D type C: s = {s:.5} cm (closed form {want:.5})");
    assert!((s / want - 1.0).abs() < 0.01, "s = {s}, want {want}");
    // Model C comes to a true rest: the spring holds, the dashpot damps the rocking.
    sim.run_for(0.1).unwrap();
    let p = sim.particles();
    let (v, w) = (p.vel[0].length(), p.spin[0].abs());
    println!("2D type C at rest: |v| = {v:.2e} cm/s, |w| = {w:.2e} rad/s");
    assert!(v < 1e-3 * v0 && w * R < 1e-3 * v0, "v = {v}, w = {w}");
}

/// Model C on a slope, with a sticking tangential spring (Cundall-Strack) so that the
/// contact point can rest.
fn slope_run(tan_theta: f64, mu_r: f64, duration: f64) -> (f64, f64) {
    let law = CundallStrack::default();
    let model = ElasticPlastic::new(mu_r, 0.3, law.stiffness).unwrap();
    let mut sim =
        rolling_body::<D2, _>(RollingResistance::new(law, model).unwrap(), 0.0, tan_theta);
    let x0 = position_x(&sim);
    sim.run_for(duration).unwrap();
    (position_x(&sim) - x0, velocity_x(&sim))
}

#[test]
fn type_c_holds_a_disk_below_the_threshold_slope() {
    // tan(theta) = 0.1 < mu_r = 0.2: held. Without rolling resistance it would roll
    // g sin(theta) t^2 / 3 = 1.3 cm in 0.2 s.
    let (x, v) = slope_run(0.1, 0.2, 0.2);
    println!("tan(theta) = 0.1, mu_r = 0.2: x = {x:.2e} cm, v = {v:.2e} cm/s after 0.2 s");
    assert!(x.abs() < 1e-3 && v.abs() < 1e-3, "x = {x}, v = {v}");
}

#[test]
fn type_c_lets_a_disk_roll_above_the_threshold_slope() {
    // tan(theta) = 0.3 > mu_r = 0.2: rolls with a = g (sin - mu_r cos) / (1 + 1/2).
    let (tan_theta, mu_r) = (0.3f64, 0.2);
    let theta = tan_theta.atan();
    let a_want = G * (theta.sin() - mu_r * theta.cos()) / 1.5;
    let (x1, v1) = slope_run(tan_theta, mu_r, 0.1);
    let (x2, v2) = slope_run(tan_theta, mu_r, 0.2);
    // Constant acceleration after a short start: from the two samples.
    let a_v = (v2 - v1) / 0.1;
    let a_x = 2.0 * x2 / (0.2 * 0.2);
    println!("tan(theta) = 0.3, mu_r = 0.2: a = {a_v:.3} (from v), {a_x:.3} (from x), closed form {a_want:.3} cm/s^2; x1 = {x1:.4}");
    assert!(
        (a_v / a_want - 1.0).abs() < 0.01,
        "a = {a_v}, want {a_want}"
    );
    assert!(
        (a_x / a_want - 1.0).abs() < 0.01,
        "a = {a_x}, want {a_want}"
    );
}

#[test]
fn rolling_couple_conserves_momentum_between_two_disks() {
    // Two free disks pressed together (no gravity), spinning in the same sense, slide on
    // each other; the couple M, -M leaves the total angular momentum and linear momentum
    // as they are with the contact-point lever arm.
    let law =
        RollingResistance::new(PaperLaw::default(), ConstantTorque::new(0.3).unwrap()).unwrap();
    let mut sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .density(RHO)
        .thickness(1.0)
        .dt(DT)
        .lever_arm(LeverArm::ContactPoint)
        .allow_initial_overlap(true)
        .particle(
            ParticleSpec::new(glam::DVec2::new(0.0, 0.0), R)
                .with_spin(50.0)
                .with_velocity(glam::DVec2::new(0.0, 1.0)),
        )
        .particle(
            ParticleSpec::new(glam::DVec2::new(0.0, 1.75 * R), 0.8 * R)
                .with_spin(-20.0)
                .with_velocity(glam::DVec2::new(0.0, -1.0)),
        )
        .build()
        .unwrap();
    let momentum = |s: &Simulation<D2, _, VelocityVerlet<D2>>| {
        let p = s.particles();
        let mut l = 0.0;
        let mut q = glam::DVec2::ZERO;
        for k in 0..2 {
            let i = 0.5 * p.mass[k] * p.radius[k] * p.radius[k];
            l += p.mass[k] * p.pos[k].perp_dot(p.vel[k]) + i * p.spin[k];
            q += p.vel[k] * p.mass[k];
        }
        (l, q)
    };
    let (l0, q0) = momentum(&sim);
    let w0 = sim.particles().spin[0] - sim.particles().spin[1];
    sim.run_for(2e-4).unwrap();
    let (l1, q1) = momentum(&sim);
    let w1 = sim.particles().spin[0] - sim.particles().spin[1];
    assert!((l1 - l0).abs() < 1e-9 * l0.abs(), "L: {l0} -> {l1}");
    assert!((q1 - q0).length() < 1e-12, "p: {q0:?} -> {q1:?}");
    // And the couple did brake the relative spin.
    assert!(w1.abs() < w0.abs(), "relative spin {w0} -> {w1}");
}

#[cfg(feature = "serde")]
#[test]
fn type_c_run_resumes_bit_for_bit_from_a_checkpoint() {
    // Mid-roll on the slope: the rolling spring is in the saved contact history.
    let law = CundallStrack::default();
    let model = ElasticPlastic::new(0.2, 0.3, law.stiffness).unwrap();
    let law = RollingResistance::new(law, model).unwrap();
    let mut a = rolling_body::<D2, _>(law, 1.0, 0.1);
    a.run_for(0.01).unwrap();
    let bytes = a.checkpoint_bytes().unwrap();
    let mut b = Simulation::<D2, _, _>::load_checkpoint(
        &mut bytes.as_slice(),
        law,
        VelocityVerlet::new(),
        NoBreakage,
    )
    .unwrap();
    a.run_for(0.01).unwrap();
    b.run_for(0.01).unwrap();
    assert_eq!(a.particles().pos, b.particles().pos);
    assert_eq!(a.particles().spin, b.particles().spin);
    assert_ne!(a.wall_contacts()[0].history.rolling, 0.0);
    // Other rolling parameters are refused at restore.
    let other = RollingResistance::new(
        CundallStrack::default(),
        ElasticPlastic::new(0.3, 0.3, 8e6).unwrap(),
    )
    .unwrap();
    assert!(Simulation::<D2, _, _>::load_checkpoint(
        &mut bytes.as_slice(),
        other,
        VelocityVerlet::new(),
        NoBreakage
    )
    .is_err());
}

#[test]
fn rotating_cylinder_takes_the_reaction_couple_and_draws_its_power() {
    // A disk at rest at the bottom of a drum (analytic cylinder, M = 1 cm) turning at
    // Omega = 2 rad/s, frictionless in sliding (mu = 0), model A: the relative spin is
    // -Omega, so the couple on the disk is +mu_r R F_N; the drum takes -M (its normal
    // force passes through the axis) and draws the power M Omega.
    let (mu_r, omega) = (0.2, 2.0);
    let law = PaperLaw {
        mu: 0.0,
        ..PaperLaw::default()
    };
    let law = RollingResistance::new(law, ConstantTorque::new(mu_r).unwrap()).unwrap();
    let m = RHO * D2::volume(R, 1.0);
    let overlap = m * G / 8.0e6;
    let drum = Cylinder::<D2>::new(glam::DVec2::ZERO, 1.0)
        .unwrap()
        .rotating(omega, 0.0)
        .unwrap();
    let sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .density(RHO)
        .thickness(1.0)
        .gravity(glam::DVec2::new(0.0, -G))
        .dt(DT)
        .allow_initial_overlap(true)
        .wall(drum)
        .particle(ParticleSpec::new(
            glam::DVec2::new(0.0, -1.0 + R - overlap),
            R,
        ))
        .build()
        .unwrap();
    let f_n = 8.0e6 * overlap;
    let couple = mu_r * R * f_n;
    let tau = sim.particles().torque[0];
    assert!(
        (tau - couple).abs() < 1e-9 * couple,
        "torque {tau}, want {couple}"
    );
    let load = grist::boundary::wall_load(&sim, 0, glam::DVec2::ZERO).unwrap();
    assert!((load.torque + couple).abs() < 1e-9 * couple, "{load:?}");
    assert!(
        (load.power - couple * omega).abs() < 1e-9 * couple * omega,
        "{load:?}"
    );
}

#[test]
fn driven_group_takes_the_reaction_couple() {
    // The same disk on a fixed bar of driven disks: the bar's load carries -M through the
    // reaction torques the engine accumulates on its members.
    let law = PaperLaw {
        mu: 0.0,
        ..PaperLaw::default()
    };
    let law = RollingResistance::new(law, ConstantTorque::new(0.2).unwrap()).unwrap();
    let mut b = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .density(RHO)
        .thickness(1.0)
        .dt(DT)
        .allow_initial_overlap(true);
    let bar = vec![b.push_particle(ParticleSpec::new(glam::DVec2::ZERO, R))];
    let sim = b
        .driven_group(bar, Motion::Fixed)
        .particle(ParticleSpec::new(glam::DVec2::new(0.0, 1.9 * R), R).with_spin(-5.0))
        .build()
        .unwrap();
    let p = sim.particles();
    let couple = 0.2 * 0.5 * R * 8.0e6 * 0.1 * R; // mu_r R_eff F_N against w < 0
    assert!(
        (p.torque[1] - couple).abs() < 1e-9 * couple,
        "{:?}",
        p.torque
    );
    let load = grist::boundary::group_load(&sim, 0, glam::DVec2::ZERO).unwrap();
    assert!((load.torque + couple).abs() < 1e-9 * couple, "{load:?}");
}
