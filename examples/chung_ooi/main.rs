//! Chung & Ooi (2011) test 4, oblique impacts of a sphere on a rigid plane at constant speed
//! (3.9 m/s) and incidence angles 1-89 degrees: tangential restitution, contact-point rebound
//! angle and spin against the incidence angle, grist against the reference of the continuous
//! law (tangential compliance) and the rigid-body theory (gross sliding, rolling). See
//! `docs/validation.md`.
//!
//! ```text
//! cargo run --release --example chung_ooi -- [--out DIR] [--steps N] [--quick]
//! ```
//! Writes `DIR/chung_ooi_e_t.png`, `chung_ooi_rebound.png`, `chung_ooi_spin.png`,
//! `chung_ooi_cundall.png` and `chung_ooi.csv`, and one JSON summary line on stdout.

mod reference;
mod shot;
mod suite;

use clap::Parser;
use grist::io::picture::{LinePlot, Rgb, Series, Style};
use grist::prelude::*;
use progress::Progress;
use std::fmt::Write as _;
use suite::*;

#[path = "../common/progress.rs"]
mod progress;

/// Chung & Ooi (2011) test 4 curves, grist against theory.
#[derive(Parser, Debug)]
#[command(
    name = "chung_ooi",
    override_usage = "cargo run --release --example chung_ooi -- [OPTIONS]"
)]
struct Options {
    /// Output directory for the PNG pictures and chung_ooi.csv
    #[arg(long, value_name = "DIR", default_value = "target/chung_ooi")]
    out: std::path::PathBuf,
    /// grist's finer resolution, steps per contact, at least 5 (25 is also drawn)
    #[arg(long, value_name = "N", default_value_t = 100.0, value_parser = at_least_5,
          allow_negative_numbers = true)]
    steps: f64,
    /// Every 4th angle and a 4x coarser reference
    #[arg(long)]
    quick: bool,
}

fn at_least_5(v: &str) -> Result<f64, String> {
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x >= 5.0)
        .ok_or_else(|| "expected a number >= 5".into())
}

/// One curve set: reference, rigid theory and grist at two resolutions, per angle.
struct Curves {
    label: String,
    angles: Vec<f64>,
    reference: Vec<Result2>,
    rigid: Vec<Result2>,
    coarse: Vec<Result2>,
    fine: Vec<Result2>,
}

fn curves<D: Dim>(
    label: &str,
    law: &Law,
    b: &Bodies,
    angles: &[f64],
    ref_steps: u32,
    steps: (f64, f64),
    progress: &mut Progress,
) -> Result<Curves, String> {
    let mut c = Curves {
        label: label.to_string(),
        angles: angles.to_vec(),
        reference: Vec::new(),
        rigid: Vec::new(),
        coarse: Vec::new(),
        fine: Vec::new(),
    };
    for &deg in angles {
        let ap = Approach::angle(3.9, deg);
        let r = reference::<D>(law, b, &ap, ref_steps);
        c.rigid.push(rigid::<D>(0.092, b, &ap, r.e_n));
        c.coarse.push(engine::<D>(
            law,
            Integ::Verlet,
            b,
            &ap,
            r.t_contact,
            steps.0,
        )?);
        c.fine.push(engine::<D>(
            law,
            Integ::Verlet,
            b,
            &ap,
            r.t_contact,
            steps.1,
        )?);
        c.reference.push(r);
        progress.inc(|| format!("{label} {deg} degrees"));
    }
    Ok(c)
}

/// A quantity read off an impact outcome.
type Quantity = fn(&Result2) -> f64;

const BLUE: Rgb = Rgb(31, 119, 180);
const RED: Rgb = Rgb(214, 39, 40);
const GREEN: Rgb = Rgb(44, 160, 44);
const ORANGE: Rgb = Rgb(255, 127, 14);
const GREY: Rgb = Rgb(90, 90, 90);
const PURPLE: Rgb = Rgb(148, 103, 189);
const CYAN: Rgb = Rgb(23, 190, 207);

fn plot(
    sets: &[(&Curves, Rgb, Rgb)],
    quantity: Quantity,
    y_label: &str,
    title: &str,
    steps: (f64, f64),
) -> LinePlot {
    let mut p = LinePlot::new()
        .title(title)
        .x_label("incidence angle (degrees)")
        .y_label(y_label)
        .size(900, 600);
    for (k, (c, color, light)) in sets.iter().enumerate() {
        let y = |v: &[Result2]| v.iter().map(quantity).collect::<Vec<f64>>();
        p = p
            .series(
                Series::line(
                    format!("{} reference", c.label),
                    c.angles.clone(),
                    y(&c.reference),
                )
                .color(*color),
            )
            .series(
                Series::line(
                    if k == 0 {
                        "rigid body".to_string()
                    } else {
                        String::new()
                    },
                    c.angles.clone(),
                    y(&c.rigid),
                )
                .style(Style::Dashed)
                .color(GREY),
            )
            .series(
                Series::scatter(
                    format!("{} grist {} steps", c.label, steps.0),
                    c.angles.clone(),
                    y(&c.coarse),
                )
                .color(*light),
            )
            .series(
                Series::scatter(
                    format!("{} grist {} steps", c.label, steps.1),
                    c.angles.clone(),
                    y(&c.fine),
                )
                .color(*color),
            );
    }
    p
}

