//! Software in the loop: the flights of [`crate::flights`] flown through the whole software
//! path, in process, in lockstep and bit-for-bit reproducible for a seed.
//!
//! ```text
//! every 10 ms (the LandMark 10's rate), at time t:
//!   6-DOF state ──> true body rates and specific force (with the surfaces in place at t)
//!     ──> IMU errors (bias, noise)             mav_estimation::ImuErrors
//!     ──> LandMark 10 counts and bytes         mav_hal_landmark10::Encoder (quantisation)
//!     ──> [faults: corrupted bytes, silence, stuck gyro]
//!     ──> decoded sample                       mav_hal_landmark10::Decoder
//!   barometer, pitot, GNSS models              mav_estimation::{Barometer, Pitot, Gnss}
//!     ──> flight computer step                 mav_fcs::FlightComputer
//!     ──> servo bytes                          Mini SSC II / Pololu encoder
//!     ──> simulated board ──> pulse widths     mav_hal_pololu::SimulatedBoard
//!     ──> surface angle (the same calibration) ──> servo model (τ = 0.1 s, eq 4.57; rate and
//!         travel limits)                       mav_control::Actuator
//!     ──> the plant's surfaces over [t, t + 10 ms): the mean of the servo positions at the
//!         two ends (the integral of the servo's motion over the step, to second order)
//! ```
//!
//! Thrust follows its command at once (as in [`crate::flights`]). No wall clock anywhere.

use mav_aero::AeroModel;
use mav_control::{
    ActuatorOptions, FlightMode, Lateral, LateralGuidance, LateralInputs,
    THESIS_SERVO_TIME_CONSTANT_S,
};
use mav_dynamics::environment::{Atmosphere, WindField};
use mav_dynamics::simulation::{ControlAction, SimOptions, simulate};
use mav_dynamics::{Aircraft, Controls, Outputs, State};
use mav_estimation::{BarometerModel, GnssModel, ImuErrorModel, PitotModel};
use mav_fcs::{FcsConfig, FlightComputer, SampleVerdict, Status, StatusChange};
use mav_frames::Surfaces;
use mav_hal_landmark10 as lm10;
use mav_hil::{ComputerIo, LogWriter, Record, StepRecord};
use nalgebra::Vector3;

use crate::flights::{Flight, FlightError, Laws};
use crate::plant::Plant;

/// A fault injected into the software path.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Fault {
    /// The decoded IMU sample at this time carries a NaN gyro rate (a driver or sensor fault
    /// the wire format cannot carry itself).
    NanSample {
        /// Time, s.
        t_s: f64,
    },
    /// `bytes` bytes of the IMU stream from this time on are replaced by seeded garbage.
    CorruptBytes {
        /// Time of the first corrupted byte, s.
        t_s: f64,
        /// How many bytes.
        bytes: usize,
    },
    /// The IMU sends nothing for a while.
    Silence {
        /// Start, s.
        from_s: f64,
        /// Length, s.
        duration_s: f64,
    },
    /// From this time on the gyro counts freeze at their last value (counter and
    /// accelerometer continue).
    GyroStuck {
        /// Start, s.
        from_s: f64,
    },
    /// From this time on every bit of the IMU stream flips with probability `rate` (seeded).
    BitErrors {
        /// Start, s.
        from_s: f64,
        /// Probability per bit.
        rate: f64,
    },
    /// The gyro bias jumps by this much, rad/s.
    GyroBiasStep {
        /// Time, s.
        t_s: f64,
        /// Bias change, body axes, rad/s.
        step_rps: [f64; 3],
    },
}

