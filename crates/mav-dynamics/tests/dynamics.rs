//! Analytic, property and thesis tests of the 6-DOF model, integrators and driver.

mod common;

use common::{NoAero, level_trim_state, thesis_aircraft};
use mav_aero::{Inertia, MassProperties, Surfaces};
use mav_dynamics::environment::{
    Atmosphere, Calm, ConstantDensity, ConstantWind, DiscreteGust, Dryden, DrydenParameters, Isa,
    WindField,
};
use mav_dynamics::frames::{Body, Ned, Rot, Vec3};
use mav_dynamics::integrate::{DormandPrinceOptions, dormand_prince};
use mav_dynamics::simulation::{
    Channel, ControlAction, Doublet, Interpolation, Propulsion, Schedule, SimOptions, StopReason,
    simulate,
};
use mav_dynamics::{Aircraft, Controls, DynamicsError, Integrator, State, StateVector, System};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;

const G: f64 = 9.81; // thesis ch.3 sec.2.1

fn at_rest(altitude_m: f64) -> State {
    State {
        position_ned: Vec3::new(0.0, 0.0, -altitude_m),
        velocity_body: Vec3::zeros(),
        attitude: Rot::identity(),
        rates_body: Vec3::zeros(),
    }
}

/// Free fall from rest: down = g t^2 / 2, w = g t (closed form; RK4 is exact on it up to rounding).
#[test]
fn analytic_free_fall() {
    let mass = MassProperties::new(0.5, Inertia::new(0.01, 0.01, 0.01, 0.0).unwrap()).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL);
    let opts = SimOptions {
        duration_s: 3.0,
        ground_altitude_m: None,
        ..Default::default()
    };
    let rec = simulate(
        &ac,
        &at_rest(1000.0),
        &mut |_t: f64, _s: &State, _o: &mav_dynamics::Outputs| {
            ControlAction::Hold(Controls::default())
        },
        &opts,
    )
    .unwrap();
    for s in &rec.samples {
        let t = s.t_s;
        assert!(
            (s.state.position_ned.down() - (-1000.0 + 0.5 * G * t * t)).abs() < 1e-9,
            "t = {t}"
        );
        assert!((s.state.velocity_body.z() - G * t).abs() < 1e-10);
    }
    assert_eq!(rec.stop, StopReason::Time);
    assert!((rec.final_time_s - 3.0).abs() < 1e-12);
}

fn torque_free() -> (Aircraft<NoAero, Calm, ConstantDensity>, StateVector) {
    // Ixz != 0: all cross-coupling terms of eqs 3.20-3.22 active.
    let inertia = Inertia::new(0.0015, 0.0044, 0.0057, 0.0004).unwrap();
    let mass = MassProperties::new(0.4587, inertia).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL)
        .with_gravity(0.0)
        .unwrap();
    let mut s = at_rest(100.0);
    s.rates_body = Vec3::new(1.2, -0.7, 0.9);
    (ac, s.to_vector())
}

fn energy_and_momentum(
    ac: &Aircraft<NoAero, Calm, ConstantDensity>,
    x: &StateVector,
) -> (f64, Vector3<f64>) {
    let s = State::from_vector(x);
    let i = ac.mass().inertia().matrix();
    let i = nalgebra::Matrix3::from_fn(|r, c| i[r][c]);
    let w = *s.rates_body.vector();
    let h_body = i * w;
    let h_ned = s.attitude * Vec3::<Body>::from_vector(h_body);
    (0.5 * w.dot(&h_body), *h_ned.vector())
}

/// A torque-free rigid body with Ixz != 0 conserves rotational kinetic energy and inertial
/// angular momentum: RK4, dt = 1 ms, 20 s, relative drift <= 1e-9 (our accuracy requirement
/// for the integrator).
#[test]
fn analytic_torque_free_body_conserves_energy_and_momentum() {
    let (ac, mut x) = torque_free();
    let (e0, h0) = energy_and_momentum(&ac, &x);
    let dt = 1e-3;
    for k in 0..20_000 {
        x = Integrator::Rk4
            .step(&ac, k as f64 * dt, &x, &Controls::default(), dt)
            .unwrap();
    }
    let (e1, h1) = energy_and_momentum(&ac, &x);
    assert!(
        ((e1 - e0) / e0).abs() <= 1e-9,
        "energy drift {}",
        (e1 - e0) / e0
    );
    assert!(
        (h1 - h0).norm() / h0.norm() <= 1e-9,
        "momentum drift {}",
        (h1 - h0).norm() / h0.norm()
    );
}

/// RK4's global error falls by 2^4 = 16 (+-3) when the step halves (torque-free body, 2 s,
/// reference with a 40x finer step).
#[test]
fn analytic_rk4_is_fourth_order() {
    let (ac, x0) = torque_free();
    let run = |dt: f64| {
        let n = (2.0 / dt).round() as usize;
        let mut x = x0;
        for k in 0..n {
            x = Integrator::Rk4
                .step(&ac, k as f64 * dt, &x, &Controls::default(), dt)
                .unwrap();
        }
        x
    };
    let reference = run(0.02 / 40.0);
    let e1 = (run(0.02) - reference).norm();
    let e2 = (run(0.01) - reference).norm();
    let ratio = e1 / e2;
    assert!(
        (13.0..=19.0).contains(&ratio),
        "error ratio {ratio} (e1 {e1}, e2 {e2})"
    );
    // Euler, for contrast, is first order: the ratio is about 2.
    let run_euler = |dt: f64| {
        let n = (2.0 / dt).round() as usize;
        let mut x = x0;
        for k in 0..n {
            x = Integrator::Euler
                .step(&ac, k as f64 * dt, &x, &Controls::default(), dt)
                .unwrap();
        }
        x
    };
    let r = (run_euler(0.002) - reference).norm() / (run_euler(0.001) - reference).norm();
    assert!((1.7..=2.3).contains(&r), "euler ratio {r}");
}

