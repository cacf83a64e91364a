//! Checkpoint and restart, bit for bit (feature `serde`).
//!
//! For every built-in law (memoryless: `PaperLaw`, `Hertz`, `HertzDisk`; with history:
//! `CundallStrack`, `HertzMindlin`) times every integrator, without and with breakage
//! (fractures, twins in their transient at the save, sieve and feed active), in a box with a
//! rotating driven paddle: a run of `2 T` straight against `T`, save, drop, load, `T`. The
//! particles, the pair list, the wall contacts, the event log and the mass book must agree
//! bit for bit, and so must the checkpoints written at the end of both runs (they hold the
//! whole state). Then: named refusals of other types and parameters, and truncated,
//! corrupted and other-version files, which must give errors and never panic.
//!
//! Serial against parallel build: `tests/data/checkpoint-{serial,parallel}.ckpt` were
//! written by the ignored test `write_fixture` in each build (`cargo test --release
//! --features serde --test checkpoint -- --ignored write_fixture`, and the same with
//! `--all-features`); each build resumes the other's file and must match its own straight
//! run to rounding. Regenerate both after a change of the format version or the scene.
#![cfg(feature = "serde")]

use glam::DVec2;
use grist::breakage::{FeedRecipe, FeedRegion, Weibull, WeibullBreakage};
use grist::checkpoint::{CheckpointError, CheckpointPart, FORMAT_VERSION, HEADER_BYTES};
use grist::prelude::*;
use grist::SimulationBuilder;
use serde::{de::DeserializeOwned, Serialize};

const BOX: f64 = 1.6;

type Sim2<L, I, B> = Simulation<D2, L, I, B>;

/// A box with gravity, a pile of 20 grains (radii 0.07 and 0.1 cm) and a paddle of three
/// driven disks rotating beside it; `throw` is the downward speed of the bottom row.
fn scene<L: ContactLaw<D2>, I: Integrator<D2>>(
    law: L,
    integrator: I,
    throw: f64,
) -> SimulationBuilder<D2, L, I> {
    let mut b = Simulation::<D2, _, _>::builder(law, integrator)
        .gravity(DVec2::new(0.0, -981.0))
        .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::new(0.0, BOX), -DVec2::Y).unwrap())
        .wall(Plane::new(DVec2::ZERO, DVec2::X).unwrap())
        .wall(Plane::new(DVec2::new(BOX, 0.0), -DVec2::X).unwrap())
        .seed(7);
    for k in 0..20 {
        let (col, row) = (k % 5, k / 5);
        let r = if k % 3 == 0 { 0.07 } else { 0.1 };
        let x = 0.2 + 0.24 * col as f64 + 0.01 * row as f64;
        let y = 0.1005 + 0.2005 * row as f64;
        let down = if row == 0 { throw } else { 0.0 };
        let v = DVec2::new(3.0 * (col as f64 - 2.0), -down);
        b = b.particle(ParticleSpec::new(DVec2::new(x, y), r).with_velocity(v));
    }
    let mut members = Vec::new();
    for k in 0..3 {
        let x = 1.33 + 0.12 * k as f64;
        members.push(b.push_particle(ParticleSpec::new(DVec2::new(x, 0.25), 0.06)));
    }
    b.driven_group(
        members,
        Motion::Rotation {
            centre: DVec2::new(1.45, 0.25),
            omega: 30.0,
            ramp: 1e-3,
        },
    )
}

/// The first step from `min` on at which `ready` holds (at most `min + 20000`).
fn first_step<L: ContactLaw<D2>, I: Integrator<D2>, B: Breakage<D2>>(
    mut sim: Simulation<D2, L, I, B>,
    min: u64,
    ready: impl Fn(&Simulation<D2, L, I, B>) -> bool,
) -> u64 {
    sim.run_steps(min).unwrap();
    while !ready(&sim) {
        assert!(sim.steps() < min + 20_000, "scene never ready");
        sim.step().unwrap();
    }
    sim.steps()
}

