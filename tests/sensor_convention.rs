//! One sensor sign convention from the attitude to the estimator, end to end:
//!
//! ```text
//! attitude θ → specific force f (first principles, and SyntheticImu) → SimulatedLm10 frames
//!   → bytes → Decoder → Lm10Sample → ImuSample → tilt / AttitudeEstimator → θ̂
//! ```
//!
//! The convention (crate READMEs of `mav-hal-landmark10` and `mav-estimation`): the
//! accelerometer reports the **specific force, body axes (x forward, y right, z down), −g on z
//! at rest**, `f = C_bn (a − g_ned)` with `g_ned = [0, 0, +9.81]` m/s². Thesis eq 5.1 writes
//! the reading as `D [0, 0, g]ᵀ = −f`. The decoder used to report that thesis sign while the
//! estimator expects `f`; wired together, the pitch flipped (`θ − 180°` from the full-range
//! tilt, `−θ` from the thesis's asin formula). These tests fail if either side changes sign.
//!
//! Tolerances come from the quantisation of the frame (default LSBs 0.001 g and 0.01 °/s):
//! each decoded axis is within half an LSB of the value encoded, and at rest the gyro reads
//! exactly 0 counts.

use mav::estimation::tilt::{pitch_full_range_rad, pitch_thesis_rad};
use mav::estimation::{
    AttitudeEstimator, AttitudeOptions, EulerWaypoint, GRAVITY_MPS2, ImuErrorModel, ImuSample,
    ScriptedAttitude, SyntheticImu, Trajectory,
};
use mav::hal_landmark10::{AccelSign, Config, Decoder, Lm10Sample, Motion, SimulatedLm10};
use std::f64::consts::PI;

/// The pitch angles of the check (rotation about body y from level, roll 0, at rest); the
/// thesis measured its noise at 0, 45 and 90° and moved the IMU to 120° (Fig 5.7).
const PITCHES_DEG: [f64; 4] = [0.0, 45.0, 90.0, 120.0];
/// Gravity of the motion, the estimator and the thesis (eqs 5.1–5.4 write 9.81), m/s².
const G: f64 = GRAVITY_MPS2;
/// Frame rate of the LandMark 10 (thesis ch. 5 sec. 1), Hz.
const RATE_HZ: f64 = 100.0;
/// Frames per static run: 2 s at 100 Hz.
const FRAMES: usize = 200;

/// Half an accelerometer LSB, m/s² (0.001 g per count, 1 g = `g_mps2` of the config).
fn half_accel_lsb_mps2(cfg: &Config) -> f64 {
    0.5 * cfg.accel_mps2_per_count()
}

/// Half a gyro LSB, rad/s (0.01 °/s per count).
fn half_gyro_lsb_rps(cfg: &Config) -> f64 {
    0.5 * cfg.gyro_rps_per_count()
}

/// Tolerance of any pitch computed from the direction of the decoded specific force.
///
/// For a rotation about body y the true force `[g sinθ, 0, −g cosθ]` has no y component, so y
/// encodes to exactly 0 counts; x and z are each within half an LSB `h`. The decoded vector is
/// therefore within `√2 h` of the true one, whose length is `g`, and its direction within
/// `asin(√2 h / g)`: 7.07e-4 rad (0.041°) at the default LSB. Plus 1e-12 rad of rounding.
fn tilt_tolerance_rad(cfg: &Config) -> f64 {
    (2f64.sqrt() * half_accel_lsb_mps2(cfg) / G).asin() + 1e-12
}

/// Tolerance of the thesis's `asin(f_x / g)` at `theta`: the worst of `asin(sin θ ± h/g)`
/// against `asin(sin θ)` (`h` half an LSB, the ratio clamped to ±1 as the thesis's rule
/// `|f_x| > g → ±90°` does). `asin` is flat at 90°, so there the bound is `acos(1 − h/g)`
/// ≈ `√(2h/g)`: 0.0316 rad (1.8°), against 5e-4 rad at 0° and 7.1e-4 rad at 45°.
fn thesis_asin_tolerance_rad(cfg: &Config, theta: f64) -> f64 {
    let e = half_accel_lsb_mps2(cfg) / G;
    let s = theta.sin();
    let folded = s.asin();
    let up = (s + e).min(1.0).asin() - folded;
    let down = folded - (s - e).max(-1.0).asin();
    up.max(down) + 1e-12
}

