//! Gain scheduling over airspeed (docs/gain-scheduling.md): the schedule's contract
//! (`bad_input_`, `analytic_`), the table [`DESIGN_ROWS`] re-derived from our model's trims
//! and linearisations (`val_thesis_`), and the margins of every scheduled loop at every design
//! speed (`req_`).
//!
//! The design at each airspeed V: the level trim of our nonlinear model (`mav_trim::trim`,
//! 100 m, sea-level density, as the sec.8 flights), its linearisation
//! (`mav_linear::nonlinear::linearize_trim`), the decoupled models of eqs 4.37/4.38, and from
//! them the loops' plants theta/delta_HT (eq 4.56's form), h/delta_HT (eq 4.62's),
//! phi/delta_S and psi/delta_VT, each loop opened alone (the others off, as the thesis designs
//! them in sec.7). The open loop is `servo 10/(s + 10) x PID x plant`, the PID of
//! `mav_control` with its derivative filter `kd s/(T_f s + 1)`, `T_f = 0.01 s`.

use mav_aero::thesis::thesis_mav;
use mav_control::gain_schedule::{DESIGN_AIRSPEED_MPS, DESIGN_ROWS, MAX_ROWS};
use mav_control::{ControlError, GainRow, GainSchedule, LoopGains, PidGains};
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_linear::models::LongitudinalOptions;
use mav_linear::nonlinear::{LinearizeOptions, linearize_trim};
use mav_linear::root_locus::closed_loop_poles;
use mav_linear::{C64, Margins, TransferFunction};
use mav_trim::{TrimCondition, TrimOptions, trim};

/// The design airspeeds, m/s.
const SPEEDS_MPS: [f64; 7] = [12.0, 13.0, 14.0, 15.0, 16.0, 18.0, 20.0];
/// Derivative filter time constant of the PIDs (`DerivativeFilter::default()`), s.
const T_F_S: f64 = 0.01;

/// Our model at one airspeed: the control derivatives and the four loop plants.
struct DesignPoint {
    airspeed_mps: f64,
    m_delta_ht: f64,
    l_delta_s: f64,
    n_delta_vt: f64,
    theta: TransferFunction,
    h: TransferFunction,
    phi: TransferFunction,
    psi: TransferFunction,
}

/// Roots within 1e-9 of the origin are put on it (the integrating states h and psi of the
/// numerical linearisation), then pole-zero pairs within 1e-8 cancel (the psi pole in
/// phi/delta_S, as the thesis's eq 4.55).
fn clean(tf: &TransferFunction) -> TransferFunction {
    let snap = |r: &[C64]| -> Vec<C64> {
        r.iter()
            .map(|z| {
                if z.norm() < 1e-9 {
                    C64::new(0.0, 0.0)
                } else {
                    *z
                }
            })
            .collect()
    };
    TransferFunction::new(tf.gain(), snap(tf.zeros()), snap(tf.poles()))
        .unwrap()
        .cancel(1e-8)
}

