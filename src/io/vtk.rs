//! VTK legacy (ASCII) files for ParaView and VisIt.
//!
//! - Particles: `POLYDATA` with one vertex per particle (coordinates; 2D frames get
//!   `z = 0`) and point data `radius`, `pressure` (`P_i`, Eq. 21), `max_normal_force`,
//!   `chain_id` (-1 outside chains), `driven` (0/1), `id` (stable particle id), `mass`,
//!   and the vectors `velocity`. In ParaView, apply a *Glyph* filter (sphere, scale by `radius`,
//!   scale factor 2) to see the grains.
//! - Contacts: `POLYDATA` whose points are the particle centres and whose lines are the
//!   particle-particle contacts, with cell data `normal_force` and `tangential_force`.
//!   Wall contacts have no partner point and are left out.
//! - [`read_frame`] reads a particle file (and optionally its contact file) written here
//!   back into a [`Frame`], so a stored run can be analysed again.
//! - [`VtkSeries`] writes numbered files at a chosen simulated-time interval plus a
//!   `<prefix>.vtk.series` index (ParaView's JSON file-series format, which carries the
//!   simulated time of each file).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::analysis::{ForceChains, Pressures};
use crate::dim::{Dim, VectorOps};
use crate::frame::{Frame, Partner};
use crate::io::csv::push_number;
use crate::io::OutputError;
use crate::particles::{Flags, ParticleId};

fn push_vec<V: VectorOps>(s: &mut String, v: V) {
    for k in 0..3 {
        if k > 0 {
            s.push(' ');
        }
        push_number(
            s,
            if k < V::COMPONENTS {
                v.component(k)
            } else {
                0.0
            },
        );
    }
    s.push('\n');
}

fn scalars(s: &mut String, name: &str, kind: &str, values: impl Iterator<Item = String>) {
    let _ = writeln!(s, "SCALARS {name} {kind} 1\nLOOKUP_TABLE default");
    for v in values {
        s.push_str(&v);
        s.push('\n');
    }
}

fn num(v: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, v);
    s
}

fn write_text(path: &Path, text: &str) -> Result<(), OutputError> {
    let mut f = crate::io::create_file(path)?;
    f.write_all(text.as_bytes())
        .map_err(|e| OutputError::io(path, e))
}

fn header(s: &mut String, what: &str, time: f64) {
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\ngrist {what} t = {time}\nASCII\nDATASET POLYDATA"
    );
}

fn check_lengths<D: Dim>(frame: &Frame<D>) -> Result<usize, OutputError> {
    let n = frame.positions.len();
    if frame.radii.len() != n {
        return Err(OutputError::invalid(
            "frame",
            format!("{} positions but {} radii", n, frame.radii.len()),
        ));
    }
    Ok(n)
}

