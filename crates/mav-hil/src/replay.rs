//! Replay: a log's inputs through a flight computer, without any port, comparing the servo
//! bytes it writes with those the log holds.

use std::io::Read;

use crate::io::ComputerIo;
use crate::log::{LogError, LogReader, Record};

/// What a replay found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReplayReport {
    /// Steps replayed.
    pub steps: u64,
    /// Servo writes compared.
    pub writes_compared: u64,
    /// The first write that differed: time, logged bytes, replayed bytes.
    pub first_mismatch: Option<(f64, Vec<u8>, Vec<u8>)>,
    /// Writes that differed.
    pub mismatches: u64,
    /// The log's summary, if it has one.
    pub summary: Option<String>,
}

impl ReplayReport {
    /// True if every servo write was reproduced bit for bit (and there was at least one).
    #[must_use]
    pub fn identical(&self) -> bool {
        self.mismatches == 0 && self.writes_compared > 0
    }
}

impl core::fmt::Display for ReplayReport {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} steps, {} servo writes compared, {} differ",
            self.steps, self.writes_compared, self.mismatches
        )?;
        if let Some((t, a, b)) = &self.first_mismatch {
            write!(
                f,
                "; first at t = {t:.3} s: logged {a:02X?}, replayed {b:02X?}"
            )?;
        }
        Ok(())
    }
}

/// Replays `log` through `io` (a computer built with the same configuration, schedule and
/// loops as the logged one). Each step record is run; each sent record is compared with the
/// bytes the step before it produced.
///
/// # Errors
/// The log's ([`LogError`]).
pub fn replay<M: Copy + PartialEq + core::fmt::Debug, R: Read>(
    log: LogReader<R>,
    io: &mut ComputerIo<M>,
) -> Result<ReplayReport, LogError> {
    let mut report = ReplayReport::default();
    let mut last = [0u8; mav_fcs::servo::MAX_SERVO_BYTES];
    let mut last_len = 0usize;
    for r in log {
        match r? {
            Record::Step(s) => {
                let step = io.step(&s, |_| {});
                last = step.sent;
                last_len = step.sent_len;
                report.steps += 1;
            }
            Record::Sent { t_s, bytes } => {
                report.writes_compared += 1;
                let replayed = &last[..last_len];
                if bytes != replayed {
                    report.mismatches += 1;
                    if report.first_mismatch.is_none() {
                        report.first_mismatch = Some((t_s, bytes, replayed.to_vec()));
                    }
                }
            }
            Record::Summary(s) => report.summary = Some(s),
            Record::Align {
                t_s,
                attitude_rad,
                gyro_bias_rps,
            } => {
                // the writer logged an alignment the computer accepted; a corrupted one
                // counts as a mismatch of the replay, not an error of the log
                if io.align(t_s, attitude_rad, gyro_bias_rps).is_err() {
                    report.mismatches += 1;
                }
            }
            Record::Config(_) | Record::Event { .. } => {}
        }
    }
    Ok(report)
}
