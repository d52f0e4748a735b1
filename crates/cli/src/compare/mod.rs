//! `compare`: how well two traces agree, channel by channel, the way the seed paper
//! validated one implementation against another (r^2 of the trajectories, its eq. 8).
//!
//! - [`trace_csv`]: reading a trace (ours or another tool's CSV export).
//! - [`map`]: `--map` entries, B's column names and units onto A's.
//! - [`align`]: B linearly interpolated at A's sample times (no extrapolation).
//! - [`stats`]: r^2, RMS and max of the difference, means.
//! - [`report`]: the table, CSV and JSON output.

pub mod align;
pub mod map;
pub mod report;
pub mod stats;
pub mod trace_csv;

use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, ensure};
use clap::Parser;

use map::{MapEntry, Scale};
use report::{ChannelReport, Compared, Report, TraceInfo};
use trace_csv::CsvTable;

/// Names tried, in this order, for the time column when `--time` is not given.
pub const TIME_NAMES: [&str; 5] = ["time_s", "time", "Time", "TIME", "t"];

const MAP_HELP: &str = "\
--map A_NAME=B_EXPR[,A_NAME=B_EXPR...] (repeatable) says which column of B stands for A's
channel A_NAME, where B_EXPR is
  B_NAME              the column as it is             x_m=X_pos
  B_NAME*FACTOR       multiplied (unit conversion)    yaw_rate_radps=yaw_rate_degps*0.0174533
  B_NAME/DIVISOR      divided                         x_m=X_mm/1000
FACTOR and DIVISOR are plain numbers (negative flips a sign: y_m=Y*-1). The key `time`
stands for A's time column, whatever its name (time=t, time=t_ms/1000). A channel not
mapped is compared with B's column of the same name, if any. Names cannot contain commas.";

const OUTPUT_HELP: &str = "\
Alignment: B is linearly interpolated at those of A's sample times that lie inside B's time
range (never extrapolated), and within --from/--to. At least 2 samples must overlap.

Output, one row per channel: n (samples compared), r^2 (eq. 8 of the seed paper: the squared
correlation of A and B; n/a for a constant channel, null in JSON), the RMS of B - A, the
largest |B - A| and the time of its first occurrence, the means of A and B. Differences and
means are in A's units (B converted by --map). --csv and --json print full precision.

Input: a header row of column names, then one row of numbers per sample; time increasing
strictly. Comma separated (tab or semicolon when the header has no comma); cells trimmed.
Only the time column and the compared columns must be numeric.

Exit status: 0 success; 1 a file cannot be read or compared (the message names the file,
line and column; unknown channel names list the available ones); 2 a usage error.";

/// `compare`: agreement of two traces, per channel.
#[derive(Debug, Parser)]
#[command(
    name = "compare",
    version,
    about = "Compare two traces channel by channel: r^2 (seed paper eq. 8), RMS and max difference",
    long_about = "Compare two traces channel by channel: r^2 (the seed paper's eq. 8), RMS and \
                  max difference, after aligning B on A's sample times.\n\n\
                  Compares the channels present in both files by name; --map names (and \
                  converts) B's columns for A's channels, for exports from Adams, CarSim, \
                  CarMaker and the like.",
    after_help = "Example: compare run.csv carsim.csv --map time=t,x_m=X_pos,y_m=Y_pos\n\
                  More, including the --map syntax, with '--help'.",
    after_long_help = format!(
        "{MAP_HELP}\n\n{OUTPUT_HELP}\n\nExamples:\n  \
         compare run.csv run_ref.csv\n  \
         compare run.csv carsim.csv --map time=t,x_m=X_pos,y_m=Y_pos --channels x_m,y_m\n  \
         compare run.csv adams.csv --map time=Time,x_m=X_mm/1000,yaw_rate_radps=r_degps*0.0174533\n  \
         compare run.csv other.csv --from 1 --to 4 --json"
    ),
    arg_required_else_help = true
)]
pub struct Cli {
    /// Reference trace (CSV). Its sample times are the ones compared.
    #[arg(value_name = "A.csv")]
    pub a: PathBuf,
    /// Trace to compare with A (CSV), interpolated at A's times.
    #[arg(value_name = "B.csv")]
    pub b: PathBuf,
    /// B's column (and unit factor) for A's channels: A_NAME=B_NAME[*FACTOR|/DIVISOR],...
    #[arg(long, value_name = "A=B,...", value_delimiter = ',', allow_hyphen_values = true,
          value_parser = map::parse_map_entry)]
    pub map: Vec<MapEntry>,
    /// Compare only these channels of A, in this order [default: all in both files].
    #[arg(long, value_name = "NAME,...", value_delimiter = ',', value_parser = parse_name)]
    pub channels: Vec<String>,
    /// Name of the time column in both files [default: the first of time_s, time, Time, TIME,
    /// t present]. `--map time=NAME` names B's.
    #[arg(long, value_name = "NAME", value_parser = parse_name)]
    pub time: Option<String>,
    /// Compare only samples at or after this time, s.
    #[arg(long, value_name = "S", allow_hyphen_values = true, value_parser = parse_finite)]
    pub from: Option<f64>,
    /// Compare only samples at or before this time, s.
    #[arg(long, value_name = "S", allow_hyphen_values = true, value_parser = parse_finite)]
    pub to: Option<f64>,
    /// Print the table as CSV (full precision).
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// Print JSON (full precision, null for an undefined r^2).
    #[arg(long)]
    pub json: bool,
}

