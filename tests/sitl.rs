//! The combined profile and fault injections through the whole software path (software in the
//! loop, `mav::sim::sitl`): synthetic IMU -> LandMark 10 bytes -> decoder -> flight computer ->
//! Mini SSC II bytes -> simulated board -> servo model -> 6-DOF plant. docs/flight-computer.md
//! and docs/flights.md ("Through the whole software path") give the numbers asserted here.

use mav::dynamics::simulation::SimOptions;
use mav::fcs::{FailsafeCause, SampleVerdict, Status};
use mav::sim::flights::{CombinedProfile, Laws, ProfileMode, fly, profile_trims, thesis_aircraft};
use mav::sim::report::profile_figures;
use mav::sim::sitl::{Fault, SitlFlight, SitlOptions, fly_sitl, write_sitl_csv};

const DT: f64 = 0.01;

fn profile(duration_s: f64, sitl: &SitlOptions) -> SitlFlight<ProfileMode> {
    let aircraft = thesis_aircraft();
    let p = CombinedProfile::new(&aircraft).unwrap();
    let options = SimOptions {
        duration_s,
        physics_dt_s: DT,
        ..Default::default()
    };
    fly_sitl(
        &aircraft,
        &p.start,
        p.modes,
        CombinedProfile::FIRST,
        CombinedProfile::LAST,
        &options,
        &Laws::THESIS,
        sitl,
    )
    .unwrap()
}

/// The set-up of the fault tests: the failsafe holds the level trim open loop (this MAV is
/// stable there: docs/flight-computer.md, "Failsafe positions").
fn with_faults(faults: Vec<Fault>, rearm_at_s: Vec<f64>) -> SitlOptions {
    let mut o = SitlOptions {
        faults,
        rearm_at_s,
        ..Default::default()
    };
    let level = profile_trims(&thesis_aircraft(), 100.0)
        .unwrap()
        .level
        .controls;
    o.fcs.failsafe.surfaces = level.surfaces;
    o.fcs.failsafe.thrust_n = level.thrust_n;
    o
}

fn all_finite(f: &SitlFlight<ProfileMode>) -> bool {
    f.samples.iter().all(|s| {
        let c = s.commanded;
        let a = s.actual;
        [
            c.delta_ht_rad,
            c.delta_vt_rad,
            c.delta_s_rad,
            a.delta_ht_rad,
            a.delta_vt_rad,
            a.delta_s_rad,
            s.thrust_n,
        ]
        .iter()
        .chain(&s.estimated_euler_rad)
        .chain(&s.altitude_m)
        .all(|v| v.is_finite())
    })
}

fn first_failsafe(f: &SitlFlight<ProfileMode>) -> Option<(f64, FailsafeCause)> {
    f.changes.iter().find_map(|c| match c.to {
        Status::Failsafe(cause) => Some((c.t_s, cause)),
        _ => None,
    })
}

