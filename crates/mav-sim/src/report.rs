//! Output of the flight examples: CSV time histories, SVG plots that correspond to the
//! thesis figures (altitude, alpha, beta, bank, ground track, airspeed, thrust), metrics, and
//! histograms. One piece of code for every example; the SVGs come from [`crate::plot`]
//! (`plotters`, SVG backend).
//!
//! Metric definitions (all over the recorded samples):
//!
//! ```text
//! altitude error   max |h − h_ref| for t ≥ t_settle (h_ref after the scheduler's ramp)
//! bank             max |phi| over the whole flight
//! cross-track      max |d| over the whole flight, d = distance right of the mode's track
//!                  (see `Flight::cross_track_m`); samples without a track are skipped
//! ```

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use mav_dynamics::frames::Euler321;
use mav_dynamics::simulation::{RecordedSample, Recording};
use mav_linear::root_locus::{RootLocus, RootLocusOptions, root_locus, thesis_loop};
use mav_linear::thesis::printed;
use mav_linear::{LinearError, TransferFunction};

use crate::csv::{Cell, CsvWriter};
use crate::flights::Flight;
use crate::plot::{Band, Plot};

/// Colours of successive runs in a plot.
pub const PALETTE: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
];

/// At most this many points per series in an SVG (keeps a plot below ~60 kB).
pub const MAX_PLOT_POINTS: usize = 1200;

/// How far below or above its reference a flight may be before it counts as departed, m:
/// ten times the 1 m the thesis's holds are judged by (ch.4 sec.8), well beyond any
/// transient of a flight that is still flying its schedule (the 5 m altitude step of
/// sec.8.1 starts 5 m off).
pub const DEPARTURE_ALTITUDE_ERROR_M: f64 = 10.0;

/// The moment a flight left controlled flight ([`Metrics::departure`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Departure {
    /// Time, s.
    pub t_s: f64,
    /// Altitude then, m.
    pub altitude_m: f64,
    /// Why it counts as departed.
    pub reason: DepartureReason,
}

/// Why a flight counts as departed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum DepartureReason {
    /// More than [`DEPARTURE_ALTITUDE_ERROR_M`] from the altitude reference (this error, m).
    AltitudeLost {
        /// |h − h_ref|, m.
        error_m: f64,
    },
    /// The run ended on the ground.
    GroundContact,
}

impl core::fmt::Display for Departure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.reason {
            DepartureReason::AltitudeLost { error_m } => write!(
                f,
                "departed at {:.1} s ({:.0} m from the altitude reference, h {:.1} m)",
                self.t_s, error_m, self.altitude_m
            ),
            DepartureReason::GroundContact => {
                write!(f, "departed: ground contact at {:.1} s", self.t_s)
            }
        }
    }
}

/// Summary numbers of one flight (see the [module docs](self)). `None` where a figure has
/// no samples to come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Flight time, s.
    pub duration_s: f64,
    /// Start of the altitude-error window, s (the settling time asked for).
    pub window_start_s: f64,
    /// Recorded samples in the window.
    pub window_samples: usize,
    /// Largest |h − h_ref| in the window, m (`None`: no sample in it).
    pub max_altitude_error_m: Option<f64>,
    /// |h − h_ref| at the end, m (`None`: no samples).
    pub final_altitude_error_m: Option<f64>,
    /// Final altitude, m.
    pub final_altitude_m: f64,
    /// Lowest altitude, m.
    pub min_altitude_m: f64,
    /// Largest |bank|, rad.
    pub max_bank_rad: f64,
    /// Largest |cross-track|, m (`None` without a track).
    pub max_cross_track_m: Option<f64>,
    /// Cross-track distance at the end, m (`None` without a track).
    pub final_cross_track_m: Option<f64>,
    /// Distance flown over the ground (north-east plane), m.
    pub ground_distance_m: f64,
    /// Smallest and largest airspeed, m/s.
    pub airspeed_range_mps: (f64, f64),
    /// Smallest and largest alpha, rad.
    pub alpha_range_rad: (f64, f64),
    /// Smallest and largest applied thrust, N.
    pub thrust_range_n: (f64, f64),
    /// The first moment the flight left controlled flight (more than
    /// [`DEPARTURE_ALTITUDE_ERROR_M`] from its altitude reference, or on the ground), if it
    /// did, whether before the window or in it.
    pub departure: Option<Departure>,
}

impl Metrics {
    /// The altitude hold in words: "0.25 m from 20 s", or why there is no such figure
    /// ("departed at 12.3 s (...)", "no samples from 20.0 s: the flight ended at 17.0 s").
    #[must_use]
    pub fn altitude_hold_text(&self, decimals: usize) -> String {
        match (self.departure, self.max_altitude_error_m) {
            (Some(d), _) => d.to_string(),
            (None, Some(e)) => format!(
                "{} from {}",
                number(e, decimals, "m", "-"),
                number(self.window_start_s, 0, "s", "-")
            ),
            (None, None) => format!(
                "no samples from {:.1} s: the flight ended at {:.1} s",
                self.window_start_s, self.duration_s
            ),
        }
    }
}

fn range(it: impl Iterator<Item = f64>) -> (f64, f64) {
    it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    })
}

