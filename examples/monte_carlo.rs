//! Monte Carlo of the combined profile (beyond the thesis): N runs (default 500) with a random
//! constant wind (<= 5 m/s, any direction), light Dryden turbulence and +-10 % on the
//! aerodynamic coefficients and inertias, seeded, in parallel (rayon). Prints the success rate
//! and the distributions of the altitude error, bank and cross-track in the cruise segments;
//! writes histograms and a CSV of every run into target/mav-out/monte_carlo/.
//!
//! `cargo run --release --example monte_carlo -- --runs 500 --seed 1`
//! (`--airspeed-kp 0.6 --airspeed-ki 0.1` to try other airspeed-loop gains)
//! Physics at 200 Hz RK4 (`--physics-hz 1000` for the 1 kHz of the other examples; the
//! coarser step changes the trajectory by less than 1 cm, docs/flights.md).

mod common;

use common::outln;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use mav::dynamics::simulation::SimOptions;
use mav::sim::monte_carlo::{Outcome, Setup};
use mav::sim::report::{histogram_svg, quantiles};
use rayon::prelude::*;

const USAGE: &str = "\
Monte Carlo of the combined profile (beyond the thesis): random wind, light turbulence,
+-10 % on the aerodynamic coefficients and inertias, seeded.

Usage: cargo run --release --example monte_carlo -- [OPTIONS]

