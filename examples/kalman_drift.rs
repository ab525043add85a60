//! The drift experiment of thesis Figs 5.5–5.6: the IMU lies still at 90° pitch with a gyro
//! bias of 0.02 rad/s; 60 s at 50 Hz. Pure integration of the gyro drifts by about 1.2 rad;
//! the thesis's two-state Kalman filter (ch.5 sec. 1.4) holds the angle and learns the bias.
//!
//! ```text
//! cargo run --example kalman_drift            # noisy IMU (seed 5)
//! cargo run --example kalman_drift -- --clean # noise-free IMU
//! ```

mod common;

use common::outln;
use mav::estimation::tilt::{pitch_full_range_rad, pitch_thesis_rad};
use mav::estimation::{
    EulerWaypoint, ImuErrorModel, PitchFilter, PitchFilterConfig, ScriptedAttitude, SyntheticImu,
};
use std::f64::consts::FRAC_PI_2;
use std::process::ExitCode;

const USAGE: &str = "\
The drift experiment of thesis Figs 5.5-5.6: the IMU still at 90 deg pitch, gyro bias
0.02 rad/s, 60 s at 50 Hz; pure integration against the thesis's pitch Kalman filter.

Usage: cargo run --release --example kalman_drift -- [--clean]

Options:
  --clean     a noise-free IMU (default: noisy, seed 5)
  -h, --help  this text";

fn main() -> ExitCode {
    use common::{Long, Short};
    let clean = common::parse_args(USAGE, |p| {
        let mut clean = false;
        while let Some(arg) = p.next()? {
            match arg {
                Long("clean") => clean = true,
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        Ok(clean)
    });
    common::exit_status(run(clean))
}

fn run(clean: bool) -> Result<(), mav::estimation::EstimationError> {
    let dt = 0.02; // 50 Hz, the thesis's decoder limit
    let script = [EulerWaypoint::deg(0.0, 0.0, 90.0, 0.0)];
    let traj = ScriptedAttitude::new(&script)?;
    let noise = if clean { 0.0 } else { 1.0 };
    let model = ImuErrorModel {
        gyro_bias_rps: [0.0, 0.02, 0.0].into(),
        gyro_noise_density: 7e-4 * noise, // 0.005 rad/s per sample at 50 Hz
        accel_noise_density: 7e-3 * noise, // 0.05 m/s² per sample
        ..Default::default()
    };
    let n = (60.0 / dt) as usize;
    let last = n - (20.0 / dt) as usize;
    let mut imu = SyntheticImu::new(traj, model, dt, 5)?;
    let first = imu.next_record();
    let f0 = first.sample.specific_force_mps2;
    let mut kf = PitchFilter::new(
        PitchFilterConfig::thesis(dt),
        pitch_full_range_rad(&f0),
        0.0,
    )?;
    let mut kt = PitchFilter::new(PitchFilterConfig::thesis(dt), pitch_thesis_rad(f0.x), 0.0)?;
    let mut integrated = pitch_full_range_rad(&f0);
    let (mut sum_err, mut sum_sq, mut sum_bias, mut sum_thesis) = (0.0, 0.0, 0.0, 0.0);
    outln!("   t [s]   integrated [deg]   filter [deg]   bias [rad/s]");
    for (k, r) in std::iter::once(first).chain(imu).take(n).enumerate() {
        let f = r.sample.specific_force_mps2;
        let (y_full, y_thesis) = (pitch_full_range_rad(&f), pitch_thesis_rad(f.x));
        let u = r.sample.gyro_rps.y;
        integrated += u * dt;
        let e = kf.step(u, y_full)?;
        let et = kt.step(u, y_thesis)?;
        if k % 500 == 0 || k == n - 1 {
            outln!(
                "{:8.1} {:18.3} {:14.3} {:14.5}",
                r.t_s,
                integrated.to_degrees(),
                e.angle_rad.to_degrees(),
                e.bias_rps
            );
        }
        if k >= last {
            let err = e.angle_rad - FRAC_PI_2;
            sum_err += err;
            sum_sq += err * err;
            sum_bias += e.bias_rps;
            sum_thesis += et.angle_rad - FRAC_PI_2;
        }
    }
    let m = (n - last) as f64;
    outln!();
    outln!(
        "pure integration drift after 60 s : {:.4} rad (bias x time = 1.2 rad)",
        integrated - FRAC_PI_2
    );
    outln!(
        "filter, last 20 s, mean angle error: {:+.2e} rad (RMS {:.2e} rad)",
        sum_err / m,
        (sum_sq / m).sqrt()
    );
    outln!(
        "filter, last 20 s, mean bias       : {:.5} rad/s (truth 0.02, {:+.2} %)",
        sum_bias / m,
        (sum_bias / m / 0.02 - 1.0) * 100.0
    );
    outln!(
        "same filter on the thesis's asin tilt: mean angle error {:+.2} deg (asin is flat at 90 deg)",
        (sum_thesis / m).to_degrees()
    );
    Ok(())
}
