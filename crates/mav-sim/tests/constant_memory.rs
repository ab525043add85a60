//! A run of the Monte Carlo keeps no time history: its memory does not grow with the flight.
//! In its own test binary (one process, one test), so the peak resident set it reads is this
//! test's.

use mav_dynamics::environment::{Dryden, DrydenParameters};
use mav_dynamics::simulation::SimOptions;
use mav_sim::monte_carlo::Setup;

/// The process's peak resident set (`VmHWM` of /proc/self/status), kB.
#[cfg(target_os = "linux")]
fn peak_rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// docs/monte-carlo.md's requirement: with recording off, a run's memory is independent of
/// the flight's length. Measured cheaply: a 1e6 s Dryden horizon is built at once (it once
/// needed 1e8 rows, 4.8 GB, and was refused); then a 200 s run and a 1200 s run (flying on in
/// level flight after the profile, turbulence on) raise the peak resident set by less than
/// 1 MiB between them, where 1000 s more of a time history at 100 Hz would take about 20 MB
/// (a recorded sample is ~200 bytes) and the Dryden series of old 4.8 MB. Wall time: a few
/// seconds in the dev profile; a true 1e6 s flight would take minutes even in release.
#[cfg(target_os = "linux")]
#[test]
fn req_a_run_without_recording_holds_constant_memory() {
    let p = DrydenParameters::low_altitude(100.0, 7.72, 15.0, 0.43);
    let d = Dryden::new(p, 1e6, 0.01, 1).unwrap();
    assert_eq!(d.len(), 100_000_001);
    let run = |duration_s: f64| {
        let mut s = Setup::new(SimOptions {
            duration_s,
            physics_dt_s: 0.01,
            ..Default::default()
        })
        .unwrap();
        s.last_mode = None;
        let o = s.run(1, 0);
        assert!(o.error.is_none(), "{o:?}");
        assert!((o.duration_s - duration_s).abs() < 0.02, "{o:?}");
    };
    run(200.0);
    let before = peak_rss_kb();
    run(1200.0);
    let grown = peak_rss_kb().saturating_sub(before);
    assert!(grown < 1024, "the peak resident set grew by {grown} kB");
}
