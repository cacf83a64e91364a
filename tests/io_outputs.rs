//! Output files parse back: CSV columns and exact values, PNG signature and pixel size,
//! SVG element counts.

use glam::DVec2;
use grist::analysis::Grid;
use grist::analysis::{ChainParams, ForceChains, Pressures};
use grist::frame::{Frame, FrameContact, Partner};
use grist::io::csv::{read_csv, CsvWriter};
use grist::io::picture::Snapshot;
use grist::io::picture::{ticks, ColorScale, Heatmap, LinePlot, Rgb, Series, Shape, Style};
use grist::io::vtk::{self, VtkSeries};
use grist::io::OutputError;
use grist::{Flags, D2};
use std::path::PathBuf;

fn out_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("io_outputs")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A column of 4 free grains on 2 driven ones, contact forces 2000.
fn scene() -> Frame<D2> {
    let n = 6;
    let mut flags = vec![Flags::default(); n];
    flags[0] = Flags(Flags::DRIVEN);
    flags[1] = Flags(Flags::DRIVEN);
    let contacts = (0..n - 1)
        .map(|k| FrameContact {
            a: k + 1,
            b: Partner::Particle(k),
            normal: DVec2::Y,
            overlap: 0.0,
            normal_force: 2000.0,
            tangential_force: DVec2::ZERO,
        })
        .collect();
    Frame {
        positions: (0..n).map(|k| DVec2::new(0.0, k as f64)).collect(),
        velocities: vec![DVec2::X; n],
        spins: vec![0.0; n],
        radii: vec![0.5; n],
        masses: vec![1.0; n],
        flags,
        contacts,
        ..Frame::default()
    }
}

#[cfg(feature = "png")]
/// Width and height from a PNG's IHDR chunk (bytes 16..24), after checking the signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

#[test]
fn csv_round_trips_exact_values() {
    let dir = out_dir("csv");
    let path = dir.join("series.csv");
    let rows = [
        [0.0, 1.0 / 3.0, -2.5e-300],
        [1e-5, 6.02e23, f64::MAX],
        [-0.0, 123456.789, 1e15],
    ];
    let mut w = CsvWriter::create(&path, &["time", "power", "tiny"]).unwrap();
    for r in &rows {
        w.row(r).unwrap();
    }
    assert_eq!(w.rows(), 3);
    // A row of the wrong length is refused and names the counts.
    match w.row(&[1.0]) {
        Err(OutputError::Invalid { what, reason }) => {
            assert_eq!(what, "csv row");
            assert!(reason.contains("1 values for 3 columns"), "{reason}");
        }
        other => panic!("expected an error, got {other:?}"),
    }
    w.finish().unwrap();
    let t = read_csv(&path).unwrap();
    assert_eq!(t.header, vec!["time", "power", "tiny"]);
    assert_eq!(t.rows.len(), 3);
    for (a, b) in t.rows.iter().zip(&rows) {
        assert_eq!(a.as_slice(), b.as_slice());
    }
    assert_eq!(t.column("power").unwrap()[1], 6.02e23);
    assert!(t.column("nope").is_none());
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().next().unwrap(), "time,power,tiny");
}

#[test]
fn csv_rejects_bad_headers() {
    let dir = out_dir("csv_bad");
    assert!(CsvWriter::create(dir.join("a.csv"), &[]).is_err());
    assert!(CsvWriter::create(dir.join("b.csv"), &["a,b"]).is_err());
    // A missing folder that cannot be created (a file in the way) is an Io error.
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("file"), b"x").unwrap();
    assert!(matches!(
        CsvWriter::create(dir.join("file").join("c.csv"), &["a"]),
        Err(OutputError::Io { .. })
    ));
}

#[cfg(feature = "png")]
#[test]
fn snapshot_png_has_requested_size() {
    let f = scene();
    let p = Pressures::from_frame(&f);
    let chains = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    assert_eq!(chains.chain(0), &[2, 3, 4, 5]);
    let path = out_dir("png").join("snap.png");
    Snapshot::new(&f, &p.pressure, ColorScale::linear(0.0, 5000.0).unwrap())
        .chains(&chains)
        .size(320, 200)
        .render_png(&path)
        .unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(png_size(&bytes), (320, 200));
}

