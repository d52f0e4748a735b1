//! What a run gives, in one place: the [`Summary`] written as `summary.json` and printed as
//! an aligned table ([`write_table`]), by the `maneuver` command and for each run of a
//! benchmark; and [`run_full`], the run both make.

use std::io::{self, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};
use yawlab_maneuvers::{ManeuverOptions, CATALOGUE};
use yawlab_sim::{
    Controller, ControllerTiming, Ending, Maneuver, Metric, RunResult, RunSettings, Start,
};
use yawlab_vehicle::Vehicle;
use yawlab_vehicle::{Friction, Road};

/// Everything known about one run, for the table and the JSON file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Version of yawlab that ran it.
    pub yawlab_version: String,
    /// The maneuver.
    pub maneuver: ManeuverInfo,
    /// The options the maneuver was configured with (`null`: the standard's value).
    pub options: ManeuverOptions,
    /// How the runner ran it.
    pub settings: SettingsInfo,
    /// The vehicle.
    pub vehicle: VehicleInfo,
    /// The stability controller.
    pub controller: ControllerInfo,
    /// The road the run used (the maneuver's, configured by the options).
    pub road: Road,
    /// How the run started (entry speed, m/s, and pose).
    pub start: Start,
    /// The maneuver's metrics, in its order.
    pub metrics: Vec<Metric>,
    /// True when every metric with a criterion passed, false when one failed, `null` when
    /// there is no criterion.
    pub passed: Option<bool>,
    /// How the run ended: `completed`, `spun`, `left_course` or `finished`.
    pub ending: String,
    /// Simulated and wall-clock time, controller timing.
    pub timing: TimingInfo,
    /// Size of the recorded trace.
    pub trace: TraceInfo,
    /// The output folder.
    pub folder: String,
    /// The files written into it, in the order they were written.
    pub files: Vec<FileInfo>,
    /// Remarks on the run (e.g. an option the maneuver did not take up).
    pub notes: Vec<String>,
}

/// The maneuver's name and description.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ManeuverInfo {
    /// Name, as given on the command line.
    pub name: String,
    /// One line on what it is.
    pub description: String,
}

/// The runner's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SettingsInfo {
    /// Plant step, s.
    pub step_s: f64,
    /// Every how many plant steps a sample was recorded.
    pub record_every: u64,
    /// The run length asked for with `--duration`, s (`null`: the maneuver's).
    pub duration_s: Option<f64>,
    /// The run length the maneuver would have, s.
    pub maneuver_duration_s: f64,
    /// A run ends as spun beyond this |sideslip|, rad.
    pub spin_sideslip_rad: f64,
}

/// The vehicle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleInfo {
    /// What `--vehicle` named: a preset or a parameter file.
    pub spec: String,
    /// The name in its parameters.
    pub name: String,
    /// Front tire property file.
    pub tire_front: String,
    /// Rear tire property file.
    pub tire_rear: String,
    /// True when `--tire` replaced the vehicle's tires.
    pub tire_override: bool,
}

/// The stability controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerInfo {
    /// Name, as chosen with `--controller`.
    pub name: String,
    /// Update rate, Hz.
    pub rate_hz: f64,
    /// The parameter file given with `--controller-config` (`null`: the defaults).
    pub config: Option<String>,
    /// The sensors it had: `production` or `ideal`.
    pub sensors: String,
    /// Seed of the production sensors' noise (`null` for ideal sensors).
    pub sensor_seed: Option<u64>,
    /// True when the controller was given the plant's true sideslip (ideal sensors).
    pub true_sideslip_given: bool,
    /// The controller's own figures over the trace run (activity, yaw moments, solver
    /// statuses, ...).
    pub statistics: Vec<Metric>,
}

/// Timing of the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimingInfo {
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_s: f64,
    /// Simulated over wall-clock time (`null` when the wall time was too short to measure).
    pub realtime_factor: Option<f64>,
    /// Calls, mean and longest call of the controller, s.
    pub controller: ControllerTiming,
    /// How a run paced to the wall clock (`maneuver --realtime`) kept to it: deadline
    /// misses and the worst lateness (absent when the run was not paced).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pacing: Option<yawlab_sim::PacingReport>,
}

/// Size of the recorded trace.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceInfo {
    /// Number of samples (rows).
    pub samples: usize,
    /// Number of channels (columns).
    pub channels: usize,
}

