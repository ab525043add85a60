//! The thesis's own trim: a fixed-point iteration on thrust over the printed small-angle
//! equations 3.35-3.37 (thesis Figure 3.5, Maple App. D1), for straight and level flight.
//!
//! ```text
//! given T_k:  n^2 = (cos a + sqrt(T_k/(rho A))/V)^2
//!             d_HT = (-0.1009 a - 0.0019) / (0.1631 n^2)                       (3.37)
//!             solve (3.36) for alpha:
//!               0.4296 - T a/10.4738 - (2.3565 a + 0.0492) - 0.2514 d_HT n^2 (1 - a^2/2) + n^2 D a = 0
//!             D = (0.2557 d_S^2 + 0.0371) + 0.0087 + (0.1629 d_HT^2 + 0.0087)
//! T_{k+1} = 10.4738 [n^2 D (1 - a^2/2) + (2.3422 a^2 - 0.0787 a + 0.034) + 0.2514 d_HT n^2 a] / (1 - a^2/2)  (3.35)
//! ```
//! The constants are the thesis's printed ones (qbar S = 10.4738, mg/qbar S = 0.4296,
//! d_S = 0.0888 inside the drag; docs/model.md#i4).

use crate::TrimError;

/// Options of the fixed-point iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedPointOptions {
    /// Starting thrust, N (the thesis tried 5 N and 1 N).
    pub initial_thrust_n: f64,
    /// Stop when successive thrusts differ by less than this, N.
    pub tolerance_n: f64,
    /// Most iterations (1 to [`MAX_ITERATIONS`](crate::MAX_ITERATIONS)).
    pub max_iterations: usize,
    /// Stator deflection inside the drag term, rad (printed 0.0888; Table 3.1 has 0.0904).
    pub delta_s_rad: f64,
    /// Duct exit area, m^2 (inferred pi 0.1^2).
    pub duct_exit_area_m2: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Density, kg/m^3.
    pub density_kgpm3: f64,
}

impl Default for FixedPointOptions {
    fn default() -> Self {
        FixedPointOptions {
            initial_thrust_n: 5.0,
            tolerance_n: 1e-8,
            max_iterations: 200,
            delta_s_rad: 0.0888,
            duct_exit_area_m2: core::f64::consts::PI * 0.01,
            airspeed_mps: 15.0,
            density_kgpm3: 1.225,
        }
    }
}

/// Result of the fixed-point iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedPointReport {
    /// Thrust, N.
    pub thrust_n: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Horizontal-tail deflection, rad.
    pub delta_ht_rad: f64,
    /// Duct factor n^2 at the result (the thesis's printed law of this module's equations,
    /// `n = cos a + sqrt(T/(rho A))/V`; [`FixedPointReport::duct_factor_n`] is n).
    pub n_squared: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// The thrust of every iteration, N.
    pub history_n: Vec<f64>,
}

impl FixedPointReport {
    /// The duct-exit flow factor `n = V_exit / V` at the result (the root of
    /// [`n_squared`](FixedPointReport::n_squared)).
    pub fn duct_factor_n(&self) -> f64 {
        self.n_squared.sqrt()
    }
}

/// Runs the thesis's fixed-point thrust iteration.
///
/// # Errors
/// [`TrimError::NotConverged`] when the thrust does not settle within the iterations,
/// [`TrimError::InvalidCondition`] for non-positive inputs or a non-finite stator
/// deflection, [`TrimError::InvalidOption`] for an iteration bound outside
/// `1..=MAX_ITERATIONS`.
pub fn thesis_fixed_point(options: &FixedPointOptions) -> Result<FixedPointReport, TrimError> {
    let o = options;
    crate::solver::check_iterations(o.max_iterations)?;
    if !o.delta_s_rad.is_finite() {
        return Err(TrimError::InvalidCondition {
            name: "delta_s_rad",
            value: o.delta_s_rad,
        });
    }
    for (name, value) in [
        ("initial_thrust_n", o.initial_thrust_n),
        ("tolerance_n", o.tolerance_n),
        ("duct_exit_area_m2", o.duct_exit_area_m2),
        ("airspeed_mps", o.airspeed_mps),
        ("density_kgpm3", o.density_kgpm3),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(TrimError::InvalidCondition { name, value });
        }
    }
    const QS: f64 = 10.4738; // thesis eq 3.35 (qbar S, printed)
    const WEIGHT: f64 = 0.4296; // thesis eq 3.36 (m g / qbar S)
    let n2 = |t: f64, a: f64| {
        let n = a.cos() + (t / (o.density_kgpm3 * o.duct_exit_area_m2)).sqrt() / o.airspeed_mps;
        n * n
    };
    let dht = |t: f64, a: f64| (-0.1009 * a - 0.0019) / (0.1631 * n2(t, a));
    let drag = |d: f64| {
        (0.2557 * o.delta_s_rad * o.delta_s_rad + 0.0371) + 0.0087 + (0.1629 * d * d + 0.0087)
    };
    let z_eq = |t: f64, a: f64| {
        let (k, d) = (n2(t, a), dht(t, a));
        WEIGHT - t / QS * a - (2.3565 * a + 0.0492) - 0.2514 * d * k * (1.0 - a * a / 2.0)
            + k * drag(d) * a
    };
    let mut t = o.initial_thrust_n;
    let mut a = 0.15;
    let mut history = vec![t];
    for iteration in 1..=o.max_iterations {
        // Solve (3.36) with (3.37) for alpha by the secant method.
        let (mut a0, mut a1) = (a, a + 1e-3);
        let (mut f0, mut f1) = (z_eq(t, a0), z_eq(t, a1));
        for _ in 0..50 {
            if (f1 - f0).abs() < 1e-300 {
                break;
            }
            let a2 = a1 - f1 * (a1 - a0) / (f1 - f0);
            (a0, f0) = (a1, f1);
            a1 = a2;
            f1 = z_eq(t, a1);
            if f1.abs() < 1e-14 {
                break;
            }
        }
        a = a1;
        let (k, d) = (n2(t, a), dht(t, a));
        let c = 1.0 - a * a / 2.0;
        let t_new =
            QS * (k * drag(d) * c + (2.3422 * a * a - 0.0787 * a + 0.034) + 0.2514 * d * k * a) / c;
        history.push(t_new);
        let change = (t_new - t).abs();
        t = t_new;
        if !t.is_finite() {
            break;
        }
        if change < o.tolerance_n {
            return Ok(FixedPointReport {
                thrust_n: t,
                alpha_rad: a,
                delta_ht_rad: dht(t, a),
                n_squared: n2(t, a),
                iterations: iteration,
                history_n: history,
            });
        }
    }
    // At least one iteration ran (max_iterations >= 1), so the history holds two thrusts.
    let residual = match history.as_slice() {
        [.., previous, last] => (last - previous).abs(),
        _ => f64::NAN,
    };
    Err(TrimError::NotConverged {
        iterations: o.max_iterations,
        residual,
        tolerance: o.tolerance_n,
        worst: "thrust_n",
        worst_value: t,
    })
}
