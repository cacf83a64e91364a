//! Velocity Verlet.

use super::Integrator;
use crate::dim::{Dim, VectorOps};
use crate::particles::{Flags, Particles};

/// Velocity Verlet (kick-drift-kick) for translation and rotation:
///
/// `v_{n+1/2} = v_n + h/2 a_n`, `x_{n+1} = x_n + h v_{n+1/2}`, forces at `x_{n+1}` with the
/// predicted velocity `v_{n+1/2} + h/2 a_n`, then `v_{n+1} = v_{n+1/2} + h/2 a_{n+1}`.
///
/// Evaluating velocity-dependent forces at `v_{n+1/2}` would make the scheme first order; the
/// predicted velocity keeps it second order (MODEL.md section 3). Stable for
/// `omega0 h < 2`. For conservative forces its energy error oscillates without drift.
#[derive(Clone, Debug)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct VelocityVerlet<D: Dim> {
    pub(crate) half_vel: Vec<D::Vector>,
    pub(crate) half_spin: Vec<D::Angular>,
}

impl<D: Dim> Default for VelocityVerlet<D> {
    fn default() -> Self {
        Self {
            half_vel: Vec::new(),
            half_spin: Vec::new(),
        }
    }
}

impl<D: Dim> VelocityVerlet<D> {
    /// A new integrator.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }
}

/// Column slices of one chunk of particles for [`predict_rows`].
type Rows<'a, D> = (
    (
        (
            (
                (
                    (
                        (
                            (&'a mut [<D as Dim>::Vector], &'a mut [<D as Dim>::Vector]),
                            &'a mut [<D as Dim>::Angular],
                        ),
                        &'a [<D as Dim>::Vector],
                    ),
                    &'a [<D as Dim>::Angular],
                ),
                &'a [f64],
            ),
            &'a [f64],
        ),
        &'a [Flags],
    ),
    (&'a mut [<D as Dim>::Vector], &'a mut [<D as Dim>::Angular]),
);

/// Column slices of one chunk of particles for [`correct_rows`].
type CorrectRows<'a, D> = (
    (
        (
            (
                (
                    (&'a mut [<D as Dim>::Vector], &'a mut [<D as Dim>::Angular]),
                    &'a [<D as Dim>::Vector],
                ),
                &'a [<D as Dim>::Angular],
            ),
            &'a [f64],
        ),
        &'a [f64],
    ),
    &'a [Flags],
    (&'a [<D as Dim>::Vector], &'a [<D as Dim>::Angular]),
);

#[allow(clippy::too_many_arguments)]
#[inline]
fn predict_rows<D: Dim>(
    x: &mut [D::Vector],
    v: &mut [D::Vector],
    w: &mut [D::Angular],
    f: &[D::Vector],
    t: &[D::Angular],
    im: &[f64],
    ii: &[f64],
    flags: &[Flags],
    hv: &mut [D::Vector],
    hw: &mut [D::Angular],
    dt: f64,
) {
    let h2 = 0.5 * dt;
    // Indexed rather than zipped: one induction variable for the ten columns instead of
    // ten pointers (measured: fewer instructions per particle); the slices are cut to one
    // length first so that the bounds checks fold away.
    let n = x.len();
    let (v, w, f, t) = (&mut v[..n], &mut w[..n], &f[..n], &t[..n]);
    let (im, ii, flags, hv, hw) = (&im[..n], &ii[..n], &flags[..n], &mut hv[..n], &mut hw[..n]);
    for k in 0..n {
        if flags[k].is_driven() {
            continue;
        }
        let a = f[k] * im[k];
        let vh = v[k] + a * h2;
        x[k] += vh * dt;
        v[k] = vh + a * h2;
        hv[k] = vh;
        let alpha = t[k] * ii[k];
        let wh = w[k] + alpha * h2;
        w[k] = wh + alpha * h2;
        hw[k] = wh;
    }
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn correct_rows<D: Dim>(
    v: &mut [D::Vector],
    w: &mut [D::Angular],
    f: &[D::Vector],
    t: &[D::Angular],
    im: &[f64],
    ii: &[f64],
    flags: &[Flags],
    hv: &[D::Vector],
    hw: &[D::Angular],
    dt: f64,
) -> f64 {
    let h2 = 0.5 * dt;
    let n = v.len();
    let (w, f, t) = (&mut w[..n], &f[..n], &t[..n]);
    let (im, ii, flags, hv, hw) = (&im[..n], &ii[..n], &flags[..n], &hv[..n], &hw[..n]);
    // Sum of the new velocities and spins: finite when all are (see `correct_and_check`).
    let mut sum = 0.0;
    for k in 0..n {
        if flags[k].is_driven() {
            continue;
        }
        v[k] = hv[k] + f[k] * (im[k] * h2);
        w[k] = hw[k] + t[k] * (ii[k] * h2);
        sum += v[k].component_sum() + w[k].component_sum();
    }
    sum
}

impl<D: Dim> VelocityVerlet<D> {
    /// Corrects and returns the sum of the new velocities and spins.
    #[inline]
    fn correct_summing(&mut self, p: &mut Particles<D>, dt: f64) -> f64 {
        let n = p.len();
        let rows = |((((((v, w), f), t), im), ii), fl, (hv, hw)): CorrectRows<'_, D>| {
            correct_rows::<D>(v, w, f, t, im, ii, fl, hv, hw, dt)
        };
        let cols = (
            (
                (
                    (
                        ((&mut p.vel[..n], &mut p.spin[..n]), &p.force[..n]),
                        &p.torque[..n],
                    ),
                    &p.inv_mass[..n],
                ),
                &p.inv_inertia[..n],
            ),
            &p.flags[..n],
            (&self.half_vel[..n], &self.half_spin[..n]),
        );
        #[cfg(feature = "parallel")]
        if n > super::PARTICLE_CHUNK && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            let c = super::PARTICLE_CHUNK;
            let ((((((v, w), f), t), im), ii), fl, (hv, hw)) = cols;
            return v
                .par_chunks_mut(c)
                .zip(w.par_chunks_mut(c))
                .zip(f.par_chunks(c))
                .zip(t.par_chunks(c))
                .zip(im.par_chunks(c))
                .zip(ii.par_chunks(c))
                .zip(fl.par_chunks(c))
                .zip(hv.par_chunks(c).zip(hw.par_chunks(c)))
                .map(|((a, fl), h)| (a, fl, h))
                .map(rows)
                .sum();
        }
        rows(cols)
    }
}

