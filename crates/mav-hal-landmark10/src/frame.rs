//! The 18-byte LandMark 10 frame: layout, checksum, encoder and raw parser.
//!
//! ```text
//! offset  size  field
//!  0      1     start byte (0x3E per the thesis; configurable)
//!  1      1     message counter, mod 256 (resets to 0 on a 1 pps input)
//!  2      6     gyro x, y, z      i16 (default little-endian, 0.01 °/s per LSB)
//!  8      6     accel x, y, z     i16 (0.001 g per LSB)
//! 14      2     temperature       i16 (0.01 °C per LSB)
//! 16      1     status (multiplexed, see the README)
//! 17      1     checksum: all 18 bytes sum to 0 mod 256
//! ```

use crate::config::ByteOrder;

/// Length of one frame in bytes.
pub const FRAME_LEN: usize = 18;

/// The fields of one frame in raw counts, exactly as on the wire (sensor frame, no scaling).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RawFrame {
    /// Message counter (mod 256).
    pub counter: u8,
    /// Gyro x, y, z in counts.
    pub gyro: [i16; 3],
    /// Accelerometer x, y, z in counts.
    pub accel: [i16; 3],
    /// Temperature in counts (0.01 °C per LSB).
    pub temperature: i16,
    /// Status byte.
    pub status: u8,
}

/// Byte sum of `bytes` mod 256; a valid frame sums to 0.
#[inline]
#[must_use]
pub fn byte_sum(bytes: &[u8]) -> u8 {
    bytes.iter().fold(0u8, |acc, &b| acc.wrapping_add(b))
}

#[inline]
fn put_i16(out: &mut [u8], value: i16, order: ByteOrder) {
    let bytes = match order {
        ByteOrder::LittleEndian => value.to_le_bytes(),
        ByteOrder::BigEndian => value.to_be_bytes(),
    };
    out[0] = bytes[0];
    out[1] = bytes[1];
}

#[inline]
fn get_i16(bytes: [u8; 2], order: ByteOrder) -> i16 {
    match order {
        ByteOrder::LittleEndian => i16::from_le_bytes(bytes),
        ByteOrder::BigEndian => i16::from_be_bytes(bytes),
    }
}

impl RawFrame {
    /// Encodes the frame with the given start byte and byte order; the last byte is the
    /// two's-complement checksum that makes all 18 bytes sum to 0 mod 256.
    #[must_use]
    pub fn encode(&self, start_byte: u8, order: ByteOrder) -> [u8; FRAME_LEN] {
        let mut out = [0u8; FRAME_LEN];
        out[0] = start_byte;
        out[1] = self.counter;
        for (i, &v) in self.gyro.iter().chain(self.accel.iter()).enumerate() {
            put_i16(&mut out[2 + 2 * i..4 + 2 * i], v, order);
        }
        put_i16(&mut out[14..16], self.temperature, order);
        out[16] = self.status;
        out[17] = 0u8.wrapping_sub(byte_sum(&out[..17]));
        out
    }

    /// Reads the fields of a frame without checking the start byte or the checksum.
    #[inline]
    #[must_use]
    pub fn parse_unchecked(bytes: &[u8; FRAME_LEN], order: ByteOrder) -> Self {
        let w = |i: usize| get_i16([bytes[i], bytes[i + 1]], order);
        Self {
            counter: bytes[1],
            gyro: [w(2), w(4), w(6)],
            accel: [w(8), w(10), w(12)],
            temperature: w(14),
            status: bytes[16],
        }
    }
}
