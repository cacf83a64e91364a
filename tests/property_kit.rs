//! The property kit (`grist::testing`) on the crate's own laws, and on deliberately broken
//! laws that each check must catch (so no check is one that cannot fail).
#![cfg(feature = "testing")]

use grist::prelude::*;
use grist::testing::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

fn laws_pass<D: Dim, L: ContactLaw<D>>(law: L, cases: u32) {
    let mut runner = TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(u64::from(cases) + D::N as u64),
        ..Config::default()
    });
    runner
        .run(
            &(touching_pair::<D>(Scales::default()), rigid_motion::<D>()),
            |(c, m)| {
                check_coulomb_cap(&law, &c)?;
                check_action_reaction(&law, &c)?;
                check_objectivity(&law, &c, &m)?;
                check_dissipation(&law, &c)?;
                check_unloading_continuity(&law, &c)?;
                Ok(())
            },
        )
        .unwrap();
    runner
        .run(&separated_pair::<D>(Scales::default()), |c| {
            check_zero_force_without_overlap(&law, &c)
        })
        .unwrap();
}

fn energy_passes<D: Dim, L: ContactLaw<D>>(law: L, cases: u32) {
    let mut runner = TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(u64::from(cases) + D::N as u64),
        ..Config::default()
    });
    runner
        .run(&impact::<D>(Scales::default()), |i| {
            check_energy_over_contact(&law, &i, 1e-6)
        })
        .unwrap();
    // Grazing incidence explicitly: 80-89 degrees.
    runner
        .run(
            &(impact::<D>(Scales::default()), 80.0f64..89.0),
            |(mut i, a)| {
                i.angle_deg = a;
                check_energy_over_contact(&law, &i, 1e-6)
            },
        )
        .unwrap();
}

#[test]
fn paper_law_passes_the_kit() {
    for mode in [NormalMode::Literal, NormalMode::Clamped] {
        let law = PaperLaw::default().with_normal_mode(mode);
        laws_pass::<D2, _>(law, 256);
        laws_pass::<D3, _>(law, 256);
        energy_passes::<D2, _>(law, 24);
        energy_passes::<D3, _>(law, 24);
    }
}

#[test]
fn cundall_strack_passes_the_kit() {
    for mode in [NormalMode::Literal, NormalMode::Clamped] {
        let law = CundallStrack::default().with_normal_mode(mode);
        laws_pass::<D2, _>(law, 256);
        laws_pass::<D3, _>(law, 256);
        energy_passes::<D2, _>(law, 24);
        energy_passes::<D3, _>(law, 24);
    }
}

/// Broken variants of the paper's law.
#[derive(Clone, Debug)]
enum Bug {
    /// Tangential force along the slip (pushes instead of braking).
    FrictionAlongSlip,
    /// No Coulomb cap.
    Uncapped,
    /// Force depends on the absolute x direction.
    NotObjective,
    /// Tangential force scaled by the radius of `i` only (depends on labels).
    LabelDependent,
}

#[derive(Clone, Debug)]
struct Broken(Bug);

impl<D: Dim> ContactLaw<D> for Broken {
    type History = ();
    fn force(&self, g: &ContactGeometry<D>, h: &mut ()) -> ContactForce<D> {
        let law = PaperLaw::default();
        let mut f = <PaperLaw as ContactLaw<D>>::force(&law, g, h);
        match self.0 {
            Bug::FrictionAlongSlip => f.tangential = -f.tangential,
            Bug::Uncapped => f.tangential = g.slip * (-g.m_eff * law.gamma_t),
            Bug::NotObjective => f.normal += 1e3 * g.normal.component(0).abs(),
            Bug::LabelDependent => f.tangential = f.tangential * (g.radius_i / 0.1).min(1.0),
        }
        f
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        <PaperLaw as ContactLaw<D>>::timescale(&PaperLaw::default(), m_eff)
    }
    fn stored_energy(&self, g: &ContactGeometry<D>, _h: &()) -> f64 {
        0.5 * 8.0e6 * g.overlap * g.overlap
    }
    fn friction_coefficient(&self) -> Option<f64> {
        Some(0.5)
    }
}

fn fails<T: std::fmt::Debug>(
    strategy: impl Strategy<Value = T>,
    check: impl Fn(T) -> Result<(), TestCaseError>,
) -> bool {
    let mut runner = TestRunner::new(Config {
        cases: 256,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(7),
        ..Config::default()
    });
    runner.run(&strategy, check).is_err()
}

#[test]
fn broken_laws_are_caught() {
    let s = Scales::default();
    let l = Broken(Bug::FrictionAlongSlip);
    assert!(fails(touching_pair::<D2>(s), |c| check_dissipation(&l, &c)));
    assert!(fails(impact::<D2>(s), |i| check_energy_over_contact(
        &l, &i, 1e-6
    )));
    let l = Broken(Bug::Uncapped);
    assert!(fails(touching_pair::<D3>(s), |c| check_coulomb_cap(&l, &c)));
    let l = Broken(Bug::NotObjective);
    assert!(fails(
        (touching_pair::<D2>(s), rigid_motion::<D2>()),
        |(c, m)| { check_objectivity(&l, &c, &m) }
    ));
    let l = Broken(Bug::LabelDependent);
    assert!(fails(touching_pair::<D3>(s), |c| check_action_reaction(
        &l, &c
    )));
    // and the correct law passes the same runs
    let law = PaperLaw::default();
    assert!(!fails(touching_pair::<D3>(s), |c| check_action_reaction(
        &law, &c
    )));
}

