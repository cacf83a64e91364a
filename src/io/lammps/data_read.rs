//! Reading a LAMMPS data file of atom style `sphere` (the format of `write_data`).

use super::data::{lammps_mass, DataAtom, DataScene};
use crate::dim::{Dim, VectorOps};
use crate::io::OutputError;
use std::collections::HashMap;
use std::path::Path;

/// Header keywords of topology a sphere scene cannot hold: accepted with a count of 0.
const ZERO_COUNTS: &[&str] = &[
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "bond types",
    "angle types",
    "dihedral types",
    "improper types",
    "extra bond per atom",
    "extra angle per atom",
    "extra dihedral per atom",
    "extra improper per atom",
    "extra special per atom",
    "ellipsoids",
    "lines",
    "triangles",
    "bodies",
];

/// Sections skipped by name: per-type masses (unused by atom style sphere, whose masses are
/// per atom) and force-field coefficients (not part of a scene).
const SKIPPED: &[&str] = &["Masses", "Pair Coeffs", "PairIJ Coeffs"];

/// A data line without its comment, trimmed, with its 1-based number.
type Line<'a> = (usize, &'a str);

struct Reader<'p> {
    path: &'p Path,
}

impl Reader<'_> {
    fn err(&self, line: usize, reason: impl Into<String>) -> OutputError {
        OutputError::Parse {
            path: self.path.to_path_buf(),
            line,
            reason: reason.into(),
        }
    }

    fn float(&self, (n, _): Line<'_>, name: &str, tok: &str) -> Result<f64, OutputError> {
        let v: f64 = tok
            .parse()
            .map_err(|_| self.err(n, format!("`{name}` = {tok:?} is not a number")))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(n, format!("`{name}` = {v}: expected a finite number")))
        }
    }

    fn count(&self, (n, _): Line<'_>, name: &str, tok: &str) -> Result<u64, OutputError> {
        tok.parse().map_err(|_| {
            self.err(
                n,
                format!("`{name}` = {tok:?} is not a count (a whole number >= 0)"),
            )
        })
    }
}

/// The line without a `#` comment, trimmed.
fn strip(line: &str) -> &str {
    line.split('#').next().unwrap_or("").trim()
}

/// A section header starts with a letter; data and header lines with a number.
fn is_section(line: &str) -> bool {
    line.starts_with(|c: char| c.is_ascii_alphabetic())
}

#[derive(Default)]
struct Header {
    atoms: Option<(usize, u64)>,
    types: Option<(usize, u64)>,
    bounds: [Option<(f64, f64)>; 3],
}

/// Reads a LAMMPS data file of atom style `sphere` (`read_data` format, as `write_data`
/// writes it) into a [`DataScene`].
///
/// # Errors
/// [`OutputError::Io`] when the file cannot be read; otherwise as [`parse_data`].
pub fn read_data<D: Dim>(path: impl AsRef<Path>) -> Result<DataScene<D>, OutputError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    parse_data(&text, path)
}

