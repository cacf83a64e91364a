//! The Chung & Ooi (2011) benchmark impacts: materials, laws, and one impact run both through
//! the engine ([`shot`](super::shot)) and through the reference integration
//! ([`reference`](super::reference)), with the rigid-body limits. Shared by the `chung_ooi`
//! example and `tests/chung_ooi.rs` (included by path). SI units (m, kg, s).
//!
//! Materials: as transcribed in YADE's scripts of the benchmark (`Test1.py`-`Test4.py`,
//! Angelidakis, Chareyre & Caulk 2023), which follow Chung & Ooi's Table 1; the paper itself
//! was not at hand here.

#![allow(dead_code)]

use super::reference::{Normal, Reduced, Tangential};
use super::shot::{self, Rebound, Shot};
use grist::contact::{closed_form, Hertz, HertzMindlin};
use grist::prelude::*;

/// An elastic material (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Name.
    pub name: &'static str,
    /// Young's modulus (Pa).
    pub young: f64,
    /// Poisson ratio.
    pub poisson: f64,
    /// Density (kg / m^3).
    pub density: f64,
}

/// Glass (test 1).
pub const GLASS: Material = Material {
    name: "glass",
    young: 4.8e10,
    poisson: 0.20,
    density: 2800.0,
};
/// Limestone (test 1).
pub const LIMESTONE: Material = Material {
    name: "limestone",
    young: 2.0e10,
    poisson: 0.25,
    density: 2500.0,
};
/// Aluminium oxide (tests 3-4; Kharaz, Gorham & Salman 2001).
pub const AL_OXIDE: Material = Material {
    name: "Al oxide",
    young: 3.8e11,
    poisson: 0.23,
    density: 4000.0,
};
/// Aluminium alloy (test 4).
pub const AL_ALLOY: Material = Material {
    name: "Al alloy",
    young: 7.0e10,
    poisson: 0.33,
    density: 2700.0,
};
/// Aluminium alloy of test 2 (YADE's values).
pub const AL_ALLOY_T2: Material = Material {
    name: "Al alloy",
    young: 7.0e10,
    poisson: 0.30,
    density: 2699.0,
};
/// Magnesium alloy (test 2).
pub const MG_ALLOY: Material = Material {
    name: "Mg alloy",
    young: 4.0e10,
    poisson: 0.35,
    density: 1800.0,
};

impl Material {
    /// Effective modulus `E*` (Pa) against a rigid wall (`wall`) or an identical body.
    #[must_use]
    pub fn e_star(&self, wall: bool) -> f64 {
        let e = self.young / (1.0 - self.poisson * self.poisson);
        if wall {
            e
        } else {
            0.5 * e
        }
    }
    /// Effective shear modulus `G*` (Pa), `1/G* = (2 - nu)/G` per deformable body.
    #[must_use]
    pub fn g_star(&self, wall: bool) -> f64 {
        let g = self.young / (2.0 * (1.0 + self.poisson)) / (2.0 - self.poisson);
        if wall {
            g
        } else {
            0.5 * g
        }
    }
}

/// The contact laws of the suite, with their parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    /// [`Hertz`]: viscoelastic normal force, viscous Coulomb-capped friction (no spring).
    Hertz(Hertz),
    /// [`HertzMindlin`].
    HertzMindlin(HertzMindlin),
    /// [`CundallStrack`].
    CundallStrack(CundallStrack),
}

/// Integrators of the suite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integ {
    /// Velocity Verlet.
    Verlet,
    /// Gear 6.
    Gear6,
}

impl Integ {
    /// Name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Integ::Verlet => "verlet",
            Integ::Gear6 => "gear6",
        }
    }
}

/// The two bodies of an impact: body 1 (radius `r1`) on a wall (`r2 = None`) or on body 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bodies {
    /// Radius of body 1 (m).
    pub r1: f64,
    /// Radius of body 2 (m), `None` for the rigid plane.
    pub r2: Option<f64>,
    /// Density (kg / m^3).
    pub density: f64,
}