/// The software-in-the-loop set-up.
#[derive(Debug, Clone)]
pub struct SitlOptions {
    /// Seed of every noise source (each sensor gets its own stream).
    pub seed: u64,
    /// IMU bias and noise ([`thesis_imu_errors`]).
    pub imu: ImuErrorModel,
    /// The LandMark 10's frame format and scaling (its quantisation).
    pub lm10: lm10::Config,
    /// Barometric altitude model (our assumption).
    pub barometer: BarometerModel,
    /// Pitot airspeed model (our assumption).
    pub pitot: PitotModel,
    /// GNSS model (our assumption).
    pub gnss: GnssModel,
    /// Servo dynamics (the thesis's τ = 0.1 s, eq 4.57, with a rate limit and the channels'
    /// travel).
    pub servo: ActuatorOptions,
    /// The flight computer's configuration.
    pub fcs: FcsConfig,
    /// The flight computer starts aligned to the true attitude of the start, with zero gyro
    /// biases ([`FlightComputer::align`]: as after an alignment at rest before the flight;
    /// the default), or (`false`) aligns in flight from its first accelerometer sample, which
    /// in turbulence, or with the motor at the safe thrust while ALIGNING, tilts it by tenths
    /// of a radian (docs/flight-computer.md, "Estimation").
    pub aligned_start: bool,
    /// Faults to inject.
    pub faults: Vec<Fault>,
    /// Times at which a re-arm is requested (a ground station's command); refused requests
    /// are recorded in [`SitlFlight::rearm_refusals`].
    pub rearm_at_s: Vec<f64>,
    /// Record a flight log (`mav_hil::log`) into [`SitlFlight::log`].
    pub log: bool,
    /// Ground-station telemetry of the flight computer's state (MAVLink 2 over UDP; needs the
    /// `mavlink` feature: [`mav_hil::telemetry`]). The datagrams go out at the flight's pace,
    /// not the wall clock's.
    pub telemetry: Option<mav_hil::TelemetryConfig>,
}

/// The thesis's IMU noise as its Kalman-filter noise matrices imply (ch.5 sec.1.4).
///
/// `Sz = 0.012` and `Sw₀₀ = 0.00005` were measured with the IMU at rest. The filter's gains
/// depend only on their ratios, so their unit is not fixed by the filter; read in rad² they
/// would mean a 6.3° accelerometer-angle noise and a 20°/s gyro noise, far beyond any
/// MEMS IMU, so we read them in deg² (our assumption):
///
/// ```text
/// accelerometer angle σ = √0.012° = 0.110°  →  σ_f = 9.81 sin(0.110°) = 0.0188 m/s² per sample
/// gyro, Sw₀₀ = (σ_g dt)² at the thesis's 50 Hz (dt = 0.02 s, ch.5 sec.1.2):
///   σ_g = √0.00005° / 0.02 s = 0.354°/s per sample
/// densities: σ √dt  →  gyro 8.7e-4 rad/s/√Hz, accelerometer 2.7e-3 m/s²/√Hz
/// ```
///
/// `Sw₁₁` (bias random walk per step) read the same way would walk the bias by 1°/s in a
/// second, which no gyro does; it is a filter tuning, not a sensor property, and is not used.
/// The gyro bias is the drift experiment's 0.02 rad/s (Figs 5.5-5.6) on every axis, with
/// signs (+, −, +); the accelerometer has no bias.
#[must_use]
pub fn thesis_imu_errors() -> ImuErrorModel {
    let dt = 0.02_f64;
    let gyro_sigma = (0.00005_f64.sqrt() / dt).to_radians();
    let accel_sigma = 9.81 * 0.012_f64.sqrt().to_radians().sin();
    ImuErrorModel {
        gyro_bias_rps: Vector3::new(0.02, -0.02, 0.02),
        gyro_noise_density: gyro_sigma * dt.sqrt(),
        gyro_bias_walk: 0.0,
        accel_bias_mps2: Vector3::zeros(),
        accel_noise_density: accel_sigma * dt.sqrt(),
        accel_bias_walk: 0.0,
        gravity_mps2: 9.81,
    }
}

impl Default for SitlOptions {
    /// The thesis's IMU ([`thesis_imu_errors`]) on the LandMark 10's default format, the
    /// default air-data and GNSS models, the thesis's servo (τ = 0.1 s) with a 5 rad/s rate
    /// limit (about 60° in 0.2 s, a typical micro servo), the default flight computer, seed 1,
    /// no faults.
    fn default() -> Self {
        Self {
            seed: 1,
            imu: thesis_imu_errors(),
            lm10: lm10::Config::default(),
            barometer: BarometerModel::default(),
            pitot: PitotModel::default(),
            gnss: GnssModel::default(),
            servo: ActuatorOptions {
                time_constant_s: THESIS_SERVO_TIME_CONSTANT_S,
                position_limits: None,
                rate_limit_per_s: Some(5.0),
            },
            fcs: FcsConfig::default(),
            aligned_start: true,
            faults: Vec::new(),
            rearm_at_s: Vec::new(),
            log: false,
            telemetry: None,
        }
    }
}

