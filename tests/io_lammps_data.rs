//! LAMMPS data files (atom style sphere) both ways (issue 11): the files LAMMPS's own
//! `write_data` wrote (`tests/data/lammps/small_{2,3}d.data`, deck
//! `benches/lammps/in.data_small`), grist -> file -> grist to the bit, the files grist wrote
//! as LAMMPS read and rewrote them (`grist_{2,3}d.lammps.data`, script
//! `benches/lammps/data_files.sh`), the 2D mass convention, and every refusal with its line.

use glam::{DVec2, DVec3};
use grist::io::lammps::{data_to_string, parse_data, read_data, DataScene};
use grist::io::OutputError;
use grist::prelude::*;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/lammps")
        .join(name)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ------------------------------------------------------------ files LAMMPS wrote

/// `in.data_small -var dim 2`: five disks, `set density/disc 2.5` (mass 2.5 pi r^2).
#[test]
fn reads_the_2d_file_lammps_wrote() {
    let s = read_data::<D2>(data("small_2d.data")).unwrap();
    assert_eq!(s.atoms.len(), 5);
    assert_eq!(s.atom_types, 2);
    assert_eq!((s.lo, s.hi), ([-1.0, -1.0, -0.05], [1.0, 1.0, 0.05]));
    assert!(s.has_velocities);
    let ids: Vec<u32> = s.atoms.iter().map(|a| a.id).collect();
    assert_eq!(ids, [1, 2, 3, 4, 5]);
    let kinds: Vec<u32> = s.atoms.iter().map(|a| a.kind).collect();
    assert_eq!(kinds, [1, 1, 1, 2, 2]);
    let radii: Vec<f64> = s.atoms.iter().map(|a| a.radius).collect();
    assert_eq!(radii, [0.1, 0.075, 0.15, 0.05, 0.05]);
    assert_eq!(s.atoms[0].position, DVec2::new(-0.5, -0.5));
    assert_eq!(s.atoms[2].position, DVec2::new(0.1, 0.35));
    assert_eq!(s.atoms[0].velocity, DVec2::new(1.5, -0.25));
    assert_eq!(s.atoms[1].velocity, DVec2::new(-0.125, 3.0));
    assert_eq!(s.atoms[0].spin, 12.5);
    assert_eq!(s.atoms[2].spin, -7.0);
    assert_eq!(s.atoms[4].spin, 0.0);
    for a in &s.atoms {
        // LAMMPS wrote m / (4/3 pi r^3) = 2.5 pi r^2 / (4/3 pi r^3) = 1.875 / r ...
        assert!(rel(a.density, 1.875 / a.radius) < 1e-15, "{}", a.density);
        // ... whose mass is the disk's, and whose grist density (thickness 1) is 2.5.
        assert!(rel(a.mass(), 2.5 * PI * a.radius * a.radius) < 1e-15);
        assert_eq!(a.grist_density(1.0), 2.5);
        // Another thickness L keeps the mass: rho = 2.5 / L.
        assert_eq!(a.grist_density(0.5), 5.0);
    }
}

