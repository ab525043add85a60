//! Plots for a report, drawn with `plotters` (SVG backend only): axes with ticks and a light
//! grid, lines (solid or dashed) and markers, a legend with the series' names beside the plot
//! area (never on the data), optional equal axis scales with padding (ground tracks: a metre
//! across is a metre up), start / end markers and direction arrows along a path, translucent
//! bands over spans of x (the flight modes of a time plot) behind the grid and the data, each
//! named in a strip above the plot area and bounded by a thin line, and figures of several
//! panels stacked on one page ([`figure_svg`]).
//!
//! ```text
//! +------------------------------------------------------+----------------+
//! |                      title                           |  ── series 1   |
//! |      band 1       |band 2                            |  - - series 2  |
//! |   y |  ~~~~~~~~~~~|~~~~~~~~~~~                       |  ○ start       |
//! |     +--------------------------------- x             |  □ end         |
//! +------------------------------------------------------+----------------+
//! ```

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Line,
    /// A dashed line (a reference, a command).
    Dashed,
    /// A cross at each point.
    Markers,
}

/// One data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text: what it is, in words.
    pub label: String,
    /// Points `(x, y)`; a non-finite point breaks the line.
    pub points: Vec<(f64, f64)>,
    /// CSS colour, `#rrggbb`.
    pub colour: String,
    /// How it is drawn.
    pub style: Style,
}

/// A shaded span of x with its name (a flight mode on a time plot).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Start, in x units.
    pub from: f64,
    /// End, in x units.
    pub to: f64,
    /// Name written at the top of the band.
    pub label: String,
}

/// A 2-D plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Title.
    pub title: String,
    /// x-axis label, with the unit (`t [s]`).
    pub x_label: String,
    /// y-axis label, with the unit.
    pub y_label: String,
    /// Logarithmic x axis (base 10).
    pub log_x: bool,
    /// Optional fixed x range.
    pub x_range: Option<(f64, f64)>,
    /// Optional fixed y range.
    pub y_range: Option<(f64, f64)>,
    /// Series.
    pub series: Vec<Series>,
    /// Equal scales on both axes, the data padded by 5 % on every side.
    pub equal_aspect: bool,
    /// Mark each solid line's start (circle), end (square) and direction (arrows along it).
    pub path_marks: bool,
    /// Shaded spans of x.
    pub bands: Vec<Band>,
}

/// Width of a plot, px.
pub const WIDTH_PX: u32 = 860;
/// Height of a single plot, px.
pub const HEIGHT_PX: u32 = 460;
/// Height of one panel of a [`figure_svg`], px.
pub const PANEL_HEIGHT_PX: u32 = 230;
/// Width of the legend column to the right of the plot area, px.
const LEGEND_PX: u32 = 230;
/// Margin around the chart, px.
const MARGIN_PX: u32 = 8;
/// Height of the x-axis label area, px.
const X_LABELS_PX: u32 = 40;
/// Width of the y-axis label area, px.
const Y_LABELS_PX: u32 = 64;
/// Characters of a legend line before it wraps.
const LEGEND_CHARS: usize = 30;

/// Band fills, drawn at [`BAND_OPACITY`] behind the grid and the data.
const BAND_FILLS: [RGBColor; 2] = [RGBColor(176, 198, 234), RGBColor(228, 205, 160)];
/// Opacity of a band's fill: the grid and every series show through it.
const BAND_OPACITY: f64 = 0.3;
/// Height of the strip above the plot area that names the bands (two rows), px.
const BAND_LABELS_PX: u32 = 28;

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type Failed = Box<dyn std::error::Error>;

