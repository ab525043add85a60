//! Ground-station telemetry from a software-in-the-loop flight: the MAVLink 2 datagrams are
//! received on loopback, parsed with the `mavlink` crate (an implementation independent of
//! the sender's message layout: it checks the frame, the CRC and the dialect's field order),
//! and checked against the flight's own record. docs/hardware-loop.md ("Telemetry").

use std::net::UdpSocket;

use mav_dynamics::simulation::SimOptions;
use mav_hil::{TelemetryConfig, TelemetryError, TelemetryRates};
use mav_sim::flights::{CombinedProfile, Laws, thesis_aircraft};
use mav_sim::sitl::{SitlOptions, fly_sitl};
use mavlink::dialects::common::{MavMessage, MavModeFlag, MavState, MavType};
use mavlink::{MavlinkReader, MavlinkVersion};

/// 10 s of the combined profile (the climb from 100 m) with telemetry at the default rates:
/// every message arrives at its rate, parses, and carries the flight computer's estimate of
/// that step (bit for bit at f32) and, through it, the true attitude and position (within
/// the estimator's and the GNSS's errors).
#[test]
fn req_telemetry_datagrams_parse_and_match_the_flight() {
    let rx = UdpSocket::bind("127.0.0.1:0").unwrap();
    let address = rx.local_addr().unwrap();
    // received while the flight runs: the socket's buffer holds about 250 datagrams
    rx.set_read_timeout(Some(std::time::Duration::from_millis(300)))
        .unwrap();
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let receiver = {
        let done = std::sync::Arc::clone(&done);
        std::thread::spawn(move || {
            let mut datagrams = Vec::new();
            let mut buf = [0u8; 512];
            loop {
                match rx.recv(&mut buf) {
                    Ok(n) => datagrams.push(buf[..n].to_vec()),
                    Err(_) if done.load(std::sync::atomic::Ordering::SeqCst) => break,
                    Err(_) => {}
                }
            }
            datagrams
        })
    };
    let aircraft = thesis_aircraft();
    let p = CombinedProfile::new(&aircraft).unwrap();
    let sitl = SitlOptions {
        telemetry: Some(TelemetryConfig {
            address,
            system_id: 7,
            ..TelemetryConfig::default()
        }),
        ..SitlOptions::default()
    };
    // 10 s: 220 datagrams, within the receiving socket's buffer even if the receiver thread is
    // starved (the SITL sends at the flight's pace, ~50x real time)
    let seconds = 10.0;
    let f = fly_sitl(
        &aircraft,
        &p.start,
        p.modes,
        CombinedProfile::FIRST,
        CombinedProfile::LAST,
        &SimOptions {
            duration_s: seconds,
            physics_dt_s: 0.01,
            ..Default::default()
        },
        &Laws::THESIS,
        &sitl,
    )
    .unwrap();
    done.store(true, std::sync::atomic::Ordering::SeqCst);
    let datagrams = receiver.join().unwrap();
    let mut messages = Vec::new();
    let mut sequences = Vec::new();
    for d in &datagrams {
        let mut r = MavlinkReader::new(&d[..]);
        let (header, msg) = r
            .read_message::<MavMessage>(MavlinkVersion::V2)
            .unwrap_or_else(|e| panic!("datagram {d:02X?}: {e}"));
        assert_eq!((header.system_id, header.component_id), (7, 1));
        sequences.push(header.sequence);
        messages.push(msg);
    }
    // one datagram per message, none lost on loopback, the sequence counting up
    for w in sequences.windows(2) {
        assert_eq!(w[1], w[0].wrapping_add(1));
    }
    let count = |pred: fn(&MavMessage) -> bool| messages.iter().filter(|m| pred(m)).count();
    // rates: 1, 10, 5, 5, 1 Hz over 10 s, the first at t = 0 (one more or less at the ends)
    let expect = |n: usize, hz: f64| (n as f64 - hz * seconds).abs() <= 1.0;
    let heartbeats = count(|m| matches!(m, MavMessage::HEARTBEAT(_)));
    let attitudes = count(|m| matches!(m, MavMessage::ATTITUDE(_)));
    let positions = count(|m| matches!(m, MavMessage::LOCAL_POSITION_NED(_)));
    let huds = count(|m| matches!(m, MavMessage::VFR_HUD(_)));
    let statuses = count(|m| matches!(m, MavMessage::SYS_STATUS(_)));
    println!(
        "{heartbeats} HEARTBEAT, {attitudes} ATTITUDE, {positions} LOCAL_POSITION_NED, {huds} VFR_HUD, {statuses} SYS_STATUS"
    );
    assert!(expect(heartbeats, 1.0), "{heartbeats} heartbeats");
    assert!(expect(attitudes, 10.0), "{attitudes} attitudes");
    assert!(expect(positions, 5.0), "{positions} positions");
    assert!(expect(huds, 5.0), "{huds} VFR_HUD");
    assert!(expect(statuses, 1.0), "{statuses} SYS_STATUS");
    let at = |ms: u32| {
        f.samples
            .iter()
            .find(|s| (s.t_s * 1e3).round() as u32 == ms)
            .unwrap_or_else(|| panic!("no sample at {ms} ms"))
    };
    let truth = |ms: u32| {
        f.flight
            .recording
            .samples
            .iter()
            .find(|s| (s.t_s * 1e3).round() as u32 == ms)
            .unwrap_or_else(|| panic!("no true state at {ms} ms"))
    };
    let mut checked = [0usize; 2];
    for m in &messages {
        match m {
            MavMessage::ATTITUDE(a) => {
                let s = at(a.time_boot_ms);
                let e = s.estimated_euler_rad;
                // the estimate of that very step, to f32 rounding
                assert_eq!(
                    [a.roll, a.pitch, a.yaw],
                    [e[0] as f32, e[1] as f32, e[2] as f32]
                );
                if s.t_s >= 2.0 {
                    // and the true attitude within the estimator's error (its RMS is
                    // 0.6-1.0 deg on this profile, docs/flights.md; 3 deg is 3 sigma)
                    let tr = s.true_euler_rad;
                    for (got, want) in [a.roll, a.pitch].iter().zip(tr) {
                        assert!((f64::from(*got) - want).abs() < 3f64.to_radians());
                    }
                    checked[0] += 1;
                }
            }
            MavMessage::LOCAL_POSITION_NED(l) => {
                let s = at(l.time_boot_ms);
                assert_eq!(l.z, -(s.altitude_m[1] as f32));
                if s.t_s >= 2.0 {
                    let p = truth(l.time_boot_ms).state.position_ned;
                    // GNSS-aided: within a few of its 1.5 m sigma (our GNSS model's default)
                    assert!(
                        (f64::from(l.x) - p.north()).abs() < 6.0,
                        "{} vs {}",
                        l.x,
                        p.north()
                    );
                    assert!(
                        (f64::from(l.y) - p.east()).abs() < 6.0,
                        "{} vs {}",
                        l.y,
                        p.east()
                    );
                    // the barometric altitude within 2 m of the truth
                    assert!((f64::from(-l.z) - s.altitude_m[0]).abs() < 2.0);
                    checked[1] += 1;
                }
            }
            MavMessage::HEARTBEAT(h) => {
                assert_eq!(h.mavtype, MavType::MAV_TYPE_FIXED_WING);
                assert!(
                    h.base_mode
                        .contains(MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)
                );
                assert!(matches!(
                    h.system_status,
                    MavState::MAV_STATE_ACTIVE | MavState::MAV_STATE_STANDBY
                ));
            }
            MavMessage::VFR_HUD(v) => {
                // near the 15 m/s cruise, heading north (0-359 deg)
                assert!((10.0..20.0).contains(&v.airspeed), "{}", v.airspeed);
                assert!((0..360).contains(&v.heading));
            }
            _ => {}
        }
    }
    // every message from 2 s on was checked: 80 attitudes, 40 positions
    assert!(checked[0] >= 79 && checked[1] >= 39, "{checked:?}");
}

/// Rates outside 0 to the control rate are refused with the field and the value.
#[test]
fn bad_input_telemetry_rates() {
    for (rates, name, value) in [
        (
            TelemetryRates {
                attitude_hz: 200.0,
                ..TelemetryRates::default()
            },
            "attitude_hz",
            200.0,
        ),
        (
            TelemetryRates {
                heartbeat_hz: -1.0,
                ..TelemetryRates::default()
            },
            "heartbeat_hz",
            -1.0,
        ),
    ] {
        let c = TelemetryConfig {
            rates,
            ..TelemetryConfig::default()
        };
        match mav_hil::Telemetry::new(&c, 100.0) {
            Err(TelemetryError::Rate {
                name: n, value: v, ..
            }) => assert_eq!((n, v), (name, value)),
            other => panic!("{other:?}"),
        }
    }
}
