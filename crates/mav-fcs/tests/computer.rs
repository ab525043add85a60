//! The flight computer on hand-made samples: validity, the failsafe state machine, re-arm,
//! the configuration. The closed-loop flights through the whole software path are in the
//! workspace's tests/sitl.rs.

use mav_control::{Autopilot, FlightMode, Lateral, LoopSet};
use mav_fcs::{
    FailsafeCause, FcsConfig, FcsError, FlightComputer, ImuReading, Inputs, Rejection,
    SampleVerdict, Status,
};
use mav_frames::Controls;

const DT: f64 = 0.01;
const G: f64 = 9.81;

/// The level trim's thrust (thesis Table 3.1), surfaces at 0: enough for these tests.
const TRIM: Controls = Controls {
    thrust_n: 2.1942,
    surfaces: mav_frames::Surfaces {
        delta_ht_rad: 0.0,
        delta_vt_rad: 0.0,
        delta_s_rad: 0.0,
    },
};

/// A computer flying one mode (`mode` sets its loops and references on a mode at [`TRIM`]),
/// its autopilot set up by `setup` (energy control, envelope).
fn computer_with(
    config: &FcsConfig,
    mode: impl FnOnce(FlightMode<u8>) -> FlightMode<u8>,
    setup: impl FnOnce(&mut Autopilot),
) -> FlightComputer<u8> {
    let modes = [mode(FlightMode::new(0u8, TRIM))];
    let mut ap = Autopilot::thesis(TRIM, LoopSet::NONE).unwrap();
    setup(&mut ap);
    FlightComputer::new(config, ap, &modes, 0, Lateral::Heading).unwrap()
}

fn computer(config: &FcsConfig) -> FlightComputer<u8> {
    let loops = LoopSet {
        altitude: true,
        bank: true,
        ..LoopSet::NONE
    };
    computer_with(config, |m| m.with_loops(loops), |_| {})
}

/// Level at rest with a little noise-like variation on the gyro so that it never looks stuck.
fn sample(k: u64) -> ImuReading {
    let jitter = 1e-4 * ((k % 7) as f64 - 3.0);
    ImuReading {
        counter: Some(k as u8),
        gyro_rps: [jitter, -jitter, 0.5 * jitter],
        specific_force_mps2: [0.0, 0.0, -G],
    }
}

fn inputs(k: u64) -> Inputs {
    Inputs {
        imu: Some(sample(k)),
        baro_altitude_m: Some(100.0),
        ..Default::default()
    }
}

fn t(k: u64) -> f64 {
    k as f64 * DT
}

#[test]
fn req_engages_on_the_first_good_sample_and_outputs_are_finite() {
    let mut fcs = computer(&FcsConfig::default());
    let out = fcs.step(0.0, &inputs(0));
    assert_eq!(out.status, Status::Engaged);
    assert_eq!(out.sample, SampleVerdict::Accepted);
    let c = out.status_change.expect("the engagement is reported");
    assert_eq!(
        (c.t_s, c.from, c.to),
        (0.0, Status::Aligning, Status::Engaged)
    );
    for k in 1..200 {
        let out = fcs.step(t(k), &inputs(k));
        assert_eq!(out.status, Status::Engaged);
        let s = out.commands.surfaces;
        for v in [
            out.commands.thrust_n,
            s.delta_ht_rad,
            s.delta_vt_rad,
            s.delta_s_rad,
        ] {
            assert!(v.is_finite());
        }
        // level at rest at the reference: estimate level, altitude 100 m
        assert!(out.estimate.roll_rad.abs() < 1e-3 && out.estimate.pitch_rad.abs() < 1e-3);
        assert!((out.estimate.altitude_m - 100.0).abs() < 1e-3);
    }
}

#[test]
fn req_no_sample_no_baro_stays_aligning_with_safe_outputs() {
    let mut config = FcsConfig::default();
    config.failsafe.thrust_n = 0.7;
    config.failsafe.surfaces.delta_ht_rad = 0.05;
    let mut fcs = computer(&config);
    // IMU but no barometer yet: the altitude loop would be blind
    let out = fcs.step(
        0.0,
        &Inputs {
            imu: Some(sample(0)),
            ..Default::default()
        },
    );
    assert_eq!(out.status, Status::Aligning);
    assert_eq!(out.commands.thrust_n, 0.7);
    assert_eq!(out.commands.surfaces.delta_ht_rad, 0.05);
    let out = fcs.step(t(1), &inputs(1));
    assert_eq!(out.status, Status::Engaged);
}

