//! `--baseline OLD/results.json`: what changed against an earlier benchmark, worst first.
//!
//! Per run found in both (by id): a verdict of the matrix that went from pass (or ran,
//! without a criterion) to fail, or a run that now fails to simulate, is a **regression**
//! (the command then exits non-zero). A criterion that passed and now fails, one the run no
//! longer reports, or a metric with a criterion that moved the wrong way by more than
//! [`RELATIVE_TOLERANCE`] of its old value (and [`ABSOLUTE_TOLERANCE`]) is **worse**; the
//! wrong way is read from the criterion: `<=`, `<` or a count that must be `0` want it
//! lower, `>=` or `>` higher, and `|value| ...` judges the magnitude. Metrics without a
//! criterion are not judged (the ending and the verdict speak for them); the opposite moves
//! are improvements. Wall-clock figures are never compared.
//!
//! When either side is a sampled grid, cells are compared by their pass rates instead: a
//! rate below the baseline's 95 % Wilson interval is a regression
//! (`compare_pass_rates`).

use serde::Serialize;

use crate::matrix::Verdict;
use crate::results::{is_timing, Results};
use crate::runner::Outcome;
use crate::stats::SampleStats;

/// A metric's change beyond this share of its old value counts.
pub const RELATIVE_TOLERANCE: f64 = 0.05;

/// ... and beyond this much in its unit.
pub const ABSOLUTE_TOLERANCE: f64 = 1e-6;

/// What kind of change.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeKind {
    /// A pass turned into a fail, or a run into an error.
    Regression,
    /// A metric with a criterion moved the wrong way beyond the tolerance.
    Worse,
    /// A fail turned into a pass, an error into a run, or a metric moved the right way.
    Better,
}

/// One change.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Change {
    /// What kind.
    pub kind: ChangeKind,
    /// The run's id.
    pub run: String,
    /// The metric (or "verdict", "run").
    pub what: String,
    /// Before and now, in words.
    pub before: String,
    /// Now.
    pub now: String,
}

/// The changes from `baseline` to `now`, regressions first, then worse metrics, then
/// improvements; and the ids of runs in only one of them.
pub fn compare(baseline: &Results, now: &Results) -> (Vec<Change>, Vec<String>) {
    if baseline.grid.samples.is_some() || now.grid.samples.is_some() {
        return compare_pass_rates(baseline, now);
    }
    let mut changes = Vec::new();
    let mut unmatched = Vec::new();
    for run in &now.runs {
        let Some(old) = baseline.runs.iter().find(|r| r.id == run.id) else {
            unmatched.push(run.id.clone());
            continue;
        };
        let change = |kind, what: &str, before: String, now: String| Change {
            kind,
            run: run.id.clone(),
            what: what.to_string(),
            before,
            now,
        };
        match (&old.outcome, &run.outcome) {
            (Outcome::Ran { .. }, Outcome::Error { message }) => changes.push(change(
                ChangeKind::Regression,
                "run",
                "ran".into(),
                format!("error: {message}"),
            )),
            (Outcome::Error { message }, Outcome::Ran { .. }) => changes.push(change(
                ChangeKind::Better,
                "run",
                format!("error: {message}"),
                "ran".into(),
            )),
            (Outcome::Error { .. }, Outcome::Error { .. }) => {}
            (Outcome::Ran { summary: a }, Outcome::Ran { summary: b }) => {
                // The matrix's verdicts (a run without a criterion that now spins fails).
                let (was, is) = (Verdict::of(old), Verdict::of(run));
                let good = |v: Verdict| matches!(v, Verdict::Pass | Verdict::Info);
                if good(was) && !good(is) {
                    changes.push(change(
                        ChangeKind::Regression,
                        "verdict",
                        was.word().into(),
                        is.word().into(),
                    ));
                } else if !good(was) && good(is) {
                    changes.push(change(
                        ChangeKind::Better,
                        "verdict",
                        was.word().into(),
                        is.word().into(),
                    ));
                }
                let words =
                    |v: f64, unit: &str| format!("{} {unit}", crate::summary::format_value(v));
                // A criterion the run no longer reports (an instant it no longer reaches).
                for o in a.metrics.iter().filter(|o| o.pass.is_some()) {
                    if !b.metrics.iter().any(|m| m.name == o.name) {
                        changes.push(change(
                            ChangeKind::Worse,
                            &o.name,
                            words(o.value, &o.unit),
                            "not measured".into(),
                        ));
                    }
                }
                for m in &b.metrics {
                    if is_timing(&m.name, &m.unit) {
                        continue;
                    }
                    let Some(o) = a.metrics.iter().find(|x| x.name == m.name) else {
                        continue;
                    };
                    // A criterion it passed and now fails, whichever way the value moved.
                    if o.pass == Some(true) && m.pass == Some(false) {
                        changes.push(change(
                            ChangeKind::Worse,
                            &m.name,
                            format!("{} (pass)", words(o.value, &o.unit)),
                            format!("{} (fail)", words(m.value, &m.unit)),
                        ));
                        continue;
                    }
                    let Some((direction, magnitude)) =
                        m.criterion.as_deref().and_then(wanted_direction)
                    else {
                        continue;
                    };
                    let value = |v: f64| if magnitude { v.abs() } else { v };
                    let delta = value(m.value) - value(o.value);
                    let tolerance = (RELATIVE_TOLERANCE * o.value.abs()).max(ABSOLUTE_TOLERANCE);
                    if delta.abs() <= tolerance {
                        continue;
                    }
                    let kind = if delta * direction < 0.0 {
                        ChangeKind::Worse
                    } else {
                        ChangeKind::Better
                    };
                    changes.push(change(
                        kind,
                        &m.name,
                        words(o.value, &m.unit),
                        words(m.value, &m.unit),
                    ));
                }
            }
        }
    }
    for old in &baseline.runs {
        if !now.runs.iter().any(|r| r.id == old.id) {
            unmatched.push(old.id.clone());
        }
    }
    changes.sort_by_key(|c| c.kind);
    (changes, unmatched)
}

