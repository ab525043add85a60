//! The thesis's printed numbers, each with its citation, for validation and for users.
//!
//! Source: Nguyen H. Q., *Dynamic analysis, modeling and control of a versatile micro air
//! vehicle*, M.Eng. thesis, NTU 2010, doi:10.32657/10356/35485. Equation and table numbers
//! are the thesis's own. Values marked *inferred* were fitted to the thesis's numbers by the
//! project's reconstruction (`docs/model.md`, "Reconstructed parameters"); the thesis does
//! not state them.

use crate::derivatives::{
    Axes, Body, LateralDerivatives, LongitudinalDerivatives, MuConvention, ReferenceCondition,
    Stability,
};
use crate::formulas::DerivativeInputs;

/// Cruise airspeed V (m/s) (thesis ch.3 sec.2.1).
pub const AIRSPEED_MPS: f64 = 15.0;
/// Trim angle of attack alpha_e (rad) (thesis eq 3.39).
pub const ALPHA_E_RAD: f64 = 0.1677;
/// Gravity (m/s^2) (thesis ch.3 sec.2.1).
pub const G_MPS2: f64 = 9.81;
/// Corrected body-axis `M_u` (rad/(s m)): `-M_w,s sin(alpha_e)` from the printed App. C1.1
/// values (docs/model.md#i1; the thesis prints -0.0758).
pub const M_U_CORRECTED: f64 = 1.14924;

/// App. C1.1: longitudinal derivatives in stability axes as printed (`M_u = 0`).
pub fn c1_1() -> Axes<Stability, LongitudinalDerivatives> {
    Axes::new(LongitudinalDerivatives {
        x_u: -0.5638,
        x_w: -0.4543,
        x_q: -0.0156,
        x_delta_ht: -0.9056,
        z_u: -1.2435,
        z_w: -3.8691,
        z_q: -0.1499,
        z_delta_ht: -8.7172,
        m_u: 0.0,
        m_w: -6.8852,
        m_q: -4.043,
        m_delta_ht: -254.3564,
    })
}

/// Table 4.2: body-axis longitudinal derivatives, the values of the thesis's linear model.
/// `MuConvention::AsPrinted` gives the printed `M_u = -0.0758`, `Corrected` gives
/// [`M_U_CORRECTED`] (docs/model.md#i1).
pub fn table_4_2(mu: MuConvention) -> Axes<Body, LongitudinalDerivatives> {
    Axes::new(LongitudinalDerivatives {
        x_u: -0.3765,
        x_w: 0.137,
        x_q: 0.0097,
        x_delta_ht: 0.5622,
        z_u: -0.6522,
        z_w: -4.0564,
        z_q: -0.1504,
        z_delta_ht: -8.7461,
        m_u: match mu {
            MuConvention::AsPrinted => -0.0758,
            MuConvention::Corrected => M_U_CORRECTED,
        },
        m_w: -6.7886,
        m_q: -4.043,
        m_delta_ht: -254.3564,
    })
}

/// Table 4.3: body-axis lateral-directional derivatives (the thesis neglects the cross
/// control terms, which are zero here).
pub fn table_4_3() -> Axes<Body, LateralDerivatives> {
    Axes::new(LateralDerivatives {
        y_beta: -34.7894,
        y_p: 0.0,
        y_r: 0.1465,
        y_delta_vt: 8.7461,
        y_delta_s: 0.0,
        l_beta: -28.0786,
        l_p: -15.2959,
        l_r: 2.8508,
        l_delta_vt: 0.0,
        l_delta_s: -189.3693,
        n_beta: 5.1798,
        n_p: -0.2313,
        n_r: -3.0209,
        n_delta_vt: -175.7121,
        n_delta_s: 0.0,
    })
}

/// The reference condition of eqs 4.37/4.38: level flight at V = 15 m/s, alpha_e = 0.1677,
/// `U_e = V cos alpha_e`, `W_e = V sin alpha_e`, `Theta_e = alpha_e`, `I_xz = 0`
/// (inferred: reproduces eq 4.42 to 4 digits).
pub fn reference_condition() -> ReferenceCondition {
    let (s, c) = ALPHA_E_RAD.sin_cos();
    ReferenceCondition {
        airspeed_mps: AIRSPEED_MPS,
        u_e_mps: AIRSPEED_MPS * c,
        w_e_mps: AIRSPEED_MPS * s,
        theta_e_rad: ALPHA_E_RAD,
        g_mps2: G_MPS2,
        ixz_over_ixx: 0.0,
        ixz_over_izz: 0.0,
    }
}

