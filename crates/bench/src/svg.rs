//! Hand-written SVG line plots for the HTML report: axes with round-number ticks, labels
//! with units, a legend, limit lines and shapes (cones, car outlines). Output is
//! well-formed XML (every element closed, text escaped), inline in the page.

use std::fmt::Write;

/// Plot size, px.
const WIDTH: f64 = 560.0;
const HEIGHT: f64 = 264.0;
/// Margins: left, right, top, bottom, px.
const MARGIN: (f64, f64, f64, f64) = (62.0, 16.0, 40.0, 44.0);

/// Line colours, in series order (colour-blind-safe, after Okabe and Ito).
pub const COLOURS: [&str; 6] = [
    "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9",
];

/// One line.
pub struct Series {
    /// Legend text.
    pub label: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values.
    pub y: Vec<f64>,
    /// Dashed.
    pub dashed: bool,
    /// Drawn as points, not a line.
    pub points: bool,
}

/// A horizontal limit line.
pub struct Limit {
    /// Its y value.
    pub y: f64,
    /// Its label.
    pub label: String,
}

/// A line plot.
pub struct Plot {
    /// Title, above the plot.
    pub title: String,
    /// x axis label, with its unit.
    pub x_label: String,
    /// y axis label, with its unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Limit lines.
    pub limits: Vec<Limit>,
    /// Extra shapes in data coordinates: closed polygons (car outlines) and points (cones).
    pub polygons: Vec<Vec<(f64, f64)>>,
    /// Cones, data coordinates.
    pub markers: Vec<(f64, f64)>,
    /// Polylines drawn thin and grey (lane edges).
    pub guides: Vec<Vec<(f64, f64)>>,
}

