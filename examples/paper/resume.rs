//! A task's checkpoint (`<task>/checkpoint.ckpt`): the simulation's own checkpoint
//! (`grist::checkpoint`, bit for bit) and the driver's state between blocks (the block
//! series, the stationarity verdict, the measurement accumulators, the CPU and wall time
//! spent), so that a killed task continues on the same trajectory to the same result.
//!
//! File: the 8-byte magic `GRPAPER1`, the 64-bit checksum of the payload
//! (`grist::checkpoint::checksum`), then the payload (postcard). A file that fails the
//! checksum, or was written for another spec, runner version or time step, is not used:
//! the task starts again, which is always safe.

use crate::study::{TaskSpec, TASK_VERSION};
use crate::task::RunState;
use grist::checkpoint::{checksum, write_atomically, CheckpointPart};
use grist::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The checkpoint's file name in the task folder.
pub const FILE: &str = "checkpoint.ckpt";
const MAGIC: &[u8; 8] = b"GRPAPER1";

/// The file's payload: borrowed when written (`Saved<&TaskSpec, &RunState, &[u8]>`), owned
/// when read (`Saved<TaskSpec, RunState, Vec<u8>>`); both encode alike.
#[derive(Serialize, Deserialize)]
struct Saved<Spec, Run, Sim> {
    spec: Spec,
    version: u32,
    dt: f64,
    step: u64,
    cpu_spent: f64,
    wall_spent: f64,
    resumes: u32,
    run: Run,
    sim: Sim,
}

/// Time spent by the earlier processes of a resumed task.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spent {
    /// CPU seconds of the task's thread.
    pub cpu: f64,
    /// Wall seconds.
    pub wall: f64,
    /// How many times the task was resumed.
    pub resumes: u32,
}

/// Writes the checkpoint of `sim` and `run` atomically (`spent`: the totals so far).
pub fn save<L, I, B>(
    path: &Path,
    spec: &TaskSpec,
    sim: &Simulation<D2, L, I, B>,
    run: &RunState,
    spent: Spent,
) -> crate::task::Res<()>
where
    L: ContactLaw<D2> + CheckpointPart,
    I: Integrator<D2> + CheckpointPart,
    B: Breakage<D2> + CheckpointPart,
    L::History: Serialize + DeserializeOwned,
    B::PairState: Serialize + DeserializeOwned,
{
    let sim_bytes = sim.checkpoint_bytes()?;
    let saved = Saved {
        spec,
        version: TASK_VERSION,
        dt: sim.dt(),
        step: sim.steps(),
        cpu_spent: spent.cpu,
        wall_spent: spent.wall,
        resumes: spent.resumes,
        run,
        sim: sim_bytes.as_slice(),
    };
    let payload = postcard::to_stdvec(&saved)?;
    let mut file = Vec::with_capacity(16 + payload.len());
    file.extend_from_slice(MAGIC);
    file.extend_from_slice(&checksum(&payload).to_le_bytes());
    file.extend_from_slice(&payload);
    write_atomically(path, &file)?;
    Ok(())
}

/// Reads the checkpoint at `path` into `sim` (built for `spec` by the current code) and
/// returns the driver's state and the time spent so far; `Ok(None)` without a file. On an
/// error `sim` may have been changed only if the error says so (rebuild it then).
pub fn load<L, I, B>(
    path: &Path,
    spec: &TaskSpec,
    sim: &mut Simulation<D2, L, I, B>,
) -> Result<Option<(RunState, Spent)>, LoadError>
where
    L: ContactLaw<D2> + CheckpointPart,
    I: Integrator<D2> + CheckpointPart,
    B: Breakage<D2> + CheckpointPart,
    L::History: Serialize + DeserializeOwned,
    B::PairState: Serialize + DeserializeOwned,
{
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(LoadError::Unused(format!("unreadable: {e}"))),
    };
    if bytes.len() < 16 || &bytes[..8] != MAGIC {
        return Err(LoadError::Unused("not a task checkpoint".into()));
    }
    let (sum, payload) = bytes[8..].split_at(8);
    if checksum(payload).to_le_bytes() != sum {
        return Err(LoadError::Unused(
            "checksum mismatch (truncated or corrupt)".into(),
        ));
    }
    let saved: Saved<TaskSpec, RunState, Vec<u8>> = postcard::from_bytes(payload)
        .map_err(|e| LoadError::Unused(format!("undecodable: {e}")))?;
    if saved.version != TASK_VERSION || saved.spec != *spec {
        return Err(LoadError::Unused(format!(
            "written for another task or runner version ({}, version {})",
            saved.spec.key(),
            saved.version
        )));
    }
    if saved.dt != sim.dt() {
        return Err(LoadError::Unused(format!(
            "written at dt = {:e} s, the current code gives {:e} s",
            saved.dt,
            sim.dt()
        )));
    }
    sim.restore_from(&mut saved.sim.as_slice())
        .map_err(|e| LoadError::Unused(format!("simulation state refused: {e}")))?;
    if sim.steps() != saved.step {
        return Err(LoadError::SimChanged(format!(
            "simulation at step {}, the driver's state at step {}",
            sim.steps(),
            saved.step
        )));
    }
    let spent = Spent {
        cpu: saved.cpu_spent,
        wall: saved.wall_spent,
        resumes: saved.resumes + 1,
    };
    Ok(Some((saved.run, spent)))
}

/// Why a checkpoint was not used.
#[derive(Debug)]
pub enum LoadError {
    /// Not used; the simulation is unchanged.
    Unused(String),
    /// Not used, and the simulation was already restored from it: rebuild it.
    SimChanged(String),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Unused(s) | Self::SimChanged(s) => f.write_str(s),
        }
    }
}
