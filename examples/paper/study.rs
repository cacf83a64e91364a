//! The studies: which tasks each figure needs, the protocols, the mill variants and task keys.

use grist::assemblies::ball_mill::BallMill;
use grist::breakage::DecisionRule;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Section-4 speeds of Figs. 4, 5 and 7 as the paper prints them ("Hz").
pub const SECTION4_HZ: [f64; 4] = [0.5, 1.0, 1.25, 2.5];
/// Section-5 speeds `Omega_I..III` as printed ("Hz", read as rad/s: MODEL.md section 7).
pub const SECTION5_OMEGA: [f64; 3] = [2.0, 10.0, 19.0];
/// Drum radius (cm) used to turn the section-4 "Hz" (rotations per second) into fractions of
/// the critical speed. The paper gives none for section 4; the sensitivity study
/// (`paper sensitivity`) compares 4 cm (section 5's drum) with 10 cm, and 10 cm is the one
/// under which the paper's section-4 statements hold (docs/paper-reproduction.md).
pub const SECTION4_PAPER_DRUM: f64 = 10.0;

/// The mill of the section-4 figures (see [`mill_variant`]): the section-4 mill scaled to the
/// drum radius [`SECTION4_PAPER_DRUM`] (10 cm: grains 0.125-0.275 cm, about 930 of them).
pub const SECTION4_MILL: &str = "s4+x2.5";
/// The mill of the section-5 figures: the paper's (M = 4 cm, 800 grains).
pub const SECTION5_MILL: &str = "s5";

/// `n / n_c` of a speed in rotations per second for a drum of radius `m` (cm).
pub fn hz_to_fraction(hz: f64, m: f64) -> f64 {
    hz / ((981.0 / m).sqrt() / TAU)
}

/// `n / n_c` of an angular speed (rad/s) for a drum of radius `m` (cm).
pub fn rad_to_fraction(omega: f64, m: f64) -> f64 {
    hz_to_fraction(omega / TAU, m)
}

/// Rounds a speed fraction to 3 decimals (task keys and the x axes use these values).
fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// The section-4 speeds of Figs. 4, 5, 7 as fractions of `n_c`.
pub fn section4_speeds() -> Vec<f64> {
    SECTION4_HZ
        .iter()
        .map(|&hz| round3(hz_to_fraction(hz, SECTION4_PAPER_DRUM)))
        .collect()
}

/// The section-5 speeds of Figs. 9-13 as fractions of `n_c` (4 cm drum).
pub fn section5_speeds() -> Vec<f64> {
    SECTION5_OMEGA
        .iter()
        .map(|&w| round3(rad_to_fraction(w, 4.0)))
        .collect()
}

/// The Fig. 6 speeds: 0.2 to 2 `n_c`, the Fig. 4 speeds first (they serve four figures),
/// then the others in increasing order.
pub fn fig6_speeds(quick: bool) -> Vec<f64> {
    let others: Vec<f64> = if quick {
        vec![0.2, 0.5, 1.0, 1.3, 2.0]
    } else {
        vec![0.2, 0.45, 0.9, 1.0, 1.1, 1.25, 2.0]
    };
    let mut v = section4_speeds();
    for s in others {
        if !v.iter().any(|x| (x - s).abs() < 1e-9) {
            v.push(s);
        }
    }
    v
}

/// Which protocol a task follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProtocolKind {
    /// [`Protocol::PAPER`].
    Paper,
    /// [`Protocol::QUICK`].
    Quick,
    /// [`Protocol::SMOKE`].
    Smoke,
}

impl ProtocolKind {
    pub fn params(self) -> Protocol {
        match self {
            Self::Paper => Protocol::PAPER,
            Self::Quick => Protocol::QUICK,
            Self::Smoke => Protocol::SMOKE,
        }
    }
}

/// How long a task relaxes and measures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Protocol {
    /// Name: `paper`, `quick` or `smoke`.
    pub name: &'static str,
    /// Shortest relaxation (s): the speed ramp (0.1 s) and the first settling.
    pub relax_min: f64,
    /// Longest relaxation (s); a run still drifting then is measured and flagged.
    pub relax_max: f64,
    /// Block length of the stationarity series (s).
    pub block: f64,
    /// Blocks per window of the stationarity test.
    pub window: usize,
    /// Measured time (s).
    pub measure: f64,
    /// Interval between sampled frames (s).
    pub frame_every: f64,
}

