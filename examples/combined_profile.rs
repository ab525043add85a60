//! The thesis's combined profile (ch.4 §8.4, Figs 4.25-4.26): climb 100 -> 150 m at 1 m/s,
//! cruise, a half-circle turn, and back towards the start, on the nonlinear 6-DOF model with
//! the thesis's Table 4.7 loops. Prints the mode changes and a metric summary beside the
//! thesis's claims (`mav::sim::report::profile_figures`); writes the time history
//! `profile.csv` (`mav::sim::report::write_csv`, 100 Hz unless `--csv-hz` says otherwise) and
//! the SVG plots `profile_*.svg` into `--out DIR`.
//!
//! `cargo run --release --example combined_profile`

mod common;

use common::{Long, Short, outln};
use std::fs;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use mav::dynamics::SimOptions;
use mav::sim::flights::{CombinedProfile, fly, thesis_aircraft};
use mav::sim::report::{self, DEFAULT_CSV_HZ, Table, profile_figures};

const NAME: &str = "combined_profile";

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), mav::sim::flights::FlightError> {
    let usage = format!(
        "The thesis's combined profile: climb, cruise, half turn, return (ch.4 sec.8.4, Figs 4.25-4.26).\n\n\
         Usage: cargo run --release --example {NAME} -- [--out DIR] [--csv-hz HZ]\n\n\
         Options:\n  --out DIR     output directory (default $CARGO_TARGET_DIR/mav-out/{NAME},\n                \
         else target/mav-out/{NAME})\n  --csv-hz HZ   rows per second of profile.csv: the 100 Hz control rate (default)\n                \
         divided by a whole number (50, 20, 10, 1, ...)\n  -h, --help    this text"
    );
    // RK4 physics at the 100 Hz control rate: tests/physics_rate.rs shows it gives the 1 kHz
    // trajectory within 1 cm on this profile.
    let options = SimOptions {
        duration_s: 400.0,
        physics_dt_s: 0.01,
        ..Default::default()
    };
    let sample_dt_s = options.control_dt_s * options.record_every as f64;
    let (out, stride) = common::parse_args(&usage, |p| {
        let mut out = None;
        let mut stride = report::csv_stride(sample_dt_s, DEFAULT_CSV_HZ)?;
        while let Some(arg) = p.next()? {
            match arg {
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Long("csv-hz") => {
                    let hz = common::positive(p, "--csv-hz")?;
                    stride = report::csv_stride(sample_dt_s, hz).map_err(lexopt::Error::from)?;
                }
                Short('h') | Long("help") => common::help(&usage),
                _ => return Err(arg.unexpected()),
            }
        }
        Ok((out, stride))
    });
    let dir = common::out_dir(NAME, out);
    let aircraft = thesis_aircraft();
    let profile = CombinedProfile::new(&aircraft)?;
    let t0 = Instant::now();
    let flight = fly(
        &aircraft,
        &profile.start,
        profile.modes,
        CombinedProfile::FIRST,
        CombinedProfile::LAST,
        &options,
    )?;
    let elapsed = t0.elapsed();
    let rec = &flight.recording;

    outln!(
        "Combined profile (thesis ch.4 sec.8.4): {:.1} s of flight in {:.1} ms ({:.0}x real time), {}",
        rec.final_time_s,
        elapsed.as_secs_f64() * 1e3,
        rec.final_time_s / elapsed.as_secs_f64(),
        report::stop_text(rec, "profile complete")
    );
    outln!();
    outln!("{}\n", report::mode_changes(&flight));
    let p = profile_figures(&flight);
    let mut t = Table::new(&["metric", "thesis (Figs 4.25-4.26)", "ours"]);
    for (k, leg) in ["cruise (north)", "return (south)"].iter().enumerate() {
        t.row(&[
            &format!("{leg}: max |h - h_ref| from entry"),
            "altitude held (goal < 1 m)",
            &report::number(p.cruise_altitude_error_m[k], 3, "m", "leg not flown"),
        ]);
    }
    t.row(&[
        "heading error at return entry / at the end",
        "reversed (goal < 10 deg)",
        &format!(
            "{} / {}",
            report::number(
                p.reversal_error_rad[0].to_degrees(),
                2,
                "deg",
                "no return leg"
            ),
            report::number(
                p.reversal_error_rad[1].to_degrees(),
                3,
                "deg",
                "no return leg"
            )
        ),
    ]);
    t.row(&[
        "half-turn radius (circle fit of the track)",
        "75 m (sec.8.3 turn, eq 3.46)",
        &report::number(p.turn_radius_m, 2, "m", "no turn flown"),
    ]);
    t.row(&[
        "duration",
        "not stated (our schedule)",
        &report::number(p.duration_s, 1, "s", "not flown"),
    ]);
    outln!("{t}");
    fs::create_dir_all(&dir).map_err(mav::sim::report::at(&dir))?;
    let csv = dir.join("profile.csv");
    report::write_csv(&flight, stride, fs::File::create(&csv)?)?;
    let plots = report::write_plots(
        &dir,
        "profile",
        "Combined profile (Figs 4.25-4.26)",
        &[report::Run {
            name: "thesis_laws",
            label: "Table 4.7 loops, calm air",
            flight: &flight,
        }],
    )?;
    outln!(
        "wrote {} ({:.0} Hz) and {} plots (profile_*.svg) into {}",
        csv.file_name().unwrap_or_default().to_string_lossy(),
        1.0 / (sample_dt_s * stride as f64),
        plots.len(),
        dir.display()
    );
    Ok(())
}
