//! Writes everything an [`Observables`] sampler collected: CSV tables and the pictures of
//! Figs. 7, 10, 11, 12 and 13.
//!
//! Files (under the chosen folder):
//! - `chains.csv`: `length, count, per_frame, mean_p_max, se_p_max, uniform_baseline,
//!   exponential_baseline` (Fig. 10; baselines of Eq. 25 with `P_m = 2 <P>` unless given,
//!   and Eq. 33 with the fitted `a`);
//! - `chain_profile.csv`: `position, mean_max_force, se, normalised` (Fig. 11, top = 1);
//! - `chain_lengths`, `chain_p_max`, `chain_profile` plots (`.svg`, and `.png` with the
//!   `png` feature);
//! - `field_pressure`, `field_above_free`, `field_above_chain`, `field_events` heat maps
//!   (when the sampler has a grid; the event map only when events were recorded).
//!
//! [`write_fragments`] writes a [`FragmentDistribution`] (Fig. 5): `fragments.csv`,
//! `fragments_series.csv` and the `fragments` plot.

use std::path::{Path, PathBuf};

use crate::analysis::{
    exponential_max_baseline, uniform_max_baseline, FragmentDistribution, GridField, Observables,
    SizeMeasure,
};
use crate::dim::Dim;
use crate::io::csv::CsvWriter;
use crate::io::picture::{ColorScale, Heatmap, LinePlot, Series, Style};
use crate::io::OutputError;

/// Options of [`write_observables`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportOptions {
    /// Fixed colour scale of the pressure map (default: 0 to the map's maximum). Give
    /// the same scale to several runs to compare them (Fig. 12).
    pub pressure_scale: Option<ColorScale>,
    /// Fixed colour scale of the two count maps (default: 0 to their common maximum).
    pub count_scale: Option<ColorScale>,
    /// Upper end `P_m` of the Eq. 25 baseline (default: `2 <P>` of the grains).
    pub uniform_p_m: Option<f64>,
    /// A circle drawn on the heat maps (the drum: centre and radius).
    pub outline: Option<([f64; 2], f64)>,
    /// Skip the PNG files even when the `png` feature is on.
    pub svg_only: bool,
}

fn data_scale(values: &[f64]) -> ColorScale {
    let m = values.iter().copied().fold(0.0, f64::max);
    ColorScale::linear(0.0, if m > 0.0 { m } else { 1.0 })
        .unwrap_or_else(|_| ColorScale::linear(0.0, 1.0).expect("0 < 1"))
}

fn save_plot(
    plot: &LinePlot,
    dir: &Path,
    name: &str,
    opts: &ReportOptions,
    out: &mut Vec<PathBuf>,
) -> Result<(), OutputError> {
    let svg = dir.join(format!("{name}.svg"));
    plot.render_svg(&svg)?;
    out.push(svg);
    #[cfg(feature = "png")]
    if !opts.svg_only {
        let png = dir.join(format!("{name}.png"));
        plot.render_png(&png)?;
        out.push(png);
    }
    #[cfg(not(feature = "png"))]
    let _ = opts;
    Ok(())
}

fn save_map(
    map: &Heatmap<'_>,
    dir: &Path,
    name: &str,
    opts: &ReportOptions,
    out: &mut Vec<PathBuf>,
) -> Result<(), OutputError> {
    let map = match opts.outline {
        Some((c, r)) => map.clone().circle_outline(c, r),
        None => map.clone(),
    };
    let svg = dir.join(format!("{name}.svg"));
    map.render_svg(&svg)?;
    out.push(svg);
    #[cfg(feature = "png")]
    if !opts.svg_only {
        let png = dir.join(format!("{name}.png"));
        map.render_png(&png)?;
        out.push(png);
    }
    Ok(())
}