/// `in.data_small -var dim 3`: five spheres, `set density 2.5`; LAMMPS wrote the atoms out
/// of id order.
#[test]
fn reads_the_3d_file_lammps_wrote() {
    let s = read_data::<D3>(data("small_3d.data")).unwrap();
    let ids: Vec<u32> = s.atoms.iter().map(|a| a.id).collect();
    assert_eq!(ids, [1, 2, 3, 4, 5], "sorted by id");
    assert_eq!(s.atoms[1].position, DVec3::new(0.3, -0.4, 0.25));
    assert_eq!(s.atoms[4].position, DVec3::new(0.7, 0.7, -0.3));
    assert_eq!(s.atoms[1].velocity, DVec3::new(-0.125, 3.0, 0.75));
    assert_eq!(s.atoms[0].spin, DVec3::new(1.0, -2.0, 12.5));
    assert_eq!(s.atoms[2].spin, DVec3::new(0.5, 0.0, -7.0));
    for a in &s.atoms {
        assert_eq!(a.density, 2.5);
        assert_eq!(a.grist_density(1.0), 2.5);
        let r = a.radius;
        assert!(rel(a.mass(), 2.5 * 4.0 / 3.0 * PI * r * r * r) < 1e-15);
    }
    // Read as 2D, the z = -0.3 of atom 5 (line 12, its first row) is refused.
    match read_data::<D2>(data("small_3d.data")) {
        Err(OutputError::Parse { line, reason, .. }) => {
            assert_eq!(line, 12, "{reason}");
            assert!(reason.contains("z = 0"), "{reason}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

/// The LAMMPS drum bed goes into a builder with the masses LAMMPS had.
#[test]
fn lammps_scene_builds_with_lammps_masses() {
    let s = read_data::<D2>(data("small_2d.data")).unwrap();
    let b = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new());
    let (b, idx) = s.add_to(b, 1.0).unwrap();
    assert_eq!(idx, [0, 1, 2, 3, 4]);
    let sim = b.build().unwrap();
    let p = sim.particles();
    for (a, &i) in s.atoms.iter().zip(&idx) {
        assert_eq!(p.pos[i], a.position);
        assert_eq!(p.vel[i], a.velocity);
        assert_eq!(p.spin[i], a.spin);
        assert_eq!(p.radius[i], a.radius);
        assert!(rel(p.mass[i], a.mass()) < 1e-15);
        assert_eq!(p.mass[i], 2.5 * PI * a.radius * a.radius);
    }
}

// ------------------------------------------------------------ grist -> file -> grist

fn scene_2d() -> Simulation<D2, PaperLaw, Gear6<D2>> {
    let b = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new()).thickness(0.7);
    let (b, steel) = b.material(7.85);
    b.particle(
        ParticleSpec::new(DVec2::new(0.123_456_789_012_345_6, -1.0 / 3.0), 0.1)
            .with_velocity(DVec2::new(1e-7, -std::f64::consts::E))
            .with_spin(std::f64::consts::E),
    )
    .particle(
        ParticleSpec::new(DVec2::new(0.6, 0.25), 0.0731)
            .with_velocity(DVec2::new(-3.5e3, 0.1 + 0.2))
            .with_spin(-1e-300)
            .with_material(steel),
    )
    .particle(ParticleSpec::new(DVec2::new(-0.4, 0.9), 0.05).driven())
    .build()
    .unwrap()
}

fn scene_3d() -> Simulation<D3, PaperLaw, Gear6<D3>> {
    let b = Simulation::<D3, _, _>::builder(PaperLaw::default(), Gear6::new());
    let (b, steel) = b.material(7.85);
    b.particle(
        ParticleSpec::new(
            DVec3::new(0.123_456_789_012_345_6, -1.0 / 3.0, 2.0 / 7.0),
            0.1,
        )
        .with_velocity(DVec3::new(1e-7, -std::f64::consts::E, 5e20))
        .with_spin(DVec3::new(1.0 / 3.0, -0.0, 1e-12)),
    )
    .particle(
        ParticleSpec::new(DVec3::new(0.6, 0.25, -0.125), 0.0731)
            .with_velocity(DVec3::new(-3.5e3, 0.1 + 0.2, 0.0))
            .with_material(steel),
    )
    .particle(ParticleSpec::new(DVec3::new(-0.4, 0.9, 0.0), 0.05).driven())
    .build()
    .unwrap()
}

/// grist -> text -> DataScene -> builder -> grist: positions, velocities, spins and radii to
/// the bit; masses to 1e-15 (the density column is m / (4/3 pi r^3)).
fn round_trip<D: Dim, L: ContactLaw<D>, I: Integrator<D>>(sim: &Simulation<D, L, I>, thickness: f64)
where
    D::Vector: PartialEq + std::fmt::Debug,
    D::Angular: PartialEq + std::fmt::Debug,
{
    let text = data_to_string(&DataScene::from_simulation(sim)).unwrap();
    let back = parse_data::<D>(&text, Path::new("rt.data")).unwrap();
    assert_eq!(back, DataScene::from_simulation(sim));
    let b = Simulation::<D, _, _>::builder(PaperLaw::default(), Gear6::new());
    let (b, idx) = back.add_to(b, thickness).unwrap();
    let driven: Vec<usize> = back
        .atoms
        .iter()
        .zip(&idx)
        .filter(|(a, _)| a.kind == 2)
        .map(|(_, &i)| i)
        .collect();
    assert_eq!(driven, [2]);
    let b = b.driven_group(driven, Motion::Fixed);
    let twin = b.build().unwrap();
    let (p, q) = (sim.particles(), twin.particles());
    assert_eq!(p.len(), q.len());
    for i in 0..p.len() {
        assert_eq!(p.pos[i], q.pos[i], "position {i}");
        assert_eq!(p.vel[i], q.vel[i], "velocity {i}");
        assert_eq!(p.spin[i], q.spin[i], "spin {i}");
        assert_eq!(p.radius[i], q.radius[i], "radius {i}");
        assert!(rel(q.mass[i], p.mass[i]) < 1e-15, "mass {i}");
        assert_eq!(p.flags[i].is_driven(), q.flags[i].is_driven(), "driven {i}");
    }
}

#[test]
fn round_trip_2d_is_bit_exact() {
    round_trip(&scene_2d(), 0.7);
}

#[test]
fn round_trip_3d_is_bit_exact() {
    round_trip(&scene_3d(), 1.0);
}

/// The committed `grist_{2,3}d.data` are what the writer writes today (they are the input
/// of `benches/lammps/data_files.sh`); on a change, the new text is left in the test's
/// temporary folder for copying and the LAMMPS step is to be rerun.
fn check_committed(text: &str, name: &str) {
    let committed = std::fs::read_to_string(data(name)).unwrap_or_default();
    if committed != text {
        let fresh = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
        std::fs::write(&fresh, text).unwrap();
        panic!(
            "tests/data/lammps/{name} differs from the writer's output, now in {}; copy it \
             over and rerun benches/lammps/data_files.sh",
            fresh.display()
        );
    }
}

/// What LAMMPS read from grist's file and wrote again holds grist's particles: positions,
/// velocities, spins, radii to the bit, masses to 1e-15, types (driven = 2).
fn lammps_read_back<D: Dim>(name: &str, original: &DataScene<D>)
where
    D::Vector: PartialEq + std::fmt::Debug,
    D::Angular: PartialEq + std::fmt::Debug,
{
    let l = read_data::<D>(data(name)).unwrap();
    assert!(
        l.title.contains("LAMMPS data file via write_data"),
        "{}",
        l.title
    );
    assert_eq!(l.atoms.len(), original.atoms.len());
    assert_eq!(l.atom_types, original.atom_types);
    assert_eq!((l.lo, l.hi), (original.lo, original.hi));
    for (a, b) in l.atoms.iter().zip(&original.atoms) {
        assert_eq!((a.id, a.kind), (b.id, b.kind));
        assert_eq!(a.position, b.position, "atom {}", a.id);
        assert_eq!(a.velocity, b.velocity, "atom {}", a.id);
        assert_eq!(a.spin, b.spin, "atom {}", a.id);
        assert_eq!(a.radius, b.radius, "atom {}", a.id);
        assert!(rel(a.mass(), b.mass()) < 1e-15, "atom {}", a.id);
    }
}

#[test]
fn lammps_reads_what_grist_writes_2d() {
    let scene = DataScene::from_simulation(&scene_2d());
    check_committed(&data_to_string(&scene).unwrap(), "grist_2d.data");
    lammps_read_back("grist_2d.lammps.data", &scene);
}

#[test]
fn lammps_reads_what_grist_writes_3d() {
    let scene = DataScene::from_simulation(&scene_3d());
    check_committed(&data_to_string(&scene).unwrap(), "grist_3d.data");
    lammps_read_back("grist_3d.lammps.data", &scene);
}

// ------------------------------------------------------------ refusals

const GOOD: &str = "# title line: any text, even numbers 1 2 3
# a comment line

3 atoms   # a trailing comment
2 atom types
0 bonds
-2 2 xlo xhi
-2 2 ylo yhi
-0.5 0.5 zlo zhi

Masses

1 1.0
2 3.0

Atoms # sphere

1 1 0.2 2.5 0 0 0
3 2 0.2 2.5 1 1 0
2 1 0.4 2.5 -1 0.5 0 0 1 0

Velocities

1 0.5 0 0 0 0 1.5
2 0 -1 0 0 0 0
3 0 0 0 0 0 -2
";

#[test]
fn good_seed_reads_with_comments_masses_skipped_and_image_flags() {
    let s = parse_data::<D2>(GOOD, Path::new("good.data")).unwrap();
    assert_eq!(s.title, "# title line: any text, even numbers 1 2 3");
    assert_eq!(s.skipped, ["Masses"]);
    assert_eq!(s.atoms.len(), 3);
    assert_eq!(s.atoms[1].id, 2);
    assert_eq!(s.atoms[1].image, [0, 1, 0]);
    assert_eq!(s.atoms[1].radius, 0.2);
    assert_eq!(s.atoms[2].spin, -2.0);
    // Without Velocities: allowed, zeros.
    let cut = &GOOD[..GOOD.find("Velocities").unwrap()];
    let s = parse_data::<D2>(cut, Path::new("good.data")).unwrap();
    assert!(!s.has_velocities);
    assert!(s
        .atoms
        .iter()
        .all(|a| a.velocity == DVec2::ZERO && a.spin == 0.0));
}

/// Each edit of the good seed is refused with a parse error on the given line whose
/// reason holds the given text.
#[test]
fn every_bad_field_is_a_named_error_with_its_line() {
    let cases: &[(&str, &str, usize, &str)] = &[
        (
            "3 atoms   # a trailing comment",
            "4 atoms",
            16,
            "declares 4 atoms, 3 rows",
        ),
        (
            "3 2 0.2 2.5 1 1 0",
            "1 2 0.2 2.5 1 1 0",
            19,
            "duplicate atom id 1",
        ),
        (
            "3 2 0.2 2.5 1 1 0",
            "3 2 -0.2 2.5 1 1 0",
            19,
            "`diameter` = -0.2",
        ),
        (
            "3 2 0.2 2.5 1 1 0",
            "3 2 0 2.5 1 1 0",
            19,
            "point particles",
        ),
        (
            "3 2 0.2 2.5 1 1 0",
            "3 2 0.2 nan 1 1 0",
            19,
            "`density` = NaN",
        ),
        (
            "3 2 0.2 2.5 1 1 0",
            "3 2 0.2 -2.5 1 1 0",
            19,
            "`density` = -2.5",
        ),
        ("3 2 0.2 2.5 1 1 0", "3 2 0.2 2.5 1 inf 0", 19, "`y` = inf"),
        (
            "3 2 0.2 2.5 1 1 0",
            "3 2 0.2 2.5 1 2.5 0",
            19,
            "outside the box",
        ),
        ("3 2 0.2 2.5 1 1 0", "3 3 0.2 2.5 1 1 0", 19, "`atom-type`"),
        ("3 2 0.2 2.5 1 1 0", "3 2 0.2 2.5 1 1", 19, "6 values"),
        ("3 2 0.2 2.5 1 1 0", "0 2 0.2 2.5 1 1 0", 19, "`atom-ID`"),
        ("3 2 0.2 2.5 1 1 0", "3.5 2 0.2 2.5 1 1 0", 19, "`atom-ID`"),
        ("3 2 0.2 2.5 1 1 0", "3 2 0.2 2.5 1 1 0.1", 19, "z = 0"),
        ("3 2 0.2 2.5 1 1 0", "3 2 1e200 1e308 1 1 0", 19, "mass"),
        ("0 0 1 0", "0 0.5 1 0", 20, "image flag `ix`"),
        ("2 0 -1 0 0 0 0", "2 0 -1 0.1 0 0 0", 25, "`vz` = 0.1"),
        ("2 0 -1 0 0 0 0", "2 0 -1 0 0 1 0", 25, "`omegay` = 1"),
        ("2 0 -1 0 0 0 0", "4 0 -1 0 0 0 0", 25, "not in Atoms"),
        (
            "2 0 -1 0 0 0 0",
            "1 0 -1 0 0 0 0",
            25,
            "second velocity of atom 1",
        ),
        ("2 0 -1 0 0 0 0", "2 0 -1 0 0 0", 25, "6 values"),
        ("0 bonds", "2 bonds", 6, "holds none"),
        ("0 bonds", "0 0 0 xy xz yz", 6, "triclinic"),
        ("0 bonds", "3 atoms", 6, "given twice (first on line 4)"),
        ("0 bonds", "7 widgets", 6, "unknown header line"),
        ("-2 2 xlo xhi", "2 -2 xlo xhi", 7, "empty box"),
        ("-2 2 xlo xhi", "-2 nan xlo xhi", 7, "`xhi` = NaN"),
        ("2 atom types", "-2 atom types", 5, "not a count"),
        (
            "Atoms # sphere",
            "Atoms # atomic",
            16,
            "atom style `atomic`",
        ),
        ("Masses", "Bonds", 11, "section `Bonds`"),
    ];
    for &(from, to, line, text) in cases {
        assert!(GOOD.contains(from), "{from}");
        let bad = GOOD.replacen(from, to, 1);
        match parse_data::<D2>(&bad, Path::new("bad.data")) {
            Err(OutputError::Parse {
                line: l, reason, ..
            }) => {
                assert!(reason.contains(text), "{from} -> {to}: reason {reason:?}");
                assert_eq!(l, line, "{from} -> {to}: {reason}");
            }
            other => panic!("{from} -> {to}: expected a parse error, got {other:?}"),
        }
    }
    // Velocities before Atoms, no header counts, an empty file.
    let vel_at = GOOD.find("Velocities").unwrap();
    let atoms_at = GOOD.find("Atoms #").unwrap();
    let swapped = format!(
        "{}{}{}",
        &GOOD[..atoms_at],
        &GOOD[vel_at..],
        &GOOD[atoms_at..vel_at]
    );
    let err = parse_data::<D2>(&swapped, Path::new("s")).unwrap_err();
    assert!(
        err.to_string().contains("Velocities before the Atoms"),
        "{err}"
    );
    let err = parse_data::<D2>("title\n\nAtoms\n", Path::new("s")).unwrap_err();
    assert!(err.to_string().contains("no `N atoms`"), "{err}");
    let err = parse_data::<D2>("", Path::new("s")).unwrap_err();
    assert!(err.to_string().contains("empty file"), "{err}");
    let err = parse_data::<D2>("t\n2 atoms\n1 atom types\n", Path::new("s")).unwrap_err();
    assert!(err.to_string().contains("no Atoms section"), "{err}");
}

#[test]
fn writer_refuses_what_lammps_would_not_read() {
    let good = DataScene::from_simulation(&scene_2d());
    assert!(data_to_string(&good).is_ok());
    type Edit = Box<dyn Fn(&mut DataScene<D2>)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|s| s.atoms[0].position.x = f64::NAN),
            "outside the box",
        ),
        (
            Box::new(|s| s.hi[0] = s.atoms[1].position.x - 0.01),
            "outside the box",
        ),
        (Box::new(|s| s.atoms[1].id = s.atoms[0].id), "id also used"),
        (Box::new(|s| s.atoms[0].id = 0), "id 0"),
        (Box::new(|s| s.atoms[0].kind = 3), "type 3"),
        (Box::new(|s| s.atoms[0].radius = -1.0), "radius"),
        (Box::new(|s| s.atoms[0].density = f64::INFINITY), "density"),
        (Box::new(|s| s.atoms[0].velocity.y = f64::NAN), "velocity"),
        (Box::new(|s| s.lo[2] = s.hi[2]), "box axis 2"),
    ];
    for (edit, text) in cases {
        let mut s = good.clone();
        edit(&mut s);
        match data_to_string(&s) {
            Err(OutputError::Invalid { reason, .. }) => {
                assert!(reason.contains(text), "{reason:?} lacks {text:?}");
            }
            other => panic!("expected an invalid-scene error for {text:?}, got {other:?}"),
        }
    }
}

#[test]
fn add_to_refuses_a_bad_thickness_and_shares_materials() {
    let s = parse_data::<D2>(GOOD, Path::new("good.data")).unwrap();
    let b = || Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new());
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(s.add_to(b(), t), Err(OutputError::Invalid { .. })));
    }
    // Radii 0.1, 0.2, 0.1 (ids 1, 2, 3) at file density 2.5: two grist densities (m / (pi r^2), which is
    // 2.5 * 4/3 r), so the two atoms of radius 0.1 share a material.
    let (b, _) = s.add_to(b(), 1.0).unwrap();
    let sim = b.build().unwrap();
    let m = &sim.particles().material;
    assert_eq!(m[0], m[2]);
    assert_ne!(m[0], m[1]);
    // The grist density is rounded to 14 digits: the mass moves by at most 5e-14.
    for (i, a) in s.atoms.iter().enumerate() {
        let r = rel(sim.particles().mass[i], a.mass());
        assert!(r <= 5e-14, "atom {}: {r:e}", a.id);
    }
}
