//! Conservation laws in clouds: momentum (exact), angular momentum (exact with the contact
//! point lever arm, off by the predicted torque imbalance with the radius lever arm), and
//! the energy error of the elastic law per integrator.
mod common;

use common::*;
use grist::prelude::*;
use rand::{Rng, SeedableRng};

/// A converging cloud of `n` polydisperse bodies (radii in [0.05, 0.11] cm) on a jittered
/// grid with spacing 0.25 cm, random velocities plus an inward drift, random spins.
fn cloud<D: Dim>(n: usize, seed: u64) -> Vec<ParticleSpec<D>> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let side = (n as f64).powf(1.0 / D::N as f64).ceil() as usize;
    let mut out = Vec::new();
    let spacing = 0.25;
    let centre = (side as f64 - 1.0) * 0.5 * spacing;
    'outer: for k in 0.. {
        let mut idx = k;
        let mut c = [0.0; 3];
        for slot in c.iter_mut().take(D::N) {
            *slot = (idx % side) as f64 * spacing - centre + rng.random_range(-0.01..0.01);
            idx /= side;
        }
        let x = D::Vector::from_components(&c);
        let v: Vec<f64> = (0..D::N).map(|_| rng.random_range(-10.0..10.0)).collect();
        let w: Vec<f64> = (0..3).map(|_| rng.random_range(-50.0..50.0)).collect();
        let r = rng.random_range(0.05..0.11);
        let vel = D::Vector::from_components(&v) - x * 20.0;
        out.push(
            ParticleSpec::new(x, r)
                .with_velocity(vel)
                .with_spin(D::Angular::from_components(&w)),
        );
        if out.len() == n {
            break 'outer;
        }
    }
    out
}

fn momentum_scale<D: Dim>(p: &grist::Particles<D>) -> f64 {
    (0..p.len()).map(|i| p.mass[i] * p.vel[i].length()).sum()
}

fn angular_scale<D: Dim>(p: &grist::Particles<D>) -> f64 {
    (0..p.len())
        .map(|i| p.mass[i] * p.vel[i].length() * p.pos[i].length())
        .sum()
}

/// Runs the cloud; returns (collisions seen, max |dP| / scale, max |dL| / scale).
fn closed_cloud<D: Dim, L: ContactLaw<D>, I: Integrator<D>>(
    law: L,
    integ: I,
    lever: LeverArm,
) -> (usize, f64, f64) {
    let mut sim = Simulation::<D, _, _>::builder(law, integ)
        .particles(cloud::<D>(64, 7))
        .lever_arm(lever)
        .build()
        .unwrap();
    let p0 = sim.particles().momentum();
    let l0 = sim.particles().angular_momentum();
    let ps = momentum_scale(sim.particles());
    let ls = angular_scale(sim.particles());
    let (mut dp, mut dl, mut contacts) = (0.0f64, 0.0f64, 0usize);
    let steps = (0.02 / sim.dt()).ceil() as u64;
    for _ in 0..steps {
        sim.step().unwrap();
        contacts += sim
            .neighbor_list()
            .pairs()
            .iter()
            .filter(|e| e.touching)
            .count();
        dp = dp.max((sim.particles().momentum() - p0).length() / ps);
        dl = dl.max((sim.particles().angular_momentum() - l0).length() / ls);
    }
    (contacts, dp, dl)
}

/// 5000 bodies span two owner chunks of the force loop (4096 dense indices each, see
/// `src/sim/owned.rs`): pairs across the chunk boundary get their reaction in a second pass
/// (parallel build). Momentum and angular momentum (contact-point lever arm) are kept to
/// rounding, with a memoryless and a history law, so no reaction is lost or doubled.
#[test]
fn momentum_is_exact_across_owner_chunks() {
    fn check<L: ContactLaw<D2>>(law: L) {
        let mut sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
            .particles(cloud::<D2>(5000, 11))
            .lever_arm(LeverArm::ContactPoint)
            .build()
            .unwrap();
        let p0 = sim.particles().momentum();
        let l0 = sim.particles().angular_momentum();
        let ps = momentum_scale(sim.particles());
        let ls = angular_scale(sim.particles());
        let mut across = 0usize;
        let steps = (0.02 / sim.dt()).ceil() as u64;
        for _ in 0..steps {
            sim.step().unwrap();
            across += sim
                .neighbor_list()
                .pairs()
                .iter()
                .filter(|e| e.touching && e.i / 4096 != e.j / 4096)
                .count();
        }
        let dp = (sim.particles().momentum() - p0).length() / ps;
        let dl = (sim.particles().angular_momentum() - l0).length() / ls;
        assert!(
            across > 1000,
            "too few contacts across the chunks: {across}"
        );
        assert!(dp < 1e-14, "relative momentum error {dp:.2e}");
        assert!(dl < 1e-13, "relative angular momentum error {dl:.2e}");
    }
    check(PaperLaw::default());
    check(CundallStrack::default());
}

