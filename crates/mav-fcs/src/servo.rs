//! Surface angles → servo pulses → board commands, through the calibration of each channel.

use mav_frames::Surfaces;
use mav_hal_pololu::{Command, PololuError, ServoChannel};

use crate::FcsError;
use crate::config::ServoConfig;

/// The most bytes one step's servo commands take (three Pololu-mode commands of 6 bytes).
pub const MAX_SERVO_BYTES: usize = 18;

/// One surface's servo output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoOutput {
    /// Board channel.
    pub channel: u8,
    /// Pulse width, µs (clamped to the channel's travel).
    pub pulse_us: f64,
    /// The command that sets it (a Mini SSC II position 0–254, or a Pololu absolute position).
    pub command: Command,
    /// The requested angle was beyond the travel and clipped.
    pub saturated: bool,
}

/// The three surfaces' servo outputs, in the order δ_HT, δ_VT, δ_S.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servos {
    /// δ_HT, δ_VT, δ_S.
    pub outputs: [ServoOutput; 3],
}

impl Servos {
    /// The bytes to send to the board, written into `buf`; returns how many.
    ///
    /// # Errors
    /// None in practice: every command was built from a validated channel; an encoder error
    /// is passed on rather than hidden.
    pub fn encode(&self, buf: &mut [u8; MAX_SERVO_BYTES]) -> Result<usize, PololuError> {
        let mut n = 0;
        for o in &self.outputs {
            n += o.command.encode_into(&mut buf[n..])?;
        }
        Ok(n)
    }
}

/// The calibrated channels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ServoMap {
    channels: [ServoChannel; 3],
    /// Each channel at its neutral (computed and checked at construction).
    neutral: [ServoOutput; 3],
    /// Each channel's travel as angles, rad (smaller first).
    travel: [(f64, f64); 3],
}

fn output(ch: &ServoChannel, angle_rad: f64) -> Result<ServoOutput, PololuError> {
    let (command, p) = ch.command(angle_rad)?;
    Ok(ServoOutput {
        channel: ch.channel(),
        pulse_us: p.pulse.get(),
        command,
        saturated: p.saturated,
    })
}

impl ServoMap {
    pub(crate) fn new(c: &ServoConfig) -> Result<Self, FcsError> {
        let channels = [
            c.delta_ht.servo_channel(c.protocol)?,
            c.delta_vt.servo_channel(c.protocol)?,
            c.delta_s.servo_channel(c.protocol)?,
        ];
        let neutral = [
            output(&channels[0], 0.0)?,
            output(&channels[1], 0.0)?,
            output(&channels[2], 0.0)?,
        ];
        let travel = channels.map(|c| c.calibration().travel_rad());
        Ok(Self {
            channels,
            neutral,
            travel,
        })
    }

    /// The travel of each surface as angles, rad (smaller first), in the order δ_HT, δ_VT, δ_S.
    pub(crate) fn travel_rad(&self) -> &[(f64, f64); 3] {
        &self.travel
    }

    /// The outputs for `s`. The pulse is clamped into the validated travel, which
    /// `ServoChannel::new` checked encodable, so only a non-finite angle can fail: that
    /// channel gets its neutral (the autopilot's outputs are finite, and so are the validated
    /// failsafe positions, so this does not happen).
    pub(crate) fn map(&self, s: &Surfaces) -> Servos {
        let angles = [s.delta_ht_rad, s.delta_vt_rad, s.delta_s_rad];
        let mut outputs = self.neutral;
        for (k, o) in outputs.iter_mut().enumerate() {
            if let Ok(v) = output(&self.channels[k], angles[k]) {
                *o = v;
            }
        }
        Servos { outputs }
    }
}