/// Writes the tables and pictures of `obs` into `dir` (created); returns the paths.
///
/// # Errors
/// [`OutputError`] when a file cannot be written.
pub fn write_observables<D: Dim>(
    dir: impl AsRef<Path>,
    obs: &Observables<D>,
    opts: &ReportOptions,
) -> Result<Vec<PathBuf>, OutputError> {
    let dir = dir.as_ref();
    let mut out = Vec::new();
    let stats = obs.statistics();
    let frames = obs.frames().max(1) as f64;
    let p_m = opts.uniform_p_m.unwrap_or_else(|| obs.uniform_p_m());
    let fit = obs.fit();
    let thr = obs.config().chains.threshold;
    let rows = stats.rows();

    let path = dir.join("chains.csv");
    let mut w = CsvWriter::create(
        &path,
        &[
            "length",
            "count",
            "per_frame",
            "mean_p_max",
            "se_p_max",
            "uniform_baseline",
            "exponential_baseline",
        ],
    )?;
    for &(l, n, mean, se) in &rows {
        w.row(&[
            l as f64,
            n as f64,
            n as f64 / frames,
            mean,
            se,
            uniform_max_baseline(l, p_m),
            fit.map_or(f64::NAN, |f| exponential_max_baseline(l, f.a, thr)),
        ])?;
    }
    out.push(w.finish()?);

    let prof = obs.profile();
    let path = dir.join("chain_profile.csv");
    let mut w = CsvWriter::create(&path, &["position", "mean_max_force", "se", "normalised"])?;
    let mean = prof.mean();
    let se = prof.std_err();
    let norm = prof
        .normalised_to_top()
        .unwrap_or_else(|| vec![f64::NAN; mean.len()]);
    for k in 0..mean.len() {
        w.row(&[(k + 1) as f64, mean[k], se[k], norm[k]])?;
    }
    out.push(w.finish()?);

    let ls: Vec<f64> = rows.iter().map(|r| r.0 as f64).collect();
    let per_frame: Vec<f64> = rows.iter().map(|r| r.1 as f64 / frames).collect();
    let lengths = LinePlot::new()
        .title("Fig. 10 left: chain frequency")
        .x_label("chain length L (grains)")
        .y_label("chains per frame")
        .log_y(true)
        .series(Series::scatter("measured", ls.clone(), per_frame).style(Style::LineMarkers));
    save_plot(&lengths, dir, "chain_lengths", opts, &mut out)?;

    let mut pmax = LinePlot::new()
        .title("Fig. 10 right: P_max in a chain")
        .x_label("chain length L (grains)")
        .y_label("<P_max> (force units)")
        .series(
            Series::scatter("measured", ls.clone(), rows.iter().map(|r| r.2).collect())
                .with_errors(rows.iter().map(|r| r.3).collect()),
        )
        .series(
            Series::line(
                format!("Eq. 25, P_m = {p_m:.0}"),
                ls.clone(),
                ls.iter()
                    .map(|l| uniform_max_baseline(*l as usize, p_m))
                    .collect(),
            )
            .style(Style::Dashed),
        );
    if let Some(f) = fit {
        pmax = pmax.series(Series::line(
            format!("Eq. 33, a = {:.2e}", f.a),
            ls.clone(),
            ls.iter()
                .map(|l| exponential_max_baseline(*l as usize, f.a, thr))
                .collect(),
        ));
    }
    save_plot(&pmax, dir, "chain_p_max", opts, &mut out)?;

    let pos: Vec<f64> = (1..=mean.len()).map(|k| k as f64).collect();
    let top = mean.first().copied().unwrap_or(f64::NAN);
    let profile = LinePlot::new()
        .title(format!(
            "Fig. 11: L = {}, {} chains",
            prof.length(),
            prof.chains()
        ))
        .x_label("position in chain (1 = top)")
        .y_label("mean max force / top")
        .series(
            Series::scatter("measured", pos, norm)
                .style(Style::LineMarkers)
                .with_errors(se.iter().map(|e| e / top).collect()),
        );
    save_plot(&profile, dir, "chain_profile", opts, &mut out)?;

    if let Some(f) = obs.fields() {
        let grid = *f.pressure.grid();
        let p = f.pressure.mean_per_frame();
        let scale = opts.pressure_scale.unwrap_or_else(|| data_scale(&p));
        let map = Heatmap::new(&p, grid, scale)
            .title("Fig. 12: mean pressure per cell")
            .caption("sum P_i");
        save_map(&map, dir, "field_pressure", opts, &mut out)?;
        let free = f.above_free.mean_per_frame();
        let chain = f.above_in_chain.mean_per_frame();
        let both: Vec<f64> = free.iter().chain(&chain).copied().collect();
        let cs = opts.count_scale.unwrap_or_else(|| data_scale(&both));
        let thr = f.threshold();
        let map = Heatmap::new(&free, grid, cs)
            .title(format!("Fig. 13 top: P > {thr}, no chain"))
            .caption("per frame");
        save_map(&map, dir, "field_above_free", opts, &mut out)?;
        let map = Heatmap::new(&chain, grid, cs)
            .title(format!("Fig. 13 bottom: P > {thr}, chain"))
            .caption("per frame");
        save_map(&map, dir, "field_above_chain", opts, &mut out)?;
    }
    if let Some(ev) = obs.events().filter(|e| total(e) > 0.0) {
        let fr = ev.fraction();
        let map = Heatmap::new(&fr, *ev.grid(), data_scale(&fr))
            .title("Fig. 7: fracture locations")
            .caption("fraction");
        save_map(&map, dir, "field_events", opts, &mut out)?;
    }
    Ok(out)
}

