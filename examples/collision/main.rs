//! One body hits an equal free body or the analytic plane wall, compared with the closed
//! forms of the linear spring-dashpot (MODEL.md section 2). Prints exactly one JSON line
//! on stdout.
//!
//! ```sh
//! cargo run --release --example collision -- --integrator verlet --steps-per-contact 100
//! cargo run --release --example collision -- --dim 3 --partner wall --angle 60
//! ```

mod impact;

use clap::Parser;
use grist::contact::{closed_form, TouchResolved};
use grist::prelude::*;
use impact::{Impact, Outcome, Partner, Release};
use std::process::ExitCode;

/// One disk (or sphere) hits an equal free body or a plane wall; prints one JSON line.
/// Paper parameters, CGS units.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "collision",
    override_usage = "cargo run --release --example collision -- [OPTIONS]",
    after_help = "Body 1 arrives with velocity (v sin(angle), -v cos(angle)); the touch normal \
is +y. Touch and release instants are interpolated inside the step. With an integer \
--steps-per-contact the release falls at the same phase of a step as the touch, and the \
first-order e_n errors of the dashpot's two force jumps cancel (literal law); a non-integer \
value (e.g. 50.5 with --touch-phase 0.3) shows the generic first-order error \
(docs/accuracy.md).\n\nOutput keys: e_n, t_contact (s), max_overlap (cm), vn_out, vt_out \
(cm/s), omega_out (rad/s, about z), steps, dt (s), the closed forms e_n_closed, \
t_contact_closed, max_overlap_closed and the relative errors e_n_rel_error, \
t_contact_rel_error."
)]
struct Options {
    /// Disks (2) or spheres (3)
    #[arg(long, value_name = "2|3", default_value_t = 2,
          value_parser = dim)]
    dim: usize,
    /// Radius of the moving body in cm
    #[arg(long, value_name = "CM", default_value_t = 0.1, value_parser = positive,
          allow_negative_numbers = true)]
    r1: f64,
    /// Radius of the partner body in cm [default: r1]
    #[arg(long, value_name = "CM", value_parser = positive, allow_negative_numbers = true)]
    r2: Option<f64>,
    /// Density in g/cm^3
    #[arg(long, value_name = "G_PER_CM3", default_value_t = 2.5, value_parser = positive,
          allow_negative_numbers = true)]
    rho: f64,
    /// Disk thickness in 2D, in cm
    #[arg(long, value_name = "CM", default_value_t = 1.0, value_parser = positive,
          allow_negative_numbers = true)]
    thickness: f64,
    /// Approach speed in cm/s
    #[arg(long, value_name = "CM_PER_S", default_value_t = 10.0, value_parser = positive,
          allow_negative_numbers = true)]
    speed: f64,
    /// Incidence angle from the normal in degrees, in [0, 90)
    #[arg(long, value_name = "DEG", default_value_t = 0.0, value_parser = angle,
          allow_negative_numbers = true)]
    angle: f64,
    /// Free body at rest (disk) or the plane y = 0 (wall)
    #[arg(long, value_name = "disk|wall", default_value = "disk", value_parser = partner)]
    partner: Partner,
    /// PaperLaw (Eq. 4-5, paper) or CundallStrack (history)
    #[arg(long, value_name = "paper|history", default_value = "paper", value_parser = law)]
    law: LawChoice,
    /// Integrator: gear6, verlet or euler
    #[arg(long, value_name = "NAME", default_value = "gear6", value_parser = integrator)]
    integrator: IntegratorChoice,
    /// Attractive dashpot allowed (literal) or F_N >= 0 (clamped)
    #[arg(long, value_name = "literal|clamped", default_value = "literal", value_parser = normal)]
    normal: NormalMode,
    /// Lever arm R_i (radius) or R_i - xi/2 (contact)
    #[arg(long, value_name = "radius|contact", default_value = "radius", value_parser = lever)]
    lever: LeverArm,
    /// Normal damping rate in 1/s, >= 0 (0 = elastic) [default: 800]
    #[arg(long, value_name = "PER_S", value_parser = non_negative, allow_negative_numbers = true)]
    gamma_n: Option<f64>,
    /// Time step in s (exclusive with --steps-per-contact)
    #[arg(long, value_name = "S", value_parser = positive, allow_negative_numbers = true,
          conflicts_with = "steps_per_contact")]
    dt: Option<f64>,
    /// Steps per closed-form contact time [default: 50]
    #[arg(long, value_name = "N", value_parser = positive, allow_negative_numbers = true)]
    steps_per_contact: Option<f64>,
    /// Fraction of a step at which the bodies touch, in [0, 1)
    #[arg(long, value_name = "F", default_value_t = 0.5, value_parser = phase,
          allow_negative_numbers = true)]
    touch_phase: f64,
    /// Wrap the law in TouchResolved (touch and release resolved)
    #[arg(long)]
    touch: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum LawChoice {
    Paper,
    History,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum IntegratorChoice {
    Gear6,
    Verlet,
    Euler,
}

fn dim(value: &str) -> Result<usize, String> {
    match value {
        "2" => Ok(2),
        "3" => Ok(3),
        _ => Err("expected 2 or 3".into()),
    }
}

fn number(value: &str) -> Result<f64, String> {
    value
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| "expected a finite number".into())
}

