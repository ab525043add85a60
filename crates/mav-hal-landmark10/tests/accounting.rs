//! The decoder's byte accounting: every byte pushed in is in exactly one of
//! `Stats::frame_bytes`, `Stats::bytes_skipped` and `Decoder::buffered()`, at every moment.

use mav_hal_landmark10::{Config, Decoder, RawFrame};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// Start byte of the thesis (ch. 5 sec. 1.2), re-declared.
const S: u8 = 0x3E;

fn sum(bytes: &[u8]) -> u8 {
    bytes.iter().fold(0u8, |a, &b| a.wrapping_add(b))
}

/// Independent test-side encoder (little-endian), as in `tests/decoder.rs`.
fn frame_bytes(f: &RawFrame) -> [u8; 18] {
    let mut out = [0u8; 18];
    out[0] = S;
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

fn frame(counter: u8, status: u8) -> [u8; 18] {
    frame_bytes(&RawFrame {
        counter,
        gyro: [100, -50, 7],
        accel: [-3, 12, 1000],
        temperature: 2500,
        status,
    })
}

/// Feeds `bytes` in the given chunks, one `decode` call at a time, and checks the identity
/// after every call; returns the decoder and the number of frames emitted.
fn check_accounting(bytes: &[u8], cuts: &[usize]) -> Result<(Decoder, u64), TestCaseError> {
    let mut dec = Decoder::new(&Config::default()).unwrap();
    let mut pushed = 0usize;
    let mut emitted = 0u64;
    let mut last = 0;
    for &c in cuts.iter().chain(std::iter::once(&bytes.len())) {
        let c = c.clamp(last, bytes.len());
        let mut input = &bytes[last..c];
        loop {
            let before = input.len();
            let item = dec.decode(&mut input);
            pushed += before - input.len();
            let st = dec.stats();
            prop_assert_eq!(
                pushed as u64,
                st.frame_bytes + st.bytes_skipped + dec.buffered() as u64,
                "after {} bytes: {:?}, buffered {}",
                pushed,
                st,
                dec.buffered()
            );
            prop_assert!(st.frame_bytes <= 18 * st.frames);
            match item {
                Some(Ok(_)) => emitted += 1,
                Some(Err(_)) => {}
                None => break,
            }
        }
        last = c;
    }
    prop_assert_eq!(pushed, bytes.len());
    Ok((dec, emitted))
}

/// A garbage window that the locked decoder accepts as a frame (start byte, zero sum), with
/// the true frame starting inside it: `S g` then the true frames, `g` chosen so that `S g`
/// and the first 16 bytes of the next frame sum to 0. The true frame shares its first 16
/// bytes with the accepted garbage window; counting `18 x frames` would count them twice.
#[test]
fn analytic_bytes_shared_by_a_garbage_window_and_the_true_frame_count_once() {
    let (a, b, t, u, v) = (
        frame(0, 0),
        frame(1, 0),
        frame(2, 0),
        frame(3, 0),
        frame(4, 0),
    );
    let g = 0u8.wrapping_sub(S.wrapping_add(sum(&t[..16])));
    assert_ne!(g, S);
    let mut stream = [a, b].concat();
    stream.extend([S, g]);
    stream.extend([t, u, v].concat());
    let (dec, emitted) = check_accounting(&stream, &[]).unwrap();
    let st = dec.stats();
    // A, B, the garbage window, then T (re-found by hunting inside the window), U, V
    assert_eq!((emitted, st.frames, st.sync_losses), (6, 6, 1));
    // 5 frames + 2 bytes in; the window's 16 bytes of T count once, g was in the window
    assert_eq!(stream.len(), 92);
    assert_eq!(st.frame_bytes, 6 * 18 - 16);
    assert_eq!((st.bytes_skipped, dec.buffered()), (0, 0));
}

/// `reset` drops the buffered bytes into `bytes_skipped`: the identity holds across it.
#[test]
fn analytic_reset_counts_the_dropped_bytes_as_skipped() {
    let mut dec = Decoder::new(&Config::default()).unwrap();
    let stream = [frame(0, 0), frame(1, 0)].concat();
    dec.feed(&stream[..25], |_| {});
    assert_eq!(dec.buffered(), 25); // a candidate waiting for its confirmation
    dec.reset();
    let st = dec.stats();
    assert_eq!(
        (st.frame_bytes, st.bytes_skipped, dec.buffered()),
        (0, 25, 0)
    );
}

fn arb_frame() -> impl Strategy<Value = RawFrame> {
    (
        any::<u8>(),
        any::<[i16; 3]>(),
        any::<[i16; 3]>(),
        any::<i16>(),
        any::<u8>(),
    )
        .prop_map(|(counter, gyro, accel, temperature, status)| RawFrame {
            counter,
            gyro,
            accel,
            temperature,
            status,
        })
}

/// One piece of a stream: garbage (rich in start bytes), a run of frames, or a forged
/// window `S g` that makes the locked decoder accept garbage before the next frame.
#[derive(Debug, Clone)]
enum Piece {
    Garbage(Vec<u8>),
    Frames(Vec<RawFrame>),
    Forged,
}

fn arb_piece() -> impl Strategy<Value = Piece> {
    prop_oneof![
        2 => prop::collection::vec(prop_oneof![3 => any::<u8>(), 1 => Just(S)], 0..40)
            .prop_map(Piece::Garbage),
        3 => prop::collection::vec(arb_frame(), 1..6).prop_map(Piece::Frames),
        1 => Just(Piece::Forged),
    ]
}

fn build(pieces: &[Piece]) -> Vec<u8> {
    let mut bytes = Vec::new();
    for (i, p) in pieces.iter().enumerate() {
        match p {
            Piece::Garbage(g) => bytes.extend_from_slice(g),
            Piece::Frames(run) => run.iter().for_each(|f| bytes.extend(frame_bytes(f))),
            Piece::Forged => {
                // S g + the first 16 bytes of the next frame sum to 0 (if a frame follows)
                let next = match pieces.get(i + 1) {
                    Some(Piece::Frames(run)) => run.first().map(frame_bytes),
                    _ => None,
                };
                let head = next.map_or(0, |f| sum(&f[..16]));
                bytes.extend([S, 0u8.wrapping_sub(S.wrapping_add(head))]);
            }
        }
    }
    bytes
}

fn proptest_config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/accounting.proptest-regressions"
        )))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(proptest_config())]

    /// Random streams of valid frames, garbage and forged windows, in random chunks: bytes
    /// in = bytes in accepted frames + bytes skipped + bytes buffered after every call.
    #[test]
    fn prop_decoder_statistics_add_up(
        pieces in prop::collection::vec(arb_piece(), 0..16),
        cuts in prop::collection::vec(0usize..1200, 0..12),
    ) {
        let bytes = build(&pieces);
        let mut cuts = cuts;
        cuts.sort_unstable();
        let (dec, emitted) = check_accounting(&bytes, &cuts)?;
        prop_assert_eq!(dec.stats().frames, emitted);
    }
}
