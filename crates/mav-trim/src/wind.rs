//! Trim in a constant wind: the still-air trim of the air-relative condition, moved into the
//! air mass and, for straight flight, turned to crab along a course over the ground.
//!
//! ```text
//! wind w (NED, the velocity of the air over the ground), ground velocity v_g = v_a + w
//! vertical:  h_dot over ground = h_dot through the air - w_D
//!            (a downdraft w_D > 0 asks w_D more climb through the air)
//! crab:      the air-relative track chi_a solves  V_h sin(chi_a - chi) = -w_perp,
//!            V_h the horizontal airspeed, w_perp = -w_N sin(chi) + w_E cos(chi)
//!            (the wind across the course chi, positive from the left); crab = chi_a - chi
//! ```
//! A constant wind does not change the air-relative dynamics, so the still-air trim flown
//! in the moving air mass is a steady state of the 6-DOF model in that wind: same attitude,
//! same air-relative velocity, the ground velocity shifted by the wind. A *turn* in a
//! horizontal wind has no steady state over the ground (the ground speed varies around the
//! circle); [`trim_in_wind`] gives the still-air turn moved into the air mass, which is
//! steady relative to the air.

use mav_aero::AeroModel;
use mav_dynamics::environment::{Atmosphere, Calm};
use mav_dynamics::frames::{Ned, Rot, Vec3};
use mav_dynamics::{Aircraft, State};

use crate::solver::{TrimCondition, TrimError, TrimOptions, TrimPoint, trim};

/// The trim `state` moved into a constant wind: same attitude and air-relative velocity, the
/// ground velocity shifted by the wind (so the flight starts trimmed in the air mass).
#[must_use]
pub fn trimmed_in_wind(state: &State, wind_ned: Vec3<Ned>) -> State {
    let mut s = *state;
    s.velocity_body = state.velocity_body + state.attitude.inverse() * wind_ned;
    s
}

/// A straight-flight trim `state` (solved in still air) turned about the vertical and moved
/// into a constant wind so that its ground track is `course_rad` (see the
/// module docs for the crab angle).
///
/// # Errors
/// [`TrimError::InvalidCondition`] for a non-finite course or wind;
/// [`TrimError::CrosswindTooStrong`] for a crosswind at least as fast as the horizontal
/// airspeed (no heading holds the course); [`TrimError::HeadwindTooStrong`] for a headwind
/// that, once crabbed, leaves no ground speed along the course (the track would run
/// backwards).
pub fn trimmed_in_wind_on_course(
    state: &State,
    wind_ned: Vec3<Ned>,
    course_rad: f64,
) -> Result<State, TrimError> {
    for (name, value) in [
        ("course_rad", course_rad),
        ("wind_north_mps", wind_ned.north()),
        ("wind_east_mps", wind_ned.east()),
        ("wind_down_mps", wind_ned.down()),
    ] {
        if !value.is_finite() {
            return Err(TrimError::InvalidCondition { name, value });
        }
    }
    let v_air = state.attitude * state.velocity_body;
    let (n, e) = (v_air.north(), v_air.east());
    let v_h = n.hypot(e);
    let w_perp = -wind_ned.north() * course_rad.sin() + wind_ned.east() * course_rad.cos();
    if !v_h.is_finite() || w_perp.abs() >= v_h {
        return Err(TrimError::CrosswindTooStrong {
            crosswind_mps: w_perp,
            horizontal_airspeed_mps: v_h,
        });
    }
    let crab = (-w_perp / v_h).asin();
    let chi_a = course_rad + crab;
    // Ground speed along the course: the crabbed airspeed's share plus the wind's.
    let w_along = wind_ned.north() * course_rad.cos() + wind_ned.east() * course_rad.sin();
    let along_mps = v_h * crab.cos() + w_along;
    if along_mps <= 0.0 {
        return Err(TrimError::HeadwindTooStrong {
            headwind_mps: -w_along,
            airspeed_along_course_mps: v_h * crab.cos(),
        });
    }
    let mut euler = state.euler();
    euler.yaw_rad += chi_a - e.atan2(n);
    let mut s = *state;
    s.attitude = Rot::from_euler(euler);
    Ok(trimmed_in_wind(&s, wind_ned))
}

/// Trims `condition` flown over the ground in the constant wind `wind_ned`: the condition's
/// climb rate is over the ground (the trim is solved for the air-relative climb rate that
/// gives it), its airspeed is through the air. With `course_rad = Some(chi)` a straight
/// trim is turned to crab along the ground track `chi`; with `None` it keeps its heading
/// (north) and drifts with the horizontal wind. The returned point's `condition`, angles and
/// controls are those of the air-relative trim; its `state` is in the wind.
///
/// # Errors
/// The still-air trim's errors; [`TrimError::CrosswindTooStrong`] (see
/// [`trimmed_in_wind_on_course`]); [`TrimError::InvalidCondition`] for a course asked of a
/// turn (a turn has no fixed course) or a non-finite wind.
pub fn trim_in_wind<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    condition: &TrimCondition,
    wind_ned: Vec3<Ned>,
    course_rad: Option<f64>,
    options: &TrimOptions,
) -> Result<TrimPoint, TrimError> {
    for (name, value) in [
        ("wind_north_mps", wind_ned.north()),
        ("wind_east_mps", wind_ned.east()),
        ("wind_down_mps", wind_ned.down()),
    ] {
        if !value.is_finite() {
            return Err(TrimError::InvalidCondition { name, value });
        }
    }
    if let Some(chi) = course_rad {
        if condition.turn_rate_radps != 0.0 || !chi.is_finite() {
            return Err(TrimError::InvalidCondition {
                name: "course_rad (a course needs straight flight)",
                value: chi,
            });
        }
    }
    let air = TrimCondition {
        climb_rate_mps: condition.climb_rate_mps + wind_ned.down(),
        ..*condition
    };
    let mut p = trim(aircraft, &air, options)?;
    p.state = match course_rad {
        Some(chi) => trimmed_in_wind_on_course(&p.state, wind_ned, chi)?,
        None => trimmed_in_wind(&p.state, wind_ned),
    };
    Ok(p)
}