/// A file written into the output folder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FileInfo {
    /// File name inside the folder.
    pub file: String,
    /// What it holds.
    pub contents: String,
}

/// The name of an ending, as in the JSON summary.
pub fn ending_name(ending: Ending) -> &'static str {
    match ending {
        Ending::Completed => "completed",
        Ending::Spun => "spun",
        Ending::LeftCourse => "left_course",
        Ending::Finished => "finished",
    }
}

/// An ending in words, as in the table.
fn ending_words(ending: &str, settings: &SettingsInfo) -> String {
    match ending {
        "completed" => "completed".to_string(),
        "spun" => format!(
            "spun (|sideslip| over {:.0} deg)",
            settings.spin_sideslip_rad.to_degrees()
        ),
        "left_course" => "left the course".to_string(),
        "finished" => "finished early (the maneuver ended it)".to_string(),
        other => other.to_string(),
    }
}

/// The road in words, e.g. `uniform, mu 0.30` or `split mu: left 1.00, right 0.20`.
pub fn road_words(road: &Road) -> String {
    let mut text = match &road.friction {
        Friction::Uniform { mu } => format!("uniform, mu {mu:.2}"),
        Friction::SplitMu {
            mu_left,
            mu_right,
            split_y_m,
        } => {
            let mut t = format!("split mu: left {mu_left:.2}, right {mu_right:.2}");
            if *split_y_m != 0.0 {
                t.push_str(&format!(" (divided at y = {split_y_m:.2} m)"));
            }
            t
        }
        Friction::Patches { base_mu, patches } => {
            format!(
                "mu {base_mu:.2} with {} patches of other friction",
                patches.len()
            )
        }
    };
    if road.grade_rad != 0.0 {
        text.push_str(&format!(", grade {:.1} %", road.grade_rad.tan() * 100.0));
    }
    text
}

/// The overall verdict in words.
fn verdict_words(metrics: &[Metric], passed: Option<bool>) -> String {
    let criteria = metrics.iter().filter(|m| m.pass.is_some()).count();
    let failed = metrics.iter().filter(|m| m.pass == Some(false)).count();
    match passed {
        Some(true) => format!("PASS (all {criteria} criteria met)"),
        Some(false) => format!("FAIL ({failed} of {criteria} criteria failed)"),
        None => "no criterion".to_string(),
    }
}

