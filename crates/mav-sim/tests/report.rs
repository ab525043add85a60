//! What the examples print and write for people: aligned tables, numbers without `-0` or
//! NaN, stop reasons in words, metric windows that say when they are empty, departed flights
//! flagged, CSV rows at the requested rate with a unit in every header.

use mav_control::LoopSet;
use mav_dynamics::frames::Vec3;
use mav_dynamics::{SimOptions, StopReason};
use mav_sim::flights::{
    Flight, HoldMode, Laws, THESIS_WIND_NED, TurnMode, fly_with, hold_schedule, in_constant_wind,
    profile_trims, thesis_aircraft, turn_schedule,
};
use mav_sim::report::{DepartureReason, Table, csv_stride, metrics, number, stop_text, write_csv};

/// Level flight at the trim, calm air, altitude loop on, `seconds` long.
fn level_flight(seconds: f64) -> Flight<HoldMode> {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let mut start = trims.level.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let opts = SimOptions {
        duration_s: seconds,
        ..Default::default()
    };
    let modes = hold_schedule(&trims.level, 100.0, LoopSet::NONE, None);
    fly_with(
        &ac,
        &start,
        modes,
        HoldMode::Hold,
        None,
        &opts,
        &Laws::THESIS,
    )
    .unwrap()
}

/// Every column starts where the rule under the header starts, two spaces after the widest
/// cell of the column before it: a long cell widens its column instead of pushing the next
/// one out of line (the fixed 48/26-character columns did).
#[test]
fn req_table_columns_line_up_and_do_not_overflow() {
    let mut t = Table::new(&["metric", "thesis", "ours"]);
    t.row(&["short", "a claim far longer than its heading", "1.5 m"]);
    t.row(&["a much longer metric name than the others", "x", "12.25 m"]);
    t.row(&["µ° ≤", "", "-3.0 m"]);
    let text = t.to_string();
    let lines: Vec<Vec<char>> = text.lines().map(|l| l.chars().collect()).collect();
    assert_eq!(lines.len(), 5, "{text}");
    // Column starts and widths from the rule line ("  -----  -----  ---").
    let rule = &lines[1];
    let mut cols = Vec::new();
    let mut k = 0;
    while k < rule.len() {
        if rule[k] == '-' {
            let start = k;
            while k < rule.len() && rule[k] == '-' {
                k += 1;
            }
            cols.push((start, k - start));
        } else {
            k += 1;
        }
    }
    assert_eq!(cols.len(), 3, "{text}");
    assert_eq!(cols[0].1, "a much longer metric name than the others".len());
    assert_eq!(cols[1].1, "a claim far longer than its heading".len());
    for (i, l) in lines.iter().enumerate() {
        for &(start, _) in &cols[1..] {
            assert!(
                l.len() <= start || (l[start - 1] == ' ' && l[start - 2] == ' '),
                "line {i} runs into the column at {start}:\n{text}"
            );
        }
    }
    // The numeric column is aligned right: every value ends at the column's right edge.
    let (start, width) = cols[2];
    for l in &lines[2..] {
        assert_eq!(l.len(), start + width, "{text}");
    }
}

#[test]
fn req_numbers_for_people_have_no_minus_zero_and_no_nan() {
    assert_eq!(number(-0.0001, 2, "m", "not reached"), "0.00 m");
    assert_eq!(number(-0.0, 0, "deg", "not reached"), "0 deg");
    assert_eq!(number(-1.25, 1, "deg", "-"), "-1.2 deg"); // round half to even of 1.25
    assert_eq!(number(f64::NAN, 2, "m", "not reached"), "not reached");
    assert_eq!(number(f64::INFINITY, 2, "s", "never"), "never");
    assert_eq!(number(73.9349, 2, "", "-"), "73.93");
}

#[test]
fn req_stop_reasons_in_words_with_the_time() {
    let mut f = level_flight(2.0);
    let rec = &mut f.recording;
    assert_eq!(rec.stop, StopReason::Time);
    assert_eq!(
        stop_text(rec, "profile complete"),
        "end time reached at 2.0 s"
    );
    rec.stop = StopReason::GroundContact;
    assert_eq!(
        stop_text(rec, "profile complete"),
        "ground contact at 2.0 s"
    );
    rec.stop = StopReason::ControlLaw;
    assert_eq!(
        stop_text(rec, "profile complete"),
        "profile complete at 2.0 s"
    );
}

