//! The vertical mission (beyond the thesis, docs/vtol.md "The vertical mission"): take-off
//! from the tail, hover at 10 m, the transition to the 15 m/s cruise trim, a cruise leg of
//! 500 m on the cruise autopilot, the back-transition, the hover over the landing point and
//! the vertical landing, on a design variant (the thesis MAV cannot hover: its stators hold
//! 0.22 of the motor torque): a counter-rotating fan pair by default, or wider stators.
//! Prints the phases and the figures; writes a CSV and plots; or flies a wind study.
//!
//! `cargo run --release --example vtol_mission -- [--variant V] [--wind N,E,D | --winds N
//! [--max-wind H,V] [--seed S]] [--out DIR]`

mod common;

use common::outln;
use mav::control::VtolPhase;
use mav::dynamics::environment::Calm;
use mav::sim::csv::{Cell, CsvWriter};
use mav::sim::plot::{Plot, figure_svg};
use mav::sim::report::{PALETTE, Table, at, number};
use mav::sim::vtol::{DesignVariant, VtolFlight, VtolMission, VtolSetup};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "\
The vertical mission (beyond the thesis, docs/vtol.md): take-off from the tail, hover at
10 m, transition to 15 m/s, 500 m of cruise, back-transition, hover over the landing point
700 m north and vertical landing, on a design variant (the thesis MAV cannot hover: its
stators hold 0.22 of the motor torque).

Usage: cargo run --release --example vtol_mission -- [OPTIONS]

Options:
  --variant V   counter-rotating (default: the thesis MAV with a counter-rotating fan pair, no
                motor torque, its own stators, 8 N) or wide-stators (one fan, stators
                +-1 rad, 8 N)
  --wind N,E,D  a constant wind, m/s towards north, east and down (default: calm; the trims
                and the corridor are of calm air)
  --winds N     a wind study instead: N missions (1 to 100000), each in a constant wind
                drawn from the seed, horizontal uniform over a disc of --max-wind H m/s in
                any direction, vertical uniform within +-V m/s; prints how many met every
                bound of docs/vtol.md and what the others missed
  --max-wind H,V  the wind study's largest horizontal and vertical wind, m/s (default 3,1.5)
  --seed S      the wind study's seed (default 1; run k draws from S + k)
  --out DIR     output directory (default $CARGO_TARGET_DIR/mav-out/vtol_mission, else
                target/mav-out/vtol_mission)
  -h, --help    this text";

struct Args {
    variant: DesignVariant,
    wind_ned_mps: Option<[f64; 3]>,
    winds: Option<u64>,
    max_wind_mps: [f64; 2],
    seed: u64,
    out: PathBuf,
}

fn max_wind(text: &str) -> Result<[f64; 2], String> {
    let bad =
        || format!("--max-wind takes two speeds H,V in m/s, each finite and >= 0, got \"{text}\"");
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 2 {
        return Err(bad());
    }
    let mut w = [0.0; 2];
    for (w, p) in w.iter_mut().zip(parts) {
        *w = p.trim().parse::<f64>().map_err(|_| bad())?;
        if !(w.is_finite() && *w >= 0.0) {
            return Err(bad());
        }
    }
    Ok(w)
}

fn wind(text: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = text.split(',').collect();
    let bad = || format!("--wind takes three finite speeds N,E,D in m/s, got \"{text}\"");
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut w = [0.0; 3];
    for (w, p) in w.iter_mut().zip(parts) {
        *w = p.trim().parse::<f64>().map_err(|_| bad())?;
        if !w.is_finite() {
            return Err(bad());
        }
    }
    Ok(w)
}

