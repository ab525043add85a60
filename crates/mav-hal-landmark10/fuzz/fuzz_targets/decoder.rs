//! Fuzz target: the decoder never panics, is split-invariant, and only emits checksum-valid
//! frames that occur in the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mav_hal_landmark10::{Config, Decoder};

fuzz_target!(|data: &[u8]| {
    let cfg = Config::default();
    let Some((&split, bytes)) = data.split_first() else {
        return;
    };
    let mut whole = Decoder::new(&cfg).unwrap();
    let mut a = Vec::new();
    whole.feed(bytes, |r| a.push(r.map(|s| s.raw).map_err(|e| format!("{e}"))));

    let cut = usize::from(split).min(bytes.len());
    let mut parts = Decoder::new(&cfg).unwrap();
    let mut b = Vec::new();
    parts.feed(&bytes[..cut], |r| b.push(r.map(|s| s.raw).map_err(|e| format!("{e}"))));
    parts.feed(&bytes[cut..], |r| b.push(r.map(|s| s.raw).map_err(|e| format!("{e}"))));
    assert_eq!(a, b);

    for raw in a.iter().filter_map(|r| r.as_ref().ok()) {
        let f = raw.encode(cfg.start_byte, cfg.byte_order);
        assert!(bytes.windows(18).any(|w| w == f));
    }
});
