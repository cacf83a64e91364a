//! Output a DEM user can open: VTK files for ParaView ([`vtk`]), CSV time series
//! ([`csv`]), and pictures ([`picture`]: particle snapshots, heat maps of grid fields,
//! line and scatter plots) as SVG text and, with the default feature `png`, as PNG;
//! [`report`] writes everything an [`crate::analysis::Observables`] sampler collected;
//! [`lammps`] reads LAMMPS dumps into frames and reads and writes LAMMPS data files (scenes).

pub mod csv;
mod error;
pub mod lammps;
pub mod picture;
pub mod report;
pub mod vtk;

pub use error::OutputError;

use std::fs::File;
use std::path::Path;

/// Creates (truncates) a file, creating its parent folders first.
pub(crate) fn create_file(path: &Path) -> Result<File, OutputError> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
        }
    }
    File::create(path).map_err(|e| OutputError::io(path, e))
}

/// `x` as an id or index when it is a whole number in `[0, 2^32)`, else `None` (a negative
/// or fractional value in a file must be an error, not a silent cast).
pub(crate) fn whole_u32(x: f64) -> Option<u32> {
    (x.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&x)).then_some(x as u32)
}
