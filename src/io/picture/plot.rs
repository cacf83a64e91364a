//! Line and scatter plots with linear or logarithmic axes, ticks, labels, legend and error
//! bars: for time series (power, fracture rate), chain statistics (Figs. 10, 11) and
//! work-precision diagrams, as SVG or PNG.

use std::path::Path;

use super::canvas::{Anchor, Canvas, Shape};
use super::colormap::Rgb;
use crate::io::OutputError;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Solid line through the points.
    Line,
    /// Dashed line through the points.
    Dashed,
    /// Markers only.
    Markers,
    /// Line and markers.
    LineMarkers,
}

/// One data series of a [`LinePlot`].
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend entry (empty: not listed).
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Symmetric error bars on `y` (same length), if any.
    pub y_err: Option<Vec<f64>>,
    /// Drawing style.
    pub style: Style,
    /// Colour; `None` picks the next one of the plot's palette.
    pub color: Option<Rgb>,
}

impl Series {
    /// A solid line.
    #[must_use]
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            x,
            y,
            y_err: None,
            style: Style::Line,
            color: None,
        }
    }
    /// Markers only.
    #[must_use]
    pub fn scatter(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            style: Style::Markers,
            ..Self::line(name, x, y)
        }
    }
    /// Sets the style.
    #[must_use]
    pub fn style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
    /// Sets the colour.
    #[must_use]
    pub fn color(mut self, c: Rgb) -> Self {
        self.color = Some(c);
        self
    }
    /// Adds symmetric error bars.
    #[must_use]
    pub fn with_errors(mut self, err: Vec<f64>) -> Self {
        self.y_err = Some(err);
        self
    }
}

const PALETTE: [Rgb; 6] = [
    Rgb(31, 119, 180),
    Rgb(214, 39, 40),
    Rgb(44, 160, 44),
    Rgb(255, 127, 14),
    Rgb(148, 103, 189),
    Rgb(23, 23, 23),
];

/// A plot of one or more [`Series`].
///
/// ```no_run
/// use grist::io::picture::{LinePlot, Series};
/// LinePlot::new()
///     .title("work-precision")
///     .x_label("cost per step (s)")
///     .y_label("relative error")
///     .log_x(true)
///     .log_y(true)
///     .series(Series::scatter("gear6", vec![1e-6, 2e-6], vec![1e-4, 1e-7]))
///     .render_svg("out/wp.svg")?;
/// # Ok::<(), grist::io::OutputError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinePlot {
    title: Option<String>,
    x_label: String,
    y_label: String,
    log_x: bool,
    log_y: bool,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
    series: Vec<Series>,
    size: Option<(u32, u32)>,
    legend_outside: bool,
}

/// An axis: range, log flag, ticks.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Axis {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    pub(crate) log: bool,
}

impl Axis {
    fn from_data(values: impl Iterator<Item = f64>, log: bool, fixed: Option<(f64, f64)>) -> Self {
        if let Some((lo, hi)) = fixed {
            return Self { lo, hi, log };
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            return if log {
                Self {
                    lo: 1.0,
                    hi: 10.0,
                    log,
                }
            } else {
                Self {
                    lo: 0.0,
                    hi: 1.0,
                    log,
                }
            };
        }
        if log {
            let mut a = 10f64.powf(lo.log10().floor());
            let mut b = 10f64.powf(hi.log10().ceil());
            if a >= b {
                a /= 10.0;
                b *= 10.0;
            }
            Self { lo: a, hi: b, log }
        } else {
            if hi == lo {
                let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                lo -= d;
                hi += d;
            }
            let pad = 0.05 * (hi - lo);
            Self {
                lo: lo - pad,
                hi: hi + pad,
                log,
            }
        }
    }

