//! The flight computer's configuration: sensor limits, estimator, failsafe, servo calibration
//! and loop gains, one validated struct (loadable from TOML with the `toml` feature).
//!
//! Every field has a documented default ([`FcsConfig::default`]); a TOML file names only what
//! it changes. [`FcsConfig::validate`] names the first bad field and its value.

use mav_control::{ChannelLimits, Limits};
use mav_frames::Surfaces;
use mav_hal_pololu::{
    Addressing, ChannelCalibration, Direction, MiniSscRange, MiniSscSpan, ServoChannel,
};

use crate::FcsError;

/// Everything the flight computer is configured with.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FcsConfig {
    /// Control rate, Hz: one step per IMU sample (default 100, the LandMark 10's output rate).
    pub rate_hz: f64,
    /// Plausibility limits of the IMU samples.
    pub imu: ImuLimits,
    /// Plausibility limits and time-outs of the air data.
    pub air_data: AirDataLimits,
    /// The estimator and its trust bounds.
    pub estimator: EstimatorConfig,
    /// What FAILSAFE commands and how it is left.
    pub failsafe: FailsafeConfig,
    /// Servo calibration and addressing.
    pub servos: ServoConfig,
    /// Loop gains replacing those of the autopilot the computer is built with.
    pub gains: GainsConfig,
    /// Command limits replacing those of the autopilot the computer is built with.
    pub limits: LimitsConfig,
}

impl Default for FcsConfig {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            imu: ImuLimits::default(),
            air_data: AirDataLimits::default(),
            estimator: EstimatorConfig::default(),
            failsafe: FailsafeConfig::default(),
            servos: ServoConfig::default(),
            gains: GainsConfig::default(),
            limits: LimitsConfig::default(),
        }
    }
}

/// Plausibility limits of an IMU sample. A sample outside them is rejected and counted.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ImuLimits {
    /// A rate at or beyond this magnitude on any axis is out of range, rad/s (default 5.7:
    /// 99.9 % of the LandMark 10's ±327.67 °/s full scale, 0.01 °/s × 32767; a saturated
    /// sensor reads its full scale).
    pub gyro_range_rps: f64,
    /// A specific force at or beyond this magnitude on any axis is out of range, m/s²
    /// (default 320: 99.9 % of ±32.767 g).
    pub accel_range_mps2: f64,
    /// This many samples in a row with all three gyro readings bit-identical mean a stuck
    /// gyro (default 25 = 0.25 s at 100 Hz; with the noise of a real gyro, three identical
    /// quantised axes for 0.25 s do not happen).
    pub stuck_samples: u32,
}

impl Default for ImuLimits {
    fn default() -> Self {
        Self {
            gyro_range_rps: 0.999 * 327.67_f64.to_radians(),
            accel_range_mps2: 0.999 * 32.767 * 9.80665,
            stuck_samples: 25,
        }
    }
}

/// Plausibility limits and time-outs of the air data (barometric altitude, airspeed) and GNSS.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct AirDataLimits {
    /// Lowest plausible barometric altitude, m (default −500).
    pub min_altitude_m: f64,
    /// Highest plausible barometric altitude, m (default 10 000).
    pub max_altitude_m: f64,
    /// Highest plausible airspeed, m/s (default 60; the MAV cruises at 15).
    pub max_airspeed_mps: f64,
    /// No valid barometric altitude for this long while engaged: FAILSAFE, s (default 0.5;
    /// the altitude loop is blind then).
    pub baro_timeout_s: f64,
    /// Largest plausible GNSS position magnitude, m (default 1e6).
    pub max_gnss_position_m: f64,
    /// Largest plausible GNSS speed, m/s (default 100).
    pub max_gnss_speed_mps: f64,
    /// The computer needs a barometer (default true): it aligns only after a reading and
    /// fails safe when they stop. False for a set-up without one (the thesis's hardware
    /// test of the pitch loop had only the IMU); the altitude estimate is then the inertial
    /// one from 0 and the altitude loop must not be used.
    pub require_baro: bool,
}

impl Default for AirDataLimits {
    fn default() -> Self {
        Self {
            min_altitude_m: -500.0,
            max_altitude_m: 10_000.0,
            max_airspeed_mps: 60.0,
            baro_timeout_s: 0.5,
            max_gnss_position_m: 1e6,
            max_gnss_speed_mps: 100.0,
            require_baro: true,
        }
    }
}

