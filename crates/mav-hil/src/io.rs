//! The flight computer behind its byte interfaces: IMU bytes in, servo bytes out. The one
//! piece of code the software-in-the-loop flights, the replay and a real-time runner share,
//! so that a log recorded by any of them replays bit for bit.
//!
//! ```text
//! step(record):  re-arm if asked -> IMU bytes -> LandMark 10 decoder -> the last sample
//!                decoded this step (if any) -> flight computer step -> servo bytes
//! ```

use mav_fcs::{FcsError, FlightComputer, ImuReading, Inputs, Output, StatusChange};
use mav_hal_landmark10::{Config as Lm10Config, Decoder, Lm10Error, Stats};

use crate::log::StepRecord;

/// What one [`ComputerIo::step`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct IoStep<M> {
    /// The flight computer's output.
    pub output: Output<M>,
    /// The answer to this step's re-arm request, if there was one.
    pub rearm: Option<Result<StatusChange, FcsError>>,
    /// The servo bytes to write (the first `sent_len` of them).
    pub sent: [u8; mav_fcs::servo::MAX_SERVO_BYTES],
    /// How many servo bytes.
    pub sent_len: usize,
}

impl<M> IoStep<M> {
    /// The servo bytes to write.
    #[must_use]
    pub fn sent(&self) -> &[u8] {
        &self.sent[..self.sent_len]
    }
}

/// The flight computer with its IMU decoder.
#[derive(Debug, Clone)]
pub struct ComputerIo<M> {
    fcs: FlightComputer<M>,
    decoder: Decoder,
}

impl<M: Copy + PartialEq + core::fmt::Debug> ComputerIo<M> {
    /// The computer `fcs` reading a LandMark 10 configured as `lm10`.
    ///
    /// # Errors
    /// A bad LandMark 10 configuration.
    pub fn new(fcs: FlightComputer<M>, lm10: &Lm10Config) -> Result<Self, Lm10Error> {
        Ok(Self {
            fcs,
            decoder: Decoder::new(lm10)?,
        })
    }

    /// The flight computer.
    #[must_use]
    pub fn computer(&self) -> &FlightComputer<M> {
        &self.fcs
    }

    /// Aligns the computer to a known attitude ([`FlightComputer::align`]).
    ///
    /// # Errors
    /// As [`FlightComputer::align`].
    pub fn align(
        &mut self,
        t_s: f64,
        attitude_rad: [f64; 3],
        gyro_bias_rps: [f64; 3],
    ) -> Result<(), mav_fcs::FcsError> {
        self.fcs.align(t_s, attitude_rad, gyro_bias_rps)
    }

    /// Tells the computer that its servo link failed at `t_s` (FAILSAFE; see
    /// [`FlightComputer::servo_link_lost`]).
    pub fn servo_link_lost(&mut self, t_s: f64) -> Option<StatusChange> {
        self.fcs.servo_link_lost(t_s)
    }

    /// The decoder's statistics.
    #[must_use]
    pub fn decoder_stats(&self) -> Stats {
        self.decoder.stats()
    }

    /// One step with the inputs of `record`; `tamper` may change the decoded IMU sample
    /// before the computer sees it (fault injection past the wire: a NaN the wire format
    /// cannot carry). Allocates nothing.
    pub fn step(
        &mut self,
        record: &StepRecord,
        tamper: impl FnOnce(&mut Option<ImuReading>),
    ) -> IoStep<M> {
        let rearm = record.rearm.then(|| self.fcs.rearm(record.t_s));
        let mut imu = None;
        self.decoder.feed(&record.imu_bytes, |r| {
            if let Ok(s) = r {
                imu = Some(ImuReading::from(&s));
            }
        });
        tamper(&mut imu);
        let inputs = Inputs {
            imu,
            baro_altitude_m: record.baro_altitude_m,
            airspeed_mps: record.airspeed_mps,
            gnss: record.gnss,
        };
        let output = self.fcs.step(record.t_s, &inputs);
        let mut sent = [0u8; mav_fcs::servo::MAX_SERVO_BYTES];
        // the commands were built from validated channels: encoding cannot fail
        let sent_len = output.servos.encode(&mut sent).unwrap_or(0);
        IoStep {
            output,
            rearm,
            sent,
            sent_len,
        }
    }
}
