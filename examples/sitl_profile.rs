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
use mav::sim::flights::{CombinedProfile, Laws, ProfileMode, fly, thesis_aircraft};
use mav::sim::report::{ProfileFigures, claim_row, profile_figures};
use mav::sim::sitl::{SitlOptions, fly_sitl, write_sitl_csv, write_sitl_plots};

const USAGE: &str = "\
The combined profile on true states and through the whole software path (software in the
loop): IMU bytes, decoder, estimator, autopilot, servo bytes, servo model.

Usage: cargo run --release --example sitl_profile -- [OPTIONS]

Options:
  --seed N        seed of every sensor's noise (default 1)
  --config FILE   flight-computer configuration, TOML (fields not given keep their
                  defaults; docs/flight-computer.md lists them)
  --out DIR       output directory (default $CARGO_TARGET_DIR/mav-out/sitl_profile,
                  else target/mav-out/sitl_profile)
  --telemetry ADDR  MAVLink 2 over UDP to ADDR (e.g. 127.0.0.1:14550), at the flight's pace
                  (about 50 times real time); needs a build with `--features mavlink`
  -h, --help      this text";

struct Args {
    telemetry: Option<std::net::SocketAddr>,
    seed: u64,
    config: FcsConfig,
    out: PathBuf,
}

fn args() -> Args {
    use common::{Long, Short};
    common::parse_args(USAGE, |p| {
        let (mut seed, mut config, mut out) = (1, FcsConfig::default(), None);
        let mut telemetry = None;
        while let Some(arg) = p.next()? {
            match arg {
                Long("seed") => seed = common::value(p, "--seed")?,
                Long("config") => {
                    let path = PathBuf::from(p.value()?);
                    let text = fs::read_to_string(&path)
                        .map_err(|e| format!("--config {}: {e}", path.display()))?;
                    config = FcsConfig::from_toml_str(&text)
                        .map_err(|e| format!("--config {}: {e}", path.display()))?;
                }
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Long("telemetry") => telemetry = Some(common::value(p, "--telemetry")?),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        Ok(Args {
            telemetry,
            seed,
            config,
            out: common::out_dir("sitl_profile", out),
        })
    })
}

fn figures_rows(truth: &ProfileFigures, sitl: &ProfileFigures) -> Vec<(String, String, String)> {
    let mut rows = Vec::new();
    for (k, leg) in ["cruise (north)", "return (south)"].iter().enumerate() {
        rows.push((
            format!("{leg}: max |h - h_ref| from entry"),
            format!("{:.3} m", truth.cruise_altitude_error_m[k]),
            format!("{:.3} m", sitl.cruise_altitude_error_m[k]),
        ));
    }
    rows.push((
        "heading reversal: error at return entry / 10 s later".into(),
        format!(
            "{:.2} / {:.3} deg",
            truth.reversal_error_rad[0].to_degrees(),
            truth.reversal_error_rad[1].to_degrees()
        ),
        format!(
            "{:.2} / {:.3} deg",
            sitl.reversal_error_rad[0].to_degrees(),
            sitl.reversal_error_rad[1].to_degrees()
        ),
    ));
    rows.push((
        "half-turn radius (circle fit of the track)".into(),
        format!("{:.2} m", truth.turn_radius_m),
        format!("{:.2} m", sitl.turn_radius_m),
    ));
    rows.push((
        "duration".into(),
        format!("{:.1} s", truth.duration_s),
        format!("{:.1} s", sitl.duration_s),
    ));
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
    let t0 = Instant::now();
    let truth = fly(
        &aircraft,
        &profile.start,
        profile.modes.clone(),
        CombinedProfile::FIRST,
        CombinedProfile::LAST,
        &options,
    )?;
    let t_truth = t0.elapsed();
    let sitl_options = SitlOptions {
        seed: a.seed,
        fcs: a.config,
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
        &Laws::THESIS,
        &sitl_options,
    )?;
    let t_sitl = t1.elapsed();
    outln!(
        "combined profile (thesis ch.4 sec.8.4): true states {:.1} ms, software in the loop {:.1} ms ({:.1}x), seed {}",
        t_truth.as_secs_f64() * 1e3,
        t_sitl.as_secs_f64() * 1e3,
        t_sitl.as_secs_f64() / t_truth.as_secs_f64(),
        a.seed
    );
    let (ft, fs_) = (profile_figures(&truth), profile_figures(&sitl.flight));
    outln!(
        "{}",
        claim_row("metric", "true states", "software in the loop")
    );
    for (what, x, y) in figures_rows(&ft, &fs_) {
        outln!("{}", claim_row(&what, &x, &y));
    }
    let rms = sitl.attitude_rms_rad(0.0);
    outln!(
        "{}",
        claim_row(
            "attitude estimate RMS error (roll / pitch / heading)",
            "exact (true states)",
            &format!(
                "{:.2} / {:.2} / {:.2} deg",
                rms[0].to_degrees(),
                rms[1].to_degrees(),
                rms[2].to_degrees()
            ),
        )
    );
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