fn positive(value: &str) -> Result<f64, String> {
    number(value).and_then(|v| {
        if v > 0.0 {
            Ok(v)
        } else {
            Err("expected a value > 0".into())
        }
    })
}

fn non_negative(value: &str) -> Result<f64, String> {
    number(value).and_then(|v| {
        if v >= 0.0 {
            Ok(v)
        } else {
            Err("expected a value >= 0".into())
        }
    })
}

fn angle(value: &str) -> Result<f64, String> {
    number(value).and_then(|a| {
        if (0.0..90.0).contains(&a) {
            Ok(a)
        } else {
            Err("expected degrees in [0, 90)".into())
        }
    })
}

fn phase(value: &str) -> Result<f64, String> {
    number(value).and_then(|f| {
        if (0.0..1.0).contains(&f) {
            Ok(f)
        } else {
            Err("expected [0, 1)".into())
        }
    })
}

fn partner(value: &str) -> Result<Partner, String> {
    match value {
        "disk" | "sphere" => Ok(Partner::Disk),
        "wall" => Ok(Partner::Wall),
        _ => Err("expected disk or wall".into()),
    }
}

fn law(value: &str) -> Result<LawChoice, String> {
    match value {
        "paper" => Ok(LawChoice::Paper),
        "history" => Ok(LawChoice::History),
        _ => Err("expected paper or history".into()),
    }
}

fn integrator(value: &str) -> Result<IntegratorChoice, String> {
    match value {
        "gear6" => Ok(IntegratorChoice::Gear6),
        "verlet" => Ok(IntegratorChoice::Verlet),
        "euler" => Ok(IntegratorChoice::Euler),
        _ => Err("expected gear6, verlet or euler".into()),
    }
}

fn normal(value: &str) -> Result<NormalMode, String> {
    match value {
        "literal" => Ok(NormalMode::Literal),
        "clamped" => Ok(NormalMode::Clamped),
        _ => Err("expected literal or clamped".into()),
    }
}

fn lever(value: &str) -> Result<LeverArm, String> {
    match value {
        "radius" => Ok(LeverArm::Radius),
        "contact" => Ok(LeverArm::ContactPoint),
        _ => Err("expected radius or contact".into()),
    }
}

/// Closed forms for the options: (t_c, e_n, max overlap).
fn closed<D: Dim>(o: &Options, stiffness: f64, gamma_n: f64, imp: &Impact) -> (f64, f64, f64) {
    let m_eff = impact::effective_mass::<D>(imp);
    let tc = match o.normal {
        NormalMode::Literal => closed_form::contact_time_literal(stiffness, gamma_n, m_eff),
        NormalMode::Clamped => closed_form::contact_time_clamped(stiffness, gamma_n, m_eff),
    };
    let vn = o.speed * o.angle.to_radians().cos();
    (
        tc,
        (-0.5 * gamma_n * tc).exp(),
        closed_form::max_overlap(stiffness, gamma_n, m_eff, vn),
    )
}

