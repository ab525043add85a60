//! Atmosphere and wind: constant density (the thesis), the ISA troposphere, constant wind, the
//! 1-cos discrete gust, and Dryden turbulence (MIL-F-8785C), seeded and reproducible.
//!
//! ```text
//! ISA troposphere (0..11 km): T = 288.15 - 0.0065 h,  p = 101325 (T/288.15)^(g/(L R)),  rho = p/(R T)
//! 1-cos gust:   w(t) = A/2 [1 - cos(2 pi (t - t0)/d)],  t0 <= t <= t0 + d
//! Dryden (MIL-F-8785C, one-sided PSDs over omega, unit white-noise input):
//!   H_u = s_u sqrt(2 L_u/(pi V)) / (1 + L_u s/V)
//!   H_v = s_v sqrt(L_v/(pi V)) (1 + sqrt(3) L_v s/V) / (1 + L_v s/V)^2      (H_w likewise)
//!   H_p = s_w sqrt(0.8/V) (pi/(4 b))^(1/6) / (L_w^(1/3) (1 + 4 b s/(pi V)))
//!   H_q = (s/V) / (1 + 4 b s/(pi V)) H_w,    H_r = -(s/V) / (1 + 3 b s/(pi V)) H_v
//! low altitude (h in ft):  L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2,
//!                          s_w = 0.1 W20, s_u = s_v = s_w/(0.177 + 0.000823 h)^0.4
//! ```
//! Turbulence is generated on a time grid as the simulation advances (frozen along the flight
//! path: Taylor's hypothesis at the nominal airspeed; O(1) memory in the flight's length),
//! then interpolated: the wind is a pure function of time, identical at every integrator
//! stage and from run to run for a seed. The white noise is the workspace's generator
//! (rand's `SmallRng`) through rand_distr's ziggurat `StandardNormal`.
//! The filters run on an internal step of at most the shortest time constant / 5
//! ([`DRYDEN_STEPS_PER_TAU`]) and are point-sampled at the requested step, so the RMS of
//! every component (including the rate gusts, whose time constants 4b/(pi V), 3b/(pi V) are
//! tens of ms for a small span) does not depend on the sample step.

use crate::DynamicsError;
use crate::frames::{Body, Ned, Vec3};
use crate::simulation::within_cap;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

/// Air density as a function of altitude.
pub trait Atmosphere {
    /// Density, kg/m^3, at `altitude_m` above mean sea level.
    fn density_kgpm3(&self, altitude_m: f64) -> f64;
}

impl<A: Atmosphere + ?Sized> Atmosphere for &A {
    fn density_kgpm3(&self, altitude_m: f64) -> f64 {
        (**self).density_kgpm3(altitude_m)
    }
}

/// Constant density (the thesis: 1.225 kg/m^3; the variation is below 2 %, ch.3 sec.2.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantDensity {
    density_kgpm3: f64,
}

impl ConstantDensity {
    /// Sea-level standard density, 1.225 kg/m^3 (thesis ch.3 sec.2.1).
    pub const SEA_LEVEL: ConstantDensity = ConstantDensity {
        density_kgpm3: 1.225,
    };

    /// A constant density.
    ///
    /// # Errors
    /// A density that is not positive and finite.
    pub fn new(density_kgpm3: f64) -> Result<Self, DynamicsError> {
        if density_kgpm3.is_finite() && density_kgpm3 > 0.0 {
            Ok(ConstantDensity { density_kgpm3 })
        } else {
            Err(DynamicsError::BadParameter {
                name: "density_kgpm3",
                value: density_kgpm3,
            })
        }
    }
}

impl Atmosphere for ConstantDensity {
    fn density_kgpm3(&self, _altitude_m: f64) -> f64 {
        self.density_kgpm3
    }
}

/// The International Standard Atmosphere troposphere (0 to 11 km; altitudes outside are
/// clamped to that layer).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Isa;

