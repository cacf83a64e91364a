//! The `parallel` feature gives bit-identical results for 1, 2 and 4 threads: the full
//! state (positions, velocities, spins, forces, torques, pair-list state) after a few
//! hundred steps of a drum bed large enough to be split into two owner chunks of the force
//! loop (6000 disks plus the rim, 4096 per chunk), so cross-chunk pairs and their
//! reactions are exercised.
#![cfg(feature = "parallel")]

#[path = "../examples/throughput/scenes.rs"]
mod scenes;

use grist::prelude::*;
use grist::Integrator;

/// Every bit of the state that the next step depends on.
fn state<I: Integrator<D2>>(sim: &Simulation<D2, PaperLaw, I>) -> Vec<u64> {
    let p = sim.particles();
    let mut out = Vec::new();
    for i in 0..p.len() {
        out.push(u64::from(p.id[i].0));
        for v in [p.pos[i], p.vel[i], p.force[i]] {
            out.extend([v.x.to_bits(), v.y.to_bits()]);
        }
        out.extend([p.spin[i].to_bits(), p.torque[i].to_bits()]);
    }
    for e in sim.neighbor_list().pairs() {
        out.extend([
            u64::from(e.i),
            u64::from(e.j),
            e.normal_force.to_bits(),
            u64::from(e.touching),
        ]);
    }
    out
}

fn run<I: Integrator<D2>>(threads: usize, integrator: I) -> (Vec<u64>, usize, usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        // The lattice squeezed to 80 %: a quarter of the neighbours overlap (by < 0.05 cm).
        let mut scene = scenes::drum_initial(6000).unwrap();
        for d in &mut scene.disks {
            d.pos *= 0.8;
        }
        let mut sim = scenes::build(
            &scene,
            scenes::production_law(),
            integrator,
            scene.omega,
            scenes::DT,
        )
        .unwrap();
        sim.run_steps(300).unwrap();
        let touching = sim
            .neighbor_list()
            .pairs()
            .iter()
            .filter(|e| e.touching)
            .count();
        (state(&sim), sim.neighbor_list().pairs().len(), touching)
    })
}

fn check<I: Integrator<D2>>(make: impl Fn() -> I) {
    let (one, pairs, touching) = run(1, make());
    // Large enough for several chunks of pairs (2048) and particles (1024), with contacts.
    assert!(pairs > 4 * 2048, "{pairs} pairs");
    assert!(touching > 1000, "{touching} touching pairs");
    for threads in [2, 4] {
        let (many, _, _) = run(threads, make());
        assert_eq!(one.len(), many.len());
        let first = one.iter().zip(&many).position(|(a, b)| a != b);
        assert_eq!(first, None, "{threads} threads differ from 1 thread");
    }
}

#[test]
fn verlet_is_bit_identical_for_1_2_4_threads() {
    check(VelocityVerlet::new);
}

#[test]
fn gear6_is_bit_identical_for_1_2_4_threads() {
    check(Gear6::new);
}
