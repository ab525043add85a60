//! The thesis's hardware-in-the-loop pitch tests (ch.5 sec.3, Figs 5.12-5.15) on the real
//! driver path: the pitch autopilot of ch.4 sec.7.1 in the flight computer, LandMark 10 bytes
//! in and servo-board bytes out over pseudo-terminals, the plant emulator at the other end,
//! in real time. A 0.5 rad sinusoidal and a 0.1 rad step pitch command in level cruise at
//! 15 m/s (the thesis's simulation test); with `--table`, the prototype resting on the table
//! at 90 deg pitch under the 0.8 rad and 0.5 rad commands of the thesis's test of the real
//! model. Prints the thesis's numbers beside ours; writes `pitch_test.csv` and
//! `pitch_test.svg` into target/mav-out/hil_pitch_test/.
//!
//! `cargo run --release --example hil_pitch_test -- [--table]`

mod common;

use common::outln;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use mav::hil::ComputerIo;
use mav::sim::flights::{FlightError, Laws, profile_trims, thesis_aircraft};
use mav::sim::pitch_test::{PitchSample, PitchTest, PitchTestMode, analyse, setup};
use mav::sim::plot::Plot;
use mav::sim::pty::{PtyOptions, fly_on_ptys};
use mav::sim::report::PALETTE;
use mav::sim::sitl::{SitlOptions, flight_computer};

const USAGE: &str = "\
The thesis's hardware-in-the-loop pitch tests (ch.5 sec.3) in real time on pseudo-terminals.

Usage: cargo run --release --example hil_pitch_test -- [OPTIONS]