impl Isa {
    /// Temperature, K, at an altitude (clamped to 0..11 km).
    pub fn temperature_k(altitude_m: f64) -> f64 {
        288.15 - 0.0065 * altitude_m.clamp(0.0, 11_000.0)
    }
    /// Pressure, Pa.
    pub fn pressure_pa(altitude_m: f64) -> f64 {
        const G0: f64 = 9.80665;
        const R: f64 = 287.052_87;
        101_325.0 * (Self::temperature_k(altitude_m) / 288.15).powf(G0 / (0.0065 * R))
    }
}

impl Atmosphere for Isa {
    fn density_kgpm3(&self, altitude_m: f64) -> f64 {
        Self::pressure_pa(altitude_m) / (287.052_87 * Self::temperature_k(altitude_m))
    }
}

/// The wind at one time and place.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindSample {
    /// Mean wind (air velocity over ground), NED, m/s.
    pub mean_ned: Vec3<Ned>,
    /// Turbulence velocity in body axes (approximately: along the flight path), m/s.
    pub gust_body: Vec3<Body>,
    /// Turbulence angular rates (p_g, q_g, r_g), rad/s.
    pub gust_rates_body: Vec3<Body>,
}

impl core::ops::Add for WindSample {
    type Output = WindSample;
    fn add(self, o: WindSample) -> WindSample {
        WindSample {
            mean_ned: self.mean_ned + o.mean_ned,
            gust_body: self.gust_body + o.gust_body,
            gust_rates_body: self.gust_rates_body + o.gust_rates_body,
        }
    }
}

/// A wind field: the air's motion as a function of time and position.
pub trait WindField {
    /// The wind at time `t_s` and NED position `position`.
    fn sample(&self, t_s: f64, position: &Vec3<Ned>) -> WindSample;
}

impl<W: WindField + ?Sized> WindField for &W {
    fn sample(&self, t_s: f64, position: &Vec3<Ned>) -> WindSample {
        (**self).sample(t_s, position)
    }
}

/// Still air.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Calm;

impl WindField for Calm {
    fn sample(&self, _t_s: f64, _position: &Vec3<Ned>) -> WindSample {
        WindSample::default()
    }
}

/// A constant wind, NED (the thesis's 2, 3.5, 2.75 m/s along X, Y, Z, Fig 4.16).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ConstantWind {
    /// Air velocity over ground, NED, m/s (a positive down component is a downdraft).
    pub velocity_ned: Vec3<Ned>,
}

impl WindField for ConstantWind {
    fn sample(&self, _t_s: f64, _position: &Vec3<Ned>) -> WindSample {
        WindSample {
            mean_ned: self.velocity_ned,
            ..Default::default()
        }
    }
}

/// A 1-cos discrete gust in time, NED.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteGust {
    start_s: f64,
    duration_s: f64,
    amplitude_ned: Vec3<Ned>,
}

impl DiscreteGust {
    /// A gust that starts at `start_s`, lasts `duration_s` and peaks at `amplitude_ned`.
    ///
    /// # Errors
    /// A non-finite start or amplitude, or a duration that is not positive and finite.
    pub fn new(
        start_s: f64,
        duration_s: f64,
        amplitude_ned: Vec3<Ned>,
    ) -> Result<Self, DynamicsError> {
        if !(duration_s.is_finite() && duration_s > 0.0) {
            return Err(DynamicsError::BadParameter {
                name: "gust duration_s",
                value: duration_s,
            });
        }
        if !start_s.is_finite() {
            return Err(DynamicsError::BadParameter {
                name: "gust start_s",
                value: start_s,
            });
        }
        if !amplitude_ned.vector().iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::BadParameter {
                name: "gust amplitude",
                value: amplitude_ned.norm(),
            });
        }
        Ok(DiscreteGust {
            start_s,
            duration_s,
            amplitude_ned,
        })
    }
}

impl WindField for DiscreteGust {
    fn sample(&self, t_s: f64, _position: &Vec3<Ned>) -> WindSample {
        let x = (t_s - self.start_s) / self.duration_s;
        let k = if (0.0..=1.0).contains(&x) {
            0.5 * (1.0 - (2.0 * core::f64::consts::PI * x).cos())
        } else {
            0.0
        };
        WindSample {
            mean_ned: self.amplitude_ned * k,
            ..Default::default()
        }
    }
}

