//! The `ball_mill` example's run options: defaults, range checks naming the bad value, the
//! mill they describe and, with `serde`, their TOML form (what `config.toml` holds).

use grist::analysis::ChainTopology;
use grist::assemblies::ball_mill::options::{IntegratorChoice, OptionsError, RunOptions};
use grist::assemblies::ball_mill::{BallMill, Preset, DEFAULT_FRACTURE_FORCE};
use std::path::PathBuf;

#[test]
fn defaults_are_the_section4_mill_with_breakage() {
    let o = RunOptions::default();
    assert_eq!(o.preset, Preset::Section4);
    assert_eq!(o.speed, 0.64);
    assert!(o.breakage);
    assert_eq!(o.integrator, IntegratorChoice::Gear6);
    assert_eq!(o.chains, ChainTopology::Linear);
    assert_eq!(o.seed, 1);
    assert_eq!((o.duration, o.relax, o.snapshots), (0.3, 0.15, 4));
    assert_eq!(o.strength, DEFAULT_FRACTURE_FORCE);
    assert_eq!((o.checkpoint_every, &o.resume), (None, &None));
    // Outputs go under target/, never into the source tree.
    assert_eq!(o.out, PathBuf::from("target/ball_mill/section4-0.64nc-s1"));
    assert!(o.validate().is_ok());
    // Section 5 has no breakage unless asked for.
    let o5 = RunOptions::for_preset(Preset::Section5);
    assert!(!o5.breakage);
    assert_eq!(o5.out, PathBuf::from("target/ball_mill/section5-0.64nc-s1"));
}

#[test]
fn the_mill_is_the_presets_with_speed_seed_and_strength() {
    let o = RunOptions {
        speed: 1.21,
        seed: 42,
        strength: 2e4,
        ..RunOptions::for_preset(Preset::Section5)
    };
    let m = o.mill();
    let expected = BallMill::section5()
        .with_speed_fraction(1.21)
        .with_seed(42)
        .with_fracture_force(2e4);
    assert_eq!(m, expected);
    assert!(o.check_mill(&m).is_ok());
    // A mill that says otherwise is refused by name.
    let err = o.check_mill(&m.with_seed(7)).unwrap_err();
    assert!(matches!(err, OptionsError::Conflict { field: "seed", .. }));
    let err = o.check_mill(&m.with_speed_fraction(0.64)).unwrap_err();
    assert!(err.to_string().contains("speed_fraction"), "{err}");
}

#[test]
fn bad_values_name_the_option() {
    let base = RunOptions::default();
    let cases: Vec<(RunOptions, &str)> = vec![
        (
            RunOptions {
                speed: 0.0,
                ..base.clone()
            },
            "speed",
        ),
        (
            RunOptions {
                speed: -1.0,
                ..base.clone()
            },
            "speed",
        ),
        (
            RunOptions {
                speed: 3.5,
                ..base.clone()
            },
            "speed",
        ),
        (
            RunOptions {
                speed: f64::NAN,
                ..base.clone()
            },
            "speed",
        ),
        (
            RunOptions {
                duration: f64::INFINITY,
                ..base.clone()
            },
            "duration",
        ),
        (
            RunOptions {
                duration: -1.0,
                ..base.clone()
            },
            "duration",
        ),
        (
            RunOptions {
                duration: 0.0,
                ..base.clone()
            },
            "duration",
        ),
        (
            RunOptions {
                relax: -0.1,
                ..base.clone()
            },
            "relax",
        ),
        (
            RunOptions {
                strength: 0.0,
                ..base.clone()
            },
            "strength",
        ),
        (
            RunOptions {
                snapshots: 1001,
                ..base.clone()
            },
            "snapshots",
        ),
        (
            RunOptions {
                seed: u64::MAX,
                ..base.clone()
            },
            "seed",
        ),
        (
            RunOptions {
                checkpoint_every: Some(0.0),
                ..base.clone()
            },
            "checkpoint_every",
        ),
        (
            RunOptions {
                out: PathBuf::new(),
                ..base.clone()
            },
            "out",
        ),
    ];
    for (o, named) in cases {
        let msg = o.validate().expect_err(named).to_string();
        assert!(
            msg.contains(&format!("`{named}`")),
            "{msg:?} does not name {named}"
        );
    }
    // The edges of the ranges are accepted.
    for o in [
        RunOptions {
            relax: 0.0,
            speed: 3.0,
            snapshots: 1000,
            ..base.clone()
        },
        RunOptions {
            seed: i64::MAX as u64,
            duration: 1000.0,
            ..base.clone()
        },
    ] {
        assert_eq!(o.validate(), Ok(()));
    }
}

#[cfg(feature = "serde")]
mod toml_form {
    use super::*;

    /// What the example writes: `[run]` and the full `[mill]`.
    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct File {
        run: RunOptions,
        mill: BallMill,
    }

    #[test]
    fn options_and_mill_round_trip_bit_for_bit() {
        for preset in [Preset::Section4, Preset::Section5] {
            let run = RunOptions {
                speed: 0.1 + 0.2, // 0.30000000000000004: every bit must survive
                checkpoint_every: Some(0.05),
                chains: ChainTopology::Network,
                integrator: IntegratorChoice::Verlet,
                ..RunOptions::for_preset(preset)
            };
            let mill = run.mill().with_min_radius(0.02).scaled(2.5);
            let file = File { run, mill };
            let text = toml::to_string(&file).expect("serialise");
            let back: File = toml::from_str(&text).expect("parse back");
            // `out` is not written: it comes back empty (the example sets its own).
            assert_eq!(back.run.out, PathBuf::new());
            let File { mut run, mill } = file;
            run.out = PathBuf::new();
            assert_eq!(back, File { run, mill }, "{text}");
            assert_eq!(back.run.speed.to_bits(), (0.1f64 + 0.2).to_bits());
        }
    }

    #[test]
    fn the_shipped_configs_load_and_are_their_presets() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/configs");
        for (name, preset) in [
            ("section4.toml", Preset::Section4),
            ("section5.toml", Preset::Section5),
        ] {
            let text = std::fs::read_to_string(dir.join(name)).expect(name);
            let table: toml::Table = toml::from_str(&text).expect(name);
            let mut run: RunOptions = table["run"].clone().try_into().expect(name);
            // The file names no output folder; the example takes `--out` or the default.
            assert_eq!(run.out, PathBuf::new());
            run.out = run.default_out();
            assert_eq!(
                run,
                RunOptions::for_preset(preset),
                "{name}: [run] is not the defaults"
            );
            assert_eq!(run.validate(), Ok(()), "{name}");
            let mill: BallMill = table["mill"].clone().try_into().expect(name);
            assert_eq!(mill, run.mill(), "{name}: [mill] is not the preset's");
        }
    }

    #[test]
    fn unknown_keys_and_bad_names_are_refused_by_name() {
        let good = toml::to_string(&RunOptions::default()).expect("serialise");
        let typo = good.replace("duration", "durration");
        let err = toml::from_str::<RunOptions>(&typo).unwrap_err().to_string();
        assert!(err.contains("durration"), "{err}");
        let bad = good.replace("\"gear6\"", "\"rk4\"");
        let err = toml::from_str::<RunOptions>(&bad).unwrap_err().to_string();
        assert!(err.contains("rk4"), "{err}");
    }
}
