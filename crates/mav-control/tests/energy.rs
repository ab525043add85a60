//! The total-energy control and the envelope protection (crate::energy), on their own and in
//! the autopilot: the documented law worked by hand for single updates, the protections'
//! bounds, bumpless engagement, and the contract for bad configuration and inputs.

use mav_control::{
    Autopilot, ControlError, Controls, EnergyConfig, EnergyGains, EnergyInputs, Envelope, Limits,
    LoopSet, Measurements, References, SampleTime, Surfaces, Tecs,
};

/// The thesis MAV's weight, N: m = 0.45870 kg (docs/model.md, parameters), g = 9.80665.
const W: f64 = 0.4587 * 9.806_65;
const G: f64 = 9.806_65;
const T_TRIM: f64 = 2.1941; // thesis Table 3.1, level flight at 15 m/s

fn dt() -> SampleTime {
    SampleTime::from_hz(100.0).unwrap()
}

fn thrust_limits() -> Limits {
    Limits::new(0.0, 5.0).unwrap()
}

/// Level flight at 15 m/s and 100 m, the trim's pitch and alpha (Table 3.1: 0.1677 rad).
fn level() -> EnergyInputs {
    EnergyInputs {
        altitude_ref_m: 100.0,
        climb_rate_ff_mps: 0.0,
        airspeed_ref_mps: 15.0,
        altitude_m: 100.0,
        climb_rate_mps: 0.0,
        airspeed_mps: 15.0,
        pitch_rad: 0.1677,
        alpha_rad: 0.1677,
        bank_rad: 0.0,
    }
}

fn tecs() -> Tecs {
    Tecs::new(EnergyConfig::for_weight(W)).unwrap()
}

/// Engaged on a sample with errors, the first update returns the thrust it was engaged with
/// and the measured pitch as its demand: no step in either command.
#[test]
fn analytic_engagement_is_bumpless() {
    for (dh, dv, hdot) in [(0.0, 0.0, 0.0), (5.0, -2.0, 0.7), (-3.0, 1.5, -1.2)] {
        let mut t = tecs();
        t.engage(2.5);
        let x = EnergyInputs {
            altitude_ref_m: 100.0 + dh,
            airspeed_ref_mps: 15.0 + dv,
            climb_rate_mps: hdot,
            ..level()
        };
        let o = t.update(dt(), &x, T_TRIM, thrust_limits(), None).unwrap();
        assert!((o.thrust_n - 2.5).abs() < 1e-12, "{o:?}");
        assert!((o.pitch_rad - x.pitch_rad).abs() < 1e-12, "{o:?}");
    }
}

/// The law of the module docs worked by hand for the second update after engaging in trim:
/// a height error of 1 m (speed on its reference, nothing moving) asks for
/// hdot_dem = k_h * 1 m; gamma_dem = hdot_dem / V; e_T = e_B = gamma_dem (balanced weights);
/// thrust = T_trim + W (k_TP e_T + I_T), with I_T = 0 (engaged at the trim thrust with zero
/// errors, then k_TI * 0 * dt); pitch = theta + gamma_dem (feed-forward, w_h = 1) +
/// k_PP e_B + I_B with I_B = theta after the first update (engaged with zero errors).
#[test]
fn analytic_a_height_error_asks_for_thrust_and_pitch_up_together() {
    let g = EnergyGains::DESIGN;
    let mut t = tecs();
    t.engage(T_TRIM);
    let x0 = level();
    t.update(dt(), &x0, T_TRIM, thrust_limits(), None).unwrap();
    let x = EnergyInputs {
        altitude_ref_m: 101.0,
        ..x0
    };
    let o = t.update(dt(), &x, T_TRIM, thrust_limits(), None).unwrap();
    let gamma_dem = g.height_per_s * 1.0 / 15.0;
    let thrust = T_TRIM + W * g.thrust_p * gamma_dem;
    let pitch = x0.pitch_rad + gamma_dem + g.pitch_p_rad * gamma_dem;
    assert!(
        (o.thrust_n - thrust).abs() < 1e-12,
        "{} vs {thrust}",
        o.thrust_n
    );
    assert!(
        (o.pitch_rad - pitch).abs() < 1e-12,
        "{} vs {pitch}",
        o.pitch_rad
    );
    assert!(!o.protections.any_envelope());
}