/// `CundallStrack` with the Coulomb reset it had before issue 13: when capped, the spring is
/// zeroed if the capped spring force points along the slip, else reset to LAMMPS's
/// `-(F_T + m_eff gamma_t v_t) / k_t`, never lengthened.
#[derive(Clone, Debug)]
struct ZeroingReset(CundallStrack);

impl<D: Dim> ContactLaw<D> for ZeroingReset {
    type History = D::Vector;
    fn force(&self, g: &ContactGeometry<D>, delta: &mut D::Vector) -> ContactForce<D> {
        let law = &self.0;
        let f_n = law.stiffness * g.overlap - g.m_eff * law.gamma_n * g.normal_velocity;
        let f_n = match law.normal_mode {
            NormalMode::Clamped => f_n.max(0.0),
            _ => f_n,
        };
        // The normal is fixed in the kit's paths: no rotation of the history needed.
        *delta += g.slip * g.dt;
        let (kt, damping, cap) = (
            law.tangential_stiffness,
            g.m_eff * law.gamma_t,
            law.mu * f_n.abs(),
        );
        let ft = -(*delta * kt) - g.slip * damping;
        let ft2 = ft.length_squared();
        if ft2 <= cap * cap {
            return ContactForce {
                normal: f_n,
                tangential: ft,
            };
        }
        let ft = ft * (cap / ft2.sqrt());
        let spring = ft + g.slip * damping;
        *delta = if spring.dot(g.slip) <= 0.0 {
            let reset = -spring / kt;
            let (trial2, reset2) = (delta.length_squared(), reset.length_squared());
            if reset2 > trial2 {
                reset * (trial2 / reset2).sqrt()
            } else {
                reset
            }
        } else {
            D::Vector::ZERO
        };
        ContactForce {
            normal: f_n,
            tangential: ft,
        }
    }
    fn timescale(&self, m_eff: f64) -> ContactTimescale {
        <CundallStrack as ContactLaw<D>>::timescale(&self.0, m_eff)
    }
    fn stored_energy(&self, g: &ContactGeometry<D>, delta: &D::Vector) -> f64 {
        <CundallStrack as ContactLaw<D>>::stored_energy(&self.0, g, delta)
    }
    fn friction_coefficient(&self) -> Option<f64> {
        Some(self.0.mu)
    }
}

/// Issue 13: the unloading check catches the zeroing reset (2D and 3D), which the energy and
/// dissipation checks pass (it loses energy, it does not create it); `CundallStrack` and
/// `HertzMindlin` pass it.
#[test]
fn unloading_check_catches_the_zeroing_reset() {
    let s = Scales::default();
    for mode in [NormalMode::Literal, NormalMode::Clamped] {
        let old = ZeroingReset(CundallStrack::default().with_normal_mode(mode));
        assert!(fails(touching_pair::<D2>(s), |c| {
            check_unloading_continuity(&old, &c)
        }));
        assert!(fails(touching_pair::<D3>(s), |c| {
            check_unloading_continuity(&old, &c)
        }));
        // The old rule creates no energy: the dissipation check cannot see it.
        assert!(!fails(touching_pair::<D2>(s), |c| check_dissipation(
            &old, &c
        )));
        let law = CundallStrack::default().with_normal_mode(mode);
        assert!(!fails(touching_pair::<D2>(s), |c| {
            check_unloading_continuity(&law, &c)
        }));
        assert!(!fails(touching_pair::<D3>(s), |c| {
            check_unloading_continuity(&law, &c)
        }));
        let mut hm = HertzMindlin::default();
        hm.hertz.normal_mode = mode;
        assert!(!fails(touching_pair::<D3>(s), |c| {
            check_unloading_continuity(&hm, &c)
        }));
        // Without tangential damping (the Chung & Ooi setting) as well.
        hm.hertz.gamma_t = 0.0;
        assert!(!fails(touching_pair::<D3>(s), |c| {
            check_unloading_continuity(&hm, &c)
        }));
    }
}

/// Expected: `deterministic_runner(cases, seed)` runs exactly `cases` cases, the same ones
/// for the same seed (bit for bit) and other ones for another seed; the re-exported
/// proptest is the one the kit's strategies use (`grist::testing::proptest`).
#[test]
fn deterministic_runner_repeats_its_cases() {
    use grist::testing::proptest::strategy::Strategy as _;
    use std::sync::{Arc, Mutex};
    let draw = |seed: u64| {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&seen);
        let mut runner = grist::testing::deterministic_runner(16, seed);
        let strategy = touching_pair::<D2>(Scales::default()).prop_map(|c| c.pos.1.x.to_bits());
        runner
            .run(&strategy, move |bits| {
                sink.lock().unwrap().push(bits);
                Ok(())
            })
            .unwrap();
        let v = seen.lock().unwrap().clone();
        v
    };
    let (a, b, c) = (draw(11), draw(11), draw(12));
    assert_eq!(a.len(), 16);
    assert_eq!(a, b);
    assert_ne!(a, c);
}
