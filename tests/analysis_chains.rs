//! Local pressure (Eq. 21) and force chains on hand-made static configurations whose
//! answers are derived by hand in the comments, plus one frame taken from a relaxed
//! simulation (a column of disks resting on a plane under gravity). Both chain topologies
//! (linear, the default, and network) are checked on a straight column, a Y-junction, a
//! cross, a hexagon and a closed ring.

use glam::{DVec2, DVec3};
use grist::analysis::{
    chain_length_histogram, ChainParams, ChainProfile, ChainStatistics, ChainTopology, ForceChains,
    PressureOptions, Pressures,
};
use grist::frame::{Frame, FrameContact, Partner};
use grist::prelude::*;
use grist::Flags;

/// A 2D frame of unit-diameter disks at `pos`, with contacts `(a, b, F_N)`.
fn frame2(pos: &[DVec2], contacts: &[(usize, usize, f64)]) -> Frame<D2> {
    let contacts = contacts
        .iter()
        .map(|&(a, b, fnorm)| FrameContact {
            a,
            b: Partner::Particle(b),
            normal: (pos[a] - pos[b]).normalize(),
            overlap: 0.0,
            normal_force: fnorm,
            tangential_force: DVec2::ZERO,
        })
        .collect();
    Frame {
        positions: pos.to_vec(),
        velocities: vec![DVec2::ZERO; pos.len()],
        spins: vec![0.0; pos.len()],
        radii: vec![0.5; pos.len()],
        masses: vec![1.0; pos.len()],
        flags: vec![Flags::default(); pos.len()],
        contacts,
        ..Frame::default()
    }
}

/// Centres of a path of touching unit disks starting at the origin; `turns[k]` is the
/// change of direction (degrees, counter-clockwise) before step `k`.
fn path(turns: &[f64]) -> Vec<DVec2> {
    let mut p = vec![DVec2::ZERO];
    let mut dir = 90.0_f64;
    for t in turns {
        dir += t;
        let last = *p.last().unwrap();
        p.push(last + DVec2::new(dir.to_radians().cos(), dir.to_radians().sin()));
    }
    p
}

fn chain_contacts(n: usize, f: f64) -> Vec<(usize, usize, f64)> {
    (0..n - 1).map(|k| (k, k + 1, f)).collect()
}

fn network() -> ChainParams {
    ChainParams::default().with_topology(ChainTopology::Network)
}

fn chains(f: &Frame<D2>, params: ChainParams) -> ForceChains {
    let p = Pressures::from_frame(f);
    ForceChains::find(f, &p, &params).unwrap()
}

#[test]
fn pressure_is_sum_of_normal_forces_and_max_is_largest() {
    // Column 0-1-2-3-4 with contact forces 3000, 2000, 1000, 200 (bottom to top).
    // P = [3000, 3000+2000, 2000+1000, 1000+200, 200]; max F_N = [3000, 3000, 2000, 1000, 200].
    let f = frame2(
        &path(&[0.0; 4]),
        &[
            (0, 1, 3000.0),
            (1, 2, 2000.0),
            (2, 3, 1000.0),
            (3, 4, 200.0),
        ],
    );
    let p = Pressures::from_frame(&f);
    assert_eq!(p.pressure, vec![3000.0, 5000.0, 3000.0, 1200.0, 200.0]);
    assert_eq!(
        p.max_normal_force,
        vec![3000.0, 3000.0, 2000.0, 1000.0, 200.0]
    );
    assert_eq!(p.contacts, vec![1, 2, 2, 2, 1]);
}

#[test]
fn wall_contacts_count_in_pressure_unless_excluded() {
    let mut f = frame2(&path(&[0.0; 1]), &[(0, 1, 500.0)]);
    f.contacts.push(FrameContact {
        a: 0,
        b: Partner::Wall(0),
        normal: DVec2::Y,
        overlap: 0.0,
        normal_force: 700.0,
        tangential_force: DVec2::ZERO,
    });
    let p = Pressures::from_frame(&f);
    assert_eq!(p.pressure, vec![1200.0, 500.0]);
    assert_eq!(p.max_normal_force, vec![700.0, 500.0]);
    let mut q = Pressures::default();
    q.compute_into(
        &f,
        PressureOptions {
            include_walls: false,
        },
    );
    assert_eq!(q.pressure, vec![500.0, 500.0]);
}

