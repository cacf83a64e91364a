//! Broad phase against brute force, and per-contact state carried over by id.
//!
//! The pair list must hold every pair with `|r_ij| < R_i + R_j + skin` right after a rebuild
//! and every touching pair at every step in between, for strongly polydisperse sizes (radius
//! ratio up to 20), after moves, insertions and removals.

use glam::{DVec2, DVec3};
use grist::neighbor::NeighborList;
use grist::prelude::*;
use grist::Particles;
use proptest::prelude::*;
use std::collections::BTreeSet;

/// A law without forces: particles fly freely, so the test controls every move.
#[derive(Clone, Debug)]
struct Ghost;

impl<D: Dim> ContactLaw<D> for Ghost {
    type History = ();
    fn force(&self, _g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
        ContactForce::default()
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        let omega0 = (1.0 / m_eff).sqrt();
        ContactTimescale {
            contact_time: std::f64::consts::PI / omega0,
            omega0,
        }
    }
}

type Pairs = BTreeSet<(u32, u32)>;

/// Brute force: pairs (by id) with gap below `skin`, driven-driven pairs excluded.
fn brute<D: Dim>(p: &Particles<D>, skin: f64) -> Pairs {
    let mut out = Pairs::new();
    for a in 0..p.len() {
        for b in (a + 1)..p.len() {
            if p.flags[a].is_driven() && p.flags[b].is_driven() {
                continue;
            }
            let reach = p.radius[a] + p.radius[b] + skin;
            if (p.pos[a] - p.pos[b]).length_squared() < reach * reach {
                let (x, y) = (p.id[a].0, p.id[b].0);
                out.insert((x.min(y), x.max(y)));
            }
        }
    }
    out
}

fn listed<D: Dim, H: Copy + Default + PartialEq, S: Copy + Default + PartialEq>(
    list: &NeighborList<D, H, S>,
) -> Pairs {
    list.pairs()
        .iter()
        .map(|e| {
            let (a, b) = list.ids_of(e).expect("ids of a listed pair");
            assert!(a < b, "pair not oriented by id: {a:?} {b:?}");
            (a.0, b.0)
        })
        .collect()
}

/// A polydisperse scene: `radii` in [r_max / 20, r_max], log-uniform, positions in a box.
fn scene_strategy(dim: usize) -> impl Strategy<Value = Vec<(Vec<f64>, f64, Vec<f64>, bool)>> {
    let particle = (
        proptest::collection::vec(-1.0f64..1.0, dim),
        0.0f64..1.0,
        proptest::collection::vec(-1.0f64..1.0, dim),
        proptest::bool::weighted(0.1),
    );
    proptest::collection::vec(particle, 2..120)
}

fn radius(u: f64) -> f64 {
    // log-uniform between 0.005 and 0.1: ratio 20.
    0.1 * (20.0f64).powf(-u)
}

