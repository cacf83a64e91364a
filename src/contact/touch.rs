//! Resolving the touch and release of a contact inside the time step
//! ([`TouchResolved`]).

use super::{ContactForce, ContactGeometry, ContactLaw, ContactTimescale, RollingKinematics};
use crate::dim::{Dim, VectorOps};
use crate::error::ConfigError;

/// A contact-law wrapper that lifts the order of convergence of dissipative contacts
/// above first order by accounting for the part of the step in which the contact was
/// actually closed (see `docs/accuracy.md`).
///
/// # Why
/// The dashpot (Eq. 4) makes the normal force jump from 0 to `-m_eff gamma_N (v . n)` when
/// two particles first touch, and (for [`super::NormalMode::Literal`]) from an attractive
/// value back to 0 when they separate. A fixed-step integrator samples the force on the
/// step grid and treats a jump between two samples as if it happened at a fixed place
/// inside the step (the *sample lag* `lambda`, [`Integrator::jump_lag`]: 1/2 for velocity
/// Verlet and Gear 6, 0 for semi-implicit Euler). The true jump happens at a random place,
/// so each contact receives a wrong impulse of order `F_jump h`: the error of `e_n` and of
/// the rebound velocities is first order in `h` whatever the integrator's order.
///
/// # What it does
/// - At the **first evaluation** of a contact (its history is fresh) with approach
///   velocity `v_n < 0`, the time since touch is estimated from the overlap,
///   `s h = xi / |v_n|` (clamped to `[0, h]`), and the force `F_0` the law gives at the
///   same velocities but zero overlap (the jump value: dashpot and the friction it
///   carries) is added with the weight `s - lambda`. The integrator then delivers the
///   impulse of a jump at the estimated touch time.
/// - At the **last evaluation** before a predicted release (`v_n > 0` and
///   `xi < v_n h`), the release fraction `s' = xi / (v_n h)` gives the weight
///   `s' - (1 - lambda)` for the jump value at release. For the clamped normal mode the
///   jump value is 0 and nothing is added.
///
/// The correction costs one extra law evaluation on the first and the last step of a
/// contact and nothing on the steps in between; it is exact for the first-order term,
/// leaving a second-order error (measured in `docs/accuracy.md`). Only the
/// integrator's lag must match: build it with [`TouchResolved::for_integrator`].
///
/// [`Integrator::jump_lag`]: crate::integrate::Integrator::jump_lag
///
/// # Examples
/// ```
/// use grist::prelude::*;
/// use grist::contact::TouchResolved;
/// let integrator = VelocityVerlet::<D2>::new();
/// let law = TouchResolved::for_integrator(PaperLaw::default(), &integrator);
/// assert_eq!(law.lag, 0.5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TouchResolved<L> {
    /// The wrapped law.
    pub inner: L,
    /// The integrator's sample lag `lambda` in `[0, 1]` (dimensionless, fraction of a step).
    pub lag: f64,
    /// Whether the release is corrected too (default `true`).
    pub release: bool,
}

/// Per-contact state of [`TouchResolved`]: the wrapped law's history, two flags and the
/// release correction last applied.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TouchHistory<H, V> {
    /// The wrapped law's history.
    pub inner: H,
    /// The contact has been evaluated before (its touch correction was applied).
    pub seen: bool,
    /// A release correction was applied at the last evaluation. If the contact is still
    /// closed at the next one, the release was predicted too early: the correction is taken
    /// back and the prediction repeated.
    pub released: bool,
    /// Normal part of the release correction applied (force units).
    pub applied_normal: f64,
    /// Tangential part of the release correction applied (force units).
    pub applied_tangential: V,
}

impl<L> TouchResolved<L> {
    /// Wraps `inner` for an integrator with sample lag `lag` (1/2 for velocity Verlet and
    /// Gear 6, 0 for semi-implicit Euler).
    #[must_use]
    pub fn new(inner: L, lag: f64) -> Self {
        Self {
            inner,
            lag,
            release: true,
        }
    }

    /// Wraps `inner` with the sample lag of `integrator`.
    #[must_use]
    pub fn for_integrator<D: Dim, I: crate::integrate::Integrator<D>>(
        inner: L,
        integrator: &I,
    ) -> Self {
        Self::new(inner, integrator.jump_lag())
    }

    /// Enables or disables the release correction.
    #[must_use]
    pub fn with_release(mut self, release: bool) -> Self {
        self.release = release;
        self
    }
}

impl<L> TouchResolved<L> {
    /// The force the wrapped law gives at zero overlap with normal relative velocity `vn`
    /// (the value of the force jump at touch or release).
    #[inline]
    fn jump_value<D: Dim>(
        &self,
        g: &ContactGeometry<D>,
        vn: f64,
        mut history: L::History,
    ) -> ContactForce<D>
    where
        L: ContactLaw<D>,
    {
        let g0 = ContactGeometry {
            overlap: 0.0,
            normal_velocity: vn,
            ..*g
        };
        self.inner.force(&g0, &mut history)
    }

