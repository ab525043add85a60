//! Lateral guidance beyond the thesis: a course command that brings the aircraft onto a
//! straight track and holds it in a crosswind.
//!
//! A heading hold (the thesis's loop, ch.4 sec.8.1) lets a crosswind `w` carry the aircraft
//! sideways at `w` m/s: 3.5 m/s is 350 m in the 100 s it takes to fly 1500 m through the air.
//! Two outer loops around the heading loop fix that:
//!
//! * [`CourseHold`] turns a course command into a heading reference by adding the crab angle
//!   (heading minus course over ground), low-pass filtered. The heading loop keeps the yaw
//!   angle as its measurement: feeding it the course itself also works in steady state, but
//!   the course moves with every sideslip oscillation and the loop's D term then excites the
//!   Dutch roll (on the thesis MAV: a 4 s bank oscillation of ±0.1-0.4 rad in wind).
//! * [`TrackGuidance`] removes the offset built up during the transient: it aims at a point
//!   `L` metres ahead on the track (lookahead guidance) and gives the course command.
//!
//! ```text
//! course hold:   c_k = wrap(psi_k − chi_k),   crab_k = crab_{k−1} + (1 − e^{−dt/tau}) wrap(c_k − crab_{k−1})
//!                psi_ref = wrap(chi_c + crab_k)             (crab_0 = c_0)
//! ```
//!
//! ```text
//! track: the line through (n0, e0) with course chi_t
//!   cross-track error  d = −(n − n0) sin chi_t + (e − e0) cos chi_t     (positive right of the track)
//!   along-track        s =  (n − n0) cos chi_t + (e − e0) sin chi_t
//! course command       chi_c = chi_t − clamp(atan(d / L), −chi_max, chi_max)
//! ```
//! Near the track `chi_c ≈ chi_t − d/L`: with the ground speed `V_g` and a course loop that
//! tracks `chi_c` (an integrator in it), `d' = V_g sin(chi − chi_t) ≈ −(V_g/L) d`, a first-order
//! decay with time constant `L/V_g` (400 m at 17 m/s: 24 s). Keep `L/V_g` several times the
//! course loop's own time constant so the two loops do not fight. Far off the track the
//! intercept angle saturates at `chi_max`.

use crate::block::{Reset, SampleTime, wrap_angle};
use crate::error::{ControlError, Result, finite, positive};
use crate::math::{atan, exp_m1, sin_cos};

/// A straight track over the ground: a point and a course (north = 0, east = pi/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    north_m: f64,
    east_m: f64,
    course_rad: f64,
    sin: f64,
    cos: f64,
}

impl Track {
    /// The track through (`north_m`, `east_m`) with course `course_rad`.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] for a non-finite value.
    pub fn new(north_m: f64, east_m: f64, course_rad: f64) -> Result<Self> {
        finite("track north", north_m)?;
        finite("track east", east_m)?;
        finite("track course", course_rad)?;
        let course_rad = wrap_angle(course_rad);
        let (sin, cos) = sin_cos(course_rad);
        Ok(Self {
            north_m,
            east_m,
            course_rad,
            sin,
            cos,
        })
    }

    /// The course of the track, rad in `(−pi, pi]`.
    #[must_use]
    pub fn course_rad(&self) -> f64 {
        self.course_rad
    }

    /// Signed distance from the track, m (positive right of it, looking along the course).
    #[must_use]
    pub fn cross_track_m(&self, north_m: f64, east_m: f64) -> f64 {
        -(north_m - self.north_m) * self.sin + (east_m - self.east_m) * self.cos
    }

    /// Distance along the track from its point, m.
    #[must_use]
    pub fn along_track_m(&self, north_m: f64, east_m: f64) -> f64 {
        (north_m - self.north_m) * self.cos + (east_m - self.east_m) * self.sin
    }
}

/// Parameters of [`TrackGuidance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackGuidanceOptions {
    /// Lookahead distance `L`, m (> 0).
    pub lookahead_m: f64,
    /// Largest intercept angle `chi_max`, rad, in `(0, pi/2]`.
    pub max_intercept_rad: f64,
}

