#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]

// facade-reexports (one line per crate; keep this comment as an anchor)
pub use mav_aero as aero;
pub use mav_control as control;
pub use mav_dynamics as dynamics;
pub use mav_estimation as estimation;
pub use mav_fcs as fcs;
pub use mav_frames as frames;
pub use mav_hal_landmark10 as hal_landmark10;
pub use mav_hal_pololu as hal_pololu;
pub use mav_hil as hil;
pub use mav_linear as linear;
pub use mav_sim as sim;
pub use mav_trim as trim;