/// Angle difference wrapped into (−π, π].
fn wrapped(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI { w + 2.0 * PI } else { w }
}

/// The specific force at rest for a rotation `theta` about body y from level, from first
/// principles: `f = C_bn (a − g_ned)`, `a = 0`, `g_ned = [0, 0, g]`, with `C_bn = Ry(θ)ᵀ`
/// the NED → body rotation (its rows are the body axes in NED).
fn specific_force_at_rest(theta: f64) -> [f64; 3] {
    let (s, c) = theta.sin_cos();
    let c_bn = [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]];
    let a_ned = [0.0; 3];
    let g_ned = [0.0, 0.0, G];
    let d = [
        a_ned[0] - g_ned[0],
        a_ned[1] - g_ned[1],
        a_ned[2] - g_ned[2],
    ];
    c_bn.map(|row| row[0] * d[0] + row[1] * d[1] + row[2] * d[2])
}

/// The same through `mav-estimation`'s synthetic IMU (a perfect one: no bias, no noise).
fn synthetic_imu_at_rest(theta_deg: f64) -> ([f64; 3], [f64; 3]) {
    let script = [EulerWaypoint::deg(0.0, 0.0, theta_deg, 0.0)];
    let traj = ScriptedAttitude::new(&script).unwrap();
    let mut imu = SyntheticImu::new(traj, ImuErrorModel::default(), 1.0 / RATE_HZ, 1).unwrap();
    let r = imu.next_record();
    let (f, w) = (r.sample.specific_force_mps2, r.sample.gyro_rps);
    ([f.x, f.y, f.z], [w.x, w.y, w.z])
}

/// What a LandMark 10 at rest sends, built here from the frame layout and not by the driver:
/// start byte 0x3E (thesis ch. 5 sec. 1), counter, gyro x y z, accel x y z, temperature
/// (int16 little-endian; 0.01 °/s, 0.001 g, 0.01 °C per count), status, and a checksum that
/// makes the 18 bytes sum to 0 mod 256. The accelerometer counts carry the thesis eq 5.1 sign,
/// `acc_thesis = −f` (+1000 counts on z level and at rest), with 1 g = 9.80665 m/s².
fn device_bytes_at_rest(f: [f64; 3], frames: usize) -> Vec<u8> {
    let counts = f.map(|v| (-v / (0.001 * 9.80665)).round() as i16);
    let mut out = Vec::new();
    for k in 0..frames {
        let mut frame = vec![0x3E, k as u8];
        for word in [0, 0, 0, counts[0], counts[1], counts[2], 2500i16] {
            frame.extend_from_slice(&word.to_le_bytes());
        }
        frame.push(0); // status
        let sum = frame.iter().fold(0u8, |a, &b| a.wrapping_add(b));
        frame.push(sum.wrapping_neg());
        out.extend_from_slice(&frame);
    }
    out
}

/// `frames` simulator frames of a motion held constant, as bytes on the wire.
fn wire_bytes(cfg: &Config, motion: Motion, frames: usize) -> Vec<u8> {
    let mut sim = SimulatedLm10::new(cfg, move |_t: f64| motion)
        .unwrap()
        .with_rate_hz(RATE_HZ)
        .unwrap();
    (0..frames).flat_map(|_| sim.next_frame()).collect()
}

/// Every sample the decoder emits for `bytes`, in one-byte-to-37-byte chunks (any split gives
/// the same samples; a stream is not one slice on a real port).
fn decode(cfg: &Config, bytes: &[u8]) -> Vec<Lm10Sample> {
    let mut dec = Decoder::new(cfg).unwrap();
    let mut out = Vec::new();
    let mut rest = bytes;
    let mut n = 1;
    while !rest.is_empty() {
        let (chunk, tail) = rest.split_at(n.min(rest.len()));
        dec.feed(chunk, |item| out.push(item.expect("clean stream")));
        rest = tail;
        n = n % 37 + 1;
    }
    out
}

