//! Step 4 of `docs/guide.md`: output to ParaView. The hopper of step 1 discharging, written
//! as numbered VTK files (particles and contacts) with a `.vtk.series` index that carries
//! the simulated time; every file is read back with grist's own reader and compared with
//! the frame it was written from.
//!
//! ```text
//! cargo run --release --example guide_4_paraview -- [--out target/guide_4_paraview]
//! ```

#[path = "cli.rs"]
mod cli;
#[path = "hopper.rs"]
mod hopper;

use grist::io::vtk::{read_frame, VtkSeries};
use grist::prelude::*;
use grist::Frame;
use serde_json::json;

const HELP: &str = "guide_4_paraview: step 4 of docs/guide.md, the hopper as VTK files for ParaView

Options:
  --out DIR    output folder (default target/guide_4_paraview)
  --help       this text

stderr: progress. stdout: one JSON line with the files written (particles, contacts and
the .vtk.series index), their simulated times and the checks of the read-back.";

/// Simulated time between two files (s) and the time simulated after the gate opens (s).
const INTERVAL: f64 = 0.02;
const AFTER_OPENING: f64 = 0.3;

fn main() -> std::process::ExitCode {
    cli::main_with(HELP, &[("out", "target/guide_4_paraview")], |opts| {
        let out: String = opts.get("out")?;
        let hopper = hopper::Hopper {
            width: 4.0,
            orifice: 1.0,
            slope_deg: 30.0,
            grains: 160,
            radius: 0.1,
            spread: 0.1,
            seed: 1,
        };
        let mut sim = hopper.build(PaperLaw::default())?;
        hopper.fill(&mut sim)?;
        // ANCHOR: write
        std::fs::create_dir_all(&out)?;
        let mut vtk = VtkSeries::new(&out, "hopper", INTERVAL)?.with_contacts(true);
        let mut frames: Vec<Frame<D2>> = Vec::new();
        let end = sim.time() + AFTER_OPENING;
        while sim.time() < end {
            let frame = sim.frame();
            if vtk.maybe_write(&frame, None, None)?.is_some() {
                frames.push(frame);
            }
            sim.run_for(0.1 * INTERVAL)?;
        }
        let series = vtk.finish()?; // hopper.vtk.series: open this one in ParaView
                                    // ANCHOR_END: write
        eprintln!(
            "{} frames written to {out}, index {}",
            frames.len(),
            series.display()
        );
        // ANCHOR: read
        // Read every file back with grist's reader: the same particles, bit for bit.
        for (k, ((path, time), frame)) in vtk.written().iter().zip(&frames).enumerate() {
            let contacts = path.with_file_name(format!("hopper_contacts_{k:05}.vtk"));
            let back: Frame<D2> = read_frame(path, Some(&contacts))?;
            assert_eq!(back.time, *time);
            assert_eq!(back.ids, frame.ids);
            assert_eq!(back.positions, frame.positions);
            assert_eq!(back.radii, frame.radii);
            assert_eq!(back.velocities, frame.velocities);
            let pairs = frame
                .contacts
                .iter()
                .filter(|c| matches!(c.b, Partner::Particle(_)));
            assert_eq!(back.contacts.len(), pairs.count());
        }
        let index = std::fs::read_to_string(&series)?;
        assert_eq!(index.matches("\"name\"").count(), frames.len());
        // ANCHOR_END: read
        eprintln!("all {} files read back identical", frames.len());
        let last = frames.last().ok_or("no frame written")?;
        Ok(json!({
            "example": "guide_4_paraview", "files": frames.len(), "series": series,
            "first_time": frames[0].time, "last_time": last.time,
            "particles_last": last.positions.len(), "read_back": "identical",
        }))
    })
}
