//! Total-energy control (TECS, Lambregts 1983) with envelope protection, beyond the thesis.
//!
//! The thesis holds altitude with the horizontal tail and (in our beyond-thesis laws)
//! airspeed with thrust, as two independent loops. Both act on one energy budget: a pitch-up
//! to regain height bleeds speed the thrust loop has not yet replaced, and in a downdraft
//! during the climb this is how the vehicle stalls. TECS couples them: thrust controls the
//! *total* specific energy rate, pitch its *distribution* between height and speed.
//!
//! ```text
//! demands (h_ref, V_ref and the climb-rate feed-forward hdot_ff from the references):
//!   hdot_dem = clamp(hdot_ff + k_h (h_ref − h), −sink_max, climb_max)
//!   vdot_dem = clamp(k_v (V_ref − V), −a_max, a_max)
//! specific energy rates, divided by W V (dimensionless):
//!   gamma = hdot / V,  nu = vdot / g     (vdot: the airspeed's derivative, filtered, tau_v)
//!   total    E_T = gamma + nu
//!   balance  E_B = w_h gamma − w_v nu,   w_h = 2 − w_s, w_v = w_s (speed weight w_s in [0, 2])
//! thrust:  T = T_trim + W (k_TP e_T + I_T),           dI_T/dt = k_TI e_T,  e_T = E_T,dem − E_T
//! pitch:   theta_dem = min(w_h, 1) gamma_dem + k_PP e_B + I_B,   dI_B/dt = k_PI e_B
//!          (I_B carries the trim pitch: set on engagement so that theta_dem = theta)
//! protection (Envelope):
//!   underspeed  s = clamp((V_min + margin − V) / margin, 0, 1):  w_s -> w_s + s (2 − w_s),
//!               hdot_dem -> (1 − s) hdot_dem (the height demand is overridden), the thrust's
//!               lower limit -> T_min + s (T_max − T_min)
//!   alpha       theta_dem within [theta + alpha_min − alpha, theta + alpha_max − alpha]
//!   pitch       theta_dem within the pitch limits
//! anti-windup: an integrator holds while its output is clipped in the direction it pushes.
//! ```
//! The thrust trim `T_trim` is the mode's (the trims already hold the climb's thrust), so
//! thrust has no energy-rate feed-forward of its own; pitch has the climb's `gamma_dem`,
//! because the autopilot carries no trim pitch.
//!
//! ## Gains ([`EnergyGains::DESIGN`])
//! Derived in `docs/flights.md` ("Control beyond the thesis") from the 15 m/s linear model:
//! * thrust: `dE_T/dT = 1/W` exactly (the energy equation, thrust along the path), so
//!   `k_TP = 1` halves an energy-rate error at once and `k_TI` sets the energy loop's time
//!   constant `(1 + k_TP)/k_TI`;
//! * pitch: at constant angle of attack `dE_B/dtheta = 2` in steady state (height gained is
//!   speed lost), reached through the flight-path lag `T_theta2 = 1/|Z_w|`;
//! * height and speed: `k_h`, `k_v` about 5 times slower than the pitch loop, so the energy
//!   loops see a pitch that follows its demand.
//!
//! Every input must be finite except the angle of attack: a non-finite height, climb rate,
//! airspeed, pitch or reference makes [`Tecs::update`] return `None` (the autopilot holds
//! thrust and tail); a non-finite angle of attack only switches the alpha limiter off for
//! that sample.

use crate::block::{Limits, SampleTime};
use crate::error::{ControlError, Result, finite};

/// Standard gravity, m/s².
const G_MPS2: f64 = 9.806_65;

/// TECS gains (units in the names; see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyGains {
    /// Height error to climb-rate demand, 1/s.
    pub height_per_s: f64,
    /// Airspeed error to acceleration demand, 1/s.
    pub speed_per_s: f64,
    /// Thrust, per weight and per unit of total-energy-rate error (dimensionless).
    pub thrust_p: f64,
    /// Thrust integral, per weight per unit error per second, 1/s.
    pub thrust_i_per_s: f64,
    /// Pitch per unit of energy-balance-rate error, rad.
    pub pitch_p_rad: f64,
    /// Pitch integral, rad per unit error per second.
    pub pitch_i_rad_per_s: f64,
}