impl Plot {
    /// An empty plot with a title and axis labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            limits: Vec::new(),
            polygons: Vec::new(),
            markers: Vec::new(),
            guides: Vec::new(),
        }
    }

    /// Add a line.
    pub fn line(mut self, label: &str, x: &[f64], y: Vec<f64>) -> Self {
        self.series.push(Series {
            label: label.into(),
            x: x.to_vec(),
            y,
            dashed: false,
            points: false,
        });
        self
    }

    /// Add a dashed line.
    pub fn dashed(mut self, label: &str, x: &[f64], y: Vec<f64>) -> Self {
        self.series.push(Series {
            label: label.into(),
            x: x.to_vec(),
            y,
            dashed: true,
            points: false,
        });
        self
    }

    /// Add points.
    pub fn points(mut self, label: &str, x: &[f64], y: Vec<f64>) -> Self {
        self.series.push(Series {
            label: label.into(),
            x: x.to_vec(),
            y,
            dashed: false,
            points: true,
        });
        self
    }

    /// Add a limit line.
    pub fn limit(mut self, y: f64, label: &str) -> Self {
        self.limits.push(Limit {
            y,
            label: label.into(),
        });
        self
    }

    /// Whether it has anything to draw.
    pub fn is_empty(&self) -> bool {
        self.series
            .iter()
            .all(|s| s.y.iter().all(|v| !v.is_finite()))
            && self.polygons.is_empty()
            && self.markers.is_empty()
    }

    /// The data's range, x and y, padded.
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for s in &self.series {
            for (x, y) in s.x.iter().zip(&s.y) {
                if x.is_finite() && y.is_finite() {
                    xs.push(*x);
                    ys.push(*y);
                }
            }
        }
        for p in self
            .polygons
            .iter()
            .flatten()
            .chain(&self.markers)
            .chain(self.guides.iter().flatten())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
        {
            xs.push(p.0);
            ys.push(p.1);
        }
        ys.extend(self.limits.iter().map(|l| l.y).filter(|y| y.is_finite()));
        let span = |v: &[f64]| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if !lo.is_finite() {
                (0.0, 1.0)
            } else if hi - lo < 1e-9 {
                (lo - 1.0, hi + 1.0)
            } else {
                (lo, hi)
            }
        };
        let (x0, x1) = span(&xs);
        let (y0, y1) = span(&ys);
        let pad = 0.05 * (y1 - y0);
        ((x0, x1), (y0 - pad, y1 + pad))
    }

    /// The SVG element; `id` (unique in the page) names its clip path.
    pub fn to_svg(&self, id: usize) -> String {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let (ml, mr, mt, mb) = MARGIN;
        let (pw, ph) = (WIDTH - ml - mr, HEIGHT - mt - mb);
        let sx = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| mt + (y1 - y) / (y1 - y0) * ph;
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" class="plot" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" role="img"><title>{}</title>"#,
            escape(&self.title)
        );
        let _ = write!(
            s,
            r#"<text x="{}" y="15" class="title">{}</text>"#,
            ml,
            escape(&self.title)
        );
        let _ = write!(
            s,
            r##"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="#fff" stroke="#999"/>"##
        );
        for t in ticks(x0, x1, 6) {
            let x = sx(t);
            let _ = write!(
                s,
                r##"<line x1="{x:.1}" y1="{mt}" x2="{x:.1}" y2="{:.1}" stroke="#eee"/><text x="{x:.1}" y="{:.1}" class="tick" text-anchor="middle">{}</text>"##,
                mt + ph,
                mt + ph + 14.0,
                tick_label(t)
            );
        }
        for t in ticks(y0, y1, 5) {
            let y = sy(t);
            let _ = write!(
                s,
                r##"<line x1="{ml}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" class="tick" text-anchor="end">{}</text>"##,
                ml + pw,
                ml - 5.0,
                y + 4.0,
                tick_label(t)
            );
        }
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" class="axis" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            HEIGHT - 8.0,
            escape(&self.x_label)
        );
        let _ = write!(
            s,
            r#"<text x="14" y="{:.1}" class="axis" text-anchor="middle" transform="rotate(-90 14 {:.1})">{}</text>"#,
            mt + ph / 2.0,
            mt + ph / 2.0,
            escape(&self.y_label)
        );
        let clip = format!("clip{id}");
        let _ = write!(
            s,
            r#"<clipPath id="{clip}"><rect x="{ml}" y="{mt}" width="{pw}" height="{ph}"/></clipPath><g clip-path="url(#{clip})">"#
        );
        for g in &self.guides {
            let _ = write!(
                s,
                r##"<polyline fill="none" stroke="#aaa" stroke-width="1" points="{}"/>"##,
                points(g.iter().map(|p| (sx(p.0), sy(p.1))))
            );
        }
        for (i, l) in self.limits.iter().filter(|l| l.y.is_finite()).enumerate() {
            let y = sy(l.y);
            // Labels alternate between the left and the right end (two limits close
            // together keep their labels apart).
            let (lx, anchor) = if i % 2 == 0 {
                (ml + 4.0, "start")
            } else {
                (ml + pw - 4.0, "end")
            };
            let _ = write!(
                s,
                r##"<line x1="{ml}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#c00" stroke-dasharray="6 3"/><text x="{:.1}" y="{:.1}" class="limit" text-anchor="{anchor}">{}</text>"##,
                ml + pw,
                lx,
                // Above the line, or below it when it runs along the top of the frame.
                if y - 3.0 < mt + 12.0 {
                    y + 12.0
                } else {
                    y - 3.0
                },
                escape(&l.label)
            );
        }
        for p in &self.polygons {
            let _ = write!(
                s,
                r##"<polygon fill="none" stroke="#555" stroke-width="1" points="{}"/>"##,
                points(p.iter().map(|q| (sx(q.0), sy(q.1))))
            );
        }
        for m in self
            .markers
            .iter()
            .filter(|m| m.0.is_finite() && m.1.is_finite())
        {
            let _ = write!(
                s,
                r##"<circle cx="{:.1}" cy="{:.1}" r="2.2" fill="#f28e00"/>"##,
                sx(m.0),
                sy(m.1)
            );
        }
        for (i, series) in self.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let pts: Vec<(f64, f64)> = series
                .x
                .iter()
                .zip(&series.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| (sx(*x), sy(*y)))
                .collect();
            if series.points {
                for (x, y) in pts {
                    let _ = write!(
                        s,
                        r#"<circle cx="{x:.1}" cy="{y:.1}" r="3" fill="{colour}"/>"#
                    );
                }
            } else {
                let dash = if series.dashed {
                    r#" stroke-dasharray="5 3""#
                } else {
                    ""
                };
                let _ = write!(
                    s,
                    r#"<polyline fill="none" stroke="{colour}" stroke-width="1.6"{dash} points="{}"/>"#,
                    points(pts.into_iter())
                );
            }
        }
        s.push_str("</g>");
        // Legend: one row between the title and the plot, entries after one another.
        let mut lx = ml;
        for (i, series) in self.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let ly = mt - 8.0;
            let mark = if series.points {
                format!(
                    r#"<circle cx="{:.1}" cy="{ly:.1}" r="3" fill="{colour}"/>"#,
                    lx + 8.0
                )
            } else {
                let dash = if series.dashed {
                    r#" stroke-dasharray="5 3""#
                } else {
                    ""
                };
                format!(
                    r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"{dash}/>"#,
                    lx + 16.0
                )
            };
            let _ = write!(
                s,
                r#"{mark}<text x="{:.1}" y="{:.1}" class="legend">{}</text>"#,
                lx + 20.0,
                ly + 3.5,
                escape(&series.label)
            );
            lx += 30.0 + 5.6 * series.label.chars().count() as f64;
        }
        s.push_str("</svg>");
        s
    }
}

