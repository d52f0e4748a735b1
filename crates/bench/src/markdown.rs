//! `report.md`: the report's tables in Markdown, for pasting into a pull request.

use std::fmt::Write;

use crate::baseline::Change;
use crate::matrix::{condition_tables, count, metric, ranking, Verdict};
use crate::results::Results;
use crate::runner::Outcome;
use crate::summary::format_value;

/// Text fit for a table cell: one line, `|` escaped.
fn cell(text: &str) -> String {
    text.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace('|', "\\|")
}

/// The do-no-harm section: every controlled run against the passive car's (when the grid has
/// the passive car).
fn harm_section(md: &mut String, results: &Results) {
    if !results
        .runs
        .iter()
        .any(|r| r.cell.controller.kind == "none")
    {
        return;
    }
    let harms = crate::harm::harms(&results.runs);
    let unexplained = harms.iter().filter(|h| h.unexplained()).count();
    let empty: usize = results
        .runs
        .iter()
        .filter(|r| r.cell.controller.kind == "none")
        .filter_map(|r| {
            r.summary()
                .map(|s| crate::harm::empty_passes(&r.cell.maneuver, &s.metrics).len())
        })
        .sum();
    let _ = writeln!(
        md,
        "## Do no harm\n\nEach controlled run against the passive car's run of the same \
         cell: {} findings, {unexplained} of them not a documented trade-off. Passive passes \
         that measure nothing are not judged ({empty} here: {}).\n",
        harms.len(),
        crate::harm::EMPTY_PASSES
            .iter()
            .map(|e| e.4)
            .collect::<Vec<_>>()
            .join("; ")
    );
    if harms.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "| run | what | passive | controlled | trade-off |\n|---|---|---|---|---|"
    );
    for h in &harms {
        let (what, passive, controlled, why) = match &h.kind {
            crate::harm::HarmKind::Ending {
                passive,
                controlled,
            } => (
                "ending".to_string(),
                passive.clone(),
                controlled.clone(),
                "",
            ),
            crate::harm::HarmKind::Verdict => {
                ("verdict".to_string(), "pass".into(), "FAIL".into(), "")
            }
            crate::harm::HarmKind::Criterion {
                name,
                values,
                trade_off,
            } => (
                name.clone(),
                format_value(values.0),
                format_value(values.1),
                trade_off.unwrap_or(""),
            ),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            cell(&h.run),
            cell(&what),
            cell(&passive),
            cell(&controlled),
            cell(if why.is_empty() { "no" } else { why })
        );
    }
    let _ = writeln!(md);
}

