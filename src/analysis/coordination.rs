//! Coordination number: contacts per free particle (grain), from a frame's contact list.
//!
//! Every contact of the frame counts once for each free particle it touches: a grain-grain
//! contact for both grains, a contact with a wall or a driven particle (rim, lifters) for
//! the grain alone. Driven particles are not counted as particles. Rattlers, the grains with
//! fewer than two contacts (which carry no load in a static packing), are counted
//! separately, as is customary (e.g. O'Hern et al. 2003), and the mean without them is given
//! beside the mean over all grains.
//!
//! ```
//! use grist::analysis::Coordination;
//! use grist::frame::{Frame, FrameContact, Partner};
//! use grist::particles::Flags;
//! use grist::D2;
//! use glam::DVec2;
//!
//! // Three grains in a row on a wall: 0-1, 1-2 and 0-wall.
//! let mut f = Frame::<D2>::default();
//! f.positions = vec![DVec2::ZERO, DVec2::X, 2.0 * DVec2::X];
//! f.flags = vec![Flags::default(); 3];
//! f.contacts = vec![
//!     FrameContact::new(0, Partner::Particle(1), 1.0),
//!     FrameContact::new(1, Partner::Particle(2), 1.0),
//!     FrameContact::new(0, Partner::Wall(0), 1.0),
//! ];
//! let z = Coordination::from_frame(&f);
//! assert_eq!(z.per_particle, vec![2, 2, 1]);
//! assert_eq!(z.histogram, vec![0, 1, 2]);
//! assert_eq!(z.rattlers, 1);
//! assert!((z.mean - 5.0 / 3.0).abs() < 1e-15);
//! assert_eq!(z.mean_without_rattlers, Some(2.0));
//! ```

use crate::dim::Dim;
use crate::frame::{Frame, Partner};

/// Fewest contacts of a grain that is not a rattler.
pub const RATTLER_BELOW: u32 = 2;

/// Coordination numbers of a frame's free particles (see the [module docs](self)).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Coordination {
    /// Contacts of every particle of the frame, by frame index (0 for driven particles).
    pub per_particle: Vec<u32>,
    /// `histogram[k]`: number of free particles with exactly `k` contacts.
    pub histogram: Vec<usize>,
    /// Number of free particles.
    pub free: usize,
    /// Free particles with fewer than [`RATTLER_BELOW`] (2) contacts.
    pub rattlers: usize,
    /// Mean contacts per free particle (0 without free particles).
    pub mean: f64,
    /// Mean contacts per free particle that is not a rattler; `None` when all are.
    pub mean_without_rattlers: Option<f64>,
}

impl Coordination {
    /// Counts the contacts of every free particle of `frame` (contacts naming a particle
    /// index outside the frame are ignored).
    #[must_use]
    pub fn from_frame<D: Dim>(frame: &Frame<D>) -> Self {
        let n = frame.positions.len();
        let free = |i: usize| i < n && !frame.flags.get(i).is_some_and(|f| f.is_driven());
        let mut per_particle = vec![0u32; n];
        for c in &frame.contacts {
            if free(c.a) {
                per_particle[c.a] += 1;
            }
            if let Partner::Particle(j) = c.b {
                if free(j) {
                    per_particle[j] += 1;
                }
            }
        }
        let mut z = Self {
            per_particle,
            ..Self::default()
        };
        let (mut sum, mut sum_loaded) = (0u64, 0u64);
        let counts = z.per_particle.iter().enumerate().filter(|&(i, _)| free(i));
        for k in counts.map(|(_, &k)| k) {
            if z.histogram.len() <= k as usize {
                z.histogram.resize(k as usize + 1, 0);
            }
            z.histogram[k as usize] += 1;
            z.free += 1;
            sum += u64::from(k);
            if k < RATTLER_BELOW {
                z.rattlers += 1;
            } else {
                sum_loaded += u64::from(k);
            }
        }
        if z.free > 0 {
            z.mean = sum as f64 / z.free as f64;
        }
        let loaded = z.free - z.rattlers;
        z.mean_without_rattlers = (loaded > 0).then(|| sum_loaded as f64 / loaded as f64);
        z
    }
}
