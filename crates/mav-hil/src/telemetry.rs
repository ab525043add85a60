//! Ground-station telemetry: the flight computer's state as MAVLink 2 messages over UDP, so
//! that QGroundControl or MAVProxy can watch a flight (the runner's or a software-in-the-loop
//! one). Beyond the thesis, whose loop had no ground station.
//!
//! ```text
//! every step, each message whose period has passed since it was last sent goes out, from
//! the step's output (the estimate, not the truth: what a ground station of a real airframe
//! sees):
//!   HEARTBEAT           1 Hz   fixed wing, generic autopilot; custom_mode = the schedule's
//!                              mode index; system_status STANDBY (ALIGNING), ACTIVE
//!                              (ENGAGED), EMERGENCY (FAILSAFE)
//!   ATTITUDE           10 Hz   roll, pitch, yaw (rad), body rates (rad/s)
//!   LOCAL_POSITION_NED  5 Hz   x north, y east (GNSS; 0 before the first fix), z = −altitude,
//!                              velocities from successive positions and the climb rate
//!   VFR_HUD             5 Hz   airspeed, ground speed, heading (deg, 0-359), throttle (% of
//!                              the thrust limit), altitude, climb
//!   SYS_STATUS          1 Hz   gyro, accelerometer, barometer, pitot, GNSS present and
//!                              healthy; drop_rate_comm = checksum failures per 10 000
//!                              frames; errors_comm = frames missed; errors_count1..4 = IMU
//!                              samples rejected, accelerometer updates gated, air-data
//!                              readings rejected, failsafes
//! ```
//!
//! Time stamps (`time_boot_ms`) are the flight computer's step times. A send that fails (no
//! listener is fine: UDP) is counted, never fatal: telemetry must not stop a flight. The
//! encoding needs the `mavlink` cargo feature (the `mavlink` crate, Rust 1.88); without it,
//! [`Telemetry::new`] says so.

use std::net::SocketAddr;

use crate::io::ComputerIo;
use mav_fcs::Output;

/// Message rates, Hz (0 switches a message off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TelemetryRates {
    /// HEARTBEAT.
    pub heartbeat_hz: f64,
    /// ATTITUDE.
    pub attitude_hz: f64,
    /// LOCAL_POSITION_NED.
    pub position_hz: f64,
    /// VFR_HUD.
    pub hud_hz: f64,
    /// SYS_STATUS.
    pub status_hz: f64,
}

impl Default for TelemetryRates {
    /// 1, 10, 5, 5 and 1 Hz (what a ground station's map and instruments need).
    fn default() -> Self {
        Self {
            heartbeat_hz: 1.0,
            attitude_hz: 10.0,
            position_hz: 5.0,
            hud_hz: 5.0,
            status_hz: 1.0,
        }
    }
}

/// Where and how often to send.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TelemetryConfig {
    /// The ground station's UDP address (QGroundControl listens on 127.0.0.1:14550).
    pub address: SocketAddr,
    /// Our MAVLink system id.
    pub system_id: u8,
    /// Our MAVLink component id (1: the autopilot).
    pub component_id: u8,
    /// Message rates.
    pub rates: TelemetryRates,
}

impl Default for TelemetryConfig {
    fn default() -> Self {
        Self {
            address: SocketAddr::from(([127, 0, 0, 1], 14550)),
            system_id: 1,
            component_id: 1,
            rates: TelemetryRates::default(),
        }
    }
}

/// What can go wrong setting telemetry up.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TelemetryError {
    /// This build has no MAVLink encoder.
    #[error(
        "telemetry needs the `mavlink` cargo feature (build with `--features mavlink`; it needs Rust 1.88)"
    )]
    NotBuilt,
    /// A message rate that is negative, not finite, or above the control rate.
    #[error(
        "telemetry rate {name} must be 0 (off) to {max_hz} Hz (the control rate), got {value} Hz"
    )]
    Rate {
        /// Which message.
        name: &'static str,
        /// The rate given, Hz.
        value: f64,
        /// The control rate, Hz.
        max_hz: f64,
    },
    /// The UDP socket could not be opened.
    #[error("telemetry socket for {address}: {source}")]
    Socket {
        /// The ground station's address.
        address: SocketAddr,
        /// The error.
        source: std::io::Error,
    },
}