/// The particle file of `frame` as VTK legacy text. `pressures` and `chains` add their
/// arrays (zeros and -1 when absent). Missing velocities, flags or ids in a hand-made
/// frame are written as zeros.
///
/// # Errors
/// [`OutputError::Invalid`] when the frame's columns or the pressures have the wrong
/// lengths.
pub fn particles_to_string<D: Dim>(
    frame: &Frame<D>,
    pressures: Option<&Pressures>,
    chains: Option<&ForceChains>,
) -> Result<String, OutputError> {
    let n = check_lengths(frame)?;
    if let Some(p) = pressures {
        if p.len() != n {
            return Err(OutputError::invalid(
                "pressures",
                format!("{} values for {} particles", p.len(), n),
            ));
        }
    }
    let mut s = String::with_capacity(120 * n + 512);
    header(&mut s, "particles", frame.time);
    let _ = writeln!(s, "POINTS {n} double");
    for p in &frame.positions {
        push_vec(&mut s, *p);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "POINT_DATA {n}");
    scalars(
        &mut s,
        "radius",
        "double",
        frame.radii.iter().map(|r| num(*r)),
    );
    let pr = |k: usize| -> Box<dyn Iterator<Item = String> + '_> {
        match pressures {
            Some(p) => {
                let col = if k == 0 {
                    &p.pressure
                } else {
                    &p.max_normal_force
                };
                Box::new(col.iter().map(|v| num(*v)))
            }
            None => Box::new((0..n).map(|_| "0".to_string())),
        }
    };
    scalars(&mut s, "pressure", "double", pr(0));
    scalars(&mut s, "max_normal_force", "double", pr(1));
    scalars(
        &mut s,
        "chain_id",
        "int",
        (0..n).map(
            |i| match chains.and_then(|c| c.chain_of.get(i).copied().flatten()) {
                Some(c) => c.to_string(),
                None => "-1".to_string(),
            },
        ),
    );
    scalars(
        &mut s,
        "driven",
        "int",
        (0..n).map(|i| u8::from(frame.flags.get(i).is_some_and(|f| f.is_driven())).to_string()),
    );
    scalars(
        &mut s,
        "id",
        "int",
        (0..n).map(|i| frame.ids.get(i).map_or(i as u32, |id| id.0).to_string()),
    );
    scalars(
        &mut s,
        "mass",
        "double",
        (0..n).map(|i| num(frame.masses.get(i).copied().unwrap_or(0.0))),
    );
    let _ = writeln!(s, "VECTORS velocity double");
    for i in 0..n {
        push_vec(
            &mut s,
            frame.velocities.get(i).copied().unwrap_or(D::Vector::ZERO),
        );
    }
    Ok(s)
}

/// Writes the particle file of `frame` (see [`particles_to_string`]).
///
/// # Errors
/// As [`particles_to_string`]; [`OutputError::Io`] on writing.
pub fn write_particles<D: Dim>(
    path: impl AsRef<Path>,
    frame: &Frame<D>,
    pressures: Option<&Pressures>,
    chains: Option<&ForceChains>,
) -> Result<(), OutputError> {
    write_text(
        path.as_ref(),
        &particles_to_string(frame, pressures, chains)?,
    )
}

/// The contact file of `frame` as VTK legacy text: particle-particle contacts as lines.
///
/// # Errors
/// [`OutputError::Invalid`] for inconsistent frame columns or a contact naming a missing
/// particle.
pub fn contacts_to_string<D: Dim>(frame: &Frame<D>) -> Result<String, OutputError> {
    let n = check_lengths(frame)?;
    let mut pairs = Vec::new();
    for c in &frame.contacts {
        if let Partner::Particle(j) = c.b {
            if c.a >= n || j >= n {
                return Err(OutputError::invalid(
                    "frame contact",
                    format!("contact {}-{} with only {n} particles", c.a, j),
                ));
            }
            pairs.push((c.a, j, c));
        }
    }
    let m = pairs.len();
    let mut s = String::with_capacity(60 * (n + 2 * m) + 512);
    header(&mut s, "contacts", frame.time);
    let _ = writeln!(s, "POINTS {n} double");
    for p in &frame.positions {
        push_vec(&mut s, *p);
    }
    let _ = writeln!(s, "LINES {m} {}", 3 * m);
    for (a, b, _) in &pairs {
        let _ = writeln!(s, "2 {a} {b}");
    }
    let _ = writeln!(s, "CELL_DATA {m}");
    scalars(
        &mut s,
        "normal_force",
        "double",
        pairs.iter().map(|(_, _, c)| num(c.normal_force)),
    );
    let _ = writeln!(s, "VECTORS tangential_force double");
    for (_, _, c) in &pairs {
        push_vec(&mut s, c.tangential_force);
    }
    Ok(s)
}

/// Writes the contact file of `frame` (see [`contacts_to_string`]).
///
/// # Errors
/// As [`contacts_to_string`]; [`OutputError::Io`] on writing.
pub fn write_contacts<D: Dim>(path: impl AsRef<Path>, frame: &Frame<D>) -> Result<(), OutputError> {
    write_text(path.as_ref(), &contacts_to_string(frame)?)
}