impl Bodies {
    /// Masses (kg) in dimension `D` (2D: disks of thickness 1 m).
    #[must_use]
    pub fn masses<D: Dim>(&self) -> (f64, f64) {
        let m = |r: f64| self.density * D::volume(r, 1.0);
        (m(self.r1), self.r2.map_or(f64::INFINITY, m))
    }
    /// Effective mass (kg).
    #[must_use]
    pub fn m_eff<D: Dim>(&self) -> f64 {
        let (m1, m2) = self.masses::<D>();
        1.0 / (1.0 / m1 + 1.0 / m2)
    }
    /// Effective radius (m).
    #[must_use]
    pub fn r_eff(&self) -> f64 {
        self.r2.map_or(self.r1, |r2| self.r1 * r2 / (self.r1 + r2))
    }
    /// Slip compliance `sum (1/m + R^2/I)` (1 / kg).
    #[must_use]
    pub fn slip_compliance<D: Dim>(&self) -> f64 {
        let (m1, m2) = self.masses::<D>();
        (1.0 + 1.0 / D::INERTIA_FACTOR) * (1.0 / m1 + 1.0 / m2)
    }
}

impl Law {
    /// The reduced continuous problem of this law for `bodies` in `D`.
    #[must_use]
    pub fn reduced<D: Dim>(&self, bodies: &Bodies) -> Reduced {
        let m_eff = bodies.m_eff::<D>();
        let r_eff = bodies.r_eff();
        let (normal, clamped, tangential, mu) = match *self {
            Law::Hertz(h) => (
                Normal::Hertz {
                    k: h.stiffness(r_eff),
                    a: h.damping,
                },
                h.normal_mode == NormalMode::Clamped,
                Tangential::Viscous {
                    c: m_eff * h.gamma_t,
                },
                h.mu,
            ),
            Law::HertzMindlin(hm) => (
                Normal::Hertz {
                    k: hm.hertz.stiffness(r_eff),
                    a: hm.hertz.damping,
                },
                hm.hertz.normal_mode == NormalMode::Clamped,
                Tangential::Spring {
                    kt: 8.0 * hm.shear_modulus * r_eff.sqrt(),
                    mindlin: true,
                },
                hm.hertz.mu,
            ),
            Law::CundallStrack(cs) => (
                Normal::Linear {
                    k: cs.stiffness,
                    gamma: cs.gamma_n,
                },
                cs.normal_mode == NormalMode::Clamped,
                Tangential::Spring {
                    kt: cs.tangential_stiffness,
                    mindlin: false,
                },
                cs.mu,
            ),
        };
        Reduced {
            m_eff,
            slip_compliance: bodies.slip_compliance::<D>(),
            normal,
            clamped,
            tangential,
            mu,
        }
    }

    /// The law with its time-step reference set to the effective radius `r` (m) and the
    /// speed `v` (m/s) of the one impact of the scene (only the Hertz laws have one).
    #[must_use]
    pub fn for_impact(&self, r: f64, v: f64) -> Self {
        match *self {
            Law::Hertz(h) => Law::Hertz(h.with_reference(r, v)),
            Law::HertzMindlin(mut hm) => {
                hm.hertz = hm.hertz.with_reference(r, v);
                Law::HertzMindlin(hm)
            }
            Law::CundallStrack(cs) => Law::CundallStrack(cs),
        }
    }

    /// Runs one impact through the engine.
    ///
    /// # Errors
    /// The engine's refusal (e.g. a time step beyond the stability limit) or a run error.
    pub fn shoot<D: Dim>(&self, integ: Integ, shot: &Shot) -> Result<Rebound, String> {
        match (*self, integ) {
            (Law::Hertz(l), Integ::Verlet) => shot::run::<D, _, _>(l, VelocityVerlet::new(), shot),
            (Law::Hertz(l), Integ::Gear6) => shot::run::<D, _, _>(l, Gear6::new(), shot),
            (Law::HertzMindlin(l), Integ::Verlet) => {
                shot::run::<D, _, _>(l, VelocityVerlet::new(), shot)
            }
            (Law::HertzMindlin(l), Integ::Gear6) => shot::run::<D, _, _>(l, Gear6::new(), shot),
            (Law::CundallStrack(l), Integ::Verlet) => {
                shot::run::<D, _, _>(l, VelocityVerlet::new(), shot)
            }
            (Law::CundallStrack(l), Integ::Gear6) => shot::run::<D, _, _>(l, Gear6::new(), shot),
        }
    }
}