impl Default for TrackGuidanceOptions {
    /// `L = 400 m` (a 24 s decay at 17 m/s), `chi_max = 0.5 rad` (29 deg): conservative.
    /// The thesis MAV turns by skidding (the bank loop holds zero bank), so its course follows
    /// the heading slowly; with [`CourseHold`] and the Table 4.7 heading loop, 50-400 m all
    /// settle in the thesis wind, the shorter ones with a smaller excursion (the facade's
    /// `tests/flights_wind.rs`).
    fn default() -> Self {
        Self {
            lookahead_m: 400.0,
            max_intercept_rad: 0.5,
        }
    }
}

/// Lookahead track guidance; see the [module docs](self). The default uses
/// [`TrackGuidanceOptions::default`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackGuidance {
    options: TrackGuidanceOptions,
}

impl TrackGuidance {
    /// Guidance with `options`.
    ///
    /// # Errors
    /// [`ControlError::NotPositive`] (or [`ControlError::NonFinite`]) for a lookahead that is
    /// not finite and `> 0`; [`ControlError::OutOfRange`] for an intercept angle outside
    /// `(0, pi/2]`.
    pub fn new(options: TrackGuidanceOptions) -> Result<Self> {
        positive("lookahead distance", options.lookahead_m)?;
        let m = finite("max intercept angle", options.max_intercept_rad)?;
        if !(m > 0.0 && m <= core::f64::consts::FRAC_PI_2) {
            return Err(ControlError::OutOfRange {
                name: "max intercept angle",
                value: m,
                lo: 0.0,
                hi: core::f64::consts::FRAC_PI_2,
            });
        }
        Ok(Self { options })
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> TrackGuidanceOptions {
        self.options
    }

    /// The course command, rad in `(−pi, pi]`, at ground position (`north_m`, `east_m`).
    /// Feed it to the heading loop as the reference, with the course over ground as the
    /// measurement. At a non-finite position (or one so far off that the cross-track
    /// distance is not finite) it is the track's own course, with no intercept correction.
    #[must_use]
    pub fn course_command(&self, track: &Track, north_m: f64, east_m: f64) -> f64 {
        let d = track.cross_track_m(north_m, east_m);
        if !d.is_finite() {
            return track.course_rad;
        }
        let m = self.options.max_intercept_rad;
        wrap_angle(track.course_rad - atan(d / self.options.lookahead_m).clamp(-m, m))
    }
}

/// Course hold by crab-angle feed-forward; see the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CourseHold {
    tau_s: f64,
    dt_s: f64,
    gain: f64,
    crab_rad: f64,
    primed: bool,
    last_reference_rad: f64,
}

impl CourseHold {
    /// A course hold whose crab-angle filter has time constant `crab_filter_s` (s, > 0).
    ///
    /// # Errors
    /// [`ControlError::NotPositive`] (or [`ControlError::NonFinite`]) for a time constant
    /// that is not finite and `> 0`.
    pub fn new(crab_filter_s: f64) -> Result<Self> {
        positive("crab filter time constant", crab_filter_s)?;
        Ok(Self {
            tau_s: crab_filter_s,
            ..Self::default()
        })
    }

    /// The filtered crab angle (heading minus course), rad.
    #[must_use]
    pub fn crab_rad(&self) -> f64 {
        self.crab_rad
    }

    /// The crab filter's time constant, s.
    #[must_use]
    pub fn time_constant_s(&self) -> f64 {
        self.tau_s
    }

    /// The heading reference of the last update that was not skipped, rad (0 before the
    /// first): what an update with non-finite input returns.
    #[must_use]
    pub fn last_reference_rad(&self) -> f64 {
        self.last_reference_rad
    }

