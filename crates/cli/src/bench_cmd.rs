//! The `bench` command: a grid of controllers x maneuvers x conditions run in parallel
//! ([`yawlab_bench::runner`]), written as a report into `--out`: `index.html` (the page,
//! with plots), `report.md`, `results.json`, and each run's `runs/<id>/trace.csv`.
//!
//! Exit status: 0 when the grid ran and the report was written (failing criteria and runs
//! that could not be simulated are results, shown in the report); 1 when a file cannot be
//! read or written; 2 for a usage error (an unknown name, listed with the valid ones); 3
//! with `--baseline` when a run's pass turned into a fail, or a run into an error.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Context;
use clap::Parser;
use yawlab_bench::baseline::ChangeKind;
use yawlab_bench::grid::{
    parse_roads, parse_samples, parse_speeds, ControllerEntry, Grid, GridError,
};
use yawlab_bench::matrix::Verdict;
use yawlab_bench::results::Results;
use yawlab_bench::runner::{run_grid, RunOptions, RunRecord};

/// The command line.
#[derive(Debug, Parser)]
#[command(
    name = "bench",
    about = "Run every controller on every maneuver under each condition and write a report",
    long_about = "Run a grid of stability controllers x maneuvers x vehicles x roads x speeds \
        in parallel and write a report into --out: index.html (the summary matrix, the ranking \
        and each run's metrics, controller cost and plots, in one self-contained page), \
        report.md (the same tables in Markdown), results.json (every metric of every run) \
        and each run's runs/<id>/trace.csv. The default grid is every controller on every maneuver \
        of the catalogue, for each preset vehicle, on the dry, wet and snow roads at the \
        standard's speed; --quick is a small one.",
    after_help = "Examples:\n  bench --quick\n  bench --controllers none,pid --maneuvers \
        lane_change,sine_with_dwell --roads dry,snow --jobs 2\n  bench --quick --samples 20 --seed 1\n  bench --random 10000 --out sweep/\n  bench --grid grid.toml --out \
        report/ --baseline old/results.json\n\nExit status: 0 report written; 1 a file \
        could not be read or written; 2 usage error; 3 with --baseline, a pass turned into \
        a fail (with --random, a scenario panicked, was refused or contradicted itself)"
)]
pub struct Cli {
    /// Controllers, comma-separated registry names (none, pid, lqr, mpc).
    #[arg(long, value_delimiter = ',')]
    pub controllers: Option<Vec<String>>,
    /// Maneuvers, comma-separated catalogue names.
    #[arg(long, value_delimiter = ',')]
    pub maneuvers: Option<Vec<String>>,
    /// Vehicles, comma-separated presets or vehicle files.
    #[arg(long, value_delimiter = ',')]
    pub vehicles: Option<Vec<String>>,
    /// Roads, comma-separated: dry (mu 1.0), wet (0.6), snow (0.3), split_mu (1.0 / 0.3).
    #[arg(long, value_delimiter = ',')]
    pub roads: Option<Vec<String>>,
    /// Speeds, comma-separated: nominal (the standard's), near_limit (1.25 times it).
    #[arg(long, value_delimiter = ',')]
    pub speeds: Option<Vec<String>>,
    /// A saved grid (TOML); the list options above override its lists.
    #[arg(long)]
    pub grid: Option<PathBuf>,
    /// The small grid: none and pid on the lane change and the sine with dwell, seed car,
    /// dry and wet.
    #[arg(long)]
    pub quick: bool,
    /// Monte Carlo: run each cell N times, each sample with its own sensor seed, controller
    /// model mismatch and plant variation (ranges: the grid file's [variation] table); the
    /// report gives pass rates with 95 % intervals. Default: one nominal run per cell.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub samples: Option<i64>,
    /// Seed of the samples' draws (default 0, or the grid file's), or of --random's.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// The random robustness sweep instead of a grid: N whole scenarios drawn at random
    /// (preset, maneuver, controller, speed 0-60 m/s, friction 0.05-1.5 uniform, split or
    /// patchy, mirrored or not, sensor seed, model mismatch), each a single run, checked for
    /// panics, NaN and endings their metrics contradict; writes random.json and report.md.
    #[arg(long, value_name = "N", allow_negative_numbers = true,
          conflicts_with_all = ["controllers", "maneuvers", "vehicles", "roads", "speeds", "grid", "quick", "samples", "baseline"])]
    pub random: Option<i64>,
    /// Output folder.
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// Threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// An earlier results.json to compare with.
    #[arg(long)]
    pub baseline: Option<PathBuf>,
}