/// Numbered VTK files at a fixed simulated-time interval, with a ParaView
/// `.vtk.series` index.
///
/// ```no_run
/// use grist::io::vtk::VtkSeries;
/// # let frames: Vec<grist::Frame<grist::D2>> = Vec::new();
/// let mut vtk = VtkSeries::new("out/vtk", "mill", 0.01)?.with_contacts(true);
/// for f in &frames {
///     vtk.maybe_write(f, None, None)?; // writes when f.time has reached the next slot
/// }
/// vtk.finish()?;
/// # Ok::<(), grist::io::OutputError>(())
/// ```
#[derive(Clone, Debug)]
pub struct VtkSeries {
    dir: PathBuf,
    prefix: String,
    interval: f64,
    next: f64,
    contacts: bool,
    written: Vec<(PathBuf, f64)>,
}

impl VtkSeries {
    /// Files `dir/<prefix>_NNNNN.vtk` every `interval` of simulated time (0 writes every
    /// frame handed to [`Self::maybe_write`]).
    ///
    /// # Errors
    /// [`OutputError::Invalid`] for a negative or non-finite interval or an empty prefix.
    pub fn new(dir: impl AsRef<Path>, prefix: &str, interval: f64) -> Result<Self, OutputError> {
        if !(interval.is_finite() && interval >= 0.0) {
            return Err(OutputError::invalid(
                "vtk interval",
                format!("{interval}: expected a finite time >= 0"),
            ));
        }
        if prefix.is_empty() || prefix.contains(['/', '\\']) {
            return Err(OutputError::invalid(
                "vtk prefix",
                format!("{prefix:?}: expected a non-empty file name without separators"),
            ));
        }
        Ok(Self {
            dir: dir.as_ref().to_path_buf(),
            prefix: prefix.to_string(),
            interval,
            next: f64::NEG_INFINITY,
            contacts: false,
            written: Vec::new(),
        })
    }

    /// Also writes `<prefix>_contacts_NNNNN.vtk` next to each particle file.
    #[must_use]
    pub fn with_contacts(mut self, on: bool) -> Self {
        self.contacts = on;
        self
    }

    /// Writes the next numbered file now; returns its path.
    ///
    /// # Errors
    /// As [`write_particles`] and [`write_contacts`].
    pub fn write<D: Dim>(
        &mut self,
        frame: &Frame<D>,
        pressures: Option<&Pressures>,
        chains: Option<&ForceChains>,
    ) -> Result<PathBuf, OutputError> {
        let k = self.written.len();
        let path = self.dir.join(format!("{}_{k:05}.vtk", self.prefix));
        write_particles(&path, frame, pressures, chains)?;
        if self.contacts {
            let cpath = self
                .dir
                .join(format!("{}_contacts_{k:05}.vtk", self.prefix));
            write_contacts(&cpath, frame)?;
        }
        self.written.push((path.clone(), frame.time));
        self.next = frame.time + self.interval;
        Ok(path)
    }

