//! Decoder behaviour: splits, corruption, dropped bytes, counters, units, and property tests
//! (round trips, no panics, recovery from garbage, the thesis alias).

use mav_hal_landmark10::thesis::{THESIS_WINDOW, find_packet};
use mav_hal_landmark10::{
    AccelSign, ByteOrder, Config, Decoder, Encoder, Lm10Error, Lm10Sample, Motion, Mounting,
    RawFrame,
};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// Start byte of the thesis (ch. 5 sec. 1.2), re-declared.
const S: u8 = 0x3E;

fn sum(bytes: &[u8]) -> u8 {
    bytes.iter().fold(0u8, |a, &b| a.wrapping_add(b))
}

/// Independent test-side encoder (little-endian), so the decoder is not checked against itself.
fn frame_bytes(start: u8, f: &RawFrame) -> [u8; 18] {
    let mut out = [0u8; 18];
    out[0] = start;
    out[1] = f.counter;
    let words = [
        f.gyro[0],
        f.gyro[1],
        f.gyro[2],
        f.accel[0],
        f.accel[1],
        f.accel[2],
        f.temperature,
    ];
    for (i, w) in words.iter().enumerate() {
        let [lo, hi] = w.to_le_bytes();
        out[2 + 2 * i] = lo;
        out[3 + 2 * i] = hi;
    }
    out[16] = f.status;
    out[17] = 0u8.wrapping_sub(sum(&out[..17]));
    out
}

fn frames_from(counter0: u8, n: usize) -> Vec<RawFrame> {
    (0..n)
        .map(|k| RawFrame {
            counter: counter0.wrapping_add(k as u8),
            gyro: [100 + k as i16, -50, 7],
            accel: [-3, 12, 1000],
            temperature: 2500,
            status: 0,
        })
        .collect()
}

fn stream_of(frames: &[RawFrame]) -> Vec<u8> {
    frames.iter().flat_map(|f| frame_bytes(S, f)).collect()
}

fn decode_chunks(bytes: &[u8], cuts: &[usize]) -> (Vec<Result<Lm10Sample, Lm10Error>>, Decoder) {
    let mut dec = Decoder::new(&Config::default()).unwrap();
    let mut out = Vec::new();
    let mut last = 0;
    for &c in cuts.iter().chain(std::iter::once(&bytes.len())) {
        let c = c.clamp(last, bytes.len());
        dec.feed(&bytes[last..c], |item| out.push(item));
        last = c;
    }
    (out, dec)
}

fn ok_raws(items: &[Result<Lm10Sample, Lm10Error>]) -> Vec<RawFrame> {
    items
        .iter()
        .filter_map(|r| r.as_ref().ok().map(|s| s.raw))
        .collect()
}

#[test]
fn analytic_every_split_of_a_three_frame_stream_gives_the_same_frames() {
    let frames = frames_from(0, 3);
    let bytes = stream_of(&frames);
    for i in 0..=bytes.len() {
        for j in i..=bytes.len() {
            let (items, _) = decode_chunks(&bytes, &[i, j]);
            assert_eq!(ok_raws(&items), frames, "cuts at {i}, {j}");
            assert!(items.iter().all(Result::is_ok));
        }
    }
}

#[test]
fn analytic_one_byte_fed_at_a_time_equals_one_slice() {
    let frames = frames_from(250, 12); // crosses the 255 → 0 wrap
    let bytes = stream_of(&frames);
    let cuts: Vec<usize> = (1..bytes.len()).collect();
    let (items, dec) = decode_chunks(&bytes, &cuts);
    assert_eq!(ok_raws(&items), frames);
    let st = dec.stats();
    assert_eq!(st.frames, 12);
    assert_eq!(
        (st.counter_gaps, st.counter_resets, st.frames_missed),
        (0, 0, 0)
    );
    assert_eq!(st.bytes_skipped, 0);
}