impl EnergyGains {
    /// The design of `docs/flights.md` ("Control beyond the thesis") for the thesis MAV at
    /// 12-20 m/s: `k_h = 0.6 1/s` (height time constant 1.7 s), `k_v = 0.25 1/s` (4 s),
    /// `k_TP = 1`, `k_TI = 1 1/s` (energy time constant `(1 + k_TP)/k_TI` = 2 s),
    /// `k_PP = 1.5 rad`, `k_PI = 0.6 rad/s`.
    pub const DESIGN: Self = Self {
        height_per_s: 0.6,
        speed_per_s: 0.25,
        thrust_p: 1.0,
        thrust_i_per_s: 1.0,
        pitch_p_rad: 1.5,
        pitch_i_rad_per_s: 0.6,
    };

    fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("TECS height gain", self.height_per_s),
            ("TECS speed gain", self.speed_per_s),
            ("TECS thrust P gain", self.thrust_p),
            ("TECS thrust I gain", self.thrust_i_per_s),
            ("TECS pitch P gain", self.pitch_p_rad),
            ("TECS pitch I gain", self.pitch_i_rad_per_s),
        ] {
            finite(name, v)?;
            if v < 0.0 {
                return Err(ControlError::OutOfRange {
                    name,
                    value: v,
                    lo: -0.0,
                    hi: f64::INFINITY,
                });
            }
        }
        if self.height_per_s <= 0.0 {
            return Err(ControlError::NotPositive {
                name: "TECS height gain",
                value: self.height_per_s,
            });
        }
        if self.speed_per_s <= 0.0 {
            return Err(ControlError::NotPositive {
                name: "TECS speed gain",
                value: self.speed_per_s,
            });
        }
        Ok(())
    }
}

/// The flight envelope the autopilot protects: vehicle data (the angle-of-attack range of
/// the aerodynamic model less a stall margin, the minimum airspeed) and a bank limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Largest angle of attack the pitch demand may produce, rad.
    pub alpha_max_rad: f64,
    /// Smallest angle of attack the pitch demand may produce, rad.
    pub alpha_min_rad: f64,
    /// Airspeed below which the height demand yields to speed, m/s.
    pub min_airspeed_mps: f64,
    /// Width of the blend into the underspeed protection above `min_airspeed_mps`, m/s.
    pub airspeed_margin_mps: f64,
    /// Largest |bank| the bank loop is asked for, rad (the reference is clipped).
    pub bank_max_rad: f64,
}

impl Envelope {
    /// The thesis MAV: the CFD range of thesis App. A (alpha 0-20 deg, 0-0.349 rad) less a
    /// margin of 0.05 rad at the top (alpha_max = 0.299 rad, 17.1 deg) and 0.03 rad at the
    /// bottom (the model has no data below 0 deg); minimum airspeed 12 m/s, the slowest
    /// speed of our level trims with the alpha of the top margin unused (the 12 m/s level
    /// trim needs alpha 0.27 rad), blended over 1.5 m/s; bank within 0.5 rad (28.6 deg, the
    /// turn trim's 0.30 rad with room for the bank loop's transients). Assumptions, not
    /// thesis data.
    pub const THESIS_MAV: Self = Self {
        alpha_max_rad: 0.349_066 - 0.05,
        alpha_min_rad: 0.03,
        min_airspeed_mps: 12.0,
        airspeed_margin_mps: 1.5,
        bank_max_rad: 0.5,
    };

    /// The envelope of a vehicle whose aerodynamic data cover `alpha_range_rad` (the
    /// model's envelope, vehicle data): the alpha limits [`THESIS_MAV`](Self::THESIS_MAV)'s
    /// margins inside it (0.05 rad at the top, 0.03 at the bottom), its minimum airspeed,
    /// blend and bank limit.
    ///
    /// # Errors
    /// As [`validate`](Self::validate) (a range narrower than the margins gives inverted
    /// limits).
    pub fn from_alpha_range(alpha_range_rad: [f64; 2]) -> Result<Self> {
        let e = Self {
            alpha_max_rad: alpha_range_rad[1] - 0.05,
            alpha_min_rad: alpha_range_rad[0] + 0.03,
            ..Self::THESIS_MAV
        };
        e.validate()?;
        Ok(e)
    }