/// Why the command failed, with its exit status.
#[derive(Debug)]
pub struct CmdError {
    /// 1, 2 or 3 (see the module doc).
    pub code: u8,
    /// What went wrong.
    pub message: String,
}

fn usage(e: impl std::fmt::Display) -> CmdError {
    CmdError {
        code: 2,
        message: e.to_string(),
    }
}

fn failed(e: anyhow::Error) -> CmdError {
    CmdError {
        code: 1,
        message: crate::error_message(&e),
    }
}

/// The grid the command line asks for.
pub fn grid_of(cli: &Cli) -> Result<Grid, CmdError> {
    let base = if cli.quick {
        Grid::quick()
    } else {
        Grid::full()
    };
    let mut grid = match &cli.grid {
        Some(path) => Grid::from_file(path, base).map_err(|e| match e {
            GridError::Read { .. } | GridError::Parse { .. } => CmdError {
                code: 1,
                message: e.to_string(),
            },
            e => usage(e),
        })?,
        None => base,
    };
    if let Some(c) = &cli.controllers {
        grid.controllers = c.iter().map(|n| ControllerEntry::named(n)).collect();
    }
    if let Some(m) = &cli.maneuvers {
        grid.maneuvers = m.clone();
    }
    if let Some(v) = &cli.vehicles {
        grid.vehicles = v.clone();
    }
    if let Some(r) = &cli.roads {
        grid.roads = parse_roads(r).map_err(usage)?;
    }
    if let Some(s) = &cli.speeds {
        grid.speeds = parse_speeds(s).map_err(usage)?;
    }
    if let Some(n) = cli.samples {
        grid.samples = Some(parse_samples(n).map_err(|e| CmdError {
            code: 1,
            message: format!("--samples: {e}"),
        })?);
    }
    if let Some(seed) = cli.seed {
        grid.seed = seed;
    }
    grid.check().map_err(usage)?;
    Ok(grid)
}

/// Largest --random.
pub const MAX_RANDOM: i64 = 1_000_000;

/// `--random N`: the sweep, its records in random.json and its counts in report.md; exit 3
/// when a run panicked or contradicted itself.
fn run_random(cli: &Cli, n: i64, log: &mut (dyn Write + Send)) -> Result<(), CmdError> {
    if !(1..=MAX_RANDOM).contains(&n) {
        return Err(CmdError {
            code: 1,
            message: format!("--random {n}: the number of scenarios must be 1 to {MAX_RANDOM}"),
        });
    }
    let seed = cli.seed.unwrap_or(0);
    std::fs::create_dir_all(&cli.out)
        .with_context(|| format!("{}: cannot create the output folder", cli.out.display()))
        .map_err(failed)?;
    let started = Instant::now();
    let log = Mutex::new(log);
    let every = (n as usize / 100).max(1);
    let progress = |r: &yawlab_bench::sweep::SweepRecord, done: usize| {
        if done.is_multiple_of(every) || r.problem.is_some() {
            let mut log = log.lock().expect("the log");
            let _ = writeln!(
                log,
                "[{done}/{n}] scenario {} {} ({:.0} s){}",
                r.scenario.index,
                r.ending,
                started.elapsed().as_secs_f64(),
                r.problem
                    .as_deref()
                    .map(|p| format!(": {p}"))
                    .unwrap_or_default()
            );
        }
    };
    let records = yawlab_bench::sweep::run_sweep(n as u32, seed, cli.jobs, &progress)
        .map_err(|e| failed(anyhow::anyhow!(e)))?;
    let wall = started.elapsed().as_secs_f64();
    let write = |name: &str, text: String| {
        let path = cli.out.join(name);
        // Written whole to a temporary name, then renamed: never half a file.
        let tmp = cli.out.join(format!(".{name}.part"));
        std::fs::write(&tmp, text)
            .and_then(|_| std::fs::rename(&tmp, &path))
            .with_context(|| format!("{}: cannot write", path.display()))
            .map_err(failed)
    };
    write(
        "random.json",
        serde_json::to_string_pretty(&records).expect("records serialise"),
    )?;
    write(
        "report.md",
        yawlab_bench::sweep::markdown(&records, seed, wall),
    )?;
    let problems = records.iter().filter(|r| r.problem.is_some()).count();
    let log = log.into_inner().expect("the log");
    let _ = writeln!(
        log,
        "{} scenarios in {wall:.0} s, {problems} with a problem; report in {}",
        records.len(),
        cli.out.display()
    );
    if problems > 0 {
        return Err(CmdError {
            code: 3,
            message: format!(
                "{problems} scenarios panicked, were refused or contradicted themselves"
            ),
        });
    }
    Ok(())
}