struct Oscillator;

impl System<2> for Oscillator {
    type Input = f64; // omega
    fn derivative(
        &self,
        _t: f64,
        x: &SVector<f64, 2>,
        w: &f64,
    ) -> Result<SVector<f64, 2>, DynamicsError> {
        Ok(SVector::<f64, 2>::new(x[1], -w * w * x[0]))
    }
}

/// Dormand-Prince meets its tolerance on a harmonic oscillator (closed form x = cos w t,
/// v = -w sin w t).
///
/// Bound: the amplitude-scaled global error `sqrt(dx^2 + (dv/w)^2)` is at most `rtol` per
/// period flown (10 s at w = 3 rad/s is 4.77 periods, so `<= 4.77 rtol`). Why that multiple:
/// the controller holds each step's *local* error estimate to `<= atol + rtol |x|` (RMS), and
/// the propagated 5th-order solution errs less than that estimate; the oscillator is neutrally
/// stable, so local (phase) errors neither grow nor decay but add up linearly over the steps,
/// and the step count per period is fixed by the tolerance. Measured: 0.75-0.85 rtol per
/// period for rtol = 1e-6..1e-10 (2.0 at 1e-5), so the bound has a ~20 % margin.
#[test]
fn analytic_dormand_prince_meets_tolerance() {
    let w: f64 = 3.0;
    let x0 = SVector::<f64, 2>::new(1.0, 0.0);
    let t1: f64 = 10.0;
    let periods = t1 * w / (2.0 * core::f64::consts::PI);
    let exact = SVector::<f64, 2>::new((w * t1).cos(), -w * (w * t1).sin());
    let mut errors = vec![];
    for rtol in [1e-6, 1e-8, 1e-10] {
        let o = DormandPrinceOptions {
            rtol,
            atol: rtol * 1e-2,
            ..Default::default()
        };
        let (x, stats) = dormand_prince(&Oscillator, 0.0, &x0, &w, t1, 0.01, &o).unwrap();
        let err = ((x[0] - exact[0]).powi(2) + ((x[1] - exact[1]) / w).powi(2)).sqrt();
        assert!(
            err <= periods * rtol,
            "rtol {rtol}: error {err} = {} rtol > {periods} rtol ({stats:?})",
            err / rtol
        );
        assert!(stats.accepted > 0);
        errors.push(err);
    }
    // Tolerance 100x smaller, error about 100x smaller (at least 50x).
    assert!(errors[1] < errors[0] / 50.0, "{errors:?}");
    assert!(errors[2] < errors[1] / 50.0, "{errors:?}");
}

/// A first step far too big (the whole 10 s interval, with no step cap) is rejected and
/// shrunk until the error estimate passes; the result still meets the tolerance.
#[test]
fn analytic_dormand_prince_rejects_a_first_step_that_is_too_big() {
    let w: f64 = 3.0;
    let x0 = SVector::<f64, 2>::new(1.0, 0.0);
    let t1: f64 = 10.0;
    let o = DormandPrinceOptions {
        rtol: 1e-8,
        atol: 1e-10,
        max_dt_s: 100.0,
        ..Default::default()
    };
    let (x, stats) = dormand_prince(&Oscillator, 0.0, &x0, &w, t1, t1, &o).unwrap();
    // A 10 s step over 4.8 periods has an error estimate of order 1 >> 1e-8: rejected, and
    // the factor-of-5 cap on shrinking needs several rejections to reach ~0.02 s.
    assert!(stats.rejected >= 3, "{stats:?}");
    let exact = SVector::<f64, 2>::new((w * t1).cos(), -w * (w * t1).sin());
    let err = ((x[0] - exact[0]).powi(2) + ((x[1] - exact[1]) / w).powi(2)).sqrt();
    assert!(err <= 4.77 * 1e-8, "error {err}"); // the bound of the test above
    // A modest first step is not rejected at the start: fewer rejections.
    let (_, small) = dormand_prince(&Oscillator, 0.0, &x0, &w, t1, 1e-3, &o).unwrap();
    assert!(small.rejected < stats.rejected, "{small:?} vs {stats:?}");
}

/// At the reconstructed level trim of thesis Table 3.1 every body acceleration of the 6-DOF
/// model is below 1e-3 (m/s^2, rad/s^2): the model and the trim equations 3.32-3.34 agree.
#[test]
fn val_thesis_level_trim_is_an_equilibrium() {
    let ac = thesis_aircraft();
    let (state, controls) = level_trim_state(100.0);
    let out = ac.outputs(0.0, &state, &controls).unwrap();
    for (k, a) in out.accelerations.iter().enumerate() {
        assert!(a.abs() < 1e-3, "acceleration {k}: {a}");
    }
    assert!((out.air.airspeed_mps - 15.0).abs() < 1e-12);
    assert!((out.air.alpha_rad - 0.167697).abs() < 1e-12);
}

/// The wind acts through the air-relative velocity: flying with the trim airspeed relative to
/// a constant wind is the same equilibrium.
#[test]
fn analytic_wind_acts_on_air_relative_velocity() {
    let ac = thesis_aircraft();
    let wind = Vec3::<Ned>::new(2.0, 3.5, 2.75); // thesis Fig 4.16 components
    let ac = ac.with_wind(ConstantWind { velocity_ned: wind });
    let (mut state, controls) = level_trim_state(100.0);
    let v_ned = state.velocity_ned() + wind;
    state.velocity_body = state.attitude.inverse() * v_ned;
    let out = ac.outputs(0.0, &state, &controls).unwrap();
    for a in out.accelerations {
        assert!(a.abs() < 1e-3);
    }
}

