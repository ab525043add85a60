//! The preset's spin in hover (docs/vtol.md, "The preset's spin in hover"): the stators
//! saturated at their travel against the motor torque, the airframe spinning about body x (the
//! fan axis, vertical in hover); what damps the spin in the model, where it settles, and
//! whether the tilt-safe attitude controller holds the tilt while it spins.
//!
//! Every hand number is computed here from the documented coefficients (thesis eqs 3.1, 3.2,
//! 3.5, 3.7, 3.8, 3.12, 3.14; the strip-theory roll damping of App. B3; the preset's inferred
//! `k_Q`, `J`, `Ixx` and exit area, crates/mav-aero/data/thesis_mav.toml and docs/model.md),
//! never by calling the model.

use mav::control::{AttitudeController, AttitudeGains, Limits};
use mav::dynamics::environment::{Calm, ConstantDensity};
use mav::dynamics::simulation::{ControlAction, Recording, SimOptions, StopReason, simulate};
use mav::dynamics::{Aircraft, Controls, PlausibilityPolicy, State};
use mav::frames::{Body, Ned, Rot, Surfaces, Vec3};
use nalgebra::{Unit, UnitQuaternion, Vector3};

// The documented numbers (sources beside each).
/// Sea-level density, kg/m^3 (the thesis's ISA value).
const RHO: f64 = 1.225;
/// Gravity, m/s^2 (the thesis's).
const G: f64 = 9.81;
/// Mass, kg (docs/model.md, reconstructed from Tables 4.2/4.3 and eq 3.36).
const MASS: f64 = 0.4587;
/// Roll inertia, kg m^2 (docs/model.md, from L_dS of Table 4.3).
const IXX: f64 = 0.00154;
/// Wing area, m^2, and span, m (thesis ch.3 sec.2.1).
const S: f64 = 0.076;
const B: f64 = 0.43;
/// Duct exit area, m^2: pi (0.1 m)^2 (docs/model.md).
const AREA: f64 = std::f64::consts::PI * 0.01;
/// Motor torque per thrust, m (docs/model.md, from the roll balance of Table 3.1's trims).
const K_Q: f64 = 0.017491;
/// Stator roll slope |C_l,dS|, 1/rad (thesis eq 3.12).
const CL_DS: f64 = 0.0425;
/// The stators' travel, rad (thesis Table A.4: 10 deg).
const DS_MAX: f64 = 0.174533;
/// Strip integral J = int c y^2 dy, m^4 (docs/model.md, from L_p of eq 4.30).
const J_STRIP: f64 = 4.98e-4;
/// Lift slope and drag of the wing-body at zero incidence (thesis eqs 3.1, 3.2).
const CL_ALPHA: f64 = 2.3565;
const CD_0: f64 = 0.034;
/// Drag in the fan's flow at zero tail deflection and the stators at `DS_MAX`: both tails'
/// 0.0087 (eqs 3.5, 3.7) and the stators' 0.0371 + 0.2557 d_S^2 (eq 3.8).
fn duct_drag_coefficient() -> f64 {
    2.0 * 0.0087 + 0.0371 + 0.2557 * DS_MAX * DS_MAX
}

/// The net roll moment with the stators at the travel, N m: `k_Q T - |C_l,dS| d_S q_exit S b`
/// (the motor torque less the stators' eq 3.12 moment in the exit flow).
fn net_roll_moment(thrust_n: f64, q_exit_pa: f64) -> f64 {
    K_Q * thrust_n - CL_DS * DS_MAX * q_exit_pa * S * B
}

/// The hover thrust with the stators at the travel (hand): the axial balance at V = 0,
/// `T - q_exit S C_D,duct = m g` with `q_exit = T / (2 A)` (docs/vtol.md, "Hover, closed form").
fn hover_thrust_saturated() -> f64 {
    MASS * G / (1.0 - S / (2.0 * AREA) * duct_drag_coefficient())
}

