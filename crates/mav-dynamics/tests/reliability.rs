//! `bad_input_`: sizes beyond their caps, inverted ranges and implausible states or commands
//! are refused before anything is allocated or integrated, with the numbers; under the `Warn`
//! policy the run goes on and says what it saw.

mod common;

use common::{NoAero, level_trim_state, thesis_aircraft};
use mav_aero::{Inertia, MassProperties};
use mav_dynamics::environment::{
    Calm, ConstantDensity, DRYDEN_STEPS_PER_TAU, Dryden, DrydenParameters, MAX_DRYDEN_FILTER_STEPS,
};
use mav_dynamics::frames::{Rot, Vec3};
use mav_dynamics::integrate::{DormandPrinceOptions, MAX_ADAPTIVE_STEPS, dormand_prince};
use mav_dynamics::simulation::{MAX_PHYSICS_STEPS, MAX_RECORDED_SAMPLES, validate_options};
use mav_dynamics::{
    Aircraft, ControlAction, Controls, DynamicsError, Implausible, Outputs, Plausibility,
    PlausibilityPolicy, Propulsion, SimOptions, SimWarning, State, StopReason, simulate,
};
use nalgebra::SVector;

fn hold(c: Controls) -> impl FnMut(f64, &State, &Outputs) -> ControlAction {
    move |_, _, _| ControlAction::Hold(c)
}

/// A point mass without aerodynamics, at 100 m, moving at `u` m/s along body x.
fn coasting(u: f64) -> (Aircraft<NoAero, Calm, ConstantDensity>, State) {
    let mass = MassProperties::new(0.5, Inertia::new(0.01, 0.01, 0.01, 0.0).unwrap()).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL)
        .with_gravity(0.0)
        .unwrap();
    let s = State {
        position_ned: Vec3::new(0.0, 0.0, -100.0),
        velocity_body: Vec3::new(u, 0.0, 0.0),
        attitude: Rot::identity(),
        rates_body: Vec3::zeros(),
    };
    (ac, s)
}

fn warn() -> Plausibility {
    Plausibility::default().with_policy(PlausibilityPolicy::Warn)
}

/// A 1e7 s run allocated its whole history up front (1e9 samples, 192 GB) and aborted. Now
/// the number of samples is counted first, in floating point, and refused beyond
/// `MAX_RECORDED_SAMPLES` (1e7): at 10 ms control, 1e7 s is 1e9 periods, 1e9 + 1 samples.
#[test]
fn bad_input_run_too_long_to_record_is_refused_before_it_allocates() {
    let ac = thesis_aircraft();
    let (s, trim) = level_trim_state(100.0);
    let o = SimOptions {
        duration_s: 1e7,
        ..Default::default()
    };
    let e = simulate(&ac, &s, &mut hold(trim), &o).unwrap_err();
    assert_eq!(
        e,
        DynamicsError::CapExceeded {
            what: "recorded samples (duration_s / control_dt_s / record_every + 1)",
            size: 1e9 + 1.0,
            cap: 10_000_000,
        }
    );
    assert_eq!(MAX_RECORDED_SAMPLES, 10_000_000);
    assert_eq!(
        e.to_string(),
        "recorded samples (duration_s / control_dt_s / record_every + 1): 1000000001.0 is \
         more than the cap of 10000000"
    );
}

/// `duration_s = f64::MAX` overflowed `n_control / every + 2` in a debug build and, in
/// release with `record_every = 1`, never ended. Now every size is a float checked against
/// its cap: the recording (infinitely many samples) whatever `record_every`, and the work,
/// `MAX_PHYSICS_STEPS` (1e9), once the recording fits.
#[test]
fn bad_input_endless_run_is_refused_without_overflow() {
    for record_every in [1, usize::MAX] {
        let o = SimOptions {
            duration_s: f64::MAX,
            record_every,
            ..Default::default()
        };
        assert_eq!(
            validate_options(&o),
            Err(DynamicsError::CapExceeded {
                what: "recorded samples (duration_s / control_dt_s / record_every + 1)",
                size: f64::INFINITY,
                cap: MAX_RECORDED_SAMPLES,
            })
        );
    }
    // 1e7 s recorded every 1e6 periods is 1001 samples, but 1e10 physics steps at 1 kHz.
    let o = SimOptions {
        duration_s: 1e7,
        record_every: 1_000_000,
        ..Default::default()
    };
    assert_eq!(
        validate_options(&o),
        Err(DynamicsError::CapExceeded {
            what: "physics steps (duration_s / physics_dt_s)",
            size: 1e10,
            cap: 1_000_000_000,
        })
    );
    assert_eq!(MAX_PHYSICS_STEPS, 1_000_000_000);
    // A step ratio that is not a number of steps at all.
    let o = SimOptions {
        physics_dt_s: 1e-300,
        control_dt_s: 1e300,
        ..Default::default()
    };
    assert_eq!(
        validate_options(&o),
        Err(DynamicsError::RateMismatch {
            physics_dt_s: 1e-300,
            control_dt_s: 1e300
        })
    );
}