// ---------------------------------------------------------------------------------------------
// Environment.

/// ISA troposphere: sea level 1.225 kg/m^3, 11 km 0.36392 kg/m^3 (ICAO standard atmosphere table).
#[test]
fn analytic_isa_density() {
    assert!((Isa.density_kgpm3(0.0) - 1.225).abs() < 1e-3);
    assert!((Isa.density_kgpm3(11_000.0) - 0.36392).abs() < 1e-4);
    assert!((ConstantDensity::SEA_LEVEL.density_kgpm3(5000.0) - 1.225).abs() < 1e-15);
}

#[test]
fn analytic_one_minus_cosine_gust() {
    let g = DiscreteGust::new(1.0, 2.0, Vec3::new(0.0, 0.0, 3.0)).unwrap();
    let at = |t: f64| g.sample(t, &Vec3::zeros()).mean_ned.down();
    assert!(at(0.5).abs() < 1e-15 && at(3.5).abs() < 1e-15);
    assert!((at(2.0) - 3.0).abs() < 1e-12);
    assert!((at(1.5) - 1.5).abs() < 1e-12);
}

/// The parameters of the Dryden tests: sigma 1, 0.8, 0.6 m/s; L 50, 50, 30 m; 15 m/s; a span
/// of 0.43 m (the thesis MAV's span order).
fn dryden_test_parameters() -> DrydenParameters {
    DrydenParameters {
        sigma_mps: [1.0, 0.8, 0.6],
        length_m: [50.0, 50.0, 30.0],
        airspeed_mps: 15.0,
        span_m: 0.43,
    }
}

/// Dryden turbulence reproduces its RMS intensities (stationary variance of the MIL-F-8785C
/// forms, 10 % over 2000 s) and is the same for the same seed.
#[test]
fn analytic_dryden_intensities_and_reproducibility() {
    let p = dryden_test_parameters();
    let d = Dryden::new(p, 2000.0, 0.01, 7).unwrap();
    let rows: Vec<[f64; 6]> = d.rows().collect();
    assert_eq!(rows.len() as u64, d.len());
    let rms = |i: usize| (rows.iter().map(|s| s[i] * s[i]).sum::<f64>() / rows.len() as f64).sqrt();
    for (i, sigma) in [1.0, 0.8, 0.6].iter().enumerate() {
        assert!(
            (rms(i) / sigma - 1.0).abs() < 0.1,
            "component {i}: rms {} vs {sigma}",
            rms(i)
        );
    }
    let again = Dryden::new(p, 2000.0, 0.01, 7).unwrap();
    assert_eq!(d, again);
    let other = Dryden::new(p, 2000.0, 0.01, 8).unwrap();
    assert_ne!(d, other);
    let low = DrydenParameters::low_altitude(100.0, 7.72, 15.0, 0.43);
    assert!(low.sigma_mps[2] > 0.7 && low.sigma_mps[2] < 0.8);
    assert!(matches!(
        Dryden::new(
            DrydenParameters {
                airspeed_mps: 0.0,
                ..p
            },
            1.0,
            0.01,
            1
        ),
        Err(DynamicsError::BadParameter { .. })
    ));
}

/// The streamed Dryden is a pure function of time: sampled on its grid it gives its own
/// series (to round-off: `k * 0.01 / 0.01` may land a hair below `k`), and the same bits
/// forwards, backwards and in a shuffled order (a request earlier than the stream's cursor
/// restarts it from its start); between two samples it is their linear interpolation; after
/// the horizon the last sample holds.
#[test]
fn analytic_streamed_dryden_is_a_function_of_time() {
    let p = dryden_test_parameters();
    let d = Dryden::new(p, 5.0, 0.01, 3).unwrap();
    let rows: Vec<[f64; 6]> = d.rows().collect();
    assert_eq!(rows.len(), 501);
    let at = |t: f64| {
        let w = d.sample(t, &Vec3::zeros());
        let (g, r) = (w.gust_body, w.gust_rates_body);
        [g.x(), g.y(), g.z(), r.x(), r.y(), r.z()]
    };
    let forwards: Vec<[f64; 6]> = (0..rows.len()).map(|k| at(k as f64 * 0.01)).collect();
    for (k, (got, row)) in forwards.iter().zip(&rows).enumerate() {
        for i in 0..6 {
            assert!(
                (got[i] - row[i]).abs() <= 1e-9 * row[i].abs().max(1e-3),
                "{k} {i}"
            );
        }
    }
    let mut order: Vec<usize> = (0..rows.len()).rev().collect();
    // a fixed shuffle: k -> 211 k mod 501 visits every index once (211 and 501 coprime)
    order.extend((0..rows.len()).map(|k| 211 * k % 501));
    for k in order {
        assert_eq!(at(k as f64 * 0.01), forwards[k], "sample {k}");
    }
    let mid = at(1.234);
    for i in 0..6 {
        let (a, b) = (rows[123][i], rows[124][i]);
        // t / dt = 123.4 in floating point: 0.4 of the way up to round-off
        assert!(
            (mid[i] - (a + 0.4 * (b - a))).abs() <= 1e-12 * (a.abs() + b.abs()),
            "{i}"
        );
    }
    assert_eq!(at(1e9), rows[500]);
    assert_eq!(at(-1.0), rows[0]);
}

