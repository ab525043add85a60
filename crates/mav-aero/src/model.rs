//! The aerodynamic model trait and its result.
//!
//! ```text
//! evaluate(AeroInput) -> AeroOutput { wrench: body-axis force and moment about the c.g.
//!                                     (aerodynamic + motor torque, no thrust), envelope }
//! ```

use crate::AeroError;
use crate::axes::Wrench;
use crate::build_up::DuctFlow;
use crate::input::{AeroInput, EnvelopeFlags, FlowAngles};

/// Result of [`AeroModel::evaluate`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroOutput {
    /// Aerodynamic force and moment (with the motor reaction torque), body axes about the c.g.
    /// Thrust itself is not included: it is the propulsion model's.
    pub wrench: Wrench,
    /// Inputs that were outside the validity envelope.
    pub envelope: EnvelopeFlags,
}

/// An aerodynamic model: body-axis force and moment from air data, surfaces and thrust.
pub trait AeroModel {
    /// Evaluates the model. Allocation-free for the models of this crate.
    ///
    /// # Errors
    /// Non-finite inputs, or a curve with the `Error` policy evaluated outside its range.
    fn evaluate(&self, input: &AeroInput) -> Result<AeroOutput, AeroError>;

    /// [`AeroModel::evaluate`] with the sines and cosines of `input.air.alpha_rad` and
    /// `beta_rad` supplied by the caller (they must be those of the same angles, e.g.
    /// [`AirAngles::from_body_velocity`](crate::AirAngles::from_body_velocity)). Models that use them skip their trigonometric
    /// calls; the default ignores them.
    ///
    /// # Errors
    /// As [`AeroModel::evaluate`].
    #[inline]
    fn evaluate_with_angles(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<AeroOutput, AeroError> {
        let _ = angles;
        self.evaluate(input)
    }

    /// The duct-exit flow at an input (thesis eqs 3.14-3.16: exit velocity, the factor
    /// `n = V_exit / V`), for a model with a duct; `None`, the default, for a model without
    /// one. [`ComponentBuildUp`](crate::ComponentBuildUp) gives its
    /// [`duct_flow`](crate::ComponentBuildUp::duct_flow).
    #[inline]
    fn duct_flow_at(&self, input: &AeroInput) -> Option<DuctFlow> {
        let _ = input;
        None
    }
}

impl<M: AeroModel + ?Sized> AeroModel for &M {
    #[inline]
    fn evaluate(&self, input: &AeroInput) -> Result<AeroOutput, AeroError> {
        (**self).evaluate(input)
    }
    #[inline]
    fn evaluate_with_angles(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<AeroOutput, AeroError> {
        (**self).evaluate_with_angles(input, angles)
    }
    #[inline]
    fn duct_flow_at(&self, input: &AeroInput) -> Option<DuctFlow> {
        (**self).duct_flow_at(input)
    }
}
