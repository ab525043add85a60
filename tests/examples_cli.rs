//! Every example's command line: `--help` prints the usage on stdout and exits 0; an unknown
//! argument is refused with a message on stderr and exit status 2, before any work is done;
//! a closed stdout (`example | head`) ends it quietly; a failure once running is
//! `error: <text>` on stderr (never `Debug` text) and exit status 1.
//! (`cargo test` builds the examples next to the test binaries: `target/<profile>/examples/`.)

use std::path::PathBuf;
use std::process::{Command, Output};

const EXAMPLES: [&str; 17] = [
    "aero_breakdown",
    "altitude_hold",
    "climb",
    "combined_profile",
    "hardware_loop",
    "hil_pitch_test",
    "imu_monitor",
    "kalman_drift",
    "linear_analysis",
    "monte_carlo",
    "pitch_autopilot",
    "servo_test",
    "sitl_profile",
    "transition_corridor",
    "trim_table",
    "turning_flight",
    "vtol_mission",
];

fn example(name: &str) -> PathBuf {
    // target/<profile>/deps/<this test> -> target/<profile>/examples/<name>
    let exe = std::env::current_exe().expect("the test binary's path");
    let dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps")
        .join("examples");
    let path = dir.join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.exists(),
        "{} is not built: run the whole `cargo test` (it builds the examples), or `cargo build \
         --examples` first",
        path.display()
    );
    path
}