/// One control period of a SITL flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SitlSample {
    /// Time, s.
    pub t_s: f64,
    /// The flight computer's status after the step.
    pub status: Status,
    /// What became of the IMU sample.
    pub sample: SampleVerdict,
    /// True roll, pitch, yaw, rad.
    pub true_euler_rad: [f64; 3],
    /// Estimated roll, pitch, heading, rad.
    pub estimated_euler_rad: [f64; 3],
    /// True and estimated altitude, m.
    pub altitude_m: [f64; 2],
    /// Surfaces the flight computer commanded, rad.
    pub commanded: Surfaces,
    /// Surfaces in place on the plant over the period, rad.
    pub actual: Surfaces,
    /// Thrust commanded, N.
    pub thrust_n: f64,
    /// The servo pulses the board produced, µs (δ_HT, δ_VT, δ_S; 0 before the first command).
    pub pulse_us: [f64; 3],
    /// What the envelope protections did in this step ([`mav_fcs::Output::protections`]).
    pub protections: mav_control::Protections,
}

/// A SITL flight: the same [`Flight`] the true-state flights give (so the same metrics
/// apply), and what the software path did.
#[derive(Debug, Clone)]
pub struct SitlFlight<M> {
    /// The flight (recording, modes, references, cross-track on the true position).
    pub flight: Flight<M>,
    /// One entry per control period.
    pub samples: Vec<SitlSample>,
    /// Every status change of the flight computer.
    pub changes: Vec<StatusChange>,
    /// Re-arm requests refused, with the time and the reason.
    pub rearm_refusals: Vec<(f64, String)>,
    /// The flight computer's counters at the end.
    pub counters: mav_fcs::Counters,
    /// The IMU decoder's statistics at the end.
    pub decoder: lm10::Stats,
    /// The flight log ([`SitlOptions::log`]): every step's inputs and servo bytes.
    pub log: Option<Vec<u8>>,
}

impl<M> SitlFlight<M> {
    /// RMS of the attitude estimation error over the samples from `from_s` on (roll, pitch,
    /// heading wrapped), rad.
    #[must_use]
    pub fn attitude_rms_rad(&self, from_s: f64) -> [f64; 3] {
        let mut sum = [0.0; 3];
        let mut n = 0usize;
        for s in self.samples.iter().filter(|s| s.t_s >= from_s) {
            for (k, acc) in sum.iter_mut().enumerate() {
                let e = mav_control::wrap_angle(s.estimated_euler_rad[k] - s.true_euler_rad[k]);
                *acc += e * e;
            }
            n += 1;
        }
        sum.map(|v| (v / n.max(1) as f64).sqrt())
    }
}

/// A normal-load angle-of-attack calibration ([`mav_fcs::AlphaSource::Load`]) and how well
/// it fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadAlphaFit {
    /// The calibration.
    pub calibration: mav_fcs::LoadAlpha,
    /// Largest |alpha − fit| over the trims it was fitted to, rad.
    pub max_residual_rad: f64,
    /// Number of trims.
    pub points: usize,
}

/// Fits the normal-load alpha of a vehicle: the least-squares line
/// `alpha = alpha_0 + k (−f_z) / q̄` (`q̄ = ½ rho V²` at `density_kgpm3`, the density the
/// flight computer will use) through its level trims at 12 to 20 m/s (every 1 m/s) and its
/// turns at 15 m/s (0.1 to 0.4 rad/s: load factors up to 1.16), at 100 m, `f_z` the trim's
/// specific force (the accelerometer's reading). The line is the lift curve the trims fly
/// (wing, tails and duct with their trimmed surfaces and thrust): a gust's alpha, at the
/// trim's surfaces, departs from it by the tail's share of the lift.
///
/// # Errors
/// A trim that fails, a density not > 0.
pub fn load_alpha_fit<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, mav_dynamics::environment::Calm, E>,
    density_kgpm3: f64,
) -> Result<LoadAlphaFit, FlightError> {
    use mav_trim::{Level, TrimCondition, TrimOptions, Turn, trim};
    if !(density_kgpm3.is_finite() && density_kgpm3 > 0.0) {
        return Err(format!("the air density must be > 0 kg/m^3, got {density_kgpm3}").into());
    }
    let o = TrimOptions::default();
    let mut conditions: Vec<TrimCondition> = (12..=20)
        .map(|v| {
            TrimCondition::level(Level {
                airspeed_mps: f64::from(v),
                altitude_m: 100.0,
            })
        })
        .collect();
    conditions.extend([0.1, 0.2, 0.3, 0.4].map(|r| {
        TrimCondition::turn(Turn {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
            turn_rate_radps: r,
        })
    }));
    let mut pts = Vec::with_capacity(conditions.len());
    for c in &conditions {
        let t = trim(aircraft, c, &o)?;
        let f = crate::plant::specific_force(aircraft, 0.0, &t.state, &t.controls)?;
        let v = t.state.velocity_body.norm();
        let q = 0.5 * density_kgpm3 * v * v;
        pts.push((-f[2] / q, t.alpha_rad));
    }
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mx) * (p.1 - my), a.1 + (p.0 - mx) * (p.0 - mx))
    });
    let k = sxy / sxx;
    let a0 = my - k * mx;
    let max_residual_rad = pts
        .iter()
        .map(|p| (p.1 - (a0 + k * p.0)).abs())
        .fold(0.0, f64::max);
    Ok(LoadAlphaFit {
        calibration: mav_fcs::LoadAlpha {
            alpha_at_zero_load_rad: a0,
            rad_per_load_per_pa: k,
            air_density_kgpm3: density_kgpm3,
        },
        max_residual_rad,
        points: pts.len(),
    })
}