/// Simpson's rule over ln(omega) from 1e-6 to 1e8 rad/s (the integrands below fall off as
/// omega^-2 or faster beyond the corners; the truncated tail is < 1e-7 relative).
fn integrate_spectrum(f: &dyn Fn(f64) -> f64) -> f64 {
    let (a, b) = ((1e-6f64).ln(), (1e8f64).ln());
    let n = 40_000;
    let h = (b - a) / n as f64;
    let g = |x: f64| {
        let w = x.exp();
        f(w) * w
    };
    let mut s = g(a) + g(b);
    for i in 1..n {
        s += g(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// The Dryden rate gusts p_g, q_g, r_g have the RMS of the MIL-F-8785C / MIL-HDBK-1797
/// spectra (temporal, one-sided over omega, sigma^2 = integral of Phi d omega):
///
/// ```text
/// Phi_p = sigma_w^2 0.8/(V L_w) (pi L_w/(4b))^(1/3) / (1 + (4 b w/(pi V))^2)
///         -> closed form sigma_p^2 = Phi_p(0) pi/(2 T_p),  T_p = 4b/(pi V)
/// Phi_q = (w/V)^2 / (1 + (4 b w/(pi V))^2) Phi_w,   Phi_r = (w/V)^2 / (1 + (3 b w/(pi V))^2) Phi_v
/// Phi_v,w = sigma^2 L/(pi V) (1 + 3 (L w/V)^2) / (1 + (L w/V)^2)^2
/// ```
/// (q, r integrated by Simpson's rule; p also checked against its closed form.) Seeded
/// (seed 11), 400 s sampled at 10 ms. Tolerance: the RMS of a record of length T has a
/// relative standard deviation sqrt(tau_e/(2T)), tau_e = pi int Phi^2 / (int Phi)^2 the
/// correlation time (Gaussian process; 0.027-0.036 s here, so 0.6-0.7 %); we allow 4 of those
/// plus 1 % for the generator's discretisation (internal step tau/5: a bias of at most 0.2 %
/// on p, q, r, from the discrete filters' impulse responses, docs/monte-carlo.md).
#[test]
fn analytic_dryden_rate_gusts_rms() {
    use core::f64::consts::PI;
    let p = DrydenParameters {
        sigma_mps: [1.0, 0.8, 0.6],
        length_m: [50.0, 50.0, 30.0],
        airspeed_mps: 15.0,
        span_m: 0.43, // the thesis MAV's span order
    };
    let (v, b) = (p.airspeed_mps, p.span_m);
    let ([_, sv, sw], [_, lv, lw]) = (p.sigma_mps, p.length_m);
    let (tp, tr) = (4.0 * b / (PI * v), 3.0 * b / (PI * v));
    let phi_p0 = sw * sw * 0.8 / (v * lw) * (PI * lw / (4.0 * b)).powf(1.0 / 3.0);
    let phi_p = |w: f64| phi_p0 / (1.0 + (tp * w).powi(2));
    let phi_lin = |s: f64, l: f64| {
        move |w: f64| {
            let x = l * w / v;
            s * s * l / (PI * v) * (1.0 + 3.0 * x * x) / (1.0 + x * x).powi(2)
        }
    };
    let (phi_w, phi_v) = (phi_lin(sw, lw), phi_lin(sv, lv));
    let phi_q = |w: f64| (w / v).powi(2) / (1.0 + (tp * w).powi(2)) * phi_w(w);
    let phi_r = |w: f64| (w / v).powi(2) / (1.0 + (tr * w).powi(2)) * phi_v(w);
    let var_p_closed = phi_p0 * PI / (2.0 * tp);
    assert!((integrate_spectrum(&phi_p) / var_p_closed - 1.0).abs() < 1e-6); // quadrature check
    let duration = 400.0;
    let d = Dryden::new(p, duration, 0.01, 11).unwrap();
    let rows: Vec<[f64; 6]> = d.rows().collect();
    let n = rows.len() as f64;
    let spectra: [&dyn Fn(f64) -> f64; 3] = [&phi_p, &phi_q, &phi_r];
    for (k, phi) in spectra.iter().enumerate() {
        let var = if k == 0 {
            var_p_closed
        } else {
            integrate_spectrum(*phi)
        };
        let tau_e = PI * integrate_spectrum(&|w| phi(w).powi(2)) / (var * var);
        let sd = (tau_e / (2.0 * duration)).sqrt();
        let tol = 4.0 * sd + 0.01;
        let rms = (rows.iter().map(|s| s[3 + k] * s[3 + k]).sum::<f64>() / n).sqrt();
        let ratio = rms / var.sqrt();
        assert!(
            (ratio - 1.0).abs() < tol,
            "{}: rms {rms} vs {} (ratio {ratio}, tolerance {tol})",
            ["p", "q", "r"][k],
            var.sqrt()
        );
    }
    // The statistics do not depend on the sample step (the filters run on their own step).
    let fine = Dryden::new(p, 100.0, 0.002, 12).unwrap();
    let n = fine.len() as f64;
    let rms_q = (fine.rows().map(|s| s[4] * s[4]).sum::<f64>() / n).sqrt();
    let sd_q = (PI * integrate_spectrum(&|w| phi_q(w).powi(2))
        / integrate_spectrum(&phi_q).powi(2)
        / 200.0)
        .sqrt();
    assert!(
        (rms_q / integrate_spectrum(&phi_q).sqrt() - 1.0).abs() < 4.0 * sd_q + 0.01,
        "q at 2 ms: {rms_q}"
    );
}

// ---------------------------------------------------------------------------------------------
// Bad input.

#[test]
fn bad_input_steps_are_rejected() {
    let ac = thesis_aircraft();
    let (s, c) = level_trim_state(100.0);
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Integrator::Rk4.step(&ac, 0.0, &s.to_vector(), &c, dt),
            Err(DynamicsError::BadStep { .. })
        ));
        let o = SimOptions {
            physics_dt_s: dt,
            ..Default::default()
        };
        assert!(
            simulate(
                &ac,
                &s,
                &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| ControlAction::Hold(c),
                &o
            )
            .is_err()
        );
    }
    let o = SimOptions {
        physics_dt_s: 0.003,
        control_dt_s: 0.01,
        ..Default::default()
    };
    assert!(matches!(
        simulate(
            &ac,
            &s,
            &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| ControlAction::Hold(c),
            &o
        ),
        Err(DynamicsError::RateMismatch { .. })
    ));
    let o = SimOptions {
        propulsion: Propulsion {
            time_constant_s: Some(-0.1),
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(matches!(
        simulate(
            &ac,
            &s,
            &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| ControlAction::Hold(c),
            &o
        ),
        Err(DynamicsError::BadParameter { .. })
    ));
    assert!(ConstantDensity::new(-1.0).is_err());
    assert!(thesis_aircraft().with_gravity(f64::NAN).is_err());
}

#[test]
fn bad_input_non_finite_state_names_time_and_field() {
    let ac = thesis_aircraft();
    let (mut s, c) = level_trim_state(100.0);
    s.rates_body = Vec3::new(0.0, f64::NAN, 0.0);
    let err = simulate(
        &ac,
        &s,
        &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| ControlAction::Hold(c),
        &SimOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            DynamicsError::NonFiniteState {
                time_s,
                field: "rates_body.q",
                ..
            } if time_s == 0.0
        ),
        "{err}"
    );
}

/// A controller that commands NaN thrust from t = 0.5 s: the first physics step after it
/// (0.5 -> 0.501 s) makes u' = T/m NaN, and the run stops naming that time and the field.
#[test]
fn bad_input_non_finite_state_mid_run_names_time_and_field() {
    let nan_from_half = |t: f64, _: &State, _: &mav_dynamics::Outputs| {
        ControlAction::Hold(Controls {
            thrust_n: if t >= 0.5 - 1e-12 { f64::NAN } else { 1.0 },
            ..Default::default()
        })
    };
    // No aerodynamics: nothing but the state check can catch the NaN.
    let mass = MassProperties::new(0.5, Inertia::new(0.01, 0.01, 0.01, 0.0).unwrap()).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL);
    // Forward Euler: after the step only u is NaN (the position used the old, finite u).
    // RK4: its later stages carry the NaN u into the position too, and the check names the
    // first non-finite element in index order (State::FIELD_NAMES).
    for (integrator, expected) in [
        (Integrator::Euler, "velocity_body.u"),
        (Integrator::Rk4, "position_ned.north"),
    ] {
        let o = SimOptions {
            ground_altitude_m: None,
            integrator,
            ..Default::default()
        };
        let err = simulate(&ac, &at_rest(100.0), &mut { nan_from_half }, &o).unwrap_err();
        match err {
            DynamicsError::NonFiniteState {
                time_s,
                field,
                value,
            } => {
                // Within one physics step after 0.5 s.
                assert!(
                    time_s > 0.5 && time_s <= 0.5 + o.physics_dt_s + 1e-12,
                    "{err}"
                );
                assert_eq!(field, expected, "{integrator:?}: {err}");
                assert!(value.is_nan());
            }
            other => panic!("expected NonFiniteState, got {other}"),
        }
    }
    let o = SimOptions::default();
    // With the thesis aerodynamics the NaN thrust may be refused by the aero model first
    // (AeroError::NonFinite) or reach the state; either way the error carries the time.
    let ac = thesis_aircraft();
    let (s, _) = level_trim_state(100.0);
    let err = simulate(&ac, &s, &mut { nan_from_half }, &o).unwrap_err();
    let t = match &err {
        DynamicsError::NonFiniteState { time_s, .. } | DynamicsError::Aero { time_s, .. } => {
            *time_s
        }
        other => panic!("unexpected error {other}"),
    };
    assert!(
        (0.5 - 1e-12..=0.5 + o.physics_dt_s + 1e-12).contains(&t),
        "{err}"
    );
}