/// Which attitude estimator runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum EstimatorKind {
    /// The quaternion MEKF of `mav-estimation` (roll, pitch, heading and the three gyro
    /// biases), heading aided by the GNSS course. The default.
    Mekf,
    /// The thesis's two-state pitch Kalman filter (ch.5 sec.1.4) for pitch, a complementary
    /// filter for roll (gyro and accelerometer roll) and gyro-integrated heading aided by the
    /// GNSS course. The thesis estimated pitch only; roll and heading are our addition.
    ThesisPitch,
}

/// Where the angle of attack of the energy control's alpha limiter comes from (the vehicle
/// has no vane).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum AlphaSource {
    /// None: the alpha limiter is off on this computer (the underspeed protection and the
    /// pitch limits stay). The default.
    None,
    /// Pitch minus the flight-path angle, `theta − asin(hdot / V)`: exact with the wings
    /// level in still air, but a vertical wind w shifts it by about w / V (0.2 rad at 3 m/s
    /// and 15 m/s), which in the Monte Carlo's wind made the limiter itself the hazard.
    FlightPath,
    /// From the normal load: `alpha = alpha_0 + k (−f_z) / q̄`, `q̄ = ½ rho V²` with the
    /// filtered airspeed (a lift curve through the vehicle's trims: quasi-steady, so a gust's
    /// alpha is seen at once, and a vertical wind does not bias it).
    Load(LoadAlpha),
}

/// The normal-load angle-of-attack calibration of [`AlphaSource::Load`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LoadAlpha {
    /// Alpha at zero normal load, rad.
    pub alpha_at_zero_load_rad: f64,
    /// Alpha per unit of normal load over dynamic pressure, rad per (m/s² / Pa).
    pub rad_per_load_per_pa: f64,
    /// Air density for the dynamic pressure, kg/m³.
    pub air_density_kgpm3: f64,
}

/// The estimator: noise model, aiding and the bounds beyond which it is not trusted.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct EstimatorConfig {
    /// Which attitude estimator.
    pub kind: EstimatorKind,
    /// Gyro white-noise density, rad/s/√Hz (default 1e-3).
    pub gyro_noise_density: f64,
    /// Gyro bias random-walk density the filter assumes, rad/s/√s (default 2e-3: lets the
    /// bias estimate follow a step of a few 0.01 rad/s within seconds, with the accelerometer
    /// weighted as above).
    pub gyro_bias_walk: f64,
    /// Accelerometer standard deviation per axis per sample, m/s² (default 1.5: sensor noise
    /// plus what is not gravity in the reading once the centripetal correction is made: in
    /// light turbulence the gusts' sideslip and angle of attack move the side and normal
    /// specific force of this MAV by about 3 m/s² each, one standard deviation;
    /// docs/flight-computer.md, "Estimation". 0.5, which trusted the accelerometer as a
    /// vertical reference, tilted the estimate by 0.3 rad within 0.3 s of a gust).
    pub accel_noise_std_mps2: f64,
    /// The accelerometer update is skipped when `| |f| − g |` exceeds this, m/s² (default 2).
    pub accel_gate_mps2: f64,
    /// The accelerometer's standard deviation grows with `| |f| − g |`:
    /// `σ = √(σ₀² + (k (|f| − g))²)` (default k = 2: a gust that adds 1 m/s² to |f| gives
    /// σ = 2.5 m/s², and at rest the accelerometer keeps σ₀; `mav_estimation::AttitudeOptions`).
    pub accel_adaptive_gain: f64,
    /// Gravity, m/s² (default 9.81, the thesis's).
    pub gravity_mps2: f64,
    /// Initial attitude standard deviation, rad (default 0.05).
    pub initial_attitude_std_rad: f64,
    /// Initial gyro-bias standard deviation, rad/s (default 0.05).
    pub initial_bias_std_rps: f64,
    /// Standard deviation of a GNSS-course heading update, rad (default 0.05).
    pub heading_std_rad: f64,
    /// The GNSS course aids the heading only above this ground speed, m/s (default 5).
    pub heading_min_ground_speed_mps: f64,
    /// Heading used at alignment when no GNSS course is available, rad (default 0, north).
    pub initial_heading_rad: f64,
    /// Bandwidth of the barometric / inertial altitude filter, rad/s (default 1.0; critically
    /// damped: gains 2 ω dt and ω² dt per barometer reading).
    pub altitude_bandwidth_rps: f64,
    /// Bandwidth of the pitot / accelerometer airspeed filter, rad/s (default 1.0; critically
    /// damped: gains 2 ω dt and ω² dt per pitot reading).
    pub airspeed_bandwidth_rps: f64,
    /// Airspeed used for the centripetal correction until the pitot has read, m/s
    /// (default 15, the cruise).
    pub nominal_airspeed_mps: f64,
    /// The estimator is not trusted when its attitude standard deviation exceeds this, rad
    /// (default 0.2).
    pub max_attitude_std_rad: f64,
    /// The estimator is not trusted after this many accelerometer updates in a row skipped
    /// by the gate (default 300 = 3 s at 100 Hz).
    pub max_gated_in_a_row: u32,
    /// Complementary-filter time constant of the roll estimate of
    /// [`EstimatorKind::ThesisPitch`], s (default 2).
    pub roll_time_constant_s: f64,
    /// The attitude estimate counts as settled this long after an alignment from the
    /// accelerometer, s (default 5: the transient of the tilt estimate after an alignment
    /// in flight, from one sample of a specific force that gusts and manoeuvres tilt), at
    /// once after an alignment to a known attitude ([`crate::FlightComputer::align`]).
    /// Until then the total-energy control, which flies the estimated pitch, is on standby
    /// and the separate altitude and airspeed loops fly in its place.
    pub settle_s: f64,
    /// ... and once its tilt standard deviation is at most this, rad (default 0.05, the
    /// default initial deviation: the estimate is not diverging).
    pub settled_attitude_std_rad: f64,
    /// The angle of attack for the alpha limiter (default [`AlphaSource::None`]).
    pub alpha: AlphaSource,
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        Self {
            kind: EstimatorKind::Mekf,
            gyro_noise_density: 1e-3,
            gyro_bias_walk: 2e-3,
            accel_noise_std_mps2: 1.5,
            accel_gate_mps2: 2.0,
            accel_adaptive_gain: 2.0,
            gravity_mps2: 9.81,
            initial_attitude_std_rad: 0.05,
            initial_bias_std_rps: 0.05,
            heading_std_rad: 0.05,
            heading_min_ground_speed_mps: 5.0,
            initial_heading_rad: 0.0,
            altitude_bandwidth_rps: 1.0,
            airspeed_bandwidth_rps: 1.0,
            nominal_airspeed_mps: 15.0,
            max_attitude_std_rad: 0.2,
            max_gated_in_a_row: 300,
            roll_time_constant_s: 2.0,
            settle_s: 5.0,
            settled_attitude_std_rad: 0.05,
            alpha: AlphaSource::None,
        }
    }
}