/// Bisection for the root of an increasing or decreasing `f` in `[lo, hi]` (60 halvings).
pub fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Hertz law of `mat` against a wall or an identical body, clamped, dissipative constant `a`
/// (s), friction `mu`, viscous `gamma_t` (1/s); time-step reference at radius `r_ref` (m)
/// and speed `v_ref` (m/s).
#[must_use]
pub fn hertz(
    mat: &Material,
    wall: bool,
    a: f64,
    gamma_t: f64,
    mu: f64,
    r_ref: f64,
    v_ref: f64,
) -> Hertz {
    Hertz {
        modulus: mat.e_star(wall),
        damping: a,
        gamma_t,
        mu,
        normal_mode: NormalMode::Clamped,
        reference_radius: r_ref,
        reference_speed: v_ref,
    }
}

/// Hertz-Mindlin law of `mat` (no tangential damping), clamped normal force.
#[must_use]
pub fn hertz_mindlin(
    mat: &Material,
    wall: bool,
    a: f64,
    mu: f64,
    r_ref: f64,
    v_ref: f64,
) -> HertzMindlin {
    HertzMindlin {
        hertz: hertz(mat, wall, a, 0.0, mu, r_ref, v_ref),
        shear_modulus: mat.g_star(wall),
    }
}

/// Dissipative constant `A` (s) that gives the head-on restitution `e_n` at speed `v` for the
/// Hertz contact of `bodies` (reference integration, 20 000 steps per contact).
#[must_use]
pub fn damping_for<D: Dim>(mat: &Material, bodies: &Bodies, e_n: f64, v: f64) -> f64 {
    let wall = bodies.r2.is_none();
    let law = Law::Hertz(hertz(mat, wall, 0.0, 0.0, 0.0, bodies.r1, v));
    let red0 = law.reduced::<D>(bodies);
    let k = match red0.normal {
        Normal::Hertz { k, .. } => k,
        Normal::Linear { .. } => unreachable!(),
    };
    let p = (1.0 - (1.0 - 2.4 * (1.0 - e_n)).sqrt()) / 1.2;
    let a0 = p / (grist::contact::RESTITUTION_C1 * 1.5 * (k / red0.m_eff).powf(0.4) * v.powf(0.2));
    bisect(
        |a| {
            let mut red = red0;
            red.normal = Normal::Hertz { k, a };
            red.clamped = true;
            red.run(v, 0.0, 20_000).e_n - e_n
        },
        0.5 * a0,
        2.0 * a0,
    )
}

/// Cundall-Strack law whose elastic contact time for `bodies` at any speed equals `t_c` (s),
/// with the clamped restitution `e_n`, `k_t = 2/7 k_n`, no tangential damping, friction `mu`.
#[must_use]
pub fn cundall_strack<D: Dim>(bodies: &Bodies, t_c: f64, e_n: f64, mu: f64) -> CundallStrack {
    let m = bodies.m_eff::<D>();
    let k = m * (std::f64::consts::PI / t_c).powi(2);
    let omega0 = (k / m).sqrt();
    let gamma_n = bisect(
        |g| closed_form::restitution_clamped(k, g, m) - e_n,
        0.0,
        1.9 * omega0,
    );
    CundallStrack {
        stiffness: k,
        tangential_stiffness: 2.0 / 7.0 * k,
        gamma_n,
        gamma_t: 0.0,
        mu,
        normal_mode: NormalMode::Clamped,
    }
}

/// The outcome of one impact in the impact plane: what the figures and the tests compare.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Result2 {
    /// Normal restitution.
    pub e_n: f64,
    /// Tangential restitution of body 1, `v_t' / v_t` (NaN for `v_t = 0`).
    pub e_t: f64,
    /// Spin of body 1 after the contact (rad/s, about z).
    pub spin: f64,
    /// Contact-point rebound angle `atan(slip' / v_n')` (degrees).
    pub rebound_deg: f64,
    /// Tangential velocity of body 1 after the contact (m/s).
    pub vt1: f64,
    /// Contact time (s).
    pub t_contact: f64,
    /// Largest overlap (m).
    pub max_overlap: f64,
}