impl<D: Dim> Integrator<D> for VelocityVerlet<D> {
    fn name(&self) -> &'static str {
        "verlet"
    }

    fn setup(&mut self, particles: &Particles<D>, _dt: f64) {
        self.half_vel.clone_from(&particles.vel);
        self.half_spin.clone_from(&particles.spin);
    }

    #[inline]
    fn predict(&mut self, p: &mut Particles<D>, dt: f64) {
        let n = p.len();
        let rows = |((((((((x, v), w), f), t), im), ii), fl), (hv, hw)): Rows<'_, D>| {
            predict_rows::<D>(x, v, w, f, t, im, ii, fl, hv, hw, dt);
        };
        let cols = (
            (
                (
                    (
                        (
                            (
                                ((&mut p.pos[..n], &mut p.vel[..n]), &mut p.spin[..n]),
                                &p.force[..n],
                            ),
                            &p.torque[..n],
                        ),
                        &p.inv_mass[..n],
                    ),
                    &p.inv_inertia[..n],
                ),
                &p.flags[..n],
            ),
            (&mut self.half_vel[..n], &mut self.half_spin[..n]),
        );
        #[cfg(feature = "parallel")]
        if n > super::PARTICLE_CHUNK && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            let c = super::PARTICLE_CHUNK;
            let ((((((((x, v), w), f), t), im), ii), fl), (hv, hw)) = cols;
            x.par_chunks_mut(c)
                .zip(v.par_chunks_mut(c))
                .zip(w.par_chunks_mut(c))
                .zip(f.par_chunks(c))
                .zip(t.par_chunks(c))
                .zip(im.par_chunks(c))
                .zip(ii.par_chunks(c))
                .zip(fl.par_chunks(c))
                .zip(hv.par_chunks_mut(c).zip(hw.par_chunks_mut(c)))
                .for_each(rows);
            return;
        }
        rows(cols);
    }

    #[inline]
    fn correct(&mut self, p: &mut Particles<D>, dt: f64) {
        self.correct_summing(p, dt);
    }

    /// Tests the new velocities and spins in the correction loop. Positions need no test:
    /// the half-step velocity that advanced them also enters the new velocity, and the
    /// forces enter it too.
    #[inline]
    fn correct_and_check(&mut self, p: &mut Particles<D>, dt: f64) -> bool {
        self.correct_summing(p, dt).is_finite()
    }

    fn on_push(&mut self, p: &Particles<D>, _dt: f64) {
        let i = p.len() - 1;
        self.half_vel.push(p.vel[i]);
        self.half_spin.push(p.spin[i]);
    }

    fn on_swap_remove(&mut self, i: usize) {
        self.half_vel.swap_remove(i);
        self.half_spin.swap_remove(i);
    }

    fn stability_limit(&self, omega0: f64) -> f64 {
        2.0 / omega0
    }

    fn damping_limit(&self, rate: f64) -> f64 {
        0.95 / rate
    }

    fn heap_bytes(&self) -> usize {
        self.half_vel.capacity() * std::mem::size_of::<D::Vector>()
            + self.half_spin.capacity() * std::mem::size_of::<D::Angular>()
    }
}