impl Plot {
    /// A new empty plot.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            log_x: false,
            x_range: None,
            y_range: None,
            series: Vec::new(),
            equal_aspect: false,
            path_marks: false,
            bands: Vec::new(),
        }
    }

    fn with(mut self, label: &str, colour: &str, points: Vec<(f64, f64)>, style: Style) -> Self {
        self.series.push(Series {
            label: label.to_owned(),
            points,
            colour: colour.to_owned(),
            style,
        });
        self
    }

    /// Adds a solid line.
    pub fn line(self, label: &str, colour: &str, points: Vec<(f64, f64)>) -> Self {
        self.with(label, colour, points, Style::Line)
    }

    /// Adds a dashed line.
    pub fn dashed(self, label: &str, colour: &str, points: Vec<(f64, f64)>) -> Self {
        self.with(label, colour, points, Style::Dashed)
    }

    /// Adds a marker series.
    pub fn markers(self, label: &str, colour: &str, points: Vec<(f64, f64)>) -> Self {
        self.with(label, colour, points, Style::Markers)
    }

    fn tx(&self, x: f64) -> f64 {
        if self.log_x { x.log10() } else { x }
    }

    /// Renders the plot as an SVG document.
    #[must_use]
    pub fn to_svg(&self) -> String {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
            // Drawing into a String cannot fail; a failure would leave the part drawn so far.
            let _ = root
                .fill(&WHITE)
                .map_err(Failed::from)
                .and_then(|()| self.draw(&root, &root));
        }
        svg
    }

    /// The x and y ranges shown, in plotted units (log10 for a log axis).
    fn ranges(&self, plot_px: (u32, u32)) -> ((f64, f64), (f64, f64)) {
        let finite = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| (self.tx(p.0), p.1)))
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in finite {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        let widen = |a: f64, b: f64| {
            if a.is_finite() && b.is_finite() && b > a {
                (a, b)
            } else {
                let m = if a.is_finite() { a } else { 0.0 };
                (m - 1.0, m + 1.0)
            }
        };
        let ((mut x0, mut x1), (mut y0, mut y1)) = (widen(x0, x1), widen(y0, y1));
        // A nearly constant signal (an airspeed held to 1e-5 m/s) spans at least 1e-3 of its
        // size, so that its tick labels (4 decimals) differ.
        let least = 1e-3 * y0.abs().max(y1.abs()).max(1.0);
        if !self.equal_aspect && y1 - y0 < least {
            let m = (y0 + y1) / 2.0;
            (y0, y1) = (m - least / 2.0, m + least / 2.0);
        }
        let pad = |a: f64, b: f64| (a - 0.05 * (b - a), b + 0.05 * (b - a));
        (y0, y1) = pad(y0, y1);
        if self.equal_aspect {
            (x0, x1) = pad(x0, x1);
            // One scale for both axes: the larger metres-per-pixel, the other axis widened
            // about its centre.
            let (w, h) = (f64::from(plot_px.0.max(1)), f64::from(plot_px.1.max(1)));
            let s = ((x1 - x0) / w).max((y1 - y0) / h);
            let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
            (x0, x1) = (cx - s * w / 2.0, cx + s * w / 2.0);
            (y0, y1) = (cy - s * h / 2.0, cy + s * h / 2.0);
        }
        if let Some((a, b)) = self.x_range {
            (x0, x1) = widen(self.tx(a), self.tx(b));
        }
        if let Some((a, b)) = self.y_range {
            (y0, y1) = widen(a, b);
        }
        ((x0, x1), (y0, y1))
    }

    /// Draws the plot into `area`; `root` is the whole page (pixel coordinates).
    fn draw(&self, area: &Area<'_>, root: &Area<'_>) -> Result<(), Failed> {
        let (w, _) = area.dim_in_pixel();
        let (chart_area, legend) = area.split_horizontally(w.saturating_sub(LEGEND_PX));
        let chart_area = chart_area.titled(&self.title, ("sans-serif", 15))?;
        let (cw, ch) = chart_area.dim_in_pixel();
        let strip = if self.bands.is_empty() {
            0
        } else {
            BAND_LABELS_PX
        };
        let plot_px = (
            cw.saturating_sub(2 * MARGIN_PX + Y_LABELS_PX),
            ch.saturating_sub(2 * MARGIN_PX + X_LABELS_PX + strip),
        );
        let ((x0, x1), (y0, y1)) = self.ranges(plot_px);
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(MARGIN_PX)
            .margin_top(MARGIN_PX + strip)
            .x_label_area_size(X_LABELS_PX)
            .y_label_area_size(Y_LABELS_PX)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        // The bands first: the grid and the data are drawn over them.
        let mut label_ends = [i32::MIN; 2];
        for (k, b) in self.bands.iter().enumerate() {
            let (a, z) = (self.tx(b.from).max(x0), self.tx(b.to).min(x1));
            if z <= a {
                continue;
            }
            let fill = BAND_FILLS[k % BAND_FILLS.len()].mix(BAND_OPACITY).filled();
            chart.draw_series(std::iter::once(Rectangle::new([(a, y0), (z, y1)], fill)))?;
            if a > x0 {
                let edge = RGBColor(150, 150, 150).stroke_width(1);
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(a, y0), (a, y1)],
                    edge,
                )))?;
            }
            // The name above the plot area from the band's start, in the lower row of the
            // strip, or the upper one if it would run into the name before (a name that fits
            // in neither is left out; the band keeps its edge line).
            let (left, top) = chart.backend_coord(&(a, y1));
            let width = 6 * i32::try_from(b.label.chars().count()).unwrap_or(i32::MAX / 8);
            let x = left + 3;
            if let Some(row) = (0..label_ends.len()).find(|&r| x > label_ends[r]) {
                let y = top - 14 - 13 * i32::try_from(row).unwrap_or(0);
                root.draw(&Text::new(
                    b.label.clone(),
                    (x, y),
                    ("sans-serif", 11).into_font().color(&RGBColor(70, 70, 70)),
                ))?;
                label_ends[row] = x + width + 4;
            }
        }
        let log = self.log_x;
        // A log axis is labelled at the decades only (its other ticks, 3.1623 and the like,
        // keep their grid line).
        let x_fmt = move |v: &f64| {
            if !log {
                tick(*v)
            } else if (v - v.round()).abs() < 1e-9 {
                tick(10f64.powf(v.round()))
            } else {
                String::new()
            }
        };
        let y_fmt = |v: &f64| tick(*v);
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(218, 218, 218))
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .draw()?;
        let inside = |x: f64, y: f64| {
            x.is_finite() && y.is_finite() && (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
        };
        for s in &self.series {
            let c = colour(&s.colour);
            let pts: Vec<(f64, f64)> = s.points.iter().map(|p| (self.tx(p.0), p.1)).collect();
            match s.style {
                Style::Markers => {
                    let crosses = pts.iter().filter(|p| inside(p.0, p.1));
                    chart.draw_series(crosses.map(|p| Cross::new(*p, 4, c.stroke_width(2))))?;
                }
                Style::Line | Style::Dashed => {
                    for seg in pts.split(|p| !inside(p.0, p.1)).filter(|g| g.len() > 1) {
                        if s.style == Style::Line {
                            chart.draw_series(LineSeries::new(
                                seg.iter().copied(),
                                c.stroke_width(2),
                            ))?;
                        } else {
                            let st = c.stroke_width(1);
                            chart.draw_series(DashedLineSeries::new(
                                seg.iter().copied(),
                                6,
                                4,
                                st,
                            ))?;
                        }
                    }
                    if self.path_marks && s.style == Style::Line {
                        let px: Vec<(i32, i32)> = pts
                            .iter()
                            .filter(|p| inside(p.0, p.1))
                            .map(|p| chart.backend_coord(p))
                            .collect();
                        path_marks(root, &px, c)?;
                    }
                }
            }
        }
        self.legend(&legend, plot_px.1)
    }

    /// The legend column: one entry per named series, then the path marks' meaning.
    fn legend(&self, area: &Area<'_>, _plot_h: u32) -> Result<(), Failed> {
        let font = ("sans-serif", 12).into_font();
        let mut y = 40;
        let mut entry = |draw: &dyn Fn(&Area<'_>, i32) -> Result<(), Failed>, text: &str| {
            draw(area, y)?;
            for line in wrap(text, LEGEND_CHARS) {
                area.draw(&Text::new(line, (42, y - 7), font.clone()))?;
                y += 15;
            }
            y += 5;
            Ok::<(), Failed>(())
        };
        for s in self.series.iter().filter(|s| !s.label.is_empty()) {
            let c = colour(&s.colour);
            match s.style {
                Style::Line => entry(
                    &|a, y| Ok(a.draw(&PathElement::new(vec![(8, y), (36, y)], c.stroke_width(2)))?),
                    &s.label,
                )?,
                Style::Dashed => entry(
                    &|a, y| {
                        let p =
                            DashedPathElement::new(vec![(8, y), (36, y)], 6, 4, c.stroke_width(1));
                        Ok(a.draw(&p)?)
                    },
                    &s.label,
                )?,
                Style::Markers => entry(
                    &|a, y| Ok(a.draw(&Cross::new((22, y), 4, c.stroke_width(2)))?),
                    &s.label,
                )?,
            }
        }
        if self.path_marks {
            let grey = RGBColor(60, 60, 60);
            entry(
                &|a, y| Ok(a.draw(&Circle::new((22, y), 5, grey.stroke_width(2)))?),
                "start",
            )?;
            entry(
                &|a, y| Ok(a.draw(&Rectangle::new([(17, y - 5), (27, y + 5)], grey.filled()))?),
                "end",
            )?;
            entry(
                &|a, y| {
                    Ok(a.draw(&Polygon::new(
                        arrow((22.0, y as f64), (1.0, 0.0)),
                        grey.filled(),
                    ))?)
                },
                "direction of flight",
            )?;
        }
        Ok(())
    }
}

