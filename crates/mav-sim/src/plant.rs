//! The plant side of the hardware loop: what the flight computer's cables connect to. From
//! the 6-DOF state it makes the LandMark 10's bytes (IMU errors, quantisation, wire faults)
//! and the air-data and GNSS readings; from the servo bytes it makes the surfaces (simulated
//! board, calibration, servo model). The software-in-the-loop flights ([`crate::sitl`], in
//! lockstep) and the real-time plant emulator ([`crate::emulator`], over serial ports) both
//! use it.

use mav_aero::AeroModel;
use mav_control::{Actuator, ActuatorOptions, Limits, SampleTime, Siso};
use mav_dynamics::environment::{Atmosphere, WindField};
use mav_dynamics::{Aircraft, Controls, Outputs, State};
use mav_estimation::{Barometer, Gnss, GnssFix, ImuErrors, Pitot};
use mav_frames::Surfaces;
use mav_hal_landmark10 as lm10;
use mav_hal_pololu::{Protocol, ServoChannel, SimulatedBoard};
use nalgebra::Vector3;

use crate::flights::FlightError;
use crate::sitl::{Fault, SitlOptions};

/// What the plant's sensors produced at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    /// The LandMark 10's bytes on the wire (after wire faults); `imu_len` of them (0 in a
    /// silence).
    pub imu_bytes: [u8; lm10::FRAME_LEN],
    /// How many IMU bytes were sent.
    pub imu_len: usize,
    /// Barometric altitude, m, when the barometer reads.
    pub baro_altitude_m: Option<f64>,
    /// Airspeed, m/s, when the pitot reads.
    pub airspeed_mps: Option<f64>,
    /// A GNSS fix, when one is reported.
    pub gnss: Option<GnssFix>,
    /// A NaN sample is to be injected past the decoder ([`Fault::NanSample`]).
    pub nan_sample: bool,
}

impl Sensed {
    /// The IMU bytes sent.
    #[must_use]
    pub fn imu(&self) -> &[u8] {
        &self.imu_bytes[..self.imu_len]
    }
}

/// The true motion the sensors measure at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Body rates p, q, r, rad/s.
    pub rates_body_rps: [f64; 3],
    /// Specific force in body axes (what an ideal accelerometer reads), m/s².
    pub specific_force_body_mps2: [f64; 3],
    /// Altitude, m (positive up).
    pub altitude_m: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Position north, east, down, m.
    pub position_ned_m: [f64; 3],
    /// Velocity north, east, down, m/s.
    pub velocity_ned_mps: [f64; 3],
}

impl Motion {
    /// A vehicle at rest at `altitude_m`, pitched `pitch_rad` (wings level, no rotation):
    /// the accelerometer reads `−Rᵀ g e₃ = [g sin θ, 0, −g cos θ]`. The prototype on the
    /// table rests at pitch 90 deg (thesis ch.5 sec.3).
    #[must_use]
    pub fn at_rest(pitch_rad: f64, altitude_m: f64, gravity_mps2: f64) -> Self {
        let (s, c) = pitch_rad.sin_cos();
        Self {
            rates_body_rps: [0.0; 3],
            specific_force_body_mps2: [gravity_mps2 * s, 0.0, -gravity_mps2 * c],
            altitude_m,
            airspeed_mps: 0.0,
            position_ned_m: [0.0, 0.0, -altitude_m],
            velocity_ned_mps: [0.0; 3],
        }
    }
}

/// What the servos did over one period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuated {
    /// The surfaces in place over the period (the mean of the servo positions at its two
    /// ends: the integral of the servo's motion, to second order), rad.
    pub surfaces: Surfaces,
    /// The board's pulses, µs (δ_HT, δ_VT, δ_S; 0 before the first command).
    pub pulse_us: [f64; 3],
}

/// The plant side; see the [module docs](self).
#[derive(Debug, Clone)]
pub struct Plant {
    period_s: f64,
    dt: SampleTime,
    imu_errors: ImuErrors,
    encoder: lm10::Encoder,
    baro: Barometer,
    pitot: Pitot,
    gnss: Gnss,
    board: SimulatedBoard,
    channels: [ServoChannel; 3],
    servo: [Actuator; 3],
    faults: Vec<Fault>,
    garbage: mav_estimation::rng::SmallRng,
    corrupt_left: usize,
    frozen_gyro: Option<[i16; 3]>,
    counter: u8,
    thrust_n: f64,
    bit_errors: u64,
}

