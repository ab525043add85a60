//! Control-surface deflections and the vehicle's control inputs.

/// Control-surface deflections, rad: what the aerodynamics take, the 6-DOF model holds over a
/// step and the autopilot commands.
///
/// Sign conventions (thesis): positive `delta_ht` gives tail lift up and a nose-down pitching
/// moment; positive `delta_vt` gives side force to the right at the tail and a nose-left yaw
/// moment; positive `delta_s` gives a negative (left) rolling moment, the one that balances
/// the motor reaction torque `+k_Q T`.
///
/// With the `serde` feature it serialises as its three fields, by these names (the vehicle
/// and trim files' `delta_ht_rad`, `delta_vt_rad`, `delta_s_rad`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Surfaces {
    /// Horizontal tail, rad.
    pub delta_ht_rad: f64,
    /// Vertical tail, rad.
    pub delta_vt_rad: f64,
    /// Stators (asymmetric deflection), rad.
    pub delta_s_rad: f64,
}

/// The vehicle's control inputs: surface deflections and thrust. What the 6-DOF model holds
/// over a step, what a trim solves for and what the autopilot commands.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Surface deflections.
    pub surfaces: Surfaces,
    /// Thrust along body x, N.
    pub thrust_n: f64,
}
