//! Property-test kit for contact laws (feature `testing`): proptest strategies for contact
//! configurations and invariant checks any user can run on their own law.
//!
//! Strategies (2D and 3D through the dimension parameter):
//! - [`touching_pair`] / [`separated_pair`]: two bodies with random radii, overlap (or gap),
//!   velocities and spins ([`PairConfig`]);
//! - [`rigid_motion`]: a rigid rotation, translation and velocity boost ([`RigidMotion`]);
//! - [`impact`]: a two-body impact at an incidence angle from 0 to 89 degrees, on a free body
//!   or on a plane wall ([`ImpactConfig`]).
//!
//! Checks (each returns `Err(TestCaseError)` with a message on violation, so `?` works inside
//! `proptest!` blocks and [`TestRunner::run`](proptest::test_runner::TestRunner::run)):
//! - [`check_zero_force_without_overlap`]: separated bodies feel no force or torque through
//!   the engine's geometry;
//! - [`check_coulomb_cap`]: `|F_T| <= mu |F_N|` (up to rounding) and `F_T` perpendicular to
//!   `n`, over repeated evaluations so that history laws build up their state;
//! - [`check_action_reaction`]: through the engine, the force on `j` is minus the force on
//!   `i`, the torques are `-a n x F_T` on both (same sign, MODEL.md section 1) plus the law's
//!   couple `M` on `i` and `-M` on `j`, the law's torque seen from `j` is `-M`, and
//!   exchanging the bodies' order changes nothing physical;
//! - [`check_objectivity`]: rotating, translating and boosting the pair rotates the force
//!   and the law's torque;
//! - [`check_dissipation`]: the dissipated power
//!   `-(F_N v_n + F_T . v_t + M . w_rel) - dE_stored/dt` is never negative (for laws meant to
//!   be dissipative; `M . w_rel` is the rolling work of a law with a torque);
//! - [`check_unloading_continuity`]: a contact loaded in sliding and then unloaded along a
//!   smooth path with a slightly reversed slip keeps a continuous tangential force (a
//!   Coulomb reset that drops the spring's stored energy makes it jump);
//! - [`check_energy_over_contact`]: kinetic plus stored elastic energy never rises over a
//!   whole two-body contact, at any incidence angle (friction that injects energy at
//!   grazing impacts is a known bug class).
//!
//! Running: [`deterministic_runner`] gives a proptest runner with a fixed seed and no
//! failure-persistence files, and proptest itself is re-exported
//! ([`proptest`](mod@proptest)), so the kit works without a direct proptest dependency or
//! knowing its runner configuration.
//!
//! # Examples
//! A user's law (a Hookean spring with a linear dashpot and capped viscous friction) goes
//! through the kit:
//! ```
//! use grist::prelude::*;
//! use grist::testing::*;
//!
//! #[derive(Clone, Debug)]
//! struct MyLaw { k: f64, damping: f64, mu: f64 }
//!
//! impl<D: Dim> ContactLaw<D> for MyLaw {
//!     type History = ();
//!     fn force(&self, g: &ContactGeometry<D>, _h: &mut ()) -> ContactForce<D> {
//!         let f_n = (self.k * g.overlap - self.damping * g.m_eff * g.normal_velocity).max(0.0);
//!         let s = g.slip.length();
//!         let f_t = if s > 0.0 {
//!             let mag = (self.damping * g.m_eff * s).min(self.mu * f_n);
//!             g.slip * (-mag / s)
//!         } else {
//!             D::Vector::ZERO
//!         };
//!         ContactForce { normal: f_n, tangential: f_t }
//!     }
//!     fn timescale(&self, m_eff: f64) -> ContactTimescale {
//!         let omega0 = (self.k / m_eff).sqrt();
//!         ContactTimescale { contact_time: std::f64::consts::PI / omega0, omega0 }
//!     }
//!     fn stored_energy(&self, g: &ContactGeometry<D>, _h: &()) -> f64 {
//!         0.5 * self.k * g.overlap * g.overlap
//!     }
//!     fn friction_coefficient(&self) -> Option<f64> { Some(self.mu) }
//! }
//!
//! let law = MyLaw { k: 8.0e6, damping: 500.0, mu: 0.4 };
//! // 32 cases from seed 7: the same cases on every run and machine, no persistence files.
//! let mut runner = deterministic_runner(32, 7);
//! runner.run(&(touching_pair::<D2>(Scales::default()), rigid_motion::<D2>()), |(c, m)| {
//!     check_coulomb_cap(&law, &c)?;
//!     check_action_reaction(&law, &c)?;
//!     check_objectivity(&law, &c, &m)?;
//!     check_dissipation(&law, &c)?;
//!     Ok(())
//! }).unwrap();
//! runner.run(&separated_pair::<D3>(Scales::default()), |c| {
//!     check_zero_force_without_overlap(&law, &c)
//! }).unwrap();
//! let mut runner = deterministic_runner(8, 7);
//! runner.run(&impact::<D2>(Scales::default()), |i| check_energy_over_contact(&law, &i, 1e-6))
//!     .unwrap();
//! ```

