//! The small result files of a task (CSV): the block series, the maps, the chain tables,
//! the fragment samples and the last frame.

use crate::task::{Block, Res};
use grist::analysis::{FragmentDistribution, Observables};
use grist::frame::{Frame, Partner};
use grist::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Numbers as Rust prints them: the shortest text that reads back to the same `f64`.
fn num(x: f64) -> String {
    format!("{x:?}")
}

pub fn write_blocks(dir: &Path, blocks: &[Block]) -> Res<()> {
    let mut s = String::from("t,phase,fractures,particles,power,torque\n");
    for b in blocks {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            num(b.t),
            b.phase,
            b.fractures,
            b.particles,
            num(b.power),
            num(b.torque)
        );
    }
    std::fs::write(dir.join("blocks.csv"), s)?;
    Ok(())
}

/// Per cell, per frame: fracture events (whole run), sum of `P_i`, grains, grains above
/// the Fig. 13 threshold in and outside chains.
pub fn write_fields(dir: &Path, obs: &Observables<D2>) -> Res<()> {
    let (Some(fields), Some(events)) = (obs.fields(), obs.events()) else {
        return Ok(());
    };
    let grid = *events.grid();
    let p = fields.pressure.mean_per_frame();
    let g = fields.grains.mean_per_frame();
    let c = fields.above_in_chain.mean_per_frame();
    let f = fields.above_free.mean_per_frame();
    let mut s = String::from("cell,x,y,events,pressure,grains,above_chain,above_free\n");
    for k in 0..grid.len() {
        let [x, y] = grid.centre(k);
        let _ = writeln!(
            s,
            "{k},{},{},{},{},{},{},{}",
            num(x),
            num(y),
            events.sums()[k],
            num(p[k]),
            num(g[k]),
            num(c[k]),
            num(f[k])
        );
    }
    std::fs::write(dir.join("fields.csv"), s)?;
    Ok(())
}

/// Fig. 10 (chain frequency and maximal pressure against length) and Fig. 11 (mean maximal
/// force along chains of the profile length).
pub fn write_chains(dir: &Path, obs: &Observables<D2>) -> Res<()> {
    let mut s = String::from("length,count,mean_p_max,se_p_max\n");
    for (l, n, mean, se) in obs.statistics().rows() {
        let _ = writeln!(s, "{l},{n},{},{}", num(mean), num(se));
    }
    std::fs::write(dir.join("chains.csv"), s)?;
    let prof = obs.profile();
    let mut s = String::from("position,mean_max_force,se,chains\n");
    for (k, (m, e)) in prof.mean().iter().zip(prof.std_err()).enumerate() {
        let _ = writeln!(s, "{},{},{},{}", k + 1, num(*m), num(e), prof.chains());
    }
    std::fs::write(dir.join("profile.csv"), s)?;
    Ok(())
}

/// Fig. 5: mass fraction per logarithmic mass bin, one row per sample time.
pub fn write_fragments(dir: &Path, d: &FragmentDistribution) -> Res<()> {
    let edges = d.bins().edges();
    let mut s = String::from("time,bin,lo,hi,mass_fraction,count\n");
    for ((t, row), counts) in d.times().iter().zip(d.rows()).zip(d.counts()) {
        for k in 0..row.len() {
            let _ = writeln!(
                s,
                "{},{k},{},{},{},{}",
                num(*t),
                num(edges[k]),
                num(edges[k + 1]),
                num(row[k]),
                counts[k]
            );
        }
    }
    std::fs::write(dir.join("fragments.csv"), s)?;
    Ok(())
}

/// The last frame (Figs. 4, 9): particles and particle contacts, enough to recompute the
/// pressures and chains when drawing.
pub fn write_snapshot(dir: &Path, frame: &Frame<D2>) -> Res<()> {
    let mut s = format!("# time {}\nx,y,radius,mass,driven\n", num(frame.time));
    for i in 0..frame.positions.len() {
        let p = frame.positions[i];
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            num(p.x),
            num(p.y),
            num(frame.radii[i]),
            num(frame.masses[i]),
            u8::from(frame.flags[i].is_driven())
        );
    }
    std::fs::write(dir.join("snapshot_particles.csv"), s)?;
    let mut s = String::from("a,b,nx,ny,overlap,normal_force\n");
    for c in &frame.contacts {
        let b = match c.b {
            Partner::Particle(b) => b as i64,
            Partner::Wall(w) => -1 - w as i64,
        };
        let _ = writeln!(
            s,
            "{},{b},{},{},{},{}",
            c.a,
            num(c.normal.x),
            num(c.normal.y),
            num(c.overlap),
            num(c.normal_force)
        );
    }
    std::fs::write(dir.join("snapshot_contacts.csv"), s)?;
    Ok(())
}
