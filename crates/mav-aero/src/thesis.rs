//! The thesis MAV as a preset, and the thesis's CFD data (App. A).
//!
//! The preset is the data file `data/thesis_mav.toml` (every value commented with its
//! provenance) plus [`thesis_mav`]. Nothing here is special to the model: another vehicle is
//! another TOML file.

use crate::AeroError;
use crate::curve::{Curve, OutOfRange, Table1D};
use crate::vehicle::Vehicle;

/// The preset's TOML text (`data/thesis_mav.toml`).
pub const THESIS_MAV_TOML: &str = include_str!("../data/thesis_mav.toml");

/// Which fit of the wing-body yawing moment C_n(beta) to use (thesis eq 3.11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CnBetaFit {
    /// `C_n = 0.0218 beta`.
    Linear,
    /// `C_n = 0.2508 beta^3 + 0.0153 beta` ("the cubic should be used", eq 3.11).
    #[default]
    Cubic,
}

/// Choices for the thesis preset.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThesisMavOptions {
    /// The C_n(beta) fit.
    pub cn_beta: CnBetaFit,
}

/// The thesis MAV with the default options (cubic C_n(beta), `cos(alpha) +` duct law).
pub fn thesis_mav() -> Vehicle {
    thesis_mav_with(ThesisMavOptions::default())
}

/// The thesis MAV with the given options.
pub fn thesis_mav_with(options: ThesisMavOptions) -> Vehicle {
    // The shipped file is checked by this crate's tests (`preset_parses`); failing here would be
    // a packaging bug, not a user error.
    let mut vehicle =
        Vehicle::from_toml_str(THESIS_MAV_TOML).expect("the shipped thesis preset is valid");
    if options.cn_beta == CnBetaFit::Linear {
        let mut spec = vehicle.aero.spec().clone();
        spec.wing_body.yaw = cn_beta_linear();
        vehicle.aero = crate::ComponentBuildUp::new(spec).expect("the linear C_n fit is valid");
    }
    vehicle
}

fn cn_beta_linear() -> Curve {
    // thesis eq 3.11 (linear form): C_n = 0.0218 beta
    Curve::polynomial(
        &[0.0, 0.0218],
        [-0.174533, 0.174533],
        OutOfRange::Extrapolate,
    )
    .expect("constant coefficients are finite")
}

/// The CFD tables of thesis App. A, as shipped data for fits and for table-based models.
#[derive(Debug, Clone, PartialEq)]
pub struct AppendixA {
    /// Table A.1, wing-body C_D(alpha).
    pub wb_drag: Table1D,
    /// Table A.1, wing-body C_L(alpha).
    pub wb_lift: Table1D,
    /// Table A.1, wing-body C_m(alpha) as extracted (inconsistent with eq 3.3; see the README).
    pub wb_pitch_as_extracted: Table1D,
    /// Table A.2, wing-body C_y(beta).
    pub wb_side: Table1D,
    /// Table A.2, wing-body C_l(beta).
    pub wb_roll: Table1D,
    /// Table A.2, wing-body C_n(beta).
    pub wb_yaw: Table1D,
    /// Table A.3, tail C_D(delta).
    pub tail_drag: Table1D,
    /// Table A.3, tail C_L(delta).
    pub tail_lift: Table1D,
    /// Table A.3, tail C_m(delta).
    pub tail_pitch: Table1D,
    /// Table A.4, stator C_D(delta_S).
    pub stator_drag: Table1D,
    /// Table A.4, stator C_l(delta_S) (the 5 deg point is "N.A." in the thesis and omitted).
    pub stator_roll: Table1D,
}

/// The App. A tables (thesis Tables A.1-A.4), with linear interpolation and the given policy.
///
/// # Errors
/// None for the shipped data; the `Result` carries [`Table1D::new`]'s checks.
pub fn appendix_a(out_of_range: OutOfRange) -> Result<AppendixA, AeroError> {
    let t = |x: &[f64], y: &[f64]| Table1D::new(x.to_vec(), y.to_vec(), out_of_range);
    let a1 = [0.0, 0.174533, 0.349066];
    let a2 = [-0.174533, -0.087266, 0.0, 0.087266, 0.174533];
    let a3 = [0.0, 0.174532778, 0.349065556];
    Ok(AppendixA {
        wb_drag: t(&a1, &[0.033998, 0.091604, 0.291904])?,
        wb_lift: t(&a1, &[0.014699, 0.529414, 0.837266])?,
        wb_pitch_as_extracted: t(&a1, &[-0.000033, -0.002386, -0.00245])?,
        wb_side: t(&a2, &[0.264032, 0.137062, 0.0, -0.137296, -0.2636])?,
        wb_roll: t(&a2, &[0.001483, 0.000729, 0.0, -0.000719, -0.001435])?,
        wb_yaw: t(&a2, &[-0.0040, -0.0015, 0.0, 0.0015, 0.0040])?,
        tail_drag: t(&a3, &[0.009116813, 0.013425287, 0.028643809])?,
        tail_lift: t(&a3, &[0.000004369, 0.044569239, 0.08740477])?,
        tail_pitch: t(&a3, &[0.000005405, -0.026782949, -0.057762215])?,
        stator_drag: t(&[0.0, 0.087266389, 0.174532778], &[0.03711, 0.039, 0.04487])?,
        stator_roll: t(&[0.0, 0.174532778], &[0.000026, -0.007423834])?,
    })
}