/// Ground contact stops the run; the thesis trim held without control stays level for a while.
#[test]
fn analytic_stop_conditions() {
    let mass = MassProperties::new(0.5, Inertia::new(0.01, 0.01, 0.01, 0.0).unwrap()).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL);
    let o = SimOptions {
        duration_s: 100.0,
        ..Default::default()
    };
    let rec =
        simulate(
            &ac,
            &at_rest(10.0),
            &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| {
                ControlAction::Hold(Controls::default())
            },
            &o,
        )
        .unwrap();
    assert_eq!(rec.stop, StopReason::GroundContact);
    // sqrt(2 h / g) = 1.428 s, detected at the next control instant.
    assert!(
        (rec.final_time_s - (20.0f64 / G).sqrt()).abs() < 0.011,
        "{}",
        rec.final_time_s
    );
    let rec = simulate(
        &ac,
        &at_rest(10.0),
        &mut |t: f64, _: &State, _: &mav_dynamics::Outputs| {
            if t >= 0.5 {
                ControlAction::Stop
            } else {
                ControlAction::Hold(Controls::default())
            }
        },
        &o,
    )
    .unwrap();
    assert_eq!(rec.stop, StopReason::ControlLaw);
}

/// A point mass pushed by thrust alone (no aero, no gravity): u' = T/m, so the velocity
/// integrates the thrust the driver applied at every physics step.
fn thrust_rig(
    propulsion: Propulsion,
    control_dt_s: f64,
    duration_s: f64,
    command: f64,
) -> (mav_dynamics::simulation::Recording, SimOptions) {
    let mass = MassProperties::new(0.5, Inertia::new(0.01, 0.01, 0.01, 0.0).unwrap()).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL)
        .with_gravity(0.0)
        .unwrap();
    let o = SimOptions {
        duration_s,
        control_dt_s,
        ground_altitude_m: None,
        propulsion,
        ..Default::default()
    };
    let mut first = true;
    let rec = simulate(
        &ac,
        &at_rest(10.0),
        &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| {
            // T0 = 0 at t = 0, then the step command from the first control period on.
            let t = if first { 0.0 } else { command };
            first = false;
            ControlAction::Hold(Controls {
                thrust_n: t,
                surfaces: Surfaces::default(),
            })
        },
        &o,
    )
    .unwrap();
    (rec, o)
}