/// The inputs that reproduce App. C1.1 and Tables 4.2/4.3 "as printed" (all inferred;
/// docs/model.md, "Reconstructed parameters"): `N_d = 1.52361`, `delta_HT = -0.0496`,
/// `D_t = 0.067693`, `U_e = 15`, `C_n,beta = 0.00805`, m = 0.4587 kg,
/// `I = (0.00154, 0.0044, 0.00569)` kg m^2, `l_HT = 0.2579` m, `l_VT = 0.2503` m,
/// `J = 4.98e-4` m^4, `C_y,beta = -1.52361`; wing-body coefficients from eqs 3.1-3.3 at alpha_e = 0.1677.
pub fn derivative_inputs_printed() -> DerivativeInputs {
    let a = ALPHA_E_RAD;
    let delta_ht = -0.0496;
    DerivativeInputs {
        qbar_pa: 137.8125,
        wing_area_m2: 0.076,
        span_m: 0.43,
        u_e_mps: 15.0,
        alpha_e_rad: a,
        mass_kg: 0.4587,
        ixx_kgm2: 0.00154,
        iyy_kgm2: 0.0044,
        izz_kgm2: 0.00569,
        l_ht_m: 0.2579,
        l_vt_m: 0.2503,
        wing_c_y2_integral_m4: 4.98e-4,
        cl_wb: 2.3565 * a + 0.0492,                 // eq 3.1
        cd_wb: 2.3422 * a * a - 0.0787 * a + 0.034, // eq 3.2
        cl_alpha_wb: 2.3565,
        cd_alpha_wb: 2.0 * 2.3422 * a - 0.0787,
        cm_alpha_wb: -0.1009, // eq 3.3
        tail_factor: 1.52361,
        cl_ht: 0.2514 * delta_ht,             // eq 3.4
        cl_delta_tail: 0.2514,                // eqs 3.4, 3.7
        cd_delta_ht: 2.0 * 0.1629 * delta_ht, // eq 3.5
        cm_delta_ht: -0.1631,                 // eq 3.6
        tail_stator_drag: 0.067693,
        // Table 4.3's Y_beta needs |C_y,beta| = 1.52361 (= N_d to 6 digits; eq 3.9 prints
        // -1.5236, which gives -34.7892, 2 units off in the last printed digit)
        cy_beta: -1.52361,
        cl_beta: -0.0083,    // eq 3.10
        cn_beta: 0.00805,    // inferred (eq 3.11 gives 0.0218)
        cl_delta_s: -0.0425, // eq 3.12
    }
}

/// One row of the peer-MAV comparison (Tables 4.5 and 4.6). `None` = not given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerMav {
    /// Vehicle name.
    pub name: &'static str,
    /// Short-period natural frequency (rad/s).
    pub omega_sp: f64,
    /// Short-period damping ratio.
    pub zeta_sp: f64,
    /// Phugoid natural frequency (rad/s).
    pub omega_ph: Option<f64>,
    /// Phugoid damping ratio.
    pub zeta_ph: Option<f64>,
    /// Dutch-roll natural frequency (rad/s) (Dragonfly: 121 as printed).
    pub omega_dr: f64,
    /// Dutch-roll damping ratio.
    pub zeta_dr: f64,
    /// Spiral time constant (s) (negative = unstable, as printed).
    pub t_spiral: f64,
    /// Roll time constant (s).
    pub t_roll: f64,
}

/// Tables 4.5 and 4.6: this MAV and four peer MAVs, as printed.
pub fn peer_mavs() -> [PeerMav; 5] {
    let row =
        |name, omega_sp, zeta_sp, omega_ph, zeta_ph, omega_dr, zeta_dr, t_spiral, t_roll| PeerMav {
            name,
            omega_sp,
            zeta_sp,
            omega_ph,
            zeta_ph,
            omega_dr,
            zeta_dr,
            t_spiral,
            t_roll,
        };
    [
        row(
            "this MAV",
            10.75,
            0.38,
            Some(0.56),
            Some(0.31),
            3.66,
            0.74,
            4.44,
            0.07,
        ),
        row(
            "Zagi 400",
            12.4,
            0.68,
            Some(1.10),
            Some(0.05),
            5.7,
            0.15,
            -0.15,
            0.10,
        ),
        row(
            "StablEyes",
            14.9,
            0.99,
            Some(0.94),
            Some(0.16),
            9.0,
            0.16,
            -0.79,
            0.06,
        ),
        row(
            "Procerus",
            16.6,
            0.30,
            Some(0.81),
            Some(0.05),
            10.3,
            0.10,
            -0.11,
            0.09,
        ),
        row("Dragonfly", 17.4, 0.41, None, None, 121.0, 0.02, 0.93, 0.09),
    ]
}