    /// # Errors
    /// Non-finite values, `alpha_min_rad > alpha_max_rad`, a negative minimum airspeed, a
    /// margin or bank limit not > 0.
    pub fn validate(&self) -> Result<()> {
        finite("alpha limit", self.alpha_max_rad)?;
        finite("alpha limit", self.alpha_min_rad)?;
        if self.alpha_min_rad > self.alpha_max_rad {
            return Err(ControlError::InvertedLimits {
                name: "alpha limits",
                lo: self.alpha_min_rad,
                hi: self.alpha_max_rad,
            });
        }
        if !(self.min_airspeed_mps.is_finite() && self.min_airspeed_mps >= 0.0) {
            return Err(ControlError::OutOfRange {
                name: "minimum airspeed",
                value: self.min_airspeed_mps,
                lo: -0.0,
                hi: f64::INFINITY,
            });
        }
        for (name, v) in [
            ("airspeed margin", self.airspeed_margin_mps),
            ("bank limit", self.bank_max_rad),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControlError::NotPositive { name, value: v });
            }
        }
        Ok(())
    }
}

/// Limits of the TECS demands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyLimits {
    /// Largest climb-rate demand, m/s.
    pub climb_rate_max_mps: f64,
    /// Largest sink-rate demand, m/s (positive).
    pub sink_rate_max_mps: f64,
    /// Largest |acceleration demand|, m/s².
    pub acceleration_max_mps2: f64,
    /// Pitch demand limits, rad.
    pub pitch_rad: Limits,
}

impl Default for EnergyLimits {
    /// Climb and sink 3 m/s (about the thrust margin of the thesis MAV: 5 N available, 2.2 N
    /// needed level, 0.37 N per m/s of climb by thesis Table 3.1), 1.5 m/s², pitch within
    /// −0.35 to 0.6 rad.
    fn default() -> Self {
        Self {
            climb_rate_max_mps: 3.0,
            sink_rate_max_mps: 3.0,
            acceleration_max_mps2: 1.5,
            pitch_rad: Limits::from_valid(-0.35, 0.6),
        }
    }
}

/// Everything a [`Tecs`] is configured with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyConfig {
    /// Gains.
    pub gains: EnergyGains,
    /// Demand limits.
    pub limits: EnergyLimits,
    /// Vehicle weight `W = m g`, N (the thrust scale).
    pub weight_n: f64,
    /// Speed weight `w_s` in [0, 2]: 0 height first, 1 balanced, 2 speed first.
    pub speed_weight: f64,
    /// Time constant of the airspeed-derivative filter, s.
    pub airspeed_rate_tau_s: f64,
}

impl EnergyConfig {
    /// [`EnergyGains::DESIGN`], default limits, balanced weighting, a 0.5 s airspeed-rate
    /// filter, for a vehicle of `weight_n`.
    #[must_use]
    pub fn for_weight(weight_n: f64) -> Self {
        Self {
            gains: EnergyGains::DESIGN,
            limits: EnergyLimits::default(),
            weight_n,
            speed_weight: 1.0,
            airspeed_rate_tau_s: 0.5,
        }
    }

    /// # Errors
    /// Bad gains or limits, a weight not > 0, a speed weight outside [0, 2], a negative
    /// filter time constant.
    pub fn validate(&self) -> Result<()> {
        self.gains.validate()?;
        let l = &self.limits;
        for (name, v) in [
            ("TECS climb-rate limit", l.climb_rate_max_mps),
            ("TECS sink-rate limit", l.sink_rate_max_mps),
            ("TECS acceleration limit", l.acceleration_max_mps2),
            ("vehicle weight", self.weight_n),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControlError::NotPositive { name, value: v });
            }
        }
        if !(0.0..=2.0).contains(&self.speed_weight) {
            return Err(ControlError::OutOfRange {
                name: "TECS speed weight",
                value: self.speed_weight,
                lo: 0.0,
                hi: 2.0,
            });
        }
        crate::error::time_constant_like("airspeed-rate filter", self.airspeed_rate_tau_s)
    }
}

/// What the energy control reads at one update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyInputs {
    /// Altitude reference, m.
    pub altitude_ref_m: f64,
    /// Climb-rate feed-forward (the altitude ramp's rate), m/s.
    pub climb_rate_ff_mps: f64,
    /// Airspeed reference, m/s.
    pub airspeed_ref_mps: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Climb rate, m/s (positive up).
    pub climb_rate_mps: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Pitch angle, rad.
    pub pitch_rad: f64,
    /// Angle of attack, rad (non-finite: no alpha limiting this sample).
    pub alpha_rad: f64,
    /// Bank angle, rad (for the report only).
    pub bank_rad: f64,
}