    /// Writes a file if `frame.time` has reached the next slot (the first call always
    /// writes); returns the path written, if any.
    ///
    /// # Errors
    /// As [`Self::write`].
    pub fn maybe_write<D: Dim>(
        &mut self,
        frame: &Frame<D>,
        pressures: Option<&Pressures>,
        chains: Option<&ForceChains>,
    ) -> Result<Option<PathBuf>, OutputError> {
        // A relative slack of 1e-9 absorbs round-off in accumulated step times.
        if frame.time + 1e-9 * self.interval >= self.next {
            self.write(frame, pressures, chains).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Files written so far with their simulated times.
    #[must_use]
    pub fn written(&self) -> &[(PathBuf, f64)] {
        &self.written
    }

    /// Writes `dir/<prefix>.vtk.series` listing the particle files with their times;
    /// returns its path. Open this file in ParaView to get the time axis.
    ///
    /// # Errors
    /// [`OutputError::Io`] on writing.
    pub fn finish(&self) -> Result<PathBuf, OutputError> {
        let mut s = String::from("{\n  \"file-series-version\" : \"1.0\",\n  \"files\" : [\n");
        for (k, (p, t)) in self.written.iter().enumerate() {
            let name = p
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            let _ = write!(s, "    {{ \"name\" : \"{name}\", \"time\" : {} }}", num(*t));
            s.push_str(if k + 1 < self.written.len() {
                ",\n"
            } else {
                "\n"
            });
        }
        s.push_str("  ]\n}\n");
        let path = self.dir.join(format!("{}.vtk.series", self.prefix));
        write_text(&path, &s)?;
        Ok(path)
    }
}

/// Data arrays of a parsed VTK legacy file, by name, and its points and cells.
struct Parsed {
    time: f64,
    points: Vec<[f64; 3]>,
    cells: Vec<Vec<usize>>,
    arrays: Vec<(String, Vec<f64>)>,
}

fn parse_legacy(text: &str, path: &Path) -> Result<Parsed, OutputError> {
    let err = |line: usize, reason: String| OutputError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l));
    let mut next = |what: &str| {
        lines
            .next()
            .ok_or_else(|| err(0, format!("file ends before {what}")))
    };
    let (_, magic) = next("the header")?;
    if !magic.starts_with("# vtk DataFile") {
        return Err(err(1, "not a VTK legacy file".into()));
    }
    let (tn, title) = next("the title")?;
    // The writers put `t = <time>` in the title; a title without it (another tool's file)
    // reads as t = 0, one with an unreadable or non-finite time is an error.
    let time = match title.split("t = ").nth(1) {
        None => 0.0,
        Some(t) => t
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|t| t.is_finite())
            .ok_or_else(|| {
                err(
                    tn,
                    format!("time `t = {}` is not a finite number", t.trim()),
                )
            })?,
    };
    let (n, ascii) = next("ASCII")?;
    if ascii.trim() != "ASCII" {
        return Err(err(n, format!("expected ASCII, found {ascii:?}")));
    }
    let (n, ds) = next("DATASET")?;
    if ds.trim() != "DATASET POLYDATA" {
        return Err(err(n, format!("expected DATASET POLYDATA, found {ds:?}")));
    }
    let mut out = Parsed {
        time,
        points: Vec::new(),
        cells: Vec::new(),
        arrays: Vec::new(),
    };
    let mut count = 0usize;
    let nums = |n: usize, l: &str| -> Result<Vec<f64>, OutputError> {
        l.split_whitespace()
            .map(|x| {
                x.parse::<f64>()
                    .map_err(|_| err(n, format!("{x:?} is not a number")))
            })
            .collect()
    };
    while let Some((n, l)) = lines.next() {
        let w: Vec<&str> = l.split_whitespace().collect();
        let Some(&key) = w.first() else { continue };
        let int = |k: usize| -> Result<usize, OutputError> {
            w.get(k)
                .and_then(|x| x.parse().ok())
                .ok_or_else(|| err(n, format!("bad {key} line {l:?}")))
        };
        match key {
            "POINTS" => {
                for _ in 0..int(1)? {
                    let (m, row) = lines
                        .next()
                        .ok_or_else(|| err(n, "missing points".into()))?;
                    let c = nums(m, row)?;
                    if c.len() != 3 {
                        return Err(err(m, "a point needs 3 coordinates".into()));
                    }
                    out.points.push([c[0], c[1], c[2]]);
                }
            }
            "VERTICES" | "LINES" => {
                for _ in 0..int(1)? {
                    let (m, row) = lines.next().ok_or_else(|| err(n, "missing cells".into()))?;
                    let c = nums(m, row)?;
                    let cell = c
                        .iter()
                        .skip(1)
                        .map(|v| super::whole_u32(*v).map(|u| u as usize))
                        .collect::<Option<Vec<usize>>>()
                        .ok_or_else(|| err(m, "cell indices must be whole numbers >= 0".into()))?;
                    out.cells.push(cell);
                }
            }
            "POINT_DATA" | "CELL_DATA" => count = int(1)?,
            "SCALARS" | "VECTORS" => {
                if key == "SCALARS" {
                    lines.next(); // LOOKUP_TABLE default
                }
                // No capacity from the file's count: a corrupt count must give the parse
                // error below, not an allocation failure.
                let mut vals = Vec::new();
                for _ in 0..count {
                    let (m, row) = lines
                        .next()
                        .ok_or_else(|| err(n, "missing values".into()))?;
                    vals.extend(nums(m, row)?);
                }
                out.arrays
                    .push((w.get(1).copied().unwrap_or("").to_string(), vals));
            }
            _ => return Err(err(n, format!("unexpected keyword {key:?}"))),
        }
    }
    Ok(out)
}

