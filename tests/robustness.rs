//! Random and extreme parameters through the builder and the main constructors (issue 10,
//! section 3): every outcome is `Ok` with a finite state or a named error, never a panic
//! and never a hang.
//!
//! Deterministic: fixed-seed runners (`TestRunner::deterministic`), so CI sees the same
//! cases every time; each case runs at most `STEP_BUDGET` steps and the whole property runs
//! under a wall-clock watchdog (`WATCHDOG`) so that a hang fails the test instead of the CI
//! job. A few seconds in release mode.

use glam::{DVec2, DVec3};
use grist::assemblies::ball_mill::{BallMill, GrainAmount, RadiusDistribution};
use grist::boundary::{DrumRim, Lifters};
use grist::prelude::*;
use grist::{Particles, SimulationBuilder};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// Steps per case (a case that builds runs at most this many).
const STEP_BUDGET: u64 = 40;
/// Wall-clock limit of one property (all its cases).
const WATCHDOG: Duration = Duration::from_secs(120);

/// Runs `property` on a fixed-seed runner with `cases` cases in a thread, failing on a
/// panic, a failed case or a hang (no answer within [`WATCHDOG`]).
fn run_bounded<S, F>(name: &str, cases: u32, strategy: S, property: F)
where
    S: Strategy + Send + 'static,
    S::Value: std::fmt::Debug,
    F: Fn(S::Value) -> Result<(), TestCaseError> + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    let label = name.to_string();
    std::thread::spawn(move || {
        let config = Config {
            cases: cases.saturating_mul(scale()),
            failure_persistence: None,
            ..Config::default()
        };
        let mut runner = TestRunner::new_with_rng(
            config,
            proptest::test_runner::TestRng::deterministic_rng(
                proptest::test_runner::RngAlgorithm::ChaCha,
            ),
        );
        let result = runner.run(&strategy, property).map_err(|e| e.to_string());
        let _ = tx.send(result);
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => panic!("{label}: {e}"),
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("{label}: a case hung (> {WATCHDOG:?})"),
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("{label}: the runner panicked"),
    }
}

/// Case multiplier from `GRIST_FUZZ_SCALE` (default 1): a longer local search, e.g.
/// `GRIST_FUZZ_SCALE=50 cargo test --release --test robustness`.
fn scale() -> u32 {
    std::env::var("GRIST_FUZZ_SCALE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1)
}

/// Floats a user might pass by mistake, mixed with ordinary ones.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            0.0,
            -0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            5e-324,
            1e-300,
            1e-12,
            1e12,
            1e200,
            1e300,
            f64::MAX,
            -f64::MAX,
        ]),
        2 => -10.0..10.0f64,
        2 => 1e-3..1.0f64,
    ]
}

/// A radius: mostly sensible, sometimes wild.
fn radius() -> impl Strategy<Value = f64> {
    prop_oneof![20 => 0.02..0.2f64, 1 => wild()]
}

/// A coordinate: a small box, sometimes wild.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![25 => -2.0..2.0f64, 1 => wild()]
}

fn speed() -> impl Strategy<Value = f64> {
    prop_oneof![20 => -50.0..50.0f64, 1 => wild()]
}

#[derive(Debug, Clone)]
struct Scene {
    particles: Vec<(f64, f64, f64, f64, f64, f64, u16)>,
    stiffness: f64,
    gamma_n: f64,
    gamma_t: f64,
    mu: f64,
    density: f64,
    thickness: f64,
    gravity: (f64, f64),
    dt: Option<f64>,
    steps_per_contact: f64,
    skin: Option<f64>,
    min_radius: Option<f64>,
    plane: Option<(f64, f64, f64, f64, f64)>,
    cylinder: Option<(f64, f64, f64)>,
    group: Option<(Vec<usize>, f64)>,
    allow_overlap: bool,
}

