//! Monte Carlo campaigns of the combined profile (beyond the thesis): N runs (default 500)
//! with a random constant wind (<= 5 m/s, any direction), light Dryden turbulence and +-10 %
//! on the aerodynamic coefficients and inertias, seeded, in parallel (rayon). Prints the
//! success rate, the distributions of the altitude error, bank and cross-track in the cruise
//! segments, the failures by cause and phase and the parameters that go with failure; writes
//! the results file (CSV with the campaign's spec in its header) and histograms into
//! target/mav-out/monte_carlo/.
//!
//! `cargo run --release --example monte_carlo -- --runs 500 --seed 1`
//! `... -- --runs 10000 --shard 2/8` flies the runs k = 2 (mod 8) into runs-2-of-8.csv;
//! `... -- merge runs-*-of-8.csv` writes runs.csv and the statistics of the whole campaign
//! (byte for byte those of one unsharded run). docs/monte-carlo.md: running the shards on
//! Slurm, Kubernetes or GNU parallel.

mod common;

use common::outln;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use mav::dynamics::simulation::SimOptions;
use mav::sim::monte_carlo::{
    Outcome, Scenario, Setup, Shard, Summary, merge_results, mode_name, summarize, write_results,
};
use mav::sim::report::histogram_svg;
use rayon::prelude::*;

const USAGE: &str = "\
Monte Carlo of the combined profile (beyond the thesis): random wind, light turbulence,
+-10 % on the aerodynamic coefficients and inertias, seeded.

Usage: cargo run --release --example monte_carlo -- [OPTIONS]
       cargo run --release --example monte_carlo -- merge FILE... [--out DIR]

Options:
  --runs N           number of runs of the campaign, 1 to 1000000 (default 500)
  --seed N           seed of the first run; run k uses seed + k (default 1)
  --shard K/M        fly only the runs k = K (mod M), 0 <= K < M (default 0/1: all); the
                     results go to runs-K-of-M.csv, and 'merge' joins the M files
  --scenario NAME    profile (true states, the default) or sitl (the whole software path:
                     IMU bytes, decoder, flight computer, servo bytes, servo model)
  --physics-hz HZ    RK4 physics rate, a whole multiple of the 100 Hz control rate
                     (default 200)
  --laws NAME        energy (total-energy control with envelope protection; the default),
                     separate (altitude on the tail, airspeed on thrust) or thesis
                     (Table 4.7, thrust at trim); docs/flights.md
  --airspeed-kp K    airspeed-loop P gain of the separate laws (default mav-control's
                     AIRSPEED_GAINS)
  --airspeed-ki K    airspeed-loop I gain of the separate laws (default AIRSPEED_GAINS)
  --out DIR          output directory (default $CARGO_TARGET_DIR/mav-out/monte_carlo,
                     else target/mav-out/monte_carlo)
  -h, --help         this text

merge FILE...        reads the shard files of one campaign (any order), checks they are
                     the same campaign and every run is there once, writes runs.csv (the
                     file an unsharded run writes) and prints the campaign's statistics";

/// The command line.
struct Args {
    runs: u64,
    seed: u64,
    shard: Shard,
    scenario: Scenario,
    physics_hz: f64,
    airspeed_kp: f64,
    airspeed_ki: f64,
    laws: Option<String>,
    merge: Option<Vec<PathBuf>>,
    out: PathBuf,
}

fn custom(e: impl std::fmt::Display) -> lexopt::Error {
    lexopt::Error::Custom(e.to_string().into())
}