Options:
  --table       the prototype on the table at 90 deg pitch (0.8 rad sine, 0.5 rad step, as
                the thesis's test of the real model), instead of level cruise at 15 m/s
                (0.5 rad sine, 0.1 rad step, the thesis's simulation test)
  --period S    the sine's period, 1 to 20 s (default 4; the thesis does not give it)
  --out DIR     where to write pitch_test.csv and pitch_test.svg
  -h, --help    this text";

struct Args {
    table: bool,
    period_s: f64,
    out: Option<PathBuf>,
}

fn args() -> Args {
    use common::{Long, Short};
    common::parse_args(USAGE, |p| {
        let (mut table, mut period_s, mut out) = (false, 4.0, None);
        while let Some(arg) = p.next()? {
            match arg {
                Long("table") => table = true,
                Long("period") => period_s = common::positive(p, "--period")?,
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        if !(1.0..=20.0).contains(&period_s) {
            return Err(format!("--period must be 1 to 20 s, got {period_s}").into());
        }
        Ok(Args {
            table,
            period_s,
            out,
        })
    })
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), FlightError> {
    let a = args();
    let stop = Arc::new(AtomicBool::new(false));
    if let Err(e) = mav::hil::stop_on_interrupt(Arc::clone(&stop)) {
        outln!("Ctrl-C will end the process at once (no handler: {e})");
    }
    let dir = common::out_dir("hil_pitch_test", a.out.clone());
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let aircraft = thesis_aircraft();
    let trims = profile_trims(&aircraft, 100.0)?;
    let level = &trims.level;
    let mut sitl = SitlOptions::default();
    // the failsafe holds the level trim (docs/flight-computer.md, "Failsafe positions")
    sitl.fcs.failsafe.surfaces = level.controls.surfaces;
    sitl.fcs.failsafe.thrust_n = level.controls.thrust_n;
    let base = if a.table {
        PitchTest::THESIS_PROTOTYPE
    } else {
        PitchTest::THESIS_SIMULATION
    };
    let test = PitchTest {
        period_s: a.period_s,
        ..base
    };
    let (bench, modes) = setup(&test, level, a.table, aircraft.gravity_mps2())?;
    let fcs = flight_computer(&modes, PitchTestMode::Hold, &Laws::THESIS, &sitl.fcs)?;
    let mut io = ComputerIo::new(fcs, &sitl.lm10)?;
    // the computer aligns in a few steps; the test then runs its schedule, and ends held
    let seconds = test.duration_s() + 1.0;
    outln!(
        "HIL pitch test (thesis ch.5 sec.3), {}: {:.1} rad sine of period {:.1} s, {:.1} rad step; \
         {seconds:.1} s in real time over pseudo-terminals",
        if a.table {
            "the prototype on the table at 90 deg pitch"
        } else {
            "level cruise at 15 m/s, 100 m"
        },
        test.sine_rad,
        test.period_s,
        test.step_rad
    );
    let mut samples = Vec::with_capacity((seconds * sitl.fcs.rate_hz) as usize + 16);
    let options = PtyOptions::new(seconds, bench, sitl);
    let ready = |imu: &str, servo: &str| {
        outln!("the flight computer on pseudo-terminals: IMU {imu}, servos {servo}");
    };
    let flight = fly_on_ptys(&aircraft, &mut io, &options, &stop, ready, |step, _| {
        if samples.len() < samples.capacity() {
            samples.push(PitchSample::of(&step.output));
        }
    })?;
    outln!("runner: {}", flight.summary);
    if stop.load(Ordering::Relaxed) {
        outln!("stopped by Ctrl-C");
        std::process::exit(130);
    }
    // CSV and the figure of the thesis's layout (command and feedback, delta_HT)
    let csv = dir.join("pitch_test.csv");
    let mut w = std::io::BufWriter::new(
        std::fs::File::create(&csv).map_err(|e| format!("{}: {e}", csv.display()))?,
    );
    writeln!(w, "t_s,mode,command_rad,pitch_rad,delta_ht_rad")?;
    for s in &samples {
        writeln!(
            w,
            "{:.2},{},{:.5},{:.5},{:.5}",
            s.t_s,
            s.mode.name(),
            s.command_rad,
            s.pitch_rad,
            s.delta_ht_rad
        )?;
    }
    w.flush()?;
    let series = |f: fn(&PitchSample) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.t_s, f(s))).collect()
    };
    let svg = Plot::new(
        "HIL pitch test: command, feedback and delta_HT (thesis Figs 5.12-5.15)",
        "t [s]",
        "rad",
    )
    .line("pitch command", PALETTE[0], series(|s| s.command_rad))
    .line(
        "pitch (flight computer)",
        PALETTE[1],
        series(|s| s.pitch_rad),
    )
    .line("delta_HT command", PALETTE[2], series(|s| s.delta_ht_rad))
    .to_svg();
    std::fs::write(dir.join("pitch_test.svg"), svg)?;
    outln!("wrote {} and pitch_test.svg", csv.display());
    let r = analyse(&samples)?;
    let mut claims = common::Claims::new();
    if a.table {
        claims.add(
            "sine 0.8 rad: delta_HT at the command's crest (Fig 5.13)",
            "negative (nose-up moment)",
            &format!("{:+.3} rad", r.sine.delta_ht_at_peak_rad),
        );
        claims.add(
            "sine 0.8 rad: largest delta_HT change",
            "not stated",
            &format!("{:.3} rad", r.sine.delta_ht_rad),
        );
        claims.add(
            "step 0.5 rad: largest delta_HT change (Fig 5.15)",
            "same pattern as Fig 5.14",
            &format!("{:.3} rad", r.step.delta_ht_rad),
        );
        claims.add(
            "pitch change on the table (held still)",
            "none",
            &format!("{:.4} rad", r.sine.pitch_rad.max(r.step.pitch_rad)),
        );
    } else {
        claims.add(
            "sine 0.5 rad: pitch change (Fig 5.12)",
            "about 0.3 rad",
            &format!("{:.3} rad", r.sine.pitch_rad),
        );
        claims.add(
            "sine 0.5 rad: delta_HT change (Fig 5.12)",
            "about 0.02 rad",
            &format!("{:.3} rad", r.sine.delta_ht_rad),
        );
        claims.add(
            "step 0.1 rad: pitch change (Fig 5.14)",
            "not stated",
            &format!("{:.3} rad", r.step.pitch_rad),
        );
        claims.add(
            "step 0.1 rad: largest delta_HT change (Fig 5.14)",
            "not stated",
            &format!("{:.3} rad", r.step.delta_ht_rad),
        );
    }
    if let (Some(p50), Some(p99)) = (
        flight.summary.latency_quantile_us(0.5),
        flight.summary.latency_quantile_us(0.99),
    ) {
        claims.add(
            "loop rate; IMU frame to servo bytes latency p50 / p99",
            "<= 50 Hz (35-byte wait, ch.5)",
            &format!("100 Hz; {p50:.0} / {p99:.0} us"),
        );
    }
    claims.print();
    Ok(())
}
