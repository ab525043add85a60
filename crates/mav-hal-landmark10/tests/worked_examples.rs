//! Byte-exact checks of every worked example in the crate README ("Worked examples": the
//! plain frame and the thesis's exceptional case, docs/model.md#i20). The bytes are
//! re-declared here, not taken from the driver.

use mav_hal_landmark10::thesis::{THESIS_WINDOW, ThesisWindowDecoder, find_packet};
use mav_hal_landmark10::{ByteOrder, Config, Decoder, RawFrame};

/// The thesis's start byte, 62 (ch. 5 sec. 1.2).
const THESIS_START: u8 = 0x3E;
/// The LM-series IMU-mode start byte, '*' (README, "Sources").
const LM_SERIES_START: u8 = 0x2A;

/// README, "Worked examples", the plain frame: gyro (+1.00, −0.50, 0) °/s, accel (0, 0, +1.000) g,
/// 25.00 °C, status 0, counter 5, header 0x3E.
const PLAIN_3E: [u8; 18] = [
    0x3E, 0x05, 0x64, 0x00, 0xCE, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE8, 0x03, 0xC4, 0x09,
    0x00, 0xD4,
];
/// README, "Worked examples": the same payload with the LM-series header 0x2A.
const PLAIN_2A: [u8; 18] = [
    0x2A, 0x05, 0x64, 0x00, 0xCE, 0xFF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE8, 0x03, 0xC4, 0x09,
    0x00, 0xE8,
];
/// README, "Worked examples", frame A (counter 0x3E).
const FRAME_A: [u8; 18] = [
    0x3E, 0x3E, 0x0C, 0x00, 0xF9, 0xFF, 0x03, 0x00, 0x05, 0x00, 0xFE, 0xFF, 0xE9, 0x03, 0xD0, 0x09,
    0x00, 0xB6,
];
/// README, "Worked examples", frame B (counter 0x3F).
const FRAME_B: [u8; 18] = [
    0x3E, 0x3F, 0x0B, 0x00, 0xFA, 0xFF, 0x02, 0x00, 0x04, 0x00, 0xFF, 0xFF, 0xE8, 0x03, 0xD0, 0x09,
    0x40, 0x77,
];
/// README, "Worked examples", the 35-byte read starting at A's counter.
const READ_35: [u8; 35] = [
    0x3E, 0x0C, 0x00, 0xF9, 0xFF, 0x03, 0x00, 0x05, 0x00, 0xFE, 0xFF, 0xE9, 0x03, 0xD0, 0x09, 0x00,
    0xB6, 0x3E, 0x3F, 0x0B, 0x00, 0xFA, 0xFF, 0x02, 0x00, 0x04, 0x00, 0xFF, 0xFF, 0xE8, 0x03, 0xD0,
    0x09, 0x40, 0x77,
];

fn sum(bytes: &[u8]) -> u8 {
    bytes.iter().fold(0u8, |a, &b| a.wrapping_add(b))
}

fn decode_all(cfg: &Config, bytes: &[u8]) -> Vec<RawFrame> {
    let mut dec = Decoder::new(cfg).unwrap();
    let mut out = Vec::new();
    dec.feed(bytes, |item| out.push(item.unwrap().raw));
    out
}

#[test]
fn val_worked_example_plain_frame_encodes_byte_exact() {
    let raw = RawFrame {
        counter: 5,
        gyro: [100, -50, 0],
        accel: [0, 0, 1000],
        temperature: 2500,
        status: 0,
    };
    assert_eq!(raw.encode(THESIS_START, ByteOrder::LittleEndian), PLAIN_3E);
    assert_eq!(
        raw.encode(LM_SERIES_START, ByteOrder::LittleEndian),
        PLAIN_2A
    );
    assert_eq!(sum(&PLAIN_3E), 0);
    assert_eq!(sum(&PLAIN_2A), 0);
}

#[test]
fn val_worked_example_plain_frame_decodes_to_si() {
    // Two copies (counters 5, 6) so the decoder can confirm lock.
    let mut second = PLAIN_3E;
    second[1] = 0x06;
    second[17] = 0xD3; // one more in the counter, one less in the checksum
    let mut stream = PLAIN_3E.to_vec();
    stream.extend_from_slice(&second);
    let mut dec = Decoder::new(&Config::default()).unwrap();
    let mut samples = Vec::new();
    dec.feed(&stream, |item| samples.push(item.unwrap()));
    assert_eq!(samples.len(), 2);
    let s = samples[0];
    assert_eq!(s.counter(), 5);
    // README, "Worked examples": gyro X = 100 → 1.00 °/s; gyro Y = −50 → −0.50 °/s;
    // accel Z = 1000 → 1.000 g; temperature 2500 → 25.00 °C. Tolerance: one ulp-scale rounding of the products.
    let deg = std::f64::consts::PI / 180.0;
    assert!((s.rate_body_rps[0] - 1.00 * deg).abs() < 1e-12);
    assert!((s.rate_body_rps[1] + 0.50 * deg).abs() < 1e-12);
    assert!(s.rate_body_rps[2].abs() < 1e-15);
    // The wire's +1000 counts on z are the thesis eq 5.1 reading (+1 g at rest, `−f`); the
    // decoder reports the specific force, −1 g on z (same bytes, same tolerance).
    assert_eq!(s.raw.accel, [0, 0, 1000]);
    assert!((s.accel_body_mps2[2] + 9.80665).abs() < 1e-12);
    assert!((s.temperature_c - 25.00).abs() < 1e-12);

    // Same payload with the 0x2A header needs only the start byte configured.
    let cfg = Config {
        start_byte: LM_SERIES_START,
        ..Config::default()
    };
    let mut second = PLAIN_2A;
    second[1] = 0x06;
    second[17] = 0xE7;
    let mut stream = PLAIN_2A.to_vec();
    stream.extend_from_slice(&second);
    let frames = decode_all(&cfg, &stream);
    assert_eq!(frames.len(), 2);
    assert_eq!(frames[0].gyro, [100, -50, 0]);
    assert_eq!(frames[0].accel, [0, 0, 1000]);
}

