//! The property kit's torque checks on the rolling-resistance wrapper over the crate's laws,
//! and on deliberately broken rolling models that the kit must catch.
#![cfg(feature = "testing")]

use grist::contact::{
    ConstantTorque, ContactGeometry, ElasticPlastic, RollingKinematics, RollingModel,
    RollingResistance,
};
use grist::error::ConfigError;
use grist::prelude::*;
use grist::testing::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

fn runner(cases: u32, seed: u64) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    })
}

fn passes<D: Dim, L: ContactLaw<D>>(law: &L, cases: u32) {
    runner(cases, 11 + D::N as u64)
        .run(
            &(touching_pair::<D>(Scales::default()), rigid_motion::<D>()),
            |(c, m)| {
                check_coulomb_cap(law, &c)?;
                check_action_reaction(law, &c)?;
                check_objectivity(law, &c, &m)?;
                check_dissipation(law, &c)?;
                check_unloading_continuity(law, &c)?;
                Ok(())
            },
        )
        .unwrap();
    runner(32, 13 + D::N as u64)
        .run(&separated_pair::<D>(Scales::default()), |c| {
            check_zero_force_without_overlap(law, &c)
        })
        .unwrap();
    runner(8, 5 + D::N as u64)
        .run(&impact::<D>(Scales::default()), |i| {
            check_energy_over_contact(law, &i, 1e-6)
        })
        .unwrap();
}

fn type_a<L>(law: L) -> RollingResistance<L, ConstantTorque>
where
    L: ContactLaw<D2>,
{
    RollingResistance::new(law, ConstantTorque::new(0.2).unwrap()).unwrap()
}

fn type_c<L>(law: L, k_n: f64) -> RollingResistance<L, ElasticPlastic>
where
    L: ContactLaw<D2>,
{
    RollingResistance::new(law, ElasticPlastic::new(0.2, 0.3, k_n).unwrap()).unwrap()
}

#[test]
fn rolling_wrappers_pass_the_kit() {
    let paper = PaperLaw::default();
    let cs = CundallStrack::default();
    let hm = HertzMindlin::default();
    passes::<D2, _>(&type_a(paper), 128);
    passes::<D3, _>(&type_a(paper), 128);
    passes::<D2, _>(&type_c(paper, paper.stiffness), 128);
    passes::<D3, _>(&type_c(cs, cs.stiffness), 128);
    passes::<D3, _>(&type_a(hm), 64);
    passes::<D3, _>(&type_c(hm, 1e7), 64);
}

#[test]
fn zero_rolling_friction_changes_nothing() {
    // mu_r = 0: the wrapper's forces are the inner law's, its torque zero.
    let law = PaperLaw::default();
    let wrapped = RollingResistance::new(law, ConstantTorque::new(0.0).unwrap()).unwrap();
    runner(64, 3)
        .run(&touching_pair::<D2>(Scales::default()), |c| {
            let g = c.geometry().unwrap();
            let f = law.force(&g, &mut ());
            let mut h = Default::default();
            let fw = wrapped.force(&g, &mut h);
            let m = wrapped.torque(&g, &c.kinematics(), &mut h, &fw);
            prop_assert_eq!(f, fw);
            prop_assert_eq!(m, 0.0);
            Ok(())
        })
        .unwrap();
}

/// Deliberate bugs in a rolling model.
#[derive(Clone, Copy, Debug)]
enum Bug {
    /// The torque drives the rolling instead of resisting it.
    WrongSign,
    /// The torque's direction ignores the spin's sign (not `-M` seen from `j`).
    FixedSense,
    /// 3D: only the lab-frame x component of the spin is resisted (not objective).
    LabFrame,
}

#[derive(Clone, Copy, Debug)]
struct BrokenRolling(Bug);

impl<D: Dim> RollingModel<D> for BrokenRolling {
    type State = ();
    fn torque(
        &self,
        g: &ContactGeometry<D>,
        k: &RollingKinematics<D>,
        _s: &mut (),
        normal_force: f64,
    ) -> D::Angular {
        let cap = 0.2 * k.radius_eff * normal_force.max(0.0);
        let w = k.rolling_spin(g.normal);
        let len = w.length();
        if len == 0.0 {
            return D::Angular::ZERO;
        }
        match self.0 {
            Bug::WrongSign => w * (cap / len),
            Bug::FixedSense => {
                let mut c = vec![0.0; D::Angular::COMPONENTS];
                c[D::Angular::COMPONENTS - 1] = -cap;
                D::Angular::from_components(&c)
            }
            Bug::LabFrame => {
                let mut c = vec![0.0; D::Angular::COMPONENTS];
                c[0] = -cap * w.component(0).signum();
                D::Angular::from_components(&c)
            }
        }
    }
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

fn broken(bug: Bug) -> RollingResistance<PaperLaw, BrokenRolling> {
    RollingResistance {
        law: PaperLaw::default(),
        model: BrokenRolling(bug),
    }
}

fn caught<D: Dim>(
    check: impl Fn(&PairConfig<D>, &RigidMotion<D>) -> Result<(), TestCaseError>,
) -> bool {
    runner(128, 7)
        .run(
            &(touching_pair::<D>(Scales::default()), rigid_motion::<D>()),
            |(c, m)| check(&c, &m),
        )
        .is_err()
}

#[test]
fn broken_rolling_models_are_caught() {
    let wrong = broken(Bug::WrongSign);
    assert!(caught::<D2>(|c, _| check_dissipation(&wrong, c)));
    assert!(caught::<D3>(|c, _| check_dissipation(&wrong, c)));
    // The wrong sign is odd in the spin and objective: the other checks cannot see it.
    assert!(!caught::<D2>(|c, _| check_action_reaction(&wrong, c)));
    assert!(!caught::<D3>(|c, m| check_objectivity(&wrong, c, m)));

    let fixed = broken(Bug::FixedSense);
    assert!(caught::<D2>(|c, _| check_action_reaction(&fixed, c)));

    let lab = broken(Bug::LabFrame);
    assert!(caught::<D3>(|c, m| check_objectivity(&lab, c, m)));
    // In 2D a spin is a scalar, so the "lab frame" model is the objective model A.
    assert!(!caught::<D2>(|c, m| check_objectivity(&lab, c, m)));
}
