#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

mod error;
mod euler;
mod frame;
mod math;
mod rot;
#[cfg(feature = "proptest")]
pub mod strategies;
mod surfaces;
mod vec3;

pub use error::FrameError;
pub use euler::{Euler321, GIMBAL_LOCK_EPS};
pub use frame::{Body, Frame, Ned, Stability, Wind};
pub use rot::{DCM_ORTHONORMALITY_TOL, Rot};
pub use surfaces::{Controls, Surfaces};
pub use vec3::Vec3;