/// True specific force of the state under `controls`, body axes, m/s²:
/// `f = v̇_b + ω × v_b − Rᵀ g e₃` (the accelerometer's reading).
pub(crate) fn specific_force<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    t_s: f64,
    state: &State,
    controls: &Controls,
) -> Result<[f64; 3], mav_dynamics::DynamicsError> {
    let (_, out) = aircraft.evaluate(t_s, &state.to_vector(), controls)?;
    let a = out.accelerations;
    let v = state.velocity_body;
    let w = state.rates_body;
    let (v, w) = ([v.x(), v.y(), v.z()], [w.x(), w.y(), w.z()]);
    let e = state.euler();
    let (sr, cr) = e.roll_rad.sin_cos();
    let (sp, cp) = e.pitch_rad.sin_cos();
    let g = aircraft.gravity_mps2();
    let gb = [-g * sp, g * sr * cp, g * cr * cp];
    Ok([
        a[0] + (w[1] * v[2] - w[2] * v[1]) - gb[0],
        a[1] + (w[2] * v[0] - w[0] * v[2]) - gb[1],
        a[2] + (w[0] * v[1] - w[1] * v[0]) - gb[2],
    ])
}

impl Plant {
    /// The plant of `sitl` (sensor models, LandMark 10 format, servo board and dynamics,
    /// faults), its servos starting at `trim` (a trimmed start), seeded by `sitl.seed`.
    ///
    /// # Errors
    /// A bad sensor, servo or LandMark 10 configuration.
    pub fn new(sitl: &SitlOptions, trim: &Controls) -> Result<Self, FlightError> {
        let period_s = sitl.fcs.period_s();
        let seed = sitl.seed;
        let protocol = match sitl.fcs.servos.protocol {
            mav_fcs::ServoProtocol::MiniSsc { .. } => Protocol::MiniSsc,
            mav_fcs::ServoProtocol::Pololu { .. } => Protocol::Pololu,
        };
        let c = sitl.fcs.servos;
        let channels = [
            c.delta_ht.servo_channel(c.protocol)?,
            c.delta_vt.servo_channel(c.protocol)?,
            c.delta_s.servo_channel(c.protocol)?,
        ];
        let s = trim.surfaces;
        let start = [s.delta_ht_rad, s.delta_vt_rad, s.delta_s_rad];
        let mut servo = Vec::with_capacity(3);
        for (ch, x0) in channels.iter().zip(start) {
            let (lo, hi) = ch.calibration().travel_rad();
            let mut a = Actuator::new(ActuatorOptions {
                position_limits: Some(Limits::new(lo, hi)?),
                ..sitl.servo
            })?;
            a.set_position(x0)?;
            servo.push(a);
        }
        let servo: [Actuator; 3] = servo
            .try_into()
            .map_err(|_| "three servos expected".to_string())?;
        Ok(Self {
            period_s,
            dt: SampleTime::new(period_s)?,
            imu_errors: ImuErrors::new(sitl.imu, period_s, seed)?,
            encoder: lm10::Encoder::new(&sitl.lm10)?,
            baro: Barometer::new(sitl.barometer, period_s, seed)?,
            pitot: Pitot::new(sitl.pitot, period_s, seed)?,
            gnss: Gnss::new(sitl.gnss, period_s, seed)?,
            board: SimulatedBoard::new(protocol),
            channels,
            servo,
            faults: sitl.faults.clone(),
            garbage: mav_estimation::rng::seeded(seed ^ 0x5eed_b17e),
            corrupt_left: 0,
            frozen_gyro: None,
            counter: 0,
            thrust_n: trim.thrust_n,
            bit_errors: 0,
        })
    }

    /// The controls in place now: the servo positions and the last thrust command.
    #[must_use]
    pub fn controls(&self) -> Controls {
        Controls {
            surfaces: Surfaces {
                delta_ht_rad: self.servo[0].position(),
                delta_vt_rad: self.servo[1].position(),
                delta_s_rad: self.servo[2].position(),
            },
            thrust_n: self.thrust_n,
        }
    }

    fn at(&self, t: f64, t0: f64) -> bool {
        (t - t0).abs() < 0.5 * self.period_s
    }

    /// The sensors at time `t_s` on `state` (`outputs` from the simulation driver).
    ///
    /// # Errors
    /// The model's, evaluating the specific force.
    pub fn sense<A: AeroModel, W: WindField, E: Atmosphere>(
        &mut self,
        aircraft: &Aircraft<A, W, E>,
        t_s: f64,
        state: &State,
        outputs: &Outputs,
    ) -> Result<Sensed, FlightError> {
        let f = specific_force(aircraft, t_s, state, &self.controls())?;
        let w = state.rates_body;
        let p = state.position_ned;
        let v = state.velocity_ned();
        Ok(self.sense_motion(
            t_s,
            &Motion {
                rates_body_rps: [w.x(), w.y(), w.z()],
                specific_force_body_mps2: f,
                altitude_m: state.altitude_m(),
                airspeed_mps: outputs.air.airspeed_mps,
                position_ned_m: [p.north(), p.east(), p.down()],
                velocity_ned_mps: [v.north(), v.east(), v.down()],
            },
        ))
    }

