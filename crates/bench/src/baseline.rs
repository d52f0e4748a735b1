//! `--baseline OLD/results.json`: what changed against an earlier benchmark, worst first.
//!
//! Per run found in both (by id): a verdict that went from pass to fail, or a run that now
//! fails to simulate, is a **regression** (the command then exits non-zero); a metric that
//! moved the wrong way by more than [`RELATIVE_TOLERANCE`] of its old value (and
//! [`ABSOLUTE_TOLERANCE`]) is **worse** (the wrong way is read from its criterion: `<=` or
//! `<` wants it lower, `>=` or `>` higher; the ending and the verdict speak for metrics
//! without a criterion, which are not judged); the opposite moves are improvements. Wall-
//! clock figures are never compared.

use serde::Serialize;

use crate::results::{is_timing, Results};
use crate::runner::Outcome;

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
                match (a.passed, b.passed) {
                    (Some(true), Some(false)) => changes.push(change(
                        ChangeKind::Regression,
                        "verdict",
                        "pass".into(),
                        "fail".into(),
                    )),
                    (Some(false), Some(true)) => changes.push(change(
                        ChangeKind::Better,
                        "verdict",
                        "fail".into(),
                        "pass".into(),
                    )),
                    _ => {}
                }
                for m in &b.metrics {
                    if is_timing(&m.name, &m.unit) {
                        continue;
                    }
                    let Some(o) = a.metrics.iter().find(|x| x.name == m.name) else {
                        continue;
                    };
                    let Some(direction) = m.criterion.as_deref().and_then(wanted_direction) else {
                        continue;
                    };
                    let delta = m.value - o.value;
                    let tolerance = (RELATIVE_TOLERANCE * o.value.abs()).max(ABSOLUTE_TOLERANCE);
                    if delta.abs() <= tolerance {
                        continue;
                    }
                    let kind = if delta * direction < 0.0 {
                        ChangeKind::Worse
                    } else {
                        ChangeKind::Better
                    };
                    let words = |v: f64| format!("{} {}", crate::summary::format_value(v), m.unit);
                    changes.push(change(kind, &m.name, words(o.value), words(m.value)));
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

/// +1 when a criterion wants its metric higher (`>=`, `>`), -1 lower (`<=`, `<`), `None`
/// when it says neither.
fn wanted_direction(criterion: &str) -> Option<f64> {
    let c = criterion.trim_start();
    if c.starts_with(">=") || c.starts_with('>') {
        Some(1.0)
    } else if c.starts_with("<=") || c.starts_with('<') {
        Some(-1.0)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_come_from_the_criterion() {
        assert_eq!(wanted_direction("<= 35 % of the first peak"), Some(-1.0));
        assert_eq!(wanted_direction(">= 1.83 m (amplitude >= 5 A)"), Some(1.0));
        assert_eq!(wanted_direction("none"), None);
    }
}
