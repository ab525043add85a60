//! Physical plausibility: limits, as data, on the finite values a user gives (mass, inertia,
//! tail arms; airspeed, body rates and surface deflections for `mav-dynamics`), so that an
//! absurd value is named where it enters, not found later as a NaN.
//!
//! ```text
//! value in [lo, hi]            accepted
//! value outside, policy Error  refused: AeroError::Implausible (DynamicsError::Implausible)
//! value outside, policy Warn   accepted; the finding (Implausible) is returned to the caller
//! mass, moments of inertia     always within REPRESENTABLE_RANGE = [1e-150, 1e150], whatever
//!                              the policy: outside it the model's products and reciprocals
//!                              (1/m, Ixx Izz - Ixz^2) overflow or underflow
//! ```
//! The defaults ([`Plausibility::MICRO_AIR_VEHICLE`]) suit a micro air vehicle with a wide
//! margin; they are our choice, not the thesis's (it gives none).

use crate::AeroError;

/// The range every mass and moment of inertia must lie in whatever the
/// [`PlausibilityPolicy`]: within it, a product of two such values and their reciprocals stay
/// finite and normal (`1e-300 > f64::MIN_POSITIVE`, `1e300 < f64::MAX`), so `1 / m` and the
/// rate equations' `1 / (Ixx Izz - Ixz^2)` are numbers.
pub const REPRESENTABLE_RANGE: [f64; 2] = [1e-150, 1e150];

/// What a constructor does with a finite value outside its plausible range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlausibilityPolicy {
    /// Refuse it with an error naming the value and the range (the default).
    #[default]
    Error,
    /// Accept it and return the finding ([`Implausible`]) to the caller, who decides.
    Warn,
}

/// A finite value outside its plausible range: the error under [`PlausibilityPolicy::Error`],
/// the warning under [`PlausibilityPolicy::Warn`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Implausible {
    /// What the value is (`mass.mass_kg`, `aero.horizontal_tail.arm_m`, `airspeed_mps`, ...).
    pub field: &'static str,
    /// The value.
    pub value: f64,
    /// Lower end of the plausible range.
    pub lo: f64,
    /// Upper end of the plausible range.
    pub hi: f64,
}

impl core::fmt::Display for Implausible {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} = {:?} is outside the plausible range [{:?}, {:?}]",
            self.field, self.value, self.lo, self.hi
        )
    }
}

/// Plausible ranges, `[lo, hi]` (inclusive), and what to do outside them. An infinite bound
/// switches that side off.
///
/// | field | default | why |
/// |---|---|---|
/// | `mass_kg` | [1e-4, 25] kg | from insect-scale flapping robots (0.1 g) to the small-UAS class (25 kg) |
/// | `inertia_kgm2` | [1e-10, 10] kg m^2 | each of Ixx, Iyy, Izz: a 0.1 g, 1 cm body to 25 kg over 2 m |
/// | `arm_m` | [-2, 2] m | a tail surface within 2 m of the c.g. (negative: ahead of it) |
/// | `airspeed_mps` | [0, 100] m/s | no micro air vehicle flies at 360 km/h |
/// | `rate_radps` | [-100, 100] rad/s | each of p, q, r: 16 revolutions per second, beyond any MEMS gyro's full scale (2000 deg/s = 35 rad/s) |
/// | `surface_rad` | [-pi/2, pi/2] rad | each deflection: beyond 90 deg a surface is not deflected but turned round |
///
/// Where each is checked: `mass_kg` by [`MassProperties::new_with`](crate::MassProperties::new_with),
/// `inertia_kgm2` by [`Inertia::new_with`](crate::Inertia::new_with), `arm_m` by
/// [`ComponentBuildUp::new_with`](crate::ComponentBuildUp::new_with), all three by
/// [`Vehicle::from_toml_str_with`](crate::Vehicle::from_toml_str_with) (the `new` and
/// `from_toml_str` forms use the defaults); airspeed, rates and surfaces by `mav-dynamics`'s
/// simulation driver at every control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plausibility {
    /// Refuse or report a value outside its range.
    pub policy: PlausibilityPolicy,
    /// Mass, kg.
    pub mass_kg: [f64; 2],
    /// Each of the moments of inertia Ixx, Iyy, Izz, kg m^2.
    pub inertia_kgm2: [f64; 2],
    /// Each tail arm (c.g. to the surface's aerodynamic centre, positive aft), m.
    pub arm_m: [f64; 2],
    /// Airspeed, m/s.
    pub airspeed_mps: [f64; 2],
    /// Each body rate p, q, r, rad/s.
    pub rate_radps: [f64; 2],
    /// Each surface deflection (horizontal tail, vertical tail, stators), rad.
    pub surface_rad: [f64; 2],
}

impl Plausibility {
    /// The defaults for a micro air vehicle (see the type's table), policy
    /// [`PlausibilityPolicy::Error`].
    pub const MICRO_AIR_VEHICLE: Plausibility = Plausibility {
        policy: PlausibilityPolicy::Error,
        mass_kg: [1e-4, 25.0],
        inertia_kgm2: [1e-10, 10.0],
        arm_m: [-2.0, 2.0],
        airspeed_mps: [0.0, 100.0],
        rate_radps: [-100.0, 100.0],
        surface_rad: [-core::f64::consts::FRAC_PI_2, core::f64::consts::FRAC_PI_2],
    };