fn scene() -> impl Strategy<Value = Scene> {
    let material = prop_oneof![12 => 0..2u16, 1 => 2..9u16];
    let particle = (
        radius(),
        coord(),
        coord(),
        speed(),
        speed(),
        speed(),
        material,
    );
    let law = (
        prop_oneof![15 => Just(8.0e6), 1 => wild()],
        prop_oneof![15 => Just(800.0), 1 => wild()],
        prop_oneof![15 => Just(2000.0), 1 => wild()],
        prop_oneof![15 => Just(0.5), 1 => wild()],
    );
    let setup = (
        prop_oneof![15 => Just(2.5), 1 => wild()],
        prop_oneof![15 => Just(1.0), 1 => wild()],
        (
            prop_oneof![15 => Just(0.0), 1 => wild()],
            prop_oneof![15 => Just(-981.0), 1 => wild()],
        ),
        prop::option::weighted(0.1, wild()),
        prop_oneof![15 => Just(50.0), 1 => wild()],
        prop::option::weighted(0.1, wild()),
        prop::option::weighted(0.1, wild()),
    );
    let walls = (
        prop::option::weighted(0.5, (coord(), coord(), coord(), coord(), speed())),
        prop::option::weighted(
            0.3,
            (coord(), prop_oneof![3 => 2.0..5.0f64, 1 => wild()], speed()),
        ),
        prop::option::weighted(0.3, (prop::collection::vec(0..8usize, 0..4), speed())),
        any::<bool>(),
    );
    (prop::collection::vec(particle, 0..6), law, setup, walls).prop_map(
        |(particles, (stiffness, gamma_n, gamma_t, mu), s, (plane, cylinder, group, allow))| {
            Scene {
                particles,
                stiffness,
                gamma_n,
                gamma_t,
                mu,
                density: s.0,
                thickness: s.1,
                gravity: s.2,
                dt: s.3,
                steps_per_contact: s.4,
                skin: s.5,
                min_radius: s.6,
                plane,
                cylinder,
                group,
                allow_overlap: allow,
            }
        },
    )
}

/// A built simulation's state is finite.
fn finite_state(p: &Particles<D2>) -> bool {
    (0..p.len()).all(|i| {
        p.pos[i].is_finite() && p.vel[i].is_finite() && p.spin[i].is_finite() && p.radius[i] > 0.0
    })
}

/// Scenes that built, and of those, runs that took all their steps.
static BUILT: AtomicUsize = AtomicUsize::new(0);
static RAN: AtomicUsize = AtomicUsize::new(0);

/// Builds `s` with the paper's law and `integrator`; `Err` only for a failed property.
fn check_scene<I: Integrator<D2>>(s: &Scene, integrator: I) -> Result<(), TestCaseError> {
    let law = PaperLaw {
        stiffness: s.stiffness,
        gamma_n: s.gamma_n,
        gamma_t: s.gamma_t,
        mu: s.mu,
        ..PaperLaw::default()
    };
    let mut b: SimulationBuilder<D2, PaperLaw, I> =
        Simulation::<D2, _, _>::builder(law, integrator)
            .density(s.density)
            .thickness(s.thickness)
            .gravity(DVec2::new(s.gravity.0, s.gravity.1))
            .steps_per_contact(s.steps_per_contact)
            .allow_initial_overlap(s.allow_overlap)
            .seed(7);
    let (b2, _second) = b.material(3.0);
    b = b2;
    if let Some(dt) = s.dt {
        b = b.dt(dt);
    }
    if let Some(k) = s.skin {
        b = b.skin(k);
    }
    if let Some(r) = s.min_radius {
        b = b.min_radius(r);
    }
    for &(r, x, y, vx, vy, w, m) in &s.particles {
        b = b.particle(
            ParticleSpec::new(DVec2::new(x, y), r)
                .with_velocity(DVec2::new(vx, vy))
                .with_spin(w)
                .with_material(m),
        );
    }
    if let Some((px, py, nx, ny, v)) = s.plane {
        // The constructors refuse by name; a refused wall is simply left out.
        if let Ok(p) = Plane::new(DVec2::new(px, py), DVec2::new(nx, ny))
            .and_then(|p| p.with_velocity(DVec2::new(0.0, v)))
        {
            b = b.wall(p);
        }
    }
    if let Some((c, r, w)) = s.cylinder {
        if let Ok(cyl) = Cylinder::new(DVec2::new(c, 0.0), r).and_then(|c| c.rotating(w, 0.0)) {
            b = b.wall(cyl);
        }
    }
    if let Some((members, omega)) = &s.group {
        b = b.driven_group(
            members.clone(),
            Motion::Rotation {
                centre: DVec2::ZERO,
                omega: *omega,
                ramp: 0.0,
            },
        );
    }
    let mut sim = match b.build() {
        Ok(sim) => sim,
        Err(e) => {
            // A named error: its message is not empty.
            prop_assert!(!e.to_string().is_empty());
            return Ok(());
        }
    };
    BUILT.fetch_add(1, Ordering::Relaxed);
    prop_assert!(sim.dt().is_finite() && sim.dt() > 0.0, "dt = {}", sim.dt());
    prop_assert!(finite_state(sim.particles()), "built state not finite");
    match sim.run_steps(STEP_BUDGET) {
        Ok(()) => {
            RAN.fetch_add(1, Ordering::Relaxed);
            prop_assert!(
                finite_state(sim.particles()),
                "state not finite after Ok steps"
            );
            prop_assert!(sim.time().is_finite());
        }
        Err(e) => prop_assert!(!e.to_string().is_empty()),
    }
    Ok(())
}

