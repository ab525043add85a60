//! Sensors beyond the IMU: a barometer, a pitot-static airspeed sensor and a GNSS receiver.
//!
//! **These models are our assumption.** The thesis flies altitude and heading loops but names
//! no altitude, airspeed or heading sensor; the models and their default numbers are
//! plausible MAV-grade values chosen by this project (each default says where it comes from).
//!
//! Every channel reads
//!
//! ```text
//! reading(tₖ + L) = Q( truth(tₖ) + b(tₖ) + σ · n )
//! b(tₖ₊₁)         = b(tₖ) + β · √T · n'                     (bias random walk)
//! Q(x)            = q · round(x / q)   (q = quantum; Q(x) = x without one; round: half away from 0)
//! tₖ ≈ k · T,     T = 1 / rate
//! ```
//!
//! `σ` is the white-noise standard deviation of one reading (not a density), `b(t₀)` the
//! constant bias of the model, `β` the bias random-walk density (unit/√s), `L` the latency,
//! `n`, `n'` independent N(0, 1) draws. The pitot reads the airspeed's magnitude and reads 0
//! below its [`PitotModel::min_airspeed_mps`]:
//!
//! ```text
//! m = |V(tₖ)| + b(tₖ) + σ · n;   reading = Q(m) if m ≥ V_min, else 0
//! ```
//!
//! # Timing
//!
//! The caller calls `sample` once per step of `step_s` seconds with the current time `t_s` and
//! the current truth. A sensor *captures* the truth on the first call at or after each of its
//! instants `k / rate` (within half a step: the call with `t_s ≥ k/rate − step_s/2`), so over
//! any interval it makes exactly `rate` readings a second, each captured within half a step of
//! its instant (exactly on it when the step divides the period). A capture is *reported*
//! `latency_s` later: on the first call with `t_s ≥ t_capture + latency − step_s/2`. The
//! reading therefore reports the truth of `latency_s` seconds ago, exactly when the latency is a
//! multiple of the step, and otherwise of the latency rounded to the nearest step.
//!
//! The first call captures at once, whatever its time; a sensor cannot read faster than it is
//! called (`rate · step ≤ 1`, else [`EstimationError::RateAboveStepRate`]).
//!
//! Captures waiting out their latency sit in a fixed ring buffer of
//! [`SENSOR_DELAY_CAPACITY`] readings (no heap), so the latency is limited by the sensor's own
//! rate, not by the caller's step: `latency · rate ≤ SENSOR_DELAY_CAPACITY − 2`
//! (else [`EstimationError::LatencyBeyondCapacity`]; 12.4 s at 5 Hz, 1.24 s at 50 Hz). If the
//! caller skips time so that several readings fall due in one call, the newest is returned and
//! the older ones are dropped.
//!
//! # Invalid truth
//!
//! A call with a non-finite time or truth (NaN, ±∞) returns `None` and changes nothing: the
//! sensor behaves as if that call had not happened (a capture due then happens on the next
//! valid call, a reading due then is reported on the next valid call).
//!
//! # Seeds
//!
//! Each sensor has its own [`Gaussian`] stream, seeded by the caller's seed mixed with a
//! per-kind constant, so a barometer and a pitot given the same seed still draw independent
//! noise. Same model, step, seed and inputs: the same readings, bit for bit.

use crate::math::{atan2, ceil, finite, floor, hypot, non_negative, positive, round, sqrt};
use crate::rng::Gaussian;
use crate::{EstimationError, Result};

/// Readings a sensor's delay buffer holds (one per capture at the sensor's own rate): the
/// longest latency is `(SENSOR_DELAY_CAPACITY − 2) / rate`.
pub const SENSOR_DELAY_CAPACITY: usize = 64;

/// Seed mixers: the same caller seed gives each kind of sensor an independent stream.
const BAROMETER_SALT: u64 = 0xBA20_0000_0000_0001;
const PITOT_SALT: u64 = 0x9170_0000_0000_0002;
const GNSS_SALT: u64 = 0x6E55_0000_0000_0003;