/// The parameters of the crate's Dryden tests (sigma 1, 0.8, 0.6 m/s; L 50, 50, 30 m;
/// 15 m/s) with a span.
fn dryden(span_m: f64) -> DrydenParameters {
    DrydenParameters {
        sigma_mps: [1.0, 0.8, 0.6],
        length_m: [50.0, 50.0, 30.0],
        airspeed_mps: 15.0,
        span_m,
    }
}

/// Dryden turbulence over 1e9 s allocated 1e11 rows (4.8 TB) and aborted; over 1e22 s the row
/// count overflowed and the wind sample indexed out of bounds. The series now streams (two
/// rows held, whatever the horizon): 1e5 s, once refused for its 1e7 + 1 rows, is built at
/// once, and 1e9 s and 1e22 s are refused for their work (filter steps over the horizon
/// beyond `MAX_DRYDEN_FILTER_STEPS`, 1e11) before anything runs.
#[test]
fn bad_input_dryden_too_long_is_refused_before_it_runs() {
    for duration_s in [1e9, 1e22] {
        let e = Dryden::new(dryden(0.43), duration_s, 0.01, 1).unwrap_err();
        assert!(
            matches!(
                e,
                DynamicsError::DrydenTooCostly { filter_steps, cap, .. }
                    if filter_steps > duration_s / 0.01 && cap == MAX_DRYDEN_FILTER_STEPS
            ),
            "{e}"
        );
    }
    assert_eq!(MAX_DRYDEN_FILTER_STEPS, 100_000_000_000);
    let d = Dryden::new(dryden(0.43), 1e5, 0.01, 1).unwrap();
    assert_eq!(d.len(), 10_000_001);
}

/// A span of 1e-9 m made the internal step (the roll-rate time constant 3b/(pi V) over 50,
/// then, 1.3e-12 s) so small that `Dryden::new` never returned (7.9e9 filter steps per 10 ms
/// sample). Now the filter steps are counted first (the two warm-ups and the series over the
/// horizon) and refused beyond `MAX_DRYDEN_FILTER_STEPS` (1e11), with the count and the
/// internal step (tau / 5 now: 1.3e-11 s).
#[test]
fn bad_input_dryden_with_a_tiny_span_is_refused_before_it_runs() {
    use core::f64::consts::PI;
    let (b, v, dt) = (1e-9, 15.0, 0.01);
    // The construction of `Dryden::new` (its docs and the module's): time constants L/V,
    // 4b/(pi V), 3b/(pi V); internal step = the sample step over ceil(sample step / (shortest
    // / DRYDEN_STEPS_PER_TAU)); warm-ups over 5 time constants.
    let (tu, tv, tw) = (50.0 / v, 50.0 / v, 30.0 / v);
    let (tp, tr) = (4.0 * b / (PI * v), 3.0 * b / (PI * v));
    let sub = (dt / (tr / DRYDEN_STEPS_PER_TAU)).ceil();
    let internal = dt / sub;
    let slow = dt.min(tu.min(tv).min(tw) / DRYDEN_STEPS_PER_TAU);
    let steps = (5.0 * tv / slow).ceil() + (5.0 * tp / internal).ceil() + 1001.0 * sub;
    let e = Dryden::new(dryden(b), 10.0, dt, 1).unwrap_err();
    let DynamicsError::DrydenTooCostly {
        filter_steps,
        internal_dt_s,
        cap,
    } = e
    else {
        panic!("{e}");
    };
    assert_eq!(cap, MAX_DRYDEN_FILTER_STEPS);
    assert_eq!(cap, 100_000_000_000);
    assert!((internal_dt_s / internal - 1.0).abs() < 1e-12, "{e}");
    assert!((filter_steps / steps - 1.0).abs() < 1e-12, "{e}");
    assert!(
        (internal_dt_s - 1.27e-11).abs() < 0.01e-11 && filter_steps > 7.8e11,
        "{e}"
    );
    assert!(e.to_string().starts_with("Dryden turbulence needs"), "{e}");
}

