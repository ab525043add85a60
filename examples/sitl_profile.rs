//! The thesis's combined profile (ch.4 §8.4, Figs 4.25-4.26) flown twice: on true states with
//! perfect surfaces (the thesis's set-up, `combined_profile`), and through the whole software
//! path (synthetic IMU -> LandMark 10 bytes -> decoder -> flight computer -> Mini SSC II
//! bytes -> simulated board -> servo model). Prints the metrics side by side, the estimator's
//! attitude error and the flight computer's counters; writes CSV and SVG plots into
//! target/mav-out/sitl_profile/, with the flight log (`sitl.mavlog`, `mav::hil::log`).
//!
//! `cargo run --release --example sitl_profile -- [--seed N] [--config fcs.toml]`

mod common;

use common::outln;
use std::fs;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use mav::dynamics::simulation::SimOptions;
use mav::fcs::FcsConfig;
use mav::sim::flights::{CombinedProfile, Laws, ProfileMode, fly_with, thesis_aircraft};
use mav::sim::report::{ProfileFigures, Table, profile_figures, stop_text};
use mav::sim::sitl::{SitlOptions, fly_sitl, write_sitl_csv, write_sitl_plots};

const USAGE: &str = "\
The combined profile on true states and through the whole software path (software in the
loop): IMU bytes, decoder, estimator, autopilot, servo bytes, servo model.

Usage: cargo run --release --example sitl_profile -- [OPTIONS]