/// A sharp-edged change of the wind (a gust front): no wind before `start_s`, the constant
/// `velocity_ned` from then on. The step tests of the control laws (a 3 m/s downdraft in the
/// climb, a 4 m/s updraft in the cruise) fly it, alone or on top of another field ([`Sum`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindStep {
    start_s: f64,
    velocity_ned: Vec3<Ned>,
}

impl WindStep {
    /// A step to `velocity_ned` (NED air velocity over ground, m/s; positive down is a
    /// downdraft) at `start_s`.
    ///
    /// # Errors
    /// A non-finite start time or velocity.
    pub fn new(start_s: f64, velocity_ned: Vec3<Ned>) -> Result<Self, DynamicsError> {
        if !start_s.is_finite() {
            return Err(DynamicsError::BadParameter {
                name: "wind step start_s",
                value: start_s,
            });
        }
        if !velocity_ned.vector().iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::BadParameter {
                name: "wind step velocity",
                value: velocity_ned.norm(),
            });
        }
        Ok(Self {
            start_s,
            velocity_ned,
        })
    }
}

impl WindField for WindStep {
    fn sample(&self, t_s: f64, _position: &Vec3<Ned>) -> WindSample {
        WindSample {
            mean_ned: if t_s >= self.start_s {
                self.velocity_ned
            } else {
                Vec3::zeros()
            },
            ..Default::default()
        }
    }
}

/// Dryden turbulence intensities and scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenParameters {
    /// RMS of u_g, v_g, w_g, m/s.
    pub sigma_mps: [f64; 3],
    /// Scale lengths L_u, L_v, L_w, m.
    pub length_m: [f64; 3],
    /// Nominal airspeed V, m/s (frozen turbulence).
    pub airspeed_mps: f64,
    /// Wing span b, m (for the rotary terms).
    pub span_m: f64,
}

impl DrydenParameters {
    /// MIL-F-8785C low-altitude model (below 1000 ft) at `altitude_m`, with the wind speed at
    /// 20 ft `w20_mps` (light turbulence: 15 kt = 7.72 m/s).
    pub fn low_altitude(altitude_m: f64, w20_mps: f64, airspeed_mps: f64, span_m: f64) -> Self {
        let h_ft = (altitude_m / 0.3048).clamp(10.0, 1000.0);
        let k = 0.177 + 0.000823 * h_ft;
        let l_uv = h_ft / k.powf(1.2) * 0.3048;
        let sigma_w = 0.1 * w20_mps;
        let sigma_uv = sigma_w / k.powf(0.4);
        DrydenParameters {
            sigma_mps: [sigma_uv, sigma_uv, sigma_w],
            length_m: [l_uv, l_uv, h_ft * 0.3048],
            airspeed_mps,
            span_m,
        }
    }
}

/// Internal filter steps per shortest Dryden time constant (see [`Dryden::new`]): 5, where
/// the filters' discretisation moves the rate gusts' RMS by at most 0.2 % (computed from the
/// discrete filters' impulse responses, `docs/monte-carlo.md`), a fifth of the 1 % the
/// MIL-F-8785C RMS tests (`analytic_dryden_rate_gusts_rms`) allow for it. Coarser steps pass
/// too (2: 0.6 %) but leave little of that allowance; the earlier 50 cost ten times the work.
pub const DRYDEN_STEPS_PER_TAU: f64 = 5.0;

/// Most filter steps a [`Dryden`] may take over its whole horizon, warm-up included: 1e11
/// (a few minutes of computing, spread over the flight as it advances; a simulation itself
/// takes at most 1e9 physics steps). More, from a horizon too long for the internal step or
/// an internal step too short (a tiny span or scale length: the step is the shortest time
/// constant over [`DRYDEN_STEPS_PER_TAU`]), is refused with
/// [`DynamicsError::DrydenTooCostly`] before the filters run.
pub const MAX_DRYDEN_FILTER_STEPS: u64 = 100_000_000_000;