/// The combined profile through the full stack holds the claims docs/flights.md asserts for
/// the true-state flight (tests/flights.rs), with the thesis's IMU noise and bias, the servo
/// model and the Mini SSC II's 255 positions. The one tolerance widened: the half-turn radius
/// (circle fit), 10 % of the thesis's 75 m instead of the true-state flight's 2 %, because
/// the quantised vertical tail (0.16 deg a step) sets the turn's sideslip (docs/flights.md).
#[test]
fn req_sitl_combined_profile_holds_the_flight_claims() {
    let f = profile(400.0, &SitlOptions::default());
    let p = profile_figures(&f.flight);
    assert!(
        f.flight.modes.last() == Some(&ProfileMode::Done),
        "every mode flown"
    );
    for (k, e) in p.cruise_altitude_error_m.iter().enumerate() {
        assert!(*e < 1.0, "cruise leg {k}: max |h - h_ref| {e} m");
    }
    let [at_entry, later] = p.reversal_error_rad.map(f64::to_degrees);
    assert!(
        at_entry < 10.0,
        "reversal error at the return entry {at_entry} deg"
    );
    assert!(later < 0.5, "reversal error 10 s later {later} deg");
    assert!(
        (p.turn_radius_m / 75.0 - 1.0).abs() < 0.10,
        "half-turn radius {} m",
        p.turn_radius_m
    );
    // no failsafe, nothing rejected, every output finite
    assert!(first_failsafe(&f).is_none(), "{:?}", f.changes);
    assert_eq!(f.counters.failsafes, 0);
    assert!(all_finite(&f));
    // estimator in the loop: tilt within the 1 deg goal; the heading, aided by the GNSS course
    // (which differs from the heading by the sideslip), within 1.5 deg
    let [roll, pitch, heading] = f.attitude_rms_rad(0.0).map(f64::to_degrees);
    println!("attitude RMS error: roll {roll:.3}, pitch {pitch:.3}, heading {heading:.3} deg");
    assert!(roll < 1.0 && pitch < 1.0, "tilt RMS {roll} / {pitch} deg");
    assert!(heading < 1.5, "heading RMS {heading} deg");
}

/// Two runs with the same seed give identical CSVs (bit for bit); another seed does not.
#[test]
fn req_sitl_is_deterministic() {
    let csv = |seed| {
        let f = profile(
            20.0,
            &SitlOptions {
                seed,
                ..Default::default()
            },
        );
        let mut out = Vec::new();
        write_sitl_csv(&f, &mut out).unwrap();
        mav::sim::report::write_recording_csv(&f.flight.recording, &mut out).unwrap();
        out
    };
    let (a, b, c) = (csv(7), csv(7), csv(8));
    assert!(a.len() > 100_000);
    assert_eq!(a, b, "same seed, same bytes");
    assert_ne!(a, c, "another seed, other noise");
}

/// One NaN sample: rejected and counted, no failsafe, nothing non-finite, and the flight
/// continues as the twin that simply missed that sample (bit for bit after it).
#[test]
fn req_fault_one_nan_sample() {
    let f = profile(
        20.0,
        &with_faults(vec![Fault::NanSample { t_s: 10.0 }], vec![]),
    );
    let k = (10.0 / DT).round() as usize;
    assert_eq!(
        f.samples[k].sample,
        SampleVerdict::Rejected(mav::fcs::Rejection::NonFinite)
    );
    assert_eq!(f.counters.non_finite, 1);
    assert!(first_failsafe(&f).is_none());
    assert!(all_finite(&f));
    // the twin: one frame of silence at the same time (a missing sample)
    let twin = profile(
        20.0,
        &with_faults(
            vec![Fault::Silence {
                from_s: 10.0,
                duration_s: DT,
            }],
            vec![],
        ),
    );
    assert_eq!(twin.samples[k].sample, SampleVerdict::Missing);
    for (a, b) in f.samples.iter().zip(&twin.samples).skip(k) {
        assert_eq!(a.commanded, b.commanded, "t = {}", a.t_s);
    }
}

