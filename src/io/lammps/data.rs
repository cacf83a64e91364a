//! The scene of a LAMMPS data file (`read_data` / `write_data`, atom style `sphere`) and
//! the mass convention that links it to grist.
//!
//! LAMMPS stores a sphere's mass as a `density` column and always converts it with the
//! sphere volume, `m = density * 4/3 pi r^3`, in 2D as in 3D (`AtomVecSphere` of LAMMPS
//! 29 Sep 2021: `data_atom_post` multiplies by `4 pi / 3 r^3`, `pack_data_pre` divides by
//! it). A 2D run that set its disks with `set density/disc rho2` (mass `rho2 pi r^2`, the
//! reference drum of `benches/lammps/`) therefore writes `density = 3 rho2 / (4 r)`, one
//! value per radius. grist's disks weigh `rho pi r^2 L` (thickness `L`), so the grist
//! density that gives the LAMMPS mass is [`DataAtom::grist_density`]:
//! `rho = m / (pi r^2 L)`, which is `rho2` for `L = 1`; in 3D it is the file's density.

use crate::dim::{Dim, VectorOps};
use crate::frame::Frame;
use crate::io::OutputError;
use crate::particles::{Flags, ParticleSpec};
use crate::sim::{Simulation, SimulationBuilder};
use crate::{Breakage, ContactLaw, Integrator};
use std::collections::BTreeMap;

/// `4 pi / 3` as LAMMPS writes it (`MathConst::MY_4PI3`), so that masses convert as in
/// LAMMPS to the last bit.
pub(crate) const FOUR_PI_3: f64 = 4.188_790_204_786_391;

/// One atom of a data file: a row of `Atoms` (`atom-ID atom-type diameter density x y z`
/// with optional image flags) and its row of `Velocities` (`atom-ID vx vy vz omegax
/// omegay omegaz`).
#[derive(Clone, Debug, PartialEq)]
pub struct DataAtom<D: Dim> {
    /// LAMMPS atom id (>= 1).
    pub id: u32,
    /// LAMMPS atom type, in `1..=atom_types`.
    pub kind: u32,
    /// Radius (length): half the file's diameter.
    pub radius: f64,
    /// The file's `density` column (mass / length^3): the mass over the sphere volume
    /// `4/3 pi r^3`, in 2D too (see the module docs).
    pub density: f64,
    /// Position (length); in 2D x and y (the file's z is 0).
    pub position: D::Vector,
    /// Velocity (length / time); zero when the file has no `Velocities` section.
    pub velocity: D::Vector,
    /// Angular velocity (rad / time); in 2D the z-spin `omegaz`.
    pub spin: D::Angular,
    /// Image flags `ix iy iz` (0 when absent): periodic images crossed. grist has no
    /// periodic boundaries; positions are kept as written (inside the box).
    pub image: [i32; 3],
}

impl<D: Dim> DataAtom<D> {
    /// Mass (mass units) by LAMMPS's rule `m = density * 4/3 pi r^3`.
    #[must_use]
    pub fn mass(&self) -> f64 {
        lammps_mass(self.density, self.radius)
    }

    /// The grist material density (mass / length^3) that gives this atom its LAMMPS mass:
    /// `m / (pi r^2 L)` for disks of thickness `L` ([`crate::SimulationBuilder::thickness`]),
    /// the file's density for spheres. Rounded to 14 significant digits (a relative change
    /// of at most 5e-14), so that a density typed into a LAMMPS deck (`set density/disc 2.5`)
    /// comes back as typed and not as 2.5 plus rounding noise of the file's 17 digits.
    #[must_use]
    pub fn grist_density(&self, thickness: f64) -> f64 {
        let rho = if D::N == 3 {
            self.density
        } else {
            self.mass() / D::volume(self.radius, thickness)
        };
        round_14(rho)
    }
}