use crate::boundary::Plane;
use crate::contact::{
    pair_geometry, ContactForce, ContactGeometry, ContactLaw, LeverArm, RollingKinematics,
};
use crate::dim::{Dim, VectorOps};
use crate::integrate::{SymplecticEuler, VelocityVerlet};
use crate::particles::ParticleSpec;
use crate::sim::Simulation;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// proptest, re-exported: the kit's strategies and errors are its types, so a user can
/// write `grist::testing::proptest::...` without depending on it directly.
pub use proptest;
pub use proptest::test_runner::{TestCaseError, TestRunner};

/// A proptest runner for `cases` cases drawn from the fixed seed `seed`, with no
/// failure-persistence files: the same cases on every run and machine (a failure prints
/// the shrunk case; rerunning reproduces it). Equivalent to
/// `TestRunner::new(Config { cases, failure_persistence: None,
/// rng_seed: RngSeed::Fixed(seed), ..Config::default() })`.
#[must_use]
pub fn deterministic_runner(cases: u32, seed: u64) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    })
}

/// Ranges of the generated configurations (paper's CGS units by default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    /// Smallest and largest radius (length).
    pub radius: (f64, f64),
    /// Largest speed component (length / time).
    pub speed: f64,
    /// Largest spin component (rad / time).
    pub spin: f64,
    /// Largest overlap as a fraction of the smaller radius (for [`touching_pair`]), and the
    /// largest gap as the same fraction (for [`separated_pair`]).
    pub overlap_fraction: f64,
    /// Density (mass / length^3); masses follow from it like in the simulation.
    pub density: f64,
    /// Time step handed to the law in the geometry (time).
    pub dt: f64,
}

impl Default for Scales {
    /// Radii 0.05-0.2 cm, speeds up to 20 cm/s, spins up to 300 rad/s, overlaps up to 2 %
    /// of the smaller radius, density 2.5 g/cm^3, dt = 1e-6 s.
    fn default() -> Self {
        Self {
            radius: (0.05, 0.2),
            speed: 20.0,
            spin: 300.0,
            overlap_fraction: 0.02,
            density: 2.5,
            dt: 1e-6,
        }
    }
}

/// Two bodies with their state: the input of the instantaneous checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairConfig<D: Dim> {
    /// Centres of `i` and `j` (length).
    pub pos: (D::Vector, D::Vector),
    /// Velocities (length / time).
    pub vel: (D::Vector, D::Vector),
    /// Spins (rad / time).
    pub spin: (D::Angular, D::Angular),
    /// Radii (length).
    pub radius: (f64, f64),
    /// Density of both bodies (mass / length^3); 2D disks have thickness 1.
    pub density: f64,
    /// Time step for the geometry (time).
    pub dt: f64,
}

impl<D: Dim> PairConfig<D> {
    /// Masses of `i` and `j` (density times [`Dim::volume`] with thickness 1).
    #[must_use]
    pub fn masses(&self) -> (f64, f64) {
        (
            self.density * D::volume(self.radius.0, 1.0),
            self.density * D::volume(self.radius.1, 1.0),
        )
    }
    /// The engine's contact geometry of the pair, `None` without overlap.
    #[must_use]
    pub fn geometry(&self) -> Option<ContactGeometry<D>> {
        let (mi, mj) = self.masses();
        pair_geometry::<D>(
            self.pos,
            self.vel,
            self.spin,
            self.radius,
            (1.0 / mi, 1.0 / mj),
            self.dt,
        )
    }
    /// The engine's rotational kinematics of the pair (relative spin, `R_eff`, `I_r`), for
    /// laws with a torque ([`ContactLaw::torque`]).
    #[must_use]
    pub fn kinematics(&self) -> RollingKinematics<D> {
        let (mi, mj) = self.masses();
        RollingKinematics::pair(self.spin, self.radius, (1.0 / mi, 1.0 / mj))
    }
    /// The same pair with `i` and `j` exchanged.
    #[must_use]
    pub fn swapped(&self) -> Self {
        Self {
            pos: (self.pos.1, self.pos.0),
            vel: (self.vel.1, self.vel.0),
            spin: (self.spin.1, self.spin.0),
            radius: (self.radius.1, self.radius.0),
            ..*self
        }
    }
    /// The pair seen after a rigid motion: positions rotated about the origin and
    /// translated, velocities rotated and boosted, spins rotated (3D).
    #[must_use]
    pub fn moved(&self, m: &RigidMotion<D>) -> Self {
        let x = |p: D::Vector| D::rotate(p, m.rotation) + m.translation;
        let v = |u: D::Vector| D::rotate(u, m.rotation) + m.boost;
        Self {
            pos: (x(self.pos.0), x(self.pos.1)),
            vel: (v(self.vel.0), v(self.vel.1)),
            spin: (
                rotate_angular::<D>(self.spin.0, m.rotation),
                rotate_angular::<D>(self.spin.1, m.rotation),
            ),
            ..*self
        }
    }
    fn specs(&self) -> (ParticleSpec<D>, ParticleSpec<D>) {
        (
            ParticleSpec::new(self.pos.0, self.radius.0)
                .with_velocity(self.vel.0)
                .with_spin(self.spin.0),
            ParticleSpec::new(self.pos.1, self.radius.1)
                .with_velocity(self.vel.1)
                .with_spin(self.spin.1),
        )
    }
}