    /// Position of `v` in `[0, 1]` along the axis (may fall outside; NaN for non-positive
    /// values on a log axis).
    pub(crate) fn frac(&self, v: f64) -> f64 {
        if self.log {
            if v <= 0.0 {
                return f64::NAN;
            }
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// Tick positions: decades on a log axis (with 2 and 5 when it spans less than three
    /// decades), 1-2-5 steps on a linear axis.
    pub(crate) fn ticks(&self) -> Vec<f64> {
        let mut t = Vec::new();
        if self.log {
            let (a, b) = (
                self.lo.log10().floor() as i32,
                self.hi.log10().ceil() as i32,
            );
            let few = b - a < 3;
            for e in a..=b {
                let d = 10f64.powi(e);
                for m in [1.0, 2.0, 5.0] {
                    if m != 1.0 && !few {
                        continue;
                    }
                    let v = m * d;
                    if v >= self.lo * (1.0 - 1e-9) && v <= self.hi * (1.0 + 1e-9) {
                        t.push(v);
                    }
                }
            }
        } else {
            let raw = (self.hi - self.lo) / 5.0;
            let mag = 10f64.powf(raw.log10().floor());
            let step = [1.0, 2.0, 5.0, 10.0]
                .iter()
                .map(|m| m * mag)
                .find(|s| *s >= raw)
                .unwrap_or(10.0 * mag);
            let mut v = (self.lo / step).ceil() * step;
            while v <= self.hi + 1e-9 * step {
                t.push(if v.abs() < 1e-12 * step { 0.0 } else { v });
                v += step;
            }
        }
        t
    }

    fn tick_label(&self, v: f64) -> String {
        if self.log {
            let e = v.log10();
            if (e - e.round()).abs() < 1e-9 && !(0.01..1e4).contains(&v) {
                return format!("1e{}", e.round() as i32);
            }
        }
        // Round away binary noise (0.1 + 0.2, 2 - 1e-16) at 12 significant digits by a
        // decimal round trip, then print the shortest form.
        let r: f64 = format!("{v:.11e}").parse().unwrap_or(v);
        if r == 0.0 {
            "0".into()
        } else if (1e-4..1e6).contains(&r.abs()) {
            format!("{r}")
        } else {
            format!("{r:e}")
        }
    }
}
impl LinePlot {
    /// An empty plot, 640 x 480 pixels, linear axes.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }
    /// Title.
    #[must_use]
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Label of the x axis (with units).
    #[must_use]
    pub fn x_label(mut self, t: impl Into<String>) -> Self {
        self.x_label = t.into();
        self
    }
    /// Label of the y axis (with units).
    #[must_use]
    pub fn y_label(mut self, t: impl Into<String>) -> Self {
        self.y_label = t.into();
        self
    }
    /// Logarithmic x axis (non-positive x values are not drawn).
    #[must_use]
    pub fn log_x(mut self, on: bool) -> Self {
        self.log_x = on;
        self
    }
    /// Logarithmic y axis (non-positive y values are not drawn).
    #[must_use]
    pub fn log_y(mut self, on: bool) -> Self {
        self.log_y = on;
        self
    }
    /// Fixes the x range instead of fitting the data.
    #[must_use]
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }
    /// Fixes the y range instead of fitting the data.
    #[must_use]
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
    /// Picture size in pixels.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = Some((width, height));
        self
    }
    /// Draws the legend in a margin right of the plot area instead of inside its top-right
    /// corner, so that it never covers data (the margin widens to the longest name).
    #[must_use]
    pub fn legend_outside(mut self, on: bool) -> Self {
        self.legend_outside = on;
        self
    }
    /// Adds a series.
    #[must_use]
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Builds the display list.
    ///
    /// # Errors
    /// [`OutputError::Invalid`] for a series whose `x`, `y` (and error) lengths differ, a
    /// fixed range that is empty or not positive on a log axis, or a bad size.
    pub fn to_canvas(&self) -> Result<Canvas, OutputError> {
        for s in &self.series {
            if s.x.len() != s.y.len() || s.y_err.as_ref().is_some_and(|e| e.len() != s.y.len()) {
                return Err(OutputError::invalid(
                    "plot series",
                    format!(
                        "series {:?}: {} x, {} y, {} errors",
                        s.name,
                        s.x.len(),
                        s.y.len(),
                        s.y_err.as_ref().map_or(0, Vec::len)
                    ),
                ));
            }
        }
        for (r, log, name) in [
            (self.x_range, self.log_x, "x range"),
            (self.y_range, self.log_y, "y range"),
        ] {
            if let Some((a, b)) = r {
                if !(a.is_finite() && b.is_finite() && a < b && (!log || a > 0.0)) {
                    return Err(OutputError::invalid(
                        "plot range",
                        format!("{name} [{a}, {b}]: expected lo < hi (lo > 0 on a log axis)"),
                    ));
                }
            }
        }
        let (width, height) = self.size.unwrap_or((640, 480));
        let mut c = Canvas::new(width, height)?;
        let (w, h) = (f64::from(width), f64::from(height));
        let xa = Axis::from_data(
            self.series.iter().flat_map(|s| s.x.iter().copied()),
            self.log_x,
            self.x_range,
        );
        let ya = Axis::from_data(
            self.series.iter().flat_map(|s| {
                let e = s.y_err.clone().unwrap_or_else(|| vec![0.0; s.y.len()]);
                s.y.iter()
                    .zip(e)
                    .flat_map(|(y, e)| {
                        if e > 0.0 && !(self.log_y && y - e <= 0.0) {
                            [y - e, y + e]
                        } else {
                            [*y, *y]
                        }
                    })
                    .collect::<Vec<_>>()
            }),
            self.log_y,
            self.y_range,
        );
        let longest = self
            .series
            .iter()
            .map(|s| s.name.chars().count())
            .max()
            .unwrap_or(0);
        let (left, right, top, bottom) = (
            72.0,
            if self.legend_outside && longest > 0 {
                56.0 + 7.8 * longest as f64
            } else {
                16.0
            },
            if self.title.is_some() { 34.0 } else { 14.0 },
            52.0,
        );
        let (pw, ph) = (w - left - right, h - top - bottom);
        let px = |v: f64| left + xa.frac(v) * pw;
        let py = |v: f64| top + (1.0 - ya.frac(v)) * ph;
        let grey = Rgb(220, 220, 220);
        for t in xa.ticks() {
            let x = px(t);
            c.line((x, top), (x, top + ph), grey, 1.0);
            c.line((x, top + ph), (x, top + ph + 5.0), Rgb::BLACK, 1.0);
            c.text(x, top + ph + 18.0, xa.tick_label(t), 12.0, Anchor::Middle);
        }
        for t in ya.ticks() {
            let y = py(t);
            c.line((left, y), (left + pw, y), grey, 1.0);
            c.line((left - 5.0, y), (left, y), Rgb::BLACK, 1.0);
            c.text(left - 8.0, y + 4.0, ya.tick_label(t), 12.0, Anchor::End);
        }
        c.push(Shape::Polyline {
            points: vec![
                (left, top),
                (left + pw, top),
                (left + pw, top + ph),
                (left, top + ph),
                (left, top),
            ],
            color: Rgb::BLACK,
            width: 1.0,
            dashed: false,
        });
        let inside = |x: f64, y: f64| {
            let (fx, fy) = (xa.frac(x), ya.frac(y));
            (-1e-9..=1.0 + 1e-9).contains(&fx) && (-1e-9..=1.0 + 1e-9).contains(&fy)
        };
        let mut legend = Vec::new();
        for (k, s) in self.series.iter().enumerate() {
            let color = s.color.unwrap_or(PALETTE[k % PALETTE.len()]);
            let pts: Vec<(f64, f64)> =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite() && inside(**x, **y))
                    .map(|(x, y)| (px(*x), py(*y)))
                    .collect();
            if matches!(s.style, Style::Line | Style::Dashed | Style::LineMarkers) && pts.len() > 1
            {
                c.push(Shape::Polyline {
                    points: pts.clone(),
                    color,
                    width: 2.0,
                    dashed: s.style == Style::Dashed,
                });
            }
            if matches!(s.style, Style::Markers | Style::LineMarkers) {
                for (x, y) in &pts {
                    c.push(Shape::Circle {
                        cx: *x,
                        cy: *y,
                        r: 3.5,
                        fill: Some(color),
                        stroke: None,
                    });
                }
            }
            if let Some(err) = &s.y_err {
                for ((x, y), e) in s.x.iter().zip(&s.y).zip(err) {
                    if *e > 0.0 && inside(*x, *y) {
                        let lo = if self.log_y && y - e <= 0.0 {
                            ya.lo
                        } else {
                            (y - e).max(ya.lo)
                        };
                        let hi = (y + e).min(ya.hi);
                        c.line((px(*x), py(lo)), (px(*x), py(hi)), color, 1.2);
                    }
                }
            }
            if !s.name.is_empty() {
                legend.push((s.name.clone(), color, s.style));
            }
        }
        let legend_x = if self.legend_outside {
            left + pw + 8.0
        } else {
            (left + pw - 44.0 - 6.6 * longest as f64).max(left + 8.0)
        };
        for (k, (name, color, style)) in legend.iter().enumerate() {
            let y = top + 16.0 + 18.0 * k as f64;
            let x = legend_x;
            if matches!(style, Style::Markers) {
                c.push(Shape::Circle {
                    cx: x + 12.0,
                    cy: y - 4.0,
                    r: 3.5,
                    fill: Some(*color),
                    stroke: None,
                });
            } else {
                c.push(Shape::Polyline {
                    points: vec![(x, y - 4.0), (x + 24.0, y - 4.0)],
                    color: *color,
                    width: 2.0,
                    dashed: *style == Style::Dashed,
                });
            }
            c.text(x + 30.0, y, name.clone(), 12.0, Anchor::Start);
        }
        c.text(
            left + 0.5 * pw,
            h - 12.0,
            self.x_label.clone(),
            13.0,
            Anchor::Middle,
        );
        c.push(Shape::Text {
            x: 18.0,
            y: top + 0.5 * ph,
            text: self.y_label.clone(),
            size: 13.0,
            anchor: Anchor::Middle,
            vertical: true,
        });
        if let Some(t) = &self.title {
            c.text(0.5 * w, 22.0, t.clone(), 15.0, Anchor::Middle);
        }
        Ok(c)
    }

    /// Writes the plot as SVG.
    ///
    /// # Errors
    /// See [`Self::to_canvas`]; [`OutputError::Io`] on writing.
    pub fn render_svg(&self, path: impl AsRef<Path>) -> Result<(), OutputError> {
        self.to_canvas()?.write_svg(path)
    }

    /// Writes the plot as PNG (text in an 8 x 8 bitmap font).
    ///
    /// # Errors
    /// See [`Self::to_canvas`]; [`OutputError::Io`] / [`OutputError::Encode`] on writing.
    #[cfg(feature = "png")]
    pub fn render_png(&self, path: impl AsRef<Path>) -> Result<(), OutputError> {
        self.to_canvas()?.write_png(path)
    }
}

/// Tick positions of an axis over `[lo, hi]` (for tests and custom pictures).
#[must_use]
pub fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    Axis { lo, hi, log }.ticks()
}