// ---------------------------------------------------------------------------------------------
// models

/// Error model of a [`Barometer`] (barometric altitude, m, up positive).
///
/// See the [module docs](self) for the equations. Every default is our assumption.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarometerModel {
    /// Reading rate, Hz. Default 50 Hz (the thesis's IMU decoder rate, ch.5 sec. 1.2; MEMS
    /// barometers convert at this rate or faster).
    pub rate_hz: f64,
    /// White-noise standard deviation of one reading `σ`, m. Default 0.3 m (a MEMS barometer's
    /// altitude noise is of this order at a few tens of Hz).
    pub noise_sd_m: f64,
    /// Constant (initial) bias `b(t₀)`, m. Default 0 (the altitude is zeroed on the ground before
    /// take-off).
    pub bias_m: f64,
    /// Bias random-walk density `β`, m/√s. Default 0 (no drift; weather and temperature make a
    /// real barometer drift, set this to model it).
    pub bias_walk_m_per_sqrt_s: f64,
    /// Latency `L`, s. Default 0.
    pub latency_s: f64,
    /// Quantisation step `q`, m, or `None`. Default `None`.
    pub quantum_m: Option<f64>,
}

impl Default for BarometerModel {
    fn default() -> Self {
        Self {
            rate_hz: 50.0,
            noise_sd_m: 0.3,
            bias_m: 0.0,
            bias_walk_m_per_sqrt_s: 0.0,
            latency_s: 0.0,
            quantum_m: None,
        }
    }
}