/// A speed deficit (height on its reference): the total energy rate asks for thrust, the
/// balance for pitch down by the same amount (e_T = nu_dem, e_B = −nu_dem with balanced
/// weights; no pitch feed-forward without a height demand).
#[test]
fn analytic_a_speed_deficit_asks_for_thrust_and_pitch_down() {
    let g = EnergyGains::DESIGN;
    let mut t = tecs();
    t.engage(T_TRIM);
    let x0 = level();
    t.update(dt(), &x0, T_TRIM, thrust_limits(), None).unwrap();
    let x = EnergyInputs {
        airspeed_ref_mps: 16.0,
        ..x0
    };
    let o = t.update(dt(), &x, T_TRIM, thrust_limits(), None).unwrap();
    let nu_dem = g.speed_per_s * 1.0 / G;
    assert!((o.thrust_n - (T_TRIM + W * g.thrust_p * nu_dem)).abs() < 1e-12);
    assert!((o.pitch_rad - (x0.pitch_rad - g.pitch_p_rad * nu_dem)).abs() < 1e-12);
}

/// The alpha limiter: whatever the height demand, the pitch demand stays at or below
/// theta + alpha_max − alpha (the quasi-steady bound), and says so; likewise at the bottom.
#[test]
fn analytic_alpha_limiter_bounds_the_pitch_demand() {
    let e = Envelope::THESIS_MAV;
    for (alpha, dh) in [(0.28, 50.0), (0.299, 20.0), (0.32, 5.0)] {
        let mut t = tecs();
        let x = EnergyInputs {
            alpha_rad: alpha,
            ..level()
        };
        t.update(dt(), &x, T_TRIM, thrust_limits(), Some(&e))
            .unwrap();
        let x = EnergyInputs {
            altitude_ref_m: 100.0 + dh,
            ..x
        };
        let o = t
            .update(dt(), &x, T_TRIM, thrust_limits(), Some(&e))
            .unwrap();
        let bound = x.pitch_rad + e.alpha_max_rad - alpha;
        assert!(o.pitch_rad <= bound + 1e-15, "{} > {bound}", o.pitch_rad);
        assert!(o.protections.alpha_high, "{o:?}");
    }
    let mut t = tecs();
    let x = EnergyInputs {
        alpha_rad: 0.05,
        ..level()
    };
    t.update(dt(), &x, T_TRIM, thrust_limits(), Some(&e))
        .unwrap();
    let x = EnergyInputs {
        altitude_ref_m: 60.0,
        ..x
    };
    let o = t
        .update(dt(), &x, T_TRIM, thrust_limits(), Some(&e))
        .unwrap();
    assert!(o.pitch_rad >= x.pitch_rad + e.alpha_min_rad - 0.05 - 1e-15);
    assert!(o.protections.alpha_low, "{o:?}");
}

/// Below the minimum airspeed the height demand yields entirely (s = 1): a climb demand
/// gets no pitch-up, the speed deficit pitches down, and the thrust floor is the maximum.
#[test]
fn analytic_underspeed_overrides_the_height_demand() {
    let e = Envelope::THESIS_MAV;
    let mut t = tecs();
    let slow = EnergyInputs {
        airspeed_mps: e.min_airspeed_mps - 0.5,
        altitude_ref_m: 120.0,
        ..level()
    };
    t.update(dt(), &slow, T_TRIM, thrust_limits(), Some(&e))
        .unwrap();
    let o = t
        .update(dt(), &slow, T_TRIM, thrust_limits(), Some(&e))
        .unwrap();
    assert!(o.protections.underspeed);
    assert_eq!(o.thrust_n, 5.0, "thrust floor raised to the maximum");
    assert!(
        o.pitch_rad < slow.pitch_rad,
        "pitch {} must go down",
        o.pitch_rad
    );
    // the same sample without protection climbs
    let mut t = tecs();
    t.update(dt(), &slow, T_TRIM, thrust_limits(), None)
        .unwrap();
    let o = t
        .update(dt(), &slow, T_TRIM, thrust_limits(), None)
        .unwrap();
    assert!(o.pitch_rad > slow.pitch_rad);
}

