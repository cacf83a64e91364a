//! A display list in pixel coordinates (origin top left, y down), rendered as SVG text or,
//! with the `png` feature, rasterised by tiny-skia into a PNG. Snapshots, heat maps and
//! plots build a [`Canvas`], so both formats show the same picture. SVG text uses the
//! viewer's sans-serif font; PNG text is drawn in a public-domain 8 x 8 bitmap font.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::colormap::Rgb;
use crate::io::OutputError;

/// Horizontal anchor of a text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Text starts at the point.
    Start,
    /// Text is centred on the point.
    Middle,
    /// Text ends at the point.
    End,
}

/// One drawing primitive (pixel units).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A disk, filled and/or outlined.
    Circle {
        /// Centre x.
        cx: f64,
        /// Centre y.
        cy: f64,
        /// Radius.
        r: f64,
        /// Fill colour.
        fill: Option<Rgb>,
        /// Outline colour and width.
        stroke: Option<(Rgb, f64)>,
    },
    /// A straight segment.
    Line {
        /// Start x.
        x0: f64,
        /// Start y.
        y0: f64,
        /// End x.
        x1: f64,
        /// End y.
        y1: f64,
        /// Colour.
        color: Rgb,
        /// Width.
        width: f64,
    },
    /// A filled axis-aligned rectangle.
    Rect {
        /// Left.
        x: f64,
        /// Top.
        y: f64,
        /// Width.
        w: f64,
        /// Height.
        h: f64,
        /// Fill colour.
        fill: Rgb,
    },
    /// An open polyline.
    Polyline {
        /// Vertices.
        points: Vec<(f64, f64)>,
        /// Colour.
        color: Rgb,
        /// Width.
        width: f64,
        /// Dashed (SVG) line.
        dashed: bool,
    },
    /// A text label.
    Text {
        /// Anchor x.
        x: f64,
        /// Baseline y.
        y: f64,
        /// The text.
        text: String,
        /// Font size (pixels).
        size: f64,
        /// Horizontal anchor.
        anchor: Anchor,
        /// Rotated by -90 degrees (vertical axis labels).
        vertical: bool,
    },
}

impl Shape {
    /// The shape moved by `(dx, dy)` pixels.
    #[must_use]
    pub fn translated(mut self, dx: f64, dy: f64) -> Self {
        match &mut self {
            Self::Circle { cx, cy, .. } => (*cx, *cy) = (*cx + dx, *cy + dy),
            Self::Line { x0, y0, x1, y1, .. } => {
                (*x0, *y0, *x1, *y1) = (*x0 + dx, *y0 + dy, *x1 + dx, *y1 + dy);
            }
            Self::Rect { x, y, .. } | Self::Text { x, y, .. } => (*x, *y) = (*x + dx, *y + dy),
            Self::Polyline { points, .. } => {
                for (x, y) in points {
                    (*x, *y) = (*x + dx, *y + dy);
                }
            }
        }
        self
    }
}

/// A picture of `width` x `height` pixels on a white background.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Shapes, drawn in order.
    pub shapes: Vec<Shape>,
}

impl Canvas {
    /// An empty canvas.
    ///
    /// # Errors
    /// [`OutputError::Invalid`] for a zero size or one above 16384 pixels.
    pub fn new(width: u32, height: u32) -> Result<Self, OutputError> {
        if width == 0 || height == 0 || width > 16384 || height > 16384 {
            return Err(OutputError::invalid(
                "picture size",
                format!("{width} x {height} pixels; expected 1..=16384 each"),
            ));
        }
        Ok(Self {
            width,
            height,
            shapes: Vec::new(),
        })
    }

    /// Adds a shape.
    pub fn push(&mut self, s: Shape) {
        self.shapes.push(s);
    }

    /// Draws every shape of `other` onto this canvas with its origin at `(dx, dy)` pixels
    /// (panels of a figure; `other`'s background is not drawn).
    pub fn draw_at(&mut self, other: Canvas, dx: f64, dy: f64) {
        self.shapes
            .extend(other.shapes.into_iter().map(|s| s.translated(dx, dy)));
    }

