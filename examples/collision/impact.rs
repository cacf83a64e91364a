//! Two-body impact runner shared by the `collision` example and the accuracy tests
//! (`tests/closed_forms.rs`, `tests/oblique.rs` include this file by path).
//!
//! Body 1 (radius `r1`) arrives with speed `v` at `angle` from the normal onto either an
//! equal-or-not free body 2 at rest (`Partner::Disk`) or the plane `y = 0`
//! (`Partner::Wall`). The touch normal is the lab `+y` axis, the tangent the lab `+x`
//! axis: body 1 moves with `(v sin(angle), -v cos(angle))` and touches at a prescribed
//! fraction of a time step (`touch_phase`), so that results at different resolutions share
//! the same touch phase and the convergence order is clean.
//!
//! Touch and release instants are interpolated linearly inside the step (free flight before
//! the touch is exactly linear), so the measured contact time is not quantised at `dt`.

#![allow(dead_code)]

#[path = "../common/peak.rs"]
mod peak;
use grist::prelude::*;
use peak::parabolic_max;

/// What body 1 hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Partner {
    /// A free body of radius `r2` at rest.
    Disk,
    /// The analytic plane `y = 0` (infinite mass).
    Wall,
}

/// When the contact ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Release {
    /// When the overlap returns to 0 (literal law).
    Overlap,
    /// When the unclamped normal force `Y xi - m_eff gamma_N (v_ij . n)` returns to 0
    /// (clamped law).
    NormalForce {
        /// `Y` (force / length).
        stiffness: f64,
        /// `gamma_N` (1 / time).
        gamma_n: f64,
    },
}

/// The impact to simulate.
#[derive(Clone, Copy, Debug)]
pub struct Impact {
    /// Radius of body 1 (cm).
    pub r1: f64,
    /// Radius of body 2 (cm; ignored for the wall).
    pub r2: f64,
    /// Density (g / cm^3).
    pub rho: f64,
    /// Disk thickness (2D, cm).
    pub thickness: f64,
    /// Approach speed (cm / s).
    pub speed: f64,
    /// Incidence angle from the normal (degrees, in [0, 90)).
    pub angle_deg: f64,
    /// What body 1 hits.
    pub partner: Partner,
    /// Time step (s).
    pub dt: f64,
    /// Fraction of a step, in [0, 1), at which the bodies touch.
    pub touch_phase: f64,
    /// How the end of the contact is detected.
    pub release: Release,
    /// Lever arm of tangential forces.
    pub lever_arm: LeverArm,
}

impl Impact {
    /// The example's defaults (paper parameters): two R = 0.1 cm disks at 10 cm/s head-on,
    /// literal release; `dt` must still be set.
    pub fn new(dt: f64) -> Self {
        Self {
            r1: 0.1,
            r2: 0.1,
            rho: 2.5,
            thickness: 1.0,
            speed: 10.0,
            angle_deg: 0.0,
            partner: Partner::Disk,
            dt,
            touch_phase: 0.5,
            release: Release::Overlap,
            lever_arm: LeverArm::Radius,
        }
    }
}

/// Masses of the two bodies (g) in dimension `D`: `m_2 = inf` for the wall.
pub fn masses<D: Dim>(imp: &Impact) -> (f64, f64) {
    let m1 = imp.rho * D::volume(imp.r1, imp.thickness);
    let m2 = match imp.partner {
        Partner::Disk => imp.rho * D::volume(imp.r2, imp.thickness),
        Partner::Wall => f64::INFINITY,
    };
    (m1, m2)
}

/// Effective mass of the contact (g), Eq. 7.
pub fn effective_mass<D: Dim>(imp: &Impact) -> f64 {
    let (m1, m2) = masses::<D>(imp);
    if m2.is_infinite() {
        m1
    } else {
        m1 * m2 / (m1 + m2)
    }
}

/// The measured outcome.
#[derive(Clone, Copy, Debug, Default)]
pub struct Outcome {
    /// Normal restitution `-(v_ij . n)_out / (v_ij . n)_in`.
    pub e_n: f64,
    /// Contact duration (s), touch and release interpolated inside the step.
    pub t_contact: f64,
    /// Largest overlap (cm; parabola through the largest sample and its neighbours).
    pub max_overlap: f64,
    /// Normal (lab y) velocity of body 1 after the contact (cm / s).
    pub vn_out: f64,
    /// Tangential (lab x) velocity of body 1 after the contact (cm / s).
    pub vt_out: f64,
    /// Spin of body 1 about the axis normal to the impact plane (z) after contact (rad / s).
    pub omega_out: f64,
    /// Normal (lab y) velocity of body 1 before the contact (cm / s).
    pub vn_in: f64,
    /// Tangential (lab x) velocity of body 1 before the contact (cm / s).
    pub vt_in: f64,
    /// Kinetic energy before the contact (erg).
    pub energy_in: f64,
    /// Kinetic energy after the contact (erg).
    pub energy_out: f64,
    /// Largest value of kinetic plus stored elastic energy during the run (erg).
    pub energy_max: f64,
    /// Angular momentum about the origin (z component) before and after (g cm^2 / s).
    pub angular_momentum: (f64, f64),
    /// Steps taken.
    pub steps: u64,
    /// Time step (s).
    pub dt: f64,
}

/// z component of an angular quantity (the scalar itself in 2D).
pub fn z_of<V: VectorOps>(w: V) -> f64 {
    w.component(V::COMPONENTS - 1)
}