/// A burst of corrupted bytes: the decoder rejects the frames it touches and resynchronises.
/// 8 bytes (inside one frame) cost at most two samples, fewer than the three of the failsafe:
/// no failsafe. 40 bytes (beyond two frames) cost three or more: FAILSAFE 30 ms after the last
/// good sample, within one step.
#[test]
fn req_fault_corrupted_byte_burst() {
    for (bytes, failsafe) in [(8, false), (40, true)] {
        let f = profile(
            14.0,
            &with_faults(vec![Fault::CorruptBytes { t_s: 10.0, bytes }], vec![]),
        );
        let lost: Vec<f64> = f
            .samples
            .iter()
            .filter(|s| s.t_s > 9.0 && s.sample != SampleVerdict::Accepted)
            .map(|s| s.t_s)
            .collect();
        println!(
            "{bytes} corrupted bytes: samples lost at {lost:?}; decoder {}",
            f.decoder
        );
        assert!(
            f.decoder.checksum_failures + f.decoder.sync_losses > 0,
            "{}",
            f.decoder
        );
        assert!(lost.iter().all(|t| (10.0..10.1).contains(t)), "{lost:?}");
        match first_failsafe(&f) {
            None => {
                assert!(!failsafe, "{bytes} bytes: no failsafe");
                assert!(!lost.is_empty() && lost.len() <= 2, "{lost:?}");
            }
            Some((t_fs, cause)) => {
                assert!(
                    failsafe,
                    "{bytes} bytes: unexpected failsafe {cause} at {t_fs}"
                );
                assert!(lost.len() >= 3, "{lost:?}");
                assert!(
                    (t_fs - (lost[0] - DT + 0.03)).abs() < DT + 1e-9,
                    "at {t_fs}"
                );
                assert!(matches!(cause, FailsafeCause::ImuSilent { .. }));
            }
        }
        assert!(all_finite(&f));
    }
}

/// Silence of 50 ms and of 1 s: FAILSAFE 30 ms after the last sample (within one step),
/// surfaces to the safe positions, nothing non-finite; no recovery without a re-arm, a re-arm
/// before 1 s of health refused, one after accepted.
#[test]
fn req_fault_imu_silence_50_ms_and_1_s() {
    for duration_s in [0.05, 1.0] {
        let from_s = 10.0;
        let back_s = from_s + duration_s;
        // re-arm requests: one too early (0.5 s healthy), one in time (1.2 s)
        let f = profile(
            20.0,
            &with_faults(
                vec![Fault::Silence { from_s, duration_s }],
                vec![back_s + 0.5, back_s + 1.2],
            ),
        );
        let (t_fs, cause) = first_failsafe(&f).expect("failsafe");
        let last_good = from_s - DT;
        assert!(
            t_fs >= last_good + 0.03 - 1e-9 && t_fs <= last_good + 0.03 + DT + 1e-9,
            "{duration_s} s silence: failsafe at {t_fs} s"
        );
        assert!(matches!(cause, FailsafeCause::ImuSilent { .. }), "{cause}");
        let safe = with_faults(vec![], vec![]).fcs.failsafe;
        for s in f
            .samples
            .iter()
            .filter(|s| s.t_s >= t_fs && s.t_s < back_s + 1.2 - 1e-9)
        {
            assert!(matches!(s.status, Status::Failsafe(_)), "t = {}", s.t_s);
            assert_eq!(s.commanded, safe.surfaces, "t = {}", s.t_s);
            assert_eq!(s.thrust_n, safe.thrust_n);
        }
        assert_eq!(f.rearm_refusals.len(), 1);
        assert!(
            f.rearm_refusals[0].1.contains("healthy"),
            "{:?}",
            f.rearm_refusals
        );
        let rearmed = f
            .changes
            .iter()
            .find(|c| c.to == Status::Engaged && c.healthy_s.is_some())
            .expect("re-armed");
        assert!((rearmed.t_s - (back_s + 1.2)).abs() < DT, "{rearmed}");
        assert!(all_finite(&f));
        assert_eq!(f.counters.failsafes, 1);
    }
}

/// A stuck gyro: FAILSAFE on the 25th identical reading (0.24 s after the first), never
/// re-armed while it stays stuck.
#[test]
fn req_fault_stuck_gyro() {
    let f = profile(
        14.0,
        &with_faults(vec![Fault::GyroStuck { from_s: 10.0 }], vec![11.0, 12.0]),
    );
    let (t_fs, cause) = first_failsafe(&f).expect("failsafe");
    assert!((t_fs - 10.24).abs() < 1e-6, "failsafe at {t_fs} s");
    assert_eq!(cause, FailsafeCause::GyroStuck { samples: 25 });
    assert_eq!(
        f.rearm_refusals.len(),
        2,
        "still stuck: both re-arms refused"
    );
    assert!(
        f.samples
            .iter()
            .filter(|s| s.t_s >= t_fs)
            .all(|s| matches!(s.status, Status::Failsafe(_)))
    );
    assert!(all_finite(&f));
}

