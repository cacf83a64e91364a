//! Coordination numbers on hand-made frames with known answers, and block standard errors
//! on series with known variance (issue 11, item 7).

use glam::DVec2;
use grist::analysis::{BlockAverage, Coordination};
use grist::boundary::{Load, PowerMeter};
use grist::particles::Flags;
use grist::prelude::*;

/// A hexagonal patch of side `rings` (1 + 3 rings (rings + 1) disks of radius 1 at spacing
/// 2 - 1e-9), with a contact for every pair closer than 2.
fn hexagon(rings: i32) -> Frame<D2> {
    let mut f = Frame::<D2>::default();
    let (a1, a2) = (DVec2::new(2.0, 0.0), DVec2::new(1.0, 3f64.sqrt()));
    for i in -rings..=rings {
        for j in -rings..=rings {
            if (i + j).abs() <= rings {
                f.positions
                    .push((f64::from(i) * a1 + f64::from(j) * a2) * (1.0 - 5e-10));
            }
        }
    }
    let n = f.positions.len();
    f.radii = vec![1.0; n];
    f.flags = vec![Flags::default(); n];
    for a in 0..n {
        for b in a + 1..n {
            if (f.positions[a] - f.positions[b]).length() < 2.0 {
                f.contacts
                    .push(FrameContact::new(a, Partner::Particle(b), 1.0));
            }
        }
    }
    f
}

/// Expected: in a hexagon of side 2 (19 disks), the 7 inner disks have 6 contacts, the 6
/// corners 3 and the 6 edge disks 4 (42 contacts): mean 84 / 19, no rattlers.
#[test]
fn hexagonal_patch() {
    let f = hexagon(2);
    assert_eq!(f.positions.len(), 19);
    assert_eq!(f.contacts.len(), 42);
    let z = Coordination::from_frame(&f);
    assert_eq!(z.histogram, vec![0, 0, 0, 6, 6, 0, 7]);
    assert_eq!((z.free, z.rattlers), (19, 0));
    assert!((z.mean - 84.0 / 19.0).abs() < 1e-15);
    assert_eq!(z.mean_without_rattlers, Some(84.0 / 19.0));
    // The centre disk (index 9 of the 19, row j = 0 in the middle) has 6.
    let centre = f.positions.iter().position(|p| p.length() < 1e-9).unwrap();
    assert_eq!(z.per_particle[centre], 6);
}

/// Expected: driven particles are not counted but their contacts count for the grain; a
/// grain with one contact and one with none are rattlers, excluded from the second mean;
/// a wall contact counts for its grain.
#[test]
fn rattlers_walls_and_driven_partners() {
    let mut f = hexagon(1); // 7 disks: centre 6, ring 3 each
    let n = f.positions.len();
    assert_eq!(n, 7);
    // Make disk 0 driven: its three contacts still count for its grain partners.
    f.flags[0] = Flags(Flags::DRIVEN);
    let driven_contacts = f
        .contacts
        .iter()
        .filter(|c| c.a == 0 || c.b == Partner::Particle(0))
        .count();
    assert_eq!(driven_contacts, 3);
    // A lone grain (rattler, 0 contacts), and one on a wall only (rattler, 1 contact).
    f.positions.push(DVec2::new(50.0, 0.0));
    f.positions.push(DVec2::new(60.0, 0.0));
    f.radii.extend([1.0, 1.0]);
    f.flags.extend([Flags::default(), Flags::default()]);
    f.contacts.push(FrameContact::new(8, Partner::Wall(0), 1.0));
    let z = Coordination::from_frame(&f);
    assert_eq!(z.per_particle[0], 0);
    assert_eq!(z.free, 8);
    assert_eq!(z.rattlers, 2);
    assert_eq!(z.per_particle[7], 0);
    assert_eq!(z.per_particle[8], 1);
    // Grains 1..=6: 24 contact ends in the 7-disk hexagon minus the driven disk's 3 ends.
    let ends: u32 = z.per_particle[1..7].iter().sum();
    assert_eq!(ends, 24 - 3);
    assert!((z.mean - f64::from(ends + 1) / 8.0).abs() < 1e-15);
    assert_eq!(z.mean_without_rattlers, Some(f64::from(ends) / 6.0));
    assert_eq!(z.histogram.iter().sum::<usize>(), 8);
}

/// Expected: blocks whose samples are constant within a block and equal to 1, 2, ..., 10
/// give the mean 5.5 and the standard error sd(1..10) / sqrt(10) = sqrt(55 / 6) / sqrt(10);
/// a trailing incomplete block is left out; one block gives no estimate.
#[test]
fn block_error_of_known_block_means() {
    let mut b = BlockAverage::new(7);
    for k in 1..=10 {
        for _ in 0..7 {
            b.push(f64::from(k), 0.5);
        }
    }
    b.push(1e6, 1.0); // incomplete
    let e = b.estimate().unwrap();
    assert_eq!(e.blocks, 10);
    assert!((e.mean - 5.5).abs() < 1e-14);
    let expected = (55.0_f64 / 6.0 / 10.0).sqrt();
    assert!((e.std_error - expected).abs() < 1e-14 * expected);
    let mut one = BlockAverage::new(7);
    for _ in 0..13 {
        one.push(1.0, 1.0);
    }
    assert!(one.estimate().is_none());
}

/// Expected: on uncorrelated samples of variance 1/12 (uniform on [0, 1), a seeded
/// generator), 40 000 samples in 200 blocks give a standard error within 15 % of
/// sqrt(1/12 / 40000) (the estimate's own relative spread is 1 / sqrt(2 x 199) = 5 %).
#[test]
fn block_error_of_uncorrelated_samples() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    let mut b = BlockAverage::new(200);
    for _ in 0..40_000 {
        b.push(rng.random::<f64>(), 1.0);
    }
    let e = b.estimate().unwrap();
    let expected = (1.0 / 12.0 / 40_000.0_f64).sqrt();
    assert!((e.std_error / expected - 1.0).abs() < 0.15, "{e:?}");
    assert!((e.mean - 0.5).abs() < 4.0 * expected);
}

/// Expected: the power meter's error comes from time-weighted block means of the booked
/// power: a power alternating 1, 3 per sample at a constant interval, in blocks of 2,
/// has block means all 2 (error 0); in blocks of 1 the error is sd(1, 3, ...) / sqrt(n).
#[test]
fn power_meter_block_error() {
    let load = |p: f64| Load::<D2> {
        power: p,
        ..Load::default()
    };
    let mut even = PowerMeter::<D2>::new(DVec2::ZERO, 0.0).with_block_samples(2);
    let mut single = PowerMeter::<D2>::new(DVec2::ZERO, 0.0).with_block_samples(1);
    for k in 1..=100 {
        let p = if k % 2 == 0 { 3.0 } else { 1.0 };
        even.book(f64::from(k) * 0.01, load(p));
        single.book(f64::from(k) * 0.01, load(p));
    }
    let e = even.power_error().unwrap();
    assert_eq!(e.blocks, 50);
    assert!((e.mean - 2.0).abs() < 1e-12 && e.std_error < 1e-12);
    assert!((even.mean_power().unwrap() - 2.0).abs() < 1e-12);
    let s = single.power_error().unwrap();
    // Sample sd of 50 ones and 50 threes: sqrt(100 / 99).
    let expected = (100.0_f64 / 99.0).sqrt() / 10.0;
    assert!((s.std_error - expected).abs() < 1e-12, "{s:?}");
    assert!(PowerMeter::<D2>::new(DVec2::ZERO, 0.0)
        .power_error()
        .is_none());
}
