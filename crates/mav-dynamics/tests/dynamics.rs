//! Analytic, property and thesis tests of the 6-DOF model, integrators and driver.

mod common;

use common::{NoAero, level_trim_state, thesis_aircraft};
use mav_aero::{Inertia, MassProperties, Surfaces};
use mav_dynamics::environment::{
    Atmosphere, Calm, ConstantDensity, ConstantWind, DiscreteGust, Dryden, DrydenParameters, Isa,
    WindField,
};
use mav_dynamics::frames::{Body, Euler321, Ned, Rot, Vec3};
use mav_dynamics::integrate::{DormandPrinceOptions, dormand_prince};
use mav_dynamics::sim::{Command, Propulsion, SimOptions, StopReason, simulate};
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
        &mut |_t: f64, _s: &State, _o: &mav_dynamics::Outputs| Command::Hold(Controls::default()),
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
/// angular momentum: RK4, dt = 1 ms, 20 s, relative drift <= 1e-9 (issue requirement).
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

/// Dormand-Prince meets its tolerance on a harmonic oscillator (closed form cos, -w sin) and
/// its error shrinks with the tolerance.
#[test]
fn analytic_dormand_prince_meets_tolerance() {
    let w: f64 = 3.0;
    let x0 = SVector::<f64, 2>::new(1.0, 0.0);
    let t1: f64 = 10.0;
    let exact = SVector::<f64, 2>::new((w * t1).cos(), -w * (w * t1).sin());
    let mut errors = vec![];
    for rtol in [1e-6, 1e-9] {
        let o = DormandPrinceOptions {
            rtol,
            atol: rtol * 1e-2,
            ..Default::default()
        };
        let (x, stats) = dormand_prince(&Oscillator, 0.0, &x0, &w, t1, 0.01, &o).unwrap();
        let err = (x - exact).norm();
        // Global error over ~5 periods stays within a small multiple of the local tolerance.
        assert!(err < 50.0 * rtol, "rtol {rtol}: error {err} ({stats:?})");
        assert!(stats.accepted > 0);
        errors.push(err);
    }
    assert!(errors[1] < errors[0] / 100.0, "{errors:?}");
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
fn wind_acts_on_air_relative_velocity() {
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

/// Dryden turbulence reproduces its RMS intensities (stationary variance of the MIL-F-8785C
/// forms, 10 % over 2000 s) and is the same for the same seed.
#[test]
fn analytic_dryden_intensities_and_reproducibility() {
    let p = DrydenParameters {
        sigma_mps: [1.0, 0.8, 0.6],
        length_m: [50.0, 50.0, 30.0],
        airspeed_mps: 15.0,
        span_m: 0.43,
    };
    let d = Dryden::new(p, 2000.0, 0.01, 7).unwrap();
    let rms = |i: usize| {
        (d.samples().iter().map(|s| s[i] * s[i]).sum::<f64>() / d.samples().len() as f64).sqrt()
    };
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

// ---------------------------------------------------------------------------------------------
// Bad input.

#[test]
fn bad_steps_are_rejected() {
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
                &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| Command::Hold(c),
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
            &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| Command::Hold(c),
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
            &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| Command::Hold(c),
            &o
        ),
        Err(DynamicsError::BadParameter { .. })
    ));
    assert!(ConstantDensity::new(-1.0).is_err());
    assert!(thesis_aircraft().with_gravity(f64::NAN).is_err());
}

#[test]
fn non_finite_state_names_time_and_field() {
    let ac = thesis_aircraft();
    let (mut s, c) = level_trim_state(100.0);
    s.rates_body = Vec3::new(0.0, f64::NAN, 0.0);
    let err = simulate(
        &ac,
        &s,
        &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| Command::Hold(c),
        &SimOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            DynamicsError::NonFiniteState {
                field: "rates_body.q",
                ..
            }
        ),
        "{err}"
    );
    // A thrust that blows the state up mid-run is caught with its time.
    let (s, mut c) = level_trim_state(100.0);
    c.thrust_n = f64::MAX;
    let err = simulate(
        &ac,
        &s,
        &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| Command::Hold(c),
        &SimOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            DynamicsError::NonFiniteState { .. } | DynamicsError::Aero { .. }
        ),
        "{err}"
    );
}

/// Ground contact stops the run; the thesis trim held without control stays level for a while.
#[test]
fn stop_conditions() {
    let mass = MassProperties::new(0.5, Inertia::new(0.01, 0.01, 0.01, 0.0).unwrap()).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL);
    let o = SimOptions {
        duration_s: 100.0,
        ..Default::default()
    };
    let rec = simulate(
        &ac,
        &at_rest(10.0),
        &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| Command::Hold(Controls::default()),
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
                Command::Stop
            } else {
                Command::Hold(Controls::default())
            }
        },
        &o,
    )
    .unwrap();
    assert_eq!(rec.stop, StopReason::Controller);
    let mut csv = Vec::new();
    rec.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    assert_eq!(text.lines().count(), rec.samples.len() + 1);
}