const MESSAGES: usize = 5;

/// The telemetry sender; see the [module docs](self).
#[derive(Debug)]
#[cfg_attr(not(feature = "mavlink"), allow(dead_code))]
pub struct Telemetry {
    config: TelemetryConfig,
    #[cfg(feature = "mavlink")]
    socket: std::net::UdpSocket,
    /// Periods, s (infinite: off).
    period_s: [f64; MESSAGES],
    /// When each message is next due, s (`None`: at the first step).
    due_s: [Option<f64>; MESSAGES],
    sequence: u8,
    last_position: Option<(f64, [f64; 2])>,
    sent: u64,
    failed: u64,
}

impl Telemetry {
    /// A sender to `config.address` for a computer stepping at `control_rate_hz`.
    ///
    /// # Errors
    /// [`TelemetryError::NotBuilt`] without the `mavlink` feature; [`TelemetryError::Rate`];
    /// [`TelemetryError::Socket`].
    pub fn new(config: &TelemetryConfig, control_rate_hz: f64) -> Result<Self, TelemetryError> {
        let r = config.rates;
        let mut period_s = [f64::INFINITY; MESSAGES];
        for (slot, (name, value)) in period_s.iter_mut().zip([
            ("heartbeat_hz", r.heartbeat_hz),
            ("attitude_hz", r.attitude_hz),
            ("position_hz", r.position_hz),
            ("hud_hz", r.hud_hz),
            ("status_hz", r.status_hz),
        ]) {
            if !(value.is_finite() && (0.0..=control_rate_hz).contains(&value)) {
                return Err(TelemetryError::Rate {
                    name,
                    value,
                    max_hz: control_rate_hz,
                });
            }
            if value > 0.0 {
                *slot = 1.0 / value;
            }
        }
        #[cfg(not(feature = "mavlink"))]
        let built = Err(TelemetryError::NotBuilt);
        #[cfg(feature = "mavlink")]
        let built = Ok(Self {
            config: *config,
            socket: open(config.address)?,
            period_s,
            due_s: [None; MESSAGES],
            sequence: 0,
            last_position: None,
            sent: 0,
            failed: 0,
        });
        built
    }

    /// Datagrams sent.
    #[must_use]
    pub fn sent(&self) -> u64 {
        self.sent
    }

    /// Datagrams that could not be sent.
    #[must_use]
    pub fn failed(&self) -> u64 {
        self.failed
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &TelemetryConfig {
        &self.config
    }

    /// Sends the messages due at this step of `io`'s computer. Allocates nothing.
    pub fn update<M: Copy + PartialEq + core::fmt::Debug>(
        &mut self,
        output: &Output<M>,
        io: &ComputerIo<M>,
    ) {
        let t = output.t_s;
        // a period is "passed" to a microsecond: step times are sums of periods
        let slack = 1e-6;
        let mut due = [false; MESSAGES];
        for ((d, next), period) in due.iter_mut().zip(&mut self.due_s).zip(self.period_s) {
            if period.is_finite() && next.is_none_or(|n| t >= n - slack) {
                *d = true;
                // the next one period after this one's slot (no drift with the steps)
                *next = Some(next.map_or(t, |n| n.max(t - period)) + period);
            }
        }
        #[cfg(feature = "mavlink")]
        encode::send(self, output, io, due);
        #[cfg(not(feature = "mavlink"))]
        let _ = (io, due);
    }
}

#[cfg(feature = "mavlink")]
fn open(address: SocketAddr) -> Result<std::net::UdpSocket, TelemetryError> {
    let any: SocketAddr = if address.is_ipv4() {
        SocketAddr::from(([0, 0, 0, 0], 0))
    } else {
        SocketAddr::from(([0u16; 8], 0))
    };
    let socket = std::net::UdpSocket::bind(any)
        .and_then(|s| s.set_nonblocking(true).map(|()| s))
        .map_err(|source| TelemetryError::Socket { address, source })?;
    Ok(socket)
}

#[cfg(feature = "mavlink")]
mod encode {
    use super::Telemetry;
    use crate::io::ComputerIo;
    use mav_fcs::{Output, Status};
    use mavlink::dialects::common::{
        ATTITUDE_DATA, HEARTBEAT_DATA, LOCAL_POSITION_NED_DATA, MavAutopilot, MavMessage,
        MavModeFlag, MavState, MavSysStatusSensor, MavType, SYS_STATUS_DATA, VFR_HUD_DATA,
    };

