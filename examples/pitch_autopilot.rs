//! The pitch and altitude autopilots of thesis ch.4 sec.7.1-7.2 on the thesis's linear model:
//! root loci of the displacement autopilot `G_c = K_a/(s + 10)` around TF 4.56 (pitch) and TF
//! 4.62 (altitude), the critical gains against the thesis's, closed-loop step responses for
//! K_a = 0.3, 1.5, 3 (Figs 4.5-4.6), the pitch PID (I 0.4, D 0.1, P chosen 1.5) and the
//! altitude PD of Table 4.7 (Figs 4.11-4.12).
//!
//! Writes SVG plots and CSV time histories of the step responses (`pitch_steps.csv`,
//! `altitude_steps.csv`) into target/mav-out/pitch_autopilot/.
//! `cargo run --release --example pitch_autopilot`

mod common;

use common::outln;
use mav::control::thesis::{ALTITUDE_GAINS, PITCH_GAINS};
use mav::linear::root_locus::{closed_loop, closed_loop_poles};
use mav::linear::thesis::printed;
use mav::linear::{C64, TransferFunction};
use mav::sim::plot::Plot;
use mav::sim::report::{
    PALETTE, ThesisLoci, number, root_locus_svg, settling_time_s, thesis_loci, write_series_csv,
};
use std::process::ExitCode;

