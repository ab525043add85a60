//! The thesis's hardware-in-the-loop pitch tests (ch.5 sec.3, Figs 5.12-5.15): the pitch
//! autopilot of ch.4 sec.7.1 (PID: P 1.5, I 0.4, D 0.1 in the K_a convention) driving the
//! horizontal tail through the real driver path, against a sinusoidal and a step pitch
//! command.
//!
//! ```text
//! modes:  Hold (hold_s)  ->  Sine: + a_sine sin(2π τ / period_s), one cycle, then settle_s
//!         ->  Settle (settle_s)  ->  Step: + a_step from τ = 0 (step_s)  ->  End (hold)
//!         pitch loop on throughout (reference: the trim pitch, or the rest attitude); the
//!         heading and bank loops hold the wings level in flight (the 6-DOF model is
//!         laterally unstable without them, thesis ch.4 sec.5); thrust at the trim
//! measured per window, against the last second of the mode before it (the baseline):
//!   pitch change  = max |θ̂ − θ̂_base|   (θ̂: the flight computer's pitch, the thesis's
//!                                        "attitude change feedback")
//!   δ_HT change   = max |δ_HT − δ_HT,base| (the command written to the servo)
//! ```
//!
//! The thesis's simulation: a 0.5 rad sinusoidal command gave about 0.02 rad of δ_HT and about
//! 0.3 rad of pitch change (Fig 5.12); a 0.1 rad step (Fig 5.14). On the real prototype the
//! command was 0.8 rad (sine) and 0.5 rad (step) while the model rested on the table at
//! 90 deg pitch or was moved by hand (Figs 5.13, 5.15). The thesis does not state the sine's
//! period; ours is [`PitchTest::THESIS_SIMULATION`]'s (an assumption, docs/hardware-loop.md).

use mav_control::{
    Excitation, ExitCondition, FlightMode, LoopSet, ReferenceChannel, References, SignalShape,
};
use mav_dynamics::Controls;
use mav_fcs::Status;
use mav_trim::TrimPoint;

use crate::flights::FlightError;
use crate::plant::Motion;
use crate::pty::Bench;

/// The test's modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PitchTestMode {
    /// Holding the reference before the sine.
    Hold,
    /// The sinusoidal command.
    Sine,
    /// Holding between the two tests.
    Settle,
    /// The step command.
    Step,
    /// Holding after the step (back to the reference).
    End,
}

impl PitchTestMode {
    /// A name for people.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Hold => "hold",
            Self::Sine => "sine",
            Self::Settle => "settle",
            Self::Step => "step",
            Self::End => "end",
        }
    }
}

/// The commands and timing of a pitch test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchTest {
    /// Sine amplitude, rad.
    pub sine_rad: f64,
    /// Sine period, s.
    pub period_s: f64,
    /// Step size, rad.
    pub step_rad: f64,
    /// Hold before the sine, s.
    pub hold_s: f64,
    /// Hold after the sine's cycle and between the tests, s.
    pub settle_s: f64,
    /// Duration of the step, s.
    pub step_s: f64,
}

impl PitchTest {
    /// The thesis's simulation test (Figs 5.12, 5.14): a 0.5 rad sine and a 0.1 rad step.
    /// The sine's period, 4 s, is ours (the thesis does not give it): slow enough for the
    /// vehicle to follow about half of it, as the thesis's 0.3 of 0.5 rad suggests.
    pub const THESIS_SIMULATION: Self = Self {
        sine_rad: 0.5,
        period_s: 4.0,
        step_rad: 0.1,
        hold_s: 1.5,
        settle_s: 1.5,
        step_s: 3.0,
    };

    /// The thesis's test of the real prototype (Figs 5.13, 5.15): a 0.8 rad sine and a 0.5 rad
    /// step, the model on the table.
    pub const THESIS_PROTOTYPE: Self = Self {
        sine_rad: 0.8,
        step_rad: 0.5,
        ..Self::THESIS_SIMULATION
    };