fn args() -> Args {
    use common::{Long, Short};
    let g = mav::control::autopilot::AIRSPEED_GAINS;
    common::parse_args(USAGE, |p| {
        let mut a = Args {
            runs: 500,
            seed: 1,
            shard: Shard::ALL,
            scenario: Scenario::Profile,
            physics_hz: 200.0,
            airspeed_kp: g.kp,
            airspeed_ki: g.ki,
            laws: None,
            merge: None,
            out: PathBuf::new(),
        };
        let mut out = None;
        while let Some(arg) = p.next()? {
            match arg {
                Long("runs") => a.runs = common::value(p, "--runs")?,
                Long("seed") => a.seed = common::value(p, "--seed")?,
                Long("shard") => {
                    let s: String = common::value(p, "--shard")?;
                    a.shard = Shard::parse(&s).map_err(custom)?;
                }
                Long("scenario") => {
                    let s: String = common::value(p, "--scenario")?;
                    a.scenario = Scenario::from_name(&s).map_err(custom)?;
                }
                Long("physics-hz") => a.physics_hz = common::positive(p, "--physics-hz")?,
                Long("airspeed-kp") => a.airspeed_kp = common::finite(p, "--airspeed-kp")?,
                Long("airspeed-ki") => a.airspeed_ki = common::finite(p, "--airspeed-ki")?,
                Long("laws") => {
                    a.laws = Some(
                        common::choice(p, "--laws", &mav::sim::flights::Laws::NAMES)?.to_owned(),
                    );
                }
                Long("out") => out = Some(PathBuf::from(p.value()?)),
                Short('h') | Long("help") => common::help(USAGE),
                lexopt::Arg::Value(v) if a.merge.is_none() && v == "merge" => {
                    a.merge = Some(Vec::new());
                }
                lexopt::Arg::Value(v) if a.merge.is_some() => {
                    if let Some(m) = a.merge.as_mut() {
                        m.push(PathBuf::from(v));
                    }
                }
                _ => return Err(arg.unexpected()),
            }
        }
        if matches!(&a.merge, Some(m) if m.is_empty()) {
            return Err(custom("merge needs the shard files to merge"));
        }
        if !(1..=1_000_000).contains(&a.runs) {
            return Err(custom(format!(
                "--runs must be 1 to 1000000, got {}",
                a.runs
            )));
        }
        if a.seed.checked_add(a.runs).is_none() {
            return Err(custom(format!(
                "--seed {} + --runs {} overflows",
                a.seed, a.runs
            )));
        }
        a.out = common::out_dir("monte_carlo", out);
        Ok(a)
    })
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), mav::sim::flights::FlightError> {
    let a = args();
    if let Some(files) = &a.merge {
        return merge(files, &a.out);
    }
    let (runs, base, physics_hz) = (a.runs, a.seed, a.physics_hz);
    let mut setup = Setup::new(SimOptions {
        duration_s: 400.0,
        physics_dt_s: 1.0 / physics_hz,
        ..Default::default()
    })?;
    setup.scenario = a.scenario;
    setup.set_laws(a.laws.as_deref().unwrap_or("energy"))?;
    // Airspeed-loop gains (default: mav-control's AIRSPEED_GAINS, the ones of the wind tests).
    setup.laws.airspeed_gains = Some(mav::control::PidGains {
        kp: a.airspeed_kp,
        ki: a.airspeed_ki,
        kd: 0.0,
    });
    let shard = a.shard;
    let mine: Vec<u64> = shard.runs(runs).collect();
    let threads = rayon::current_num_threads();
    eprintln!(
        "monte carlo: {} of {runs} runs (shard {shard}) on {threads} thread{}",
        mine.len(),
        if threads == 1 { "" } else { "s" }
    );
    let bar = progress(mine.len() as u64);
    let t0 = Instant::now();
    let out: Vec<Outcome> = mine
        .par_iter()
        .map(|&k| {
            let o = setup.run(base, k);
            bar.inc(1);
            o
        })
        .collect();
    let elapsed = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let summary = summarize(&out);
    outln!(
        "Monte Carlo of the combined profile ({} scenario): {} runs in {elapsed:.2} s ({:.0} s of flight, {:.0}x real time), physics {physics_hz} Hz",
        a.scenario.name(),
        out.len(),
        summary.flown_s,
        summary.flown_s / elapsed
    );
    report(&setup, &summary, &out);
    let dir = a.out;
    std::fs::create_dir_all(&dir).map_err(mav::sim::report::at(&dir))?;
    let name = if shard == Shard::ALL {
        "runs.csv".to_owned()
    } else {
        format!("runs-{}-of-{}.csv", shard.index, shard.count)
    };
    let spec = setup.spec_line(runs, base);
    write_results(&spec, shard, &out, std::fs::File::create(dir.join(&name))?)?;
    if shard == Shard::ALL {
        histograms(&dir, &out)?;
        outln!("  wrote histograms and {name} into {}", dir.display());
    } else {
        outln!("  wrote {name} into {}", dir.display());
    }
    Ok(())
}

