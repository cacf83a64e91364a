//! Draws the figures and tables of a study from its finished tasks, without running
//! anything: `paper collect STUDY`.

use crate::study::{
    hz_to_fraction, section4_speeds, section5_speeds, Study, TaskSpec, SECTION4_HZ, SECTION4_MILL,
    SECTION5_MILL, SECTION5_OMEGA,
};
use crate::task::{Res, TaskResult, Timing, GRID_CELLS};
use glam::DVec2;
use grist::analysis::{
    exponential_max_baseline, uniform_max_baseline, ChainParams, ForceChains, Grid, Pressures,
};
use grist::frame::{Frame, FrameContact, Partner};
use grist::io::picture::{ColorScale, Heatmap, LinePlot, Rgb, Series, Snapshot, Style};
use grist::particles::{Flags, ParticleId};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Colours of the speeds (one per panel), colour-blind safe.
const COLORS: [Rgb; 4] = [
    Rgb(0, 114, 178),
    Rgb(230, 159, 0),
    Rgb(0, 158, 115),
    Rgb(204, 121, 167),
];

/// The paper's own constants drawn beside ours (Fig. 10 right).
const PAPER_P_M: f64 = 4800.0;
const PAPER_A: [(f64, &str); 2] = [(0.001, "Omega_I"), (0.0009, "Omega_II")];

/// A finished task: its result and the folder with its CSVs.
pub struct Done {
    pub result: TaskResult,
    pub timing: Option<Timing>,
    pub dir: PathBuf,
}

/// Loads the finished tasks of `specs` (unfinished ones are skipped and named).
pub fn load(data: &Path, specs: &[TaskSpec]) -> Res<(Vec<Done>, Vec<String>)> {
    let mut done = Vec::new();
    let mut missing = Vec::new();
    for s in specs {
        let dir = data.join(s.key());
        match std::fs::read_to_string(dir.join("result.json")) {
            Ok(text) => {
                let Ok(result) = serde_json::from_str::<TaskResult>(&text) else {
                    missing.push(format!("{} (unreadable or stale result.json)", s.key()));
                    continue;
                };
                if result.spec != *s {
                    missing.push(format!("{} (stale: another runner version)", s.key()));
                    continue;
                }
                if crate::task::time_step(s).ok() != Some(result.dt) {
                    missing.push(format!("{} (stale: run at another time step)", s.key()));
                    continue;
                }
                let timing = std::fs::read_to_string(dir.join("timing.json"))
                    .ok()
                    .and_then(|t| serde_json::from_str(&t).ok());
                done.push(Done {
                    result,
                    timing,
                    dir,
                });
            }
            Err(_) => missing.push(s.key()),
        }
    }
    Ok((done, missing))
}

/// Reads a CSV written by the task (header line, comma-separated numbers; `#` lines
/// skipped). Non-numeric cells read as NaN.
fn csv(path: &Path) -> Res<Vec<Vec<f64>>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect())
}

/// Column `k` of the rows.
fn col(rows: &[Vec<f64>], k: usize) -> Vec<f64> {
    rows.iter().map(|r| r[k]).collect()
}

/// The snapshot frame of a task, rebuilt from its CSVs.
fn snapshot(dir: &Path) -> Res<Frame<D2>> {
    let text = std::fs::read_to_string(dir.join("snapshot_particles.csv"))?;
    let time = text
        .lines()
        .next()
        .and_then(|l| l.strip_prefix("# time "))
        .and_then(|t| t.parse().ok())
        .unwrap_or(0.0);
    let rows = csv(&dir.join("snapshot_particles.csv"))?;
    let mut f = Frame::<D2> {
        time,
        ..Default::default()
    };
    for (k, r) in rows.iter().enumerate() {
        f.ids.push(ParticleId(k as u32));
        f.positions.push(DVec2::new(r[0], r[1]));
        f.velocities.push(DVec2::ZERO);
        f.spins.push(0.0);
        f.radii.push(r[2]);
        f.masses.push(r[3]);
        f.flags
            .push(Flags(if r[4] > 0.5 { Flags::DRIVEN } else { 0 }));
    }
    for r in csv(&dir.join("snapshot_contacts.csv"))? {
        let b = r[1] as i64;
        f.contacts.push(FrameContact {
            a: r[0] as usize,
            b: if b >= 0 {
                Partner::Particle(b as usize)
            } else {
                Partner::Wall((-1 - b) as usize)
            },
            normal: DVec2::new(r[2], r[3]),
            overlap: r[4],
            normal_force: r[5],
            tangential_force: DVec2::ZERO,
        });
    }
    Ok(f)
}

type D2 = grist::D2;

fn label(quick: bool) -> &'static str {
    if quick {
        " QUICK"
    } else {
        ""
    }
}

