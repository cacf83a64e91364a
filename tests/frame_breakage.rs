//! Frames report contact forces as the step applies them, breakage hook included: twin
//! fragments (Eq. 19-20) show their transient force, not the spring force of their
//! artificial overlap.

use glam::DVec2;
use grist::breakage::WeibullBreakage;
use grist::frame::Partner;
use grist::prelude::*;

#[test]
fn twin_fragments_report_their_transient_force_in_frames() {
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), Gear6::new())
        .breakage(WeibullBreakage::<D2>::paper_cgs())
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .seed(3)
        .build()
        .unwrap();
    sim.fracture(grist::ParticleId(0), DVec2::Y, 0.0).unwrap();
    sim.step().unwrap();
    let frame = sim.frame();
    let p = sim.particles();
    assert_eq!(p.len(), 2, "expected two fragments");
    let twin = frame
        .contacts
        .iter()
        .find(|c| matches!(c.b, Partner::Particle(_)))
        .expect("the fragments overlap");
    let spring = 8.0e6 * twin.overlap;
    // The overlap is a sizeable fraction of the radii, its spring force enormous; the
    // transient force (Eq. 19-20: compression of the last step, or epsilon) is far below.
    assert!(twin.overlap > 0.01, "overlap {}", twin.overlap);
    assert!(
        twin.normal_force.abs() < 1e-3 * spring,
        "twin force {} vs spring {spring}",
        twin.normal_force
    );
    // What the step applied: the fragments' accelerations come from that same small force.
    let a = p.force[0].length() / p.mass[0];
    assert!(a * p.mass[0] < 1e-3 * spring);
}
