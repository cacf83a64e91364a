//! The particle store: structure-of-arrays columns with stable ids.
//!
//! Dense indices change when particles are removed (swap-remove); [`ParticleId`]s never do.
//! Every store that keeps per-particle state (integrators, pair lists) follows the same
//! swap-remove (`Particles::swap_remove`, crate-internal).

use crate::dim::{Dim, VectorOps};

/// The most particles a scene, a drum part or a grain count may ask for (10^8).
///
/// Ids and the pair list's indices are `u32`, so no store can exceed `u32::MAX`; the bound
/// sits well below that, where the memory of a store (about 260 bytes per particle in 2D
/// with its pair list, `docs/performance.md`) still fits one machine. Counts above it are
/// refused by name ([`ConfigError::TooMany`](crate::ConfigError::TooMany)) before anything
/// is allocated, instead of a capacity overflow or an out-of-memory abort.
pub const MAX_PARTICLES: usize = 100_000_000;

/// `Ok` when a particle of `radius` and `mass` has a finite, positive mass and moment of
/// inertia with finite inverses; else what was expected of the radius (a radius of 1e-300
/// has mass 0, one of 1e200 an infinite mass: both used to surface as a misnamed `dt` or
/// `gamma_n` error).
pub(crate) fn check_mass<D: Dim>(radius: f64, mass: f64) -> Result<(), &'static str> {
    let inertia = D::INERTIA_FACTOR * mass * radius * radius;
    let ok = |x: f64| x.is_finite() && x > 0.0 && (1.0 / x).is_finite();
    if ok(mass) && ok(inertia) {
        Ok(())
    } else {
        Err("a radius whose mass and moment of inertia (density x volume) are finite and > 0")
    }
}

/// [`ConfigError::TooMany`](crate::ConfigError::TooMany) when `count` exceeds
/// [`MAX_PARTICLES`].
pub(crate) fn check_count(what: &'static str, count: usize) -> Result<(), crate::ConfigError> {
    if count > MAX_PARTICLES {
        Err(crate::ConfigError::TooMany {
            what,
            count,
            limit: MAX_PARTICLES,
        })
    } else {
        Ok(())
    }
}

/// Stable particle identity, never reused within a simulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ParticleId(pub u32);

/// How a particle moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Kind {
    /// Integrated from forces and torques.
    #[default]
    Free,
    /// Kinematic: position and velocity are set by a motion law; infinite mass in contacts.
    Driven,
}

/// Per-particle flags (a small bit set).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Flags(pub u8);

impl Flags {
    /// Kinematic particle (see [`Kind::Driven`]).
    pub const DRIVEN: u8 = 1;
    /// The particle never breaks.
    pub const UNBREAKABLE: u8 = 2;

    /// `true` for driven (kinematic) particles.
    #[inline]
    #[must_use]
    pub fn is_driven(self) -> bool {
        self.0 & Self::DRIVEN != 0
    }
    /// `true` when the particle may break (free and not marked unbreakable).
    #[inline]
    #[must_use]
    pub fn is_breakable(self) -> bool {
        self.0 & (Self::DRIVEN | Self::UNBREAKABLE) == 0
    }
}

/// Description of one particle to add to a scene.
#[derive(Clone, Copy, Debug)]
pub struct ParticleSpec<D: Dim> {
    /// Centre position (length).
    pub position: D::Vector,
    /// Centre velocity (length / time).
    pub velocity: D::Vector,
    /// Angular velocity (rad / time; counter-clockwise positive in 2D).
    pub spin: D::Angular,
    /// Radius (length), > 0.
    pub radius: f64,
    /// Material index into the scene's material table (density).
    pub material: u16,
    /// Free or driven.
    pub kind: Kind,
    /// Excluded from breakage even when free.
    pub unbreakable: bool,
}

impl<D: Dim> ParticleSpec<D> {
    /// A free particle at rest, material 0.
    #[must_use]
    pub fn new(position: D::Vector, radius: f64) -> Self {
        Self {
            position,
            velocity: D::Vector::ZERO,
            spin: D::Angular::ZERO,
            radius,
            material: 0,
            kind: Kind::Free,
            unbreakable: false,
        }
    }
    /// Sets the velocity.
    #[must_use]
    pub fn with_velocity(mut self, v: D::Vector) -> Self {
        self.velocity = v;
        self
    }
    /// Sets the spin.
    #[must_use]
    pub fn with_spin(mut self, w: D::Angular) -> Self {
        self.spin = w;
        self
    }
    /// Sets the material index.
    #[must_use]
    pub fn with_material(mut self, m: u16) -> Self {
        self.material = m;
        self
    }
    /// Makes the particle driven (kinematic, unbreakable).
    #[must_use]
    pub fn driven(mut self) -> Self {
        self.kind = Kind::Driven;
        self
    }
    /// Marks the particle as unbreakable.
    #[must_use]
    pub fn unbreakable(mut self) -> Self {
        self.unbreakable = true;
        self
    }
}