impl BarometerModel {
    /// A perfect barometer at `rate_hz`: no noise, bias, latency or quantisation.
    pub fn perfect(rate_hz: f64) -> Self {
        Self {
            rate_hz,
            noise_sd_m: 0.0,
            ..Self::default()
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`], [`EstimationError::NotPositive`] (rate, quantum),
    /// [`EstimationError::Negative`] (noise, bias walk, latency) naming the field and its
    /// value, [`EstimationError::LatencyBeyondCapacity`].
    pub fn validate(&self) -> core::result::Result<(), EstimationError> {
        Timing::new(
            "barometer rate",
            self.rate_hz,
            "barometer latency",
            self.latency_s,
        )?;
        Channel::new(
            &BAROMETER_NAMES,
            self.noise_sd_m,
            self.bias_m,
            self.bias_walk_m_per_sqrt_s,
            self.rate_hz,
        )?;
        quantum("barometer quantum", self.quantum_m)?;
        Ok(())
    }
}

/// Error model of a [`Pitot`] (airspeed, m/s).
///
/// See the [module docs](self) for the equations. Every default is our assumption.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitotModel {
    /// Reading rate, Hz. Default 50 Hz (as the barometer).
    pub rate_hz: f64,
    /// White-noise standard deviation of one reading `σ`, m/s. Default 0.2 m/s (our assumption:
    /// a few pascals of differential-pressure noise at cruise speed). The model keeps `σ`
    /// constant; a real pitot's airspeed noise grows as the speed falls (`σ_V = σ_q / (ρ V)`).
    pub noise_sd_mps: f64,
    /// Constant (initial) bias `b(t₀)`, m/s. Default 0 (the sensor is zeroed at power-on).
    pub bias_mps: f64,
    /// Bias random-walk density `β`, m/s/√s. Default 0.
    pub bias_walk_mps_per_sqrt_s: f64,
    /// Latency `L`, s. Default 0.
    pub latency_s: f64,
    /// Quantisation step `q`, m/s, or `None`. Default `None`.
    pub quantum_mps: Option<f64>,
    /// Smallest readable airspeed `V_min`, m/s: a measured speed below it reads 0. Default
    /// 3 m/s (our assumption: the dynamic pressure `½ ρ V²` is then 5.5 Pa at ρ = 1.225 kg/m³,
    /// a few counts of a small differential-pressure sensor). The reading is never negative: with
    /// 0 only a measured speed below zero (noise at rest) reads 0.
    pub min_airspeed_mps: f64,
}

impl Default for PitotModel {
    fn default() -> Self {
        Self {
            rate_hz: 50.0,
            noise_sd_mps: 0.2,
            bias_mps: 0.0,
            bias_walk_mps_per_sqrt_s: 0.0,
            latency_s: 0.0,
            quantum_mps: None,
            min_airspeed_mps: 3.0,
        }
    }
}

impl PitotModel {
    /// A perfect pitot at `rate_hz`: no noise, bias, latency, quantisation or minimum airspeed.
    pub fn perfect(rate_hz: f64) -> Self {
        Self {
            rate_hz,
            noise_sd_mps: 0.0,
            min_airspeed_mps: 0.0,
            ..Self::default()
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// As [`BarometerModel::validate`], and [`EstimationError::Negative`] /
    /// [`EstimationError::NonFinite`] for the minimum airspeed.
    pub fn validate(&self) -> core::result::Result<(), EstimationError> {
        Timing::new("pitot rate", self.rate_hz, "pitot latency", self.latency_s)?;
        Channel::new(
            &PITOT_NAMES,
            self.noise_sd_mps,
            self.bias_mps,
            self.bias_walk_mps_per_sqrt_s,
            self.rate_hz,
        )?;
        quantum("pitot quantum", self.quantum_mps)?;
        non_negative("pitot min airspeed", self.min_airspeed_mps)?;
        Ok(())
    }
}

/// Error model of a [`Gnss`] receiver: NED position (m) and NED velocity (m/s), each axis its
/// own channel (`[north, east, down]`).
///
/// See the [module docs](self) for the equations. Every default is our assumption.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssModel {
    /// Fix rate, Hz. Default 5 Hz (our assumption: a common navigation rate of small GNSS
    /// receivers).
    pub rate_hz: f64,
    /// Latency `L`, s: a fix is reported `L` after its time of validity. Default 0.2 s (our
    /// assumption: one fix period of processing and transport).
    pub latency_s: f64,
    /// Position white-noise standard deviations `σ`, m, `[north, east, down]`. Default
    /// `[1.5, 1.5, 3.0]` (our assumption for a single-frequency receiver in open sky: about
    /// 1.5 m horizontal, the vertical about twice as poor).
    pub position_noise_sd_m: [f64; 3],
    /// Position constant (initial) biases, m. Default 0.
    pub position_bias_m: [f64; 3],
    /// Position bias random-walk densities `β`, m/√s. Default 0.
    pub position_bias_walk_m_per_sqrt_s: [f64; 3],
    /// Position quantisation step, m, or `None`. Default `None`.
    pub position_quantum_m: Option<f64>,
    /// Velocity white-noise standard deviations `σ`, m/s. Default `[0.1, 0.1, 0.1]` (our
    /// assumption for the Doppler velocity of a small receiver).
    pub velocity_noise_sd_mps: [f64; 3],
    /// Velocity constant (initial) biases, m/s. Default 0.
    pub velocity_bias_mps: [f64; 3],
    /// Velocity bias random-walk densities `β`, m/s/√s. Default 0.
    pub velocity_bias_walk_mps_per_sqrt_s: [f64; 3],
    /// Velocity quantisation step, m/s, or `None`. Default `None`.
    pub velocity_quantum_mps: Option<f64>,
}

impl Default for GnssModel {
    fn default() -> Self {
        Self {
            rate_hz: 5.0,
            latency_s: 0.2,
            position_noise_sd_m: [1.5, 1.5, 3.0],
            position_bias_m: [0.0; 3],
            position_bias_walk_m_per_sqrt_s: [0.0; 3],
            position_quantum_m: None,
            velocity_noise_sd_mps: [0.1; 3],
            velocity_bias_mps: [0.0; 3],
            velocity_bias_walk_mps_per_sqrt_s: [0.0; 3],
            velocity_quantum_mps: None,
        }
    }
}

impl GnssModel {
    /// A perfect receiver at `rate_hz`: no noise, bias, latency or quantisation.
    pub fn perfect(rate_hz: f64) -> Self {
        Self {
            rate_hz,
            latency_s: 0.0,
            position_noise_sd_m: [0.0; 3],
            velocity_noise_sd_mps: [0.0; 3],
            ..Self::default()
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// As [`BarometerModel::validate`]; the names say the axis (`"gnss east velocity bias"`).
    pub fn validate(&self) -> core::result::Result<(), EstimationError> {
        Timing::new("gnss rate", self.rate_hz, "gnss latency", self.latency_s)?;
        self.channels()?;
        quantum("gnss position quantum", self.position_quantum_m)?;
        quantum("gnss velocity quantum", self.velocity_quantum_mps)?;
        Ok(())
    }

    /// The six channels, position then velocity, north-east-down.
    fn channels(&self) -> Result<[Channel; 6]> {
        let mut c = [Channel::default(); 6];
        for axis in 0..3 {
            c[axis] = Channel::new(
                &GNSS_POSITION_NAMES[axis],
                self.position_noise_sd_m[axis],
                self.position_bias_m[axis],
                self.position_bias_walk_m_per_sqrt_s[axis],
                self.rate_hz,
            )?;
        }
        for axis in 0..3 {
            c[3 + axis] = Channel::new(
                &GNSS_VELOCITY_NAMES[axis],
                self.velocity_noise_sd_mps[axis],
                self.velocity_bias_mps[axis],
                self.velocity_bias_walk_mps_per_sqrt_s[axis],
                self.rate_hz,
            )?;
        }
        Ok(c)
    }
}

// ---------------------------------------------------------------------------------------------
// shared machinery (private)

/// The error names of one channel's fields.
struct Names {
    noise_sd: &'static str,
    bias: &'static str,
    bias_walk: &'static str,
}

const BAROMETER_NAMES: Names = Names {
    noise_sd: "barometer noise sd",
    bias: "barometer bias",
    bias_walk: "barometer bias walk",
};
const PITOT_NAMES: Names = Names {
    noise_sd: "pitot noise sd",
    bias: "pitot bias",
    bias_walk: "pitot bias walk",
};
const GNSS_POSITION_NAMES: [Names; 3] = [
    Names {
        noise_sd: "gnss north position noise sd",
        bias: "gnss north position bias",
        bias_walk: "gnss north position bias walk",
    },
    Names {
        noise_sd: "gnss east position noise sd",
        bias: "gnss east position bias",
        bias_walk: "gnss east position bias walk",
    },
    Names {
        noise_sd: "gnss down position noise sd",
        bias: "gnss down position bias",
        bias_walk: "gnss down position bias walk",
    },
];
const GNSS_VELOCITY_NAMES: [Names; 3] = [
    Names {
        noise_sd: "gnss north velocity noise sd",
        bias: "gnss north velocity bias",
        bias_walk: "gnss north velocity bias walk",
    },
    Names {
        noise_sd: "gnss east velocity noise sd",
        bias: "gnss east velocity bias",
        bias_walk: "gnss east velocity bias walk",
    },
    Names {
        noise_sd: "gnss down velocity noise sd",
        bias: "gnss down velocity bias",
        bias_walk: "gnss down velocity bias walk",
    },
];

/// `Ok` for `None` or a finite positive quantum.
fn quantum(name: &'static str, q: Option<f64>) -> Result<()> {
    if let Some(q) = q {
        positive(name, q)?;
    }
    Ok(())
}

/// `Q(x) = q · round(x / q)`, or `x`.
#[inline]
fn quantise(x: f64, q: Option<f64>) -> f64 {
    match q {
        Some(q) => q * round(x / q),
        None => x,
    }
}

/// One scalar channel: white noise, a bias and its random walk.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Channel {
    noise_sd: f64,
    bias: f64,
    /// `β √T`: the bias step per reading.
    walk_per_reading: f64,
}

impl Channel {
    fn new(names: &Names, noise_sd: f64, bias: f64, bias_walk: f64, rate_hz: f64) -> Result<Self> {
        non_negative(names.noise_sd, noise_sd)?;
        finite(names.bias, bias)?;
        non_negative(names.bias_walk, bias_walk)?;
        Ok(Self {
            noise_sd,
            bias,
            walk_per_reading: bias_walk * sqrt(1.0 / rate_hz),
        })
    }

    /// `truth + b + σ n`, then the bias walks. Always two draws, so that the stream of one
    /// channel does not depend on another channel's σ or β being zero.
    #[inline]
    fn measure(&mut self, truth: f64, noise: &mut Gaussian) -> f64 {
        let n = noise.sample();
        let n_walk = noise.sample();
        let m = truth + self.bias + self.noise_sd * n;
        self.bias += self.walk_per_reading * n_walk;
        m
    }
}

/// Rate and latency of one sensor, validated against the buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Timing {
    rate_hz: f64,
    latency_s: f64,
}

impl Timing {
    fn new(
        rate_name: &'static str,
        rate_hz: f64,
        latency_name: &'static str,
        latency_s: f64,
    ) -> Result<Self> {
        positive(rate_name, rate_hz)?;
        non_negative(latency_name, latency_s)?;
        // at most ceil(L·rate) + 2 captures wait at once (see the module docs)
        let slots = (SENSOR_DELAY_CAPACITY - 2) as f64;
        if ceil(latency_s * rate_hz) > slots {
            return Err(EstimationError::LatencyBeyondCapacity {
                name: latency_name,
                latency_s,
                max_s: slots / rate_hz,
                rate_hz,
            });
        }
        Ok(Self { rate_hz, latency_s })
    }
}

/// A capture waiting out its latency.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Stamped<T> {
    t_s: f64,
    value: T,
}

/// When to capture, and the captures waiting to be reported (a fixed ring buffer).
#[derive(Debug, Clone, PartialEq)]
struct Clock<T> {
    timing: Timing,
    half_step_s: f64,
    /// Index `k` of the next capture instant `k / rate` (an integer-valued float; −∞ before
    /// the first call).
    next_instant: f64,
    buffer: [Stamped<T>; SENSOR_DELAY_CAPACITY],
    head: usize,
    len: usize,
}

impl<T: Copy + Default> Clock<T> {
    fn new(
        timing: Timing,
        step_name: &'static str,
        rate_name: &'static str,
        step_s: f64,
    ) -> Result<Self> {
        positive(step_name, step_s)?;
        // one reading per step at most (a relative 1e-9 lets rate = 1/step through rounding)
        if timing.rate_hz * step_s > 1.0 + 1e-9 {
            return Err(EstimationError::RateAboveStepRate {
                name: rate_name,
                rate_hz: timing.rate_hz,
                step_s,
            });
        }
        Ok(Self {
            timing,
            half_step_s: 0.5 * step_s,
            next_instant: f64::NEG_INFINITY,
            buffer: [Stamped::default(); SENSOR_DELAY_CAPACITY],
            head: 0,
            len: 0,
        })
    }

    /// Whether the call at `t_s` captures; if so, the next instant is set.
    #[inline]
    fn capture_due(&mut self, t_s: f64) -> bool {
        let late = t_s + self.half_step_s;
        let rate = self.timing.rate_hz;
        if late < self.next_instant / rate {
            return false;
        }
        // the first instant after this call's window, and never the one just captured again
        // (`late · rate` may round just below the integer that `late ≥ k / rate` passed)
        self.next_instant = f64::max(self.next_instant + 1.0, floor(late * rate) + 1.0);
        true
    }

    fn push(&mut self, t_s: f64, value: T) {
        if self.len == SENSOR_DELAY_CAPACITY {
            // only when the caller skips time (the latency was validated against the buffer)
            self.head = (self.head + 1) % SENSOR_DELAY_CAPACITY;
            self.len -= 1;
        }
        self.buffer[(self.head + self.len) % SENSOR_DELAY_CAPACITY] = Stamped { t_s, value };
        self.len += 1;
    }

    /// The newest capture due at `t_s` (older due ones are dropped).
    fn pop_due(&mut self, t_s: f64) -> Option<Stamped<T>> {
        let late = t_s + self.half_step_s;
        let mut out = None;
        while self.len > 0 {
            let s = self.buffer[self.head];
            if s.t_s + self.timing.latency_s > late {
                break;
            }
            out = Some(s);
            self.head = (self.head + 1) % SENSOR_DELAY_CAPACITY;
            self.len -= 1;
        }
        out
    }
}

// ---------------------------------------------------------------------------------------------
// barometer

/// A seeded barometric altimeter (altitude above the reference, m, up positive: `−p_D`).
///
/// ```
/// use mav_estimation::{Barometer, BarometerModel};
/// // 50 Hz barometer called at 100 Hz: a reading every other step
/// let model = BarometerModel { noise_sd_m: 0.0, bias_m: 0.5, ..Default::default() };
/// let mut baro = Barometer::new(model, 0.01, 1)?;
/// assert_eq!(baro.sample(0.00, 10.0), Some(10.5));
/// assert_eq!(baro.sample(0.01, 10.0), None);
/// assert_eq!(baro.sample(0.02, 10.0), Some(10.5));
/// # Ok::<(), mav_estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Barometer {
    model: BarometerModel,
    step_s: f64,
    channel: Channel,
    clock: Clock<f64>,
    noise: Gaussian,
}

impl Barometer {
    /// A barometer called every `step_s` seconds, noise seeded by `seed`.
    ///
    /// # Errors
    /// Those of [`BarometerModel::validate`]; [`EstimationError::NotPositive`] /
    /// [`EstimationError::NonFinite`] for the step (`"barometer step"`);
    /// [`EstimationError::RateAboveStepRate`] if `rate · step > 1`.
    pub fn new(
        model: BarometerModel,
        step_s: f64,
        seed: u64,
    ) -> core::result::Result<Self, EstimationError> {
        model.validate()?;
        let timing = Timing::new(
            "barometer rate",
            model.rate_hz,
            "barometer latency",
            model.latency_s,
        )?;
        let channel = Channel::new(
            &BAROMETER_NAMES,
            model.noise_sd_m,
            model.bias_m,
            model.bias_walk_m_per_sqrt_s,
            model.rate_hz,
        )?;
        Ok(Self {
            model,
            step_s,
            channel,
            clock: Clock::new(timing, "barometer step", "barometer rate", step_s)?,
            noise: Gaussian::new(seed ^ BAROMETER_SALT),
        })
    }

    /// Called every step with the time and the true altitude (m, up positive); the altitude
    /// reading when one is reported this step (see the [module docs](self) for the timing).
    /// A non-finite input returns `None` and changes nothing.
    pub fn sample(&mut self, t_s: f64, true_altitude_m: f64) -> Option<f64> {
        if !t_s.is_finite() || !true_altitude_m.is_finite() {
            return None;
        }
        if self.clock.capture_due(t_s) {
            let m = self.channel.measure(true_altitude_m, &mut self.noise);
            self.clock.push(t_s, quantise(m, self.model.quantum_m));
        }
        self.clock.pop_due(t_s).map(|s| s.value)
    }

    /// The error model.
    pub fn model(&self) -> &BarometerModel {
        &self.model
    }

    /// The caller's step, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The bias the next capture will carry, m.
    pub fn bias_m(&self) -> f64 {
        self.channel.bias
    }
}

// ---------------------------------------------------------------------------------------------
// pitot

/// A seeded pitot-static airspeed sensor (m/s).
///
/// It reads the magnitude of the airspeed (a pitot measures the dynamic pressure `½ ρ V²`,
/// which has no sign), and 0 when the measured speed is below
/// [`PitotModel::min_airspeed_mps`], as in a hover.
///
/// ```
/// use mav_estimation::{Pitot, PitotModel};
/// let model = PitotModel { noise_sd_mps: 0.0, ..Default::default() }; // V_min = 3 m/s
/// let mut pitot = Pitot::new(model, 0.02, 2)?;
/// assert_eq!(pitot.sample(0.00, 12.0), Some(12.0));
/// assert_eq!(pitot.sample(0.02, 1.0), Some(0.0)); // below V_min
/// # Ok::<(), mav_estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Pitot {
    model: PitotModel,
    step_s: f64,
    channel: Channel,
    clock: Clock<f64>,
    noise: Gaussian,
}

impl Pitot {
    /// A pitot called every `step_s` seconds, noise seeded by `seed`.
    ///
    /// # Errors
    /// Those of [`PitotModel::validate`]; for the step (`"pitot step"`) and the rate as
    /// [`Barometer::new`].
    pub fn new(
        model: PitotModel,
        step_s: f64,
        seed: u64,
    ) -> core::result::Result<Self, EstimationError> {
        model.validate()?;
        let timing = Timing::new(
            "pitot rate",
            model.rate_hz,
            "pitot latency",
            model.latency_s,
        )?;
        let channel = Channel::new(
            &PITOT_NAMES,
            model.noise_sd_mps,
            model.bias_mps,
            model.bias_walk_mps_per_sqrt_s,
            model.rate_hz,
        )?;
        Ok(Self {
            model,
            step_s,
            channel,
            clock: Clock::new(timing, "pitot step", "pitot rate", step_s)?,
            noise: Gaussian::new(seed ^ PITOT_SALT),
        })
    }