/// Rotates a spin by the rotation vector `phi` (3D); 2D spins are invariant.
fn rotate_angular<D: Dim>(w: D::Angular, phi: D::Angular) -> D::Angular {
    if D::Angular::COMPONENTS == 1 {
        return w;
    }
    let c: Vec<f64> = (0..D::N).map(|k| w.component(k)).collect();
    let r = D::rotate(D::Vector::from_components(&c), phi);
    let back: Vec<f64> = (0..D::N).map(|k| r.component(k)).collect();
    D::Angular::from_components(&back)
}

/// A rigid motion of the observer: rotation (rotation vector; an angle in 2D), translation
/// and a uniform velocity boost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidMotion<D: Dim> {
    /// Rotation about the origin (rad; axis times angle in 3D).
    pub rotation: D::Angular,
    /// Translation (length).
    pub translation: D::Vector,
    /// Velocity added to both bodies (length / time).
    pub boost: D::Vector,
}

fn vector<D: Dim>(scale: f64) -> impl Strategy<Value = D::Vector> {
    proptest::collection::vec(-1.0f64..1.0, D::N)
        .prop_map(move |c| D::Vector::from_components(&c) * scale)
}

fn angular<D: Dim>(scale: f64) -> impl Strategy<Value = D::Angular> {
    proptest::collection::vec(-1.0f64..1.0, D::Angular::COMPONENTS)
        .prop_map(move |c| D::Angular::from_components(&c) * scale)
}

fn direction<D: Dim>() -> impl Strategy<Value = D::Vector> {
    proptest::collection::vec(-1.0f64..1.0, D::N).prop_filter_map("zero direction", |c| {
        let v = D::Vector::from_components(&c);
        let l = v.length();
        (l > 0.1).then(|| v / l)
    })
}

fn pair<D: Dim>(s: Scales, sign: f64) -> impl Strategy<Value = PairConfig<D>> {
    (
        s.radius.0..=s.radius.1,
        s.radius.0..=s.radius.1,
        1e-3f64..1.0,
        direction::<D>(),
        vector::<D>(1.0),
        vector::<D>(s.speed),
        vector::<D>(s.speed),
        angular::<D>(s.spin),
        angular::<D>(s.spin),
    )
        .prop_map(move |(ri, rj, f, n, centre, vi, vj, wi, wj)| {
            let dist = ri + rj - sign * f * s.overlap_fraction * ri.min(rj);
            PairConfig {
                pos: (centre + n * dist, centre),
                vel: (vi, vj),
                spin: (wi, wj),
                radius: (ri, rj),
                density: s.density,
                dt: s.dt,
            }
        })
}

/// Two overlapping bodies (overlap up to `overlap_fraction` of the smaller radius) with
/// random velocities and spins.
pub fn touching_pair<D: Dim>(s: Scales) -> impl Strategy<Value = PairConfig<D>> {
    pair::<D>(s, 1.0)
}

/// Two bodies separated by a gap (up to `overlap_fraction` of the smaller radius, at least
/// 0.1 % of it) with random velocities and spins.
pub fn separated_pair<D: Dim>(s: Scales) -> impl Strategy<Value = PairConfig<D>> {
    pair::<D>(s, -1.0)
}

/// A rigid rotation (any angle), a translation up to 10 length units and a boost up to 10
/// length / time per component.
pub fn rigid_motion<D: Dim>() -> impl Strategy<Value = RigidMotion<D>> {
    (
        angular::<D>(std::f64::consts::PI),
        vector::<D>(10.0),
        vector::<D>(10.0),
    )
        .prop_map(|(rotation, translation, boost)| RigidMotion {
            rotation,
            translation,
            boost,
        })
}