/// A Weibull model weak enough that every impact breaks, with sieve and feed.
fn breakage() -> WeibullBreakage<D2> {
    let feed = FeedRecipe::new(
        0.05,
        FeedRegion::Box {
            lo: DVec2::new(0.1, 0.9),
            hi: DVec2::new(BOX - 0.1, 1.1),
        },
    )
    .with_velocity(DVec2::new(0.0, -30.0));
    WeibullBreakage::paper_cgs()
        .with_strength(Weibull::from_characteristic_force::<D2>(0.1, 3000.0, 2.0).unwrap())
        .unwrap()
        .with_milling(0.04, feed)
        .unwrap()
}

/// Every bit of the particle store.
fn particle_bits<L: ContactLaw<D2>, I: Integrator<D2>, B: Breakage<D2>>(
    sim: &Simulation<D2, L, I, B>,
) -> Vec<u64> {
    let p = sim.particles();
    let mut out = Vec::new();
    for i in 0..p.len() {
        out.push(u64::from(p.id[i].0));
        for v in [p.pos[i], p.vel[i], p.force[i]] {
            out.extend([v.x.to_bits(), v.y.to_bits()]);
        }
        out.extend([
            p.spin[i].to_bits(),
            p.torque[i].to_bits(),
            p.radius[i].to_bits(),
        ]);
        out.extend([p.mass[i].to_bits(), u64::from(p.flags[i].0)]);
    }
    out.push(u64::from(p.next_id().0));
    out
}

/// Asserts that two simulations are in the same state, bit for bit.
fn assert_same<L, I, B>(label: &str, a: &Simulation<D2, L, I, B>, b: &Simulation<D2, L, I, B>)
where
    L: ContactLaw<D2> + CheckpointPart,
    I: Integrator<D2> + CheckpointPart,
    B: Breakage<D2> + CheckpointPart,
    L::History: Serialize + DeserializeOwned,
    B::PairState: Serialize + DeserializeOwned,
{
    assert_eq!(a.steps(), b.steps(), "{label}: steps");
    assert_eq!(a.time().to_bits(), b.time().to_bits(), "{label}: time");
    assert_eq!(
        a.particles().len(),
        b.particles().len(),
        "{label}: particle count"
    );
    assert!(
        particle_bits(a) == particle_bits(b),
        "{label}: particles differ"
    );
    let (na, nb) = (a.neighbor_list(), b.neighbor_list());
    assert_eq!(na.rebuilds(), nb.rebuilds(), "{label}: rebuild count");
    assert_eq!(na.pairs(), nb.pairs(), "{label}: pair list");
    assert_eq!(
        a.wall_contacts(),
        b.wall_contacts(),
        "{label}: wall contacts"
    );
    // The checkpoints hold the whole state (integrator, breakage book, random generator).
    assert!(
        a.checkpoint_bytes().unwrap() == b.checkpoint_bytes().unwrap(),
        "{label}: checkpoints differ"
    );
}

/// `2 t` steps straight against `t`, save, drop, load, `t`; returns the straight run and
/// the run at the save (before it was dropped, as a fresh copy loaded from the file).
fn resume<L, I, B>(
    label: &str,
    build: impl Fn() -> Simulation<D2, L, I, B>,
    t: u64,
) -> (Sim2<L, I, B>, Sim2<L, I, B>)
where
    L: ContactLaw<D2> + CheckpointPart,
    I: Integrator<D2> + CheckpointPart,
    B: Breakage<D2> + CheckpointPart + Clone,
    L::History: Serialize + DeserializeOwned,
    B::PairState: Serialize + DeserializeOwned,
{
    let mut straight = build();
    straight.run_steps(2 * t).unwrap();
    let mut first = build();
    first.run_steps(t).unwrap();
    let mut file = Vec::new();
    first.save_checkpoint(&mut file).unwrap();
    let fresh = build();
    let (law, integrator, model) = (
        fresh.law().clone(),
        fresh.integrator().clone(),
        fresh.breakage().clone(),
    );
    drop(first);
    drop(fresh);
    let at_save = Simulation::<D2, _, _, _>::load_checkpoint(
        &mut file.as_slice(),
        law.clone(),
        integrator.clone(),
        model.clone(),
    )
    .unwrap();
    let mut resumed =
        Simulation::<D2, _, _, _>::load_checkpoint(&mut file.as_slice(), law, integrator, model)
            .unwrap();
    resumed.run_steps(t).unwrap();
    assert_same(label, &straight, &resumed);
    (straight, at_save)
}