/// The metrics of a flight, the altitude error counted from `settle_s` on.
#[must_use]
pub fn metrics<M>(flight: &Flight<M>, settle_s: f64) -> Metrics {
    use mav_dynamics::StopReason;
    let s = &flight.recording.samples;
    let alt_err = |i: usize| (s[i].state.altitude_m() - flight.references[i].altitude_m).abs();
    let window = (0..s.len()).filter(|&i| s[i].t_s >= settle_s);
    let window_samples = window.clone().count();
    let max_altitude_error_m = window.map(alt_err).reduce(f64::max);
    let mut xt = flight
        .cross_track_m
        .iter()
        .copied()
        .filter(|v| v.is_finite());
    let max_cross_track_m = xt.clone().map(f64::abs).reduce(f64::max);
    let final_cross_track_m = xt.next_back();
    let ground_distance_m = s
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0].state.position_ned, w[1].state.position_ned);
            (b.north() - a.north()).hypot(b.east() - a.east())
        })
        .sum();
    let lost = (0..s.len()).find(|&i| alt_err(i) > DEPARTURE_ALTITUDE_ERROR_M);
    let rec = &flight.recording;
    let departure = match lost {
        Some(i) => Some(Departure {
            t_s: s[i].t_s,
            altitude_m: s[i].state.altitude_m(),
            reason: DepartureReason::AltitudeLost {
                error_m: alt_err(i),
            },
        }),
        None if rec.stop == StopReason::GroundContact => Some(Departure {
            t_s: rec.final_time_s,
            altitude_m: rec.final_state.altitude_m(),
            reason: DepartureReason::GroundContact,
        }),
        None => None,
    };
    Metrics {
        duration_s: rec.final_time_s,
        window_start_s: settle_s,
        window_samples,
        max_altitude_error_m,
        final_altitude_error_m: s.len().checked_sub(1).map(alt_err),
        final_altitude_m: rec.final_state.altitude_m(),
        min_altitude_m: s
            .iter()
            .map(|x| x.state.altitude_m())
            .fold(rec.final_state.altitude_m(), f64::min),
        max_bank_rad: s
            .iter()
            .map(|x| x.state.euler().roll_rad.abs())
            .fold(0.0, f64::max),
        max_cross_track_m,
        final_cross_track_m,
        ground_distance_m,
        airspeed_range_mps: range(s.iter().map(|x| x.air.airspeed_mps)),
        alpha_range_rad: range(s.iter().map(|x| x.air.alpha_rad)),
        thrust_range_n: range(s.iter().map(|x| x.controls.thrust_n)),
        departure,
    }
}

/// A named flight of one plot group.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a, M> {
    /// File-name stem of its CSV (letters, digits, `_`, `-`).
    pub name: &'a str,
    /// Its name in the plots' legends, in words ("thesis laws, full wind").
    pub label: &'a str,
    /// The flight.
    pub flight: &'a Flight<M>,
}

/// One numeric column of the CSVs: header (name and unit), decimals (`None`: the shortest
/// text that reads back to the same bits, [`Cell::Number`]), the value of a sample.
/// (The Euler angles of the sample come computed once per row.)
type SampleColumn = (
    &'static str,
    Option<u8>,
    fn(&RecordedSample, &Euler321) -> f64,
);

/// The columns of a recorded sample, after `t_s` (3 decimals: 1 ms): position and altitude to
/// 1 mm, velocities to 0.1 mm/s, angles and surfaces to 1 µrad, rates to 1 µrad/s. Far finer
/// than the model's accuracy (`docs/model.md`, "Tolerances") and than the differences between
/// physics rates (`tests/physics_rate.rs`: 1 cm). The thrust is written exactly (shortest
/// round trip): under the thesis laws it is a trim's value held for a whole mode, and a
/// replay needs those bits.
const SAMPLE_COLUMNS: [SampleColumn; 19] = [
    ("north_m", Some(3), |s, _| s.state.position_ned.north()),
    ("east_m", Some(3), |s, _| s.state.position_ned.east()),
    ("altitude_m", Some(3), |s, _| s.state.altitude_m()),
    ("u_mps", Some(4), |s, _| s.state.velocity_body.x()),
    ("v_mps", Some(4), |s, _| s.state.velocity_body.y()),
    ("w_mps", Some(4), |s, _| s.state.velocity_body.z()),
    ("roll_rad", Some(6), |_, e| e.roll_rad),
    ("pitch_rad", Some(6), |_, e| e.pitch_rad),
    ("yaw_rad", Some(6), |_, e| e.yaw_rad),
    ("p_radps", Some(6), |s, _| s.state.rates_body.x()),
    ("q_radps", Some(6), |s, _| s.state.rates_body.y()),
    ("r_radps", Some(6), |s, _| s.state.rates_body.z()),
    ("airspeed_mps", Some(4), |s, _| s.air.airspeed_mps),
    ("alpha_rad", Some(6), |s, _| s.air.alpha_rad),
    ("beta_rad", Some(6), |s, _| s.air.beta_rad),
    ("thrust_n", None, |s, _| s.controls.thrust_n),
    ("delta_ht_rad", Some(6), |s, _| {
        s.controls.surfaces.delta_ht_rad
    }),
    ("delta_vt_rad", Some(6), |s, _| {
        s.controls.surfaces.delta_vt_rad
    }),
    ("delta_s_rad", Some(6), |s, _| {
        s.controls.surfaces.delta_s_rad
    }),
];

fn cell_of(c: &SampleColumn, x: &RecordedSample, e: &Euler321) -> Cell<'static> {
    match c.1 {
        Some(d) => Cell::Fixed(c.2(x, e), d),
        None => Cell::Number(c.2(x, e)),
    }
}

