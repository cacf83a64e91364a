//! The paper's contact law (Buchholtz, Freund & Pöschel 2000, Eq. 4-5).

use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale};
use crate::dim::Dim;
use crate::error::{non_negative, positive, ConfigError};

/// Whether the normal force may become attractive (MODEL.md section 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum NormalMode {
    /// The paper's law as printed: `F_N = Y xi - m_eff gamma_N (v_ij . n)` for every
    /// `xi > 0`, so the dashpot makes `F_N` attractive just before separation.
    /// Head-on: `t_c = pi / omega`, `e_n = exp(-beta t_c)`.
    #[default]
    Literal,
    /// `F_N` clamped at 0 (LAMMPS `limit_damping`): contact effectively ends when `F_N`
    /// returns to 0. Head-on: `t_c = (pi - 2 atan(beta / omega)) / omega`,
    /// `e_n = exp(-beta t_c)` (Schwager & Pöschel 2007).
    Clamped,
}

impl NormalMode {
    /// The normal force `f_n` (force) after this mode's handling: unchanged for
    /// [`NormalMode::Literal`], `max(f_n, 0)` for [`NormalMode::Clamped`].
    #[inline]
    pub(super) fn apply(self, f_n: f64) -> f64 {
        // One comparison against a floor of -inf or 0 (a single `maxsd`); NaN stays NaN
        // (the comparison is false).
        let floor = match self {
            Self::Literal => f64::NEG_INFINITY,
            Self::Clamped => 0.0,
        };
        if f_n < floor {
            floor
        } else {
            f_n
        }
    }

    /// Time scales of the linear spring-dashpot head-on contact (stiffness `Y`, force /
    /// length; damping rate `gamma_N`, 1 / time) for effective mass `m_eff`: the closed-form
    /// contact time of this mode and `omega0 = sqrt(Y / m_eff)`.
    pub(super) fn linear_timescale(
        self,
        stiffness: f64,
        gamma_n: f64,
        m_eff: f64,
    ) -> ContactTimescale {
        let contact_time = match self {
            Self::Literal => super::closed_form::contact_time_literal(stiffness, gamma_n, m_eff),
            Self::Clamped => super::closed_form::contact_time_clamped(stiffness, gamma_n, m_eff),
        };
        ContactTimescale {
            contact_time,
            omega0: (stiffness / m_eff).sqrt(),
        }
    }
}

/// Linear spring-dashpot normal force with viscous tangential friction capped by Coulomb
/// (Eq. 4-5 with the sign conventions of MODEL.md section 1):
///
/// - `F_N = Y xi - m_eff gamma_N (v_ij . n)` (Eq. 4), optionally clamped at 0;
/// - `F_T = -v_t / |v_t| min(m_eff gamma_T |v_t|, mu |F_N|)` (Eq. 5), against the slip.
///
/// Without a tangential spring this law never sticks: the slip decays towards zero but does
/// not reach it, so rolling without slip is only approached (creep).
///
/// Units: `stiffness` Y in force / length (g s^-2 in the paper's CGS), damping rates
/// `gamma_n`, `gamma_t` in 1 / time, `mu` dimensionless.
///
/// # Examples
/// ```
/// use grist::prelude::*;
/// let law = PaperLaw::default(); // the paper's CGS parameters
/// let m_eff = 0.5 * 2.5 * std::f64::consts::PI * 0.1f64.powi(2); // two disks R = 0.1 cm
/// let e = grist::contact::closed_form::restitution_literal(law.stiffness, law.gamma_n, m_eff);
/// // beta = 400 s^-1, omega = sqrt(Y / m_eff - beta^2): e = exp(-beta pi / omega) = 0.9157
/// assert!((e - 0.9157).abs() < 1e-3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PaperLaw {
    /// Normal stiffness `Y` (force / length). Paper: 8e6 g s^-2.
    pub stiffness: f64,
    /// Normal damping rate `gamma_N` (1 / time). Paper: 800 s^-1.
    pub gamma_n: f64,
    /// Tangential damping rate `gamma_T` (1 / time). Paper: 3000 s^-1.
    pub gamma_t: f64,
    /// Coulomb friction coefficient `mu`. Paper: 0.5.
    pub mu: f64,
    /// Attractive-dashpot handling.
    pub normal_mode: NormalMode,
}