fn plain<L>(law: L, history: bool)
where
    L: ContactLaw<D2> + CheckpointPart,
    L::History: Serialize + DeserializeOwned,
{
    fn one<L, I>(law: &L, integrator: I, history: bool)
    where
        L: ContactLaw<D2> + CheckpointPart,
        I: Integrator<D2> + CheckpointPart,
        L::History: Serialize + DeserializeOwned,
    {
        let label = format!("{} / {}", std::any::type_name::<L>(), integrator.name());
        let build = || scene(law.clone(), integrator.clone(), 5.0).build().unwrap();
        // T: contacts with history and wall contacts at the save.
        let t = first_step(build(), 300, |s| {
            let mut touching = s.neighbor_list().pairs().iter().filter(|e| e.touching);
            !s.wall_contacts().is_empty()
                && touching.clone().next().is_some()
                && (!history || touching.any(|e| e.history != L::History::default()))
        });
        let (_, at_save) = resume(&label, build, t);
        let touching = at_save
            .neighbor_list()
            .pairs()
            .iter()
            .filter(|e| e.touching);
        assert!(
            touching.clone().count() > 0,
            "{label}: no contact at the save"
        );
        if history {
            assert!(
                touching.clone().any(|e| e.history != L::History::default()),
                "{label}: no tangential history at the save"
            );
        }
        assert!(
            !at_save.wall_contacts().is_empty(),
            "{label}: no wall contact"
        );
    }
    one(&law, Gear6::new(), history);
    one(&law, VelocityVerlet::new(), history);
    one(&law, SymplecticEuler, history);
}

fn breaking<L>(law: L)
where
    L: ContactLaw<D2> + CheckpointPart,
    L::History: Serialize + DeserializeOwned,
{
    fn one<L, I>(law: &L, integrator: I)
    where
        L: ContactLaw<D2> + CheckpointPart,
        I: Integrator<D2> + CheckpointPart,
        L::History: Serialize + DeserializeOwned,
    {
        let label = format!(
            "{} / {} / weibull",
            std::any::type_name::<L>(),
            integrator.name()
        );
        let build = || {
            scene(law.clone(), integrator.clone(), 60.0)
                .breakage(breakage())
                .build()
                .unwrap()
        };
        // T: fractures and sieved dust before the save, twins in their transient at it.
        let t = first_step(build(), 300, |s| {
            let totals = s.breakage().log().totals();
            totals.removals > 0 && s.neighbor_list().pairs().iter().any(|e| e.state.twin)
        });
        let (straight, at_save) = resume(&label, build, t);
        // Fractures before the save, twins still in their transient at it, sieve and feed.
        let before = *at_save.breakage().log().totals();
        let twins = at_save
            .neighbor_list()
            .pairs()
            .iter()
            .filter(|e| e.state.twin)
            .count();
        let after = *straight.breakage().log().totals();
        eprintln!(
            "{label}: T = {t} steps (dt {:.3e}); at the save {} fractures, {} removals, {} insertions, {twins} twin pairs; \
             at 2T {} fractures, {} removals, {} insertions, {} particles",
            straight.dt(),
            before.fractures,
            before.removals,
            before.insertions,
            after.fractures,
            after.removals,
            after.insertions,
            straight.particles().len()
        );
        assert!(before.fractures > 0, "{label}: no fracture before the save");
        assert!(
            twins > 0,
            "{label}: no twins in their transient at the save"
        );
        assert!(
            before.removals > 0,
            "{label}: sieve not active before the save"
        );
        assert!(
            after.fractures > before.fractures,
            "{label}: no fracture after the save"
        );
        assert!(after.insertions > 0, "{label}: feed not active");
        // The event log and mass book of the resumed run (compared whole in `resume` through
        // the checkpoint bytes) are those of the straight run: spelled out here.
        let resumed = {
            let mut s = at_save;
            s.run_steps(t).unwrap();
            s
        };
        assert_eq!(
            straight.breakage().log().events(),
            resumed.breakage().log().events(),
            "{label}: event log"
        );
        assert_eq!(
            straight.breakage().log().totals(),
            resumed.breakage().log().totals(),
            "{label}: totals"
        );
        assert_eq!(
            straight.breakage().booked_mass().to_bits(),
            resumed.breakage().booked_mass().to_bits(),
            "{label}: booked mass"
        );
    }
    one(&law, Gear6::new());
    one(&law, VelocityVerlet::new());
    one(&law, SymplecticEuler);
}