fn step(
    tf: &TransferFunction,
    t_final: f64,
) -> Result<Vec<(f64, f64)>, Box<dyn std::error::Error + Send + Sync>> {
    let n = 2001;
    let r = tf.to_state_space()?.step(0, t_final, n)?;
    Ok((0..n)
        .map(|k| (t_final * k as f64 / (n - 1) as f64, r.y[0][k]))
        .collect())
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let dir = common::out_only(
        "pitch_autopilot",
        "Pitch and altitude autopilots on the thesis's linear model (ch.4 sec.7.1-7.2, Figs 4.5-4.12).",
    );
    std::fs::create_dir_all(&dir).map_err(mav::sim::report::at(&dir))?;
    let ThesisLoci {
        pitch: lp,
        pitch_locus: rl_p,
        altitude: lh,
        altitude_locus: rl_h,
    } = thesis_loci()?;
    let first = |v: &[mav::linear::root_locus::CriticalPoint], d| match v.first() {
        Some(c) => number(c.gain, d, "", "not reached"),
        None => "not reached".to_owned(),
    };
    outln!(
        "Pitch and altitude autopilots (thesis ch.4 sec.7.1-7.2), G_c = K_a/(s + 10), 1 + G_c(-G) = 0"
    );
    let mut claims = common::Claims::new();
    claims.add(
        "pitch: phugoid reaches the real axis, K_a",
        &format!("about {}", printed::KA_PHUGOID_REAL),
        &first(&rl_p.real_axis, 3),
    );
    claims.add(
        "pitch: short period enters the RHP, K_a",
        &format!("about {}", printed::KA_SHORT_PERIOD_RHP),
        &first(&rl_p.imaginary_axis, 3),
    );
    claims.add(
        "altitude: phugoid unstable, K_a",
        &format!("> {}", printed::KA_ALTITUDE_UNSTABLE),
        &first(&rl_h.imaginary_axis, 4),
    );
    std::fs::write(
        dir.join("root_locus_pitch.svg"),
        root_locus_svg(
            "Pitch: root locus of K_a/(s+10) on TF 4.56",
            &lp,
            &rl_p,
            (-16.0, 4.0),
            15.0,
        ),
    )?;
    std::fs::write(
        dir.join("root_locus_altitude.svg"),
        root_locus_svg(
            "Altitude: root locus of K_a/(s+10) on TF 4.62",
            &lh,
            &rl_h,
            (-12.0, 2.0),
            10.0,
        ),
    )?;

    // Pitch steps, K_a = 0.3, 1.5, 3 (Figs 4.5-4.6).
    let mut p = Plot::new(
        "Pitch: unit step of the displacement autopilot (Figs 4.5-4.6)",
        "t [s]",
        "theta / theta_ref",
    );
    let mut pitch_csv: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (i, ka) in [0.3, 1.5, 3.0].into_iter().enumerate() {
        let cl = closed_loop(&lp, ka)?;
        let y = step(&cl, 10.0)?;
        pitch_csv.push((format!("theta_ka_{ka}"), y.clone()));
        let fin = y.last().map_or(f64::NAN, |v| v.1);
        let slow = closed_loop_poles(&lp, ka)?
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max);
        claims.add(
            &format!("pitch K_a = {ka}: final value, slowest pole"),
            "stable",
            &format!(
                "{}, Re {}",
                number(fin, 3, "", "-"),
                number(slow, 3, "", "-")
            ),
        );
        p = p.line(&format!("K_a = {ka}"), PALETTE[i], y);
    }
    // Pitch PID (sec.7.1): C = (kd s^2 + kp s + ki)/s in the K_a convention (gains x -10),
    // derivative on measurement -> prefilter (kp s + ki)/(kd s^2 + kp s + ki).
    let (kp, ki, kd) = (
        -10.0 * PITCH_GAINS.kp,
        -10.0 * PITCH_GAINS.ki,
        -10.0 * PITCH_GAINS.kd,
    );
    let c = TransferFunction::from_coefficients(&[kd, kp, ki], &[1.0, 0.0])?;
    let pre = TransferFunction::from_coefficients(&[kp, ki], &[kd, kp, ki])?;
    let pid = closed_loop(&lp.series(&c), 1.0)?.series(&pre);
    let y = step(&pid, 10.0)?;
    claims.add(
        "pitch PID (I 0.4, D 0.1, P 1.5 chosen): value at 10 s",
        "tracks",
        &number(y.last().map_or(f64::NAN, |v| v.1), 3, "", "no samples"),
    );
    pitch_csv.push(("theta_pid".to_owned(), y.clone()));
    p = p.line("PID (P 1.5, I 0.4, D 0.1)", PALETTE[3], y);
    std::fs::write(dir.join("pitch_steps.svg"), p.to_svg())?;
    let cols: Vec<(&str, &[(f64, f64)])> = pitch_csv
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    write_series_csv(&cols, std::fs::File::create(dir.join("pitch_steps.csv"))?)?;

    // Altitude: K_a = 0.04 (P only) and the Table 4.7 PD 0.04 + 0.05 s (Figs 4.11-4.12).
    let mut p = Plot::new("Altitude: unit step (Figs 4.11-4.12)", "t [s]", "h / h_ref");
    let y_p = step(&closed_loop(&lh, 0.04)?, 60.0)?;
    p = p.line("K_a = 0.04", PALETTE[0], y_p.clone());
    let (kp, kd) = (-10.0 * ALTITUDE_GAINS.kp, -10.0 * ALTITUDE_GAINS.kd);
    let pd = TransferFunction::new(kd, vec![C64::new(-kp / kd, 0.0)], vec![])?;
    let cl = closed_loop(&lh.series(&pd), 1.0)?;
    let on_error = step(&cl, 60.0)?;
    let pre = TransferFunction::new(kp / kd, vec![], vec![C64::new(-kp / kd, 0.0)])?;
    let on_meas = step(&cl.series(&pre), 60.0)?;
    claims.add(
        "altitude PD 0.04 + 0.05 s: 2 % settling",
        "about 10 s",
        &format!(
            "{:.1} s (derivative on error), {:.1} s (on measurement)",
            settling_time_s(&on_error, 1.0, 0.02),
            settling_time_s(&on_meas, 1.0, 0.02)
        ),
    );
    write_series_csv(
        &[
            ("h_ka_0.04", &y_p),
            ("h_pd_derivative_on_error", &on_error),
            ("h_pd_derivative_on_measurement", &on_meas),
        ],
        std::fs::File::create(dir.join("altitude_steps.csv"))?,
    )?;
    p = p.line("PD, derivative on error", PALETTE[1], on_error);
    p = p.line("PD, derivative on measurement (ours)", PALETTE[2], on_meas);
    std::fs::write(dir.join("altitude_steps.svg"), p.to_svg())?;
    claims.print();
    outln!(
        "  wrote SVG and CSV (pitch_steps.csv, altitude_steps.csv) into {}",
        dir.display()
    );
    Ok(())
}
