//! A small dependency-free SVG writer: axes with ticks, polylines, markers and a legend.
//! Enough for root-locus, Bode and step plots.

use core::fmt::Write;

/// One data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points `(x, y)`; NaN breaks the line.
    pub points: Vec<(f64, f64)>,
    /// CSS colour.
    pub colour: String,
    /// Draw markers (`x`) instead of a line.
    pub markers: bool,
}

/// A 2-D plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Logarithmic x axis (base 10).
    pub log_x: bool,
    /// Optional fixed x range.
    pub x_range: Option<(f64, f64)>,
    /// Optional fixed y range.
    pub y_range: Option<(f64, f64)>,
    /// Series.
    pub series: Vec<Series>,
}

const W: f64 = 640.0;
const H: f64 = 420.0;
const L: f64 = 70.0;
const R: f64 = 20.0;
const T: f64 = 40.0;
const B: f64 = 50.0;

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).abs().max(1e-300);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let start = (lo / step).ceil() as i64;
    let end = (hi / step).floor() as i64;
    (start..=end).map(|i| i as f64 * step).collect()
}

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
        }
    }

    /// Adds a line series.
    pub fn line(mut self, label: &str, colour: &str, points: Vec<(f64, f64)>) -> Self {
        self.series.push(Series {
            label: label.to_owned(),
            points,
            colour: colour.to_owned(),
            markers: false,
        });
        self
    }

    /// Adds a marker series.
    pub fn markers(mut self, label: &str, colour: &str, points: Vec<(f64, f64)>) -> Self {
        self.series.push(Series {
            label: label.to_owned(),
            points,
            colour: colour.to_owned(),
            markers: true,
        });
        self
    }

    fn tx(&self, x: f64) -> f64 {
        if self.log_x { x.log10() } else { x }
    }

    /// Renders the plot as an SVG document.
    pub fn to_svg(&self) -> String {
        let finite = |v: f64| v.is_finite();
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| self.tx(p.0)))
            .filter(|v| finite(*v));
        let ys = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|v| finite(*v));
        let (mut x0, mut x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (mut y0, mut y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if let Some((a, b)) = self.x_range {
            (x0, x1) = (self.tx(a), self.tx(b));
        }
        if let Some((a, b)) = self.y_range {
            (y0, y1) = (a, b);
        }
        if !(x0.is_finite() && x1.is_finite()) || x1 <= x0 {
            let m = if x0.is_finite() { x0 } else { 0.0 };
            (x0, x1) = (m - 1.0, m + 1.0);
        }
        if !(y0.is_finite() && y1.is_finite()) || y1 <= y0 {
            let m = if y0.is_finite() { y0 } else { 0.0 };
            (y0, y1) = (m - 1.0, m + 1.0);
        }
        let pad = 0.05 * (y1 - y0);
        if self.y_range.is_none() {
            y0 -= pad;
            y1 += pad;
        }
        let px = |x: f64| L + (x - x0) / (x1 - x0) * (W - L - R);
        let py = |y: f64| H - B - (y - y0) / (y1 - y0) * (H - T - B);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
            W / 2.0,
            esc(&self.title)
        );
        // grid and ticks
        for t in nice_ticks(x0, x1) {
            let x = px(t);
            let label = if self.log_x {
                format!("1e{t}")
            } else {
                fmt_tick(t)
            };
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{T}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{label}</text>"##,
                H - B,
                H - B + 16.0
            );
        }
        for t in nice_ticks(y0, y1) {
            let y = py(t);
            let _ = writeln!(
                s,
                r##"<line x1="{L}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
                W - R,
                L - 6.0,
                y + 4.0,
                fmt_tick(t)
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{L}" y="{T}" width="{:.1}" height="{:.1}" fill="none" stroke="black"/>"#,
            W - L - R,
            H - T - B
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            (L + W - R) / 2.0,
            H - 12.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
            (T + H - B) / 2.0,
            (T + H - B) / 2.0,
            esc(&self.y_label)
        );
        let inside = |x: f64, y: f64| {
            x.is_finite() && y.is_finite() && (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
        };
        for (i, ser) in self.series.iter().enumerate() {
            if ser.markers {
                for &(x, y) in &ser.points {
                    let x = self.tx(x);
                    if inside(x, y) {
                        let (a, b) = (px(x), py(y));
                        let _ = writeln!(
                            s,
                            r#"<path d="M{:.1} {:.1}L{:.1} {:.1}M{:.1} {:.1}L{:.1} {:.1}" stroke="{}" stroke-width="2"/>"#,
                            a - 4.0,
                            b - 4.0,
                            a + 4.0,
                            b + 4.0,
                            a - 4.0,
                            b + 4.0,
                            a + 4.0,
                            b - 4.0,
                            ser.colour
                        );
                    }
                }
            } else {
                let mut d = String::new();
                let mut pen = false;
                for &(x, y) in &ser.points {
                    let x = self.tx(x);
                    if inside(x, y) {
                        let _ = write!(
                            d,
                            "{}{:.1} {:.1}",
                            if pen { "L" } else { "M" },
                            px(x),
                            py(y)
                        );
                        pen = true;
                    } else {
                        pen = false;
                    }
                }
                let _ = writeln!(
                    s,
                    r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.5"/>"#,
                    ser.colour
                );
            }
            let ly = T + 14.0 + 16.0 * i as f64;
            let _ = writeln!(
                s,
                r#"<rect x="{:.1}" y="{:.1}" width="12" height="3" fill="{}"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                W - R - 170.0,
                ly - 4.0,
                ser.colour,
                W - R - 153.0,
                ly,
                esc(&ser.label)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

fn fmt_tick(t: f64) -> String {
    if t == 0.0 {
        "0".to_owned()
    } else if t.abs() >= 1e4 || t.abs() < 1e-3 {
        format!("{t:.1e}")
    } else {
        let s = format!("{t:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_svg_is_well_formed() {
        let svg = Plot::new("t <1>", "x", "y")
            .line(
                "a",
                "red",
                vec![(0.0, 0.0), (1.0, 1.0), (f64::NAN, 0.0), (2.0, 0.5)],
            )
            .markers("b", "blue", vec![(0.5, 0.5)])
            .to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("t &lt;1&gt;"));
        assert_eq!(svg.matches("<path").count(), 2);
    }
}