#[test]
fn paper_law_every_integrator() {
    plain(PaperLaw::default(), false);
}
#[test]
fn cundall_strack_every_integrator() {
    plain(CundallStrack::default(), true);
}
#[test]
fn hertz_every_integrator() {
    plain(Hertz::default(), false);
}
#[test]
fn hertz_mindlin_every_integrator() {
    plain(HertzMindlin::default(), true);
}
#[test]
fn hertz_disk_every_integrator() {
    plain(HertzDisk::default(), false);
}
#[test]
fn paper_law_with_breakage_every_integrator() {
    breaking(PaperLaw::default());
}
#[test]
fn cundall_strack_with_breakage_every_integrator() {
    breaking(CundallStrack::default());
}
#[test]
fn hertz_with_breakage_every_integrator() {
    breaking(Hertz::default());
}
#[test]
fn hertz_mindlin_with_breakage_every_integrator() {
    breaking(HertzMindlin::default());
}
#[test]
fn hertz_disk_with_breakage_every_integrator() {
    breaking(HertzDisk::default());
}

// ------------------------------------------------------------------- refusals

type Small = Simulation<D2, CundallStrack, Gear6<D2>>;

fn small() -> Small {
    scene(CundallStrack::default(), Gear6::new(), 5.0)
        .build()
        .unwrap()
}

fn saved_small() -> Vec<u8> {
    let mut s = small();
    s.run_steps(200).unwrap();
    s.checkpoint_bytes().unwrap()
}

fn load_small(file: &[u8]) -> Result<Small, CheckpointError> {
    let mut r = file;
    Simulation::<D2, _, _, _>::load_checkpoint(
        &mut r,
        CundallStrack::default(),
        Gear6::new(),
        NoBreakage,
    )
}

#[test]
fn other_types_and_parameters_are_refused_by_name() {
    let file = saved_small();
    let slippery = CundallStrack {
        mu: 0.5 * CundallStrack::default().mu,
        ..CundallStrack::default()
    };
    match Simulation::<D2, _, _, _>::load_checkpoint(
        &mut file.as_slice(),
        slippery,
        Gear6::new(),
        NoBreakage,
    ) {
        Err(CheckpointError::ParameterMismatch { part, saved, given }) => {
            assert_eq!(part, "contact law");
            assert!(
                saved.contains("CundallStrack") && saved != given,
                "{saved} / {given}"
            );
        }
        other => panic!("expected a parameter mismatch, got {:?}", other.err()),
    }
    let e = Simulation::<D2, _, _, _>::load_checkpoint(
        &mut file.as_slice(),
        PaperLaw::default(),
        Gear6::new(),
        NoBreakage,
    )
    .unwrap_err();
    assert!(
        matches!(&e, CheckpointError::TypeMismatch { part: "contact law", saved, .. } if saved.contains("CundallStrack")),
        "{e}"
    );
    let e = Simulation::<D2, _, _, _>::load_checkpoint(
        &mut file.as_slice(),
        CundallStrack::default(),
        VelocityVerlet::new(),
        NoBreakage,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            CheckpointError::TypeMismatch {
                part: "integrator",
                ..
            }
        ),
        "{e}"
    );
    let e = Simulation::<D2, _, _, _>::load_checkpoint(
        &mut file.as_slice(),
        CundallStrack::default(),
        Gear6::position_only(),
        NoBreakage,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            CheckpointError::ParameterMismatch {
                part: "integrator",
                ..
            }
        ),
        "{e}"
    );
    let e = Simulation::<D2, _, _, _>::load_checkpoint(
        &mut file.as_slice(),
        CundallStrack::default(),
        Gear6::new(),
        breakage(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            CheckpointError::TypeMismatch {
                part: "breakage model",
                ..
            }
        ),
        "{e}"
    );
    let e = Simulation::<D3, _, _>::load_checkpoint(
        &mut file.as_slice(),
        CundallStrack::default(),
        Gear6::new(),
        NoBreakage,
    )
    .unwrap_err();
    assert!(
        matches!(e, CheckpointError::DimensionMismatch { saved: 2, given: 3 }),
        "{e}"
    );
    eprintln!("refused: {e}");

    // Breakage parameters.
    let mut sim = scene(PaperLaw::default(), Gear6::new(), 60.0)
        .breakage(breakage())
        .build()
        .unwrap();
    sim.run_steps(100).unwrap();
    let file = sim.checkpoint_bytes().unwrap();
    let finer = breakage().with_sieve(0.03).unwrap();
    let e = Simulation::<D2, _, _, _>::load_checkpoint(
        &mut file.as_slice(),
        PaperLaw::default(),
        Gear6::new(),
        finer,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            CheckpointError::ParameterMismatch {
                part: "breakage model",
                ..
            }
        ),
        "{e}"
    );
    eprintln!("refused: {e}");
}