#[test]
fn bad_input_one_nan_sample_is_rejected_counted_and_changes_nothing() {
    let mut a = computer(&FcsConfig::default());
    let mut b = computer(&FcsConfig::default());
    for k in 0..50 {
        a.step(t(k), &inputs(k));
        b.step(t(k), &inputs(k));
    }
    // a gets a NaN sample at step 50, b gets nothing: both must then continue identically
    let mut bad = inputs(50);
    bad.imu.as_mut().unwrap().gyro_rps[1] = f64::NAN;
    let out_a = a.step(t(50), &bad);
    let out_b = b.step(
        t(50),
        &Inputs {
            baro_altitude_m: Some(100.0),
            ..Default::default()
        },
    );
    assert_eq!(out_a.sample, SampleVerdict::Rejected(Rejection::NonFinite));
    assert_eq!(
        out_a.status,
        Status::Engaged,
        "one bad sample is not a failsafe"
    );
    assert_eq!(a.counters().non_finite, 1);
    assert_eq!(out_a.commands, out_b.commands);
    for k in 51..100 {
        let (x, y) = (a.step(t(k), &inputs(k)), b.step(t(k), &inputs(k)));
        assert_eq!(x.commands, y.commands);
        assert_eq!(x.estimate, y.estimate);
    }
}

#[test]
fn bad_input_out_of_range_and_stale_samples_are_rejected() {
    let mut fcs = computer(&FcsConfig::default());
    fcs.step(0.0, &inputs(0));
    // a saturated gyro: the LandMark 10's full scale, 327.67 deg/s
    let mut s = inputs(1);
    s.imu.as_mut().unwrap().gyro_rps[2] = 327.67_f64.to_radians();
    assert_eq!(
        fcs.step(t(1), &s).sample,
        SampleVerdict::Rejected(Rejection::OutOfRange)
    );
    // the same frame counter as the last accepted sample (0): a repeated frame
    let mut s = inputs(2);
    s.imu.as_mut().unwrap().counter = Some(0);
    assert_eq!(
        fcs.step(t(2), &s).sample,
        SampleVerdict::Rejected(Rejection::Stale)
    );
    let c = fcs.counters();
    assert_eq!((c.out_of_range, c.stale, c.accepted), (1, 1, 1));
}

#[test]
fn req_silence_of_three_samples_is_failsafe_on_the_third_and_rearm_needs_health() {
    let mut config = FcsConfig::default();
    config.failsafe.thrust_n = 0.3;
    let mut fcs = computer(&config);
    for k in 0..100 {
        fcs.step(t(k), &inputs(k));
    }
    // the last good sample was at t(99); t(100), t(101) silent: still engaged
    let silent = Inputs {
        baro_altitude_m: Some(100.0),
        ..Default::default()
    };
    assert_eq!(fcs.step(t(100), &silent).status, Status::Engaged);
    assert_eq!(fcs.step(t(101), &silent).status, Status::Engaged);
    let out = fcs.step(t(102), &silent);
    match out.status {
        Status::Failsafe(FailsafeCause::ImuSilent { silent_s }) => {
            assert!((silent_s - 0.03).abs() < 1e-9, "silent for {silent_s} s");
        }
        other => panic!("expected FAILSAFE after 30 ms of silence, got {other}"),
    }
    let change = out.status_change.expect("reported");
    assert!((change.t_s - t(102)).abs() < 1e-12);
    assert_eq!(out.commands.thrust_n, 0.3);
    assert_eq!(out.commands.surfaces, config.failsafe.surfaces);
    // the sensor comes back: still FAILSAFE until re-armed, and the re-arm needs 1 s healthy
    for k in 103..153 {
        let out = fcs.step(t(k), &inputs(k));
        assert!(matches!(out.status, Status::Failsafe(_)));
    }
    match fcs.rearm(t(152)) {
        Err(FcsError::RearmRefused {
            healthy_s,
            needed_s,
        }) => {
            assert!(
                (healthy_s - 0.49).abs() < 1e-9 && needed_s == 1.0,
                "{healthy_s}"
            );
        }
        other => panic!("a re-arm after 0.49 s must be refused, got {other:?}"),
    }
    for k in 153..203 {
        fcs.step(t(k), &inputs(k));
    }
    let change = fcs.rearm(t(203)).expect("healthy for 1 s");
    assert_eq!(change.to, Status::Engaged);
    assert!(change.healthy_s.unwrap() >= 1.0);
    let out = fcs.step(t(203), &inputs(203));
    assert_eq!(out.status, Status::Engaged);
    assert_eq!(fcs.counters().failsafes, 1);
    assert!(matches!(fcs.rearm(t(204)), Err(FcsError::NotInFailsafe)));
}

