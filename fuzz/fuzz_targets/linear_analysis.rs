//! Fuzz target (structured, `arbitrary`): every analysis of `mav-linear` on a small random
//! state-space model and a random transfer function.
//!
//! The model has n <= 6 states, 1-2 inputs and 1-2 outputs; every matrix entry, polynomial
//! coefficient and gain comes from a bounded set that includes 0, +-1, huge (1e300, f64::MAX),
//! tiny (1e-300, the smallest normal and subnormal) and non-finite values. Every analysis is
//! called: poles, eigen, zeros, transfer functions, the longitudinal and lateral modes and
//! their flying-qualities check, step and impulse responses (at most 64 samples), expm, the
//! zero-order hold, dc gain, Bode points, the realisation, series/negate/cancel, closed-loop
//! poles and the root locus (at most 200 gain samples), its axis crossings and break points.
//! Errors are fine; a panic, or a hang beyond libFuzzer's `-timeout`, is a finding. The value
//! claims checked: `TransferFunction::dc_gain` is never NaN (documented), and poles and
//! eigenvalues that are returned are finite (no silent NaN).
//!
//! Found by this target (fixed): the eigenvalue kernel's balancing
//! (`crates/mav-linear/src/small.rs`, `balance`) looped forever for n >= 3 once an
//! off-diagonal row or column sum of `|A|` was infinite, at once
//! (`[[0, f64::MAX, 0], [1, 0, 1], [0, f64::MAX, 0]]`) or after a scaling factor ran out of
//! the exponent range (a subnormal sum against a huge one).
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use mav_linear::quality::{Category, mil_f_8785c_class_i};
use mav_linear::root_locus::{
    RootLocusOptions, closed_loop, closed_loop_poles, imaginary_axis_crossings,
    real_axis_break_points, root_locus, thesis_loop,
};
use mav_linear::time::{Discrete, expm};
use mav_linear::{C64, StateSpace, TransferFunction, lateral_modes, longitudinal_modes};
use nalgebra::DMatrix;

/// The entries: ordinary values, zeros, huge, tiny and non-finite ones.
const VALUES: [f64; 24] = [
    0.0,
    1.0,
    -1.0,
    0.5,
    -2.0,
    3.7,
    -9.81,
    10.0,
    -0.013,
    100.0,
    -1e3,
    1e6,
    1e-12,
    -1e-300,
    1e300,
    -1e300,
    1e154,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    -0.0,
    f64::INFINITY,
    f64::NAN,
    0.25,
];

#[derive(Debug, Arbitrary)]
struct Input {
    n: u8,
    m: u8,
    p: u8,
    entries: Vec<u8>,
    num: Vec<u8>,
    den: Vec<u8>,
    zeros: Vec<(u8, u8)>,
    poles: Vec<(u8, u8)>,
    gain: u8,
    t_final: u8,
    samples: u8,
    k_max: Option<u8>,
    max_move: u8,
    max_points: u8,
}

fn v(i: u8) -> f64 {
    VALUES[usize::from(i) % VALUES.len()]
}

fn matrix(rows: usize, cols: usize, src: &mut impl Iterator<Item = f64>) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |_, _| src.next().unwrap_or(0.0))
}

fn transfer_function(tf: &TransferFunction, opts: &RootLocusOptions, k: f64) {
    let dc = tf.dc_gain();
    assert!(!dc.is_nan(), "dc gain NaN for {tf:?}");
    let _ = tf.eval(C64::new(0.0, 1.0));
    let _ = tf.numerator();
    let _ = tf.denominator();
    let _ = tf.bode(&[1e-3, 0.1, 1.0, 10.0, 1e4]);
    let _ = tf.to_string();
    let _ = tf.negate();
    let _ = tf.cancel(1e-6);
    let _ = tf.series(tf);
    let _ = thesis_loop(tf);
    if let Ok(ss) = tf.to_state_space() {
        let _ = ss.poles();
        let _ = ss.step(0, 1.0, 16);
    }
    let _ = closed_loop_poles(tf, k);
    let _ = closed_loop(tf, k);
    let _ = imaginary_axis_crossings(tf);
    let _ = real_axis_break_points(tf);
    if let Ok(locus) = root_locus(tf, opts) {
        let _ = locus.first_unstable_gain(tf);
    }
}

