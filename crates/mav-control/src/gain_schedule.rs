//! Gain scheduling over airspeed: the thesis loops' PID gains as functions of the airspeed
//! (docs/gain-scheduling.md).
//!
//! ```text
//! rows (V_0, G_0), (V_1, G_1), ..., V_0 < V_1 < ... (at most MAX_ROWS)
//! G(V) = G_0                                  V <= V_0            held below the table
//!      = G_i + (V − V_i)/(V_{i+1} − V_i) (G_{i+1} − G_i)   V_i <= V <= V_{i+1}
//!      = G_last                               V >= V_last         held above the table
//!      = G(design airspeed)                   V NaN or infinite (a failed pitot)
//! ```
//! Each gain (`kp`, `ki`, `kd` of each loop) is interpolated on its own. An infinite airspeed
//! counts as non-finite, not as "above the table": a pitot that reads infinity has failed,
//! and the design-speed gains are the ones the loops were designed and flown with.
//!
//! The schedule is a lookup, no state. Apply it with [`crate::Pid::set_gains`], which is
//! bumpless (the integrator is kept in output units, so a gain change moves no command).
//!
//! [`DESIGN_ROWS`] is the schedule of the thesis MAV at 12-20 m/s: each loop keeps the gain
//! crossover of its 15 m/s design (thesis Table 4.7, sec.7.1) at every airspeed
//! (docs/gain-scheduling.md, "Design"). The table is data produced from our model's trims and
//! linearisations; `tests/gain_schedule.rs` re-derives it and fails if it drifts.
//!
//! Fixed capacity, no heap: a schedule holds at most [`MAX_ROWS`] rows.
//!
//! ```
//! use mav_control::{GainRow, GainSchedule, LoopGains, thesis};
//!
//! // two rows: the thesis gains at 15 m/s, half of them at 20 m/s
//! let half = |g: mav_control::PidGains| mav_control::PidGains { kp: g.kp / 2.0, ki: g.ki / 2.0, kd: g.kd / 2.0 };
//! let t = LoopGains::THESIS;
//! let fast = LoopGains { pitch: half(t.pitch), bank: half(t.bank), heading: half(t.heading), altitude: half(t.altitude) };
//! let rows = [
//!     GainRow { airspeed_mps: 15.0, gains: t },
//!     GainRow { airspeed_mps: 20.0, gains: fast },
//! ];
//! let s = GainSchedule::new(&rows, 15.0)?;
//! assert!((s.gains_at(17.5).pitch.kp - 0.75 * thesis::PITCH_GAINS.kp).abs() < 1e-15);
//! assert_eq!(s.gains_at(30.0), fast); // held above the table
//! assert_eq!(s.gains_at(f64::NAN), t); // a failed pitot: the design-airspeed gains
//! // the thesis MAV's schedule, applied to a loop (bumpless)
//! let mut pitch = thesis::pitch_loop();
//! pitch.set_gains(GainSchedule::thesis().gains_at(18.0).pitch)?;
//! # Ok::<(), mav_control::ControlError>(())
//! ```

use crate::error::{ControlError, Result};
use crate::pid::PidGains;
use crate::thesis;

/// The most rows a [`GainSchedule`] holds.
pub const MAX_ROWS: usize = 16;

/// The airspeed of the thesis design (ch.4: trims and linear models at 15 m/s), m/s.
pub const DESIGN_AIRSPEED_MPS: f64 = 15.0;

/// The gains of the scheduled loops at one airspeed (`delta = K (ref − y)`, K < 0; units as
/// in [`crate::thesis`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoopGains {
    /// Pitch hold on delta_HT (rad per rad).
    pub pitch: PidGains,
    /// Bank-angle hold on delta_S (rad per rad).
    pub bank: PidGains,
    /// Heading hold on delta_VT (rad per rad).
    pub heading: PidGains,
    /// Altitude hold on delta_HT (rad per m; D rad per m/s).
    pub altitude: PidGains,
}

impl LoopGains {
    /// The thesis design at 15 m/s: [`thesis::PITCH_GAINS`], [`thesis::BANK_GAINS`],
    /// [`thesis::HEADING_GAINS`], [`thesis::ALTITUDE_GAINS`].
    pub const THESIS: LoopGains = LoopGains {
        pitch: thesis::PITCH_GAINS,
        bank: thesis::BANK_GAINS,
        heading: thesis::HEADING_GAINS,
        altitude: thesis::ALTITUDE_GAINS,
    };

