//! The `ball_mill` example's option parsing, including bad options.

use grist::analysis::ChainTopology;
use grist::assemblies::ball_mill::options::{parse, Command, IntegratorChoice, OptionsError};
use grist::assemblies::ball_mill::Preset;
use std::path::PathBuf;

fn run(args: &[&str]) -> grist::assemblies::ball_mill::options::RunOptions {
    match parse(args) {
        Ok(Command::Run(o)) => o,
        other => panic!("expected a run for {args:?}, got {other:?}"),
    }
}

#[test]
fn defaults_are_the_section4_mill_with_breakage() {
    let o = run(&[]);
    assert_eq!(o.preset, Preset::Section4);
    assert_eq!(o.speed, 0.64);
    assert!(o.breakage);
    assert_eq!(o.integrator, IntegratorChoice::Gear6);
    assert_eq!(o.chains, ChainTopology::Linear);
    assert_eq!(o.seed, 1);
    assert!(o.duration > 0.0 && o.relax > 0.0);
    assert_eq!(
        o.strength,
        grist::assemblies::ball_mill::DEFAULT_FRACTURE_FORCE
    );
    // Outputs go under target/, never into the source tree.
    assert!(o.out.starts_with("target"));
    assert_eq!(o.out, PathBuf::from("target/ball_mill/section4-0.64nc-s1"));
}

#[test]
fn every_option_is_read() {
    let o = run(&[
        "--preset",
        "section5",
        "--speed",
        "1.21",
        "--duration=2.5",
        "--relax",
        "0",
        "--seed",
        "42",
        "--out",
        "/tmp/mill",
        "--integrator",
        "verlet",
        "--snapshots",
        "0",
        "--strength",
        "2e4",
        "--chains",
        "network",
    ]);
    assert_eq!(o.preset, Preset::Section5);
    assert_eq!(o.speed, 1.21);
    assert_eq!(o.duration, 2.5);
    assert_eq!(o.relax, 0.0);
    assert_eq!(o.seed, 42);
    assert_eq!(o.out, PathBuf::from("/tmp/mill"));
    assert_eq!(o.integrator, IntegratorChoice::Verlet);
    assert_eq!(o.snapshots, 0);
    assert_eq!(o.strength, 2e4);
    assert_eq!(o.chains, ChainTopology::Network);
    assert_eq!(run(&["--chains=linear"]).chains, ChainTopology::Linear);
    // Section 5 has no breakage unless asked for.
    assert!(!o.breakage);
    assert!(run(&["--preset", "5", "--breakage", "on"]).breakage);
    assert!(!run(&["--breakage", "off"]).breakage);
    assert_eq!(
        run(&["--integrator", "euler"]).integrator,
        IntegratorChoice::Euler
    );
}

#[test]
fn help_wins() {
    assert_eq!(parse(["--help"]), Ok(Command::Help));
    assert_eq!(parse(["--speed", "0.5", "-h"]), Ok(Command::Help));
}

#[test]
fn bad_options_name_what_is_wrong() {
    let cases: &[(&[&str], &str)] = &[
        (&["--sped", "0.5"], "--sped"),
        (&["--speed"], "--speed"),
        (&["--speed", "--seed", "3"], "--speed"),
        (&["--speed", "fast"], "fast"),
        (&["--speed", "-1"], "-1"),
        (&["--speed", "0"], "--speed"),
        (&["--speed", "NaN"], "NaN"),
        (&["--duration", "inf"], "--duration"),
        (&["--preset", "section6"], "section6"),
        (&["--breakage", "maybe"], "maybe"),
        (&["--seed", "-3"], "--seed"),
        (&["--integrator", "rk4"], "rk4"),
        (&["--snapshots", "many"], "--snapshots"),
        (&["--strength", "0"], "--strength"),
        (&["--chains", "tree"], "tree"),
        (&["--out="], "--out"),
        (&["positional"], "positional"),
    ];
    for (args, named) in cases {
        let err = parse(args.iter()).expect_err(&format!("{args:?} accepted"));
        let msg = err.to_string();
        assert!(
            msg.contains(named),
            "{args:?}: message {msg:?} does not name {named}"
        );
    }
    assert!(matches!(parse(["--x"]), Err(OptionsError::Unknown(_))));
    assert!(matches!(
        parse(["--seed"]),
        Err(OptionsError::MissingValue(_))
    ));
}

#[test]
fn checkpoint_options_are_read_and_bad_ones_named() {
    let o = run(&[]);
    assert_eq!((o.checkpoint_every, o.resume), (None, None));
    let o = run(&["--checkpoint-every", "0.05", "--resume=target/mill.ckpt"]);
    assert_eq!(o.checkpoint_every, Some(0.05));
    assert_eq!(o.resume, Some(PathBuf::from("target/mill.ckpt")));
    for (args, named) in [
        (&["--checkpoint-every", "0"][..], "--checkpoint-every"),
        (&["--checkpoint-every", "-1"][..], "-1"),
        (&["--checkpoint-every", "soon"][..], "soon"),
        (&["--checkpoint-every"][..], "--checkpoint-every"),
        (&["--resume="][..], "--resume"),
        (&["--resume"][..], "--resume"),
    ] {
        let msg = parse(args.iter())
            .expect_err(&format!("{args:?} accepted"))
            .to_string();
        assert!(
            msg.contains(named),
            "{args:?}: {msg:?} does not name {named}"
        );
    }
}