/// Snapshot and map titles lead with QUICK, so that it survives a narrow picture.
fn lead(quick: bool) -> &'static str {
    if quick {
        "QUICK "
    } else {
        ""
    }
}

/// The grid of a task's maps.
fn grid_of(r: &TaskResult) -> Res<Grid> {
    Ok(Grid::around([0.0, 0.0], r.drum_radius, GRID_CELLS)?)
}

fn find<'a>(done: &'a [Done], mill: &str, speed: f64) -> Option<&'a Done> {
    done.iter()
        .find(|d| d.result.spec.mill == mill && (d.result.spec.speed - speed).abs() < 1e-9)
}

/// Draws the study's figures and tables; returns the JSON summary line.
pub fn collect(study: &Study, quick: bool, data: &Path, figures: &Path) -> Res<String> {
    std::fs::create_dir_all(figures)?;
    let specs = study.tasks(quick);
    let (done, missing) = load(data, &specs)?;
    for m in &missing {
        eprintln!("  not finished (left out): {m}");
    }
    let mut written: Vec<PathBuf> = Vec::new();
    for fig in study.figures() {
        let n_before = written.len();
        match fig {
            4 => fig4(&done, quick, figures, &mut written)?,
            5 => fig5(&done, quick, figures, &mut written)?,
            6 => fig6(&done, quick, figures, &mut written)?,
            7 => fig7(&done, quick, figures, &mut written)?,
            9 => fig9(&done, quick, figures, &mut written)?,
            10 => fig10(&done, quick, figures, &mut written)?,
            11 => fig11(&done, quick, figures, &mut written)?,
            12 => fig12(&done, quick, figures, &mut written)?,
            13 => fig13(&done, quick, figures, &mut written)?,
            _ => {}
        }
        if written.len() == n_before {
            eprintln!("  fig{fig}: no finished task to draw from");
        }
    }
    let table = tables(study, &done, quick);
    let name = format!("{}{}.md", study.name(), if quick { "-quick" } else { "" });
    let path = figures.join(name);
    std::fs::write(&path, &table)?;
    written.push(path);
    let wall: f64 = done
        .iter()
        .filter_map(|d| d.timing.as_ref().map(|t| t.wall_seconds))
        .sum();
    let outputs: Vec<String> = written
        .iter()
        .map(|p| p.display().to_string().replace('\\', "/"))
        .collect();
    Ok(serde_json::json!({
        "example": "paper",
        "action": "collect",
        "study": study.name(),
        "quick": quick,
        "tasks": specs.len(),
        "finished": done.len(),
        "task_wall_seconds": (wall * 10.0).round() / 10.0,
        "outputs": outputs,
    })
    .to_string())
}

fn save_png(
    canvas: Result<grist::io::picture::Canvas, grist::io::OutputError>,
    path: PathBuf,
    out: &mut Vec<PathBuf>,
) -> Res<()> {
    canvas?.write_png(&path)?;
    out.push(path);
    Ok(())
}

/// Snapshots of several tasks on one colour scale: `values(frame, pressures)` gives the
/// colour quantity.
fn snapshots(
    tasks: &[(&Done, String)],
    values: impl Fn(&Pressures) -> Vec<f64>,
    caption: &str,
    name: &str,
    quick: bool,
    figures: &Path,
    out: &mut Vec<PathBuf>,
) -> Res<()> {
    let mut frames = Vec::new();
    let mut hi: f64 = 0.0;
    for (d, title) in tasks {
        let f = snapshot(&d.dir)?;
        let p = Pressures::from_frame(&f);
        let v = values(&p);
        for (i, x) in v.iter().enumerate() {
            if !f.flags[i].is_driven() {
                hi = hi.max(*x);
            }
        }
        let chains = ForceChains::find(&f, &p, &ChainParams::default())?;
        frames.push((
            f,
            v,
            chains,
            title.clone(),
            d.result.drum_radius,
            d.result.spec.speed,
        ));
    }
    // One logarithmic scale for all panels, from 100 dyn to the largest value drawn: no
    // panel saturates, and the weak forces of a loose bed stay distinguishable.
    let scale = ColorScale::log(100.0, hi.max(200.0))?;
    for (f, v, chains, title, m, speed) in &frames {
        let snap = Snapshot::new(f, v, scale)
            .chains(chains)
            .size(640, 600)
            .bounds([-m * 1.02, -m * 1.02], [m * 1.02, m * 1.02])
            .caption(caption)
            .title(format!("{}{title}", lead(quick)));
        save_png(
            snap.to_canvas(),
            figures.join(format!("{name}_{speed:.3}nc.png")),
            out,
        )?;
    }
    Ok(())
}