/// Decimals of the time column (1 ms).
const TIME_DECIMALS: u8 = 3;

/// The rate of the CSV time histories, Hz, unless an example is told otherwise: the
/// autopilot's control rate (`SimOptions::control_dt_s` = 10 ms), one row per control period.
pub const DEFAULT_CSV_HZ: f64 = 100.0;

/// Every how many recorded samples a CSV at `hz` writes a row, for samples `sample_dt_s`
/// apart.
///
/// # Errors
/// A rate that is not finite and positive, above the recording's rate, or not the
/// recording's rate divided by a whole number (the numbers in the message).
pub fn csv_stride(sample_dt_s: f64, hz: f64) -> Result<usize, String> {
    let recorded_hz = 1.0 / sample_dt_s;
    let k = recorded_hz / hz;
    let whole = k.round();
    if !(hz.is_finite() && hz > 0.0) || whole < 1.0 || (k - whole).abs() > 1e-6 * k {
        return Err(format!(
            "a CSV rate of {hz} Hz is not the recording's {recorded_hz} Hz divided by a whole number"
        ));
    }
    Ok(whole as usize)
}

/// Writes a flight as CSV ([`crate::csv`]), every `stride`-th recorded sample (1: every
/// sample; [`csv_stride`]) and the last: time, mode, the recorded sample's columns (position,
/// altitude, body velocity, Euler angles, body rates, air data, thrust, surfaces), then the
/// altitude and heading references, the course over the ground and the cross-track distance
/// (empty in modes without a track).
///
/// # Errors
/// The writer's.
pub fn write_csv<M: core::fmt::Display + PartialEq, W: std::io::Write>(
    flight: &Flight<M>,
    stride: usize,
    w: W,
) -> std::io::Result<()> {
    let mut header = vec!["t_s", "mode"];
    header.extend(SAMPLE_COLUMNS.iter().map(|c| c.0));
    header.extend([
        "altitude_ref_m",
        "heading_ref_rad",
        "course_rad",
        "cross_track_m",
    ]);
    let mut csv = CsvWriter::new(w, &header)?;
    let mut mode = String::new();
    let mut written = None;
    let s = &flight.recording.samples;
    const N: usize = 2 + SAMPLE_COLUMNS.len() + 4;
    for i in rows(s.len(), stride) {
        let (x, r) = (&s[i], &flight.references[i]);
        // The mode's text, formatted again only when it differs from the last row's.
        if written.is_none_or(|l| flight.modes[l] != flight.modes[i]) {
            mode.clear();
            write!(mode, "{}", flight.modes[i]).map_err(std::io::Error::other)?;
        }
        written = Some(i);
        let mut row = [Cell::Empty; N];
        row[0] = Cell::Fixed(x.t_s, TIME_DECIMALS);
        row[1] = Cell::Text(&mode);
        let e = x.state.euler();
        for (cell, c) in row[2..].iter_mut().zip(&SAMPLE_COLUMNS) {
            *cell = cell_of(c, x, &e);
        }
        row[N - 4..].copy_from_slice(&[
            Cell::Fixed(r.altitude_m, 3),
            Cell::Fixed(r.heading_rad, 6),
            Cell::Fixed(x.state.ground_track_rad(), 6),
            Cell::Fixed(flight.cross_track_m[i], 3),
        ]);
        csv.row(&row)?;
    }
    csv.finish().map(drop)
}

/// The indices `0, stride, 2 stride, ...` below `n`, and `n - 1`.
fn rows(n: usize, stride: usize) -> impl Iterator<Item = usize> {
    let stride = stride.max(1);
    let last = n.checked_sub(1).filter(|l| l % stride != 0);
    (0..n).step_by(stride).chain(last)
}

/// Writes a 6-DOF time history as CSV ([`crate::csv`]), every recorded sample: time and the
/// recorded sample's columns of [`write_csv`].
///
/// # Errors
/// The writer's.
pub fn write_recording_csv<W: std::io::Write>(recording: &Recording, w: W) -> std::io::Result<()> {
    let mut header = vec!["t_s"];
    header.extend(SAMPLE_COLUMNS.iter().map(|c| c.0));
    let mut csv = CsvWriter::new(w, &header)?;
    let mut row = Vec::with_capacity(header.len());
    for x in &recording.samples {
        row.clear();
        row.push(Cell::Fixed(x.t_s, TIME_DECIMALS));
        let e = x.state.euler();
        row.extend(SAMPLE_COLUMNS.iter().map(|c| cell_of(c, x, &e)));
        csv.row(&row)?;
    }
    csv.finish().map(drop)
}

pub(crate) fn decimate(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let step = points.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let last = points.last().copied();
    let mut out: Vec<(f64, f64)> = points.into_iter().step_by(step).collect();
    if let (Some(l), Some(o)) = (last, out.last()) {
        if *o != l {
            out.push(l);
        }
    }
    out
}

/// The quantities plotted against time: file suffix, title, axis label, value of a sample.
type Channel<M> = (
    &'static str,
    &'static str,
    &'static str,
    fn(&Flight<M>, usize) -> f64,
);

