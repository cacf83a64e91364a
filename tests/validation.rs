//! Every validation error of the core (builder, laws, walls, motions, edits, steps) is
//! reached, names the offending parameter or particle, and never panics.
use glam::{DVec2, DVec3};
use grist::prelude::*;
use grist::{Motion, ParticleId};

type Sim2 = Simulation<D2, PaperLaw, VelocityVerlet<D2>>;

fn one_disk() -> grist::SimulationBuilder<D2, PaperLaw, VelocityVerlet<D2>> {
    Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
}

fn param_name(r: Result<Sim2, ConfigError>) -> &'static str {
    match r {
        Err(ConfigError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

fn particle_error(r: Result<Sim2, ConfigError>) -> (usize, &'static str) {
    match r {
        Err(ConfigError::InvalidParticle {
            index, quantity, ..
        }) => (index, quantity),
        other => panic!("expected InvalidParticle, got {other:?}"),
    }
}

#[test]
fn law_parameters_are_named() {
    let build = |law: PaperLaw| {
        Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
            .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
            .build()
    };
    let cases: [(PaperLaw, &str); 6] = [
        (
            PaperLaw {
                stiffness: -1.0,
                ..PaperLaw::default()
            },
            "stiffness",
        ),
        (
            PaperLaw {
                stiffness: f64::NAN,
                ..PaperLaw::default()
            },
            "stiffness",
        ),
        (
            PaperLaw {
                gamma_n: -800.0,
                ..PaperLaw::default()
            },
            "gamma_n",
        ),
        (
            PaperLaw {
                gamma_t: f64::INFINITY,
                ..PaperLaw::default()
            },
            "gamma_t",
        ),
        (
            PaperLaw {
                mu: -0.5,
                ..PaperLaw::default()
            },
            "mu",
        ),
        // damping beyond critical for the heaviest contact
        (
            PaperLaw {
                gamma_n: 1.0e6,
                ..PaperLaw::default()
            },
            "gamma_n",
        ),
    ];
    for (law, name) in cases {
        let err = build(law).unwrap_err();
        assert!(err.to_string().contains(name), "{err}");
        assert_eq!(param_name(Err(err)), name);
    }
    let cs = |law: CundallStrack| {
        Simulation::<D3, _, _>::builder(law, Gear6::new())
            .particle(ParticleSpec::new(DVec3::ZERO, 0.1))
            .build()
            .unwrap_err()
    };
    for (law, name) in [
        (
            CundallStrack {
                tangential_stiffness: -1.0,
                ..CundallStrack::default()
            },
            "tangential_stiffness",
        ),
        (
            CundallStrack {
                stiffness: 0.0,
                ..CundallStrack::default()
            },
            "stiffness",
        ),
        (
            CundallStrack {
                gamma_t: -1.0,
                ..CundallStrack::default()
            },
            "gamma_t",
        ),
        (
            CundallStrack {
                mu: f64::NAN,
                ..CundallStrack::default()
            },
            "mu",
        ),
        (
            CundallStrack {
                gamma_n: -1.0,
                ..CundallStrack::default()
            },
            "gamma_n",
        ),
    ] {
        match cs(law) {
            ConfigError::InvalidParameter { name: n, .. } => assert_eq!(n, name),
            e => panic!("{e:?}"),
        }
    }
}

#[test]
fn scene_parameters_are_named() {
    assert_eq!(param_name(one_disk().density(-2.5).build()), "density");
    assert_eq!(param_name(one_disk().density(f64::NAN).build()), "density");
    let (b, _) = one_disk().material(0.0);
    assert_eq!(param_name(b.build()), "density");
    assert_eq!(param_name(one_disk().thickness(0.0).build()), "thickness");
    assert_eq!(
        param_name(one_disk().gravity(DVec2::new(0.0, f64::NAN)).build()),
        "gravity"
    );
    assert_eq!(
        param_name(one_disk().steps_per_contact(0.0).build()),
        "steps_per_contact"
    );
    assert_eq!(param_name(one_disk().skin(-0.1).build()), "skin");
    assert_eq!(
        param_name(one_disk().min_radius(-0.01).build()),
        "min_radius"
    );
    assert_eq!(param_name(one_disk().dt(-1e-6).build()), "dt");
    assert_eq!(param_name(one_disk().dt(f64::NAN).build()), "dt");
    assert_eq!(
        param_name(one_disk().driven_group(vec![3], Motion::Fixed).build()),
        "driven_group member"
    );
    let translation = Motion::Translation {
        velocity: DVec2::new(f64::INFINITY, 0.0),
    };
    assert_eq!(
        param_name(one_disk().driven_group(vec![0], translation).build()),
        "translation velocity"
    );
    for (motion, name) in [
        (
            Motion::Rotation {
                centre: DVec2::new(f64::NAN, 0.0),
                omega: 1.0,
                ramp: 0.0,
            },
            "rotation centre",
        ),
        (
            Motion::Rotation {
                centre: DVec2::ZERO,
                omega: f64::NAN,
                ramp: 0.0,
            },
            "rotation omega",
        ),
        (
            Motion::Rotation {
                centre: DVec2::ZERO,
                omega: 1.0,
                ramp: -1.0,
            },
            "rotation ramp",
        ),
    ] {
        assert_eq!(
            param_name(one_disk().driven_group(vec![0], motion).build()),
            name
        );
    }
    // walls
    match Plane::<D2>::new(DVec2::ZERO, DVec2::ZERO) {
        Err(ConfigError::InvalidParameter { name, .. }) => assert_eq!(name, "plane normal length"),
        e => panic!("{e:?}"),
    }
    match Plane::<D3>::new(DVec3::new(f64::NAN, 0.0, 0.0), DVec3::Y) {
        Err(ConfigError::InvalidParameter { name, .. }) => assert_eq!(name, "plane point"),
        e => panic!("{e:?}"),
    }
}

#[test]
fn particles_are_named() {
    let b = || {
        Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
            .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
    };
    let at = |x: f64| DVec2::new(x, 0.0);
    assert_eq!(
        particle_error(b().particle(ParticleSpec::new(at(1.0), -0.1)).build()),
        (1, "radius")
    );
    assert_eq!(
        particle_error(b().particle(ParticleSpec::new(at(1.0), f64::NAN)).build()),
        (1, "radius")
    );
    assert_eq!(
        particle_error(b().particle(ParticleSpec::new(at(1.0), 0.0)).build()),
        (1, "radius")
    );
    assert_eq!(
        particle_error(b().particle(ParticleSpec::new(at(f64::NAN), 0.1)).build()),
        (1, "position")
    );
    assert_eq!(
        particle_error(
            b().particle(ParticleSpec::new(at(1.0), 0.1).with_velocity(at(f64::INFINITY)))
                .build()
        ),
        (1, "velocity")
    );
    assert_eq!(
        particle_error(
            b().particle(ParticleSpec::new(at(1.0), 0.1).with_spin(f64::NAN))
                .build()
        ),
        (1, "spin")
    );
    match b()
        .particle(ParticleSpec::new(at(1.0), 0.1).with_material(3))
        .build()
    {
        Err(ConfigError::UnknownMaterial {
            index,
            material,
            count,
        }) => assert_eq!((index, material, count), (1, 3, 1)),
        e => panic!("{e:?}"),
    }
    // overlap names both particles
    match b()
        .particle(ParticleSpec::new(at(5.0), 0.1))
        .particle(ParticleSpec::new(at(0.15), 0.1))
        .build()
    {
        Err(ConfigError::InitialOverlap { a, b, overlap }) => {
            assert_eq!((a, b), (0, 2));
            assert!((overlap - 0.05).abs() < 1e-12);
        }
        e => panic!("{e:?}"),
    }
    // ... unless allowed
    assert!(b()
        .particle(ParticleSpec::new(at(0.15), 0.1))
        .allow_initial_overlap(true)
        .build()
        .is_ok());
}

#[test]
fn time_step_above_the_stability_limit() {
    let sim = one_disk()
        .particle(ParticleSpec::new(DVec2::new(1.0, 0.0), 0.1))
        .build()
        .unwrap();
    let limit = sim.stability_limit();
    assert!(sim.recommended_dt() < limit);
    match one_disk()
        .particle(ParticleSpec::new(DVec2::new(1.0, 0.0), 0.1))
        .dt(1.01 * limit)
        .build()
    {
        Err(ConfigError::TimeStepTooLarge { dt, limit: l, .. }) => {
            assert_eq!(dt, 1.01 * limit);
            assert!((l - limit).abs() < 1e-15 * limit);
        }
        e => panic!("{e:?}"),
    }
    let mut sim = sim;
    assert!(matches!(
        sim.set_dt(2.0 * limit),
        Err(ConfigError::TimeStepTooLarge { .. })
    ));
    assert!(matches!(
        sim.set_dt(0.0),
        Err(ConfigError::InvalidParameter { name: "dt", .. })
    ));
    sim.set_dt(0.5 * limit).unwrap();
    // a moving wall limits the step too: 0.1 R per step at its speed
    let fast = Plane::new(DVec2::new(0.0, -1.0), DVec2::Y)
        .unwrap()
        .with_velocity(DVec2::new(1.0e5, 0.0))
        .unwrap();
    let sim = one_disk().wall(fast).build().unwrap();
    assert!(sim.stability_limit() <= 0.1 * 0.1 / 1.0e5 * (1.0 + 1e-12));
}

#[test]
fn edits_are_validated() {
    let mut sim = one_disk().build().unwrap();
    let at = DVec2::new(1.0, 0.0);
    for (spec, quantity) in [
        (ParticleSpec::new(at, -1.0), "radius"),
        (ParticleSpec::new(DVec2::new(f64::NAN, 0.0), 0.1), "state"),
        (ParticleSpec::new(at, 0.1).with_spin(f64::INFINITY), "state"),
    ] {
        match sim.insert(spec) {
            Err(ConfigError::InvalidParticle { quantity: q, .. }) => assert_eq!(q, quantity),
            e => panic!("{e:?}"),
        }
    }
    assert!(matches!(
        sim.insert(ParticleSpec::new(at, 0.1).with_material(1)),
        Err(ConfigError::UnknownMaterial { material: 1, .. })
    ));
    assert!(matches!(
        sim.insert_with_mass(ParticleSpec::new(at, 0.1), -1.0),
        Err(ConfigError::InvalidParticle {
            quantity: "mass",
            ..
        })
    ));
    let id = sim.insert(ParticleSpec::new(at, 0.1)).unwrap();
    sim.remove(id).unwrap();
    match sim.remove(id) {
        Err(e @ ConfigError::UnknownParticle(p)) => {
            assert_eq!(p, id);
            assert!(e.to_string().contains("unknown particle"));
        }
        e => panic!("{e:?}"),
    }
    assert!(matches!(
        sim.remove(ParticleId(99)),
        Err(ConfigError::UnknownParticle(ParticleId(99)))
    ));
    assert_eq!(sim.particles().len(), 1);
    sim.step().unwrap();
}

/// A law that returns NaN once the overlap exceeds a threshold.
#[derive(Clone, Debug)]
struct Poisoned;

impl<D: Dim> ContactLaw<D> for Poisoned {
    type History = ();
    fn force(&self, g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
        let normal = if g.overlap > 1e-4 {
            f64::NAN
        } else {
            8e6 * g.overlap
        };
        ContactForce {
            normal,
            tangential: D::Vector::ZERO,
        }
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let omega0 = (8e6 / m_eff).sqrt();
        ContactTimescale {
            contact_time: std::f64::consts::PI / omega0,
            omega0,
        }
    }
}

/// Disk 1 falls onto disk 2 at 10 cm/s under the poisoned law (disk 0 is a bystander).
fn poisoned_collision<I: Integrator<D2>>(integrator: I) -> Simulation<D2, Poisoned, I> {
    Simulation::<D2, _, _>::builder(Poisoned, integrator)
        .particle(ParticleSpec::new(DVec2::new(5.0, 0.0), 0.1))
        .particle(
            ParticleSpec::new(DVec2::new(0.0, 0.2001), 0.1).with_velocity(DVec2::new(0.0, -10.0)),
        )
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .build()
        .unwrap()
}

#[test]
fn a_run_that_turns_non_finite_names_the_particle() {
    let mut sim = poisoned_collision(Gear6::new());
    let err = sim.run_for(1e-3).unwrap_err();
    match &err {
        StepError::NonFinite {
            particle, quantity, ..
        } => {
            assert!(
                *particle == ParticleId(1) || *particle == ParticleId(2),
                "{err}"
            );
            assert!(
                ["force", "velocity", "position"].contains(quantity),
                "{err}"
            );
        }
        e => panic!("{e:?}"),
    }
    assert!(err.to_string().contains("non-finite"));
    let any: grist::Error = err.into();
    assert!(matches!(any, grist::Error::Step(_)));
}

/// Steps the poisoned collision with `integrator` until it fails; asserts that the failing
/// step is the first whose forces are non-finite (the state before it was finite, so the
/// check in the correction loop did not let a step pass) and that it names a colliding disk.
fn stops_at_the_poisoned_step<I: Integrator<D2>>(integrator: I) {
    let name = integrator.name();
    let mut sim = poisoned_collision(integrator);
    for _ in 0..100_000 {
        assert!(
            sim.particles().all_finite(),
            "{name}: a step passed non-finite"
        );
        match sim.step() {
            Ok(()) => {}
            Err(StepError::NonFinite { particle, step, .. }) => {
                assert!(particle == ParticleId(1) || particle == ParticleId(2));
                assert_eq!(step, sim.steps(), "{name}");
                let f = sim.particles().force[1];
                assert!(!f.is_finite(), "{name}: forces of the failing step {f}");
                return;
            }
            Err(e) => panic!("{name}: {e:?}"),
        }
    }
    panic!("{name}: the poisoned collision never failed");
}

#[test]
fn every_integrator_stops_at_the_step_that_turns_non_finite() {
    stops_at_the_poisoned_step(Gear6::new());
    stops_at_the_poisoned_step(VelocityVerlet::new());
    stops_at_the_poisoned_step(SymplecticEuler);
}

/// Frictionless ghosts pass through each other: the run stops when two overlap by more than
/// the smaller radius, naming both.
#[derive(Clone, Debug)]
struct Ghost;

impl<D: Dim> ContactLaw<D> for Ghost {
    type History = ();
    fn force(&self, _g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
        ContactForce::default()
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let omega0 = (8e6 / m_eff).sqrt();
        ContactTimescale {
            contact_time: std::f64::consts::PI / omega0,
            omega0,
        }
    }
}

#[test]
fn interpenetration_stops_the_run() {
    let mut sim = Simulation::<D3, _, _>::builder(Ghost, VelocityVerlet::new())
        .particle(
            ParticleSpec::new(DVec3::new(0.0, 0.3, 0.0), 0.1)
                .with_velocity(DVec3::new(0.0, -10.0, 0.0)),
        )
        .particle(ParticleSpec::new(DVec3::ZERO, 0.05))
        .build()
        .unwrap();
    match sim.run_for(0.1).unwrap_err() {
        StepError::Interpenetration { a, b, overlap, .. } => {
            assert_eq!((a, b), (ParticleId(0), ParticleId(1)));
            assert!(overlap > 0.05);
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn config_errors_convert_into_the_crate_error() {
    let e: grist::Error = one_disk().density(0.0).build().unwrap_err().into();
    assert!(matches!(e, grist::Error::Config(_)));
    assert!(e.to_string().contains("density"));
}

/// `ConfigError::Empty` (raised outside the core: a scene that needs particles gets none).
#[test]
fn empty_scene_is_named() {
    let test = grist::breakage::compression::CompressionTest {
        n: 0,
        ..Default::default()
    };
    match test.run(|_, _| {}) {
        Err(grist::Error::Config(ConfigError::Empty { what })) => {
            assert!(what.contains("n >= 1"), "{what}");
        }
        other => panic!("expected Empty, got {other:?}"),
    }
}