fn check_scene<D: Dim>(scene: &[(Vec<f64>, f64, Vec<f64>, bool)], box_size: f64, seed: u64) {
    let specs: Vec<ParticleSpec<D>> = scene
        .iter()
        .map(|(x, u, v, driven)| {
            let s = ParticleSpec::new(D::Vector::from_components(x) * box_size, radius(*u))
                .with_velocity(D::Vector::from_components(v) * 0.3);
            if *driven {
                s.driven()
            } else {
                s
            }
        })
        .collect();
    let skin = 0.01;
    let mut sim = Simulation::<D, _, _>::builder(Ghost, VelocityVerlet::new())
        .particles(specs)
        .allow_initial_overlap(true)
        .skin(skin)
        .dt(1e-3)
        .build()
        .expect("build");
    // 1. a fresh list equals brute force exactly.
    let mut fresh: NeighborList<D, (), ()> = NeighborList::new(skin);
    fresh.rebuild(sim.particles());
    assert_eq!(listed(&fresh), brute(sim.particles(), skin));
    assert_eq!(listed(sim.neighbor_list()), brute(sim.particles(), skin));
    // 2. moves (free flight), insertions and removals.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut rebuilds = sim.neighbor_list().rebuilds();
    for step in 0..60 {
        if step % 15 == 7 {
            // remove a random particle, insert a small and a large one
            let k = rng.random_range(0..sim.particles().len());
            let id = sim.particles().id[k];
            sim.remove(id).expect("remove");
            for r in [0.005, 0.1] {
                let x: Vec<f64> = (0..D::N).map(|_| rng.random_range(-1.0..1.0)).collect();
                sim.insert(ParticleSpec::new(
                    D::Vector::from_components(&x) * box_size,
                    r,
                ))
                .expect("insert");
            }
        }
        // Ghost particles pass through each other: deep overlaps are expected here.
        match sim.step() {
            Ok(()) | Err(StepError::Interpenetration { .. }) => {}
            Err(e) => panic!("step {step}: {e}"),
        }
        let p = sim.particles();
        let list = listed(sim.neighbor_list());
        if sim.neighbor_list().rebuilds() != rebuilds {
            rebuilds = sim.neighbor_list().rebuilds();
            assert_eq!(list, brute(p, skin), "after rebuild at step {step}");
        } else {
            let touching = brute(p, 0.0);
            assert!(
                touching.is_subset(&list),
                "step {step}: touching pairs missing from the list: {:?}",
                touching.difference(&list).collect::<Vec<_>>()
            );
        }
    }
    assert!(rebuilds > 3, "moves should have triggered rebuilds");
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(11),
        ..ProptestConfig::default()
    })]

    #[test]
    fn pair_list_matches_brute_force_2d(scene in scene_strategy(2), dense in 0.2f64..1.0, seed in 0u64..1000) {
        check_scene::<D2>(&scene, dense, seed);
    }

    #[test]
    fn pair_list_matches_brute_force_3d(scene in scene_strategy(3), dense in 0.2f64..1.0, seed in 0u64..1000) {
        check_scene::<D3>(&scene, dense, seed);
    }
}

/// A line of disks sliding on a floor with Cundall-Strack friction: every disk's wall
/// history must stay its own when another disk is removed (dense indices change).
#[test]
fn wall_history_follows_ids_across_removal() {
    let law = CundallStrack::default();
    let mut b = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -981.0))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        // the disks start pressed into the floor on purpose
        .allow_initial_overlap(true);
    for k in 0..4 {
        // alternating slip directions give histories of opposite signs
        let vx = if k % 2 == 0 { 0.3 } else { -0.3 };
        b = b.particle(
            ParticleSpec::new(DVec2::new(f64::from(k) * 0.5, 0.1 - 1.2e-5), 0.1)
                .with_velocity(DVec2::new(vx, 0.0)),
        );
    }
    let mut sim = b.build().unwrap();
    sim.run_steps(20).unwrap();
    let history_of = |sim: &Simulation<D2, CundallStrack, VelocityVerlet<D2>>, id: u32| {
        sim.wall_contacts()
            .iter()
            .find(|c| c.id == ParticleId(id))
            .map(|c| c.history)
            .expect("disk on the floor")
    };
    let before: Vec<DVec2> = (0..4).map(|k| history_of(&sim, k)).collect();
    assert!(before[0].x > 0.0 && before[3].x < 0.0, "{before:?}");
    // Removing id 0 moves id 3 into dense slot 0.
    sim.remove(ParticleId(0)).unwrap();
    sim.step().unwrap();
    for k in 1..4u32 {
        let h = history_of(&sim, k);
        let step = (h - before[k as usize]).length();
        assert!(
            step < 0.2 * before[k as usize].length(),
            "disk {k}: history jumped from {:?} to {h:?}",
            before[k as usize]
        );
    }
}