    /// The loops in a fixed order with their names (`"pitch"`, `"bank"`, `"heading"`,
    /// `"altitude"`).
    #[must_use]
    pub fn named(&self) -> [(&'static str, PidGains); 4] {
        [
            ("pitch", self.pitch),
            ("bank", self.bank),
            ("heading", self.heading),
            ("altitude", self.altitude),
        ]
    }

    fn lerp(a: &LoopGains, b: &LoopGains, t: f64) -> LoopGains {
        let g = |x: PidGains, y: PidGains| PidGains {
            kp: x.kp + t * (y.kp - x.kp),
            ki: x.ki + t * (y.ki - x.ki),
            kd: x.kd + t * (y.kd - x.kd),
        };
        LoopGains {
            pitch: g(a.pitch, b.pitch),
            bank: g(a.bank, b.bank),
            heading: g(a.heading, b.heading),
            altitude: g(a.altitude, b.altitude),
        }
    }
}

/// One row of a schedule: the gains designed at one airspeed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GainRow {
    /// The airspeed of the design, m/s.
    pub airspeed_mps: f64,
    /// The gains at that airspeed.
    pub gains: LoopGains,
}

/// PID gains of the thesis loops as functions of the airspeed; see the
/// [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainSchedule {
    rows: [GainRow; MAX_ROWS],
    len: usize,
    design_airspeed_mps: f64,
    design_gains: LoopGains,
}

/// The schedule of the thesis MAV: level trims of our model at 100 m (sea-level density)
/// and 12, 13, 14, 15, 16, 18, 20 m/s, each linearised; at 15 m/s the thesis gains, elsewhere
/// each loop's 15 m/s gains times the scale `k(V) = 1 / |L_V(j w_c)|` that keeps the loop's
/// 15 m/s gain crossover `w_c`, where `L_V = servo x PID(15 m/s gains) x plant at V`
/// (docs/gain-scheduling.md, "Design"). Columns: airspeed (m/s), then the scale of the
/// pitch, bank, heading and altitude loops (every term of a loop's PID alike).
///
/// | loop | plant | `w_c`, rad/s |
/// |---|---|---|
/// | pitch | theta/delta_HT | 2.008 |
/// | bank | phi/delta_S | 1.671 |
/// | heading | psi/delta_VT | 1.941 |
/// | altitude | h/delta_HT | 1.210 |
///
/// The altitude loop cannot hold altitude at 12 m/s with any gain (our model is on the
/// backside of its drag curve there; docs/gain-scheduling.md): its 12 m/s row only continues
/// the rule. Six decimals; `tests/gain_schedule.rs` re-derives them within 1e-6.
pub const DESIGN_ROWS: [GainRow; 7] = [
    row(12.0, 0.995997, 1.251696, 1.088228, 1.224846),
    row(13.0, 1.005099, 1.154599, 1.059475, 1.149591),
    row(14.0, 1.006306, 1.071838, 1.030113, 1.074485),
    row(15.0, 1.0, 1.0, 1.0, 1.0),
    row(16.0, 0.987355, 0.936813, 0.969343, 0.927550),
    row(18.0, 0.948752, 0.830550, 0.907864, 0.793559),
    row(20.0, 0.900652, 0.744775, 0.848462, 0.678028),
];

/// The names of the gains in [`ControlError::NonFiniteGainRow`], in the order of
/// [`LoopGains::named`].
const TERM_NAMES: [[&str; 3]; 4] = [
    ["pitch kp", "pitch ki", "pitch kd"],
    ["bank kp", "bank ki", "bank kd"],
    ["heading kp", "heading ki", "heading kd"],
    ["altitude kp", "altitude ki", "altitude kd"],
];

const fn scaled(g: PidGains, k: f64) -> PidGains {
    PidGains {
        kp: g.kp * k,
        ki: g.ki * k,
        kd: g.kd * k,
    }
}

/// A row of [`DESIGN_ROWS`]: the thesis gains of each loop times its scale at `airspeed_mps`.
const fn row(
    airspeed_mps: f64,
    pitch_scale: f64,
    bank_scale: f64,
    heading_scale: f64,
    altitude_scale: f64,
) -> GainRow {
    GainRow {
        airspeed_mps,
        gains: LoopGains {
            pitch: scaled(thesis::PITCH_GAINS, pitch_scale),
            bank: scaled(thesis::BANK_GAINS, bank_scale),
            heading: scaled(thesis::HEADING_GAINS, heading_scale),
            altitude: scaled(thesis::ALTITUDE_GAINS, altitude_scale),
        },
    }
}