#[test]
fn analytic_single_byte_corruption_loses_only_that_frame() {
    let frames = frames_from(0, 5);
    let clean = stream_of(&frames);
    for pos in 0..18 {
        for flip in [0x01u8, 0x80, 0xFF] {
            let mut bytes = clean.clone();
            bytes[2 * 18 + pos] ^= flip;
            let (items, dec) = decode_chunks(&bytes, &[]);
            let got: Vec<u8> = ok_raws(&items).iter().map(|f| f.counter).collect();
            assert_eq!(got, [0, 1, 3, 4], "byte {pos} ^ {flip:#x}");
            let errors: Vec<&Lm10Error> = items.iter().filter_map(|r| r.as_ref().err()).collect();
            assert_eq!(errors.len(), 1);
            if pos == 0 {
                assert!(matches!(
                    errors[0],
                    Lm10Error::StartByteMismatch { expected: S, .. }
                ));
                assert_eq!(dec.stats().sync_losses, 1);
            } else {
                let want = bytes[2 * 18 + pos].wrapping_sub(clean[2 * 18 + pos]);
                assert!(
                    matches!(errors[0], Lm10Error::ChecksumMismatch { sum, .. } if *sum == want),
                    "{:?}",
                    errors[0]
                );
                assert_eq!(dec.stats().checksum_failures, 1);
            }
            let st = dec.stats();
            assert_eq!((st.counter_gaps, st.frames_missed), (1, 1));
        }
    }
}

#[test]
fn analytic_dropped_byte_resynchronises() {
    let frames = frames_from(0, 6);
    for pos in 0..18 {
        let mut bytes = stream_of(&frames);
        bytes.remove(2 * 18 + pos);
        let (items, _) = decode_chunks(&bytes, &[]);
        let got: Vec<u8> = ok_raws(&items).iter().map(|f| f.counter).collect();
        assert_eq!(got, [0, 1, 3, 4, 5], "dropped byte {pos}");
    }
}

#[test]
fn analytic_counter_statistics() {
    // 1 pps reset: 10, 11, 0, 1 → one reset, no gap.
    let mut frames = frames_from(10, 2);
    frames.extend(frames_from(0, 2));
    let (_, dec) = decode_chunks(&stream_of(&frames), &[]);
    let st = dec.stats();
    assert_eq!((st.frames, st.counter_resets, st.counter_gaps), (4, 1, 0));

    // A lost frame: 0, 1, 3 (still aligned, as if exactly 18 bytes went missing).
    let frames: Vec<RawFrame> = [0u8, 1, 3, 4]
        .iter()
        .map(|&c| RawFrame {
            counter: c,
            ..RawFrame::default()
        })
        .collect();
    let (items, dec) = decode_chunks(&stream_of(&frames), &[]);
    assert_eq!(ok_raws(&items).len(), 4);
    let st = dec.stats();
    assert_eq!(
        (st.counter_gaps, st.frames_missed, st.counter_resets),
        (1, 1, 0)
    );
}

#[test]
fn analytic_garbage_prefix_with_start_bytes() {
    let frames = frames_from(7, 4);
    let mut bytes = vec![S, 0x00, S, S, 0x12, S, 0xC2, 0x3E, 0x3F];
    let garbage = bytes.len() as u64;
    bytes.extend(stream_of(&frames));
    let (items, dec) = decode_chunks(&bytes, &[]);
    assert_eq!(ok_raws(&items), frames);
    assert_eq!(dec.stats().bytes_skipped, garbage);
}