    /// First evaluation of a contact: before the touch the predicted state is in free
    /// flight, so the time since touch is the overlap over the approach speed; the jump
    /// value is added with weight `s - lag`.
    #[cold]
    #[inline(never)]
    fn touch_correction<D: Dim>(
        &self,
        g: &ContactGeometry<D>,
        h: &mut TouchHistory<L::History, D::Vector>,
        f: &mut ContactForce<D>,
    ) where
        L: ContactLaw<D>,
    {
        h.seen = true;
        let vn = g.normal_velocity;
        if vn < 0.0 {
            let weight = (g.overlap / (-vn * g.dt)).min(1.0) - self.lag;
            let f0 = self.jump_value(g, vn, L::History::default());
            f.normal += f0.normal * weight;
            f.tangential += f0.tangential * weight;
        }
    }

    /// A release predicted within the step (`xi - v_n h - a h^2 / 2 < 0`): the time to
    /// release `tau` from `xi - v_n tau - a tau^2 / 2 = 0` weights the jump value at the
    /// release, `tau / h - (1 - lag)`.
    #[cold]
    #[inline(never)]
    fn release_correction<D: Dim>(
        &self,
        g: &ContactGeometry<D>,
        h: &mut TouchHistory<L::History, D::Vector>,
        a: f64,
        f: &mut ContactForce<D>,
    ) where
        L: ContactLaw<D>,
    {
        let (vn, h_dt) = (g.normal_velocity, g.dt);
        let disc = (vn * vn + 2.0 * a * g.overlap).max(0.0);
        let tau = 2.0 * g.overlap / (vn + disc.sqrt());
        if tau <= h_dt {
            h.released = true;
            let weight = tau / h_dt - (1.0 - self.lag);
            let f1 = self.jump_value(g, vn + a * tau, h.inner);
            h.applied_normal = f1.normal * weight;
            h.applied_tangential = f1.tangential * weight;
            f.normal += h.applied_normal;
            f.tangential += h.applied_tangential;
        }
    }
}

/// The contact is still closed after a predicted release: the correction is taken back
/// (the impulse of the premature correction is cancelled by this opposite one, one step
/// later) and the prediction repeated.
#[cold]
#[inline(never)]
fn take_back<H, D: Dim>(h: &mut TouchHistory<H, D::Vector>, f: &mut ContactForce<D>) {
    f.normal -= h.applied_normal;
    f.tangential -= h.applied_tangential;
    h.released = false;
    h.applied_normal = 0.0;
    h.applied_tangential = D::Vector::ZERO;
}

impl<D: Dim, L: ContactLaw<D>> ContactLaw<D> for TouchResolved<L> {
    type History = TouchHistory<L::History, D::Vector>;
    const HAS_TORQUE: bool = L::HAS_TORQUE;

    /// The wrapped law's torque (the touch and release corrections act on forces only).
    #[inline(always)]
    fn torque(
        &self,
        g: &ContactGeometry<D>,
        k: &RollingKinematics<D>,
        h: &mut Self::History,
        f: &ContactForce<D>,
    ) -> D::Angular {
        self.inner.torque(g, k, &mut h.inner, f)
    }

    #[inline(always)]
    fn force(&self, g: &ContactGeometry<D>, h: &mut Self::History) -> ContactForce<D> {
        let mut f = self.inner.force(g, &mut h.inner);
        // The hot path (a contact neither new nor about to open) stays small enough to be
        // inlined into the force loop; the corrections are cold, out-of-line calls
        // (profile of the 1000-disk drum: the wrapper's `force` was not inlined and took 17 %
        // of the run).
        if !h.seen {
            self.touch_correction(g, h, &mut f);
        } else if self.release {
            if h.released {
                take_back(h, &mut f);
            }
            let vn = g.normal_velocity;
            if vn > 0.0 {
                // Normal relative acceleration from this evaluation: xi'' = -F_N / m_eff.
                let a = f.normal / g.m_eff;
                let h_dt = g.dt;
                if g.overlap - vn * h_dt - 0.5 * a * h_dt * h_dt < 0.0 {
                    self.release_correction(g, h, a, &mut f);
                }
            }
        }
        f
    }

    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        self.inner.timescale(m_eff)
    }

    #[inline]
    fn stored_energy(&self, g: &ContactGeometry<D>, h: &Self::History) -> f64 {
        self.inner.stored_energy(g, &h.inner)
    }

    fn friction_coefficient(&self) -> Option<f64> {
        self.inner.friction_coefficient()
    }

    fn damping_rates(&self) -> [f64; 2] {
        self.inner.damping_rates()
    }

    fn validate(&self) -> Result<(), ConfigError> {
        if !(0.0..=1.0).contains(&self.lag) {
            return Err(ConfigError::InvalidParameter {
                name: "lag",
                value: self.lag,
                expected: "a fraction of a step in [0, 1]",
            });
        }
        self.inner.validate()
    }
}