/// `"<paper value> <unit> = <speed> n_c"` when `speed` is one of `speeds` (the paper's
/// values in the same order), else the speed alone.
fn paper_title(speed: f64, speeds: &[f64], paper: &[f64], unit: &str) -> String {
    match speeds.iter().position(|s| (s - speed).abs() < 1e-9) {
        Some(k) => format!("{} {unit} = {speed:.2} n_c", paper[k]),
        None => format!("{speed:.2} n_c"),
    }
}

fn hz_title(speed: f64) -> String {
    paper_title(speed, &section4_speeds(), &SECTION4_HZ, "Hz")
}

fn omega_title(speed: f64) -> String {
    paper_title(speed, &section5_speeds(), &SECTION5_OMEGA, "rad/s")
}

fn section4(done: &[Done]) -> Vec<&Done> {
    section4_speeds()
        .iter()
        .filter_map(|&s| find(done, SECTION4_MILL, s))
        .collect()
}

fn section5(done: &[Done]) -> Vec<&Done> {
    section5_speeds()
        .iter()
        .filter_map(|&s| find(done, SECTION5_MILL, s))
        .collect()
}

fn fig4(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let tasks: Vec<(&Done, String)> = section4(done)
        .into_iter()
        .map(|d| {
            let f = snapshot(&d.dir).map(|f| f.time).unwrap_or(0.0);
            (
                d,
                format!("{}, t = {f:.2} s", hz_title(d.result.spec.speed)),
            )
        })
        .collect();
    snapshots(
        &tasks,
        |p| p.max_normal_force.clone(),
        "max F_N (dyn)",
        "fig4",
        quick,
        figures,
        out,
    )
}

fn fig9(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let tasks: Vec<(&Done, String)> = section5(done)
        .into_iter()
        .map(|d| (d, omega_title(d.result.spec.speed)))
        .collect();
    snapshots(
        &tasks,
        |p| p.pressure.clone(),
        "P_i (dyn)",
        "fig9",
        quick,
        figures,
        out,
    )
}

fn fig5(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let mut plot = LinePlot::new()
        .title(format!(
            "Fig. 5: fragment mass distribution{}",
            label(quick)
        ))
        .x_label("fragment mass m (g, 1 cm thick disks), m_sieve to m_raw")
        .y_label("mass fraction per bin")
        .log_x(true)
        .log_y(true)
        .size(820, 480)
        .legend_outside(true);
    let mut any = false;
    for (k, d) in section4(done).into_iter().enumerate() {
        let rows = csv(&d.dir.join("fragments.csv"))?;
        if rows.is_empty() {
            continue;
        }
        let bins = rows.iter().map(|r| r[1] as usize).max().unwrap_or(0) + 1;
        let samples = rows.len() / bins;
        let centre: Vec<f64> = rows[..bins].iter().map(|r| (r[2] * r[3]).sqrt()).collect();
        let mut mean = vec![0.0; bins];
        let (mut sx, mut sy) = (Vec::new(), Vec::new());
        for r in &rows {
            let b = r[1] as usize;
            mean[b] += r[4] / samples as f64;
            if r[4] > 0.0 {
                sx.push(centre[b]);
                sy.push(r[4]);
            }
        }
        let c = COLORS[k % COLORS.len()];
        plot = plot.series(Series::scatter("", sx, sy).color(c)).series(
            Series::line(
                format!("{} Hz, mean of {samples}", SECTION4_HZ[k.min(3)]),
                centre,
                mean,
            )
            .style(Style::LineMarkers)
            .color(c),
        );
        any = true;
    }
    if any {
        save_png(plot.to_canvas(), figures.join("fig5.png"), out)?;
    }
    Ok(())
}

fn fig6(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let mut s4: Vec<&Done> = done
        .iter()
        .filter(|d| d.result.spec.mill == SECTION4_MILL)
        .collect();
    if s4.is_empty() {
        return Ok(());
    }
    s4.sort_by(|a, b| a.result.spec.speed.total_cmp(&b.result.spec.speed));
    let x: Vec<f64> = s4.iter().map(|d| d.result.spec.speed).collect();
    let rmax = s4
        .iter()
        .map(|d| d.result.fracture_rate.mean)
        .fold(0.0, f64::max);
    let pmax = s4.iter().map(|d| d.result.power.mean).fold(0.0, f64::max);
    let rate: Vec<f64> = s4
        .iter()
        .map(|d| d.result.fracture_rate.mean / rmax)
        .collect();
    let rate_e: Vec<f64> = s4
        .iter()
        .map(|d| d.result.fracture_rate.se / rmax)
        .collect();
    let pow: Vec<f64> = s4.iter().map(|d| d.result.power.mean / pmax).collect();
    let pow_e: Vec<f64> = s4.iter().map(|d| d.result.power.se / pmax).collect();
    let plot = LinePlot::new()
        .title(format!(
            "Fig. 6: comminution rate against speed{}",
            label(quick)
        ))
        .x_label("n / n_c")
        .y_label("normalised to the maximum")
        .size(820, 480)
        .x_range(0.0, 2.1)
        .y_range(0.0, 1.15)
        .legend_outside(true)
        .series(
            Series::line(format!("fracture rate (max {rmax:.0} /s)"), x.clone(), rate)
                .style(Style::LineMarkers)
                .with_errors(rate_e)
                .color(COLORS[0]),
        )
        .series(
            Series::line(format!("drawn power (max {:.2} W/cm)", pmax * 1e-7), x, pow)
                .style(Style::Dashed)
                .with_errors(pow_e)
                .color(COLORS[1]),
        );
    save_png(plot.to_canvas(), figures.join("fig6.png"), out)
}