#[test]
fn req_stuck_gyro_is_failsafe_after_the_configured_samples() {
    let mut fcs = computer(&FcsConfig::default());
    for k in 0..20 {
        fcs.step(t(k), &inputs(k));
    }
    let stuck = sample(20).gyro_rps;
    let mut failsafe_at = None;
    for k in 20..80 {
        let mut s = inputs(k);
        s.imu.as_mut().unwrap().gyro_rps = stuck;
        let out = fcs.step(t(k), &s);
        if let Status::Failsafe(FailsafeCause::GyroStuck { samples }) = out.status {
            assert_eq!(samples, 25);
            failsafe_at.get_or_insert(k);
        }
    }
    // the 25th identical reading (k = 44) is the first rejected as stuck
    assert_eq!(failsafe_at, Some(44));
}

#[test]
fn req_servo_positions_follow_the_calibration() {
    let mut fcs = computer(&FcsConfig::default());
    let out = fcs.step(0.0, &inputs(0));
    // Mini SSC II, narrow range (1000-2000 us over positions 0-254)
    for o in &out.servos.outputs {
        assert!(o.pulse_us >= 1000.0 && o.pulse_us <= 2000.0);
    }
    let mut buf = [0u8; mav_fcs::servo::MAX_SERVO_BYTES];
    let n = out.servos.encode(&mut buf).unwrap();
    assert_eq!(n, 9, "three 3-byte Mini SSC II commands");
    assert_eq!([buf[0], buf[3], buf[6]], [0xFF; 3]);
}

#[test]
fn bad_input_config_names_the_field_and_value() {
    type Spoil = fn(&mut FcsConfig);
    let cases: [(&str, Spoil); 6] = [
        ("rate_hz", |c| c.rate_hz = 0.0),
        ("failsafe.silence_samples", |c| {
            c.failsafe.silence_samples = 0
        }),
        ("failsafe.thrust_n", |c| c.failsafe.thrust_n = f64::NAN),
        ("estimator.max_attitude_std_rad", |c| {
            c.estimator.max_attitude_std_rad = -1.0
        }),
        ("imu.gyro_range_rps", |c| {
            c.imu.gyro_range_rps = f64::INFINITY
        }),
        ("servos.*.channel", |c| c.servos.delta_vt.channel = 0),
    ];
    for (field, spoil) in cases {
        let mut c = FcsConfig::default();
        spoil(&mut c);
        match c.validate() {
            Err(e @ FcsError::InvalidConfig { name, .. }) => {
                assert_eq!(name, field);
                assert!(e.to_string().contains(field), "{e}");
            }
            other => panic!("{field}: expected InvalidConfig, got {other:?}"),
        }
    }
    let mut c = FcsConfig::default();
    c.servos.delta_s.min_us = 100.0;
    assert!(matches!(c.validate(), Err(FcsError::Servo(_))));
}

