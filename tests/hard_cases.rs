//! Numerical stability on hard cases (issue 5, part B). Every test states the expected
//! behaviour and asserts it. Paper parameters in CGS units (Y = 8e6 g s^-2,
//! gamma_N = 800 s^-1, gamma_T = 3000 s^-1, mu = 0.5, rho = 2.5 g cm^-3) unless stated.
//! The long runs (1e6-step drum) live in `examples/long_run.rs`.

use glam::DVec2;
use grist::contact::{ContactTimescale, TouchResolved};
use grist::frame::Partner;
use grist::integrate::{GEAR6_DAMPING_H_RATE, GEAR6_STABILITY_OMEGA_H};
use grist::prelude::*;
use grist::Cylinder;

const R: f64 = 0.1;
const Y: f64 = 8.0e6;
const G: f64 = 981.0;

fn disk_mass(r: f64) -> f64 {
    2.5 * std::f64::consts::PI * r * r
}

/// A law that hides its stiffness and damping from the builder (it reports a contact 1e6
/// times softer and no dashpots), so that a test can run beyond the integrator's stability
/// bound and see what happens there.
#[derive(Clone, Debug)]
struct Unchecked<L>(L);

impl<L: ContactLaw<D2>> ContactLaw<D2> for Unchecked<L> {
    type History = L::History;
    fn force(&self, g: &ContactGeometry<D2>, h: &mut L::History) -> ContactForce<D2> {
        self.0.force(g, h)
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let t = self.0.timescale(m_eff);
        ContactTimescale {
            contact_time: t.contact_time * 1e3,
            omega0: t.omega0 * 1e-3,
        }
    }
    fn stored_energy(&self, g: &ContactGeometry<D2>, h: &L::History) -> f64 {
        self.0.stored_energy(g, h)
    }
}

fn law(gamma_n: f64, gamma_t: f64, mu: f64) -> PaperLaw {
    PaperLaw {
        stiffness: Y,
        gamma_n,
        gamma_t,
        mu,
        normal_mode: NormalMode::Literal,
    }
}

// ---------------------------------------------------------------- stability limits

/// A disk held between a floor and a ceiling, each doubled (stiffness 4 Y on mass m,
/// always in contact), displaced by 1e-5 cm: the amplitude ratio (largest displacement in
/// the last 2000 of 20000 steps over that in the first 2000) at `omega h`. The law's
/// damping `gamma_n` gives the relative rate `c / m = 4 gamma_n`.
fn spring_mode_growth<I: Integrator<D2>>(integ: I, gamma_n: f64, omega_h: f64) -> f64 {
    let m = disk_mass(R);
    let omega = (4.0 * Y / m).sqrt();
    let pre = 0.004;
    let top = 2.0 * R - 2.0 * pre;
    let mut sim = Simulation::<D2, _, _>::builder(Unchecked(law(gamma_n, 0.0, 0.0)), integ)
        .dt(omega_h / omega)
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::new(0.0, top), -DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::new(0.0, top), -DVec2::Y).unwrap())
        .particle(ParticleSpec::new(DVec2::new(0.0, R - pre + 1e-5), R))
        .allow_initial_overlap(true) // resting in the wall on purpose
        .build()
        .unwrap();
    let (mut first, mut last) = (0.0f64, 0.0f64);
    let n = 20_000;
    for k in 0..n {
        match sim.step() {
            Ok(()) => {}
            Err(StepError::NonFinite { .. }) => return f64::INFINITY,
            Err(e) => panic!("unexpected error {e}"),
        }
        let a = (sim.particles().pos[0].y - (R - pre)).abs();
        if a > 1e-2 {
            return f64::INFINITY; // left the walls: exploded
        }
        if k < 2000 {
            first = first.max(a);
        }
        if k >= n - 2000 {
            last = last.max(a);
        }
    }
    last / first
}

/// Expected: velocity Verlet and semi-implicit Euler are stable up to `omega h = 2` on an
/// undamped contact and explode just beyond; Gear 6 is stable below its constant
/// `GEAR6_STABILITY_OMEGA_H` = 0.32 and grows between 0.35 and 0.58 (the constant was 0.58,
/// measured only on short runs; here the amplitude grows more than 10x in 20000 steps at 0.5).
#[test]
fn undamped_spring_mode_limits() {
    for (name, below, beyond) in [
        (
            "verlet",
            spring_mode_growth(VelocityVerlet::<D2>::new(), 0.0, 1.98),
            spring_mode_growth(VelocityVerlet::<D2>::new(), 0.0, 2.04),
        ),
        (
            "euler",
            spring_mode_growth(SymplecticEuler, 0.0, 1.98),
            spring_mode_growth(SymplecticEuler, 0.0, 2.04),
        ),
    ] {
        assert!(below < 1.01, "{name}: growth {below} below the limit");
        assert!(beyond > 1e3, "{name}: growth {beyond} beyond the limit");
    }
    let below = spring_mode_growth(Gear6::<D2>::new(), 0.0, 0.98 * GEAR6_STABILITY_OMEGA_H);
    assert!(below < 1.01, "gear6 at 0.98 x limit: growth {below}");
    let old = spring_mode_growth(Gear6::<D2>::new(), 0.0, 0.5);
    assert!(old > 10.0, "gear6 at omega h = 0.5: growth {old}");
}