/// A figure of `panels` stacked top to bottom under one `title` (the thesis's multi-signal
/// figures), each panel with its own axes, bands and legend.
#[must_use]
pub fn figure_svg(title: &str, panels: &[Plot]) -> String {
    let n = u32::try_from(panels.len().max(1)).unwrap_or(u32::MAX);
    let height = 36 + PANEL_HEIGHT_PX.saturating_mul(n);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH_PX, height)).into_drawing_area();
        let drawn = (|| -> Result<(), Failed> {
            root.fill(&WHITE)?;
            let body = root.titled(title, ("sans-serif", 17))?;
            for (p, area) in panels
                .iter()
                .zip(body.split_evenly((panels.len().max(1), 1)))
            {
                p.draw(&area, &root)?;
            }
            Ok(())
        })();
        let _ = drawn; // into a String it cannot fail
    }
    svg
}

/// Start circle, end square and about six arrows along the path `px` (pixels).
fn path_marks(root: &Area<'_>, px: &[(i32, i32)], c: RGBColor) -> Result<(), Failed> {
    let (Some(&first), Some(&last)) = (px.first(), px.last()) else {
        return Ok(());
    };
    let length: f64 = px.windows(2).map(|w| dist(w[0], w[1])).sum();
    if length > 0.0 {
        let every = length / 6.0;
        let mut next = every / 2.0;
        let mut run = 0.0;
        for w in px.windows(2) {
            let d = dist(w[0], w[1]);
            while d > 0.0 && run + d >= next {
                let f = (next - run) / d;
                let at = (
                    f64::from(w[0].0) + f * f64::from(w[1].0 - w[0].0),
                    f64::from(w[0].1) + f * f64::from(w[1].1 - w[0].1),
                );
                let dir = (
                    f64::from(w[1].0 - w[0].0) / d,
                    f64::from(w[1].1 - w[0].1) / d,
                );
                root.draw(&Polygon::new(arrow(at, dir), c.filled()))?;
                next += every;
            }
            run += d;
        }
    }
    root.draw(&Circle::new(first, 6, WHITE.filled()))?;
    root.draw(&Circle::new(first, 6, c.stroke_width(2)))?;
    root.draw(&Rectangle::new(
        [(last.0 - 5, last.1 - 5), (last.0 + 5, last.1 + 5)],
        c.filled(),
    ))?;
    Ok(())
}