/// The default flight-computer configuration for a vehicle: [`FcsConfig::default`] with the
/// vehicle's normal-load angle of attack for the alpha limiter ([`load_alpha_fit`] at
/// sea-level density, 1.225 kg/m³).
///
/// # Errors
/// As [`load_alpha_fit`].
pub fn fcs_config_for<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, mav_dynamics::environment::Calm, E>,
) -> Result<FcsConfig, FlightError> {
    let mut c = FcsConfig::default();
    c.estimator.alpha = mav_fcs::AlphaSource::Load(load_alpha_fit(aircraft, 1.225)?.calibration);
    Ok(c)
}

/// The flight computer [`fly_sitl`] flies `modes` (already [`Laws::apply`]'d) with: the laws'
/// autopilot and lateral law, configured by `config`. Build the same computer to replay a
/// SITL flight's log ([`mav_hil::replay()`]).
///
/// # Errors
/// A bad configuration or schedule.
pub fn flight_computer<M: Copy + PartialEq + core::fmt::Debug>(
    modes: &[FlightMode<M>],
    first: M,
    laws: &Laws,
    config: &FcsConfig,
) -> Result<FlightComputer<M>, FlightError> {
    let (autopilot, lateral) = laws.autopilot(modes, first)?;
    Ok(FlightComputer::new(
        config, autopilot, modes, first, lateral,
    )?)
}