/// One colour scale for several maps: from 0 (linear) or from the smallest positive value
/// (logarithmic) to the largest value of all of them.
fn shared_scale<'a>(values: impl Iterator<Item = &'a [f64]> + Clone, log: bool) -> Res<ColorScale> {
    let all = values.flat_map(|v| v.iter().copied());
    let hi = all.clone().fold(0.0, f64::max);
    let lo_pos = all.filter(|v| *v > 0.0).fold(f64::INFINITY, f64::min);
    Ok(if log && lo_pos.is_finite() && hi > lo_pos {
        ColorScale::log(lo_pos, hi)?
    } else {
        ColorScale::linear(0.0, hi.max(1e-12))?
    })
}

/// Heat maps of several tasks on `scale`, one file per task.
fn maps(
    tasks: &[(&Done, String, Vec<f64>)],
    scale: ColorScale,
    caption: &str,
    name: &str,
    quick: bool,
    figures: &Path,
    out: &mut Vec<PathBuf>,
) -> Res<()> {
    for (d, title, values) in tasks {
        let grid = grid_of(&d.result)?;
        let map = Heatmap::new(values, grid, scale)
            .skip_zero(true)
            .circle_outline([0.0, 0.0], d.result.inner_radius)
            .caption(caption)
            .title(format!("{}{title}", lead(quick)));
        save_png(
            map.to_canvas(),
            figures.join(format!("{name}_{:.3}nc.png", d.result.spec.speed)),
            out,
        )?;
    }
    Ok(())
}

fn fig7(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let mut tasks = Vec::new();
    for d in section4(done) {
        let rows = csv(&d.dir.join("fields.csv"))?;
        let per_s: Vec<f64> = col(&rows, 3)
            .iter()
            .map(|e| e / d.result.measured_time)
            .collect();
        let title = format!(
            "{}: {} events",
            hz_title(d.result.spec.speed),
            d.result.fractures
        );
        tasks.push((d, title, per_s));
    }
    let scale = shared_scale(tasks.iter().map(|t| t.2.as_slice()), true)?;
    maps(&tasks, scale, "fractures / s", "fig7", quick, figures, out)
}

fn fig12(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let mut tasks = Vec::new();
    for d in section5(done) {
        let rows = csv(&d.dir.join("fields.csv"))?;
        tasks.push((d, omega_title(d.result.spec.speed), col(&rows, 4)));
    }
    let scale = shared_scale(tasks.iter().map(|t| t.2.as_slice()), false)?;
    maps(&tasks, scale, "sum P_i (dyn)", "fig12", quick, figures, out)
}

fn fig13(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let mut free = Vec::new();
    let mut chain = Vec::new();
    for d in section5(done) {
        let rows = csv(&d.dir.join("fields.csv"))?;
        let t = omega_title(d.result.spec.speed);
        free.push((d, format!("no chain, {t}"), col(&rows, 7)));
        chain.push((d, format!("chains, {t}"), col(&rows, 6)));
    }
    // One scale for all six maps (the paper's "unique throughout the images").
    let scale = shared_scale(free.iter().chain(&chain).map(|t| t.2.as_slice()), false)?;
    let caption = "grains P > 3000 / frame";
    maps(&free, scale, caption, "fig13_free", quick, figures, out)?;
    maps(&chain, scale, caption, "fig13_chain", quick, figures, out)
}

/// Chain rows `(L, count, mean P_max, se)` with at least `min` chains.
fn chain_rows(d: &Done, min: f64) -> Res<Vec<Vec<f64>>> {
    Ok(csv(&d.dir.join("chains.csv"))?
        .into_iter()
        .filter(|r| r[1] >= min)
        .collect())
}

/// Fewest chains of one length for a point to be drawn in Fig. 10.
const MIN_CHAINS: f64 = 5.0;

