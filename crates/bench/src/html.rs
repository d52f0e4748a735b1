//! `index.html`: the report as one self-contained page (inline CSS and SVG, no script, no
//! network), written as well-formed XHTML: the changes against a baseline, the summary
//! matrix (each cell coloured by its verdict and linked to its run), the ranking, and per
//! run its metrics, its controller's cost and its plots.

use std::fmt::Write;

use yawlab_maneuvers::lane_change::body_corners;
use yawlab_vehicle::GRAVITY_MPS2;

use crate::baseline::Change;
use crate::matrix::{condition_tables, count, metric, ranking, Verdict};
use crate::plot_data::Plot as PlotData;
use crate::results::Results;
use crate::runner::{Outcome, RunRecord};
use crate::summary::format_value;
use crate::svg::{escape, Plot};

/// Criteria shown in a run's table (failed ones first); the rest are in its folded list.
const SHOWN_CRITERIA: usize = 12;

const STYLE: &str =
    "body{font-family:system-ui,sans-serif;margin:24px;color:#222;max-width:1200px}\
h1{font-size:1.6em}h2{margin-top:2em;border-bottom:1px solid #ccc}h3{margin-bottom:.3em}\
table{border-collapse:collapse;margin:.5em 0;font-size:.9em}th,td{border:1px solid #ccc;\
padding:3px 8px;text-align:left}th{background:#f4f4f4}td.pass{background:#c9ecc9}\
td.fail{background:#f6c4c4}td.mixed{background:#f6deb0}td.error{background:#ffe08a}td.info{background:#e4e4e4}\
td a{color:inherit;text-decoration:none;display:block}td.num{text-align:right}\
.plots{display:flex;flex-wrap:wrap;gap:8px}svg.plot{border:1px solid #ddd;background:#fafafa}\
svg text{font-family:system-ui,sans-serif}text.title{font-size:13px;font-weight:600}\
text.tick{font-size:10px;fill:#444}text.axis{font-size:11px}text.legend{font-size:10px}\
text.limit{font-size:10px;fill:#c00}section.run{margin-top:1.5em;border-top:1px dashed #bbb}\
p.note{color:#555;font-size:.9em}";

/// The page of `results` (with the plots its records carry), with the changes against a
/// baseline if given.
pub fn page(results: &Results, changes: Option<&[Change]>) -> String {
    let mut h = String::new();
    let runs = &results.runs;
    let count = |v: Verdict| count(results, v);
    let pages = Pages::of(results);
    h.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\"><head><meta charset=\"utf-8\"/><title>yawlab controller benchmark</title>");
    let _ = write!(h, "<style>{STYLE}</style></head><body>");
    let _ = write!(
        h,
        "<h1>yawlab controller benchmark</h1><p>{} runs in {:.0} s on {} threads (yawlab {}): \
         {} pass, {} fail, {} without a criterion, {} errors. Verdicts are the standards' \
         (FMVSS 126, ISO 3888) or yawlab's documented limits; each maneuver's criteria are \
         listed with its metrics.</p>",
        runs.len(),
        results.wall_s,
        results.jobs,
        escape(&results.yawlab_version),
        count(Verdict::Pass),
        count(Verdict::Fail),
        count(Verdict::Info),
        count(Verdict::Error)
    );
    if let Some(changes) = changes {
        h.push_str("<h2>Changes against the baseline</h2>");
        if changes.is_empty() {
            h.push_str("<p>None beyond the tolerance.</p>");
        } else {
            h.push_str(
                "<table><tr><th>kind</th><th>run</th><th>what</th><th>before</th><th>now</th></tr>",
            );
            for c in changes {
                let _ = write!(
                    h,
                    "<tr><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    c.kind,
                    link(&pages, &c.run),
                    escape(&c.what),
                    escape(&c.before),
                    escape(&c.now)
                );
            }
            h.push_str("</table>");
        }
    }
    h.push_str(
        "<h2>Summary matrix</h2><p class=\"note\">One table per vehicle, road and speed; a \
         cell per maneuver and controller, linked to its run. <b>pass</b> / <b>FAIL</b>: the \
         maneuver's criteria (a spin or leaving the course fails too; the reason follows in \
         brackets); <b>ran</b>: the maneuver only measures (no criterion); <b>error</b>: \
         the run could not be simulated.</p>",
    );
    for table in condition_tables(results) {
        let _ = write!(
            h,
            "<h3>{}</h3><table class=\"matrix\"><tr><th>maneuver</th>",
            escape(&table.condition)
        );
        for c in &table.controllers {
            let _ = write!(h, "<th>{}</th>", escape(c));
        }
        h.push_str("</tr>");
        for (m, row) in table.maneuvers.iter().zip(&table.cells) {
            let _ = write!(h, "<tr><th>{}</th>", escape(m));
            for cell in row {
                match cell.link() {
                    Some(r) => {
                        let _ = write!(
                            h,
                            "<td class=\"{}\"><a href=\"{}\">{}</a></td>",
                            cell.class(),
                            escape(&pages.href(&r.id).unwrap_or_default()),
                            escape(&cell.text())
                        );
                    }
                    None => h.push_str("<td>-</td>"),
                }
            }
            h.push_str("</tr>");
        }
        h.push_str("</table>");
    }
    h.push_str(
        "<h2>Ranking</h2><p class=\"note\">Score: the share of a controller's judged runs \
         (those with a criterion, and errors) that passed; ties go to fewer spins.</p>\
         <table><tr><th>rank</th><th>controller</th><th>score</th><th>passed</th>\
         <th>judged</th><th>spins</th><th>errors</th></tr>",
    );
    for (i, r) in ranking(results).iter().enumerate() {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"num\">{:.2}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            i + 1,
            escape(&r.controller),
            r.score,
            r.passed,
            r.judged,
            r.spins,
            r.errors
        );
    }
    h.push_str("</table>");
    // Plots numbered through the page (their clip paths' ids).
    let mut plot_id = 0;
    if results.grid.samples.is_some() {
        samples(&mut h, results, &pages, &mut plot_id);
    } else {
        h.push_str("<h2>Runs</h2>");
        for r in runs {
            run_section(&mut h, r, false, &mut plot_id);
        }
    }
    h.push_str("</body></html>\n");
    h
}

