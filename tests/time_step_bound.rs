//! The time-step bound uses the lightest contact the scene can form (issue 11, item 3):
//! a free particle on a wall has `m_eff = m` (walls have infinite mass), a free pair
//! `m_a m_b / (m_a + m_b)` of the two lightest free particles, a declared smallest radius
//! two particles of that radius, and a breakage model that may insert particles without
//! stating a smallest radius two copies of the lightest particle. The error names the
//! contact. `CundallStrack`'s dashpots enter the bound like `PaperLaw`'s.
//!
//! CGS units: `Y = 8e6` g s^-2, density 2.5 g cm^-3, disk thickness 1 cm. With all dashpots
//! off, velocity Verlet's bound is exactly `2 / omega0`, `omega0 = sqrt(Y / m_eff)`.

use glam::{DVec2, DVec3};
use grist::contact::ContactTimescale;
use grist::prelude::*;
use grist::sim::LimitingContact;
use std::f64::consts::PI;

const Y: f64 = 8.0e6;
const G: f64 = 981.0;

fn disk_mass(r: f64) -> f64 {
    2.5 * PI * r * r
}

/// The paper's law without dashpots: the bound is the spring's alone.
fn springy() -> PaperLaw {
    PaperLaw {
        gamma_n: 0.0,
        gamma_t: 0.0,
        ..PaperLaw::default()
    }
}

fn verlet_bound(m_eff: f64) -> f64 {
    2.0 / (Y / m_eff).sqrt()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

/// A disk resting on a plane under gravity, displaced by `amplitude` times its equilibrium
/// overlap `m g / Y`, with time step `dt` (`None`: the builder's choice).
fn disk_on_wall(
    dt: Option<f64>,
    amplitude: f64,
) -> Result<Simulation<D2, PaperLaw, VelocityVerlet<D2>>, ConfigError> {
    let r = 0.1;
    let eq = disk_mass(r) * G / Y;
    let mut b = Simulation::<D2, _, _>::builder(springy(), VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -G))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y)?)
        .allow_initial_overlap(true)
        .particle(ParticleSpec::new(
            DVec2::new(0.0, r - eq * (1.0 + amplitude)),
            r,
        ));
    if let Some(dt) = dt {
        b = b.dt(dt);
    }
    b.build()
}

/// Expected: a lone disk on a wall is bounded by its own mass (`m_eff = m`, not `m / 2`),
/// and 0.95 x `2 / omega0(m)` is stable there: the resting contact, started 20 % off its
/// equilibrium, keeps its oscillation bounded over 20 000 steps (Verlet's amplitude
/// factor at `omega h = 1.9` is `1 / sqrt(1 - 0.95^2)` = 3.2; an unstable step grows it
/// geometrically). 1.01 x is refused, naming the particle on the wall.
#[test]
fn a_disk_on_a_wall_is_bounded_by_its_own_mass() {
    let m = disk_mass(0.1);
    let sim = disk_on_wall(None, 0.2).unwrap();
    assert!(close(sim.stability_limit(), verlet_bound(m)));
    assert_eq!(sim.limiting_contact(), LimitingContact::Wall(ParticleId(0)));

    let eq = m * G / Y;
    let mut sim = disk_on_wall(Some(0.95 * verlet_bound(m)), 0.2).unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..20_000 {
        sim.step().unwrap();
        let overlap = 0.1 - sim.particles().pos[0].y;
        worst = worst.max((overlap - eq).abs() / eq);
    }
    assert!(worst < 0.2 * 4.0, "oscillation grew to {worst} x eq");

    let err = disk_on_wall(Some(1.01 * verlet_bound(m)), 0.2).unwrap_err();
    match &err {
        ConfigError::TimeStepTooLarge { contact, limit, .. } => {
            assert_eq!(*contact, Some(LimitingContact::Wall(ParticleId(0))));
            assert!(close(*limit, verlet_bound(m)));
        }
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    }
    assert!(
        err.to_string().contains("set by particle 0 on a wall"),
        "{err}"
    );
}