/// Structure-of-arrays particle columns. Index `i` in every column is the same particle.
///
/// Columns are public for read access by observers and integrators; mutate through the
/// simulation's methods so that dependent stores stay aligned.
#[derive(Clone, Debug, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Particles<D: Dim> {
    /// Stable ids.
    pub id: Vec<ParticleId>,
    /// Positions (length).
    pub pos: Vec<D::Vector>,
    /// Velocities (length / time).
    pub vel: Vec<D::Vector>,
    /// Angular velocities (rad / time).
    pub spin: Vec<D::Angular>,
    /// Forces accumulated in the current step (mass length / time^2).
    pub force: Vec<D::Vector>,
    /// Torques accumulated in the current step.
    pub torque: Vec<D::Angular>,
    /// Radii (length).
    pub radius: Vec<f64>,
    /// Masses (mass units); physical mass also for driven particles.
    pub mass: Vec<f64>,
    /// Inverse masses; 0 for driven particles (infinite mass in contacts).
    pub inv_mass: Vec<f64>,
    /// Inverse moments of inertia; 0 for driven particles.
    pub inv_inertia: Vec<f64>,
    /// Material index.
    pub material: Vec<u16>,
    /// Flags (driven, unbreakable).
    pub flags: Vec<Flags>,
    /// Map id -> dense index (`u32::MAX` for removed ids).
    index_of: Vec<u32>,
}

