//! Benchmark scenes shared by the `throughput` example and the criterion benches.
//!
//! - [`drum`]: the LAMMPS reference scene of `benches/lammps/` (a 2D drum of wall disks).
//! - [`box_bed`]: a dense bed of disks settled under gravity between analytic plane walls.
//!
//! Both follow `in.drum_prep`: disks start on a hex lattice (spacing `2 r_max + 0.002` cm),
//! radii uniform in `[0.05, 0.11]` cm, then settle with ten times the normal damping at
//! `dt = 1e-5` s; the drum then turns a quarter turn with the production law.

#![allow(dead_code)]

use glam::DVec2;
use grist::prelude::*;
use grist::{Integrator, Motion, Plane};
use rand::{Rng, SeedableRng};

/// Smallest and largest mobile radius (cm).
pub const R_MIN: f64 = 0.05;
/// Largest mobile radius (cm).
pub const R_MAX: f64 = 0.11;
/// Wall-disk radius (cm).
pub const R_WALL: f64 = 0.05;
/// Gravity (cm / s^2).
pub const G: f64 = 981.0;
/// Production time step (s).
pub const DT: f64 = 2.0e-6;
/// Preparation time step (s).
pub const DT_PREP: f64 = 1.0e-5;
/// Verlet skin (cm).
pub const SKIN: f64 = 0.02;
/// Seed of the radii.
pub const SEED: u64 = 12345;
/// Disk density (g / cm^3 at thickness 1 cm: `set density/disc 2.5` of `params.in`).
pub const DENSITY: f64 = 2.5;

/// The production contact law: the paper's parameters with `F_N >= 0` (LAMMPS
/// `gran/hooke ... limit_damping`).
#[must_use]
pub fn production_law() -> PaperLaw {
    PaperLaw::default().with_normal_mode(NormalMode::Clamped)
}

/// The settling law: ten times the normal damping (as `in.drum_prep`).
#[must_use]
pub fn settling_law() -> PaperLaw {
    PaperLaw {
        gamma_n: 10.0 * 800.0,
        ..production_law()
    }
}

/// State of one mobile disk between phases.
#[derive(Clone, Copy, Debug)]
pub struct Disk {
    /// Centre (cm).
    pub pos: DVec2,
    /// Velocity (cm / s).
    pub vel: DVec2,
    /// Spin (rad / s).
    pub spin: f64,
    /// Radius (cm).
    pub radius: f64,
}

/// A scene between phases: mobile disks, wall disks (driven) and analytic walls.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Mobile disks.
    pub disks: Vec<Disk>,
    /// Centres of the wall disks (radius [`R_WALL`]); rotate about the origin.
    pub wall_disks: Vec<DVec2>,
    /// Analytic plane walls (box scene).
    pub planes: Vec<Plane<D2>>,
    /// Angular speed of the drum (rad / s).
    pub omega: f64,
    /// Density of the mobile disks (g / cm^3, disks of thickness 1 cm).
    pub density: f64,
}

/// Parameters of the drum of `n` mobile disks (`params.in`).
#[derive(Clone, Copy, Debug)]
pub struct DrumGeometry {
    /// `sqrt(n / 1000)`.
    pub scale: f64,
    /// Radius of the ring of wall-disk centres (cm).
    pub radius: f64,
    /// Number of wall disks.
    pub n_wall: usize,
    /// Angular speed at Froude number 0.1 (rad / s).
    pub omega: f64,
}

impl DrumGeometry {
    /// The geometry for `n` mobile disks.
    #[must_use]
    pub fn new(n: usize) -> Self {
        let scale = (n as f64 / 1000.0).sqrt();
        let radius = 4.0 * scale;
        Self {
            scale,
            radius,
            n_wall: (500.0 * scale + 0.5).floor() as usize,
            omega: (0.1 * G / radius).sqrt(),
        }
    }
    /// Rotation period (s).
    #[must_use]
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }
}

/// Hex-lattice sites (spacing `a`, LAMMPS `lattice hex`) accepted by `inside`, lowest rows
/// first (ties by x).
fn hex_sites(a: f64, lo: DVec2, hi: DVec2, inside: impl Fn(DVec2) -> bool) -> Vec<DVec2> {
    let b = a * 3f64.sqrt();
    let mut sites = Vec::new();
    let j0 = (lo.y / b).floor() as i64 - 1;
    let j1 = (hi.y / b).ceil() as i64 + 1;
    let i0 = (lo.x / a).floor() as i64 - 1;
    let i1 = (hi.x / a).ceil() as i64 + 1;
    for j in j0..=j1 {
        for i in i0..=i1 {
            for (di, dj) in [(0.0, 0.0), (0.5, 0.5)] {
                let p = DVec2::new((i as f64 + di) * a, (j as f64 + dj) * b);
                if p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && inside(p) {
                    sites.push(p);
                }
            }
        }
    }
    sites.sort_by(|p, q| p.y.total_cmp(&q.y).then(p.x.total_cmp(&q.x)));
    sites
}