#[test]
fn restore_from_checks_the_scene_and_leaves_it_unchanged_on_error() {
    let file = saved_small();
    // Into a simulation built with the same scene: the state of the file.
    let mut sim = small();
    sim.restore_from(&mut file.as_slice()).unwrap();
    let loaded = load_small(&file).unwrap();
    assert!(particle_bits(&sim) == particle_bits(&loaded));
    assert_eq!(sim.steps(), 200);

    // Another wall.
    let mut other = Simulation::<D2, _, _>::builder(CundallStrack::default(), Gear6::new())
        .wall(Plane::new(DVec2::new(0.0, -1.0), DVec2::Y).unwrap())
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .build()
        .unwrap();
    let before = particle_bits(&other);
    let e = other.restore_from(&mut file.as_slice()).unwrap_err();
    assert!(matches!(e, CheckpointError::SceneMismatch(_)), "{e}");
    assert!(
        particle_bits(&other) == before,
        "state changed by a refused restore"
    );
    eprintln!("refused: {e}");

    // One more driven group.
    let mut more = scene(CundallStrack::default(), Gear6::new(), 5.0)
        .driven_group(Vec::new(), Motion::Fixed)
        .build()
        .unwrap();
    let e = more.restore_from(&mut file.as_slice()).unwrap_err();
    assert!(matches!(e, CheckpointError::SceneMismatch(_)), "{e}");
    eprintln!("refused: {e}");
}

#[test]
fn path_helpers_write_atomically_and_info_reads_the_header() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("checkpoint-paths");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.ckpt");
    let mut sim = small();
    sim.run_steps(50).unwrap();
    sim.save_checkpoint_to(&path).unwrap();
    sim.run_steps(50).unwrap();
    sim.save_checkpoint_to(&path).unwrap(); // replaces the first
    assert!(!dir.join("run.ckpt.tmp").exists());
    let info = grist::checkpoint::read_info(&mut std::fs::File::open(&path).unwrap()).unwrap();
    assert_eq!((info.dimension, info.steps, info.particles), (2, 100, 23));
    assert!(info.law.contains("CundallStrack") && info.integrator.contains("Gear6"));
    let loaded = Simulation::<D2, _, _, _>::load_checkpoint_from(
        &path,
        CundallStrack::default(),
        Gear6::new(),
        NoBreakage,
    )
    .unwrap();
    assert!(particle_bits(&loaded) == particle_bits(&sim));
    let e = Simulation::<D2, _, _, _>::load_checkpoint_from(
        dir.join("missing.ckpt"),
        CundallStrack::default(),
        Gear6::new(),
        NoBreakage,
    )
    .unwrap_err();
    assert!(matches!(e, CheckpointError::Io(_)), "{e}");
}

// ------------------------------------------------------------------- damaged files