/// Expected: three free disks of radii 0.1, 0.05, 0.08 (ids 0, 1, 2) are bounded by the
/// pair of the two lightest, ids 1 and 2, `m_eff = m1 m2 / (m1 + m2)`; the error names
/// "pair 1-2". A wall in the scene changes nothing (a wall contact is heavier).
#[test]
fn free_disks_are_bounded_by_the_two_lightest() {
    let scene = |dt: Option<f64>| {
        let mut b = Simulation::<D2, _, _>::builder(springy(), VelocityVerlet::new())
            .wall(Plane::new(DVec2::new(0.0, -1.0), DVec2::Y).unwrap())
            .particle(ParticleSpec::new(DVec2::new(0.0, 0.0), 0.1))
            .particle(ParticleSpec::new(DVec2::new(1.0, 0.0), 0.05))
            .particle(ParticleSpec::new(DVec2::new(2.0, 0.0), 0.08));
        if let Some(dt) = dt {
            b = b.dt(dt);
        }
        b.build()
    };
    let (m1, m2) = (disk_mass(0.05), disk_mass(0.08));
    let bound = verlet_bound(m1 * m2 / (m1 + m2));
    let sim = scene(None).unwrap();
    assert!(close(sim.stability_limit(), bound));
    assert_eq!(
        sim.limiting_contact(),
        LimitingContact::Pair(ParticleId(1), ParticleId(2))
    );
    assert!(scene(Some(0.99 * bound)).is_ok());
    let err = scene(Some(1.01 * bound)).unwrap_err();
    assert!(err.to_string().contains("set by pair 1-2"), "{err}");
}

/// Expected: a declared smallest radius (builder hint) bounds the step by two particles of
/// that radius, also for a lone disk on a wall.
#[test]
fn a_declared_smallest_radius_bounds_the_step() {
    let sim = Simulation::<D2, _, _>::builder(springy(), VelocityVerlet::new())
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .particle(ParticleSpec::new(DVec2::new(0.0, 0.2), 0.1))
        .min_radius(0.02)
        .build()
        .unwrap();
    assert!(close(
        sim.stability_limit(),
        verlet_bound(disk_mass(0.02) / 2.0)
    ));
    assert_eq!(
        sim.limiting_contact(),
        LimitingContact::SmallestRadius(0.02)
    );
}

/// A breakage model that may insert particles but states no smallest radius.
#[derive(Debug)]
struct Unstated;

impl Breakage<D2> for Unstated {
    type PairState = ();
}

/// Expected: with a breakage model that may insert particles of unknown size, a lone disk
/// is bounded as a pair of two copies of itself (`m / 2`), the conservative rule; the
/// error says so.
#[test]
fn unstated_fragments_keep_the_conservative_rule() {
    let scene = |dt: Option<f64>| {
        let mut b = Simulation::<D2, _, _>::builder(springy(), VelocityVerlet::new())
            .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
            .particle(ParticleSpec::new(DVec2::new(0.0, 0.2), 0.1))
            .breakage(Unstated);
        if let Some(dt) = dt {
            b = b.dt(dt);
        }
        b.build()
    };
    let bound = verlet_bound(disk_mass(0.1) / 2.0);
    assert!(close(scene(None).unwrap().stability_limit(), bound));
    let err = scene(Some(1.01 * bound)).unwrap_err();
    assert!(
        err.to_string().contains("two copies of particle 0"),
        "{err}"
    );
}

fn cundall(gamma_n: f64, gamma_t: f64) -> CundallStrack {
    CundallStrack {
        gamma_n,
        gamma_t,
        mu: 1e3,
        ..CundallStrack::default()
    }
}