fn to_imu(s: &Lm10Sample) -> ImuSample {
    ImuSample {
        gyro_rps: s.rate_body_rps.into(),
        specific_force_mps2: s.accel_body_mps2.into(),
    }
}

fn at_rest(accel_body_mps2: [f64; 3]) -> Motion {
    Motion {
        rate_body_rps: [0.0; 3],
        accel_body_mps2,
        temperature_c: 25.0,
    }
}

/// Pitch of an estimated attitude over the full circle: the body x axis in NED is
/// `[cos θ, 0, −sin θ]` for a rotation θ about body y (heading 0).
fn full_range_pitch_of(est: &AttitudeEstimator) -> f64 {
    let x_ned = est.attitude().transform_vector(&[1.0, 0.0, 0.0].into());
    (-x_ned.z).atan2(x_ned.x)
}

#[test]
fn analytic_specific_force_from_first_principles_matches_the_synthetic_imu() {
    for theta_deg in PITCHES_DEG {
        let f = specific_force_at_rest(theta_deg.to_radians());
        let (f_imu, w_imu) = synthetic_imu_at_rest(theta_deg);
        for i in 0..3 {
            // Two evaluations of the same rotation: rounding only.
            assert!(
                (f[i] - f_imu[i]).abs() < 1e-12,
                "{theta_deg}°: {f:?} vs {f_imu:?}"
            );
            assert_eq!(w_imu[i], 0.0);
        }
        // The convention itself: −g on z level, +g on x nose up at 90°.
        if theta_deg == 0.0 {
            assert_eq!(f, [0.0, 0.0, -G]);
        }
        if theta_deg == 90.0 {
            assert!((f[0] - G).abs() < 1e-12 && f[2].abs() < 1e-12);
        }
    }
}

/// The regression test of the sign flip: at 0, 45, 90 and 120° of pitch, the decoded samples
/// fed to `mav-estimation` give back the pitch, through the full-range accelerometer tilt and
/// through the quaternion attitude estimator.
#[test]
fn regress_decoded_imu_feeds_the_estimator_pitch_at_0_45_90_120_deg() {
    let cfg = Config::default();
    let tol_tilt = tilt_tolerance_rad(&cfg);
    // The estimator: its tilt at rest is the accelerometer's (tol_tilt), plus what a gyro
    // error of up to half an LSB could integrate to over the run (here the gyro reads exactly
    // 0 counts, so that term is a margin, 1.7e-4 rad over 2 s).
    let tol_estimator = tol_tilt + half_gyro_lsb_rps(&cfg) * FRAMES as f64 / RATE_HZ;
    for theta_deg in PITCHES_DEG {
        let theta = theta_deg.to_radians();
        let f = specific_force_at_rest(theta);
        let bytes = wire_bytes(&cfg, at_rest(f), FRAMES);
        // The synthetic IMU's route puts the same bytes on the wire.
        let (f_imu, w_imu) = synthetic_imu_at_rest(theta_deg);
        let via_imu = Motion {
            rate_body_rps: w_imu,
            ..at_rest(f_imu)
        };
        let imu_bytes = wire_bytes(&cfg, via_imu, FRAMES);
        assert!(
            imu_bytes == bytes,
            "{theta_deg}°: frame 0 {:02x?} vs {:02x?}",
            &imu_bytes[..18],
            &bytes[..18]
        );
        // And they are what the device would send (the thesis eq 5.1 sign on the wire).
        let device = device_bytes_at_rest(f, FRAMES);
        assert!(
            device == bytes,
            "{theta_deg}°: device frame 0 {:02x?}, simulator {:02x?}",
            &device[..18],
            &bytes[..18]
        );

        let samples = decode(&cfg, &bytes);
        assert_eq!(samples.len(), FRAMES);
        for s in &samples {
            let pitch = pitch_full_range_rad(&s.accel_body_mps2.into());
            let err = wrapped(pitch - theta);
            assert!(
                err.abs() <= tol_tilt,
                "{theta_deg}°: tilt off by {err:e} rad"
            );
            for (i, (got, want)) in s.accel_body_mps2.iter().zip(f).enumerate() {
                let d = got - want;
                assert!(
                    d.abs() <= half_accel_lsb_mps2(&cfg),
                    "{theta_deg}°: f[{i}] off by {d}"
                );
            }
            assert_eq!(s.rate_body_rps, [0.0; 3], "at rest: 0 counts");
            assert_eq!(s.accel_body_mps2[1], 0.0, "rotation about y: no y force");
        }
        // The wire keeps the thesis eq 5.1 sign: nose level reads +1000 counts on z.
        if theta_deg == 0.0 {
            assert_eq!(samples[0].raw.accel, [0, 0, 1000]);
        }

        let imu: Vec<ImuSample> = samples.iter().map(to_imu).collect();
        let (still, run) = imu.split_at(FRAMES / 2);
        let mut est = AttitudeEstimator::from_static(still, AttitudeOptions::default()).unwrap();
        for s in run {
            let step = est.step(s, 1.0 / RATE_HZ).unwrap();
            assert!(step.accel_used, "at rest |f| = g: never gated out");
        }
        let truth = ScriptedAttitude::new(&[EulerWaypoint::deg(0.0, 0.0, theta_deg, 0.0)])
            .unwrap()
            .point_at(0.0)
            .attitude;
        let att_err = est.attitude().angle_to(&truth);
        assert!(
            att_err <= tol_estimator,
            "{theta_deg}°: attitude off by {att_err:e} rad (tolerance {tol_estimator:e})"
        );
        let err = wrapped(full_range_pitch_of(&est) - theta);
        assert!(
            err.abs() <= tol_estimator,
            "{theta_deg}°: pitch off by {err:e} rad"
        );
    }
}

