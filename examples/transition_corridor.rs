//! The transition corridor of the thesis MAV (beyond the thesis, docs/vtol.md): the steady
//! level states from hover to 20 m/s, where the preset's stators run out, and the same on a
//! design variant with wider stators and more thrust.
//!
//! `cargo run --release --example transition_corridor -- [--step V] [--out DIR]`

mod common;

use common::outln;
use mav::dynamics::Aircraft;
use mav::dynamics::environment::{Calm, ConstantDensity};
use mav::sim::plot::Plot;
use mav::sim::report::{PALETTE, Table, number};
use mav::trim::{
    Corridor, CorridorPoint, Hover, TransitionOptions, TrimError, transition_corridor, trim_hover,
};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
The transition corridor (beyond the thesis, docs/vtol.md): level flight at 100 m from hover
to 20 m/s, on the thesis MAV and on a design variant with +-0.8 rad stators and 8 N of thrust.

Usage: cargo run --release --example transition_corridor -- [OPTIONS]

Options:
  --step V     airspeed step, m/s (default 1)
  --out DIR    output directory (default $CARGO_TARGET_DIR/mav-out/transition_corridor,
               else target/mav-out/transition_corridor)
  -h, --help   this text";

struct Args {
    step_mps: f64,
    out: PathBuf,
}

fn args() -> Args {
    use common::{Long, Short};
    common::parse_args(USAGE, |p| {
        let (mut step_mps, mut out) = (1.0, None);
        while let Some(arg) = p.next()? {
            match arg {
                Long("step") => step_mps = common::value(p, "--step")?,
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        Ok(Args {
            step_mps,
            out: common::out_dir("transition_corridor", out),
        })
    })
}

/// Why a point has no trim, in words.
fn why(e: &TrimError) -> String {
    match e {
        TrimError::Infeasible {
            control,
            required,
            limit,
        } => format!("no trim: {control} would be {required:.4}, beyond {limit:.4}"),
        other => format!("no trim: {other}"),
    }
}

/// The branch of the corridor each point lies on: the trace runs down in pitch, and its
/// airspeed rises from hover, falls back through the stall fold, then rises again.
fn branches(points: &[CorridorPoint]) -> Vec<&'static str> {
    let names = ["from hover", "stall fold", "wing-borne"];
    let mut k = 0usize;
    let mut rising = true;
    let mut out = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            // a speed met twice in a row is a turning point of the trace
            let prev = points[i - 1].airspeed_mps;
            let up = p.airspeed_mps > prev || (p.airspeed_mps == prev && !rising);
            if up != rising {
                rising = up;
                k = (k + 1).min(names.len() - 1);
            }
        }
        out.push(names[k]);
    }
    out
}

fn table(points: &[CorridorPoint]) -> Table {
    let mut t = Table::new(&[
        "V [m/s]",
        "branch",
        "pitch [rad]",
        "T [N]",
        "d_HT [rad]",
        "d_S [rad]",
        "n",
        "result",
    ]);
    for (p, branch) in points.iter().zip(branches(points)) {
        let (s, result) = match &p.trim {
            Ok(s) => (Some(s), "trim".to_owned()),
            Err(e) => (p.unlimited.as_ref(), why(e)),
        };
        let cell = |f: &dyn Fn(&mav::trim::SteadyTrim) -> f64, d: usize| {
            s.map_or("-".to_owned(), |s| number(f(s), d, "", "-"))
        };
        t.row(&[
            &number(p.airspeed_mps, 1, "", "-"),
            branch,
            &cell(&|s| s.pitch_rad, 4),
            &cell(&|s| s.controls.thrust_n, 4),
            &cell(&|s| s.controls.surfaces.delta_ht_rad, 4),
            &cell(&|s| s.controls.surfaces.delta_s_rad, 4),
            &cell(&|s| s.duct_factor_n.unwrap_or(f64::NAN), 3),
            &result,
        ]);
    }
    t
}

/// `(V, value)` of each point's steady state (the limited trim, else the unlimited one).
fn series(points: &[CorridorPoint], f: &dyn Fn(&mav::trim::SteadyTrim) -> f64) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter_map(|p| p.trim.as_ref().ok().or(p.unlimited.as_ref()))
        .map(|s| (s.condition.airspeed_mps, f(s)))
        .collect()
}