/// Pair history (tangential spring) survives rebuilds, insertion and removal by id.
#[test]
fn pair_history_survives_rebuild_insert_remove() {
    // Two disks pressed together by opposite walls? Simpler: a disk resting on a heavy
    // driven disk while sliding over it, plus bystanders that are inserted and removed.
    let law = CundallStrack::default();
    let mut sim = Simulation::<D3, _, _>::builder(law, VelocityVerlet::new())
        .gravity(DVec3::new(0.0, -981.0, 0.0))
        .particle(ParticleSpec::new(DVec3::ZERO, 0.1).driven())
        .particle(
            ParticleSpec::new(DVec3::new(0.0, 0.2 - 1e-5, 0.0), 0.1)
                .with_velocity(DVec3::new(0.0, 0.0, 0.2)),
        )
        .particle(ParticleSpec::new(DVec3::new(3.0, 0.0, 0.0), 0.1))
        .allow_initial_overlap(true)
        .build()
        .unwrap();
    sim.run_steps(10).unwrap();
    let hist = |sim: &Simulation<D3, CundallStrack, VelocityVerlet<D3>>| {
        let list = sim.neighbor_list();
        list.pairs()
            .iter()
            .find(|e| list.ids_of(e) == Some((ParticleId(0), ParticleId(1))))
            .map(|e| e.history)
            .expect("pair listed")
    };
    let h0 = hist(&sim);
    // i = id 0 (driven, at rest), j = id 1 sliding to +z: the slip of i is along -z.
    assert!(h0.z < 0.0, "{h0:?}");
    let r0 = sim.neighbor_list().rebuilds();
    sim.remove(ParticleId(2)).unwrap();
    sim.insert(ParticleSpec::new(DVec3::new(-3.0, 0.0, 0.0), 0.05))
        .unwrap();
    sim.step().unwrap();
    assert!(sim.neighbor_list().rebuilds() > r0);
    let h1 = hist(&sim);
    assert!((h1 - h0).length() < 0.2 * h0.length(), "{h0:?} -> {h1:?}");
}

/// Frames and stored energy between an edit and the next step (stale pair list) still use
/// each contact's stored history, found by id, for pairs and walls.
#[test]
fn frame_after_an_edit_keeps_histories() {
    let law = CundallStrack::default();
    let mut sim = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -981.0))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .particle(ParticleSpec::new(DVec2::new(5.0, 0.1 - 1e-5), 0.1))
        .particle(ParticleSpec::new(DVec2::new(0.0, 0.1 - 1e-5), 0.1).driven())
        .particle(
            ParticleSpec::new(DVec2::new(0.0, 0.3 - 2e-5), 0.1).with_velocity(DVec2::new(0.2, 0.0)),
        )
        .particle(
            ParticleSpec::new(DVec2::new(2.0, 0.1 - 1e-5), 0.1)
                .with_velocity(DVec2::new(-0.2, 0.0)),
        )
        .allow_initial_overlap(true)
        .build()
        .unwrap();
    sim.run_steps(10).unwrap();
    let tangential = |sim: &Simulation<D2, CundallStrack, VelocityVerlet<D2>>| {
        let fr = sim.frame();
        let mut v: Vec<(u32, f64)> = fr
            .contacts
            .iter()
            .map(|c| (fr.ids[c.a].0, c.tangential_force.x))
            .collect();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    };
    let before = tangential(&sim);
    let energy = sim.elastic_energy();
    // id 0 rests on the floor without slip: its contact stores only the normal spring.
    let fr = sim.frame();
    let xi0 = fr
        .contacts
        .iter()
        .find(|c| fr.ids[c.a] == ParticleId(0))
        .map(|c| c.overlap)
        .unwrap();
    assert!(before.iter().any(|(_, f)| f.abs() > 0.0), "{before:?}");
    // Removing id 0 moves id 3 into dense slot 0 and leaves the pair list stale.
    sim.remove(ParticleId(0)).unwrap();
    let after = tangential(&sim);
    let expect: Vec<(u32, f64)> = before.into_iter().filter(|(id, _)| *id != 0).collect();
    assert_eq!(after.len(), expect.len(), "{after:?} vs {expect:?}");
    for ((ia, fa), (ib, fb)) in after.iter().zip(&expect) {
        assert_eq!(ia, ib);
        assert!(
            (fa - fb).abs() <= 1e-12 * fb.abs().max(1e-30),
            "{fa} vs {fb}"
        );
    }
    let expect_energy = energy - 0.5 * 8.0e6 * xi0 * xi0;
    assert!(
        (sim.elastic_energy() / expect_energy - 1.0).abs() < 1e-9,
        "{} vs {expect_energy}",
        sim.elastic_energy()
    );
}