    /// One update: the heading reference, rad in `(−pi, pi]`, that makes the course over
    /// ground `course_rad` follow `course_command_rad`, given the heading `heading_rad`.
    ///
    /// A non-finite command, heading or course skips the sample: nothing changes and the
    /// last reference is returned ([`last_reference_rad`](Self::last_reference_rad), held);
    /// the next finite sample continues as if the bad one had never come.
    pub fn heading_reference(
        &mut self,
        dt: SampleTime,
        course_command_rad: f64,
        heading_rad: f64,
        course_rad: f64,
    ) -> f64 {
        if !(course_command_rad.is_finite() && heading_rad.is_finite() && course_rad.is_finite()) {
            return self.last_reference_rad;
        }
        let c = wrap_angle(heading_rad - course_rad);
        if self.primed {
            if dt.seconds() != self.dt_s {
                self.dt_s = dt.seconds();
                self.gain = -exp_m1(-self.dt_s / self.tau_s);
            }
            self.crab_rad = wrap_angle(self.crab_rad + self.gain * wrap_angle(c - self.crab_rad));
        } else {
            self.crab_rad = c;
            self.primed = true;
        }
        self.last_reference_rad = wrap_angle(course_command_rad + self.crab_rad);
        self.last_reference_rad
    }
}

impl Default for CourseHold {
    /// A 5 s crab filter: slow against the thesis MAV's ~4 s lateral oscillation.
    fn default() -> Self {
        Self {
            tau_s: 5.0,
            dt_s: f64::NAN,
            gain: 0.0,
            crab_rad: 0.0,
            primed: false,
            last_reference_rad: 0.0,
        }
    }
}

impl Reset for CourseHold {
    fn reset(&mut self) {
        self.crab_rad = 0.0;
        self.primed = false;
        self.last_reference_rad = 0.0;
    }
}

/// How the heading (vertical-tail) loop's reference is formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lateral {
    /// The thesis: the loop holds the yaw angle (heading) the mode asks for.
    Heading,
    /// Beyond the thesis: the mode's heading reference is read as a course over ground,
    /// held by adding the filtered crab angle to the heading loop's reference
    /// ([`CourseHold`]).
    Course(CourseHold),
    /// Beyond the thesis: course hold with track guidance ([`TrackGuidance`]). In every mode
    /// with the heading loop on, the aircraft holds the track along the mode's heading
    /// reference through the point where it entered the mode; a mode that keeps the previous
    /// mode's course keeps its track.
    Track(TrackGuidance, CourseHold),
}

/// What the lateral outer loop reads at each control step (NED position, heading and
/// course over ground).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralInputs {
    /// North position, m.
    pub north_m: f64,
    /// East position, m.
    pub east_m: f64,
    /// Yaw angle (heading), rad.
    pub heading_rad: f64,
    /// Course over ground, rad.
    pub course_rad: f64,
}

/// The lateral outer loop of a scheduled flight ([`Lateral`]), with its state: the track of
/// the current straight leg and the crab filter.
///
/// ```text
/// heading loop off (a turn):      forget the track, reset the crab filter (after a turn the
///                                 crab angle has the other sign)
/// heading loop on, course chi_r:  keep the track if its course is chi_r (to 1e-9 rad), else
///                                 start a track through the present position along chi_r;
///                                 Heading: psi_ref = chi_r
///                                 Course:  psi_ref = CourseHold(chi_r)
///                                 Track:   psi_ref = CourseHold(TrackGuidance(track))
/// ```
/// [`LateralGuidance::update`] allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralGuidance {
    lateral: Lateral,
    track: Option<Track>,
}

impl LateralGuidance {
    /// The outer loop `lateral`, with no track yet.
    #[must_use]
    pub fn new(lateral: Lateral) -> Self {
        Self {
            lateral,
            track: None,
        }
    }

    /// The law it applies.
    #[must_use]
    pub fn lateral(&self) -> Lateral {
        self.lateral
    }

    /// The track of the current leg, if any.
    #[must_use]
    pub fn track(&self) -> Option<Track> {
        self.track
    }

