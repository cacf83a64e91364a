//! Writing a LAMMPS data file of atom style `sphere` that `read_data` accepts.

use super::data::{lammps_mass, DataScene};
use crate::dim::{Dim, VectorOps};
use crate::io::OutputError;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Writes `scene` as a LAMMPS data file (atom style `sphere`): title, `N atoms`,
/// `N atom types`, the box, `Atoms # sphere` (`atom-ID atom-type diameter density x y z
/// ix iy iz`) and `Velocities` (`atom-ID vx vy vz omegax omegay omegaz`). 2D scenes get
/// z = 0, `vz = omegax = omegay = 0`; read them in LAMMPS with `dimension 2` and integrate
/// with `fix nve/sphere disc` (moment of inertia `m r^2 / 2`, as grist's disks). Numbers
/// are written with the shortest text that reads back to the same `f64`, so positions,
/// velocities, spins and radii survive a round trip to the bit; the density column is
/// `m / (4/3 pi r^3)` (LAMMPS's rule, see [`super::DataScene`]).
///
/// # Errors
/// As [`data_to_string`]; [`OutputError::Io`] when the file cannot be written.
pub fn write_data<D: Dim>(path: impl AsRef<Path>, scene: &DataScene<D>) -> Result<(), OutputError> {
    let path = path.as_ref();
    let text = data_to_string(scene)?;
    let mut file = crate::io::create_file(path)?;
    file.write_all(text.as_bytes())
        .map_err(|e| OutputError::io(path, e))
}

/// The text of [`write_data`].
///
/// # Errors
/// [`OutputError::Invalid`] for a scene LAMMPS would refuse or misread: box bounds that are
/// not finite with `lo < hi`, no atom types, an id of 0 or listed twice, a type outside
/// `1..=atom_types`, a radius or density that is not finite and > 0, a position, velocity
/// or spin that is not finite, or a position outside the box (in 2D: z = 0 must be inside).
pub fn data_to_string<D: Dim>(scene: &DataScene<D>) -> Result<String, OutputError> {
    validate(scene)?;
    let mut s = String::new();
    let title = scene.title.lines().next().unwrap_or("").trim();
    let title = if title.is_empty() {
        "LAMMPS data file (atom_style sphere)"
    } else {
        title
    };
    // Writing to a String cannot fail.
    let _ = writeln!(s, "{title}\n");
    let _ = writeln!(s, "{} atoms", scene.atoms.len());
    let _ = writeln!(s, "{} atom types\n", scene.atom_types);
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let _ = writeln!(s, "{:?} {:?} {axis}lo {axis}hi", scene.lo[k], scene.hi[k]);
    }
    let _ = writeln!(s, "\nAtoms # sphere\n");
    for a in &scene.atoms {
        let x = components3(a.position);
        let [ix, iy, iz] = a.image;
        let _ = writeln!(
            s,
            "{} {} {:?} {:?} {:?} {:?} {:?} {ix} {iy} {iz}",
            a.id,
            a.kind,
            2.0 * a.radius,
            a.density,
            x[0],
            x[1],
            x[2]
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for a in &scene.atoms {
        let v = components3(a.velocity);
        let w = spin3::<D>(a.spin);
        let _ = writeln!(
            s,
            "{} {:?} {:?} {:?} {:?} {:?} {:?}",
            a.id, v[0], v[1], v[2], w[0], w[1], w[2]
        );
    }
    Ok(s)
}

/// A vector's components padded with zeros to three.
fn components3<V: VectorOps>(v: V) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (k, c) in out.iter_mut().enumerate().take(V::COMPONENTS) {
        *c = v.component(k);
    }
    out
}

/// The angular velocity as `omegax omegay omegaz` (2D: the z-spin).
fn spin3<D: Dim>(w: D::Angular) -> [f64; 3] {
    if D::N == 2 {
        [0.0, 0.0, w.component(0)]
    } else {
        components3(w)
    }
}

fn validate<D: Dim>(scene: &DataScene<D>) -> Result<(), OutputError> {
    let bad = |reason: String| OutputError::invalid("LAMMPS data scene", reason);
    for k in 0..3 {
        let (lo, hi) = (scene.lo[k], scene.hi[k]);
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad(format!(
                "box axis {k}: [{lo}, {hi}], expected finite lo < hi"
            )));
        }
    }
    if scene.atom_types == 0 && !scene.atoms.is_empty() {
        return Err(bad("0 atom types".into()));
    }
    let mut seen: HashMap<u32, usize> = HashMap::new();
    for (i, a) in scene.atoms.iter().enumerate() {
        let at = |what: String| bad(format!("atom {i} (id {}): {what}", a.id));
        if a.id == 0 {
            return Err(at("id 0 (LAMMPS ids start at 1)".into()));
        }
        if let Some(j) = seen.insert(a.id, i) {
            return Err(at(format!("id also used by atom {j}")));
        }
        if !(1..=scene.atom_types).contains(&a.kind) {
            return Err(at(format!(
                "type {} outside 1..={}",
                a.kind, scene.atom_types
            )));
        }
        if !(a.radius.is_finite() && a.radius > 0.0) {
            return Err(at(format!("radius {}, expected finite and > 0", a.radius)));
        }
        let m = lammps_mass(a.density, a.radius);
        if !(a.density > 0.0 && m.is_finite() && m > 0.0) {
            return Err(at(format!(
                "density {}, expected finite and > 0",
                a.density
            )));
        }
        if !(a.velocity.is_finite() && a.spin.is_finite()) {
            return Err(at("velocity or spin not finite".into()));
        }
        let x = components3(a.position);
        for (k, &c) in x.iter().enumerate() {
            if !(scene.lo[k] <= c && c <= scene.hi[k]) {
                return Err(at(format!(
                    "position {c} on axis {k} outside the box [{}, {}]",
                    scene.lo[k], scene.hi[k]
                )));
            }
        }
    }
    Ok(())
}