#[test]
fn truncated_corrupt_and_other_version_files_are_errors_not_panics() {
    let file = saved_small();
    eprintln!(
        "checkpoint of 23 disks after 200 steps: {} bytes",
        file.len()
    );
    // Truncated at every byte of the header and every 7th byte after it.
    let mut cuts = 0;
    for len in (0..file.len()).filter(|l| *l < HEADER_BYTES + 16 || l % 7 == 0) {
        match load_small(&file[..len]) {
            Err(CheckpointError::Truncated { found, .. }) => assert_eq!(found, len as u64),
            other => panic!("cut at {len}: {:?}", other.err()),
        }
        cuts += 1;
    }
    // One byte too many.
    let mut longer = file.clone();
    longer.push(0);
    let mut r = longer.as_slice();
    // A reader stops after the announced payload (the byte stays in the stream)...
    load_small(&file).unwrap();
    let sim = Simulation::<D2, _, _, _>::load_checkpoint(
        &mut r,
        CundallStrack::default(),
        Gear6::new(),
        NoBreakage,
    );
    assert!(sim.is_ok() && r.len() == 1);
    // ...the envelope check of a whole file refuses it.
    assert!(matches!(
        grist::checkpoint::payload(&longer),
        Err(CheckpointError::TrailingData { extra: 1 })
    ));
    // Another version, not a checkpoint.
    let mut newer = file.clone();
    newer[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    assert!(matches!(
        load_small(&newer),
        Err(CheckpointError::UnsupportedVersion { found, supported })
            if found == FORMAT_VERSION + 1 && supported == FORMAT_VERSION
    ));
    assert!(matches!(
        load_small(b"P6 640 480 255\n........................."),
        Err(CheckpointError::NotACheckpoint)
    ));
    assert!(matches!(
        load_small(b""),
        Err(CheckpointError::Truncated { .. })
    ));
    // Every byte flipped, one at a time (every third position).
    let mut flips = 0;
    for at in (0..file.len()).step_by(3) {
        let mut f = file.clone();
        f[at] ^= 0x5a;
        let e = load_small(&f)
            .err()
            .unwrap_or_else(|| panic!("flip at {at} accepted"));
        let expected = match at {
            0..8 => matches!(e, CheckpointError::NotACheckpoint),
            8..12 => matches!(e, CheckpointError::UnsupportedVersion { .. }),
            12..20 => matches!(
                e,
                CheckpointError::Truncated { .. } | CheckpointError::ChecksumMismatch { .. }
            ),
            _ => matches!(e, CheckpointError::ChecksumMismatch { .. }),
        };
        assert!(expected, "flip at {at}: {e}");
        flips += 1;
    }
    // Two bits flipped anywhere in the payload (pseudo-random pairs of positions).
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = |n: usize| {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 33) as usize % n
    };
    let bits = 8 * (file.len() - HEADER_BYTES);
    for _ in 0..3000 {
        let (a, b) = (next(bits), next(bits));
        if a == b {
            continue;
        }
        let mut f = file.clone();
        for bit in [a, b] {
            f[HEADER_BYTES + bit / 8] ^= 1 << (bit % 8);
        }
        assert!(
            matches!(
                load_small(&f),
                Err(CheckpointError::ChecksumMismatch { .. })
            ),
            "bits {a} and {b}"
        );
    }
    // Flips behind a valid checksum (a crafted file): decode errors or a consistent state
    // that runs (or stops with a step error), never a panic.
    let (mut refused, mut accepted) = (0, 0);
    for at in (HEADER_BYTES..file.len()).step_by(5) {
        for mask in [0x01u8, 0x80, 0xff] {
            let mut f = file.clone();
            f[at] ^= mask;
            let sum = grist::checkpoint::checksum(&f[HEADER_BYTES..]);
            f[20..28].copy_from_slice(&sum.to_le_bytes());
            match load_small(&f) {
                Ok(mut sim) => {
                    accepted += 1;
                    let _ = sim.run_steps(20);
                }
                Err(_) => refused += 1,
            }
        }
    }
    eprintln!(
        "{cuts} truncations and {flips} flips refused; re-checksummed flips: {refused} refused, \
         {accepted} decoded into a consistent state and stepped"
    );
    assert!(refused > 0);
}