fn fig10(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let s5 = section5(done);
    if s5.is_empty() {
        return Ok(());
    }
    let mut freq = LinePlot::new()
        .title(format!("Fig. 10 left: chain frequency{}", label(quick)))
        .x_label("chain length L (grains)")
        .y_label("chains per frame")
        .log_y(true)
        .size(820, 480)
        .legend_outside(true);
    let mut pmax = LinePlot::new()
        .title(format!(
            "Fig. 10 right: maximal pressure in chains{}",
            label(quick)
        ))
        .x_label("chain length L (grains)")
        .y_label("<P_max> (g cm s^-2)")
        .size(900, 520)
        .legend_outside(true);
    let mut lmax = 3.0f64;
    for (k, d) in s5.iter().enumerate() {
        let rows = chain_rows(d, MIN_CHAINS)?;
        let frames = d.result.frames.max(1) as f64;
        let l = col(&rows, 0);
        lmax = lmax.max(l.iter().copied().fold(0.0, f64::max));
        let c = COLORS[k % COLORS.len()];
        let name = omega_title(d.result.spec.speed);
        freq = freq.series(
            Series::line(
                name.clone(),
                l.clone(),
                rows.iter().map(|r| r[1] / frames).collect(),
            )
            .style(Style::LineMarkers)
            .with_errors(rows.iter().map(|r| r[1].sqrt() / frames).collect())
            .color(c),
        );
        pmax = pmax.series(
            Series::line(name, l.clone(), col(&rows, 2))
                .style(Style::Markers)
                .with_errors(col(&rows, 3))
                .color(c),
        );
        if let Some(a) = d.result.fitted_a {
            let y = l
                .iter()
                .map(|&x| exponential_max_baseline(x as usize, a, 1000.0))
                .collect();
            pmax = pmax.series(
                Series::line(format!("Eq. 33, our a = {a:.2e}"), l.clone(), y)
                    .style(Style::Dashed)
                    .color(c),
            );
        }
    }
    let ls: Vec<f64> = (3..=lmax as usize).map(|x| x as f64).collect();
    pmax = pmax.series(
        Series::line(
            format!("Eq. 25, paper's P_m = {PAPER_P_M}"),
            ls.clone(),
            ls.iter()
                .map(|&x| uniform_max_baseline(x as usize, PAPER_P_M))
                .collect(),
        )
        .color(Rgb(0, 0, 0)),
    );
    for (a, who) in PAPER_A {
        pmax = pmax.series(
            Series::line(
                format!("Eq. 33, paper's a = {a:e} ({who})"),
                ls.clone(),
                ls.iter()
                    .map(|&x| exponential_max_baseline(x as usize, a, 1000.0))
                    .collect(),
            )
            .style(Style::Dashed)
            .color(Rgb(110, 110, 110)),
        );
    }
    save_png(freq.to_canvas(), figures.join("fig10_frequency.png"), out)?;
    save_png(pmax.to_canvas(), figures.join("fig10_pmax.png"), out)
}

fn fig11(done: &[Done], quick: bool, figures: &Path, out: &mut Vec<PathBuf>) -> Res<()> {
    let s5 = section5(done);
    if s5.is_empty() {
        return Ok(());
    }
    let mut plot = LinePlot::new()
        .title(format!(
            "Fig. 11: force along chains of 8 grains{}",
            label(quick)
        ))
        .x_label("position in the chain (1 = top)")
        .y_label("mean maximal normal force (g cm s^-2)")
        .size(820, 480)
        .legend_outside(true);
    for (k, d) in s5.iter().enumerate() {
        let rows = csv(&d.dir.join("profile.csv"))?;
        let chains = rows.first().map_or(0.0, |r| r[3]);
        plot = plot.series(
            Series::line(
                format!("{} ({chains:.0} chains)", omega_title(d.result.spec.speed)),
                col(&rows, 0),
                col(&rows, 1),
            )
            .style(Style::LineMarkers)
            .with_errors(col(&rows, 2))
            .color(COLORS[k % COLORS.len()]),
        );
    }
    save_png(plot.to_canvas(), figures.join("fig11.png"), out)
}

/// Fields of a task: `(r / R_in of the cell with the largest value, largest value)`.
fn field_peak(d: &Done, column: usize) -> Res<(f64, f64)> {
    let rows = csv(&d.dir.join("fields.csv"))?;
    let best = rows
        .iter()
        .max_by(|a, b| a[column].total_cmp(&b[column]))
        .ok_or("empty fields")?;
    Ok((
        (best[1] * best[1] + best[2] * best[2]).sqrt() / d.result.inner_radius,
        best[column],
    ))
}