/// While locked, 11 bytes of garbage start with S and, with the first 7 bytes of the next
/// true frame, sum to 0: the decoder takes that window for a frame. The window after it fails,
/// and hunting must restart inside the false frame, or the true frame it hides is lost (the
/// case proptest found, `tests/decoder.proptest-regressions`).
#[test]
fn analytic_false_frame_in_garbage_does_not_hide_the_true_frame() {
    let (before, after) = (frames_from(0, 3), frames_from(3, 3));
    let next = stream_of(&after);
    let mut garbage = vec![S, 0x10, 0x20, 0x30, 0x40, 0x50, 0x60, 0x70, 0x80, 0x90, 0];
    let partial = sum(&garbage).wrapping_add(sum(&next[..7]));
    garbage[10] = 0u8.wrapping_sub(partial);
    let mut bytes = stream_of(&before);
    bytes.extend(&garbage);
    bytes.extend(&next);
    assert_eq!(
        sum(&bytes[54..72]),
        0,
        "the garbage window passes as a frame"
    );
    assert_ne!(bytes[72], S, "and the window after it does not");
    let (items, dec) = decode_chunks(&bytes, &[]);
    let got = ok_raws(&items);
    // Every true frame, in order, around the one false frame.
    assert_eq!(&got[..3], &before[..]);
    assert_eq!(&got[4..], &after[..]);
    assert_eq!(got.len(), 7);
    assert_eq!(dec.stats().sync_losses, 1);
    // The false frame's bytes are hunted over again, not counted twice.
    assert!(dec.stats().bytes_skipped <= garbage.len() as u64);
}

#[test]
fn analytic_big_endian_and_other_start_byte_are_configuration() {
    let cfg = Config {
        start_byte: 0x2A,
        byte_order: ByteOrder::BigEndian,
        ..Config::default()
    };
    let f = RawFrame {
        counter: 1,
        gyro: [0x0102, -2, 3],
        ..RawFrame::default()
    };
    let bytes = f.encode(0x2A, ByteOrder::BigEndian);
    assert_eq!(&bytes[..4], &[0x2A, 0x01, 0x01, 0x02]);
    let mut g = f;
    g.counter = 2;
    let mut stream = bytes.to_vec();
    stream.extend_from_slice(&g.encode(0x2A, ByteOrder::BigEndian));
    let mut dec = Decoder::new(&cfg).unwrap();
    let mut raws = Vec::new();
    dec.feed(&stream, |r| raws.push(r.unwrap().raw));
    assert_eq!(raws, [f, g]);
}

#[test]
fn analytic_mounting_rotates_into_body_frame() {
    // Sensor x along body y, sensor y along body −x (90° about z).
    let m = Mounting::from_matrix([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).unwrap();
    let cfg = Config {
        mounting: m,
        ..Config::default()
    };
    let frames = vec![
        RawFrame {
            counter: 0,
            gyro: [1000, 0, 0],
            accel: [0, 500, 0],
            ..RawFrame::default()
        };
        2
    ];
    let mut frames = frames;
    frames[1].counter = 1;
    let mut dec = Decoder::new(&cfg).unwrap();
    let mut got = Vec::new();
    dec.feed(&stream_of(&frames), |r| got.push(r.unwrap()));
    let s = got[0];
    let rate = 10.0_f64.to_radians(); // 1000 counts × 0.01 °/s
    assert!(s.rate_body_rps[0].abs() < 1e-15);
    assert!((s.rate_body_rps[1] - rate).abs() < 1e-12);
    // Sensor y = +500 counts = −0.5 g of specific force (default sign), i.e. body −x → +x.
    assert!((s.accel_body_mps2[0] - 0.5 * 9.80665).abs() < 1e-12);
    assert_eq!(s.raw.gyro, [1000, 0, 0], "raw counts stay in sensor axes");
    assert_eq!(s.raw.accel, [0, 500, 0], "raw counts keep the wire sign");
}

#[test]
fn analytic_invalid_configuration_is_an_error() {
    assert!(matches!(
        Mounting::from_matrix([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]),
        Err(Lm10Error::InvalidMounting { determinant, .. }) if (determinant + 1.0).abs() < 1e-12
    ));
    assert!(Mounting::from_matrix([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]).is_err());
    assert!(Mounting::from_matrix([[f64::NAN; 3]; 3]).is_err());
    for bad in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let cfg = Config {
            gyro_lsb_dps: bad,
            ..Config::default()
        };
        assert!(matches!(
            Decoder::new(&cfg),
            Err(Lm10Error::InvalidScale {
                name: "gyro_lsb_dps",
                ..
            })
        ));
    }
}

