//! Campaigns split into shards and merged back give the unsharded campaign, byte for byte.

use mav_dynamics::simulation::SimOptions;
use mav_sim::monte_carlo::{
    Outcome, Setup, Shard, merge_results, read_results, summarize, write_results,
};

/// A short campaign (30 s of each run: the climb and the start of the cruise, so the runs end
/// unfinished) keeps the test to seconds in the dev profile; sharding does not care what the
/// runs do.
fn setup() -> Setup {
    Setup::new(SimOptions {
        duration_s: 30.0,
        physics_dt_s: 0.01,
        ..Default::default()
    })
    .unwrap()
}

fn results(setup: &Setup, runs: u64, seed: u64, shard: Shard) -> (String, Vec<Outcome>) {
    let out: Vec<Outcome> = shard.runs(runs).map(|k| setup.run(seed, k)).collect();
    let mut file = Vec::new();
    write_results(&setup.spec_line(runs, seed), shard, &out, &mut file).unwrap();
    (String::from_utf8(file).unwrap(), out)
}

/// The requirement of docs/monte-carlo.md: a campaign of 7 runs flown as 3 shards (runs
/// {0, 3, 6}, {1, 4}, {2, 5}) and merged, in any order of the files, is the same results
/// file as the unsharded campaign, byte for byte, with the same statistics.
#[test]
fn req_three_shards_merge_into_the_unsharded_campaign() {
    let s = setup();
    let (whole, whole_out) = results(&s, 7, 40, Shard::ALL);
    let shards: Vec<String> = (0..3)
        .map(|k| results(&s, 7, 40, Shard::new(k, 3).unwrap()).0)
        .collect();
    assert_eq!(read_results(&shards[0]).unwrap().outcomes.len(), 3);
    let (merged, merged_out) = merge_results(&[&shards[2], &shards[0], &shards[1]]).unwrap();
    assert_eq!(merged, whole);
    // the statistics, from the merged file's rows and from the runs in memory
    let (a, b) = (summarize(&whole_out), summarize(&merged_out));
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(a.runs, 7);
    // the file reads back to the runs (the error text is not in the file)
    let back = read_results(&whole).unwrap().outcomes;
    for (x, y) in back.iter().zip(&whole_out) {
        assert_eq!(
            format!("{x:?}"),
            format!(
                "{:?}",
                Outcome {
                    error: None,
                    ..y.clone()
                }
            )
        );
    }
}

/// Shards of different campaigns, a shard given twice or missing are refused, naming it.
#[test]
fn bad_input_merge_refuses_mismatched_shards() {
    let s = setup();
    let a0 = results(&s, 2, 1, Shard::new(0, 2).unwrap()).0;
    let a1 = results(&s, 2, 1, Shard::new(1, 2).unwrap()).0;
    let b1 = results(&s, 2, 9, Shard::new(1, 2).unwrap()).0;
    let e = |files: &[&str]| merge_results(files).unwrap_err().to_string();
    // seed 1 against seed 9: the message names the one key that differs
    let other = e(&[&a0, &b1]);
    assert!(
        other.contains("file 2 is another campaign: its \"seed=9\", file 1's \"seed=1\""),
        "{other}"
    );
    // a file that is not a results file: its first line quoted and cut at 60 characters
    let junk = format!("{}\n", "x".repeat(500));
    let bad = e(&[&a0, &junk]);
    assert!(bad.contains(&format!("\"{}…\"", "x".repeat(60))), "{bad}");
    assert!(e(&[&a0, &a0]).contains("shard 0/2 is given twice"));
    assert!(e(&[&a0]).contains("shard 1/2 is missing"));
    assert!(e(&[&a0, &a1[..a1.len() / 2]]).contains("file 2"));
    assert!(e(&[]).contains("no results files"));
}

/// A campaign flies the SITL too (`Scenario::Sitl`): the same draw through the software
/// path (its sensors seeded with the run's seed), reproducible, and not the true-state
/// flight: 75 s reach the cruise leg's judged part (the climb takes about 50 s, then 10 s to
/// settle), where the estimator's errors and the servo model give another altitude error.
#[test]
fn req_a_campaign_flies_the_sitl() {
    use mav_sim::monte_carlo::Scenario;
    let mut s = Setup::new(SimOptions {
        duration_s: 75.0,
        physics_dt_s: 0.01,
        ..Default::default()
    })
    .unwrap();
    let truth = s.run(5, 0);
    s.scenario = Scenario::Sitl;
    let (a, b) = (s.run(5, 0), s.run(5, 0));
    assert!(a.error.is_none(), "{a:?}");
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(a.dispersion, truth.dispersion);
    assert!(
        a.altitude_error_m.is_finite() && truth.altitude_error_m.is_finite(),
        "{a:?} {truth:?}"
    );
    assert_ne!(a.altitude_error_m, truth.altitude_error_m);
    // regress: the SITL's cross-track was measured against a track that the flight
    // computer's own course command redefined at every step, and read ~0 (0.007 m at most in
    // 500 runs); measured against the mode's heading through its entry point, as on true
    // states, the same draw is off its track by metres on both paths
    eprintln!(
        "cross-track: sitl {} m, true states {} m",
        a.cross_track_m, truth.cross_track_m
    );
    assert!(
        a.cross_track_m > 0.5 && truth.cross_track_m > 0.5,
        "{a:?} {truth:?}"
    );
    assert!(s.spec_line(1, 5).starts_with("scenario=sitl "));
}
