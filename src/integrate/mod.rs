//! Time integrators, for translation and rotation.
//!
//! Every integrator splits a step into [`Integrator::predict`] (advance free particles to
//! `t + dt` from the forces of the previous step) and [`Integrator::correct`] (use the forces
//! evaluated at the predicted state). The simulation evaluates forces *between* the two, so
//! integrators never call the force loop themselves. Driven particles are skipped: their
//! state is set by their motion law.
//!
//! Implementors:
//! - [`Gear6`]: Gear's sixth-order predictor-corrector (Allen & Tildesley, appendix E), the
//!   paper's integrator.
//! - [`VelocityVerlet`]: velocity Verlet with a predicted velocity `v_n + h a_n` for the
//!   force evaluation (second order with velocity-dependent forces).
//! - [`SymplecticEuler`]: semi-implicit Euler (kick, then drift).
//!
//! Integrators own their per-particle extra state and keep it aligned with the particle
//! store through [`Integrator::on_push`] and [`Integrator::on_swap_remove`].

mod euler;
mod gear;
mod verlet;

pub use euler::SymplecticEuler;
pub use gear::{
    Gear6, GEAR6_CORRECTOR, GEAR6_CORRECTOR_POSITION_ONLY, GEAR6_DAMPING_H_RATE,
    GEAR6_STABILITY_OMEGA_H,
};
pub use verlet::VelocityVerlet;

use crate::dim::Dim;

/// Particles per task when the `parallel` feature runs the integrators on several threads
/// (fixed, so results do not depend on the number of threads).
#[cfg(feature = "parallel")]
pub(crate) const PARTICLE_CHUNK: usize = 1024;
use crate::particles::Particles;

/// A time integrator. See the [module docs](self) for the protocol.
pub trait Integrator<D: Dim>: Clone + Send + Sync + std::fmt::Debug {
    /// Short name (`"gear6"`, `"verlet"`, `"euler"`).
    fn name(&self) -> &'static str;

    /// Initialises per-particle state once the forces of the initial state are known.
    fn setup(&mut self, particles: &Particles<D>, dt: f64);

    /// Advances free particles from `t` to `t + dt` using the forces currently stored in the
    /// particles (those of the state at `t`). Leaves in `vel`/`spin` the velocity at which the
    /// forces of the new state are to be evaluated.
    fn predict(&mut self, particles: &mut Particles<D>, dt: f64);

    /// Completes the step with the forces evaluated at the predicted state.
    fn correct(&mut self, particles: &mut Particles<D>, dt: f64);

    /// [`Self::correct`], then whether every particle's position, velocity, spin and force
    /// are finite (`false` when one may not be: the simulation then scans for it and stops
    /// with [`crate::StepError::NonFinite`]).
    ///
    /// The default corrects and then scans the columns ([`Particles::all_finite`]).
    /// Integrators override it to test inside their correction loop (one pass over the
    /// particles instead of two); an override may leave out a quantity that stays finite
    /// when the tested ones are, such as velocity Verlet's positions, advanced by the
    /// half-step velocity that also enters the tested new velocity.
    fn correct_and_check(&mut self, particles: &mut Particles<D>, dt: f64) -> bool {
        self.correct(particles, dt);
        particles.all_finite()
    }

    /// A particle was appended at index `particles.len() - 1`.
    fn on_push(&mut self, particles: &Particles<D>, dt: f64);

    /// The particle at index `i` was swap-removed (the last one moved into slot `i`).
    fn on_swap_remove(&mut self, i: usize);

    /// Largest stable time step for an undamped linear contact of angular frequency
    /// `omega0 = sqrt(k / m_eff)` (rad / time).
    fn stability_limit(&self, omega0: f64) -> f64;

    /// Largest stable time step for a purely viscous mode `v' = -rate v` (rate in
    /// 1 / time), such as the slip of a disk under the paper's viscous friction, which
    /// relaxes at `(1 + m R^2 / I) gamma_T` (3 `gamma_T` for disks). Measured values (tests
    /// in `tests/hard_cases.rs`): Gear 6 0.164 / rate, velocity Verlet 1.0 / rate,
    /// semi-implicit Euler 2.0 / rate; the implementations return 0.15, 0.95 and 1.9. The
    /// default (no limit) suits integrators that are unconditionally stable for damping.
    fn damping_limit(&self, _rate: f64) -> f64 {
        f64::INFINITY
    }

    /// Heap memory held by the integrator's per-particle state (bytes, by capacity).
    fn heap_bytes(&self) -> usize {
        0
    }

    /// The time step changed from `old` to `new` (integrators with scaled state rescale it).
    fn on_dt_change(&mut self, _old: f64, _new: f64) {}

    /// Where the integrator places a force jump that happens between two samples, as a
    /// fraction of the step before the first sample that sees it (dimensionless, in
    /// `[0, 1]`). If the sampled force is 0 up to step `n` and `F` from step `n + 1` on,
    /// the integrated velocity is that of a jump at `t_(n+1) - lag h`. Measured by a test:
    /// 1/2 for velocity Verlet and Gear 6 (trapezoid-like), 0 for semi-implicit Euler (the
    /// kick uses the force at the start of the step). Used by
    /// [`crate::contact::TouchResolved`].
    fn jump_lag(&self) -> f64 {
        0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use crate::particles::{ParticleSpec, Particles};
    use glam::DVec2;

    /// Integrates a sampled unit step of force (0 up to step 9, 1 from step 10 on) and
    /// returns where the integrator placed the jump, as a fraction of a step before the
    /// first sample that sees it.
    fn measured_lag<I: Integrator<D2>>(mut integ: I) -> f64 {
        let mut p = Particles::<D2>::default();
        p.push(&ParticleSpec::new(DVec2::ZERO, 0.1), 1.0);
        let h = 0.01;
        integ.setup(&p, h);
        let (n_on, steps) = (10, 400);
        for k in 1..=steps {
            integ.predict(&mut p, h);
            p.force[0] = if k >= n_on { DVec2::X } else { DVec2::ZERO };
            integ.correct(&mut p, h);
        }
        // v = F (t - t_jump) with F / m = 1.
        let t_jump = f64::from(steps) * h - p.vel[0].x;
        f64::from(n_on) - t_jump / h
    }

    #[test]
    fn jump_lag_matches_the_integrators() {
        for (name, lag, declared) in [
            (
                "verlet",
                measured_lag(VelocityVerlet::<D2>::new()),
                <VelocityVerlet<D2> as Integrator<D2>>::jump_lag(&VelocityVerlet::new()),
            ),
            (
                "euler",
                measured_lag(SymplecticEuler),
                <SymplecticEuler as Integrator<D2>>::jump_lag(&SymplecticEuler),
            ),
            (
                "gear6",
                measured_lag(Gear6::<D2>::new()),
                <Gear6<D2> as Integrator<D2>>::jump_lag(&Gear6::new()),
            ),
            (
                "gear6 position-only",
                measured_lag(Gear6::<D2>::position_only()),
                <Gear6<D2> as Integrator<D2>>::jump_lag(&Gear6::position_only()),
            ),
        ] {
            assert!(
                (lag - declared).abs() < 1e-9,
                "{name}: measured lag {lag}, declared {declared}"
            );
        }
    }
}