fn decode_two(cfg: &Config, raw: RawFrame) -> Lm10Sample {
    let stream = [
        raw.encode(cfg.start_byte, cfg.byte_order),
        RawFrame {
            counter: raw.counter.wrapping_add(1),
            ..raw
        }
        .encode(cfg.start_byte, cfg.byte_order),
    ]
    .concat();
    let mut dec = Decoder::new(cfg).unwrap();
    let mut got = Vec::new();
    dec.feed(&stream, |r| got.push(r.unwrap()));
    got[0]
}

/// The sensor convention: level and at rest the wire carries +1000 counts on z (the thesis
/// eq 5.1 reading `D [0, 0, g]ᵀ = −f`), and the decoder reports the specific force,
/// −g on z. `AccelSign::SpecificForce` (a unit whose counts are `+f`) changes only the SI
/// value, never the raw counts.
#[test]
fn analytic_plus_1000_counts_on_z_at_rest_is_minus_g_of_specific_force() {
    let raw = RawFrame {
        accel: [0, 0, 1000],
        ..RawFrame::default()
    };
    let cfg = Config::default();
    assert_eq!(cfg.accel_sign, AccelSign::NegatedSpecificForce);
    let s = decode_two(&cfg, raw);
    assert_eq!(s.raw.accel, [0, 0, 1000]);
    // 1000 counts × 0.001 g × 9.80665 m/s²; tolerance: rounding of the products.
    assert!((s.accel_body_mps2[2] + 9.80665).abs() < 1e-12);
    assert_eq!(s.accel_body_mps2[0], 0.0);
    assert_eq!(s.accel_body_mps2[1], 0.0);

    let other = Config {
        accel_sign: AccelSign::SpecificForce,
        ..Config::default()
    };
    let t = decode_two(&other, raw);
    assert_eq!(t.raw, s.raw);
    assert!((t.accel_body_mps2[2] - 9.80665).abs() < 1e-12);
    // The gyro is not affected by the accelerometer sign.
    assert_eq!(t.rate_body_rps, s.rate_body_rps);
}

/// The simulator's input is specific force too: at rest and level `[0, 0, −g]` goes on the
/// wire as +1000 counts (at g = 9.80665, exactly 1000 LSB) and comes back as `[0, 0, −g]`.
#[test]
fn analytic_simulator_encodes_minus_g_at_rest_as_plus_1000_counts() {
    let cfg = Config::default();
    let enc = Encoder::new(&cfg).unwrap();
    let level = Motion {
        accel_body_mps2: [0.0, 0.0, -9.80665],
        ..Motion::default()
    };
    let raw = enc.raw(&level, 0, 0);
    assert_eq!(raw.accel, [0, 0, 1000]);
    let s = decode_two(&cfg, raw);
    assert!((s.accel_body_mps2[2] + 9.80665).abs() < 1e-12);
    let other = Config {
        accel_sign: AccelSign::SpecificForce,
        ..Config::default()
    };
    assert_eq!(
        Encoder::new(&other).unwrap().raw(&level, 0, 0).accel,
        [0, 0, -1000]
    );
}

fn arb_raw() -> impl Strategy<Value = RawFrame> {
    (
        any::<[i16; 3]>(),
        any::<[i16; 3]>(),
        any::<i16>(),
        any::<u8>(),
    )
        .prop_map(|(gyro, accel, temperature, status)| RawFrame {
            counter: 0,
            gyro,
            accel,
            temperature,
            status,
        })
}

fn numbered(c0: u8, mut v: Vec<RawFrame>) -> Vec<RawFrame> {
    for (k, f) in v.iter_mut().enumerate() {
        f.counter = c0.wrapping_add(k as u8);
    }
    v
}