#[test]
fn momentum_is_exact_in_a_closed_cloud() {
    macro_rules! check {
        ($d:ty, $law:expr, $integ:expr) => {{
            let (contacts, dp, _) = closed_cloud::<$d, _, _>($law, $integ, LeverArm::Radius);
            assert!(contacts > 5000, "too few contacts: {contacts}");
            assert!(
                dp < 1e-14,
                "{}: relative momentum error {dp:.2e}",
                stringify!($integ)
            );
        }};
    }
    check!(D2, PaperLaw::default(), Gear6::new());
    check!(D2, PaperLaw::default(), VelocityVerlet::new());
    check!(D2, PaperLaw::default(), SymplecticEuler);
    check!(D2, CundallStrack::default(), Gear6::new());
    check!(D3, PaperLaw::default(), Gear6::new());
    check!(D3, CundallStrack::default(), VelocityVerlet::new());
    check!(D3, PaperLaw::default(), SymplecticEuler);
}

#[test]
fn angular_momentum_with_contact_point_lever_arm() {
    // Verlet and Euler conserve the discrete angular momentum exactly when every force
    // evaluation is torque-free (lever arms summing to |r_ij|); Gear's Taylor predictor is
    // linear in (x, v), not in x x v, so it conserves L only to its truncation error.
    macro_rules! check {
        ($d:ty, $law:expr, $integ:expr, $tol:expr) => {{
            let (_, _, exact) = closed_cloud::<$d, _, _>($law, $integ, LeverArm::ContactPoint);
            let (_, _, paper) = closed_cloud::<$d, _, _>($law, $integ, LeverArm::Radius);
            println!(
                "{} {}: max |dL|/L contact point {exact:.2e}, radius {paper:.2e}",
                stringify!($d),
                stringify!($integ)
            );
            assert!(exact < $tol, "{}: {exact:.2e}", stringify!($integ));
            assert!(
                paper > 100.0 * exact.max(1e-15),
                "radius lever: {paper:.2e}"
            );
        }};
    }
    check!(D2, PaperLaw::default(), VelocityVerlet::new(), 2e-13);
    check!(D2, PaperLaw::default(), SymplecticEuler, 2e-13);
    check!(D2, CundallStrack::default(), VelocityVerlet::new(), 2e-13);
    check!(D3, PaperLaw::default(), VelocityVerlet::new(), 2e-13);
    check!(D3, CundallStrack::default(), SymplecticEuler, 2e-13);
    check!(D2, PaperLaw::default(), Gear6::new(), 1e-8);
    check!(D3, PaperLaw::default(), Gear6::new(), 1e-8);
}