/// A gyro bias step of 0.05 rad/s on the pitch axis: no failsafe; the estimator follows the
/// new bias; the pitch error peaks at 4.6 deg (asserted < 5) and is below 1 deg from 10 s after
/// the step.
#[test]
fn req_fault_gyro_bias_step() {
    let f = profile(
        30.0,
        &with_faults(
            vec![Fault::GyroBiasStep {
                t_s: 10.0,
                step_rps: [0.0, 0.05, 0.0],
            }],
            vec![],
        ),
    );
    assert!(first_failsafe(&f).is_none(), "{:?}", f.changes);
    let peak = f
        .samples
        .iter()
        .filter(|s| s.t_s >= 10.0)
        .map(|s| (s.estimated_euler_rad[1] - s.true_euler_rad[1]).abs())
        .fold(0.0, f64::max)
        .to_degrees();
    println!("pitch error peak after a 0.05 rad/s bias step: {peak:.3} deg");
    assert!(peak < 5.0, "pitch error peak {peak} deg");
    let late: Vec<f64> = f
        .samples
        .iter()
        .filter(|s| s.t_s >= 20.0)
        .map(|s| (s.estimated_euler_rad[1] - s.true_euler_rad[1]).abs())
        .collect();
    let late_max = late.iter().fold(0.0_f64, |a, b| a.max(*b)).to_degrees();
    assert!(
        late_max < 1.0,
        "pitch error 10 s after the step {late_max} deg"
    );
    assert!(all_finite(&f));
}

/// The SITL and the true-state flight differ only by the software path: with a perfect IMU,
/// perfect air data and GNSS, Pololu mode (0.5 us) and no servo lag the SITL profile flies
/// within 0.5 m of the true-state profile's altitude in the cruise (a check that the path's
/// signs and units are right).
#[test]
fn req_sitl_with_perfect_sensors_flies_the_true_state_profile() {
    let mut o = SitlOptions {
        imu: mav::estimation::ImuErrorModel::default(),
        barometer: mav::estimation::BarometerModel::perfect(100.0),
        pitot: mav::estimation::PitotModel::perfect(100.0),
        gnss: mav::estimation::GnssModel::perfect(5.0),
        ..Default::default()
    };
    o.servo.time_constant_s = 0.0;
    o.servo.rate_limit_per_s = None;
    o.fcs.servos.protocol = mav::fcs::ServoProtocol::Pololu { bank: 0 };
    // a perfect IMU, quantised by the LandMark 10's frame, reads the same gyro words for
    // whole seconds of a steady climb: to the stuck-gyro check that is a stuck gyro (it
    // failed the flight at 39.5 s once the airspeed estimate was filtered); a real gyro's
    // noise never holds still that long
    o.fcs.imu.stuck_samples = 100_000;
    let f = profile(60.0, &o);
    let aircraft = thesis_aircraft();
    let p = CombinedProfile::new(&aircraft).unwrap();
    let truth = fly(
        &aircraft,
        &p.start,
        p.modes,
        CombinedProfile::FIRST,
        CombinedProfile::LAST,
        &SimOptions {
            duration_s: 60.0,
            physics_dt_s: DT,
            ..Default::default()
        },
    )
    .unwrap();
    let worst = f
        .flight
        .recording
        .samples
        .iter()
        .zip(&truth.recording.samples)
        .map(|(a, b)| (a.state.altitude_m() - b.state.altitude_m()).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.5, "altitude differs by up to {worst} m");
}