/// Expected: with the dashpot the spring mode stays stable at the builder's combined bound
/// `1 / (1 / h_spring + 1 / h_damping)` for damping ratios from 0.04 to 1.6, for every
/// integrator; and Gear 6 becomes unstable at `h c / m` about 0.16 once damping dominates
/// (damping ratio 1.6, just beyond the damping bound).
#[test]
fn damped_spring_mode_limits() {
    let m = disk_mass(R);
    let omega = (4.0 * Y / m).sqrt();
    fn check<I: Integrator<D2>>(integ: I, omega: f64) {
        for gamma_n in [400.0, 2000.0, 8000.0, 16000.0] {
            let rate = 4.0 * gamma_n;
            let h = 1.0 / (1.0 / integ.stability_limit(omega) + 1.0 / integ.damping_limit(rate));
            let growth = spring_mode_growth(integ.clone(), gamma_n, omega * h);
            assert!(
                growth < 1.01,
                "{} gamma_n = {gamma_n}: growth {growth} at the combined bound",
                integ.name()
            );
        }
    }
    check(Gear6::<D2>::new(), omega);
    check(VelocityVerlet::<D2>::new(), omega);
    check(SymplecticEuler, omega);
    // Gear: damping ratio 64000 / (2 * 20186) = 1.6; measured boundary h c/m = 0.164.
    let rate = 4.0 * 16000.0;
    let beyond = spring_mode_growth(Gear6::<D2>::new(), 16000.0, omega * 0.19 / rate);
    assert!(
        beyond > 1e3,
        "gear6 beyond the damping bound: growth {beyond}"
    );
}

/// A disk resting on the floor with viscous friction that never reaches the Coulomb cap
/// (mu = 1e9): its slip relaxes at 3 gamma_T. Returns slip(2000 steps) / slip(0) at
/// `h * 3 gamma_T = h_rate`, with h = 1e-5 s (the normal contact is far from its bound).
fn slip_mode_growth<I: Integrator<D2>>(integ: I, h_rate: f64) -> f64 {
    let dt = 1e-5;
    let m = disk_mass(R);
    let xi = m * G / Y;
    let mut sim =
        Simulation::<D2, _, _>::builder(Unchecked(law(800.0, h_rate / (3.0 * dt), 1e9)), integ)
            .dt(dt)
            .gravity(DVec2::new(0.0, -G))
            .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
            .particle(ParticleSpec::new(DVec2::new(0.0, R - xi), R).with_velocity(DVec2::X * 1e-3))
            .allow_initial_overlap(true) // resting in the wall on purpose
            .build()
            .unwrap();
    let slip = |s: &Simulation<D2, Unchecked<PaperLaw>, I>| {
        let p = s.particles();
        (p.vel[0].x + p.spin[0] * R).abs()
    };
    let s0 = slip(&sim);
    for _ in 0..2000 {
        if sim.step().is_err() {
            return f64::INFINITY;
        }
    }
    slip(&sim) / s0
}

/// Expected: the viscous slip mode (rate 3 gamma_T for disks) is stable below each
/// integrator's `damping_limit` and unstable at 1.1 x the measured boundary (Gear 6: 0.164,
/// velocity Verlet: 1.0, semi-implicit Euler: 2.0, in units of `h * rate`). With the paper's
/// gamma_T = 3000 s^-1 this caps Gear 6 at dt = 1.67e-5 s, i.e. about 13 steps per contact
/// of two R = 0.1 cm disks: below that the friction chatters.
#[test]
fn viscous_slip_mode_limits() {
    fn check<I: Integrator<D2>>(integ: I, boundary: f64) {
        let stated = integ.damping_limit(1.0);
        assert!(stated < boundary, "{}: stated {stated}", integ.name());
        let below = slip_mode_growth(integ.clone(), 0.98 * stated);
        let beyond = slip_mode_growth(integ.clone(), 1.1 * boundary);
        assert!(below < 1.0, "{}: growth {below} below", integ.name());
        assert!(beyond > 1e3, "{}: growth {beyond} beyond", integ.name());
    }
    check(Gear6::<D2>::new(), 0.164);
    check(VelocityVerlet::<D2>::new(), 1.0);
    check(SymplecticEuler, 2.0);
    assert_eq!(
        <Gear6<D2> as Integrator<D2>>::damping_limit(&Gear6::new(), 1.0),
        GEAR6_DAMPING_H_RATE
    );
}

