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
use crate::plant::{Motion, Plant, Sensed};
use crate::sitl::SitlOptions;

/// What the emulator did.
#[derive(Debug)]
pub struct EmulatorRun {
    /// The 6-DOF time history (one sample per period); `None` for a vehicle on the table
    /// ([`emulate_table`]).
    pub recording: Option<Recording>,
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
    /// The board's pulses each period: time (emulator clock, s) and δ_HT, δ_VT, δ_S, µs (0
    /// before the first command).
    pub pulses: Vec<(f64, [f64; 3])>,
}

impl EmulatorRun {
    /// The largest `|altitude − reference|` of the flight, m (`None` on the table).
    #[must_use]
    pub fn max_altitude_error_m(&self, reference_m: f64) -> Option<f64> {
        self.recording.as_ref().map(|r| {
            r.samples
                .iter()
                .map(|x| (x.state.altitude_m() - reference_m).abs())
                .fold(0.0, f64::max)
        })
    }
}

/// The emulator's ends of the two cables and its real-time clock: what every period does
/// besides the plant (see the [module docs](self)).
struct Cables<'a, I, O> {
    imu: &'a mut I,
    servo: &'a mut O,
    t0: Instant,
    period_s: f64,
    k: u64,
    frames: u64,
    received: u64,
    late: u64,
    imu_error: Option<io::Error>,
    buf: [u8; 256],
    pending: Vec<u8>,
    pulses: Vec<(f64, [f64; 3])>,
}

impl<'a, I: Write, O: Read> Cables<'a, I, O> {
    fn new(imu: &'a mut I, servo: &'a mut O, period_s: f64, duration_s: f64) -> Self {
        // one pulse record per period, bounded (a day at 100 Hz)
        let periods = (duration_s / period_s).clamp(0.0, 8.64e6) as usize + 2;
        Self {
            imu,
            servo,
            t0: Instant::now(),
            period_s,
            k: 0,
            frames: 0,
            received: 0,
            late: 0,
            imu_error: None,
            buf: [0; 256],
            pending: Vec::with_capacity(1024),
            pulses: Vec::with_capacity(periods),
        }
    }

    /// Sleeps until the next period starts.
    fn wait(&mut self) {
        let due = self.t0 + Duration::from_secs_f64(self.k as f64 * self.period_s);
        let now = Instant::now();
        if now < due {
            std::thread::sleep(due - now);
        } else if now.duration_since(due).as_secs_f64() > 0.5 * self.period_s {
            self.late += 1;
        }
        self.k += 1;
    }

    /// One period's exchange at plant time `t`: the sensed bytes out, the air data to `air`,
    /// every servo byte in through the board and the servos.
    fn exchange(
        &mut self,
        plant: &mut Plant,
        t: f64,
        sensed: &Sensed,
        thrust_n: f64,
        air: &mut impl FnMut(AirData),
    ) -> crate::plant::Actuated {
        if self.imu_error.is_none() && sensed.imu_len > 0 {
            match self
                .imu
                .write_all(sensed.imu())
                .and_then(|()| self.imu.flush())
            {
                Ok(()) => self.frames += 1,
                Err(e) => self.imu_error = Some(e),
            }
        }
        air(AirData {
            baro_altitude_m: sensed.baro_altitude_m,
            airspeed_mps: sensed.airspeed_mps,
            gnss: sensed.gnss,
            rearm: false,
        });
        // every servo byte that has arrived (bounded: the newest 1 kB)
        self.pending.clear();
        loop {
            match self.servo.read(&mut self.buf) {
                Ok(0) => break,
                Ok(n) => {
                    if self.pending.len() + n > self.pending.capacity() {
                        self.pending.clear();
                    }
                    self.pending.extend_from_slice(&self.buf[..n]);
                    self.received += n as u64;
                    if n < self.buf.len() {
                        break;
                    }
                }
                Err(_) => break,
            }
        }
        let act = plant.actuate(t, &self.pending, thrust_n);
        if self.pulses.len() < self.pulses.capacity() {
            self.pulses.push((t, act.pulse_us));
        }
        act
    }

    fn finish(self, plant: &Plant, recording: Option<Recording>) -> EmulatorRun {
        EmulatorRun {
            recording,
            frames_written: self.frames,
            servo_bytes: self.received,
            imu_error: self.imu_error,
            late_periods: self.late,
            bit_errors: plant.bit_errors(),
            final_pulse_us: plant.final_pulses_us(),
            pulses: self.pulses,
        }
    }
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
    let mut plant = Plant::new(sitl, trim)?;
    let mut cables = Cables::new(imu, servo, sitl.fcs.period_s(), options.duration_s);
    let mut error: Option<FlightError> = None;
    let thrust = trim.thrust_n;
    let mut controller = |t: f64, state: &State, outputs: &Outputs| {
        if stop.load(Ordering::Relaxed) {
            return ControlAction::Stop;
        }
        cables.wait();
        let sensed: Sensed = match plant.sense(aircraft, t, state, outputs) {
            Ok(s) => s,
            Err(e) => {
                error = Some(e);
                return ControlAction::Stop;
            }
        };
        let act = cables.exchange(&mut plant, t, &sensed, thrust, &mut air);
        ControlAction::Hold(Controls {
            surfaces: act.surfaces,
            thrust_n: thrust,
        })
    };
    let recording = simulate(aircraft, start, &mut controller, options)?;
    if let Some(e) = error {
        return Err(e);
    }
    Ok(cables.finish(&plant, Some(recording)))
}

/// The prototype on the table (thesis ch.5 sec.3: it rests at pitch 90 deg): no flight
/// model, the vehicle held still at `motion` (e.g. [`Motion::at_rest`]) while the flight
/// computer's loops move the surfaces. Real time for `duration_s` (or until `stop`), the same
/// cables, sensor errors and wire faults as [`emulate`]; the servos start at `trim`.
///
/// # Errors
/// A bad configuration.
#[allow(clippy::too_many_arguments)]
pub fn emulate_table<I: Write, O: Read>(
    motion: &Motion,
    trim: &Controls,
    sitl: &SitlOptions,
    duration_s: f64,
    imu: &mut I,
    servo: &mut O,
    mut air: impl FnMut(AirData),
    stop: &AtomicBool,
) -> Result<EmulatorRun, FlightError> {
    let mut plant = Plant::new(sitl, trim)?;
    let period = sitl.fcs.period_s();
    let mut cables = Cables::new(imu, servo, period, duration_s);
    let mut k = 0u64;
    loop {
        let t = k as f64 * period;
        if t > duration_s + 1e-9 || stop.load(Ordering::Relaxed) {
            break;
        }
        cables.wait();
        let sensed = plant.sense_motion(t, motion);
        cables.exchange(&mut plant, t, &sensed, trim.thrust_n, &mut air);
        k += 1;
    }
    Ok(cables.finish(&plant, None))
}