fn state_space(sys: &StateSpace, t_final: f64, samples: usize) {
    if let Ok(p) = sys.poles() {
        assert!(
            p.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
            "poles {p:?} of {:?}",
            sys.a()
        );
    }
    if let Ok(e) = sys.eigen() {
        assert!(
            e.values
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite()),
            "eigenvalues {:?} of {:?}",
            e.values,
            sys.a()
        );
    }
    let _ = sys.zeros();
    let _ = sys.transfer_functions();
    let _ = sys.siso(0, 0);
    let _ = sys.step(0, t_final, samples);
    let _ = sys.impulse(0, t_final, samples);
    let _ = sys.step(sys.n_inputs(), t_final, samples);
    let _ = expm(sys.a());
    let _ = expm(&(sys.a() * t_final));
    if let Ok(d) = Discrete::zoh(sys, t_final / 10.0) {
        let mut x = vec![0.0; 2 * sys.n_states()];
        let mut out = vec![vec![0.0; 8]; sys.n_outputs()];
        let _ = d.step_into(0, &mut x, &mut out);
    }
    let lon = longitudinal_modes(sys).ok();
    let lat = lateral_modes(sys).ok();
    for m in lon.iter().chain(&lat).flat_map(|m| &m.modes) {
        let _ = (m.natural_frequency(), m.damping_ratio(), m.period());
        let _ = (m.time_constant(), m.time_to_half(), m.time_to_double());
    }
    for cat in [Category::A, Category::B, Category::C] {
        let q = mil_f_8785c_class_i(lon.as_ref(), lat.as_ref(), cat);
        let _ = q.overall();
    }
}

fuzz_target!(|input: Input| {
    let n = usize::from(input.n % 7);
    let m = 1 + usize::from(input.m % 2);
    let p = 1 + usize::from(input.p % 2);
    let mut src = input.entries.iter().map(|&i| v(i));
    let a = matrix(n, n, &mut src);
    let b = matrix(n, m, &mut src);
    let c = matrix(p, n, &mut src);
    let d = matrix(p, m, &mut src);
    let t_final =
        [1.0, 0.01, 10.0, 1e-300, 1e300, 0.0, -1.0, f64::NAN][usize::from(input.t_final % 8)];
    let samples = usize::from(input.samples % 64);
    let k = v(input.gain);
    let opts = RootLocusOptions {
        k_max: input.k_max.map(v),
        max_move: [0.05, 0.5, 1e-3, 0.0, -1.0, 1e300][usize::from(input.max_move % 6)],
        max_points: usize::from(input.max_points % 200),
    };

    if let Ok(sys) = StateSpace::new(a, b, c, d) {
        state_space(&sys, t_final, samples);
        if let Ok(tf) = sys.transfer_function(0, 0) {
            transfer_function(&tf, &opts, k);
        }
    }

    let num: Vec<f64> = input.num.iter().take(5).map(|&i| v(i)).collect();
    let den: Vec<f64> = input.den.iter().take(7).map(|&i| v(i)).collect();
    if let Ok(tf) = TransferFunction::from_coefficients(&num, &den) {
        transfer_function(&tf, &opts, k);
    }
    let root = |&(re, im): &(u8, u8)| C64::new(v(re), v(im));
    let zeros: Vec<C64> = input.zeros.iter().take(4).map(root).collect();
    let poles: Vec<C64> = input.poles.iter().take(6).map(root).collect();
    if let Ok(tf) = TransferFunction::new(k, zeros, poles) {
        transfer_function(&tf, &opts, k);
    }
});