    /// Adds a text label.
    pub fn text(&mut self, x: f64, y: f64, text: impl Into<String>, size: f64, anchor: Anchor) {
        self.push(Shape::Text {
            x,
            y,
            text: text.into(),
            size,
            anchor,
            vertical: false,
        });
    }

    /// Adds a line.
    pub fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), color: Rgb, width: f64) {
        self.push(Shape::Line {
            x0,
            y0,
            x1,
            y1,
            color,
            width,
        });
    }

    /// The SVG document.
    #[must_use]
    pub fn to_svg(&self) -> String {
        let mut s = String::with_capacity(64 * self.shapes.len() + 256);
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        for shape in &self.shapes {
            match shape {
                Shape::Circle {
                    cx,
                    cy,
                    r,
                    fill,
                    stroke,
                } => {
                    let fill = fill.map_or("none".to_string(), Rgb::hex);
                    let _ = write!(
                        s,
                        r#"<circle cx="{cx:.2}" cy="{cy:.2}" r="{r:.2}" fill="{fill}""#
                    );
                    if let Some((c, w)) = stroke {
                        let _ = write!(s, r#" stroke="{}" stroke-width="{w:.2}""#, c.hex());
                    }
                    s.push_str("/>\n");
                }
                Shape::Line {
                    x0,
                    y0,
                    x1,
                    y1,
                    color,
                    width,
                } => {
                    let _ = writeln!(
                        s,
                        r#"<line x1="{x0:.2}" y1="{y0:.2}" x2="{x1:.2}" y2="{y1:.2}" stroke="{}" stroke-width="{width:.2}" stroke-linecap="round"/>"#,
                        color.hex()
                    );
                }
                Shape::Rect { x, y, w, h, fill } => {
                    let _ = writeln!(
                        s,
                        r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{}" shape-rendering="crispEdges"/>"#,
                        fill.hex()
                    );
                }
                Shape::Polyline {
                    points,
                    color,
                    width,
                    dashed,
                } => {
                    s.push_str("<polyline points=\"");
                    for (x, y) in points {
                        let _ = write!(s, "{x:.2},{y:.2} ");
                    }
                    let _ = write!(
                        s,
                        r#"" fill="none" stroke="{}" stroke-width="{width:.2}""#,
                        color.hex()
                    );
                    if *dashed {
                        s.push_str(r#" stroke-dasharray="6,4""#);
                    }
                    s.push_str("/>\n");
                }
                Shape::Text {
                    x,
                    y,
                    text,
                    size,
                    anchor,
                    vertical,
                } => {
                    let a = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    let rot = if *vertical {
                        format!(r#" transform="rotate(-90 {x:.2} {y:.2})""#)
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        s,
                        r#"<text x="{x:.2}" y="{y:.2}" font-size="{size:.1}" text-anchor="{a}"{rot}>{}</text>"#,
                        escape(text)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// Writes the SVG document to `path` (parent folders created).
    ///
    /// # Errors
    /// [`OutputError::Io`] when the file cannot be written.
    pub fn write_svg(&self, path: impl AsRef<Path>) -> Result<(), OutputError> {
        let path = path.as_ref();
        let mut f = crate::io::create_file(path)?;
        f.write_all(self.to_svg().as_bytes())
            .map_err(|e| OutputError::io(path, e))
    }

    /// Rasterises the canvas (anti-aliased shapes, bitmap-font text) and encodes it as PNG
    /// bytes.
    ///
    /// # Errors
    /// [`OutputError::Encode`] if the PNG encoder fails.
    #[cfg(feature = "png")]
    pub fn to_png(&self) -> Result<Vec<u8>, OutputError> {
        png::render(self).map_err(|reason| OutputError::Encode {
            path: std::path::PathBuf::from("<memory>"),
            reason,
        })
    }

    /// Rasterises the canvas and writes it as a PNG file (parent folders created).
    ///
    /// # Errors
    /// [`OutputError::Io`] or [`OutputError::Encode`].
    #[cfg(feature = "png")]
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), OutputError> {
        let path = path.as_ref();
        let bytes = png::render(self).map_err(|reason| OutputError::Encode {
            path: path.to_path_buf(),
            reason,
        })?;
        let mut f = crate::io::create_file(path)?;
        f.write_all(&bytes).map_err(|e| OutputError::io(path, e))
    }
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(feature = "png")]
mod png {
    use super::{Canvas, Shape};
    use crate::io::picture::colormap::Rgb;
    use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

    fn paint(c: Rgb) -> Paint<'static> {
        let mut p = Paint::default();
        p.set_color_rgba8(c.0, c.1, c.2, 255);
        p.anti_alias = true;
        p
    }

    pub(super) fn render(canvas: &Canvas) -> Result<Vec<u8>, String> {
        let mut pm = Pixmap::new(canvas.width, canvas.height)
            .ok_or_else(|| "cannot allocate the pixmap".to_string())?;
        pm.fill(tiny_skia::Color::WHITE);
        let id = Transform::identity();
        for shape in &canvas.shapes {
            match shape {
                Shape::Circle {
                    cx,
                    cy,
                    r,
                    fill,
                    stroke,
                } => {
                    let Some(path) =
                        PathBuilder::from_circle(*cx as f32, *cy as f32, (*r as f32).max(0.3))
                    else {
                        continue;
                    };
                    if let Some(c) = fill {
                        pm.fill_path(&path, &paint(*c), FillRule::Winding, id, None);
                    }
                    if let Some((c, w)) = stroke {
                        let st = Stroke {
                            width: *w as f32,
                            ..Stroke::default()
                        };
                        pm.stroke_path(&path, &paint(*c), &st, id, None);
                    }
                }
                Shape::Line {
                    x0,
                    y0,
                    x1,
                    y1,
                    color,
                    width,
                } => {
                    let mut b = PathBuilder::new();
                    b.move_to(*x0 as f32, *y0 as f32);
                    b.line_to(*x1 as f32, *y1 as f32);
                    if let Some(path) = b.finish() {
                        let st = Stroke {
                            width: *width as f32,
                            line_cap: tiny_skia::LineCap::Round,
                            ..Stroke::default()
                        };
                        pm.stroke_path(&path, &paint(*color), &st, id, None);
                    }
                }
                Shape::Rect { x, y, w, h, fill } => {
                    if let Some(r) = Rect::from_xywh(*x as f32, *y as f32, *w as f32, *h as f32) {
                        let mut p = paint(*fill);
                        p.anti_alias = false;
                        pm.fill_rect(r, &p, id, None);
                    }
                }
                Shape::Polyline {
                    points,
                    color,
                    width,
                    dashed,
                } => {
                    let mut b = PathBuilder::new();
                    for (k, (x, y)) in points.iter().enumerate() {
                        if k == 0 {
                            b.move_to(*x as f32, *y as f32);
                        } else {
                            b.line_to(*x as f32, *y as f32);
                        }
                    }
                    if let Some(path) = b.finish() {
                        let st = Stroke {
                            width: *width as f32,
                            dash: if *dashed {
                                tiny_skia::StrokeDash::new(vec![6.0, 4.0], 0.0)
                            } else {
                                None
                            },
                            ..Stroke::default()
                        };
                        pm.stroke_path(&path, &paint(*color), &st, id, None);
                    }
                }
                Shape::Text {
                    x,
                    y,
                    text,
                    size,
                    anchor,
                    vertical,
                } => draw_text(&mut pm, *x, *y, text, *size, *anchor, *vertical),
            }
        }
        encode_rgb(&pm)
    }

    /// Encodes the (opaque) pixmap as 8-bit RGB with the `png` crate's fast deflate: the
    /// canvas is painted on white, so every pixel has alpha 255 and dropping the channel
    /// loses nothing (and premultiplied equals straight colour).
    fn encode_rgb(pm: &Pixmap) -> Result<Vec<u8>, String> {
        let rgb: Vec<u8> = pm
            .data()
            .chunks_exact(4)
            .flat_map(|px| [px[0], px[1], px[2]])
            .collect();
        let mut out = Vec::with_capacity(rgb.len() / 8);
        let mut enc = ::png::Encoder::new(&mut out, pm.width(), pm.height());
        enc.set_color(::png::ColorType::Rgb);
        enc.set_depth(::png::BitDepth::Eight);
        enc.set_compression(::png::Compression::Fast);
        let mut w = enc.write_header().map_err(|e| e.to_string())?;
        w.write_image_data(&rgb).map_err(|e| e.to_string())?;
        w.finish().map_err(|e| e.to_string())?;
        Ok(out)
    }

    /// Draws `text` in the 8 x 8 bitmap font (public domain, `font8x8`), each font pixel
    /// an `s` x `s` square with `s = floor(size / 8 + 1/4)` (at least 1): 8-pixel glyphs for
    /// labels up to 13 px, 16-pixel ones for titles. Non-ASCII characters show as `?`.
    fn draw_text(
        pm: &mut Pixmap,
        x: f64,
        y: f64,
        text: &str,
        size: f64,
        anchor: super::Anchor,
        vertical: bool,
    ) {
        let s = (size / 8.0 + 0.25).floor().max(1.0);
        let n = text.chars().count() as f64;
        let width = 8.0 * s * n;
        let start = match anchor {
            super::Anchor::Start => 0.0,
            super::Anchor::Middle => -0.5 * width,
            super::Anchor::End => -width,
        };
        let mut p = paint(Rgb::BLACK);
        p.anti_alias = false;
        let id = Transform::identity();
        for (k, ch) in text.chars().enumerate() {
            let code = if ch.is_ascii() {
                ch as usize
            } else {
                '?' as usize
            };
            let glyph = font8x8::legacy::BASIC_LEGACY[code];
            for (r, row) in glyph.iter().enumerate() {
                for c in 0..8 {
                    if row & (1 << c) == 0 {
                        continue;
                    }
                    // Offsets from the anchor along the text (dx) and down (dy); the
                    // baseline sits under glyph row 6.
                    let dx = start + (8 * k + c) as f64 * s;
                    let dy = (r as f64 - 7.0) * s;
                    let (px, py) = if vertical {
                        (x + dy, y - dx - s)
                    } else {
                        (x + dx, y + dy)
                    };
                    if let Some(rect) = Rect::from_xywh(px as f32, py as f32, s as f32, s as f32) {
                        pm.fill_rect(rect, &p, id, None);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn translated_moves_every_kind_of_shape_and_draw_at_keeps_order() {
        let c = Rgb::BLACK;
        let text = |x, y| Shape::Text {
            x,
            y,
            text: "a".into(),
            size: 8.0,
            anchor: Anchor::Start,
            vertical: false,
        };
        let shapes = vec![
            Shape::Circle {
                cx: 1.0,
                cy: 2.0,
                r: 3.0,
                fill: None,
                stroke: None,
            },
            Shape::Line {
                x0: 0.0,
                y0: 1.0,
                x1: 2.0,
                y1: 3.0,
                color: c,
                width: 1.0,
            },
            Shape::Rect {
                x: 1.0,
                y: 1.0,
                w: 2.0,
                h: 2.0,
                fill: c,
            },
            Shape::Polyline {
                points: vec![(0.0, 0.0), (1.0, 2.0)],
                color: c,
                width: 1.0,
                dashed: false,
            },
            text(5.0, 6.0),
        ];
        let want = vec![
            Shape::Circle {
                cx: 11.0,
                cy: 1.0,
                r: 3.0,
                fill: None,
                stroke: None,
            },
            Shape::Line {
                x0: 10.0,
                y0: 0.0,
                x1: 12.0,
                y1: 2.0,
                color: c,
                width: 1.0,
            },
            Shape::Rect {
                x: 11.0,
                y: 0.0,
                w: 2.0,
                h: 2.0,
                fill: c,
            },
            Shape::Polyline {
                points: vec![(10.0, -1.0), (11.0, 1.0)],
                color: c,
                width: 1.0,
                dashed: false,
            },
            text(15.0, 5.0),
        ];
        let moved: Vec<Shape> = shapes
            .iter()
            .cloned()
            .map(|s| s.translated(10.0, -1.0))
            .collect();
        assert_eq!(moved, want);
        let mut panel = Canvas::new(10, 10).unwrap();
        for s in shapes {
            panel.push(s);
        }
        let mut page = Canvas::new(20, 10).unwrap();
        page.draw_at(panel, 10.0, -1.0);
        assert_eq!(page.shapes, want);
    }
}