/// Expected: `CundallStrack`'s dashpots bound the step as `PaperLaw`'s do. Velocity
/// Verlet's viscous bound is `0.95 / rate` with the slip rate `3 gamma_t` for disks and
/// `3.5 gamma_t` for spheres; a normal dashpot combines with the spring as
/// `1 / (1 / h_spring + 1 / h_damping)`.
#[test]
fn cundall_strack_dashpots_bound_the_step() {
    let gamma_t = 1.0e5;
    let disk = Simulation::<D2, _, _>::builder(cundall(0.0, gamma_t), VelocityVerlet::new())
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .build()
        .unwrap();
    assert!(close(disk.stability_limit(), 0.95 / (3.0 * gamma_t)));
    let sphere = Simulation::<D3, _, _>::builder(cundall(0.0, gamma_t), VelocityVerlet::new())
        .particle(ParticleSpec::new(DVec3::ZERO, 0.1))
        .build()
        .unwrap();
    assert!(close(sphere.stability_limit(), 0.95 / (3.5 * gamma_t)));
    let err = Simulation::<D2, _, _>::builder(cundall(0.0, gamma_t), VelocityVerlet::new())
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .dt(1.01 * 0.95 / (3.0 * gamma_t))
        .build()
        .unwrap_err();
    assert!(err.to_string().contains("gamma_t"), "{err}");

    let gamma_n = 2000.0;
    let normal = Simulation::<D2, _, _>::builder(cundall(gamma_n, 0.0), VelocityVerlet::new())
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .build()
        .unwrap();
    let spring = verlet_bound(disk_mass(0.1));
    let expected = 1.0 / (1.0 / spring + gamma_n / 0.95);
    assert!(close(normal.stability_limit(), expected));
}

/// `CundallStrack` with its dashpots hidden from the bound (the law before the fix).
#[derive(Clone, Debug)]
struct Hidden(CundallStrack);

impl ContactLaw<D2> for Hidden {
    type History = DVec2;
    fn force(&self, g: &ContactGeometry<D2>, h: &mut DVec2) -> ContactForce<D2> {
        <CundallStrack as ContactLaw<D2>>::force(&self.0, g, h)
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        <CundallStrack as ContactLaw<D2>>::timescale(&self.0, m_eff)
    }
}

/// Expected: the bound is the real one. A disk sliding at 1 cm/s on a plane with
/// `gamma_t = 1e5` (`mu = 1e3`: the dashpot is capped only near 10 cm/s), at the step the
/// spring alone allows (0.9 x `2 / omega0`), has its slip mode at `3 gamma_t h` = 54 > 1.9:
/// the slip speed grows until the Coulomb cap stops it (measured: 235 cm/s after 200
/// steps; a sliding disk must slow down). At the step the fixed bound gives, it decays.
#[test]
fn the_hidden_dashpot_blows_up_where_the_old_bound_allowed() {
    let gamma_t = 1.0e5;
    let law = cundall(0.0, gamma_t);
    let r = 0.1;
    let eq = disk_mass(r) * G / Y;
    let spec = ParticleSpec::new(DVec2::new(0.0, r - eq), r).with_velocity(DVec2::new(1.0, 0.0));
    fn slip_after<L: ContactLaw<D2>>(sim: &mut Simulation<D2, L, VelocityVerlet<D2>>) -> f64 {
        for _ in 0..200 {
            if sim.step().is_err() {
                return f64::INFINITY;
            }
        }
        let p = sim.particles();
        (p.vel[0].x + p.spin[0] * p.radius[0]).abs()
    }
    let old_dt = 0.9 * verlet_bound(disk_mass(r));
    let mut hidden = Simulation::<D2, _, _>::builder(Hidden(law), VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -G))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .allow_initial_overlap(true)
        .particle(spec)
        .dt(old_dt)
        .build()
        .unwrap();
    let blown = slip_after(&mut hidden);
    assert!(blown > 100.0, "slip {blown} cm/s did not grow");

    let refused = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -G))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .allow_initial_overlap(true)
        .particle(spec)
        .dt(old_dt)
        .build();
    assert!(matches!(refused, Err(ConfigError::TimeStepTooLarge { .. })));
    let mut fixed = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -G))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .allow_initial_overlap(true)
        .particle(spec)
        .build()
        .unwrap();
    let settled = slip_after(&mut fixed);
    assert!(settled < 1.0, "slip {settled} cm/s did not decay");
}
