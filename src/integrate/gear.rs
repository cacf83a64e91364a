//! Gear's sixth-order predictor-corrector.

use super::Integrator;
use crate::dim::{Dim, VectorOps};
use crate::particles::{Flags, Particles};

/// Gear corrector coefficients `c_0..c_5` for second-order ODEs with six values
/// (`r, h r', h^2/2 r'', ..., h^5/5! r^(5)`), for forces that depend on velocity
/// (the dashpot): `c_0 = 3/16` (Allen & Tildesley, *Computer Simulation of Liquids*,
/// appendix E, Table E.1, footnote; Gear 1971).
pub const GEAR6_CORRECTOR: [f64; 6] = [
    3.0 / 16.0,
    251.0 / 360.0,
    1.0,
    11.0 / 18.0,
    1.0 / 6.0,
    1.0 / 60.0,
];

/// Gear corrector coefficients for position-only forces: `c_0 = 3/20`, which gives
/// sixth-order positions when forces do not depend on velocity.
pub const GEAR6_CORRECTOR_POSITION_ONLY: [f64; 6] = [
    3.0 / 20.0,
    251.0 / 360.0,
    1.0,
    11.0 / 18.0,
    1.0 / 6.0,
    1.0 / 60.0,
];

/// Gear's sixth-order predictor-corrector (the paper's integrator).
///
/// State per degree of freedom: `r_0 = x`, `r_1 = h v`, and the scaled higher derivatives
/// `r_k = h^k / k! d^k x / dt^k` for `k = 2..5`. The predictor is the Taylor step in Pascal-
/// triangle form; forces are evaluated at the predicted position and velocity; then every
/// `r_k` is corrected by `c_k Delta` with `Delta = h^2/2 a(predicted) - r_2(predicted)`.
/// Rotation uses the same scheme on the angular velocity's derivatives (the orientation of a
/// round particle is not needed by the physics and is not tracked).
///
/// The default coefficients are [`GEAR6_CORRECTOR`] (`c_0 = 3/16`, for velocity-dependent
/// forces); [`Gear6::position_only`] selects [`GEAR6_CORRECTOR_POSITION_ONLY`].
#[derive(Clone, Debug)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound = "")
)]
pub struct Gear6<D: Dim> {
    coefficients: [f64; 6],
    /// `r_2..r_5` per particle (translation).
    pub(crate) lin: Vec<[D::Vector; 4]>,
    /// `q_2..q_5` per particle (rotation).
    pub(crate) ang: Vec<[D::Angular; 4]>,
}

impl<D: Dim> Default for Gear6<D> {
    fn default() -> Self {
        Self::with_coefficients(GEAR6_CORRECTOR)
    }
}

impl<D: Dim> Gear6<D> {
    /// Gear 6 with the velocity-dependent-force coefficients ([`GEAR6_CORRECTOR`]).
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }
    /// Gear 6 with `c_0 = 3/20` ([`GEAR6_CORRECTOR_POSITION_ONLY`]).
    #[must_use]
    pub fn position_only() -> Self {
        Self::with_coefficients(GEAR6_CORRECTOR_POSITION_ONLY)
    }
    /// Gear 6 with explicit corrector coefficients.
    #[must_use]
    pub fn with_coefficients(coefficients: [f64; 6]) -> Self {
        Self {
            coefficients,
            lin: Vec::new(),
            ang: Vec::new(),
        }
    }
    /// The corrector coefficients in use.
    #[must_use]
    pub fn coefficients(&self) -> [f64; 6] {
        self.coefficients
    }

    fn initial(p: &Particles<D>, i: usize, dt: f64) -> ([D::Vector; 4], [D::Angular; 4]) {
        let s = 0.5 * dt * dt;
        let mut l = [D::Vector::ZERO; 4];
        let mut a = [D::Angular::ZERO; 4];
        if !p.flags[i].is_driven() {
            l[0] = p.force[i] * (p.inv_mass[i] * s);
            a[0] = p.torque[i] * (p.inv_inertia[i] * s);
        }
        (l, a)
    }
}

/// Column slices of one chunk of particles for [`predict_rows`].
type PredictRows<'a, D> = (
    (
        (&'a mut [<D as Dim>::Vector], &'a mut [<D as Dim>::Vector]),
        &'a mut [<D as Dim>::Angular],
    ),
    &'a [Flags],
    (
        &'a mut [[<D as Dim>::Vector; 4]],
        &'a mut [[<D as Dim>::Angular; 4]],
    ),
);