impl<D: Dim> Particles<D> {
    /// Number of particles.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.id.len()
    }
    /// `true` when empty.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }
    /// Dense index of a live particle id.
    #[inline]
    #[must_use]
    pub fn index(&self, id: ParticleId) -> Option<usize> {
        self.index_of
            .get(id.0 as usize)
            .copied()
            .filter(|&i| i != u32::MAX)
            .map(|i| i as usize)
    }
    /// The id the next pushed particle will receive.
    #[must_use]
    pub fn next_id(&self) -> ParticleId {
        ParticleId(self.index_of.len() as u32)
    }

    /// Appends a particle with the given (already validated) mass; returns its id.
    pub(crate) fn push(&mut self, spec: &ParticleSpec<D>, mass: f64) -> ParticleId {
        let id = self.next_id();
        self.index_of.push(self.id.len() as u32);
        self.id.push(id);
        self.pos.push(spec.position);
        self.vel.push(spec.velocity);
        self.spin.push(spec.spin);
        self.force.push(D::Vector::ZERO);
        self.torque.push(D::Angular::ZERO);
        self.radius.push(spec.radius);
        self.mass.push(mass);
        let driven = spec.kind == Kind::Driven;
        self.inv_mass.push(if driven { 0.0 } else { 1.0 / mass });
        let inertia = D::INERTIA_FACTOR * mass * spec.radius * spec.radius;
        self.inv_inertia
            .push(if driven { 0.0 } else { 1.0 / inertia });
        self.material.push(spec.material);
        let mut f = 0u8;
        if driven {
            f |= Flags::DRIVEN;
        }
        if spec.unbreakable {
            f |= Flags::UNBREAKABLE;
        }
        self.flags.push(Flags(f));
        id
    }

    /// Removes the particle at dense index `i` by moving the last particle into its slot.
    /// Returns the removed id. Stores aligned with this one must do the same swap-remove.
    pub(crate) fn swap_remove(&mut self, i: usize) -> ParticleId {
        let removed = self.id[i];
        let last = self.len() - 1;
        let moved = self.id[last];
        self.id.swap_remove(i);
        self.pos.swap_remove(i);
        self.vel.swap_remove(i);
        self.spin.swap_remove(i);
        self.force.swap_remove(i);
        self.torque.swap_remove(i);
        self.radius.swap_remove(i);
        self.mass.swap_remove(i);
        self.inv_mass.swap_remove(i);
        self.inv_inertia.swap_remove(i);
        self.material.swap_remove(i);
        self.flags.swap_remove(i);
        self.index_of[removed.0 as usize] = u32::MAX;
        if i != last {
            self.index_of[moved.0 as usize] = i as u32;
        }
        removed
    }

    /// Total mass of free (non-driven) particles.
    #[must_use]
    pub fn free_mass(&self) -> f64 {
        self.mass
            .iter()
            .zip(&self.flags)
            .filter(|(_, f)| !f.is_driven())
            .map(|(m, _)| *m)
            .sum()
    }

    /// Total linear momentum of free particles.
    #[must_use]
    pub fn momentum(&self) -> D::Vector {
        let mut p = D::Vector::ZERO;
        for i in 0..self.len() {
            if !self.flags[i].is_driven() {
                p += self.vel[i] * self.mass[i];
            }
        }
        p
    }

    /// Total angular momentum (orbital about the origin plus spin) of free particles.
    #[must_use]
    pub fn angular_momentum(&self) -> D::Angular {
        let mut l = D::Angular::ZERO;
        for i in 0..self.len() {
            if !self.flags[i].is_driven() {
                let inertia = D::INERTIA_FACTOR * self.mass[i] * self.radius[i] * self.radius[i];
                l += D::cross(self.pos[i], self.vel[i] * self.mass[i]) + self.spin[i] * inertia;
            }
        }
        l
    }

    /// Kinetic energy (translation plus rotation) of free particles.
    #[must_use]
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.0;
        for i in 0..self.len() {
            if !self.flags[i].is_driven() {
                let inertia = D::INERTIA_FACTOR * self.mass[i] * self.radius[i] * self.radius[i];
                e += 0.5 * self.mass[i] * self.vel[i].length_squared()
                    + 0.5 * inertia * self.spin[i].length_squared();
            }
        }
        e
    }

    /// Heap memory held by the columns (bytes, by capacity).
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.id.capacity() * size_of::<ParticleId>()
            + (self.pos.capacity() + self.vel.capacity() + self.force.capacity())
                * size_of::<D::Vector>()
            + (self.spin.capacity() + self.torque.capacity()) * size_of::<D::Angular>()
            + (self.radius.capacity()
                + self.mass.capacity()
                + self.inv_mass.capacity()
                + self.inv_inertia.capacity())
                * size_of::<f64>()
            + self.material.capacity() * size_of::<u16>()
            + self.flags.capacity() * size_of::<Flags>()
            + self.index_of.capacity() * size_of::<u32>()
    }

    /// `true` when every particle's position, velocity, spin and force are finite.
    ///
    /// One pass that sums all components (vectorised): the sum is finite when every
    /// component is; a sum of finite values that overflows returns `false` although
    /// nothing is wrong, so callers that report an error scan for the culprit.
    #[must_use]
    pub fn all_finite(&self) -> bool {
        let mut sum = 0.0;
        for (((x, v), w), f) in self
            .pos
            .iter()
            .zip(&self.vel)
            .zip(&self.spin)
            .zip(&self.force)
        {
            sum += x.component_sum() + v.component_sum() + w.component_sum() + f.component_sum();
        }
        sum.is_finite()
    }

    /// Checks that the columns have one length and that the id map agrees with them (for a
    /// store read from a checkpoint); names the first inconsistency.
    #[cfg(feature = "serde")]
    pub(crate) fn check_consistent(&self) -> Result<(), &'static str> {
        let n = self.id.len();
        let lens = [
            self.pos.len(),
            self.vel.len(),
            self.spin.len(),
            self.force.len(),
            self.torque.len(),
            self.radius.len(),
            self.mass.len(),
            self.inv_mass.len(),
            self.inv_inertia.len(),
            self.material.len(),
            self.flags.len(),
        ];
        if lens.iter().any(|&l| l != n) || n > u32::MAX as usize {
            return Err("particle columns of different lengths");
        }
        for (i, id) in self.id.iter().enumerate() {
            if self.index_of.get(id.0 as usize) != Some(&(i as u32)) {
                return Err("particle id map disagrees with the id column");
            }
        }
        if self.index_of.iter().filter(|&&k| k != u32::MAX).count() != n {
            return Err("particle id map lists ids that are not in the store");
        }
        // As the builder validates: finite state, positive radii and masses.
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !self.all_finite()
            || !self.radius.iter().all(|&r| positive(r))
            || !self.mass.iter().all(|&m| positive(m))
        {
            return Err("particle state not finite, or a radius or mass not positive");
        }
        Ok(())
    }

    /// Number of free (integrated) particles.
    #[must_use]
    pub fn free_count(&self) -> usize {
        self.flags.iter().filter(|f| !f.is_driven()).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use glam::DVec2;

    #[test]
    fn swap_remove_keeps_ids_stable() {
        let mut p = Particles::<D2>::default();
        for k in 0..4 {
            p.push(&ParticleSpec::new(DVec2::new(k as f64, 0.0), 0.1), 1.0);
        }
        let removed = p.swap_remove(1);
        assert_eq!(removed, ParticleId(1));
        assert_eq!(p.len(), 3);
        assert_eq!(p.index(ParticleId(1)), None);
        assert_eq!(p.index(ParticleId(3)), Some(1));
        assert_eq!(p.pos[1], DVec2::new(3.0, 0.0));
        assert_eq!(p.next_id(), ParticleId(4));
    }
}
