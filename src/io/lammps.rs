//! LAMMPS files: text dumps read into frames, so that the observables run on another
//! code's output, and data files (`read_data` / `write_data`, atom style `sphere`) read
//! and written, so that a scene goes from LAMMPS to grist and back.
//!
//! - Atoms: a `dump custom` file, e.g.
//!   `dump 1 all custom 1000 atoms.dump id type x y z vx vy vz radius mass`. Columns are
//!   found by name in the `ITEM: ATOMS` line; `id`, `x`, `y` and `radius` are required
//!   (`z` too for 3D frames), `type`, `vx`, `vy`, `vz`, `mass` are optional (zeros when
//!   absent). Particles of the types listed as driven get the driven flag (walls).
//! - Contacts: a `dump local` file of per-contact entries carrying the two atom ids and
//!   the normal force, e.g. from `compute ids all property/local patom1 patom2` and
//!   `compute f all pair/local force` dumped as
//!   `dump 2 all local 1000 pairs.dump c_ids[1] c_ids[2] c_f`; the column names are given
//!   in [`LocalColumns`]. Check what your pair style reports as `force` (for granular
//!   styles, LAMMPS' `single()` decides; LIGGGHTS' `pair/gran/local` gives vectors).
//! - Scenes: [`read_data`] / [`parse_data`] read a data file into a [`DataScene`] (ids,
//!   types, radii, densities, positions, velocities, spins, box), [`DataScene::add_to`]
//!   puts it into a [`crate::SimulationBuilder`]; [`DataScene::from_simulation`] and
//!   [`write_data`] go the other way. LAMMPS's `density` column is always mass over the
//!   *sphere* volume `4/3 pi r^3`, in 2D too; [`DataAtom::grist_density`] converts it to
//!   the density of a grist disk of thickness `L` (`m / (pi r^2 L)`).
//!
//! Snapshots of dumps are matched by `ITEM: TIMESTEP`; the frame time is `timestep * dt`.
//!
//! ```
//! use grist::io::lammps::{data_to_string, parse_data, DataScene};
//! use grist::prelude::*;
//! use glam::DVec2;
//! use std::path::Path;
//!
//! // A 2D LAMMPS data file: one disk of diameter 0.2 cm set with `density/disc 2.5`
//! // (mass 2.5 pi r^2), so its density column is 2.5 pi r^2 / (4/3 pi r^3) = 18.75.
//! let text = "LAMMPS data file\n\n1 atoms\n1 atom types\n\n-1 1 xlo xhi\n-1 1 ylo yhi\n\
//!             -0.05 0.05 zlo zhi\n\nAtoms # sphere\n\n1 1 0.2 18.75 0.5 0 0 0 0 0\n\n\
//!             Velocities\n\n1 1.5 0 0 0 0 12.5\n";
//! let scene = parse_data::<D2>(text, Path::new("disk.data"))?;
//! assert_eq!(scene.atoms[0].grist_density(1.0), 2.5); // grist disks of thickness 1
//! let builder = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new());
//! let (builder, _indices) = scene.add_to(builder, 1.0)?;
//! let sim = builder.build()?;
//! assert_eq!(sim.particles().pos[0], DVec2::new(0.5, 0.0));
//! assert_eq!(sim.particles().spin[0], 12.5);
//! // And back: the file LAMMPS reads has the same disk.
//! let back = parse_data::<D2>(&data_to_string(&DataScene::from_simulation(&sim))?, Path::new("b"))?;
//! assert_eq!(back.atoms[0].position, scene.atoms[0].position);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod data;
mod data_read;
mod data_write;

pub use data::{DataAtom, DataScene, WithScene};
pub use data_read::{parse_data, read_data};
pub use data_write::{data_to_string, write_data};

use std::collections::HashMap;
use std::path::Path;

use crate::dim::{Dim, VectorOps};
use crate::frame::{Frame, FrameContact, Partner};
use crate::io::OutputError;
use crate::particles::{Flags, ParticleId};

/// Column names of the per-contact entries of a LAMMPS `dump local` file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocalColumns {
    /// Column of the first atom id (e.g. `c_ids[1]`).
    pub id1: String,
    /// Column of the second atom id (e.g. `c_ids[2]`).
    pub id2: String,
    /// Column of the normal force, positive when repulsive (e.g. `c_f`).
    pub normal_force: String,
}