/// Per cell of a sampled grid, the distribution of each criterion that varies over its
/// samples: its values sorted against the share of samples at or below them (the
/// empirical quantile function, the ECDF turned on its side), with the criterion's limit.
fn distributions(h: &mut String, stats: &[crate::stats::SampleStats], plot_id: &mut usize) {
    h.push_str(
        "<h3>Distributions</h3><p class=\"note\">Each criterion that varies over a cell's \
         samples: its values in ascending order against the share of samples (the empirical \
         distribution turned on its side), the criterion's limit as a line.</p>",
    );
    for s in stats.iter().filter(|s| s.runs.len() > 1) {
        let varying: Vec<_> = s
            .criteria
            .iter()
            .filter(|c| c.values.first() != c.values.last())
            .collect();
        if varying.is_empty() {
            continue;
        }
        let _ = write!(
            h,
            "<p>{}</p><div class=\"plots\">",
            escape(&s.worst.cell.group_id())
        );
        for c in varying {
            let n = c.values.len() as f64;
            let share: Vec<f64> = (1..=c.values.len()).map(|i| 100.0 * i as f64 / n).collect();
            let mut p = Plot::new(
                &c.name,
                "share of samples (%)",
                &format!("value ({})", c.unit),
            )
            .line("samples", &share, c.values.clone());
            if let Some(limit) = c.limit {
                p = p.limit(limit, &c.criterion);
            }
            h.push_str(&p.to_svg(*plot_id));
            *plot_id += 1;
        }
        h.push_str("</div>");
    }
}

/// Where each run's section is: on this page for a grid of single runs; for a sampled
/// grid, each cell's worst and median sample on a page of its own,
/// `runs/<id>/index.html` (see [`run_pages`]), so that `index.html` stays quick to open
/// whatever the number of samples. The other samples have no section (their metrics and
/// draws are in report.md and results.json).
struct Pages<'a> {
    /// The runs with a page of their own (`None`: every run is on this page).
    own: Option<std::collections::HashSet<&'a str>>,
}

impl<'a> Pages<'a> {
    fn of(results: &'a Results) -> Self {
        Self {
            own: results.grid.samples.map(|_| {
                crate::stats::by_cell(&results.runs)
                    .iter()
                    .flat_map(|s| [s.worst.id.as_str(), s.median.id.as_str()])
                    .collect()
            }),
        }
    }

    /// The link to run `id`'s section, if it has one.
    fn href(&self, id: &str) -> Option<String> {
        match &self.own {
            None => Some(format!("#{}", anchor(id))),
            Some(own) => own.contains(id).then(|| format!("runs/{id}/index.html")),
        }
    }
}

