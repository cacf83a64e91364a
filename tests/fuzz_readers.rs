//! A mutation fuzz loop per file reader (issue 10, section 3): LAMMPS atom and local dumps,
//! LAMMPS data files (issue 11), VTK particle and contact files. Valid seeds are mutated line- and token-wise (nasty
//! numbers, deleted, doubled, swapped and truncated lines, flipped characters); every
//! outcome must be a parse error or a frame that passes the readers' own checks (finite
//! positions, radii finite and > 0, unique ids), never a panic or a hang.
//!
//! Fixed-seed runners, bounded cases (`GRIST_FUZZ_SCALE` multiplies them for a longer local
//! search) and a watchdog. Inputs that once slipped through are kept under
//! `tests/data/fuzz/` and must all be refused.

use grist::frame::Frame;
use grist::io::lammps::{parse_atoms, parse_data, parse_local_contacts, DataScene, LocalColumns};
use grist::io::vtk::{contacts_to_string, parse_frame, particles_to_string};
use grist::prelude::*;
use grist::Dim;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

const WATCHDOG: Duration = Duration::from_secs(120);

fn scale() -> u32 {
    std::env::var("GRIST_FUZZ_SCALE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1)
}

fn run_bounded<S, F>(name: &str, cases: u32, strategy: S, property: F)
where
    S: Strategy + Send + 'static,
    S::Value: std::fmt::Debug,
    F: Fn(S::Value) -> Result<(), TestCaseError> + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let config = Config {
            cases: cases.saturating_mul(scale()),
            failure_persistence: None,
            ..Config::default()
        };
        let mut runner =
            TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
        let _ = tx.send(runner.run(&strategy, property).map_err(|e| e.to_string()));
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => panic!("{name}: {e}"),
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("{name}: a case hung (> {WATCHDOG:?})"),
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("{name}: the runner panicked"),
    }
}

// ------------------------------------------------------------------ mutations

const NASTY: &[&str] = &[
    "nan",
    "NaN",
    "-nan",
    "inf",
    "-inf",
    "1e309",
    "-1e309",
    "0",
    "-0",
    "-1",
    "1e-320",
    "4294967296",
    "-4294967296",
    "18446744073709551616",
    "9.5",
    "0.5",
    "x",
    "",
    "ITEM:",
    "ITEM: TIMESTEP",
    "ITEM: ATOMS",
    "ITEM: NUMBER OF ATOMS",
    "POINTS",
    "POINT_DATA",
    "SCALARS",
    "VECTORS",
    "LINES",
    "999999999",
    "1e18",
    "t = nan",
    "t = ",
    "#",
    "Atoms",
    "Atoms # sphere",
    "Velocities",
    "Masses",
    "atoms",
    "atom types",
    "xlo xhi",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Replaces token `tok` of line `line` by a nasty one.
    Token(usize, usize, usize),
    /// Deletes a line.
    Delete(usize),
    /// Doubles a line.
    Double(usize),
    /// Swaps two lines.
    Swap(usize, usize),
    /// Inserts a nasty line.
    Insert(usize, usize),
    /// Truncates the text at a fraction of its length (per mille).
    Truncate(u16),
    /// Replaces one character by an ASCII character.
    Flip(usize, u8),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let i = any::<usize>();
    prop_oneof![
        6 => (i, i, 0..NASTY.len()).prop_map(|(l, t, n)| Mutation::Token(l, t, n)),
        2 => i.prop_map(Mutation::Delete),
        2 => i.prop_map(Mutation::Double),
        1 => (i, i).prop_map(|(a, b)| Mutation::Swap(a, b)),
        2 => (i, 0..NASTY.len()).prop_map(|(l, n)| Mutation::Insert(l, n)),
        1 => (0..1000u16).prop_map(Mutation::Truncate),
        2 => (i, 32..127u8).prop_map(|(p, c)| Mutation::Flip(p, c)),
    ]
}

fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for m in mutations {
        if lines.is_empty() {
            lines.push(String::new());
        }
        let n = lines.len();
        match *m {
            Mutation::Token(l, t, k) => {
                let mut toks: Vec<String> = lines[l % n]
                    .split_whitespace()
                    .map(str::to_string)
                    .collect();
                if toks.is_empty() {
                    toks.push(String::new());
                }
                let len = toks.len();
                toks[t % len] = NASTY[k].to_string();
                lines[l % n] = toks.join(" ");
            }
            Mutation::Delete(l) => {
                lines.remove(l % n);
            }
            Mutation::Double(l) => {
                let line = lines[l % n].clone();
                lines.insert(l % n, line);
            }
            Mutation::Swap(a, b) => lines.swap(a % n, b % n),
            Mutation::Insert(l, k) => lines.insert(l % (n + 1), NASTY[k].to_string()),
            Mutation::Truncate(f) => {
                let joined = lines.join("\n");
                let cut = joined.len() * usize::from(f) / 1000;
                lines = joined[..cut].lines().map(str::to_string).collect();
            }
            Mutation::Flip(p, c) => {
                let l = p % n;
                let mut bytes = lines[l].clone().into_bytes();
                if !bytes.is_empty() {
                    let k = (p / n) % bytes.len();
                    bytes[k] = c;
                }
                lines[l] = String::from_utf8(bytes).unwrap_or_default();
            }
        }
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

// ------------------------------------------------------------------ checks

/// What the readers promise about a frame they return.
fn check_frame<D: Dim>(f: &Frame<D>) -> Result<(), TestCaseError> {
    let n = f.positions.len();
    prop_assert_eq!(f.radii.len(), n);
    prop_assert_eq!(f.ids.len(), n);
    prop_assert_eq!(f.velocities.len(), n);
    prop_assert_eq!(f.masses.len(), n);
    prop_assert_eq!(f.flags.len(), n);
    prop_assert!(f.time.is_finite(), "time {}", f.time);
    for i in 0..n {
        prop_assert!(f.positions[i].is_finite(), "position {i}");
        prop_assert!(f.velocities[i].is_finite(), "velocity {i}");
        prop_assert!(f.radii[i].is_finite() && f.radii[i] > 0.0, "radius {i}");
        prop_assert!(f.masses[i].is_finite() && f.masses[i] >= 0.0, "mass {i}");
    }
    let mut ids: Vec<u32> = f.ids.iter().map(|id| id.0).collect();
    ids.sort_unstable();
    ids.dedup();
    prop_assert_eq!(ids.len(), n, "duplicate ids");
    for c in &f.contacts {
        prop_assert!(c.a < n);
        prop_assert!(c.normal_force.is_finite());
    }
    Ok(())
}

// ------------------------------------------------------------------ seeds

const ATOMS: &str = "ITEM: TIMESTEP
100
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp pp pp
-5 5
-5 5
-0.5 0.5
ITEM: ATOMS id type radius x y z vx vy vz mass
1 2 0.5 0 -1 0 0 0 0 1
10 1 0.5 0 0 0 0.5 0 0 2
11 1 0.5 0 1 0 0 0 0 2
ITEM: TIMESTEP
200
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp pp pp
-5 5
-5 5
-0.5 0.5
ITEM: ATOMS id type radius x y z vx vy vz mass
1 2 0.5 0 -1 0 0 0 0 1
10 1 0.5 0 0 0 0 0 0 2
11 1 0.5 0 1 0 0 0 0 2
";

const LOCAL: &str = "ITEM: TIMESTEP
100
ITEM: NUMBER OF ENTRIES
2
ITEM: BOX BOUNDS pp pp pp
-5 5
-5 5
-0.5 0.5
ITEM: ENTRIES c_ids[1] c_ids[2] c_f
1 10 3.5
10 11 2.0
";

fn columns() -> LocalColumns {
    LocalColumns {
        id1: "c_ids[1]".into(),
        id2: "c_ids[2]".into(),
        normal_force: "c_f".into(),
    }
}

/// A VTK particle file and its contact file, written by the crate from a small resting
/// pile (three touching disks on a floor).
fn vtk_seed() -> (String, String) {
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
        .gravity(glam::DVec2::new(0.0, -981.0))
        .particle(ParticleSpec::new(glam::DVec2::new(0.0, 0.1), 0.1))
        .particle(ParticleSpec::new(glam::DVec2::new(0.2, 0.1), 0.1))
        .particle(ParticleSpec::new(glam::DVec2::new(0.1, 0.2733), 0.1))
        .wall(Plane::new(glam::DVec2::ZERO, glam::DVec2::Y).unwrap())
        .allow_initial_overlap(true)
        .build()
        .unwrap();
    sim.run_steps(200).unwrap();
    let frame = sim.frame();
    (
        particles_to_string(&frame, None, None).unwrap(),
        contacts_to_string(&frame).unwrap(),
    )
}

fn lammps_case(text: &str) -> Result<(), TestCaseError> {
    let path = Path::new("fuzz.dump");
    if let Ok(mut frames) = parse_atoms::<D2>(text, path, 1.0, &[2]) {
        for f in &frames {
            check_frame(f)?;
        }
        let _ = parse_local_contacts(LOCAL, path, &mut frames, 1.0, &columns());
        for f in &frames {
            check_frame(f)?;
        }
    }
    if let Ok(frames) = parse_atoms::<D3>(text, path, 0.5, &[]) {
        for f in &frames {
            check_frame(f)?;
        }
    }
    Ok(())
}

#[test]
fn lammps_atoms_survive_mutation() {
    run_bounded(
        "lammps atoms",
        3000,
        prop::collection::vec(mutation(), 1..6),
        |ms| lammps_case(&mutate(ATOMS, &ms)),
    );
}

#[test]
fn lammps_local_survives_mutation() {
    run_bounded(
        "lammps local",
        2000,
        prop::collection::vec(mutation(), 1..6),
        |ms| {
            let text = mutate(LOCAL, &ms);
            let path = Path::new("fuzz.dump");
            let mut frames = parse_atoms::<D2>(ATOMS, path, 1.0, &[2]).unwrap();
            if parse_local_contacts(&text, path, &mut frames, 1.0, &columns()).is_ok() {
                for f in &frames {
                    check_frame(f)?;
                }
            }
            Ok(())
        },
    );
}

#[test]
fn vtk_files_survive_mutation() {
    let (particles, contacts) = vtk_seed();
    // The seed itself reads back.
    let f = parse_frame::<D2>(
        &particles,
        Path::new("p.vtk"),
        Some((&contacts, Path::new("c.vtk"))),
    )
    .unwrap();
    assert_eq!(f.positions.len(), 3);
    assert!(!f.contacts.is_empty());
    run_bounded(
        "vtk",
        3000,
        (
            prop::collection::vec(mutation(), 1..6),
            prop::collection::vec(mutation(), 0..3),
        ),
        move |(mp, mc)| {
            let p = mutate(&particles, &mp);
            let c = mutate(&contacts, &mc);
            for contacts in [None, Some((c.as_str(), Path::new("c.vtk")))] {
                if let Ok(f) = parse_frame::<D2>(&p, Path::new("p.vtk"), contacts) {
                    check_frame(&f)?;
                }
                if let Ok(f) = parse_frame::<D3>(&p, Path::new("p.vtk"), contacts) {
                    check_frame(&f)?;
                }
            }
            Ok(())
        },
    );
}

/// What the data reader promises: atoms sorted by unique ids >= 1, types in range, radii,
/// densities and masses finite and > 0, positions finite inside the box, and a scene the
/// writer accepts again.
fn check_data<D: Dim>(s: &DataScene<D>) -> Result<(), TestCaseError> {
    for w in s.atoms.windows(2) {
        prop_assert!(w[0].id < w[1].id, "ids sorted and unique");
    }
    for a in &s.atoms {
        prop_assert!(a.id >= 1 && (1..=s.atom_types).contains(&a.kind));
        prop_assert!(
            a.radius.is_finite() && a.radius > 0.0,
            "radius {}",
            a.radius
        );
        prop_assert!(a.mass().is_finite() && a.mass() > 0.0, "mass {}", a.mass());
        prop_assert!(a.position.is_finite() && a.velocity.is_finite() && a.spin.is_finite());
        for k in 0..D::N {
            let c = a.position.component(k);
            prop_assert!(s.lo[k] <= c && c <= s.hi[k], "inside the box");
        }
    }
    prop_assert!(
        grist::io::lammps::data_to_string(s).is_ok(),
        "writer refuses the scene"
    );
    Ok(())
}

#[test]
fn lammps_data_survives_mutation() {
    let seed = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lammps/small_3d.data"),
    )
    .unwrap();
    assert_eq!(
        parse_data::<D3>(&seed, Path::new("s")).unwrap().atoms.len(),
        5
    );
    run_bounded(
        "lammps data",
        3000,
        prop::collection::vec(mutation(), 1..6),
        move |ms| {
            let text = mutate(&seed, &ms);
            let path = Path::new("fuzz.data");
            if let Ok(s) = parse_data::<D2>(&text, path) {
                check_data(&s)?;
            }
            if let Ok(s) = parse_data::<D3>(&text, path) {
                check_data(&s)?;
            }
            Ok(())
        },
    );
}

// ------------------------------------------------------------------ regressions

fn files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/fuzz")
        .join(dir);
    let mut out: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    out.sort();
    out
}

/// Inputs that were once read as valid (issue 10) are refused, each with a parse error.
#[test]
fn regression_inputs_are_refused() {
    let lammps = files("lammps");
    assert!(lammps.len() >= 8);
    for path in lammps {
        let text = std::fs::read_to_string(&path).unwrap();
        match parse_atoms::<D2>(&text, &path, 1.0, &[]) {
            Err(grist::io::OutputError::Parse { .. }) => {}
            other => panic!("{}: expected a parse error, got {other:?}", path.display()),
        }
    }
    let vtk = files("vtk");
    assert!(vtk.len() >= 5);
    for path in vtk {
        let text = std::fs::read_to_string(&path).unwrap();
        match parse_frame::<D2>(&text, &path, None) {
            Err(grist::io::OutputError::Parse { .. }) => {}
            other => panic!("{}: expected a parse error, got {other:?}", path.display()),
        }
    }
}