    /// Total duration of the schedule (to the start of [`PitchTestMode::End`]), s.
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        self.hold_s + self.period_s + 2.0 * self.settle_s + self.step_s
    }

    /// The schedule: the pitch loop holding `pitch_ref_rad` from `trim`, with `lateral` loops
    /// (heading and bank, or none on the table) on throughout.
    ///
    /// # Errors
    /// A non-finite or non-positive amplitude, period or duration.
    pub fn schedule(
        &self,
        trim: Controls,
        pitch_ref_rad: f64,
        lateral: bool,
    ) -> Result<Vec<FlightMode<PitchTestMode>>, FlightError> {
        for (name, v) in [
            ("hold_s", self.hold_s),
            ("settle_s", self.settle_s),
            ("step_s", self.step_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("pitch test {name} must be finite and > 0 s, got {v}").into());
            }
        }
        let loops = LoopSet {
            pitch: true,
            heading: lateral,
            bank: lateral,
            ..LoopSet::NONE
        };
        let refs = References {
            pitch_rad: pitch_ref_rad,
            ..References::default()
        };
        let mode = |id| {
            FlightMode::new(id, trim)
                .with_loops(loops)
                .with_references(refs)
        };
        let sine = Excitation::new(
            ReferenceChannel::Pitch,
            SignalShape::Sine {
                period_s: self.period_s,
                cycles: 1.0,
            },
            self.sine_rad,
            0.0,
        )?;
        let step = Excitation::new(
            ReferenceChannel::Pitch,
            SignalShape::Step,
            self.step_rad,
            0.0,
        )?;
        let time = |seconds| ExitCondition::TimeInMode { seconds };
        Ok(vec![
            mode(PitchTestMode::Hold).then(time(self.hold_s), PitchTestMode::Sine),
            mode(PitchTestMode::Sine)
                .with_excitation(sine)
                .then(time(self.period_s + self.settle_s), PitchTestMode::Settle),
            mode(PitchTestMode::Settle).then(time(self.settle_s), PitchTestMode::Step),
            mode(PitchTestMode::Step)
                .with_excitation(step)
                .then(time(self.step_s), PitchTestMode::End),
            mode(PitchTestMode::End),
        ])
    }
}

/// Where a test is flown: level cruise at 100 m from the `level` trim (the thesis's
/// simulation), or the prototype at rest on the table at 90 deg pitch (`gravity_mps2` for its
/// accelerometer); the bench and the schedule for [`crate::pty::fly_on_ptys`], the failsafe
/// positions left to the caller.
///
/// # Errors
/// A bad test ([`PitchTest::schedule`]).
pub fn setup(
    test: &PitchTest,
    level: &TrimPoint,
    table: bool,
    gravity_mps2: f64,
) -> Result<(Bench, Vec<FlightMode<PitchTestMode>>), FlightError> {
    if table {
        let rest = core::f64::consts::FRAC_PI_2;
        let bench = Bench::Table {
            motion: Motion::at_rest(rest, 0.0, gravity_mps2),
            trim: level.controls,
        };
        Ok((bench, test.schedule(level.controls, rest, false)?))
    } else {
        let mut start = level.state;
        start.position_ned = mav_frames::Vec3::new(0.0, 0.0, -100.0);
        let bench = Bench::Flight {
            start,
            trim: level.controls,
        };
        let theta = level.state.euler().pitch_rad;
        Ok((bench, test.schedule(level.controls, theta, true)?))
    }
}

/// One step of the flight computer, as the test needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchSample {
    /// Time, s.
    pub t_s: f64,
    /// The mode.
    pub mode: PitchTestMode,
    /// Engaged (the loops ran).
    pub engaged: bool,
    /// The pitch command (reference), rad.
    pub command_rad: f64,
    /// The flight computer's pitch, rad.
    pub pitch_rad: f64,
    /// The δ_HT command, rad.
    pub delta_ht_rad: f64,
}