// ------------------------------------------------------------------- serial and parallel

/// Steps before the fixture's save and after it.
const FIXTURE_STEPS: u64 = 300;
const THIS_BUILD: &str = if cfg!(feature = "parallel") {
    "parallel"
} else {
    "serial"
};
const OTHER_BUILD: &str = if cfg!(feature = "parallel") {
    "serial"
} else {
    "parallel"
};

fn fixture_path(build: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(format!("checkpoint-{build}.ckpt"))
}

/// Writes this build's fixture (see the file's docs).
#[test]
#[ignore = "writes tests/data/checkpoint-<build>.ckpt"]
fn write_fixture() {
    let mut sim = small();
    sim.run_steps(FIXTURE_STEPS).unwrap();
    sim.save_checkpoint_to(fixture_path(THIS_BUILD)).unwrap();
}

/// Largest difference of positions and velocities, relative to their scale.
fn max_deviation(a: &Small, b: &Small) -> f64 {
    let (p, q) = (a.particles(), b.particles());
    assert_eq!(p.id, q.id);
    let mut worst: f64 = 0.0;
    for i in 0..p.len() {
        worst = worst.max((p.pos[i] - q.pos[i]).length() / 1.0);
        worst = worst.max((p.vel[i] - q.vel[i]).length() / 100.0);
    }
    worst
}

#[test]
fn checkpoint_of_the_other_build_resumes_to_rounding() {
    let mut resumed = Simulation::<D2, _, _, _>::load_checkpoint_from(
        fixture_path(OTHER_BUILD),
        CundallStrack::default(),
        Gear6::new(),
        NoBreakage,
    )
    .unwrap();
    let mut straight = small();
    straight.run_steps(FIXTURE_STEPS).unwrap();
    let at_save = max_deviation(&straight, &resumed);
    resumed.run_steps(FIXTURE_STEPS).unwrap();
    straight.run_steps(FIXTURE_STEPS).unwrap();
    let at_end = max_deviation(&straight, &resumed);
    eprintln!(
        "{OTHER_BUILD} checkpoint resumed by the {THIS_BUILD} build: deviation {at_save:e} at \
         the save, {at_end:e} after {FIXTURE_STEPS} more steps (bit-identical: {})",
        particle_bits(&straight) == particle_bits(&resumed)
    );
    assert_eq!(resumed.steps(), straight.steps());
    assert!(at_save < 1e-12 && at_end < 1e-12, "{at_save:e} {at_end:e}");
}

#[path = "../examples/throughput/scenes.rs"]
mod scenes;

/// The 6000-disk drum of `tests/parallel.rs` (two owner chunks, so the serial and the
/// parallel force loops add in different orders), Gear 6.
fn large_drum() -> Simulation<D2, PaperLaw, Gear6<D2>> {
    let mut scene = scenes::drum_initial(6000).unwrap();
    for d in &mut scene.disks {
        d.pos *= 0.8;
    }
    scenes::build(
        &scene,
        scenes::production_law(),
        Gear6::new(),
        scene.omega,
        scenes::DT,
    )
    .unwrap()
}

fn large_path(build: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("checkpoint-large-{build}.ckpt"))
}

/// Writes this build's checkpoint of [`large_drum`] after 100 steps (not kept in the
/// repository: 1.7 MB); see `large_checkpoint_of_the_other_build`.
#[test]
#[ignore = "writes a 1.7 MB checkpoint into the target folder"]
fn write_large() {
    let mut sim = large_drum();
    sim.run_steps(100).unwrap();
    sim.save_checkpoint_to(large_path(THIS_BUILD)).unwrap();
}