/// Expected: the builder accepts dt at 0.99 x `stability_limit()` and refuses 1.01 x with
/// `ConfigError::TimeStepTooLarge` carrying that limit; `set_dt` does the same. For the
/// paper's law the binding mode of Gear 6 is the viscous slip (0.15 / (3 gamma_T)).
#[test]
fn builder_refuses_dt_beyond_the_limit() {
    fn check<I: Integrator<D2>>(integ: I) {
        let scene = |dt: Option<f64>| {
            let mut b = Simulation::<D2, _, _>::builder(PaperLaw::default(), integ.clone())
                .particle(ParticleSpec::new(DVec2::new(-0.2, 0.0), R))
                .particle(ParticleSpec::new(DVec2::new(0.2, 0.0), R));
            if let Some(dt) = dt {
                b = b.dt(dt);
            }
            b.build()
        };
        let limit = scene(None).unwrap().stability_limit();
        assert!(scene(Some(0.99 * limit)).is_ok());
        match scene(Some(1.01 * limit)) {
            Err(ConfigError::TimeStepTooLarge { limit: l, .. }) => assert_eq!(l, limit),
            other => panic!("{}: expected TimeStepTooLarge, got {other:?}", integ.name()),
        }
        let mut sim = scene(None).unwrap();
        assert!(matches!(
            sim.set_dt(1.01 * limit),
            Err(ConfigError::TimeStepTooLarge { .. })
        ));
        assert!(sim.set_dt(0.99 * limit).is_ok());
    }
    check(Gear6::<D2>::new());
    check(VelocityVerlet::<D2>::new());
    check(SymplecticEuler);
    let sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::<D2>::new())
        .particle(ParticleSpec::new(DVec2::ZERO, R))
        .build()
        .unwrap();
    let expect = GEAR6_DAMPING_H_RATE / (3.0 * 3000.0);
    assert!((sim.stability_limit() / expect - 1.0).abs() < 1e-12);
}

/// Expected: beyond the limit (hidden from the builder) an undamped run does not go on
/// silently: the amplitude explodes within a few steps and the run stops with a named
/// error once the disk penetrates a wall by more than its radius
/// (`StepError::WallPenetration`, a guard added for this case; before it, the disk rattled
/// between the walls at some 500 cm/s for ever, from rest, without any error). Since
/// issue 10 the step guard usually names it first (`StepError::TooFast`: 0.076 cm per step
/// at 616 cm/s, more than half the radius, at step 7).
#[test]
fn run_beyond_the_limit_stops_with_a_named_error() {
    let m = disk_mass(R);
    let omega = (4.0 * Y / m).sqrt();
    let top = 2.0 * R - 0.008;
    let mut sim =
        Simulation::<D2, _, _>::builder(Unchecked(law(0.0, 0.0, 0.0)), VelocityVerlet::<D2>::new())
            .dt(2.5 / omega)
            .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
            .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
            .wall(Plane::new(DVec2::new(0.0, top), -DVec2::Y).unwrap())
            .wall(Plane::new(DVec2::new(0.0, top), -DVec2::Y).unwrap())
            .particle(ParticleSpec::new(DVec2::new(0.0, R - 0.004 + 1e-5), R))
            .allow_initial_overlap(true) // resting in the wall on purpose
            .build()
            .unwrap();
    let err = sim.run_steps(100_000).unwrap_err();
    assert!(
        matches!(
            err,
            StepError::WallPenetration { particle, .. }
                | StepError::NonFinite { particle, .. }
                | StepError::TooFast { particle, .. }
                if particle == ParticleId(0)
        ),
        "{err}"
    );
}

// ---------------------------------------------------------------- extreme ratios

/// Head-on impact of two free disks; returns (e_n measured / closed form - 1, relative
/// momentum error).
fn head_on_pair(r1: f64, rho1: f64, r2: f64, rho2: f64) -> (f64, f64) {
    let v = 10.0;
    let b = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::<D2>::new())
        .density(rho1);
    let (b, heavy) = b.material(rho2);
    let mut sim = b
        .particle(ParticleSpec::new(DVec2::new(-r1 - 1e-3, 0.0), r1).with_velocity(DVec2::X * v))
        .particle(ParticleSpec::new(DVec2::new(r2, 0.0), r2).with_material(heavy))
        .build()
        .unwrap();
    let p0 = sim.particles().momentum();
    let (m1, m2) = (sim.particles().mass[0], sim.particles().mass[1]);
    let m_eff = m1 * m2 / (m1 + m2);
    let law = PaperLaw::default();
    let tc = <PaperLaw as ContactLaw<D2>>::timescale(&law, m_eff).contact_time;
    sim.run_for(3.0 * tc + 2e-3 / v).unwrap();
    let p = sim.particles();
    assert!(
        p.pos[1].x - p.pos[0].x > r1 + r2,
        "still in contact after 3 t_c"
    );
    let e = (p.vel[1].x - p.vel[0].x) / v;
    let e_ref = grist::contact::closed_form::restitution_literal(Y, 800.0, m_eff);
    let dp = (p.momentum() - p0).length() / p0.length();
    (e / e_ref - 1.0, dp)
}

