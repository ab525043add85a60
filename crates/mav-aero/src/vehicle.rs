//! Vehicle description: mass properties plus an aerodynamic model, loaded from and saved to TOML.

use serde::{Deserialize, Serialize};

use crate::AeroError;
use crate::build_up::ComponentBuildUp;
use crate::plausibility::{Implausible, Plausibility, representable};
use crate::vehicle_file::VehicleFile;

/// Where the inertia tensor sits in a vehicle's TOML (`[mass.inertia]`); the prefix of the
/// `field` of every inertia validation error.
const INERTIA_FIELD: &str = "mass.inertia";

/// The inertia tensor about the c.g. in body axes, with the product of inertia `Ixz`
/// (`Ixz = integral x z dm`; the tensor is `[[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]]`,
/// the sign convention of thesis eqs 3.20-3.22). The body is symmetric about its x-z plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "InertiaSpec", into = "InertiaSpec")]
pub struct Inertia {
    ixx: f64,
    iyy: f64,
    izz: f64,
    ixz: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InertiaSpec {
    pub(crate) ixx_kgm2: f64,
    pub(crate) iyy_kgm2: f64,
    pub(crate) izz_kgm2: f64,
    #[serde(default)]
    pub(crate) ixz_kgm2: f64,
}

impl TryFrom<InertiaSpec> for Inertia {
    type Error = AeroError;
    fn try_from(s: InertiaSpec) -> Result<Self, AeroError> {
        Inertia::new(s.ixx_kgm2, s.iyy_kgm2, s.izz_kgm2, s.ixz_kgm2)
    }
}

impl From<Inertia> for InertiaSpec {
    fn from(i: Inertia) -> Self {
        InertiaSpec {
            ixx_kgm2: i.ixx,
            iyy_kgm2: i.iyy,
            izz_kgm2: i.izz,
            ixz_kgm2: i.ixz,
        }
    }
}

impl Inertia {
    /// A validated inertia tensor, kg m^2, with the default [`Plausibility`] (policy
    /// `Error`): [`Inertia::new_with`] without the warnings.
    ///
    /// # Errors
    /// As [`Inertia::new_with`].
    pub fn new(
        ixx_kgm2: f64,
        iyy_kgm2: f64,
        izz_kgm2: f64,
        ixz_kgm2: f64,
    ) -> Result<Self, AeroError> {
        Self::new_with(
            ixx_kgm2,
            iyy_kgm2,
            izz_kgm2,
            ixz_kgm2,
            &Plausibility::default(),
        )
        .map(|(i, _)| i)
    }