/// Run `id`, linked to its section if it has one.
fn link(pages: &Pages, id: &str) -> String {
    match pages.href(id) {
        Some(href) => format!("<a href=\"{}\">{}</a>", escape(&href), escape(id)),
        None => escape(id),
    }
}

/// A sampled grid's part of the page: per cell the pass rate with its interval and links
/// to the worst and median samples' pages, then the criteria's distributions.
fn samples(h: &mut String, results: &Results, pages: &Pages, plot_id: &mut usize) {
    let stats = crate::stats::by_cell(&results.runs);
    let _ = write!(
        h,
        "<h2>Samples</h2><p class=\"note\">{} samples per cell (seed {}): the pass rate \
         with its 95 % Wilson interval, and each cell's worst and median sample, each with a \
         page of its metrics and plots. Every sample's metrics and draw are in report.md and \
         results.json.</p><table><tr><th>cell</th><th>passed</th><th>95 % interval</th>\
         <th>worst sample</th><th>median sample</th></tr>",
        results.grid.samples.unwrap_or(1),
        results.grid.seed
    );
    for s in &stats {
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"num\">{} of {}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&s.worst.cell.group_id()),
            s.passed,
            s.judged,
            s.interval_text(),
            link(pages, &s.worst.id),
            link(pages, &s.median.id)
        );
    }
    h.push_str("</table>");
    distributions(h, &stats, plot_id);
}

/// The pages of a sampled grid's worst and median samples: (run id, page), each to be
/// written as `runs/<id>/index.html` beside the run's `trace.csv`. None for a grid of
/// single runs, whose sections are all in `index.html`.
pub fn run_pages(results: &Results) -> Vec<(String, String)> {
    let pages = Pages::of(results);
    let Some(own) = &pages.own else {
        return Vec::new();
    };
    let depth = |id: &str| "../".repeat(1 + id.split('/').count());
    results
        .runs
        .iter()
        .filter(|r| own.contains(r.id.as_str()))
        .map(|r| {
            let mut h = String::new();
            let _ = write!(
                h,
                "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\"><head><meta charset=\"utf-8\"/><title>{}</title><style>{STYLE}</style></head><body><p><a href=\"{}index.html\">yawlab controller benchmark</a></p>",
                escape(&r.id),
                depth(&r.id)
            );
            let mut plot_id = 0;
            run_section(&mut h, r, true, &mut plot_id);
            h.push_str("</body></html>\n");
            (r.id.clone(), h)
        })
        .collect()
}

/// The element id of a run's section (ids are plain names joined by `/`, see
/// [`crate::grid::Grid::check`]; anything else is escaped).
pub fn anchor(id: &str) -> String {
    escape(&format!("run-{}", id.replace(['/', ' '], "-")))
}