/// A metric's value with about four significant digits.
pub fn format_value(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v == v.trunc() && v.abs() < 1e9 {
        // Counts and flags (cones hit, 1 = yes) and round numbers: no decimals.
        return format!("{v:.0}");
    }
    let magnitude = v.abs().log10().floor();
    if !(-3.0..5.0).contains(&magnitude) {
        return format!("{v:.3e}");
    }
    let decimals = (3.0 - magnitude).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// A duration of seconds in microseconds, e.g. `1.25 us`.
fn micros(s: f64) -> String {
    format!("{:.2} us", s * 1e6)
}

/// Width of the key column of the table.
const KEY: usize = 12;

/// Print the summary as an aligned table.
pub fn write_table(s: &Summary, out: &mut dyn Write) -> io::Result<()> {
    let line = |out: &mut dyn Write, key: &str, value: &str| writeln!(out, "{key:<KEY$} {value}");

    let description = if s.maneuver.description.is_empty() {
        s.maneuver.name.clone()
    } else {
        format!("{} - {}", s.maneuver.name, s.maneuver.description)
    };
    line(out, "maneuver", &description)?;
    line(
        out,
        "vehicle",
        &format!("{}: {}", s.vehicle.spec, s.vehicle.name),
    )?;
    let tires = if s.vehicle.tire_override {
        format!("{} on all four wheels (--tire)", s.vehicle.tire_front)
    } else if s.vehicle.tire_front == s.vehicle.tire_rear {
        format!("{} front and rear", s.vehicle.tire_front)
    } else {
        format!(
            "front {}, rear {}",
            s.vehicle.tire_front, s.vehicle.tire_rear
        )
    };
    line(out, "tires", &tires)?;
    line(
        out,
        "controller",
        &format!("{} ({} Hz)", s.controller.name, s.controller.rate_hz),
    )?;
    let sensors = match (s.controller.sensors.as_str(), s.controller.sensor_seed) {
        ("ideal", _) => "ideal (true signals; the controller is given the true sideslip)".into(),
        (name, Some(seed)) => {
            format!("{name} (noise, offsets, drift, delay, estimated speed; seed {seed}; sideslip estimated)")
        }
        (name, None) => name.to_string(),
    };
    line(out, "sensors", &sensors)?;
    line(out, "road", &road_words(&s.road))?;
    let speed_kmh = s.start.speed_mps * 3.6;
    line(
        out,
        "speed",
        &format!("{speed_kmh:.1} km/h ({:.2} m/s)", s.start.speed_mps),
    )?;
    line(
        out,
        "direction",
        if s.options.mirrored {
            "mirrored (left and right swapped)"
        } else {
            "as the standard"
        },
    )?;
    let recorded = if s.settings.record_every == 1 {
        "every step recorded".to_string()
    } else {
        format!("one sample every {} steps", s.settings.record_every)
    };
    line(
        out,
        "step",
        &format!("{} ms, {recorded}", s.settings.step_s * 1e3),
    )?;
    writeln!(out)?;

    write_metrics(&s.metrics, out)?;
    writeln!(out)?;

    line(out, "verdict", &verdict_words(&s.metrics, s.passed))?;
    let mut ending = ending_words(&s.ending, &s.settings);
    if s.ending != "completed" {
        ending.push_str(&format!(" at t = {:.3} s", s.timing.simulated_s));
    }
    line(out, "ending", &ending)?;
    line(out, "simulated", &format!("{:.3} s", s.timing.simulated_s))?;
    line(out, "wall time", &format!("{:.3} s", s.timing.wall_s))?;
    let factor = match s.timing.realtime_factor {
        Some(f) => format!("{f:.1} (simulated / wall time)"),
        None => "- (too fast to measure)".to_string(),
    };
    line(out, "rt factor", &factor)?;
    if let Some(p) = &s.timing.pacing {
        line(
            out,
            "paced",
            &format!(
                "{} x real time, {} steps, {} deadline misses, worst lateness {}, worst release delay {}",
                p.speed,
                p.steps,
                p.deadline_misses,
                micros(p.worst_lateness_s),
                micros(p.worst_release_delay_s)
            ),
        )?;
    }
    let c = &s.timing.controller;
    line(
        out,
        "ctrl calls",
        &format!(
            "{} calls, mean {}, median {}, p99 {}, max {}",
            c.calls,
            micros(c.mean_s),
            micros(c.median_s),
            micros(c.p99_s),
            micros(c.max_s)
        ),
    )?;
    if !s.controller.statistics.is_empty() {
        writeln!(out)?;
        writeln!(out, "controller ({}, trace run):", s.controller.name)?;
        for m in &s.controller.statistics {
            writeln!(out, "  {:<34} {} {}", m.name, format_value(m.value), m.unit)?;
        }
    }
    writeln!(out)?;

    let folder = if s.folder.ends_with(std::path::MAIN_SEPARATOR) || s.folder.ends_with('/') {
        s.folder.clone()
    } else {
        format!("{}{}", s.folder, std::path::MAIN_SEPARATOR)
    };
    line(out, "written to", &folder)?;
    let name_width = s.files.iter().map(|f| f.file.len()).max().unwrap_or(0);
    for f in &s.files {
        writeln!(out, "{:KEY$}   {:<name_width$}  {}", "", f.file, f.contents)?;
    }
    for note in &s.notes {
        writeln!(out)?;
        line(out, "note", note)?;
    }
    Ok(())
}

/// The metrics as a table: name, value, unit, PASS / FAIL / -, criterion (last, as it can
/// be long).
fn write_metrics(metrics: &[Metric], out: &mut dyn Write) -> io::Result<()> {
    if metrics.is_empty() {
        return writeln!(out, "{:<KEY$} (the maneuver reports none)", "metrics");
    }
    // A multi-run procedure's runs (metrics named `<run>: <quantity>`) as one row per run.
    let (rows_of_runs, rest) = runs_table(metrics);
    write_metric_rows(&rest.iter().copied().cloned().collect::<Vec<_>>(), out)?;
    if let Some(table) = rows_of_runs {
        writeln!(out)?;
        out.write_all(table.as_bytes())?;
    }
    Ok(())
}

/// The runs of a multi-run procedure as one table, a row per run and a column per quantity
/// (each cell its value, with FAIL when that run failed it), and the metrics that are not
/// part of it. A run is a prefix `<run>: ` shared by two or more metrics (the trace run's
/// `trace run: ` excepted); there is a table when two or more runs share a quantity.
pub fn runs_table(metrics: &[Metric]) -> (Option<String>, Vec<&Metric>) {
    let split = |m: &Metric| -> Option<(String, String)> {
        let (run, quantity) = m.name.split_once(": ")?;
        (run != "trace run").then(|| (run.to_string(), quantity.to_string()))
    };
    let mut runs: Vec<String> = Vec::new();
    let mut columns: Vec<(String, String)> = Vec::new();
    for m in metrics {
        if let Some((run, quantity)) = split(m) {
            if !runs.contains(&run) {
                runs.push(run);
            }
            if !columns.iter().any(|(q, _)| *q == quantity) {
                columns.push((quantity, m.unit.clone()));
            }
        }
    }
    let count = |run: &str| {
        metrics
            .iter()
            .filter(|m| split(m).is_some_and(|(r, _)| r == run))
            .count()
    };
    runs.retain(|r| count(r) >= 2);
    if runs.len() < 2 {
        return (None, metrics.iter().collect());
    }
    let rest: Vec<&Metric> = metrics
        .iter()
        .filter(|m| split(m).is_none_or(|(r, _)| !runs.contains(&r)))
        .collect();
    let header: Vec<String> = std::iter::once("run".to_string())
        .chain(columns.iter().map(|(q, u)| {
            if u.is_empty() {
                q.clone()
            } else {
                format!("{q} ({u})")
            }
        }))
        .collect();
    let rows: Vec<Vec<String>> = runs
        .iter()
        .map(|run| {
            std::iter::once(run.clone())
                .chain(columns.iter().map(|(q, _)| {
                    metrics
                        .iter()
                        .find(|m| split(m).is_some_and(|(r, x)| &r == run && &x == q))
                        .map(|m| match m.pass {
                            Some(false) => format!("{} FAIL", format_value(m.value)),
                            _ => format_value(m.value),
                        })
                        .unwrap_or_else(|| "-".into())
                }))
                .collect()
        })
        .collect();
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in &rows {
        for (w, cell) in width.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut text = String::new();
    let line = |text: &mut String, cells: &[String]| {
        let parts: Vec<String> = cells
            .iter()
            .zip(&width)
            .enumerate()
            .map(|(i, (c, w))| {
                if i == 0 {
                    format!("{c:<w$}")
                } else {
                    format!("{c:>w$}")
                }
            })
            .collect();
        text.push_str(parts.join("  ").trim_end());
        text.push('\n');
    };
    line(&mut text, &header);
    text.push_str(&"-".repeat(width.iter().sum::<usize>() + 2 * (width.len() - 1)));
    text.push('\n');
    for row in &rows {
        line(&mut text, row);
    }
    (Some(text), rest)
}

/// The metrics as rows: name, value, unit, result, criterion.
fn write_metric_rows(metrics: &[Metric], out: &mut dyn Write) -> io::Result<()> {
    if metrics.is_empty() {
        return Ok(());
    }
    let header = ["metric", "value", "unit", "result", "criterion"];
    let rows: Vec<[String; 5]> = metrics
        .iter()
        .map(|m| {
            [
                m.name.clone(),
                format_value(m.value),
                m.unit.clone(),
                match m.pass {
                    Some(true) => "PASS",
                    Some(false) => "FAIL",
                    None => "-",
                }
                .to_string(),
                m.criterion.clone().unwrap_or_else(|| "-".to_string()),
            ]
        })
        .collect();
    let mut width = header.map(|h| h.chars().count());
    for row in &rows {
        for (w, cell) in width.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let [w0, w1, w2, w3, _] = width;
    let [h0, h1, h2, h3, h4] = header;
    writeln!(out, "{h0:<w0$}  {h1:>w1$}  {h2:<w2$}  {h3:<w3$}  {h4}")?;
    // The rule spans the columns up to the criterion's header (criteria can be long).
    let rule: usize = width[..4].iter().sum::<usize>() + 2 * 4 + h4.len();
    writeln!(out, "{}", "-".repeat(rule))?;
    for [name, value, unit, result, criterion] in &rows {
        writeln!(
            out,
            "{name:<w0$}  {value:>w1$}  {unit:<w2$}  {result:<w3$}  {criterion}"
        )?;
    }
    Ok(())
}

/// What [`summarise`] reads: the run and what it was run with.
pub struct RunContext<'a> {
    /// The maneuver's catalogue name.
    pub name: &'a str,
    /// The options it was built with.
    pub options: &'a ManeuverOptions,
    /// The runner's settings.
    pub settings: &'a RunSettings,
    /// The maneuver.
    pub maneuver: &'a dyn Maneuver,
    /// The vehicle.
    pub vehicle: &'a Vehicle,
    /// What named the vehicle: a preset or a parameter file.
    pub vehicle_spec: &'a str,
    /// The tire files' names (front, rear).
    pub tires: (String, String),
    /// True when the vehicle's own tires were replaced.
    pub tire_override: bool,
    /// The controller, after the run (its statistics are over the trace run).
    pub controller: &'a dyn Controller,
    /// The controller's parameter file, if any.
    pub controller_config: Option<String>,
    /// The run.
    pub result: &'a RunResult,
    /// The output folder.
    pub folder: &'a Path,
}

/// The summary of a run (without the files, which the writer of the folder adds).
pub fn summarise(ctx: &RunContext) -> Summary {
    let (name, options, settings) = (ctx.name, ctx.options, ctx.settings);
    let maneuver = ctx.maneuver;
    let result = ctx.result;
    let description = Some(maneuver.description())
        .filter(|d| !d.is_empty())
        .or_else(|| {
            CATALOGUE
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, d)| d.to_string())
        })
        .unwrap_or_default();
    let road = settings.road.clone().unwrap_or_else(|| maneuver.road());
    let mut notes = Vec::new();
    if (options.mu.is_some() || options.split_mu.is_some()) && road != options.road() {
        notes.push(format!(
            "the maneuver runs on its own road ({}), not the one asked for ({})",
            road_words(&road),
            road_words(&options.road())
        ));
    }
    let start = maneuver.start();
    if let Some(kmh) = options.speed_kmh {
        if (start.speed_mps * 3.6 - kmh).abs() > 1e-9 * kmh.max(1.0) {
            notes.push(format!(
                "the maneuver starts at {:.1} km/h, not the {kmh} km/h asked for",
                start.speed_mps * 3.6
            ));
        }
    }
    let diverged = result
        .trace
        .names()
        .iter()
        .filter_map(|n| result.trace.column(n))
        .any(|c| c.last().is_some_and(|v| !v.is_finite()));
    if diverged {
        notes.push(format!(
            "the simulation diverged (non-finite values in the trace); try a smaller --step \
             than {} s",
            settings.dt_s
        ));
    }
    let factor = result.realtime_factor();
    Summary {
        yawlab_version: env!("CARGO_PKG_VERSION").to_string(),
        maneuver: ManeuverInfo {
            name: name.to_string(),
            description,
        },
        options: options.clone(),
        settings: SettingsInfo {
            step_s: settings.dt_s,
            record_every: settings.record_every as u64,
            duration_s: settings.duration_s,
            maneuver_duration_s: maneuver.duration_s(),
            spin_sideslip_rad: settings.spin_sideslip_rad,
        },
        vehicle: VehicleInfo {
            spec: ctx.vehicle_spec.to_string(),
            name: ctx.vehicle.params().name.clone(),
            tire_front: ctx.tires.0.clone(),
            tire_rear: ctx.tires.1.clone(),
            tire_override: ctx.tire_override,
        },
        controller: ControllerInfo {
            name: ctx.controller.name().to_string(),
            rate_hz: ctx.controller.rate_hz(),
            config: ctx.controller_config.clone(),
            sensors: settings.sensors.name().to_string(),
            sensor_seed: match settings.sensors {
                yawlab_sim::SensorModel::Production { seed, .. } => Some(seed),
                yawlab_sim::SensorModel::Ideal => None,
            },
            true_sideslip_given: settings.sensors == yawlab_sim::SensorModel::Ideal,
            statistics: result.controller_statistics.clone(),
        },
        road,
        start,
        metrics: result.report.metrics.clone(),
        passed: result.report.passed(),
        ending: ending_name(result.ending).to_string(),
        timing: TimingInfo {
            simulated_s: result.simulated_s,
            wall_s: result.wall_s,
            realtime_factor: factor.is_finite().then_some(factor),
            controller: result.controller,
            pacing: result.pacing,
        },
        trace: TraceInfo {
            samples: result.trace.len(),
            channels: result.trace.names().len(),
        },
        folder: ctx.folder.display().to_string(),
        files: Vec::new(),
        notes,
    }
}

