//! Cost of the section-5 observables per frame: pressures (Eq. 21), force chains (linear,
//! the default, and network), the bundled `Observables::sample` and a snapshot rendered to
//! PNG, on a synthetic triangular packing of disks (every neighbour pair in contact, forces random in
//! [0, 4000] g cm s^-2 with a fixed seed).
//!
//! `cargo bench --bench analysis`

#![allow(missing_docs)] // criterion_group! generates an undocumented function

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::DVec2;
use grist::analysis::{
    ChainFinder, ChainParams, ChainTopology, ForceChains, Grid, Observables, ObservablesConfig,
    Pressures,
};
use grist::frame::{Frame, FrameContact, Partner};
use grist::io::picture::{ColorScale, Snapshot};
use grist::{Flags, D2};
use rand::{Rng, SeedableRng};
use std::hint::black_box;

/// `n` x `n` disks of radius 0.5 on a triangular lattice, contacts to the three "forward"
/// neighbours.
fn packing(n: usize) -> Frame<D2> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    let h = 3f64.sqrt() / 2.0;
    let mut positions = Vec::with_capacity(n * n);
    for iy in 0..n {
        for ix in 0..n {
            let x = ix as f64 + if iy % 2 == 1 { 0.5 } else { 0.0 };
            positions.push(DVec2::new(x, iy as f64 * h));
        }
    }
    let idx = |ix: usize, iy: usize| iy * n + ix;
    let mut contacts = Vec::with_capacity(3 * n * n);
    let mut push = |a: usize, b: usize, rng: &mut rand_pcg::Pcg64| {
        contacts.push(FrameContact {
            a,
            b: Partner::Particle(b),
            normal: (positions[a] - positions[b]).normalize(),
            overlap: 1e-4,
            normal_force: rng.random_range(0.0..4000.0),
            tangential_force: DVec2::ZERO,
        });
    };
    for iy in 0..n {
        for ix in 0..n {
            let a = idx(ix, iy);
            if ix + 1 < n {
                push(a, idx(ix + 1, iy), &mut rng);
            }
            if iy + 1 < n {
                let odd = iy % 2 == 1;
                push(a, idx(ix, iy + 1), &mut rng);
                if odd && ix + 1 < n {
                    push(a, idx(ix + 1, iy + 1), &mut rng);
                } else if !odd && ix > 0 {
                    push(a, idx(ix - 1, iy + 1), &mut rng);
                }
            }
        }
    }
    let m = positions.len();
    Frame {
        positions,
        radii: vec![0.5; m],
        masses: vec![1.0; m],
        flags: vec![Flags::default(); m],
        velocities: vec![DVec2::ZERO; m],
        spins: vec![0.0; m],
        contacts,
        ..Frame::default()
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("analysis");
    for n in [36, 100] {
        let f = packing(n);
        let particles = f.positions.len();
        let mut p = Pressures::from_frame(&f);
        g.bench_with_input(BenchmarkId::new("pressures", particles), &f, |b, f| {
            b.iter(|| p.compute_into(black_box(f), Default::default()));
        });
        let mut finder = ChainFinder::new(ChainParams::default()).unwrap();
        let mut chains = ForceChains::default();
        g.bench_with_input(BenchmarkId::new("chains", particles), &f, |b, f| {
            b.iter(|| finder.find_into(black_box(f), &p, &mut chains));
        });
        let network = ChainParams::default().with_topology(ChainTopology::Network);
        let mut finder = ChainFinder::new(network).unwrap();
        g.bench_with_input(BenchmarkId::new("chains_network", particles), &f, |b, f| {
            b.iter(|| finder.find_into(black_box(f), &p, &mut chains));
        });
        let grid = Grid::new([0.0, 0.0], [n as f64, n as f64], 40, 40).unwrap();
        let mut obs = Observables::new(ObservablesConfig::default().with_grid(grid)).unwrap();
        g.bench_with_input(
            BenchmarkId::new("observables_sample", particles),
            &f,
            |b, f| {
                b.iter(|| obs.sample(black_box(f)).len());
            },
        );
    }
    g.sample_size(10);
    let f = packing(36);
    let p = Pressures::from_frame(&f);
    let chains = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    let scale = ColorScale::linear(0.0, 8000.0).unwrap();
    g.bench_function("snapshot_png_800px/1296", |b| {
        b.iter(|| {
            Snapshot::new(&f, &p.pressure, scale)
                .chains(&chains)
                .to_canvas()
                .unwrap()
                .to_png()
                .unwrap()
                .len()
        });
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
