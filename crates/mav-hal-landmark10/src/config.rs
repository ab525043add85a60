//! Configuration: everything about the thesis's LandMark 10 that is inferred rather than
//! confirmed is a field here, with the documented default (see the README's protocol table).

use crate::error::Lm10Error;

/// Byte order of the 16-bit fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ByteOrder {
    /// Least significant byte first (the 2012 Gladiator AHRS guide; default, inferred for the LM10).
    #[default]
    LittleEndian,
    /// Most significant byte first.
    BigEndian,
}

/// What the accelerometer's raw counts are, relative to the specific force `f` that
/// [`crate::Lm10Sample::accel_body_mps2`] always reports.
///
/// ```text
/// f = C_bn (a − g_ned),  g_ned = [0, 0, +9.81] m/s²   specific force, body axes, −g on z at rest
/// acc_thesis = D [0, 0, g]ᵀ = −f  (at rest)            thesis eq 5.1: +g on z at rest
/// ```
///
/// No LandMark 10 document found states the sign, only the size: accel z reads about 1000
/// counts at rest (0.001 g per LSB), of either sign (see the README's protocol table). The
/// thesis feeds the unit's accelerations into eqs 5.1–5.4, which model the reading as
/// `D [0, 0, g]ᵀ` (+1 g on z at rest), so the default is that sign
/// ([`AccelSign::NegatedSpecificForce`]): **inferred**, not confirmed. Check it on a first log:
/// level and at rest, raw accel z ≈ +1000 counts keeps the default, ≈ −1000 counts means
/// [`AccelSign::SpecificForce`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AccelSign {
    /// Raw counts are `−f` (the thesis eq 5.1 sign: +1000 counts on z at rest and level at
    /// 0.001 g per LSB); the decoder negates them. Default, inferred.
    #[default]
    NegatedSpecificForce,
    /// Raw counts are `f` (−1000 counts on z at rest and level); no sign change.
    SpecificForce,
}

impl AccelSign {
    /// The factor from raw counts (after scaling) to specific force: −1 or +1.
    #[must_use]
    pub fn to_specific_force(self) -> f64 {
        match self {
            Self::NegatedSpecificForce => -1.0,
            Self::SpecificForce => 1.0,
        }
    }
}

/// Serial parity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Parity {
    /// No parity bit.
    None,
    /// Even parity (the 2012 Gladiator convention, 8E2; default).
    #[default]
    Even,
    /// Odd parity.
    Odd,
}

/// Number of stop bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StopBits {
    /// One stop bit.
    One,
    /// Two stop bits (the 2012 Gladiator convention, 8E2; default).
    #[default]
    Two,
}

/// Serial line settings. The thesis does not give them; the defaults are the 2012 Gladiator
/// AHRS convention (115 200 bps, 8E2), which is the most likely but unconfirmed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SerialSettings {
    /// Baud rate in bits per second (default 115 200).
    pub baud: u32,
    /// Parity (default even).
    pub parity: Parity,
    /// Stop bits (default two).
    pub stop_bits: StopBits,
}

impl Default for SerialSettings {
    fn default() -> Self {
        Self {
            baud: 115_200,
            parity: Parity::Even,
            stop_bits: StopBits::Two,
        }
    }
}

impl SerialSettings {
    /// Bits on the wire per byte: start + 8 data + parity + stop bits.
    #[must_use]
    pub fn bits_per_byte(&self) -> u32 {
        let parity = u32::from(self.parity != Parity::None);
        let stop = match self.stop_bits {
            StopBits::One => 1,
            StopBits::Two => 2,
        };
        1 + 8 + parity + stop
    }
}

/// Rotation from the IMU's sensor axes into the vehicle body frame: `v_body = M · v_sensor`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mounting {
    m: [[f64; 3]; 3],
}

impl Default for Mounting {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Mounting {
    /// Sensor axes coincide with body axes (default).
    pub const IDENTITY: Self = Self {
        m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };

    /// Builds a mounting from a row-major matrix `M` with `v_body = M · v_sensor`.
    ///
    /// # Errors
    /// [`Lm10Error::InvalidMounting`] unless `M` is orthonormal to 1e-9 with determinant +1.
    pub fn from_matrix(m: [[f64; 3]; 3]) -> Result<Self, Lm10Error> {
        let mut worst = 0.0f64;
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
                let target = if i == j { 1.0 } else { 0.0 };
                let e = (dot - target).abs();
                worst = if e.is_nan() {
                    f64::INFINITY
                } else {
                    worst.max(e)
                };
            }
        }
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        let det_ok = (det - 1.0).abs() <= 1e-9;
        if worst > 1e-9 || !det_ok {
            return Err(Lm10Error::InvalidMounting {
                orthogonality_error: worst,
                determinant: det,
            });
        }
        Ok(Self { m })
    }

    /// The row-major matrix `M`.
    #[must_use]
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        self.m
    }

    /// `M · v` (sensor → body).
    #[inline]
    #[must_use]
    pub fn to_body(&self, v: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        [
            m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
        ]
    }

    /// `Mᵀ · v` (body → sensor).
    #[inline]
    #[must_use]
    pub fn to_sensor(&self, v: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        [
            m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
        ]
    }
}