/// What the first body of an [`ImpactConfig`] hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImpactPartner {
    /// A free body at rest.
    Body,
    /// An analytic plane wall.
    Wall,
}

/// A two-body impact: body 1 approaches body 2 (or the wall `y = 0`) at `angle` from the
/// normal, with its own spin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactConfig<D: Dim> {
    /// Radii of body 1 and body 2 (length; the second is unused for the wall).
    pub radius: (f64, f64),
    /// Approach speed (length / time).
    pub speed: f64,
    /// Incidence angle from the normal (degrees, 0 to 89).
    pub angle_deg: f64,
    /// Spin of body 1 (rad / time).
    pub spin: D::Angular,
    /// What body 1 hits.
    pub partner: ImpactPartner,
    /// Density (mass / length^3).
    pub density: f64,
    /// Steps per contact time of the stiffest contact.
    pub steps_per_contact: f64,
}

/// Two-body impacts at incidence angles from 0 to 89 degrees, on a free body or on a wall,
/// with random sizes, speeds up to `s.speed` and spins up to `s.spin`; 100 steps per contact.
pub fn impact<D: Dim>(s: Scales) -> impl Strategy<Value = ImpactConfig<D>> {
    (
        s.radius.0..=s.radius.1,
        s.radius.0..=s.radius.1,
        (0.1 * s.speed)..=s.speed,
        0.0f64..=89.0,
        angular::<D>(s.spin),
        prop::bool::ANY,
    )
        .prop_map(move |(r1, r2, speed, angle_deg, spin, wall)| ImpactConfig {
            radius: (r1, r2),
            speed,
            angle_deg,
            spin,
            partner: if wall {
                ImpactPartner::Wall
            } else {
                ImpactPartner::Body
            },
            density: s.density,
            steps_per_contact: 100.0,
        })
}

fn fail(msg: String) -> TestCaseError {
    TestCaseError::fail(msg)
}

/// One evaluation as the engine does it: the force, then (for laws with a torque) the
/// torque on `i` from the same history and the force.
fn evaluate<D: Dim, L: ContactLaw<D>>(
    law: &L,
    g: &ContactGeometry<D>,
    k: &RollingKinematics<D>,
    h: &mut L::History,
) -> (ContactForce<D>, D::Angular) {
    let f = law.force(g, h);
    let m = if L::HAS_TORQUE {
        law.torque(g, k, h, &f)
    } else {
        D::Angular::ZERO
    };
    (f, m)
}

/// The contact geometry of an overlapping configuration, or the failure the instantaneous
/// checks report for a separated one.
fn overlapping<D: Dim>(c: &PairConfig<D>) -> Result<ContactGeometry<D>, TestCaseError> {
    c.geometry()
        .ok_or_else(|| fail("configuration does not overlap: use touching_pair".into()))
}

fn build_pair<D: Dim, L: ContactLaw<D>>(
    law: &L,
    c: &PairConfig<D>,
    lever: LeverArm,
) -> Result<Simulation<D, L, SymplecticEuler>, TestCaseError> {
    let (a, b) = c.specs();
    Simulation::<D, _, _>::builder(law.clone(), SymplecticEuler)
        .density(c.density)
        .thickness(1.0)
        .lever_arm(lever)
        .allow_initial_overlap(true)
        .particle(a)
        .particle(b)
        .build()
        .map_err(|e| fail(format!("the simulation refused the pair: {e}")))
}

/// Separated bodies (see [`separated_pair`]) feel no force and no torque: the engine's
/// geometry never hands a non-touching pair to the law.
///
/// # Errors
/// A [`TestCaseError`] describing the violation.
pub fn check_zero_force_without_overlap<D: Dim, L: ContactLaw<D>>(
    law: &L,
    c: &PairConfig<D>,
) -> Result<(), TestCaseError> {
    if c.geometry().is_some() {
        return Err(fail("configuration overlaps: use separated_pair".into()));
    }
    let sim = build_pair(law, c, LeverArm::Radius)?;
    let p = sim.particles();
    for k in 0..2 {
        if p.force[k] != D::Vector::ZERO || p.torque[k] != D::Angular::ZERO {
            return Err(fail(format!(
                "separated bodies feel force {:?}, torque {:?}",
                p.force[k], p.torque[k]
            )));
        }
    }
    Ok(())
}