/// A run's section: its verdict, ending, controller cost, metrics and plots, linked to its
/// trace (`runs/<id>/trace.csv` from `index.html`; beside the run's own page).
fn run_section(h: &mut String, r: &RunRecord, own_page: bool, plot_id: &mut usize) {
    let trace = if own_page {
        "trace.csv".to_string()
    } else {
        format!("runs/{}/trace.csv", r.id)
    };
    let v = Verdict::of(r);
    let _ = write!(
        h,
        "<section class=\"run\" id=\"{}\"><h3>{}</h3>",
        anchor(&r.id),
        escape(&r.id)
    );
    let summary = match &r.outcome {
        Outcome::Error { message } => {
            let _ = write!(
                h,
                "<table><tr><td class=\"error\">error</td><td>{}</td></tr></table></section>",
                escape(message)
            );
            return;
        }
        Outcome::Ran { summary } => summary,
    };
    let _ = write!(
        h,
        "<p><b class=\"{}\">{}</b>, ended: {}. {}. <a href=\"{}\">trace.csv</a></p>",
        v.class(),
        v.word(),
        escape(&summary.ending.replace('_', " ")),
        escape(&summary.maneuver.description),
        escape(&trace)
    );
    // The controller's cost.
    let t = &summary.timing;
    let _ = write!(
        h,
        "<table><tr><th>controller calls</th><th>median call</th><th>p99 call</th><th>longest call</th><th>real-time factor</th>"
    );
    let solver = [
        "QP solves",
        "QP not solved",
        "fallbacks applied",
        "solver iterations, mean",
        "solve time, median",
        "solve time, p99",
    ];
    let solver: Vec<(&str, f64)> = solver
        .iter()
        .filter_map(|n| metric(r, n).map(|v| (*n, v)))
        .collect();
    for (n, _) in &solver {
        let _ = write!(h, "<th>{}</th>", escape(n));
    }
    let _ = write!(
        h,
        "</tr><tr><td class=\"num\">{}</td><td class=\"num\">{} us</td><td class=\"num\">{} us</td><td class=\"num\">{} us</td><td class=\"num\">{}</td>",
        t.controller.calls,
        format_value(1e6 * t.controller.median_s),
        format_value(1e6 * t.controller.p99_s),
        format_value(1e6 * t.controller.max_s),
        t.realtime_factor.map(format_value).unwrap_or_else(|| "-".into())
    );
    for (n, value) in &solver {
        let unit = if n.starts_with("solve time") {
            " us"
        } else {
            ""
        };
        let _ = write!(h, "<td class=\"num\">{}{unit}</td>", format_value(*value));
    }
    h.push_str("</tr></table>");
    // Metrics: those with a criterion in view, the rest folded.
    let (mut judged, info): (Vec<_>, Vec<_>) =
        summary.metrics.iter().partition(|m| m.pass.is_some());
    // The failed criteria first.
    judged.sort_by_key(|m| m.pass == Some(true));
    let row = |h: &mut String, m: &yawlab_sim::Metric| {
        let class = match m.pass {
            Some(true) => "pass",
            Some(false) => "fail",
            None => "",
        };
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"num {class}\">{} {}</td><td>{}</td></tr>",
            escape(&m.name),
            format_value(m.value),
            escape(&m.unit),
            escape(m.criterion.as_deref().unwrap_or(""))
        );
    };
    if !judged.is_empty() {
        h.push_str("<table><tr><th>criterion</th><th>value</th><th>limit</th></tr>");
        for m in judged.iter().take(SHOWN_CRITERIA) {
            row(h, m);
        }
        h.push_str("</table>");
        if judged.len() > SHOWN_CRITERIA {
            let _ = write!(
                h,
                "<p class=\"note\">{} more criteria in the list below.</p>",
                judged.len() - SHOWN_CRITERIA
            );
        }
    }
    let _ = write!(
        h,
        "<details><summary>all {} metrics and the controller's statistics</summary><table>",
        summary.metrics.len()
    );
    for m in judged
        .iter()
        .chain(&info)
        .copied()
        .chain(&summary.controller.statistics)
    {
        row(h, m);
    }
    h.push_str("</table></details>");
    if let Some(plot) = &r.plot {
        h.push_str("<div class=\"plots\">");
        for p in plots(plot, summary) {
            if !p.is_empty() {
                h.push_str(&p.to_svg(*plot_id));
                *plot_id += 1;
            }
        }
        h.push_str("</div>");
    }
    h.push_str("</section>");
}