/// Column slices of one chunk of particles for [`correct_rows`].
type CorrectRows<'a, D> = (
    (
        (&'a mut [<D as Dim>::Vector], &'a mut [<D as Dim>::Vector]),
        &'a mut [<D as Dim>::Angular],
    ),
    (&'a [<D as Dim>::Vector], &'a [<D as Dim>::Angular]),
    (&'a [f64], &'a [f64]),
    &'a [Flags],
    (
        &'a mut [[<D as Dim>::Vector; 4]],
        &'a mut [[<D as Dim>::Angular; 4]],
    ),
);

#[inline]
fn predict_rows<D: Dim>(
    x: &mut [D::Vector],
    v: &mut [D::Vector],
    w: &mut [D::Angular],
    flags: &[Flags],
    lin: &mut [[D::Vector; 4]],
    ang: &mut [[D::Angular; 4]],
    dt: f64,
) {
    let inv_h = 1.0 / dt;
    let rows = x
        .iter_mut()
        .zip(v)
        .zip(w)
        .zip(flags)
        .zip(lin.iter_mut().zip(ang));
    for ((((x, v), w), flags), (lin, ang)) in rows {
        if flags.is_driven() {
            continue;
        }
        let mut r1 = *v * dt;
        predict_dof(x, &mut r1, lin);
        *v = r1 * inv_h;
        let mut q0 = D::Angular::ZERO;
        let mut q1 = *w * dt;
        predict_dof(&mut q0, &mut q1, ang);
        *w = q1 * inv_h;
    }
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn correct_rows<D: Dim>(
    x: &mut [D::Vector],
    v: &mut [D::Vector],
    w: &mut [D::Angular],
    f: &[D::Vector],
    t: &[D::Angular],
    im: &[f64],
    ii: &[f64],
    flags: &[Flags],
    lin: &mut [[D::Vector; 4]],
    ang: &mut [[D::Angular; 4]],
    c: [f64; 6],
    dt: f64,
) -> f64 {
    let s = 0.5 * dt * dt;
    let c1 = c[1] * (1.0 / dt);
    let rows = x
        .iter_mut()
        .zip(v)
        .zip(w)
        .zip(f.iter().zip(t))
        .zip(im.iter().zip(ii))
        .zip(flags)
        .zip(lin.iter_mut().zip(ang));
    // Sum of the new positions, velocities and spins: finite when all are.
    let mut sum = 0.0;
    for ((((((x, v), w), (f, t)), (im, ii)), flags), (r, q)) in rows {
        if flags.is_driven() {
            continue;
        }
        let delta = *f * (*im * s) - r[0];
        *x += delta * c[0];
        *v += delta * c1;
        r[0] += delta * c[2];
        r[1] += delta * c[3];
        r[2] += delta * c[4];
        r[3] += delta * c[5];
        let delta = *t * (*ii * s) - q[0];
        *w += delta * c1;
        q[0] += delta * c[2];
        q[1] += delta * c[3];
        q[2] += delta * c[4];
        q[3] += delta * c[5];
        flush_tiny(r);
        flush_tiny(q);
        sum += x.component_sum() + v.component_sum() + w.component_sum();
    }
    sum
}

/// Predicts `(r0, r1, r2..r5)` in place (Pascal triangle).
#[inline]
fn predict_dof<V: VectorOps>(r0: &mut V, r1: &mut V, r: &mut [V; 4]) {
    let [r2, r3, r4, r5] = *r;
    *r0 += *r1 + r2 + r3 + r4 + r5;
    *r1 += r2 * 2.0 + r3 * 3.0 + r4 * 4.0 + r5 * 5.0;
    r[0] = r2 + r3 * 3.0 + r4 * 6.0 + r5 * 10.0;
    r[1] = r3 + r4 * 4.0 + r5 * 10.0;
    r[2] = r4 + r5 * 5.0;
}

/// Sets components of the scaled derivatives below `1e-150` (in the units of `r_0`) to
/// zero. After a contact ends, the corrector drives `r_3..r_5` geometrically towards 0;
/// without this they reach the subnormal range, where every floating-point operation on
/// them costs about a hundred cycles: Gear 6 was measured 10x slower than velocity Verlet
/// on a 100-disk bed for this reason alone (`docs/accuracy.md`). The flushed values are
/// some 140 orders of magnitude below any physical scale, so results do not change.
#[inline]
fn flush_tiny<V: VectorOps>(r: &mut [V; 4]) {
    const TINY: f64 = 1e-150;
    // Branch-free: every component is rewritten (a select per component).
    for rk in r.iter_mut() {
        let mut c = [0.0; 3];
        for (k, ck) in c.iter_mut().enumerate().take(V::COMPONENTS) {
            let x = rk.component(k);
            *ck = if x.abs() < TINY { 0.0 } else { x };
        }
        *rk = V::from_components(&c);
    }
}

impl<D: Dim> Gear6<D> {
    /// Corrects and returns the sum of the new positions, velocities and spins.
    #[inline]
    fn correct_summing(&mut self, p: &mut Particles<D>, dt: f64) -> f64 {
        let n = p.len();
        let coefficients = self.coefficients;
        let rows = |(((x, v), w), (f, t), (im, ii), fl, (lin, ang)): CorrectRows<'_, D>| {
            correct_rows::<D>(x, v, w, f, t, im, ii, fl, lin, ang, coefficients, dt)
        };
        let cols = (
            ((&mut p.pos[..n], &mut p.vel[..n]), &mut p.spin[..n]),
            (&p.force[..n], &p.torque[..n]),
            (&p.inv_mass[..n], &p.inv_inertia[..n]),
            &p.flags[..n],
            (&mut self.lin[..n], &mut self.ang[..n]),
        );
        #[cfg(feature = "parallel")]
        if n > super::PARTICLE_CHUNK && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            let c = super::PARTICLE_CHUNK;
            let (((x, v), w), (f, t), (im, ii), fl, (lin, ang)) = cols;
            return x
                .par_chunks_mut(c)
                .zip(v.par_chunks_mut(c))
                .zip(w.par_chunks_mut(c))
                .zip(f.par_chunks(c).zip(t.par_chunks(c)))
                .zip(im.par_chunks(c).zip(ii.par_chunks(c)))
                .zip(fl.par_chunks(c))
                .zip(lin.par_chunks_mut(c).zip(ang.par_chunks_mut(c)))
                .map(|((((a, ft), m), fl), s)| (a, ft, m, fl, s))
                .map(rows)
                .sum();
        }
        rows(cols)
    }
}