/// A sampled grid's statistics per cell (nothing for a nominal grid).
fn samples_section(md: &mut String, results: &Results) {
    let Some(n) = results.grid.samples else {
        return;
    };
    let v = &results.grid.variation;
    let ranges = serde_json::to_value(v)
        .ok()
        .and_then(|x| x.as_object().cloned())
        .map(|o| {
            o.iter()
                .map(|(k, x)| format!("{k} {x}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
    let _ = writeln!(
        md,
        "## Samples\n\n{n} samples per cell, drawn with seed {} (uniform over: {ranges}). \
         Pass rate with its 95 % Wilson interval; the worst and the median sample (plotted on \
         their own pages, runs/<id>/index.html); per criterion that every sample reports, its median and its worst value \
         over the samples.\n",
        results.grid.seed
    );
    let stats = crate::stats::by_cell(&results.runs);
    let _ = writeln!(
        md,
        "| cell | passed | 95 % interval | worst sample | median sample |\n|---|---|---|---|---|"
    );
    for s in &stats {
        let interval = s.interval_text();
        let _ = writeln!(
            md,
            "| {} | {} of {} | {interval} | {} | {} |",
            cell(&s.worst.cell.group_id()),
            s.passed,
            s.judged,
            cell(&s.worst.id),
            cell(&s.median.id)
        );
    }
    let _ = writeln!(
        md,
        "\n| cell | criterion | median | worst | met by | limit |\n|---|---|---|---|---|---|"
    );
    for s in &stats {
        for c in &s.criteria {
            let _ = writeln!(
                md,
                "| {} | {} | {} {} | {} {} | {} of {} | {} |",
                cell(&s.worst.cell.group_id()),
                cell(&c.name),
                format_value(c.median),
                cell(&c.unit),
                format_value(c.worst),
                cell(&c.unit),
                c.passes,
                c.n,
                cell(&c.criterion)
            );
        }
    }
    let _ = writeln!(md);
}

/// The Markdown report of `results`, with the changes against a baseline if given.
pub fn report(results: &Results, changes: Option<&[Change]>) -> String {
    let mut md = String::new();
    let runs = &results.runs;
    let count = |v: Verdict| count(results, v);
    let _ = writeln!(md, "# yawlab controller benchmark\n");
    let _ = writeln!(
        md,
        "{} runs in {:.0} s on {} threads (yawlab {}): {} pass, {} fail, {} without a \
         criterion, {} errors.\n",
        runs.len(),
        results.wall_s,
        results.jobs,
        results.yawlab_version,
        count(Verdict::Pass),
        count(Verdict::Fail),
        count(Verdict::Info),
        count(Verdict::Error)
    );
    if let Some(changes) = changes {
        let _ = writeln!(md, "## Changes against the baseline\n");
        if changes.is_empty() {
            let _ = writeln!(md, "None beyond the tolerance.\n");
        } else {
            let _ = writeln!(
                md,
                "| kind | run | what | before | now |\n|---|---|---|---|---|"
            );
            for c in changes {
                let _ = writeln!(
                    md,
                    "| {:?} | {} | {} | {} | {} |",
                    c.kind,
                    cell(&c.run),
                    cell(&c.what),
                    cell(&c.before),
                    cell(&c.now)
                );
            }
            let _ = writeln!(md);
        }
    }
    harm_section(&mut md, results);
    let _ = writeln!(
        md,
        "## Ranking\n\nScore: the share of a controller's judged runs (those with a criterion, \
         and errors) that passed; ties go to fewer spins.\n"
    );
    let _ = writeln!(
        md,
        "| rank | controller | score | passed | judged | spins | errors |\n|---|---|---|---|---|---|---|"
    );
    for (i, r) in ranking(results).iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {:.2} | {} | {} | {} | {} |",
            i + 1,
            r.controller,
            r.score,
            r.passed,
            r.judged,
            r.spins,
            r.errors
        );
    }
    let _ = writeln!(md, "\n## Summary matrix\n");
    for table in condition_tables(results) {
        let _ = writeln!(md, "### {}\n", cell(&table.condition));
        let _ = write!(md, "| maneuver |");
        for c in &table.controllers {
            let _ = write!(md, " {c} |");
        }
        let _ = write!(md, "\n|---|");
        for _ in &table.controllers {
            let _ = write!(md, "---|");
        }
        let _ = writeln!(md);
        for (m, row) in table.maneuvers.iter().zip(&table.cells) {
            let _ = write!(md, "| {} |", cell(m));
            for c in row {
                let _ = write!(md, " {} |", cell(&c.text()));
            }
            let _ = writeln!(md);
        }
        let _ = writeln!(md);
    }
    samples_section(&mut md, results);
    let _ = writeln!(
        md,
        "## Runs\n\n| run | verdict | ending | real-time factor | controller calls | median call (us) | p99 call (us) | longest call (us) | QP iterations, mean | QP not solved | fallbacks |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in runs {
        match &r.outcome {
            Outcome::Error { message } => {
                let _ = writeln!(
                    md,
                    "| {} | error | {} | | | | | | | | |",
                    cell(&r.id),
                    cell(message)
                );
            }
            Outcome::Ran { summary } => {
                let t = &summary.timing;
                let opt = |v: Option<f64>| v.map(format_value).unwrap_or_default();
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    cell(&r.id),
                    Verdict::of(r).word(),
                    summary.ending,
                    opt(t.realtime_factor),
                    t.controller.calls,
                    format_value(1e6 * t.controller.median_s),
                    format_value(1e6 * t.controller.p99_s),
                    format_value(1e6 * t.controller.max_s),
                    opt(metric(r, "solver iterations, mean")),
                    opt(metric(r, "QP not solved")),
                    opt(metric(r, "fallbacks applied")),
                );
            }
        }
    }
    md
}
