//! `bad_input_`: every invalid vehicle description is refused with a named error that carries
//! the offending numbers and, from a TOML file, the line of the key; absurd-but-finite values
//! are named when the value is built (policy `Error`) or reported beside it (policy `Warn`).

use mav_aero::thesis::{THESIS_MAV_TOML, thesis_mav};
use mav_aero::{
    AeroError, ComponentBuildUp, DuctFlowLaw, Implausible, Inertia, MassProperties, Plausibility,
    PlausibilityPolicy, REPRESENTABLE_RANGE, Vehicle,
};

/// The preset with `from` replaced by `to` (which must occur).
fn preset_with(from: &str, to: &str) -> String {
    assert!(THESIS_MAV_TOML.contains(from), "{from}");
    THESIS_MAV_TOML.replacen(from, to, 1)
}

/// Line and column (from 1, in characters) of the first `needle` in `text`: where a located
/// error must point, found by searching the text, not by the loader.
fn position(text: &str, needle: &str) -> (usize, usize) {
    let offset = text.find(needle).unwrap();
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
}

fn warn() -> Plausibility {
    Plausibility::default().with_policy(PlausibilityPolicy::Warn)
}

/// A key that no duct law has, beside a law without parameters, was accepted (an internally
/// tagged enum lets unknown keys through beside a unit variant); now it is refused at the
/// key's line like an unknown key anywhere else, and so is a `factor` beside a law that has
/// none and a constant factor without its `factor`.
#[test]
fn bad_input_unknown_key_in_the_duct_law_is_refused() {
    let text = preset_with(
        "kind = \"cos_alpha_plus_induced\"",
        "kind = \"cos_alpha_plus_induced\"\nfactr = 9.0",
    );
    let (line, _) = position(&text, "factr = 9.0");
    let Err(AeroError::Toml { message }) = Vehicle::from_toml_str(&text) else {
        panic!("accepted an unknown key");
    };
    assert!(
        message.contains(&format!("line {line}, column 1"))
            && message.contains("unknown field `factr`, expected `kind` or `factor`"),
        "{message}"
    );
    // The same typo beside a constant factor.
    let text = preset_with(
        "kind = \"cos_alpha_plus_induced\"",
        "kind = \"constant_factor\"\nfactor = 1.5\nfactr = 9.0",
    );
    let Err(AeroError::Toml { message }) = Vehicle::from_toml_str(&text) else {
        panic!("accepted an unknown key");
    };
    assert!(message.contains("unknown field `factr`"), "{message}");
    // A factor where the law has none; a constant factor without it.
    for (law, says) in [
        (
            "kind = \"one_plus_induced\"\nfactor = 1.5",
            "unknown field `factor` (only kind `constant_factor` has one)",
        ),
        (
            "kind = \"constant_factor\"",
            "missing field `factor` (kind `constant_factor` needs it)",
        ),
    ] {
        let text = preset_with("kind = \"cos_alpha_plus_induced\"", law);
        let Err(AeroError::Toml { message }) = Vehicle::from_toml_str(&text) else {
            panic!("{law}: accepted");
        };
        assert!(message.contains(says), "{message}");
    }
    // Every law still round-trips through TOML.
    for law in [
        DuctFlowLaw::CosAlphaPlusInduced,
        DuctFlowLaw::OnePlusInduced,
        DuctFlowLaw::ConstantFactor { factor: 1.52361 },
    ] {
        let mut v = thesis_mav();
        v.aero = v.aero.with_duct_law(law).unwrap();
        let back = Vehicle::from_toml_str(&v.to_toml_string().unwrap()).unwrap();
        assert_eq!(back.aero.duct_law(), law);
    }
}