fn dist(a: (i32, i32), b: (i32, i32)) -> f64 {
    f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1))
}

/// A filled arrow head at `at` pointing along the unit vector `dir` (pixels).
fn arrow(at: (f64, f64), dir: (f64, f64)) -> Vec<(i32, i32)> {
    let (l, w) = (9.0, 4.5);
    let tip = (at.0 + dir.0 * l / 2.0, at.1 + dir.1 * l / 2.0);
    let back = (at.0 - dir.0 * l / 2.0, at.1 - dir.1 * l / 2.0);
    let n = (-dir.1, dir.0);
    [
        tip,
        (back.0 + n.0 * w, back.1 + n.1 * w),
        (back.0 - n.0 * w, back.1 - n.1 * w),
    ]
    .iter()
    .map(|p| (p.0.round() as i32, p.1.round() as i32))
    .collect()
}

/// `#rrggbb` as a colour (anything else is black).
fn colour(css: &str) -> RGBColor {
    let hex = css.strip_prefix('#').filter(|h| h.len() == 6);
    let byte = |k: usize| hex.and_then(|h| u8::from_str_radix(&h[k..k + 2], 16).ok());
    match (byte(0), byte(2), byte(4)) {
        (Some(r), Some(g), Some(b)) => RGBColor(r, g, b),
        _ => BLACK,
    }
}