/// Runs the impact with `law` and `integrator` in dimension `D`.
///
/// # Errors
/// Build or step errors of the simulation, or a contact that never ends.
pub fn run<D: Dim, L: ContactLaw<D>, I: Integrator<D>>(
    law: L,
    integrator: I,
    imp: &Impact,
) -> Result<Outcome, String> {
    if !(0.0..90.0).contains(&imp.angle_deg) {
        return Err(format!("angle {} deg: expected [0, 90)", imp.angle_deg));
    }
    if !(0.0..1.0).contains(&imp.touch_phase) {
        return Err(format!("touch phase {}: expected [0, 1)", imp.touch_phase));
    }
    let n = D::unit(1);
    let t = D::unit(0);
    let a = imp.angle_deg.to_radians();
    let v1 = t * (imp.speed * a.sin()) - n * (imp.speed * a.cos());
    // Free flight over (3 + phase) steps ends exactly at the touch.
    let t_gap = (3.0 + imp.touch_phase) * imp.dt;
    let (m1, m2) = masses::<D>(imp);
    let m_eff = effective_mass::<D>(imp);
    let mut b = Simulation::<D, L, I>::builder(law, integrator)
        .density(imp.rho)
        .thickness(imp.thickness)
        .lever_arm(imp.lever_arm)
        .dt(imp.dt);
    match imp.partner {
        Partner::Disk => {
            let x1 = n * (imp.r1 + imp.r2) - v1 * t_gap;
            b = b
                .particle(ParticleSpec::new(x1, imp.r1).with_velocity(v1))
                .particle(ParticleSpec::new(D::Vector::ZERO, imp.r2));
        }
        Partner::Wall => {
            let x1 = n * imp.r1 - v1 * t_gap;
            b = b
                .wall(Plane::new(D::Vector::ZERO, n).map_err(|e| e.to_string())?)
                .particle(ParticleSpec::new(x1, imp.r1).with_velocity(v1));
        }
    }
    let mut sim = b.build().map_err(|e| e.to_string())?;
    let h = sim.dt();

    // Overlap, normal and normal relative velocity of the contact at the current state.
    let probe = |sim: &Simulation<D, L, I>| -> (f64, f64, D::Vector) {
        let p = sim.particles();
        match imp.partner {
            Partner::Disk => {
                let d = p.pos[0] - p.pos[1];
                let dist = d.length();
                let nn = d / dist;
                let vn = (p.vel[0] - p.vel[1]).dot(nn);
                (imp.r1 + imp.r2 - dist, vn, nn)
            }
            Partner::Wall => (imp.r1 - p.pos[0].dot(n), p.vel[0].dot(n), n),
        }
    };
    let release_value = |xi: f64, vn: f64| -> f64 {
        match imp.release {
            Release::Overlap => xi,
            // The unclamped force is continuous and reaches 0 before the overlap does.
            Release::NormalForce { stiffness, gamma_n } => stiffness * xi - m_eff * gamma_n * vn,
        }
    };
    let vn_rel_in = probe(&sim).1;
    let energy_in = sim.particles().kinetic_energy();
    let l_in = z_of(sim.particles().angular_momentum());
    let mut energy_max = sim.total_energy();

    let (mut xi_prev, _, _) = probe(&sim);
    let mut g_prev = f64::NAN;
    let mut t_touch = f64::NAN;
    let mut t_release = f64::NAN;
    let mut samples: Vec<f64> = Vec::new();
    let tc_guess = law_contact_time(&sim, m_eff);
    let max_steps = (50.0 * (t_gap + tc_guess) / h).ceil() as u64 + 1000;
    let mut tail = 0u64;
    while sim.steps() < max_steps {
        sim.step().map_err(|e| e.to_string())?;
        energy_max = energy_max.max(sim.total_energy());
        let (xi, vn, _) = probe(&sim);
        let tk = sim.time();
        if t_touch.is_nan() {
            if xi > 0.0 {
                t_touch = tk - h + h * xi_prev / (xi_prev - xi);
                g_prev = release_value(xi, vn);
                samples.push(xi);
            }
        } else if t_release.is_nan() {
            let g = release_value(xi, vn);
            if g <= 0.0 {
                t_release = tk - h + h * g_prev / (g_prev - g);
            } else {
                samples.push(xi);
                g_prev = g;
            }
        } else {
            // Let Gear's higher derivatives flush out after the force switched off.
            tail += 1;
            if tail as f64 * h > tc_guess.max(50.0 * h) {
                break;
            }
        }
        xi_prev = xi;
    }
    if t_release.is_nan() {
        return Err(format!("contact did not end within {max_steps} steps"));
    }
    let p = sim.particles();
    let (_, vn_rel_out, _) = probe(&sim);
    let _ = (m1, m2);
    Ok(Outcome {
        e_n: -vn_rel_out / vn_rel_in,
        t_contact: t_release - t_touch,
        max_overlap: parabolic_max(&samples),
        vn_out: p.vel[0].dot(n),
        vt_out: p.vel[0].dot(t),
        omega_out: z_of(p.spin[0]),
        vn_in: v1.dot(n),
        vt_in: v1.dot(t),
        energy_in,
        energy_out: p.kinetic_energy(),
        energy_max,
        angular_momentum: (l_in, z_of(p.angular_momentum())),
        steps: sim.steps(),
        dt: h,
    })
}

fn law_contact_time<D: Dim, L: ContactLaw<D>, I: Integrator<D>>(
    sim: &Simulation<D, L, I>,
    m_eff: f64,
) -> f64 {
    sim.law().timescale(m_eff).contact_time
}