impl PitchSample {
    /// The sample of a flight computer's output.
    #[must_use]
    pub fn of(output: &mav_fcs::Output<PitchTestMode>) -> Self {
        Self {
            t_s: output.t_s,
            mode: output.mode,
            engaged: output.status == Status::Engaged,
            command_rad: output.references.pitch_rad,
            pitch_rad: output.estimate.pitch_rad,
            delta_ht_rad: output.commands.surfaces.delta_ht_rad,
        }
    }
}

/// The response to one command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    /// The largest command change, rad.
    pub command_rad: f64,
    /// The largest pitch change, rad.
    pub pitch_rad: f64,
    /// The largest δ_HT change, rad.
    pub delta_ht_rad: f64,
    /// The δ_HT change at the command's largest positive value (its sign: negative pitches
    /// the nose up, thesis ch.5 sec.3), rad.
    pub delta_ht_at_peak_rad: f64,
}

/// The two responses of a test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchTestResult {
    /// The sine.
    pub sine: Response,
    /// The step.
    pub step: Response,
}

fn response(samples: &[PitchSample], base: PitchTestMode, test: PitchTestMode) -> Option<Response> {
    let before: Vec<&PitchSample> = samples.iter().filter(|s| s.mode == base).collect();
    let last_t = before.last()?.t_s;
    let window: Vec<&&PitchSample> = before.iter().filter(|s| s.t_s >= last_t - 1.0).collect();
    let n = window.len() as f64;
    let mean = |f: fn(&PitchSample) -> f64| window.iter().map(|s| f(s)).sum::<f64>() / n;
    let (c0, p0, d0) = (
        mean(|s| s.command_rad),
        mean(|s| s.pitch_rad),
        mean(|s| s.delta_ht_rad),
    );
    let in_test: Vec<&PitchSample> = samples.iter().filter(|s| s.mode == test).collect();
    let peak = in_test
        .iter()
        .max_by(|a, b| a.command_rad.total_cmp(&b.command_rad))?;
    let max =
        |f: &dyn Fn(&PitchSample) -> f64| in_test.iter().map(|s| f(s).abs()).fold(0.0, f64::max);
    Some(Response {
        command_rad: max(&|s| s.command_rad - c0),
        pitch_rad: max(&|s| s.pitch_rad - p0),
        delta_ht_rad: max(&|s| s.delta_ht_rad - d0),
        delta_ht_at_peak_rad: peak.delta_ht_rad - d0,
    })
}

/// The responses of a flown test (`samples` in time order).
///
/// # Errors
/// The computer never engaged, a mode of the test never reached, or the computer not
/// engaged through it (a FAILSAFE).
pub fn analyse(samples: &[PitchSample]) -> Result<PitchTestResult, FlightError> {
    // from the engagement on (the computer aligns first)
    let first = samples
        .iter()
        .position(|s| s.engaged)
        .ok_or("the flight computer never engaged")?;
    let samples = &samples[first..];
    for m in [
        PitchTestMode::Hold,
        PitchTestMode::Sine,
        PitchTestMode::Settle,
        PitchTestMode::Step,
    ] {
        let of_mode: Vec<&PitchSample> = samples.iter().filter(|s| s.mode == m).collect();
        if of_mode.is_empty() {
            return Err(format!("the pitch test never reached its {} phase", m.name()).into());
        }
        if let Some(s) = of_mode.iter().find(|s| !s.engaged) {
            return Err(format!(
                "the flight computer was not engaged in the {} phase (at {:.2} s)",
                m.name(),
                s.t_s
            )
            .into());
        }
    }
    let missing = || -> FlightError { "the pitch test has no samples".into() };
    Ok(PitchTestResult {
        sine: response(samples, PitchTestMode::Hold, PitchTestMode::Sine).ok_or_else(missing)?,
        step: response(samples, PitchTestMode::Settle, PitchTestMode::Step).ok_or_else(missing)?,
    })
}