/// Propulsion limits min 5 N > max 1 N were reported as "propulsion min_thrust_n must be
/// positive and finite, got 5": now the range is named with both bounds and what is wrong.
#[test]
fn bad_input_inverted_thrust_limits() {
    let o = |min_thrust_n, max_thrust_n| SimOptions {
        propulsion: Propulsion {
            min_thrust_n,
            max_thrust_n,
            time_constant_s: None,
        },
        ..Default::default()
    };
    let e = validate_options(&o(5.0, 1.0)).unwrap_err();
    assert_eq!(
        e,
        DynamicsError::BadRange {
            name: "propulsion thrust_n",
            min: 5.0,
            max: 1.0,
            reason: "min exceeds max"
        }
    );
    assert_eq!(
        e.to_string(),
        "propulsion thrust_n [5.0, 1.0]: min exceeds max"
    );
    assert!(matches!(
        validate_options(&o(f64::NAN, 1.0)),
        Err(DynamicsError::BadRange {
            reason: "a bound is NaN",
            max: 1.0,
            ..
        })
    ));
    assert!(matches!(
        validate_options(&o(f64::INFINITY, f64::INFINITY)),
        Err(DynamicsError::BadRange {
            reason: "no finite thrust lies in it",
            ..
        })
    ));
    // A negative minimum (reversed thrust) and no maximum stay allowed.
    assert_eq!(validate_options(&o(-1.0, f64::INFINITY)), Ok(10));
    // The plausibility ranges are checked the same way.
    let bad = SimOptions {
        plausibility: Plausibility {
            airspeed_mps: [100.0, 0.0],
            ..Plausibility::default()
        },
        ..Default::default()
    };
    assert_eq!(
        validate_options(&bad),
        Err(DynamicsError::BadRange {
            name: "plausibility.airspeed_mps",
            min: 100.0,
            max: 0.0,
            reason: "min exceeds max"
        })
    );
}

/// A start at u = 1e6 m/s, or a command of 1e6 rad on the horizontal tail, was accepted and
/// failed later on a symptom ("airspeed_mps must be finite, got NaN"), or flew 10 s at
/// 1000 m/s with no word. Now the airspeed and body rates at every control instant and every
/// commanded surface are checked against `SimOptions::plausibility`: under `Error` the run
/// ends at that instant with the value and its range, under `Warn` it flies on and records
/// the first finding of each quantity.
#[test]
fn bad_input_implausible_state_and_commands_are_named_when_they_happen() {
    let ac = thesis_aircraft();
    let (mut s, trim) = level_trim_state(100.0);
    let o = SimOptions {
        duration_s: 1.0,
        ..Default::default()
    };
    s.velocity_body = Vec3::new(1e6, 0.0, 0.0);
    let fast = Implausible {
        field: "airspeed_mps",
        value: 1e6,
        lo: 0.0,
        hi: 100.0,
    };
    assert_eq!(
        simulate(&ac, &s, &mut hold(trim), &o),
        Err(DynamicsError::Implausible {
            time_s: 0.0,
            implausible: fast
        })
    );
    assert_eq!(
        simulate(&ac, &s, &mut hold(trim), &o)
            .unwrap_err()
            .to_string(),
        "at t = 0 s: airspeed_mps = 1000000.0 is outside the plausible range [0.0, 100.0]"
    );
    // A spin of 1000 rad/s in pitch.
    let (mut s, _) = level_trim_state(100.0);
    s.rates_body = Vec3::new(0.0, 1000.0, 0.0);
    assert!(matches!(
        simulate(&ac, &s, &mut hold(trim), &o),
        Err(DynamicsError::Implausible {
            time_s: 0.0,
            implausible: Implausible {
                field: "rates_body.q",
                value: 1000.0,
                ..
            }
        })
    ));
    // 1e6 rad on the horizontal tail from 0.5 s (tick 50).
    let (s, _) = level_trim_state(100.0);
    let mut wild = |t: f64, _: &State, _: &Outputs| {
        let mut c = trim;
        if t >= 0.5 - 1e-12 {
            c.surfaces.delta_ht_rad = 1e6;
        }
        ControlAction::Hold(c)
    };
    let half_pi = core::f64::consts::FRAC_PI_2;
    assert_eq!(
        simulate(&ac, &s, &mut wild, &o),
        Err(DynamicsError::Implausible {
            time_s: 50.0 * 0.01,
            implausible: Implausible {
                field: "controls.delta_ht_rad",
                value: 1e6,
                lo: -half_pi,
                hi: half_pi
            }
        })
    );
    // Under Warn: 10 s at 1000 m/s (no aerodynamics, so it can), one warning, at t = 0.
    let (ac, s) = coasting(1000.0);
    let warned = SimOptions {
        duration_s: 10.0,
        ground_altitude_m: None,
        plausibility: warn(),
        ..Default::default()
    };
    let rec = simulate(&ac, &s, &mut hold(Controls::default()), &warned).unwrap();
    assert_eq!(rec.stop, StopReason::Time);
    assert_eq!(rec.samples.len(), 1001);
    assert_eq!(
        rec.warnings,
        vec![SimWarning {
            time_s: 0.0,
            implausible: Implausible {
                field: "airspeed_mps",
                value: 1000.0,
                lo: 0.0,
                hi: 100.0
            }
        }]
    );
    // ... and with the wild command too: one more warning, at its first tick only.
    let (ac, s) = coasting(10.0);
    let rec = simulate(&ac, &s, &mut wild, &warned).unwrap();
    assert_eq!(
        rec.warnings,
        vec![SimWarning {
            time_s: 50.0 * 0.01,
            implausible: Implausible {
                field: "controls.delta_ht_rad",
                value: 1e6,
                lo: -half_pi,
                hi: half_pi
            }
        }]
    );
    // The default limits leave a plausible flight alone, bit for bit: the same run with the
    // checks off.
    let (s, trim) = level_trim_state(100.0);
    let ac = thesis_aircraft();
    let off = SimOptions {
        plausibility: Plausibility {
            airspeed_mps: [f64::NEG_INFINITY, f64::INFINITY],
            rate_radps: [f64::NEG_INFINITY, f64::INFINITY],
            surface_rad: [f64::NEG_INFINITY, f64::INFINITY],
            ..Plausibility::default()
        },
        ..o
    };
    let a = simulate(&ac, &s, &mut hold(trim), &o).unwrap();
    let b = simulate(&ac, &s, &mut hold(trim), &off).unwrap();
    assert!(a.warnings.is_empty());
    assert_eq!(a, b);
}