/// `|F_T| <= mu |F_N|` (relative rounding `1e-12`) and `F_T` perpendicular to the normal,
/// over 20 successive evaluations of the same geometry (history laws accumulate state); the
/// torque of a law with [`ContactLaw::HAS_TORQUE`] is finite.
/// Laws without [`ContactLaw::friction_coefficient`] are only checked for perpendicularity.
///
/// # Errors
/// A [`TestCaseError`] describing the violation.
pub fn check_coulomb_cap<D: Dim, L: ContactLaw<D>>(
    law: &L,
    c: &PairConfig<D>,
) -> Result<(), TestCaseError> {
    let g = overlapping(c)?;
    let kin = c.kinematics();
    let mut h = L::History::default();
    for k in 0..20 {
        let (f, m) = evaluate(law, &g, &kin, &mut h);
        let ft = f.tangential.length();
        if !(f.normal.is_finite() && f.tangential.is_finite() && m.is_finite()) {
            return Err(fail(format!(
                "evaluation {k}: non-finite force {f:?} or torque {m:?}"
            )));
        }
        if let Some(mu) = law.friction_coefficient() {
            let cap = mu * f.normal.abs();
            if ft > cap * (1.0 + 1e-12) + 1e-300 {
                return Err(fail(format!(
                    "evaluation {k}: |F_T| = {ft:e} exceeds mu |F_N| = {cap:e}"
                )));
            }
        }
        let along = f.tangential.dot(g.normal).abs();
        if along > 1e-12 * ft.max(f.normal.abs()) {
            return Err(fail(format!(
                "evaluation {k}: tangential force has a normal component {along:e}"
            )));
        }
    }
    Ok(())
}

fn rel_close<V: VectorOps>(a: V, b: V, scale: f64, tol: f64) -> bool {
    (a - b).length() <= tol * scale
}

/// Action = reaction through the engine: the force on `j` is minus the force on `i`; the
/// torques are `-a_i n x F_T + M` and `-a_j n x F_T - M` (same sign for the lever-arm part,
/// MODEL.md section 1; `M` the law's couple, [`ContactLaw::torque`]), so with the
/// contact-point lever arm the pair's total torque about the origin vanishes; exchanging the
/// order of the two bodies leaves every physical force and torque unchanged, and the law's
/// torque seen from `j` is minus the torque on `i` (`M(j, i) = -M(i, j)`).
///
/// # Errors
/// A [`TestCaseError`] describing the violation.
pub fn check_action_reaction<D: Dim, L: ContactLaw<D>>(
    law: &L,
    c: &PairConfig<D>,
) -> Result<(), TestCaseError> {
    let g = overlapping(c)?;
    let tol = 1e-10;
    let (f, m) = evaluate(law, &g, &c.kinematics(), &mut L::History::default());
    if L::HAS_TORQUE {
        let sw = c.swapped();
        let gs = overlapping(&sw)?;
        let (fs, ms) = evaluate(law, &gs, &sw.kinematics(), &mut L::History::default());
        let mscale = m.length() + (f.normal.abs() + fs.normal.abs()) * g.radius_i.min(g.radius_j);
        if !rel_close(ms, -m, mscale, tol) {
            return Err(fail(format!(
                "torque seen from j {ms:?} is not minus the torque on i {m:?}"
            )));
        }
    }
    // Radius lever arm: torque / R equal on both bodies once the couple is taken off.
    let ab = build_pair(law, c, LeverArm::Radius)?;
    let ba = build_pair(law, &c.swapped(), LeverArm::Radius)?;
    let (p, q) = (ab.particles(), ba.particles());
    // The law's couple as the engine's first force evaluation has it (at the engine's dt).
    let m = if L::HAS_TORQUE {
        let ge = ContactGeometry { dt: ab.dt(), ..g };
        evaluate(law, &ge, &c.kinematics(), &mut L::History::default()).1
    } else {
        m
    };
    let scale = p.force[0].length().max(p.force[1].length());
    if !rel_close(p.force[0], -p.force[1], scale, tol) {
        return Err(fail(format!(
            "force on j {:?} is not minus the force on i {:?}",
            p.force[1], p.force[0]
        )));
    }
    if !rel_close(p.force[0], q.force[1], scale, tol)
        || !rel_close(p.force[1], q.force[0], scale, tol)
    {
        return Err(fail(format!(
            "swapping i and j changes the force on body 1: {:?} vs {:?}",
            p.force[0], q.force[1]
        )));
    }
    let (ta, tb) = (
        (p.torque[0] - m) * (1.0 / c.radius.0),
        (p.torque[1] + m) * (1.0 / c.radius.1),
    );
    let tscale = ta.length().max(tb.length());
    if !rel_close(ta, tb, tscale, tol) {
        return Err(fail(format!(
            "torques per lever arm differ (sign trap?): {ta:?} vs {tb:?}"
        )));
    }
    let tq = (q.torque[1] - m) * (1.0 / c.radius.0);
    if !rel_close(ta, tq, tscale + m.length() / c.radius.0, tol) {
        return Err(fail(format!(
            "swapping i and j changes the torque on body 1: {ta:?} vs {tq:?}"
        )));
    }
    // Contact-point lever arm: zero total torque about the origin.
    let cp = build_pair(law, c, LeverArm::ContactPoint)?;
    let p = cp.particles();
    let total =
        D::cross(p.pos[0], p.force[0]) + D::cross(p.pos[1], p.force[1]) + p.torque[0] + p.torque[1];
    let lscale = scale * (p.pos[0].length() + p.pos[1].length() + g.radius_i + g.radius_j);
    if total.length() > tol * lscale {
        return Err(fail(format!(
            "contact-point lever arm leaves the torque {total:?} unbalanced"
        )));
    }
    Ok(())
}