fn with_integrator<D: Dim, L: ContactLaw<D>>(
    law: L,
    o: &Options,
    imp: &Impact,
) -> Result<Outcome, String> {
    fn go<D: Dim, L: ContactLaw<D>, I: Integrator<D>>(
        law: L,
        integ: I,
        touch: bool,
        imp: &Impact,
    ) -> Result<Outcome, String> {
        if touch {
            let wrapped = TouchResolved::for_integrator::<D, _>(law, &integ);
            impact::run::<D, _, I>(wrapped, integ, imp)
        } else {
            impact::run::<D, L, I>(law, integ, imp)
        }
    }
    match o.integrator {
        IntegratorChoice::Gear6 => go::<D, L, Gear6<D>>(law, Gear6::new(), o.touch, imp),
        IntegratorChoice::Verlet => {
            go::<D, L, VelocityVerlet<D>>(law, VelocityVerlet::new(), o.touch, imp)
        }
        IntegratorChoice::Euler => go::<D, L, SymplecticEuler>(law, SymplecticEuler, o.touch, imp),
    }
}

/// Runs in dimension `D`; `Err((message, exit code))`.
fn run_dim<D: Dim>(o: &Options) -> Result<String, (String, u8)> {
    let mut paper = PaperLaw::default().with_normal_mode(o.normal);
    let mut history = CundallStrack::default().with_normal_mode(o.normal);
    if let Some(g) = o.gamma_n {
        paper.gamma_n = g;
        history.gamma_n = g;
    }
    let (stiffness, gamma_n) = match o.law {
        LawChoice::Paper => (paper.stiffness, paper.gamma_n),
        LawChoice::History => (history.stiffness, history.gamma_n),
    };
    let mut imp = Impact::new(1.0);
    imp.r1 = o.r1;
    imp.r2 = o.r2.unwrap_or(o.r1);
    imp.rho = o.rho;
    imp.thickness = o.thickness;
    imp.speed = o.speed;
    imp.angle_deg = o.angle;
    imp.partner = o.partner;
    imp.touch_phase = o.touch_phase;
    imp.lever_arm = o.lever;
    imp.release = match o.normal {
        NormalMode::Literal => Release::Overlap,
        NormalMode::Clamped => Release::NormalForce { stiffness, gamma_n },
    };
    let (tc, en, xi_max) = closed::<D>(o, stiffness, gamma_n, &imp);
    if !tc.is_finite() {
        return Err((
            "the contact is overdamped: no closed form (gamma_n too large)".into(),
            2,
        ));
    }
    imp.dt =
        o.dt.unwrap_or_else(|| tc / o.steps_per_contact.unwrap_or(50.0));
    let out = match o.law {
        LawChoice::Paper => with_integrator::<D, _>(paper, o, &imp),
        LawChoice::History => with_integrator::<D, _>(history, o, &imp),
    }
    .map_err(|e| {
        // Configuration errors (a time step above the stability limit, ...) are bad options.
        let code = if e.contains("exceeds the stability limit") || e.contains("invalid") {
            2
        } else {
            1
        };
        (e, code)
    })?;
    let partner = match o.partner {
        Partner::Disk => "disk",
        Partner::Wall => "wall",
    };
    let law = match o.law {
        LawChoice::Paper => "paper",
        LawChoice::History => "history",
    };
    let integrator = match o.integrator {
        IntegratorChoice::Gear6 => "gear6",
        IntegratorChoice::Verlet => "verlet",
        IntegratorChoice::Euler => "euler",
    };
    let normal = match o.normal {
        NormalMode::Literal => "literal",
        NormalMode::Clamped => "clamped",
    };
    Ok(serde_json::json!({
        "dim": o.dim,
        "partner": partner,
        "law": law,
        "integrator": integrator,
        "touch": o.touch,
        "normal": normal,
        "angle": o.angle,
        "speed": o.speed,
        "e_n": out.e_n,
        "t_contact": out.t_contact,
        "max_overlap": out.max_overlap,
        "vn_out": out.vn_out,
        "vt_out": out.vt_out,
        "omega_out": out.omega_out,
        "steps": out.steps,
        "dt": out.dt,
        "steps_per_contact": tc / out.dt,
        "e_n_closed": en,
        "t_contact_closed": tc,
        "max_overlap_closed": xi_max,
        "e_n_rel_error": out.e_n / en - 1.0,
        "t_contact_rel_error": out.t_contact / tc - 1.0,
    })
    .to_string())
}

fn main() -> ExitCode {
    let o = Options::parse();
    let result = if o.dim == 2 {
        run_dim::<D2>(&o)
    } else {
        run_dim::<D3>(&o)
    };
    match result {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err((msg, code)) => {
            eprintln!("collision: {msg}");
            ExitCode::from(code)
        }
    }
}