fn parse_name(s: &str) -> Result<String, String> {
    let s = s.trim();
    if s.is_empty() {
        return Err("empty name".into());
    }
    Ok(s.to_string())
}

fn parse_finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("'{s}' is not a finite number")),
    }
}

impl Cli {
    /// Checks across options that clap cannot make (a usage error, exit 2, when they fail).
    pub fn validate(&self) -> Result<(), String> {
        if let (Some(from), Some(to)) = (self.from, self.to) {
            if from > to {
                return Err(format!("--from {from} is after --to {to}"));
            }
        }
        for (i, e) in self.map.iter().enumerate() {
            if self.map[..i].iter().any(|f| f.a == e.a) {
                return Err(format!("--map: '{}' is mapped twice", e.a));
            }
        }
        for (i, c) in self.channels.iter().enumerate() {
            if self.channels[..i].contains(c) {
                return Err(format!("--channels: '{c}' is listed twice"));
            }
        }
        Ok(())
    }
}

/// Which columns are compared with which.
#[derive(Debug)]
struct Plan {
    a_time: usize,
    b_time: usize,
    b_time_scale: Scale,
    /// (A column, B column, scale), in output order.
    pairs: Vec<(usize, usize, Scale)>,
    only_in_a: Vec<String>,
    only_in_b: Vec<String>,
}

/// The time column of a file: `explicit` (name, and the option that gave it), else the first
/// of [`TIME_NAMES`] present. `hint` says how to name it.
fn time_column(t: &CsvTable, explicit: Option<(&str, &str)>, hint: &str) -> anyhow::Result<usize> {
    let shown = t.path().display();
    if let Some((name, from)) = explicit {
        return t.index(name).ok_or_else(|| {
            anyhow::anyhow!(
                "{shown}:1: no column '{name}' (the time column, from {from}); columns: {}",
                t.list_names(None)
            )
        });
    }
    TIME_NAMES.iter().find_map(|n| t.index(n)).ok_or_else(|| {
        anyhow::anyhow!(
            "{shown}:1: no time column (looked for {}); name it with {hint}; columns: {}",
            TIME_NAMES.join(", "),
            t.list_names(None)
        )
    })
}

impl Plan {
    fn new(cli: &Cli, a: &CsvTable, b: &CsvTable) -> anyhow::Result<Plan> {
        let (a_shown, b_shown) = (a.path().display(), b.path().display());
        let a_time = time_column(a, cli.time.as_deref().map(|n| (n, "--time")), "--time NAME")?;
        let a_time_name = &a.names()[a_time];
        let (time_maps, chan_maps): (Vec<&MapEntry>, Vec<&MapEntry>) =
            cli.map.iter().partition(|e| e.is_time(a_time_name));
        if time_maps.len() > 1 {
            bail!("--map: the time column is mapped twice ('time' and '{a_time_name}')");
        }
        let (b_time, b_time_scale) = match time_maps.first() {
            Some(e) => {
                ensure!(
                    e.scale.factor() > 0.0,
                    "--map {e}: the factor of the time column must be positive"
                );
                (time_column(b, Some((&e.b, "--map")), "")?, e.scale)
            }
            None => {
                let explicit = cli.time.as_deref().map(|n| (n, "--time"));
                (time_column(b, explicit, "--map time=NAME")?, Scale::ONE)
            }
        };
        let a_channels = a.list_names(Some(a_time));
        let mut mapped = Vec::new();
        for e in chan_maps {
            let Some(ia) = a.index(&e.a) else {
                bail!(
                    "--map {e}: {a_shown} has no channel '{}'; its channels: {a_channels}",
                    e.a
                );
            };
            let Some(ib) = b.index(&e.b) else {
                bail!(
                    "--map {e}: {b_shown} has no column '{}'; its columns: {}",
                    e.b,
                    b.list_names(Some(b_time))
                );
            };
            mapped.push((ia, ib, e.scale));
        }
        // Every channel of A with a counterpart in B: mapped, else B's column of that name.
        let mut pairs = Vec::new();
        let mut only_in_a = Vec::new();
        for (ia, name) in a.names().iter().enumerate() {
            if ia == a_time || name.is_empty() {
                continue;
            }
            if let Some(&m) = mapped.iter().find(|m| m.0 == ia) {
                pairs.push(m);
            } else if let Some(ib) = b.index(name).filter(|&ib| ib != b_time) {
                pairs.push((ia, ib, Scale::ONE));
            } else {
                only_in_a.push(name.clone());
            }
        }
        let only_in_b = b
            .names()
            .iter()
            .enumerate()
            .filter(|&(ib, n)| ib != b_time && !n.is_empty() && !pairs.iter().any(|p| p.1 == ib))
            .map(|(_, n)| n.clone())
            .collect();
        if !cli.channels.is_empty() {
            let mut chosen = Vec::new();
            for c in &cli.channels {
                let Some(ia) = a.index(c) else {
                    bail!("--channels: {a_shown} has no channel '{c}'; its channels: {a_channels}");
                };
                if ia == a_time {
                    bail!("--channels: '{c}' is the time column of {a_shown}");
                }
                let Some(&p) = pairs.iter().find(|p| p.0 == ia) else {
                    bail!(
                        "--channels: '{c}' is not in {b_shown} (name B's column with --map \
                         {c}=B_NAME); its columns: {}",
                        b.list_names(Some(b_time))
                    );
                };
                chosen.push(p);
            }
            pairs = chosen;
        }
        if pairs.is_empty() {
            bail!(
                "{a_shown} and {b_shown} have no channel in common (pair them with --map \
                 A_NAME=B_NAME); channels of A: {a_channels}; columns of B: {}",
                b.list_names(Some(b_time))
            );
        }
        Ok(Plan {
            a_time,
            b_time,
            b_time_scale,
            pairs,
            only_in_a,
            only_in_b,
        })
    }
}