/// Objectivity: the force of the rigidly moved pair (see [`PairConfig::moved`]) is the
/// rotated force: same `F_N`, `F_T' = R F_T` (relative tolerance `1e-9` plus the effect of
/// rounding the moved coordinates, from the force's finite-difference sensitivities); the
/// law's torque is the rotated torque, `M' = R M` (relative tolerance `1e-9`).
///
/// # Errors
/// A [`TestCaseError`] describing the violation.
pub fn check_objectivity<D: Dim, L: ContactLaw<D>>(
    law: &L,
    c: &PairConfig<D>,
    m: &RigidMotion<D>,
) -> Result<(), TestCaseError> {
    let g = overlapping(c)?;
    let moved = c.moved(m);
    let gm = moved
        .geometry()
        .ok_or_else(|| fail("moved configuration lost its overlap".into()))?;
    let eval = |g: &ContactGeometry<D>| law.force(g, &mut L::History::default());
    let f = eval(&g);
    let fm = eval(&gm);
    if L::HAS_TORQUE {
        let (_, t) = evaluate(law, &g, &c.kinematics(), &mut L::History::default());
        let (_, tm) = evaluate(law, &gm, &moved.kinematics(), &mut L::History::default());
        let rotated = rotate_angular::<D>(t, m.rotation);
        let tscale = t.length() + (f.normal.abs() + f.tangential.length()) * g.radius_i;
        if (rotated - tm).length() > 1e-9 * tscale {
            return Err(fail(format!(
                "the torque does not rotate with the pair: R M = {rotated:?}, got {tm:?}"
            )));
        }
    }
    // Rounding: moving the pair perturbs the overlap by about eps times the coordinates and
    // the velocities by eps times their size; the force may change by that times its
    // sensitivity (estimated by finite differences), which matters when F_N nearly cancels.
    let eps = 16.0 * f64::EPSILON;
    let dx = eps
        * (c.pos.0.length() + c.pos.1.length() + m.translation.length() + g.radius_i + g.radius_j);
    let vmag = c.vel.0.length()
        + c.vel.1.length()
        + m.boost.length()
        + c.spin.0.length() * g.radius_i
        + c.spin.1.length() * g.radius_j;
    let dv = eps * vmag;
    let change = |h: &ContactGeometry<D>| {
        let fh = eval(h);
        (fh.normal - f.normal).abs() + (fh.tangential - f.tangential).length()
    };
    let hx = 1e-6 * g.overlap;
    let mut gx = g;
    gx.overlap += hx;
    let hv = 1e-6 * (vmag + 1e-30);
    let mut gv = g;
    gv.normal_velocity += hv;
    let slip = g.slip.length();
    let mut gs = g;
    gs.slip = g.slip * (1.0 + 1e-6);
    let rounding = 10.0
        * (change(&gx) / hx * dx
            + change(&gv) / hv * dv
            + if slip > 0.0 {
                (change(&gs) / (1e-6 * slip) + f.tangential.length() / slip) * dv
            } else {
                0.0
            });
    let scale = f.normal.abs() + f.tangential.length();
    let tol = 1e-9;
    if (f.normal - fm.normal).abs() > tol * scale + rounding {
        return Err(fail(format!(
            "F_N changes under a rigid motion: {} vs {}",
            f.normal, fm.normal
        )));
    }
    let rotated = D::rotate(f.tangential, m.rotation);
    if (rotated - fm.tangential).length() > tol * scale + rounding {
        return Err(fail(format!(
            "F_T does not rotate with the pair: R F_T = {rotated:?}, got {:?}",
            fm.tangential
        )));
    }
    Ok(())
}