/// What FAILSAFE commands, when it starts and how it ends.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FailsafeConfig {
    /// This many sample periods without an accepted IMU sample: FAILSAFE (default 3 = 30 ms
    /// at 100 Hz).
    pub silence_samples: u32,
    /// Surface positions in FAILSAFE, rad (default all 0: neutral).
    pub surfaces: Surfaces,
    /// Thrust in FAILSAFE, N (default 0: motor off, the usual small-UAV failsafe).
    pub thrust_n: f64,
    /// A re-arm is accepted only after the sensors and the estimator have been healthy for
    /// this long, s (default 1).
    pub rearm_healthy_s: f64,
}

impl Default for FailsafeConfig {
    fn default() -> Self {
        Self {
            silence_samples: 3,
            surfaces: Surfaces::default(),
            thrust_n: 0.0,
            rearm_healthy_s: 1.0,
        }
    }
}

/// How the servo board is addressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ServoProtocol {
    /// Mini SSC II (the thesis's choice, ch.5 sec.2): 255 positions over the range's span.
    MiniSsc {
        /// Servo-number setting of the board (0–15).
        bank: u8,
        /// Wide (true) or narrow range.
        wide: bool,
    },
    /// Pololu mode, absolute positions (0.5 µs steps).
    Pololu {
        /// Servo-number setting of the board (0–15).
        bank: u8,
    },
}

/// Calibration of one surface's servo.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ChannelConfig {
    /// Board channel, 0–7.
    pub channel: u8,
    /// Pulse at zero deflection, µs (default 1500).
    pub neutral_us: f64,
    /// Pulse change per radian, µs/rad (default [`RIGGED_US_PER_RAD`], 1432.7).
    pub us_per_rad: f64,
    /// A positive deflection shortens the pulse (default false).
    pub reversed: bool,
    /// Shortest pulse, µs (default 1000).
    pub min_us: f64,
    /// Longest pulse, µs (default 2000).
    pub max_us: f64,
}