#[test]
fn straight_column_is_one_chain() {
    // Five aligned grains, all contacts 2000: P = 2000 at the ends, 4000 inside, all
    // above 1000; every angle is 180 degrees: one chain of L = 5 with 4 segments.
    let f = frame2(&path(&[0.0; 4]), &chain_contacts(5, 2000.0));
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 1);
    assert_eq!(c.chain(0), &[0, 1, 2, 3, 4]);
    assert_eq!(c.segments, vec![[0, 1], [1, 2], [2, 3], [3, 4]]);
    assert!(c.chain_of.iter().all(|x| *x == Some(0)));
    assert_eq!(chain_length_histogram(&c), vec![0, 0, 0, 0, 0, 1]);
}

#[test]
fn column_bent_below_the_angle_splits_into_two() {
    // 0-1-2 straight up, then the direction turns by 40 degrees before 3 and again by 40
    // before 4; 4-5 continues straight. Angles: at 1: 180; at 2: 180 - 40 = 140 < 150;
    // at 3: 140 < 150; at 4: 180. So the triples are (0,1,2) and (3,4,5) with no grain
    // in common: two chains of 3.
    let f = frame2(
        &path(&[0.0, 0.0, 40.0, 40.0, 0.0]),
        &chain_contacts(6, 2000.0),
    );
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 2);
    assert_eq!(c.chain(0), &[0, 1, 2]);
    assert_eq!(c.chain(1), &[3, 4, 5]);
    assert_eq!(c.segments, vec![[0, 1], [1, 2], [3, 4], [4, 5]]);
    assert_eq!(c.lengths().collect::<Vec<_>>(), vec![3, 3]);
}

#[test]
fn mild_bend_stays_one_chain_and_the_angle_is_a_parameter() {
    // Turns of 20 degrees give angles of 160 > 150: one chain of 6. With a minimal angle
    // of 165 degrees the same configuration splits as above.
    let f = frame2(
        &path(&[0.0, 0.0, 20.0, 20.0, 0.0]),
        &chain_contacts(6, 2000.0),
    );
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 1);
    assert_eq!(c.chain(0).len(), 6);
    let c = chains(&f, ChainParams::default().with_min_angle_deg(165.0));
    assert_eq!(c.lengths().collect::<Vec<_>>(), vec![3, 3]);
}

#[test]
fn raising_the_threshold_removes_members() {
    // P = [3000, 5000, 3000, 1200, 200] (see the pressure test).
    let f = frame2(
        &path(&[0.0; 4]),
        &[
            (0, 1, 3000.0),
            (1, 2, 2000.0),
            (2, 3, 1000.0),
            (3, 4, 200.0),
        ],
    );
    // Threshold 1000: grains 0..=3 qualify (grain 4 has 200): chain {0,1,2,3}.
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 1);
    assert_eq!(c.chain(0), &[0, 1, 2, 3]);
    assert_eq!(c.chain_of[4], None);
    // Threshold 2500: grain 3 (1200) drops out: chain {0,1,2}.
    let c = chains(&f, ChainParams::default().with_threshold(2500.0));
    assert_eq!(c.chain(0), &[0, 1, 2]);
    // Threshold 3000 (strict): only grain 1 (5000) qualifies: no triple, no chain.
    let c = chains(&f, ChainParams::default().with_threshold(3000.0));
    assert!(c.is_empty());
    assert_eq!(c.member_count(), 0);
}