/// As [`read_data`], from text in memory (`path` only names it in errors).
///
/// The first line is the title. Header lines (`N atoms`, `N atom types`, `lo hi xlo xhi`
/// and `ylo yhi`, `zlo zhi`; topology counts such as `0 bonds` only when 0) come before
/// the first section. Sections: `Atoms` (`# sphere` or no style comment) with the columns
/// `atom-ID atom-type diameter density x y z` and optionally the image flags `ix iy iz`;
/// `Velocities` (optional, after `Atoms`) with `atom-ID vx vy vz omegax omegay omegaz`;
/// `Masses`, `Pair Coeffs` and `PairIJ Coeffs` are skipped by name (listed in
/// [`DataScene::skipped`]). `#` starts a comment anywhere; blank lines are ignored.
///
/// # Errors
/// [`OutputError::Parse`] naming the line for: an unknown header line or section, a
/// header keyword given twice, a triclinic box, a topology count other than 0, missing
/// `atoms` or `atom types` lines, box bounds that are not finite with `lo < hi`, an atom
/// style other than `sphere`, a row of the wrong length, a value that is not a number or
/// not finite, an id that is not a whole number in `[1, 2^32)` or listed twice, a type
/// outside `1..=atom types`, a diameter or density that is not > 0 (point particles have no
/// grist counterpart), a mass that overflows, a position outside the box, image flags that
/// are not integers, a `Velocities` row before `Atoms` or for an unknown or repeated id, a
/// section whose row count differs from `N atoms`, and in 2D a z, `vz`, `omegax` or
/// `omegay` other than 0.
pub fn parse_data<D: Dim>(text: &str, path: &Path) -> Result<DataScene<D>, OutputError> {
    let r = Reader { path };
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l)).peekable();
    let Some((_, title)) = lines.next() else {
        return Err(r.err(0, "empty file: not a LAMMPS data file"));
    };
    let mut header = Header::default();
    let mut scene = DataScene::<D> {
        title: title.trim().to_string(),
        atom_types: 0,
        lo: [-0.5; 3],
        hi: [0.5; 3],
        atoms: Vec::new(),
        has_velocities: false,
        skipped: Vec::new(),
    };
    // Header lines, up to the first section.
    while let Some(&(n, raw)) = lines.peek() {
        let line = strip(raw);
        if is_section(line) {
            break;
        }
        lines.next();
        if !line.is_empty() {
            header_line(&r, &mut header, (n, line))?;
        }
    }
    let natoms = header_done(&r, &header, &mut scene)?;
    let mut index: HashMap<u32, (usize, usize)> = HashMap::new();
    let mut seen_atoms = false;
    while let Some((n, raw)) = lines.next() {
        let name = strip(raw);
        if name.is_empty() {
            continue;
        }
        if !is_section(name) {
            return Err(r.err(n, format!("data line {name:?} outside a section")));
        }
        let mut rows: Vec<Line<'_>> = Vec::new();
        while let Some(&(m, l)) = lines.peek() {
            let l = strip(l);
            if is_section(l) {
                break;
            }
            lines.next();
            if !l.is_empty() {
                rows.push((m, l));
            }
        }
        match name {
            "Atoms" => {
                if seen_atoms {
                    return Err(r.err(n, "a second Atoms section"));
                }
                seen_atoms = true;
                atom_style(&r, n, raw)?;
                section_count(&r, n, "Atoms", rows.len(), natoms)?;
                for row in rows {
                    let atom = atom_row::<D>(&r, row, &scene)?;
                    if let Some((first, _)) = index.insert(atom.id, (row.0, scene.atoms.len())) {
                        return Err(r.err(
                            row.0,
                            format!("duplicate atom id {} (first on line {first})", atom.id),
                        ));
                    }
                    scene.atoms.push(atom);
                }
            }
            "Velocities" => {
                if !seen_atoms {
                    return Err(r.err(n, "Velocities before the Atoms section"));
                }
                if scene.has_velocities {
                    return Err(r.err(n, "a second Velocities section"));
                }
                scene.has_velocities = true;
                section_count(&r, n, "Velocities", rows.len(), natoms)?;
                let mut done: HashMap<u32, usize> = HashMap::new();
                for row in rows {
                    velocity_row(&r, row, &index, &mut done, &mut scene.atoms)?;
                }
            }
            s if SKIPPED.contains(&s) => scene.skipped.push(s.to_string()),
            s => {
                return Err(r.err(
                    n,
                    format!(
                        "section `{s}` is not part of an atom style sphere scene \
                         (known: Atoms, Velocities; skipped: {})",
                        SKIPPED.join(", ")
                    ),
                ))
            }
        }
    }
    if natoms > 0 && !seen_atoms {
        return Err(r.err(0, format!("{natoms} atoms declared but no Atoms section")));
    }
    scene.atoms.sort_by_key(|a| a.id);
    Ok(scene)
}