fn run(o: &Options) -> Result<String, String> {
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let stride = if o.quick { 4 } else { 1 };
    let angles: Vec<f64> = (0..45)
        .step_by(stride)
        .map(|k| f64::from(2 * k + 1))
        .collect();
    let ref_steps = if o.quick { 25_000 } else { 100_000 };
    let steps = (25.0, o.steps);
    let wall = Bodies {
        r1: 0.0025,
        r2: None,
        density: AL_OXIDE.density,
    };
    let mindlin = |mat: &Material| {
        let b = Bodies {
            density: mat.density,
            ..wall
        };
        let a = damping_for::<D3>(mat, &b, 0.98, 3.9);
        (
            b,
            Law::HertzMindlin(hertz_mindlin(mat, true, a, 0.092, b.r1, 3.9)),
        )
    };
    let (b_ox, hm_ox) = mindlin(&AL_OXIDE);
    let (b_al, hm_al) = mindlin(&AL_ALLOY);
    let mut progress = Progress::new("chung_ooi", 4 * angles.len() as u64);
    let p = &mut progress;
    let ox = curves::<D3>("Al oxide", &hm_ox, &b_ox, &angles, ref_steps, steps, p)?;
    let al = curves::<D3>("Al alloy", &hm_al, &b_al, &angles, ref_steps, steps, p)?;
    let cs3 = Law::CundallStrack(cundall_strack::<D3>(&wall, 1e-5, 0.98, 0.092));
    let cs2 = Law::CundallStrack(cundall_strack::<D2>(&wall, 1e-5, 0.98, 0.092));
    let c3 = curves::<D3>("CS sphere", &cs3, &wall, &angles, ref_steps, steps, p)?;
    let c2 = curves::<D2>("CS disk", &cs2, &wall, &angles, ref_steps, steps, p)?;
    progress.finish();

    let png = |p: LinePlot, name: &str| {
        p.render_png(o.out.join(name))
            .map_err(|e| format!("{name}: {e}"))
    };
    let hm = [(&ox, BLUE, CYAN), (&al, RED, ORANGE)];
    png(
        plot(
            &hm,
            |r| r.e_t,
            "e_t = v_t' / v_t",
            "test 4, HertzMindlin: e_t",
            steps,
        ),
        "chung_ooi_e_t.png",
    )?;
    png(
        plot(
            &hm,
            |r| r.rebound_deg,
            "contact-point rebound angle (degrees)",
            "test 4, HertzMindlin: rebound angle",
            steps,
        ),
        "chung_ooi_rebound.png",
    )?;
    png(
        plot(
            &hm,
            |r| -r.spin,
            "spin after impact (rad/s)",
            "test 4, HertzMindlin: spin",
            steps,
        ),
        "chung_ooi_spin.png",
    )?;
    png(
        plot(
            &[(&c3, GREEN, ORANGE), (&c2, BLUE, PURPLE)],
            |r| r.e_t,
            "e_t = v_t' / v_t",
            "test 4, CundallStrack: e_t",
            steps,
        ),
        "chung_ooi_cundall.png",
    )?;

    let mut csv = String::from("law,angle_deg,quantity,reference,rigid,grist_coarse,grist_fine\n");
    let mut worst = [0.0f64; 2];
    for c in [&ox, &al, &c3, &c2] {
        for k in 0..c.angles.len() {
            let q: [(&str, Quantity); 3] = [
                ("e_t", |r| r.e_t),
                ("rebound_deg", |r| r.rebound_deg),
                ("spin", |r| r.spin),
            ];
            for (name, f) in q {
                let _ = writeln!(
                    csv,
                    "{},{},{name},{:.8e},{:.8e},{:.8e},{:.8e}",
                    c.label,
                    c.angles[k],
                    f(&c.reference[k]),
                    f(&c.rigid[k]),
                    f(&c.coarse[k]),
                    f(&c.fine[k])
                );
            }
            worst[0] = worst[0].max((c.coarse[k].e_t - c.reference[k].e_t).abs());
            worst[1] = worst[1].max((c.fine[k].e_t - c.reference[k].e_t).abs());
        }
    }
    std::fs::write(o.out.join("chung_ooi.csv"), csv).map_err(|e| e.to_string())?;
    let at = |c: &Curves, deg: f64| {
        let k = c.angles.iter().position(|&a| a == deg).unwrap_or(0);
        (
            c.reference[k].e_t,
            c.reference[k].rebound_deg,
            c.fine[k].e_t,
            c.fine[k].rebound_deg,
        )
    };
    let (r25, b25, g25, gb25) = at(&ox, 25.0);
    Ok(serde_json::json!({
        "example": "chung_ooi",
        "angles": angles.len(),
        "steps": [steps.0, steps.1],
        "reference_steps": ref_steps,
        "max_abs_err_e_t": worst,
        "al_oxide_25deg": {
            "e_t_reference": r25,
            "rebound_reference": b25,
            "e_t_grist": g25,
            "rebound_grist": gb25,
        },
        "out": o.out.display().to_string(),
    })
    .to_string())
}

fn main() {
    let o = Options::parse();
    match run(&o) {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("chung_ooi: {e}");
            std::process::exit(1);
        }
    }
}