/// Expected: a light grain against a 400x heavier disk (radius ratio 1:20) and a grain
/// against an equal-size disk 1000x denser (mass ratio 1:1000) rebound with the closed-form
/// restitution of their effective mass (first-order error, about 0.1 / n at the default 50+
/// steps per contact: tolerance 1 %), momentum conserved to rounding, no NaN.
#[test]
fn mass_ratio_1_to_1000_and_radius_ratio_1_to_20() {
    let (de, dp) = head_on_pair(0.01, 2.5, 0.2, 2.5);
    assert!(de.abs() < 1e-2 && dp < 1e-12, "radius 1:20: {de} {dp}");
    let (de, dp) = head_on_pair(R, 0.0025, R, 2.5);
    assert!(de.abs() < 1e-2 && dp < 1e-12, "mass 1:1000: {de} {dp}");
    let (de, dp) = head_on_pair(R, 2.5, R, 0.0025);
    assert!(de.abs() < 1e-2 && dp < 1e-12, "mass 1000:1: {de} {dp}");
}

/// Expected: the mass-proportional dashpot `m_eff gamma_N` overdamps heavy contacts: a
/// 1000x denser R = 0.1 cm disk (m = 78.5 g, omega0 = 319 rad/s < gamma_N / 2 = 400 s^-1)
/// is refused by the builder with `InvalidParameter { name: "gamma_n" }` rather than run with
/// a contact that never rebounds (the check assumes the heaviest particle may meet a wall).
#[test]
fn overdamped_heavy_contact_is_refused() {
    let b = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::<D2>::new());
    let (b, heavy) = b.material(2500.0);
    let r = b
        .particle(ParticleSpec::new(DVec2::ZERO, R).with_material(heavy))
        .build();
    assert!(matches!(
        r,
        Err(ConfigError::InvalidParameter {
            name: "gamma_n",
            value: 800.0,
            ..
        })
    ));
}

/// Expected: a grain of radius 0.05 cm against a driven (infinitely massive) wall disk of
/// radius 1 cm (1:20) rebounds with the closed-form e_n of m_eff = m_grain within 1 %.
#[test]
fn grain_against_a_large_driven_wall_disk() {
    let (r, big, v) = (0.05, 1.0, 10.0);
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::<D2>::new())
        .particle(ParticleSpec::new(DVec2::new(-r - 1e-3, 0.0), r).with_velocity(DVec2::X * v))
        .particle(ParticleSpec::new(DVec2::new(big, 0.0), big).driven())
        .build()
        .unwrap();
    let m = sim.particles().mass[0];
    let law = PaperLaw::default();
    let tc = <PaperLaw as ContactLaw<D2>>::timescale(&law, m).contact_time;
    sim.run_for(3.0 * tc + 2e-3 / v).unwrap();
    let e = -sim.particles().vel[0].x / v;
    let e_ref = grist::contact::closed_form::restitution_literal(Y, 800.0, m);
    assert!(
        (e / e_ref - 1.0).abs() < 1e-2,
        "e = {e}, closed form {e_ref}"
    );
    assert_eq!(sim.particles().pos[1], DVec2::new(big, 0.0));
}

// ---------------------------------------------------------------- degenerate geometry

/// Expected: coincident centres and separations down to 1e-300 give a finite unit normal
/// (the +x fallback when the distance underflows to 0), finite forces in the frame, and the
/// overlap (about 2R, deeper than the smaller radius) stops the first step with
/// `StepError::Interpenetration` naming both particles; never a NaN.
#[test]
fn coincident_centres_and_near_zero_separations() {
    for sep in [0.0, 1e-300, 1e-200, 1e-12, 1e-6] {
        let g = grist::contact::pair_geometry::<D2>(
            (DVec2::new(sep, 0.0), DVec2::ZERO),
            (DVec2::ZERO, DVec2::ZERO),
            (0.0, 0.0),
            (R, R),
            (1.0, 1.0),
            1e-6,
        )
        .unwrap();
        assert!(
            (g.normal.length() - 1.0).abs() < 1e-15,
            "sep {sep}: {:?}",
            g.normal
        );
        assert!(g.normal.x > 0.0 && g.overlap.is_finite());
        let mut sim =
            Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::<D2>::new())
                .allow_initial_overlap(true)
                .particle(ParticleSpec::new(DVec2::new(sep, 0.0), R))
                .particle(ParticleSpec::new(DVec2::ZERO, R))
                .build()
                .unwrap();
        let f = sim.frame();
        assert!(f.contacts.iter().all(|c| c.normal_force.is_finite()));
        match sim.step() {
            Err(StepError::Interpenetration { a, b, overlap, .. }) => {
                assert_eq!((a, b), (ParticleId(0), ParticleId(1)));
                assert!(overlap > R);
            }
            other => panic!("sep {sep}: expected Interpenetration, got {other:?}"),
        }
        assert!(sim.particles().pos.iter().all(|x| x.is_finite()));
    }
}

