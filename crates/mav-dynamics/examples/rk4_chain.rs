//! Chained RK4 steps of the thesis model in the Fig 4.16 wind, each from the last (the
//! latency a simulation sees, unlike the criterion bench's independent steps), and the time
//! per step. Used for docs/performance.md: the per-step time, and the heap count under
//! valgrind (`valgrind target/release/examples/rk4_chain 10` vs `... 10000`: the same).
//!
//! `cargo run --release -p mav-dynamics --example rk4_chain -- [steps]` (default 1 000 000).

use std::hint::black_box;
use std::time::Instant;

use mav_dynamics::Integrator;
use mav_dynamics::environment::ConstantWind;
use mav_dynamics::frames::Vec3;

#[path = "../tests/common/mod.rs"]
mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 1_000_000,
    };
    let aircraft = common::thesis_aircraft().with_wind(ConstantWind {
        velocity_ned: Vec3::new(2.0, 3.5, 2.75),
    });
    let (state, controls) = common::level_trim_state(100.0);
    let mut x = state.to_vector();
    let start = Instant::now();
    for _ in 0..n {
        x = Integrator::Rk4.step(&aircraft, 0.0, black_box(&x), black_box(&controls), 0.001)?;
    }
    let per_step_ns = start.elapsed().as_secs_f64() * 1e9 / n.max(1) as f64;
    println!(
        "{per_step_ns:.1} ns per step over {n} steps (north {:.3} m)",
        x[0]
    );
    Ok(())
}