#[test]
fn side_branch_joins_and_chains_are_numbered_by_lowest_member() {
    // Two separate columns: A = grains 0..3 at x = 10, B = grains 3..8 at x = 0 (B has
    // the lower member index 3 but chain A has 0): A is chain 0, B chain 1.
    // A third column C (8..11) shares nothing. Then a grain 11 to the right of B's
    // grain 5 at 90 degrees forms no triple with B (angles 90) and stays out.
    let mut pos: Vec<DVec2> = (0..3).map(|k| DVec2::new(10.0, k as f64)).collect();
    pos.extend((0..5).map(|k| DVec2::new(0.0, k as f64)));
    pos.extend((0..3).map(|k| DVec2::new(20.0, k as f64)));
    pos.push(DVec2::new(1.0, 2.0));
    let mut con = vec![(0, 1, 2000.0), (1, 2, 2000.0)];
    con.extend((3..7).map(|k| (k, k + 1, 2000.0)));
    con.extend([(8, 9, 2000.0), (9, 10, 2000.0), (5, 11, 2000.0)]);
    let f = frame2(&pos, &con);
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 3);
    assert_eq!(c.chain(0), &[0, 1, 2]);
    assert_eq!(c.chain(1), &[3, 4, 5, 6, 7]);
    assert_eq!(c.chain(2), &[8, 9, 10]);
    assert_eq!(c.chain_of[11], None);
    let h = chain_length_histogram(&c);
    assert_eq!(h, vec![0, 0, 0, 2, 0, 1]);
    // A straight arm 5-11-12 (180 degrees at 11) meets B at 5 at 90 degrees.
    let mut pos2 = pos.clone();
    pos2.push(DVec2::new(2.0, 2.0));
    let mut con2 = con.clone();
    con2.push((11, 12, 2000.0));
    let f2 = frame2(&pos2, &con2);
    // Network: two triples sharing grain 5 are one chain.
    let c = chains(&f2, network());
    assert_eq!(c.chain(1), &[3, 4, 5, 6, 7, 11, 12]);
    // Linear (default): B passes straight through 5 and the arm is a chain of its own
    // that ends at 5; chains by lowest contact: A [0,1], B [3,4], arm [5,11], C [8,9].
    let c = chains(&f2, ChainParams::default());
    assert_eq!(c.len(), 4);
    assert_eq!(c.chain(1), &[3, 4, 5, 6, 7]);
    assert_eq!(c.chain(2), &[5, 11, 12]);
    assert_eq!(c.chain(3), &[8, 9, 10]);
    assert_eq!(c.chain_of[5], Some(1));
    assert_eq!(c.member_count(), 13);
}

#[test]
fn driven_particles_are_excluded_unless_asked() {
    // Column of 4 whose bottom grain is driven (a rim particle): default chain {1,2,3}.
    let mut f = frame2(&path(&[0.0; 3]), &chain_contacts(4, 2000.0));
    f.flags[0] = Flags(Flags::DRIVEN);
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.chain(0), &[1, 2, 3]);
    let params = ChainParams {
        include_driven: true,
        ..ChainParams::default()
    };
    assert_eq!(chains(&f, params).chain(0), &[0, 1, 2, 3]);
}

#[test]
fn bad_parameters_are_errors() {
    let f = frame2(&path(&[0.0; 2]), &chain_contacts(3, 2000.0));
    let p = Pressures::from_frame(&f);
    for params in [
        ChainParams::default().with_min_angle_deg(190.0),
        ChainParams::default().with_min_angle_deg(f64::NAN),
        ChainParams::default().with_threshold(f64::INFINITY),
    ] {
        assert!(matches!(
            ForceChains::find(&f, &p, &params),
            Err(ConfigError::InvalidParameter { .. })
        ));
    }
}

#[test]
fn chain_statistics_and_profile() {
    // Chains of length 3 (x = 10) and 5 (x = 0). Forces: column A all 2000, so its P
    // max is 4000 (middle grain); column B contacts 4000, 3000, 2000, 1500 from the
    // bottom (grain 3) up: P = [4000, 7000, 5000, 3500, 1500], max 7000.
    let mut pos: Vec<DVec2> = (0..3).map(|k| DVec2::new(10.0, k as f64)).collect();
    pos.extend((0..5).map(|k| DVec2::new(0.0, k as f64)));
    let con = vec![
        (0, 1, 2000.0),
        (1, 2, 2000.0),
        (3, 4, 4000.0),
        (4, 5, 3000.0),
        (5, 6, 2000.0),
        (6, 7, 1500.0),
    ];
    let f = frame2(&pos, &con);
    let p = Pressures::from_frame(&f);
    let c = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    let mut st = ChainStatistics::new();
    st.add(&c, &p);
    st.add(&c, &p);
    assert_eq!(st.frames(), 2);
    assert_eq!(st.histogram(), vec![0, 0, 0, 2, 0, 2]);
    assert_eq!(st.max_length(), 5);
    assert_eq!(st.max_pressure(3).unwrap().mean(), 4000.0);
    assert_eq!(st.max_pressure(5).unwrap().mean(), 7000.0);
    assert!(st.max_pressure(4).is_none());
    // Profile of chains of length 5, top first: grains 7, 6, 5, 4, 3 with maximal
    // normal forces 1500, 2000, 3000, 4000, 4000.
    let mut prof = ChainProfile::<D2>::new(5, DVec2::Y);
    prof.add(&f, &c, &p);
    assert_eq!(prof.chains(), 1);
    assert_eq!(prof.mean(), vec![1500.0, 2000.0, 3000.0, 4000.0, 4000.0]);
    let norm = prof.normalised_to_top().unwrap();
    assert!((norm[4] - 4000.0 / 1500.0).abs() < 1e-12);
}