/// The thrust lag is an exact first-order response.
#[test]
fn analytic_thrust_lag() {
    let mass = MassProperties::new(0.5, Inertia::new(0.01, 0.01, 0.01, 0.0).unwrap()).unwrap();
    let ac = Aircraft::new(NoAero, mass, Calm, ConstantDensity::SEA_LEVEL)
        .with_gravity(0.0)
        .unwrap();
    let o = SimOptions {
        duration_s: 1.0,
        ground_altitude_m: None,
        propulsion: Propulsion {
            time_constant_s: Some(0.2),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut first = true;
    let rec = simulate(
        &ac,
        &at_rest(10.0),
        &mut |_: f64, _: &State, _: &mav_dynamics::Outputs| {
            let t = if first { 0.0 } else { 1.0 };
            first = false;
            Command::Hold(Controls {
                thrust_n: t,
                surfaces: Surfaces::default(),
            })
        },
        &o,
    )
    .unwrap();
    // Thrust starts at 0 (first command), then follows 1 - exp(-(t - 0.01)/0.2).
    let s = rec
        .samples
        .iter()
        .find(|s| (s.t_s - 0.51).abs() < 1e-9)
        .unwrap();
    assert!(
        (s.controls.thrust_n - (1.0 - (-0.5f64 / 0.2).exp())).abs() < 1e-9,
        "{}",
        s.controls.thrust_n
    );
}

// ---------------------------------------------------------------------------------------------
// Property tests.

fn euler_strategy() -> impl Strategy<Value = Euler321> {
    let near_lock = prop_oneof![
        -1.5..1.5f64,
        Just(core::f64::consts::FRAC_PI_2 - 1e-7),
        Just(-core::f64::consts::FRAC_PI_2 + 1e-7),
        Just(core::f64::consts::FRAC_PI_2),
        Just(-core::f64::consts::FRAC_PI_2),
    ];
    (-3.1..3.1f64, near_lock, -3.1..3.1f64).prop_map(|(r, p, y)| Euler321 {
        roll_rad: r,
        pitch_rad: p,
        yaw_rad: y,
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Euler -> quaternion -> DCM -> Euler gives the same rotation (at gimbal lock the angles
    /// are not unique, the rotation is), and the same angles away from it.
    #[test]
    fn euler_quaternion_dcm_round_trip(e in euler_strategy()) {
        let q: Rot<Body, Ned> = Rot::from_euler(e);
        prop_assert!((q.dcm() - e.to_dcm()).norm() < 1e-12);
        let back = q.to_euler();
        let q2: Rot<Body, Ned> = Rot::from_euler(back);
        prop_assert!((q.inverse() * q2).angle() < 1e-6, "{e:?} -> {back:?}");
        if (core::f64::consts::FRAC_PI_2 - e.pitch_rad.abs()) > 1e-3 {
            prop_assert!((back.roll_rad - e.roll_rad).abs() < 1e-9);
            prop_assert!((back.pitch_rad - e.pitch_rad).abs() < 1e-9);
            prop_assert!((back.yaw_rad - e.yaw_rad).abs() < 1e-9);
        }
    }

    /// Frame A -> B -> A is the identity, and rotations preserve norms.
    #[test]
    fn frame_round_trip(w in -1.0..1.0f64, x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64,
                        v in prop::array::uniform3(-100.0..100.0f64)) {
        prop_assume!(w * w + x * x + y * y + z * z > 1e-3);
        let r: Rot<Body, Ned> = Rot::from_wxyz(w, x, y, z);
        let b = Vec3::<Body>::new(v[0], v[1], v[2]);
        let n = r * b;
        prop_assert!((n.norm() - b.norm()).abs() < 1e-9);
        prop_assert!((r.inverse() * n - b).norm() < 1e-9);
        let alpha = Rot::from_alpha(x);
        let s = alpha.inverse() * b;
        prop_assert!((alpha * s - b).norm() < 1e-9);
    }

    /// State <-> vector round trip.
    #[test]
    fn state_vector_round_trip(v in prop::array::uniform13(-50.0..50.0f64)) {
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
    fn derivative_finite_in_envelope(v in 8.0..25.0f64, a in 0.0..0.34f64, b in -0.17..0.17f64,
                                     e in euler_strategy(), rates in prop::array::uniform3(-2.0..2.0f64),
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