    /// A validated inertia tensor, kg m^2, with Ixx, Iyy, Izz checked against
    /// `plausibility.inertia_kgm2`; the findings of a `Warn` policy are returned beside it.
    ///
    /// # Errors
    /// In this order: a non-finite or non-positive moment, a non-finite `ixz`
    /// ([`AeroError::NonFinite`], [`AeroError::NonPositive`]); a moment outside
    /// [`REPRESENTABLE_RANGE`](crate::REPRESENTABLE_RANGE) ([`AeroError::Unrepresentable`],
    /// whatever the policy); a tensor that is not positive definite (`ixx izz <= ixz^2`);
    /// principal moments that break the triangle inequality; a moment outside the plausible
    /// range under the `Error` policy ([`AeroError::Implausible`]); bad plausibility ranges
    /// ([`AeroError::InvalidRange`]).
    pub fn new_with(
        ixx_kgm2: f64,
        iyy_kgm2: f64,
        izz_kgm2: f64,
        ixz_kgm2: f64,
        plausibility: &Plausibility,
    ) -> Result<(Self, Vec<Implausible>), AeroError> {
        plausibility.validate()?;
        const MOMENTS: [&str; 3] = [
            "mass.inertia.ixx_kgm2",
            "mass.inertia.iyy_kgm2",
            "mass.inertia.izz_kgm2",
        ];
        let moments = [ixx_kgm2, iyy_kgm2, izz_kgm2];
        for (field, v) in MOMENTS.into_iter().zip(moments) {
            if !v.is_finite() {
                return Err(AeroError::NonFinite {
                    field: field.into(),
                    value: v,
                });
            }
            if v <= 0.0 {
                return Err(AeroError::NonPositive {
                    field: field.into(),
                    value: v,
                });
            }
        }
        if !ixz_kgm2.is_finite() {
            return Err(AeroError::NonFinite {
                field: format!("{INERTIA_FIELD}.ixz_kgm2"),
                value: ixz_kgm2,
            });
        }
        for (field, v) in MOMENTS.into_iter().zip(moments) {
            representable(field, v)?;
        }
        if ixx_kgm2 * izz_kgm2 <= ixz_kgm2 * ixz_kgm2 {
            return Err(AeroError::InertiaNotPositiveDefinite {
                field: INERTIA_FIELD.into(),
                ixx: ixx_kgm2,
                izz: izz_kgm2,
                ixz: ixz_kgm2,
            });
        }
        let i = Inertia {
            ixx: ixx_kgm2,
            iyy: iyy_kgm2,
            izz: izz_kgm2,
            ixz: ixz_kgm2,
        };
        let p = i.principal();
        let largest = p[2];
        let sum_of_others = p[0] + p[1];
        // A relative slack of 1e-12 accepts a flat plate (I3 = I1 + I2) despite rounding.
        if largest > sum_of_others * (1.0 + 1e-12) {
            return Err(AeroError::InertiaTriangleInequality {
                field: INERTIA_FIELD.into(),
                principal: p,
                largest,
                sum_of_others,
            });
        }
        let mut warnings = Vec::new();
        for (field, v) in MOMENTS.into_iter().zip(moments) {
            plausibility.note(field, v, plausibility.inertia_kgm2, &mut warnings)?;
        }
        Ok((i, warnings))
    }

    /// Ixx, kg m^2.
    pub fn ixx(&self) -> f64 {
        self.ixx
    }
    /// Iyy, kg m^2.
    pub fn iyy(&self) -> f64 {
        self.iyy
    }
    /// Izz, kg m^2.
    pub fn izz(&self) -> f64 {
        self.izz
    }
    /// Ixz, kg m^2.
    pub fn ixz(&self) -> f64 {
        self.ixz
    }

    /// The tensor as a row-major 3x3 array.
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        [
            [self.ixx, 0.0, -self.ixz],
            [0.0, self.iyy, 0.0],
            [-self.ixz, 0.0, self.izz],
        ]
    }

    /// Principal moments in ascending order (the x-z block's eigenvalues and Iyy).
    pub fn principal(&self) -> [f64; 3] {
        let mean = 0.5 * (self.ixx + self.izz);
        let half = (0.25 * (self.ixx - self.izz).powi(2) + self.ixz * self.ixz).sqrt();
        let mut p = [mean - half, self.iyy, mean + half];
        p.sort_by(f64::total_cmp);
        p
    }
}

/// Mass and inertia of a rigid vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MassSpec", into = "MassSpec")]
pub struct MassProperties {
    mass_kg: f64,
    inertia: Inertia,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MassSpec {
    pub(crate) mass_kg: f64,
    pub(crate) inertia: InertiaSpec,
}

impl MassSpec {
    /// The validated mass properties, with the findings of a `Warn` policy.
    pub(crate) fn build(
        self,
        plausibility: &Plausibility,
    ) -> Result<(MassProperties, Vec<Implausible>), AeroError> {
        let i = self.inertia;
        let (inertia, mut warnings) =
            Inertia::new_with(i.ixx_kgm2, i.iyy_kgm2, i.izz_kgm2, i.ixz_kgm2, plausibility)?;
        let (mass, more) = MassProperties::new_with(self.mass_kg, inertia, plausibility)?;
        warnings.extend(more);
        Ok((mass, warnings))
    }
}

impl TryFrom<MassSpec> for MassProperties {
    type Error = AeroError;
    fn try_from(s: MassSpec) -> Result<Self, AeroError> {
        s.build(&Plausibility::default()).map(|(m, _)| m)
    }
}

impl From<MassProperties> for MassSpec {
    fn from(m: MassProperties) -> Self {
        MassSpec {
            mass_kg: m.mass_kg,
            inertia: m.inertia.into(),
        }
    }
}

impl MassProperties {
    /// Validated mass properties with the default [`Plausibility`] (policy `Error`):
    /// [`MassProperties::new_with`] without the warnings.
    ///
    /// # Errors
    /// As [`MassProperties::new_with`].
    pub fn new(mass_kg: f64, inertia: Inertia) -> Result<Self, AeroError> {
        Self::new_with(mass_kg, inertia, &Plausibility::default()).map(|(m, _)| m)
    }