/// Refuses a frame read from a file with a non-finite or non-positive radius, a non-finite
/// position, velocity or mass, a negative mass, or an id listed twice (named by field and
/// point index; the values of a VTK array are not tied to one line).
fn check_frame<D: Dim>(f: &Frame<D>, path: &Path) -> Result<(), OutputError> {
    let bad = |reason: String| OutputError::Parse {
        path: path.to_path_buf(),
        line: 0,
        reason,
    };
    for i in 0..f.positions.len() {
        let r = f.radii[i];
        if !(r.is_finite() && r > 0.0) {
            return Err(bad(format!(
                "point {i}: `radius` = {r}: expected a finite value > 0"
            )));
        }
        if !f.positions[i].is_finite() {
            return Err(bad(format!(
                "point {i}: position is not finite: expected finite coordinates"
            )));
        }
        if !f.velocities[i].is_finite() {
            return Err(bad(format!(
                "point {i}: `velocity` is not finite: expected finite components"
            )));
        }
        let m = f.masses[i];
        if !(m.is_finite() && m >= 0.0) {
            return Err(bad(format!(
                "point {i}: `mass` = {m}: expected a finite value >= 0"
            )));
        }
    }
    let mut ids: Vec<(u32, usize)> = f.ids.iter().enumerate().map(|(i, id)| (id.0, i)).collect();
    ids.sort_unstable();
    if let Some(w) = ids.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(bad(format!(
            "duplicate `id` {} (points {} and {})",
            w[0].0, w[0].1, w[1].1
        )));
    }
    Ok(())
}

/// Reads a particle file written by [`write_particles`] (and optionally the matching
/// contact file of [`write_contacts`]) back into a frame: time, positions, radii,
/// masses, ids, driven flags, velocities and, from the contact file, the particle-particle
/// contacts with their normal and tangential forces (normal and overlap recomputed from
/// the positions). Spins are not stored and come back as zero.
///
/// The time comes from the title's `t = <time>` (written by [`write_particles`]); a title
/// without it reads as t = 0.
///
/// # Errors
/// [`OutputError::Io`] / [`OutputError::Parse`] for unreadable or malformed files, a
/// missing `radius` array, a title time that is not a finite number, a radius that is not
/// finite and > 0, a position, velocity, mass or contact force that is not finite, a
/// negative mass, an id listed twice, or a contact file whose points do not match.
pub fn read_frame<D: Dim>(
    particles: impl AsRef<Path>,
    contacts: Option<&Path>,
) -> Result<Frame<D>, OutputError> {
    let path = particles.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    let contact_text = match contacts {
        Some(cpath) => Some(std::fs::read_to_string(cpath).map_err(|e| OutputError::io(cpath, e))?),
        None => None,
    };
    parse_frame(
        &text,
        path,
        contacts.zip(contact_text.as_deref()).map(|(p, t)| (t, p)),
    )
}