/// Expected: an initial overlap is refused by the builder unless allowed
/// (`ConfigError::InitialOverlap`); `Simulation::insert` during a run refuses a particle
/// overlapping a particle or a wall (`ConfigError::InsertionOverlap`) unless overlaps were
/// allowed; when allowed, a 0.5 R overlap is pushed apart by the law without the kinetic
/// plus elastic energy ever exceeding its initial value (no explosion beyond the stored
/// Y xi^2 / 2), and a 1.5 R overlap stops the next step with `StepError::Interpenetration`.
#[test]
fn particle_inserted_with_large_overlap() {
    let overlapping = |allow| {
        Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::<D2>::new())
            .allow_initial_overlap(allow)
            .wall(Plane::new(DVec2::new(0.0, -1.0), DVec2::Y).unwrap())
            .particle(ParticleSpec::new(DVec2::ZERO, R))
            .particle(ParticleSpec::new(DVec2::new(0.15, 0.0), R))
            .build()
    };
    assert!(matches!(
        overlapping(false),
        Err(ConfigError::InitialOverlap { a: 0, b: 1, .. })
    ));
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::<D2>::new())
        .wall(Plane::new(DVec2::new(0.0, -1.0), DVec2::Y).unwrap())
        .particle(ParticleSpec::new(DVec2::ZERO, R))
        .build()
        .unwrap();
    sim.run_steps(10).unwrap();
    match sim.insert(ParticleSpec::new(DVec2::new(0.15, 0.0), R)) {
        Err(ConfigError::InsertionOverlap {
            particle, overlap, ..
        }) => {
            assert_eq!(particle, Some(ParticleId(0)));
            assert!((overlap - 0.05).abs() < 1e-12);
        }
        other => panic!("expected InsertionOverlap, got {other:?}"),
    }
    match sim.insert(ParticleSpec::new(DVec2::new(2.0, -0.95), R)) {
        Err(ConfigError::InsertionOverlap { wall, .. }) => assert_eq!(wall, Some(0)),
        other => panic!("expected InsertionOverlap with the wall, got {other:?}"),
    }
    assert_eq!(sim.particles().len(), 1);
    assert!(sim
        .insert(ParticleSpec::new(DVec2::new(0.5, 0.0), R))
        .is_ok());
    // Allowed: 0.5 R overlap.
    sim.set_allow_overlap(true);
    let id = sim
        .insert(ParticleSpec::new(DVec2::new(0.0, 0.15), R))
        .unwrap();
    sim.run_steps(1).unwrap();
    let e0 = sim.particles().kinetic_energy() + sim.elastic_energy();
    let stored = 0.5 * Y * 0.05 * 0.05;
    assert!(e0 <= stored * 1.01, "{e0} vs {stored}");
    for _ in 0..2000 {
        sim.step().unwrap();
        let e = sim.particles().kinetic_energy() + sim.elastic_energy();
        assert!(e <= e0 * (1.0 + 1e-3), "energy grew: {e} > {e0}");
    }
    let p = sim.particles();
    let (i, j) = (p.index(ParticleId(0)).unwrap(), p.index(id).unwrap());
    assert!((p.pos[i] - p.pos[j]).length() > 2.0 * R, "not pushed apart");
    // Allowed but deeper than the radius: named error.
    let deep = sim
        .insert(ParticleSpec::new(DVec2::new(0.5, 0.05), R))
        .unwrap();
    match sim.step() {
        Err(StepError::Interpenetration { a, b, .. }) => {
            assert!(a == deep || b == deep);
        }
        other => panic!("expected Interpenetration, got {other:?}"),
    }
}

// ---------------------------------------------------------------- static piles

