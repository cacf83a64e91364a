//! Local pressure `P_i = sum_j F_N,ij` (Eq. 21) and the maximal normal force per particle.

use crate::dim::Dim;
use crate::frame::{Frame, Partner};

/// Which contacts of a frame enter the per-particle sums.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PressureOptions {
    /// Include contacts with analytic walls ([`Partner::Wall`]). Default `true`: a grain
    /// pressed against a smooth drum wall feels that force as much as one pressed against
    /// a rim particle, and the paper's rim is made of particles that do count.
    pub include_walls: bool,
}

impl Default for PressureOptions {
    fn default() -> Self {
        Self {
            include_walls: true,
        }
    }
}

/// Per-particle contact-force sums of one frame, indexed like the frame's particle columns.
///
/// Each contact of [`Frame::contacts`] must be listed once (as the simulation's frames
/// do); its normal force counts for both partners (action = reaction).
///
/// The sum is Eq. 21 literally: with the paper's unclamped dashpot a separating contact
/// can carry a slightly negative (attractive) `F_N`, which then lowers `P_i` a little.
/// The pressure has force units (g cm s^-2 in the paper's units; see its note 45).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pressures {
    /// Local pressure `P_i = sum_j F_N,ij` (Eq. 21; force units).
    pub pressure: Vec<f64>,
    /// Largest normal force `max_j F_N,ij` on each particle (force units); 0 for a
    /// particle without a repulsive contact. Fig. 4 colours by this.
    pub max_normal_force: Vec<f64>,
    /// Number of contacts of each particle that entered the sums.
    pub contacts: Vec<u32>,
}

impl Pressures {
    /// Computes the sums of `frame` with the default options.
    ///
    /// ```
    /// use grist::analysis::Pressures;
    /// use grist::frame::{Frame, FrameContact, Partner};
    /// use grist::D2;
    /// use glam::DVec2;
    ///
    /// let mut f = Frame::<D2>::default();
    /// f.positions = vec![DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)];
    /// f.radii = vec![0.5; 3];
    /// let c = |a, b, force| FrameContact::<D2> {
    ///     a, b: Partner::Particle(b), normal: -DVec2::X, overlap: 0.0,
    ///     normal_force: force, tangential_force: DVec2::ZERO,
    /// };
    /// f.contacts = vec![c(0, 1, 3.0), c(1, 2, 5.0)];
    /// let p = Pressures::from_frame(&f);
    /// assert_eq!(p.pressure, vec![3.0, 8.0, 5.0]);
    /// assert_eq!(p.max_normal_force, vec![3.0, 5.0, 5.0]);
    /// ```
    #[must_use]
    pub fn from_frame<D: Dim>(frame: &Frame<D>) -> Self {
        let mut p = Self::default();
        p.compute_into(frame, PressureOptions::default());
        p
    }

    /// Recomputes the sums of `frame` in place, reusing the allocations.
    pub fn compute_into<D: Dim>(&mut self, frame: &Frame<D>, options: PressureOptions) {
        let n = frame.positions.len();
        for v in [&mut self.pressure, &mut self.max_normal_force] {
            v.clear();
            v.resize(n, 0.0);
        }
        self.contacts.clear();
        self.contacts.resize(n, 0);
        for c in &frame.contacts {
            let f = c.normal_force;
            let mut add = |i: usize| {
                if i < n {
                    self.pressure[i] += f;
                    self.max_normal_force[i] = self.max_normal_force[i].max(f);
                    self.contacts[i] += 1;
                }
            };
            match c.b {
                Partner::Particle(j) => {
                    add(c.a);
                    add(j);
                }
                Partner::Wall(_) => {
                    if options.include_walls {
                        add(c.a);
                    }
                }
            }
        }
    }

    /// Number of particles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.pressure.len()
    }

    /// `true` when there are no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pressure.is_empty()
    }
}