fn header_line(r: &Reader<'_>, h: &mut Header, (n, line): Line<'_>) -> Result<(), OutputError> {
    let toks: Vec<&str> = line.split_whitespace().collect();
    let words = |k: usize| toks[k..].join(" ");
    let set = |slot: &mut Option<(usize, u64)>, what: &str| -> Result<(), OutputError> {
        if let Some((first, _)) = slot {
            return Err(r.err(n, format!("`{what}` given twice (first on line {first})")));
        }
        *slot = Some((n, r.count((n, line), what, toks[0])?));
        Ok(())
    };
    match toks.as_slice() {
        [_, "atoms"] => set(&mut h.atoms, "atoms"),
        [_, "atom", "types"] => set(&mut h.types, "atom types"),
        [lo, hi, l, u] if matches!((*l, *u), ("xlo", "xhi") | ("ylo", "yhi") | ("zlo", "zhi")) => {
            let k = usize::from(l.as_bytes()[0] - b'x');
            if h.bounds[k].is_some() {
                return Err(r.err(n, format!("`{l} {u}` given twice")));
            }
            let (a, b) = (r.float((n, line), l, lo)?, r.float((n, line), u, hi)?);
            if a >= b {
                return Err(r.err(n, format!("{l} = {a} >= {u} = {b}: an empty box")));
            }
            h.bounds[k] = Some((a, b));
            Ok(())
        }
        [_, _, _, "xy", "xz", "yz"] => Err(r.err(
            n,
            "triclinic box (xy xz yz): grist reads orthogonal boxes only",
        )),
        _ if toks.len() >= 2 && ZERO_COUNTS.contains(&words(1).as_str()) => {
            let c = r.count((n, line), &words(1), toks[0])?;
            if c == 0 {
                Ok(())
            } else {
                Err(r.err(
                    n,
                    format!("{c} {}: an atom style sphere scene holds none", words(1)),
                ))
            }
        }
        _ => Err(r.err(n, format!("unknown header line {line:?}"))),
    }
}

/// Checks the header's counts and copies the box; returns `N atoms`.
fn header_done<D: Dim>(
    r: &Reader<'_>,
    h: &Header,
    scene: &mut DataScene<D>,
) -> Result<usize, OutputError> {
    let (_, natoms) = h
        .atoms
        .ok_or_else(|| r.err(0, "no `N atoms` header line"))?;
    let (tline, ntypes) = h
        .types
        .ok_or_else(|| r.err(0, "no `N atom types` header line"))?;
    let natoms = u32::try_from(natoms)
        .map_err(|_| r.err(0, format!("{natoms} atoms: more than 2^32 - 1")))?;
    scene.atom_types = u32::try_from(ntypes)
        .ok()
        .filter(|&t| t >= 1 || natoms == 0)
        .ok_or_else(|| {
            r.err(
                tline,
                format!("{ntypes} atom types: expected 1 to 2^32 - 1"),
            )
        })?;
    for (k, b) in h.bounds.iter().enumerate() {
        if let Some((lo, hi)) = *b {
            scene.lo[k] = lo;
            scene.hi[k] = hi;
        }
    }
    Ok(natoms as usize)
}

/// `Atoms # style`: refuses a style other than sphere.
fn atom_style(r: &Reader<'_>, n: usize, raw: &str) -> Result<(), OutputError> {
    match raw.split_once('#').map(|(_, c)| c.trim()) {
        None | Some("" | "sphere") => Ok(()),
        Some(style) => Err(r.err(
            n,
            format!("atom style `{style}`: expected `sphere` (id type diameter density x y z)"),
        )),
    }
}

fn section_count(
    r: &Reader<'_>,
    n: usize,
    name: &str,
    rows: usize,
    natoms: usize,
) -> Result<(), OutputError> {
    if rows == natoms {
        Ok(())
    } else {
        Err(r.err(
            n,
            format!("{name}: the header declares {natoms} atoms, {rows} rows follow"),
        ))
    }
}

fn atom_id(r: &Reader<'_>, n: usize, tok: &str) -> Result<u32, OutputError> {
    tok.parse::<u32>()
        .ok()
        .filter(|&id| id >= 1)
        .ok_or_else(|| {
            r.err(
                n,
                format!("`atom-ID` = {tok:?}: expected a whole number in [1, 2^32)"),
            )
        })
}

