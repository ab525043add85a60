//! Turning flight on the nonlinear 6-DOF model (thesis ch.4 sec.8.3, Figs 4.22-4.24): three
//! circles at the turn trim (0.2 rad/s at 15 m/s, eq 3.46), altitude and bank loops on, in
//! calm air and in the wind 2, 3.5, 2.75 m/s (NED: north, east, down).
//!
//! Writes CSV and SVG into target/mav-out/turning_flight/.
//! `cargo run --release --example turning_flight`

mod common;

use common::outln;
use mav::dynamics::frames::Vec3;
use mav::dynamics::simulation::SimOptions;
use mav::sim::flights::{
    FlightError, Laws, THESIS_WIND_NED, TurnMode, fly_with, in_constant_wind, profile_trims,
    thesis_aircraft, turn_schedule,
};
use mav::sim::report::{Run, Table, metrics, number, stop_text, turn_figures, write_group};
use std::process::ExitCode;

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), FlightError> {
    let dir = common::out_only(
        "turning_flight",
        "Three circles at the turn trim on the nonlinear 6-DOF model (thesis ch.4 sec.8.3, Figs 4.22-4.24).",
    );
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0)?;
    let t = &trims.turn;
    let mut start = t.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let opts = SimOptions {
        duration_s: 200.0,
        ..Default::default()
    };
    outln!(
        "Turning flight (thesis ch.4 sec.8.3): turn trim T {:.4} N, bank {:.4} rad, alpha {:.4} rad",
        t.controls.thrust_n,
        t.bank_rad,
        t.alpha_rad
    );
    let mut claims = common::Claims::new();
    let sched = || turn_schedule(t, 100.0, 3.0);
    let calm = fly_with(
        &ac,
        &start,
        sched(),
        TurnMode::Circling,
        Some(TurnMode::Done),
        &opts,
        &Laws::THESIS,
    )?;
    let f = turn_figures(&calm, 0.0, 0.0);
    let m = metrics(&calm, 0.0);
    for (what, thesis, ours) in [
        (
            "calm: radius",
            "about 75 m (eq 3.46: 75 m)",
            format!("{:.2} m", f.radius_m),
        ),
        (
            "calm: turn rate",
            "0.185 rad/s (trim 0.2)",
            format!("{:.4} rad/s", f.rate_radps),
        ),
        (
            "calm: time per circle",
            "34 s",
            format!("{:.2} s", f.period_s),
        ),
        (
            "calm: successive circles",
            "nearly identical",
            format!("within {:.2} m", f.circle_gap_m),
        ),
        ("calm: max |h - 100 m|", "-", m.altitude_hold_text(3)),
    ] {
        claims.add(what, thesis, &ours);
    }

    let w = Vec3::new(THESIS_WIND_NED[0], THESIS_WIND_NED[1], THESIS_WIND_NED[2]);
    let fly_wind = |ac: &_, s0: &_, laws: &Laws| {
        let (first, last) = (TurnMode::Circling, Some(TurnMode::Done));
        fly_with(ac, s0, sched(), first, last, &opts, laws)
    };
    let (acw, s0) = in_constant_wind(&ac, &start, w);
    let thesis_wind = fly_wind(&acw, &s0, &Laws::THESIS)?;
    let beyond = fly_wind(&acw, &s0, &Laws::beyond_thesis())?;
    let wh = Vec3::new(w.north(), w.east(), 0.0);
    let (ach, sh) = in_constant_wind(&ac, &start, wh);
    let horiz = fly_wind(&ach, &sh, &Laws::THESIS)?;
    claims.print();
    let mut t = Table::new(&[
        "in wind (thesis: circular pattern)",
        "how it ended",
        "h min [m]",
        "|h - 100 m|",
        "radius in the air mass [m]",
        "rate [rad/s]",
        "end N, E [m]",
    ]);
    for (what, fl) in [
        ("horizontal wind (2, 3.5, 0), thesis set-up", &horiz),
        ("full wind, thesis set-up (thrust fixed)", &thesis_wind),
        ("full wind, airspeed on thrust + PID", &beyond),
    ] {
        let m = metrics(fl, 20.0);
        let e = fl.recording.final_state.position_ned;
        let fig = turn_figures(fl, w.north(), w.east());
        // A departed flight's "circles" are a spin: no radius or rate to speak of.
        let circle = |v: f64, d| match m.departure {
            Some(_) => "-".to_owned(),
            None => number(v, d, "", "-"),
        };
        t.row(&[
            what,
            &stop_text(&fl.recording, "three circles turned"),
            &number(m.min_altitude_m, 1, "", "-"),
            &m.altitude_hold_text(2),
            &circle(fig.radius_m, 1),
            &circle(fig.rate_radps, 3),
            &format!(
                "{}, {}",
                number(e.north(), 0, "", "-"),
                number(e.east(), 0, "", "-")
            ),
        ]);
    }
    outln!("{t}");
    write_group(
        &dir,
        "calm",
        "Turning flight, calm air (Fig 4.22)",
        &[Run {
            name: "three_circles",
            label: "thesis laws, calm air",
            flight: &calm,
        }],
    )?;
    write_group(
        &dir,
        "wind",
        "Turning flight in wind (2, 3.5, 2.75) m/s (Figs 4.23-4.24)",
        &[
            Run {
                name: "thesis_setup_horizontal_wind",
                label: "thesis set-up, horizontal wind",
                flight: &horiz,
            },
            Run {
                name: "thesis_setup",
                label: "thesis set-up, full wind",
                flight: &thesis_wind,
            },
            Run {
                name: "beyond_thesis",
                label: "beyond thesis, full wind",
                flight: &beyond,
            },
        ],
    )?;
    outln!("  wrote CSV and SVG into {}", dir.display());
    Ok(())
}