/// `int xi |F_N| dt` over the literal law's head-on contact (closed-form trajectory,
/// Simpson's rule).
fn xi_abs_force_integral(law: &PaperLaw, m_eff: f64, v: f64) -> f64 {
    let beta = 0.5 * law.gamma_n;
    let w0sq = law.stiffness / m_eff;
    let w = (w0sq - beta * beta).sqrt();
    let tc = std::f64::consts::PI / w;
    let f = |t: f64| {
        let e = (-beta * t).exp();
        let xi = v / w * e * (w * t).sin();
        let xid = v / w * e * (w * (w * t).cos() - beta * (w * t).sin());
        xi * (m_eff * (w0sq * xi + 2.0 * beta * xid)).abs()
    };
    let n = 20_000;
    let h = tc / n as f64;
    let mut s = f(0.0) + f(tc);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Head-on impact of a fast-spinning body on an equal body at rest: gross sliding with
/// `|F_T| = mu |F_N|` throughout. With the lever arm `R` each evaluation leaves the torque
/// `-xi n x F_T` unbalanced, so `Delta L_z = -mu int xi |F_N| dt` (MODEL.md section 1);
/// with the contact-point lever arm `Delta L = 0`.
fn spinning_impact<D: Dim>(lever: LeverArm) -> (f64, f64, f64) {
    // small tangential impulse: the normal stays along y to 1e-4
    let law = PaperLaw {
        mu: 0.1,
        ..PaperLaw::default()
    };
    let (r, v, spin) = (0.1, 10.0, 200.0);
    let m = 2.5 * D::volume(r, 1.0);
    let m_eff = 0.5 * m;
    let tc = closed_form_tc(&law, m_eff);
    let h = tc / 400.0;
    let up = D::unit(1);
    let w = D::Angular::from_components(&[0.0, 0.0, spin][3 - D::Angular::COMPONENTS..]);
    let mut sim = Simulation::<D, _, _>::builder(law, VelocityVerlet::new())
        .dt(h)
        .lever_arm(lever)
        .particle(
            ParticleSpec::new(up * (2.0 * r + 0.3 * h * v), r)
                .with_velocity(up * -v)
                .with_spin(w),
        )
        .particle(ParticleSpec::new(D::Vector::ZERO, r))
        .build()
        .unwrap();
    let l0 = impact::z_of(sim.particles().angular_momentum());
    sim.run_for(2.0 * tc).unwrap();
    let p = sim.particles();
    // still sliding: the slip R (w1 + w2) has not reversed
    let slip = r * (impact::z_of(p.spin[0]) + impact::z_of(p.spin[1]));
    assert!(slip > 0.0, "slip reversed");
    let dl = impact::z_of(p.angular_momentum()) - l0;
    let predicted = -law.mu * xi_abs_force_integral(&law, m_eff, v);
    (dl, predicted, l0)
}

fn closed_form_tc(law: &PaperLaw, m_eff: f64) -> f64 {
    grist::contact::closed_form::contact_time_literal(law.stiffness, law.gamma_n, m_eff)
}

#[test]
fn angular_momentum_loss_with_radius_lever_arm_is_predicted() {
    for dim in [2, 3] {
        let (dl, pred, l0) = if dim == 2 {
            spinning_impact::<D2>(LeverArm::Radius)
        } else {
            spinning_impact::<D3>(LeverArm::Radius)
        };
        println!(
            "{dim}D radius lever: Delta L = {dl:.5e} (relative {:.2e}), predicted {pred:.5e}",
            dl / l0
        );
        assert!(
            (dl / pred - 1.0).abs() < 1e-3,
            "{dim}D: Delta L {dl:.5e}, predicted {pred:.5e}"
        );
        let (dl, _, l0) = if dim == 2 {
            spinning_impact::<D2>(LeverArm::ContactPoint)
        } else {
            spinning_impact::<D3>(LeverArm::ContactPoint)
        };
        assert!((dl / l0).abs() < 1e-14, "{dim}D contact point: {dl:.3e}");
    }
}

/// Elastic dense cloud in a box of plane walls, run for `duration` at `spc` steps per
/// contact: returns (max |E - E0| / E0, drift), the drift being the least-squares slope of
/// (E - E0) / E0 against time times the duration (the part of the error that grows).
fn elastic_box<D: Dim, I: Integrator<D>>(
    integ: I,
    spc: f64,
    duration: f64,
    lattice: bool,
) -> (f64, f64) {
    let law = PaperLaw::elastic(8.0e6);
    let (specs, half) = if lattice {
        compressed_lattice::<D>()
    } else {
        let specs: Vec<ParticleSpec<D>> = cloud::<D>(64, 11)
            .into_iter()
            .map(|s| {
                let v = s.velocity + s.position * 20.0; // drop the inward drift
                s.with_velocity(v).with_spin(D::Angular::ZERO)
            })
            .collect();
        let half = 0.25 * ((specs.len() as f64).powf(1.0 / D::N as f64).ceil()) * 0.5 + 0.02;
        (specs, half)
    };
    let mut b = Simulation::<D, _, _>::builder(law, integ)
        .particles(specs)
        .allow_initial_overlap(lattice)
        .steps_per_contact(spc);
    for k in 0..D::N {
        let e = D::unit(k);
        b = b
            .wall(Plane::new(e * -half, e).unwrap())
            .wall(Plane::new(e * half, e * -1.0).unwrap());
    }
    let mut sim = b.build().unwrap();
    let e0 = sim.total_energy();
    let steps = (duration / sim.dt()).ceil() as u64;
    let mut max = 0.0f64;
    let (mut st, mut se, mut stt, mut ste, mut k) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for s in 0..steps {
        sim.step().unwrap();
        if s % 4 == 0 {
            let err = (sim.total_energy() - e0) / e0;
            let t = sim.time();
            max = max.max(err.abs());
            st += t;
            se += err;
            stt += t * t;
            ste += t * err;
            k += 1.0;
        }
    }
    let slope = (k * ste - st * se) / (k * stt - st * st);
    (max, slope * duration)
}

/// A cubic lattice of equal bodies (R = 0.1 cm) pre-compressed by 1e-4 cm per contact
/// between the walls, with thermal velocities small enough that no contact ever opens: a
/// smooth conservative system.
fn compressed_lattice<D: Dim>() -> (Vec<ParticleSpec<D>>, f64) {
    let side: usize = if D::N == 2 { 6 } else { 3 };
    let (r, overlap) = (0.1, 1e-4);
    let spacing = 2.0 * r - overlap;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let total = side.pow(D::N as u32);
    let centre = (side as f64 - 1.0) * 0.5 * spacing;
    let mut out = Vec::new();
    for k in 0..total {
        let mut idx = k;
        let mut c = [0.0; 3];
        for slot in c.iter_mut().take(D::N) {
            *slot = (idx % side) as f64 * spacing - centre;
            idx /= side;
        }
        let v: Vec<f64> = (0..D::N).map(|_| rng.random_range(-0.2..0.2)).collect();
        out.push(
            ParticleSpec::new(D::Vector::from_components(&c), r)
                .with_velocity(D::Vector::from_components(&v)),
        );
    }
    (out, centre + r - 0.5 * overlap)
}

/// Elastic law (`gamma = mu = 0`), largest relative energy error over a fixed simulated time
/// at 25/50/100/200 steps per contact.
///
/// - Dense collisional cloud (64 polydisperse bodies in a box of walls, 0.01 s): every
///   contact opens and closes with a kink in the force, which limits all integrators to the
///   order of their treatment of that kink: Gear6 2, velocity Verlet 2, Euler 1 (measured
///   2.00/2.20/1.00 in 2D, 2.21/2.10/1.00 in 3D).
/// - Pre-compressed lattice (no contact ever opens: smooth forces, 0.02 s): velocity Verlet's
///   and Euler's errors oscillate without drift (least-squares drift below 2 % of the largest
///   error); Gear6 drifts (the drift is 17 % of the error at 25 steps per contact in 2D, and
///   converges at high order, about 4.5-5, while the oscillating part converges at second
///   order).
///
/// `cargo test --release --all-features --test conservation -- --nocapture` prints the table.
#[test]
fn elastic_cloud_energy_error_orders() {
    let ns = [25.0, 50.0, 100.0, 200.0];
    macro_rules! series {
        ($d:ty, $integ:expr, $lattice:expr) => {{
            let t = if $lattice { 0.02 } else { 0.01 };
            let rows: Vec<_> = ns
                .iter()
                .map(|&n| elastic_box::<$d, _>($integ, n, t, $lattice))
                .collect();
            let maxes: Vec<f64> = rows.iter().map(|r| r.0).collect();
            let drifts: Vec<f64> = rows.iter().map(|r| r.1).collect();
            let p = order(&ns, &maxes);
            println!(
                "{} {} {}: max |dE|/E {} (order {p:.2}); drift {} (order {:.2})",
                if $lattice { "lattice" } else { "cloud" },
                stringify!($d),
                stringify!($integ),
                maxes
                    .iter()
                    .map(|x| format!("{x:.2e}"))
                    .collect::<Vec<_>>()
                    .join(" "),
                drifts
                    .iter()
                    .map(|x| format!("{x:+.2e}"))
                    .collect::<Vec<_>>()
                    .join(" "),
                order(&ns, &drifts),
            );
            (p, maxes, drifts)
        }};
    }
    // Collisional clouds: orders.
    for (p, want) in [
        (series!(D2, Gear6::new(), false).0, 2.0),
        (series!(D2, VelocityVerlet::new(), false).0, 2.0),
        (series!(D2, SymplecticEuler, false).0, 1.0),
        (series!(D3, Gear6::new(), false).0, 2.0),
        (series!(D3, VelocityVerlet::new(), false).0, 2.0),
        (series!(D3, SymplecticEuler, false).0, 1.0),
    ] {
        assert!(
            (p - want).abs() <= 0.3,
            "cloud order {p:.2}, expected {want}"
        );
    }
    // Lattices: which error oscillates and which drifts.
    let no_drift = |(p, maxes, drifts): (f64, Vec<f64>, Vec<f64>), want: f64| {
        assert!(
            (p - want).abs() <= 0.3,
            "lattice order {p:.2}, expected {want}"
        );
        for (m, d) in maxes.iter().zip(&drifts) {
            assert!(d.abs() < 0.02 * m, "drift {d:.2e} against error {m:.2e}");
        }
    };
    no_drift(series!(D2, VelocityVerlet::new(), true), 2.0);
    no_drift(series!(D3, VelocityVerlet::new(), true), 2.0);
    no_drift(series!(D2, SymplecticEuler, true), 1.0);
    no_drift(series!(D3, SymplecticEuler, true), 1.0);
    for (_, maxes, drifts) in [
        series!(D2, Gear6::new(), true),
        series!(D3, Gear6::new(), true),
    ] {
        assert!(
            drifts[0].abs() > 0.1 * maxes[0],
            "Gear should drift at 25 steps"
        );
        let pd = order(&ns, &drifts);
        assert!(pd > 4.0, "Gear drift order {pd:.2}");
    }
}
