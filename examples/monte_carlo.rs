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

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use mav::dynamics::simulation::SimOptions;
use mav::sim::monte_carlo::{Outcome, Setup};
use mav::sim::report::{histogram_svg, out_dir, quantiles};
use rayon::prelude::*;

fn arg(name: &str, default: f64) -> Result<f64, String> {
    let args: Vec<String> = std::env::args().collect();
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| format!("{name} needs a number")),
    }
}

fn main() -> Result<(), mav::sim::flights::FlightError> {
    let runs = arg("--runs", 500.0)? as u64;
    let base = arg("--seed", 1.0)? as u64;
    let physics_hz = arg("--physics-hz", 200.0)?;
    let mut setup = Setup::new(SimOptions {
        duration_s: 400.0,
        physics_dt_s: 1.0 / physics_hz,
        ..Default::default()
    })?;
    // Airspeed-loop gains (default: mav-control's AIRSPEED_GAINS, the ones of the wind tests).
    let g = mav::control::autopilot::AIRSPEED_GAINS;
    setup.laws.airspeed_gains = Some(mav::control::PidGains {
        kp: arg("--airspeed-kp", g.kp)?,
        ki: arg("--airspeed-ki", g.ki)?,
        kd: 0.0,
    });
    let done = AtomicUsize::new(0);
    let t0 = Instant::now();
    eprintln!(
        "monte carlo: {runs} runs on {} threads",
        rayon::current_num_threads()
    );
    let out: Vec<Outcome> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let o = setup.run(base + k);
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if n % (runs as usize / 50).max(1) == 0 || n == runs as usize {
                let bar = n * 40 / runs as usize;
                eprint!("\r  [{:<40}] {n}/{runs}", "#".repeat(bar));
            }
            o
        })
        .collect();
    let elapsed = t0.elapsed().as_secs_f64();
    eprintln!();
    let ok = out.iter().filter(|o| o.success).count();
    let completed = out.iter().filter(|o| o.completed).count();
    let flown: f64 = out.iter().map(|o| o.duration_s).sum();
    println!(
        "Monte Carlo of the combined profile: {runs} runs in {elapsed:.2} s ({:.0} s of flight, {:.0}x real time), physics {physics_hz} Hz",
        flown,
        flown / elapsed
    );
    println!(
        "  wind <= 5 m/s any direction, light Dryden (W20 7.72 m/s), +-10 % on 14 aero coefficient curves and 3 inertias; beyond-thesis laws"
    );
    println!(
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
    println!(
        "  {:<34} {:>9} {:>9} {:>9} {:>9}",
        "in cruise (after 10 s)", "min", "median", "p95", "max"
    );
    for (name, v) in [
        ("max |h - h_ref| [m]", &alt),
        ("max |bank| [deg]", &bank),
        ("max |cross-track| [m]", &xt),
    ] {
        let (a, b, c, d) = quantiles(v);
        println!("  {name:<34} {a:>9.3} {b:>9.3} {c:>9.3} {d:>9.3}");
    }
    for o in out.iter().filter(|o| !o.success).take(5) {
        println!(
            "  failed: seed {} wind {:?} m/s, alt err {:.2} m, xt {:.1} m, completed {}, {:?}",
            o.dispersion.seed,
            o.dispersion.wind_ned.map(|x| (x * 100.0).round() / 100.0),
            o.altitude_error_m,
            o.cross_track_m,
            o.completed,
            o.error
        );
    }
    let dir = out_dir("monte_carlo");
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
    println!("  wrote histograms and runs.csv into {}", dir.display());
    Ok(())
}