Options:
  --runs N           number of runs, 1 to 1000000 (default 500)
  --seed N           seed of the first run; run k uses seed + k (default 1)
  --physics-hz HZ    RK4 physics rate, a whole multiple of the 100 Hz control rate
                     (default 200)
  --airspeed-kp K    airspeed-loop P gain (default mav-control's AIRSPEED_GAINS)
  --airspeed-ki K    airspeed-loop I gain (default mav-control's AIRSPEED_GAINS)
  --out DIR          output directory (default $CARGO_TARGET_DIR/mav-out/monte_carlo,
                     else target/mav-out/monte_carlo)
  -h, --help         this text";

/// The command line.
struct Args {
    runs: u64,
    seed: u64,
    physics_hz: f64,
    airspeed_kp: f64,
    airspeed_ki: f64,
    out: std::path::PathBuf,
}

fn args() -> Args {
    use common::{Long, Short};
    let g = mav::control::autopilot::AIRSPEED_GAINS;
    common::parse_args(USAGE, |p| {
        let mut a = Args {
            runs: 500,
            seed: 1,
            physics_hz: 200.0,
            airspeed_kp: g.kp,
            airspeed_ki: g.ki,
            out: std::path::PathBuf::new(),
        };
        let mut out = None;
        while let Some(arg) = p.next()? {
            match arg {
                Long("runs") => a.runs = common::value(p, "--runs")?,
                Long("seed") => a.seed = common::value(p, "--seed")?,
                Long("physics-hz") => a.physics_hz = common::positive(p, "--physics-hz")?,
                Long("airspeed-kp") => a.airspeed_kp = common::value(p, "--airspeed-kp")?,
                Long("airspeed-ki") => a.airspeed_ki = common::value(p, "--airspeed-ki")?,
                Long("out") => out = Some(std::path::PathBuf::from(p.value()?)),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        if !(1..=1_000_000).contains(&a.runs) {
            return Err(format!("--runs must be 1 to 1000000, got {}", a.runs).into());
        }
        if a.seed.checked_add(a.runs).is_none() {
            return Err(format!("--seed {} + --runs {} overflows", a.seed, a.runs).into());
        }
        a.out = common::out_dir("monte_carlo", out);
        Ok(a)
    })
}

fn main() -> Result<(), mav::sim::flights::FlightError> {
    let a = args();
    let (runs, base, physics_hz) = (a.runs, a.seed, a.physics_hz);
    let mut setup = Setup::new(SimOptions {
        duration_s: 400.0,
        physics_dt_s: 1.0 / physics_hz,
        ..Default::default()
    })?;
    // Airspeed-loop gains (default: mav-control's AIRSPEED_GAINS, the ones of the wind tests).
    setup.laws.airspeed_gains = Some(mav::control::PidGains {
        kp: a.airspeed_kp,
        ki: a.airspeed_ki,
        kd: 0.0,
    });
    let done = AtomicUsize::new(0);
    let t0 = Instant::now();
    // A progress bar with its estimated time left, on a terminal only (not into a log file).
    let bar_on = std::io::stderr().is_terminal();
    eprintln!(
        "monte carlo: {runs} runs on {} threads",
        rayon::current_num_threads()
    );
    let out: Vec<Outcome> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let o = setup.run(base + k);
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if bar_on && (n % (runs as usize / 50).max(1) == 0 || n == runs as usize) {
                let bar = n * 40 / runs as usize;
                let spent = t0.elapsed().as_secs_f64();
                let left = spent / n as f64 * (runs as usize - n) as f64;
                eprint!(
                    "\r  [{:<40}] {n}/{runs}, about {left:.0} s left ",
                    "#".repeat(bar)
                );
            }
            o
        })
        .collect();
    let elapsed = t0.elapsed().as_secs_f64();
    if bar_on {
        eprintln!();
    }
    let ok = out.iter().filter(|o| o.success).count();
    let completed = out.iter().filter(|o| o.completed).count();
    let flown: f64 = out.iter().map(|o| o.duration_s).sum();
    outln!(
        "Monte Carlo of the combined profile: {runs} runs in {elapsed:.2} s ({:.0} s of flight, {:.0}x real time), physics {physics_hz} Hz",
        flown,
        flown / elapsed
    );
    outln!(
        "  wind <= 5 m/s any direction, light Dryden (W20 7.72 m/s), +-10 % on 14 aero coefficient curves and 3 inertias; beyond-thesis laws"
    );
    outln!(
        "  success (all modes, |h - h_ref| < {} m and cross-track < {} m in cruise after {} s): {ok}/{runs} = {:.1} %; completed {completed}/{runs}",
        setup.criteria.altitude_error_m,
        setup.criteria.cross_track_m,
        setup.criteria.settle_s,
        100.0 * ok as f64 / runs as f64
    );
    let col = |f: fn(&Outcome) -> f64| out.iter().map(f).collect::<Vec<f64>>();
    let alt = col(|o| o.altitude_error_m);
    let bank = col(|o| o.bank_rad.to_degrees());
    let xt = col(|o| o.cross_track_m);
    outln!(
        "  {:<34} {:>9} {:>9} {:>9} {:>9}",
        "in cruise (after 10 s)",
        "min",
        "median",
        "p95",
        "max"
    );
    for (name, v) in [
        ("max |h - h_ref| [m]", &alt),
        ("max |bank| [deg]", &bank),
        ("max |cross-track| [m]", &xt),
    ] {
        let (a, b, c, d) = quantiles(v);
        outln!("  {name:<34} {a:>9.3} {b:>9.3} {c:>9.3} {d:>9.3}");
    }
    let failed: Vec<&Outcome> = out.iter().filter(|o| !o.success).collect();
    for o in failed.iter().take(5) {
        let [n, e, d] = o.dispersion.wind_ned;
        let how = match (&o.error, o.completed) {
            (Some(err), _) => format!("simulation failed: {err}"),
            (None, true) => "completed every mode".to_owned(),
            (None, false) => "did not complete the profile".to_owned(),
        };
        outln!(
            "  failed: seed {}, wind N {n:.2} E {e:.2} D {d:.2} m/s, altitude error {:.2} m, \
             cross-track {:.1} m; {how}",
            o.dispersion.seed,
            o.altitude_error_m,
            o.cross_track_m,
        );
    }
    if failed.len() > 5 {
        outln!(
            "  ... and {} more (runs.csv lists every run)",
            failed.len() - 5
        );
    }
    let dir = a.out;
    std::fs::create_dir_all(&dir)?;
    std::fs::write(
        dir.join("hist_altitude_error.svg"),
        histogram_svg("Monte Carlo: max |h - h_ref| in cruise", "m", &alt, 30),
    )?;
    std::fs::write(
        dir.join("hist_bank.svg"),
        histogram_svg("Monte Carlo: max |bank| in cruise", "deg", &bank, 30),
    )?;
    std::fs::write(
        dir.join("hist_cross_track.svg"),
        histogram_svg("Monte Carlo: max |cross-track| in cruise", "m", &xt, 30),
    )?;
    mav::sim::monte_carlo::write_outcomes_csv(&out, std::fs::File::create(dir.join("runs.csv"))?)?;
    outln!("  wrote histograms and runs.csv into {}", dir.display());
    Ok(())
}
