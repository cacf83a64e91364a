//! The twin-fragment transient (Eq. 19-20) and the per-contact state of the Weibull model.

use crate::contact::{ContactForce, ContactGeometry};
use crate::dim::{Dim, VectorOps};
use crate::error::{non_negative, positive, ConfigError};

/// Per-contact state of [`WeibullBreakage`](super::WeibullBreakage), kept in the pair list
/// (and in wall contacts) and reset to `Default` when the contact opens.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BreakPairState {
    /// Largest normal force this contact has reached so far (force units).
    pub peak: f64,
    /// `true` while the pair are fragments of one break (or inherited that relation from a
    /// broken twin) that have not yet separated completely: Eq. 19-20 apply.
    pub twin: bool,
    /// Reference centre distance for the twin compression `xi*` (length); negative until
    /// the first evaluation after the break.
    pub reference: f64,
}

impl BreakPairState {
    /// The state seeded for two fresh twin fragments.
    #[must_use]
    pub fn fresh_twin() -> Self {
        Self {
            peak: 0.0,
            twin: true,
            reference: -1.0,
        }
    }
}

/// How the compression `xi*` of Eq. 19 is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TwinCompression {
    /// Eq. 20 as printed: `xi*(k) = |r_ij(k-1)| - |r_ij(k)|`, the compression during the last
    /// step. `Y xi*` is then about `Y |v_n| dt`, i.e. an extra dashpot whose strength scales
    /// with `dt`.
    #[default]
    LastStep,
    /// `xi* = d_max - |r_ij(k)|` with `d_max` the widest centre distance reached since the
    /// break: the pair resists compression beyond its most separated state like a standard
    /// contact (a ratchet), independent of `dt`. Not the paper's; offered for scenes under
    /// load (gravity), where the literal form lets loaded twins sink into each other.
    SinceWidest,
}

/// Parameters of the twin transient of Eq. 19-20: until their first complete separation,
/// the normal force between the two fragments of one break is
/// `F_N = Y xi* - m_eff gamma_N (v_ij . n)` while they approach (`v_ij . n < 0`), else the
/// small constant repulsion `epsilon`. The tangential force between twins is set to zero
/// (the law's Coulomb cap would be set by the artificial overlap). Contacts of the
/// fragments with anybody else are never modified. `stiffness` and `gamma_n` should equal
/// the contact law's `Y` and `gamma_N`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TwinTransient {
    /// `Y` of Eq. 19 (force / length; paper 8e6 g s^-2).
    pub stiffness: f64,
    /// `gamma_N` of Eq. 19 (1 / time; paper 800 s^-1).
    pub gamma_n: f64,
    /// The constant repulsion `epsilon` (force units, >= 0).
    pub epsilon: f64,
    /// Measure of the compression `xi*`.
    pub compression: TwinCompression,
}

/// Default `epsilon` in CGS (dyn): 0.1 dyn. The work it does on a separating pair is at most
/// `epsilon` times the initial overlap (< 0.83 R), 0.008 erg for `R = 0.1 cm`, i.e. 0.2 % of
/// the kinetic energy of one such grain at 10 cm/s (3.9 erg); see `docs/breakage.md`.
pub const DEFAULT_EPSILON_CGS: f64 = 0.1;

impl TwinTransient {
    /// The paper's `Y`, `gamma_N` (CGS) with [`DEFAULT_EPSILON_CGS`] and the literal Eq. 20.
    #[must_use]
    pub fn paper_cgs() -> Self {
        Self {
            stiffness: 8.0e6,
            gamma_n: 800.0,
            epsilon: DEFAULT_EPSILON_CGS,
            compression: TwinCompression::LastStep,
        }
    }

    /// The transient with `Y` and `gamma_N` taken from the scene's [`PaperLaw`] (so Eq. 19
    /// resists compression like that law), [`DEFAULT_EPSILON_CGS`] and the literal Eq. 20.
    ///
    /// [`PaperLaw`]: crate::contact::PaperLaw
    #[must_use]
    pub fn for_law(law: &crate::contact::PaperLaw) -> Self {
        Self {
            stiffness: law.stiffness,
            gamma_n: law.gamma_n,
            ..Self::paper_cgs()
        }
    }

    /// Sets `epsilon` (force units).
    #[must_use]
    pub fn with_epsilon(mut self, epsilon: f64) -> Self {
        self.epsilon = epsilon;
        self
    }