fn design_point(airspeed_mps: f64) -> DesignPoint {
    let v = thesis_mav();
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let p = trim(
        &ac,
        &TrimCondition::level(mav_trim::Level {
            airspeed_mps,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )
    .unwrap();
    let lin = linearize_trim(&ac, &p, &LinearizeOptions::default()).unwrap();
    let lon = lin
        .longitudinal(LongitudinalOptions { altitude: true })
        .unwrap();
    let lat = lin.lateral().unwrap();
    let tf = |s: &mav_linear::StateSpace, i: &str, o: &str| {
        clean(&s.transfer_function_by_label(i, o).unwrap())
    };
    let lon_d = lin.longitudinal_derivatives().unwrap();
    let lat_d = lin.lateral_derivatives().unwrap();
    DesignPoint {
        airspeed_mps,
        m_delta_ht: lon_d.get().m_delta_ht,
        l_delta_s: lat_d.get().l_delta_s,
        n_delta_vt: lat_d.get().n_delta_vt,
        theta: tf(&lon, "delta_ht", "theta"),
        h: tf(&lon, "delta_ht", "h"),
        phi: tf(&lat, "delta_s", "phi"),
        psi: tf(&lat, "delta_vt", "psi"),
    }
}

/// The first cut (rejected, docs/gain-scheduling.md): each loop's 15 m/s gains scaled by its
/// control-derivative ratio (pitch, bank, heading, altitude).
fn derivative_scales(p: &DesignPoint, design: &DesignPoint) -> [f64; 4] {
    [
        design.m_delta_ht / p.m_delta_ht,
        design.l_delta_s / p.l_delta_s,
        design.n_delta_vt / p.n_delta_vt,
        design.m_delta_ht * design.airspeed_mps / (p.m_delta_ht * p.airspeed_mps),
    ]
}

/// The four open loops of `gains` at `p`, in the order of [`LoopGains::named`].
fn open_loops(p: &DesignPoint, gains: &LoopGains) -> [TransferFunction; 4] {
    let l = |g: PidGains, plant: &TransferFunction| servo().series(&pid_tf(g)).series(plant);
    [
        l(gains.pitch, &p.theta),
        l(gains.bank, &p.phi),
        l(gains.heading, &p.psi),
        l(gains.altitude, &p.h),
    ]
}

/// The gain-crossover frequency of each 15 m/s loop (the crossover of its phase margin), rad/s.
fn design_crossovers_rad_s(design: &DesignPoint) -> [f64; 4] {
    open_loops(design, &LoopGains::THESIS)
        .map(|l| l.margins().unwrap().phase.unwrap().gain_crossover_rad_s)
}

/// The scale `k` of each loop's 15 m/s gains at `p` that keeps the loop's gain crossover at
/// the 15 m/s frequency `w_c`: `k = 1 / |L_V(j w_c)|`, `L_V` the 15 m/s gains' loop on the
/// plant at V.
fn crossover_scales(p: &DesignPoint, wc_rad_s: &[f64; 4]) -> [f64; 4] {
    let loops = open_loops(p, &LoopGains::THESIS);
    core::array::from_fn(|i| 1.0 / loops[i].eval(C64::new(0.0, wc_rad_s[i])).norm())
}

fn scaled(g: PidGains, k: f64) -> PidGains {
    PidGains {
        kp: g.kp * k,
        ki: g.ki * k,
        kd: g.kd * k,
    }
}

fn gains_with(scales: [f64; 4]) -> LoopGains {
    let [kp, kb, kh, ka] = scales;
    let t = LoopGains::THESIS;
    LoopGains {
        pitch: scaled(t.pitch, kp),
        bank: scaled(t.bank, kb),
        heading: scaled(t.heading, kh),
        altitude: scaled(t.altitude, ka),
    }
}

/// `kp + ki/s + kd s/(T_f s + 1)`.
fn pid_tf(g: PidGains) -> TransferFunction {
    if g.ki == 0.0 {
        TransferFunction::from_coefficients(&[g.kp * T_F_S + g.kd, g.kp], &[T_F_S, 1.0]).unwrap()
    } else {
        TransferFunction::from_coefficients(
            &[g.kp * T_F_S + g.kd, g.kp + g.ki * T_F_S, g.ki],
            &[T_F_S, 1.0, 0.0],
        )
        .unwrap()
    }
}

fn servo() -> TransferFunction {
    TransferFunction::new(10.0, vec![], vec![C64::new(-10.0, 0.0)]).unwrap()
}

/// The margins of the four open loops of `gains` at `p`, with the loops' names.
fn loop_margins(p: &DesignPoint, gains: &LoopGains) -> [(&'static str, Margins); 4] {
    let names = ["pitch", "bank", "heading", "altitude"];
    let loops = open_loops(p, gains);
    core::array::from_fn(|i| (names[i], loops[i].margins().unwrap()))
}

fn fmt_margins(m: &Margins) -> String {
    let gm = m
        .phase_crossovers
        .iter()
        .map(|g| format!("{:+.2} dB @ {:.3}", g.margin_db, g.phase_crossover_rad_s))
        .collect::<Vec<_>>()
        .join(", ");
    let pm = m
        .gain_crossovers
        .iter()
        .map(|p| format!("{:.2} deg @ {:.3}", p.margin_deg, p.gain_crossover_rad_s))
        .collect::<Vec<_>>()
        .join(", ");
    format!("GM [{gm}]  PM [{pm}]")
}

/// All design points, ascending airspeed, and the 15 m/s one.
fn design_points() -> (Vec<DesignPoint>, usize) {
    let points: Vec<DesignPoint> = SPEEDS_MPS.iter().map(|&v| design_point(v)).collect();
    let k = SPEEDS_MPS
        .iter()
        .position(|&v| v == DESIGN_AIRSPEED_MPS)
        .unwrap();
    (points, k)
}

/// The rows of [`DESIGN_ROWS`] as the source writes them, from the derivation.
fn row_source(airspeed_mps: f64, scales: [f64; 4]) -> String {
    let [a, b, c, d] = scales.map(|k| format!("{k:.6}"));
    format!("    row({airspeed_mps:.1}, {a}, {b}, {c}, {d}),")
}

/// The scale of each loop in a row of [`DESIGN_ROWS`] (the row's gain over the thesis gain;
/// every term of a loop is scaled alike).
fn row_scales(row: &GainRow) -> [f64; 4] {
    let t = LoopGains::THESIS;
    let g = row.gains;
    [
        g.pitch.kp / t.pitch.kp,
        g.bank.kp / t.bank.kp,
        g.heading.kp / t.heading.kp,
        g.altitude.kp / t.altitude.kp,
    ]
}

/// The table [`DESIGN_ROWS`] is our model's design, regenerated here from the trims and
/// linearisations at 12-20 m/s: each loop's scale `1 / |L_V(j w_c)|` that keeps the 15 m/s
/// gain crossover `w_c` ([`crossover_scales`]; the 15 m/s row is the thesis gains, scale 1). The table prints six
/// decimals (rounding <= 5e-7), so each scale must agree within 1e-6; a change of the model,
/// the trim or the linearisation that moves a scale by more fails here and prints the rows to
/// paste. Every term of a loop's PID carries the same scale (the row keeps the thesis's
/// kp : ki : kd ratios).
#[test]
fn val_thesis_design_rows_are_rederived_from_the_trims_and_linear_models() {
    let (points, k15) = design_points();
    let wc = design_crossovers_rad_s(&points[k15]);
    assert_eq!(DESIGN_ROWS.len(), SPEEDS_MPS.len());
    let mut worst: f64 = 0.0;
    let mut source = Vec::new();
    for (p, row) in points.iter().zip(&DESIGN_ROWS) {
        assert_eq!(row.airspeed_mps, p.airspeed_mps);
        let derived = crossover_scales(p, &wc);
        source.push(row_source(p.airspeed_mps, derived));
        for (d, t) in derived.iter().zip(row_scales(row)) {
            worst = worst.max((d - t).abs());
        }
        let t = LoopGains::THESIS;
        for ((name, g), (_, th)) in row.gains.named().iter().zip(t.named()) {
            // one scale per loop: ki and kd keep the thesis ratios to kp
            let k = g.kp / th.kp;
            let tol = 1e-15 * k.abs();
            assert!(
                th.ki == 0.0 || (g.ki / th.ki - k).abs() <= tol,
                "{name} {p}",
                p = p.airspeed_mps
            );
            assert!((g.kd / th.kd - k).abs() <= tol, "{name}");
        }
    }
    assert_eq!(DESIGN_ROWS[k15].gains, LoopGains::THESIS);
    assert!(
        worst <= 1e-6,
        "DESIGN_ROWS drifted by {worst:.2e}; regenerated:\n{}",
        source.join("\n")
    );
}

/// The design claim: with the scheduled gains each loop's gain crossover (the one of its
/// phase margin) is the 15 m/s one at every design speed, found by the margins' bisection
/// (an independent route from the scale's single evaluation). 1e-5 relative: the table's
/// six decimals move |L| by at most 5e-7 / 0.67 (smallest scale), i.e. `w_c` by about that
/// over the loop's slope d ln|L| / d ln w (>= 0.3 at these crossovers).
#[test]
fn req_scheduled_loops_keep_the_15_mps_crossover() {
    let (points, k15) = design_points();
    let wc = design_crossovers_rad_s(&points[k15]);
    for (p, row) in points.iter().zip(&DESIGN_ROWS) {
        for (i, (name, m)) in loop_margins(p, &row.gains).iter().enumerate() {
            let w = m.phase.unwrap().gain_crossover_rad_s;
            assert!(
                (w - wc[i]).abs() <= 1e-5 * wc[i],
                "{name} at {} m/s: crossover {w} rad/s, 15 m/s {}",
                p.airspeed_mps,
                wc[i]
            );
        }
    }
}

/// The margins required of every scheduled loop at every design speed
/// (docs/gain-scheduling.md, "Requirement"): the closed loop `1 + L = 0` is stable (all
/// poles with Re < 0: the margins alone do not show it for a loop with several crossovers),
/// every phase crossover is at least 6 dB from the stability boundary (a gain increase, or
/// for the conditionally stable heading loop a decrease: |GM_dB| >= 6) and every gain
/// crossover at least 30 deg from −180 deg (|PM| >= 30). The altitude loop is held to it
/// from 13 m/s: at 12 m/s no gain of the PD stabilises it
/// ([`req_altitude_hold_on_delta_ht_fails_at_12_mps_on_the_backside`]). The tables of the
/// docs, scheduled and unscheduled, print with `--nocapture`.
#[test]
fn req_scheduled_loops_keep_6_db_and_30_deg_at_every_design_speed() {
    let (points, _) = design_points();
    eprintln!("airspeed | loop | scheduled | unscheduled (15 m/s gains)");
    for (p, row) in points.iter().zip(&DESIGN_ROWS) {
        let scheduled = loop_margins(p, &row.gains);
        let unscheduled = loop_margins(p, &LoopGains::THESIS);
        for ((name, m), (_, u)) in scheduled.iter().zip(&unscheduled) {
            eprintln!(
                "{:4.1} | {name:<8} | {} | {}",
                p.airspeed_mps,
                fmt_margins(m),
                fmt_margins(u)
            );
        }
        for (l, (name, m)) in open_loops(p, &row.gains).iter().zip(&scheduled) {
            let v = p.airspeed_mps;
            if *name == "altitude" && v < 13.0 {
                continue;
            }
            let poles = closed_loop_poles(l, 1.0).unwrap();
            let slowest = poles.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
            assert!(
                slowest < 0.0,
                "{name} at {v} m/s: closed-loop pole at Re {slowest}"
            );
            assert!(
                m.phase.is_some() && m.gain.is_some(),
                "{name} at {v} m/s: {m:?}"
            );
            for g in &m.phase_crossovers {
                assert!(g.margin_db.abs() >= 6.0, "{name} at {v} m/s: {g:?}");
            }
            for c in &m.gain_crossovers {
                assert!(c.margin_deg.abs() >= 30.0, "{name} at {v} m/s: {c:?}");
            }
        }
    }
}

/// The first cut, rejected (docs/gain-scheduling.md, "Design"): scaling each loop by its
/// control-derivative ratio `M_delta_HT(15)/M_delta_HT(V)` (bank `L_delta_S`, heading
/// `N_delta_VT`) does not keep the crossover on our model, because the damping derivatives
/// (M_q, L_p, N_r) grow with the slipstream's dynamic pressure as the control derivatives do,
/// and near crossover the plant is `~ M_delta / (s (s − M_q))`: the two cancel. The pitch
/// loop's crossover moves further from the 15 m/s one with it than with no schedule at all, at
/// every speed, and by more than 25 % at both ends of the table.
#[test]
fn req_the_derivative_ratio_does_not_keep_the_crossover() {
    let (points, k15) = design_points();
    let design = &points[k15];
    let wc = design_crossovers_rad_s(design)[0];
    for p in points
        .iter()
        .filter(|p| p.airspeed_mps != DESIGN_AIRSPEED_MPS)
    {
        let by_derivative = loop_margins(p, &gains_with(derivative_scales(p, design)))[0]
            .1
            .phase
            .unwrap()
            .gain_crossover_rad_s;
        let unscheduled = loop_margins(p, &LoopGains::THESIS)[0]
            .1
            .phase
            .unwrap()
            .gain_crossover_rad_s;
        eprintln!(
            "{} m/s: derivative scales {:?}; pitch crossover, derivative ratio {by_derivative:.3} rad/s, unscheduled {unscheduled:.3}, 15 m/s {wc:.3}",
            p.airspeed_mps,
            derivative_scales(p, design)
        );
        let moved = |w: f64| (w / wc - 1.0).abs();
        assert!(moved(by_derivative) > moved(unscheduled), "{by_derivative}");
        if p.airspeed_mps == 12.0 || p.airspeed_mps == 20.0 {
            assert!(moved(by_derivative) > 0.25, "{by_derivative}");
        }
    }
}

fn gains(k: f64) -> LoopGains {
    gains_with([k, 2.0 * k, 3.0 * k, 4.0 * k])
}

fn rows(speeds: &[f64]) -> Vec<GainRow> {
    speeds
        .iter()
        .enumerate()
        .map(|(i, &v)| GainRow {
            airspeed_mps: v,
            gains: gains(i as f64 + 1.0),
        })
        .collect()
}

/// Between two rows each gain is the straight line through them (here a multiple of the
/// thesis gains, so the expected value is that multiple at the fraction of the way); on a row
/// the row itself, bit for bit; beyond the ends the end rows.
#[test]
fn analytic_interpolation_between_rows_and_held_beyond_the_ends() {
    let s = GainSchedule::new(&rows(&[10.0, 14.0, 20.0]), 15.0).unwrap();
    let close = |a: LoopGains, b: LoopGains| {
        for ((_, x), (_, y)) in a.named().iter().zip(b.named()) {
            for (p, q) in [(x.kp, y.kp), (x.ki, y.ki), (x.kd, y.kd)] {
                assert!((p - q).abs() <= 1e-15 * q.abs(), "{a:?} vs {b:?}");
            }
        }
    };
    close(s.gains_at(12.0), gains(1.5)); // halfway 10 -> 14: 1 -> 2
    close(s.gains_at(11.0), gains(1.25));
    close(s.gains_at(18.5), gains(2.75)); // 3/4 of 14 -> 20: 2 -> 3
    for (v, k) in [(10.0, 1.0), (14.0, 2.0), (20.0, 3.0)] {
        assert_eq!(s.gains_at(v), gains(k));
    }
    for v in [-5.0, 0.0, 9.999, f64::MIN] {
        assert_eq!(s.gains_at(v), gains(1.0), "{v}");
    }
    for v in [20.001, 35.0, f64::MAX] {
        assert_eq!(s.gains_at(v), gains(3.0), "{v}");
    }
    // the design airspeed 15 m/s is 1/6 of the way 14 -> 20
    close(s.gains_at(15.0), gains(2.0 + 1.0 / 6.0));
    let one = GainSchedule::new(&rows(&[13.0]), 15.0).unwrap();
    for v in [0.0, 13.0, 15.0, 40.0, f64::NAN] {
        assert_eq!(one.gains_at(v), gains(1.0), "{v}");
    }
}

/// A failed pitot (NaN, +-inf) gets the design-airspeed gains, not the end rows.
#[test]
fn bad_input_non_finite_airspeed_gets_the_design_gains() {
    let s = GainSchedule::new(&rows(&[10.0, 14.0, 20.0]), 14.0).unwrap();
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(s.gains_at(v), gains(2.0), "{v}");
    }
    let t = GainSchedule::thesis();
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(t.gains_at(v), LoopGains::THESIS, "{v}");
    }
    assert_eq!(t.design_airspeed_mps(), 15.0);
}

#[test]
fn bad_input_gain_schedule_rows() {
    assert_eq!(
        GainSchedule::new(&[], 15.0).unwrap_err(),
        ControlError::EmptyGainSchedule
    );
    let many: Vec<f64> = (0..=MAX_ROWS).map(|i| 10.0 + i as f64).collect();
    assert_eq!(
        GainSchedule::new(&rows(&many), 15.0).unwrap_err(),
        ControlError::TooManyGainRows {
            rows: MAX_ROWS + 1,
            max: MAX_ROWS
        }
    );
    assert!(GainSchedule::new(&rows(&many[..MAX_ROWS]), 15.0).is_ok());
    for (speeds, row, previous) in [
        (&[12.0, 15.0, 15.0][..], 2, 15.0),
        (&[12.0, 11.0][..], 1, 12.0),
        (&[-0.0, 0.0][..], 1, -0.0),
    ] {
        let e = GainSchedule::new(&rows(speeds), 15.0).unwrap_err();
        assert_eq!(
            e,
            ControlError::AirspeedsNotIncreasing {
                row,
                previous_mps: previous,
                airspeed_mps: speeds[row]
            }
        );
        assert!(e.to_string().contains(&format!("row {row}")), "{e}");
    }
    let mut r = rows(&[12.0, 15.0, 18.0]);
    r[1].airspeed_mps = f64::NAN;
    let e = GainSchedule::new(&r, 15.0).unwrap_err();
    assert!(
        matches!(e, ControlError::NonFiniteGainRow { row: 1, name: "airspeed", value } if value.is_nan()),
        "{e:?}"
    );
    let mut r = rows(&[12.0, 15.0, 18.0]);
    r[2].gains.heading.ki = f64::INFINITY;
    assert_eq!(
        GainSchedule::new(&r, 15.0).unwrap_err(),
        ControlError::NonFiniteGainRow {
            row: 2,
            name: "heading ki",
            value: f64::INFINITY
        }
    );
    let mut r = rows(&[12.0, 15.0, 18.0]);
    r[0].gains.altitude.kd = f64::NEG_INFINITY;
    let e = GainSchedule::new(&r, 15.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "gain schedule row 0: altitude kd must be finite, got -inf"
    );
    let e = GainSchedule::new(&rows(&[12.0]), f64::NAN).unwrap_err();
    assert!(
        matches!(
            e,
            ControlError::NonFinite {
                name: "design airspeed",
                ..
            }
        ),
        "{e:?}"
    );
}

/// `GainSchedule::thesis()` (built without validation) is the validated schedule of
/// `DESIGN_ROWS` with the design airspeed 15 m/s, and its 15 m/s gains are the thesis's.
#[test]
fn analytic_thesis_schedule_is_the_validated_design_rows() {
    let t = GainSchedule::thesis();
    assert_eq!(
        t,
        GainSchedule::new(&DESIGN_ROWS, DESIGN_AIRSPEED_MPS).unwrap()
    );
    assert_eq!(t.rows(), &DESIGN_ROWS[..]);
    assert_eq!(t.gains_at(15.0), LoopGains::THESIS);
}

/// Anywhere between two rows, each gain lies between the two rows' values (no overshoot of
/// the interpolation), over seeded random airspeeds across and beyond the design table.
#[test]
fn prop_scheduled_gains_stay_between_the_neighbouring_rows() {
    let t = GainSchedule::thesis();
    let r = t.rows();
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..10_000 {
        // xorshift64: a seeded sequence, no dependency
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = 8.0 + 16.0 * (x >> 11) as f64 / (1u64 << 53) as f64;
        let g = t.gains_at(v);
        let i = r.iter().rposition(|row| row.airspeed_mps <= v).unwrap_or(0);
        let j = (i + 1).min(r.len() - 1);
        for ((a, b), c) in r[i]
            .gains
            .named()
            .iter()
            .zip(r[j].gains.named())
            .zip(g.named())
        {
            for ((p, q), y) in [
                ((a.1.kp, b.1.kp), c.1.kp),
                ((a.1.ki, b.1.ki), c.1.ki),
                ((a.1.kd, b.1.kd), c.1.kd),
            ] {
                let (lo, hi) = (p.min(q), p.max(q));
                assert!(
                    y >= lo && y <= hi,
                    "{v} m/s {}: {y} not in [{lo}, {hi}]",
                    c.0
                );
            }
        }
    }
}

/// Below 13 m/s our model flies on the backside of its drag curve for the elevator: the slow
/// zero of h/delta_HT (−0.156 rad/s at 15 m/s, the thesis's eq 4.62 has −0.30 on its model)
/// crosses into the right half plane between 13 and 12 m/s (+0.050 rad/s at 12 m/s), so a
/// pitch-up ends in a descent and a PD on delta_HT alone cannot hold altitude: every scale of
/// the 15 m/s gains from 0.5 to 8 leaves a closed-loop pole in the right half plane at
/// 12 m/s, although the one gain crossover shows a comfortable phase margin (61 deg with the
/// scheduled gains: the margins do not see it, the closed-loop poles do). Altitude there needs
/// the throttle (an energy controller); the schedule's 12 m/s altitude row only continues the
/// crossover rule.
#[test]
fn req_altitude_hold_on_delta_ht_fails_at_12_mps_on_the_backside() {
    let (points, _) = design_points();
    for p in &points {
        let slow =
            p.h.zeros()
                .iter()
                .copied()
                .min_by(|a, b| a.norm().total_cmp(&b.norm()))
                .unwrap();
        assert!(slow.im == 0.0 && slow.norm() < 0.5, "{slow}");
        assert_eq!(
            slow.re > 0.0,
            p.airspeed_mps < 13.0,
            "{} m/s: {slow}",
            p.airspeed_mps
        );
    }
    let p12 = &points[0];
    assert_eq!(p12.airspeed_mps, 12.0);
    for k in [0.5, 1.0, 1.224846, 1.5, 2.0, 4.0, 8.0] {
        let l = &open_loops(p12, &gains_with([1.0, 1.0, 1.0, k]))[3];
        let poles = closed_loop_poles(l, 1.0).unwrap();
        let slowest = poles.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        assert!(slowest > 0.0, "scale {k}: slowest {slowest}");
        // the margins of the scheduled gain look fine
        if k == 1.224846 {
            let m = l.margins().unwrap();
            assert!(m.phase_margin_deg().unwrap() > 30.0, "{m:?}");
        }
    }
}

/// docs/gain-scheduling.md, read at compile time (inside the repository).
const DOC: &str = include_str!("../../../docs/gain-scheduling.md");

/// The lines of the document between `<!-- name -->` and `<!-- /name -->`.
fn doc_section(name: &str) -> Vec<&'static str> {
    let (start, end) = (format!("<!-- {name} -->"), format!("<!-- /{name} -->"));
    let lines: Vec<&str> = DOC.lines().collect();
    let a = lines.iter().position(|l| l.trim() == start);
    let b = lines.iter().position(|l| l.trim() == end);
    match (a, b) {
        (Some(a), Some(b)) if a < b => lines[a + 1..b].to_vec(),
        _ => panic!("docs/gain-scheduling.md has no section {start} ... {end}"),
    }
}