fn args() -> Args {
    use common::{Long, Short};
    common::parse_args(USAGE, |p| {
        let (mut wind_ned_mps, mut out) = (None, None);
        let (mut winds, mut max_wind_mps, mut seed) = (None, [3.0, 1.5], 1u64);
        let mut variant = DesignVariant::CounterRotating;
        while let Some(arg) = p.next()? {
            match arg {
                Long("wind") => {
                    let text = lexopt::ValueExt::string(p.value()?)?;
                    wind_ned_mps = Some(wind(&text).map_err(lexopt::Error::from)?);
                }
                Long("winds") => {
                    let n: u64 = common::value(p, "--winds")?;
                    if !(1..=100_000).contains(&n) {
                        return Err(format!("--winds must be 1 to 100000, got {n}").into());
                    }
                    winds = Some(n);
                }
                Long("max-wind") => {
                    let text = lexopt::ValueExt::string(p.value()?)?;
                    max_wind_mps = max_wind(&text).map_err(lexopt::Error::from)?;
                }
                Long("seed") => seed = common::value(p, "--seed")?,
                Long("variant") => {
                    let name = common::choice(p, "--variant", &DesignVariant::NAMES)?;
                    variant = DesignVariant::named(name)
                        .map_err(|e| lexopt::Error::from(e.to_string()))?;
                }
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        Ok(Args {
            variant,
            wind_ned_mps,
            winds,
            max_wind_mps,
            seed,
            out: common::out_dir("vtol_mission", out),
        })
    })
}

fn phases(f: &VtolFlight) -> Table {
    let mut t = Table::new(&["phase", "from [s]", "to [s]", "lasted [s]"]);
    for p in &f.phases {
        t.row(&[
            p.phase.name(),
            &format!("{:.2}", p.start_s),
            &format!("{:.2}", p.end_s),
            &format!("{:.2}", p.end_s - p.start_s),
        ]);
    }
    t
}

fn figures(f: &VtolFlight, limits: &mav::trim::TransitionOptions) -> Table {
    let l = &limits.limits;
    let (thrust_max, stator_max) = (
        format!("<= {} N", l.thrust_n[1]),
        format!("<= {:.4} rad", l.delta_s_rad[1].max(-l.delta_s_rad[0])),
    );
    let m = &f.metrics;
    let n = |x: Option<f64>, d: usize, unit: &str| {
        number(x.unwrap_or(f64::NAN), d, unit, "not reached")
    };
    let mut t = Table::new(&["figure", "flown", "required"]);
    t.row(&["lift-off", &n(m.lift_off_s, 2, "s"), ""])
        .row(&[
            "hover over the take-off point: largest distance",
            &n(m.hover_position_m, 3, "m"),
            "< 0.5 m",
        ])
        .row(&[
            "hover over the take-off point: largest |h - 10 m|",
            &n(m.hover_altitude_m, 3, "m"),
            "< 0.3 m",
        ])
        .row(&[
            "pitch-over: hover to the hand-over",
            &n(m.pitch_over_s, 2, "s"),
            "<= 15 s (stated)",
        ])
        .row(&[
            "pitch-over: airspeed at the hand-over",
            &n(m.pitch_over_end_airspeed_mps, 2, "m/s"),
            ">= 14 m/s",
        ])
        .row(&[
            "pitch-over: largest |h - 10 m|",
            &n(m.pitch_over_altitude_m, 3, "m"),
            "<= 3 m",
        ])
        .row(&[
            "cruise leg on the cruise autopilot",
            &n(m.cruise_distance_m, 1, "m"),
            ">= 500 m",
        ])
        .row(&[
            "cruise (from 10 s): largest |h - 10 m|",
            &n(m.cruise_altitude_m, 3, "m"),
            "",
        ])
        .row(&[
            "cruise (from 10 s): largest |V - 15 m/s|",
            &n(m.cruise_airspeed_mps, 3, "m/s"),
            "",
        ])
        .row(&[
            "back-transition: largest |h - 10 m|",
            &n(m.back_transition_altitude_m, 3, "m"),
            "<= 3 m",
        ])
        .row(&[
            "back-transition: ground speed at its end",
            &n(m.back_transition_end_speed_mps, 2, "m/s"),
            "",
        ])
        .row(&[
            "hover over the landing point: largest distance",
            &n(m.target_hover_position_m, 3, "m"),
            "< 0.5 m",
        ])
        .row(&[
            "hover over the landing point: largest |h - 10 m|",
            &n(m.target_hover_altitude_m, 3, "m"),
            "< 0.3 m",
        ])
        .row(&["touchdown", &n(m.touchdown_s, 2, "s"), ""])
        .row(&[
            "touchdown: vertical speed",
            &n(m.touchdown_speed_mps, 3, "m/s"),
            "<= 0.5 m/s",
        ])
        .row(&[
            "touchdown: distance from the landing point",
            &n(m.touchdown_miss_m, 3, "m"),
            "< 1 m",
        ])
        .row(&[
            "touchdown: tilt from the vertical",
            &n(m.touchdown_tilt_rad.map(f64::to_degrees), 1, "deg"),
            "<= 15 deg",
        ])
        .row(&[
            "touchdown within the limits (speed, tilt, no bounce)",
            if m.touchdown_within_limits {
                "yes"
            } else {
                "no"
            },
            "yes",
        ])
        .row(&[
            "bounces (contacts after the first)",
            &m.extra_contacts.to_string(),
            "0",
        ])
        .row(&[
            "largest thrust",
            &format!("{:.2} N", m.max_thrust_n),
            &thrust_max,
        ])
        .row(&[
            "largest |delta_S|",
            &format!("{:.3} rad", m.max_stator_rad),
            &stator_max,
        ]);
    t
}

fn write_csv(f: &VtolFlight, path: &Path) -> std::io::Result<()> {
    let file = std::io::BufWriter::new(std::fs::File::create(path).map_err(at(path))?);
    let mut csv = CsvWriter::new(
        file,
        &[
            "t_s",
            "phase",
            "north_m",
            "east_m",
            "altitude_m",
            "airspeed_mps",
            "pitch_rad",
            "alpha_rad",
            "thrust_n",
            "delta_ht_rad",
            "delta_vt_rad",
            "delta_s_rad",
        ],
    )?;
    let mut k = 0;
    for x in &f.recording.samples {
        while k + 1 < f.phases.len() && f.phases[k + 1].start_s <= x.t_s {
            k += 1;
        }
        let phase = f.phases.get(k).map_or(VtolPhase::OnGround, |p| p.phase);
        let p = x.state.position_ned;
        let s = x.controls.surfaces;
        csv.row(&[
            Cell::Fixed(x.t_s, 3),
            Cell::Text(phase.name()),
            Cell::Fixed(p.north(), 3),
            Cell::Fixed(p.east(), 3),
            Cell::Fixed(x.state.altitude_m(), 3),
            Cell::Fixed(x.air.airspeed_mps, 3),
            Cell::Fixed(x.state.euler().pitch_rad, 5),
            Cell::Fixed(x.air.alpha_rad, 5),
            Cell::Fixed(x.controls.thrust_n, 4),
            Cell::Fixed(s.delta_ht_rad, 5),
            Cell::Fixed(s.delta_vt_rad, 5),
            Cell::Fixed(s.delta_s_rad, 5),
        ])?;
    }
    csv.finish().map(drop)
}

fn series(
    f: &VtolFlight,
    y: impl Fn(&mav::dynamics::simulation::RecordedSample) -> f64,
) -> Vec<(f64, f64)> {
    f.recording.samples.iter().map(|x| (x.t_s, y(x))).collect()
}

fn write_plots(
    f: &VtolFlight,
    setup: &VtolSetup,
    dir: &Path,
) -> Result<Vec<PathBuf>, std::io::Error> {
    let time = "time [s]";
    let panels = [
        Plot::new("Altitude", time, "h [m]").line(
            "altitude",
            PALETTE[0],
            series(f, |x| x.state.altitude_m()),
        ),
        Plot::new("Pitch", time, "theta [deg]").line(
            "pitch",
            PALETTE[0],
            series(f, |x| x.state.euler().pitch_rad.to_degrees()),
        ),
        Plot::new("Airspeed", time, "V [m/s]").line(
            "airspeed",
            PALETTE[0],
            series(f, |x| x.air.airspeed_mps),
        ),
        Plot::new("Thrust", time, "T [N]").line(
            "thrust",
            PALETTE[0],
            series(f, |x| x.controls.thrust_n),
        ),
        Plot::new("Surfaces", time, "deflection [rad]")
            .line(
                "delta_S (stators)",
                PALETTE[0],
                series(f, |x| x.controls.surfaces.delta_s_rad),
            )
            .line(
                "delta_HT (horizontal tail)",
                PALETTE[1],
                series(f, |x| x.controls.surfaces.delta_ht_rad),
            )
            .line(
                "delta_VT (vertical tail)",
                PALETTE[2],
                series(f, |x| x.controls.surfaces.delta_vt_rad),
            ),
    ];
    let p1 = dir.join("vtol_mission.svg");
    std::fs::write(&p1, figure_svg("The vertical mission", &panels)).map_err(at(&p1))?;
    let track: Vec<(f64, f64)> = f
        .recording
        .samples
        .iter()
        .map(|x| (x.state.position_ned.east(), x.state.position_ned.north()))
        .collect();
    let plan = setup.controller.plan();
    // the east axis magnified (at least +-20 m): the track's few metres across 670 m
    let wide = track
        .iter()
        .map(|p| p.0.abs())
        .fold(20.0f64, f64::max)
        .ceil();
    let mut plot = Plot::new("Ground track (east magnified)", "east [m]", "north [m]")
        .line("flown", PALETTE[0], track)
        .markers("take-off point", PALETTE[1], vec![(0.0, 0.0)])
        .markers(
            "landing point",
            PALETTE[2],
            vec![(plan.landing_ne_m[1], plan.landing_ne_m[0])],
        );
    plot.x_range = Some((-wide, wide));
    let p2 = dir.join("vtol_ground_track.svg");
    std::fs::write(&p2, plot.to_svg()).map_err(at(&p2))?;
    let flown = |phase: VtolPhase| -> Vec<(f64, f64)> {
        f.span(phase).map_or_else(Vec::new, |s| {
            f.recording
                .samples
                .iter()
                .filter(|x| x.t_s >= s.start_s && x.t_s <= s.end_s)
                .map(|x| (x.air.airspeed_mps, x.state.euler().pitch_rad.to_degrees()))
                .collect()
        })
    };
    let corridor: Vec<(f64, f64)> = setup
        .corridor
        .iter()
        .map(|t| (t.condition.airspeed_mps, t.pitch_rad.to_degrees()))
        .collect();
    let plot = Plot::new(
        "The transition corridor and the flown transitions",
        "airspeed V [m/s]",
        "pitch [deg]",
    )
    .markers("corridor (steady level flight)", PALETTE[0], corridor)
    .line("pitch-over", PALETTE[1], flown(VtolPhase::PitchOver))
    .line(
        "back-transition",
        PALETTE[2],
        flown(VtolPhase::BackTransition),
    );
    let p3 = dir.join("vtol_corridor.svg");
    std::fs::write(&p3, plot.to_svg()).map_err(at(&p3))?;
    Ok(vec![p1, p2, p3])
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

/// The wind study: `n` missions in seeded constant winds.
fn wind_study(
    variant: DesignVariant,
    mission: &VtolMission,
    setup: &VtolSetup,
    n: u64,
    seed: u64,
    max: [f64; 2],
) -> Result<(), mav::sim::flights::FlightError> {
    use mav::sim::vtol::{MissionBounds, study_wind};
    use rayon::prelude::*;
    let runs: Vec<_> = (0..n)
        .into_par_iter()
        .map(|k| {
            let w = study_wind(seed, k, max[0], max[1]);
            let missed = match mission.fly_in_constant_wind(setup, w) {
                Ok(f) => f.metrics.shortfalls(&MissionBounds::DOCS),
                Err(e) => vec![format!("the flight failed: {e}")],
            };
            (k, w, missed)
        })
        .collect();
    let met = runs.iter().filter(|r| r.2.is_empty()).count();
    outln!(
        "Wind study (docs/vtol.md): {n} missions on {}, each in a constant wind up to {} m/s horizontal (uniform over the disc, any direction) and +-{} m/s vertical, seed {seed}",
        variant.describe(),
        max[0],
        max[1]
    );
    outln!(
        "  {met} of {n} met every bound ({:.1} %)",
        100.0 * met as f64 / n as f64
    );
    let mut t = Table::new(&["run", "wind N, E, D [m/s]", "missed"]);
    for (k, w, missed) in runs.iter().filter(|r| !r.2.is_empty()) {
        t.row(&[
            &k.to_string(),
            &format!("{:.2}, {:.2}, {:.2}", w[0], w[1], w[2]),
            &missed.join("; "),
        ]);
    }
    if met < runs.len() {
        outln!("\n{t}\n  (run k again alone: --wind N,E,D with its wind)");
    }
    Ok(())
}

fn try_main() -> Result<(), mav::sim::flights::FlightError> {
    let a = args();
    let mission = VtolMission::for_variant(a.variant)?;
    let setup = mission.setup()?;
    if let Some(n) = a.winds {
        return wind_study(a.variant, &mission, &setup, n, a.seed, a.max_wind_mps);
    }
    let flight = match a.wind_ned_mps {
        None => mission.fly_in(&setup, Calm)?,
        Some(w) => mission.fly_in_constant_wind(&setup, w)?,
    };
    outln!(
        "The vertical mission (docs/vtol.md) on {}; {}",
        a.variant.describe(),
        match a.wind_ned_mps {
            None => "calm air".to_string(),
            Some(w) => format!(
                "wind {} m/s north, {} m/s east, {} m/s down",
                w[0], w[1], w[2]
            ),
        }
    );
    outln!("\nPhases\n{}", phases(&flight));
    outln!("\nFigures\n{}", figures(&flight, &mission.limits));
    let missed = flight
        .metrics
        .shortfalls(&mav::sim::vtol::MissionBounds::DOCS);
    if missed.is_empty() {
        outln!("\n  every bound of docs/vtol.md met");
    } else {
        outln!("\n  bounds missed: {}", missed.join("; "));
    }
    if !flight.metrics.completed {
        outln!(
            "\n  the mission did not land: {}",
            mav::sim::report::stop_text(&flight.recording, "time out")
        );
    }
    std::fs::create_dir_all(&a.out).map_err(at(&a.out))?;
    let csv = a.out.join("vtol_mission.csv");
    write_csv(&flight, &csv)?;
    let plots = write_plots(&flight, &setup, &a.out)?;
    let names: Vec<String> = std::iter::once(&csv)
        .chain(&plots)
        .filter_map(|p| p.file_name().map(|f| f.to_string_lossy().into_owned()))
        .collect();
    outln!("\n  wrote {} into {}", names.join(", "), a.out.display());
    Ok(())
}
