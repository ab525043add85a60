//! The thesis's packet finder (thesis ch. 5 sec. 1.2, Figure 5.3), kept for comparison.
//!
//! Simulink collects **35 bytes** (2·18 − 1, the smallest window that always holds one whole
//! frame) and then looks for the packet:
//!
//! ```text
//! exception: byte 1 = 62, byte 18 = 62 and byte 19 = 63  →  the packet starts at byte 18
//! otherwise: the first i in 1..=18 with byte i = 62 and bytes i..i+17 summing to 0 mod 256
//! (positions 1-based, 62 = the start byte S, 63 = S + 1)
//! ```
//!
//! The exception patches the +1 alias (docs/model.md#i20) only when the next counter is
//! `S + 1`. When the counter after `S` is anything else — a 1 pps reset to 0, or a lost frame —
//! the alias window (frame k's bytes 1..17 plus frame k+1's start byte) is accepted as a packet:
//! its "counter" is frame k's first gyro byte and every field is shifted by one byte.
//! [`crate::Decoder`] rejects it; see the `thesis_alias` tests.

use crate::frame::{FRAME_LEN, byte_sum};

/// Bytes collected before the thesis decodes.
pub const THESIS_WINDOW: usize = 2 * FRAME_LEN - 1;

/// The 0-based offset of the packet the thesis's rule picks in a 35-byte window, if any.
#[must_use]
pub fn find_packet(window: &[u8; THESIS_WINDOW], start_byte: u8) -> Option<usize> {
    // 1-based byte n is window[n - 1].
    if window[0] == start_byte
        && window[17] == start_byte
        && window[18] == start_byte.wrapping_add(1)
    {
        return Some(17);
    }
    (0..FRAME_LEN).find(|&i| window[i] == start_byte && byte_sum(&window[i..i + FRAME_LEN]) == 0)
}

/// The thesis's decoder: fill a 35-byte window, take at most one packet from it, discard the
/// window, repeat. It emits the raw 18 bytes of each packet it accepts.
#[derive(Debug, Clone)]
pub struct ThesisWindowDecoder {
    start: u8,
    window: [u8; THESIS_WINDOW],
    len: usize,
}

impl ThesisWindowDecoder {
    /// A decoder looking for `start_byte` (62 in the thesis).
    #[must_use]
    pub fn new(start_byte: u8) -> Self {
        Self {
            start: start_byte,
            window: [0; THESIS_WINDOW],
            len: 0,
        }
    }

    /// Pushes one byte; when it completes a window, returns the packet found in it, if any.
    pub fn push(&mut self, byte: u8) -> Option<[u8; FRAME_LEN]> {
        self.window[self.len] = byte;
        self.len += 1;
        if self.len < THESIS_WINDOW {
            return None;
        }
        self.len = 0;
        let i = find_packet(&self.window, self.start)?;
        let mut out = [0u8; FRAME_LEN];
        out.copy_from_slice(&self.window[i..i + FRAME_LEN]);
        Some(out)
    }
}
