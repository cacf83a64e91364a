//! The inputs of issue 10 (section 2) that panicked, hung or gave a wrong answer without a
//! word: each now returns an error that names what is wrong (or, for the step guard, stops
//! the run by name).

use glam::DVec2;
use grist::assemblies::ball_mill::{BallMill, GrainAmount};
use grist::boundary::{DrumRim, Lifters};
use grist::breakage::{FeedRecipe, FeedRegion, WeibullBreakage};
use grist::io::lammps::parse_atoms;
use grist::io::vtk::parse_frame;
use grist::io::OutputError;
use grist::prelude::*;
use grist::D2;
use std::path::Path;

type B = grist::SimulationBuilder<D2, PaperLaw, VelocityVerlet<D2>>;

fn builder() -> B {
    Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
}

// ------------------------------------------------------------------ 1. plane velocity

#[test]
fn plane_velocity_must_be_finite() {
    let plane = Plane::<D2>::new(DVec2::ZERO, DVec2::Y).unwrap();
    match plane.with_velocity(DVec2::new(f64::NAN, 0.0)) {
        Err(ConfigError::InvalidParameter { name, .. }) => assert_eq!(name, "plane velocity"),
        other => panic!("expected `plane velocity`, got {other:?}"),
    }
    // The fields are public: the builder checks them again.
    let mut bad = plane;
    bad.velocity = DVec2::new(0.0, f64::NAN);
    let r = builder()
        .wall(bad)
        .particle(ParticleSpec::new(DVec2::new(0.0, 0.2), 0.1))
        .build();
    match r {
        Err(ConfigError::InvalidWall { wall, quantity, .. }) => {
            assert_eq!((wall, quantity), (0, "velocity"));
        }
        other => panic!("expected InvalidWall, got {other:?}"),
    }
}

#[test]
fn stability_limit_refuses_a_nan_wall_speed() {
    #[derive(Debug)]
    struct NanWall;
    impl Wall<D2> for NanWall {
        fn touch(&self, _: f64, _: DVec2, _: f64) -> Option<grist::boundary::WallTouch<D2>> {
            None
        }
        fn max_speed(&self) -> f64 {
            f64::NAN
        }
    }
    let r = builder()
        .wall(WallShape::Custom(Box::new(NanWall)))
        .particle(ParticleSpec::new(DVec2::new(0.0, 0.2), 0.1))
        .build();
    match r {
        Err(ConfigError::InvalidWall { wall, quantity, .. }) => {
            assert_eq!((wall, quantity), (0, "max_speed"));
        }
        other => panic!("expected InvalidWall, got {other:?}"),
    }
}

// ------------------------------------------------------------------ 2. tunnelling

#[test]
fn disks_too_fast_for_the_step_stop_the_run_by_name() {
    let v = 1.0e6;
    let mut sim = builder()
        .particle(ParticleSpec::new(DVec2::new(-0.5, 0.0), 0.1).with_velocity(DVec2::X * v))
        .particle(ParticleSpec::new(DVec2::new(0.5, 0.0), 0.1).with_velocity(-DVec2::X * v))
        .build()
        .unwrap();
    let mut err = None;
    for _ in 0..100 {
        if let Err(e) = sim.step() {
            err = Some(e);
            break;
        }
    }
    match err {
        Some(StepError::TooFast {
            speed,
            displacement,
            limit,
            ..
        }) => {
            assert_eq!(speed, v);
            assert!(displacement > limit);
            assert_eq!(limit, 0.5 * 0.1);
        }
        other => panic!("expected TooFast, got {other:?}"),
    }
}

// ------------------------------------------------------------------ 3. wall overlap

#[test]
fn builder_refuses_a_particle_overlapping_a_wall() {
    let r = 0.1;
    let make = || {
        builder()
            .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
            .particle(ParticleSpec::new(DVec2::new(0.0, 0.5 * r), r))
    };
    match make().build() {
        Err(ConfigError::InitialWallOverlap {
            particle,
            wall,
            overlap,
        }) => {
            assert_eq!((particle, wall), (0, 0));
            assert!((overlap - 0.5 * r).abs() < 1e-15);
        }
        other => panic!("expected InitialWallOverlap, got {other:?}"),
    }
    // The same opt-out as for particle overlaps.
    assert!(make().allow_initial_overlap(true).build().is_ok());
}

// ------------------------------------------------------------------ 4. domain

#[test]
fn a_domain_the_grid_cannot_cover_is_refused() {
    let r = builder()
        .particle(ParticleSpec::new(DVec2::new(-1e308, 0.0), 0.1))
        .particle(ParticleSpec::new(DVec2::new(1e308, 0.0), 0.1))
        .build();
    match r {
        Err(ConfigError::InvalidParameter { name, .. }) => assert_eq!(name, "domain extent"),
        other => panic!("expected `domain extent`, got {other:?}"),
    }
}