fn stable(l: &TransferFunction) -> &'static str {
    let poles = closed_loop_poles(l, 1.0).unwrap();
    if poles.iter().all(|z| z.re < 0.0) {
        "stable"
    } else {
        "**unstable**"
    }
}

/// The gain table of the document, from [`DESIGN_ROWS`].
fn gains_table() -> Vec<String> {
    let mut t = vec![
        "| V (m/s) | pitch: scale; kp, ki, kd | bank: scale; kp, ki, kd | heading: scale; kp, ki, kd | altitude: scale; kp, kd |".to_owned(),
        "|---|---|---|---|---|".to_owned(),
    ];
    for row in &DESIGN_ROWS {
        let s = row_scales(row);
        let g = row.gains;
        let pid = |k: f64, g: PidGains| format!("{k:.4}; {:.4}, {:.4}, {:.5}", g.kp, g.ki, g.kd);
        t.push(format!(
            "| {:.0} | {} | {} | {} | {:.4}; {:.5}, {:.5} |",
            row.airspeed_mps,
            pid(s[0], g.pitch),
            pid(s[1], g.bank),
            pid(s[2], g.heading),
            s[3],
            g.altitude.kp,
            g.altitude.kd
        ));
    }
    t
}

/// The margins table of the document: scheduled and unscheduled, each loop at each speed.
fn margins_table(points: &[DesignPoint]) -> Vec<String> {
    let mut t = vec![
        "| V (m/s) | loop | GM (dB) | PM (deg) | w_c (rad/s) | closed loop | GM (dB) | PM (deg) | w_c (rad/s) | closed loop |".to_owned(),
        "|---|---|---|---|---|---|---|---|---|---|".to_owned(),
    ];
    let cell = |m: &Margins, l: &TransferFunction| {
        let g = m.gain.unwrap();
        let p = m.phase.unwrap();
        format!(
            "{:+.2} | {:.2} | {:.3} | {}",
            g.margin_db,
            p.margin_deg,
            p.gain_crossover_rad_s,
            stable(l)
        )
    };
    for (p, row) in points.iter().zip(&DESIGN_ROWS) {
        let sl = open_loops(p, &row.gains);
        let ul = open_loops(p, &LoopGains::THESIS);
        for (i, name) in ["pitch", "bank", "heading", "altitude"].iter().enumerate() {
            t.push(format!(
                "| {:.0} | {name} | {} | {} |",
                p.airspeed_mps,
                cell(&sl[i].margins().unwrap(), &sl[i]),
                cell(&ul[i].margins().unwrap(), &ul[i])
            ));
        }
    }
    t
}