/// A progress bar with the time left, on a terminal only (a file or a pipe gets no `\r`).
fn progress(n: u64) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    let style = indicatif::ProgressStyle::with_template(
        "  [{bar:40}] {pos}/{len} runs, {elapsed} spent, about {eta} left",
    );
    if let Ok(s) = style {
        bar.set_style(s.progress_chars("#>-"));
    }
    bar
}

fn merge(files: &[PathBuf], dir: &std::path::Path) -> Result<(), mav::sim::flights::FlightError> {
    let texts: Vec<String> = files
        .iter()
        .map(|f| std::fs::read_to_string(f).map_err(|e| format!("{}: {e}", f.display())))
        .collect::<Result<_, _>>()?;
    let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
    let (merged, out) = merge_results(&refs)?;
    let summary = summarize(&out);
    outln!(
        "Monte Carlo of the combined profile: {} runs merged from {} file{} ({:.0} s of flight)",
        out.len(),
        files.len(),
        if files.len() == 1 { "" } else { "s" },
        summary.flown_s
    );
    let mut setup = Setup::new(SimOptions::default())?;
    // the laws the campaign flew, from its spec line (`laws=NAME`)
    let spec = merged.lines().nth(1).unwrap_or_default();
    if let Some(name) = spec.split(' ').find_map(|kv| kv.strip_prefix("laws=")) {
        setup.set_laws(name)?;
    }
    report(&setup, &summary, &out);
    std::fs::create_dir_all(dir).map_err(mav::sim::report::at(dir))?;
    std::fs::write(dir.join("runs.csv"), merged)?;
    histograms(dir, &out)?;
    outln!("  wrote histograms and runs.csv into {}", dir.display());
    Ok(())
}

