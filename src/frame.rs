//! A frame: the plain data observers need, decoupled from the simulation.
//!
//! [`crate::Simulation::frame`] hands one out; frames can also be built by hand (tests) or
//! from another code's dump, so every analysis runs on any source.

use crate::dim::{Dim, VectorOps};
use crate::particles::{Flags, ParticleId};

/// The partner of a contact in a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Partner {
    /// Another particle (index into the frame's particle columns).
    Particle(usize),
    /// An analytic wall (index into the simulation's wall list).
    Wall(usize),
}

/// One contact in a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameContact<D: Dim> {
    /// Index of the first particle in the frame.
    pub a: usize,
    /// The partner.
    pub b: Partner,
    /// Unit normal from `b` to `a`.
    pub normal: D::Vector,
    /// Overlap (length).
    pub overlap: f64,
    /// Normal force on `a` (positive = repulsive; force units).
    pub normal_force: f64,
    /// Tangential force on `a` (force units).
    pub tangential_force: D::Vector,
}

impl<D: Dim> FrameContact<D> {
    /// A contact as the analysis reads it: particle `a`, its partner `b` and the normal
    /// force on `a` (force units, positive = repulsive). The normal, overlap and tangential
    /// force are zero (the pressure, chain and coordination analyses never read them); set
    /// them with [`Self::with_normal`], [`Self::with_overlap`] and
    /// [`Self::with_tangential_force`] where another reader needs them.
    ///
    /// ```
    /// use grist::frame::{FrameContact, Partner};
    /// use grist::D2;
    /// let c = FrameContact::<D2>::new(0, Partner::Particle(1), 1500.0);
    /// assert_eq!(c.normal_force, 1500.0);
    /// ```
    #[must_use]
    pub fn new(a: usize, b: Partner, normal_force: f64) -> Self {
        Self {
            a,
            b,
            normal: D::Vector::ZERO,
            overlap: 0.0,
            normal_force,
            tangential_force: D::Vector::ZERO,
        }
    }
    /// Sets the unit normal from `b` to `a`.
    #[must_use]
    pub fn with_normal(mut self, normal: D::Vector) -> Self {
        self.normal = normal;
        self
    }
    /// Sets the overlap (length).
    #[must_use]
    pub fn with_overlap(mut self, overlap: f64) -> Self {
        self.overlap = overlap;
        self
    }
    /// Sets the tangential force on `a` (force units).
    #[must_use]
    pub fn with_tangential_force(mut self, force: D::Vector) -> Self {
        self.tangential_force = force;
        self
    }
}

/// A snapshot of particles and contacts.
#[derive(Clone, Debug, Default)]
pub struct Frame<D: Dim> {
    /// Simulated time (time).
    pub time: f64,
    /// Particle ids.
    pub ids: Vec<ParticleId>,
    /// Positions (length).
    pub positions: Vec<D::Vector>,
    /// Velocities (length / time).
    pub velocities: Vec<D::Vector>,
    /// Spins (rad / time).
    pub spins: Vec<D::Angular>,
    /// Radii (length).
    pub radii: Vec<f64>,
    /// Masses (mass).
    pub masses: Vec<f64>,
    /// Flags (driven, unbreakable).
    pub flags: Vec<Flags>,
    /// Touching contacts.
    pub contacts: Vec<FrameContact<D>>,
}