/// The thrust lag is an exact first-order response at the physics steps:
/// T(t) = T_c + (T0 - T_c) e^{-(t - t_c)/tau} (T0 = 0, T_c = 1 N, tau = 0.2 s, command from
/// t_c = 0.01 s). Checked two ways: (a) control = physics = 1 ms, so every physics step is
/// recorded and the recorded thrust is T(t_k) to rounding; (b) at 10 ms control, the velocity
/// u(t) = (dt/m) sum_j T(t_j) over the physics steps (each step holds the end-of-step thrust;
/// RK4 is exact for a constant force) pins the thrust at the unrecorded steps too.
#[test]
fn analytic_thrust_lag() {
    let (tau, tc, m) = (0.2, 1.0, 0.5);
    let lag = Propulsion {
        time_constant_s: Some(tau),
        ..Default::default()
    };
    let closed = |t: f64, t_c: f64| {
        if t <= t_c {
            0.0
        } else {
            tc + (0.0 - tc) * (-(t - t_c) / tau).exp()
        }
    };
    // (a) every physics step recorded.
    let (rec, o) = thrust_rig(lag, 0.001, 1.0, tc);
    assert_eq!(rec.samples.len(), 1001);
    for s in &rec.samples {
        let want = closed(s.t_s, o.control_dt_s);
        assert!(
            (s.controls.thrust_n - want).abs() < 1e-12,
            "t {}: {} vs {want}",
            s.t_s,
            s.controls.thrust_n
        );
    }
    // (b) 10 ms control, 1 ms physics: the velocity integrates the lag at each physics step.
    let (rec, o) = thrust_rig(lag, 0.01, 1.0, tc);
    let dt = o.physics_dt_s;
    for s in &rec.samples {
        let n = (s.t_s / dt).round() as usize;
        let u: f64 = (1..=n)
            .map(|j| closed(j as f64 * dt, o.control_dt_s))
            .sum::<f64>()
            * dt
            / m;
        assert!(
            (s.state.velocity_body.x() - u).abs() < 1e-12,
            "t {}: u {} vs {u}",
            s.t_s,
            s.state.velocity_body.x()
        );
        let want = closed(s.t_s, o.control_dt_s);
        assert!((s.controls.thrust_n - want).abs() < 1e-12);
    }
    // 0.5 s after the command: 1 - e^{-2.5}.
    let s = rec
        .samples
        .iter()
        .find(|s| (s.t_s - 0.51).abs() < 1e-9)
        .unwrap();
    assert!((s.controls.thrust_n - (1.0 - (-2.5f64).exp())).abs() < 1e-12);
}

/// Thrust limits clamp the command: 5 N against a 3 N limit gives u = 3 t/m exactly; -1 N
/// against the 0 N floor gives nothing; with the lag, the response heads for the clamped value
/// (T = 3 (1 - e^{-t/tau})), never for the command.
#[test]
fn analytic_thrust_limits_clamp() {
    let m = 0.5;
    let limits = Propulsion {
        min_thrust_n: 0.0,
        max_thrust_n: 3.0,
        time_constant_s: None,
    };
    let (rec, o) = thrust_rig(limits, 0.01, 1.0, 5.0);
    for s in rec.samples.iter().skip(1) {
        assert_eq!(s.controls.thrust_n, 3.0, "t {}", s.t_s);
        // Thrust from t = 0.01 s on (the first period commands 0).
        let u = 3.0 * (s.t_s - o.control_dt_s) / m;
        assert!((s.state.velocity_body.x() - u).abs() < 1e-12, "t {}", s.t_s);
    }
    let (rec, _) = thrust_rig(limits, 0.01, 0.5, -1.0);
    for s in &rec.samples {
        assert_eq!(s.controls.thrust_n, 0.0);
        assert_eq!(s.state.velocity_body.x(), 0.0);
    }
    let tau = 0.1;
    let (rec, o) = thrust_rig(
        Propulsion {
            time_constant_s: Some(tau),
            ..limits
        },
        0.001,
        1.0,
        5.0,
    );
    for s in &rec.samples {
        let t = s.t_s - o.control_dt_s;
        let want = if t <= 0.0 {
            0.0
        } else {
            3.0 * (1.0 - (-t / tau).exp())
        };
        assert!(
            (s.controls.thrust_n - want).abs() < 1e-12,
            "t {}: {}",
            s.t_s,
            s.controls.thrust_n
        );
        assert!(s.controls.thrust_n <= 3.0);
    }
    // Inverted limits are bad input (tests/reliability.rs, bad_input_inverted_thrust_limits).
    let bad = SimOptions {
        propulsion: Propulsion {
            min_thrust_n: 2.0,
            max_thrust_n: 1.0,
            time_constant_s: None,
        },
        ..Default::default()
    };
    assert!(matches!(
        mav_dynamics::simulation::validate_options(&bad),
        Err(DynamicsError::BadRange { min, max, .. }) if (min, max) == (2.0, 1.0)
    ));
}

