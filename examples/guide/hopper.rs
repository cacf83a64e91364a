//! The hopper of `docs/guide.md` (steps 1, 2 and 4 include this file): a user wall type
//! (`Segment`), the scene (two plane side walls above a funnel of segments, its orifice
//! closed by a gate until the bin is full), filling by insertion and the discharge record.
//! CGS units (g, cm, s).

// Each guide example uses the parts it needs.
#![allow(dead_code)]

use glam::DVec2;
use grist::prelude::*;
use rand::{Rng, SeedableRng};

// ANCHOR: segment
/// A straight wall from `a` to `b` (a user wall: it implements [`Wall`]), present until
/// time `until` (s; `f64::INFINITY` for a permanent wall). Particles touch it from either
/// side and at its rounded ends.
#[derive(Clone, Copy, Debug)]
pub struct Segment {
    pub a: DVec2,
    pub b: DVec2,
    pub until: f64,
}

impl Wall<D2> for Segment {
    fn touch(&self, t: f64, centre: DVec2, radius: f64) -> Option<WallTouch<D2>> {
        if t >= self.until {
            return None;
        }
        // The closest point of the segment to the centre, and the normal from it.
        let ab = self.b - self.a;
        let s = ((centre - self.a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        let d = centre - (self.a + ab * s);
        let dist = d.length();
        (dist < radius && dist > 0.0).then(|| WallTouch {
            normal: d / dist,
            overlap: radius - dist,
            surface_velocity: DVec2::ZERO,
        })
    }
}
// ANCHOR_END: segment

// ANCHOR: hopper
/// A flat-sided bin of `width` over a funnel whose sides fall at `slope_deg` from the
/// horizontal to an orifice of width `orifice` centred at the origin; `grains` disks of
/// radius `radius` (1 +- `spread`) poured in.
#[derive(Clone, Copy, Debug)]
pub struct Hopper {
    pub width: f64,
    pub orifice: f64,
    pub slope_deg: f64,
    pub grains: usize,
    pub radius: f64,
    pub spread: f64,
    pub seed: u64,
}

/// Gravitational acceleration (cm / s^2).
pub const GRAVITY: f64 = 981.0;
/// Time the poured grains get to settle on the closed gate (s).
const SETTLE: f64 = 0.2;

impl Hopper {
    /// Height of the funnel's upper edge above the orifice (cm).
    pub fn funnel_height(&self) -> f64 {
        (0.5 * (self.width - self.orifice)) * self.slope_deg.to_radians().tan()
    }
    /// When the gate under the orifice opens (s): after the poured grains have settled.
    pub fn gate_opens(&self) -> f64 {
        SETTLE
    }

    /// The empty hopper with contact law `law`: two plane side walls, the funnel's sides and
    /// the gate (three `Segment`s).
    pub fn build<L: ContactLaw<D2>>(&self, law: L) -> Result<Simulation<D2, L, Gear6<D2>>, Error> {
        let (x, h) = (0.5 * self.width, self.funnel_height());
        let a = 0.5 * self.orifice;
        let side = |a: DVec2, b: DVec2, until: f64| WallShape::custom(Segment { a, b, until });
        let sim = Simulation::<D2, _, _>::builder(law, Gear6::new())
            .gravity(DVec2::new(0.0, -GRAVITY))
            .wall(Plane::new(DVec2::new(-x, 0.0), DVec2::X)?)
            .wall(Plane::new(DVec2::new(x, 0.0), -DVec2::X)?)
            .wall(side(DVec2::new(-x, h), DVec2::new(-a, 0.0), f64::INFINITY))
            .wall(side(DVec2::new(a, 0.0), DVec2::new(x, h), f64::INFINITY))
            .wall(side(
                DVec2::new(-a, 0.0),
                DVec2::new(a, 0.0),
                self.gate_opens(),
            ))
            // No grain yet: the time step is chosen for the smallest grain to come.
            .min_radius(self.radius * (1.0 - self.spread))
            .build()?;
        Ok(sim)
    }
}
// ANCHOR_END: hopper

impl Hopper {
    /// Height of the funnel's side above the orifice at `x` (cm).
    fn side_height(&self, x: f64) -> f64 {
        (x.abs() - 0.5 * self.orifice).max(0.0) * self.slope_deg.to_radians().tan()
    }

    // ANCHOR: fill
    /// Pours the grains (`Simulation::insert`) onto a loose square lattice inside the bin,
    /// bottom row first, then lets them settle on the closed gate; returns the time when
    /// the gate opens.
    pub fn fill<L: ContactLaw<D2>>(
        &self,
        sim: &mut Simulation<D2, L, Gear6<D2>>,
    ) -> Result<f64, Error> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(self.seed);
        let pitch = 2.4 * self.radius * (1.0 + self.spread);
        let columns = (self.width / pitch) as usize;
        let (mut poured, mut row) = (0, 0);
        while poured < self.grains {
            let y = 0.5 * pitch + row as f64 * pitch;
            for k in 0..columns {
                let x = -0.5 * self.width + (k as f64 + 0.5) * pitch;
                if poured == self.grains || y < self.side_height(x) + pitch {
                    continue; // below the funnel's side: outside the hopper
                }
                let r = self.radius * (1.0 + self.spread * rng.random_range(-1.0..1.0));
                let v = DVec2::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
                // `insert` refuses a grain that would overlap another one or a wall.
                sim.insert(ParticleSpec::new(DVec2::new(x, y), r).with_velocity(v))?;
                poured += 1;
            }
            row += 1;
        }
        sim.run_for(self.gate_opens() - sim.time())?;
        Ok(self.gate_opens())
    }
    // ANCHOR_END: fill
}

// ANCHOR: discharge
/// What left through the orifice: the time and mass of every grain that fell below
/// `y = -3 cm` (and was removed there).
#[derive(Clone, Debug, Default)]
pub struct Discharge {
    pub times: Vec<f64>,
    pub masses: Vec<f64>,
}

impl Discharge {
    /// Mass flow rate (g / s) between 20 % and 80 % of the discharged mass (the steady
    /// part; the start and the emptying are transients).
    pub fn steady_rate(&self) -> Option<f64> {
        let total: f64 = self.masses.iter().sum();
        let (mut m, mut t20, mut t80, mut m20, mut m80) = (0.0, None, None, 0.0, 0.0);
        for (t, dm) in self.times.iter().zip(&self.masses) {
            m += dm;
            if t20.is_none() && m >= 0.2 * total {
                (t20, m20) = (Some(*t), m);
            }
            if t80.is_none() && m >= 0.8 * total {
                (t80, m80) = (Some(*t), m);
            }
        }
        let (t20, t80) = (t20?, t80?);
        (t80 > t20).then(|| (m80 - m20) / (t80 - t20))
    }
}

/// Opens the gate (at `sim`'s current time it is open already) and runs until the hopper
/// stops discharging for 0.1 s or `max_time` has passed, removing discharged grains.
pub fn discharge<L: ContactLaw<D2>>(
    sim: &mut Simulation<D2, L, Gear6<D2>>,
    max_time: f64,
) -> Result<Discharge, Error> {
    let mut out = Discharge::default();
    let (start, mut last) = (sim.time(), sim.time());
    while sim.time() < start + max_time && sim.time() < last + 0.1 && !sim.particles().is_empty() {
        sim.run_for(0.002)?;
        let p = sim.particles();
        let gone: Vec<(ParticleId, f64)> = (0..p.len())
            .filter(|&i| p.pos[i].y < -3.0)
            .map(|i| (p.id[i], p.mass[i]))
            .collect();
        for (id, mass) in gone {
            sim.remove(id)?;
            out.times.push(sim.time());
            out.masses.push(mass);
            last = sim.time();
        }
    }
    Ok(out)
}
// ANCHOR_END: discharge