/// Decodes a PNG into (width, height, RGB bytes).
#[cfg(feature = "png")]
fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::Cursor::new(bytes.to_vec()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[cfg(feature = "png")]
fn pixel(img: &(u32, u32, Vec<u8>), x: f64, y: f64) -> Rgb {
    let (w, _, data) = img;
    let k = 3 * (y.round() as usize * *w as usize + x.round() as usize);
    Rgb(data[k], data[k + 1], data[k + 2])
}

#[cfg(feature = "png")]
#[test]
fn png_pixels_show_the_colour_scale_driven_grey_and_text() {
    let f = scene();
    let p = Pressures::from_frame(&f);
    let scale = ColorScale::linear(0.0, 5000.0).unwrap();
    let snap = Snapshot::new(&f, &p.pressure, scale)
        .size(300, 400)
        .color_bar(false);
    let canvas = snap.to_canvas().unwrap();
    let centres: Vec<(f64, f64)> = canvas
        .shapes
        .iter()
        .filter_map(|s| match s {
            Shape::Circle { cx, cy, .. } => Some((*cx, *cy)),
            _ => None,
        })
        .collect();
    let img = decode_png(&canvas.to_png().unwrap());
    assert_eq!((img.0, img.1), (300, 400));
    // Grains are drawn first (indices 2..6), then the driven ones (0, 1) in grey.
    assert_eq!(pixel(&img, centres[4].0, centres[4].1), Rgb::GREY);
    assert_eq!(pixel(&img, centres[5].0, centres[5].1), Rgb::GREY);
    // Top grain 5 (P = 2000) and grain 3 (P = 4000) in their scale colours.
    assert_eq!(pixel(&img, centres[3].0, centres[3].1), scale.color(2000.0));
    assert_eq!(pixel(&img, centres[1].0, centres[1].1), scale.color(4000.0));
    // Text: a title puts dark pixels into the top band, which is white without it.
    let dark = |img: &(u32, u32, Vec<u8>)| {
        (0..20)
            .flat_map(|y| (0..300).map(move |x| (x, y)))
            .filter(|&(x, y)| pixel(img, f64::from(x), f64::from(y)) == Rgb::BLACK)
            .count()
    };
    assert_eq!(dark(&img), 0);
    let titled = decode_png(
        &snap
            .clone()
            .title("t = 1.5 s")
            .to_canvas()
            .unwrap()
            .to_png()
            .unwrap(),
    );
    assert!(dark(&titled) > 20);
}

#[test]
fn snapshot_svg_draws_every_particle_and_segment() {
    let f = scene();
    let p = Pressures::from_frame(&f);
    let chains = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    let scale = ColorScale::linear(0.0, 5000.0).unwrap();
    let canvas = Snapshot::new(&f, &p.pressure, scale)
        .chains(&chains)
        .color_bar(false)
        .to_canvas()
        .unwrap();
    let svg = canvas.to_svg();
    assert_eq!(svg.matches("<circle").count(), 6);
    assert_eq!(svg.matches("<line").count(), 3);
    // Driven particles are grey; the top grain (P = 2000) gets the scale's colour.
    assert_eq!(svg.matches("fill=\"#969696\"").count(), 2);
    assert!(svg.contains(&format!("fill=\"{}\"", scale.color(2000.0).hex())));
    // Wrong number of values is an error, not a panic.
    let short = [1.0; 3];
    assert!(Snapshot::new(&f, &short, scale).to_canvas().is_err());
    assert!(Snapshot::new(&f, &p.pressure, scale)
        .size(0, 10)
        .to_canvas()
        .is_err());
}

#[test]
fn color_scale_is_fixed_and_clamped() {
    let s = ColorScale::linear(0.0, 100.0).unwrap();
    assert_eq!(s.color(-5.0), s.color(0.0));
    assert_eq!(s.color(500.0), s.color(100.0));
    assert_eq!(s.fraction(25.0), 0.25);
    assert_ne!(s.color(0.0), s.color(100.0));
    let l = ColorScale::log(1.0, 1000.0).unwrap();
    assert!((l.fraction(10.0) - 1.0 / 3.0).abs() < 1e-12);
    assert!((l.value_at(2.0 / 3.0) - 100.0).abs() < 1e-9);
    assert!(ColorScale::linear(1.0, 1.0).is_err());
    assert!(ColorScale::log(0.0, 1.0).is_err());
}

/// A parsed VTK legacy POLYDATA file: points, and named data arrays (scalars: one value per
/// entry; vectors: three).
struct Vtk {
    points: Vec<[f64; 3]>,
    cells: Vec<Vec<usize>>,
    arrays: Vec<(String, Vec<f64>)>,
}

fn parse_vtk(text: &str) -> Vtk {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("# vtk DataFile Version 3.0"));
    assert!(lines.next().unwrap().starts_with("grist"));
    assert_eq!(lines.next(), Some("ASCII"));
    assert_eq!(lines.next(), Some("DATASET POLYDATA"));
    let mut v = Vtk {
        points: Vec::new(),
        cells: Vec::new(),
        arrays: Vec::new(),
    };
    let mut count = 0usize;
    while let Some(l) = lines.next() {
        let w: Vec<&str> = l.split_whitespace().collect();
        match w[0] {
            "POINTS" => {
                let n: usize = w[1].parse().unwrap();
                assert_eq!(w[2], "double");
                for _ in 0..n {
                    let c: Vec<f64> = lines
                        .next()
                        .unwrap()
                        .split_whitespace()
                        .map(|x| x.parse().unwrap())
                        .collect();
                    v.points.push([c[0], c[1], c[2]]);
                }
            }
            "VERTICES" | "LINES" => {
                let n: usize = w[1].parse().unwrap();
                let size: usize = w[2].parse().unwrap();
                let mut total = 0;
                for _ in 0..n {
                    let c: Vec<usize> = lines
                        .next()
                        .unwrap()
                        .split_whitespace()
                        .map(|x| x.parse().unwrap())
                        .collect();
                    assert_eq!(c[0] + 1, c.len());
                    total += c.len();
                    v.cells.push(c[1..].to_vec());
                }
                assert_eq!(total, size);
            }
            "POINT_DATA" | "CELL_DATA" => count = w[1].parse().unwrap(),
            "SCALARS" => {
                assert_eq!(lines.next(), Some("LOOKUP_TABLE default"));
                let vals = (0..count)
                    .map(|_| lines.next().unwrap().trim().parse().unwrap())
                    .collect();
                v.arrays.push((w[1].to_string(), vals));
            }
            "VECTORS" => {
                let mut vals = Vec::new();
                for _ in 0..count {
                    vals.extend(
                        lines
                            .next()
                            .unwrap()
                            .split_whitespace()
                            .map(|x| x.parse::<f64>().unwrap()),
                    );
                }
                v.arrays.push((w[1].to_string(), vals));
            }
            other => panic!("unexpected VTK keyword {other}"),
        }
    }
    v
}