// ---------------------------------------------------------------------------------------------
// Scheduled inputs.

/// A delta_HT doublet (+0.05 rad from 0.5 s, -0.05 rad from 0.7 s, trim from 0.9 s) about the
/// thesis level trim is applied at exactly the control ticks k = 50..70 and 70..90 (10 ms
/// control), held in between (the run equals one with a hand-written zero-order-hold
/// controller), and pitches the nose down first (positive delta_HT: nose-down moment, thesis
/// sign convention).
#[test]
fn analytic_schedule_doublet_on_delta_ht_at_the_control_ticks() {
    let ac = thesis_aircraft();
    let (s0, trim) = level_trim_state(100.0);
    let amp = 0.05;
    let mut schedule = Schedule::doublet(
        trim,
        Doublet {
            channel: Channel::DeltaHt,
            start_s: 0.5,
            width_s: 0.2,
            amplitude: amp,
        },
    )
    .unwrap();
    let o = SimOptions {
        duration_s: 1.2,
        ..Default::default()
    };
    let rec = simulate(&ac, &s0, &mut schedule, &o).unwrap();
    assert_eq!(rec.samples.len(), 121);
    for (k, s) in rec.samples.iter().enumerate().take(120) {
        let want = match k {
            50..70 => trim.surfaces.delta_ht_rad + amp,
            70..90 => trim.surfaces.delta_ht_rad - amp,
            _ => trim.surfaces.delta_ht_rad,
        };
        assert_eq!(
            s.controls.surfaces.delta_ht_rad, want,
            "tick {k}, t {}",
            s.t_s
        );
        assert_eq!(s.controls.surfaces.delta_s_rad, trim.surfaces.delta_s_rad);
        assert_eq!(s.controls.surfaces.delta_vt_rad, trim.surfaces.delta_vt_rad);
        assert_eq!(s.controls.thrust_n, trim.thrust_n);
    }
    // The same inputs from a closure controller: the same run, bit for bit.
    let by_hand = simulate(
        &ac,
        &s0,
        &mut |t: f64, _: &State, _: &mav_dynamics::Outputs| {
            let k = (t / 0.01).round() as i64;
            let mut c = trim;
            c.surfaces.delta_ht_rad += match k {
                50..70 => amp,
                70..90 => -amp,
                _ => 0.0,
            };
            ControlAction::Hold(c)
        },
        &o,
    )
    .unwrap();
    assert_eq!(rec, by_hand);
    // Trim holds q ~ 0 until 0.5 s; the positive half pitches the nose down.
    let q = |k: usize| rec.samples[k].state.rates_body.y();
    assert!(q(50).abs() < 1e-4, "q(0.5) = {}", q(50));
    assert!(q(60) < -1e-3, "q(0.6) = {}", q(60));
}

/// Piecewise-linear interpolation, holds outside the points, jumps at repeated times, and the
/// validation errors carry the offending point.
#[test]
fn analytic_schedule_linear_and_its_bad_input() {
    let c = |t: f64, ht: f64| Controls {
        thrust_n: t,
        surfaces: Surfaces {
            delta_ht_rad: ht,
            ..Default::default()
        },
    };
    let s = Schedule::new(
        [(1.0, c(1.0, 0.0)), (3.0, c(2.0, 0.1)), (3.0, c(0.0, 0.0))],
        Interpolation::Linear,
    )
    .unwrap();
    assert_eq!(s.at(0.0), c(1.0, 0.0));
    assert!((s.at(2.0).thrust_n - 1.5).abs() < 1e-15);
    assert!((s.at(2.5).surfaces.delta_ht_rad - 0.075).abs() < 1e-15);
    assert_eq!(s.at(3.0), c(0.0, 0.0)); // the later of two points at 3 s applies from 3 s
    assert_eq!(s.at(10.0), c(0.0, 0.0));
    let step = Schedule::new(
        [(1.0, c(1.0, 0.0)), (3.0, c(2.0, 0.1))],
        Interpolation::Step,
    )
    .unwrap();
    assert_eq!(step.at(2.999), c(1.0, 0.0));
    assert_eq!(step.at(3.0), c(2.0, 0.1));
    assert!(matches!(
        Schedule::new([(1.0, c(1.0, 0.0)), (0.5, c(1.0, 0.0))], Interpolation::Step),
        Err(DynamicsError::BadSchedule { index: 1, time_s, .. }) if time_s == 0.5
    ));
    assert!(matches!(
        Schedule::new([(f64::NAN, c(1.0, 0.0))], Interpolation::Step),
        Err(DynamicsError::BadSchedule { index: 0, .. })
    ));
    assert!(matches!(
        Schedule::new([(0.0, c(1.0, 0.0)), (1.0, c(1.0, f64::INFINITY))], Interpolation::Linear),
        Err(DynamicsError::BadSchedule { index: 1, value, .. }) if value == f64::INFINITY
    ));
    assert!(matches!(
        Schedule::new([], Interpolation::Step),
        Err(DynamicsError::BadSchedule { .. })
    ));
    assert!(matches!(
        Schedule::doublet(
            c(0.0, 0.0),
            Doublet {
                channel: Channel::DeltaHt,
                start_s: 0.0,
                width_s: -1.0,
                amplitude: 0.1,
            },
        ),
        Err(DynamicsError::BadParameter { value, .. }) if value == -1.0
    ));
}