// ------------------------------------------------------------------ 5. run length

#[test]
fn run_for_refuses_nan_negative_and_endless_durations() {
    let mut sim = builder()
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .build()
        .unwrap();
    for d in [f64::NAN, -1.0, f64::INFINITY, 1e300] {
        match sim.run_for(d) {
            Err(StepError::InvalidDuration { duration, .. }) => {
                assert!(duration.is_nan() || duration == d);
            }
            other => panic!("run_for({d}): expected InvalidDuration, got {other:?}"),
        }
    }
    assert_eq!(sim.steps(), 0);
    sim.run_for(0.0).unwrap();
    sim.run_for(10.0 * sim.dt()).unwrap();
    assert_eq!(sim.steps(), 10);
}

// ------------------------------------------------------------------ 6. materials

#[test]
fn feed_material_is_checked_at_build_time_and_mass_of_is_total() {
    let region = FeedRegion::Box {
        lo: DVec2::new(0.1, 0.1),
        hi: DVec2::new(0.9, 0.9),
    };
    let model = WeibullBreakage::paper_cgs()
        .with_milling(0.04, FeedRecipe::new(0.1, region).with_material(5))
        .unwrap();
    let r = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
        .breakage(model)
        .particle(ParticleSpec::new(DVec2::new(0.5, 0.5), 0.1))
        .build();
    match r {
        Err(ConfigError::InvalidParameter { name, value, .. }) => {
            assert_eq!((name, value), ("feed material", 5.0));
        }
        other => panic!("expected `feed material`, got {other:?}"),
    }
    let sim = builder()
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .build()
        .unwrap();
    assert_eq!(sim.mass_of(0.1, 9), None);
    assert!(sim.mass_of(0.1, 0).is_some());
}

// ------------------------------------------------------------------ 7. counts and sizes

fn name_of<T: std::fmt::Debug>(r: Result<T, ConfigError>) -> &'static str {
    match r {
        Err(ConfigError::InvalidParameter { name, .. }) => name,
        Err(ConfigError::TooMany { what, .. }) => what,
        other => panic!("expected a named error, got {other:?}"),
    }
}

#[test]
fn counts_and_sizes_are_bounded_by_name() {
    let rim = DrumRim::new(DVec2::ZERO, 4.0, 100).build().unwrap();
    assert_eq!(
        name_of(
            Lifters::new(16, 0.3, 0.1)
                .with_particle_radius(1e-300)
                .build(&rim, DVec2::ZERO, 4.0)
        ),
        "lifter disks"
    );
    assert_eq!(
        name_of(Lifters::new(usize::MAX, 0.3, 0.1).build(&rim, DVec2::ZERO, 4.0)),
        "lifter count"
    );
    assert_eq!(
        name_of(DrumRim::new(DVec2::ZERO, 4.0, usize::MAX).build()),
        "rim count"
    );
    let mut mill = BallMill::section5();
    mill.amount = GrainAmount::Count(usize::MAX);
    assert_eq!(name_of(mill.build().map(|_| ())), "grain count");
    let mut mill = BallMill::section5();
    mill.rim_particles = usize::MAX;
    assert_eq!(name_of(mill.build().map(|_| ())), "rim count");
}

#[test]
fn analysis_grids_are_bounded_by_name() {
    use grist::analysis::Grid;
    assert_eq!(
        name_of(Grid::new([0.0, 0.0], [1.0, 1.0], usize::MAX, 2)),
        "grid cells"
    );
    assert_eq!(
        name_of(Grid::new([-f64::MAX, 0.0], [f64::MAX, 1.0], 10, 10)),
        "grid extent"
    );
}

// ------------------------------------------------------------------ 8. readers

const HEADER: &str = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-0.5 0.5\nITEM: ATOMS id type radius x y z\n";

fn lammps_reason(body: &str) -> (usize, String) {
    lammps_reason_text(&format!("{HEADER}{body}"))
}