/// Anti-windup: with the thrust held at its maximum by a long height deficit, the thrust
/// integrator stops growing, so the thrust leaves the limit as soon as the error reverses.
#[test]
fn analytic_thrust_integrator_holds_at_the_limit() {
    let mut t = tecs();
    let low = EnergyInputs {
        altitude_ref_m: 200.0,
        ..level()
    };
    for _ in 0..1000 {
        t.update(dt(), &low, T_TRIM, thrust_limits(), None).unwrap();
    }
    let (i_t, _) = t.integrators();
    let after = t.integrators();
    t.update(dt(), &low, T_TRIM, thrust_limits(), None).unwrap();
    assert_eq!(t.integrators().0, after.0, "integrator moved at the limit");
    // the integrator alone never asks for more than the whole thrust range
    assert!(W * i_t <= 5.0, "integrator {i_t} per weight");
}

/// Non-finite inputs: any required one holds (None); a non-finite alpha only switches the
/// alpha limiter off for that sample.
#[test]
fn bad_input_non_finite_energy_inputs() {
    let e = Envelope::THESIS_MAV;
    for field in 0..8 {
        let mut t = tecs();
        let mut x = level();
        match field {
            0 => x.altitude_ref_m = f64::NAN,
            1 => x.climb_rate_ff_mps = f64::INFINITY,
            2 => x.airspeed_ref_mps = f64::NAN,
            3 => x.altitude_m = f64::NAN,
            4 => x.climb_rate_mps = f64::NAN,
            5 => x.airspeed_mps = f64::NEG_INFINITY,
            6 => x.pitch_rad = f64::NAN,
            _ => {
                assert!(
                    t.update(dt(), &x, f64::NAN, thrust_limits(), Some(&e))
                        .is_none()
                );
                continue;
            }
        }
        assert!(
            t.update(dt(), &x, T_TRIM, thrust_limits(), Some(&e))
                .is_none(),
            "{field}"
        );
    }
    let mut t = tecs();
    let x = EnergyInputs {
        alpha_rad: f64::NAN,
        altitude_ref_m: 150.0,
        ..level()
    };
    let o = t
        .update(dt(), &x, T_TRIM, thrust_limits(), Some(&e))
        .unwrap();
    assert!(o.thrust_n.is_finite() && o.pitch_rad.is_finite());
    assert!(!o.protections.alpha_high && !o.protections.alpha_low);
}

/// Bad configuration: errors naming the parameter and carrying the value.
#[test]
fn bad_input_energy_configuration() {
    let c = EnergyConfig::for_weight(W);
    let bad = [
        (EnergyConfig { weight_n: 0.0, ..c }, "vehicle weight", 0.0),
        (
            EnergyConfig {
                speed_weight: 2.5,
                ..c
            },
            "TECS speed weight",
            2.5,
        ),
        (
            EnergyConfig {
                gains: EnergyGains {
                    thrust_p: f64::NAN,
                    ..c.gains
                },
                ..c
            },
            "TECS thrust P gain",
            f64::NAN,
        ),
        (
            EnergyConfig {
                gains: EnergyGains {
                    pitch_i_rad_per_s: -0.1,
                    ..c.gains
                },
                ..c
            },
            "TECS pitch I gain",
            -0.1,
        ),
    ];
    for (config, name, value) in bad {
        let e = Tecs::new(config).unwrap_err();
        let text = e.to_string();
        assert!(text.contains(name), "{text}");
        if value.is_finite() {
            assert!(text.contains(&format!("{value}")), "{text}");
        }
    }
    let inverted = Envelope {
        alpha_min_rad: 0.4,
        ..Envelope::THESIS_MAV
    };
    assert!(matches!(
        inverted.validate(),
        Err(ControlError::InvertedLimits { lo, hi, .. }) if lo == 0.4 && hi == Envelope::THESIS_MAV.alpha_max_rad
    ));
    let mut ap = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
    let no_bank = Envelope {
        bank_max_rad: 0.0,
        ..Envelope::THESIS_MAV
    };
    assert!(matches!(
        ap.set_envelope(Some(no_bank)),
        Err(ControlError::NotPositive { value, .. }) if value == 0.0
    ));
    assert!(ap.envelope().is_none(), "nothing changes on an error");
}