/// The gyro's sign and scale go through the same path: the vehicle pitches up from level to
/// 45°, 90° and 120° (minimum-jerk moves of 1 s, holds of 1–2 s, peak rate 112.5 °/s), the
/// synthetic IMU's specific force and body rate go through the frames and the decoder, and
/// the quaternion estimator, started from the first second at rest, ends each hold at the
/// scripted pitch. Tolerance: the tilt bound of the accelerometer plus half a gyro LSB
/// integrated over the whole run (8 s: 7.0e-4 rad), 1.4e-3 rad (0.08°) in all.
#[test]
fn analytic_decoded_imu_pitch_up_from_level_to_120_deg_tracked_by_the_estimator() {
    let cfg = Config::default();
    let script = [
        EulerWaypoint::deg(1.0, 0.0, 0.0, 0.0),
        EulerWaypoint::deg(2.0, 0.0, 45.0, 0.0),
        EulerWaypoint::deg(3.0, 0.0, 45.0, 0.0),
        EulerWaypoint::deg(4.0, 0.0, 90.0, 0.0),
        EulerWaypoint::deg(5.0, 0.0, 90.0, 0.0),
        EulerWaypoint::deg(6.0, 0.0, 120.0, 0.0),
        EulerWaypoint::deg(8.0, 0.0, 120.0, 0.0),
    ];
    let checks = [(3.0, 45.0_f64), (5.0, 90.0), (8.0, 120.0)];
    let n = (8.0 * RATE_HZ) as usize + 1;
    let traj = ScriptedAttitude::new(&script).unwrap();
    let records: Vec<_> = SyntheticImu::new(traj, ImuErrorModel::default(), 1.0 / RATE_HZ, 1)
        .unwrap()
        .take(n)
        .collect();
    let motion = |t: f64| {
        let r = &records[((t * RATE_HZ).round() as usize).min(n - 1)];
        let (w, f) = (r.sample.gyro_rps, r.sample.specific_force_mps2);
        Motion {
            rate_body_rps: [w.x, w.y, w.z],
            accel_body_mps2: [f.x, f.y, f.z],
            temperature_c: 25.0,
        }
    };
    let mut sim = SimulatedLm10::new(&cfg, motion)
        .unwrap()
        .with_rate_hz(RATE_HZ)
        .unwrap();
    let bytes: Vec<u8> = (0..n).flat_map(|_| sim.next_frame()).collect();
    let samples = decode(&cfg, &bytes);
    assert_eq!(samples.len(), n);
    let imu: Vec<ImuSample> = samples.iter().map(to_imu).collect();

    let tol = tilt_tolerance_rad(&cfg) + half_gyro_lsb_rps(&cfg) * (n - 1) as f64 / RATE_HZ;
    let still = (1.0 * RATE_HZ) as usize;
    let mut est =
        AttitudeEstimator::from_static(&imu[..still], AttitudeOptions::default()).unwrap();
    let mut k = still;
    for (t_check, theta_deg) in checks {
        let until = (t_check * RATE_HZ) as usize;
        while k < until {
            est.step(&imu[k], 1.0 / RATE_HZ).unwrap();
            k += 1;
        }
        let truth = records[k - 1].truth.attitude;
        let err = est.attitude().angle_to(&truth);
        assert!(
            err <= tol,
            "t = {t_check} s, {theta_deg}°: attitude off by {err:e} rad"
        );
        let pitch_err = wrapped(full_range_pitch_of(&est) - theta_deg.to_radians());
        assert!(
            pitch_err.abs() <= tol,
            "t = {t_check} s: pitch off by {pitch_err:e} rad"
        );
    }
}