/// Initial conditions of an impact: normal approach speed `vn`, tangential velocity `vt` of
/// body 1, spins of the bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approach {
    /// Normal approach speed (m/s, > 0).
    pub vn: f64,
    /// Tangential velocity of body 1 (m/s).
    pub vt: f64,
    /// Spins of bodies 1 and 2 (rad/s).
    pub spin: (f64, f64),
}

impl Approach {
    /// Constant speed `v` at `deg` from the normal, no spin.
    #[must_use]
    pub fn angle(v: f64, deg: f64) -> Self {
        let a = deg.to_radians();
        Self {
            vn: v * a.cos(),
            vt: v * a.sin(),
            spin: (0.0, 0.0),
        }
    }
    fn slip(&self, b: &Bodies) -> f64 {
        self.vt + b.r1 * self.spin.0 + b.r2.unwrap_or(0.0) * self.spin.1
    }
}

fn from_impulse<D: Dim>(b: &Bodies, ap: &Approach, e_n: f64, impulse: f64) -> Result2 {
    let (m1, _) = b.masses::<D>();
    let i1 = D::INERTIA_FACTOR * m1 * b.r1 * b.r1;
    let vt1 = ap.vt + impulse / m1;
    let spin = ap.spin.0 + b.r1 * impulse / i1;
    let slip = ap.slip(b) + b.slip_compliance::<D>() * impulse;
    Result2 {
        e_n,
        e_t: vt1 / ap.vt,
        spin,
        rebound_deg: (slip / (e_n * ap.vn)).atan().to_degrees(),
        vt1,
        t_contact: f64::NAN,
        max_overlap: f64::NAN,
    }
}

/// Reference of the continuous law (`steps` per contact, see [`Reduced::run`]).
#[must_use]
pub fn reference<D: Dim>(law: &Law, b: &Bodies, ap: &Approach, steps: u32) -> Result2 {
    let out = law.reduced::<D>(b).run(ap.vn, ap.slip(b), steps);
    Result2 {
        t_contact: out.t_contact,
        max_overlap: out.max_overlap,
        ..from_impulse::<D>(b, ap, out.e_n, out.impulse)
    }
}

/// Rigid-body theory with Coulomb friction and restitution `e_n`: gross sliding
/// (`J = -mu (1 + e_n) m_eff v_n`) unless the slip stops (rolling, `J = -s / compliance`).
#[must_use]
pub fn rigid<D: Dim>(mu: f64, b: &Bodies, ap: &Approach, e_n: f64) -> Result2 {
    let s = ap.slip(b);
    let sliding = mu * (1.0 + e_n) * b.m_eff::<D>() * ap.vn;
    let stopping = s.abs() / b.slip_compliance::<D>();
    let impulse = -sliding.min(stopping).copysign(s);
    from_impulse::<D>(b, ap, e_n, impulse)
}

/// Runs the impact through the engine with `steps` steps per reference contact time
/// `t_contact`, touch phase 0.3, the law's time-step reference set to this impact (`R_eff`, `v_n`).
///
/// # Errors
/// As [`Law::shoot`].
pub fn engine<D: Dim>(
    law: &Law,
    integ: Integ,
    b: &Bodies,
    ap: &Approach,
    t_contact: f64,
    steps: f64,
) -> Result<Result2, String> {
    let shot = Shot {
        r1: b.r1,
        r2: b.r2,
        density: b.density,
        vn: ap.vn,
        vt: ap.vt,
        spin: ap.spin,
        dt: t_contact / steps,
        touch_phase: 0.3,
    };
    let r = law.for_impact(b.r_eff(), ap.vn).shoot::<D>(integ, &shot)?;
    Ok(Result2 {
        e_n: r.e_n,
        e_t: r.vt1 / ap.vt,
        spin: r.spin.0,
        rebound_deg: (r.slip / r.e_n / ap.vn).atan().to_degrees(),
        vt1: r.vt1,
        t_contact: r.t_contact,
        max_overlap: r.max_overlap,
    })
}