fn lammps_reason_text(text: &str) -> (usize, String) {
    match parse_atoms::<D2>(text, Path::new("t.dump"), 1.0, &[]) {
        Err(OutputError::Parse { line, reason, .. }) => (line, reason),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn lammps_reader_refuses_bad_values_by_line_and_field() {
    let (line, why) = lammps_reason("1 1 nan 0 0 0\n2 1 0.5 2 0 0\n");
    assert_eq!(line, 10);
    assert!(why.contains("radius"), "{why}");
    let (line, why) = lammps_reason("1 1 0.5 0 0 0\n2 1 -0.5 2 0 0\n");
    assert_eq!(line, 11);
    assert!(why.contains("radius"), "{why}");
    let (_, why) = lammps_reason("1 1 0.5 inf 0 0\n2 1 0.5 2 0 0\n");
    assert!(why.contains('x'), "{why}");
    let (line, why) = lammps_reason("1 1 0.5 0 0 0\n1 1 0.5 2 0 0\n");
    assert_eq!(line, 11);
    assert!(why.contains("duplicate"), "{why}");
    let (_, why) = lammps_reason("1 nan 0.5 0 0 0\n2 1 0.5 2 0 0\n");
    assert!(why.contains("type"), "{why}");
    let (_, why) = lammps_reason("1 1 0.5 0 0 0\n");
    assert!(why.contains("NUMBER OF ATOMS"), "{why}");
    let (_, why) = lammps_reason_text("");
    assert!(why.contains("no snapshot"), "{why}");
    let (_, why) = lammps_reason_text("\n\n");
    assert!(why.contains("no snapshot"), "{why}");
}

const VTK: &str = "# vtk DataFile Version 3.0\ngrist particles t = 0.5\nASCII\nDATASET POLYDATA\nPOINTS 2 double\n0 0 0\n1 0 0\nPOINT_DATA 2\nSCALARS radius double 1\nLOOKUP_TABLE default\n";

fn vtk_reason(text: &str) -> String {
    match parse_frame::<D2>(text, Path::new("t.vtk"), None) {
        Err(OutputError::Parse { reason, .. }) => reason,
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn vtk_reader_refuses_bad_values_by_field() {
    let ok = format!("{VTK}0.5\n0.5\n");
    let f = parse_frame::<D2>(&ok, Path::new("t.vtk"), None).unwrap();
    assert_eq!(f.time, 0.5);
    assert!(vtk_reason(&format!("{VTK}nan\n0.5\n")).contains("radius"));
    assert!(vtk_reason(&format!("{VTK}0.5\n-1\n")).contains("radius"));
    let inf = ok.replace("1 0 0", "inf 0 0");
    assert!(vtk_reason(&inf).contains("position"));
    let bad_t = ok.replace("t = 0.5", "t = soon");
    assert!(vtk_reason(&bad_t).contains("time"));
    let dup = format!("{ok}SCALARS id double 1\nLOOKUP_TABLE default\n3\n3\n");
    assert!(vtk_reason(&dup).contains("duplicate"));
}

// ------------------------------------------------------------------ 9. wrong names

#[test]
fn extreme_radii_are_named_as_radii() {
    for r in [1e-300, 1e200] {
        match builder()
            .particle(ParticleSpec::new(DVec2::ZERO, r))
            .build()
        {
            Err(ConfigError::InvalidParticle {
                index, quantity, ..
            }) => assert_eq!((index, quantity), (0, "radius")),
            other => panic!("radius {r}: expected InvalidParticle radius, got {other:?}"),
        }
    }
}

#[test]
fn a_collapsed_time_step_is_refused_unless_allowed() {
    let law = PaperLaw {
        gamma_t: 1e12,
        ..PaperLaw::default()
    };
    let make = || {
        Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
            .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
    };
    match make().build() {
        Err(ConfigError::TimeStepCollapsed { cause, .. }) => assert_eq!(cause, "gamma_t"),
        other => panic!("expected TimeStepCollapsed, got {other:?}"),
    }
    let sim = make().max_dt_reduction(f64::INFINITY).build().unwrap();
    assert!(sim.dt() < 1e-12);
    // A fast drive.
    let spin = || {
        builder()
            .particle(ParticleSpec::new(DVec2::new(1.0, 0.0), 0.1))
            .particle(ParticleSpec::new(DVec2::new(3.0, 0.0), 0.1))
            .driven_group(
                vec![0],
                Motion::Rotation {
                    centre: DVec2::ZERO,
                    omega: 1e12,
                    ramp: 0.0,
                },
            )
    };
    match spin().build() {
        Err(ConfigError::TimeStepCollapsed { cause, .. }) => assert_eq!(cause, "boundary speed"),
        other => panic!("expected TimeStepCollapsed, got {other:?}"),
    }
    // An explicit dt above the boundary-speed bound names that bound.
    match spin().dt(1e-6).build() {
        Err(ConfigError::TimeStepTooLarge { reason, .. }) => {
            assert!(reason.contains("boundary"), "{reason}");
        }
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    }
}

#[test]
fn a_particle_in_two_driven_groups_is_refused() {
    let r = builder()
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .particle(ParticleSpec::new(DVec2::new(1.0, 0.0), 0.1))
        .driven_group(vec![0], Motion::Fixed)
        .driven_group(vec![1, 0], Motion::Fixed);
    match r.build() {
        Err(ConfigError::InvalidParameter { name, value, .. }) => {
            assert_eq!((name, value), ("driven_group member", 0.0));
        }
        other => panic!("expected `driven_group member`, got {other:?}"),
    }
}
