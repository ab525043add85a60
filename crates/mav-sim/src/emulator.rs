//! The plant emulator: the other end of the flight computer's cables. The 6-DOF model in real
//! time ([`crate::plant::Plant`]): every period it writes a LandMark 10 frame to the IMU port
//! and reads the servo port into the simulated board and the servo model.
//!
//! ```text
//! every period k (wall clock, t_k = k period):
//!   sleep until t_k; the plant's sensors at t_k -> IMU bytes written to the IMU port;
//!   air data and GNSS to the caller (no cable for them in the thesis's set-up);
//!   every servo byte received since t_(k-1) -> board -> servo model -> the surfaces held
//!   over [t_k, t_k+1); thrust: the first mode's trim (no cable for it either: the board
//!   drives the three surfaces)
//! ```

use std::io::{self, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mav_aero::AeroModel;
use mav_dynamics::environment::{Atmosphere, WindField};
use mav_dynamics::simulation::{ControlAction, Recording, SimOptions, simulate};
use mav_dynamics::{Aircraft, Controls, Outputs, State};
use mav_hil::AirData;

use crate::flights::FlightError;
use crate::plant::{Plant, Sensed};
use crate::sitl::SitlOptions;

/// What the emulator did.
#[derive(Debug)]
pub struct EmulatorRun {
    /// The 6-DOF time history (one sample per period).
    pub recording: Recording,
    /// Frames written to the IMU port.
    pub frames_written: u64,
    /// Servo bytes received.
    pub servo_bytes: u64,
    /// The IMU port's error, if writing failed.
    pub imu_error: Option<io::Error>,
    /// Periods the emulator woke up late by more than half a period.
    pub late_periods: u64,
    /// Bits flipped on the IMU wire ([`crate::sitl::Fault::BitErrors`]).
    pub bit_errors: u64,
    /// The board's pulses at the end (δ_HT, δ_VT, δ_S channels), µs.
    pub final_pulse_us: [Option<f64>; 3],
}

/// Runs the plant of `sitl` from `start` (thrust and surfaces at `trim`) in real time for
/// `options.duration_s` (or until `stop`), writing IMU frames to `imu` and reading servo
/// bytes from `servo` (a read timeout of about a millisecond: it is polled once a period);
/// `air` receives each period's air data and GNSS.
///
/// # Errors
/// A bad configuration, a diverging state.
#[allow(clippy::too_many_arguments)]
pub fn emulate<A, W, E, I, O>(
    aircraft: &Aircraft<A, W, E>,
    start: &State,
    trim: &Controls,
    sitl: &SitlOptions,
    options: &SimOptions,
    imu: &mut I,
    servo: &mut O,
    mut air: impl FnMut(AirData),
    stop: &AtomicBool,
) -> Result<EmulatorRun, FlightError>
where
    A: AeroModel,
    W: WindField,
    E: Atmosphere,
    I: Write,
    O: Read,
{
    let period = sitl.fcs.period_s();
    let mut plant = Plant::new(sitl, trim)?;
    let mut frames = 0u64;
    let mut received = 0u64;
    let mut late = 0u64;
    let mut imu_error = None;
    let mut error: Option<FlightError> = None;
    let mut buf = [0u8; 256];
    let mut pending: Vec<u8> = Vec::with_capacity(1024);
    let t0 = Instant::now();
    let mut k = 0u64;
    let thrust = trim.thrust_n;
    let mut controller = |t: f64, state: &State, outputs: &Outputs| {
        if stop.load(Ordering::Relaxed) {
            return ControlAction::Stop;
        }
        let due = t0 + Duration::from_secs_f64(k as f64 * period);
        let now = Instant::now();
        if now < due {
            std::thread::sleep(due - now);
        } else if now.duration_since(due).as_secs_f64() > 0.5 * period {
            late += 1;
        }
        k += 1;
        let sensed: Sensed = match plant.sense(aircraft, t, state, outputs) {
            Ok(s) => s,
            Err(e) => {
                error = Some(e);
                return ControlAction::Stop;
            }
        };
        if imu_error.is_none() && sensed.imu_len > 0 {
            match imu.write_all(sensed.imu()).and_then(|()| imu.flush()) {
                Ok(()) => frames += 1,
                Err(e) => imu_error = Some(e),
            }
        }
        air(AirData {
            baro_altitude_m: sensed.baro_altitude_m,
            airspeed_mps: sensed.airspeed_mps,
            gnss: sensed.gnss,
            rearm: false,
        });
        // every servo byte that has arrived (bounded: the newest 1 kB)
        pending.clear();
        loop {
            match servo.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => {
                    if pending.len() + n > pending.capacity() {
                        pending.clear();
                    }
                    pending.extend_from_slice(&buf[..n]);
                    received += n as u64;
                    if n < buf.len() {
                        break;
                    }
                }
                Err(_) => break,
            }
        }
        let act = plant.actuate(t, &pending, thrust);
        ControlAction::Hold(Controls {
            surfaces: act.surfaces,
            thrust_n: thrust,
        })
    };
    let recording = simulate(aircraft, start, &mut controller, options)?;
    let bit_errors = plant.bit_errors();
    let final_pulse_us = plant.final_pulses_us();
    if let Some(e) = error {
        return Err(e);
    }
    Ok(EmulatorRun {
        recording,
        frames_written: frames,
        servo_bytes: received,
        imu_error,
        late_periods: late,
        bit_errors,
        final_pulse_us,
    })
}