/// Which protections acted in an update (the flight record counts them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Protections {
    /// The pitch demand was lowered to keep alpha under its limit.
    pub alpha_high: bool,
    /// The pitch demand was raised to keep alpha above its lower limit.
    pub alpha_low: bool,
    /// The airspeed was in the underspeed blend (the height demand yielded).
    pub underspeed: bool,
    /// The bank reference was clipped to the bank limit.
    pub bank_limited: bool,
    /// The thrust command was at a limit.
    pub thrust_saturated: bool,
    /// The pitch demand was at a pitch limit.
    pub pitch_limited: bool,
}

impl Protections {
    /// Whether any envelope protection (alpha, underspeed, bank) acted.
    #[must_use]
    pub fn any_envelope(&self) -> bool {
        self.alpha_high || self.alpha_low || self.underspeed || self.bank_limited
    }
}

/// One TECS output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyOutput {
    /// Thrust command, N (within the thrust limits).
    pub thrust_n: f64,
    /// Pitch demand for the pitch loop, rad.
    pub pitch_rad: f64,
    /// What limited the demands.
    pub protections: Protections,
}

/// The total-energy controller; see the [module docs](self). No heap, `Copy`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tecs {
    config: EnergyConfig,
    thrust_integrator: f64,
    pitch_integrator: f64,
    airspeed_prev_mps: f64,
    airspeed_rate_mps2: f64,
    /// Set by [`Tecs::engage`]: the next finite update starts bumplessly.
    engaging: bool,
    /// The thrust to start from when engaging, N.
    engage_thrust_n: f64,
    primed: bool,
}