/// A value that parses but is invalid pointed at the header of the table it is in (line 10
/// `[mass]` for `mass_kg`, line 21 `[aero]` for the span), and a curve's error said
/// `polynomial.coefficients[0]`: now the error is `TomlValue` with the line and column of the
/// key (of the element, inside an array) and the value's full path.
#[test]
fn bad_input_toml_value_errors_name_the_key_line_and_the_curve() {
    let text = preset_with("mass_kg = 0.4587", "mass_kg = -0.4587");
    let (line, column) = position(&text, "mass_kg = -0.4587");
    assert_eq!(
        Vehicle::from_toml_str(&text),
        Err(AeroError::TomlValue {
            line,
            column,
            key: "mass.mass_kg".into(),
            source: Box::new(AeroError::NonPositive {
                field: "mass.mass_kg".into(),
                value: -0.4587
            }),
        })
    );
    assert_eq!((line, column), (13, 1)); // not the `[mass]` header, line 10
    let e = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert_eq!(
        e,
        "vehicle TOML line 13, column 1 (`mass.mass_kg`): mass.mass_kg must be positive, got -0.4587"
    );
    let text = preset_with("span_m = 0.43", "span_m = 0.0");
    let (line, column) = position(&text, "span_m = 0.0");
    assert_eq!(
        Vehicle::from_toml_str(&text),
        Err(AeroError::TomlValue {
            line,
            column,
            key: "aero.geometry.span_m".into(),
            source: Box::new(AeroError::NonPositive {
                field: "aero.geometry.span_m".into(),
                value: 0.0
            }),
        })
    );
    // A coefficient of the wing-body lift curve: its path, the element's column.
    let text = preset_with(
        "coefficients = [0.0492, 2.3565]",
        "coefficients = [nan, 2.3565]",
    );
    let (line, column) = position(&text, "nan, 2.3565");
    let err = Vehicle::from_toml_str(&text).unwrap_err();
    let AeroError::TomlValue {
        line: l,
        column: c,
        ref key,
        ref source,
    } = err
    else {
        panic!("{err:?}");
    };
    assert_eq!(
        (l, c, key.as_str()),
        (line, column, "aero.wing_body.lift.coefficients[0]")
    );
    assert!(
        matches!(**source, AeroError::NonFinite { ref field, value }
            if field == "aero.wing_body.lift.coefficients[0]" && value.is_nan()),
        "{source:?}"
    );
    // A table's abscissa that does not increase: the element itself.
    let text = preset_with(
        "lift = { kind = \"polynomial\", coefficients = [0.0492, 2.3565], range = [0.0, 0.349066], out_of_range = \"extrapolate\" }",
        "lift = { kind = \"table\", x = [0.0, 0.2, 0.1], y = [0.0, 0.5, 0.8] }",
    );
    let (line, column) = position(&text, "0.1], y");
    assert_eq!(
        Vehicle::from_toml_str(&text),
        Err(AeroError::TomlValue {
            line,
            column,
            key: "aero.wing_body.lift.x[2]".into(),
            source: Box::new(AeroError::NonIncreasingAbscissa {
                field: "aero.wing_body.lift".into(),
                index: 2,
                previous: 0.2,
                value: 0.1
            }),
        })
    );
    // An error about a whole tensor points at its table's header.
    let text = preset_with("ixz_kgm2 = 0.0 ", "ixz_kgm2 = 0.003 ");
    let (line, _) = position(&text, "[mass.inertia]");
    let (_, column) = position("[mass.inertia]", "inertia");
    assert_eq!(
        Vehicle::from_toml_str(&text),
        Err(AeroError::TomlValue {
            line,
            column,
            key: "mass.inertia".into(),
            source: Box::new(AeroError::InertiaNotPositiveDefinite {
                field: "mass.inertia".into(),
                ixx: 0.00154,
                izz: 0.00569,
                ixz: 0.003
            }),
        })
    );
    // Syntax and shape errors stay the parser's, with its line.
    assert!(matches!(
        Vehicle::from_toml_str("name = 3"),
        Err(AeroError::Toml { .. })
    ));
}