/// Writes a fragment size distribution (Fig. 5) into `dir` (created); returns the paths.
///
/// Files:
/// - `fragments.csv`: one row per bin: `bin, lo, hi, centre` (bin edges and centre in the
///   distribution's measure: mass, or radius), `mean_fraction` (mass fraction averaged over
///   the samples: the paper's solid lines), `min_fraction`, `max_fraction` (spread over the
///   samples), `first_fraction`, `last_fraction` (first and last sample), `last_count`
///   (particles in the bin in the last sample);
/// - `fragments_series.csv`: one row per sample: `time, under, over` (mass fractions below
///   the first and above the last edge), then `f0, f1, ...` (mass fraction per bin);
/// - the plot `fragments` (`.svg`, and `.png` with the `png` feature): every sample's
///   fraction per bin as markers (the paper's circles), the mean as a line; logarithmic
///   size axis for logarithmic bins (written only when there is at least one sample).
///
/// # Errors
/// [`OutputError`] when a file cannot be written.
pub fn write_fragments(
    dir: impl AsRef<Path>,
    dist: &FragmentDistribution,
    opts: &ReportOptions,
) -> Result<Vec<PathBuf>, OutputError> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
    let mut out = Vec::new();
    let bins = dist.bins();
    let edges = bins.edges();
    let centres = bins.centres();
    let mean = dist.mean();
    let rows = dist.rows();
    let path = dir.join("fragments.csv");
    let mut w = CsvWriter::create(
        &path,
        &[
            "bin",
            "lo",
            "hi",
            "centre",
            "mean_fraction",
            "min_fraction",
            "max_fraction",
            "first_fraction",
            "last_fraction",
            "last_count",
        ],
    )?;
    for k in 0..bins.len() {
        let col = rows.iter().map(|r| r[k]);
        let min = col.clone().fold(f64::INFINITY, f64::min);
        let max = col.fold(f64::NEG_INFINITY, f64::max);
        let nan_if_empty = |x: f64| if rows.is_empty() { f64::NAN } else { x };
        w.row(&[
            k as f64,
            edges[k],
            edges[k + 1],
            centres[k],
            nan_if_empty(mean[k]),
            nan_if_empty(min),
            nan_if_empty(max),
            rows.first().map_or(f64::NAN, |r| r[k]),
            rows.last().map_or(f64::NAN, |r| r[k]),
            dist.counts().last().map_or(f64::NAN, |c| f64::from(c[k])),
        ])?;
    }
    out.push(w.finish()?);

    let path = dir.join("fragments_series.csv");
    let names: Vec<String> = ["time".to_string(), "under".into(), "over".into()]
        .into_iter()
        .chain((0..bins.len()).map(|k| format!("f{k}")))
        .collect();
    let header: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut w = CsvWriter::create(&path, &header)?;
    let mut line = Vec::with_capacity(names.len());
    for ((t, r), uo) in dist.times().iter().zip(rows).zip(dist.under_over()) {
        line.clear();
        line.extend([*t, uo[0], uo[1]]);
        line.extend_from_slice(r);
        w.row(&line)?;
    }
    out.push(w.finish()?);

    if rows.is_empty() {
        return Ok(out);
    }
    let (xs, ys): (Vec<f64>, Vec<f64>) = rows
        .iter()
        .flat_map(|r| centres.iter().copied().zip(r.iter().copied()))
        .unzip();
    let what = match dist.measure() {
        SizeMeasure::Mass => "mass",
        SizeMeasure::Radius => "radius",
    };
    let plot = LinePlot::new()
        .title(format!("fragment sizes (Fig. 5), {} samples", rows.len()))
        .x_label(format!("particle {what} (bin centre)"))
        .y_label("mass fraction in the bin")
        .log_x(bins.is_log())
        .series(Series::scatter("samples", xs, ys).style(Style::Markers))
        .series(Series::line("mean", centres, mean));
    save_plot(&plot, dir, "fragments", opts, &mut out)?;
    Ok(out)
}

fn total(e: &GridField) -> f64 {
    e.sums().iter().sum::<f64>() + e.outside()
}