/// The thesis's `asin(f_x / g)` (eqs 5.1–5.4) on the decoded samples: right where it is valid,
/// `|θ| ≤ 90°`, and folded beyond it: 120° reads 60° (`180° − 120°`).
#[test]
fn analytic_thesis_asin_pitch_from_decoded_samples_within_90_deg_and_120_reads_60() {
    let cfg = Config::default();
    for theta_deg in PITCHES_DEG {
        let theta = theta_deg.to_radians();
        let bytes = wire_bytes(&cfg, at_rest(specific_force_at_rest(theta)), 4);
        let samples = decode(&cfg, &bytes);
        assert_eq!(samples.len(), 4);
        let expected_deg = if theta_deg > 90.0 {
            180.0 - theta_deg
        } else {
            theta_deg
        };
        let tol = thesis_asin_tolerance_rad(&cfg, theta);
        for s in &samples {
            let pitch = pitch_thesis_rad(s.accel_body_mps2[0]);
            let err = pitch - expected_deg.to_radians();
            assert!(
                err.abs() <= tol,
                "{theta_deg}°: thesis asin reads {:.4}°, expected {expected_deg}° ± {:.4}°",
                pitch.to_degrees(),
                tol.to_degrees()
            );
        }
    }
}

/// What the old sign did, and what this convention guards against: frames encoded with the
/// default (raw counts = −f) but decoded as if the counts were `f` report `−f`, and the pitch
/// comes out as `θ − 180°` (full-range tilt) and `−θ` (thesis asin).
#[test]
fn regress_mismatched_accel_sign_flips_the_pitch() {
    let wire = Config::default();
    let wrong = Config {
        accel_sign: AccelSign::SpecificForce,
        ..Config::default()
    };
    let tol_tilt = tilt_tolerance_rad(&wire);
    for theta_deg in [0.0_f64, 45.0] {
        let theta = theta_deg.to_radians();
        let bytes = wire_bytes(&wire, at_rest(specific_force_at_rest(theta)), 4);
        let s = decode(&wrong, &bytes)[0];
        let full = pitch_full_range_rad(&s.accel_body_mps2.into());
        assert!(wrapped(full - (theta - PI)).abs() <= tol_tilt);
        assert!(wrapped(full - theta).abs() > 3.0, "flipped by 180°");
        let asin = pitch_thesis_rad(s.accel_body_mps2[0]);
        assert!((asin + theta).abs() <= thesis_asin_tolerance_rad(&wire, theta));
    }
}