/// The upright climb (hand) at thrust `t` with the stators at the travel, alpha = 0: the climb
/// speed from `T - q_exit S C_D,duct - qbar S C_D(0) = m g`, `q_exit = rho (V + v_i)^2 / 2`,
/// `v_i = sqrt(T / (rho A))` (eq 3.14), by bisection; then the spin where the net roll moment
/// meets the strip-theory damping `rho V J (C_La + C_D) p` (App. B3, alpha = 0), its local time
/// constant `Ixx / (rho V J (C_La + C_D))`, and the climb's own time constant
/// `m / (d drag / d V)`. Returns `(V, p, tau_spin, tau_climb)`.
fn climb_hand(t: f64) -> (f64, f64, f64, f64) {
    let vi = (t / (RHO * AREA)).sqrt();
    let cd = duct_drag_coefficient();
    let excess = |v: f64| {
        t - 0.5 * RHO * (v + vi).powi(2) * S * cd - 0.5 * RHO * v * v * S * CD_0 - MASS * G
    };
    let (mut lo, mut hi) = (0.0, 50.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v = 0.5 * (lo + hi);
    let damping = RHO * v * J_STRIP * (CL_ALPHA + CD_0);
    let p = net_roll_moment(t, 0.5 * RHO * (v + vi).powi(2)) / damping;
    let drag_slope = RHO * S * ((v + vi) * cd + v * CD_0);
    (v, p, IXX / damping, MASS / drag_slope)
}

fn preset() -> Aircraft<mav::aero::ComponentBuildUp, Calm, ConstantDensity> {
    let v = mav::aero::thesis::thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

/// Upright (pitch 90 deg, body x up), heading north, at 100 m, at rest.
fn upright_at_rest() -> State {
    State {
        position_ned: Vec3::new(0.0, 0.0, -100.0),
        velocity_body: Vec3::new(0.0, 0.0, 0.0),
        attitude: Rot::from_quaternion(UnitQuaternion::from_axis_angle(
            &Vector3::y_axis(),
            std::f64::consts::FRAC_PI_2,
        )),
        rates_body: Vec3::new(0.0, 0.0, 0.0),
    }
}

/// The stators at the travel against the motor torque (eq 3.12's negative slope: a positive
/// deflection rolls negative), the tails neutral.
fn saturated(thrust_n: f64) -> Controls {
    Controls {
        thrust_n,
        surfaces: Surfaces {
            delta_s_rad: DS_MAX,
            delta_ht_rad: 0.0,
            delta_vt_rad: 0.0,
        },
    }
}

/// Angle of body x from the vertical, rad.
fn tilt(s: &State) -> f64 {
    (-(s.attitude.dcm()[(2, 0)])).clamp(-1.0, 1.0).acos()
}

/// The tilt-only reference: the attitude itself, turned the shortest way so that its body x
/// points up. The error `q⁻¹ ⊗ q_ref` is then a rotation about an axis normal to body x (no
/// x component): the controller corrects the tilt and leaves the spin angle free.
fn tilt_only_reference(attitude: &Rot<Body, Ned>) -> Rot<Body, Ned> {
    let x = *attitude * Vec3::<Body>::new(1.0, 0.0, 0.0);
    let up = Vec3::<Ned>::new(0.0, 0.0, -1.0);
    let u = x.cross(&up);
    Rot::<Ned, Ned>::from_wxyz(1.0 + x.dot(&up), u.x(), u.y(), u.z()) * *attitude
}

/// A flight of the preset under the tilt-safe attitude controller (rate loop 20 1/s, attitude
/// 5 1/s, 1 rad/s: as tests/vtol_hover.rs) on the tilt-only reference, the stators trimmed at
/// their travel (their increments within the preset's ±0.1745 rad, so the rate loop's x demand,
/// against the spin, keeps them there), the tails within ±0.349 rad (Table A.3), from upright
/// tilted `tilt0` rad about an axis between body y and z, spinning at `p0` rad/s. Thrust:
/// `thrust_n` held, or with `hold_altitude` a climb-rate loop (2 and 2 1/s) about it, within
/// the preset's 6 N (A6).
fn fly(thrust_n: f64, hold_altitude: bool, duration_s: f64, tilt0: f64, p0: f64) -> Recording {
    let ac = preset();
    let i = ac.mass().inertia();
    let j = [i.ixx(), i.iyy(), i.izz()];
    let mut start = upright_at_rest();
    let trim = saturated(thrust_n);
    let power = mav::sim::vtol::control_power(&ac, &start, &trim).unwrap();
    let attitude =
        AttitudeController::new(AttitudeGains::uniform(20.0, 4.0, 1.0).unwrap(), j).unwrap();
    let lim = |trim: f64, lo: f64, hi: f64| Limits::new(lo - trim, hi - trim).unwrap();
    let limits = [
        lim(DS_MAX, -DS_MAX, DS_MAX),
        lim(0.0, -0.349066, 0.349066),
        lim(0.0, -0.349066, 0.349066),
    ];
    let axis = Unit::new_normalize(Vector3::new(0.0, 1.0, 1.0));
    start.attitude = Rot::from_quaternion(
        *start.attitude.quaternion() * UnitQuaternion::from_axis_angle(&axis, tilt0),
    );
    start.rates_body = Vec3::new(p0, 0.0, 0.0);
    let h0 = start.altitude_m();
    let mut controller = |_t: f64, s: &State, _o: &mav::dynamics::Outputs| {
        let w = s.rates_body;
        let reference = tilt_only_reference(&s.attitude);
        let m = attitude.moment(&s.attitude, &reference, [w.x(), w.y(), w.z()]);
        let d = AttitudeController::surfaces(m, power, limits).unwrap();
        let thrust = if hold_altitude {
            let up_share = (-(s.attitude.dcm()[(2, 0)])).max(0.3);
            let a_up = 2.0 * (h0 - s.altitude_m()) + 2.0 * s.velocity_ned().down();
            ((thrust_n + MASS * a_up) / up_share).clamp(0.0, 6.0)
        } else {
            thrust_n
        };
        ControlAction::Hold(Controls {
            thrust_n: thrust,
            surfaces: Surfaces {
                delta_s_rad: DS_MAX + d.delta_s_rad,
                delta_ht_rad: d.delta_ht_rad,
                delta_vt_rad: d.delta_vt_rad,
            },
        })
    };
    let mut options = SimOptions {
        duration_s,
        physics_dt_s: 0.0005,
        control_dt_s: 0.002,
        ground_altitude_m: None,
        ..Default::default()
    };
    // The spin passes the 100 rad/s plausibility limit in hover: recorded, not refused.
    options.plausibility = options.plausibility.with_policy(PlausibilityPolicy::Warn);
    let rec = simulate(&ac, &start, &mut controller, &options).unwrap();
    assert_eq!(rec.stop, StopReason::Time);
    rec
}

/// The largest `f(sample)` over the samples from `from_s` on.
fn largest(rec: &Recording, from_s: f64, f: impl Fn(&mav::dynamics::RecordedSample) -> f64) -> f64 {
    rec.samples
        .iter()
        .filter(|x| x.t_s >= from_s)
        .map(f)
        .fold(0.0, f64::max)
}

/// Closed form (docs/vtol.md, "The preset's spin in hover"): in hover (V = 0) nothing in the
/// model damps the roll rate p. The strip-theory damping (App. B3) scales with the free-stream
/// V, the wing-body moments with `qbar`, both zero; the tails' rate terms take q and r only;
/// the stators' moment (eq 3.12) has no rate term. With the stators at the travel and the thrust
/// at the hover thrust this deflection needs (hand: 4.867 N, inside the preset's 6 N, not the
/// 6.077 N of the 0.79 rad trim), the altitude holds and the net moment
/// `T (k_Q - |C_l,dS| d_S S b / (2 A))` spins the airframe up at a constant
/// `p' = 43.08 rad/s^2`, without end: no settled rate, no time constant.
/// Tolerances: the flight is a linear ramp, which RK4 follows exactly, so 1e-7 relative on p
/// (the stored exit area's 8 figures); the thrust is the hand value to the printed coefficients, so the
/// altitude within 1 um over 2 s (a 1e-3 N error would move it 4 mm).
#[test]
fn analytic_preset_hover_with_saturated_stators_spins_up_undamped() {
    let ac = preset();
    let t_hover = hover_thrust_saturated();
    let p_dot = t_hover * (K_Q - CL_DS * DS_MAX * S * B / (2.0 * AREA)) / IXX;
    let c = saturated(t_hover);
    let start = upright_at_rest();
    let rec = simulate(
        &ac,
        &start,
        &mut |_t: f64, _s: &State, _o: &mav::dynamics::Outputs| ControlAction::Hold(c),
        &SimOptions {
            duration_s: 2.0,
            physics_dt_s: 0.001,
            ground_altitude_m: None,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(rec.stop, StopReason::Time);
    let mut worst = 0.0f64;
    for x in &rec.samples {
        let p = x.state.rates_body.x();
        worst = worst.max((p - p_dot * x.t_s).abs() / (p_dot * x.t_s.max(0.01)));
    }
    let end = &rec.final_state;
    let climb = end.altitude_m() - start.altitude_m();
    eprintln!(
        "preset in hover, stators at their 0.1745 rad travel, thrust {t_hover:.4} N (the hover thrust at that deflection): \
         the spin grows at {p_dot:.3} rad/s^2 (hand) without settling: {:.2} rad/s ({:.2} rev/s) after 2 s, \
         largest departure from the ramp {worst:.1e} of it; altitude change {climb:.1e} m, tilt {:.1e} rad",
        end.rates_body.x(),
        end.rates_body.x() / std::f64::consts::TAU,
        tilt(end)
    );
    assert!((p_dot - 43.08).abs() < 0.01, "{p_dot}"); // the hand figure docs/vtol.md prints
    // the preset stores the exit area to 8 figures (0.031415927), the hand value is pi/100
    assert!(worst < 1e-7, "{worst}");
    assert!(climb.abs() < 1e-6, "{climb} m");
    assert!(tilt(end) < 1e-9);
}

/// Closed form (docs/vtol.md, "The preset's spin in hover"): at the 0.79 rad trim's thrust,
/// 6.077 N, and at the preset's 6 N, the stators at the travel drag less than at 0.79 rad, so
/// the vehicle does not hover but climbs; the free-stream V brings in the strip-theory roll
/// damping `rho V J (C_La + C_D) p` (App. B3) and the spin settles where it meets the net
/// moment. The attitude controller on the tilt-only reference keeps it upright (open loop the
/// climb tips over after about 8 s). Hand (`climb_hand`): 9.65 m/s and 2.344 rad/s at
/// 6.077 N, 9.23 m/s and 2.597 rad/s at 6 N. Tolerances: the hand balance leaves out the
/// wing's lift at zero incidence (C_L(0) = 0.0492, eq 3.1), which, turning with the body, holds
/// a crossflow of about 0.13 m/s (0.8 deg of incidence and sideslip) and through C_l(beta)
/// (eq 3.10) and the tail drags moves the spin by 1-1.5 %: 3 % on the spin, 1 % on the climb
/// speed; both far below what a wrong damping law would do (the fan's exit speed, 22 m/s, in
/// place of V would cut the spin by 2.3 times).
#[test]
fn analytic_preset_climb_spin_settles_at_the_strip_damping_balance() {
    for thrust in [6.0773, 6.0] {
        let (v, p, tau_spin, tau_climb) = climb_hand(thrust);
        let rec = fly(thrust, false, 30.0, 0.15, 0.0);
        let end = &rec.final_state;
        let at_25 = rec
            .samples
            .iter()
            .find(|x| x.t_s >= 25.0)
            .unwrap()
            .state
            .rates_body
            .x();
        let (mut peak, mut t_peak) = (0.0, 0.0);
        for x in &rec.samples {
            if x.state.rates_body.x() > peak {
                peak = x.state.rates_body.x();
                t_peak = x.t_s;
            }
        }
        let p_end = end.rates_body.x();
        let t_settle = rec
            .samples
            .iter()
            .rev()
            .find(|x| (x.state.rates_body.x() - p_end).abs() > 0.05 * p_end)
            .map_or(0.0, |x| x.t_s);
        let tilt_after = largest(&rec, 2.0, |x| tilt(&x.state));
        eprintln!(
            "preset at {thrust} N, stators at the travel, tilt held upright: climbs at {:.3} m/s (hand {v:.3}); \
             spin settles at {p_end:.4} rad/s = {:.4} rev/s (hand {p:.4} rad/s, {:+.2} %), \
             peak {peak:.2} rad/s at {t_peak:.2} s before the climb's speed damps it, within 5 % from {t_settle:.1} s; \
             local spin time constant {tau_spin:.3} s (hand), the climb's {tau_climb:.2} s (hand) sets the settling; \
             tilt at most {tilt_after:.4} rad after 2 s",
            end.velocity_body.x(),
            p_end / std::f64::consts::TAU,
            100.0 * (p_end / p - 1.0)
        );
        assert!((p_end / p - 1.0).abs() < 0.03, "{p_end} vs {p}");
        assert!((end.velocity_body.x() / v - 1.0).abs() < 0.01);
        assert!(
            (p_end - at_25).abs() < 1e-3 * p_end,
            "not settled: {at_25} {p_end}"
        );
        assert!(tilt_after < 0.01, "{tilt_after}");
    }
}

/// Requirement (docs/vtol.md, "The preset's spin in hover"): on the preset's limits (stators
/// ±0.1745 rad, thrust to 6 N) the tilt-safe attitude controller on the tilt-only reference,
/// with a climb-rate loop about the saturated-stator hover thrust, brings a 0.15 rad tilt back
/// and holds the tilt within 0.02 rad from 2 s to 8 s, the altitude within 0.3 m (the hover
/// requirement of tests/vtol_hover.rs), while the spin, undamped, passes 300 rad/s: the tilt
/// is held, the spin is not.
#[test]
fn req_preset_hover_holds_the_tilt_while_the_spin_grows() {
    let rec = fly(hover_thrust_saturated(), true, 8.0, 0.15, 0.0);
    let h0 = rec.samples[0].state.altitude_m();
    let tilt_after = largest(&rec, 2.0, |x| tilt(&x.state));
    let altitude = largest(&rec, 0.0, |x| (x.state.altitude_m() - h0).abs());
    let tail = |x: &mav::dynamics::simulation::RecordedSample| {
        let s = x.controls.surfaces;
        s.delta_ht_rad.abs().max(s.delta_vt_rad.abs())
    };
    let tails = largest(&rec, 2.0, tail);
    let tails_all = largest(&rec, 0.0, tail);
    let stator_low = rec
        .samples
        .iter()
        .filter(|x| x.t_s < rec.final_time_s) // the last sample carries no command
        .map(|x| x.controls.surfaces.delta_s_rad)
        .fold(f64::INFINITY, f64::min);
    // the gyroscopic moment omega x (J omega) across the spin axis, N m (the controller's feed-forward)
    let ac = preset();
    let i = ac.mass().inertia();
    let gyro = largest(&rec, 2.0, |x| {
        let w = x.state.rates_body;
        let (p, q, r) = (w.x(), w.y(), w.z());
        (r * p * (i.ixx() - i.izz())).hypot(p * q * (i.iyy() - i.ixx()))
    });
    let p_end = rec.final_state.rates_body.x();
    let e = rec.final_state.position_ned;
    eprintln!(
        "preset hover on its limits, tilt-only attitude control from a 0.15 rad tilt: tilt within {tilt_after:.4} rad from 2 s to 8 s, \
         altitude within {altitude:.4} m; spin {p_end:.1} rad/s ({:.1} rev/s) at 8 s and growing; stators at {stator_low:.4} rad or more \
         (saturated against the spin throughout); tails at most {tails_all:.3} rad while recovering, {tails:.4} rad after 2 s \
         (modulated at the spin frequency); gyroscopic moment across the spin axis at most {gyro:.4} N m after 2 s; drifted {:.2} m",
        p_end / std::f64::consts::TAU,
        e.north().hypot(e.east())
    );
    assert!(tilt_after < 0.02, "{tilt_after} rad");
    assert!(altitude < 0.3, "{altitude} m");
    assert!(p_end > 300.0, "{p_end} rad/s");
    assert!(stator_low >= DS_MAX - 1e-9, "{stator_low}");
}

/// Requirement, as a documented limitation (docs/vtol.md, "The preset's spin in hover"): the
/// controller's rate loop (20 1/s) acts in body axes, where a tilt error rotates at the spin
/// rate; above about 20 rad/s it cannot follow, and the tilt authority falls roughly as
/// `20 / p`. The same 0.15 rad tilt, met when the airframe already spins at 30 rad/s, is down to
/// below 0.06 rad after 3 s; met at 100 rad/s it is still above 0.1 rad after 3 s (from rest,
/// above, it is gone within 2 s).
#[test]
fn req_preset_tilt_recovery_slows_with_the_spin() {
    let t = hover_thrust_saturated();
    let slow = fly(t, true, 3.0, 0.15, 30.0);
    let fast = fly(t, true, 3.0, 0.15, 100.0);
    let (ts, tf) = (tilt(&slow.final_state), tilt(&fast.final_state));
    eprintln!(
        "a 0.15 rad tilt in hover on the preset: {ts:.4} rad left after 3 s when met spinning at 30 rad/s, \
         {tf:.4} rad when met at 100 rad/s (the rate loop, 20 1/s in body axes, cannot follow an error turning at the spin rate)"
    );
    assert!(ts < 0.06, "{ts}");
    assert!(tf > 0.1, "{tf}");
}