impl<D: Dim> Integrator<D> for Gear6<D> {
    fn name(&self) -> &'static str {
        "gear6"
    }

    fn setup(&mut self, p: &Particles<D>, dt: f64) {
        self.lin.clear();
        self.ang.clear();
        for i in 0..p.len() {
            let (l, a) = Self::initial(p, i, dt);
            self.lin.push(l);
            self.ang.push(a);
        }
    }

    #[inline]
    fn predict(&mut self, p: &mut Particles<D>, dt: f64) {
        let n = p.len();
        let rows = |(((x, v), w), fl, (lin, ang)): PredictRows<'_, D>| {
            predict_rows::<D>(x, v, w, fl, lin, ang, dt);
        };
        let cols = (
            ((&mut p.pos[..n], &mut p.vel[..n]), &mut p.spin[..n]),
            &p.flags[..n],
            (&mut self.lin[..n], &mut self.ang[..n]),
        );
        #[cfg(feature = "parallel")]
        if n > super::PARTICLE_CHUNK && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            let c = super::PARTICLE_CHUNK;
            let (((x, v), w), fl, (lin, ang)) = cols;
            x.par_chunks_mut(c)
                .zip(v.par_chunks_mut(c))
                .zip(w.par_chunks_mut(c))
                .zip(fl.par_chunks(c))
                .zip(lin.par_chunks_mut(c).zip(ang.par_chunks_mut(c)))
                .map(|((a, fl), s)| (a, fl, s))
                .for_each(rows);
            return;
        }
        rows(cols);
    }

    #[inline]
    fn correct(&mut self, p: &mut Particles<D>, dt: f64) {
        self.correct_summing(p, dt);
    }

    /// Tests the corrected positions, velocities and spins in the correction loop (the
    /// forces enter all three).
    #[inline]
    fn correct_and_check(&mut self, p: &mut Particles<D>, dt: f64) -> bool {
        self.correct_summing(p, dt).is_finite()
    }

    fn on_push(&mut self, p: &Particles<D>, dt: f64) {
        let (l, a) = Self::initial(p, p.len() - 1, dt);
        self.lin.push(l);
        self.ang.push(a);
    }

    fn on_swap_remove(&mut self, i: usize) {
        self.lin.swap_remove(i);
        self.ang.swap_remove(i);
    }

    fn stability_limit(&self, omega0: f64) -> f64 {
        GEAR6_STABILITY_OMEGA_H / omega0
    }

    fn heap_bytes(&self) -> usize {
        self.lin.capacity() * std::mem::size_of::<[D::Vector; 4]>()
            + self.ang.capacity() * std::mem::size_of::<[D::Angular; 4]>()
    }

    fn damping_limit(&self, rate: f64) -> f64 {
        GEAR6_DAMPING_H_RATE / rate
    }

    fn on_dt_change(&mut self, old: f64, new: f64) {
        let f = new / old;
        let scale = [f * f, f * f * f, f * f * f * f, f * f * f * f * f];
        for r in &mut self.lin {
            for (rk, s) in r.iter_mut().zip(scale) {
                *rk = *rk * s;
            }
        }
        for q in &mut self.ang {
            for (qk, s) in q.iter_mut().zip(scale) {
                *qk = *qk * s;
            }
        }
    }
}

