//! The two readings of the paper's fracture decision, and the per-particle book that reading
//! (a) needs.
//!
//! The paper says (Fig. 1 caption) "we evaluated only the maximum of all exerted forces to
//! compute the fracture probability P(R, W_m)" and (section 2.2) "as a function of the
//! particle's size and the maximum of all acting normal forces F^N, and actually decide the
//! question of breakage by subsequently drawing a random number for each of the contact
//! sites". Two readings:
//!
//! - [`DecisionRule::PerContact`] (the default, reading (b)): each contact site is a stress
//!   source with its own draw at its own peak force. A contact keeps the largest normal force
//!   it reached; when its force rises from `F_peak` to `F`, the grain breaks with
//!   `1 - exp(-(S(F) - S(F_peak)))`. A grain under `k` contacts has `k` chances.
//! - [`DecisionRule::PerParticleMax`] (reading (a)): one draw per grain at the largest of the
//!   normal forces acting on it at once, `F_i(t) = max_j F_N,ij(t)`. The grain keeps the
//!   largest `F_i` of its current loading episode and draws the same conditional probability
//!   whenever `F_i` rises above it. The episode ends, and the peak returns to 0, when the
//!   grain carries no compressive contact (`F_i = 0`): a grain in flight between impacts
//!   starts each impact afresh, while a grain that stays in the bed keeps the memory of the
//!   largest load it survived (a proof load, as in a Weibull solid).
//!
//! Both are independent of the time step: the probability to break during an episode whose
//! force reaches `F_max` is `P(R, F_max)` however finely the force history is sampled.

use crate::particles::ParticleId;
use std::collections::HashMap;

/// Which reading of the paper's fracture rule decides breakage. See the
/// [module docs](self).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DecisionRule {
    /// Reading (b): one draw per contact site at its own peak force (default).
    #[default]
    PerContact,
    /// Reading (a): one draw per particle at the largest force acting on it at once.
    PerParticleMax,
}

impl DecisionRule {
    /// Name as used on command lines (`contact`, `particle`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::PerContact => "contact",
            Self::PerParticleMax => "particle",
        }
    }
    /// The rule of a [`Self::name`], if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "contact" | "per-contact" => Some(Self::PerContact),
            "particle" | "per-particle" | "max" => Some(Self::PerParticleMax),
            _ => None,
        }
    }
}

/// Per-particle peaks of reading (a), aligned with the particle columns and re-aligned by id
/// after scene edits (fractures, removals, insertions), which reorder the columns.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct ParticlePeaks {
    ids: Vec<ParticleId>,
    peaks: Vec<f64>,
}

impl ParticlePeaks {
    /// Aligns the book with the particles' `ids`: a particle keeps its peak across a
    /// reordering, a new particle starts at 0. Costs one comparison per particle when
    /// nothing changed.
    pub(crate) fn align(&mut self, ids: &[ParticleId]) {
        if self.ids == ids {
            return;
        }
        let old: HashMap<ParticleId, f64> = self
            .ids
            .iter()
            .copied()
            .zip(self.peaks.iter().copied())
            .collect();
        self.ids = ids.to_vec();
        self.peaks = ids
            .iter()
            .map(|id| old.get(id).copied().unwrap_or(0.0))
            .collect();
    }

    /// The peaks, one per particle index (after [`Self::align`]).
    pub(crate) fn peaks_mut(&mut self) -> &mut [f64] {
        &mut self.peaks
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for r in [DecisionRule::PerContact, DecisionRule::PerParticleMax] {
            assert_eq!(DecisionRule::from_name(r.name()), Some(r));
        }
        assert_eq!(DecisionRule::from_name("sometimes"), None);
        assert_eq!(DecisionRule::default(), DecisionRule::PerContact);
    }

    #[test]
    fn peaks_follow_ids_across_reordering() {
        let mut book = ParticlePeaks::default();
        book.align(&[ParticleId(0), ParticleId(1), ParticleId(2)]);
        book.peaks_mut().copy_from_slice(&[10.0, 20.0, 30.0]);
        // Particle 1 broke: swap-removed, two fragments appended.
        book.align(&[ParticleId(0), ParticleId(2), ParticleId(7), ParticleId(8)]);
        assert_eq!(book.peaks_mut(), &[10.0, 30.0, 0.0, 0.0]);
    }
}