impl GainSchedule {
    /// A schedule over `rows` (airspeeds strictly increasing), falling back to the gains at
    /// `design_airspeed_mps` (interpolated like any other airspeed) for a non-finite airspeed.
    ///
    /// # Errors
    /// [`ControlError::EmptyGainSchedule`] for no rows; [`ControlError::TooManyGainRows`] for
    /// more than [`MAX_ROWS`]; [`ControlError::NonFiniteGainRow`] for a NaN or infinite
    /// airspeed or gain (with its row); [`ControlError::AirspeedsNotIncreasing`] when a row's
    /// airspeed is not above the one before; [`ControlError::NonFinite`] for a non-finite
    /// design airspeed.
    pub fn new(rows: &[GainRow], design_airspeed_mps: f64) -> Result<Self> {
        if rows.is_empty() {
            return Err(ControlError::EmptyGainSchedule);
        }
        if rows.len() > MAX_ROWS {
            return Err(ControlError::TooManyGainRows {
                rows: rows.len(),
                max: MAX_ROWS,
            });
        }
        crate::error::finite("design airspeed", design_airspeed_mps)?;
        for (i, r) in rows.iter().enumerate() {
            let bad = |name: &'static str, value: f64| ControlError::NonFiniteGainRow {
                row: i,
                name,
                value,
            };
            if !r.airspeed_mps.is_finite() {
                return Err(bad("airspeed", r.airspeed_mps));
            }
            for (names, (_, g)) in TERM_NAMES.iter().zip(r.gains.named()) {
                for (name, v) in names.iter().zip([g.kp, g.ki, g.kd]) {
                    if !v.is_finite() {
                        return Err(bad(name, v));
                    }
                }
            }
            if i > 0 && r.airspeed_mps <= rows[i - 1].airspeed_mps {
                return Err(ControlError::AirspeedsNotIncreasing {
                    row: i,
                    previous_mps: rows[i - 1].airspeed_mps,
                    airspeed_mps: r.airspeed_mps,
                });
            }
        }
        let mut table = [GainRow::default(); MAX_ROWS];
        table[..rows.len()].copy_from_slice(rows);
        let mut s = Self {
            rows: table,
            len: rows.len(),
            design_airspeed_mps,
            design_gains: rows[0].gains,
        };
        s.design_gains = s.interpolate(design_airspeed_mps);
        Ok(s)
    }

    /// The schedule of [`DESIGN_ROWS`], falling back to the 15 m/s gains (the thesis's) for a
    /// non-finite airspeed.
    #[must_use]
    pub fn thesis() -> Self {
        let mut table = [GainRow::default(); MAX_ROWS];
        table[..DESIGN_ROWS.len()].copy_from_slice(&DESIGN_ROWS);
        Self {
            rows: table,
            len: DESIGN_ROWS.len(),
            design_airspeed_mps: DESIGN_AIRSPEED_MPS,
            design_gains: LoopGains::THESIS,
        }
    }

    /// The rows, ascending airspeed.
    #[must_use]
    pub fn rows(&self) -> &[GainRow] {
        &self.rows[..self.len]
    }

    /// The airspeed whose gains a non-finite airspeed gets, m/s.
    #[must_use]
    pub fn design_airspeed_mps(&self) -> f64 {
        self.design_airspeed_mps
    }

    /// The gains at `airspeed_mps`: interpolated linearly between rows, held at the first
    /// (last) row below (above) the table, the design-airspeed gains for NaN or an infinity.
    #[must_use]
    pub fn gains_at(&self, airspeed_mps: f64) -> LoopGains {
        if airspeed_mps.is_finite() {
            self.interpolate(airspeed_mps)
        } else {
            self.design_gains
        }
    }

    fn interpolate(&self, v: f64) -> LoopGains {
        let rows = self.rows();
        let (first, last) = (rows[0], rows[rows.len() - 1]);
        if v <= first.airspeed_mps {
            return first.gains;
        }
        if v >= last.airspeed_mps {
            return last.gains;
        }
        // rows.len() >= 2 here; the segment with rows[i] <= v < rows[i + 1]
        let i = rows
            .windows(2)
            .position(|w| v < w[1].airspeed_mps)
            .unwrap_or(rows.len() - 2);
        let (a, b) = (rows[i], rows[i + 1]);
        if v == a.airspeed_mps {
            return a.gains; // exact on a row, bit for bit
        }
        let t = (v - a.airspeed_mps) / (b.airspeed_mps - a.airspeed_mps);
        LoopGains::lerp(&a.gains, &b.gains, t)
    }
}
