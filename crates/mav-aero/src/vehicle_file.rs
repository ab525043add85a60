//! Loading a vehicle TOML in two steps, so that an invalid value is named by its full path and
//! located at its key:
//!
//! ```text
//! 1. shape   text -> VehicleFile (serde: syntax, unknown or missing keys, wrong types;
//!            the parser's own error, with its line)
//! 2. values  VehicleFile -> Vehicle (every constructor's validation and plausibility, each
//!            curve named by its path: aero.wing_body.lift.coefficients[0])
//!            an error's path -> the key's span in the parsed document -> line, column
//! ```
//! `VehicleFile` mirrors [`Vehicle`]'s serialised form with the curves and the mass properties
//! unvalidated; the round trip `Vehicle::to_toml_string` -> `Vehicle::from_toml_str` is tested.

use serde::Deserialize;
use toml::de::{DeTable, DeValue};

use crate::AeroError;
use crate::build_up::ComponentBuildUp;
use crate::curve::{Curve, PolynomialSpec, TableSpec};
use crate::plausibility::{Implausible, Plausibility};
use crate::spec::{
    AeroSpec, DuctFlowLaw, DuctSurface, Envelope, Motor, PostStall, ReferenceGeometry, Stators,
    WingBody,
};
use crate::vehicle::{MassSpec, Vehicle};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct VehicleFile {
    name: String,
    mass: MassSpec,
    aero: AeroFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AeroFile {
    geometry: ReferenceGeometry,
    duct_law: DuctFlowLaw,
    envelope: Envelope,
    rate_min_airspeed_mps: f64,
    #[serde(default)]
    post_stall: Option<PostStall>,
    wing_body: WingBodyFile,
    horizontal_tail: SurfaceFile,
    vertical_tail: SurfaceFile,
    stators: StatorsFile,
    motor: Motor,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WingBodyFile {
    lift: CurveFile,
    drag: CurveFile,
    pitch: CurveFile,
    side: CurveFile,
    roll: CurveFile,
    yaw: CurveFile,
    strip_integral_m4: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SurfaceFile {
    lift: CurveFile,
    drag: CurveFile,
    #[serde(default)]
    moment: Option<CurveFile>,
    arm_m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StatorsFile {
    drag: CurveFile,
    roll: CurveFile,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum CurveFile {
    Polynomial(PolynomialSpec),
    Table(TableSpec),
}

impl CurveFile {
    fn build(self, field: &str) -> Result<Curve, AeroError> {
        match self {
            CurveFile::Polynomial(p) => p.build(field).map(Curve::Polynomial),
            CurveFile::Table(t) => t.build(field).map(Curve::Table),
        }
    }
}

impl SurfaceFile {
    fn build(self, name: &str) -> Result<DuctSurface, AeroError> {
        Ok(DuctSurface {
            lift: self.lift.build(&format!("aero.{name}.lift"))?,
            drag: self.drag.build(&format!("aero.{name}.drag"))?,
            moment: match self.moment {
                Some(m) => Some(m.build(&format!("aero.{name}.moment"))?),
                None => None,
            },
            arm_m: self.arm_m,
        })
    }
}

impl VehicleFile {
    /// Step 1: the file's shape.
    pub(crate) fn parse(text: &str) -> Result<Self, AeroError> {
        toml::from_str(text).map_err(|e| AeroError::Toml {
            message: e.to_string(),
        })
    }

    /// Step 2: the validated vehicle and the findings of a `Warn` policy; an error is
    /// located in `text`.
    pub(crate) fn build(
        self,
        text: &str,
        plausibility: &Plausibility,
    ) -> Result<(Vehicle, Vec<Implausible>), AeroError> {
        self.build_unlocated(plausibility)
            .map_err(|e| locate(text, e))
    }

    fn build_unlocated(
        self,
        plausibility: &Plausibility,
    ) -> Result<(Vehicle, Vec<Implausible>), AeroError> {
        let (mass, mut warnings) = self.mass.build(plausibility)?;
        let a = self.aero;
        let wb = a.wing_body;
        let c = |curve: CurveFile, name: &str| curve.build(&format!("aero.wing_body.{name}"));
        let wing_body = WingBody {
            lift: c(wb.lift, "lift")?,
            drag: c(wb.drag, "drag")?,
            pitch: c(wb.pitch, "pitch")?,
            side: c(wb.side, "side")?,
            roll: c(wb.roll, "roll")?,
            yaw: c(wb.yaw, "yaw")?,
            strip_integral_m4: wb.strip_integral_m4,
        };
        let spec = AeroSpec {
            geometry: a.geometry,
            duct_law: a.duct_law,
            envelope: a.envelope,
            rate_min_airspeed_mps: a.rate_min_airspeed_mps,
            post_stall: a.post_stall,
            wing_body,
            horizontal_tail: a.horizontal_tail.build("horizontal_tail")?,
            vertical_tail: a.vertical_tail.build("vertical_tail")?,
            stators: Stators {
                drag: a.stators.drag.build("aero.stators.drag")?,
                roll: a.stators.roll.build("aero.stators.roll")?,
            },
            motor: a.motor,
        };
        let (aero, more) = ComponentBuildUp::new_with(spec, plausibility)?;
        warnings.extend(more);
        Ok((
            Vehicle {
                name: self.name,
                mass,
                aero,
            },
            warnings,
        ))
    }
}

/// The dotted path (with `[index]` for array elements) of the value a validation error is
/// about, if it names one.
fn error_path(e: &AeroError) -> Option<String> {
    Some(match e {
        AeroError::NonFinite { field, .. }
        | AeroError::NonPositive { field, .. }
        | AeroError::Unrepresentable { field, .. }
        | AeroError::InertiaNotPositiveDefinite { field, .. }
        | AeroError::InertiaTriangleInequality { field, .. }
        | AeroError::TableShape { field, .. }
        | AeroError::BlendTooWide { field, .. }
        | AeroError::InvalidRange { field, .. } => field.clone(),
        AeroError::NonIncreasingAbscissa { field, index, .. } => format!("{field}.x[{index}]"),
        // A range that is not ordered: the curve's `range` (the envelope's ranges are keys
        // themselves, and the search stops at the deepest key that exists).
        AeroError::InvalidCurve { field, reason } if reason.starts_with("range") => {
            format!("{field}.range")
        }
        AeroError::InvalidCurve { field, .. } => field.clone(),
        AeroError::Implausible(finding) => finding.field.to_owned(),
        _ => return None,
    })
}

/// `e` located at the deepest key of its path found in `text` (unchanged if it names no path).
fn locate(text: &str, e: AeroError) -> AeroError {
    let Some(path) = error_path(&e) else {
        return e;
    };
    let Ok(doc) = DeTable::parse(text) else {
        return e;
    };
    let Some((offset, key)) = find(doc.get_ref(), &path) else {
        return e;
    };
    let Some(before) = text.get(..offset) else {
        return e;
    };
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    AeroError::TomlValue {
        line: before.matches('\n').count() + 1,
        column: before[line_start..].chars().count() + 1,
        key,
        source: Box::new(e),
    }
}

/// The byte offset of the deepest key (or array element) of `path` present in `table`, and
/// the part of the path it is.
fn find(table: &DeTable<'_>, path: &str) -> Option<(usize, String)> {
    let mut current = Some(table);
    let mut found: Option<(usize, String)> = None;
    let mut located = String::new();
    for segment in path.split('.') {
        let Some(table) = current else {
            return found;
        };
        let (name, indices) = match segment.find('[') {
            Some(i) => (&segment[..i], &segment[i..]),
            None => (segment, ""),
        };
        let Some((key, mut value)) = table.iter().find(|(k, _)| k.get_ref() == name) else {
            return found;
        };
        if !located.is_empty() {
            located.push('.');
        }
        located.push_str(name);
        found = Some((key.span().start, located.clone()));
        // `[0][1]`: the elements, while they exist.
        for index in indices.split(['[', ']']).filter(|s| !s.is_empty()) {
            let element = match (value.get_ref(), index.parse::<usize>()) {
                (DeValue::Array(a), Ok(i)) => a.get(i),
                _ => None,
            };
            let Some(element) = element else {
                return found;
            };
            located.push('[');
            located.push_str(index);
            located.push(']');
            found = Some((element.span().start, located.clone()));
            value = element;
        }
        current = match value.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    found
}
