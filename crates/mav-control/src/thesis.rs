//! The thesis's loops as ready-made PIDs (ch.4 sec.7, Table 4.7).
//!
//! Sign convention (Table 4.7, docs/model.md#control): `delta = K (ref − y)` with `K < 0`,
//! because each surface deflects against the response (M_delta_HT = −254.36,
//! N_delta_VT = −175.71, L_delta_S = −189.37 1/s² in Tables 4.2-4.3). Table 4.7 belongs to a
//! unity-DC-gain servo `10/(s + 10)`: the altitude gains are exactly the sec.7.2 values in the
//! `K_a` convention of eq. 4.58 divided by 10 with the sign made explicit (0.04 → −0.004,
//! 0.05 → −0.005).
//!
//! | loop (surface) | P | I | D | source |
//! |---|---|---|---|---|
//! | altitude (delta_HT) | −0.004 | – | −0.005 | Table 4.7 |
//! | heading (delta_VT) | −0.05 | −0.25 | −0.05 | Table 4.7 |
//! | bank (delta_S) | −0.1 | −0.05 | −0.01 | Table 4.7 |
//! | pitch (delta_HT) | −0.15 | −0.04 | −0.01 | sec.7.1 I 0.4, D 0.1 (K_a convention, /10); P chosen |
//!
//! The pitch P term is not printed. We take `K_a = 1.5` (→ `kp = −0.15`): the middle of the
//! three gains whose step responses sec.7.1 shows (0.3, 1.5, 3) and below the `K_a ≈ 2.5` the
//! thesis recommends as the upper bound (the phugoid reaches the real axis there). With the
//! servo `10/(s + 10)` and TF 4.56 the closed loop is stable, slowest pole −0.14 (numpy
//! 2.4.6 roots of the characteristic polynomial; the crate README lists them).

use crate::pid::{AntiWindup, DerivativeFilter, ErrorKind, Pid, PidGains, PidOptions};

/// Table 4.7, altitude loop on delta_HT (rad per m; D rad per m/s).
pub const ALTITUDE_GAINS: PidGains = PidGains {
    kp: -0.004,
    ki: 0.0,
    kd: -0.005,
};
/// Table 4.7, heading loop on delta_VT (rad per rad).
pub const HEADING_GAINS: PidGains = PidGains {
    kp: -0.05,
    ki: -0.25,
    kd: -0.05,
};
/// Table 4.7, bank-angle loop on delta_S (rad per rad).
pub const BANK_GAINS: PidGains = PidGains {
    kp: -0.1,
    ki: -0.05,
    kd: -0.01,
};
/// Ch.4 sec.7.1 pitch PID on delta_HT: I 0.4 and D 0.1 in the `K_a` convention → −0.04, −0.01;
/// P chosen as `K_a = 1.5` → −0.15 (not printed in the thesis).
pub const PITCH_GAINS: PidGains = PidGains {
    kp: -0.15,
    ki: -0.04,
    kd: -0.01,
};

fn options(error_kind: ErrorKind) -> PidOptions {
    PidOptions {
        derivative_filter: DerivativeFilter::default(),
        anti_windup: AntiWindup::Clamping,
        output_limits: None,
        error_kind,
    }
}

/// Altitude hold via delta_HT: PD of Table 4.7 (reference altitude_m, measurement altitude_m,
/// both positive up). Derivative filter 0.01 s, clamping anti-windup, no output limits.
#[must_use]
pub fn altitude_loop() -> Pid {
    Pid::from_valid(ALTITUDE_GAINS, options(ErrorKind::Linear))
}

/// Heading hold via delta_VT: PID of Table 4.7, error wrapped to `(−pi, pi]`. Feed the ground
/// course instead of the heading to hold the track in a crosswind.
#[must_use]
pub fn heading_loop() -> Pid {
    Pid::from_valid(HEADING_GAINS, options(ErrorKind::Angle))
}

/// Bank-angle hold via delta_S: PID of Table 4.7 (holds zero bank against the motor torque).
#[must_use]
pub fn bank_loop() -> Pid {
    Pid::from_valid(BANK_GAINS, options(ErrorKind::Linear))
}

/// Pitch hold via delta_HT: the ch.4 sec.7.1 PID (see [`PITCH_GAINS`]); used by the hardware
/// loop, not by the sec.8 flights.
#[must_use]
pub fn pitch_loop() -> Pid {
    Pid::from_valid(PITCH_GAINS, options(ErrorKind::Linear))
}