impl Protocol {
    /// The paper's: "after transients had died out", 10 s per speed.
    pub const PAPER: Self = Self {
        name: "paper",
        relax_min: 0.5,
        relax_max: 4.0,
        block: 0.1,
        window: 5,
        measure: 10.0,
        frame_every: 0.005,
    };
    /// A few minutes per study on 2 cores, same analysis.
    pub const QUICK: Self = Self {
        name: "quick",
        relax_min: 0.3,
        relax_max: 0.6,
        block: 0.05,
        window: 3,
        measure: 0.5,
        frame_every: 0.005,
    };
    /// CI's: seconds per task.
    pub const SMOKE: Self = Self {
        name: "smoke",
        relax_min: 0.02,
        relax_max: 0.04,
        block: 0.01,
        window: 2,
        measure: 0.03,
        frame_every: 0.005,
    };
}

/// Version of what a task computes: a finished task of another version is stale and runs
/// again (bump it whenever a change to the runner changes a task's results).
pub const TASK_VERSION: u32 = 2;

/// One run: a mill variant at one speed, seed and fracture rule, under a protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskSpec {
    /// Mill variant (see [`mill_variant`]).
    pub mill: String,
    /// Drum speed `n / n_c`.
    pub speed: f64,
    /// Seed of every random choice.
    pub seed: u64,
    /// Reading of the fracture rule (`contact` or `particle`).
    pub rule: String,
    /// Relaxation and measurement.
    pub protocol: ProtocolKind,
    /// [`TASK_VERSION`] of the runner that ran it.
    pub version: u32,
}

impl TaskSpec {
    pub fn new(mill: &str, speed: f64, rule: DecisionRule, protocol: ProtocolKind) -> Self {
        Self {
            mill: mill.to_string(),
            speed,
            seed: 1,
            rule: rule.name().to_string(),
            protocol,
            version: TASK_VERSION,
        }
    }

    /// The protocol's parameters.
    pub fn params(&self) -> Protocol {
        self.protocol.params()
    }

    /// The folder name: readable, and unique per spec.
    pub fn key(&self) -> String {
        let rule = if self.mill.starts_with("s5") {
            String::new()
        } else {
            format!("_{}", self.rule)
        };
        format!(
            "{}_{:.3}nc{}_s{}_{}",
            self.mill,
            self.speed,
            rule,
            self.seed,
            match self.protocol {
                ProtocolKind::Paper => "p",
                ProtocolKind::Quick => "q",
                ProtocolKind::Smoke => "smoke",
            }
        )
    }

    /// The decision rule.
    pub fn decision_rule(&self) -> DecisionRule {
        DecisionRule::from_name(&self.rule).unwrap_or_default()
    }
}

/// The mill of a variant name: a base (`s4`, the section-4 breakage mill; `s5`, the
/// section-5 chain mill) and `+`-separated modifiers: `x<lambda>` (every length scaled,
/// [`BallMill::scaled`]), `rho<density>` (g/cm^3), `F<force>` (strength: the force in dyn at
/// which a 0.1 cm grain fails with 63 %, before scaling), `sieve<radius>` (cm, before
/// scaling). Returns the mill and whether it breaks.
pub fn mill_variant(name: &str) -> Result<(BallMill, bool), String> {
    let mut parts = name.split('+');
    let base = parts.next().unwrap_or("");
    let (mut mill, breakage) = match base {
        // `s4+x2.5` is `BallMill::section4_paper()`.
        "s4" => (BallMill::section4(), true),
        "s5" => (BallMill::section5(), false),
        _ => return Err(format!("unknown mill `{base}` (expected s4 or s5)")),
    };
    let mut lambda = 1.0;
    for m in parts {
        let num = |prefix: &str| -> Result<f64, String> {
            m[prefix.len()..]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("bad modifier `{m}` in mill `{name}`"))
        };
        if m.starts_with("rho") {
            mill = mill.with_density(num("rho")?);
        } else if m.starts_with("sieve") {
            mill = mill.with_sieve_radius(num("sieve")?);
        } else if m.starts_with('F') {
            mill = mill.with_fracture_force(num("F")?);
        } else if m.starts_with('x') {
            lambda = num("x")?;
        } else {
            return Err(format!("unknown modifier `{m}` in mill `{name}`"));
        }
    }
    if lambda != 1.0 {
        mill = mill.scaled(lambda);
    }
    Ok((mill, breakage))
}