/// Expected: a column of 30 disks standing on the floor (released touching, strong damping
/// gamma_N = 16000 s^-1 so that the slowest mode dies within the run) comes to rest with the
/// analytic overlaps `xi_k = k m g / Y` (k disks above and including the upper one) to 1e-6,
/// and stays exactly on its axis (forces exactly vertical).
#[test]
fn tall_column_comes_to_rest_with_analytic_overlaps() {
    let n = 30;
    let specs: Vec<_> = (0..n)
        .map(|k| ParticleSpec::new(DVec2::new(0.0, R + 2.0 * R * k as f64), R))
        .collect();
    let law = law(16000.0, 3000.0, 0.5);
    let mut sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::<D2>::new())
        .gravity(DVec2::new(0.0, -G))
        .allow_initial_overlap(true) // touching to rounding
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .particles(specs)
        .build()
        .unwrap();
    sim.run_for(1.5).unwrap();
    let p = sim.particles();
    let m = p.mass[0];
    assert!(p.pos.iter().all(|x| x.x == 0.0));
    assert!(p.vel.iter().all(|v| v.length() < 1e-6), "not at rest");
    let mut below = 0.0;
    for k in 0..n {
        let xi = if k == 0 {
            R - p.pos[0].y
        } else {
            2.0 * R - (p.pos[k].y - below)
        };
        below = p.pos[k].y;
        let expect = (n - k) as f64 * m * G / Y;
        assert!(
            (xi / expect - 1.0).abs() < 1e-6,
            "contact {k}: {xi} vs {expect}"
        );
    }
}

/// Expected: a dense hexagonal pile (6 rows alternating 6 and 5 frictionless disks in a box
/// that fits the long rows exactly, released touching) comes to rest; then, exactly, the
/// floor carries the whole weight and the contacts between rows k-1 and k carry the weight
/// of the rows >= k (frictionless side walls carry no weight), to 1e-6.
#[test]
fn dense_pile_comes_to_rest_with_analytic_row_loads() {
    let rows = 6;
    let dy = 3f64.sqrt() * R;
    let mut specs = Vec::new();
    let mut row_of = Vec::new();
    for row in 0..rows {
        let (count, x0) = if row % 2 == 0 { (6, R) } else { (5, 2.0 * R) };
        for c in 0..count {
            specs.push(ParticleSpec::new(
                DVec2::new(x0 + 2.0 * R * c as f64, R + dy * row as f64),
                R,
            ));
            row_of.push(row);
        }
    }
    let law = law(16000.0, 0.0, 0.0);
    let mut sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::<D2>::new())
        .gravity(DVec2::new(0.0, -G))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::ZERO, DVec2::X).unwrap())
        .wall(Plane::new(DVec2::new(12.0 * R, 0.0), -DVec2::X).unwrap())
        .allow_initial_overlap(true) // touching to rounding
        .particles(specs)
        .build()
        .unwrap();
    sim.run_for(0.3).unwrap();
    assert!(
        sim.particles().vel.iter().all(|v| v.length() < 1e-6),
        "not at rest"
    );
    let f = sim.frame();
    let m = f.masses[0];
    let weight_from = |k: usize| row_of.iter().filter(|&&r| r >= k).count() as f64 * m * G;
    let mut load = vec![0.0; rows];
    let mut floor = 0.0;
    for c in &f.contacts {
        let fy = c.normal.y * c.normal_force; // on particle a
        match c.b {
            Partner::Wall(0) => floor += fy,
            Partner::Wall(_) => assert!(fy.abs() < 1e-9 * m * G, "side wall carries {fy}"),
            Partner::Particle(b) => {
                let (ra, rb) = (row_of[f.ids[c.a].0 as usize], row_of[f.ids[b].0 as usize]);
                if ra != rb {
                    load[ra.max(rb)] += fy.abs();
                }
            }
        }
    }
    assert!((floor / weight_from(0) - 1.0).abs() < 1e-6, "floor {floor}");
    for (k, l) in load.iter().enumerate().skip(1) {
        assert!(
            (l / weight_from(k) - 1.0).abs() < 1e-6,
            "row {k}: {l} vs {}",
            weight_from(k)
        );
    }
}

// ---------------------------------------------------------------- incline

/// A disk on an incline of angle theta (gravity tilted, floor y = 0). Returns the mean
/// acceleration along the incline, angular acceleration and mean slip velocity over
/// 10..30 ms.
fn incline<L: ContactLaw<D2>>(law: L, tan_theta: f64) -> (f64, f64, f64) {
    let theta = tan_theta.atan();
    let m = disk_mass(R);
    let xi = m * G * theta.cos() / Y;
    let mut sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::<D2>::new())
        .gravity(DVec2::new(G * theta.sin(), -G * theta.cos()))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .particle(ParticleSpec::new(DVec2::new(0.0, R - xi), R))
        .allow_initial_overlap(true) // resting in the wall on purpose
        .build()
        .unwrap();
    sim.run_for(0.01).unwrap();
    let (t1, v1, w1) = (
        sim.time(),
        sim.particles().vel[0].x,
        sim.particles().spin[0],
    );
    let mut slip = 0.0;
    let n = (0.02 / sim.dt()) as u64;
    for _ in 0..n {
        sim.step().unwrap();
        let p = sim.particles();
        slip += (p.vel[0].x + p.spin[0] * R) / n as f64;
    }
    let p = sim.particles();
    let dt = sim.time() - t1;
    ((p.vel[0].x - v1) / dt, (p.spin[0] - w1) / dt, slip)
}

