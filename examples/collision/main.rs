//! One body hits an equal free body or the analytic plane wall, compared with the closed
//! forms of the linear spring-dashpot (MODEL.md section 2). Prints exactly one JSON line
//! on stdout.
//!
//! ```sh
//! cargo run --release --example collision -- --integrator verlet --steps-per-contact 100
//! cargo run --release --example collision -- --dim 3 --partner wall --angle 60
//! ```

mod impact;

use grist::contact::{closed_form, TouchResolved};
use grist::prelude::*;
use impact::{Impact, Outcome, Partner, Release};
use std::process::ExitCode;

const USAGE: &str = "\
collision: one disk (or sphere) hits an equal free body or a plane wall; prints one JSON line.

USAGE: cargo run --release --example collision -- [OPTIONS]

OPTIONS (paper parameters, CGS units):
  --dim 2|3                       disks (default) or spheres
  --r1 CM                         radius of the moving body (default 0.1)
  --r2 CM                         radius of the partner body (default: r1)
  --rho G_PER_CM3                 density (default 2.5)
  --thickness CM                  disk thickness in 2D (default 1)
  --speed CM_PER_S                approach speed (default 10)
  --angle DEG                     incidence angle from the normal, in [0, 90) (default 0)
  --partner disk|wall             free body at rest (default) or the plane y = 0
  --law paper|history             PaperLaw (Eq. 4-5, default) or CundallStrack
  --integrator gear6|verlet|euler (default gear6)
  --normal literal|clamped        attractive dashpot allowed (default) or F_N >= 0
  --lever radius|contact          lever arm R_i (default) or R_i - xi/2
  --gamma-n PER_S                 normal damping rate (default 800; 0 = elastic)
  --dt S                          time step (exclusive with --steps-per-contact)
  --steps-per-contact N           steps per closed-form contact time (default 50)
  --touch-phase F                 fraction of a step at which the bodies touch (default 0.5)
  --touch                         wrap the law in TouchResolved (touch and release resolved)
  --help                          this text

Body 1 arrives with velocity (v sin(angle), -v cos(angle)); the touch normal is +y.
Touch and release instants are interpolated inside the step. With an integer
--steps-per-contact the release falls at the same phase of a step as the touch, and the
first-order e_n errors of the dashpot's two force jumps cancel (literal law); a non-integer
value (e.g. 50.5 with --touch-phase 0.3) shows the generic first-order error (docs/accuracy.md).
Output keys: e_n, t_contact (s), max_overlap (cm), vn_out, vt_out (cm/s), omega_out (rad/s,
about z), steps, dt (s), the closed forms e_n_closed, t_contact_closed, max_overlap_closed and
the relative errors e_n_rel_error, t_contact_rel_error.";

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

#[derive(Clone, Debug)]
struct Options {
    dim: usize,
    r1: f64,
    r2: Option<f64>,
    rho: f64,
    thickness: f64,
    speed: f64,
    angle: f64,
    partner: Partner,
    law: LawChoice,
    integrator: IntegratorChoice,
    normal: NormalMode,
    lever: LeverArm,
    gamma_n: Option<f64>,
    dt: Option<f64>,
    steps_per_contact: Option<f64>,
    touch_phase: f64,
    touch: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            dim: 2,
            r1: 0.1,
            r2: None,
            rho: 2.5,
            thickness: 1.0,
            speed: 10.0,
            angle: 0.0,
            partner: Partner::Disk,
            law: LawChoice::Paper,
            integrator: IntegratorChoice::Gear6,
            normal: NormalMode::Literal,
            lever: LeverArm::Radius,
            gamma_n: None,
            dt: None,
            steps_per_contact: None,
            touch_phase: 0.5,
            touch: false,
        }
    }
}

enum Parsed {
    Run(Options),
    Help,
}

fn number(name: &str, value: &str) -> Result<f64, String> {
    value
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{name}: expected a finite number, got `{value}`"))
}

fn positive(name: &str, value: &str) -> Result<f64, String> {
    let v = number(name, value)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{name}: expected a value > 0, got {v}"))
    }
}

