//! Level, climb and turn trims of the thesis MAV beside the thesis's values (Table 3.1, eq 3.48),
//! with the duct-exit flow factor n of each.
//!
//! `cargo run --release --example trim_table`

mod common;

use common::outln;
use mav::aero::thesis::thesis_mav;
use mav::dynamics::Aircraft;
use mav::dynamics::environment::{Calm, ConstantDensity};
use mav::trim::{
    Climb, FixedPointOptions, Level, TrimCondition, TrimOptions, TrimPoint, Turn,
    thesis_fixed_point, trim,
};
use std::process::ExitCode;

fn show(name: &str, p: &TrimPoint, thesis: [f64; 8]) {
    let s = &p.controls.surfaces;
    let ours = [
        p.controls.thrust_n,
        p.alpha_rad,
        p.beta_rad,
        s.delta_ht_rad,
        s.delta_vt_rad,
        s.delta_s_rad,
        p.bank_rad,
        p.pitch_rad,
    ];
    outln!(
        "\n{name}  ({} iterations, residual {:.1e})",
        p.report.iterations,
        p.report.residual_norm
    );
    outln!("  {:<10} {:>10} {:>10} {:>9}", "", "thesis", "ours", "diff");
    for (k, label) in [
        "T [N]", "alpha", "beta", "d_HT", "d_VT", "d_S", "bank", "theta",
    ]
    .iter()
    .enumerate()
    {
        if thesis[k].is_nan() {
            outln!("  {label:<10} {:>10} {:>10.5}", "-", ours[k]);
        } else {
            outln!(
                "  {label:<10} {:>10.4} {:>10.5} {:>+9.5}",
                thesis[k],
                ours[k],
                ours[k] - thesis[k]
            );
        }
    }
    if let Some(n) = p.duct_factor_n {
        outln!("  {:<10} {:>10} {:>10.5}", "duct n", "-", n);
    }
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    common::no_options(
        "trim_table",
        "Level, climb and turn trims of the thesis MAV beside the thesis (Table 3.1, eq 3.48).",
    );
    let mav = thesis_mav();
    let ac = Aircraft::new(mav.aero, mav.mass, Calm, ConstantDensity::SEA_LEVEL);
    let o = TrimOptions::default();
    let nan = f64::NAN;
    // thesis Table 3.1 (altitude hold, climb) and eq 3.48 (turn; not reproducible, see docs)
    show(
        "level, 15 m/s",
        &trim(
            &ac,
            &TrimCondition::level(Level {
                airspeed_mps: 15.0,
                altitude_m: 100.0,
            }),
            &o,
        )?,
        [2.1941, 0.1677, 0.0, -0.052, 0.0, 0.0904, 0.0, 0.1677],
    );
    show(
        "climb 1 m/s",
        &trim(
            &ac,
            &TrimCondition::climb(Climb {
                airspeed_mps: 15.0,
                altitude_m: 100.0,
                climb_rate_mps: 1.0,
            }),
            &o,
        )?,
        [2.5663, 0.1653, 0.0, -0.0486, 0.0, 0.1001, 0.0, 0.232],
    );
    show(
        "turn 0.2 rad/s (eq 3.48)",
        &trim(
            &ac,
            &TrimCondition::turn(Turn {
                airspeed_mps: 15.0,
                altitude_m: 100.0,
                turn_rate_radps: 0.2,
            }),
            &o,
        )?,
        [2.3946, 0.1836, -0.0055, -0.0544, -0.0002, 0.0956, 0.3, nan],
    );
    outln!(
        "\nduct n: the duct-exit flow factor V_exit / V (dimensionless; eq 3.14, the thesis prints \
         none); tails and stators see n^2 times the free-stream dynamic pressure"
    );
    for start in [5.0, 1.0] {
        let r = thesis_fixed_point(&FixedPointOptions {
            initial_thrust_n: start,
            ..Default::default()
        })?;
        outln!(
            "\nthesis fixed point (Fig 3.5) from {start} N: T = {:.5} N in {} iterations (thesis: 2.1941 in ~15)",
            r.thrust_n,
            r.iterations
        );
    }
    Ok(())
}