/// Expected: below the threshold tan(theta) = 3 mu a disk rolls with a = 2/3 g sin(theta)
/// (rolling: the contact point at rest); the Cundall-Strack spring really sticks (mean slip
/// below 1e-4 of the creep speed of the paper law) while the paper's viscous law creeps at
/// the constant slip g sin(theta) / (3 gamma_T) with the same acceleration. Above the
/// threshold both slide: a = g (sin - mu cos), angular acceleration 2 mu g cos / R.
#[test]
fn incline_rolling_and_sliding_thresholds() {
    let mu: f64 = 0.5;
    let paper = PaperLaw::default();
    let cs = CundallStrack::default();
    // Rolling: tan(theta) = 1.5 mu.
    let tan = 1.5 * mu;
    let th = tan.atan();
    let a_roll = 2.0 / 3.0 * G * th.sin();
    let creep = G * th.sin() / (3.0 * 3000.0);
    let (a, alpha, slip) = incline(paper, tan);
    assert!(
        (a / a_roll - 1.0).abs() < 1e-3,
        "paper rolling a = {a} vs {a_roll}"
    );
    assert!(
        (-alpha * R / a_roll - 1.0).abs() < 1e-3,
        "paper alpha {alpha}"
    );
    assert!(
        (slip / creep - 1.0).abs() < 1e-2,
        "paper creep {slip} vs {creep}"
    );
    let (a, _, slip) = incline(cs, tan);
    assert!(
        (a / a_roll - 1.0).abs() < 1e-3,
        "cundall rolling a = {a} vs {a_roll}"
    );
    assert!(slip.abs() < 1e-4 * creep, "cundall slip {slip}");
    // Sliding: tan(theta) = 4.5 mu.
    let tan = 4.5 * mu;
    let th = tan.atan();
    let a_slide = G * (th.sin() - mu * th.cos());
    let alpha_slide = -2.0 * mu * G * th.cos() / R;
    for (name, (a, alpha, _)) in [
        ("paper", incline(paper, tan)),
        ("cundall", incline(cs, tan)),
    ] {
        assert!(
            (a / a_slide - 1.0).abs() < 1e-3,
            "{name} sliding a = {a} vs {a_slide}"
        );
        assert!(
            (alpha / alpha_slide - 1.0).abs() < 1e-3,
            "{name} sliding alpha = {alpha} vs {alpha_slide}"
        );
    }
}

// ---------------------------------------------------------------- grazing impacts

/// Runs an impact on the plane y = 0 at `angle_deg` from the normal, 10 cm/s, at
/// `steps_per_contact`, and returns the largest (kinetic + elastic) / initial kinetic
/// energy over the contact, minus 1 (the largest relative gain).
fn impact_energy_gain<L: ContactLaw<D2>, I: Integrator<D2>>(
    law: L,
    integ: I,
    angle_deg: f64,
    steps_per_contact: f64,
) -> f64 {
    let a = angle_deg.to_radians();
    let v = DVec2::new(10.0 * a.sin(), -10.0 * a.cos());
    // `min_radius(R)`: the time step is that of a pair of such disks (m_eff = m / 2), as
    // these bounds were measured; a lone disk alone would get its wall contact's (sqrt 2
    // longer) since issue 13.
    let mut sim = Simulation::<D2, _, _>::builder(law, integ)
        .steps_per_contact(steps_per_contact)
        .min_radius(R)
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .particle(ParticleSpec::new(DVec2::new(0.0, R + 1e-4), R).with_velocity(v))
        .build()
        .unwrap();
    let e0 = sim.particles().kinetic_energy();
    let mut worst: f64 = 0.0;
    let mut touched = false;
    for _ in 0..200_000 {
        sim.step().unwrap();
        let e = sim.particles().kinetic_energy() + sim.elastic_energy();
        worst = worst.max(e / e0);
        let inside = sim.particles().pos[0].y < R;
        touched |= inside;
        if touched && !inside {
            break;
        }
    }
    assert!(touched);
    worst - 1.0
}