impl Default for PaperLaw {
    /// The paper's parameters in CGS units, literal (unclamped) normal force.
    fn default() -> Self {
        Self {
            stiffness: 8.0e6,
            gamma_n: 800.0,
            gamma_t: 3000.0,
            mu: 0.5,
            normal_mode: NormalMode::Literal,
        }
    }
}

impl PaperLaw {
    /// Sets the normal mode.
    #[must_use]
    pub fn with_normal_mode(mut self, mode: NormalMode) -> Self {
        self.normal_mode = mode;
        self
    }
    /// The elastic variant: `gamma_N = gamma_T = 0` (no dissipation, no friction force).
    #[must_use]
    pub fn elastic(stiffness: f64) -> Self {
        Self {
            stiffness,
            gamma_n: 0.0,
            gamma_t: 0.0,
            mu: 0.0,
            normal_mode: NormalMode::Literal,
        }
    }
}

impl<D: Dim> ContactLaw<D> for PaperLaw {
    type History = ();

    #[inline]
    fn force(&self, g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
        let f_n = self
            .normal_mode
            .apply(self.stiffness * g.overlap - g.m_eff * self.gamma_n * g.normal_velocity);
        let ft = D::capped_viscous(
            g.slip,
            g.normal,
            g.m_eff * self.gamma_t,
            self.mu * f_n.abs(),
        );
        ContactForce {
            normal: f_n,
            tangential: ft,
        }
    }

    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        self.normal_mode
            .linear_timescale(self.stiffness, self.gamma_n, m_eff)
    }

    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, _h: &()) -> f64 {
        0.5 * self.stiffness * g.overlap * g.overlap
    }

    fn friction_coefficient(&self) -> Option<f64> {
        Some(self.mu)
    }

    fn damping_rates(&self) -> [f64; 2] {
        [self.gamma_n, (1.0 + 1.0 / D::INERTIA_FACTOR) * self.gamma_t]
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive("stiffness", self.stiffness)?;
        non_negative("gamma_n", self.gamma_n)?;
        non_negative("gamma_t", self.gamma_t)?;
        non_negative("mu", self.mu)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::pair_geometry;
    use crate::dim::D2;
    use glam::DVec2;

    fn geom(vi: DVec2, wi: f64) -> ContactGeometry<D2> {
        pair_geometry::<D2>(
            (DVec2::new(0.0, 0.19), DVec2::ZERO),
            (vi, DVec2::ZERO),
            (wi, 0.0),
            (0.1, 0.1),
            (1.0, 1.0),
            1e-6,
        )
        .unwrap()
    }

    #[test]
    fn normal_force_is_spring_plus_dashpot() {
        let law = PaperLaw::default();
        let g = geom(DVec2::new(0.0, -10.0), 0.0);
        let f = <PaperLaw as ContactLaw<D2>>::force(&law, &g, &mut ());
        let expect = 8.0e6 * 0.01 + 0.5 * 800.0 * 10.0;
        assert!((f.normal - expect).abs() < 1e-6 * expect);
        assert_eq!(f.tangential, DVec2::ZERO);
    }

    #[test]
    fn clamped_mode_never_attracts() {
        let law = PaperLaw::default().with_normal_mode(NormalMode::Clamped);
        // Separating fast with small overlap: the literal dashpot would attract.
        let g = geom(DVec2::new(0.0, 1.0e4), 0.0);
        let f = <PaperLaw as ContactLaw<D2>>::force(&law, &g, &mut ());
        assert_eq!(f.normal, 0.0);
        let lit = <PaperLaw as ContactLaw<D2>>::force(&PaperLaw::default(), &g, &mut ());
        assert!(lit.normal < 0.0);
    }

    #[test]
    fn tangential_opposes_slip_and_is_capped() {
        let law = PaperLaw::default();
        // Sliding fast to +x: Coulomb cap applies.
        let g = geom(DVec2::new(100.0, 0.0), 0.0);
        let f = <PaperLaw as ContactLaw<D2>>::force(&law, &g, &mut ());
        assert!(f.tangential.x < 0.0);
        assert!((f.tangential.length() - 0.5 * f.normal.abs()).abs() < 1e-9);
        // Slow slip: viscous.
        let g = geom(DVec2::new(1e-3, 0.0), 0.0);
        let f = <PaperLaw as ContactLaw<D2>>::force(&law, &g, &mut ());
        assert!((f.tangential.x + 0.5 * 3000.0 * 1e-3).abs() < 1e-12);
    }
}