impl Tecs {
    /// A controller with `config`.
    ///
    /// # Errors
    /// As [`EnergyConfig::validate`].
    pub fn new(config: EnergyConfig) -> Result<Self> {
        config.validate()?;
        Ok(Self::new_unchecked(config))
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &EnergyConfig {
        &self.config
    }

    /// The filtered airspeed derivative, m/s².
    #[must_use]
    pub fn airspeed_rate_mps2(&self) -> f64 {
        self.airspeed_rate_mps2
    }

    /// The integrators: thrust (per weight) and pitch (rad).
    #[must_use]
    pub fn integrators(&self) -> (f64, f64) {
        (self.thrust_integrator, self.pitch_integrator)
    }

    /// Start bumplessly at the next finite update: the pitch demand starts at the measured
    /// pitch and the thrust at `current_thrust_n` (non-finite: at the trim thrust).
    pub fn engage(&mut self, current_thrust_n: f64) {
        self.engaging = true;
        self.engage_thrust_n = current_thrust_n;
        self.primed = false;
    }

    /// One update at sample time `dt`: the thrust command (within `thrust_limits`) and the
    /// pitch demand, protecting `envelope` (validated: [`Envelope::validate`]), or `None`
    /// (hold) for a non-finite input other than alpha.
    pub fn update(
        &mut self,
        dt: SampleTime,
        x: &EnergyInputs,
        trim_thrust_n: f64,
        thrust_limits: Limits,
        envelope: Option<&Envelope>,
    ) -> Option<EnergyOutput> {
        let required = [
            x.altitude_ref_m,
            x.climb_rate_ff_mps,
            x.airspeed_ref_mps,
            x.altitude_m,
            x.climb_rate_mps,
            x.airspeed_mps,
            x.pitch_rad,
            trim_thrust_n,
        ];
        if required.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let dt = dt.seconds();
        let c = &self.config;
        let g = &c.gains;
        let v = x.airspeed_mps.max(1.0);
        // airspeed derivative, first-order filtered
        if self.primed {
            let raw = (x.airspeed_mps - self.airspeed_prev_mps) / dt;
            let a = dt / (c.airspeed_rate_tau_s + dt);
            self.airspeed_rate_mps2 += a * (raw - self.airspeed_rate_mps2);
        } else {
            self.airspeed_rate_mps2 = 0.0;
            self.primed = true;
        }
        self.airspeed_prev_mps = x.airspeed_mps;
        let mut p = Protections::default();
        // underspeed blend
        let s = match envelope {
            Some(e) => ((e.min_airspeed_mps + e.airspeed_margin_mps - x.airspeed_mps)
                / e.airspeed_margin_mps)
                .clamp(0.0, 1.0),
            None => 0.0,
        };
        p.underspeed = s > 0.0;
        let w_s = c.speed_weight + s * (2.0 - c.speed_weight);
        let (w_h, w_v) = (2.0 - w_s, w_s);
        // demands
        let l = &c.limits;
        let hdot_dem = (x.climb_rate_ff_mps + g.height_per_s * (x.altitude_ref_m - x.altitude_m))
            .clamp(-l.sink_rate_max_mps, l.climb_rate_max_mps)
            * (1.0 - s);
        let vdot_dem = (g.speed_per_s * (x.airspeed_ref_mps - x.airspeed_mps))
            .clamp(-l.acceleration_max_mps2, l.acceleration_max_mps2);
        let (gamma_dem, nu_dem) = (hdot_dem / v, vdot_dem / G_MPS2);
        let (gamma, nu) = (x.climb_rate_mps / v, self.airspeed_rate_mps2 / G_MPS2);
        let e_t = (gamma_dem + nu_dem) - (gamma + nu);
        let e_b = (w_h * gamma_dem - w_v * nu_dem) - (w_h * gamma - w_v * nu);
        let pitch_ff = w_h.min(1.0) * gamma_dem;
        let w = c.weight_n;
        // the thrust range, its floor raised in underspeed
        let thrust = Limits::from_valid(
            thrust_limits.lo() + s * (thrust_limits.hi() - thrust_limits.lo()),
            thrust_limits.hi(),
        );
        if self.engaging {
            let t0 = if self.engage_thrust_n.is_finite() {
                self.engage_thrust_n
            } else {
                trim_thrust_n
            };
            self.thrust_integrator = (t0 - trim_thrust_n) / w - g.thrust_p * e_t;
            self.pitch_integrator = x.pitch_rad - pitch_ff - g.pitch_p_rad * e_b;
            self.engaging = false;
        }
        // thrust
        let t_raw = trim_thrust_n + w * (g.thrust_p * e_t + self.thrust_integrator);
        let thrust_n = thrust.clamp(t_raw);
        p.thrust_saturated = thrust_n != t_raw;
        let inc_t = g.thrust_i_per_s * e_t * dt;
        if !((t_raw >= thrust.hi() && inc_t > 0.0) || (t_raw <= thrust.lo() && inc_t < 0.0)) {
            self.thrust_integrator += inc_t;
        }
        // pitch, within the pitch limits and the alpha protection
        let th_raw = pitch_ff + g.pitch_p_rad * e_b + self.pitch_integrator;
        let (mut lo, mut hi) = (l.pitch_rad.lo(), l.pitch_rad.hi());
        let (mut alpha_binds_hi, mut alpha_binds_lo) = (false, false);
        if let Some(e) = envelope {
            if x.alpha_rad.is_finite() {
                let alpha_hi = x.pitch_rad + e.alpha_max_rad - x.alpha_rad;
                let alpha_lo = x.pitch_rad + e.alpha_min_rad - x.alpha_rad;
                if alpha_hi < hi {
                    hi = alpha_hi.max(lo);
                    alpha_binds_hi = true;
                }
                if alpha_lo > lo {
                    lo = alpha_lo.min(hi);
                    alpha_binds_lo = true;
                }
            }
        }
        let pitch_rad = th_raw.clamp(lo, hi);
        if th_raw > hi {
            p.alpha_high = alpha_binds_hi;
            p.pitch_limited = !alpha_binds_hi;
        } else if th_raw < lo {
            p.alpha_low = alpha_binds_lo;
            p.pitch_limited = !alpha_binds_lo;
        }
        let inc_b = g.pitch_i_rad_per_s * e_b * dt;
        if !((th_raw >= hi && inc_b > 0.0) || (th_raw <= lo && inc_b < 0.0)) {
            self.pitch_integrator += inc_b;
        }
        // keep the integrator from running far beyond what the clipped demand can use
        let span = l.pitch_rad.hi() - l.pitch_rad.lo();
        self.pitch_integrator = self.pitch_integrator.clamp(-span, span);
        Some(EnergyOutput {
            thrust_n,
            pitch_rad,
            protections: p,
        })
    }

    /// Back to the state of [`Tecs::new`] (the next update engages at the trim thrust).
    pub fn reset(&mut self) {
        *self = Self::new_unchecked(self.config);
    }

    fn new_unchecked(config: EnergyConfig) -> Self {
        Self {
            config,
            thrust_integrator: 0.0,
            pitch_integrator: 0.0,
            airspeed_prev_mps: 0.0,
            airspeed_rate_mps2: 0.0,
            engaging: true,
            engage_thrust_n: f64::NAN,
            primed: false,
        }
    }
}