#[test]
fn three_dimensional_column_is_one_chain() {
    let n = 4;
    let contacts = (0..n - 1)
        .map(|k| FrameContact {
            a: k + 1,
            b: Partner::Particle(k),
            normal: DVec3::Z,
            overlap: 0.0,
            normal_force: 1500.0,
            tangential_force: DVec3::ZERO,
        })
        .collect();
    let f = Frame::<D3> {
        positions: (0..n).map(|k| DVec3::new(0.0, 0.0, k as f64)).collect(),
        radii: vec![0.5; n],
        flags: vec![Flags::default(); n],
        contacts,
        ..Frame::default()
    };
    let p = Pressures::from_frame(&f);
    let c = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    assert_eq!(c.len(), 1);
    assert_eq!(c.chain(0), &[0, 1, 2, 3]);
}

#[test]
fn column_resting_on_a_plane_under_gravity() {
    // Five disks of radius 0.1 cm stacked on a plane, relaxed under g = 981 cm/s^2.
    // At rest the contact below grain k (0 = bottom) carries the weight of the grains
    // k..5: F = (5 - k) m g. So P_k = (5 - k) m g + (4 - k) m g; the wall contact counts.
    let r = 0.1;
    let g = 981.0;
    let mut b = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -g))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap());
    for k in 0..5 {
        b = b.particle(ParticleSpec::new(
            DVec2::new(0.0, r + 2.001 * r * k as f64),
            r,
        ));
    }
    let mut sim = b.build().unwrap();
    // The slowest column mode decays at roughly 40 s^-1: 1 s leaves ~e^-40 of the start.
    sim.run_for(1.0).unwrap();
    let frame = sim.frame();
    let mg = sim.particles().mass[0] * g;
    let p = Pressures::from_frame(&frame);
    for k in 0..5 {
        let expect = (9.0 - 2.0 * k as f64) * mg;
        assert!(
            (p.pressure[k] - expect).abs() < 1e-6 * expect,
            "grain {k}: P = {} expected {expect}",
            p.pressure[k]
        );
        let fmax = (5.0 - k as f64) * mg;
        assert!((p.max_normal_force[k] - fmax).abs() < 1e-6 * fmax);
    }
    // Threshold between P_3 = 3 mg and P_2 = 5 mg: grains 0, 1, 2 form the only chain.
    let params = ChainParams::default().with_threshold(4.0 * mg);
    let c = ForceChains::find(&frame, &p, &params).unwrap();
    assert_eq!(c.len(), 1);
    assert_eq!(c.chain(0), &[0, 1, 2]);
}

#[test]
fn result_does_not_depend_on_contact_order_or_orientation() {
    // A disordered packing: the chains (members, numbering, segments; both topologies) and
    // the pressures must not change when the contact list is shuffled and contacts are flipped (a, b).
    use rand::seq::SliceRandom;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    let n = 400;
    let pos: Vec<DVec2> = (0..n)
        .map(|k| {
            DVec2::new((k % 20) as f64, (k / 20) as f64)
                + DVec2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2))
        })
        .collect();
    let mut con = Vec::new();
    for a in 0..n {
        for b in (a + 1)..n {
            if (pos[a] - pos[b]).length() < 1.3 {
                con.push((a, b, rng.random_range(0.0..3000.0)));
            }
        }
    }
    let f = frame2(&pos, &con);
    let p = Pressures::from_frame(&f);
    // Threshold at the 70th percentile of P, so that chains stay apart.
    let mut sorted = p.pressure.clone();
    sorted.sort_by(f64::total_cmp);
    let params = ChainParams::default()
        .with_threshold(sorted[7 * n / 10])
        .with_min_angle_deg(140.0);
    let c = ForceChains::find(&f, &p, &params).unwrap();
    assert!(
        c.len() > 3,
        "the test needs several chains, got {}",
        c.len()
    );
    let params_net = params.with_topology(ChainTopology::Network);
    let c_net = ForceChains::find(&f, &p, &params_net).unwrap();
    assert!(c_net.len() > 3);
    for _ in 0..5 {
        let mut g = f.clone();
        g.contacts.shuffle(&mut rng);
        for contact in &mut g.contacts {
            if rng.random::<bool>() {
                let Partner::Particle(b) = contact.b else {
                    unreachable!()
                };
                contact.b = Partner::Particle(contact.a);
                contact.a = b;
                contact.normal = -contact.normal;
            }
        }
        let q = Pressures::from_frame(&g);
        for (x, y) in q.pressure.iter().zip(&p.pressure) {
            assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0));
        }
        // Pressures equal up to summation order; chains use a strict threshold, so use
        // the reference pressures to compare the chain search alone.
        assert_eq!(ForceChains::find(&g, &p, &params).unwrap(), c);
        assert_eq!(ForceChains::find(&g, &p, &params_net).unwrap(), c_net);
    }
}