/// Replays the committed `tests/decoder.proptest-regressions` (and records new failures
/// there). proptest's default looks for a `lib.rs` among the test file's ancestors, which an
/// integration test does not have.
fn proptest_config() -> ProptestConfig {
    ProptestConfig {
        cases: 64,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/decoder.proptest-regressions"
        )))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(proptest_config())]

    #[test]
    fn prop_encode_decode_round_trip_any_chunking(
        c0 in any::<u8>(),
        frames in prop::collection::vec(arb_raw(), 2..24),
        cuts in prop::collection::vec(0usize..500, 0..12),
    ) {
        let frames = numbered(c0, frames);
        let bytes: Vec<u8> = frames.iter().flat_map(|f| f.encode(S, ByteOrder::LittleEndian)).collect();
        prop_assert_eq!(&bytes, &stream_of(&frames));
        let mut cuts = cuts;
        cuts.sort_unstable();
        let (items, _) = decode_chunks(&bytes, &cuts);
        prop_assert!(items.iter().all(Result::is_ok));
        prop_assert_eq!(ok_raws(&items), frames);
    }

    #[test]
    fn prop_si_round_trip_within_half_an_lsb(
        rate in prop::array::uniform3(-5.0f64..5.0),
        accel in prop::array::uniform3(-30.0f64..30.0),
        temp in -40.0f64..85.0,
    ) {
        let cfg = Config::default();
        let enc = Encoder::new(&cfg).unwrap();
        let m = Motion { rate_body_rps: rate, accel_body_mps2: accel, temperature_c: temp };
        let a = enc.encode(&enc.raw(&m, 0, 0));
        let b = enc.encode(&enc.raw(&m, 1, 0));
        let mut dec = Decoder::new(&cfg).unwrap();
        let mut got = Vec::new();
        dec.feed(&[a, b].concat(), |r| got.push(r.unwrap()));
        prop_assert_eq!(got.len(), 2);
        let s = got[0];
        let half_gyro = 0.5 * cfg.gyro_rps_per_count() * (1.0 + 1e-9);
        let half_acc = 0.5 * cfg.accel_mps2_per_count() * (1.0 + 1e-9);
        for i in 0..3 {
            prop_assert!((s.rate_body_rps[i] - rate[i]).abs() <= half_gyro);
            prop_assert!((s.accel_body_mps2[i] - accel[i]).abs() <= half_acc);
        }
        prop_assert!((s.temperature_c - temp).abs() <= 0.005 * (1.0 + 1e-9));
    }

    #[test]
    fn prop_raw_frames_round_trip_through_si_for_either_accel_sign(
        raw in arb_raw(),
        specific in any::<bool>(),
    ) {
        // The encoder is the exact inverse of the decoder's scaling and sign: raw → SI →
        // raw gives the same counts (the wire does not depend on the SI convention).
        let cfg = Config {
            accel_sign: if specific { AccelSign::SpecificForce } else { AccelSign::NegatedSpecificForce },
            ..Config::default()
        };
        let s = decode_two(&cfg, raw);
        let m = Motion {
            rate_body_rps: s.rate_body_rps,
            accel_body_mps2: s.accel_body_mps2,
            temperature_c: s.temperature_c,
        };
        let back = Encoder::new(&cfg).unwrap().raw(&m, raw.counter, raw.status);
        prop_assert_eq!(back, raw);
    }

    #[test]
    fn prop_decoder_never_panics_and_only_emits_frames_present_in_input(
        bytes in prop::collection::vec(
            prop_oneof![3 => any::<u8>(), 1 => Just(S)], 0..3000),
        cuts in prop::collection::vec(0usize..3000, 0..16),
    ) {
        let mut cuts = cuts;
        cuts.sort_unstable();
        let (items, dec) = decode_chunks(&bytes, &cuts);
        for raw in ok_raws(&items) {
            let f = frame_bytes(S, &raw);
            prop_assert!(bytes.windows(18).any(|w| w == f));
        }
        let st = dec.stats();
        prop_assert_eq!(st.frames as usize, ok_raws(&items).len());
        prop_assert!(st.bytes_skipped as usize <= bytes.len());
    }

    #[test]
    fn prop_recovers_every_frame_embedded_in_garbage(
        parts in prop::collection::vec(
            (prop::collection::vec(prop_oneof![3 => any::<u8>(), 1 => Just(S)], 0..60),
             prop::collection::vec(arb_raw(), 2..6)),
            1..6),
        tail in prop::collection::vec(any::<u8>(), 0..40),
    ) {
        let mut bytes = Vec::new();
        let mut expected = Vec::new();
        let mut c = 0u8;
        for (garbage, run) in parts {
            bytes.extend_from_slice(&garbage);
            let run = numbered(c, run);
            c = c.wrapping_add(run.len() as u8);
            bytes.extend(stream_of(&run));
            expected.extend(run);
        }
        bytes.extend_from_slice(&tail);
        let (items, _) = decode_chunks(&bytes, &[]);
        let got = ok_raws(&items);
        // Every true frame is recovered, in order (extra checksum-valid frames made of
        // garbage are possible in principle, with probability ~2^-16 per locked garbage window).
        let mut it = got.iter();
        for e in &expected {
            prop_assert!(it.any(|g| g == e), "missing frame {:?}", e);
        }
    }

    #[test]
    fn prop_alias_rejected_where_the_thesis_accepts_it(
        a in arb_raw(),
        b in arb_raw(),
        c in arb_raw(),
        next_counter in any::<u8>().prop_filter("not S + 1, not S", |&n| n != S.wrapping_add(1) && n != S),
    ) {
        // Frame A carries counter S; the next counter is anything but S + 1 (1 pps reset, or
        // a lost frame), so the thesis exception does not fire. A counter that stays at S
        // (a stalled counter, which no working unit produces) would make two aliases in a row
        // and defeat the confirmation: see the README's Limitations.
        let a = RawFrame { counter: S, ..a };
        let b = RawFrame { counter: next_counter, ..b };
        let c = RawFrame { counter: next_counter.wrapping_add(1), ..c };
        let fa = frame_bytes(S, &a);
        let fb = frame_bytes(S, &b);
        let fc = frame_bytes(S, &c);
        let mut window = [0u8; THESIS_WINDOW];
        window[..17].copy_from_slice(&fa[1..]);
        window[17..].copy_from_slice(&fb);
        prop_assert_eq!(find_packet(&window, S), Some(0), "thesis takes the +1 alias");
        let mut stream = window.to_vec();
        stream.extend_from_slice(&fc);
        let (items, dec) = decode_chunks(&stream, &[]);
        prop_assert_eq!(ok_raws(&items), vec![b, c]);
        prop_assert!(dec.stats().candidates_rejected >= 1);
    }
}

#[test]
fn analytic_thesis_window_decoder_halves_the_rate() {
    use mav_hal_landmark10::thesis::ThesisWindowDecoder;
    // 300 continuous frames (the counter passes 0x3E → 0x3F once, which the thesis's exception
    // handles): one packet per 35-byte window, so ⌊300·18/35⌋ = 154 packets, ≤ 50 Hz at 100 Hz
    // input (thesis ch. 5 sec. 1.2), all of them true frames here.
    let frames = frames_from(0, 300);
    let bytes = stream_of(&frames);
    let mut thesis = ThesisWindowDecoder::new(S);
    let packets: Vec<[u8; 18]> = bytes.iter().filter_map(|&b| thesis.push(b)).collect();
    assert_eq!(packets.len(), 300 * 18 / THESIS_WINDOW);
    for p in &packets {
        assert!(
            bytes.chunks(18).any(|f| f == p),
            "misaligned packet {p:02x?}"
        );
    }
    let (items, _) = decode_chunks(&bytes, &[]);
    assert_eq!(ok_raws(&items).len(), 300);
}