/// Pulse change per radian of the default rigging: the servo's 1000–2000 µs span covers the
/// surfaces' ±0.349 rad (±20°, the range of the CFD tables A.3), µs/rad.
pub const RIGGED_US_PER_RAD: f64 = 500.0 / 0.349;

impl Default for ChannelConfig {
    /// Neutral 1500 µs, travel 1000–2000 µs, [`RIGGED_US_PER_RAD`] (our assumption: the
    /// linkages are rigged so the servo's travel spans the surfaces' ±20°, which uses all the
    /// Mini SSC II's positions; see docs/flight-computer.md, "Servo resolution").
    fn default() -> Self {
        Self {
            channel: 0,
            neutral_us: 1500.0,
            us_per_rad: RIGGED_US_PER_RAD,
            reversed: false,
            min_us: 1000.0,
            max_us: 2000.0,
        }
    }
}

impl ChannelConfig {
    fn with_channel(channel: u8) -> Self {
        Self {
            channel,
            ..Self::default()
        }
    }

    /// The calibrated, addressed channel this configuration describes.
    ///
    /// # Errors
    /// [`FcsError::Servo`] for a calibration or address the board cannot express.
    pub fn servo_channel(&self, protocol: ServoProtocol) -> Result<ServoChannel, FcsError> {
        let direction = if self.reversed {
            Direction::Reversed
        } else {
            Direction::Normal
        };
        let cal = ChannelCalibration::new(
            self.neutral_us,
            self.us_per_rad,
            direction,
            self.min_us,
            self.max_us,
        )?;
        let addressing = match protocol {
            ServoProtocol::MiniSsc { bank, wide } => {
                let range = if wide {
                    MiniSscRange::Wide
                } else {
                    MiniSscRange::Narrow
                };
                Addressing::MiniSsc {
                    bank,
                    range,
                    span: MiniSscSpan::of(range),
                }
            }
            ServoProtocol::Pololu { bank } => Addressing::Pololu { bank },
        };
        Ok(ServoChannel::new(self.channel, addressing, cal)?)
    }
}

/// The servo board: protocol and one channel per surface.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ServoConfig {
    /// Addressing (default Mini SSC II, the thesis's choice (ch.5 sec.2), bank 0, narrow
    /// range: 254 steps of 3.9 µs over 1000–2000 µs, 0.16° of surface per step).
    pub protocol: ServoProtocol,
    /// Horizontal tail (default channel 0).
    pub delta_ht: ChannelConfig,
    /// Vertical tail (default channel 1).
    pub delta_vt: ChannelConfig,
    /// Stators (default channel 2).
    pub delta_s: ChannelConfig,
}

impl Default for ServoConfig {
    fn default() -> Self {
        Self {
            protocol: ServoProtocol::MiniSsc {
                bank: 0,
                wide: false,
            },
            delta_ht: ChannelConfig::with_channel(0),
            delta_vt: ChannelConfig::with_channel(1),
            delta_s: ChannelConfig::with_channel(2),
        }
    }
}

/// PID gains of one loop (the sign convention of `mav_control::PidGains`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LoopGains {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain.
    pub ki: f64,
    /// Derivative gain.
    pub kd: f64,
}

/// Gains replacing the autopilot's (`None`: keep what the autopilot was built with).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct GainsConfig {
    /// Altitude loop (δ_HT).
    pub altitude: Option<LoopGains>,
    /// Pitch loop (δ_HT).
    pub pitch: Option<LoopGains>,
    /// Heading loop (δ_VT).
    pub heading: Option<LoopGains>,
    /// Bank loop (δ_S).
    pub bank: Option<LoopGains>,
    /// Airspeed loop (thrust).
    pub airspeed: Option<LoopGains>,
    /// Motor-torque cross-feed to the stators, rad/N.
    pub thrust_to_stator_rad_per_n: Option<f64>,
}

/// A lower and an upper bound.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// The autopilot's command limits (`None`: keep the autopilot's, by default ±0.349 rad on
/// every surface, the CFD tables' range, and 0–5 N of thrust).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct LimitsConfig {
    /// Horizontal tail, rad.
    pub delta_ht_rad: Option<Range>,
    /// Vertical tail, rad.
    pub delta_vt_rad: Option<Range>,
    /// Stators, rad.
    pub delta_s_rad: Option<Range>,
    /// Thrust, N.
    pub thrust_n: Option<Range>,
}