    /// Called every step with the time and the true airspeed (m/s; its magnitude is read);
    /// the airspeed reading when one is reported this step: 0 below the minimum airspeed,
    /// otherwise quantised. A non-finite input returns `None` and changes nothing.
    pub fn sample(&mut self, t_s: f64, true_airspeed_mps: f64) -> Option<f64> {
        if !t_s.is_finite() || !true_airspeed_mps.is_finite() {
            return None;
        }
        if self.clock.capture_due(t_s) {
            let truth = if true_airspeed_mps < 0.0 {
                -true_airspeed_mps
            } else {
                true_airspeed_mps
            };
            let m = self.channel.measure(truth, &mut self.noise);
            let reading = if m < self.model.min_airspeed_mps {
                0.0
            } else {
                quantise(m, self.model.quantum_mps)
            };
            self.clock.push(t_s, reading);
        }
        self.clock.pop_due(t_s).map(|s| s.value)
    }

    /// The error model.
    pub fn model(&self) -> &PitotModel {
        &self.model
    }

    /// The caller's step, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The bias the next capture will carry, m/s.
    pub fn bias_mps(&self) -> f64 {
        self.channel.bias
    }
}

// ---------------------------------------------------------------------------------------------
// GNSS

/// One GNSS fix.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GnssFix {
    /// Time of validity, s: the time of the truth it measures (`latency` before it is
    /// reported).
    pub t_s: f64,
    /// Position, NED, m.
    pub position_ned_m: [f64; 3],
    /// Velocity, NED, m/s.
    pub velocity_ned_mps: [f64; 3],
}