Options:
  --seed N        seed of every sensor's noise (default 1)
  --laws NAME     thesis (Table 4.7, thrust at trim; the default), separate (altitude on
                  the tail, airspeed on thrust, track guidance) or energy (total-energy
                  control with envelope protection); docs/flights.md
  --config FILE   flight-computer configuration, TOML (fields not given keep their
                  defaults; docs/flight-computer.md lists them; default: the defaults with
                  the thesis MAV's normal-load angle of attack)
  --out DIR       output directory (default $CARGO_TARGET_DIR/mav-out/sitl_profile,
                  else target/mav-out/sitl_profile)
  --telemetry ADDR  MAVLink 2 over UDP to ADDR (e.g. 127.0.0.1:14550), at the flight's pace
                  (about 50 times real time); needs a build with `--features mavlink`
  -h, --help      this text";

struct Args {
    laws: String,
    telemetry: Option<std::net::SocketAddr>,
    seed: u64,
    /// `None`: the default for the vehicle (`fcs_config_for`).
    config: Option<FcsConfig>,
    out: PathBuf,
}

fn args() -> Args {
    use common::{Long, Short};
    common::parse_args(USAGE, |p| {
        let (mut seed, mut config, mut out) = (1, None, None);
        let mut telemetry = None;
        let mut laws = "thesis".to_owned();
        while let Some(arg) = p.next()? {
            match arg {
                Long("seed") => seed = common::value(p, "--seed")?,
                Long("laws") => laws = common::choice(p, "--laws", &Laws::NAMES)?.to_owned(),
                Long("config") => {
                    let path = PathBuf::from(p.value()?);
                    let text = fs::read_to_string(&path)
                        .map_err(|e| format!("--config {}: {e}", path.display()))?;
                    config = Some(
                        FcsConfig::from_toml_str(&text)
                            .map_err(|e| format!("--config {}: {e}", path.display()))?,
                    );
                }
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Long("telemetry") => telemetry = Some(common::value(p, "--telemetry")?),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        Ok(Args {
            laws,
            telemetry,
            seed,
            config,
            out: common::out_dir("sitl_profile", out),
        })
    })
}

/// The profile's figures of the two flights, for people: a leg not flown reads so, not NaN.
fn figures_rows(truth: &ProfileFigures, sitl: &ProfileFigures) -> Vec<[String; 3]> {
    use mav::sim::report::number;
    let both = |f: &dyn Fn(&ProfileFigures) -> String| [f(truth), f(sitl)];
    let mut rows = Vec::new();
    for (k, leg) in ["cruise (north)", "return (south)"].iter().enumerate() {
        let [a, b] = both(&|p| number(p.cruise_altitude_error_m[k], 3, "m", "leg not flown"));
        rows.push([format!("{leg}: max |h - h_ref| from entry"), a, b]);
    }
    let [a, b] = both(&|p| {
        let e = p.reversal_error_rad.map(f64::to_degrees);
        match e[0].is_finite() {
            true => format!(
                "{} / {}",
                number(e[0], 2, "deg", "-"),
                number(e[1], 3, "deg", "-")
            ),
            false => "no return leg".into(),
        }
    });
    rows.push(["heading error at return entry / at the end".into(), a, b]);
    let [a, b] = both(&|p| number(p.turn_radius_m, 2, "m", "no turn flown"));
    rows.push(["half-turn radius (circle fit of the track)".into(), a, b]);
    let [a, b] = both(&|p| number(p.duration_s, 1, "s", "not flown"));
    rows.push(["duration".into(), a, b]);
    rows
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), mav::sim::flights::FlightError> {
    let a = args();
    let aircraft = thesis_aircraft();
    let profile = CombinedProfile::new(&aircraft)?;
    let options = SimOptions {
        duration_s: 400.0,
        physics_dt_s: 0.01,
        ..Default::default()
    };
    let laws = Laws::named(&a.laws, &mav::aero::thesis::thesis_mav())?;
    let t0 = Instant::now();
    let truth = fly_with(
        &aircraft,
        &profile.start,
        profile.modes.clone(),
        CombinedProfile::FIRST,
        CombinedProfile::LAST,
        &options,
        &laws,
    )?;
    let t_truth = t0.elapsed();
    let sitl_options = SitlOptions {
        seed: a.seed,
        fcs: match a.config {
            Some(c) => c,
            None => mav::sim::sitl::fcs_config_for(&aircraft)?,
        },
        log: true,
        telemetry: a.telemetry.map(|address| mav::hil::TelemetryConfig {
            address,
            ..Default::default()
        }),
        ..Default::default()
    };
    let t1 = Instant::now();
    let sitl = fly_sitl(
        &aircraft,
        &profile.start,
        profile.modes,
        CombinedProfile::FIRST,
        CombinedProfile::LAST,
        &options,
        &laws,
        &sitl_options,
    )?;
    let t_sitl = t1.elapsed();
    let stop = |f: &mav::sim::flights::Flight<ProfileMode>| {
        let m = mav::sim::report::metrics(f, 0.0);
        match m.departure {
            Some(d) => format!("DEPARTED: {d}"),
            None => stop_text(&f.recording, "profile complete"),
        }
    };
    outln!(
        "Combined profile (thesis ch.4 sec.8.4), {} laws, sensor seed {}: true states {:.1} ms, software in the loop {:.1} ms ({:.1}x)",
        a.laws,
        a.seed,
        t_truth.as_secs_f64() * 1e3,
        t_sitl.as_secs_f64() * 1e3,
        t_sitl.as_secs_f64() / t_truth.as_secs_f64(),
    );
    let (ft, fs_) = (profile_figures(&truth), profile_figures(&sitl.flight));
    let mut t = Table::new(&["metric", "true states", "software in the loop"]);
    t.row(&["flight", &stop(&truth), &stop(&sitl.flight)]);
    for [what, x, y] in figures_rows(&ft, &fs_) {
        t.row(&[&what, &x, &y]);
    }
    let rms = sitl.attitude_rms_rad(0.0).map(f64::to_degrees);
    t.row(&[
        "attitude estimate RMS error (roll / pitch / heading)",
        "exact (true states)",
        &format!("{:.2} / {:.2} / {:.2} deg", rms[0], rms[1], rms[2]),
    ]);
    outln!("{t}");
    outln!("  flight computer: {}", sitl.counters);
    outln!("  IMU decoder: {}", sitl.decoder);
    for c in &sitl.changes {
        outln!("  {c}");
    }
    fs::create_dir_all(&a.out).map_err(mav::sim::report::at(&a.out))?;
    let csv = a.out.join("sitl.csv");
    write_sitl_csv(&sitl, fs::File::create(&csv)?)?;
    if let Some(log) = &sitl.log {
        fs::write(a.out.join("sitl.mavlog"), log)?;
    }
    mav::sim::report::write_group(
        &a.out,
        "profile",
        "Combined profile (Figs 4.25-4.26)",
        &[
            mav::sim::report::Run {
                name: "true_states",
                label: "true states",
                flight: &truth,
            },
            mav::sim::report::Run {
                name: "sitl",
                label: "software in the loop",
                flight: &sitl.flight,
            },
        ],
    )?;
    let order = [
        ProfileMode::Climb,
        ProfileMode::Cruise,
        ProfileMode::Turn,
        ProfileMode::Return,
        ProfileMode::Done,
    ];
    write_sitl_plots(&a.out, "sitl", &sitl, &order)?;
    outln!(
        "  wrote {}, the flight log sitl.mavlog and CSV / SVG plots (profile_*, sitl_*) into {}",
        csv.display(),
        a.out.display()
    );
    Ok(())
}
