//! Per-component forces and moments of the thesis MAV at its level trim (thesis Table 3.1).
//!
//! `cargo run --release --example aero_breakdown`

mod common;

use common::outln;
use mav::aero::thesis::thesis_mav;
use mav::aero::{AeroInput, AirData, Surfaces, Wrench};
use std::process::ExitCode;

fn row(name: &str, w: &Wrench) {
    let (f, m) = (w.force_n, w.moment_nm);
    outln!(
        "{name:<16} {:>9.5} {:>9.5} {:>9.5}   {:>9.5} {:>9.5} {:>9.5}",
        f.x(),
        f.y(),
        f.z(),
        m.x(),
        m.y(),
        m.z()
    );
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), mav::aero::AeroError> {
    common::no_options(
        "aero_breakdown",
        "Per-component forces and moments of the thesis MAV at its level trim (thesis Table 3.1, eqs 3.1-3.16).",
    );
    let mav = thesis_mav();
    // Reconstructed level trim (thesis Table 3.1: T 2.1941 N, alpha 0.1677, dHT -0.052, dS 0.0904).
    let (thrust, alpha) = (2.19422, 0.167697);
    let input = AeroInput {
        air: AirData {
            airspeed_mps: 15.0,
            alpha_rad: alpha,
            density_kgpm3: 1.225,
            ..Default::default()
        },
        surfaces: Surfaces {
            delta_ht_rad: -0.052021,
            delta_vt_rad: 0.0,
            delta_s_rad: 0.090391,
        },
        thrust_n: thrust,
    };
    let b = mav.aero.breakdown(&input)?;
    outln!(
        "{} at the level trim: V = 15 m/s, alpha = theta = {alpha} rad, T = {thrust} N",
        mav.name
    );
    outln!(
        "duct: induced {:.4} m/s, exit {:.4} m/s, n = {:.5} (reference 1.48936)",
        b.duct.induced_mps,
        b.duct.exit_mps,
        b.duct.n().unwrap_or(f64::NAN)
    );
    outln!("\nbody axes          Fx [N]    Fy [N]    Fz [N]      L [Nm]    M [Nm]    N [Nm]");
    row("wing-body", &b.wing_body);
    row("horizontal tail", &b.horizontal_tail);
    row("vertical tail", &b.vertical_tail);
    row("stators", &b.stators);
    row("motor torque", &b.motor);
    let total = b.total();
    row("aero total", &total);
    let m = mav.mass.mass_kg();
    let g = 9.81;
    let thrust_and_gravity = Wrench {
        force_n: mav::frames::Vec3::new(thrust - m * g * alpha.sin(), 0.0, m * g * alpha.cos()),
        moment_nm: mav::frames::Vec3::ZERO,
    };
    row("thrust+gravity", &thrust_and_gravity);
    row("sum (residual)", &(total + thrust_and_gravity));
    outln!(
        "\nenvelope: {}",
        if b.envelope.is_inside() {
            "inside the fits"
        } else {
            "OUTSIDE"
        }
    );
    Ok(())
}