fn dir(deg: f64) -> DVec2 {
    DVec2::new(deg.to_radians().cos(), deg.to_radians().sin())
}

#[test]
fn scrambled_column_is_listed_along_the_chain() {
    // A straight column whose labels from the bottom up are 2, 0, 4, 1, 3; contacts 2000,
    // so P >= 2000 everywhere and every angle is 180 degrees: one chain of 5 either way.
    // Linear lists it along the column from the end with the lower label (2, not 3);
    // Network lists the set in increasing index.
    let labels = [2, 0, 4, 1, 3];
    let mut pos = vec![DVec2::ZERO; 5];
    for (k, &l) in labels.iter().enumerate() {
        pos[l] = DVec2::new(0.0, k as f64);
    }
    let con: Vec<_> = labels.windows(2).map(|w| (w[0], w[1], 2000.0)).collect();
    let f = frame2(&pos, &con);
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.topology(), ChainTopology::Linear);
    assert_eq!(c.len(), 1);
    assert_eq!(c.chain(0), &[2, 0, 4, 1, 3]);
    assert!(!c.is_closed(0));
    let n = chains(&f, network());
    assert_eq!(n.chain(0), &[0, 1, 2, 3, 4]);
    // Same segments: the four contacts, sorted.
    let seg = vec![[0, 2], [0, 4], [1, 3], [1, 4]];
    assert_eq!(c.segments, seg);
    assert_eq!(n.segments, seg);
}

/// A Y: stem 0-1-2 straight up (unit disks), two branches of disks of radius 0.2 leaving
/// the junction grain 2 in the directions `left` and `right` (degrees), two grains each:
/// 3 then 5 along `left`, 4 then 6 along `right`. All contacts 2000.
fn y_junction(left: DVec2, right: DVec2) -> Frame<D2> {
    let p2 = DVec2::new(0.0, 2.0);
    let pos = vec![
        DVec2::ZERO,
        DVec2::new(0.0, 1.0),
        p2,
        p2 + left * 0.7,
        p2 + right * 0.7,
        p2 + left * 1.1,
        p2 + right * 1.1,
    ];
    let con = [(0, 1), (1, 2), (2, 3), (2, 4), (3, 5), (4, 6)].map(|(a, b)| (a, b, 2000.0));
    let mut f = frame2(&pos, &con);
    for r in &mut f.radii[3..] {
        *r = 0.2;
    }
    f
}