fn random_radii(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| R_MIN + (R_MAX - R_MIN) * rng.random::<f64>())
        .collect()
}

/// The drum of `in.drum_prep` before settling: `n` disks on the lowest hex-lattice sites
/// inside the drum and the ring of wall disks.
///
/// # Errors
/// When the lattice inside the drum has fewer than `n` sites.
pub fn drum_initial(n: usize) -> Result<Scene, String> {
    let geo = DrumGeometry::new(n);
    let a = 2.0 * R_MAX + 0.002;
    let r_fill = geo.radius - R_WALL - R_MAX - 0.01;
    let sites = hex_sites(a, DVec2::splat(-r_fill), DVec2::splat(r_fill), |p| {
        p.length() <= r_fill
    });
    if sites.len() < n {
        return Err(format!(
            "the hex lattice inside the drum has {} sites, fewer than n = {n}",
            sites.len()
        ));
    }
    let radii = random_radii(n, SEED);
    let disks = sites[..n]
        .iter()
        .zip(radii)
        .map(|(&pos, radius)| Disk {
            pos,
            vel: DVec2::ZERO,
            spin: 0.0,
            radius,
        })
        .collect();
    let wall_disks = (0..geo.n_wall)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / geo.n_wall as f64;
            DVec2::new(th.cos(), th.sin()) * geo.radius
        })
        .collect();
    Ok(Scene {
        disks,
        wall_disks,
        planes: Vec::new(),
        omega: geo.omega,
        density: DENSITY,
    })
}

/// A box of width `sqrt(n) (2 r_max + 0.002)` with a floor and two side walls (analytic
/// planes) holding `n` disks on the lowest hex-lattice sites.
#[must_use]
pub fn box_initial(n: usize) -> Scene {
    let a = 2.0 * R_MAX + 0.002;
    let width = box_width(n);
    let rows = (n as f64 / (width / a)).ceil() + 2.0;
    let height = rows * a * 3f64.sqrt() * 0.5 + a;
    let sites = hex_sites(
        a,
        DVec2::new(R_MAX + 0.001, R_MAX + 0.001),
        DVec2::new(width - R_MAX - 0.001, height),
        |_| true,
    );
    let radii = random_radii(n, SEED);
    let disks = sites[..n]
        .iter()
        .zip(radii)
        .map(|(&pos, radius)| Disk {
            pos,
            vel: DVec2::ZERO,
            spin: 0.0,
            radius,
        })
        .collect();
    let planes = vec![
        Plane::new(DVec2::ZERO, DVec2::Y).expect("unit normal"),
        Plane::new(DVec2::ZERO, DVec2::X).expect("unit normal"),
        Plane::new(DVec2::new(width, 0.0), -DVec2::X).expect("unit normal"),
    ];
    Scene {
        disks,
        wall_disks: Vec::new(),
        planes,
        omega: 0.0,
        density: DENSITY,
    }
}

/// Width of the box of [`box_initial`] for `n` disks (cm): its side walls are at 0 and at
/// this width.
#[must_use]
pub fn box_width(n: usize) -> f64 {
    (n as f64).sqrt().ceil() * (2.0 * R_MAX + 0.002)
}

/// Builds a simulation of `scene`; the wall disks rotate about the origin with
/// `omega` (0: fixed).
///
/// # Errors
/// A builder error.
pub fn build<L: ContactLaw<D2>, I: Integrator<D2>>(
    scene: &Scene,
    law: L,
    integrator: I,
    omega: f64,
    dt: f64,
) -> Result<Simulation<D2, L, I>, grist::ConfigError> {
    builder(scene, law, integrator, omega, dt).build()
}

/// The builder of [`build`], for callers that add settings (a periodic box, say).
#[must_use]
pub fn builder<L: ContactLaw<D2>, I: Integrator<D2>>(
    scene: &Scene,
    law: L,
    integrator: I,
    omega: f64,
    dt: f64,
) -> grist::SimulationBuilder<D2, L, I> {
    let mut b = Simulation::<D2, _, _>::builder(law, integrator)
        .gravity(DVec2::new(0.0, -G))
        .density(scene.density)
        .dt(dt)
        .skin(SKIN)
        .allow_initial_overlap(true);
    for d in &scene.disks {
        b.push_particle(
            ParticleSpec::new(d.pos, d.radius)
                .with_velocity(d.vel)
                .with_spin(d.spin),
        );
    }
    let first_wall = scene.disks.len();
    for &w in &scene.wall_disks {
        b.push_particle(ParticleSpec::new(w, R_WALL));
    }
    if !scene.wall_disks.is_empty() {
        let members = (first_wall..first_wall + scene.wall_disks.len()).collect();
        let motion = if omega == 0.0 {
            Motion::Fixed
        } else {
            Motion::Rotation {
                centre: DVec2::ZERO,
                omega,
                ramp: 0.0,
            }
        };
        b = b.driven_group(members, motion);
    }
    for p in &scene.planes {
        b = b.wall(*p);
    }
    b
}