#[test]
fn req_toml_config_loads_validates_and_rejects_unknown_fields() {
    let text = r#"
rate_hz = 100.0
[failsafe]
silence_samples = 5
thrust_n = 1.0
surfaces = { delta_ht_rad = -0.05, delta_vt_rad = 0.0, delta_s_rad = 0.0 }
[estimator]
kind = "thesis_pitch"
[servos.delta_s]
channel = 5
reversed = true
[gains.altitude]
kp = -0.004
ki = 0.0
kd = -0.005
[limits]
thrust_n = { min = 0.5, max = 4.0 }
"#;
    let c = FcsConfig::from_toml_str(text).unwrap();
    assert_eq!(c.failsafe.silence_samples, 5);
    assert_eq!(c.failsafe.surfaces.delta_ht_rad, -0.05);
    assert_eq!(c.estimator.kind, mav_fcs::EstimatorKind::ThesisPitch);
    assert_eq!(c.servos.delta_s.channel, 5);
    assert!(c.servos.delta_s.reversed);
    assert_eq!(c.gains.altitude.unwrap().kd, -0.005);
    assert_eq!(c.limits.thrust_n.unwrap().max, 4.0);
    let e =
        FcsConfig::from_toml_str("[limits]\nthrust_n = { min = 5.0, max = 1.0 }\n").unwrap_err();
    assert!(
        matches!(
            e,
            FcsError::InvalidConfig {
                name: "limits.thrust_n",
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(
        c.imu,
        FcsConfig::default().imu,
        "what is not given keeps its default"
    );
    // a typo is an error, not a silently ignored field
    let e = FcsConfig::from_toml_str("[failsafe]\nsilence_sample = 5\n").unwrap_err();
    assert!(e.to_string().contains("silence_sample"), "{e}");
    // and a parsed but invalid value is caught by validate
    let e = FcsConfig::from_toml_str("rate_hz = -1.0\n").unwrap_err();
    assert!(matches!(
        e,
        FcsError::InvalidConfig {
            name: "rate_hz",
            ..
        }
    ));
}

#[test]
fn req_configured_limits_clamp_the_commands() {
    let mut config = FcsConfig::default();
    config.limits.thrust_n = Some(mav_fcs::Range { min: 0.0, max: 1.0 });
    let mut fcs = computer(&config);
    // the trim thrust is 2.1942 N: clamped to the configured 1 N
    let out = fcs.step(0.0, &inputs(0));
    assert_eq!(out.status, Status::Engaged);
    assert_eq!(out.commands.thrust_n, 1.0);
}

#[test]
fn req_thesis_pitch_estimator_flies_level_too() {
    let mut config = FcsConfig::default();
    config.estimator.kind = mav_fcs::EstimatorKind::ThesisPitch;
    let mut fcs = computer(&config);
    for k in 0..300 {
        let out = fcs.step(t(k), &inputs(k));
        assert_eq!(out.status, Status::Engaged);
        assert!(out.estimate.pitch_rad.abs() < 1e-3 && out.estimate.roll_rad.abs() < 1e-3);
    }
}

#[test]
fn req_without_a_barometer_when_configured_so() {
    let mut config = FcsConfig::default();
    // required (default): an IMU alone does not engage
    let mut fcs = computer(&config);
    let imu_only = Inputs {
        imu: Some(sample(0)),
        ..Default::default()
    };
    assert_eq!(fcs.step(0.0, &imu_only).status, Status::Aligning);
    config.air_data.require_baro = false;
    let mut fcs = computer(&config);
    assert_eq!(fcs.step(0.0, &imu_only).status, Status::Engaged);
    for k in 1..100 {
        let out = fcs.step(
            t(k),
            &Inputs {
                imu: Some(sample(k)),
                ..Default::default()
            },
        );
        assert_eq!(out.status, Status::Engaged, "no altitude-lost failsafe");
    }
}

/// The energy control flies the estimated pitch, so the computer keeps it on standby (the
/// separate altitude and airspeed loops in its place) until the estimate has settled:
/// `estimator.settle_s` after the alignment and a tilt standard deviation within
/// `estimator.settled_attitude_std_rad`; then it stays settled (no toggling on the filter's
/// noise) until the next alignment.
#[test]
fn req_energy_control_waits_for_a_settled_estimate() {
    use mav_control::{EnergyConfig, Tecs};
    let loops = LoopSet {
        energy: true,
        bank: true,
        ..LoopSet::NONE
    };
    let config = FcsConfig::default();
    let settle_s = config.estimator.settle_s;
    let mut fcs = computer_with(
        &config,
        |m| m.with_loops(loops),
        |ap| ap.set_energy_control(Tecs::new(EnergyConfig::for_weight(4.5)).unwrap()),
    );
    let mut handed_over_at = None;
    for k in 0..1000 {
        let input = Inputs {
            airspeed_mps: Some(15.0),
            ..inputs(k)
        };
        let out = fcs.step(t(k), &input);
        assert_eq!(out.status, Status::Engaged);
        let standby = fcs.scheduler().autopilot().energy_standby();
        assert_eq!(standby, !fcs.estimate_settled());
        if !standby && handed_over_at.is_none() {
            handed_over_at = Some(t(k));
        }
        if handed_over_at.is_some() {
            assert!(!standby, "settled stays settled (t = {} s)", t(k));
        }
    }
    let t_h = handed_over_at.expect("the estimate settles at rest");
    // aligned at t = 0: not before settle_s, and at rest the tilt deviation is small by then
    assert!(
        (settle_s - 1e-9..settle_s + 0.5).contains(&t_h),
        "handed over at {t_h} s"
    );
}

/// The airspeed estimate is a complementary filter of the pitot and the body-x
/// acceleration (docs/flight-computer.md): on consistent data (level, an accelerometer
/// reading a constant 0.5 m/s² along x, a pitot reading V₀ + a t) it converges to the true
/// airspeed and its rate to a; on a pitot with white noise of 0.2 m/s (the SITL's) the rate
/// stays far quieter than the differentiated pitot.
#[test]
fn req_airspeed_filter_follows_an_acceleration_and_quietens_the_pitot() {
    let a = 0.5;
    let run = |noise: f64| {
        let mut fcs = computer(&FcsConfig::default());
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut rates = Vec::new();
        let mut last = None;
        for k in 0..3000u64 {
            let tk = t(k);
            let imu = ImuReading {
                specific_force_mps2: [a, 0.0, -G],
                ..sample(k)
            };
            // 50 Hz pitot; uniform noise of standard deviation `noise` (width √12 σ)
            let pitot = (k % 2 == 0).then(|| 15.0 + a * tk + noise * 12f64.sqrt() * uniform());
            let out = fcs.step(
                tk,
                &Inputs {
                    imu: Some(imu),
                    airspeed_mps: pitot,
                    baro_altitude_m: Some(100.0),
                    ..Default::default()
                },
            );
            if tk >= 20.0 {
                rates.push(out.estimate.airspeed_rate_mps2);
            }
            last = Some((tk, out.estimate));
        }
        let (tk, e) = last.unwrap();
        (e.airspeed_mps - (15.0 + a * tk), rates)
    };
    let (err, rates) = run(0.0);
    // consistent data: the filter's steady state is exact (round-off over 3000 steps); the
    // rate within 1e-3 m/s²: the samples' gyro jitter (1e-4 rad/s) moves the tilt estimate,
    // and a constant x-acceleration reads as a pitch of atan(a / g) to the tilt filter, whose
    // share of g the bias term then carries
    assert!(err.abs() < 1e-6, "airspeed error {err} m/s");
    assert!(
        rates.iter().all(|r| (r - a).abs() < 1e-3),
        "rate {:?}",
        &rates[..3]
    );
    let (_, rates) = run(0.2);
    let n = rates.len() as f64;
    let mean = rates.iter().sum::<f64>() / n;
    let sd = (rates.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n).sqrt();
    // the pitot differenced at 50 Hz: 0.2 √2 / 0.02 = 14 m/s²; the filter (ω = 1 rad/s):
    // about σ √(ω³ dt_p) ≈ 0.03 m/s²; 0.1 leaves room for the uniform draw
    assert!(sd < 0.1, "rate standard deviation {sd} m/s²");
    assert!((mean - a).abs() < 0.05, "rate mean {mean} m/s²");
}

/// The computer reports what the envelope protections did, step by step: a bank reference
/// beyond the envelope's bank limit is clipped and says so once ENGAGED, and not before.
#[test]
fn req_output_reports_the_envelope_protections() {
    use mav_control::{Envelope, References};
    let loops = LoopSet {
        bank: true,
        ..LoopSet::NONE
    };
    let mut fcs = computer_with(
        &FcsConfig::default(),
        |m| {
            m.with_loops(loops).with_references(References {
                bank_rad: 2.0 * Envelope::THESIS_MAV.bank_max_rad,
                ..Default::default()
            })
        },
        |ap| ap.set_envelope(Some(Envelope::THESIS_MAV)).unwrap(),
    );
    let first = fcs.step(0.0, &Inputs::default());
    assert_eq!(first.status, Status::Aligning);
    assert!(!first.protections.bank_limited);
    let out = fcs.step(t(1), &inputs(1));
    assert_eq!(out.status, Status::Engaged);
    assert!(out.protections.bank_limited, "{:?}", out.protections);
}