    /// The same limits with another policy.
    #[must_use]
    pub fn with_policy(self, policy: PlausibilityPolicy) -> Self {
        Plausibility { policy, ..self }
    }

    /// The ranges with their names (`plausibility.mass_kg`, ...), in the order of the fields.
    pub fn ranges(&self) -> [(&'static str, [f64; 2]); 6] {
        [
            ("plausibility.mass_kg", self.mass_kg),
            ("plausibility.inertia_kgm2", self.inertia_kgm2),
            ("plausibility.arm_m", self.arm_m),
            ("plausibility.airspeed_mps", self.airspeed_mps),
            ("plausibility.rate_radps", self.rate_radps),
            ("plausibility.surface_rad", self.surface_rad),
        ]
    }

    /// Checks the limits themselves: no NaN bound, `lo <= hi`.
    ///
    /// # Errors
    /// [`AeroError::InvalidRange`] naming the first bad range.
    pub fn validate(&self) -> Result<(), AeroError> {
        for (name, [lo, hi]) in self.ranges() {
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(AeroError::InvalidRange {
                    field: name.to_owned(),
                    lo,
                    hi,
                });
            }
        }
        Ok(())
    }

    /// Checks `value` against `range` (one of this struct's fields): `Ok(None)` inside,
    /// `Ok(Some(finding))` outside under [`PlausibilityPolicy::Warn`], `Err(finding)` outside
    /// under [`PlausibilityPolicy::Error`]. NaN is outside every range.
    ///
    /// # Errors
    /// The finding, under [`PlausibilityPolicy::Error`].
    #[inline]
    pub fn check(
        &self,
        field: &'static str,
        value: f64,
        [lo, hi]: [f64; 2],
    ) -> Result<Option<Implausible>, Implausible> {
        if lo <= value && value <= hi {
            return Ok(None);
        }
        let finding = Implausible {
            field,
            value,
            lo,
            hi,
        };
        match self.policy {
            PlausibilityPolicy::Error => Err(finding),
            PlausibilityPolicy::Warn => Ok(Some(finding)),
        }
    }

    /// [`Plausibility::check`] for the constructors of this crate: the finding goes to
    /// `warnings` under `Warn`, into the error under `Error`.
    pub(crate) fn note(
        &self,
        field: &'static str,
        value: f64,
        range: [f64; 2],
        warnings: &mut Vec<Implausible>,
    ) -> Result<(), AeroError> {
        match self.check(field, value, range) {
            Ok(None) => Ok(()),
            Ok(Some(finding)) => {
                warnings.push(finding);
                Ok(())
            }
            Err(finding) => Err(AeroError::Implausible(finding)),
        }
    }
}

impl Default for Plausibility {
    /// [`Plausibility::MICRO_AIR_VEHICLE`].
    fn default() -> Self {
        Plausibility::MICRO_AIR_VEHICLE
    }
}

/// A mass or moment of inertia outside [`REPRESENTABLE_RANGE`], whatever the policy.
pub(crate) fn representable(field: &str, value: f64) -> Result<(), AeroError> {
    let [lo, hi] = REPRESENTABLE_RANGE;
    if lo <= value && value <= hi {
        Ok(())
    } else {
        Err(AeroError::Unrepresentable {
            field: field.to_owned(),
            value,
            lo,
            hi,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_check_is_inclusive_and_follows_the_policy() {
        let p = Plausibility::MICRO_AIR_VEHICLE;
        assert_eq!(p.check("x", 2.0, [-2.0, 2.0]), Ok(None));
        assert_eq!(p.check("x", -2.0, [-2.0, 2.0]), Ok(None));
        let finding = Implausible {
            field: "x",
            value: 2.5,
            lo: -2.0,
            hi: 2.0,
        };
        assert_eq!(p.check("x", 2.5, [-2.0, 2.0]), Err(finding));
        let warn = p.with_policy(PlausibilityPolicy::Warn);
        assert_eq!(warn.check("x", 2.5, [-2.0, 2.0]), Ok(Some(finding)));
        assert!(matches!(warn.check("x", f64::NAN, [-2.0, 2.0]), Ok(Some(f)) if f.value.is_nan()));
        assert_eq!(
            finding.to_string(),
            "x = 2.5 is outside the plausible range [-2.0, 2.0]"
        );
    }

    #[test]
    fn bad_input_plausibility_ranges_are_validated() {
        assert_eq!(Plausibility::default().validate(), Ok(()));
        let inverted = Plausibility {
            arm_m: [2.0, -2.0],
            ..Plausibility::default()
        };
        assert_eq!(
            inverted.validate(),
            Err(AeroError::InvalidRange {
                field: "plausibility.arm_m".into(),
                lo: 2.0,
                hi: -2.0
            })
        );
        let nan = Plausibility {
            rate_radps: [f64::NAN, 1.0],
            ..Plausibility::default()
        };
        assert!(matches!(
            nan.validate(),
            Err(AeroError::InvalidRange { ref field, lo, hi: 1.0 })
                if field == "plausibility.rate_radps" && lo.is_nan()
        ));
        // An infinite bound switches that side off.
        let open = Plausibility {
            airspeed_mps: [0.0, f64::INFINITY],
            ..Plausibility::default()
        };
        assert_eq!(open.validate(), Ok(()));
        assert_eq!(open.check("v", 1e300, open.airspeed_mps), Ok(None));
    }
}
