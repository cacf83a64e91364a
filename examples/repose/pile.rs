//! A small 2D heap poured onto a rough floor and its angle of repose, shared by the
//! `repose` example and `tests/rolling_pile.rs`.
//!
//! Scene: `n` disks (radii uniform in [0.08, 0.12] cm, rho = 2.5 g/cm^3) start in a
//! jittered column five grains wide and collapse under gravity onto a floor of touching
//! fixed disks of radius 0.1 cm (a rough floor: the grains sit in its dimples), 16 cm wide
//! between two plane walls. Law: Cundall-Strack (mu = 0.5) with a stronger normal dashpot
//! than the paper's (gamma_N = 4000 s^-1, restitution about 0.6, so the heap settles within
//! a second), wrapped in the elastic-plastic rolling resistance of Ai et al. 2011 (model C,
//! eta_r = 0.3). The angle is the mean of the two flanks' least-squares slopes of the
//! surface profile (the top of the highest grain in 0.2 cm bins), fitted between 15 % and
//! 85 % of the heap's height.

use glam::DVec2;
use grist::contact::{ElasticPlastic, RollingResistance};
use grist::prelude::*;
use rand::{Rng, SeedableRng};

/// Input of one heap.
#[derive(Clone, Copy, Debug)]
pub struct PileSpec {
    /// Number of grains.
    pub n: usize,
    /// Rolling friction coefficient.
    pub mu_r: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Seed of the radii and the jitter.
    pub seed: u64,
}

/// The settled heap.
#[derive(Clone, Copy, Debug)]
pub struct PileResult {
    /// Mean angle of the two flanks (degrees).
    pub angle_deg: f64,
    /// Left and right flank angles (degrees).
    pub flanks_deg: (f64, f64),
    /// Height of the heap's top above the floor (cm).
    pub height: f64,
    /// Kinetic energy per grain at the end over `m g d` of a mean grain (settling check).
    pub kinetic_ratio: f64,
    /// Steps run.
    pub steps: u64,
    /// Time step (s).
    pub dt: f64,
}

const HALF_WIDTH: f64 = 8.0;
const FLOOR_R: f64 = 0.1;
const G: f64 = 981.0;

type Law = RollingResistance<CundallStrack, ElasticPlastic>;

/// Builds the scene, runs it for `spec.duration` (calling `progress(t)` every 0.1 s) and
/// measures the heap.
pub fn run(spec: PileSpec, mut progress: impl FnMut(f64)) -> Result<PileResult, String> {
    let base = CundallStrack {
        gamma_n: 4000.0,
        ..CundallStrack::default()
    };
    let model = ElasticPlastic::new(spec.mu_r, 0.3, base.stiffness).map_err(|e| e.to_string())?;
    let law: Law = RollingResistance::new(base, model).map_err(|e| e.to_string())?;
    let mut b = Simulation::<D2, _, _>::builder(law, VelocityVerlet::new())
        .density(2.5)
        .thickness(1.0)
        .gravity(DVec2::new(0.0, -G))
        .wall(Plane::new(DVec2::new(-HALF_WIDTH, 0.0), DVec2::X).map_err(|e| e.to_string())?)
        .wall(Plane::new(DVec2::new(HALF_WIDTH, 0.0), -DVec2::X).map_err(|e| e.to_string())?);
    let floor_n = (2.0 * HALF_WIDTH / (2.0 * FLOOR_R)).round() as usize;
    let floor: Vec<usize> = (0..floor_n)
        .map(|k| {
            let x = -HALF_WIDTH + FLOOR_R + 2.0 * FLOOR_R * k as f64;
            b.push_particle(ParticleSpec::new(DVec2::new(x, 0.0), FLOOR_R))
        })
        .collect();
    b = b.driven_group(floor, Motion::Fixed);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(spec.seed);
    let (cols, pitch) = (5usize, 0.26);
    for k in 0..spec.n {
        let (row, col) = (k / cols, k % cols);
        let x = (col as f64 - 2.0) * pitch + rng.random_range(-0.01..0.01);
        let y = 0.5 + row as f64 * pitch;
        let r = rng.random_range(0.08..0.12);
        b = b.particle(ParticleSpec::new(DVec2::new(x, y), r));
    }
    let mut sim = b.build().map_err(|e| e.to_string())?;
    let mut next = 0.1;
    while sim.time() < spec.duration {
        sim.step().map_err(|e| e.to_string())?;
        if sim.time() >= next {
            progress(sim.time());
            next += 0.1;
        }
    }
    measure(&sim).map(
        |(angle_deg, flanks_deg, height, kinetic_ratio)| PileResult {
            angle_deg,
            flanks_deg,
            height,
            kinetic_ratio,
            steps: sim.steps(),
            dt: sim.dt(),
        },
    )
}

/// Angle (mean, flanks), height and kinetic ratio of the heap.
fn measure(
    sim: &Simulation<D2, Law, VelocityVerlet<D2>>,
) -> Result<(f64, (f64, f64), f64, f64), String> {
    let p = sim.particles();
    let bin = 0.2;
    let nb = (2.0 * HALF_WIDTH / bin).round() as usize;
    let mut top = vec![0.0f64; nb];
    let (mut ke, mut grains) = (0.0, 0usize);
    for i in 0..p.len() {
        if p.flags[i].is_driven() {
            continue;
        }
        grains += 1;
        ke += 0.5 * p.mass[i] * p.vel[i].length_squared()
            + 0.25 * p.mass[i] * p.radius[i] * p.radius[i] * p.spin[i] * p.spin[i];
        let k = (((p.pos[i].x + HALF_WIDTH) / bin) as usize).min(nb - 1);
        top[k] = top[k].max(p.pos[i].y + p.radius[i] - FLOOR_R);
    }
    let (peak, &height) = top
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .ok_or("no bins")?;
    let centre = |k: usize| -HALF_WIDTH + (k as f64 + 0.5) * bin;
    let flank = |range: &mut dyn Iterator<Item = usize>| -> Result<f64, String> {
        let pts: Vec<(f64, f64)> = range
            .take_while(|&k| top[k] > 0.0)
            .filter(|&k| top[k] > 0.15 * height && top[k] < 0.85 * height)
            .map(|k| (centre(k), top[k]))
            .collect();
        if pts.len() < 3 {
            return Err(format!("a flank has {} usable bins (need 3)", pts.len()));
        }
        let n = pts.len() as f64;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, q| (a.0 + q.0, a.1 + q.1));
        let (mx, my) = (sx / n, sy / n);
        let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |a, q| {
            (a.0 + (q.0 - mx) * (q.1 - my), a.1 + (q.0 - mx) * (q.0 - mx))
        });
        Ok((sxy / sxx).abs().atan().to_degrees())
    };
    let left = flank(&mut (0..peak).rev())?;
    let right = flank(&mut (peak + 1..nb))?;
    let m_mean = 2.5 * std::f64::consts::PI * 0.1 * 0.1;
    let kinetic_ratio = ke / grains.max(1) as f64 / (m_mean * G * 0.2);
    Ok((0.5 * (left + right), (left, right), height, kinetic_ratio))
}
