//! Fuzz target: the vehicle TOML loader of `mav-aero` over arbitrary UTF-8 text.
//!
//! Checks: `Vehicle::from_toml_str` (policy `Error`) and `Vehicle::from_toml_str_with` (policy
//! `Warn`) return an error or a vehicle, never panic; a vehicle accepted under `Error` is also
//! accepted under `Warn`, with no findings; an accepted vehicle saves with `to_toml_string`
//! and reads back identically (the documented round trip), and its model evaluates at a
//! hover and a cruise condition without panicking (an error is fine).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mav_aero::{
    AeroInput, AeroModel, AirData, Plausibility, PlausibilityPolicy, Surfaces, Vehicle,
};

fn exercise(v: &Vehicle) {
    let text = v.to_toml_string().expect("a valid vehicle saves");
    let back = Vehicle::from_toml_str_with(
        &text,
        &Plausibility::MICRO_AIR_VEHICLE.with_policy(PlausibilityPolicy::Warn),
    );
    match back {
        Ok((again, _)) => assert_eq!(&again, v, "round trip through\n{text}"),
        Err(e) => panic!("a saved vehicle does not load: {e}\n{text}"),
    }
    for (airspeed_mps, alpha_rad, thrust_n) in [(0.0, 1.5, 4.5), (12.0, 0.1, 1.0)] {
        let input = AeroInput {
            air: AirData {
                airspeed_mps,
                alpha_rad,
                beta_rad: 0.05,
                density_kgpm3: 1.225,
                p_radps: 0.1,
                q_radps: -0.2,
                r_radps: 0.3,
            },
            surfaces: Surfaces {
                delta_ht_rad: 0.1,
                delta_vt_rad: -0.1,
                delta_s_rad: 0.05,
            },
            thrust_n,
        };
        let _ = v.aero.evaluate(&input);
    }
}

fuzz_target!(|text: &str| {
    let strict = Vehicle::from_toml_str(text);
    let warn = Vehicle::from_toml_str_with(
        text,
        &Plausibility::MICRO_AIR_VEHICLE.with_policy(PlausibilityPolicy::Warn),
    );
    if let Ok(v) = &strict {
        match &warn {
            Ok((w, findings)) => {
                assert_eq!(w, v);
                assert!(findings.is_empty(), "{findings:?}");
            }
            Err(e) => panic!("accepted under Error, refused under Warn: {e}"),
        }
    }
    // the messages format without panicking
    if let Err(e) = &strict {
        let _ = e.to_string();
    }
    if let Ok((v, findings)) = &warn {
        for f in findings {
            let _ = f.to_string();
        }
        exercise(v);
    }
});
