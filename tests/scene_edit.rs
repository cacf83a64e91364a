//! The breakage hook's narrow view (`grist::scene::SceneEdit`): a user's model runs at the
//! end of each step with the updated positions, and its edits keep the integrator aligned
//! and are refused by name as `Simulation`'s own edits are.

use glam::DVec2;
use grist::prelude::*;
use grist::scene::SceneEdit;
use grist::ParticleId;

const G: f64 = 981.0;

/// Removes every particle below `floor`, recording the step of each removal.
#[derive(Debug, Default)]
struct Outflow {
    floor: f64,
    removed: Vec<(ParticleId, u64)>,
}

impl Breakage<D2> for Outflow {
    type PairState = ();
    fn may_insert(&self) -> bool {
        false
    }
    fn after_step<L: ContactLaw<D2>>(
        &mut self,
        scene: &mut SceneEdit<'_, D2, L, ()>,
    ) -> Result<(), StepError> {
        let p = scene.particles();
        let out: Vec<ParticleId> = (0..p.len())
            .filter(|&i| p.pos[i].y < self.floor)
            .map(|i| p.id[i])
            .collect();
        for id in out {
            scene.remove(id).map_err(|e| scene.edit_error(e))?;
            self.removed.push((id, scene.step()));
        }
        Ok(())
    }
}

/// Velocity Verlet is exact for constant gravity: `y_n = y_0 - g (n dt)^2 / 2`. The hook
/// sees the positions at the end of step `n`, so the particle goes at the first `n` with
/// `y_n < 0` (one step later if the hook ran before the integrator, or saw stale state).
#[test]
fn outflow_removes_at_the_closed_form_step() {
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -G))
        .particle(ParticleSpec::new(DVec2::new(0.0, 0.5), 0.1))
        .particle(ParticleSpec::new(DVec2::new(1.0, 2.0), 0.1))
        .breakage(Outflow::default())
        .build()
        .unwrap();
    let dt = sim.dt();
    let first_below = |y0: f64| {
        (1u64..)
            .find(|&n| y0 - 0.5 * G * (n as f64 * dt).powi(2) < 0.0)
            .unwrap()
    };
    let (n0, n1) = (first_below(0.5), first_below(2.0));
    sim.run_steps(n1 + 5).unwrap();
    assert_eq!(
        sim.breakage().removed,
        [(ParticleId(0), n0), (ParticleId(1), n1)]
    );
    assert_eq!(sim.particles().len(), 0);
}

/// Inserts a particle at rest at `at` on step `when`, then one overlapping it on step
/// `clash` (refused: the run stops with the view's edit error).
#[derive(Debug)]
struct Dropper {
    at: DVec2,
    when: u64,
    clash: u64,
    inserted: Option<(ParticleId, f64)>,
}

impl Breakage<D2> for Dropper {
    type PairState = ();
    fn after_step<L: ContactLaw<D2>>(
        &mut self,
        scene: &mut SceneEdit<'_, D2, L, ()>,
    ) -> Result<(), StepError> {
        if scene.step() == self.when {
            let id = scene
                .insert(ParticleSpec::new(self.at, 0.1))
                .map_err(|e| scene.edit_error(e))?;
            self.inserted = Some((id, scene.time()));
        }
        if scene.step() == self.clash {
            let spec = ParticleSpec::new(scene.particles().pos[1], 0.05);
            scene.insert(spec).map_err(|e| scene.edit_error(e))?;
        }
        Ok(())
    }
}

/// A particle inserted through the view at rest follows Velocity Verlet's discrete free
/// fall from a zero first force (a fresh particle's force is zero until the next force
/// evaluation, so the first half kick is empty): after `n` steps `v = -g (n - 1/2) dt`,
/// `y = y_i - g n (n - 1) dt^2 / 2`; the particle that was there before keeps the exact
/// `y_0 - g (N dt)^2 / 2` (the integrator's per-particle state grew with the store without
/// disturbing it). An overlapping insertion is refused with the same error as
/// `Simulation::insert`, wrapped as the step's edit error.
#[test]
fn view_insertions_fall_freely_and_overlaps_are_refused_by_name() {
    let at = DVec2::new(3.0, 1.0);
    let model = Dropper {
        at,
        when: 10,
        clash: 400,
        inserted: None,
    };
    let mut sim = Simulation::<D2, _, _>::builder(PaperLaw::default(), VelocityVerlet::new())
        .gravity(DVec2::new(0.0, -G))
        .particle(ParticleSpec::new(DVec2::ZERO, 0.1))
        .breakage(model)
        .build()
        .unwrap();
    sim.run_steps(399).unwrap();
    let (id, _) = sim.breakage().inserted.unwrap();
    let (dt, steps) = (sim.dt(), sim.steps() as f64);
    let n = steps - 10.0;
    let p = sim.particles();
    let i = p.index(id).unwrap();
    let y = at.y - 0.5 * G * n * (n - 1.0) * dt * dt;
    assert!((p.pos[i].y - y).abs() < 1e-12, "y {} vs {y}", p.pos[i].y);
    let v = -G * (n - 0.5) * dt;
    assert!(
        (p.vel[i].y - v).abs() < 1e-9 * v.abs(),
        "v {} vs {v}",
        p.vel[i].y
    );
    let y0 = -0.5 * G * (steps * dt).powi(2);
    assert!((p.pos[0].y - y0).abs() < 1e-12, "y0 {} vs {y0}", p.pos[0].y);
    match sim.step().unwrap_err() {
        StepError::Edit {
            step: 400,
            source:
                ConfigError::InsertionOverlap {
                    particle: Some(p),
                    wall: None,
                    ..
                },
        } => assert_eq!(p, id),
        e => panic!("unexpected {e:?}"),
    }
    // The user-facing insert shares the check: the same clash is refused the same way.
    let pos = sim.particles().pos[i];
    assert!(matches!(
        sim.insert(ParticleSpec::new(pos, 0.05)),
        Err(ConfigError::InsertionOverlap { particle: Some(p), .. }) if p == id
    ));
}