struct Snapshot<'a> {
    timestep: i64,
    columns: Vec<&'a str>,
    rows: Vec<(usize, &'a str)>,
    /// Line and value of `ITEM: NUMBER OF ATOMS` / `NUMBER OF ENTRIES`, when given.
    declared: Option<(usize, usize)>,
}

/// Splits a dump into snapshots: timestep, the column names after `ITEM: ATOMS` or
/// `ITEM: ENTRIES`, and the data lines (with their 1-based line numbers). A file without
/// any snapshot, and a snapshot whose `NUMBER OF ATOMS` / `NUMBER OF ENTRIES` differs from
/// its rows, are parse errors.
fn snapshots<'a>(text: &'a str, path: &Path) -> Result<Vec<Snapshot<'a>>, OutputError> {
    let out = split_snapshots(text, path)?;
    let err = |line: usize, reason: String| OutputError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    if out.is_empty() {
        return Err(err(
            0,
            "no snapshot (no `ITEM: TIMESTEP` line): empty or not a LAMMPS dump".into(),
        ));
    }
    for snap in &out {
        if let Some((line, n)) = snap.declared {
            if n != snap.rows.len() {
                return Err(err(
                    line,
                    format!(
                        "timestep {}: NUMBER OF ATOMS / ENTRIES says {n}, but {} rows follow",
                        snap.timestep,
                        snap.rows.len()
                    ),
                ));
            }
        }
    }
    Ok(out)
}

fn split_snapshots<'a>(text: &'a str, path: &Path) -> Result<Vec<Snapshot<'a>>, OutputError> {
    let err = |line: usize, reason: String| OutputError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut out: Vec<Snapshot<'a>> = Vec::new();
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l)).peekable();
    while let Some((n, line)) = lines.next() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        if line == "ITEM: TIMESTEP" {
            let (m, v) = lines
                .next()
                .ok_or_else(|| err(n, "missing timestep value".into()))?;
            let timestep = v
                .trim()
                .parse()
                .map_err(|_| err(m, format!("timestep {v:?} is not an integer")))?;
            out.push(Snapshot {
                timestep,
                columns: Vec::new(),
                rows: Vec::new(),
                declared: None,
            });
        } else if line == "ITEM: NUMBER OF ATOMS" || line == "ITEM: NUMBER OF ENTRIES" {
            let (m, v) = lines
                .next()
                .ok_or_else(|| err(n, format!("missing value of {line}")))?;
            let count = v
                .trim()
                .parse()
                .map_err(|_| err(m, format!("{line} value {v:?} is not a count")))?;
            let snap = out
                .last_mut()
                .ok_or_else(|| err(n, "data before the first ITEM: TIMESTEP".into()))?;
            snap.declared = Some((m, count));
        } else if let Some(rest) = line
            .strip_prefix("ITEM: ATOMS")
            .or_else(|| line.strip_prefix("ITEM: ENTRIES"))
        {
            let snap = out
                .last_mut()
                .ok_or_else(|| err(n, "data before the first ITEM: TIMESTEP".into()))?;
            snap.columns = rest.split_whitespace().collect();
            while let Some((m, l)) = lines.peek().copied() {
                if l.trim_start().starts_with("ITEM:") {
                    break;
                }
                lines.next();
                if !l.trim().is_empty() {
                    snap.rows.push((m, l));
                }
            }
        } else if line.starts_with("ITEM:") {
            // BOX BOUNDS and other items: the values follow; skip them.
            while let Some((_, l)) = lines.peek() {
                if l.trim_start().starts_with("ITEM:") {
                    break;
                }
                lines.next();
            }
        } else {
            return Err(err(n, format!("unexpected line {line:?}")));
        }
    }
    Ok(out)
}

/// A frame time needs a finite, positive `dt`.
fn check_dt(dt: f64) -> Result<(), OutputError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(OutputError::invalid(
            "dump dt",
            format!("dt = {dt}: expected a finite value > 0"),
        ))
    }
}

fn column(snap: &Snapshot<'_>, name: &str) -> Option<usize> {
    snap.columns.iter().position(|c| *c == name)
}

/// The index of the column `name` of a snapshot, or the parse error naming it and the
/// `ITEM: <section>` line's columns.
fn required_column(
    snap: &Snapshot<'_>,
    path: &Path,
    section: &str,
    name: &str,
) -> Result<usize, OutputError> {
    column(snap, name).ok_or_else(|| OutputError::Parse {
        path: path.to_path_buf(),
        line: 0,
        reason: format!(
            "timestep {}: no `{name}` column in ITEM: {section} {}",
            snap.timestep,
            snap.columns.join(" ")
        ),
    })
}