fn channels<M>() -> [Channel<M>; 6] {
    [
        ("altitude", "Altitude", "h [m]", |f, i| {
            f.recording.samples[i].state.altitude_m()
        }),
        ("alpha", "Angle of attack", "alpha [deg]", |f, i| {
            f.recording.samples[i].air.alpha_rad.to_degrees()
        }),
        ("beta", "Sideslip", "beta [deg]", |f, i| {
            f.recording.samples[i].air.beta_rad.to_degrees()
        }),
        ("bank", "Bank angle", "phi [deg]", |f, i| {
            f.recording.samples[i].state.euler().roll_rad.to_degrees()
        }),
        ("airspeed", "Airspeed", "V [m/s]", |f, i| {
            f.recording.samples[i].air.airspeed_mps
        }),
        ("thrust", "Thrust", "T [N]", |f, i| {
            f.recording.samples[i].controls.thrust_n
        }),
    ]
}

/// The error of a file-system call on `path`, with the path in its text
/// (`out/plots: Not a directory (os error 20)`); the kind is kept.
pub fn at(path: &Path) -> impl FnOnce(std::io::Error) -> std::io::Error + '_ {
    move |e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

/// Writes one CSV per run (`<prefix>_<name>.csv`, every sample: [`write_csv`]) and the
/// plots of [`write_plots`] into `dir` (created if needed). Returns the files written.
///
/// # Errors
/// File-system errors.
pub fn write_group<M: core::fmt::Display + PartialEq>(
    dir: &Path,
    prefix: &str,
    title: &str,
    runs: &[Run<'_, M>],
) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(at(dir))?;
    let mut files = Vec::new();
    for r in runs {
        let p = dir.join(format!("{prefix}_{}.csv", r.name));
        write_csv(r.flight, 1, std::fs::File::create(&p).map_err(at(&p))?).map_err(at(&p))?;
        files.push(p);
    }
    files.extend(write_plots(dir, prefix, title, runs)?);
    Ok(files)
}

/// Writes the plots of `runs` into `dir` (created if needed), `title` heading each one:
/// `<prefix>_{altitude,alpha,beta,bank,airspeed,thrust}.svg` against time, the first run's
/// flight modes as shaded bands; `<prefix>_track.svg`, the ground tracks at equal scales with
/// start, end and direction marks; `<prefix>_overview.svg`, altitude, heading, bank, airspeed
/// and thrust in one figure of five panels on one time axis (the thesis shows its flights
/// this way, Figs 4.13-4.26). Legends carry the runs' labels. Returns the files written.
///
/// # Errors
/// File-system errors.
pub fn write_plots<M: PartialEq + core::fmt::Display>(
    dir: &Path,
    prefix: &str,
    title: &str,
    runs: &[Run<'_, M>],
) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(at(dir))?;
    let mut files = Vec::new();
    let bands = runs
        .first()
        .map(|r| mode_bands(r.flight))
        .unwrap_or_default();
    let t_end = runs
        .iter()
        .map(|r| r.flight.recording.final_time_s)
        .fold(0.0, f64::max);
    let time_plot = |what: &str, y_label: &str, series: &SeriesOf<'_, M>| {
        let mut plot = Plot::new(&format!("{title}: {what}"), "t [s]", y_label);
        for (k, r) in runs.iter().enumerate() {
            let pts = decimate(series(r.flight));
            plot = plot.line(r.label, PALETTE[k % PALETTE.len()], pts);
        }
        plot.bands.clone_from(&bands);
        plot.x_range = Some((0.0, t_end.max(1e-3)));
        plot
    };
    let with_reference = |mut plot: Plot| {
        if let Some(r) = runs.first() {
            let f = r.flight;
            let pts = (0..f.recording.samples.len())
                .map(|i| (f.recording.samples[i].t_s, f.references[i].altitude_m))
                .collect();
            let label = if runs.len() > 1 {
                format!("altitude reference ({})", r.label)
            } else {
                "altitude reference".to_owned()
            };
            plot = plot.dashed(&label, "#555555", decimate(pts));
        }
        plot
    };
    let mut write = |name: &str, svg: String| -> std::io::Result<()> {
        let p = dir.join(format!("{prefix}_{name}.svg"));
        std::fs::write(&p, svg).map_err(at(&p))?;
        files.push(p);
        Ok(())
    };
    let per_sample = |value: fn(&Flight<M>, usize) -> f64| {
        move |f: &Flight<M>| -> Vec<(f64, f64)> {
            (0..f.recording.samples.len())
                .map(|i| (f.recording.samples[i].t_s, value(f, i)))
                .collect()
        }
    };
    for (suffix, what, y_label, value) in channels::<M>() {
        let mut plot = time_plot(what, y_label, &per_sample(value));
        if suffix == "altitude" {
            plot = with_reference(plot);
        }
        write(suffix, plot.to_svg())?;
    }
    let mut track = Plot::new(&format!("{title}: ground track"), "east [m]", "north [m]");
    for (k, r) in runs.iter().enumerate() {
        let pts = r
            .flight
            .recording
            .samples
            .iter()
            .map(|s| (s.state.position_ned.east(), s.state.position_ned.north()))
            .collect();
        track = track.line(r.label, PALETTE[k % PALETTE.len()], decimate(pts));
    }
    track.equal_aspect = true;
    track.path_marks = true;
    write("track", track.to_svg())?;
    let [altitude, _, _, bank, airspeed, thrust] = channels::<M>();
    let panels = [
        with_reference(time_plot("altitude", altitude.2, &per_sample(altitude.3))),
        time_plot("heading", "psi [deg]", &unwrapped_heading_deg),
        time_plot("bank", bank.2, &per_sample(bank.3)),
        time_plot("airspeed", airspeed.2, &per_sample(airspeed.3)),
        time_plot("thrust", thrust.2, &per_sample(thrust.3)),
    ]
    .map(|mut p| {
        p.title = p.title.rsplit(": ").next().unwrap_or_default().to_owned();
        p
    });
    write("overview", crate::plot::figure_svg(title, &panels))?;
    Ok(files)
}