/// As [`read_frame`], from text already in memory: the particle file's text (`path` only
/// names it in errors) and optionally the contact file's text and name.
///
/// # Errors
/// As [`read_frame`].
pub fn parse_frame<D: Dim>(
    text: &str,
    path: &Path,
    contacts: Option<(&str, &Path)>,
) -> Result<Frame<D>, OutputError> {
    let p = parse_legacy(text, path)?;
    let n = p.points.len();
    let get = |name: &str| {
        p.arrays
            .iter()
            .find(|(a, v)| a == name && v.len() >= n)
            .map(|(_, v)| v.as_slice())
    };
    let radii = get("radius").ok_or_else(|| OutputError::Parse {
        path: path.to_path_buf(),
        line: 0,
        reason: "no `radius` array with one value per point".into(),
    })?;
    let vec_of = |c: &[f64]| D::Vector::from_components(&c[..3]);
    let mut f = Frame::<D> {
        time: p.time,
        positions: p.points.iter().map(|c| vec_of(c)).collect(),
        radii: radii[..n].to_vec(),
        spins: vec![D::Angular::ZERO; n],
        ..Frame::default()
    };
    f.masses = get("mass").map_or(vec![0.0; n], |m| m[..n].to_vec());
    f.ids = match get("id") {
        None => (0..n as u32).map(ParticleId).collect(),
        Some(v) => v[..n]
            .iter()
            .map(|x| super::whole_u32(*x).map(ParticleId))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| OutputError::Parse {
                path: path.to_path_buf(),
                line: 0,
                reason: "`id` values must be whole numbers in [0, 2^32)".into(),
            })?,
    };
    f.flags = get("driven").map_or(vec![Flags::default(); n], |v| {
        v[..n]
            .iter()
            .map(|d| {
                if *d != 0.0 {
                    Flags(Flags::DRIVEN)
                } else {
                    Flags::default()
                }
            })
            .collect()
    });
    f.velocities = match p
        .arrays
        .iter()
        .find(|(a, v)| a == "velocity" && v.len() >= 3 * n)
    {
        Some((_, v)) => v.chunks(3).take(n).map(vec_of).collect(),
        None => vec![D::Vector::ZERO; n],
    };
    check_frame(&f, path)?;
    if let Some((text, cpath)) = contacts {
        let c = parse_legacy(text, cpath)?;
        let bad = |reason: String| OutputError::Parse {
            path: cpath.to_path_buf(),
            line: 0,
            reason,
        };
        if c.points.len() != n {
            return Err(bad(format!(
                "{} points, but the particle file has {n}",
                c.points.len()
            )));
        }
        let m = c.cells.len();
        let fnorm = c
            .arrays
            .iter()
            .find(|(a, v)| a == "normal_force" && v.len() >= m)
            .map(|(_, v)| v.as_slice())
            .ok_or_else(|| bad("no `normal_force` array".into()))?;
        let ft = c
            .arrays
            .iter()
            .find(|(a, v)| a == "tangential_force" && v.len() >= 3 * m)
            .map(|(_, v)| v.as_slice());
        for (k, cell) in c.cells.iter().enumerate() {
            let (a, b) = match cell.as_slice() {
                [a, b] if *a < n && *b < n => (*a, *b),
                _ => return Err(bad(format!("line {k} is not a pair of particles"))),
            };
            let d = f.positions[a] - f.positions[b];
            let dist = d.length();
            f.contacts.push(crate::frame::FrameContact {
                a,
                b: Partner::Particle(b),
                normal: if dist > 0.0 {
                    d / dist
                } else {
                    D::fallback_normal()
                },
                overlap: f.radii[a] + f.radii[b] - dist,
                normal_force: fnorm[k],
                tangential_force: ft.map_or(D::Vector::ZERO, |t| vec_of(&t[3 * k..3 * k + 3])),
            });
            let c = f
                .contacts
                .last()
                .map_or(0.0, |c| c.normal_force + c.tangential_force.component_sum());
            if !c.is_finite() {
                return Err(bad(format!("contact {k}: force is not finite")));
            }
        }
    }
    Ok(f)
}