    /// One control step: replaces `*heading_reference_rad` (the mode's heading, read as the
    /// course of the leg) by the heading the loop should hold, when `heading_loop_on`.
    /// Returns the distance right of the leg's track, m (`None` without a track: the
    /// heading loop is off, or the position or the reference is not finite).
    ///
    /// Non-finite inputs change no state: a non-finite position keeps the leg's track (a new
    /// leg's track starts at the first finite position) and the track law then commands the
    /// track's course; a non-finite heading or course leaves the crab filter alone and the
    /// course and track laws hold their last heading reference ([`CourseHold`]); so does a
    /// non-finite course reference, which also keeps the track (the heading law leaves the
    /// reference as it is, and the autopilot's heading channel holds its command).
    pub fn update(
        &mut self,
        dt: SampleTime,
        heading_loop_on: bool,
        heading_reference_rad: &mut f64,
        y: &LateralInputs,
    ) -> Option<f64> {
        if !heading_loop_on {
            self.reset();
            return None;
        }
        let course_ref = *heading_reference_rad;
        let leg_known = course_ref.is_finite();
        if leg_known {
            let keep = matches!(self.track,
                Some(t) if wrap_angle(t.course_rad() - course_ref).abs() < 1e-9);
            if !keep {
                self.track = Track::new(y.north_m, y.east_m, course_ref).ok();
            }
        }
        let cross_track_m = self
            .track
            .filter(|_| leg_known)
            .map(|t| t.cross_track_m(y.north_m, y.east_m))
            .filter(|d| d.is_finite());
        match &mut self.lateral {
            Lateral::Heading => {}
            Lateral::Course(hold) => {
                *heading_reference_rad =
                    hold.heading_reference(dt, course_ref, y.heading_rad, y.course_rad);
            }
            Lateral::Track(guide, hold) => {
                let chi = match self.track {
                    Some(t) if leg_known => guide.course_command(&t, y.north_m, y.east_m),
                    _ => course_ref,
                };
                *heading_reference_rad =
                    hold.heading_reference(dt, chi, y.heading_rad, y.course_rad);
            }
        }
        cross_track_m
    }
}