/// A pass rate in words: `k/n (lo-hi %)`.
fn rate_words(s: &SampleStats) -> String {
    format!(
        "{}/{} ({:.0}-{:.0} %)",
        s.passed,
        s.judged,
        100.0 * s.interval.0,
        100.0 * s.interval.1
    )
}

/// [`compare`] when either side is sampled: per cell (its samples together), a pass rate
/// below the baseline's 95 % Wilson interval is a **regression**, above it **better**; more
/// samples that could not run is a regression. (A nominal side is a cell of one sample, so
/// its interval is wide: one run says little.)
fn compare_pass_rates(baseline: &Results, now: &Results) -> (Vec<Change>, Vec<String>) {
    let old = crate::stats::by_cell(&baseline.runs);
    let new = crate::stats::by_cell(&now.runs);
    let mut changes = Vec::new();
    let mut unmatched = Vec::new();
    for n in &new {
        let id = n.worst.cell.group_id();
        let Some(o) = old.iter().find(|o| o.worst.cell.group_id() == id) else {
            unmatched.push(id);
            continue;
        };
        let change = |kind, what: &str| Change {
            kind,
            run: id.clone(),
            what: what.into(),
            before: rate_words(o),
            now: rate_words(n),
        };
        if n.errors > o.errors {
            changes.push(change(ChangeKind::Regression, "samples that could not run"));
        }
        if let (Some(p), Some(_)) = (n.pass_rate(), o.pass_rate()) {
            if p < o.interval.0 {
                changes.push(change(ChangeKind::Regression, "pass rate"));
            } else if p > o.interval.1 {
                changes.push(change(ChangeKind::Better, "pass rate"));
            }
        }
    }
    for o in &old {
        let id = o.worst.cell.group_id();
        if !new.iter().any(|n| n.worst.cell.group_id() == id) {
            unmatched.push(id);
        }
    }
    changes.sort_by_key(|c| c.kind);
    (changes, unmatched)
}

/// Which way a criterion wants its metric: +1 higher (`>=`, `>`), -1 lower (`<=`, `<`, or a
/// count that must be `0`), and whether it judges the magnitude (`|value| <= ...`); `None`
/// when it says neither.
pub(crate) fn wanted_direction(criterion: &str) -> Option<(f64, bool)> {
    let c = criterion.trim_start();
    let (c, magnitude) = match c.strip_prefix("|value|") {
        Some(rest) => (rest.trim_start(), true),
        None => (c, false),
    };
    if c.starts_with(">=") || c.starts_with('>') {
        Some((1.0, magnitude))
    } else if c.starts_with("<=") || c.starts_with('<') || c.starts_with("0 ") || c == "0" {
        Some((-1.0, magnitude))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_come_from_the_criterion() {
        assert_eq!(
            wanted_direction("<= 35 % of the first peak"),
            Some((-1.0, false))
        );
        assert_eq!(
            wanted_direction(">= 1.83 m (amplitude >= 5 A)"),
            Some((1.0, false))
        );
        assert_eq!(wanted_direction("|value| <= 8 deg"), Some((-1.0, true)));
        assert_eq!(
            wanted_direction("0 (no cone under the car's outline)"),
            Some((-1.0, false))
        );
        assert_eq!(wanted_direction("none"), None);
    }
}