#[test]
fn y_junction_continues_along_the_straighter_branch() {
    // Branches at 105 and 65 degrees: the branch disks 3 and 4 (radius 0.2, 0.7 from the
    // centre of 2) are 2 * 0.7 * sin(20 deg) = 0.479 > 0.4 apart, no overlap.
    // P = [2000, 4000, 6000, 4000, 4000, 2000, 2000], all above 1000.
    // Angles at 2: 1-2-3 = 270 - 105 = 165, 1-2-4 = 360 - (270 - 65) = 155 (both > 150),
    // 3-2-4 = 40; 180 at 1, 3 and 4.
    let f = y_junction(dir(105.0), dir(65.0));
    // Network: all triples share grains: one chain of the 7 grains, all 6 contacts.
    let n = chains(&f, network());
    assert_eq!(n.len(), 1);
    assert_eq!(n.chain(0), &[0, 1, 2, 3, 4, 5, 6]);
    let all = vec![[0, 1], [1, 2], [2, 3], [2, 4], [3, 5], [4, 6]];
    assert_eq!(n.segments, all);
    // Linear: at 2 the pair (1, 3) (165 degrees) is taken first, so the stem goes on into
    // the left branch, [0, 1, 2, 3, 5]; contact 2-4 is not continued at 2 but at 4
    // (2-4-6 is straight): the right branch is a chain [2, 4, 6] that ends at 2.
    // Numbered by lowest contact: [0, 1] before [2, 4].
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 2);
    assert_eq!(c.chain(0), &[0, 1, 2, 3, 5]);
    assert_eq!(c.chain(1), &[2, 4, 6]);
    assert_eq!(c.lengths().collect::<Vec<_>>(), vec![5, 3]);
    assert_eq!(chain_length_histogram(&c), vec![0, 0, 0, 1, 0, 1]);
    // Grain 2 is in both; chain_of gives the lower chain, each grain counts once.
    let of: Vec<_> = c.chain_of.iter().map(|x| x.unwrap()).collect();
    assert_eq!(of, vec![0, 0, 0, 0, 1, 0, 1]);
    assert_eq!(c.member_count(), 7);
    assert_eq!(c.segments, all);
    // Mirrored: now 1-2-4 is the straighter one (165 against 155).
    let c = chains(&y_junction(dir(115.0), dir(75.0)), ChainParams::default());
    assert_eq!(c.chain(0), &[0, 1, 2, 4, 6]);
    assert_eq!(c.chain(1), &[2, 3, 5]);
}

#[test]
fn symmetric_y_junction_is_broken_by_index() {
    // Branches at 90 +- 20 degrees, placed as exact mirror images (x = -s and +s, same y),
    // so the cosines of 1-2-3 and 1-2-4 (160 degrees each) are equal to the last bit.
    // The tie goes to the lower neighbour index: the stem continues into grain 3,
    // whichever side grain 3 is on.
    let (s, c) = (20f64.to_radians().sin(), 20f64.to_radians().cos());
    let left = DVec2::new(-s, c);
    let right = DVec2::new(s, c);
    for (a, b) in [(left, right), (right, left)] {
        let f = y_junction(a, b);
        let u = f.positions[1] - f.positions[2];
        let (v3, v4) = (
            f.positions[3] - f.positions[2],
            f.positions[4] - f.positions[2],
        );
        assert_eq!(u.dot(v3), u.dot(v4), "the test needs an exact tie");
        assert_eq!(v3.length_squared(), v4.length_squared());
        let ch = chains(&f, ChainParams::default());
        assert_eq!(ch.chain(0), &[0, 1, 2, 3, 5]);
        assert_eq!(ch.chain(1), &[2, 4, 6]);
    }
}

#[test]
fn cross_gives_two_crossing_chains() {
    // Centre 0 with arms up (1, then 5), down (2), right (3, then 6), left (4), unit
    // spacing, contacts 2000: P = [8000, 4000, 2000, 4000, 2000, 2000, 2000].
    // Qualifying triples: 1-0-2 and 3-0-4 (180 degrees; the others at 0 are 90),
    // 0-1-5 and 0-3-6 (180).
    let pos = vec![
        DVec2::ZERO,
        DVec2::new(0.0, 1.0),
        DVec2::new(0.0, -1.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(-1.0, 0.0),
        DVec2::new(0.0, 2.0),
        DVec2::new(2.0, 0.0),
    ];
    let con = [(0, 1), (0, 2), (0, 3), (0, 4), (1, 5), (3, 6)].map(|(a, b)| (a, b, 2000.0));
    let f = frame2(&pos, &con);
    let p = Pressures::from_frame(&f);
    assert_eq!(
        p.pressure,
        vec![8000.0, 4000.0, 2000.0, 4000.0, 2000.0, 2000.0, 2000.0]
    );
    // Network: both lines share grain 0: one chain of 7.
    let n = chains(&f, network());
    assert_eq!(n.len(), 1);
    assert_eq!(n.chain(0), &[0, 1, 2, 3, 4, 5, 6]);
    // Linear: the vertical line 2-0-1-5 (lowest contact [0, 1]) and the horizontal line
    // 4-0-3-6 ([0, 3]), each from its lower-index end, crossing at 0.
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 2);
    assert_eq!(c.chain(0), &[2, 0, 1, 5]);
    assert_eq!(c.chain(1), &[4, 0, 3, 6]);
    assert_eq!(c.chain_of[0], Some(0));
    assert_eq!(c.chain_of[4], Some(1));
    assert_eq!(c.member_count(), 7);
    assert_eq!(c.segments, n.segments);
    assert_eq!(c.segments.len(), 6);
}

