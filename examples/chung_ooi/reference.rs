//! Reference integration of the continuous contact laws for the Chung & Ooi (2011) impacts,
//! independent of the engine: one contact reduced to its normal overlap and its tangential
//! slip in the impact plane, integrated with a tiny fixed step (semi-implicit Euler,
//! first order) and the Coulomb limit applied as a projection (the reset onto the limit).
//! Shared by the `chung_ooi` example and `tests/chung_ooi.rs` (included by path).
//!
//! Reduction: body 1 (mass `m_1`, radius `R_1`, moment of inertia `I_1`) against body 2 or a
//! rigid plane. The overlap obeys `m_eff xi'' = -F_N(xi, xi')`; the slip of the contact
//! points along the tangent, `s = (v_1 - v_2) . t + R_1 w_1 + R_2 w_2` (z spins, tangent x,
//! normal y from 2 to 1), obeys `s' = F_T (1/m_1 + R_1^2/I_1 + 1/m_2 + R_2^2/I_2)` for the
//! tangential force `F_T t` on body 1, and the tangential impulse `J = int F_T dt` gives
//! every body's rebound velocity and spin (rigid-body impulse balance).

#![allow(dead_code)]

/// Normal force law (force; positive = repulsive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normal {
    /// `K sqrt(xi) (xi + (3/2) A xi')` (`Hertz`): `k` = `K` (force / length^(3/2)), `a` = `A`
    /// (time).
    Hertz {
        /// `K = (4/3) E* sqrt(R_eff)`.
        k: f64,
        /// Dissipative constant `A` (time).
        a: f64,
    },
    /// `k xi + m_eff gamma xi'` (`CundallStrack`, `PaperLaw`).
    Linear {
        /// Normal stiffness (force / length).
        k: f64,
        /// Normal damping rate (1 / time).
        gamma: f64,
    },
}

/// Tangential force law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tangential {
    /// Spring on the tangential displacement, `F_T = -k_t delta`, no damping.
    /// `kt` = `k_t` (force / length) or, with `mindlin`, `k_t = kt sqrt(xi)` and the
    /// displacement scaled by `sqrt(xi_old / xi)` when the overlap grows (`HertzMindlin`).
    Spring {
        /// `k_t` or `8 G* sqrt(R_eff)`.
        kt: f64,
        /// Mindlin stiffness `kt sqrt(xi)`.
        mindlin: bool,
    },
    /// Viscous friction `F_T = -c s` (`Hertz`, `PaperLaw`), `c` in mass / time.
    Viscous {
        /// `m_eff gamma_t`.
        c: f64,
    },
}

/// One contact reduced to overlap and slip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reduced {
    /// Effective mass of the normal motion (mass).
    pub m_eff: f64,
    /// Slip compliance `1/m_1 + R_1^2/I_1 + 1/m_2 + R_2^2/I_2` (1 / mass).
    pub slip_compliance: f64,
    /// Normal force law.
    pub normal: Normal,
    /// `F_N >= 0` (the contact ends when the overlap returns to 0 either way).
    pub clamped: bool,
    /// Tangential force law.
    pub tangential: Tangential,
    /// Coulomb coefficient.
    pub mu: f64,
}

/// What the reference integration returns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefOutcome {
    /// Normal restitution.
    pub e_n: f64,
    /// Contact time (time).
    pub t_contact: f64,
    /// Largest overlap (length).
    pub max_overlap: f64,
    /// Slip of the contact points after the contact (length / time).
    pub slip_out: f64,
    /// Tangential impulse on body 1 (momentum).
    pub impulse: f64,
}

impl Reduced {
    fn normal_force(&self, xi: f64, xi_dot: f64) -> f64 {
        let f = match self.normal {
            Normal::Hertz { k, a } => k * xi.sqrt() * (xi + 1.5 * a * xi_dot),
            Normal::Linear { k, gamma } => k * xi + self.m_eff * gamma * xi_dot,
        };
        if self.clamped {
            f.max(0.0)
        } else {
            f
        }
    }

    /// Elastic estimate of the contact time at approach speed `vn` (time).
    #[must_use]
    pub fn contact_time_estimate(&self, vn: f64) -> f64 {
        match self.normal {
            Normal::Hertz { k, .. } => {
                let xi_max = (1.25 * self.m_eff * vn * vn / k).powf(0.4);
                2.943_275_184_324_704_6 * xi_max / vn
            }
            Normal::Linear { k, .. } => std::f64::consts::PI * (self.m_eff / k).sqrt(),
        }
    }

    /// Integrates the contact from the touch (overlap 0, approach speed `vn > 0`, slip
    /// `slip`) with `steps` steps per estimated contact time.
    #[must_use]
    pub fn run(&self, vn: f64, slip: f64, steps: u32) -> RefOutcome {
        let h = self.contact_time_estimate(vn) / f64::from(steps);
        let (mut xi, mut xi_dot, mut s) = (0.0f64, vn, slip);
        let (mut delta, mut xi_old, mut impulse) = (0.0f64, 0.0f64, 0.0f64);
        let (mut t, mut xi_max) = (0.0f64, 0.0f64);
        loop {
            let f_n = if xi > 0.0 {
                self.normal_force(xi, xi_dot)
            } else {
                0.0
            };
            let cap = self.mu * f_n.abs();
            let f_t = match self.tangential {
                Tangential::Spring { kt, mindlin } => {
                    let k = if mindlin { kt * xi.max(0.0).sqrt() } else { kt };
                    if mindlin && xi > xi_old && xi_old > 0.0 {
                        delta *= (xi_old / xi).sqrt();
                    }
                    delta += s * h;
                    let mut f = -k * delta;
                    if f.abs() > cap {
                        // Projection onto the Coulomb limit.
                        f = cap.copysign(f);
                        delta = if k > 0.0 { -f / k } else { 0.0 };
                    }
                    f
                }
                Tangential::Viscous { c } => -(c * s.abs()).min(cap).copysign(s),
            };
            xi_old = xi.max(0.0);
            xi_dot -= f_n / self.m_eff * h;
            s += self.slip_compliance * f_t * h;
            impulse += f_t * h;
            let xi_new = xi + xi_dot * h;
            if xi_new <= 0.0 && t > 0.0 {
                t += h * xi / (xi - xi_new);
                break;
            }
            xi = xi_new;
            xi_max = xi_max.max(xi);
            t += h;
        }
        RefOutcome {
            e_n: -xi_dot / vn,
            t_contact: t,
            max_overlap: xi_max,
            slip_out: s,
            impulse,
        }
    }
}