impl LimitsConfig {
    /// `base` with the given ranges in place.
    ///
    /// # Errors
    /// [`FcsError::InvalidConfig`] for a non-finite bound or `min > max`, naming the field.
    pub fn applied_to(&self, base: ChannelLimits) -> Result<ChannelLimits, FcsError> {
        let pick = |name: &'static str, r: Option<Range>, d: Limits| match r {
            None => Ok(d),
            Some(r) => Limits::new(r.min, r.max).map_err(|_| FcsError::InvalidConfig {
                name,
                value: if r.min.is_finite() { r.max } else { r.min },
                reason: "needs finite min <= max",
            }),
        };
        Ok(ChannelLimits {
            delta_ht: pick("limits.delta_ht_rad", self.delta_ht_rad, base.delta_ht)?,
            delta_vt: pick("limits.delta_vt_rad", self.delta_vt_rad, base.delta_vt)?,
            delta_s: pick("limits.delta_s_rad", self.delta_s_rad, base.delta_s)?,
            thrust: pick("limits.thrust_n", self.thrust_n, base.thrust)?,
        })
    }
}

fn check(name: &'static str, value: f64, ok: bool, reason: &'static str) -> Result<(), FcsError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(FcsError::InvalidConfig {
            name,
            value,
            reason,
        })
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), FcsError> {
    check(name, value, value > 0.0, "must be finite and > 0")
}

fn non_negative(name: &'static str, value: f64) -> Result<(), FcsError> {
    check(name, value, value >= 0.0, "must be finite and >= 0")
}

pub(crate) fn finite(name: &'static str, value: f64) -> Result<(), FcsError> {
    check(name, value, true, "must be finite")
}

fn count(name: &'static str, value: u32) -> Result<(), FcsError> {
    check(name, f64::from(value), value >= 1, "must be at least 1")
}

