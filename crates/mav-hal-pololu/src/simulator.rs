//! A simulated Micro Serial Servo Controller (`std`): decodes the byte stream exactly as
//! the board's protocol defines it and records the servo pulse widths over time.
//!
//! Behaviour modelled (README, "Protocol facts"):
//! - Mini SSC II mode: all 8 outputs on at neutral (1500 µs) from power-up; position → pulse
//!   through [`MiniSscSpan`] (wide 500–2500 µs, narrow ≈ 1000–2000 µs); only servo numbers of
//!   this board's bank (16·bank..16·bank+15) are obeyed.
//! - Pololu mode: outputs off until a position command or command 0 turns them on; range
//!   (default 15), direction, speed (×50 µs/s ramp), neutral (default 1500 µs); commands 2/3
//!   use the working formula `neutral ± (pos − 64|128) · range · 0.5 µs` (inferred, ±1 step).
//! - The bank command is stored and takes effect at [`SimulatedBoard::power_cycle`].
//! - Any malformed byte puts the board in its fatal (red LED) state: it ignores everything
//!   until a power cycle, like the real board.

use crate::calibration::{BOARD_MAX_US, BOARD_MIN_US, MiniSscSpan};
use crate::command::{Command, CommandDecoder, Protocol};
use crate::error::PololuError;
use crate::mini_ssc::MiniSscRange;
use crate::pololu_mode::PololuCommand;

/// A change of a channel's commanded pulse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulseEvent {
    /// Board time, s.
    pub t_s: f64,
    /// Channel 0–7.
    pub channel: u8,
    /// The commanded pulse, µs (`None`: output turned off).
    pub pulse_us: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
struct Servo {
    on: bool,
    reversed: bool,
    range: u8,
    speed: u8,
    neutral_us: f64,
    target_us: f64,
    output_us: f64,
}

impl Servo {
    fn power_up(mode: Protocol) -> Self {
        Self {
            on: mode == Protocol::MiniSsc,
            reversed: false,
            range: 15,
            speed: 0,
            neutral_us: 1500.0,
            target_us: 1500.0,
            output_us: 1500.0,
        }
    }
}

/// The simulated board.
#[derive(Debug, Clone)]
pub struct SimulatedBoard {
    mode: Protocol,
    bank: u8,
    pending_bank: Option<u8>,
    narrow: MiniSscSpan,
    wide: MiniSscSpan,
    decoder: CommandDecoder,
    servos: [Servo; 8],
    t_s: f64,
    fatal: Option<PololuError>,
    history: Vec<PulseEvent>,
    received: Vec<u8>,
    commands: Vec<Command>,
}

impl SimulatedBoard {
    /// A board with its jumper set for `mode`, servo-number setting 0, just powered up.
    #[must_use]
    pub fn new(mode: Protocol) -> Self {
        Self {
            mode,
            bank: 0,
            pending_bank: None,
            narrow: MiniSscSpan::NARROW,
            wide: MiniSscSpan::WIDE,
            decoder: CommandDecoder::new(mode),
            servos: [Servo::power_up(mode); 8],
            t_s: 0.0,
            fatal: None,
            history: Vec::new(),
            received: Vec::new(),
            commands: Vec::new(),
        }
    }

    /// Sets the servo-number setting (as if stored earlier).
    #[must_use]
    pub fn with_bank(mut self, bank: u8) -> Self {
        self.bank = bank;
        self
    }

    /// Sets the Mini SSC spans (narrow, wide).
    #[must_use]
    pub fn with_spans(mut self, narrow: MiniSscSpan, wide: MiniSscSpan) -> Self {
        self.narrow = narrow;
        self.wide = wide;
        self
    }

    /// Advances board time to `t_s` (ramping outputs that have a speed), then processes
    /// `bytes` received at that time.
    pub fn feed(&mut self, t_s: f64, bytes: &[u8]) {
        self.advance_to(t_s);
        self.received.extend_from_slice(bytes);
        for &b in bytes {
            if self.fatal.is_some() {
                return;
            }
            match self.decoder.push(b) {
                None => {}
                Some(Ok(cmd)) => {
                    self.commands.push(cmd);
                    self.apply(cmd);
                }
                Some(Err(e)) => self.fatal = Some(e),
            }
        }
    }

