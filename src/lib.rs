//! # grist
//!
//! Discrete-element (DEM) simulation of granular matter that breaks, after Buchholtz,
//! Freund & Pöschel, "Molecular dynamics of comminution in ball mills" (Eur. Phys. J. B 16,
//! 2000). Contact laws, integrators, breakage models and boundaries are composable traits;
//! the simulation is generic over all of them and over the dimension ([`D2`] disks,
//! [`D3`] spheres), so the step loop is monomorphised and a scene pays only for the models
//! it uses.
//!
//! Units are unit-agnostic (any consistent system); docs and examples use the paper's CGS
//! units (g, cm, s).
//!
//! ```
//! use grist::prelude::*;
//! use glam::DVec2;
//!
//! // Two disks of radius 0.1 cm collide head-on at 10 cm/s.
//! let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
//!     .particle(ParticleSpec::new(DVec2::new(-0.1001, 0.0), 0.1).with_velocity(DVec2::new(5.0, 0.0)))
//!     .particle(ParticleSpec::new(DVec2::new(0.1001, 0.0), 0.1).with_velocity(DVec2::new(-5.0, 0.0)))
//!     .build()?;
//! sim.run_for(5e-4)?;
//! let v = sim.particles().vel[0].x;
//! assert!(v < 0.0); // bounced back
//! # Ok::<(), grist::Error>(())
//! ```

// docs.rs (nightly, `--cfg docsrs`): label feature-gated items with their feature.
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod analysis;
pub mod assemblies;
pub mod boundary;
pub mod breakage;
#[cfg(feature = "serde")]
pub mod checkpoint;
pub mod contact;
pub mod dim;
pub mod error;
pub mod frame;
pub mod integrate;
pub mod io;
pub mod neighbor;
pub mod particles;
pub mod periodic;
pub mod scene;
pub mod sim;
#[cfg(feature = "testing")]
pub mod testing;

pub use boundary::{Cylinder, DrivenGroupId, Motion, Plane, Wall, WallShape, WallTouch};
pub use breakage::{Breakage, NoBreakage};
pub use contact::{
    ContactForce, ContactGeometry, ContactLaw, CundallStrack, Hertz, HertzDisk, HertzMindlin,
    LeverArm, NormalMode, PaperLaw,
};
pub use dim::{Dim, VectorOps, D2, D3};
pub use error::{ConfigError, Error, StepError};
pub use frame::{Frame, FrameContact, Partner};
pub use integrate::{Gear6, Integrator, SymplecticEuler, VelocityVerlet};
pub use particles::{Flags, Kind, ParticleId, ParticleSpec, Particles, MAX_PARTICLES};
pub use periodic::PeriodicBox;
pub use sim::{LimitingContact, Simulation, SimulationBuilder};

/// Everything a scene script needs: the scene's parts, custom walls ([`Wall`],
/// [`WallTouch`]), frames built by hand ([`Frame`], [`FrameContact`], [`Partner`]) and the
/// analysis of section 5 (pressures, force chains, coordination numbers).
pub mod prelude {
    pub use crate::analysis::{
        ChainParams, ChainTopology, Coordination, ForceChains, PressureOptions, Pressures,
    };
    pub use crate::boundary::{
        Cylinder, DrivenGroupId, Motion, Plane, PowerMeter, Wall, WallShape, WallTouch,
    };
    pub use crate::breakage::{Breakage, NoBreakage};
    pub use crate::contact::{
        ContactForce, ContactGeometry, ContactLaw, ContactTimescale, CundallStrack, Hertz,
        HertzDisk, HertzMindlin, LeverArm, NormalMode, PaperLaw, TouchResolved,
    };
    pub use crate::dim::{Dim, VectorOps, D2, D3};
    pub use crate::error::{ConfigError, Error, StepError};
    pub use crate::frame::{Frame, FrameContact, Partner};
    pub use crate::integrate::{Gear6, Integrator, SymplecticEuler, VelocityVerlet};
    pub use crate::particles::{ParticleId, ParticleSpec};
    pub use crate::periodic::PeriodicBox;
    pub use crate::sim::Simulation;
    // Rolling resistance (issue 11).
    pub use crate::contact::{
        ConstantTorque, ElasticPlastic, RollingKinematics, RollingResistance,
    };
}