/// `density * 4/3 pi r^3`, LAMMPS's sphere mass.
pub(crate) fn lammps_mass(density: f64, radius: f64) -> f64 {
    density * (FOUR_PI_3 * radius * radius * radius)
}

/// The value rounded to 14 significant digits (non-finite values unchanged).
fn round_14(x: f64) -> f64 {
    if !x.is_finite() {
        return x;
    }
    format!("{x:.13e}").parse().unwrap_or(x)
}

/// What [`DataScene::add_to`] returns: the builder holding the atoms and the insertion
/// index of each atom (parallel to [`DataScene::atoms`]).
pub type WithScene<D, L, I, B> = (SimulationBuilder<D, L, I, B>, Vec<usize>);

/// A LAMMPS data file of atom style `sphere`: header, box and atoms (sorted by id).
///
/// Read one with [`super::read_data`], write one with [`super::write_data`], build one
/// from grist with [`DataScene::from_simulation`] or [`DataScene::from_frame`], and hand
/// one to a builder with [`DataScene::add_to`].
#[derive(Clone, Debug, PartialEq)]
pub struct DataScene<D: Dim> {
    /// The first line of the file (a comment by LAMMPS's convention).
    pub title: String,
    /// Number of atom types (`N atom types`).
    pub atom_types: u32,
    /// Lower box bounds `xlo ylo zlo` (length; LAMMPS's default -0.5 when absent).
    pub lo: [f64; 3],
    /// Upper box bounds `xhi yhi zhi` (length; LAMMPS's default 0.5 when absent).
    pub hi: [f64; 3],
    /// The atoms, sorted by id.
    pub atoms: Vec<DataAtom<D>>,
    /// Whether the file had a `Velocities` section (else velocities and spins are zero).
    pub has_velocities: bool,
    /// Names of the sections skipped on reading (`Masses`, `Pair Coeffs`, `PairIJ Coeffs`).
    pub skipped: Vec<String>,
}

impl<D: Dim> DataScene<D> {
    /// The particles of a simulation: atom id = grist id + 1, type 1 for free particles and
    /// 2 for driven ones (walls), density from the mass by LAMMPS's rule (so LAMMPS reads
    /// back grist's masses), and a box padded by the largest radius around every particle
    /// (z in `[-r_max, r_max]` in 2D). Change [`Self::lo`] / [`Self::hi`] for another box.
    #[must_use]
    pub fn from_simulation<L, I, B>(sim: &Simulation<D, L, I, B>) -> Self
    where
        L: ContactLaw<D>,
        I: Integrator<D>,
        B: Breakage<D>,
    {
        let p = sim.particles();
        let ids: Vec<u32> = p.id.iter().map(|id| id.0).collect();
        Self::from_parts(&ids, &p.pos, &p.vel, &p.spin, &p.radius, &p.mass, &p.flags)
    }

    /// As [`Self::from_simulation`], from a frame (contacts are not part of a data file).
    #[must_use]
    pub fn from_frame(frame: &Frame<D>) -> Self {
        let ids: Vec<u32> = frame.ids.iter().map(|id| id.0).collect();
        Self::from_parts(
            &ids,
            &frame.positions,
            &frame.velocities,
            &frame.spins,
            &frame.radii,
            &frame.masses,
            &frame.flags,
        )
    }

    fn from_parts(
        ids: &[u32],
        pos: &[D::Vector],
        vel: &[D::Vector],
        spin: &[D::Angular],
        radius: &[f64],
        mass: &[f64],
        flags: &[Flags],
    ) -> Self {
        let mut atoms: Vec<DataAtom<D>> = (0..ids.len())
            .map(|i| DataAtom {
                id: ids[i].saturating_add(1),
                kind: if flags[i].is_driven() { 2 } else { 1 },
                radius: radius[i],
                density: mass[i] / (FOUR_PI_3 * radius[i] * radius[i] * radius[i]),
                position: pos[i],
                velocity: vel[i],
                spin: spin[i],
                image: [0; 3],
            })
            .collect();
        atoms.sort_by_key(|a| a.id);
        let (lo, hi) = padded_box::<D>(pos, radius);
        Self {
            title: "LAMMPS data file written by grist (atom_style sphere)".to_string(),
            atom_types: if atoms.iter().any(|a| a.kind == 2) {
                2
            } else {
                1
            },
            lo,
            hi,
            atoms,
            has_velocities: true,
            skipped: Vec::new(),
        }
    }