/// Dryden turbulence, generated as the simulation advances (streaming: constant memory in
/// the flight's length) and interpolated between samples.
///
/// The series is a pure function of the seed and the time: the filters' noise is drawn in
/// order from one [`SmallRng`], and [`sample`](WindField::sample) steps the filters forward
/// to the requested time, keeping only the two samples around it. That cursor is the one
/// interior mutability of the models (the trait's `sample(&self)` is called at every
/// integrator stage): it caches where the stream is, and a request earlier than the cursor
/// restarts the stream from its start (the warmed-up state kept at construction), so any
/// order of requests gets the same values. Asking far ahead costs the filter steps in
/// between (at most [`MAX_DRYDEN_FILTER_STEPS`] over the horizon).
#[derive(Debug, Clone)]
pub struct Dryden {
    dt_s: f64,
    /// Index of the last sample (the horizon): held after it.
    last: u64,
    /// Internal filter steps per sample.
    sub: u64,
    fine: DrydenStep,
    /// The stream at sample 0.
    start: DrydenCursor,
    cursor: core::cell::RefCell<DrydenCursor>,
}

impl PartialEq for Dryden {
    /// The same turbulence: the same steps, horizon, filters and stream start (the cursor,
    /// a cache of where the stream is, does not count).
    fn eq(&self, o: &Self) -> bool {
        self.dt_s == o.dt_s
            && self.last == o.last
            && self.sub == o.sub
            && self.fine == o.fine
            && self.start == o.start
    }
}

/// Where the stream is: samples `k - 1` (the same as `k` at the start), `k` and `k + 1` (the
/// same after the horizon), the filters and the generator after sample `k + 1`. Sample
/// `k - 1` is kept because the integrator's last stage time and the next step's start, the
/// same instant computed two ways, may fall on either side of a sample by a rounding.
#[derive(Debug, Clone, PartialEq)]
struct DrydenCursor {
    k: u64,
    prev: [f64; 6],
    a: [f64; 6],
    b: [f64; 6],
    filters: DrydenFilters,
    rng: SmallRng,
}