/// Dissipated power never negative: `D = -(F_N v_n + F_T . v_t + M . w_rel) - dE_s/dt >= 0`,
/// where the first term is the power the contact forces and the law's couple `M` (on `i`;
/// `-M` on `j`, so its power is `M . (w_i - w_j)`) take from the relative motion and `E_s` the
/// law's [`ContactLaw::stored_energy`], its rate taken by a finite difference along the
/// relative motion (with the law's own history update). For laws meant to be dissipative
/// (or conservative); tolerance `1e-6` of the power scale.
///
/// # Errors
/// A [`TestCaseError`] describing the violation.
pub fn check_dissipation<D: Dim, L: ContactLaw<D>>(
    law: &L,
    c: &PairConfig<D>,
) -> Result<(), TestCaseError> {
    let g0 = overlapping(c)?;
    let k = c.kinematics();
    // A small step along the relative motion: the overlap changes by -v_n delta.
    let speed = g0.normal_velocity.abs() + g0.slip.length() + 1e-30;
    let delta = 1e-6 * g0.overlap / speed;
    // Let history laws build up their state at the configuration's time step first.
    let mut h = L::History::default();
    for _ in 0..20 {
        let _ = evaluate(law, &g0, &k, &mut h);
    }
    let mut g = g0;
    g.dt = delta;
    let (f, m) = evaluate(law, &g, &k, &mut h);
    let e0 = law.stored_energy(&g, &h);
    let mut g1 = g;
    g1.overlap = g.overlap - g.normal_velocity * delta;
    let mut h1 = h;
    let _ = evaluate(law, &g1, &k, &mut h1);
    let e1 = law.stored_energy(&g1, &h1);
    let p_in = f.normal * g.normal_velocity + f.tangential.dot(g.slip) + m.dot(k.relative_spin);
    let dissipated = -p_in - (e1 - e0) / delta;
    let scale = f.normal.abs() * g.normal_velocity.abs()
        + f.tangential.length() * g.slip.length()
        + m.length() * k.relative_spin.length()
        + law.stored_energy(&g, &h) / delta * 1e-9;
    if dissipated < -1e-6 * scale {
        return Err(fail(format!(
            "negative dissipation {dissipated:e} (power scale {scale:e}): the law creates energy"
        )));
    }
    Ok(())
}

/// Number of steps of the unloading path of [`check_unloading_continuity`].
const UNLOADING_STEPS: u32 = 200;

/// The tangential force stays continuous when a loaded contact unloads: a Coulomb reset must
/// not throw the spring's stored energy away.
///
/// The contact of `c` is first loaded along its slip (the law evaluated at the configuration,
/// with its time step doubled at each evaluation until `|F_T|` reaches `mu |F_N|`, at most 64
/// times), evaluated once at rest (zero slip and normal velocity: the dashpots' share
/// drops), then unloaded along a smooth path of 200 steps of the
/// configuration's `dt`: the overlap falls linearly to a tenth, with the matching separating
/// normal velocity, while the slip is reversed and tiny (`1e-6` of the loading slip), the
/// state of an unloading oblique contact whose contact point turns back. Along that path a
/// continuous law changes `F_T` per step by at most what the falling cap and the falling
/// stiffness allow; the check accepts
/// `|Delta F_T| <= 4 (mu |Delta F_N| + |F_T| |Delta xi| / xi) + 1e-9 (|F_N| + |F_T|)` per step
/// (`|Delta F_N|` in place of `mu |Delta F_N|` for laws without a friction coefficient). A
/// spring that is zeroed when the capped force points along the reversed slip (the reset
/// `CundallStrack` and `HertzMindlin` had before issue 13) drops `F_T` from the cap to about
/// 0 in one step and fails. Configurations without slip pass trivially.
///
/// # Errors
/// A [`TestCaseError`] describing the violation.
pub fn check_unloading_continuity<D: Dim, L: ContactLaw<D>>(
    law: &L,
    c: &PairConfig<D>,
) -> Result<(), TestCaseError> {
    let g0 = overlapping(c)?;
    let slip = g0.slip.length();
    if slip == 0.0 {
        return Ok(());
    }
    let mut h = L::History::default();
    let mut g = g0;
    for _ in 0..64 {
        let f = law.force(&g, &mut h);
        let capped = law
            .friction_coefficient()
            .is_some_and(|mu| f.tangential.length() >= mu * f.normal.abs() * (1.0 - 1e-9));
        if capped {
            break;
        }
        g.dt *= 2.0;
    }
    let mut rest = g0;
    rest.slip = D::Vector::ZERO;
    rest.normal_velocity = 0.0;
    let mut prev = law.force(&rest, &mut h);
    let xi0 = g0.overlap;
    let n = f64::from(UNLOADING_STEPS);
    let mut path = g0;
    path.slip = g0.slip * -1e-6;
    path.normal_velocity = 0.9 * xi0 / (n * g0.dt);
    let mut xi_prev = xi0;
    for k in 1..=UNLOADING_STEPS {
        path.overlap = xi0 * (1.0 - 0.9 * f64::from(k) / n);
        let f = law.force(&path, &mut h);
        if !(f.normal.is_finite() && f.tangential.is_finite()) {
            return Err(fail(format!("unloading step {k}: non-finite force {f:?}")));
        }
        let dfn = (f.normal - prev.normal).abs();
        let cap_change = law.friction_coefficient().map_or(dfn, |mu| mu * dfn);
        let ft_prev = prev.tangential.length();
        let dxi = (xi_prev - path.overlap) / path.overlap;
        let allowed =
            4.0 * (cap_change + ft_prev * dxi) + 1e-9 * (f.normal.abs() + f.tangential.length());
        let jump = (f.tangential - prev.tangential).length();
        if jump > allowed {
            return Err(fail(format!(
                "unloading step {k} of {UNLOADING_STEPS}: F_T jumps by {jump:e} (from \
                 {ft_prev:e} to {:e}, allowed {allowed:e}): the Coulomb reset drops the \
                 spring's stored energy",
                f.tangential.length()
            )));
        }
        prev = f;
        xi_prev = path.overlap;
    }
    Ok(())
}