fn array<'a>(v: &'a Vtk, name: &str) -> &'a [f64] {
    &v.arrays.iter().find(|(n, _)| n == name).unwrap().1
}

#[test]
fn vtk_particles_and_contacts_parse_back() {
    let f = scene();
    let p = Pressures::from_frame(&f);
    let chains = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    let v = parse_vtk(&vtk::particles_to_string(&f, Some(&p), Some(&chains)).unwrap());
    assert_eq!(v.points.len(), 6);
    assert_eq!(v.points[3], [0.0, 3.0, 0.0]);
    assert_eq!(v.cells.len(), 6);
    assert_eq!(array(&v, "radius"), &[0.5; 6]);
    assert_eq!(array(&v, "pressure"), p.pressure.as_slice());
    assert_eq!(array(&v, "chain_id"), &[-1.0, -1.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(array(&v, "driven"), &[1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(array(&v, "velocity").len(), 18);
    assert_eq!(&array(&v, "velocity")[..3], &[1.0, 0.0, 0.0]);
    let c = parse_vtk(&vtk::contacts_to_string(&f).unwrap());
    assert_eq!(c.points.len(), 6);
    assert_eq!(c.cells.len(), 5);
    assert_eq!(c.cells[0], vec![1, 0]);
    assert_eq!(array(&c, "normal_force"), &[2000.0; 5]);
    assert_eq!(array(&c, "tangential_force").len(), 15);
    // Inconsistent pressures are an error.
    let short = Pressures::default();
    assert!(vtk::particles_to_string(&f, Some(&short), None).is_err());
}

#[test]
fn vtk_series_writes_at_the_interval_with_an_index() {
    let dir = out_dir("vtk");
    let mut series = VtkSeries::new(&dir, "run", 0.1)
        .unwrap()
        .with_contacts(true);
    let mut f = scene();
    let mut written = 0;
    // Frames every 0.03 from 0 to 0.45: files at 0, 0.12 (first >= 0.1), 0.24, 0.36.
    for k in 0..16 {
        f.time = 0.03 * k as f64;
        if series.maybe_write(&f, None, None).unwrap().is_some() {
            written += 1;
        }
    }
    assert_eq!(written, 4);
    let times: Vec<f64> = series.written().iter().map(|(_, t)| *t).collect();
    let expect = [0.0, 0.12, 0.24, 0.36];
    for (a, b) in times.iter().zip(expect) {
        assert!((a - b).abs() < 1e-12);
    }
    let index = std::fs::read_to_string(series.finish().unwrap()).unwrap();
    assert_eq!(index.matches("\"name\"").count(), 4);
    assert!(index.contains("run_00003.vtk"));
    let text = std::fs::read_to_string(dir.join("run_00002.vtk")).unwrap();
    assert_eq!(parse_vtk(&text).points.len(), 6);
    assert!(dir.join("run_contacts_00003.vtk").exists());
    assert!(VtkSeries::new(&dir, "", 0.1).is_err());
    assert!(VtkSeries::new(&dir, "a", -1.0).is_err());
}

#[test]
fn heatmap_draws_one_rect_per_cell_and_checks_its_data() {
    let g = Grid::new([0.0, 0.0], [3.0, 2.0], 3, 2).unwrap();
    let vals = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let scale = ColorScale::linear(0.0, 5.0).unwrap();
    // The first six shapes are the cells, in flat order (row 0 at the bottom), filled
    // with the scale's colour of their value.
    let canvas = Heatmap::new(&vals, g, scale).to_canvas().unwrap();
    let cells: Vec<(f64, f64, Rgb)> = canvas.shapes[..6]
        .iter()
        .map(|s| match s {
            Shape::Rect { x, y, fill, .. } => (*x, *y, *fill),
            other => panic!("expected a cell, got {other:?}"),
        })
        .collect();
    for (k, c) in cells.iter().enumerate() {
        assert_eq!(c.2, scale.color(vals[k]));
    }
    assert!(cells[1].0 > cells[0].0 && cells[1].1 == cells[0].1);
    assert!(cells[3].1 < cells[0].1 && cells[3].0 == cells[0].0); // row 1 is above row 0
    let sk = Heatmap::new(&vals, g, scale)
        .skip_zero(true)
        .to_canvas()
        .unwrap();
    let all = Heatmap::new(&vals, g, scale).to_canvas().unwrap();
    assert_eq!(all.shapes.len() - sk.shapes.len(), 1);
    assert!(Heatmap::new(&vals[..5], g, scale).to_canvas().is_err());
    #[cfg(feature = "png")]
    {
        let path = out_dir("heat").join("h.png");
        Heatmap::new(&vals, g, scale)
            .size(300, 240)
            .render_png(&path)
            .unwrap();
        assert_eq!(png_size(&std::fs::read(&path).unwrap()), (300, 240));
    }
}

#[test]
fn plot_ticks_and_svg() {
    // Linear ticks in 1-2-5 steps, log ticks at decades (and 2, 5 within < 3 decades).
    assert_eq!(
        ticks(0.0, 1.0, false),
        vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]
    );
    assert_eq!(
        ticks(1e-6, 1e-1, true),
        vec![1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1]
    );
    assert_eq!(
        ticks(1.0, 100.0, true),
        vec![1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]
    );
    let plot = LinePlot::new()
        .title("t")
        .x_label("dt (s)")
        .y_label("error")
        .log_x(true)
        .log_y(true)
        .series(Series::line(
            "a",
            vec![1e-6, 1e-5, 1e-4],
            vec![1e-9, 1e-7, 1e-5],
        ))
        .series(
            Series::scatter("b", vec![1e-6, 1e-5, -1.0], vec![1e-8, 1e-6, 1.0])
                .with_errors(vec![1e-9, 1e-7, 0.0]),
        )
        .series(Series::line("", vec![1e-6, 1e-4], vec![1e-8, 1e-4]).style(Style::Dashed));
    let svg = plot.to_canvas().unwrap().to_svg();
    // Frame, the two lines, the legend sample of "a" ("b" has a marker in the legend).
    assert_eq!(svg.matches("<polyline").count(), 4);
    // Two markers of "b" (the point at x = -1 cannot sit on a log axis) + 1 legend marker.
    assert_eq!(svg.matches("<circle").count(), 3);
    assert!(svg.contains(">dt (s)</text>") && svg.contains(">1e-6</text>"));
    // Tick labels are printed without binary noise (0.6, not 0.6000000000000001; 2, not
    // 1.9999999999999998).
    let lin = LinePlot::new()
        .x_range(0.0, 1.0)
        .y_range(1.0, 8.0)
        .to_canvas()
        .unwrap()
        .to_svg();
    assert!(
        lin.contains(">0.6</text>") && !lin.contains("0.6000"),
        "{lin}"
    );
    assert!(lin.contains(">2</text>") && !lin.contains("1.9999"));
    let bad = LinePlot::new().series(Series::line("x", vec![1.0], vec![]));
    assert!(bad.to_canvas().is_err());
    assert!(LinePlot::new()
        .log_y(true)
        .y_range(0.0, 1.0)
        .to_canvas()
        .is_err());
    #[cfg(feature = "png")]
    {
        let path = out_dir("plot").join("p.png");
        plot.size(500, 300).render_png(&path).unwrap();
        assert_eq!(png_size(&std::fs::read(&path).unwrap()), (500, 300));
    }
}

#[test]
fn vtk_round_trip_gives_the_same_observables() {
    let mut f = scene();
    f.time = 0.125;
    f.masses[3] = 2.5;
    f.ids = (0..6).map(|k| grist::ParticleId(100 + k)).collect();
    let p = Pressures::from_frame(&f);
    let chains = ForceChains::find(&f, &p, &ChainParams::default()).unwrap();
    let dir = out_dir("vtk_round_trip");
    vtk::write_particles(dir.join("p.vtk"), &f, Some(&p), Some(&chains)).unwrap();
    vtk::write_contacts(dir.join("c.vtk"), &f).unwrap();
    let g: Frame<D2> = vtk::read_frame(dir.join("p.vtk"), Some(&dir.join("c.vtk"))).unwrap();
    assert_eq!(g.time, 0.125);
    assert_eq!(g.positions, f.positions);
    assert_eq!(g.velocities, f.velocities);
    assert_eq!(g.radii, f.radii);
    assert_eq!(g.masses, f.masses);
    assert_eq!(g.flags, f.flags);
    assert_eq!(g.ids, f.ids);
    assert_eq!(g.contacts.len(), f.contacts.len());
    for (a, b) in g.contacts.iter().zip(&f.contacts) {
        assert_eq!((a.a, a.b, a.normal_force), (b.a, b.b, b.normal_force));
        assert!((a.normal - b.normal).length() < 1e-15);
    }
    let q = Pressures::from_frame(&g);
    assert_eq!(q, p);
    assert_eq!(
        ForceChains::find(&g, &q, &ChainParams::default()).unwrap(),
        chains
    );
    // Without the contact file: particles only. A file that is not VTK is an error.
    let h: Frame<D2> = vtk::read_frame(dir.join("p.vtk"), None).unwrap();
    assert!(h.contacts.is_empty());
    std::fs::write(dir.join("bad.vtk"), "hello\n").unwrap();
    assert!(matches!(
        vtk::read_frame::<D2>(dir.join("bad.vtk"), None),
        Err(OutputError::Parse { .. })
    ));
    // A corrupt data count is a parse error (it once sized an allocation).
    std::fs::write(
        dir.join("huge.vtk"),
        "# vtk DataFile Version 3.0\nt = 0\nASCII\nDATASET POLYDATA\nPOINTS 0 double\n\
         POINT_DATA 4000000000000000000\nSCALARS radius double 1\nLOOKUP_TABLE default\n1.0\n",
    )
    .unwrap();
    assert!(matches!(
        vtk::read_frame::<D2>(dir.join("huge.vtk"), None),
        Err(OutputError::Parse { .. })
    ));
    // Negative or fractional ids and cell indices are errors, not silent casts.
    let contacts = std::fs::read_to_string(dir.join("c.vtk")).unwrap();
    // The first cell after the `LINES` header gets a negative point index.
    let lines_at = contacts
        .find("\nLINES ")
        .expect("the contact file has line cells");
    let cell_at = lines_at + 1 + contacts[lines_at + 1..].find('\n').unwrap() + 1;
    let cell_end = cell_at + contacts[cell_at..].find('\n').unwrap();
    let mut bad_cell = contacts.clone();
    bad_cell.replace_range(cell_at..cell_end, "2 -1 1");
    assert_ne!(bad_cell, contacts);
    std::fs::write(dir.join("bad_cell.vtk"), bad_cell).unwrap();
    match vtk::read_frame::<D2>(dir.join("p.vtk"), Some(&dir.join("bad_cell.vtk"))) {
        Err(OutputError::Parse { reason, .. }) => assert!(reason.contains("cell"), "{reason}"),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn fragment_report_parses_back() {
    use grist::analysis::{Bins, FragmentDistribution, SizeMeasure};
    use grist::io::report::{write_fragments, ReportOptions};
    // Two linear mass bins [0, 2), [2, 4). Sample at t = 0: free masses 1, 1, 3 (total 5):
    // fractions [2/5, 3/5]; the driven mass 7 is ignored. Sample at t = 1: masses 1, 3, 3
    // and 5 (over the last edge; total 12): fractions [1/12, 6/12], over 5/12.
    let frame = |time: f64, masses: Vec<f64>| {
        let n = masses.len();
        let mut flags = vec![Flags::default(); n];
        flags[n - 1] = Flags(Flags::DRIVEN);
        Frame::<D2> {
            time,
            positions: vec![DVec2::ZERO; n],
            radii: vec![0.1; n],
            masses,
            flags,
            ..Frame::default()
        }
    };
    let mut d = FragmentDistribution::new(Bins::linear(0.0, 4.0, 2).unwrap(), SizeMeasure::Mass);
    d.sample(&frame(0.0, vec![1.0, 1.0, 3.0, 7.0]));
    d.sample(&frame(1.0, vec![1.0, 3.0, 3.0, 5.0, 7.0]));
    let dir = out_dir("fragments");
    let written = write_fragments(&dir, &d, &ReportOptions::default()).unwrap();
    let t = read_csv(dir.join("fragments.csv")).unwrap();
    assert_eq!(t.column("lo").unwrap(), vec![0.0, 2.0]);
    assert_eq!(t.column("hi").unwrap(), vec![2.0, 4.0]);
    assert_eq!(t.column("centre").unwrap(), vec![1.0, 3.0]);
    let (a0, a1, b0, b1) = (2.0 / 5.0, 3.0 / 5.0, 1.0 / 12.0, 6.0 / 12.0);
    assert_eq!(
        t.column("mean_fraction").unwrap(),
        vec![(a0 + b0) / 2.0, (a1 + b1) / 2.0]
    );
    assert_eq!(t.column("min_fraction").unwrap(), vec![b0, b1]);
    assert_eq!(t.column("max_fraction").unwrap(), vec![a0, a1]);
    assert_eq!(t.column("first_fraction").unwrap(), vec![a0, a1]);
    assert_eq!(t.column("last_fraction").unwrap(), vec![b0, b1]);
    assert_eq!(t.column("last_count").unwrap(), vec![1.0, 2.0]);
    let s = read_csv(dir.join("fragments_series.csv")).unwrap();
    assert_eq!(s.column("time").unwrap(), vec![0.0, 1.0]);
    assert_eq!(s.column("under").unwrap(), vec![0.0, 0.0]);
    assert_eq!(s.column("over").unwrap(), vec![0.0, 5.0 / 12.0]);
    assert_eq!(s.column("f0").unwrap(), vec![a0, b0]);
    assert_eq!(s.column("f1").unwrap(), vec![a1, b1]);
    let svg = std::fs::read_to_string(dir.join("fragments.svg")).unwrap();
    // Four sample markers plus the legend's.
    assert_eq!(svg.matches("<circle").count(), 5, "{svg}");
    assert!(written.contains(&dir.join("fragments.svg")));
    #[cfg(feature = "png")]
    assert_eq!(
        png_size(&std::fs::read(dir.join("fragments.png")).unwrap()),
        (640, 480)
    );
    // Without samples: both tables (header only, NaN statistics), no plot.
    let empty = FragmentDistribution::new(Bins::linear(0.0, 4.0, 2).unwrap(), SizeMeasure::Mass);
    let dir = out_dir("fragments_empty");
    assert_eq!(
        write_fragments(&dir, &empty, &ReportOptions::default())
            .unwrap()
            .len(),
        2
    );
    assert!(!dir.join("fragments.svg").exists());
}
