//! The thesis's combined profile (ch.4 §8.4, Figs 4.25-4.26): climb 100 -> 150 m at 1 m/s,
//! cruise, a half-circle turn, and back towards the start, on the nonlinear 6-DOF model with
//! the thesis's Table 4.7 loops. Prints the mode changes and a metric summary beside the
//! thesis's claims (`mav::sim::report::profile_figures`); writes a CSV time history and SVG plots
//! into target/mav-out/combined_profile/ (`mav::sim::report::out_dir`).
//!
//! `cargo run --release --example combined_profile`

mod common;

use common::outln;
use std::fs;
use std::time::Instant;

use mav::dynamics::simulation::SimOptions;
use mav::sim::flights::{CombinedProfile, fly, thesis_aircraft};
use mav::sim::report::profile_figures;

fn main() -> Result<(), mav::sim::flights::FlightError> {
    let dir = common::out_only(
        "combined_profile",
        "The thesis's combined profile: climb, cruise, half turn, return (ch.4 sec.8.4, Figs 4.25-4.26).",
    );
    let aircraft = thesis_aircraft();
    let profile = CombinedProfile::new(&aircraft)?;
    // RK4 physics at the 100 Hz control rate: tests/physics_rate.rs shows it gives the 1 kHz
    // trajectory within 1 cm on this profile.
    let options = SimOptions {
        duration_s: 400.0,
        physics_dt_s: 0.01,
        ..Default::default()
    };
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
        "combined profile (thesis ch.4 sec.8.4): {:.1} s of flight in {:.1} ms ({:.0}x real time)",
        rec.final_time_s,
        elapsed.as_secs_f64() * 1e3,
        rec.final_time_s / elapsed.as_secs_f64()
    );
    let mut last = None;
    for (s, m) in rec.samples.iter().zip(&flight.modes) {
        if last != Some(*m) {
            let e = s.state.euler();
            outln!(
                "  t = {:6.1} s  {:<7?} h = {:7.2} m  V = {:5.2} m/s  heading = {:7.2} deg  bank = {:6.2} deg  N = {:8.1} E = {:7.1}",
                s.t_s,
                m,
                s.state.altitude_m(),
                s.air.airspeed_mps,
                e.yaw_rad.to_degrees(),
                e.roll_rad.to_degrees(),
                s.state.position_ned.north(),
                s.state.position_ned.east()
            );
            last = Some(*m);
        }
    }
    let f = rec.final_state;
    outln!(
        "  end: h = {:.2} m, heading = {:.1} deg, position N {:.1} E {:.1}, stop: {}",
        f.altitude_m(),
        f.euler().yaw_rad.to_degrees(),
        f.position_ned.north(),
        f.position_ned.east(),
        rec.stop
    );
    let p = profile_figures(&flight);
    common::claim("metric", "thesis (Figs 4.25-4.26)", "ours");
    for (k, leg) in ["cruise (north)", "return (south)"].iter().enumerate() {
        common::claim(
            &format!("{leg}: max |h - h_ref| from entry"),
            "altitude held (goal < 1 m)",
            &format!("{:.3} m", p.cruise_altitude_error_m[k]),
        );
    }
    common::claim(
        "heading reversal: error at return entry / end",
        "reversed (goal < 10 deg)",
        &format!(
            "{:.2} / {:.3} deg",
            p.reversal_error_rad[0].to_degrees(),
            p.reversal_error_rad[1].to_degrees()
        ),
    );
    common::claim(
        "half-turn radius (circle fit of the track)",
        "75 m (sec.8.3 turn)",
        &format!("{:.2} m", p.turn_radius_m),
    );
    common::claim(
        "duration",
        "about 200 s (our schedule)",
        &format!("{:.1} s", p.duration_s),
    );
    fs::create_dir_all(&dir)?;
    mav::sim::report::write_recording_csv(rec, fs::File::create(dir.join("history.csv"))?)?;
    outln!("  wrote {}", dir.join("history.csv").display());
    mav::sim::report::write_group(
        &dir,
        "profile",
        "Combined profile (Figs 4.25-4.26)",
        &[mav::sim::report::Run {
            name: "table_4_7",
            flight: &flight,
        }],
    )?;
    outln!(
        "  wrote CSV and SVG plots (profile_*) into {}",
        dir.display()
    );
    Ok(())
}