/// Build the report of a command line: read both files, align, measure.
pub fn compare(cli: &Cli) -> anyhow::Result<Report> {
    let a = CsvTable::open(&cli.a)?;
    let b = CsvTable::open(&cli.b)?;
    let plan = Plan::new(cli, &a, &b)?;
    let a_cols: Vec<usize> = plan.pairs.iter().map(|p| p.0).collect();
    let b_cols: Vec<usize> = plan.pairs.iter().map(|p| p.1).collect();
    let ca = a.read_columns(plan.a_time, &a_cols)?;
    let mut cb = b.read_columns(plan.b_time, &b_cols)?;
    if !plan.b_time_scale.is_one() {
        cb.time
            .iter_mut()
            .for_each(|t| *t = plan.b_time_scale.apply(*t));
    }
    for (v, p) in cb.values.iter_mut().zip(&plan.pairs) {
        if !p.2.is_one() {
            v.iter_mut().for_each(|x| *x = p.2.apply(*x));
        }
    }
    let al = align::align(&ca.time, &cb.time, cli.from, cli.to);
    let info = |t: &CsvTable, time_col: usize, scale: Scale, times: &[f64]| TraceInfo {
        file: t.path().display().to_string(),
        time_column: t.names()[time_col].clone(),
        time_factor: scale.factor(),
        time_suffix: scale.suffix(),
        samples: times.len(),
        t_start_s: times.first().copied().unwrap_or(f64::NAN),
        t_end_s: times.last().copied().unwrap_or(f64::NAN),
    };
    let ia = info(&a, plan.a_time, Scale::ONE, &ca.time);
    let ib = info(&b, plan.b_time, plan.b_time_scale, &cb.time);
    if al.len() < 2 {
        let mut window = String::new();
        if let Some(f) = cli.from {
            window.push_str(&format!(" --from {f}"));
        }
        if let Some(t) = cli.to {
            window.push_str(&format!(" --to {t}"));
        }
        if !window.is_empty() {
            window.insert_str(0, " within");
        }
        bail!(
            "{} (t {} .. {} s) and {} (t {} .. {} s) overlap in {} of A's samples{window}; \
             at least 2 are needed",
            ia.file,
            ia.t_start_s,
            ia.t_end_s,
            ib.file,
            ib.t_start_s,
            ib.t_end_s,
            al.len()
        );
    }
    let t_used = al.a_part(&ca.time);
    let channels = plan
        .pairs
        .iter()
        .zip(ca.values.iter().zip(&cb.values))
        .filter_map(|(&(ja, jb, scale), (va, vb))| {
            let s = stats::channel_stats(al.a_part(va), &al.b_resampled(vb))?;
            Some(ChannelReport {
                channel: a.names()[ja].clone(),
                n: s.n,
                r2: s.r2,
                rms_diff: s.rms_diff,
                max_abs_diff: s.max_abs_diff,
                max_abs_diff_time_s: t_used[s.max_abs_diff_index],
                mean_a: s.mean_a,
                mean_b: s.mean_b,
                b_column: b.names()[jb].clone(),
                b_factor: scale.factor(),
                b_expr: format!("{}{}", b.names()[jb], scale.suffix()),
            })
        })
        .collect();
    Ok(Report {
        a: ia,
        b: ib,
        from_s: cli.from,
        to_s: cli.to,
        compared: Compared {
            samples: al.len(),
            t_start_s: t_used[0],
            t_end_s: t_used[t_used.len() - 1],
        },
        channels,
        only_in_a: plan.only_in_a,
        only_in_b: plan.only_in_b,
    })
}

/// Run a command line, writing the result to `out`.
pub fn run(cli: &Cli, out: &mut dyn Write) -> anyhow::Result<()> {
    let report = compare(cli)?;
    if cli.json {
        report.write_json(out)
    } else if cli.csv {
        report.write_csv(out)
    } else {
        report.write_table(out)
    }
}