impl Dryden {
    /// Turbulence from `seed` (same seed, same turbulence) sampled every `sample_dt_s` over a
    /// horizon of `duration_s`; after it the last sample is held. Nothing is stored beyond
    /// the filters' state: memory does not depend on the horizon.
    ///
    /// # Errors
    /// Non-positive or non-finite parameters, step or duration
    /// ([`DynamicsError::BadParameter`]); more than [`MAX_DRYDEN_FILTER_STEPS`] filter steps
    /// over the horizon ([`DynamicsError::DrydenTooCostly`]).
    pub fn new(
        params: DrydenParameters,
        duration_s: f64,
        sample_dt_s: f64,
        seed: u64,
    ) -> Result<Self, DynamicsError> {
        let DrydenParameters {
            sigma_mps,
            length_m,
            airspeed_mps: v,
            span_m: b,
        } = params;
        for (name, value) in [
            ("dryden sigma_u", sigma_mps[0]),
            ("dryden sigma_v", sigma_mps[1]),
            ("dryden sigma_w", sigma_mps[2]),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(DynamicsError::BadParameter { name, value });
            }
        }
        for (name, value) in [
            ("dryden L_u", length_m[0]),
            ("dryden L_v", length_m[1]),
            ("dryden L_w", length_m[2]),
            ("dryden airspeed_mps", v),
            ("dryden span_m", b),
            ("dryden duration_s", duration_s),
            ("dryden sample_dt_s", sample_dt_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(DynamicsError::BadParameter { name, value });
            }
        }
        // Sizes in floating point, checked before any loop.
        let n = (duration_s / sample_dt_s).ceil() + 1.0;
        let [lu, lv, lw] = length_m;
        let [su, sv, sw] = sigma_mps;
        // Time constants of the forms: u, v, w lags L/V; the rotary lags 4b/(pi V), 3b/(pi V).
        let (tu, tv, tw) = (lu / v, lv / v, lw / v);
        let tp = 4.0 * b / (core::f64::consts::PI * v);
        let tr = 3.0 * b / (core::f64::consts::PI * v);
        // The filters run on an internal step of at most the shortest time constant over
        // DRYDEN_STEPS_PER_TAU and the series is point-sampled every `sub` internal steps, so
        // the output statistics do not depend on `sample_dt_s` (the rate outputs need it: at
        // dt = tau/4 the q, r RMS would be ~15 % high).
        let shortest = tu.min(tv).min(tw).min(tp).min(tr);
        let sub = (sample_dt_s / (shortest / DRYDEN_STEPS_PER_TAU))
            .ceil()
            .max(1.0);
        let dt = sample_dt_s / sub;
        // Warm-up so the series starts stationary: the slow filters (tau = L/V, tens of s)
        // over five of their time constants on a coarse step (the slowest-but-one scale over
        // DRYDEN_STEPS_PER_TAU, at most the sample step), then every filter over five of the
        // rotary time constants on the fine step, which forgets the coarse step's rotary
        // states (e^-5).
        let slow_dt = sample_dt_s.min(tu.min(tv).min(tw) / DRYDEN_STEPS_PER_TAU);
        let coarse_steps = (5.0 * tv.max(tw) / slow_dt).ceil();
        let fine_steps = (5.0 * tp.max(tr) / dt).ceil();
        let filter_steps = coarse_steps + fine_steps + n * sub;
        if !within_cap(filter_steps, MAX_DRYDEN_FILTER_STEPS) {
            return Err(DynamicsError::DrydenTooCostly {
                filter_steps,
                internal_dt_s: dt,
                cap: MAX_DRYDEN_FILTER_STEPS,
            });
        }
        // Every count below is at most MAX_DRYDEN_FILTER_STEPS: the casts are exact.
        let (last, sub) = (n as u64 - 1, sub as u64);
        let mut rng = SmallRng::seed_from_u64(seed);
        // Filter gains (independent of the step).
        let kv = sv * (lv / (core::f64::consts::PI * v)).sqrt();
        let kw = sw * (lw / (core::f64::consts::PI * v)).sqrt();
        let kp = sw * (0.8 / v).sqrt() * (core::f64::consts::PI / (4.0 * b)).powf(1.0 / 6.0)
            / lw.powf(1.0 / 3.0);
        let mut f = DrydenFilters {
            // u: exact AR(1) of the first-order Dryden form, started stationary.
            u: su * rng.sample::<f64, _>(StandardNormal),
            ..DrydenFilters::default()
        };
        let gains = DrydenGains {
            su,
            kv,
            kw,
            kp,
            tu,
            tv,
            tw,
            tp,
            tr,
            v,
        };
        let coarse = gains.at_step(slow_dt);
        for _ in 0..coarse_steps as u64 {
            f.step(&coarse, &mut rng);
        }
        let fine = gains.at_step(dt);
        for _ in 0..fine_steps as u64 {
            f.step(&fine, &mut rng);
        }
        let mut start = DrydenCursor {
            k: 0,
            prev: [0.0; 6],
            a: [0.0; 6],
            b: [0.0; 6],
            filters: f,
            rng,
        };
        start.b = next_row(&fine, sub, &mut start);
        start.a = start.b;
        start.prev = start.b;
        if last > 0 {
            start.b = next_row(&fine, sub, &mut start);
        }
        Ok(Dryden {
            dt_s: sample_dt_s,
            last,
            sub,
            fine,
            cursor: core::cell::RefCell::new(start.clone()),
            start,
        })
    }

    /// The series from its start: rows of [u, v, w, p, q, r] at the sample step, up to the
    /// horizon (generated as the iterator goes; the turbulence's own cursor is left alone).
    pub fn rows(&self) -> impl Iterator<Item = [f64; 6]> + '_ {
        let mut c = self.start.clone();
        let mut done = false;
        core::iter::from_fn(move || {
            if done {
                return None;
            }
            let row = c.a;
            if c.k < self.last {
                self.advance(&mut c);
            } else {
                done = true;
            }
            Some(row)
        })
    }

    /// Samples in the series (the horizon over the sample step, plus one).
    pub fn len(&self) -> u64 {
        self.last + 1
    }

    /// Never: a series has at least one sample.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The sample step, s.
    pub fn sample_dt_s(&self) -> f64 {
        self.dt_s
    }

    /// One sample forward (`c.k < self.last`).
    #[inline]
    fn advance(&self, c: &mut DrydenCursor) {
        c.k += 1;
        c.prev = c.a;
        c.a = c.b;
        if c.k < self.last {
            c.b = next_row(&self.fine, self.sub, c);
        }
    }

    /// Samples `k` and `k + 1` (at most `self.last`), moving the cursor if need be.
    #[inline]
    fn pair(&self, c: &mut DrydenCursor, k: u64) -> ([f64; 6], [f64; 6]) {
        if k + 1 == c.k {
            return (c.prev, c.a);
        }
        self.seek(c, k);
        (c.a, c.b)
    }

    /// The cursor moved to sample `k` (at most `self.last`).
    #[inline]
    fn seek(&self, c: &mut DrydenCursor, k: u64) {
        if k < c.k {
            c.clone_from(&self.start);
        }
        while c.k < k {
            self.advance(c);
        }
    }
}