const LEVEL: Controls = Controls {
    thrust_n: T_TRIM,
    surfaces: Surfaces {
        delta_ht_rad: -0.052, // thesis Table 3.1
        delta_vt_rad: 0.0,
        delta_s_rad: 0.0904,
    },
};

const ENERGY: LoopSet = LoopSet {
    energy: true,
    heading: true,
    bank: true,
    ..LoopSet::NONE
};

/// The energy control takes delta_HT and thrust: it cannot run with the loops that drive
/// them, and a mode that asks for it needs one installed.
#[test]
fn bad_input_energy_loop_conflicts_and_absence() {
    assert_eq!(
        Autopilot::thesis(LEVEL, ENERGY).unwrap_err(),
        ControlError::EnergyControlMissing { mode_index: 0 }
    );
    let mut ap = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
    ap.set_energy_control(tecs());
    for other in [
        LoopSet {
            altitude: true,
            ..ENERGY
        },
        LoopSet {
            pitch: true,
            ..ENERGY
        },
        LoopSet {
            airspeed: true,
            ..ENERGY
        },
    ] {
        assert_eq!(
            ap.set_mode(LEVEL, other, mav_control::Transfer::Bumpless),
            Err(ControlError::ConflictingLoops { mode_index: 0 })
        );
    }
    ap.set_mode(LEVEL, ENERGY, mav_control::Transfer::Bumpless)
        .unwrap();
}

/// In the autopilot: the bank reference is clipped to the envelope's bank limit (the commands
/// are those of a twin given the limit itself), the clip is reported, and the energy control
/// sets thrust while the pitch loop under it holds delta_HT at trim on a trimmed sample.
#[test]
fn analytic_autopilot_bank_limit_and_energy_channels() {
    let e = Envelope::THESIS_MAV;
    let mut ap = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
    ap.set_energy_control(tecs());
    ap.set_envelope(Some(e)).unwrap();
    ap.set_mode(LEVEL, ENERGY, mav_control::Transfer::Bumpless)
        .unwrap();
    let mut twin = ap.clone();
    let y = Measurements {
        altitude_m: 100.0,
        pitch_rad: 0.1677,
        airspeed_mps: 15.0,
        alpha_rad: 0.1677,
        ..Default::default()
    };
    let r = References {
        altitude_m: 100.0,
        airspeed_mps: 15.0,
        bank_rad: 1.2,
        ..Default::default()
    };
    let c = ap.update(dt(), &r, &y);
    let c_twin = twin.update(
        dt(),
        &References {
            bank_rad: e.bank_max_rad,
            ..r
        },
        &y,
    );
    assert_eq!(c, c_twin);
    assert!(ap.protections().bank_limited);
    assert!(!twin.protections().bank_limited);
    // trimmed sample, engaged bumplessly: thrust and tail stay at trim
    assert!((c.thrust_n - T_TRIM).abs() < 1e-12, "{c:?}");
    assert!((c.surfaces.delta_ht_rad - LEVEL.surfaces.delta_ht_rad).abs() < 1e-12);
}

/// The thesis MAV's envelope is the one its CFD range (thesis App. A: alpha 0 to 20 deg,
/// 0.349066 rad) gives with the documented margins.
#[test]
fn analytic_thesis_envelope_from_the_cfd_range() {
    let e = Envelope::from_alpha_range([0.0, 0.349_066]).unwrap();
    assert!((e.alpha_max_rad - Envelope::THESIS_MAV.alpha_max_rad).abs() < 1e-15);
    assert!((e.alpha_min_rad - 0.03).abs() < 1e-15);
    assert!(matches!(
        Envelope::from_alpha_range([0.0, 0.05]),
        Err(ControlError::InvertedLimits { .. })
    ));
}

