//! Bugs found by the `landmark10_decoder` fuzz target (`fuzz/` at the workspace root), each
//! with the minimised input inline.

use mav_hal_landmark10::{AccelSign, Config, Decoder, Encoder, Lm10Error, Lm10Sample};

/// Two valid frames (counters 2 and 3, accel z = +1000 counts), the stream part of the
/// minimised fuzz input `cccc3e02…4074` (its first two bytes chose the configuration).
const TWO_FRAMES: [u8; 36] = [
    0x3e, 0x02, 0x73, 0x00, 0x86, 0xfb, 0x31, 0x0b, 0xe1, 0xff, 0x0a, 0x00, 0xe8, 0x03, 0xc4, 0x09,
    0x40, 0xae, 0x3e, 0x03, 0xac, 0x00, 0x86, 0xfb, 0x31, 0x0b, 0xe1, 0xff, 0x0a, 0x00, 0xe8, 0x03,
    0xc4, 0x09, 0x40, 0x74,
];

fn decode(cfg: &Config) -> Vec<Lm10Sample> {
    let mut dec = Decoder::new(cfg).unwrap();
    let mut out = Vec::new();
    dec.feed(&TWO_FRAMES, |r| out.push(r.unwrap()));
    out
}

fn all_finite(s: &Lm10Sample) -> bool {
    s.rate_body_rps
        .iter()
        .chain(&s.accel_body_mps2)
        .chain([&s.temperature_c])
        .all(|v| v.is_finite())
}

/// `Config::validate` accepted any finite positive LSB, so `accel_lsb_g = f64::MAX` passed:
/// `accel_lsb_g * g_mps2` overflowed to infinity and the identity mounting's `0 * inf` made
/// every decoded acceleration NaN, from checksum-valid frames. Now a scale whose SI value per
/// count overflows at full scale, or underflows to zero or a subnormal
/// (`gyro_lsb_dps = 5e-324` read every rate as 0), is refused.
#[test]
fn regress_fuzz_scale_factor_overflow_decoded_nan() {
    let nan_maker = Config {
        accel_lsb_g: f64::MAX,
        accel_sign: AccelSign::SpecificForce,
        ..Config::default()
    };
    match Decoder::new(&nan_maker) {
        Err(e @ Lm10Error::UnrepresentableScale { name, value, .. }) => {
            assert_eq!((name, value), ("accel_lsb_g", f64::MAX));
            assert!(e.to_string().contains("accel_lsb_g"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    assert!(Encoder::new(&nan_maker).is_err());
    for (cfg, name) in [
        (
            Config {
                gyro_lsb_dps: 5e-324,
                ..Config::default()
            },
            "gyro_lsb_dps",
        ),
        (
            Config {
                gyro_lsb_dps: 1e307,
                ..Config::default()
            },
            "gyro_lsb_dps",
        ),
        (
            Config {
                temperature_lsb_c: 5e-324,
                ..Config::default()
            },
            "temperature_lsb_c",
        ),
        (
            Config {
                accel_lsb_g: 1e-3,
                g_mps2: 1e307,
                ..Config::default()
            },
            "accel_lsb_g",
        ),
    ] {
        assert!(
            matches!(Decoder::new(&cfg), Err(Lm10Error::UnrepresentableScale { name: n, .. }) if n == name),
            "{cfg:?}"
        );
    }
    // Large scales that stay representable are still accepted, and decode finite samples:
    // 1e300 g per count is 9.8e300 m/s^2, and 32768 counts of it 3.2e305.
    let big = Config {
        accel_lsb_g: 1e300,
        gyro_lsb_dps: 1e300,
        temperature_lsb_c: 1e300,
        ..Config::default()
    };
    let samples = decode(&big);
    assert_eq!(samples.len(), 2);
    assert!(samples.iter().all(all_finite), "{samples:?}");
    assert_eq!(samples[0].accel_body_mps2[2], -1000.0 * (1e300 * 9.80665));
}
