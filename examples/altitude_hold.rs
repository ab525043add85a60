//! Altitude hold on the nonlinear 6-DOF model (thesis ch.4 sec.8.1, Figs 4.13-4.19):
//! (i) no wind, altitude loop only; (ii) a 10 m step in the commanded altitude, nonlinear
//! against the linear model (Table 4.7 PD and a larger P); (iii) the wind 2, 3.5, 2.75 m/s
//! along X, Y, Z (NED: north, east, down = a downdraft) without and with heading control in
//! the thesis set-up (thrust fixed at trim), and with the laws beyond the thesis (airspeed on
//! thrust, course hold with track guidance, altitude PID).
//!
//! Writes CSV and SVG into target/mav-out/altitude_hold/.
//! `cargo run --release --example altitude_hold`

mod common;

use common::outln;
use mav::control::{LoopSet, PidGains};
use mav::dynamics::frames::Vec3;
use mav::dynamics::simulation::SimOptions;
use mav::linear::C64;
use mav::linear::TransferFunction;
use mav::linear::root_locus::{closed_loop, thesis_loop};
use mav::linear::thesis::printed;
use mav::sim::flights::{
    FlightError, HoldMode, Laws, THESIS_WIND_NED, fly_with, hold_schedule, in_constant_wind,
    profile_trims, thesis_aircraft,
};
use mav::sim::report::{Run, Table, metrics, number, settling_time_s, stop_text, write_group};
use std::process::ExitCode;

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), FlightError> {
    let dir = common::out_only(
        "altitude_hold",
        "Altitude hold on the nonlinear 6-DOF model (thesis ch.4 sec.8.1, Figs 4.13-4.19).",
    );
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0)?;
    let mut start = trims.level.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let opts = SimOptions {
        duration_s: 100.0,
        ..Default::default()
    };
    let alt_only = LoopSet::NONE;
    let lateral = LoopSet {
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    outln!(
        "Altitude hold (thesis ch.4 sec.8.1), 15 m/s at 100 m, trim thrust {:.4} N",
        trims.level.controls.thrust_n
    );
    let mut claims = common::Claims::new();

    // (i) no wind, altitude controller only (Fig 4.13).
    let calm = fly_with(
        &ac,
        &start,
        hold_schedule(&trims.level, 100.0, alt_only, None),
        HoldMode::Hold,
        None,
        &opts,
        &Laws::THESIS,
    )?;
    let m = metrics(&calm, 0.0);
    claims.add(
        "(i) no wind: max |h - 100 m| over 100 s",
        "holds (needed 2.46 N)",
        &format!("{} at {:.4} N", m.altitude_hold_text(3), m.thrust_range_n.1),
    );
    write_group(
        &dir,
        "no_wind",
        "Altitude hold, no wind (Fig 4.13)",
        &[Run {
            name: "table_4_7",
            label: "Table 4.7 PD",
            flight: &calm,
        }],
    )?;

    // (ii) 1 m step at t = 5 s (Figs 4.14-4.15): Table 4.7 PD, a P gain twice as large, and
    // the linear model (TF 4.62, servo 10/(s+10), the same PD with derivative on measurement).
    let step_m = 1.0;
    let t_step = 5.0;
    let sched = || {
        hold_schedule(
            &trims.level,
            100.0,
            alt_only,
            Some((t_step, 100.0 + step_m)),
        )
    };
    let step_opts = SimOptions {
        duration_s: 60.0,
        ..opts
    };
    let fly_step =
        |modes, laws: &Laws| fly_with(&ac, &start, modes, HoldMode::Hold, None, &step_opts, laws);
    let nl = fly_step(sched(), &Laws::THESIS)?;
    let big_p = Laws {
        altitude_gains: Some(PidGains {
            kp: -0.008,
            ki: 0.0,
            kd: -0.005,
        }),
        ..Laws::THESIS
    };
    let nl_p = fly_step(sched(), &big_p)?;
    let g = TransferFunction::from_coefficients(&printed::EQ_4_62_NUM, &printed::EQ_4_62_DEN)?;
    let pd = TransferFunction::new(0.05, vec![C64::new(-0.8, 0.0)], vec![])?; // 0.04 + 0.05 s
    let pre = TransferFunction::new(0.8, vec![], vec![C64::new(-0.8, 0.0)])?; // d on measurement
    let lin_tf = closed_loop(&thesis_loop(&g).series(&pd), 1.0)?.series(&pre);
    let n = 5501;
    let lin = lin_tf.to_state_space()?.step(0, 55.0, n)?;
    let lin_pts: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            (
                t_step + 55.0 * k as f64 / (n - 1) as f64,
                100.0 + step_m * lin.y[0][k],
            )
        })
        .collect();
    let after = |f: &mav::sim::flights::Flight<HoldMode>| -> Vec<(f64, f64)> {
        f.recording
            .samples
            .iter()
            .filter(|s| s.t_s >= t_step)
            .map(|s| (s.t_s, s.state.altitude_m()))
            .collect()
    };
    let band = 0.02 * step_m;
    let (ts_lin, ts_nl, ts_p) = (
        settling_time_s(&lin_pts, 100.0 + step_m, band),
        settling_time_s(&after(&nl), 100.0 + step_m, band),
        settling_time_s(&after(&nl_p), 100.0 + step_m, band),
    );
    claims.add(
        "(ii) 1 m step, 2 % settling: linear / nonlinear",
        "nonlinear ~2x linear",
        &format!("{ts_lin:.1} s / {ts_nl:.1} s ({:.2}x)", ts_nl / ts_lin),
    );
    claims.add(
        "     nonlinear with P doubled (-0.008)",
        "larger P matches linear",
        &format!("{ts_p:.1} s ({:.2}x linear)", ts_p / ts_lin),
    );
    let vmin = nl
        .recording
        .samples
        .iter()
        .map(|s| s.air.airspeed_mps)
        .fold(f64::INFINITY, f64::min);
    claims.add(
        "     airspeed during the step (Table 4.7)",
        "drops",
        &format!("min {vmin:.2} m/s"),
    );
    write_group(
        &dir,
        "step",
        "Altitude step 1 m (Figs 4.14-4.15)",
        &[
            Run {
                name: "table_4_7",
                label: "Table 4.7 PD",
                flight: &nl,
            },
            Run {
                name: "p_doubled",
                label: "P doubled (-0.008)",
                flight: &nl_p,
            },
        ],
    )?;
    let mut p = mav::sim::plot::Plot::new(
        "Altitude step 1 m: linear vs nonlinear (Figs 4.14-4.15)",
        "t [s]",
        "h [m]",
    );
    p = p.line(
        "linear TF 4.62",
        "#2ca02c",
        lin_pts.iter().step_by(5).copied().collect(),
    );
    p = p.line(
        "nonlinear, Table 4.7",
        "#1f77b4",
        after(&nl).into_iter().step_by(5).collect(),
    );
    p = p.line(
        "nonlinear, P doubled",
        "#d62728",
        after(&nl_p).into_iter().step_by(5).collect(),
    );
    std::fs::write(dir.join("step_linear_vs_nonlinear.svg"), p.to_svg())?;

    // A 5 m step: with thrust fixed the elevator trades airspeed for height until the MAV
    // stalls; with airspeed on thrust it climbs.
    let big = || hold_schedule(&trims.level, 100.0, alt_only, Some((t_step, 105.0)));
    for (what, laws) in [
        ("     5 m step, thesis set-up (thrust fixed)", Laws::THESIS),
        (
            "     5 m step, airspeed on thrust + PID",
            Laws::beyond_thesis(),
        ),
    ] {
        let f = fly_step(big(), &laws)?;
        let m = metrics(&f, t_step);
        claims.add(
            what,
            "-",
            &format!(
                "{}; V min {:.2} m/s, alpha max {:.2} rad, end h {}",
                stop_text(&f.recording, "schedule complete"),
                m.airspeed_range_mps.0,
                m.alpha_range_rad.1,
                number(m.final_altitude_m, 1, "m", "-")
            ),
        );
    }

    // (iii) wind (Figs 4.16-4.19).
    let w = Vec3::new(THESIS_WIND_NED[0], THESIS_WIND_NED[1], THESIS_WIND_NED[2]);
    let (acw, s0) = in_constant_wind(&ac, &start, w);
    let fly_wind = |ac: &_, s0: &_, loops, laws: &Laws| {
        let modes = hold_schedule(&trims.level, 100.0, loops, None);
        fly_with(ac, s0, modes, HoldMode::Hold, None, &opts, laws)
    };
    let no_heading = fly_wind(&acw, &s0, alt_only, &Laws::THESIS)?;
    let heading = fly_wind(&acw, &s0, lateral, &Laws::THESIS)?;
    let beyond = fly_wind(&acw, &s0, lateral, &Laws::beyond_thesis())?;
    // The thesis set-up in the horizontal wind alone (no downdraft): the heading drift.
    let wh = Vec3::new(THESIS_WIND_NED[0], THESIS_WIND_NED[1], 0.0);
    let (ach, sh) = in_constant_wind(&ac, &start, wh);
    let horiz = fly_wind(&ach, &sh, lateral, &Laws::THESIS)?;
    claims.print();
    outln!(
        "  wind NED (2, 3.5, 2.75) m/s = 2 north, 3.5 east, 2.75 down (downdraft), |w| = 4.88 m/s"
    );
    let mut t = Table::new(&[
        "(iii) in wind (Figs 4.16-4.19)",
        "thesis",
        "how it ended",
        "h min [m]",
        "|h - 100 m|",
        "V [m/s]",
        "end N, E [m]",
    ]);
    for (what, thesis, f) in [
        (
            "thesis set-up, altitude loop only",
            "drifts off heading",
            &no_heading,
        ),
        (
            "      thesis set-up, heading control",
            "Y within 10 m / 1500 m",
            &heading,
        ),
        ("      thesis set-up, horizontal wind only", "-", &horiz),
        ("      beyond thesis (airspeed, track, PID)", "-", &beyond),
    ] {
        let m = metrics(f, 20.0);
        let e = f.recording.final_state.position_ned;
        t.row(&[
            what.trim_start(),
            thesis,
            &stop_text(&f.recording, "schedule complete"),
            &number(m.min_altitude_m, 1, "", "-"),
            &m.altitude_hold_text(2),
            &format!(
                "{:.1}-{:.1}",
                m.airspeed_range_mps.0, m.airspeed_range_mps.1
            ),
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
        "wind",
        "Altitude hold in wind (2, 3.5, 2.75) m/s (Figs 4.16-4.19)",
        &[
            Run {
                name: "thesis_no_heading",
                label: "thesis set-up, altitude loop only",
                flight: &no_heading,
            },
            Run {
                name: "thesis_heading",
                label: "thesis set-up, heading control",
                flight: &heading,
            },
            Run {
                name: "beyond_thesis",
                label: "beyond thesis (airspeed, track, PID)",
                flight: &beyond,
            },
        ],
    )?;
    write_group(
        &dir,
        "wind_horizontal",
        "Heading hold in the horizontal wind (2, 3.5, 0) m/s",
        &[Run {
            name: "thesis_heading",
            label: "thesis set-up, heading control",
            flight: &horiz,
        }],
    )?;
    outln!("  wrote CSV and SVG into {}", dir.display());
    Ok(())
}