    /// Adds the atoms to a builder in id order, each with its position, velocity, spin and
    /// radius, and a material whose density gives it its LAMMPS mass
    /// ([`DataAtom::grist_density`] at `thickness`; atoms of equal density share one).
    /// Sets the builder's [`SimulationBuilder::thickness`] to `thickness` (ignored in 3D).
    /// Returns the builder and the insertion index of each atom (parallel to
    /// [`Self::atoms`]; the particle's [`crate::ParticleId`] in the built simulation when the
    /// builder held no particles), for example to make the walls a driven group.
    ///
    /// # Errors
    /// [`OutputError::Invalid`] for a `thickness` that is not finite and > 0, an atom whose
    /// grist density is not finite and > 0, or more than 65535 distinct densities. The
    /// builder validates everything else on [`SimulationBuilder::build`].
    pub fn add_to<L, I, B>(
        &self,
        builder: SimulationBuilder<D, L, I, B>,
        thickness: f64,
    ) -> Result<WithScene<D, L, I, B>, OutputError>
    where
        L: ContactLaw<D>,
        I: Integrator<D>,
        B: Breakage<D>,
    {
        if !(thickness.is_finite() && thickness > 0.0) {
            return Err(OutputError::invalid(
                "data scene thickness",
                format!("{thickness}: expected a finite value > 0"),
            ));
        }
        let mut b = builder.thickness(thickness);
        let mut materials: BTreeMap<u64, u16> = BTreeMap::new();
        let mut indices = Vec::with_capacity(self.atoms.len());
        for a in &self.atoms {
            let rho = a.grist_density(thickness);
            if !(rho.is_finite() && rho > 0.0) {
                return Err(OutputError::invalid(
                    "data scene density",
                    format!(
                        "atom {}: grist density {rho}, expected finite and > 0",
                        a.id
                    ),
                ));
            }
            let material = match materials.get(&rho.to_bits()) {
                Some(&m) => m,
                None => {
                    if materials.len() >= usize::from(u16::MAX) {
                        return Err(OutputError::invalid(
                            "data scene density",
                            "more than 65535 distinct densities (one grist material each)",
                        ));
                    }
                    let (next, m) = b.material(rho);
                    b = next;
                    materials.insert(rho.to_bits(), m);
                    m
                }
            };
            let spec = ParticleSpec::new(a.position, a.radius)
                .with_velocity(a.velocity)
                .with_spin(a.spin)
                .with_material(material);
            indices.push(b.push_particle(spec));
        }
        Ok((b, indices))
    }
}

/// The bounding box of the particles padded by the largest radius on every side (2D:
/// z in `[-r_max, r_max]`); `[-0.5, 0.5]^3` for no particles.
fn padded_box<D: Dim>(pos: &[D::Vector], radius: &[f64]) -> ([f64; 3], [f64; 3]) {
    if pos.is_empty() {
        return ([-0.5; 3], [0.5; 3]);
    }
    let r_max = radius.iter().copied().fold(0.0, f64::max);
    let mut lo = [-r_max; 3];
    let mut hi = [r_max; 3];
    for k in 0..D::N {
        let (a, b) =
            pos.iter()
                .zip(radius)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (p, r)| {
                    let c = p.component(k);
                    (a.min(c - r), b.max(c + r))
                });
        lo[k] = a - r_max;
        hi[k] = b + r_max;
    }
    (lo, hi)
}