/// Largest `omega0 h` at which Gear 6 (3/16) is accepted on an undamped linear contact.
///
/// Measured (`tests/hard_cases.rs`, a disk held between walls, 20 000 steps): without
/// damping the amplitude grows for `omega0 h` above about 0.33 (growth per step 3.5e-6 at
/// 0.35, 1.7e-4 at 0.5, 2.7e-4 at 0.58, the value this constant had before); the dashpot
/// stabilises it (damping ratio 0.04: stable to 0.66), strong damping limits it again
/// (see [`GEAR6_DAMPING_H_RATE`]). 0.32 keeps persistent elastic contacts stable.
pub const GEAR6_STABILITY_OMEGA_H: f64 = 0.32;

/// Largest `h * rate` at which Gear 6 (3/16) is accepted on a purely viscous mode
/// `v' = -rate v` (measured boundary 0.164, `tests/hard_cases.rs`).
pub const GEAR6_DAMPING_H_RATE: f64 = 0.15;

#[cfg(test)]
mod tests {
    use super::*;

    /// The scaled derivatives r_2..r_5 and q_2..q_5 are counted: 4 x 16 + 4 x 8 = 96 bytes
    /// per disk.
    #[test]
    fn heap_bytes_counts_the_derivatives() {
        use crate::dim::D2;
        use crate::particles::ParticleSpec;
        let mut p = Particles::<D2>::default();
        for k in 0..100 {
            p.push(
                &ParticleSpec::new(glam::DVec2::new(f64::from(k), 0.0), 0.1),
                1.0,
            );
        }
        let mut g = Gear6::<D2>::new();
        g.setup(&p, 1e-5);
        let bytes = <Gear6<D2> as Integrator<D2>>::heap_bytes(&g);
        assert!((9600..2 * 9600).contains(&bytes), "{bytes}");
    }

    #[test]
    fn higher_derivatives_never_go_subnormal() {
        use crate::prelude::*;
        use glam::DVec2;
        // A spinning disk bounces off a wall, then flies freely: after the contact the
        // corrector drives r_3..r_5 and q_2..q_5 geometrically towards 0.
        let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
            .dt(2e-6)
            .wall(Plane::new(DVec2::ZERO, DVec2::Y).unwrap())
            .particle(
                ParticleSpec::new(DVec2::new(0.0, 0.1001), 0.1)
                    .with_velocity(DVec2::new(3.0, -10.0))
                    .with_spin(3.0),
            )
            .build()
            .unwrap();
        let mut flushed = 0;
        for _ in 0..100 {
            sim.run_steps(1000).unwrap();
            let g = sim.integrator();
            for x in g.lin[0].iter().flat_map(|v| [v.x, v.y]).chain(g.ang[0]) {
                assert!(x == 0.0 || x.is_normal(), "subnormal derivative {x:e}");
                flushed += usize::from(x == 0.0);
            }
        }
        assert!(sim.particles().pos[0].y > 0.5, "the disk flew off");
        // The flush did act: without it these values would be subnormal, not 0.
        assert!(flushed > 0);
    }

    #[test]
    fn coefficients_are_pinned() {
        // Every corrector coefficient as an exact rational (an established code lost one to
        // integer division).
        assert_eq!(GEAR6_CORRECTOR[0], 0.1875);
        assert_eq!(GEAR6_CORRECTOR[1], 251.0 / 360.0);
        assert!((GEAR6_CORRECTOR[1] - 0.697_222_222_222_222_2).abs() < 1e-16);
        assert_eq!(GEAR6_CORRECTOR[2], 1.0);
        assert!((GEAR6_CORRECTOR[3] - 0.611_111_111_111_111_2).abs() < 1e-16);
        assert!((GEAR6_CORRECTOR[4] - 0.166_666_666_666_666_66).abs() < 1e-16);
        assert!((GEAR6_CORRECTOR[5] - 0.016_666_666_666_666_666).abs() < 1e-17);
        assert_eq!(GEAR6_CORRECTOR_POSITION_ONLY[0], 0.15);
        assert_eq!(GEAR6_CORRECTOR_POSITION_ONLY[1..], GEAR6_CORRECTOR[1..]);
    }
}