/// Kinetic plus stored elastic energy never rises over a whole two-body contact (velocity
/// Verlet at [`ImpactConfig::steps_per_contact`]): at every step `E(t) <= E(0) (1 + rel_tol)`
/// and after the contact `E <= E(0)`. `rel_tol` covers the integrator's oscillating energy
/// error during the contact (about `1e-6` for dissipative laws at 100 steps per contact).
///
/// # Errors
/// A [`TestCaseError`] describing the violation.
pub fn check_energy_over_contact<D: Dim, L: ContactLaw<D>>(
    law: &L,
    imp: &ImpactConfig<D>,
    rel_tol: f64,
) -> Result<(), TestCaseError> {
    let n = D::unit(1);
    let t = D::unit(0);
    let a = imp.angle_deg.to_radians();
    let v1 = t * (imp.speed * a.sin()) - n * (imp.speed * a.cos());
    let (r1, r2) = imp.radius;
    // Time step: the stiffest contact's duration over `steps_per_contact`; the bodies touch
    // after 3.5 steps of free flight.
    let m1 = imp.density * D::volume(r1, 1.0);
    let m_light = match imp.partner {
        ImpactPartner::Body => 0.5 * m1.min(imp.density * D::volume(r2, 1.0)),
        ImpactPartner::Wall => 0.5 * m1,
    };
    let dt = law.timescale(m_light).contact_time / imp.steps_per_contact;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(fail(format!(
            "the law's contact time is not usable: dt = {dt}"
        )));
    }
    let approach = 3.5 * dt;
    let mut b = Simulation::<D, _, _>::builder(law.clone(), VelocityVerlet::new())
        .density(imp.density)
        .thickness(1.0)
        .dt(dt);
    match imp.partner {
        ImpactPartner::Body => {
            b = b
                .particle(
                    ParticleSpec::new(n * (r1 + r2) - v1 * approach, r1)
                        .with_velocity(v1)
                        .with_spin(imp.spin),
                )
                .particle(ParticleSpec::new(D::Vector::ZERO, r2));
        }
        ImpactPartner::Wall => {
            let wall = Plane::new(D::Vector::ZERO, n).map_err(|e| fail(e.to_string()))?;
            b = b.wall(wall).particle(
                ParticleSpec::new(n * r1 - v1 * approach, r1)
                    .with_velocity(v1)
                    .with_spin(imp.spin),
            );
        }
    }
    let mut sim = b
        .build()
        .map_err(|e| fail(format!("the simulation refused the impact: {e}")))?;
    let e0 = sim.total_energy();
    let max_steps = ((approach / sim.dt()).ceil() as u64 + 1) + 200 * imp.steps_per_contact as u64;
    let mut touched = false;
    for _ in 0..max_steps {
        sim.step()
            .map_err(|e| fail(format!("the impact run failed: {e}")))?;
        let e = sim.total_energy();
        if e > e0 * (1.0 + rel_tol) {
            return Err(fail(format!(
                "energy rose from {e0:e} to {e:e} at t = {:e} ({} deg)",
                sim.time(),
                imp.angle_deg
            )));
        }
        let touching = sim.neighbor_list().pairs().iter().any(|p| p.touching)
            || !sim.wall_contacts().is_empty();
        if touching {
            touched = true;
        } else if touched {
            break;
        }
    }
    if !touched {
        return Err(fail("the bodies never touched".into()));
    }
    let e_end = sim.total_energy();
    if e_end > e0 * (1.0 + 1e-12) {
        return Err(fail(format!(
            "energy after the contact {e_end:e} exceeds the energy before {e0:e} ({} deg)",
            imp.angle_deg
        )));
    }
    Ok(())
}