/// Round-number ticks covering [lo, hi], about `n` of them.
pub fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return vec![lo];
    }
    let raw = span / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    // Whole multiples of the step (a little slack for the division's rounding).
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last.min(first + 50))
        .map(|k| k as f64 * step)
        .collect()
}

fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn points(p: impl Iterator<Item = (f64, f64)>) -> String {
    let mut s = String::new();
    for (x, y) in p.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        // Whole pixels are finer than a line's width here.
        let _ = write!(s, "{x:.0},{y:.0} ");
    }
    s.trim_end().to_string()
}

/// Text escaped for XML, without the characters XML 1.0 does not allow (control
/// characters other than tab and line breaks, e.g. a terminal's colour codes in an error
/// message).
pub fn escape(text: &str) -> String {
    text.chars()
        .filter(|c| !c.is_control() || matches!(c, '\t' | '\n' | '\r'))
        .collect::<String>()
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(ticks(0.0, 10.0, 5), [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(-0.3, 0.3, 6);
        let want = [-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3];
        assert_eq!(t.len(), want.len(), "{t:?}");
        assert!(
            t.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{t:?}"
        );
        assert_eq!(tick_label(t[6]), "0.3");
        let t = ticks(3.7, 1234.0, 6);
        assert!(t[0] >= 3.7 && *t.last().unwrap() <= 1234.0 && t.len() >= 4);
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
        assert_eq!(escape("\u{1b}[31mred\u{1b}[0m\u{0}"), "[31mred[0m");
    }

    #[test]
    fn non_finite_values_and_empty_series_draw_nothing() {
        let x = [0.0, 1.0, 2.0];
        let mut p = Plot::new("t", "x (s)", "y (m)")
            .line("a", &x, vec![1.0, f64::NAN, 3.0])
            .line("empty", &[], Vec::new())
            .limit(f64::INFINITY, "never");
        p.polygons.push(vec![(f64::NAN, 0.0), (1.0, 1.0)]);
        p.markers.push((f64::INFINITY, 0.0));
        let svg = p.to_svg(0);
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
        assert!(Plot::new("t", "x", "y")
            .line("n", &x, vec![f64::NAN; 3])
            .is_empty());
    }
}