// ---------------------------------------------------------------------------------------------
// Inertia: bad input along the path a mav-dynamics user takes (vehicle description ->
// mav_aero::Vehicle -> Aircraft::new). The validation lives in mav-aero's Inertia::new
// (crates/mav-aero/src/vehicle.rs), run by MassProperties' deserialiser; Aircraft::new takes
// the validated MassProperties, so a bad tensor never reaches the 6-DOF model.

/// The thesis vehicle description with its `[mass.inertia]` table replaced.
fn thesis_toml_with_inertia(ixx: f64, iyy: f64, izz: f64, ixz: f64) -> String {
    let text = mav_aero::thesis::THESIS_MAV_TOML;
    let start = text.find("[mass.inertia]").unwrap();
    let end = start + text[start..].find("\n[").unwrap();
    format!(
        "{}[mass.inertia]\nixx_kgm2 = {ixx:?}\niyy_kgm2 = {iyy:?}\nizz_kgm2 = {izz:?}\nixz_kgm2 = {ixz:?}\n{}",
        &text[..start],
        &text[end..]
    )
}

fn aircraft_from_toml(
    text: &str,
) -> Result<Aircraft<mav_aero::ComponentBuildUp, Calm, ConstantDensity>, mav_aero::AeroError> {
    let v = mav_aero::Vehicle::from_toml_str(text)?;
    Ok(Aircraft::new(
        v.aero,
        v.mass,
        Calm,
        ConstantDensity::SEA_LEVEL,
    ))
}

#[test]
fn bad_input_inertia_in_the_vehicle_description_is_an_error_with_the_values() {
    // The unmodified description builds (thesis preset values, Ixx 0.00154, Iyy 0.0044,
    // Izz 0.00569, Ixz 0).
    let good = thesis_toml_with_inertia(0.00154, 0.0044, 0.00569, 0.0);
    let ac = aircraft_from_toml(&good).unwrap();
    assert_eq!(ac.mass().inertia().ixx(), 0.00154);
    // Not positive definite: Ixx Izz = 1e-4 <= Ixz^2 = 2.25e-4.
    let err = aircraft_from_toml(&thesis_toml_with_inertia(0.01, 0.01, 0.01, 0.015)).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("not positive definite"), "{msg}");
    assert!(msg.contains("ixx = 0.01, izz = 0.01, ixz = 0.015"), "{msg}");
    // Triangle inequality: Izz = 0.05 > Ixx + Iyy = 0.02.
    let err = aircraft_from_toml(&thesis_toml_with_inertia(0.01, 0.01, 0.05, 0.0)).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("triangle inequality"), "{msg}");
    assert!(msg.contains("0.05 > 0.02"), "{msg}");
    // Non-positive and non-finite moments name the field and the value.
    let err =
        aircraft_from_toml(&thesis_toml_with_inertia(-0.001, 0.0044, 0.00569, 0.0)).unwrap_err();
    assert!(
        err.to_string()
            .contains("inertia.ixx_kgm2 must be positive, got -0.001"),
        "{err}"
    );
    // The same errors, as typed variants, from the programmatic path (MassProperties::new).
    assert!(matches!(
        Inertia::new(0.01, 0.01, 0.01, 0.015),
        Err(mav_aero::AeroError::InertiaNotPositiveDefinite { ixx, izz, ixz, .. })
            if (ixx, izz, ixz) == (0.01, 0.01, 0.015)
    ));
    assert!(matches!(
        Inertia::new(0.01, 0.01, 0.05, 0.0),
        Err(mav_aero::AeroError::InertiaTriangleInequality { largest, sum_of_others, .. })
            if (largest - 0.05).abs() < 1e-15 && (sum_of_others - 0.02).abs() < 1e-15
    ));
}

// ---------------------------------------------------------------------------------------------
// Property tests.

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// State <-> vector round trip.
    #[test]
    fn prop_state_vector_round_trip(v in prop::array::uniform13(-50.0..50.0f64)) {
        let mut x = StateVector::from_column_slice(&v);
        let n = (x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]).sqrt();
        prop_assume!(n > 1e-3);
        for i in 6..10 { x[i] /= n; }
        let s = State::from_vector(&x);
        let y = s.to_vector();
        // q and -q are the same attitude; nalgebra keeps the sign given.
        prop_assert!((x - y).norm() < 1e-12);
    }

    /// The derivative is finite for every finite state in the aerodynamic envelope.
    #[test]
    fn prop_derivative_finite_in_envelope(v in 8.0..25.0f64, a in 0.0..0.34f64, b in -0.17..0.17f64,
                                     e in mav_frames::strategies::euler321(), rates in prop::array::uniform3(-2.0..2.0f64),
                                     dht in -0.3..0.3f64, dvt in -0.3..0.3f64, ds in 0.0..0.17f64, t in 0.0..5.0f64) {
        let ac = thesis_aircraft();
        let s = State {
            position_ned: Vec3::new(0.0, 0.0, -100.0),
            velocity_body: Vec3::new(v * a.cos() * b.cos(), v * b.sin(), v * a.sin() * b.cos()),
            attitude: Rot::from_euler(e),
            rates_body: Vec3::new(rates[0], rates[1], rates[2]),
        };
        let c = Controls { surfaces: Surfaces { delta_ht_rad: dht, delta_vt_rad: dvt, delta_s_rad: ds }, thrust_n: t };
        let dx = ac.derivative(0.0, &s.to_vector(), &c).unwrap();
        prop_assert!(dx.iter().all(|d| d.is_finite()));
    }
}