/// A run's plots.
fn plots(d: &PlotData, summary: &crate::summary::Summary) -> Vec<Plot> {
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<f64>>();
    let t = &d.time_s[..];
    let mut out = Vec::new();
    // Trajectory with the course and the car's outline every second.
    let mut traj = Plot::new("trajectory (y exaggerated)", "x, world (m)", "y, world (m)").line(
        "CG path",
        &d.x_m,
        d.y_m.clone(),
    );
    traj.markers = d.course.cones.iter().map(|c| (c.x_m, c.y_m)).collect();
    traj.guides = d.course.boundaries.clone();
    let every = t.windows(2).next().map_or(1, |w| {
        ((1.0 / (w[1] - w[0]).max(1e-6)).round() as usize).max(1)
    });
    for k in (0..d.x_m.len()).step_by(every) {
        let c = body_corners((d.x_m[k], d.y_m[k], d.yaw_rad[k]), d.body_m.0, d.body_m.1);
        traj.polygons.push(vec![c[0], c[1], c[3], c[2]]);
    }
    out.push(traj);
    out.push(
        Plot::new("yaw rate", "time (s)", "yaw rate (deg/s)")
            .line("yaw rate", t, deg(&d.yaw_rate_radps))
            .dashed(
                "single-track reference",
                t,
                deg(&d.yaw_rate_reference_radps),
            ),
    );
    let mu = d.mu.iter().copied().fold(0.0, f64::max).max(0.05);
    let bound = (0.02 * mu * GRAVITY_MPS2).atan().to_degrees();
    out.push(
        Plot::new("sideslip at the CG", "time (s)", "sideslip (deg)")
            .line("sideslip", t, deg(&d.sideslip_rad))
            .limit(bound, &format!("+{bound:.1} deg: atan(0.02 mu g)"))
            .limit(-bound, &format!("-{bound:.1} deg")),
    );
    out.push(
        Plot::new("steering", "time (s)", "steering-wheel angle (deg)").line(
            "steering-wheel angle",
            t,
            deg(&d.steering_wheel_angle_rad),
        ),
    );
    let mut torques = Plot::new("wheel torques", "time (s)", "drive - brake torque (N*m)");
    let mut friction = Plot::new("friction use", "time (s)", "|F| / (mu Fz)");
    for (i, w) in ["FL", "FR", "RL", "RR"].iter().enumerate() {
        torques = torques.line(w, t, d.wheel_torque_nm[i].clone());
        friction = friction.line(w, t, d.friction_use[i].clone());
    }
    out.push(torques);
    out.push(friction.limit(1.0, "the road's friction"));
    if summary.maneuver.name == "sine_with_dwell" {
        out.extend(sine_with_dwell_plots(summary));
    }
    if !d.frequency_response.is_empty() {
        let f: Vec<f64> = d
            .frequency_response
            .iter()
            .map(|p| p.frequency_hz)
            .collect();
        out.push(
            Plot::new(
                "yaw-rate frequency response: gain",
                "frequency (Hz)",
                "yaw rate / steering-wheel angle (1/s)",
            )
            .line(
                "gain",
                &f,
                d.frequency_response
                    .iter()
                    .map(|p| p.yaw_rate_gain)
                    .collect(),
            ),
        );
        out.push(
            Plot::new(
                "yaw-rate frequency response: phase",
                "frequency (Hz)",
                "phase (deg)",
            )
            .line(
                "phase",
                &f,
                d.frequency_response
                    .iter()
                    .map(|p| p.yaw_rate_phase_rad.to_degrees())
                    .collect(),
            ),
        );
    }
    out
}

/// The sine with dwell series: yaw-rate ratios and lateral displacement against the
/// amplitude, with the FMVSS 126 limits, from the series report's per-run metrics
/// (`L 1.5 A (20.4 deg): yaw-rate ratio 1.00 s after COS`).
fn sine_with_dwell_plots(summary: &crate::summary::Summary) -> Vec<Plot> {
    let mut series: [(Vec<f64>, Vec<f64>); 6] = Default::default();
    for m in &summary.metrics {
        let Some((prefix, name)) = m.name.split_once("): ") else {
            continue;
        };
        let mut words = prefix.split_whitespace();
        let (Some(side), Some(factor)) = (words.next(), words.next()) else {
            continue;
        };
        let Ok(factor) = factor.parse::<f64>() else {
            continue;
        };
        let left = side == "L";
        let k = match name {
            "yaw-rate ratio 1.00 s after COS" => 0,
            "yaw-rate ratio 1.75 s after COS" => 2,
            "lateral displacement 1.07 s after BOS" => 4,
            _ => continue,
        } + usize::from(!left);
        series[k].0.push(factor);
        series[k].1.push(m.value);
    }
    if series.iter().all(|s| s.0.is_empty()) {
        return Vec::new();
    }
    let [r1l, r1r, r2l, r2r, yl, yr] = series;
    let ratios = Plot::new(
        "sine with dwell: yaw-rate ratios",
        "amplitude (times A)",
        "yaw rate / first peak (%)",
    )
    .points("COS + 1.00 s, L", &r1l.0, r1l.1)
    .points("COS + 1.00 s, R", &r1r.0, r1r.1)
    .points("COS + 1.75 s, L", &r2l.0, r2l.1)
    .points("COS + 1.75 s, R", &r2r.0, r2r.1)
    .limit(35.0, "35 % (1.00 s)")
    .limit(20.0, "20 % (1.75 s)");
    let displacement = Plot::new(
        "sine with dwell: responsiveness",
        "amplitude (times A)",
        "lateral displacement 1.07 s after BOS (m)",
    )
    .points("left", &yl.0, yl.1)
    .points("right", &yr.0, yr.1)
    .limit(1.83, "1.83 m (from 5 A)");
    vec![ratios, displacement]
}