impl Reset for LateralGuidance {
    /// Forgets the track and re-primes the crab filter.
    fn reset(&mut self) {
        self.track = None;
        match &mut self.lateral {
            Lateral::Heading => {}
            Lateral::Course(hold) | Lateral::Track(_, hold) => hold.reset(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, PI};

    fn at(north_m: f64, east_m: f64, heading_rad: f64, course_rad: f64) -> LateralInputs {
        LateralInputs {
            north_m,
            east_m,
            heading_rad,
            course_rad,
        }
    }

    /// Heading law: the reference is left alone; the leg's track starts where the heading
    /// loop came on and is kept while the course stays; a new course starts a new track;
    /// the loop off forgets it.
    #[test]
    fn analytic_lateral_guidance_tracks_legs_and_forgets_them_in_turns() {
        let dt = SampleTime::new(0.01).unwrap();
        let mut g = LateralGuidance::new(Lateral::Heading);
        let mut r = 0.0;
        assert_eq!(
            g.update(dt, true, &mut r, &at(0.0, 0.0, 0.0, 0.0)),
            Some(0.0)
        );
        // 100 m north, 5 m east of the northbound track: 5 m right.
        let xt = g
            .update(dt, true, &mut r, &at(100.0, 5.0, 0.0, 0.0))
            .unwrap();
        assert!((xt - 5.0).abs() < 1e-12 && r == 0.0, "{xt} {r}");
        // A new course (east) starts a track through the present point.
        let mut r = FRAC_PI_2;
        assert_eq!(
            g.update(dt, true, &mut r, &at(100.0, 5.0, 0.0, 0.0)),
            Some(0.0)
        );
        let t = g.track().unwrap();
        assert!((t.course_rad() - FRAC_PI_2).abs() < 1e-15);
        // Heading loop off: no track, no cross-track error.
        assert_eq!(g.update(dt, false, &mut r, &at(200.0, 5.0, 0.0, 0.0)), None);
        assert!(g.track().is_none());
    }

    /// Track law: the heading reference is the crab-corrected lookahead command. Primed on
    /// its first sample, the crab filter holds heading minus course exactly, so
    /// `psi_ref = chi_t - atan(d / L) + (psi - chi)`.
    #[test]
    fn analytic_lateral_guidance_track_command() {
        let dt = SampleTime::new(0.01).unwrap();
        let guide = TrackGuidance::default();
        let l = guide.options().lookahead_m;
        let mut g2 = LateralGuidance::new(Lateral::Track(guide, CourseHold::default()));
        // Enter the leg on the track, then (next call, same course) 20 m right of it.
        let (psi, chi) = (0.1, 0.04);
        let mut r = 0.0;
        let _ = g2.update(dt, true, &mut r, &at(0.0, 0.0, psi, chi));
        let mut r = 0.0;
        let xt = g2
            .update(dt, true, &mut r, &at(50.0, 20.0, psi, chi))
            .unwrap();
        assert!((xt - 20.0).abs() < 1e-12);
        let want = wrap_angle(-(20.0f64 / l).atan() + (psi - chi));
        assert!((r - want).abs() < 1e-12, "{r} vs {want}");
    }

    #[test]
    fn analytic_cross_and_along_track() {
        // Track east through (10, 20): a point 5 m north of it is 5 m left (negative).
        let t = Track::new(10.0, 20.0, FRAC_PI_2).unwrap();
        assert!((t.cross_track_m(15.0, 30.0) + 5.0).abs() < 1e-12);
        assert!((t.along_track_m(15.0, 30.0) - 10.0).abs() < 1e-12);
        // Track north: east of it is right (positive).
        let n = Track::new(0.0, 0.0, 0.0).unwrap();
        assert!((n.cross_track_m(100.0, 3.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn analytic_course_command() {
        let g = TrackGuidance::default();
        let t = Track::new(0.0, 0.0, 0.0).unwrap();
        // On the track: the track course.
        assert_eq!(g.course_command(&t, 50.0, 0.0), 0.0);
        // 400 m right (east) of a northbound track at L = 400 m: atan(1) = pi/4 > 0.5 -> -0.5.
        assert!((g.course_command(&t, 0.0, 400.0) + 0.5).abs() < 1e-12);
        // 40 m left: +atan(0.1).
        assert!((g.course_command(&t, 0.0, -40.0) - 0.1f64.atan()).abs() < 1e-12);
        // Southbound track (course pi), aircraft 10 m to its right (west): turns left of pi
        // and wraps.
        let s = Track::new(0.0, 0.0, PI).unwrap();
        let c = g.course_command(&s, 0.0, -40.0);
        assert!((wrap_angle(c - PI) + 0.1f64.atan()).abs() < 1e-12, "{c}");
    }

    #[test]
    fn analytic_course_hold_adds_the_filtered_crab() {
        let dt = SampleTime::new(0.01).unwrap();
        let mut h = CourseHold::new(2.0).unwrap();
        // First sample: the crab is taken as measured (heading 0.2, course 0.0).
        assert!((h.heading_reference(dt, 0.0, 0.2, 0.0) - 0.2).abs() < 1e-12);
        // Crab steps to 0.3: after 2 s (one time constant) 0.2 + 0.1 (1 - 1/e).
        let mut r = 0.0;
        for _ in 0..200 {
            r = h.heading_reference(dt, 0.0, 0.3, 0.0);
        }
        let want = 0.2 + 0.1 * (1.0 - (-1.0f64).exp());
        assert!((r - want).abs() < 1e-9, "{r} vs {want}");
        // Across +-pi: heading -3.1, course 3.1 -> crab wrap(-6.2) = 0.083.
        let mut w = CourseHold::default();
        let c = w.heading_reference(dt, 3.1, -3.1, 3.1);
        assert!((c - wrap_angle(3.1 + wrap_angle(-6.2))).abs() < 1e-12);
        w.reset();
        assert_eq!(w.crab_rad(), 0.0);
        assert!(matches!(
            CourseHold::new(0.0),
            Err(ControlError::NotPositive { value, .. }) if value == 0.0
        ));
    }

    #[test]
    fn bad_input_options_carry_the_values() {
        let e = TrackGuidance::new(TrackGuidanceOptions {
            lookahead_m: -1.0,
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(
            e,
            ControlError::NotPositive {
                name: "lookahead distance",
                value: -1.0
            }
        );
        let e = TrackGuidance::new(TrackGuidanceOptions {
            max_intercept_rad: 2.0,
            ..Default::default()
        })
        .unwrap_err();
        assert!(matches!(e, ControlError::OutOfRange { value, .. } if value == 2.0));
        assert!(matches!(
            TrackGuidance::new(TrackGuidanceOptions {
                lookahead_m: f64::NAN,
                ..Default::default()
            }),
            Err(ControlError::NonFinite { .. })
        ));
        assert!(matches!(
            Track::new(0.0, f64::INFINITY, 0.0),
            Err(ControlError::NonFinite { .. })
        ));
    }
}