    /// Validated mass properties, the mass checked against `plausibility.mass_kg` (the
    /// inertia was checked when it was built); the findings of a `Warn` policy are returned
    /// beside them.
    ///
    /// # Errors
    /// A mass that is not finite and positive ([`AeroError::NonFinite`],
    /// [`AeroError::NonPositive`]), outside
    /// [`REPRESENTABLE_RANGE`](crate::REPRESENTABLE_RANGE) ([`AeroError::Unrepresentable`],
    /// whatever the policy), or outside the plausible range under the `Error` policy
    /// ([`AeroError::Implausible`]); bad plausibility ranges ([`AeroError::InvalidRange`]).
    pub fn new_with(
        mass_kg: f64,
        inertia: Inertia,
        plausibility: &Plausibility,
    ) -> Result<(Self, Vec<Implausible>), AeroError> {
        plausibility.validate()?;
        const FIELD: &str = "mass.mass_kg";
        if !mass_kg.is_finite() {
            return Err(AeroError::NonFinite {
                field: FIELD.into(),
                value: mass_kg,
            });
        }
        if mass_kg <= 0.0 {
            return Err(AeroError::NonPositive {
                field: FIELD.into(),
                value: mass_kg,
            });
        }
        representable(FIELD, mass_kg)?;
        let mut warnings = Vec::new();
        plausibility.note(FIELD, mass_kg, plausibility.mass_kg, &mut warnings)?;
        Ok((MassProperties { mass_kg, inertia }, warnings))
    }

    /// Mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Inertia tensor about the c.g.
    pub fn inertia(&self) -> &Inertia {
        &self.inertia
    }
}

/// A vehicle: a name, mass properties and an aerodynamic model. Every part is validated when
/// it is built or loaded, so a `Vehicle` is always physically meaningful.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// A human-readable name.
    pub name: String,
    /// Mass and inertia.
    pub mass: MassProperties,
    /// The aerodynamic model.
    pub aero: ComponentBuildUp,
}

impl Vehicle {
    /// Loads a vehicle from TOML text (the format of `data/thesis_mav.toml`) with the default
    /// [`Plausibility`] (policy `Error`): [`Vehicle::from_toml_str_with`] without the warnings.
    ///
    /// # Errors
    /// As [`Vehicle::from_toml_str_with`].
    pub fn from_toml_str(text: &str) -> Result<Self, AeroError> {
        Self::from_toml_str_with(text, &Plausibility::default()).map(|(v, _)| v)
    }

    /// Loads a vehicle from TOML text, its mass, moments of inertia and tail arms checked
    /// against `plausibility`; the findings of a `Warn` policy are returned beside it.
    ///
    /// # Errors
    /// [`AeroError::Toml`] with the parser's message (it names the line) for a syntax error,
    /// an unknown or missing key, or a value of the wrong type; [`AeroError::TomlValue`] for a
    /// value that is invalid or implausible, with the line and column of its key and the
    /// validation error, whose field is the value's dotted path
    /// (`aero.wing_body.lift.coefficients[0]`); [`AeroError::InvalidRange`] for bad
    /// plausibility ranges.
    pub fn from_toml_str_with(
        text: &str,
        plausibility: &Plausibility,
    ) -> Result<(Self, Vec<Implausible>), AeroError> {
        plausibility.validate()?;
        VehicleFile::parse(text)?.build(text, plausibility)
    }

    /// Saves the vehicle as TOML text; [`Vehicle::from_toml_str`] reads it back identically.
    ///
    /// # Errors
    /// [`AeroError::Toml`] if serialisation fails (it does not for valid vehicles).
    pub fn to_toml_string(&self) -> Result<String, AeroError> {
        toml::to_string(self).map_err(|e| AeroError::Toml {
            message: e.to_string(),
        })
    }
}