/// A metric window that starts after the flight ended has no samples: the hold figure is
/// absent and the text says so (it was 0.00 m, a perfect hold, for a 5 s flight asked from
/// 20 s).
#[test]
fn regress_an_empty_metric_window_says_so() {
    let f = level_flight(5.0);
    let m = metrics(&f, 20.0);
    assert_eq!(m.window_samples, 0);
    assert_eq!(m.max_altitude_error_m, None);
    assert_eq!(m.departure, None);
    assert_eq!(
        m.altitude_hold_text(2),
        "no samples from 20.0 s: the flight ended at 5.0 s"
    );
    // The same flight from 1 s: 401 samples (1.00 ... 5.00 s at 100 Hz).
    let m = metrics(&f, 1.0);
    assert_eq!(m.window_samples, 401);
    assert!(m.max_altitude_error_m.unwrap() < 1e-3, "{m:?}");
    assert!(m.altitude_hold_text(2).ends_with("m from 1 s"), "{m:?}");
    // No track in this flight (heading loop off): no cross-track figure rather than NaN.
    assert_eq!(m.max_cross_track_m, None);
}

/// Turning flight in the thesis's wind with the thesis's laws (ch.4 sec.8.3, thrust fixed):
/// the downdraft makes it fall and spin, it turns its three circles by 17 s and the schedule
/// ends. The summary from 20 s showed a perfect hold (0.00 m). Now the departure is found:
/// more than 10 m below the reference before the window, and the text says "departed".
#[test]
fn regress_a_departed_turn_in_the_thesis_wind_is_flagged() {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let mut start = trims.turn.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let w = Vec3::new(THESIS_WIND_NED[0], THESIS_WIND_NED[1], THESIS_WIND_NED[2]);
    let (acw, s0) = in_constant_wind(&ac, &start, w);
    let opts = SimOptions {
        duration_s: 200.0,
        ..Default::default()
    };
    let modes = turn_schedule(&trims.turn, 100.0, 3.0);
    let first = TurnMode::Circling;
    let f = fly_with(
        &acw,
        &s0,
        modes,
        first,
        Some(TurnMode::Done),
        &opts,
        &Laws::THESIS,
    )
    .unwrap();
    let m = metrics(&f, 20.0);
    // The fall itself, from the recording: the lowest altitude is far below 100 m - 10 m.
    let h_min = f
        .recording
        .samples
        .iter()
        .map(|s| s.state.altitude_m())
        .fold(f64::INFINITY, f64::min);
    assert!(h_min < 90.0, "h min {h_min} m");
    let d = m.departure.expect("the fall is a departure");
    assert!(matches!(d.reason, DepartureReason::AltitudeLost { error_m } if error_m > 10.0));
    assert!(d.t_s < m.duration_s && d.t_s < 20.0, "{d:?}, {m:?}");
    let text = m.altitude_hold_text(2);
    assert!(text.starts_with("departed at "), "{text}");
}

/// `--csv-hz`: a rate that divides the recording's 100 Hz gives every k-th row and the last;
/// any other is refused with the numbers. Every numeric header carries a unit.
#[test]
fn req_csv_at_the_requested_rate_with_units_in_the_headers() {
    let f = level_flight(5.0); // 501 samples, 0.00 ... 5.00 s
    assert_eq!(csv_stride(0.01, 100.0), Ok(1));
    assert_eq!(csv_stride(0.01, 10.0), Ok(10));
    for bad in [30.0, 200.0, 0.0, f64::NAN] {
        let e = csv_stride(0.01, bad).unwrap_err();
        assert!(e.contains("100 Hz"), "{bad}: {e}");
    }
    let mut out = Vec::new();
    write_csv(&f, 10, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 51, "header and 0.0, 0.1, ... 5.0 s");
    let t: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!((t[0], t[1], t[50]), ("0.000", "0.100", "5.000"));
    for h in lines[0].split(',').filter(|h| *h != "mode") {
        assert!(
            ["_s", "_m", "_mps", "_rad", "_radps", "_n"]
                .iter()
                .any(|u| h.ends_with(u)),
            "{h} has no unit"
        );
    }
    assert!(!text.contains("-0.000,") && !text.contains("NaN"), "{text}");
}
