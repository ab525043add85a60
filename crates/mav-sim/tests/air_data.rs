//! The flight computer's normal-load angle of attack (`mav_fcs::AlphaSource::Load`), fitted
//! through the thesis MAV's trims by `mav_sim::sitl::load_alpha_fit`.

use mav_sim::flights::thesis_aircraft;
use mav_sim::sitl::load_alpha_fit;

/// The line through the level trims at 12-20 m/s and the turns at 15 m/s holds every one of
/// them within 0.01 rad (a tenth of the alpha limiter's 0.05 rad stall margin), and predicts
/// trims it was not fitted to, a climb and a level trim between the fitted speeds, within
/// the same 0.01 rad: alpha from the accelerometer's normal reading and the airspeed alone.
#[test]
fn req_load_alpha_holds_the_trims_within_a_hundredth_of_a_radian() {
    use mav_trim::{Climb, Level, TrimCondition, TrimOptions, trim};
    let ac = thesis_aircraft();
    let fit = load_alpha_fit(&ac, 1.225).unwrap();
    println!("{fit:?}");
    assert_eq!(fit.points, 13);
    assert!(fit.max_residual_rad < 0.01, "{fit:?}");
    let c = fit.calibration;
    assert!(
        c.rad_per_load_per_pa > 0.0,
        "alpha grows with the load: {c:?}"
    );
    for cond in [
        TrimCondition::climb(Climb {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
            climb_rate_mps: 1.0,
        }),
        TrimCondition::level(Level {
            airspeed_mps: 16.5,
            altitude_m: 100.0,
        }),
    ] {
        let t = trim(&ac, &cond, &TrimOptions::default()).unwrap();
        // unaccelerated: the accelerometer reads −g along body "down", f_z = −g cos(phi) cos(theta)
        let e = t.state.euler();
        let f_z = -9.806_65 * e.roll_rad.cos() * e.pitch_rad.cos();
        let v = t.state.velocity_body.norm();
        let q = 0.5 * 1.225 * v * v;
        let alpha = c.alpha_at_zero_load_rad - c.rad_per_load_per_pa * f_z / q;
        assert!(
            (alpha - t.alpha_rad).abs() < 0.01,
            "{cond:?}: load alpha {alpha}, trim {}",
            t.alpha_rad
        );
    }
}

/// A density that is not positive is refused with its value.
#[test]
fn bad_input_load_alpha_density() {
    let ac = thesis_aircraft();
    for rho in [0.0, -1.0, f64::NAN] {
        let e = load_alpha_fit(&ac, rho).unwrap_err().to_string();
        assert!(e.contains("air density"), "{e}");
    }
}