fn read_text(path: &Path) -> Result<String, OutputError> {
    std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))
}

/// Reads every snapshot of a LAMMPS `dump custom` atom file as a frame (without
/// contacts). `dt` converts timesteps to time; atoms whose `type` is in `driven_types`
/// are flagged driven.
///
/// # Errors
/// [`OutputError::Io`] when the file cannot be read; [`OutputError::Parse`] naming the line
/// and the column for: a missing required column, a row of the wrong length, a value that
/// is not a number, a radius that is not finite and > 0, a position, velocity or mass that
/// is not finite (a negative mass), a `type` that is not a whole number, an id listed twice
/// in one snapshot, a `NUMBER OF ATOMS` that differs from the rows, or a file without any
/// snapshot. [`OutputError::Invalid`] for a `dt` that is not finite and > 0.
pub fn read_atoms<D: Dim>(
    path: impl AsRef<Path>,
    dt: f64,
    driven_types: &[i64],
) -> Result<Vec<Frame<D>>, OutputError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_atoms(&text, path, dt, driven_types)
}

/// As [`read_atoms`], from text already in memory (`path` only names it in errors).
///
/// # Errors
/// As [`read_atoms`].
pub fn parse_atoms<D: Dim>(
    text: &str,
    path: &Path,
    dt: f64,
    driven_types: &[i64],
) -> Result<Vec<Frame<D>>, OutputError> {
    check_dt(dt)?;
    let mut frames = Vec::new();
    for snap in snapshots(text, path)? {
        let need = |name: &str| required_column(&snap, path, "ATOMS", name);
        let id = need("id")?;
        let radius = need("radius")?;
        let pos: Vec<usize> = ["x", "y", "z"][..D::N]
            .iter()
            .map(|c| need(c))
            .collect::<Result<_, _>>()?;
        let vel: Vec<Option<usize>> = ["vx", "vy", "vz"][..D::N]
            .iter()
            .map(|c| column(&snap, c))
            .collect();
        let kind = column(&snap, "type");
        let mass = column(&snap, "mass");
        let mut f = Frame::<D> {
            time: snap.timestep as f64 * dt,
            ..Frame::default()
        };
        // First line of each id in this snapshot (duplicates are refused).
        let mut seen: HashMap<u32, usize> = HashMap::new();
        for (line, row) in &snap.rows {
            let vals: Vec<&str> = row.split_whitespace().collect();
            if vals.len() != snap.columns.len() {
                return Err(OutputError::Parse {
                    path: path.to_path_buf(),
                    line: *line,
                    reason: format!("{} values for {} columns", vals.len(), snap.columns.len()),
                });
            }
            let num = |k: usize| -> Result<f64, OutputError> {
                vals[k].parse::<f64>().map_err(|_| OutputError::Parse {
                    path: path.to_path_buf(),
                    line: *line,
                    reason: format!("`{}` = {:?} is not a number", snap.columns[k], vals[k]),
                })
            };
            let bad = |k: usize, v: f64, expected: &str| OutputError::Parse {
                path: path.to_path_buf(),
                line: *line,
                reason: format!("`{}` = {v}: expected {expected}", snap.columns[k]),
            };
            let finite = |k: usize| -> Result<f64, OutputError> {
                let v = num(k)?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(bad(k, v, "a finite number"))
                }
            };
            let p: Vec<f64> = pos.iter().map(|&k| finite(k)).collect::<Result<_, _>>()?;
            let v: Vec<f64> = vel
                .iter()
                .map(|k| k.map_or(Ok(0.0), finite))
                .collect::<Result<_, _>>()?;
            let t = match kind {
                None => 0,
                Some(k) => {
                    let t = num(k)?;
                    if !(t.fract() == 0.0 && t.abs() < 9.0e15) {
                        return Err(bad(k, t, "a whole number (an atom type)"));
                    }
                    t as i64
                }
            };
            let r = num(radius)?;
            if !(r.is_finite() && r > 0.0) {
                return Err(bad(radius, r, "a finite radius > 0"));
            }
            let m = match mass {
                None => 0.0,
                Some(k) => {
                    let m = num(k)?;
                    if !(m.is_finite() && m >= 0.0) {
                        return Err(bad(k, m, "a finite mass >= 0"));
                    }
                    m
                }
            };
            let idv = num(id)?;
            let idu = super::whole_u32(idv).ok_or_else(|| OutputError::Parse {
                path: path.to_path_buf(),
                line: *line,
                reason: format!("`id` = {idv} is not an atom id (an integer in [0, 2^32))"),
            })?;
            if let Some(first) = seen.insert(idu, *line) {
                return Err(OutputError::Parse {
                    path: path.to_path_buf(),
                    line: *line,
                    reason: format!(
                        "duplicate `id` {idu} in timestep {} (first on line {first})",
                        snap.timestep
                    ),
                });
            }
            f.ids.push(ParticleId(idu));
            f.positions.push(D::Vector::from_components(&p));
            f.velocities.push(D::Vector::from_components(&v));
            f.spins.push(D::Angular::ZERO);
            f.radii.push(r);
            f.masses.push(m);
            f.flags.push(if driven_types.contains(&t) {
                Flags(Flags::DRIVEN)
            } else {
                Flags::default()
            });
        }
        frames.push(f);
    }
    Ok(frames)
}