/// Every number of the two tables of docs/gain-scheduling.md regenerated: the gains from
/// [`DESIGN_ROWS`] and the margins of the scheduled and the unscheduled loops at each design
/// speed, line for line at the printed precision. On a mismatch the test prints the tables
/// to paste.
#[test]
fn doc_gain_scheduling_tables_are_regenerated() {
    let (points, _) = design_points();
    let mut differ = Vec::new();
    for (name, table) in [
        ("gains-table", gains_table()),
        ("margins-table", margins_table(&points)),
    ] {
        if doc_section(name) != table {
            differ.push(format!(
                "<!-- {name} -->\n{}\n<!-- /{name} -->",
                table.join("\n")
            ));
        }
    }
    assert!(
        differ.is_empty(),
        "docs/gain-scheduling.md differs; regenerated:\n{}",
        differ.join("\n")
    );
}

/// Between the rows: at the midpoints 12.5, 13.5, 14.5, 15.5, 17 and 19 m/s (trimmed and
/// linearised there, not interpolated) the interpolated gains meet the same requirement as
/// the rows (the altitude loop from 13 m/s), and each loop's gain crossover stays within 1 %
/// of its 15 m/s one (0.31 % at worst, the bank loop at 17 m/s): the scale varies smoothly
/// enough over 1-2 m/s for a straight line.
#[test]
fn req_interpolated_gains_keep_the_margins_between_rows() {
    let (points, k15) = design_points();
    let wc = design_crossovers_rad_s(&points[k15]);
    let schedule = GainSchedule::thesis();
    for v in [12.5, 13.5, 14.5, 15.5, 17.0, 19.0] {
        let p = design_point(v);
        let gains = schedule.gains_at(v);
        let loops = open_loops(&p, &gains);
        for (i, (l, (name, m))) in loops.iter().zip(loop_margins(&p, &gains)).enumerate() {
            let w = m.phase.unwrap().gain_crossover_rad_s;
            eprintln!(
                "{v} m/s {name}: GM {:+.2} dB, PM {:.2} deg, w_c {w:.3} ({:+.2} %)",
                m.gain.unwrap().margin_db,
                m.phase.unwrap().margin_deg,
                100.0 * (w / wc[i] - 1.0)
            );
            if name == "altitude" && v < 13.0 {
                continue;
            }
            assert!((w / wc[i] - 1.0).abs() < 0.01, "{name} at {v} m/s: w_c {w}");
            let poles = closed_loop_poles(l, 1.0).unwrap();
            assert!(
                poles.iter().all(|z| z.re < 0.0),
                "{name} at {v} m/s: {poles:?}"
            );
            for g in &m.phase_crossovers {
                assert!(g.margin_db.abs() >= 6.0, "{name} at {v} m/s: {g:?}");
            }
            for c in &m.gain_crossovers {
                assert!(c.margin_deg.abs() >= 30.0, "{name} at {v} m/s: {c:?}");
            }
        }
    }
}