/// A time series of a flight: `(t, value)` per recorded sample.
type SeriesOf<'a, M> = dyn Fn(&Flight<M>) -> Vec<(f64, f64)> + 'a;

/// The first run's modes as bands over the time axis (none for a flight of one mode).
fn mode_bands<M: PartialEq + core::fmt::Display>(f: &Flight<M>) -> Vec<Band> {
    let s = &f.recording.samples;
    let mut bands = Vec::new();
    let mut start = 0;
    for i in 1..=s.len() {
        if i == s.len() || f.modes[i] != f.modes[start] {
            let to = s.get(i).map_or(f.recording.final_time_s, |x| x.t_s);
            bands.push(Band {
                from: s[start].t_s,
                to,
                label: f.modes[start].to_string(),
            });
            start = i;
        }
    }
    if bands.len() < 2 { Vec::new() } else { bands }
}

/// The heading against time in degrees, continuous through ±180° (the turns add up).
fn unwrapped_heading_deg<M>(f: &Flight<M>) -> Vec<(f64, f64)> {
    unwrapped_deg(
        f.recording
            .samples
            .iter()
            .map(|s| (s.t_s, s.state.euler().yaw_rad)),
    )
}

/// An angle series `(t, rad)` in degrees, continuous through ±180°: each step adds the
/// wrapped difference to the previous sample.
pub(crate) fn unwrapped_deg(samples: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let mut last = None;
    let mut psi = 0.0;
    samples
        .map(|(t, a)| {
            psi = match last {
                None => a,
                Some(prev) => psi + mav_control::wrap_angle(a - prev),
            };
            last = Some(a);
            (t, psi.to_degrees())
        })
        .collect()
}

/// A histogram of `values` (non-finite ones skipped) in `bins` equal bins, as SVG.
#[must_use]
pub fn histogram_svg(title: &str, x_label: &str, values: &[f64], bins: usize) -> String {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let bins = bins.max(1);
    let (lo, hi) = range(v.iter().copied());
    let (lo, hi) = if v.is_empty() {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    };
    let w = (hi - lo) / bins as f64;
    let mut count = vec![0usize; bins];
    for x in &v {
        let b = (((x - lo) / w) as usize).min(bins - 1);
        count[b] += 1;
    }
    // Outline of the bars.
    let mut pts = vec![(lo, 0.0)];
    for (b, &c) in count.iter().enumerate() {
        let (a, z) = (lo + b as f64 * w, lo + (b + 1) as f64 * w);
        pts.push((a, c as f64));
        pts.push((z, c as f64));
    }
    pts.push((hi, 0.0));
    let mut p =
        Plot::new(title, x_label, "runs").line(&format!("{} runs", v.len()), PALETTE[0], pts);
    p.y_range = Some((0.0, count.iter().copied().max().unwrap_or(1) as f64 * 1.1));
    p.to_svg()
}

/// Quantiles of `values` (non-finite ones skipped): `(min, p50, p95, max)`.
#[must_use]
pub fn quantiles(values: &[f64]) -> (f64, f64, f64, f64) {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    (v[0], q(0.5), q(0.95), v[v.len() - 1])
}

/// One line of a "thesis claim vs ours" table, aligned for the terminal.
#[must_use]
pub fn claim_row(what: &str, thesis: &str, ours: &str) -> String {
    let mut s = String::new();
    let _ = write!(s, "  {what:<48} {thesis:<26} {ours}");
    s
}

/// A table for people: every column as wide as its widest cell (the header's included), two
/// spaces apart, indented by two; a column whose cells are all a number, alone or with a
/// unit ("73.93 m"), is aligned right, any other left. Widths count characters (`µ`, `°`, `≤` are one).
///
/// ```text
///   metric                     thesis   ours
///   -------------------------  -------  -------
///   half-turn radius           75 m     73.93 m
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headings.
    #[must_use]
    pub fn new(header: &[&str]) -> Self {
        Self {
            header: header.iter().map(|h| (*h).to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    /// Adds a row (missing cells are empty, extra cells are dropped).
    pub fn row(&mut self, cells: &[&str]) -> &mut Self {
        let mut r: Vec<String> = cells.iter().map(|c| (*c).to_owned()).collect();
        r.resize(self.header.len(), String::new());
        self.rows.push(r);
        self
    }
}

fn is_number(s: &str) -> bool {
    let mut words = s.split(' ');
    let n = words.next().unwrap_or("");
    n.strip_prefix('-')
        .unwrap_or(n)
        .starts_with(|c: char| c.is_ascii_digit())
        && n.parse::<f64>().is_ok()
        && words.count() <= 1
}

impl core::fmt::Display for Table {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let n = self.header.len();
        let width = |k: usize| {
            self.rows
                .iter()
                .map(|r| r[k].chars().count())
                .chain([self.header[k].chars().count()])
                .max()
                .unwrap_or(0)
        };
        let widths: Vec<usize> = (0..n).map(width).collect();
        let right: Vec<bool> = (0..n)
            .map(|k| !self.rows.is_empty() && self.rows.iter().all(|r| is_number(&r[k])))
            .collect();
        let line = |cells: &[String], head: bool| {
            let mut text = String::from(" ");
            for (k, c) in cells.iter().enumerate() {
                let w = widths[k];
                let _ = if right[k] && !head {
                    write!(text, " {c:>w$} ")
                } else {
                    write!(text, " {c:<w$} ")
                };
            }
            text.trim_end().to_owned()
        };
        let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
        // No newline after the last line: the caller's println! adds it.
        write!(f, "{}\n{}", line(&self.header, true), line(&rule, true))?;
        for r in &self.rows {
            write!(f, "\n{}", line(r, false))?;
        }
        Ok(())
    }
}

/// `v` with `decimals` decimals and its unit (`"73.93 m"`), for people: never `-0.00` (a
/// value that rounds to zero is unsigned), and `missing` in place of a non-finite value
/// ("not reached", "leg not flown").
#[must_use]
pub fn number(v: f64, decimals: usize, unit: &str, missing: &str) -> String {
    if !v.is_finite() {
        return missing.to_owned();
    }
    let mut s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].bytes().all(|b| b == b'0' || b == b'.') {
        s.remove(0);
    }
    if !unit.is_empty() {
        s.push(' ');
        s.push_str(unit);
    }
    s
}