    /// The sensors at time `t_s` on a motion given directly (a vehicle held by hand or resting
    /// on a table, with no flight model: see [`Motion::at_rest`]).
    pub fn sense_motion(&mut self, t_s: f64, m: &Motion) -> Sensed {
        let t = t_s;
        let half = 0.5 * self.period_s;
        for i in 0..self.faults.len() {
            if let Fault::GyroBiasStep { t_s, step_rps } = self.faults[i] {
                if self.at(t, t_s) {
                    self.imu_errors.shift_gyro_bias(&Vector3::from(step_rps));
                }
            }
        }
        let reading = self.imu_errors.corrupt(
            &Vector3::from(m.rates_body_rps),
            &Vector3::from(m.specific_force_body_mps2),
        );
        let motion = lm10::Motion {
            rate_body_rps: reading.gyro_rps.into(),
            accel_body_mps2: reading.specific_force_mps2.into(),
            temperature_c: 25.0,
        };
        let mut raw = self.encoder.raw(&motion, self.counter, 0);
        self.counter = self.counter.wrapping_add(1);
        let mut silent = false;
        let mut nan_sample = false;
        let mut bit_error_rate = 0.0;
        for i in 0..self.faults.len() {
            match self.faults[i] {
                Fault::GyroStuck { from_s } if t >= from_s - half => {
                    raw.gyro = *self.frozen_gyro.get_or_insert(raw.gyro);
                }
                Fault::Silence { from_s, duration_s }
                    if t >= from_s - half && t < from_s + duration_s - half =>
                {
                    silent = true;
                }
                Fault::CorruptBytes { t_s, bytes } if self.at(t, t_s) => {
                    self.corrupt_left += bytes;
                }
                Fault::NanSample { t_s } if self.at(t, t_s) => nan_sample = true,
                Fault::BitErrors { from_s, rate } if t >= from_s - half => {
                    bit_error_rate = rate;
                }
                _ => {}
            }
        }
        let mut bytes = self.encoder.encode(&raw);
        for b in &mut bytes {
            if self.corrupt_left > 0 {
                *b = rand::RngCore::next_u64(&mut self.garbage) as u8;
                self.corrupt_left -= 1;
            }
            if bit_error_rate > 0.0 {
                for bit in 0..8 {
                    // uniform in [0, 1) from the top 53 bits
                    let u: f64 = rand::Rng::random(&mut self.garbage);
                    if u < bit_error_rate {
                        *b ^= 1 << bit;
                        self.bit_errors += 1;
                    }
                }
            }
        }
        Sensed {
            imu_bytes: bytes,
            imu_len: if silent { 0 } else { bytes.len() },
            baro_altitude_m: self.baro.sample(t, m.altitude_m),
            airspeed_mps: self.pitot.sample(t, m.airspeed_mps),
            gnss: self.gnss.sample(t, m.position_ned_m, m.velocity_ned_mps),
            nan_sample,
        }
    }

    /// The servo bytes received at `t_s` and the thrust command; the surfaces over the next
    /// period.
    pub fn actuate(&mut self, t_s: f64, servo_bytes: &[u8], thrust_n: f64) -> Actuated {
        self.board.feed(t_s, servo_bytes);
        let mut pulse_us = [0.0; 3];
        let start = self.controls().surfaces;
        let start = [start.delta_ht_rad, start.delta_vt_rad, start.delta_s_rad];
        for (j, pulse) in pulse_us.iter_mut().enumerate() {
            let ch = &self.channels[j];
            let hold = self.servo[j].position();
            let command = match self.board.pulse_us(ch.channel()) {
                Some(us) => {
                    *pulse = us;
                    mav_hal_pololu::PulseUs::new(us).map_or(hold, |p| ch.calibration().angle_rad(p))
                }
                None => hold,
            };
            self.servo[j].step(self.dt, command);
        }
        if thrust_n.is_finite() {
            self.thrust_n = thrust_n;
        }
        let mean = |j: usize| 0.5 * (start[j] + self.servo[j].position());
        Actuated {
            surfaces: Surfaces {
                delta_ht_rad: mean(0),
                delta_vt_rad: mean(1),
                delta_s_rad: mean(2),
            },
            pulse_us,
        }
    }

    /// Bits flipped on the IMU wire by [`Fault::BitErrors`].
    #[must_use]
    pub fn bit_errors(&self) -> u64 {
        self.bit_errors
    }

    /// The thrust commanded last, N.
    #[must_use]
    pub fn thrust_n(&self) -> f64 {
        self.thrust_n
    }

    /// The board's pulses on the three surfaces' channels (δ_HT, δ_VT, δ_S), µs.
    #[must_use]
    pub fn final_pulses_us(&self) -> [Option<f64>; 3] {
        self.channels.map(|c| self.board.pulse_us(c.channel()))
    }

    /// The simulated servo board (its pulses and what it received).
    #[must_use]
    pub fn board(&self) -> &SimulatedBoard {
        &self.board
    }
}