/// The other flights fly through the full stack too: the climb of thesis sec.8.2 (100 -> 150 m
/// at 1 m/s from t = 40 s) reaches 150 m within 1 m, as on true states (docs/flights.md:
/// 150.01 m at the end), with the bank held (|bank| < 0.05 rad after the first second).
#[test]
fn req_sitl_climb_reaches_the_top() {
    use mav::sim::flights::{ClimbMode, climb_schedule};
    let aircraft = thesis_aircraft();
    let trims = profile_trims(&aircraft, 100.0).unwrap();
    let mut start = trims.level.state;
    start.position_ned = mav::dynamics::frames::Vec3::new(0.0, 0.0, -100.0);
    let options = SimOptions {
        duration_s: 130.0,
        physics_dt_s: DT,
        ..Default::default()
    };
    let f = fly_sitl(
        &aircraft,
        &start,
        climb_schedule(&trims, 100.0, 150.0, 1.0, 40.0),
        ClimbMode::Level,
        None,
        &options,
        &Laws::THESIS,
        &SitlOptions::default(),
    )
    .unwrap();
    let end = f.flight.recording.final_state.altitude_m();
    assert!((end - 150.0).abs() < 1.0, "end altitude {end} m");
    let bank = f
        .samples
        .iter()
        .filter(|s| s.t_s > 1.0)
        .map(|s| s.true_euler_rad[0].abs())
        .fold(0.0, f64::max);
    assert!(bank < 0.05, "max |bank| {bank} rad");
    assert!(first_failsafe_any(&f.changes).is_none());
}

fn first_failsafe_any(changes: &[mav::fcs::StatusChange]) -> Option<f64> {
    changes
        .iter()
        .find(|c| matches!(c.to, Status::Failsafe(_)))
        .map(|c| c.t_s)
}

/// A SITL flight's log replays bit for bit: every servo write of a flight with corrupted
/// bytes, a silence, a refused and an accepted re-arm and a bias step is reproduced by a
/// computer built from the configuration the log carries, fed the logged inputs without any
/// port. The same log replayed with another altitude gain differs (the comparison can fail).
#[test]
fn req_sitl_log_replays_bit_for_bit() {
    use mav::hil::{ComputerIo, LogReader, Record, replay};
    use mav::sim::sitl::flight_computer;
    let mut o = with_faults(
        vec![
            Fault::CorruptBytes { t_s: 5.0, bytes: 8 },
            Fault::Silence {
                from_s: 8.0,
                duration_s: 0.2,
            },
            Fault::GyroBiasStep {
                t_s: 12.0,
                step_rps: [0.0, 0.0, 0.03],
            },
        ],
        vec![8.7, 9.5],
    );
    o.log = true;
    let f = profile(16.0, &o);
    assert_eq!(f.rearm_refusals.len(), 1);
    let log = f.log.as_deref().expect("a log");
    // the configuration the log carries
    let config = LogReader::new(log)
        .unwrap()
        .find_map(|r| match r.unwrap() {
            Record::Config(text) => Some(mav::fcs::FcsConfig::from_toml_str(&text).unwrap()),
            _ => None,
        })
        .expect("a config record");
    assert_eq!(config, o.fcs);
    let aircraft = thesis_aircraft();
    let modes = Laws::THESIS.apply(CombinedProfile::new(&aircraft).unwrap().modes);
    let computer = |c: &mav::fcs::FcsConfig| {
        let fcs = flight_computer(&modes, CombinedProfile::FIRST, &Laws::THESIS, c).unwrap();
        ComputerIo::new(fcs, &o.lm10).unwrap()
    };
    let report = replay(LogReader::new(log).unwrap(), &mut computer(&config)).unwrap();
    println!("replay: {report}");
    assert!(report.identical(), "{report}");
    assert_eq!(report.writes_compared, f.samples.len() as u64);
    assert!(report.summary.unwrap().contains("failsafes"));
    let mut other = config;
    other.gains.altitude = Some(mav::fcs::LoopGains {
        kp: -0.005,
        ki: 0.0,
        kd: -0.005,
    });
    let report = replay(LogReader::new(log).unwrap(), &mut computer(&other)).unwrap();
    assert!(report.mismatches > 0, "{report}");
}