/// Flies `modes` from `start` through the whole software path ([module docs](self)), with the
/// control `laws` as [`crate::flights::fly_with`] applies them, until the mode `last` or the
/// end of `options.duration_s`. `options.control_dt_s` must be the flight computer's period.
///
/// # Errors
/// Bad options or configuration (the sensors', the flight computer's, a control period that
/// is not the computer's), a diverging state.
#[allow(clippy::too_many_arguments)]
pub fn fly_sitl<A, W, E, M>(
    aircraft: &Aircraft<A, W, E>,
    start: &State,
    modes: Vec<FlightMode<M>>,
    first: M,
    last: Option<M>,
    options: &SimOptions,
    laws: &Laws,
    sitl: &SitlOptions,
) -> Result<SitlFlight<M>, FlightError>
where
    A: AeroModel,
    W: WindField,
    E: Atmosphere,
    M: Copy + PartialEq + core::fmt::Debug,
{
    let period = sitl.fcs.period_s();
    if (options.control_dt_s - period).abs() > 1e-12 * period {
        return Err(format!(
            "the control period ({} s) must be the flight computer's ({} s at {} Hz)",
            options.control_dt_s, period, sitl.fcs.rate_hz
        )
        .into());
    }
    let modes = laws.apply(modes);
    let fcs = flight_computer(&modes, first, laws, &sitl.fcs)?;
    let mut io = ComputerIo::new(fcs, &sitl.lm10)?;
    let alignment = sitl.aligned_start.then(|| {
        let e = start.euler();
        Record::Align {
            t_s: 0.0,
            attitude_rad: [e.roll_rad, e.pitch_rad, e.yaw_rad],
            gyro_bias_rps: [0.0; 3],
        }
    });
    if let Some(Record::Align {
        t_s,
        attitude_rad,
        gyro_bias_rps,
    }) = alignment
    {
        io.align(t_s, attitude_rad, gyro_bias_rps)?;
    }
    let mut log = match sitl.log {
        true => {
            let mut w = LogWriter::new(Vec::with_capacity(1 << 20))?;
            w.write(&Record::Config(sitl.fcs.to_toml_string()?))?;
            if let Some(a) = &alignment {
                w.write(a)?;
            }
            Some(w)
        }
        false => None,
    };
    let mut telemetry = match &sitl.telemetry {
        Some(c) => Some(mav_hil::Telemetry::new(c, sitl.fcs.rate_hz).map_err(|e| e.to_string())?),
        None => None,
    };
    let mut record = StepRecord::default();
    let mut log_error: Option<FlightError> = None;
    // the plant's surfaces start at the first mode's trim (the trimmed start)
    let first_trim = io.computer().scheduler().current().trim;
    let mut plant = Plant::new(sitl, &first_trim)?;
    let dt = mav_control::SampleTime::new(period)?;
    let every = options.record_every.max(1);
    let n_steps = (options.duration_s / period).ceil() as usize + 2;
    let mut samples = Vec::with_capacity(n_steps);
    let mut mode_log = Vec::with_capacity(n_steps / every + 2);
    let mut ref_log = Vec::with_capacity(n_steps / every + 2);
    let mut xt_log = Vec::with_capacity(n_steps / every + 2);
    let mut changes = Vec::new();
    let mut refusals = Vec::new();
    let mut rearms: Vec<f64> = sitl.rearm_at_s.clone();
    rearms.sort_by(f64::total_cmp);
    let mut rearm_next = 0usize;
    let mut observer = LateralGuidance::new(Lateral::Heading);
    let mut k = 0usize;
    let mut error: Option<FlightError> = None;
    let mut controller = |t: f64, state: &State, outputs: &Outputs| {
        // 1. the plant's sensors and the wire
        let sensed = match plant.sense(aircraft, t, state, outputs) {
            Ok(x) => x,
            Err(e) => {
                error = Some(e);
                return ControlAction::Stop;
            }
        };
        let p = state.position_ned;
        record.t_s = t;
        record.imu_bytes.clear();
        record.imu_bytes.extend_from_slice(sensed.imu());
        record.baro_altitude_m = sensed.baro_altitude_m;
        record.airspeed_mps = sensed.airspeed_mps;
        record.gnss = sensed.gnss;
        record.rearm = false;
        while rearm_next < rearms.len() && rearms[rearm_next] <= t + 0.5 * period {
            record.rearm = true;
            rearm_next += 1;
        }
        // 4. the flight computer behind its byte interfaces (a NaN sample is injected past
        // the decoder: the wire format cannot carry one)
        let nan = sensed.nan_sample;
        let step = io.step(&record, |imu| {
            if let (true, Some(r)) = (nan, imu.as_mut()) {
                r.gyro_rps[0] = f64::NAN;
            }
        });
        if let Some(tm) = telemetry.as_mut() {
            tm.update(&step.output, &io);
        }
        match &step.rearm {
            Some(Ok(c)) => changes.push(*c),
            Some(Err(e)) => refusals.push((t, e.to_string())),
            None => {}
        }
        let out = step.output;
        if let Some(c) = out.status_change {
            changes.push(c);
        }
        if let Some(w) = log.as_mut() {
            let mut logged = w
                .write_step(&record)
                .and_then(|()| w.write_sent(t, step.sent()));
            if let (Ok(()), Some(c)) = (&logged, out.status_change) {
                logged = w.write_event(t, &c.to_string());
            }
            if let Err(e) = logged {
                log_error.get_or_insert(e.into());
            }
        }
        // 5. servo bytes -> board -> pulses -> surface angles -> servo model
        let act = plant.actuate(t, step.sent(), out.commands.thrust_n);
        let (applied, thrust, pulses) = (act.surfaces, plant.thrust_n(), act.pulse_us);
        // 6. logs
        let e_true = state.euler();
        let est = out.estimate;
        samples.push(SitlSample {
            t_s: t,
            status: out.status,
            sample: out.sample,
            true_euler_rad: [e_true.roll_rad, e_true.pitch_rad, e_true.yaw_rad],
            estimated_euler_rad: [est.roll_rad, est.pitch_rad, est.heading_rad],
            altitude_m: [state.altitude_m(), est.altitude_m],
            commanded: out.commands.surfaces,
            actual: applied,
            thrust_n: thrust,
            pulse_us: pulses,
            protections: out.protections,
        });
        if k % every == 0 {
            let truth = LateralInputs {
                north_m: p.north(),
                east_m: p.east(),
                heading_rad: e_true.yaw_rad,
                course_rad: state.ground_track_rad(),
            };
            // the track is the mode's own heading reference through its entry point, as in
            // the true-state flights (not the course the flight computer's guidance asks,
            // which turns with the cross-track and would redefine the track every step)
            let mode = io.computer().scheduler().current();
            let mut psi = mode.references.heading_rad;
            let xt = observer.update(dt, mode.loops.heading, &mut psi, &truth);
            mode_log.push(out.mode);
            ref_log.push(out.references);
            xt_log.push(xt.unwrap_or(f64::NAN));
        }
        k += 1;
        if Some(out.mode) == last {
            return ControlAction::Stop;
        }
        ControlAction::Hold(Controls {
            surfaces: applied,
            thrust_n: thrust,
        })
    };
    let recording = simulate(aircraft, start, &mut controller, options)?;
    if let Some(e) = error {
        return Err(e);
    }
    if let Some(e) = log_error {
        return Err(e);
    }
    let counters = *io.computer().counters();
    let decoder = io.decoder_stats();
    let log = match log {
        Some(mut w) => {
            w.write(&Record::Summary(format!(
                "flight computer: {counters}; IMU decoder: {decoder}"
            )))?;
            Some(w.finish()?)
        }
        None => None,
    };
    let n = recording.samples.len();
    let flight = crate::flights::flight_from_logs(recording, mode_log, ref_log, xt_log, first, n);
    Ok(SitlFlight {
        flight,
        samples,
        changes,
        rearm_refusals: refusals,
        counters,
        decoder,
        log,
    })
}