fn run(name: &str, args: &[&str]) -> Output {
    Command::new(example(name))
        .args(args)
        .env_remove("CARGO_TARGET_DIR")
        .output()
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn req_every_example_prints_its_usage_on_help() {
    for name in EXAMPLES {
        for flag in ["--help", "-h"] {
            let o = run(name, &[flag]);
            let out = String::from_utf8_lossy(&o.stdout);
            assert_eq!(o.status.code(), Some(0), "{name} {flag}: {o:?}");
            assert!(
                out.to_lowercase().contains("usage"),
                "{name} {flag} printed no usage: {out}"
            );
        }
    }
}

#[test]
fn bad_input_every_example_refuses_an_unknown_argument_with_status_2() {
    for name in EXAMPLES {
        let o = run(name, &["--no-such-option"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {o:?}");
        assert!(
            err.contains("--no-such-option"),
            "{name} did not name the argument: {err}"
        );
        assert!(o.stdout.is_empty(), "{name} started work: {:?}", o.stdout);
    }
}

#[test]
fn bad_input_monte_carlo_validates_its_numbers() {
    for (args, says) in [
        (&["--runs", "0"][..], "--runs must be 1 to 1000000, got 0"),
        (&["--runs", "many"][..], "--runs \"many\""),
        (&["--runs", "-3"][..], "--runs \"-3\""),
        (
            &["--physics-hz", "nan"][..],
            "--physics-hz must be a positive number",
        ),
        (&["--seed", "18446744073709551615"][..], "overflows"),
        (
            &["--airspeed-kp", "nan"][..],
            "--airspeed-kp must be a finite number, got NaN",
        ),
        (
            &["--airspeed-ki", "inf"][..],
            "--airspeed-ki must be a finite number, got inf",
        ),
    ] {
        let o = run("monte_carlo", args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {o:?}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn bad_input_vtol_mission_validates_its_winds_and_seed() {
    for bad in ["1,2", "1,2,x", "nan,0,0", "1,2,3,4"] {
        let o = run("vtol_mission", &["--wind", bad]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad}: {o:?}");
        assert!(
            err.contains("--wind takes three finite speeds N,E,D in m/s"),
            "{bad}: {err}"
        );
        assert!(err.contains(bad), "{bad}: {err}");
    }
    for (args, says) in [
        (&["--winds", "0"][..], "--winds must be 1 to 100000, got 0"),
        (&["--winds", "many"][..], "--winds \"many\""),
        (&["--max-wind", "3"][..], "--max-wind takes two speeds H,V"),
        (
            &["--max-wind", "3,-1"][..],
            "--max-wind takes two speeds H,V",
        ),
        (&["--seed", "-1"][..], "--seed \"-1\""),
        (
            &["--variant", "nope"][..],
            "--variant \"nope\": not one of counter-rotating, wide-stators",
        ),
    ] {
        let o = run("vtol_mission", args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {o:?}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// monte_carlo's progress bar is for a terminal: with stderr a pipe (a log file, CI) it writes
/// no carriage return; its statistics are in words and numbers, never NaN; a shard and the
/// merge of one shard say what they did; a bad shard is refused with its value.
#[test]
fn req_monte_carlo_draws_no_progress_bar_into_a_pipe_and_merges_its_shards() {
    let dir = std::env::temp_dir().join(format!("mav_mc_cli_{}", std::process::id()));
    let out = dir.to_str().unwrap().to_owned();
    let o = run(
        "monte_carlo",
        &[
            "--runs",
            "2",
            "--physics-hz",
            "100",
            "--shard",
            "0/1",
            "--out",
            &out,
        ],
    );
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    assert!(!stderr.contains('\r'), "{stderr:?}");
    assert!(stdout.contains("success (all modes"), "{stdout}");
    assert!(!stdout.contains("NaN"), "{stdout}");
    let runs = dir.join("runs.csv");
    let m = run(
        "monte_carlo",
        &["merge", runs.to_str().unwrap(), "--out", &out],
    );
    assert_eq!(m.status.code(), Some(0), "{m:?}");
    assert!(String::from_utf8_lossy(&m.stdout).contains("2 runs merged from 1 file ("));
    let bad = run("monte_carlo", &["--shard", "4/4"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("shard 4/4"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_sitl_profile_refuses_a_bad_configuration_file() {
    let dir = std::env::temp_dir().join(format!("mav_sitl_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let typo = dir.join("typo.toml");
    std::fs::write(&typo, "[failsafe]\nsilence_sample = 3\n").unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "rate_hz = -100.0\n").unwrap();
    let missing = dir.join("missing.toml");
    for (file, says) in [
        (&typo, "silence_sample"),
        (&bad, "rate_hz = -100"),
        (&missing, "missing.toml"),
    ] {
        let o = run("sitl_profile", &["--config", file.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file:?}: {o:?}");
        assert!(err.contains(says), "{file:?}: {err}");
        assert!(o.stdout.is_empty(), "started work: {:?}", o.stdout);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The marks of Rust `Debug` formatting in text meant for people (`Some(1500.0)`, `None`,
/// `Stats { .. }`, `TimedOut`), if any.
fn debug_text(text: &str) -> Option<&'static str> {
    [
        "Some(",
        "None",
        "Ok(",
        "Err(",
        " { ",
        "TimedOut",
        "BrokenPipe",
    ]
    .into_iter()
    .find(|m| text.contains(m))
}

/// An example that fails once running (its arguments parsed) says `error: ` and what went
/// wrong, with the path and the system's error number, on stderr, in words: no `Debug`
/// shapes (`Error: Custom { .. }`, `Some(..)`, a quoted string), and exits with status 1.
/// Provoked by a shard file that does not exist (monte_carlo's merge) and by an output
/// directory under a plain file (every example that writes creates its directory).
#[test]
fn bad_input_examples_say_a_runtime_error_in_words_with_status_1() {
    let dir = std::env::temp_dir().join(format!("mav_runtime_error_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plain = dir.join("a_file");
    std::fs::write(&plain, "not a directory").unwrap();
    let under_file = plain.join("out");
    let under = under_file.to_str().unwrap();
    let missing = dir.join("runs-0-of-1.csv");
    for (name, args, says) in [
        (
            "monte_carlo",
            vec!["merge", missing.to_str().unwrap()],
            format!(
                "error: {}: No such file or directory (os error 2)",
                missing.display()
            ),
        ),
        (
            "linear_analysis",
            vec!["--out", under],
            format!("error: {under}: Not a directory (os error 20)"),
        ),
        (
            "pitch_autopilot",
            vec!["--out", under],
            format!("error: {under}: Not a directory (os error 20)"),
        ),
        (
            "combined_profile",
            vec!["--out", under],
            format!("error: {under}: Not a directory (os error 20)"),
        ),
    ] {
        let o = run(name, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name} {args:?}: {o:?}");
        assert!(err.contains(&says), "{name} {args:?}: {err}");
        assert!(err.starts_with("error: "), "{name} {args:?}: {err}");
        for shape in ["Error: ", "Custom {", "Os {", "kind:", "Some(", "\""] {
            assert!(!err.contains(shape), "{name} {args:?}: {shape} in {err}");
        }
        assert_eq!(debug_text(&err), None, "{name} {args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The device examples said a bad or missing choice in Rust `Debug` text (`--mode: unknown
/// None`, `--input: unknown Some("x")`): now the option, the value and the choices, in words.
#[test]
fn bad_input_device_examples_name_a_bad_choice_in_words() {
    for (name, args, says) in [
        ("servo_test", &["--simulate", "--mode"][..], "--mode"),
        (
            "servo_test",
            &["--simulate", "--mode", "fast"][..],
            "--mode \"fast\": not one of mini-ssc, pololu",
        ),
        (
            "servo_test",
            &["--simulate", "--input", "joystick"][..],
            "--input \"joystick\": not one of sine, keys",
        ),
        (
            "servo_test",
            &["--simulate", "--rate-hz", "0"][..],
            "--rate-hz must be in (0, 1000], got 0",
        ),
        (
            "imu_monitor",
            &["--simulate", "--parity", "mark"][..],
            "--parity \"mark\": not one of none, even, odd",
        ),
        (
            "imu_monitor",
            &["--simulate", "--stop-bits", "3"][..],
            "--stop-bits \"3\": not one of 1, 2",
        ),
        (
            "imu_monitor",
            &["--simulate", "--accel-sign", "up"][..],
            "--accel-sign \"up\": not one of thesis, specific-force",
        ),
        (
            "imu_monitor",
            &["--simulate", "--start-byte", "0x1FF"][..],
            "--start-byte \"0x1FF\"",
        ),
        (
            "imu_monitor",
            &["--simulate", "--port", "/dev/null"][..],
            "exactly one of",
        ),
    ] {
        let o = run(name, args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name} {args:?}: {o:?}");
        assert!(err.contains(says), "{name} {args:?}: {err}");
        assert_eq!(debug_text(&err), None, "{name} {args:?}: {err}");
        assert!(o.stdout.is_empty(), "{name} {args:?} started work");
    }
}

/// The device examples' state lines (pulses, board state, link statistics) in words and
/// units, never `Debug` text, over a short simulated run.
#[test]
fn req_device_examples_print_their_state_in_words() {
    for (name, args) in [
        ("servo_test", &["--simulate", "--seconds", "0.5"][..]),
        (
            "servo_test",
            &["--simulate", "--seconds", "0.5", "--mode", "pololu"][..],
        ),
        (
            "imu_monitor",
            &["--simulate", "--seconds", "0.5", "--corrupt-every", "7"][..],
        ),
    ] {
        let o = run(name, args);
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{name} {args:?}: {o:?}");
        assert!(out.lines().count() >= 3, "{name} {args:?}: {out}");
        assert_eq!(debug_text(&out), None, "{name} {args:?}: {out}");
        assert!(!out.contains("NaN"), "{name} {args:?}: {out}");
    }
}

/// `example | head`: every example whose stdout is closed by its reader ends quietly (exit
/// status 0, or 141 = killed by SIGPIPE) instead of panicking on the broken pipe (Rust ignores
/// SIGPIPE, so `println!` met EPIPE and panicked with a backtrace). The read end of the pipe
/// is dropped as soon as the process is spawned, before it prints anything.
#[test]
fn bad_input_every_example_ends_quietly_on_a_closed_stdout() {
    use std::process::Stdio;
    let dir = std::env::temp_dir().join(format!("mav_closed_stdout_{}", std::process::id()));
    let out = dir.to_str().unwrap().to_owned();
    let mut failed = Vec::new();
    for name in EXAMPLES {
        let args: &[&str] = match name {
            "aero_breakdown" | "kalman_drift" | "trim_table" => &[],
            "imu_monitor" | "servo_test" => &["--simulate", "--seconds", "0.5"],
            "hardware_loop" => &["--seconds", "0.5"],
            "monte_carlo" => &["--runs", "2", "--out", &out],
            _ => &["--out", &out],
        };
        let mut child = Command::new(example(name))
            .args(args)
            .env_remove("CARGO_TARGET_DIR")
            .env("RUST_BACKTRACE", "1")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        drop(child.stdout.take()); // the reader goes away
        let o = child
            .wait_with_output()
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let err = String::from_utf8_lossy(&o.stderr);
        #[cfg(unix)]
        let by_sigpipe = std::os::unix::process::ExitStatusExt::signal(&o.status) == Some(13);
        #[cfg(not(unix))]
        let by_sigpipe = false;
        let quiet = o.status.code() == Some(0) || o.status.code() == Some(141) || by_sigpipe;
        if !quiet || err.contains("panicked") {
            failed.push(format!("{name} {args:?}: {:?}\n{err}", o.status));
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        failed.is_empty(),
        "{} of {}:\n{}",
        failed.len(),
        EXAMPLES.len(),
        failed.join("\n")
    );
}

/// The tests above run every example: `EXAMPLES` lists every file of `examples/` (an example
/// left out would escape the checks of its command line and of a closed stdout).
#[test]
fn req_every_example_is_listed() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".rs").map(str::to_owned)
        })
        .collect();
    found.sort();
    assert_eq!(found, EXAMPLES);
}