/// Why a flight ended, in words with the time: `done` (what the schedule's end means:
/// "profile complete") when the control law ended it, else "ground contact at 17.0 s" or
/// "end time reached at 200.0 s".
#[must_use]
pub fn stop_text(recording: &Recording, done: &str) -> String {
    use mav_dynamics::StopReason;
    let t = recording.final_time_s;
    match recording.stop {
        StopReason::ControlLaw => format!("{done} at {t:.1} s"),
        StopReason::GroundContact => format!("ground contact at {t:.1} s"),
        StopReason::Time => format!("end time reached at {t:.1} s"),
    }
}

/// The mode changes of a flight as a [`Table`]: time, mode, altitude, airspeed, heading,
/// bank and position at each mode's entry.
#[must_use]
pub fn mode_changes<M: PartialEq + core::fmt::Display>(flight: &Flight<M>) -> Table {
    let mut t = Table::new(&[
        "t [s]",
        "mode entered",
        "h [m]",
        "V [m/s]",
        "heading [deg]",
        "bank [deg]",
        "north [m]",
        "east [m]",
    ]);
    let s = &flight.recording.samples;
    for (i, x) in s.iter().enumerate() {
        if i > 0 && flight.modes[i] == flight.modes[i - 1] {
            continue;
        }
        let e = x.state.euler();
        t.row(&[
            &number(x.t_s, 1, "", "-"),
            &flight.modes[i].to_string(),
            &number(x.state.altitude_m(), 2, "", "-"),
            &number(x.air.airspeed_mps, 2, "", "-"),
            &number(e.yaw_rad.to_degrees(), 2, "", "-"),
            &number(e.roll_rad.to_degrees(), 2, "", "-"),
            &number(x.state.position_ned.north(), 1, "", "-"),
            &number(x.state.position_ned.east(), 1, "", "-"),
        ]);
    }
    t
}

/// The displacement-autopilot loops of thesis ch.4 sec.7 on the printed transfer functions and
/// their root loci, as the linear examples print and plot them.
#[derive(Debug, Clone)]
pub struct ThesisLoci {
    /// Pitch loop `K_a/(s + 10) (-G)` with `G` = theta/dHT of eq 4.56 (`thesis_loop`).
    pub pitch: TransferFunction,
    /// Its root locus for `0 <= K_a <= 10`.
    pub pitch_locus: RootLocus,
    /// Altitude loop `K_a/(s + 10) (-G)` with `G` = h/dHT of eq 4.62.
    pub altitude: TransferFunction,
    /// Its root locus for `0 <= K_a <= 0.2`.
    pub altitude_locus: RootLocus,
}

/// The pitch and altitude loops of thesis ch.4 sec.7 and their root loci ([`ThesisLoci`]).
///
/// # Errors
/// A printed transfer function that does not build, or a root locus that fails.
pub fn thesis_loci() -> Result<ThesisLoci, LinearError> {
    let g456 = TransferFunction::from_coefficients(&printed::EQ_4_56_NUM, &printed::EQ_4_56_DEN)?;
    let g462 = TransferFunction::from_coefficients(&printed::EQ_4_62_NUM, &printed::EQ_4_62_DEN)?;
    let (pitch, altitude) = (thesis_loop(&g456), thesis_loop(&g462));
    let locus = |l: &TransferFunction, k_max: f64| {
        root_locus(
            l,
            &RootLocusOptions {
                k_max: Some(k_max),
                ..Default::default()
            },
        )
    };
    Ok(ThesisLoci {
        pitch_locus: locus(&pitch, 10.0)?,
        altitude_locus: locus(&altitude, 0.2)?,
        pitch,
        altitude,
    })
}