/// On standby the energy control's modes fly the separate loops: the commands are those of
/// a twin whose mode has the altitude and airspeed loops in its place, sample for sample.
/// When the standby ends the energy control engages from the last commands: the first
/// thrust is the last one, and the pitch loop under it starts from the last delta_HT (its
/// demand starts at the measured pitch).
#[test]
fn analytic_energy_standby_flies_the_separate_loops_and_hands_over_bumplessly() {
    let separate = LoopSet {
        energy: false,
        altitude: true,
        airspeed: true,
        ..ENERGY
    };
    let mut ap = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
    ap.set_energy_control(tecs());
    ap.set_energy_standby(true);
    ap.set_mode(LEVEL, ENERGY, mav_control::Transfer::Bumpless)
        .unwrap();
    let mut twin = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
    twin.set_mode(LEVEL, separate, mav_control::Transfer::Bumpless)
        .unwrap();
    let r = References {
        altitude_m: 100.0,
        airspeed_mps: 15.0,
        ..Default::default()
    };
    // a climb through the reference and a speed deficit: every loop acts
    let y = |k: usize| Measurements {
        altitude_m: 99.0 + 0.01 * k as f64,
        pitch_rad: 0.1677 + 0.001 * k as f64,
        airspeed_mps: 14.0 + 0.005 * k as f64,
        climb_rate_mps: 1.0,
        alpha_rad: 0.1677,
        ..Default::default()
    };
    let mut last = Controls::default();
    for k in 0..100 {
        let c = ap.update(dt(), &r, &y(k));
        assert_eq!(c, twin.update(dt(), &r, &y(k)), "sample {k}");
        last = c;
    }
    assert!(ap.energy_standby());
    assert!(
        (last.thrust_n - T_TRIM).abs() > 0.05,
        "the airspeed loop acted: {last:?}"
    );
    ap.set_energy_standby(false);
    let c = ap.update(dt(), &r, &y(100));
    assert!(!ap.energy_standby());
    assert!(
        (c.thrust_n - last.thrust_n).abs() < 1e-12,
        "{c:?} after {last:?}"
    );
    // the pitch PID engaged on the last delta_HT with error 0 (demand = measured pitch)
    let ht = (c.surfaces.delta_ht_rad - last.surfaces.delta_ht_rad).abs();
    assert!(ht < 1e-12, "delta_HT jumped by {ht} rad");
}

/// Bank-to-turn coordination, worked by hand: the turn rate is k_psi times the wrapped
/// heading error, within r_max; the bank is that of the coordinated turn, atan(V r / g)
/// (thesis eq 3.46's relation: 0.2 rad/s at 15 m/s is atan(3 / 9.80665) = 0.296874 rad).
#[test]
fn analytic_turn_coordination_rate_and_bank() {
    use mav_control::TurnCoordination;
    let c = TurnCoordination::THESIS_MAV;
    let k = c.heading_to_turn_rate_per_s;
    assert!((c.turn_rate_rps(0.01) - k * 0.01).abs() < 1e-15);
    assert_eq!(c.turn_rate_rps(1.0), c.max_turn_rate_rps);
    // wrapped: 2 pi − 0.01 is an error of −0.01
    assert!((c.turn_rate_rps(std::f64::consts::TAU - 0.01) + k * 0.01).abs() < 1e-12);
    assert!((TurnCoordination::bank_rad(0.2, 15.0) - (3.0f64 / G).atan()).abs() < 1e-15);
    assert!((TurnCoordination::bank_rad(0.2, 15.0) - 0.296_874).abs() < 1e-6);
    assert_eq!(c.turn_rate_rps(f64::NAN), 0.0);
    assert_eq!(TurnCoordination::bank_rad(0.2, f64::NAN), 0.0);
    for bad in [0.0, -1.0, f64::NAN] {
        let b = TurnCoordination {
            heading_to_turn_rate_per_s: bad,
            ..c
        };
        assert!(matches!(
            b.validate(),
            Err(ControlError::NotPositive {
                name: "turn coordination gain",
                ..
            })
        ));
        let mut ap = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
        assert!(ap.set_turn_coordination(Some(b)).is_err());
        assert!(ap.turn_coordination().is_none());
    }
}