/// Writes a SITL flight's software-path history as CSV, one row per control period: time,
/// status, sample verdict, true and estimated roll / pitch / heading (rad) and altitude (m),
/// commanded and actual surfaces (rad), thrust (N), servo pulses (µs).
///
/// # Errors
/// The writer's.
pub fn write_sitl_csv<M, W: std::io::Write>(f: &SitlFlight<M>, w: W) -> std::io::Result<()> {
    use crate::csv::{Cell, CsvWriter};
    let header = [
        "t_s",
        "status",
        "imu_sample",
        "roll_true_rad",
        "roll_est_rad",
        "pitch_true_rad",
        "pitch_est_rad",
        "heading_true_rad",
        "heading_est_rad",
        "h_true_m",
        "h_est_m",
        "d_ht_cmd_rad",
        "d_ht_rad",
        "d_vt_cmd_rad",
        "d_vt_rad",
        "d_s_cmd_rad",
        "d_s_rad",
        "thrust_n",
        "pulse_ht_us",
        "pulse_vt_us",
        "pulse_s_us",
    ];
    let mut csv = CsvWriter::new(w, &header)?;
    for s in &f.samples {
        let verdict = match s.sample {
            SampleVerdict::Accepted => "accepted",
            SampleVerdict::Missing => "missing",
            SampleVerdict::Rejected(r) => match r {
                mav_fcs::Rejection::NonFinite => "rejected: not finite",
                mav_fcs::Rejection::OutOfRange => "rejected: out of range",
                mav_fcs::Rejection::Stale => "rejected: stale",
                mav_fcs::Rejection::Stuck => "rejected: stuck",
                _ => "rejected",
            },
        };
        let (c, a) = (s.commanded, s.actual);
        csv.row(&[
            Cell::Number(s.t_s),
            Cell::Text(s.status.name()),
            Cell::Text(verdict),
            Cell::Number(s.true_euler_rad[0]),
            Cell::Number(s.estimated_euler_rad[0]),
            Cell::Number(s.true_euler_rad[1]),
            Cell::Number(s.estimated_euler_rad[1]),
            Cell::Number(s.true_euler_rad[2]),
            Cell::Number(s.estimated_euler_rad[2]),
            Cell::Number(s.altitude_m[0]),
            Cell::Number(s.altitude_m[1]),
            Cell::Number(c.delta_ht_rad),
            Cell::Number(a.delta_ht_rad),
            Cell::Number(c.delta_vt_rad),
            Cell::Number(a.delta_vt_rad),
            Cell::Number(c.delta_s_rad),
            Cell::Number(a.delta_s_rad),
            Cell::Number(s.thrust_n),
            Cell::Number(s.pulse_us[0]),
            Cell::Number(s.pulse_us[1]),
            Cell::Number(s.pulse_us[2]),
        ])?;
    }
    csv.finish().map(drop)
}