/// SVG of the root locus `rl` of the loop `l`: one line per branch (colours of [`PALETTE`]),
/// the open-loop poles of `l`, and the critical gains of `rl` (imaginary- and real-axis
/// points with their mirror images), on `Re s` in `re_range` and `Im s` in `±im_max`.
#[must_use]
pub fn root_locus_svg(
    title: &str,
    l: &TransferFunction,
    rl: &RootLocus,
    re_range: (f64, f64),
    im_max: f64,
) -> String {
    let mut p = Plot::new(title, "Re s", "Im s");
    for b in 0..rl.points[0].roots.len() {
        let pts = rl
            .points
            .iter()
            .map(|pt| (pt.roots[b].re, pt.roots[b].im))
            .collect();
        p = p.line(
            &format!("branch {}", b + 1),
            PALETTE[b % PALETTE.len()],
            pts,
        );
    }
    p = p.markers(
        "open-loop poles",
        "black",
        l.poles().iter().map(|z| (z.re, z.im)).collect(),
    );
    let crit = rl
        .imaginary_axis
        .iter()
        .chain(&rl.real_axis)
        .flat_map(|c| [(c.s.re, c.s.im), (c.s.re, -c.s.im)])
        .collect();
    p = p.markers("critical gains", "#e377c2", crit);
    p.x_range = Some(re_range);
    p.y_range = Some((-im_max, im_max));
    p.to_svg()
}

/// The output directory of an example: `target/mav-out/<example>/` under the workspace root.
#[must_use]
pub fn out_dir(example: &str) -> PathBuf {
    // crates/mav-sim -> the workspace root.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .unwrap_or(Path::new("."));
    root.join("target/mav-out").join(example)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_quantiles_and_histogram() {
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(quantiles(&v), (0.0, 50.0, 95.0, 100.0));
        let svg = histogram_svg("h", "x", &v, 10);
        assert!(svg.starts_with("<svg") && svg.contains("101 runs"));
        assert!(quantiles(&[f64::NAN]).0.is_nan());
    }

    /// Thesis ch.4 sec.7.1-7.2: the short period enters the RHP at K_a "about 6.5" (2 %), the
    /// altitude loop's phugoid goes unstable above 0.062 (5 %); reproduced 6.541 and 0.0604.
    #[test]
    fn val_thesis_loci_critical_gains_and_svg() {
        let t = thesis_loci().unwrap();
        let first = |v: &[mav_linear::root_locus::CriticalPoint]| v.first().map(|c| c.gain);
        let ka_sp = first(&t.pitch_locus.imaginary_axis).unwrap();
        let ka_h = first(&t.altitude_locus.imaginary_axis).unwrap();
        assert!((ka_sp - 6.5).abs() < 0.02 * 6.5, "{ka_sp}");
        assert!((ka_h - 0.062).abs() < 0.05 * 0.062, "{ka_h}");
        let svg = root_locus_svg("pitch", &t.pitch, &t.pitch_locus, (-16.0, 4.0), 15.0);
        let n = t.pitch_locus.points[0].roots.len();
        assert_eq!(n, 5); // 4 states + the servo pole of K_a/(s + 10)
        assert!(svg.contains("branch 5") && !svg.contains("branch 6"));
        assert!(svg.contains("open-loop poles") && svg.contains("critical gains"));
    }

    #[test]
    fn analytic_decimate_keeps_ends() {
        let pts: Vec<(f64, f64)> = (0..5001).map(|i| (f64::from(i), 0.0)).collect();
        let d = decimate(pts);
        assert!(d.len() <= MAX_PLOT_POINTS + 1);
        assert_eq!(d.first().unwrap().0, 0.0);
        assert_eq!(d.last().unwrap().0, 5000.0);
    }
}

/// The last time `(t, y)` lies outside `target ± band` (the settling time counted from
/// `points[0].0`; 0 if it never leaves the band).
#[must_use]
pub fn settling_time_s(points: &[(f64, f64)], target: f64, band: f64) -> f64 {
    let t0 = points.first().map_or(0.0, |p| p.0);
    points
        .iter()
        .rev()
        .find(|p| (p.1 - target).abs() > band)
        .map_or(0.0, |p| p.0 - t0)
}

/// Circle figures of a turning flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnFigures {
    /// Mean turn rate, rad/s (heading change over the flight time).
    pub rate_radps: f64,
    /// Time per circle, s.
    pub period_s: f64,
    /// Mean radius about the mean centre, m, in the frame moving with the horizontal wind.
    pub radius_m: f64,
    /// Largest gap between the position and the position one period later, m (in the frame
    /// moving with the wind): how alike successive circles are.
    pub circle_gap_m: f64,
}

/// The circle figures of a flight of whole circles, positions taken relative to the air mass
/// moving at (`wind_north_mps`, `wind_east_mps`).
#[must_use]
pub fn turn_figures<M>(flight: &Flight<M>, wind_north_mps: f64, wind_east_mps: f64) -> TurnFigures {
    let s = &flight.recording.samples;
    let air = |i: usize| {
        let p = s[i].state.position_ned;
        (
            p.north() - wind_north_mps * s[i].t_s,
            p.east() - wind_east_mps * s[i].t_s,
        )
    };
    let mut turned = 0.0;
    for w in s.windows(2) {
        turned += mav_control::wrap_angle(w[1].state.euler().yaw_rad - w[0].state.euler().yaw_rad);
    }
    let t = s.last().map_or(0.0, |x| x.t_s) - s.first().map_or(0.0, |x| x.t_s);
    let rate_radps = turned.abs() / t;
    let period_s = core::f64::consts::TAU / rate_radps;
    let n = s.len() as f64;
    let (cn, ce) = (0..s.len()).fold((0.0, 0.0), |a, i| {
        let (pn, pe) = air(i);
        (a.0 + pn / n, a.1 + pe / n)
    });
    let radius_m = (0..s.len())
        .map(|i| {
            let (pn, pe) = air(i);
            (pn - cn).hypot(pe - ce)
        })
        .sum::<f64>()
        / n;
    let dt = if s.len() > 1 {
        s[1].t_s - s[0].t_s
    } else {
        1.0
    };
    let k = (period_s / dt).round() as usize;
    let circle_gap_m = (0..s.len().saturating_sub(k))
        .map(|i| {
            let (a, b) = (air(i), air(i + k));
            (a.0 - b.0).hypot(a.1 - b.1)
        })
        .fold(0.0, f64::max);
    TurnFigures {
        rate_radps,
        period_s,
        radius_m,
        circle_gap_m,
    }
}