/// Exponential fit of the chain frequency: `(decay per grain, r^2 of log(count) on L)`.
fn frequency_fit(d: &Done) -> Res<(f64, f64)> {
    let rows = chain_rows(d, MIN_CHAINS)?;
    let x = col(&rows, 0);
    let y: Vec<f64> = rows.iter().map(|r| r[1].ln()).collect();
    let n = x.len() as f64;
    if n < 3.0 {
        return Ok((f64::NAN, f64::NAN));
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let syy: f64 = y.iter().map(|b| (b - my) * (b - my)).sum();
    Ok((-sxy / sxx, sxy * sxy / (sxx * syy)))
}

fn yes(b: bool) -> &'static str {
    if b {
        "holds"
    } else {
        "fails"
    }
}

/// The markdown tables: every task's numbers, and the paper's statements with verdicts.
fn tables(study: &Study, done: &[Done], quick: bool) -> String {
    let mut s = format!(
        "<!-- written by `cargo run --release --features serde --example paper -- collect {}{}` -->\n\n",
        study.name(),
        if quick { " --quick" } else { "" }
    );
    let _ = writeln!(
        s,
        "| task | relax (s) | stationary | measured (s) | fractures/s | particles | power (W/cm) | p99 max F_N (dyn) | near wall | a (1/dyn) | chains/frame | longest | contrast p99 / max | CPU (s) | wall (s) | particle-steps/s |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for d in done {
        let r = &d.result;
        let (w, ps) = d.timing.as_ref().map_or((f64::NAN, f64::NAN), |t| {
            (t.wall_seconds, t.particle_steps_per_s)
        });
        // CPU time of the task's thread; "-" for tasks run before the runner recorded it.
        let cpu = d
            .timing
            .as_ref()
            .and_then(|t| t.cpu_seconds)
            .map_or_else(|| "-".to_string(), |c| format!("{c:.0}"));
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {:.2} | {:.0} +- {:.0} | {:.0} +- {:.0} | {:.3} +- {:.3} | {:.0} | {:.2} | {} | {:.1} | {} | {:.1} / {:.0} | {cpu} | {w:.0} | {ps:.2e} |",
            r.key,
            r.relax_time,
            if r.stationary { "yes" } else { "no" },
            r.measured_time,
            r.fracture_rate.mean,
            r.fracture_rate.se,
            r.particles.mean,
            r.particles.se,
            r.power.mean * 1e-7,
            r.power.se * 1e-7,
            r.max_force_p99,
            r.fractures_near_wall,
            r.fitted_a.map_or("-".into(), |a| format!("{a:.2e}")),
            r.chains_per_frame,
            r.max_chain_length,
            r.chain_contrast_p99,
            r.chain_contrast_max,
        );
    }
    s.push('\n');
    if *study == Study::Sensitivity {
        s.push_str(&sensitivity(done));
    } else if *study == Study::Rule {
        s.push_str(&rules(done));
    } else {
        let scan = done
            .iter()
            .filter(|d| d.result.spec.mill == SECTION4_MILL)
            .collect();
        s.push_str(&statements(scan, section4(done), section5(done)));
    }
    s
}

/// Reading (b) (per contact) against reading (a) (per particle) of the fracture rule, speed
/// by speed.
fn rules(done: &[Done]) -> String {
    let mut s = String::from(
        "| speed (n/n_c) | fractures/s, per contact (b) | fractures/s, per particle (a) | (a) / (b) | particles (b) / (a) | near wall (b) / (a) |\n|---|---|---|---|---|---|\n",
    );
    for &v in &section4_speeds() {
        let pick = |rule: &str| {
            done.iter().find(|d| {
                d.result.spec.mill == SECTION4_MILL
                    && d.result.spec.rule == rule
                    && (d.result.spec.speed - v).abs() < 1e-9
            })
        };
        let (Some(b), Some(a)) = (pick("contact"), pick("particle")) else {
            continue;
        };
        let (rb, ra) = (&b.result, &a.result);
        let _ = writeln!(
            s,
            "| {v:.3} | {:.0} +- {:.0} | {:.0} +- {:.0} | {:.2} | {:.0} / {:.0} | {:.2} / {:.2} |",
            rb.fracture_rate.mean,
            rb.fracture_rate.se,
            ra.fracture_rate.mean,
            ra.fracture_rate.se,
            ra.fracture_rate.mean / rb.fracture_rate.mean,
            rb.particles.mean,
            ra.particles.mean,
            rb.fractures_near_wall,
            ra.fractures_near_wall
        );
    }
    s
}