/// A tick label: no trailing zeros, no `-0`, an exponent only for very large or small values.
fn tick(t: f64) -> String {
    if t.abs() < 1e-12 {
        "0".to_owned()
    } else if t.abs() >= 1e5 || t.abs() < 1e-3 {
        format!("{t:.1e}")
    } else {
        let s = format!("{t:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

/// `text` in lines of at most `n` characters, broken at spaces.
fn wrap(text: &str, n: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let cur = lines.last_mut().expect("never empty");
        if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > n {
            lines.push(word.to_owned());
        } else {
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polyline of colour `#hex` in `svg`, as pixel points.
    fn polyline(svg: &str, hex: &str) -> Vec<(f64, f64)> {
        let tag = svg
            .split("<polyline")
            .find(|t| t.contains(&format!("stroke=\"{hex}\"")))
            .expect("the series' polyline");
        let pts = tag
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        pts.split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }

    fn extent(p: &[(f64, f64)]) -> (f64, f64) {
        let span = |f: fn(&(f64, f64)) -> f64| {
            let (a, b) = p
                .iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            b - a
        };
        (span(|q| q.0), span(|q| q.1))
    }

    /// A 400 m x 100 m rectangle flown as a track: with equal scales its pixel width is 4 times
    /// its pixel height (within the 1 px rounding of the SVG's integer coordinates over about
    /// 130 px: 1.5 %); without, the plot area's own aspect stretches it.
    #[test]
    fn analytic_equal_aspect_from_the_svg_coordinates() {
        let rect = vec![
            (0.0, 0.0),
            (400.0, 0.0),
            (400.0, 100.0),
            (0.0, 100.0),
            (0.0, 0.0),
        ];
        let mut p = Plot::new("track", "east [m]", "north [m]").line("track", "#1f77b4", rect);
        p.equal_aspect = true;
        p.path_marks = true;
        let (w, h) = extent(&polyline(&p.to_svg(), "#1F77B4"));
        assert!((w / h - 4.0).abs() < 0.015 * 4.0, "{w} x {h} px");
        p.equal_aspect = false;
        let (w, h) = extent(&polyline(&p.to_svg(), "#1F77B4"));
        assert!((w / h - 4.0).abs() > 0.5, "{w} x {h} px");
    }

    #[test]
    fn analytic_svg_is_well_formed_with_legend_bands_and_marks() {
        let mut p = Plot::new("t <1>", "x", "y")
            .line(
                "first & only",
                "#d62728",
                vec![(0.0, 0.0), (1.0, 1.0), (f64::NAN, 0.0), (2.0, 0.5)],
            )
            .dashed("reference", "#999999", vec![(0.0, 0.5), (2.0, 0.5)])
            .markers("b", "#1f77b4", vec![(0.5, 0.5)]);
        p.bands = vec![Band {
            from: 0.0,
            to: 1.0,
            label: "climb".into(),
        }];
        p.path_marks = true;
        let svg = p.to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("t &lt;1&gt;") && svg.contains("first &amp; only"));
        assert!(svg.contains("climb") && svg.contains("direction of flight"));
        let f = figure_svg("two", &[p.clone(), p]);
        assert_eq!(f.matches("reference").count(), 2);
    }

    /// The mode bands do not hide the data: their fill is translucent and drawn before the
    /// grid and the series (later SVG elements are on top); each band after the first has an
    /// edge line, and the names sit above the plot area (above the series' highest pixel).
    #[test]
    fn req_bands_are_translucent_behind_the_data_and_named_above_it() {
        let mut p = Plot::new("bands", "t [s]", "h [m]").line(
            "altitude",
            "#d62728",
            vec![(0.0, 1.0), (5.0, 2.0), (10.0, 2.0)],
        );
        p.bands = vec![
            Band {
                from: 0.0,
                to: 5.0,
                label: "climb".into(),
            },
            Band {
                from: 5.0,
                to: 10.0,
                label: "cruise".into(),
            },
        ];
        let svg = p.to_svg();
        let fills: Vec<usize> = svg.match_indices("opacity=\"0.3\"").map(|m| m.0).collect();
        assert_eq!(fills.len(), 2, "{svg}");
        let line = svg.find("stroke=\"#D62728\"").expect("the series");
        assert!(fills.iter().all(|&f| f < line), "a band over the data");
        let grid = svg.find("stroke=\"#DADADA\"").expect("the grid");
        assert!(fills.iter().all(|&f| f < grid), "a band over the grid");
        assert_eq!(
            svg.matches("stroke=\"#969696\"").count(),
            1,
            "one edge line"
        );
        let top = polyline(&svg, "#D62728")
            .iter()
            .map(|q| q.1)
            .fold(f64::INFINITY, f64::min);
        for name in ["climb", "cruise"] {
            let text = svg.split("<text").find(|t| t.contains(name)).unwrap();
            let y: f64 = text
                .split("y=\"")
                .nth(1)
                .and_then(|v| v.split('"').next())
                .unwrap()
                .parse()
                .unwrap();
            assert!(y < top, "{name} at y {y} px, the data from {top} px");
        }
    }

    /// A log axis is labelled at its decades only.
    #[test]
    fn analytic_log_axis_labels_the_decades() {
        let mut p = Plot::new("bode", "omega [rad/s]", "|G| [dB]").line(
            "G",
            "#1f77b4",
            vec![(0.01, 0.0), (1000.0, -60.0)],
        );
        p.log_x = true;
        let svg = p.to_svg();
        let texts: Vec<&str> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| t.split('>').nth(1)?.split('<').next())
            .map(str::trim)
            .collect();
        for decade in ["0.01", "0.1", "1", "10", "100", "1000"] {
            assert!(texts.contains(&decade), "{decade} missing: {texts:?}");
        }
        assert!(
            !texts.iter().any(|t| t.contains("3.1623")),
            "a label between decades: {texts:?}"
        );
    }

    #[test]
    fn analytic_ticks_and_wrapping() {
        assert_eq!(tick(-1e-15), "0");
        assert_eq!(tick(2.5), "2.5");
        assert_eq!(tick(-100.0), "-100");
        assert_eq!(wrap("a bb ccc dddd", 6), ["a bb", "ccc", "dddd"]);
    }
}