/// One `Atoms` row: `id type diameter density x y z [ix iy iz]`.
fn atom_row<D: Dim>(
    r: &Reader<'_>,
    (n, line): Line<'_>,
    scene: &DataScene<D>,
) -> Result<DataAtom<D>, OutputError> {
    let t: Vec<&str> = line.split_whitespace().collect();
    if t.len() != 7 && t.len() != 10 {
        return Err(r.err(
            n,
            format!(
                "{} values: expected 7 (atom-ID atom-type diameter density x y z) or 10 \
                 (with image flags ix iy iz)",
                t.len()
            ),
        ));
    }
    let id = atom_id(r, n, t[0])?;
    let kind = t[1]
        .parse::<u32>()
        .ok()
        .filter(|k| (1..=scene.atom_types).contains(k))
        .ok_or_else(|| {
            r.err(
                n,
                format!(
                    "`atom-type` = {:?}: expected a whole number in 1..={}",
                    t[1], scene.atom_types
                ),
            )
        })?;
    let diameter = r.float((n, line), "diameter", t[2])?;
    if diameter <= 0.0 {
        return Err(r.err(
            n,
            format!("`diameter` = {diameter}: expected > 0 (grist has no point particles)"),
        ));
    }
    let density = r.float((n, line), "density", t[3])?;
    if density <= 0.0 {
        return Err(r.err(n, format!("`density` = {density}: expected > 0")));
    }
    let radius = 0.5 * diameter;
    let mass = lammps_mass(density, radius);
    if !(mass.is_finite() && mass > 0.0) {
        return Err(r.err(
            n,
            format!("mass density * 4/3 pi r^3 = {mass}: expected finite and > 0"),
        ));
    }
    let mut x = [0.0; 3];
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        x[k] = r.float((n, line), name, t[4 + k])?;
        if !(scene.lo[k] <= x[k] && x[k] <= scene.hi[k]) {
            return Err(r.err(
                n,
                format!(
                    "`{name}` = {}: outside the box [{}, {}]",
                    x[k], scene.lo[k], scene.hi[k]
                ),
            ));
        }
    }
    if D::N == 2 && x[2] != 0.0 {
        return Err(r.err(n, format!("`z` = {}: a 2D scene needs z = 0", x[2])));
    }
    let mut image = [0; 3];
    if t.len() == 10 {
        for (k, name) in ["ix", "iy", "iz"].iter().enumerate() {
            image[k] = t[7 + k].parse().map_err(|_| {
                r.err(
                    n,
                    format!("image flag `{name}` = {:?} is not an integer", t[7 + k]),
                )
            })?;
        }
    }
    Ok(DataAtom {
        id,
        kind,
        radius,
        density,
        position: D::Vector::from_components(&x[..D::N]),
        velocity: D::Vector::ZERO,
        spin: D::Angular::ZERO,
        image,
    })
}

/// One `Velocities` row: `id vx vy vz omegax omegay omegaz`.
fn velocity_row<D: Dim>(
    r: &Reader<'_>,
    (n, line): Line<'_>,
    index: &HashMap<u32, (usize, usize)>,
    done: &mut HashMap<u32, usize>,
    atoms: &mut [DataAtom<D>],
) -> Result<(), OutputError> {
    let t: Vec<&str> = line.split_whitespace().collect();
    if t.len() != 7 {
        return Err(r.err(
            n,
            format!(
                "{} values: expected 7 (atom-ID vx vy vz omegax omegay omegaz)",
                t.len()
            ),
        ));
    }
    let id = atom_id(r, n, t[0])?;
    let &(_, k) = index
        .get(&id)
        .ok_or_else(|| r.err(n, format!("velocity of atom {id}, which is not in Atoms")))?;
    if let Some(first) = done.insert(id, n) {
        return Err(r.err(
            n,
            format!("second velocity of atom {id} (first on line {first})"),
        ));
    }
    let names = ["vx", "vy", "vz", "omegax", "omegay", "omegaz"];
    let mut v = [0.0; 6];
    for (j, name) in names.iter().enumerate() {
        v[j] = r.float((n, line), name, t[1 + j])?;
    }
    if D::N == 2 {
        for j in [2, 3, 4] {
            if v[j] != 0.0 {
                return Err(r.err(n, format!("`{}` = {}: a 2D scene needs 0", names[j], v[j])));
            }
        }
    }
    let a = &mut atoms[k];
    a.velocity = D::Vector::from_components(&v[..D::N]);
    a.spin = if D::N == 2 {
        D::Angular::from_components(&v[5..])
    } else {
        D::Angular::from_components(&v[3..])
    };
    Ok(())
}