impl GnssFix {
    /// Horizontal speed `√(v_N² + v_E²)`, m/s.
    pub fn ground_speed_mps(&self) -> f64 {
        hypot(self.velocity_ned_mps[0], self.velocity_ned_mps[1])
    }

    /// Course over ground `atan2(v_E, v_N)`, rad in `[−π, π]` (0 north, π/2 east). This is
    /// the direction of travel, not the heading; at a ground speed of a few velocity σ or
    /// less (a hover) it is noise.
    pub fn course_rad(&self) -> f64 {
        atan2(self.velocity_ned_mps[1], self.velocity_ned_mps[0])
    }
}

/// A seeded GNSS receiver: NED position and velocity at its own (low) rate, reported after a
/// latency, each fix stamped with its time of validity.
///
/// ```
/// use mav_estimation::{Gnss, GnssModel};
/// // perfect 5 Hz receiver with the default 0.2 s latency, called at 50 Hz
/// let model = GnssModel { latency_s: 0.2, ..GnssModel::perfect(5.0) };
/// let mut gnss = Gnss::new(model, 0.02, 3)?;
/// let mut fixes = 0;
/// for k in 0..50 {
///     let t = k as f64 * 0.02;
///     let v = [3.0, 4.0, 0.0];
///     if let Some(fix) = gnss.sample(t, [v[0] * t, v[1] * t, -10.0], v) {
///         assert!((fix.t_s - (t - 0.2)).abs() < 1e-12); // valid 0.2 s ago
///         assert!((fix.position_ned_m[0] - 3.0 * fix.t_s).abs() < 1e-12);
///         assert_eq!(fix.ground_speed_mps(), 5.0);
///         fixes += 1;
///     }
/// }
/// assert_eq!(fixes, 4); // reported at 0.2, 0.4, 0.6 and 0.8 s
/// # Ok::<(), mav_estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Gnss {
    model: GnssModel,
    step_s: f64,
    /// Position then velocity, north-east-down.
    channels: [Channel; 6],
    clock: Clock<([f64; 3], [f64; 3])>,
    noise: Gaussian,
}

