//! Semi-implicit (symplectic) Euler.

use super::Integrator;
use crate::dim::Dim;
use crate::particles::Particles;

/// Semi-implicit Euler: `v_{n+1} = v_n + h a_n`, `x_{n+1} = x_n + h v_{n+1}` (kick, then
/// drift), for translation and rotation. First order; symplectic for conservative forces.
/// Stable for `omega0 h < 2`.
#[derive(Clone, Copy, Debug, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SymplecticEuler;

impl<D: Dim> Integrator<D> for SymplecticEuler {
    fn name(&self) -> &'static str {
        "euler"
    }

    fn setup(&mut self, _p: &Particles<D>, _dt: f64) {}

    #[inline]
    fn predict(&mut self, p: &mut Particles<D>, dt: f64) {
        let n = p.len();
        let rows = p.pos[..n]
            .iter_mut()
            .zip(&mut p.vel[..n])
            .zip(&mut p.spin[..n])
            .zip(p.force[..n].iter().zip(&p.torque[..n]))
            .zip(p.inv_mass[..n].iter().zip(&p.inv_inertia[..n]))
            .zip(&p.flags[..n]);
        for (((((x, v), w), (f, t)), (im, ii)), flags) in rows {
            if flags.is_driven() {
                continue;
            }
            *v += *f * (*im * dt);
            *x += *v * dt;
            *w += *t * (*ii * dt);
        }
    }

    #[inline]
    fn correct(&mut self, _p: &mut Particles<D>, _dt: f64) {}

    fn on_push(&mut self, _p: &Particles<D>, _dt: f64) {}

    fn on_swap_remove(&mut self, _i: usize) {}

    fn stability_limit(&self, omega0: f64) -> f64 {
        2.0 / omega0
    }

    fn damping_limit(&self, rate: f64) -> f64 {
        1.9 / rate
    }

    fn jump_lag(&self) -> f64 {
        0.0
    }
}
