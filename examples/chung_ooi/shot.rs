//! One Chung & Ooi (2011) impact run through the engine: body 1 (spinning, oblique) onto a
//! plane wall or onto body 2. Shared by the `chung_ooi` example and `tests/chung_ooi.rs`
//! (included by path).
//!
//! Geometry: the touch normal is lab `+y` (from body 2 or the wall to body 1), the tangent lab
//! `+x`, spins about `z`. Body 1 arrives with `(v_t, -v_n)` and spin `w_1`; body 2 (if any)
//! rests at the origin with spin `w_2`. Body 1 touches after `3 + touch_phase` steps of free
//! flight, so runs at different resolutions share the touch phase.

#![allow(dead_code)]

#[path = "../common/peak.rs"]
mod peak;
use grist::prelude::*;
use peak::parabolic_max;

/// The impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shot {
    /// Radius of body 1 (length).
    pub r1: f64,
    /// Radius of body 2 (length); `None`: the plane `y = 0`.
    pub r2: Option<f64>,
    /// Density of both bodies (mass / length^3; disks of thickness 1 in 2D).
    pub density: f64,
    /// Normal approach speed of body 1 (length / time, > 0).
    pub vn: f64,
    /// Tangential velocity of body 1 (length / time).
    pub vt: f64,
    /// Spins of bodies 1 and 2 about z (rad / time).
    pub spin: (f64, f64),
    /// Time step (time).
    pub dt: f64,
    /// Fraction of a step at which the bodies touch, in [0, 1).
    pub touch_phase: f64,
}

/// The rebound.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rebound {
    /// Normal restitution of the relative motion.
    pub e_n: f64,
    /// Tangential velocity of body 1 after the contact (length / time).
    pub vt1: f64,
    /// Normal velocity of body 1 after the contact (length / time).
    pub vn1: f64,
    /// Spins of bodies 1 and 2 after the contact (rad / time).
    pub spin: (f64, f64),
    /// Tangential velocity of body 2 after the contact (length / time).
    pub vt2: f64,
    /// Slip of the contact points after the contact,
    /// `(v_1 - v_2) . x + R_1 w_1 + R_2 w_2` (length / time).
    pub slip: f64,
    /// Contact time, touch and release interpolated inside the step (time).
    pub t_contact: f64,
    /// Largest overlap: the parabola through the largest sample and its neighbours (length).
    pub max_overlap: f64,
    /// Steps taken.
    pub steps: u64,
}

/// z component of an angular quantity (the scalar itself in 2D).
fn z_of<V: VectorOps>(w: V) -> f64 {
    w.component(V::COMPONENTS - 1)
}

fn spin_z<D: Dim>(w: f64) -> D::Angular {
    let c = [0.0, 0.0, w];
    D::Angular::from_components(&c[3 - D::Angular::COMPONENTS..])
}

/// Runs `shot` with `law` and `integrator`.
///
/// # Errors
/// Build or step errors (e.g. a time step beyond the stability limit), or a contact that does
/// not end.
pub fn run<D: Dim, L: ContactLaw<D>, I: Integrator<D>>(
    law: L,
    integrator: I,
    shot: &Shot,
) -> Result<Rebound, String> {
    let (n, t) = (D::unit(1), D::unit(0));
    let v1 = t * shot.vt - n * shot.vn;
    let gap = (3.0 + shot.touch_phase) * shot.dt;
    let mut b = Simulation::<D, L, I>::builder(law, integrator)
        .density(shot.density)
        .thickness(1.0)
        .lever_arm(LeverArm::Radius)
        .dt(shot.dt);
    let contact_dist = shot.r1 + shot.r2.unwrap_or(0.0);
    let body1 = ParticleSpec::new(n * contact_dist - v1 * gap, shot.r1)
        .with_velocity(v1)
        .with_spin(spin_z::<D>(shot.spin.0));
    b = match shot.r2 {
        Some(r2) => b
            .particle(body1)
            .particle(ParticleSpec::new(D::Vector::ZERO, r2).with_spin(spin_z::<D>(shot.spin.1))),
        None => b
            .wall(Plane::new(D::Vector::ZERO, n).map_err(|e| e.to_string())?)
            .particle(body1),
    };
    let mut sim = b.build().map_err(|e| e.to_string())?;
    let h = sim.dt();
    let overlap = |sim: &Simulation<D, L, I>| {
        let p = sim.particles();
        match shot.r2 {
            Some(_) => contact_dist - (p.pos[0] - p.pos[1]).length(),
            None => shot.r1 - p.pos[0].dot(n),
        }
    };
    let (mut xi_prev, mut t_touch, mut t_release) = (overlap(&sim), f64::NAN, f64::NAN);
    let mut samples: Vec<f64> = Vec::new();
    let max_steps = 1_000_000u64;
    let mut tail = 0u64;
    while sim.steps() < max_steps {
        sim.step().map_err(|e| e.to_string())?;
        let xi = overlap(&sim);
        let tk = sim.time();
        if t_touch.is_nan() {
            if xi > 0.0 {
                t_touch = tk - h + h * xi_prev / (xi_prev - xi);
            }
        } else if t_release.is_nan() {
            if xi <= 0.0 {
                t_release = tk - h + h * xi_prev / (xi_prev - xi);
            }
        } else {
            // Let Gear's higher derivatives flush out after the contact.
            tail += 1;
            if tail >= 20 {
                break;
            }
        }
        if xi > 0.0 && t_release.is_nan() {
            samples.push(xi);
        }
        xi_prev = xi;
    }
    if t_release.is_nan() {
        return Err(format!("contact did not end within {max_steps} steps"));
    }
    let p = sim.particles();
    let (vt2, w2, vn2) = match shot.r2 {
        Some(_) => (p.vel[1].dot(t), z_of(p.spin[1]), p.vel[1].dot(n)),
        None => (0.0, 0.0, 0.0),
    };
    let w1 = z_of(p.spin[0]);
    let vt1 = p.vel[0].dot(t);
    let vn1 = p.vel[0].dot(n);
    Ok(Rebound {
        e_n: (vn1 - vn2) / shot.vn,
        vt1,
        vn1,
        spin: (w1, w2),
        vt2,
        slip: vt1 - vt2 + shot.r1 * w1 + shot.r2.unwrap_or(0.0) * w2,
        t_contact: t_release - t_touch,
        max_overlap: parabolic_max(&samples),
        steps: sim.steps(),
    })
}