/// A named set of tasks and the figures drawn from them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Study {
    /// One of the paper's figures (4, 5, 6, 7, 9, 10, 11, 12, 13).
    Fig(u8),
    /// Figs. 4-7.
    Section4,
    /// Figs. 9-13.
    Section5,
    /// The unstated parameters (quick scale).
    Sensitivity,
    /// Reading (a) against reading (b) of the fracture rule.
    Rule,
    /// CI's tiny study (three short tasks).
    Smoke,
    /// Everything the paper draws.
    All,
}

impl Study {
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "section4" => Self::Section4,
            "section5" => Self::Section5,
            "sensitivity" => Self::Sensitivity,
            "rule" => Self::Rule,
            "smoke" => Self::Smoke,
            "all" => Self::All,
            _ => {
                let n: u8 = s.strip_prefix("fig")?.parse().ok()?;
                if [4, 5, 6, 7, 9, 10, 11, 12, 13].contains(&n) {
                    Self::Fig(n)
                } else {
                    return None;
                }
            }
        })
    }

    pub fn name(self) -> String {
        match self {
            Self::Fig(n) => format!("fig{n}"),
            Self::Section4 => "section4".into(),
            Self::Section5 => "section5".into(),
            Self::Sensitivity => "sensitivity".into(),
            Self::Rule => "rule".into(),
            Self::Smoke => "smoke".into(),
            Self::All => "all".into(),
        }
    }

    /// The figures this study draws.
    pub fn figures(self) -> Vec<u8> {
        match self {
            Self::Fig(n) => vec![n],
            Self::Section4 => vec![4, 5, 6, 7],
            Self::Section5 => vec![9, 10, 11, 12, 13],
            Self::All => vec![4, 5, 6, 7, 9, 10, 11, 12, 13],
            Self::Sensitivity | Self::Rule | Self::Smoke => vec![],
        }
    }

    /// The tasks, in a fixed order (the Slurm array index is the position).
    pub fn tasks(self, quick: bool) -> Vec<TaskSpec> {
        let p = if quick {
            ProtocolKind::Quick
        } else {
            ProtocolKind::Paper
        };
        let contact = DecisionRule::PerContact;
        let mut v = Vec::new();
        let s4 = |speeds: Vec<f64>, v: &mut Vec<TaskSpec>| {
            v.extend(
                speeds
                    .into_iter()
                    .map(|s| TaskSpec::new(SECTION4_MILL, s, contact, p)),
            );
        };
        match self {
            Self::Fig(4) | Self::Fig(5) | Self::Fig(7) => s4(section4_speeds(), &mut v),
            Self::Fig(6) | Self::Section4 => s4(fig6_speeds(quick), &mut v),
            Self::Fig(_) | Self::Section5 => {
                v.extend(
                    section5_speeds()
                        .into_iter()
                        .map(|s| TaskSpec::new(SECTION5_MILL, s, contact, p)),
                );
            }
            Self::All => {
                v = Self::Section5.tasks(quick);
                v.extend(Self::Section4.tasks(quick));
            }
            Self::Rule => {
                for s in section4_speeds() {
                    for r in [DecisionRule::PerContact, DecisionRule::PerParticleMax] {
                        v.push(TaskSpec::new(SECTION4_MILL, s, r, ProtocolKind::Quick));
                    }
                }
            }
            Self::Sensitivity => {
                let q = ProtocolKind::Quick;
                // Section 5 first (cheap): the grains' weight sets every absolute chain
                // statistic (thresholds 1000 and 3000, P_m, a are forces).
                for mill in ["s5", "s5+rho1.25"] {
                    for s in section5_speeds() {
                        v.push(TaskSpec::new(mill, s, contact, q));
                    }
                }
                // Section 4: the 4 cm drum at the paper's Hz read for M = 4 cm (0.2, 0.4,
                // 0.5, 1.0 n_c) and beyond; the same mill scaled to M = 10 cm (Froude-similar,
                // `x2.5`) at the Hz read for M = 10 cm; the grains' weight; the strength.
                for s in section4_speeds() {
                    v.push(TaskSpec::new("s4+x2.5", s, contact, q));
                }
                let m4: Vec<f64> = SECTION4_HZ
                    .iter()
                    .map(|&h| round3(hz_to_fraction(h, 4.0)))
                    .collect();
                for s in m4.iter().copied().chain([1.6]) {
                    v.push(TaskSpec::new("s4", s, contact, q));
                }
                for mill in ["s4+rho1.25", "s4+F100000"] {
                    for s in [0.5, 1.0] {
                        v.push(TaskSpec::new(mill, s, contact, q));
                    }
                }
            }
            Self::Smoke => {
                let s = ProtocolKind::Smoke;
                v.push(TaskSpec::new(SECTION5_MILL, 0.64, contact, s));
                v.push(TaskSpec::new(SECTION5_MILL, 1.21, contact, s));
                v.push(TaskSpec::new(SECTION4_MILL, 0.64, contact, s));
            }
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_follow_the_paper() {
        // Section 5: 2, 10, 19 rad/s in the 4 cm drum.
        assert_eq!(section5_speeds(), vec![0.128, 0.639, 1.213]);
        // Section 4: 0.5-2.5 rotations per second in the 10 cm drum.
        assert_eq!(section4_speeds(), vec![0.317, 0.634, 0.793, 1.586]);
        let f6 = fig6_speeds(false);
        assert!(f6.len() >= 10, "{f6:?}");
        assert!(f6.iter().all(|s| (0.2..=2.0).contains(s)));
        assert!(section4_speeds().iter().all(|s| f6.contains(s)));
        let f6q = fig6_speeds(true);
        assert!(section4_speeds().iter().all(|s| f6q.contains(s)));
    }

    #[test]
    fn keys_are_unique_and_tasks_shared_by_spec() {
        let mut all = Vec::new();
        for st in [Study::All, Study::Sensitivity, Study::Rule, Study::Smoke] {
            for quick in [false, true] {
                all.extend(st.tasks(quick));
            }
        }
        for a in &all {
            for b in &all {
                assert_eq!(a.key() == b.key(), a == b, "{a:?} / {b:?}");
            }
        }
        // Figs. 4, 5, 7 reuse four of Fig. 6's tasks; Figs. 9-13 share three.
        let f6 = Study::Fig(6).tasks(false);
        assert!(Study::Fig(4).tasks(false).iter().all(|t| f6.contains(t)));
        assert_eq!(Study::Fig(9).tasks(false), Study::Fig(13).tasks(false));
    }

    #[test]
    fn variants_parse_and_name_their_errors() {
        let (m, b) = mill_variant("s4+x2.5").unwrap();
        assert!(b);
        assert_eq!(m, BallMill::section4_paper());
        let (m, b) = mill_variant("s5+rho1.25").unwrap();
        assert!(!b);
        assert_eq!(m.density, 1.25);
        let (m, _) = mill_variant("s4+F100000+sieve0.03").unwrap();
        assert_eq!((m.fracture_force, m.sieve_radius), (100000.0, 0.03));
        for bad in ["s6", "s4+x-1", "s4+rhoNaN", "s4+q3", ""] {
            assert!(mill_variant(bad).is_err(), "{bad}");
        }
        for (name, study) in [
            ("fig6", Study::Fig(6)),
            ("all", Study::All),
            ("smoke", Study::Smoke),
        ] {
            assert_eq!(Study::parse(name), Some(study));
            assert_eq!(study.name(), name);
        }
        for bad in ["fig8", "fig1", "figs", "section6"] {
            assert_eq!(Study::parse(bad), None, "{bad}");
        }
    }
}