/// Summary figures of the combined profile (`flights::combined_schedule`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileFigures {
    /// Largest |h − h_ref| in the cruise leg and in the return leg, from their entry, m (NaN
    /// for a leg not flown).
    pub cruise_altitude_error_m: [f64; 2],
    /// |heading − (entry heading + pi)| at the return-leg entry and at the end of the return
    /// leg, rad (the reversal of the half turn; NaN without a return leg).
    pub reversal_error_rad: [f64; 2],
    /// Radius of the least-squares circle through the ground track of the turn, m (NaN
    /// without three turn samples).
    pub turn_radius_m: f64,
    /// Flight time, s.
    pub duration_s: f64,
}

/// Radius of the least-squares (Kasa) circle `x² + y² + D x + E y + F = 0` through `pts`.
fn circle_radius(pts: &[(f64, f64)]) -> f64 {
    if pts.len() < 3 {
        return f64::NAN;
    }
    // Centred coordinates keep the normal equations well conditioned.
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for &(x, y) in pts {
        let (x, y) = (x - mx, y - my);
        let row = [x, y, 1.0];
        let z = -(x * x + y * y);
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
            r[i] += row[i] * z;
        }
    }
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d0 = det(&m);
    if d0 == 0.0 || !d0.is_finite() {
        return f64::NAN;
    }
    let solve = |k: usize| {
        let mut a = m;
        for (i, row) in a.iter_mut().enumerate() {
            row[k] = r[i];
        }
        det(&a) / d0
    };
    let (d, e, f) = (solve(0), solve(1), solve(2));
    (d * d / 4.0 + e * e / 4.0 - f).sqrt()
}

/// The summary figures of a combined-profile flight.
#[must_use]
pub fn profile_figures(flight: &Flight<crate::flights::ProfileMode>) -> ProfileFigures {
    use crate::flights::ProfileMode;
    let s = &flight.recording.samples;
    let in_mode = |m: ProfileMode| (0..s.len()).filter(move |&i| flight.modes[i] == m);
    let leg_error = |m: ProfileMode| {
        in_mode(m)
            .map(|i| (s[i].state.altitude_m() - flight.references[i].altitude_m).abs())
            .fold(f64::NAN, f64::max)
    };
    let turn: Vec<(f64, f64)> = in_mode(ProfileMode::Turn)
        .map(|i| {
            (
                s[i].state.position_ned.north(),
                s[i].state.position_ned.east(),
            )
        })
        .collect();
    let reversal_error_rad = match (
        in_mode(ProfileMode::Turn).next(),
        in_mode(ProfileMode::Return).next(),
        in_mode(ProfileMode::Return).next_back(),
    ) {
        (Some(t0), Some(r0), Some(r1)) => {
            let target = s[t0].state.euler().yaw_rad + core::f64::consts::PI;
            let err = |i: usize| mav_control::wrap_angle(s[i].state.euler().yaw_rad - target).abs();
            [err(r0), err(r1)]
        }
        _ => [f64::NAN; 2],
    };
    ProfileFigures {
        cruise_altitude_error_m: [
            leg_error(ProfileMode::Cruise),
            leg_error(ProfileMode::Return),
        ],
        reversal_error_rad,
        turn_radius_m: circle_radius(&turn),
        duration_s: flight.recording.final_time_s,
    }
}

#[cfg(test)]
mod profile_tests {
    use super::circle_radius;

    #[test]
    fn analytic_circle_fit_of_a_half_circle() {
        let pts: Vec<(f64, f64)> = (0..=50)
            .map(|k| {
                let a = core::f64::consts::PI * f64::from(k) / 50.0;
                (1000.0 + 75.0 * a.cos(), -300.0 + 75.0 * a.sin())
            })
            .collect();
        assert!((circle_radius(&pts) - 75.0).abs() < 1e-9);
        assert!(circle_radius(&pts[..2]).is_nan());
    }
}

/// Writes series sampled on one time grid as CSV: a `t_s` column (from the first series) and
/// one column per series, headed by its name. Series shorter than the first leave their cells
/// empty.
///
/// # Errors
/// The writer's.
pub fn write_series_csv<W: std::io::Write>(
    series: &[(&str, &[(f64, f64)])],
    w: W,
) -> std::io::Result<()> {
    let header: Vec<&str> = core::iter::once("t_s")
        .chain(series.iter().map(|(name, _)| *name))
        .collect();
    let mut csv = CsvWriter::new(w, &header)?;
    let n = series.first().map_or(0, |s| s.1.len());
    let mut row = Vec::with_capacity(header.len());
    for k in 0..n {
        row.clear();
        row.push(Cell::Number(series[0].1[k].0));
        row.extend(series.iter().map(|(_, s)| match s.get(k) {
            Some(p) => Cell::Number(p.1),
            None => Cell::Empty,
        }));
        csv.row(&row)?;
    }
    csv.finish().map(drop)
}
