//! Climb on the nonlinear 6-DOF model (thesis ch.4 sec.8.2, Figs 4.20-4.21): 100 -> 150 m at
//! 1 m/s on the climb trim of Table 3.1, heading and bank loops on (the bank loop holds zero
//! bank against the motor torque, which changes with thrust), in calm air, in the horizontal
//! part of the thesis wind, and in the full wind 2, 3.5, 2.75 m/s (NED: north, east, down) with
//! the thesis set-up and with the laws beyond the thesis.
//!
//! Writes CSV and SVG into target/mav-out/climb/.
//! `cargo run --release --example climb`

mod common;

use common::outln;
use mav::dynamics::frames::Vec3;
use mav::dynamics::simulation::SimOptions;
use mav::sim::flights::{
    ClimbMode, Flight, FlightError, Laws, THESIS_WIND_NED, climb_schedule, fly_with,
    in_constant_wind, profile_trims, profile_trims_in_wind, thesis_aircraft,
};
use mav::sim::report::{Run, Table, metrics, number, stop_text, write_group};
use std::process::ExitCode;

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), FlightError> {
    let dir = common::out_only(
        "climb",
        "Climb 100 -> 150 m at 1 m/s on the nonlinear 6-DOF model (thesis ch.4 sec.8.2, Figs 4.20-4.21).",
    );
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0)?;
    let mut start = trims.level.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let level_s = 40.0;
    let opts = SimOptions {
        duration_s: level_s + 50.0 + 40.0,
        ..Default::default()
    };
    let sched = || climb_schedule(&trims, 100.0, 150.0, 1.0, level_s);
    outln!(
        "Climb (thesis ch.4 sec.8.2): 100 -> 150 m at 1 m/s from t = {level_s} s; climb trim T {:.4} N, delta_S {:.4} rad (level {:.4} N, {:.4} rad)",
        trims.climb.controls.thrust_n,
        trims.climb.controls.surfaces.delta_s_rad,
        trims.level.controls.thrust_n,
        trims.level.controls.surfaces.delta_s_rad
    );
    let w = Vec3::new(THESIS_WIND_NED[0], THESIS_WIND_NED[1], THESIS_WIND_NED[2]);
    let wh = Vec3::new(w.north(), w.east(), 0.0);
    let calm = fly_with(
        &ac,
        &start,
        sched(),
        ClimbMode::Level,
        None,
        &opts,
        &Laws::THESIS,
    )?;
    let fly_wind = |ac: &_, s0: &_, modes, laws: &Laws| {
        fly_with(ac, s0, modes, ClimbMode::Level, None, &opts, laws)
    };
    let (ach, sh) = in_constant_wind(&ac, &start, wh);
    let horiz = fly_wind(&ach, &sh, sched(), &Laws::THESIS)?;
    let (acw, s0) = in_constant_wind(&ac, &start, w);
    let thesis_wind = fly_wind(&acw, &s0, sched(), &Laws::THESIS)?;
    let beyond = fly_wind(&acw, &s0, sched(), &Laws::beyond_thesis())?;
    // Beyond the thesis, trimmed in the wind: crabbed onto the course, climbing 2.75 m/s
    // through the air to hold level over the ground (tests/flights_wind.rs asserts this one).
    let wind_trims = profile_trims_in_wind(&ac, 100.0, w, 0.0)?;
    let mut s1 = wind_trims.level.state;
    s1.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let beyond_trimmed = fly_wind(
        &acw,
        &s1,
        climb_schedule(&wind_trims, 100.0, 150.0, 1.0, level_s),
        &Laws::beyond_thesis(),
    )?;
    let mut table = Table::new(&[
        "climb 100 -> 150 m",
        "thesis",
        "how it ended",
        "150 m at",
        "end h [m]",
        "max |bank| / from 20 s [rad]",
        "max cross-track [m]",
        "end E [m]",
    ]);
    let mut report = |what: &str, thesis: &str, f: &Flight<ClimbMode>| {
        let s = &f.recording.samples;
        let top = f
            .modes
            .iter()
            .position(|m| *m == ClimbMode::Top)
            .map_or_else(
                || "not reached".to_owned(),
                |i| number(s[i].t_s, 1, "s", "-"),
            );
        let bank_after = |t0: f64| {
            s.iter()
                .filter(|x| x.t_s >= t0)
                .map(|x| x.state.euler().roll_rad.abs())
                .fold(0.0, f64::max)
        };
        let m = metrics(f, 0.0);
        table.row(&[
            what,
            thesis,
            &stop_text(&f.recording, "schedule complete"),
            &top,
            &number(m.final_altitude_m, 2, "", "-"),
            &format!(
                "{} / {}",
                number(m.max_bank_rad, 3, "", "-"),
                number(bank_after(20.0), 3, "", "-")
            ),
            &m.max_cross_track_m
                .map_or_else(|| "no track".to_owned(), |v| number(v, 1, "", "-")),
            &number(f.recording.final_state.position_ned.east(), 0, "", "-"),
        ]);
    };
    report("calm air, thesis set-up", "reaches 150 m", &calm);
    report("horizontal wind (2, 3.5, 0), thesis set-up", "-", &horiz);
    report(
        "full wind, thesis set-up (thrust at trim)",
        "reaches 150 m in wind",
        &thesis_wind,
    );
    report("full wind, beyond thesis", "-", &beyond);
    report(
        "full wind, beyond thesis, trimmed in the wind",
        "|bank| < 0.05 rad throughout",
        &beyond_trimmed,
    );
    outln!("{table}");
    let runs = [
        ("calm_thesis", "thesis laws, calm air", &calm),
        (
            "horizontal_wind_thesis",
            "thesis laws, horizontal wind",
            &horiz,
        ),
        ("full_wind_thesis", "thesis laws, full wind", &thesis_wind),
        ("full_wind_beyond", "beyond thesis, full wind", &beyond),
    ]
    .map(|(name, label, flight)| Run {
        name,
        label,
        flight,
    });
    write_group(
        &dir,
        "climb",
        "Climb 100 -> 150 m at 1 m/s (Figs 4.20-4.21)",
        &runs,
    )?;
    // The same without the run that falls, so the plots keep a readable scale.
    write_group(
        &dir,
        "climb_flying",
        "Climb 100 -> 150 m at 1 m/s, the runs that climb",
        &[runs[0], runs[1], runs[3]],
    )?;
    outln!("  wrote CSV and SVG into {}", dir.display());
    Ok(())
}