#[test]
fn hexagon_gives_three_lines_not_one_network() {
    // The unit of a triangular packing: centre 0 and six neighbours 1..=6 at 0, 60, ...,
    // 300 degrees, unit spacing, contacts centre-ring and ring-ring (all 2000): P = 12000
    // at the centre, 6000 on the ring. Triples: the three opposite pairs through 0
    // (180 degrees); at a ring grain the angles are 60 and 120. Network merges the three
    // lattice lines into one chain of 7 (how dense beds percolate); Linear keeps three
    // chains of 3 that cross at the centre. The ring contacts are in no chain.
    let mut pos = vec![DVec2::ZERO];
    pos.extend((0..6).map(|k| dir(60.0 * k as f64)));
    let mut con: Vec<_> = (1..=6).map(|k| (0, k, 2000.0)).collect();
    con.extend((1..=6).map(|k| (k, k % 6 + 1, 2000.0)));
    let f = frame2(&pos, &con);
    let n = chains(&f, network());
    assert_eq!(n.lengths().collect::<Vec<_>>(), vec![7]);
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 3);
    assert_eq!(c.chain(0), &[1, 0, 4]);
    assert_eq!(c.chain(1), &[2, 0, 5]);
    assert_eq!(c.chain(2), &[3, 0, 6]);
    let spokes: Vec<_> = (1..=6).map(|k| [0, k]).collect();
    assert_eq!(c.segments, spokes);
    assert_eq!(n.segments, spokes);
}

#[test]
fn closed_ring_is_one_closed_chain() {
    // 13 unit disks on a circle, consecutive ones touching: the angle at each is
    // 180 - 360/13 = 152.3 > 150 degrees, so every triple of neighbours qualifies (P = 4000).
    // Labels: position k carries label 5k mod 13. Linear: one closed chain of 13 (13
    // contacts), listed from label 0 towards its lower neighbour (position 1, label 5,
    // against position 12, label 8): labels 5k mod 13 for k = 0..13.
    let r = 0.5 / (std::f64::consts::PI / 13.0).sin();
    let mut pos = vec![DVec2::ZERO; 13];
    for k in 0..13 {
        pos[5 * k % 13] = dir(360.0 * k as f64 / 13.0) * r;
    }
    let con: Vec<_> = (0..13)
        .map(|k| (5 * k % 13, 5 * (k + 1) % 13, 2000.0))
        .collect();
    let f = frame2(&pos, &con);
    let c = chains(&f, ChainParams::default());
    assert_eq!(c.len(), 1);
    assert!(c.is_closed(0));
    let expect: Vec<usize> = (0..13).map(|k| 5 * k % 13).collect();
    assert_eq!(c.chain(0), expect.as_slice());
    assert_eq!(c.segments.len(), 13);
    let n = chains(&f, network());
    assert_eq!(n.chain(0), (0..13).collect::<Vec<_>>().as_slice());
    assert!(!n.is_closed(0));
    // With a minimal angle of 153 degrees no triple qualifies.
    assert!(chains(&f, ChainParams::default().with_min_angle_deg(153.0)).is_empty());
}

#[test]
fn profile_follows_a_linear_chain_and_ranks_a_network_by_height() {
    // Five unit disks along directions 20, 20, 0, -10 degrees (angles 180, 160, 170 > 150):
    // heights 0, 0.342, 0.684, 0.684, 0.510 (grains 2 and 3 exactly equal). Contacts from
    // grain 0 on: 5000, 4000, 3000, 2000, so the maximal normal forces are
    // [5000, 5000, 4000, 3000, 2000] and P = [5000, 9000, 7000, 5000, 2000].
    // Linear: position 1 is the higher end, grain 4 (0.510 > 0), then along the chain:
    // 4, 3, 2, 1, 0 -> [2000, 3000, 4000, 5000, 5000].
    // Network: ranked by height, ties by index: 2, 3, 4, 1, 0 -> [4000, 3000, 2000, 5000, 5000].
    let f = frame2(
        &path(&[-70.0, 0.0, -20.0, -10.0]),
        &[
            (0, 1, 5000.0),
            (1, 2, 4000.0),
            (2, 3, 3000.0),
            (3, 4, 2000.0),
        ],
    );
    assert_eq!(f.positions[2].y, f.positions[3].y);
    let p = Pressures::from_frame(&f);
    for (params, expect) in [
        (
            ChainParams::default(),
            [2000.0, 3000.0, 4000.0, 5000.0, 5000.0],
        ),
        (network(), [4000.0, 3000.0, 2000.0, 5000.0, 5000.0]),
    ] {
        let c = ForceChains::find(&f, &p, &params).unwrap();
        assert_eq!(c.lengths().collect::<Vec<_>>(), vec![5]);
        let mut prof = ChainProfile::<D2>::new(5, DVec2::Y);
        prof.add(&f, &c, &p);
        assert_eq!(prof.chains(), 1);
        assert_eq!(prof.mean(), expect.to_vec(), "{:?}", params.topology);
    }
}

