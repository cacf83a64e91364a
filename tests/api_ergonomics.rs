//! The user-facing shortcuts of issue 11, items 5-6: a user wall into `WallShape`, the
//! prelude's wall, frame and analysis types, `FrameContact::new`, the Hertz laws at the
//! crate root, `ChainParams::with_include_driven`, driven-group handles, and the z-spin
//! accessors of `Dim`.

use glam::{DVec2, DVec3};
use grist::boundary::group_load;
use grist::prelude::*;

/// A floor at y = 0 written by a user (the prelude's `Wall` and `WallTouch`).
#[derive(Debug)]
struct Floor;

impl<D: Dim> Wall<D> for Floor {
    fn touch(&self, _t: f64, centre: D::Vector, radius: f64) -> Option<WallTouch<D>> {
        let overlap = radius - centre.component(1);
        (overlap > 0.0).then(|| WallTouch {
            normal: D::unit(1),
            overlap,
            surface_velocity: D::Vector::ZERO,
        })
    }
}

/// Expected: a boxed user wall goes straight into `builder.wall` (and `WallShape::custom`
/// names it), and a disk dropped on it comes to rest at the overlap `m g / Y`, as on a
/// `Plane`.
#[test]
fn a_user_wall_goes_into_the_builder() {
    let drop_on = |wall: WallShape<D2>| {
        let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
            .gravity(DVec2::new(0.0, -981.0))
            .wall(wall)
            .particle(ParticleSpec::new(DVec2::new(0.0, 0.1), 0.1))
            .build()
            .unwrap();
        sim.run_for(0.05).unwrap();
        0.1 - sim.particles().pos[0].y
    };
    let m = 2.5 * std::f64::consts::PI * 0.01;
    let boxed = drop_on(WallShape::from(Box::new(Floor)));
    let custom = drop_on(WallShape::custom(Floor));
    assert!((boxed - m * 981.0 / 8.0e6).abs() < 1e-3 * boxed);
    assert_eq!(boxed, custom);
    let sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
        .wall(Box::new(Floor))
        .build()
        .unwrap();
    assert!(matches!(sim.walls()[0], WallShape::Custom(_)));
}

/// Expected: groups are addressed by the handle `push_driven_group` returns: the second of
/// two bars carries the resting disk's weight, the first nothing.
#[test]
fn driven_groups_by_handle() {
    let mut b = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
        .gravity(DVec2::new(0.0, -981.0));
    let far: Vec<usize> = (0..3)
        .map(|k| {
            b.push_particle(ParticleSpec::new(
                DVec2::new(0.2 * k as f64 + 5.0, 0.0),
                0.1,
            ))
        })
        .collect();
    let near: Vec<usize> = (0..3)
        .map(|k| {
            b.push_particle(ParticleSpec::new(
                DVec2::new(0.2 * k as f64 - 0.2, 0.0),
                0.1,
            ))
        })
        .collect();
    let far = b.push_driven_group(far, Motion::Fixed);
    let near = b.push_driven_group(near, Motion::Fixed);
    assert_eq!((far, near), (DrivenGroupId(0), DrivenGroupId(1)));
    let mut sim = b
        .particle(ParticleSpec::new(DVec2::new(0.1, 0.2), 0.1))
        .build()
        .unwrap();
    sim.run_for(0.1).unwrap();
    assert_eq!(sim.driven_group(near).unwrap().members.len(), 3);
    assert!(sim.driven_group(DrivenGroupId(2)).is_none());
    let w = sim.particles().mass[6] * 981.0;
    let on_near = group_load(&sim, near, DVec2::ZERO).unwrap();
    assert!((on_near.force.y + w).abs() < 1e-3 * w);
    assert_eq!(
        group_load(&sim, far, DVec2::ZERO).unwrap().force,
        DVec2::ZERO
    );
    // A plain index still addresses a group.
    assert_eq!(group_load(&sim, 1, DVec2::ZERO), Some(on_near));
    let meter = PowerMeter::<D2>::new(DVec2::ZERO, 0.0).with_group(near);
    assert!(meter.mean_power().is_none());
}

/// Expected: a frame built with `FrameContact::new` (no normal, overlap or tangential force
/// to fill) gives the pressures and chains of one with all fields: a straight line of
/// three grains at 1500 force units is one chain; with `with_include_driven(true)` a
/// driven end grain joins it.
#[test]
fn frames_from_short_contacts() {
    let mut flags = vec![grist::Flags::default(); 4];
    flags[3] = grist::Flags(grist::Flags::DRIVEN);
    let f = Frame::<D2> {
        positions: (0..4).map(|k| DVec2::new(0.2 * k as f64, 0.0)).collect(),
        radii: vec![0.1; 4],
        flags,
        contacts: (0..3)
            .map(|k| FrameContact::new(k + 1, Partner::Particle(k), 1500.0))
            .collect(),
        ..Frame::default()
    };
    let full: Vec<FrameContact<D2>> = f
        .contacts
        .iter()
        .map(|c| {
            c.with_normal(DVec2::X)
                .with_overlap(1e-4)
                .with_tangential_force(DVec2::Y)
        })
        .collect();
    let p = Pressures::from_frame(&f);
    let chains = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    let mut g = f.clone();
    g.contacts = full;
    let q = Pressures::from_frame(&g);
    assert_eq!(
        ForceChains::find(&g, &q, &ChainParams::default())
            .unwrap()
            .len(),
        chains.len()
    );
    assert_eq!(chains.len(), 1);
    assert_eq!(chains.iter().next().unwrap().len(), 3);
    let with_driven = ChainParams::default().with_include_driven(true);
    assert!(with_driven.include_driven);
    let chains = ForceChains::find(&f, &p, &with_driven).unwrap();
    assert_eq!(chains.iter().next().unwrap().len(), 4);
}

/// Expected: the Hertz laws are at the crate root like the other laws.
#[test]
fn hertz_laws_at_the_root() {
    let _: grist::Hertz = grist::Hertz::default();
    let _: grist::HertzMindlin = grist::HertzMindlin::default();
    let _: grist::HertzDisk = grist::HertzDisk::default();
}

/// The z spin of any dimension, written once.
fn spin_up<D: Dim>(w: D::Angular, by: f64) -> D::Angular {
    D::angular_z(D::spin_z(w) + by)
}

/// Expected: `Dim::spin_z` reads and `Dim::angular_z` makes the spin about z in both
/// dimensions (3D: the z component, the others untouched by `spin_z`).
#[test]
fn z_spin_accessors() {
    assert_eq!(spin_up::<D2>(1.5, 2.0), 3.5);
    assert_eq!(
        spin_up::<D3>(DVec3::new(7.0, 8.0, 1.5), 2.0),
        DVec3::new(0.0, 0.0, 3.5)
    );
    assert_eq!(D3::spin_z(DVec3::new(7.0, 8.0, -1.0)), -1.0);
    assert_eq!(D2::angular_z(0.25), 0.25);
}