impl Gnss {
    /// A receiver called every `step_s` seconds, noise seeded by `seed`.
    ///
    /// # Errors
    /// Those of [`GnssModel::validate`]; for the step (`"gnss step"`) and the rate as
    /// [`Barometer::new`].
    pub fn new(
        model: GnssModel,
        step_s: f64,
        seed: u64,
    ) -> core::result::Result<Self, EstimationError> {
        model.validate()?;
        let timing = Timing::new("gnss rate", model.rate_hz, "gnss latency", model.latency_s)?;
        Ok(Self {
            model,
            step_s,
            channels: model.channels()?,
            clock: Clock::new(timing, "gnss step", "gnss rate", step_s)?,
            noise: Gaussian::new(seed ^ GNSS_SALT),
        })
    }

    /// Called every step with the time, the true NED position (m) and velocity (m/s); the fix
    /// when one is reported this step. A non-finite input returns `None` and changes nothing.
    pub fn sample(
        &mut self,
        t_s: f64,
        true_position_ned: [f64; 3],
        true_velocity_ned: [f64; 3],
    ) -> Option<GnssFix> {
        if !t_s.is_finite()
            || true_position_ned.iter().any(|x| !x.is_finite())
            || true_velocity_ned.iter().any(|x| !x.is_finite())
        {
            return None;
        }
        if self.clock.capture_due(t_s) {
            let (mut p, mut v) = ([0.0; 3], [0.0; 3]);
            for axis in 0..3 {
                let m = self.channels[axis].measure(true_position_ned[axis], &mut self.noise);
                p[axis] = quantise(m, self.model.position_quantum_m);
            }
            for axis in 0..3 {
                let m = self.channels[3 + axis].measure(true_velocity_ned[axis], &mut self.noise);
                v[axis] = quantise(m, self.model.velocity_quantum_mps);
            }
            self.clock.push(t_s, (p, v));
        }
        self.clock.pop_due(t_s).map(|s| GnssFix {
            t_s: s.t_s,
            position_ned_m: s.value.0,
            velocity_ned_mps: s.value.1,
        })
    }

    /// The error model.
    pub fn model(&self) -> &GnssModel {
        &self.model
    }

    /// The caller's step, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The position biases the next fix will carry, m, NED.
    pub fn position_bias_m(&self) -> [f64; 3] {
        [
            self.channels[0].bias,
            self.channels[1].bias,
            self.channels[2].bias,
        ]
    }

    /// The velocity biases the next fix will carry, m/s, NED.
    pub fn velocity_bias_mps(&self) -> [f64; 3] {
        [
            self.channels[3].bias,
            self.channels[4].bias,
            self.channels[5].bias,
        ]
    }
}