/// The thesis's hover finding (ch.6 sec.2.1: the prototype weighs more than calculated and its
/// motor cannot hover it), as a study: the hover thrust of the vehicle at other masses (the
/// stators widened to +-0.8 rad so that they do not decide), against maximum thrusts, and
/// the largest mass that hovers with the thrust to spare for control (20 % above the hover
/// thrust, our assumption).
fn mass_study(dir: &std::path::Path) -> Result<PathBuf, mav::sim::flights::FlightError> {
    let v = mav::aero::thesis::thesis_mav();
    let mut o = TransitionOptions::default();
    o.limits.delta_s_rad = [-0.8, 0.8];
    o.limits.thrust_n = [0.0, 100.0];
    let hover = Hover {
        altitude_m: 10.0,
        heading_rad: 0.0,
    };
    let masses = [0.30, 0.35, 0.40, 0.4587, 0.50, 0.55, 0.60];
    let mut t = Table::new(&[
        "mass [kg]",
        "hover T [N]",
        "T/W",
        "5 N",
        "6 N (preset)",
        "7 N",
        "8 N",
    ]);
    let mut per_newton = f64::NAN;
    let mut curve = Vec::with_capacity(masses.len());
    for m in masses {
        let mass = mav::aero::MassProperties::new(m, *v.mass.inertia())?;
        let ac = Aircraft::new(v.aero.clone(), mass, Calm, ConstantDensity::SEA_LEVEL);
        let p = trim_hover(&ac, &hover, &o)?;
        let th = p.controls.thrust_n;
        per_newton = th / m;
        curve.push((m, th));
        let verdict = |t_max: f64| {
            if th * 1.2 <= t_max {
                "hovers, 20 % margin"
            } else if th <= t_max {
                "hovers, no margin"
            } else {
                "cannot hover"
            }
        };
        t.row(&[
            &number(m, 4, "", "-"),
            &number(th, 3, "", "-"),
            &number(th / (m * 9.806_65), 3, "", "-"),
            verdict(5.0),
            verdict(6.0),
            verdict(7.0),
            verdict(8.0),
        ]);
    }
    outln!(
        "\nHover against mass and maximum thrust (the thesis's hover finding, ch.6 sec.2.1; stators widened to +-0.8 rad)"
    );
    outln!("{t}");
    outln!(
        "  hover thrust {} per kg (the tails' and stators' drag in the fan's flow: T/W = {}); with 6 N the largest mass that hovers is {}, with a 20 % control margin {}",
        number(per_newton, 3, "N", "-"),
        number(per_newton / 9.806_65, 3, "", "-"),
        number(6.0 / per_newton, 3, "kg", "-"),
        number(6.0 / 1.2 / per_newton, 3, "kg", "-")
    );
    let span = |y: f64| vec![(masses[0], y), (masses[masses.len() - 1], y)];
    let mut plot = Plot::new(
        "Hover thrust against mass (thesis ch.6 sec.2.1)",
        "mass [kg]",
        "thrust [N]",
    )
    .line("hover thrust", PALETTE[0], curve.clone())
    .dashed(
        "hover thrust + 20 % control margin",
        PALETTE[0],
        curve.iter().map(|&(m, t)| (m, 1.2 * t)).collect(),
    )
    .dashed("6 N (the preset's maximum)", PALETTE[1], span(6.0))
    .dashed("8 N (the design variant's)", PALETTE[2], span(8.0))
    .markers(
        "the thesis MAV, 0.4587 kg",
        PALETTE[3],
        vec![(0.4587, curve[3].1)],
    );
    plot.y_range = Some((0.0, 1.2 * curve[curve.len() - 1].1 * 1.05));
    let path = dir.join("hover_mass_study.svg");
    std::fs::write(&path, plot.to_svg())?;
    Ok(path)
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), mav::sim::flights::FlightError> {
    let a = args();
    let v = mav::aero::thesis::thesis_mav();
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let corridor = Corridor::every(a.step_mps, 20.0, 100.0, 0.0)?;
    let preset_options = TransitionOptions::default();
    let mut variant_options = TransitionOptions::default();
    variant_options.limits.delta_s_rad = [-0.8, 0.8];
    variant_options.limits.thrust_n = [0.0, 8.0];
    let preset = transition_corridor(&ac, &corridor, &preset_options)?;
    let variant = transition_corridor(&ac, &corridor, &variant_options)?;
    let travel = preset_options.limits.delta_s_rad;
    outln!(
        "Transition corridor, level at 100 m (docs/vtol.md): the thesis MAV, stator travel {} to {} rad, thrust up to {} N",
        travel[0],
        travel[1],
        preset_options.limits.thrust_n[1]
    );
    outln!("{}", table(&preset));
    let first = preset
        .iter()
        .filter(|p| p.trim.is_ok())
        .map(|p| p.airspeed_mps)
        .fold(f64::INFINITY, f64::min);
    outln!(
        "  steady level flight from {} up (the values of points without a trim are what the vehicle would need)",
        number(first, 1, "m/s", "no speed")
    );
    outln!("\nDesign variant (not the thesis MAV): stators +-0.8 rad, thrust up to 8 N");
    outln!("{}", table(&variant));
    std::fs::create_dir_all(&a.out).map_err(mav::sim::report::at(&a.out))?;
    let p3 = mass_study(&a.out)?;
    let stator = |pts: &[CorridorPoint]| series(pts, &|s| s.controls.surfaces.delta_s_rad);
    let limit = |y: f64| vec![(0.0, y), (20.0, y)];
    let plot = Plot::new(
        "Transition corridor: stator deflection needed for the motor torque",
        "airspeed V [m/s]",
        "delta_S [rad]",
    )
    .markers("thesis MAV (needed)", PALETTE[0], stator(&preset))
    .dashed("thesis MAV stator travel", PALETTE[1], limit(travel[1]))
    .dashed("variant stator travel (0.8 rad)", PALETTE[2], limit(0.8));
    let p1 = a.out.join("corridor_stators.svg");
    std::fs::write(&p1, plot.to_svg())?;
    let plot = Plot::new(
        "Transition corridor: pitch and thrust",
        "airspeed V [m/s]",
        "pitch [rad], thrust [N]",
    )
    .markers("pitch", PALETTE[0], series(&preset, &|s| s.pitch_rad))
    .markers(
        "thrust",
        PALETTE[1],
        series(&preset, &|s| s.controls.thrust_n),
    )
    .dashed(
        "thrust limit (6 N)",
        PALETTE[1],
        limit(preset_options.limits.thrust_n[1]),
    );
    let p2 = a.out.join("corridor_pitch_thrust.svg");
    std::fs::write(&p2, plot.to_svg())?;
    let name = |p: &std::path::Path| {
        p.file_name()
            .map_or(String::new(), |f| f.to_string_lossy().into_owned())
    };
    outln!(
        "\n  wrote {}, {} and {} into {}",
        name(&p1),
        name(&p2),
        name(&p3),
        a.out.display()
    );
    Ok(())
}