#[test]
fn random_scenes_build_and_run_or_fail_by_name() {
    run_bounded("verlet", 2000, scene(), |s| {
        check_scene(&s, VelocityVerlet::new())
    });
    run_bounded("gear6", 600, scene(), |s| check_scene(&s, Gear6::new()));
    let (built, ran) = (BUILT.load(Ordering::Relaxed), RAN.load(Ordering::Relaxed));
    let total = 2600 * scale() as usize;
    eprintln!("random scenes: {built} of {total} built, {ran} ran {STEP_BUDGET} steps");
    // Not vacuous: a good share of the cases reaches the step loop.
    assert!(
        5 * built >= total && 10 * ran >= total,
        "built {built}, ran {ran}"
    );
}

#[test]
fn run_lengths_are_total() {
    run_bounded("run_for", 1000, wild(), |d| {
        let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
            .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
            .build()
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        // Ok only for durations that take at most the budget.
        if d.is_finite() && d >= 0.0 && d / sim.dt() > STEP_BUDGET as f64 {
            return Ok(());
        }
        match sim.run_for(d) {
            Ok(()) => prop_assert!(finite_state(sim.particles())),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
        Ok(())
    });
}

#[test]
fn three_d_scenes_build_and_run_or_fail_by_name() {
    let particle = (radius(), coord(), coord(), coord(), speed());
    run_bounded("3d", 200, prop::collection::vec(particle, 0..5), |ps| {
        let mut b =
            Simulation::<D3, _, _>::builder(CundallStrack::default(), VelocityVerlet::new());
        for (r, x, y, z, v) in ps {
            b = b.particle(
                ParticleSpec::new(DVec3::new(x, y, z), r).with_velocity(DVec3::new(v, 0.0, 0.0)),
            );
        }
        match b.build() {
            Ok(mut sim) => match sim.run_steps(STEP_BUDGET) {
                Ok(()) => {
                    let p = sim.particles();
                    prop_assert!((0..p.len()).all(|i| p.pos[i].is_finite()));
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            },
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
        Ok(())
    });
}

fn count() -> impl Strategy<Value = usize> {
    prop_oneof![
        3 => 0..40usize,
        1 => prop::sample::select(vec![usize::MAX, usize::MAX / 2, 1 << 40, 200_000_000]),
    ]
}

#[test]
fn drum_parts_are_built_or_refused_by_name() {
    let lifters = (count(), wild(), wild(), prop::option::weighted(0.5, wild()));
    let rim = (wild(), count(), wild(), wild());
    run_bounded(
        "drum parts",
        400,
        (rim, lifters),
        |((radius, n, roughness, angle), (k, h, w, r))| {
            let rim = DrumRim::new(DVec2::ZERO, radius.abs().min(10.0), n)
                .with_roughness(roughness)
                .with_angle(angle)
                .build();
            let rim_specs = match rim {
                Ok(specs) => specs,
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    Vec::new()
                }
            };
            let mut lifters = Lifters::new(k, h, w);
            if let Some(r) = r {
                lifters = lifters.with_particle_radius(r);
            }
            match lifters.build(&rim_specs, DVec2::ZERO, 4.0) {
                Ok(bars) => {
                    prop_assert!(bars.iter().flatten().all(|s| s.position.is_finite()));
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
            Ok(())
        },
    );
}

#[test]
fn ball_mills_are_built_or_refused_by_name() {
    let amount = prop_oneof![
        count().prop_map(GrainAmount::Count),
        wild().prop_map(GrainAmount::Fill),
    ];
    let mill = (
        wild(),
        prop_oneof![3 => 0..60usize, 1 => count()],
        amount,
        (wild(), wild()),
        (wild(), wild(), wild()),
    );
    run_bounded(
        "ball mill",
        120,
        mill,
        |(drum, rim, amount, (rmin, rmax), (speed, gravity, ramp))| {
            let mut m = BallMill::section5();
            m.drum_radius = if drum.is_finite() && drum > 0.0 {
                drum.min(3.0)
            } else {
                drum
            };
            m.rim_particles = rim;
            // Keep the sensible cases small (a few hundred grains at most).
            m.amount = match amount {
                GrainAmount::Count(n) if n < 1000 => GrainAmount::Count(n.min(30)),
                GrainAmount::Fill(f) if f > 0.0 && f <= 0.6 => GrainAmount::Fill(f.min(0.05)),
                other => other,
            };
            m.grain_radius = RadiusDistribution::Uniform {
                min: rmin.abs().max(0.05),
                max: rmax,
            };
            m.speed_fraction = speed;
            m.gravity = gravity;
            m.ramp = ramp;
            m.lifters = Lifters::new(0, 0.3, 0.1);
            match m.build() {
                Ok(mut mill) => match mill.sim.run_steps(5) {
                    Ok(()) => prop_assert!(finite_state(mill.sim.particles())),
                    Err(e) => prop_assert!(!e.to_string().is_empty()),
                },
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
            Ok(())
        },
    );
}