/// Frame format, scale factors and mounting of one LandMark 10.
///
/// ```
/// use mav_hal_landmark10::{ByteOrder, Config};
/// // The LM-series IMU header from 2012+ firmware, everything else at the defaults:
/// let cfg = Config { start_byte: 0x2A, ..Config::default() };
/// assert_eq!(cfg.byte_order, ByteOrder::LittleEndian);
/// cfg.validate().unwrap();
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// First byte of every frame (default 0x3E = 62, thesis ch. 5 sec. 1.2).
    pub start_byte: u8,
    /// Byte order of the 16-bit fields (default little-endian, inferred).
    pub byte_order: ByteOrder,
    /// Gyro LSB in °/s per count (default 0.01, inferred from the 2012 Gladiator documents).
    pub gyro_lsb_dps: f64,
    /// Accelerometer LSB in g per count (default 0.001, inferred).
    pub accel_lsb_g: f64,
    /// Sign of the raw accelerometer counts relative to the specific force (default
    /// [`AccelSign::NegatedSpecificForce`], the thesis eq 5.1 sign, inferred).
    pub accel_sign: AccelSign,
    /// Temperature LSB in °C per count (default 0.01, inferred).
    pub temperature_lsb_c: f64,
    /// The value of 1 g in m/s² used to convert accelerations (default 9.80665, standard gravity).
    pub g_mps2: f64,
    /// Sensor → body rotation (default identity).
    pub mounting: Mounting,
    /// Serial line settings (default 115 200 8E2, inferred).
    pub serial: SerialSettings,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            start_byte: 0x3E,
            byte_order: ByteOrder::LittleEndian,
            gyro_lsb_dps: 0.01,
            accel_lsb_g: 0.001,
            accel_sign: AccelSign::NegatedSpecificForce,
            temperature_lsb_c: 0.01,
            g_mps2: 9.80665,
            mounting: Mounting::IDENTITY,
            serial: SerialSettings::default(),
        }
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), Lm10Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Lm10Error::InvalidScale { name, value })
    }
}

/// The largest sum a mounted reading can reach, in counts: three axes of up to 32768 counts,
/// each through a mounting entry of at most 1 (+1e-9), with a margin.
const FULL_SCALE_SUM_COUNTS: f64 = 4.0 * 32768.0;

/// The SI value of one count must be a normal number, and a full-scale reading through the
/// mounting must stay finite; otherwise every sample would read 0, infinity or NaN.
fn representable(name: &'static str, value: f64, per_count: f64) -> Result<(), Lm10Error> {
    if per_count.is_normal() && (per_count * FULL_SCALE_SUM_COUNTS).is_finite() {
        Ok(())
    } else {
        Err(Lm10Error::UnrepresentableScale {
            name,
            value,
            per_count,
        })
    }
}

impl Config {
    /// Checks the scale factors and baud rate (the mounting is validated when it is built).
    ///
    /// # Errors
    /// [`Lm10Error::InvalidScale`] for a non-finite or non-positive LSB or gravity constant,
    /// [`Lm10Error::UnrepresentableScale`] for scale factors whose SI value per count
    /// overflows f64 at full scale or underflows (`accel_lsb_g = f64::MAX` decoded every
    /// acceleration as NaN), [`Lm10Error::InvalidBaud`] for a zero baud rate.
    pub fn validate(&self) -> Result<(), Lm10Error> {
        positive("gyro_lsb_dps", self.gyro_lsb_dps)?;
        positive("accel_lsb_g", self.accel_lsb_g)?;
        positive("temperature_lsb_c", self.temperature_lsb_c)?;
        positive("g_mps2", self.g_mps2)?;
        representable("gyro_lsb_dps", self.gyro_lsb_dps, self.gyro_rps_per_count())?;
        representable("accel_lsb_g", self.accel_lsb_g, self.accel_mps2_per_count())?;
        representable(
            "temperature_lsb_c",
            self.temperature_lsb_c,
            self.temperature_lsb_c,
        )?;
        if self.serial.baud == 0 {
            return Err(Lm10Error::InvalidBaud { baud: 0 });
        }
        Ok(())
    }

    /// Gyro scale in rad/s per count.
    #[must_use]
    pub fn gyro_rps_per_count(&self) -> f64 {
        self.gyro_lsb_dps * core::f64::consts::PI / 180.0
    }

    /// Accelerometer scale in m/s² per count (a magnitude; the sign is [`Config::accel_sign`]).
    #[must_use]
    pub fn accel_mps2_per_count(&self) -> f64 {
        self.accel_lsb_g * self.g_mps2
    }

    /// Specific force in m/s² per raw count, sign included: `f_sensor = counts · this`
    /// (negative by default, see [`AccelSign`]).
    #[must_use]
    pub fn specific_force_mps2_per_count(&self) -> f64 {
        self.accel_sign.to_specific_force() * self.accel_mps2_per_count()
    }
}