    /// Advances board time, ramping outputs towards their targets at their speeds.
    pub fn advance_to(&mut self, t_s: f64) {
        let dt = t_s - self.t_s;
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        self.t_s = t_s;
        for s in &mut self.servos {
            if s.speed == 0 {
                s.output_us = s.target_us;
            } else {
                let step = f64::from(s.speed) * 50.0 * dt;
                let d = (s.target_us - s.output_us).clamp(-step, step);
                s.output_us += d;
            }
        }
    }

    /// Power cycle: the stored bank takes effect, the fatal state clears, servos reset.
    pub fn power_cycle(&mut self) {
        if let Some(b) = self.pending_bank.take() {
            self.bank = b;
        }
        self.fatal = None;
        self.decoder = CommandDecoder::new(self.mode);
        self.servos = [Servo::power_up(self.mode); 8];
    }

    /// The pulse currently output on `channel`, µs (`None`: off or no such channel).
    #[must_use]
    pub fn pulse_us(&self, channel: u8) -> Option<f64> {
        let s = self.servos.get(usize::from(channel))?;
        s.on.then_some(s.output_us)
    }

    /// The fatal error, if the board is in its red-LED state.
    #[must_use]
    pub fn fatal(&self) -> Option<&PololuError> {
        self.fatal.as_ref()
    }

    /// The servo-number setting in force.
    #[must_use]
    pub fn bank(&self) -> u8 {
        self.bank
    }

    /// Every change of a commanded pulse, in order.
    #[must_use]
    pub fn history(&self) -> &[PulseEvent] {
        &self.history
    }

    /// Every byte received.
    #[must_use]
    pub fn received(&self) -> &[u8] {
        &self.received
    }

    /// Every command decoded.
    #[must_use]
    pub fn commands(&self) -> &[Command] {
        &self.commands
    }

    fn set_target(&mut self, ch: usize, pulse_us: f64) {
        let p = pulse_us.clamp(BOARD_MIN_US, BOARD_MAX_US);
        let s = &mut self.servos[ch];
        let was_on = s.on;
        s.on = true;
        s.target_us = p;
        if s.speed == 0 || !was_on {
            s.output_us = p;
        }
        self.history.push(PulseEvent {
            t_s: self.t_s,
            channel: ch as u8,
            pulse_us: Some(p),
        });
    }

    fn apply(&mut self, cmd: Command) {
        match cmd {
            Command::MiniSsc(c) => {
                if c.bank() != self.bank {
                    return;
                }
                let span = match c.range() {
                    MiniSscRange::Narrow => self.narrow,
                    MiniSscRange::Wide => self.wide,
                };
                self.set_target(usize::from(c.channel()), span.pulse_us(c.position()));
            }
            Command::Pololu(c) => self.apply_pololu(c),
        }
    }

    fn apply_pololu(&mut self, c: PololuCommand) {
        match c {
            PololuCommand::SetBank { bank } => {
                self.pending_bank = Some(bank);
                return;
            }
            PololuCommand::QueryBank => return,
            _ => {}
        }
        let Some(servo) = c.servo() else { return };
        if servo / 8 != self.bank {
            return;
        }
        let ch = usize::from(servo % 8);
        let s = self.servos[ch];
        let sign = if s.reversed { -1.0 } else { 1.0 };
        let step = f64::from(s.range) * 0.5;
        match c {
            PololuCommand::SetParameters {
                on,
                reversed,
                range,
                ..
            } => {
                let s = &mut self.servos[ch];
                s.reversed = reversed;
                s.range = range;
                if s.on != on {
                    s.on = on;
                    self.history.push(PulseEvent {
                        t_s: self.t_s,
                        channel: ch as u8,
                        pulse_us: on.then_some(s.target_us),
                    });
                }
            }
            PololuCommand::SetSpeed { speed, .. } => self.servos[ch].speed = speed,
            PololuCommand::SetPosition7 { position, .. } => {
                let p = s.neutral_us + sign * (f64::from(position) - 64.0) * step;
                self.set_target(ch, p);
            }
            PololuCommand::SetPosition8 { position, .. } => {
                let p = s.neutral_us + sign * (f64::from(position) - 128.0) * step;
                self.set_target(ch, p);
            }
            PololuCommand::SetPositionAbsolute { position, .. } => {
                self.set_target(ch, f64::from(position) / 2.0);
            }
            PololuCommand::SetNeutral { position, .. } => {
                let n = f64::from(position) / 2.0;
                self.servos[ch].neutral_us = n;
                self.set_target(ch, n);
            }
            PololuCommand::SetBank { .. } | PololuCommand::QueryBank => {}
        }
    }
}