/// One statements table per mill variant of the sensitivity study, each read with the
/// speeds its drum radius gives the paper's Hz.
fn sensitivity(done: &[Done]) -> String {
    let mut mills: Vec<&str> = done.iter().map(|d| d.result.spec.mill.as_str()).collect();
    mills.dedup();
    let mut s = String::new();
    for mill in mills {
        let tasks: Vec<&Done> = done.iter().filter(|d| d.result.spec.mill == mill).collect();
        let scan: Vec<&Done> = tasks
            .iter()
            .copied()
            .filter(|d| d.result.breakage)
            .collect();
        let m = tasks[0].result.drum_radius;
        let _ = writeln!(s, "### `{mill}` (M = {m} cm)\n");
        let hz: Vec<f64> = SECTION4_HZ
            .iter()
            .map(|&h| (hz_to_fraction(h, m) * 1000.0).round() / 1000.0)
            .collect();
        let f4: Vec<&Done> = hz.iter().filter_map(|&x| find(done, mill, x)).collect();
        let f5: Vec<&Done> = section5_speeds()
            .iter()
            .filter_map(|&x| find(done, mill, x))
            .collect();
        if mill.starts_with("s4") {
            let _ = writeln!(
                s,
                "The paper's 0.5, 1.0, 1.25, 2.5 Hz are {} n_c in this drum.\n",
                hz.iter()
                    .map(|x| format!("{x:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        s.push_str(&statements(scan, f4, f5));
        s.push('\n');
    }
    s
}

/// The paper's statements against the finished tasks (only those whose tasks exist).
/// `scan`: a section-4 mill's speed scan (Fig. 6); `f4`: the same mill at the four speeds
/// of Figs. 4 and 7; `f5`: a section-5 mill at `Omega_I..III`.
fn statements(mut s4: Vec<&Done>, f4: Vec<&Done>, f5: Vec<&Done>) -> String {
    let mut s = String::from("| the paper says | we measure | verdict |\n|---|---|---|\n");
    s4.sort_by(|a, b| a.result.spec.speed.total_cmp(&b.result.spec.speed));
    if s4.len() >= 3 {
        let best = s4
            .iter()
            .max_by(|a, b| {
                a.result
                    .fracture_rate
                    .mean
                    .total_cmp(&b.result.fracture_rate.mean)
            })
            .expect("non-empty");
        let rmax = best.result.fracture_rate.mean;
        let at = best.result.spec.speed;
        let _ = writeln!(
            s,
            "| Fig. 6: \"a maximum occurs around n = n_c\" | maximum at {at:.2} n_c ({rmax:.0} /s) | {} |",
            yes((0.75..=1.3).contains(&at))
        );
        let (lo, hi) = (s4[0], s4[s4.len() - 1]);
        let (flo, fhi) = (
            lo.result.fracture_rate.mean / rmax,
            hi.result.fracture_rate.mean / rmax,
        );
        let _ = writeln!(
            s,
            "| Fig. 6: \"the rate rapidly diminishes for larger or smaller velocities\" | {flo:.2} of the maximum at {:.2} n_c, {fhi:.2} at {:.2} n_c | {} |",
            lo.result.spec.speed,
            hi.result.spec.speed,
            yes(flo < 0.3 && fhi < 0.3)
        );
    }
    if f4.len() == 4 {
        let p: Vec<f64> = f4.iter().map(|d| d.result.max_force_p99).collect();
        let k = (0..4).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap_or(0);
        let _ = writeln!(
            s,
            "| Fig. 4: \"the largest forces occur in the range of intermediate rotation velocities (1.0 Hz, 1.25 Hz)\" | 99th percentile of the grains' max F_N: {} dyn at 0.5 / 1.0 / 1.25 / 2.5 Hz | {} |",
            p.iter().map(|x| format!("{x:.0}")).collect::<Vec<_>>().join(" / "),
            yes(k == 1 || k == 2)
        );
        let rates: Vec<f64> = f4.iter().map(|d| d.result.fracture_rate.mean).collect();
        let rmax = rates.iter().copied().fold(0.0, f64::max);
        let last = &f4[3].result;
        let _ = writeln!(
            s,
            "| Fig. 7 (2.5 Hz): \"a few fragmentation events ... equidistributed across the inner perimeter\" | {:.0} /s ({:.2} of the largest of the four), {:.0} % in the lower half | {} |",
            rates[3],
            rates[3] / rmax,
            100.0 * last.fractures_lower_half,
            yes(rates[3] / rmax < 0.25 && last.fractures_lower_half < 0.8)
        );
        let near: Vec<f64> = f4[..3]
            .iter()
            .map(|d| d.result.fractures_near_wall)
            .collect();
        let _ = writeln!(
            s,
            "| Fig. 7: \"most fragmentation events occur deep inside the material ... near the wall\" (0.5-1.25 Hz) | fraction at r > 0.75 R_in: {} | {} |",
            near.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(" / "),
            yes(near.iter().all(|&x| x > 0.5))
        );
        let n: Vec<f64> = f4.iter().map(|d| d.result.particles.mean).collect();
        let _ = writeln!(
            s,
            "| Sec. 4: \"on average, about 1000 particles\" | {} | {} |",
            n.iter()
                .map(|x| format!("{x:.0}"))
                .collect::<Vec<_>>()
                .join(" / "),
            yes(n.iter().all(|&x| (700.0..=1300.0).contains(&x)))
        );
    }
    if f5.len() == 3 {
        for (k, (a_paper, who)) in PAPER_A.iter().enumerate() {
            let a = f5[k].result.fitted_a.unwrap_or(f64::NAN);
            let _ = writeln!(
                s,
                "| Eq. 33: a = {a_paper} at {who} | a = {a:.2e} ({:.2}x the paper's) | {} |",
                a / a_paper,
                yes((a / a_paper - 1.0).abs() < 0.3)
            );
        }
        let c: Vec<f64> = f5.iter().map(|d| d.result.chain_contrast_max).collect();
        let _ = writeln!(
            s,
            "| Sec. 5: chain pressure \"up to 100 times larger than the average pressure of the neighbouring grains not belonging to a force chain\" | 99th percentile of the ratio {} (largest {}) | {} |",
            f5.iter().map(|d| format!("{:.0}", d.result.chain_contrast_p99)).collect::<Vec<_>>().join(" / "),
            c.iter().map(|x| format!("{x:.0}")).collect::<Vec<_>>().join(" / "),
            yes(f5.iter().any(|d| (30.0..=300.0).contains(&d.result.chain_contrast_p99)))
        );
        let longest: Vec<f64> = f5
            .iter()
            .map(|d| {
                chain_rows(d, MIN_CHAINS)
                    .ok()
                    .and_then(|r| r.last().map(|r| r[0]))
                    .unwrap_or(f64::NAN)
            })
            .collect();
        let _ = writeln!(
            s,
            "| Fig. 10: at Omega_III \"the statistics become unreliable for chains longer than L = 13\", in contrast to slower rotations | longest L with >= {MIN_CHAINS} chains: {} | {} |",
            longest.iter().map(|x| format!("{x:.0}")).collect::<Vec<_>>().join(" / "),
            yes((10.0..=16.0).contains(&longest[2]) && longest[2] < longest[0].min(longest[1]))
        );
        let fits: Vec<(f64, f64)> = f5
            .iter()
            .map(|d| frequency_fit(d).unwrap_or((f64::NAN, f64::NAN)))
            .collect();
        let _ = writeln!(
            s,
            "| Fig. 10: \"the frequency of a force chain drops exponentially with increasing length\" | r^2 of log(count) on L: {} | {} |",
            fits.iter().map(|f| format!("{:.3}", f.1)).collect::<Vec<_>>().join(" / "),
            yes(fits.iter().all(|f| f.1 > 0.9))
        );
        let peaks: Vec<(f64, f64)> = f5
            .iter()
            .map(|d| field_peak(d, 4).unwrap_or((f64::NAN, f64::NAN)))
            .collect();
        let _ = writeln!(
            s,
            "| Fig. 12: the pressure maximum is \"deep inside the material near to the wall\" at Omega_I, II and \"near to the free surface\" at Omega_III | r / R_in of the maximum: {} | {} |",
            peaks.iter().map(|p| format!("{:.2}", p.0)).collect::<Vec<_>>().join(" / "),
            yes(peaks[0].0 > 0.75 && peaks[1].0 > 0.75 && peaks[2].0 < peaks[0].0.min(peaks[1].0))
        );
        let _ = writeln!(
            s,
            "| Fig. 12: at Omega_III \"the absolute values of the pressure are much lower\" | map maxima {} dyn | {} |",
            peaks.iter().map(|p| format!("{:.0}", p.1)).collect::<Vec<_>>().join(" / "),
            yes(peaks[2].1 < 0.5 * peaks[0].1.min(peaks[1].1))
        );
        let chain: Vec<f64> = f5
            .iter()
            .map(|d| field_peak(d, 6).map_or(f64::NAN, |p| p.1))
            .collect();
        let free: Vec<f64> = f5
            .iter()
            .map(|d| field_peak(d, 7).map_or(f64::NAN, |p| p.1))
            .collect();
        let _ = writeln!(
            s,
            "| Fig. 13: the maxima near the wall at Omega_I, II \"are an exclusive result of force chains\" | map maxima in / not in chains: {} | {} |",
            chain.iter().zip(&free).map(|(c, f)| format!("{c:.2} / {f:.2}")).collect::<Vec<_>>().join(", "),
            yes(chain[0] > 2.0 * free[0] && chain[1] > 2.0 * free[1])
        );
    }
    s
}