fn parse(args: &[String]) -> Result<Parsed, String> {
    let mut o = Options::default();
    let mut k = 0;
    while k < args.len() {
        let flag = args[k].as_str();
        if flag == "--help" || flag == "-h" {
            return Ok(Parsed::Help);
        }
        if flag == "--touch" {
            o.touch = true;
            k += 1;
            continue;
        }
        let value = args
            .get(k + 1)
            .ok_or_else(|| format!("{flag}: missing value (see --help)"))?
            .as_str();
        match flag {
            "--dim" => {
                o.dim = match value {
                    "2" => 2,
                    "3" => 3,
                    _ => return Err(format!("--dim: expected 2 or 3, got `{value}`")),
                }
            }
            "--r1" => o.r1 = positive(flag, value)?,
            "--r2" => o.r2 = Some(positive(flag, value)?),
            "--rho" => o.rho = positive(flag, value)?,
            "--thickness" => o.thickness = positive(flag, value)?,
            "--speed" => o.speed = positive(flag, value)?,
            "--angle" => {
                let a = number(flag, value)?;
                if !(0.0..90.0).contains(&a) {
                    return Err(format!("--angle: expected degrees in [0, 90), got {a}"));
                }
                o.angle = a;
            }
            "--partner" => {
                o.partner = match value {
                    "disk" | "sphere" => Partner::Disk,
                    "wall" => Partner::Wall,
                    _ => return Err(format!("--partner: expected disk or wall, got `{value}`")),
                }
            }
            "--law" => {
                o.law = match value {
                    "paper" => LawChoice::Paper,
                    "history" => LawChoice::History,
                    _ => return Err(format!("--law: expected paper or history, got `{value}`")),
                }
            }
            "--integrator" => {
                o.integrator = match value {
                    "gear6" => IntegratorChoice::Gear6,
                    "verlet" => IntegratorChoice::Verlet,
                    "euler" => IntegratorChoice::Euler,
                    _ => {
                        return Err(format!(
                            "--integrator: expected gear6, verlet or euler, got `{value}`"
                        ))
                    }
                }
            }
            "--normal" => {
                o.normal = match value {
                    "literal" => NormalMode::Literal,
                    "clamped" => NormalMode::Clamped,
                    _ => {
                        return Err(format!(
                            "--normal: expected literal or clamped, got `{value}`"
                        ))
                    }
                }
            }
            "--lever" => {
                o.lever = match value {
                    "radius" => LeverArm::Radius,
                    "contact" => LeverArm::ContactPoint,
                    _ => {
                        return Err(format!(
                            "--lever: expected radius or contact, got `{value}`"
                        ))
                    }
                }
            }
            "--gamma-n" => {
                let g = number(flag, value)?;
                if g < 0.0 {
                    return Err(format!("--gamma-n: expected a value >= 0, got {g}"));
                }
                o.gamma_n = Some(g);
            }
            "--dt" => o.dt = Some(positive(flag, value)?),
            "--steps-per-contact" => o.steps_per_contact = Some(positive(flag, value)?),
            "--touch-phase" => {
                let f = number(flag, value)?;
                if !(0.0..1.0).contains(&f) {
                    return Err(format!("--touch-phase: expected [0, 1), got {f}"));
                }
                o.touch_phase = f;
            }
            _ => return Err(format!("unknown option `{flag}` (see --help)")),
        }
        k += 2;
    }
    if o.dt.is_some() && o.steps_per_contact.is_some() {
        return Err("--dt and --steps-per-contact are exclusive".into());
    }
    Ok(Parsed::Run(o))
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
    Ok(format!(
        concat!(
            "{{\"dim\":{},\"partner\":\"{}\",\"law\":\"{}\",\"integrator\":\"{}\",\"touch\":{},",
            "\"normal\":\"{}\",\"angle\":{},\"speed\":{},",
            "\"e_n\":{:e},\"t_contact\":{:e},\"max_overlap\":{:e},",
            "\"vn_out\":{:e},\"vt_out\":{:e},\"omega_out\":{:e},\"steps\":{},\"dt\":{:e},",
            "\"steps_per_contact\":{:e},",
            "\"e_n_closed\":{:e},\"t_contact_closed\":{:e},\"max_overlap_closed\":{:e},",
            "\"e_n_rel_error\":{:e},\"t_contact_rel_error\":{:e}}}"
        ),
        o.dim,
        partner,
        law,
        integrator,
        o.touch,
        normal,
        o.angle,
        o.speed,
        out.e_n,
        out.t_contact,
        out.max_overlap,
        out.vn_out,
        out.vt_out,
        out.omega_out,
        out.steps,
        out.dt,
        tc / out.dt,
        en,
        tc,
        xi_max,
        out.e_n / en - 1.0,
        out.t_contact / tc - 1.0,
    ))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = match parse(&args) {
        Ok(Parsed::Help) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Ok(Parsed::Run(o)) => o,
        Err(msg) => {
            eprintln!("collision: {msg}");
            return ExitCode::from(2);
        }
    };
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