impl FcsConfig {
    /// Checks every field; the first bad one is named with its value.
    ///
    /// # Errors
    /// [`FcsError::InvalidConfig`] for a bad number, [`FcsError::Servo`] for a servo
    /// calibration the board cannot express.
    pub fn validate(&self) -> Result<(), FcsError> {
        check(
            "rate_hz",
            self.rate_hz,
            self.rate_hz > 0.0 && self.rate_hz <= 10_000.0,
            "must lie in (0, 10000] Hz",
        )?;
        let i = &self.imu;
        positive("imu.gyro_range_rps", i.gyro_range_rps)?;
        positive("imu.accel_range_mps2", i.accel_range_mps2)?;
        count("imu.stuck_samples", i.stuck_samples)?;
        let a = &self.air_data;
        finite("air_data.min_altitude_m", a.min_altitude_m)?;
        check(
            "air_data.max_altitude_m",
            a.max_altitude_m,
            a.max_altitude_m > a.min_altitude_m,
            "must exceed air_data.min_altitude_m",
        )?;
        positive("air_data.max_airspeed_mps", a.max_airspeed_mps)?;
        positive("air_data.baro_timeout_s", a.baro_timeout_s)?;
        positive("air_data.max_gnss_position_m", a.max_gnss_position_m)?;
        positive("air_data.max_gnss_speed_mps", a.max_gnss_speed_mps)?;
        let e = &self.estimator;
        non_negative("estimator.gyro_noise_density", e.gyro_noise_density)?;
        non_negative("estimator.gyro_bias_walk", e.gyro_bias_walk)?;
        positive("estimator.accel_noise_std_mps2", e.accel_noise_std_mps2)?;
        // NaN fails `>= 0`; an infinite gate (never skip) is allowed.
        if e.accel_gate_mps2.is_nan() || e.accel_gate_mps2 < 0.0 {
            return Err(FcsError::InvalidConfig {
                name: "estimator.accel_gate_mps2",
                value: e.accel_gate_mps2,
                reason: "must be >= 0 (infinite: never skip)",
            });
        }
        non_negative("estimator.accel_adaptive_gain", e.accel_adaptive_gain)?;
        positive("estimator.gravity_mps2", e.gravity_mps2)?;
        positive(
            "estimator.initial_attitude_std_rad",
            e.initial_attitude_std_rad,
        )?;
        positive("estimator.initial_bias_std_rps", e.initial_bias_std_rps)?;
        positive("estimator.heading_std_rad", e.heading_std_rad)?;
        non_negative(
            "estimator.heading_min_ground_speed_mps",
            e.heading_min_ground_speed_mps,
        )?;
        finite("estimator.initial_heading_rad", e.initial_heading_rad)?;
        positive("estimator.altitude_bandwidth_rps", e.altitude_bandwidth_rps)?;
        positive("estimator.airspeed_bandwidth_rps", e.airspeed_bandwidth_rps)?;
        non_negative("estimator.nominal_airspeed_mps", e.nominal_airspeed_mps)?;
        positive("estimator.max_attitude_std_rad", e.max_attitude_std_rad)?;
        count("estimator.max_gated_in_a_row", e.max_gated_in_a_row)?;
        positive("estimator.roll_time_constant_s", e.roll_time_constant_s)?;
        non_negative("estimator.settle_s", e.settle_s)?;
        positive(
            "estimator.settled_attitude_std_rad",
            e.settled_attitude_std_rad,
        )?;
        if let AlphaSource::Load(l) = e.alpha {
            finite(
                "estimator.alpha.load.alpha_at_zero_load_rad",
                l.alpha_at_zero_load_rad,
            )?;
            positive(
                "estimator.alpha.load.rad_per_load_per_pa",
                l.rad_per_load_per_pa,
            )?;
            positive(
                "estimator.alpha.load.air_density_kgpm3",
                l.air_density_kgpm3,
            )?;
        }
        let f = &self.failsafe;
        count("failsafe.silence_samples", f.silence_samples)?;
        let s = f.surfaces;
        finite("failsafe.surfaces.delta_ht_rad", s.delta_ht_rad)?;
        finite("failsafe.surfaces.delta_vt_rad", s.delta_vt_rad)?;
        finite("failsafe.surfaces.delta_s_rad", s.delta_s_rad)?;
        non_negative("failsafe.thrust_n", f.thrust_n)?;
        non_negative("failsafe.rearm_healthy_s", f.rearm_healthy_s)?;
        let sv = &self.servos;
        for c in [&sv.delta_ht, &sv.delta_vt, &sv.delta_s] {
            c.servo_channel(sv.protocol)?;
        }
        let channels = [sv.delta_ht.channel, sv.delta_vt.channel, sv.delta_s.channel];
        if channels[0] == channels[1] || channels[0] == channels[2] || channels[1] == channels[2] {
            return Err(FcsError::InvalidConfig {
                name: "servos.*.channel",
                value: f64::from(
                    if channels[0] == channels[1] || channels[0] == channels[2] {
                        channels[0]
                    } else {
                        channels[1]
                    },
                ),
                reason: "two surfaces on one channel",
            });
        }
        let g = &self.gains;
        for (name, gains) in [
            ("gains.altitude", g.altitude),
            ("gains.pitch", g.pitch),
            ("gains.heading", g.heading),
            ("gains.bank", g.bank),
            ("gains.airspeed", g.airspeed),
        ] {
            if let Some(k) = gains {
                for v in [k.kp, k.ki, k.kd] {
                    finite(name, v)?;
                }
            }
        }
        if let Some(k) = g.thrust_to_stator_rad_per_n {
            finite("gains.thrust_to_stator_rad_per_n", k)?;
        }
        self.limits.applied_to(ChannelLimits::default())?;
        Ok(())
    }

    /// The sample period, s.
    #[must_use]
    pub fn period_s(&self) -> f64 {
        1.0 / self.rate_hz
    }

    /// A configuration read from TOML text (fields not given keep their defaults), validated.
    ///
    /// ```
    /// let c = mav_fcs::FcsConfig::from_toml_str("rate_hz = 50.0\n[failsafe]\nthrust_n = 1.5\n")?;
    /// assert_eq!(c.rate_hz, 50.0);
    /// assert_eq!(c.failsafe.thrust_n, 1.5);
    /// assert_eq!(c.failsafe.silence_samples, 3);
    /// # Ok::<(), mav_fcs::FcsError>(())
    /// ```
    ///
    /// # Errors
    /// [`FcsError::Toml`] for text that does not parse (an unknown field included), and the
    /// errors of [`validate`](Self::validate).
    #[cfg(feature = "toml")]
    pub fn from_toml_str(text: &str) -> Result<Self, FcsError> {
        let c: Self = toml::from_str(text).map_err(|e| FcsError::Toml(e.to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// The configuration as TOML text ([`from_toml_str`](Self::from_toml_str) reads it back
    /// to an equal configuration).
    ///
    /// # Errors
    /// [`FcsError::Toml`] if a value cannot be written (a non-finite number: a validated
    /// configuration has none).
    #[cfg(feature = "toml")]
    pub fn to_toml_string(&self) -> Result<String, FcsError> {
        toml::to_string(self).map_err(|e| FcsError::Toml(e.to_string()))
    }
}