/// Run the command; progress goes to `log` (a bar on a terminal, a line per run otherwise).
pub fn run(cli: &Cli, log: &mut (dyn Write + Send)) -> Result<(), CmdError> {
    if let Some(n) = cli.random {
        return run_random(cli, n, log);
    }
    let grid = grid_of(cli)?;
    let baseline = match &cli.baseline {
        Some(path) => Some(Results::read(path).map_err(|e| failed(e.into()))?),
        None => None,
    };
    std::fs::create_dir_all(&cli.out)
        .with_context(|| format!("{}: cannot create the output folder", cli.out.display()))
        .map_err(failed)?;
    let total = grid.cells().len();
    let jobs = if cli.jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        cli.jobs
    };
    let started = Instant::now();
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(total as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta} {msg}",
            )
            .expect("a valid template"),
        );
        bar
    });
    let log = Mutex::new(log);
    let progress = |record: &RunRecord, done: usize| {
        let verdict = Verdict::of(record).word();
        match &bar {
            Some(bar) => {
                bar.set_position(done as u64);
                bar.set_message(format!("{} {verdict}", record.id));
            }
            None => {
                let mut log = log.lock().expect("the log");
                let _ = writeln!(
                    log,
                    "[{done}/{total}] {} {verdict} ({:.0} s)",
                    record.id,
                    started.elapsed().as_secs_f64()
                );
            }
        }
    };
    let options = RunOptions {
        jobs,
        folder: Some(cli.out.clone()),
        cancel: None,
    };
    let records = run_grid(&grid, &options, &progress).map_err(|e| failed(anyhow::anyhow!(e)))?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let results = Results::new(grid, records, started.elapsed().as_secs_f64(), jobs);
    let changes = yawlab_bench::report::write(&cli.out, &results, baseline.as_ref())
        .map_err(|e| failed(anyhow::anyhow!(e)))?;
    let log = log.into_inner().expect("the log");
    let _ = writeln!(
        log,
        "{} runs in {:.0} s; report in {}",
        results.runs.len(),
        results.wall_s,
        cli.out.display()
    );
    if let Some((changes, unmatched)) = &changes {
        let regressions = changes
            .iter()
            .filter(|c| c.kind == ChangeKind::Regression)
            .count();
        let worse = changes
            .iter()
            .filter(|c| c.kind == ChangeKind::Worse)
            .count();
        let _ = writeln!(
            log,
            "against the baseline: {regressions} regressions, {worse} metrics worse, {} runs \
             in only one of the two",
            unmatched.len()
        );
        for c in changes.iter().filter(|c| c.kind != ChangeKind::Better) {
            let _ = writeln!(
                log,
                "  {:?}: {} {}: {} -> {}",
                c.kind, c.run, c.what, c.before, c.now
            );
        }
        if regressions > 0 {
            return Err(CmdError {
                code: 3,
                message: format!("{regressions} runs regressed against the baseline"),
            });
        }
    }
    Ok(())
}