struct Decay;

impl mav_dynamics::System<1> for Decay {
    type Input = ();
    fn derivative(
        &self,
        _t: f64,
        x: &SVector<f64, 1>,
        _u: &(),
    ) -> Result<SVector<f64, 1>, DynamicsError> {
        Ok(-x)
    }
}

/// A largest step of zero held the adaptive integrator at t0 for its million attempts; a NaN
/// or infinite end time returned the start unchanged or ran to the step limit; the attempt
/// bound itself had no ceiling. Now all are refused before the first step.
#[test]
fn bad_input_dormand_prince_step_bound_and_interval() {
    let x0 = SVector::<f64, 1>::new(1.0);
    let zero = DormandPrinceOptions {
        max_dt_s: 0.0,
        ..Default::default()
    };
    assert_eq!(
        dormand_prince(&Decay, 0.0, &x0, &(), 1.0, 0.01, &zero).unwrap_err(),
        DynamicsError::BadParameter {
            name: "max_dt_s",
            value: 0.0
        }
    );
    let o = DormandPrinceOptions::default();
    for t1 in [f64::NAN, f64::INFINITY, -1.0] {
        assert!(matches!(
            dormand_prince(&Decay, 0.0, &x0, &(), t1, 0.01, &o),
            Err(DynamicsError::BadRange { name: "dormand_prince [t0, t1]", min: 0.0, max, .. })
                if max.to_bits() == t1.to_bits()
        ));
    }
    // An attempt bound beyond the cap.
    let endless = DormandPrinceOptions {
        max_steps: usize::MAX,
        ..Default::default()
    };
    assert_eq!(
        dormand_prince(&Decay, 0.0, &x0, &(), 1.0, 0.01, &endless).unwrap_err(),
        DynamicsError::CapExceeded {
            what: "Dormand-Prince max_steps",
            size: usize::MAX as f64,
            cap: 1_000_000_000,
        }
    );
    assert_eq!(MAX_ADAPTIVE_STEPS, 1_000_000_000);
    // A good interval still integrates: x(1) = e^-1 within the tolerance.
    let (x, _) = dormand_prince(&Decay, 0.0, &x0, &(), 1.0, 0.01, &o).unwrap();
    assert!((x[0] - (-1.0f64).exp()).abs() < 1e-8);
}