/// Expected: at every incidence angle 0..89 degrees, for every law (paper literal and
/// clamped, Cundall-Strack literal and clamped, and the touch-resolving wrapper of both) and
/// every integrator, kinetic plus elastic energy never rises above its initial value during
/// the contact beyond the integrator's truncation error, which must shrink with dt: velocity
/// Verlet with the plain laws gains nothing (<= 1e-12); otherwise the largest gain at 50
/// steps per contact is below 2e-4 (Gear 6, Verlet with the wrapper) or 2e-3 (semi-implicit
/// Euler, first order) and shrinks at least 3x at 200 steps per contact. The Cundall-Strack
/// law gained 5.2e-3 at 89 degrees for every integrator and every dt before its Coulomb
/// reset was fixed (LAMMPS's reset, see `CundallStrack`).
#[test]
fn grazing_impacts_never_gain_energy() {
    fn all_angles<L: ContactLaw<D2>, I: Integrator<D2>>(law: L, integ: I, what: &str) {
        let verlet_plain = integ.name() == "verlet" && !what.contains("touch");
        let bound = match integ.name() {
            "euler" => 2e-3,
            _ if verlet_plain => 1e-12,
            _ => 2e-4,
        };
        let (mut worst, mut at) = (f64::MIN, 0);
        for deg in 0..90 {
            let gain = impact_energy_gain(law.clone(), integ.clone(), f64::from(deg), 50.0);
            if gain > worst {
                (worst, at) = (gain, deg);
            }
        }
        assert!(
            worst <= bound,
            "{what} {}: gain {worst} at {at} deg",
            integ.name()
        );
        if worst > 1e-12 {
            let fine = impact_energy_gain(law, integ.clone(), f64::from(at), 200.0);
            assert!(
                fine < worst / 3.0,
                "{what} {}: gain {worst} at 50 steps, {fine} at 200 ({at} deg)",
                integ.name()
            );
        }
    }
    fn all_laws<I: Integrator<D2>>(integ: I) {
        let lit = PaperLaw::default();
        let cs = CundallStrack::default();
        all_angles(lit, integ.clone(), "paper literal");
        all_angles(
            lit.with_normal_mode(NormalMode::Clamped),
            integ.clone(),
            "paper clamped",
        );
        all_angles(cs, integ.clone(), "cundall-strack");
        all_angles(
            cs.with_normal_mode(NormalMode::Clamped),
            integ.clone(),
            "cundall-strack clamped",
        );
        all_angles(
            TouchResolved::for_integrator::<D2, _>(lit, &integ),
            integ.clone(),
            "paper literal + touch",
        );
        all_angles(
            TouchResolved::for_integrator::<D2, _>(cs, &integ),
            integ.clone(),
            "cundall-strack + touch",
        );
    }
    all_laws(Gear6::<D2>::new());
    all_laws(VelocityVerlet::<D2>::new());
    all_laws(SymplecticEuler);
}

// ---------------------------------------------------------------- dissipative drum (short)

/// Expected: a dissipative drum (100 disks in a rotating analytic cylinder of radius 1 cm at
/// 0.8 of the critical speed, paper law, Gear 6) over 20 000 steps keeps its particle count
/// and total mass exactly, never produces a non-finite state, and its kinetic energy stays
/// below the energy a grain can take from the wall (m (Omega M)^2 / 2 per grain, x 4).
/// The 1e6-step version is `cargo run --release --example long_run`.
#[test]
fn dissipative_drum_short_run() {
    use rand::{Rng, SeedableRng};
    let big = 1.0;
    let omega_c = (G / big).sqrt();
    let omega = 0.8 * omega_c;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    let mut specs: Vec<ParticleSpec<D2>> = Vec::new();
    while specs.len() < 100 {
        let r = rng.random_range(0.04..0.06);
        let x = DVec2::new(rng.random_range(-0.9..0.9), rng.random_range(-0.9..0.2));
        if x.length() + r < big - 0.01
            && specs
                .iter()
                .all(|s| (s.position - x).length() > s.radius + r + 1e-3)
        {
            specs.push(ParticleSpec::new(x, r));
        }
    }
    let drum = Cylinder::<D2>::new(DVec2::ZERO, big)
        .unwrap()
        .rotating(omega, 0.05)
        .unwrap();
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::<D2>::new())
        .gravity(DVec2::new(0.0, -G))
        .wall(drum)
        .particles(specs)
        .build()
        .unwrap();
    let (n0, m0) = (sim.particles().len(), sim.particles().free_mass());
    let m = m0 / n0 as f64;
    let bound = 4.0 * n0 as f64 * 0.5 * m * (omega * big).powi(2)
        + sim.particles().kinetic_energy()
        + m0 * G * 2.0 * big;
    for _ in 0..20 {
        sim.run_steps(1000).unwrap();
        let ke = sim.particles().kinetic_energy();
        assert!(
            ke.is_finite() && ke < bound,
            "kinetic energy {ke} > {bound}"
        );
        assert_eq!(sim.particles().len(), n0);
        assert_eq!(sim.particles().free_mass(), m0);
        assert!(sim.particles().pos.iter().all(|x| x.length() < big + 1e-9));
    }
}