/// Printed results of chapter 4, for side-by-side tables (the tests re-declare their own).
pub mod printed {
    /// Eq 4.42: short-period pole (re, im).
    pub const SHORT_PERIOD: (f64, f64) = (-4.0648, 9.9541);
    /// Eq 4.42: phugoid pole (re, im).
    pub const PHUGOID: (f64, f64) = (-0.1731, 0.5276);
    /// Eq 4.44: short-period damping ratio.
    pub const ZETA_SP: f64 = 0.378;
    /// Eq 4.44: short-period natural frequency (rad/s).
    pub const OMEGA_SP: f64 = 10.7521;
    /// Eq 4.44: phugoid damping ratio.
    pub const ZETA_PH: f64 = 0.3117;
    /// Eq 4.44: phugoid natural frequency (rad/s).
    pub const OMEGA_PH: f64 = 0.5553;
    /// Eq 4.45: u/dHT gain and zeros (real, and complex pair re/im).
    pub const U_DHT: (f64, f64, (f64, f64)) = (0.56, -1131.85, (-3.49, 1.65));
    /// Eq 4.46: w/dHT gain and zeros.
    pub const W_DHT: (f64, f64, (f64, f64)) = (-8.75, -429.64, (-0.19, 0.59));
    /// Eq 4.47: theta/dHT gain and zeros.
    pub const THETA_DHT: (f64, [f64; 2]) = (-254.36, [-3.8, -0.4]);
    /// Eq 4.56 numerator (descending powers).
    pub const EQ_4_56_NUM: [f64; 3] = [-254.3564, -1066.3888, -387.4048];
    /// Eq 4.56 denominator.
    pub const EQ_4_56_DEN: [f64; 5] = [1.0, 8.4689, 118.7992, 42.7402, 36.1987];
    /// Eq 4.62 numerator (h/dHT).
    pub const EQ_4_62_NUM: [f64; 4] = [8.7465, -52.752, -14610.1215, -4355.1375];
    /// Eq 4.62 denominator.
    pub const EQ_4_62_DEN: [f64; 6] = [1.0, 8.4759, 118.7294, 42.5313, 35.6487, 0.0];
    /// Eq 4.48: Dutch-roll pole (re, im).
    pub const DUTCH_ROLL: (f64, f64) = (-2.7156, 2.4513);
    /// Eq 4.48: spiral pole.
    pub const SPIRAL: f64 = -0.225;
    /// Eq 4.48: roll pole.
    pub const ROLL: f64 = -15.0177;
    /// Eq 4.52: Dutch-roll damping ratio.
    pub const ZETA_DR: f64 = 0.7423;
    /// Eq 4.52: Dutch-roll natural frequency (rad/s).
    pub const OMEGA_DR: f64 = 3.6583;
    /// Eq 4.52: spiral time constant (s).
    pub const T_SPIRAL: f64 = 4.44;
    /// Eq 4.52: roll time constant (s).
    pub const T_ROLL: f64 = 0.0666;
    /// Eq 4.53: beta/dVT gain and zeros.
    pub const BETA_DVT: (f64, [f64; 3]) = (0.58, [-300.54, -14.84, 0.12]);
    /// Eq 4.54: psi/dVT gain and zeros.
    pub const PSI_DVT: (f64, [f64; 3]) = (-175.83, [-15.03, -1.95, -0.62]);
    /// Eq 4.55: phi/dS gain and zero pair (re, im).
    pub const PHI_DS: (f64, (f64, f64)) = (-187.09, (-2.67, 2.22));
    /// Ch.4 sec.7.1: pitch loop, phugoid reaches the real axis at K_a "about 2.5".
    pub const KA_PHUGOID_REAL: f64 = 2.5;
    /// Ch.4 sec.7.1: pitch loop, short period enters the RHP at K_a "about 6.5".
    pub const KA_SHORT_PERIOD_RHP: f64 = 6.5;
    /// Ch.4 sec.7.2: altitude loop unstable for K_a > 0.062.
    pub const KA_ALTITUDE_UNSTABLE: f64 = 0.062;
    /// Eq 4.58: servo pole of G_c = K_a/(s + 10) (rad/s).
    pub const SERVO_POLE: f64 = 10.0;
}