/// The next sample: `sub` internal steps of the filters.
#[inline]
fn next_row(fine: &DrydenStep, sub: u64, c: &mut DrydenCursor) -> [f64; 6] {
    let mut row = c.filters.step(fine, &mut c.rng);
    for _ in 1..sub {
        row = c.filters.step(fine, &mut c.rng);
    }
    row
}

/// Dryden filter gains and time constants (see [`Dryden::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct DrydenGains {
    su: f64,
    kv: f64,
    kw: f64,
    kp: f64,
    tu: f64,
    tv: f64,
    tw: f64,
    tp: f64,
    tr: f64,
    v: f64,
}

/// The discrete filter coefficients at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DrydenStep {
    g: DrydenGains,
    noise_sd: f64,
    /// 1 / (dt V).
    inv_dt_v: f64,
    au: f64,
    bu: f64,
    av: f64,
    aw: f64,
    ap: f64,
    aq: f64,
    ar: f64,
}

impl DrydenGains {
    fn at_step(&self, dt: f64) -> DrydenStep {
        let lag = |tau: f64| (-dt / tau).exp();
        let au = lag(self.tu);
        DrydenStep {
            g: *self,
            // Unit white noise of one-sided PSD 1 over omega: variance pi/dt per held sample.
            noise_sd: (core::f64::consts::PI / dt).sqrt(),
            inv_dt_v: 1.0 / (dt * self.v),
            au,
            bu: self.su * (1.0 - au * au).sqrt(),
            av: lag(self.tv),
            aw: lag(self.tw),
            ap: lag(self.tp),
            aq: lag(self.tp),
            ar: lag(self.tr),
        }
    }
}

/// Filter states: u (AR(1)), v and w (two cascaded lags and a lead), p, and the lag states
/// whose derivatives give q and r.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct DrydenFilters {
    u: f64,
    v1: f64,
    v2: f64,
    w1: f64,
    w2: f64,
    p: f64,
    qf: f64,
    rf: f64,
}