/// Reads the scene back from a simulation built by [`build`].
#[must_use]
pub fn capture<L: ContactLaw<D2>, I: Integrator<D2>>(
    sim: &Simulation<D2, L, I>,
    template: &Scene,
) -> Scene {
    let p = sim.particles();
    let mut disks = Vec::with_capacity(template.disks.len());
    let mut wall_disks = Vec::with_capacity(template.wall_disks.len());
    // Ids follow insertion order: mobile disks first, then wall disks.
    let n_mobile = template.disks.len() as u32;
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&i| p.id[i]);
    for i in order {
        if p.id[i].0 < n_mobile {
            disks.push(Disk {
                pos: p.pos[i],
                vel: p.vel[i],
                spin: p.spin[i],
                radius: p.radius[i],
            });
        } else {
            wall_disks.push(p.pos[i]);
        }
    }
    Scene {
        disks,
        wall_disks,
        planes: template.planes.clone(),
        omega: template.omega,
        density: template.density,
    }
}

/// Number of settling steps of `in.drum_prep` (`25000 sqrt(scale)` at `dt = 1e-5`).
#[must_use]
pub fn settle_steps(n: usize) -> u64 {
    (25000.0 * DrumGeometry::new(n).scale.sqrt() + 0.5).floor() as u64
}

/// Settles `scene` like `in.drum_prep`: phase 1 with ten times the normal damping and the
/// drum at rest, phase 2 (drum only) a quarter turn with the production law; both at
/// `dt = 1e-5` s with velocity Verlet. `progress` is called with a phase label and the
/// step count.
///
/// # Errors
/// A builder or step error, as text.
pub fn settle(scene: &Scene, mut progress: impl FnMut(&str, u64)) -> Result<Scene, String> {
    let n = scene.disks.len();
    let steps = settle_steps(n);
    let mut sim = build(scene, settling_law(), VelocityVerlet::new(), 0.0, DT_PREP)
        .map_err(|e| e.to_string())?;
    progress("settle", steps);
    sim.run_steps(steps).map_err(|e| e.to_string())?;
    let mut out = capture(&sim, scene);
    if scene.omega > 0.0 && !scene.wall_disks.is_empty() {
        let turn = (0.25 * 2.0 * std::f64::consts::PI / scene.omega / DT_PREP + 0.5).floor() as u64;
        let mut sim = build(
            &out,
            production_law(),
            VelocityVerlet::new(),
            scene.omega,
            DT_PREP,
        )
        .map_err(|e| e.to_string())?;
        progress("quarter turn", turn);
        sim.run_steps(turn).map_err(|e| e.to_string())?;
        out = capture(&sim, scene);
    }
    Ok(out)
}

/// Reads a settled drum written by LAMMPS `write_data` with `grist::io::lammps::read_data`
/// (atom style sphere); type 1 = mobile, type 2 = wall disk. The mobile disks' density is
/// the file's (disks of thickness 1 cm, `DataAtom::grist_density`) and must be one value.
///
/// # Errors
/// When the file cannot be read or parsed, or the mobile disks' densities differ.
pub fn read_lammps_data(path: &str, omega: f64) -> Result<Scene, String> {
    let data = grist::io::lammps::read_data::<D2>(path).map_err(|e| e.to_string())?;
    let mut disks = Vec::new();
    let mut wall_disks = Vec::new();
    let mut density: Option<f64> = None;
    for a in &data.atoms {
        if a.kind == 2 {
            wall_disks.push(a.position);
            continue;
        }
        let rho = a.grist_density(1.0);
        match density {
            Some(d) if d != rho => {
                return Err(format!(
                    "{path}: mobile disks of densities {d} and {rho} (atom {}): this scene \
                     holds one density",
                    a.id
                ))
            }
            _ => density = Some(rho),
        }
        disks.push(Disk {
            pos: a.position,
            vel: a.velocity,
            spin: a.spin,
            radius: a.radius,
        });
    }
    if data.atoms.is_empty() {
        return Err(format!("{path}: no atoms"));
    }
    Ok(Scene {
        disks,
        wall_disks,
        planes: Vec::new(),
        omega,
        density: density.unwrap_or(DENSITY),
    })
}

/// Contacts per mobile disk: every touching contact of a mobile disk, with another
/// mobile disk (counted for both), a wall disk or a plane (LAMMPS `contact/atom`
/// averaged over the mobile group).
#[must_use]
pub fn contacts_per_particle<L: ContactLaw<D2>, I: Integrator<D2>>(
    sim: &Simulation<D2, L, I>,
) -> f64 {
    let p = sim.particles();
    let mut count = 0usize;
    for e in sim.neighbor_list().pairs() {
        let (i, j) = (e.i as usize, e.j as usize);
        let d = (p.pos[i] - p.pos[j]).length();
        if d < p.radius[i] + p.radius[j] {
            count += usize::from(!p.flags[i].is_driven()) + usize::from(!p.flags[j].is_driven());
        }
    }
    count += sim.wall_contacts().len();
    count as f64 / p.free_count().max(1) as f64
}