/// A mass of 1e-320 kg, moments of inertia of 1e308 kg m^2 and a tail arm of -50 m were
/// accepted, and the flight failed later on a NaN (1/m and Ixx Izz overflow) or flew on
/// nonsense. Now: outside `REPRESENTABLE_RANGE` a mass or moment is refused whatever the
/// policy; outside the plausible range (defaults `Plausibility::MICRO_AIR_VEHICLE`) it is
/// refused under `Error` and returned as a warning under `Warn`.
#[test]
fn bad_input_implausible_mass_inertia_and_arm_are_named_at_construction() {
    let i = Inertia::new(0.00154, 0.0044, 0.00569, 0.0).unwrap();
    let [lo, hi] = REPRESENTABLE_RANGE;
    assert_eq!([lo, hi], [1e-150, 1e150]);
    let tiny = AeroError::Unrepresentable {
        field: "mass.mass_kg".into(),
        value: 1e-320,
        lo,
        hi,
    };
    assert_eq!(MassProperties::new(1e-320, i), Err(tiny.clone()));
    assert_eq!(MassProperties::new_with(1e-320, i, &warn()), Err(tiny));
    assert_eq!(
        MassProperties::new(1e-320, i).unwrap_err().to_string(),
        "mass.mass_kg = 1e-320 is outside [1e-150, 1e150], the range in which the model's \
         products and reciprocals stay finite"
    );
    // Representable but implausible (1 microgram): refused, or accepted with the finding.
    let light = Implausible {
        field: "mass.mass_kg",
        value: 1e-9,
        lo: 1e-4,
        hi: 25.0,
    };
    assert_eq!(
        MassProperties::new(1e-9, i),
        Err(AeroError::Implausible(light))
    );
    let (m, warnings) = MassProperties::new_with(1e-9, i, &warn()).unwrap();
    assert_eq!((m.mass_kg(), warnings), (1e-9, vec![light]));
    // Moments of 1e308: Ixx Izz overflows.
    let huge = AeroError::Unrepresentable {
        field: "mass.inertia.ixx_kgm2".into(),
        value: 1e308,
        lo,
        hi,
    };
    assert_eq!(Inertia::new(1e308, 1e308, 1e308, 0.0), Err(huge.clone()));
    assert_eq!(
        Inertia::new_with(1e308, 1e308, 1e308, 0.0, &warn()),
        Err(huge)
    );
    // 50 kg m^2 on every axis: three findings under Warn, the first one under Error.
    let big = |field| Implausible {
        field,
        value: 50.0,
        lo: 1e-10,
        hi: 10.0,
    };
    assert_eq!(
        Inertia::new(50.0, 50.0, 50.0, 0.0),
        Err(AeroError::Implausible(big("mass.inertia.ixx_kgm2")))
    );
    let (_, warnings) = Inertia::new_with(50.0, 50.0, 50.0, 0.0, &warn()).unwrap();
    assert_eq!(
        warnings,
        [
            big("mass.inertia.ixx_kgm2"),
            big("mass.inertia.iyy_kgm2"),
            big("mass.inertia.izz_kgm2")
        ]
    );
    // A horizontal tail 50 m ahead of the c.g.
    let mut spec = thesis_mav().aero.spec().clone();
    spec.horizontal_tail.arm_m = -50.0;
    let far = Implausible {
        field: "aero.horizontal_tail.arm_m",
        value: -50.0,
        lo: -2.0,
        hi: 2.0,
    };
    assert_eq!(
        ComponentBuildUp::new(spec.clone()),
        Err(AeroError::Implausible(far))
    );
    assert_eq!(
        far.to_string(),
        "aero.horizontal_tail.arm_m = -50.0 is outside the plausible range [-2.0, 2.0]"
    );
    let (model, warnings) = ComponentBuildUp::new_with(spec, &warn()).unwrap();
    assert_eq!(
        (model.spec().horizontal_tail.arm_m, warnings),
        (-50.0, vec![far])
    );
    // From a TOML file: located at the key; under Warn, loaded with the finding.
    let text = preset_with("arm_m = 0.2579", "arm_m = -50.0");
    let (line, column) = position(&text, "arm_m = -50.0");
    assert_eq!(
        Vehicle::from_toml_str(&text),
        Err(AeroError::TomlValue {
            line,
            column,
            key: "aero.horizontal_tail.arm_m".into(),
            source: Box::new(AeroError::Implausible(far)),
        })
    );
    let (v, warnings) = Vehicle::from_toml_str_with(&text, &warn()).unwrap();
    assert_eq!(
        (v.aero.spec().horizontal_tail.arm_m, warnings),
        (-50.0, vec![far])
    );
    let text = preset_with("mass_kg = 0.4587", "mass_kg = 1e-320");
    assert!(matches!(
        Vehicle::from_toml_str_with(&text, &warn()),
        Err(AeroError::TomlValue { line: 13, ref source, .. })
            if matches!(**source, AeroError::Unrepresentable { value, .. } if value == 1e-320)
    ));
    // Limits that are not ranges are refused before anything is checked.
    let inverted = Plausibility {
        mass_kg: [25.0, 1e-4],
        ..Plausibility::default()
    };
    assert_eq!(
        MassProperties::new_with(0.4587, i, &inverted),
        Err(AeroError::InvalidRange {
            field: "plausibility.mass_kg".into(),
            lo: 25.0,
            hi: 1e-4
        })
    );
    // The thesis MAV is plausible.
    assert!(
        Vehicle::from_toml_str_with(THESIS_MAV_TOML, &warn())
            .unwrap()
            .1
            .is_empty()
    );
}