    /// The largest MAVLink 2 frame (unsigned): 10 header + 255 payload + 2 checksum bytes.
    const MAX_FRAME: usize = 280;

    fn ms(t_s: f64) -> u32 {
        // saturating: a flight of 49 days wraps a real autopilot's counter too
        (t_s.max(0.0) * 1e3).round().min(f64::from(u32::MAX)) as u32
    }

    fn sat_u16(x: u64) -> u16 {
        u16::try_from(x).unwrap_or(u16::MAX)
    }

    pub(super) fn send<M: Copy + PartialEq + core::fmt::Debug>(
        tm: &mut Telemetry,
        out: &Output<M>,
        io: &ComputerIo<M>,
        due: [bool; super::MESSAGES],
    ) {
        let e = &out.estimate;
        let t = out.t_s;
        let fcs = io.computer();
        let time_boot_ms = ms(t);
        // velocities from successive positions (the estimate has none of its own)
        let ne = e.position_ne_m.unwrap_or([0.0, 0.0]);
        let v_ne = match tm.last_position {
            Some((t0, p0)) if t > t0 => [(ne[0] - p0[0]) / (t - t0), (ne[1] - p0[1]) / (t - t0)],
            _ => [0.0, 0.0],
        };
        let finite32 = |x: f64| if x.is_finite() { x as f32 } else { 0.0 };
        if due[0] {
            let mode = fcs
                .scheduler()
                .modes()
                .iter()
                .position(|m| m.id == out.mode)
                .unwrap_or(0);
            let (state, flags) = match out.status {
                Status::Aligning => (MavState::MAV_STATE_STANDBY, MavModeFlag::empty()),
                Status::Engaged => (
                    MavState::MAV_STATE_ACTIVE,
                    MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED
                        | MavModeFlag::MAV_MODE_FLAG_STABILIZE_ENABLED
                        | MavModeFlag::MAV_MODE_FLAG_AUTO_ENABLED,
                ),
                Status::Failsafe(_) => (
                    MavState::MAV_STATE_EMERGENCY,
                    MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED,
                ),
            };
            datagram(
                tm,
                &MavMessage::HEARTBEAT(HEARTBEAT_DATA {
                    custom_mode: u32::try_from(mode).unwrap_or(u32::MAX),
                    mavtype: MavType::MAV_TYPE_FIXED_WING,
                    autopilot: MavAutopilot::MAV_AUTOPILOT_GENERIC,
                    base_mode: flags | MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                    system_status: state,
                    mavlink_version: 3,
                }),
            );
        }
        if due[1] {
            let [p, q, r] = e.body_rate_rps;
            datagram(
                tm,
                &MavMessage::ATTITUDE(ATTITUDE_DATA {
                    time_boot_ms,
                    roll: finite32(e.roll_rad),
                    pitch: finite32(e.pitch_rad),
                    yaw: finite32(e.heading_rad),
                    rollspeed: finite32(p),
                    pitchspeed: finite32(q),
                    yawspeed: finite32(r),
                }),
            );
        }
        if due[2] {
            datagram(
                tm,
                &MavMessage::LOCAL_POSITION_NED(LOCAL_POSITION_NED_DATA {
                    time_boot_ms,
                    x: finite32(ne[0]),
                    y: finite32(ne[1]),
                    z: finite32(-e.altitude_m),
                    vx: finite32(v_ne[0]),
                    vy: finite32(v_ne[1]),
                    vz: finite32(-e.climb_rate_mps),
                }),
            );
        }
        if due[3] {
            let heading_deg = e.heading_rad.to_degrees().rem_euclid(360.0);
            let thrust_max = fcs.scheduler().autopilot().limits().thrust.hi();
            let throttle = if thrust_max > 0.0 {
                (100.0 * out.commands.thrust_n / thrust_max).clamp(0.0, 100.0)
            } else {
                0.0
            };
            datagram(
                tm,
                &MavMessage::VFR_HUD(VFR_HUD_DATA {
                    airspeed: finite32(e.airspeed_mps),
                    groundspeed: finite32(v_ne[0].hypot(v_ne[1])),
                    heading: if heading_deg.is_finite() {
                        heading_deg as i16 % 360
                    } else {
                        0
                    },
                    throttle: throttle.round() as u16,
                    alt: finite32(e.altitude_m),
                    climb: finite32(e.climb_rate_mps),
                }),
            );
        }
        if due[4] {
            let c = fcs.counters();
            let d = io.decoder_stats();
            let sensors = MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_GYRO
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_3D_ACCEL
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_DIFFERENTIAL_PRESSURE
                | MavSysStatusSensor::MAV_SYS_STATUS_SENSOR_GPS;
            let healthy = match out.status {
                Status::Failsafe(_) => MavSysStatusSensor::empty(),
                _ => sensors,
            };
            let attempts = d.frames + d.checksum_failures;
            let drop_rate = (10_000 * d.checksum_failures)
                .checked_div(attempts)
                .map_or(0, |r| r.min(10_000));
            datagram(
                tm,
                &MavMessage::SYS_STATUS(SYS_STATUS_DATA {
                    onboard_control_sensors_present: sensors,
                    onboard_control_sensors_enabled: sensors,
                    onboard_control_sensors_health: healthy,
                    drop_rate_comm: sat_u16(drop_rate),
                    errors_comm: sat_u16(d.frames_missed),
                    errors_count1: sat_u16(c.non_finite + c.out_of_range + c.stale + c.stuck),
                    errors_count2: sat_u16(c.accel_gated),
                    errors_count3: sat_u16(c.baro_rejected + c.airspeed_rejected + c.gnss_rejected),
                    errors_count4: sat_u16(c.failsafes),
                    voltage_battery: u16::MAX,
                    current_battery: -1,
                    battery_remaining: -1,
                    ..SYS_STATUS_DATA::default()
                }),
            );
        }
        if e.position_ne_m.is_some() {
            tm.last_position = Some((t, ne));
        }
    }

    fn datagram(tm: &mut Telemetry, msg: &MavMessage) {
        let header = mavlink::MavHeader {
            system_id: u32::from(tm.config.system_id),
            component_id: tm.config.component_id,
            sequence: tm.sequence,
        };
        tm.sequence = tm.sequence.wrapping_add(1);
        let mut buf = [0u8; MAX_FRAME];
        let mut w = &mut buf[..];
        let sent = mavlink::write_v2_msg(&mut w, header, msg)
            .ok()
            .and_then(|n| tm.socket.send_to(&buf[..n], tm.config.address).ok());
        match sent {
            Some(_) => tm.sent += 1,
            None => tm.failed += 1,
        }
    }
}

#[cfg(all(test, not(feature = "mavlink")))]
mod tests {
    use super::*;

    /// Without the feature, asking for telemetry is an error that names the flag (run with
    /// `cargo test -p mav-hil`: the workspace's test build turns the feature on).
    #[test]
    fn bad_input_telemetry_without_the_feature() {
        let e = Telemetry::new(&TelemetryConfig::default(), 100.0).unwrap_err();
        assert!(matches!(e, TelemetryError::NotBuilt));
        assert!(e.to_string().contains("--features mavlink"), "{e}");
    }
}
