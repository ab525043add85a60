//! Fuzz target: the LandMark 10 decoder over arbitrary bytes.
//!
//! Input: one configuration byte, one split byte, then the stream. The configuration byte
//! picks the start byte (the default 0x3E or the stream's first byte), the byte order, the
//! accelerometer sign and the scale factors from a bounded set that includes huge and tiny
//! values. Checks (this supersedes the decoder-only target the crate carried before):
//!
//! - no panic; a configuration `Config::validate` accepts decodes only finite samples;
//! - `feed` and byte-by-byte `decode` give the same items and statistics, and so does any
//!   split of the stream into two `feed` calls;
//! - every emitted frame is a checksum-valid 18-byte window of the input;
//! - the statistics add up: `Ok` items = `frames`, `Err` items = checksum failures + sync
//!   losses, and at every moment (checked after every byte) each byte pushed in is in exactly
//!   one of `frame_bytes`, `bytes_skipped` and `buffered()` (at most 36), with
//!   `18 frames - 17 failures <= frame_bytes <= 18 frames` (a locked failure puts at most the
//!   17 bytes after the previous frame's start byte back to be hunted over again);
//! - the counter statistics are bounded by the frames: `gaps + resets <= frames - 1` and
//!   `frames_missed <= 255 gaps`;
//! - `reset` counts the buffered bytes as skipped and changes nothing else.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mav_hal_landmark10::{
    AccelSign, ByteOrder, Config, Decoder, FRAME_LEN, Lm10Error, Lm10Sample, Stats,
};

/// Scale factors: the defaults' orders of magnitude and the extremes of f64.
const SCALES: [f64; 8] = [0.01, 0.001, 1.0, 1e-300, 5e-324, 1e300, f64::MAX, 1e154];

type Item = Result<Lm10Sample, String>;

fn run(dec: &mut Decoder, bytes: &[u8], out: &mut Vec<Item>) {
    dec.feed(bytes, |r| out.push(r.map_err(|e: Lm10Error| e.to_string())));
}

fn check_sample(s: &Lm10Sample) {
    let finite = s
        .rate_body_rps
        .iter()
        .chain(&s.accel_body_mps2)
        .chain(core::iter::once(&s.temperature_c))
        .all(|v| v.is_finite());
    assert!(finite, "non-finite sample {s:?}");
}

/// The byte accounting, at any moment: every byte pushed in is in a frame, skipped or
/// buffered.
fn check_bytes(dec: &Decoder, pushed: u64) {
    let st = dec.stats();
    let buffered = dec.buffered() as u64;
    assert!(buffered <= 2 * FRAME_LEN as u64, "{buffered} buffered");
    assert_eq!(
        st.frame_bytes + st.bytes_skipped + buffered,
        pushed,
        "{buffered} buffered, {st:?}"
    );
}

fn check_stats(dec: &Decoder, items: &[Item], total: u64) {
    let st = dec.stats();
    let ok = items.iter().filter(|r| r.is_ok()).count() as u64;
    let err = items.len() as u64 - ok;
    assert_eq!(st.frames, ok, "{st:?}");
    assert_eq!(st.checksum_failures + st.sync_losses, err, "{st:?}");
    check_bytes(dec, total);
    let all = FRAME_LEN as u64 * st.frames;
    assert!(st.frame_bytes <= all, "{st:?}");
    assert!(
        st.frame_bytes + (FRAME_LEN as u64 - 1) * err >= all,
        "{st:?}"
    );
    assert!(
        st.counter_gaps + st.counter_resets <= st.frames.saturating_sub(1),
        "{st:?}"
    );
    assert!(st.frames_missed <= 255 * st.counter_gaps, "{st:?}");
}

fuzz_target!(|data: &[u8]| {
    let Some((&[sel, split], bytes)) = data.split_first_chunk::<2>() else {
        return;
    };
    let start_byte = if sel & 1 == 0 {
        0x3E
    } else {
        bytes.first().copied().unwrap_or(0x3E)
    };
    let scale = |k: u8| SCALES[usize::from(k) % SCALES.len()];
    let cfg = Config {
        start_byte,
        byte_order: if sel & 2 == 0 {
            ByteOrder::LittleEndian
        } else {
            ByteOrder::BigEndian
        },
        accel_sign: if sel & 4 == 0 {
            AccelSign::NegatedSpecificForce
        } else {
            AccelSign::SpecificForce
        },
        // sel < 8: the default scales, so most inputs exercise the framing
        gyro_lsb_dps: if sel < 8 { 0.01 } else { scale(sel >> 3) },
        accel_lsb_g: if sel < 8 { 0.001 } else { scale(sel >> 5) },
        temperature_lsb_c: if sel < 8 { 0.01 } else { scale(sel >> 4) },
        ..Config::default()
    };
    let Ok(mut whole) = Decoder::new(&cfg) else {
        return;
    };
    let total = bytes.len() as u64;

    let mut a = Vec::new();
    run(&mut whole, bytes, &mut a);
    for s in a.iter().filter_map(|r| r.as_ref().ok()) {
        check_sample(s);
        let f = s.raw.encode(cfg.start_byte, cfg.byte_order);
        assert!(bytes.windows(FRAME_LEN).any(|w| w == f));
    }
    check_stats(&whole, &a, total);

    // any split into two feeds
    let cut = usize::from(split).min(bytes.len());
    let mut parts = Decoder::new(&cfg).unwrap();
    let mut b = Vec::new();
    run(&mut parts, &bytes[..cut], &mut b);
    check_bytes(&parts, cut as u64);
    run(&mut parts, &bytes[cut..], &mut b);
    assert_eq!(a, b);
    assert_eq!(whole.stats(), parts.stats());

    // decode, one byte at a time
    let mut single = Decoder::new(&cfg).unwrap();
    let mut c = Vec::new();
    for k in 0..bytes.len() {
        let mut input = &bytes[k..=k];
        while let Some(item) = single.decode(&mut input) {
            c.push(item.map_err(|e| e.to_string()));
        }
        assert!(input.is_empty());
        check_bytes(&single, k as u64 + 1);
    }
    assert_eq!(a, c);
    assert_eq!(whole.stats(), single.stats());

    // reset drops the buffered bytes as skipped and keeps the rest of the statistics
    let before = whole.stats();
    let buffered = whole.buffered() as u64;
    whole.reset();
    assert!(!whole.is_locked());
    assert_eq!(whole.buffered(), 0);
    assert_eq!(
        whole.stats(),
        Stats {
            bytes_skipped: before.bytes_skipped + buffered,
            ..before
        }
    );
    check_bytes(&whole, total);
});