/// The statistics, the failures in words and the sensitivity ranking.
fn report(setup: &Setup, s: &Summary, out: &[Outcome]) {
    let runs = s.runs;
    let laws = match mav::sim::monte_carlo::laws_name(&setup.laws) {
        "energy" => "total-energy control with envelope protection",
        "thesis" => "the thesis laws (Table 4.7, thrust at trim)",
        _ => "separate altitude (tail) and airspeed (thrust) loops",
    };
    outln!(
        "  wind <= 5 m/s any direction, light Dryden (W20 7.72 m/s), +-10 % on 14 aero coefficient curves and 3 inertias; {laws}"
    );
    outln!(
        "  success (all modes, |h - h_ref| < {} m and cross-track < {} m in cruise after {} s): {}/{runs} = {:.1} %; completed {}/{runs}",
        setup.criteria.altitude_error_m,
        setup.criteria.cross_track_m,
        setup.criteria.settle_s,
        s.successes,
        100.0 * s.successes as f64 / runs.max(1) as f64,
        s.completed,
    );
    outln!(
        "  {:<34} {:>9} {:>9} {:>9} {:>9}",
        "in cruise (after 10 s)",
        "min",
        "median",
        "p95",
        "max"
    );
    let cell = |v: f64| {
        if v.is_finite() {
            format!("{v:>9.3}")
        } else {
            format!("{:>9}", "none")
        }
    };
    for (name, (a, b, c, d)) in [
        "max |h - h_ref| [m]",
        "max |bank| [deg]",
        "max |cross-track| [m]",
    ]
    .iter()
    .zip(s.quantiles)
    {
        outln!(
            "  {name:<34} {} {} {} {}",
            cell(a),
            cell(b),
            cell(c),
            cell(d)
        );
    }
    // the angle of attack against the envelope, and what the protections did
    let alpha_max = out
        .iter()
        .map(|o| o.alpha_max_rad)
        .filter(|a| a.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let model_hi = setup.vehicle.aero.spec().envelope.alpha_rad[1];
    let limit = setup.laws.envelope.map_or(String::new(), |e| {
        format!(", alpha limit {:.3} rad", e.alpha_max_rad)
    });
    if alpha_max.is_finite() {
        outln!(
            "  largest angle of attack of any run: {alpha_max:.3} rad ({:.1} deg; model's data end at {model_hi:.3} rad{limit})",
            alpha_max.to_degrees()
        );
    }
    if setup.laws.envelope.is_some() {
        let protected: Vec<f64> = out
            .iter()
            .map(|o| o.protected_s)
            .filter(|t| *t > 0.0)
            .collect();
        outln!(
            "  envelope protection (alpha limiter, underspeed, bank limit) acted in {} of {runs} runs, {} in all",
            protected.len(),
            mav::sim::report::number(protected.iter().sum::<f64>(), 1, "s", "-")
        );
    }
    if !s.causes.is_empty() {
        outln!("  failures by cause (and the mode where each went wrong):");
    }
    for (cause, n, phases) in &s.causes {
        let modes = ["climb", "cruise", "turn", "return", "done"];
        let inside: Vec<String> = modes
            .iter()
            .zip(phases)
            .filter(|(_, k)| **k > 0)
            .map(|(m, k)| format!("{k} in {m}"))
            .collect();
        outln!("    {n:>6} {cause}: {}", inside.join(", "));
    }
    let failed: Vec<&Outcome> = out.iter().filter(|o| !o.success).collect();
    for o in failed.iter().take(5) {
        let [n, e, d] = o.dispersion.wind_ned;
        let cause = o.cause.map_or(String::new(), |c| c.to_string());
        let figures = if o.altitude_error_m.is_finite() {
            format!(
                "altitude error {:.2} m, cross-track {:.1} m",
                o.altitude_error_m, o.cross_track_m
            )
        } else {
            "no cruise segment reached".to_owned()
        };
        let error = o
            .error
            .as_ref()
            .map_or(String::new(), |e| format!(" ({e})"));
        outln!(
            "  failed: run {} (seed {}), wind N {n:.2} E {e:.2} D {d:.2} m/s, {figures}; {cause} in {}{error}",
            o.run,
            o.dispersion.seed,
            mode_name(o.phase),
        );
    }
    if failed.len() > 5 {
        outln!(
            "  ... and {} more (the results file lists every run)",
            failed.len() - 5
        );
    }
    if !s.sensitivity.is_empty() {
        outln!(
            "  parameters that go with success (point-biserial correlation r; r < 0: larger values fail more):"
        );
        for x in s.sensitivity.iter().take(5) {
            outln!("    {:<24} r = {:+.3}", x.parameter, x.correlation);
        }
    }
}

fn histograms(dir: &std::path::Path, out: &[Outcome]) -> std::io::Result<()> {
    let col = |f: fn(&Outcome) -> f64| out.iter().map(f).collect::<Vec<f64>>();
    let alt = col(|o| o.altitude_error_m);
    let bank = col(|o| o.bank_rad.to_degrees());
    let xt = col(|o| o.cross_track_m);
    std::fs::write(
        dir.join("hist_altitude_error.svg"),
        histogram_svg(
            "Monte Carlo: max |h - h_ref| in cruise",
            "largest altitude error in cruise, |h - h_ref| [m]",
            &alt,
            30,
        ),
    )?;
    std::fs::write(
        dir.join("hist_bank.svg"),
        histogram_svg(
            "Monte Carlo: max |bank| in cruise",
            "largest bank angle in cruise, |phi| [deg]",
            &bank,
            30,
        ),
    )?;
    std::fs::write(
        dir.join("hist_cross_track.svg"),
        histogram_svg(
            "Monte Carlo: max |cross-track| in cruise",
            "largest cross-track distance in cruise [m]",
            &xt,
            30,
        ),
    )
}