/// Run `maneuver` once (the trace), and for maneuvers with a multi-run procedure
/// (sine_with_dwell: calibration and amplitude series; constant_radius: speed series; the
/// obstacle avoidance's speed search) the whole procedure too, unless `single`: its report,
/// the standard's verdict, then replaces the single run's, whose metrics follow it marked
/// "trace run".
pub fn run_full(
    vehicle: &Vehicle,
    maneuver: &dyn Maneuver,
    controller: &mut dyn Controller,
    settings: &RunSettings,
    single: bool,
) -> RunResult {
    let mut result = yawlab_sim::run(vehicle, maneuver, controller, settings);
    if !single {
        if let Some(mut report) = maneuver.series_report(vehicle, controller, settings) {
            for mut m in result.report.metrics.drain(..) {
                m.name = format!("trace run: {}", m.name);
                m.criterion = None;
                m.pass = None;
                report.metrics.push(m);
            }
            result.report = report;
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_keep_four_significant_digits() {
        assert_eq!(format_value(7.12345), "7.123");
        assert_eq!(format_value(123.456), "123.5");
        assert_eq!(format_value(-0.012345), "-0.01235");
        assert_eq!(format_value(0.0), "0");
        assert_eq!(format_value(12345.6), "12346");
        assert_eq!(format_value(3.0), "3");
        assert_eq!(format_value(-80.0), "-80");
        assert_eq!(format_value(1.5e-5), "1.500e-5");
        assert_eq!(format_value(f64::NAN), "NaN");
    }

    #[test]
    fn roads_in_words() {
        assert_eq!(road_words(&Road::uniform(0.3)), "uniform, mu 0.30");
        assert_eq!(
            road_words(&Road::split_mu(1.0, 0.2)),
            "split mu: left 1.00, right 0.20"
        );
    }

    #[test]
    fn verdicts() {
        let pass = Metric::check("a", 1.0, "s", "<= 2 s", true);
        let fail = Metric::check("b", 3.0, "s", "<= 2 s", false);
        let info = Metric::info("c", 1.0, "m");
        assert_eq!(
            verdict_words(&[pass.clone(), info.clone()], Some(true)),
            "PASS (all 1 criteria met)"
        );
        assert_eq!(
            verdict_words(&[pass, fail], Some(false)),
            "FAIL (1 of 2 criteria failed)"
        );
        assert_eq!(verdict_words(&[info], None), "no criterion");
    }

    #[test]
    fn a_procedures_runs_are_one_row_each() {
        let metrics = [
            Metric::check("worst ratio", 30.0, "%", "<= 35 %", true),
            Metric::check("L 1.5 A: ratio", 10.0, "%", "<= 35 %", true),
            Metric::info("L 1.5 A: displacement", 1.2, "m"),
            Metric::check("R 1.5 A: ratio", 40.0, "%", "<= 35 %", false),
            Metric::info("R 1.5 A: displacement", 1.3, "m"),
            Metric::info("trace run: peak", 3.0, "deg"),
        ];
        let (table, rest) = runs_table(&metrics);
        let table = table.unwrap();
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 4, "{table}");
        assert!(
            lines[0].starts_with("run") && lines[0].contains("ratio (%)"),
            "{table}"
        );
        assert!(
            lines[2].starts_with("L 1.5 A") && lines[2].ends_with("1.200"),
            "{table}"
        );
        assert!(lines[3].contains("40 FAIL"), "{table}");
        let names: Vec<&str> = rest.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["worst ratio", "trace run: peak"]);
        // One run is no table.
        assert!(runs_table(&metrics[..3]).0.is_none());
    }

    #[test]
    fn metric_columns_line_up() {
        let metrics = [
            Metric::check("peak yaw rate", 0.4321, "rad/s", "<= 0.5 rad/s", true),
            Metric::info("time", 12.0, "s"),
        ];
        let mut out = Vec::new();
        write_metric_rows(&metrics, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        let unit_col = lines[0].find("unit").unwrap();
        assert_eq!(lines[2].find("rad/s"), Some(unit_col), "{text}");
        let result_col = lines[0].find("result").unwrap();
        assert_eq!(lines[2].find("PASS"), Some(result_col), "{text}");
        assert!(
            lines[2].ends_with("<= 0.5 rad/s") && lines[3].ends_with('-'),
            "{text}"
        );
    }

    fn sample() -> Summary {
        Summary {
            yawlab_version: "0.1.0".into(),
            maneuver: ManeuverInfo {
                name: "lane_change".into(),
                description: "ISO 3888-1 double lane change".into(),
            },
            options: ManeuverOptions {
                mu: Some(0.3),
                ..ManeuverOptions::default()
            },
            settings: SettingsInfo {
                step_s: 0.001,
                record_every: 1,
                duration_s: None,
                maneuver_duration_s: 12.0,
                spin_sideslip_rad: 1.0,
            },
            vehicle: VehicleInfo {
                spec: "seed_car".into(),
                name: "seed car".into(),
                tire_front: "seed_car_pac89.tir".into(),
                tire_rear: "seed_car_pac89.tir".into(),
                tire_override: false,
            },
            controller: ControllerInfo {
                name: "none".into(),
                rate_hz: 100.0,
                config: None,
                sensors: "production".into(),
                sensor_seed: Some(0),
                true_sideslip_given: false,
                statistics: Vec::new(),
            },
            road: Road::uniform(0.3),
            start: Start {
                speed_mps: 80.0 / 3.6,
                x_m: 0.0,
                y_m: 0.0,
                yaw_rad: 0.0,
            },
            metrics: vec![
                Metric::check("cones hit", 2.0, "-", "= 0", false),
                Metric::check("peak sideslip", 0.0712, "rad", "<= 0.1 rad", true),
                Metric::info("peak lateral acceleration", 4.0321, "m/s^2"),
            ],
            passed: Some(false),
            ending: "spun".into(),
            timing: TimingInfo {
                simulated_s: 4.213,
                wall_s: 0.0423,
                realtime_factor: Some(99.6),
                controller: ControllerTiming {
                    calls: 422,
                    mean_s: 4.1e-8,
                    max_s: 1.9e-6,
                    median_s: 3.9e-8,
                    p99_s: 1.1e-7,
                },
                pacing: None,
            },
            trace: TraceInfo {
                samples: 4214,
                channels: 54,
            },
            folder: "out/lane_change".into(),
            files: vec![
                FileInfo {
                    file: "trace.csv".into(),
                    contents: "4214 samples x 54 channels".into(),
                },
                FileInfo {
                    file: "summary.json".into(),
                    contents: "options, metrics, verdict, ending, timing, files".into(),
                },
            ],
            notes: vec![],
        }
    }

    #[test]
    fn the_table_shows_verdict_ending_timing_and_files() {
        let mut out = Vec::new();
        write_table(&sample(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        println!("{text}");
        for needle in [
            "lane_change - ISO 3888-1",
            "seed_car: seed car",
            "uniform, mu 0.30",
            "80.0 km/h",
            "FAIL (1 of 2 criteria failed)",
            "spun (|sideslip| over 57 deg) at t = 4.213 s",
            "99.6",
            "422 calls, mean 0.04 us, median 0.04 us, p99 0.11 us, max 1.90 us",
            "out/lane_change/",
            "trace.csv     4214 samples",
        ] {
            assert!(text.contains(needle), "no {needle:?} in\n{text}");
        }
    }

    #[test]
    fn the_summary_serialises() {
        let json = serde_json::to_value(sample()).unwrap();
        assert_eq!(json["passed"], false);
        assert_eq!(json["metrics"][0]["pass"], false);
        assert_eq!(json["metrics"][2]["criterion"], serde_json::Value::Null);
        assert_eq!(json["road"]["friction"]["mu"], 0.3);
        assert_eq!(json["files"][1]["file"], "summary.json");
    }

    #[test]
    fn the_summary_round_trips_through_json() {
        let text = serde_json::to_string(&sample()).unwrap();
        let back: Summary = serde_json::from_str(&text).unwrap();
        assert_eq!(back, sample());
    }
}