impl DrydenFilters {
    /// One step; returns [u, v, w, p, q, r].
    #[inline]
    fn step(&mut self, c: &DrydenStep, rng: &mut SmallRng) -> [f64; 6] {
        let g = &c.g;
        let mut normal = || -> f64 { rng.sample(StandardNormal) };
        let (ev, ew, ep, eu) = (normal(), normal(), normal(), normal());
        let (ev, ew, ep) = (c.noise_sd * ev, c.noise_sd * ew, c.noise_sd * ep);
        self.u = c.au * self.u + c.bu * eu;
        // v, w: two cascaded lags of tau = L/V and the lead (1 + sqrt(3) tau s).
        self.v1 = c.av * self.v1 + (1.0 - c.av) * ev;
        self.v2 = c.av * self.v2 + (1.0 - c.av) * self.v1;
        let vg = g.kv * (self.v2 + 3f64.sqrt() * (self.v1 - self.v2));
        self.w1 = c.aw * self.w1 + (1.0 - c.aw) * ew;
        self.w2 = c.aw * self.w2 + (1.0 - c.aw) * self.w1;
        let wg = g.kw * (self.w2 + 3f64.sqrt() * (self.w1 - self.w2));
        self.p = c.ap * self.p + (1.0 - c.ap) * g.kp * ep;
        // q_g = (s/V)/(1 + tp s) w_g: the lag state's derivative, over V, as its mean over
        // the step (the change of the exactly discretised lag over dt). The derivative at
        // the step's start, (w_g - q_f)/tp, read the RMS 0.7 % high at tau/50 and 3.4 % at
        // tau/10; the mean is within 0.2 % down to tau/5 (docs/monte-carlo.md).
        let q_prev = self.qf;
        self.qf = c.aq * self.qf + (1.0 - c.aq) * wg;
        let qg = (self.qf - q_prev) * c.inv_dt_v;
        let r_prev = self.rf;
        self.rf = c.ar * self.rf + (1.0 - c.ar) * vg;
        let rg = -(self.rf - r_prev) * c.inv_dt_v;
        [self.u, vg, wg, self.p, qg, rg]
    }
}

impl WindField for Dryden {
    fn sample(&self, t_s: f64, _position: &Vec3<Ned>) -> WindSample {
        // NaN and negative times read sample 0; beyond the horizon the last sample holds.
        let x = (t_s / self.dt_s).max(0.0);
        let (k, f) = if x < self.last as f64 {
            let k = x.floor();
            (k as u64, x - k)
        } else {
            (self.last, 0.0)
        };
        let (a, b) = match self.cursor.try_borrow_mut() {
            Ok(mut c) => self.pair(&mut c, k),
            // Not reachable (no re-entrant call); a fresh cursor gives the same values.
            Err(_) => self.pair(&mut self.start.clone(), k),
        };
        let g = |i: usize| a[i] + f * (b[i] - a[i]);
        WindSample {
            mean_ned: Vec3::zeros(),
            gust_body: Vec3::new(g(0), g(1), g(2)),
            gust_rates_body: Vec3::new(g(3), g(4), g(5)),
        }
    }
}

/// Two wind fields added together (mean wind plus turbulence, say).
#[derive(Debug, Clone, PartialEq)]
pub struct Sum<A, B>(pub A, pub B);

impl<A: WindField, B: WindField> WindField for Sum<A, B> {
    fn sample(&self, t_s: f64, position: &Vec3<Ned>) -> WindSample {
        self.0.sample(t_s, position) + self.1.sample(t_s, position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The simulation's RK4 ends a step at `t + dt` and starts the next at `(k + 1) * dt`: the
    /// same instant computed two ways, which may round to either side of a sample. The first
    /// streamed Dryden took the earlier one for a step back in time and restarted the stream
    /// from its start each time (the Monte Carlo ran at a third of its old speed); the
    /// cursor now keeps the sample before its own and stays where it is.
    #[test]
    fn regress_a_rounding_step_back_restarted_the_stream() {
        let p = DrydenParameters::low_altitude(100.0, 7.72, 15.0, 0.43);
        let d = Dryden::new(p, 100.0, 0.01, 5).unwrap();
        let mut backs = 0;
        for k in 0..5000u64 {
            let (end, start) = (k as f64 * 0.01 + 0.01, (k + 1) as f64 * 0.01);
            backs += u32::from((start / 0.01).floor() < (end / 0.01).floor());
            d.sample(end, &Vec3::zeros());
            let ahead = d.cursor.borrow().k;
            d.sample(start, &Vec3::zeros());
            assert!(d.cursor.borrow().k >= ahead, "step {k}: restarted");
        }
        assert!(backs > 0, "no rounding step back to test");
    }
}