    /// Sets the compression measure.
    #[must_use]
    pub fn with_compression(mut self, compression: TwinCompression) -> Self {
        self.compression = compression;
        self
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] named `twin stiffness` (not > 0), `twin gamma_n` or
    /// `twin epsilon` (negative or not finite).
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("twin stiffness", self.stiffness)?;
        non_negative("twin gamma_n", self.gamma_n)?;
        non_negative("twin epsilon", self.epsilon)
    }

    /// Replaces the force of a twin pair by Eq. 19 and updates the reference distance.
    #[inline]
    pub fn apply<D: Dim>(
        &self,
        state: &mut BreakPairState,
        g: &ContactGeometry<D>,
        force: &mut ContactForce<D>,
    ) {
        let dist = g.radius_i + g.radius_j - g.overlap;
        let reference = if state.reference < 0.0 {
            dist
        } else {
            state.reference
        };
        let xi_star = reference - dist;
        state.reference = match self.compression {
            TwinCompression::LastStep => dist,
            TwinCompression::SinceWidest => reference.max(dist),
        };
        force.normal = if g.normal_velocity < 0.0 {
            self.stiffness * xi_star - g.m_eff * self.gamma_n * g.normal_velocity
        } else {
            self.epsilon
        };
        force.tangential = D::Vector::ZERO;
    }
}

impl Default for TwinTransient {
    /// [`TwinTransient::paper_cgs`].
    fn default() -> Self {
        Self::paper_cgs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use glam::DVec2;

    fn geometry(dist: f64, vn: f64) -> ContactGeometry<D2> {
        ContactGeometry {
            normal: DVec2::X,
            overlap: 0.06 + 0.08 - dist,
            normal_velocity: vn,
            slip: DVec2::new(0.0, 3.0),
            m_eff: 0.01,
            radius_i: 0.06,
            radius_j: 0.08,
            dt: 1e-6,
        }
    }

    #[test]
    fn eq19_branches_and_eq20_compression() {
        let tw = TwinTransient::paper_cgs().with_epsilon(0.5);
        let mut st = BreakPairState::fresh_twin();
        let mut f = ContactForce {
            normal: 1e9,
            tangential: DVec2::new(0.0, 7.0),
        };
        // First evaluation: separating -> epsilon, no tangential force, reference stored.
        tw.apply(&mut st, &geometry(0.05, 0.2), &mut f);
        assert_eq!(f.normal, 0.5);
        assert_eq!(f.tangential, DVec2::ZERO);
        assert!((st.reference - 0.05).abs() < 1e-15);
        // Approaching by 1e-6 during the last step: F = Y xi* - m gamma v_n.
        tw.apply(&mut st, &geometry(0.05 - 1e-6, -0.3), &mut f);
        let expected = 8e6 * 1e-6 + 0.01 * 800.0 * 0.3;
        assert!(
            (f.normal - expected).abs() < 1e-9 * expected,
            "{}",
            f.normal
        );
        // Eq. 20 measures only the last step: another 1e-6 gives the same elastic part.
        tw.apply(&mut st, &geometry(0.05 - 2e-6, -0.3), &mut f);
        assert!((f.normal - expected).abs() < 1e-9 * expected);
        // The ratchet measures from the widest distance: 2e-6 of compression.
        let tw2 = tw.with_compression(TwinCompression::SinceWidest);
        let mut st2 = BreakPairState::fresh_twin();
        tw2.apply(&mut st2, &geometry(0.05, 0.2), &mut f);
        tw2.apply(&mut st2, &geometry(0.05 - 1e-6, -0.3), &mut f);
        tw2.apply(&mut st2, &geometry(0.05 - 2e-6, -0.3), &mut f);
        let expected2 = 8e6 * 2e-6 + 0.01 * 800.0 * 0.3;
        assert!(
            (f.normal - expected2).abs() < 1e-9 * expected2,
            "{}",
            f.normal
        );
    }

    #[test]
    fn for_law_copies_stiffness_and_damping() {
        let law = crate::contact::PaperLaw {
            stiffness: 3e5,
            gamma_n: 120.0,
            ..crate::contact::PaperLaw::default()
        };
        let tw = TwinTransient::for_law(&law);
        assert_eq!((tw.stiffness, tw.gamma_n), (3e5, 120.0));
        assert_eq!(tw.epsilon, DEFAULT_EPSILON_CGS);
    }

    #[test]
    fn bad_twin_parameters_are_named() {
        let base = TwinTransient::paper_cgs();
        let cases = [
            (
                TwinTransient {
                    stiffness: 0.0,
                    ..base
                },
                "twin stiffness",
            ),
            (
                TwinTransient {
                    gamma_n: -1.0,
                    ..base
                },
                "twin gamma_n",
            ),
            (base.with_epsilon(-0.1), "twin epsilon"),
            (base.with_epsilon(f64::NAN), "twin epsilon"),
        ];
        for (tw, name) in cases {
            match tw.validate() {
                Err(ConfigError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("expected {name}, got {other:?}"),
            }
        }
    }
}
