//! A loose check of the angle of repose against the rolling friction coefficient: the
//! `repose` example's quick form (100 disks poured on a rough floor, 0.7 s), whose heap
//! measured 6.0 degrees without rolling resistance and 21.6 degrees at mu_r = 0.3 (model C).
//! The heap is small and its flanks scatter by several degrees, so only a clear rise is
//! required: at least 5 degrees.
#[path = "../examples/repose/pile.rs"]
#[allow(dead_code)]
mod pile;

use pile::{run, PileSpec};

#[test]
fn angle_of_repose_rises_with_rolling_friction() {
    let angle = |mu_r| {
        let r = run(
            PileSpec {
                n: 100,
                mu_r,
                duration: 0.7,
                seed: 1,
            },
            |_| {},
        )
        .unwrap();
        assert!(r.kinetic_ratio < 1e-6, "heap not settled: {r:?}");
        println!("mu_r = {mu_r}: {r:?}");
        r.angle_deg
    };
    let (a0, a3) = (angle(0.0), angle(0.3));
    assert!(
        a3 > a0 + 5.0,
        "angle {a0} deg at mu_r = 0, {a3} deg at mu_r = 0.3"
    );
}
