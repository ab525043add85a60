//! The thesis's hardware-in-the-loop pitch tests (ch.5 sec.3, Figs 5.12-5.15) on the real
//! driver path in real time: the pitch PID of ch.4 sec.7.1 in the flight computer, LandMark 10
//! bytes in and servo-board bytes out over pseudo-terminals, the plant emulator at the other
//! end (`mav::sim::pitch_test`, the example `hil_pitch_test`). docs/hardware-loop.md ("The
//! thesis's HIL pitch tests") gives the numbers.

use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

use mav::control::thesis::PITCH_GAINS;
use mav::hil::ComputerIo;
use mav::sim::flights::{Laws, profile_trims, thesis_aircraft};
use mav::sim::pitch_test::{
    PitchSample, PitchTest, PitchTestMode, PitchTestResult, analyse, setup,
};
use mav::sim::pty::{PtyOptions, fly_on_ptys};
use mav::sim::sitl::{SitlOptions, flight_computer};

/// One real-time flight at a time (two threads each, on a 2-core machine).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Flies `test` (on the table at 90 deg pitch, or in level cruise) and analyses it. A real-time
/// loop on a shared machine can be starved long enough for the computer's IMU-silence rule
/// (30 ms) to trip: such a flight is flown once more, and the reason printed.
fn fly(test: &PitchTest, table: bool) -> (PitchTestResult, Vec<PitchSample>) {
    let _serial = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let aircraft = thesis_aircraft();
    let level = profile_trims(&aircraft, 100.0).unwrap().level;
    let mut sitl = SitlOptions::default();
    sitl.fcs.failsafe.surfaces = level.controls.surfaces;
    sitl.fcs.failsafe.thrust_n = level.controls.thrust_n;
    let (bench, modes) = setup(test, &level, table, aircraft.gravity_mps2()).unwrap();
    let options = PtyOptions::new(test.duration_s() + 1.0, bench, sitl.clone());
    let mut last = String::new();
    for attempt in 1..=2 {
        let fcs = flight_computer(&modes, PitchTestMode::Hold, &Laws::THESIS, &sitl.fcs).unwrap();
        let mut io = ComputerIo::new(fcs, &sitl.lm10).unwrap();
        let mut samples = Vec::with_capacity(2000);
        let flight = fly_on_ptys(
            &aircraft,
            &mut io,
            &options,
            &AtomicBool::new(false),
            |_, _| {},
            |step, _| {
                if samples.len() < samples.capacity() {
                    samples.push(PitchSample::of(&step.output));
                }
            },
        )
        .unwrap();
        println!("attempt {attempt}: runner: {}", flight.summary);
        match analyse(&samples) {
            Ok(r) => return (r, samples),
            Err(e) => {
                let starved = flight
                    .summary
                    .failsafe
                    .as_deref()
                    .is_some_and(|f| f.contains("IMU silent"));
                assert!(starved, "{e}");
                last = e.to_string();
            }
        }
    }
    panic!("starved twice: {last}");
}

/// Fig 5.12: the 0.5 rad sinusoidal command in level cruise gave about 0.3 rad of pitch and
/// about 0.02 rad of delta_HT in the thesis's simulation. Ours: 0.35 rad and 0.044 rad at the
/// 4 s period (the thesis does not give its period; from 2 to 8 s ours stay within 0.23-0.36
/// rad and 0.041-0.049 rad, docs/hardware-loop.md). Asserted: the same size, within a factor
/// of 2 on the pitch and of 3 on delta_HT — the thesis's numbers are read off its figure
/// ("about"), and its delta_HT, half ours at every period tried, comes from a loop whose
/// estimator, servo and model differ from ours.
#[test]
fn val_thesis_hil_pitch_test_in_cruise() {
    let (r, _) = fly(&PitchTest::THESIS_SIMULATION, false);
    println!("sine: {:?}\nstep: {:?}", r.sine, r.step);
    // thesis ch.5 sec.3, Fig 5.12 (printed in the text): about 0.3 rad, about 0.02 rad
    let (pitch, delta) = (0.3, 0.02);
    assert!(
        (pitch / 2.0..=pitch * 2.0).contains(&r.sine.pitch_rad),
        "pitch change {} rad, thesis about {pitch}",
        r.sine.pitch_rad
    );
    assert!(
        (delta / 3.0..=delta * 3.0).contains(&r.sine.delta_ht_rad),
        "delta_HT change {} rad, thesis about {delta}",
        r.sine.delta_ht_rad
    );
    // the command reached the loop whole, and the pitch followed the step's direction
    assert!((r.sine.command_rad - 0.5).abs() < 1e-3);
    assert!((r.step.command_rad - 0.1).abs() < 1e-9);
    assert!(r.step.pitch_rad > 0.05, "{}", r.step.pitch_rad);
}

/// Fig 5.13 (the prototype on the table at 90 deg pitch, 0.8 rad sine): "the controller trying
/// to move the tail toward negative direction, thus positive pitching moment can be generated
/// to pitch the aircraft up". Held still, the pitch feedback does not move, so the PID's
/// output is a closed form of the command alone (derivative on the measurement: none):
/// `delta_HT − delta_base = kp a sin(wt) + ki a (1 − cos(wt))/w`, whose extreme over the cycle
/// is computed here; ours within 0.01 rad of it (the estimator's pitch error at rest, a few
/// mrad, times the gains, and the integral of it over the 12 s flight, stay well below).
#[test]
fn val_thesis_hil_pitch_test_on_the_table() {
    let test = PitchTest::THESIS_PROTOTYPE;
    let (r, samples) = fly(&test, true);
    println!("sine: {:?}\nstep: {:?}", r.sine, r.step);
    // the sign the thesis describes
    assert!(r.sine.delta_ht_at_peak_rad < -0.05, "{:?}", r.sine);
    // held still: the feedback barely moves (the estimator's noise)
    assert!(r.sine.pitch_rad < 0.01 && r.step.pitch_rad < 0.01, "{r:?}");
    // the closed form's largest |change| over the cycle
    let (a, w) = (test.sine_rad, std::f64::consts::TAU / test.period_s);
    let (kp, ki) = (PITCH_GAINS.kp, PITCH_GAINS.ki);
    let extreme = (0..=4000)
        .map(|k| {
            let t = test.period_s * f64::from(k) / 4000.0;
            (kp * a * (w * t).sin() + ki * a * (1.0 - (w * t).cos()) / w).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        (r.sine.delta_ht_rad - extreme).abs() < 0.01,
        "delta_HT change {} rad, closed form {extreme} rad",
        r.sine.delta_ht_rad
    );
    // the step: kp a + ki a t at the end of the step (the integral grows linearly)
    let step_end = -(kp * test.step_rad + ki * test.step_rad * test.step_s);
    assert!(
        (r.step.delta_ht_rad - step_end.abs()).abs() < 0.01,
        "step: delta_HT change {} rad, closed form {step_end} rad",
        r.step.delta_ht_rad
    );
    assert!(samples.iter().all(|s| s.delta_ht_rad.is_finite()));
}