#[test]
fn linear_chains_are_non_branching_paths_inside_the_networks() {
    // The disordered packing of the order test: every linear chain is a path of eligible
    // grains in contact whose interior triples qualify; at each grain every contact is
    // continued by at most one chain (no branching); every linear chain lies inside one
    // network, and the linear segments are network segments.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let n = 600;
    let pos: Vec<DVec2> = (0..n)
        .map(|k| {
            DVec2::new((k % 25) as f64, (k / 25) as f64)
                + DVec2::new(rng.random_range(-0.25..0.25), rng.random_range(-0.25..0.25))
        })
        .collect();
    let mut con = Vec::new();
    for a in 0..n {
        for b in (a + 1)..n {
            if (pos[a] - pos[b]).length() < 1.4 {
                con.push((a, b, rng.random_range(0.0..3000.0)));
            }
        }
    }
    let f = frame2(&pos, &con);
    let p = Pressures::from_frame(&f);
    let touching: std::collections::BTreeSet<(usize, usize)> =
        con.iter().map(|&(a, b, _)| (a, b)).collect();
    let touch = |a: usize, b: usize| touching.contains(&(a.min(b), a.max(b)));
    let params = ChainParams::default().with_min_angle_deg(140.0);
    let c = ForceChains::find(&f, &p, &params).unwrap();
    let net = ForceChains::find(&f, &p, &params.with_topology(ChainTopology::Network)).unwrap();
    assert!(c.len() > 20, "the test needs many chains, got {}", c.len());
    assert!(
        c.len() > net.len(),
        "{} linear vs {} networks",
        c.len(),
        net.len()
    );
    let cos_max = 140f64.to_radians().cos();
    // (grain, neighbour) pairs already continued through that grain.
    let mut continued = std::collections::BTreeSet::new();
    for (k, m) in c.iter().enumerate() {
        assert!(m.len() >= 3);
        assert!(m.iter().all(|&i| p.pressure[i] > 1000.0));
        let closed = c.is_closed(k);
        let len = m.len();
        for w in m.windows(2) {
            assert!(touch(w[0], w[1]));
            assert!(c.segments.contains(&[w[0].min(w[1]), w[0].max(w[1])]));
            assert!(net.segments.contains(&[w[0].min(w[1]), w[0].max(w[1])]));
        }
        let interior: Vec<(usize, usize, usize)> = if closed {
            (0..len)
                .map(|x| (m[(x + len - 1) % len], m[x], m[(x + 1) % len]))
                .collect()
        } else {
            m.windows(3).map(|w| (w[0], w[1], w[2])).collect()
        };
        for (i, j, l) in interior {
            let (u, v) = (
                f.positions[i] - f.positions[j],
                f.positions[l] - f.positions[j],
            );
            assert!(u.dot(v) < cos_max * u.length() * v.length());
            assert!(continued.insert((j, i)), "contact {j}-{i} continued twice");
            assert!(continued.insert((j, l)), "contact {j}-{l} continued twice");
        }
        let home = net.chain_of[m[0]];
        assert!(home.is_some() && m.iter().all(|&i| net.chain_of[i] == home));
    }
    // Every network segment is a linear segment or a contact whose triple lost at a
    // junction; the linear members are network members.
    assert!(c.segments.len() <= net.segments.len());
    assert!((0..n).all(|i| !c.is_member(i) || net.is_member(i)));
    // The longest linear chain is much shorter than the largest network here.
    let lmax = c.lengths().max().unwrap();
    let nmax = net.lengths().max().unwrap();
    assert!(lmax < nmax, "linear {lmax} vs network {nmax}");
}