/// Adds the contacts of a LAMMPS `dump local` file to the frames of the same timesteps
/// (matched by `time / dt`): one [`FrameContact`] per entry whose ids are both in the
/// frame, with the normal from the second atom to the first, the overlap
/// `R_1 + R_2 - |r_1 - r_2|` and the dumped normal force (tangential force zero).
/// Returns the number of entries whose ids were not found (for example wall contacts).
///
/// # Errors
/// [`OutputError::Io`] / [`OutputError::Parse`] as for [`read_atoms`]; a missing column.
pub fn read_local_contacts<D: Dim>(
    path: impl AsRef<Path>,
    frames: &mut [Frame<D>],
    dt: f64,
    columns: &LocalColumns,
) -> Result<usize, OutputError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_local_contacts(&text, path, frames, dt, columns)
}

/// As [`read_local_contacts`], from text in memory.
///
/// # Errors
/// As [`read_local_contacts`].
pub fn parse_local_contacts<D: Dim>(
    text: &str,
    path: &Path,
    frames: &mut [Frame<D>],
    dt: f64,
    columns: &LocalColumns,
) -> Result<usize, OutputError> {
    check_dt(dt)?;
    let mut missing = 0;
    for snap in snapshots(text, path)? {
        let need = |name: &str| required_column(&snap, path, "ENTRIES", name);
        let (c1, c2, cf) = (
            need(&columns.id1)?,
            need(&columns.id2)?,
            need(&columns.normal_force)?,
        );
        let t = snap.timestep as f64 * dt;
        let Some(frame) = frames.iter_mut().find(|f| f.time == t) else {
            missing += snap.rows.len();
            continue;
        };
        // Lookup only (never iterated), so the default hasher cannot leak into results.
        let index: HashMap<u32, usize> = frame
            .ids
            .iter()
            .enumerate()
            .map(|(i, id)| (id.0, i))
            .collect();
        for (line, row) in &snap.rows {
            let vals: Vec<&str> = row.split_whitespace().collect();
            let num = |k: usize| -> Result<f64, OutputError> {
                vals.get(k)
                    .and_then(|v| v.parse::<f64>().ok())
                    .ok_or_else(|| OutputError::Parse {
                        path: path.to_path_buf(),
                        line: *line,
                        reason: format!("column `{}` missing or not a number", snap.columns[k]),
                    })
            };
            let id = |k: usize| -> Result<u32, OutputError> {
                let v = num(k)?;
                super::whole_u32(v).ok_or_else(|| OutputError::Parse {
                    path: path.to_path_buf(),
                    line: *line,
                    reason: format!(
                        "column `{}` = {v} is not an atom id (an integer in [0, 2^32))",
                        snap.columns[k]
                    ),
                })
            };
            let (id1, id2, force) = (id(c1)?, id(c2)?, num(cf)?);
            if !force.is_finite() {
                return Err(OutputError::Parse {
                    path: path.to_path_buf(),
                    line: *line,
                    reason: format!("column `{}` = {force} is not finite", snap.columns[cf]),
                });
            }
            let (Some(&a), Some(&b)) = (index.get(&id1), index.get(&id2)) else {
                missing += 1;
                continue;
            };
            let d = frame.positions[a] - frame.positions[b];
            let dist = d.length();
            let normal = if dist > 0.0 {
                d / dist
            } else {
                D::fallback_normal()
            };
            frame.contacts.push(FrameContact {
                a,
                b: Partner::Particle(b),
                normal,
                overlap: frame.radii[a] + frame.radii[b] - dist,
                normal_force: force,
                tangential_force: D::Vector::ZERO,
            });
        }
    }
    Ok(missing)
}