/// Writes the SITL plots into `dir` as `<prefix>_{attitude,surfaces,status}.svg`: true vs
/// estimated roll / pitch / heading (deg), commanded vs actual surfaces (deg), and the status
/// timeline (0 ALIGNING, 1 ENGAGED, 2 FAILSAFE) with the scheduler's mode index. Returns the
/// files written.
///
/// # Errors
/// File-system errors.
pub fn write_sitl_plots<M: Copy + PartialEq>(
    dir: &std::path::Path,
    prefix: &str,
    f: &SitlFlight<M>,
    mode_order: &[M],
) -> std::io::Result<Vec<std::path::PathBuf>> {
    use crate::plot::Plot;
    use crate::report::{PALETTE, decimate};
    std::fs::create_dir_all(dir)?;
    let series = |g: &dyn Fn(&SitlSample) -> f64| -> Vec<(f64, f64)> {
        decimate(f.samples.iter().map(|s| (s.t_s, g(s))).collect())
    };
    let mut files = Vec::new();
    // the heading continuous through ±180° (the half turn), true and estimated alike
    let angle = |k: usize, g: &dyn Fn(&SitlSample) -> f64| -> Vec<(f64, f64)> {
        if k == 2 {
            decimate(crate::report::unwrapped_deg(
                f.samples.iter().map(|s| (s.t_s, g(s))),
            ))
        } else {
            series(&|s| g(s).to_degrees())
        }
    };
    let mut plot = Plot::new("SITL: attitude, true and estimated", "t [s]", "angle [deg]");
    for (k, name) in ["roll", "pitch", "heading"].iter().enumerate() {
        plot = plot
            .line(
                &format!("{name} true"),
                PALETTE[k],
                angle(k, &|s| s.true_euler_rad[k]),
            )
            .markers(
                &format!("{name} estimated"),
                PALETTE[k],
                angle(k, &|s| s.estimated_euler_rad[k]),
            );
    }
    let p = dir.join(format!("{prefix}_attitude.svg"));
    std::fs::write(&p, plot.to_svg())?;
    files.push(p);
    let mut plot = Plot::new(
        "SITL: surfaces, commanded and actual",
        "t [s]",
        "deflection [deg]",
    );
    let pick = |s: &Surfaces, k: usize| [s.delta_ht_rad, s.delta_vt_rad, s.delta_s_rad][k];
    for (k, name) in ["delta_HT", "delta_VT", "delta_S"].iter().enumerate() {
        plot = plot
            .markers(
                &format!("{name} commanded"),
                PALETTE[k],
                series(&|s| pick(&s.commanded, k).to_degrees()),
            )
            .line(
                &format!("{name} actual"),
                PALETTE[k],
                series(&|s| pick(&s.actual, k).to_degrees()),
            );
    }
    let p = dir.join(format!("{prefix}_surfaces.svg"));
    std::fs::write(&p, plot.to_svg())?;
    files.push(p);
    let status = |s: &SitlSample| match s.status {
        Status::Aligning => 0.0,
        Status::Engaged => 1.0,
        Status::Failsafe(_) => 2.0,
    };
    let rec = &f.flight;
    let mode_index: Vec<(f64, f64)> = rec
        .recording
        .samples
        .iter()
        .zip(&rec.modes)
        .map(|(s, m)| {
            let i = mode_order.iter().position(|x| x == m).unwrap_or(0);
            (s.t_s, i as f64)
        })
        .collect();
    let plot = Plot::new(
        "SITL: status (0 aligning, 1 engaged, 2 failsafe) and mode index",
        "t [s]",
        "state",
    )
    .line("status", PALETTE[3], series(&status))
    .line("mode", PALETTE[4], decimate(mode_index));
    let p = dir.join(format!("{prefix}_status.svg"));
    std::fs::write(&p, plot.to_svg())?;
    files.push(p);
    Ok(files)
}