/// Resumes the other build's [`write_large`] checkpoint and compares it with this build's
/// straight run, at the save and 100 steps later (run `write_large` in both builds first;
/// `docs/checkpoint.md` has the commands and the figures).
#[test]
#[ignore = "needs write_large of the other build"]
fn large_checkpoint_of_the_other_build() {
    let mut resumed = Simulation::<D2, _, _, _>::load_checkpoint_from(
        large_path(OTHER_BUILD),
        scenes::production_law(),
        Gear6::new(),
        NoBreakage,
    )
    .unwrap();
    let mut straight = large_drum();
    let deviation = |a: &Simulation<D2, PaperLaw, Gear6<D2>>,
                     b: &Simulation<D2, PaperLaw, Gear6<D2>>| {
        let (p, q) = (a.particles(), b.particles());
        assert_eq!(p.id, q.id);
        let (mut dx, mut dv): (f64, f64) = (0.0, 0.0);
        for i in 0..p.len() {
            dx = dx.max((p.pos[i] - q.pos[i]).length());
            dv = dv.max((p.vel[i] - q.vel[i]).length());
        }
        (dx, dv, particle_bits(a) == particle_bits(b))
    };
    straight.run_steps(100).unwrap();
    let at_save = deviation(&straight, &resumed);
    straight.run_steps(100).unwrap();
    resumed.run_steps(100).unwrap();
    let at_end = deviation(&straight, &resumed);
    eprintln!(
        "{OTHER_BUILD} checkpoint of {} disks resumed by the {THIS_BUILD} build against its \
         straight run (max |dx| cm, max |dv| cm/s, bit-identical): at the save {at_save:?}, \
         100 steps later {at_end:?}",
        straight.particles().len()
    );
    assert!(at_end.0 < 1e-9 && at_end.1 < 1e-6, "{at_end:?}");
}

/// A checkpoint of a 6000-disk drum (two owner chunks, cross-chunk pairs) resumed with 1, 2
/// and 4 threads: bit-identical to each other and to the straight run.
#[cfg(feature = "parallel")]
#[test]
fn resumed_run_is_bit_identical_for_any_thread_count() {
    let build = large_drum;
    let mut straight = build();
    straight.run_steps(200).unwrap();
    let mut first = build();
    first.run_steps(100).unwrap();
    let file = first.checkpoint_bytes().unwrap();
    drop(first);
    for threads in [1, 2, 4] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let resumed = pool.install(|| {
            let mut s = Simulation::<D2, _, _, _>::load_checkpoint(
                &mut file.as_slice(),
                scenes::production_law(),
                Gear6::new(),
                NoBreakage,
            )
            .unwrap();
            s.run_steps(100).unwrap();
            s
        });
        assert!(
            particle_bits(&resumed) == particle_bits(&straight),
            "{threads} threads"
        );
        assert!(resumed.checkpoint_bytes().unwrap() == straight.checkpoint_bytes().unwrap());
    }
}

/// Reading (a) of the fracture rule keeps per-particle peaks in the model: they are saved,
/// and the resumed run breaks the same grains at the same steps.
#[test]
fn per_particle_rule_resumes_bit_for_bit() {
    use grist::breakage::DecisionRule;
    let build = || {
        scene(PaperLaw::default(), Gear6::new(), 60.0)
            .breakage(breakage().with_rule(DecisionRule::PerParticleMax))
            .build()
            .unwrap()
    };
    let t = first_step(build(), 300, |s| s.breakage().log().totals().fractures > 0);
    let (straight, at_save) = resume("paper law / gear6 / per-particle rule", build, t);
    assert!(at_save.breakage().log().totals().fractures > 0);
    assert_eq!(at_save.breakage().rule(), DecisionRule::PerParticleMax);
    let resumed = {
        let mut s = at_save;
        s.run_steps(t).unwrap();
        s
    };
    assert!(straight.breakage().log().totals().fractures > 0);
    assert_eq!(
        straight.breakage().log().events(),
        resumed.breakage().log().events()
    );
    // A file of the per-contact model is refused by the per-particle one.
    let mut plain = scene(PaperLaw::default(), Gear6::new(), 60.0)
        .breakage(breakage())
        .build()
        .unwrap();
    plain.run_steps(10).unwrap();
    let bytes = plain.checkpoint_bytes().unwrap();
    assert!(Simulation::<D2, _, _, _>::load_checkpoint(
        &mut bytes.as_slice(),
        PaperLaw::default(),
        Gear6::new(),
        breakage().with_rule(DecisionRule::PerParticleMax)
    )
    .is_err());
}