#[test]
fn val_worked_example_alias_frames_sum_to_zero() {
    assert_eq!(sum(&FRAME_A), 0);
    assert_eq!(sum(&FRAME_B), 0);
    // The 35-byte read is A's bytes 1..17 followed by all of B.
    assert_eq!(&READ_35[..17], &FRAME_A[1..]);
    assert_eq!(&READ_35[17..], &FRAME_B[..]);
    // The +1 alias: bytes 1..18 (1-based) start with 0x3E and sum to 0.
    assert_eq!(READ_35[0], THESIS_START);
    assert_eq!(sum(&READ_35[..18]), 0);
    assert_eq!(READ_35[17], THESIS_START); // byte 18
    assert_eq!(READ_35[18], 0x3F); // byte 19
}

#[test]
fn val_worked_example_thesis_exception_finds_byte_18() {
    assert_eq!(READ_35.len(), THESIS_WINDOW);
    // The exception rule picks 1-based byte 18, i.e. offset 17.
    assert_eq!(find_packet(&READ_35, THESIS_START), Some(17));
    let mut thesis = ThesisWindowDecoder::new(THESIS_START);
    let mut got = None;
    for &b in &READ_35 {
        if let Some(p) = thesis.push(b) {
            got = Some(p);
        }
    }
    assert_eq!(got, Some(FRAME_B));
}

#[test]
fn val_worked_example_decoder_rejects_alias_in_the_35_byte_read() {
    // Feed the read followed by one more frame (counter 0x40) so B can be confirmed.
    let mut next = FRAME_B;
    next[1] = 0x40;
    next[17] = 0x76;
    let mut stream = READ_35.to_vec();
    stream.extend_from_slice(&next);
    let mut dec = Decoder::new(&Config::default()).unwrap();
    let mut frames = Vec::new();
    dec.feed(&stream, |item| frames.push(item.unwrap().raw));
    assert_eq!(frames.len(), 2);
    assert_eq!(frames[0].counter, 0x3F);
    assert_eq!(frames[0].gyro, [11, -6, 2]);
    assert_eq!(frames[1].counter, 0x40);
    assert_eq!(dec.stats().candidates_rejected, 1, "the alias at byte 1");
}

#[test]
fn val_worked_example_thesis_accepts_alias_after_pps_reset() {
    // Frame B with its counter reset to 0 by the 1 pps input (README, "Sources"); checksum
    // adjusted by hand: 0x77 + 0x3F = 0xB6.
    const FRAME_B_RESET: [u8; 18] = [
        0x3E, 0x00, 0x0B, 0x00, 0xFA, 0xFF, 0x02, 0x00, 0x04, 0x00, 0xFF, 0xFF, 0xE8, 0x03, 0xD0,
        0x09, 0x40, 0xB6,
    ];
    const FRAME_C: [u8; 18] = [
        0x3E, 0x01, 0x0B, 0x00, 0xFA, 0xFF, 0x02, 0x00, 0x04, 0x00, 0xFF, 0xFF, 0xE8, 0x03, 0xD0,
        0x09, 0x40, 0xB5,
    ];
    assert_eq!(sum(&FRAME_B_RESET), 0);
    assert_eq!(sum(&FRAME_C), 0);
    let mut window = [0u8; 35];
    window[..17].copy_from_slice(&FRAME_A[1..]);
    window[17..].copy_from_slice(&FRAME_B_RESET);
    // The thesis takes the misaligned window at byte 1: its "counter" is A's first gyro byte.
    assert_eq!(find_packet(&window, THESIS_START), Some(0));
    assert_eq!(window[1], 0x0C);

    let mut stream = window.to_vec();
    stream.extend_from_slice(&FRAME_C);
    let frames = decode_all(&Config::default(), &stream);
    let counters: Vec<u8> = frames.iter().map(|f| f.counter).collect();
    assert_eq!(counters, [0x00, 0x01]);
    assert_eq!(frames[0].gyro, [11, -6, 2]);
}

#[test]
fn val_worked_example_sum_rule_alone_takes_the_alias() {
    // Without the thesis's exception, "a 62 starts a packet iff the 18-byte sum is divisible
    // by 256" (thesis ch. 5 sec. 1.2; also the 2012 AHRS guide's GLAMR parser, steps A–E)
    // picks byte 1 of the 35-byte read: the +1 alias. This is why the thesis needed the exception.
    let first = (0..18).find(|&i| READ_35[i] == THESIS_START && sum(&READ_35[i..i + 18]) == 0);
    assert_eq!(first, Some(0));
}
