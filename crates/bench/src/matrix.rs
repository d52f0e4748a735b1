//! The report's tables, shared by `report.md` and `index.html`: each run's verdict, the
//! summary matrix (per condition, maneuver x controller) and the ranking.

use crate::results::Results;
use crate::runner::{Outcome, RunRecord};

/// A run's verdict in the matrix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every criterion passed.
    Pass,
    /// A criterion failed (or the run spun or left the course).
    Fail,
    /// The maneuver has no criterion; the run completed.
    Info,
    /// The run could not be simulated.
    Error,
}

impl Verdict {
    /// The verdict of a record.
    pub fn of(record: &RunRecord) -> Self {
        match &record.outcome {
            Outcome::Error { .. } => Self::Error,
            Outcome::Ran { summary } => match summary.passed {
                Some(true) => Self::Pass,
                Some(false) => Self::Fail,
                None if summary.ending == "spun" || summary.ending == "left_course" => Self::Fail,
                None => Self::Info,
            },
        }
    }

    /// In words, as in the matrix.
    pub fn word(self) -> &'static str {
        match self {
            Self::Pass => "pass",
            Self::Fail => "FAIL",
            Self::Info => "ran",
            Self::Error => "error",
        }
    }

    /// CSS class of its cell.
    pub fn class(self) -> &'static str {
        match self {
            Self::Pass => "pass",
            Self::Fail => "fail",
            Self::Info => "info",
            Self::Error => "error",
        }
    }
}

/// How many runs of `results` have the verdict `v`.
pub fn count(results: &Results, v: Verdict) -> usize {
    results.runs.iter().filter(|r| Verdict::of(r) == v).count()
}

/// One condition's table: a row per maneuver, a column per controller.
pub struct ConditionTable<'a> {
    /// `vehicle, road, speed`.
    pub condition: String,
    /// The maneuvers (rows).
    pub maneuvers: Vec<String>,
    /// The controllers (columns).
    pub controllers: Vec<String>,
    /// `cells[row][column]`: the cell's samples (one record for a nominal run; none when
    /// the grid does not have it).
    pub cells: Vec<Vec<MatrixCell<'a>>>,
}

/// One cell of the summary matrix: its runs (the samples of a sampled grid).
#[derive(Clone, Debug)]
pub struct MatrixCell<'a> {
    /// The runs, in sample order.
    pub runs: Vec<&'a RunRecord>,
}

impl<'a> MatrixCell<'a> {
    /// What the cell says: the verdict (and an ending other than completed or finished) of
    /// a nominal run; `k/n pass (lo-hi %)` of samples, with the 95 % Wilson interval; `-`
    /// when empty.
    pub fn text(&self) -> String {
        match self.runs.as_slice() {
            [] => "-".into(),
            [r] => {
                let v = Verdict::of(r);
                match r.summary() {
                    Some(s) if s.ending != "completed" && s.ending != "finished" => {
                        format!("{} ({})", v.word(), s.ending.replace('_', " "))
                    }
                    _ => v.word().to_string(),
                }
            }
            runs => {
                let s = crate::stats::SampleStats::of(runs.to_vec());
                if s.judged == 0 {
                    return format!("ran x{}", runs.len());
                }
                format!("{}/{} pass ({})", s.passed, s.judged, s.interval_text())
            }
        }
    }

    /// Its colour class: a nominal run's verdict; for samples `pass` when all passed,
    /// `fail` when none did, `mixed` between, `error` when one could not run.
    pub fn class(&self) -> &'static str {
        match self.runs.as_slice() {
            [] => "",
            [r] => Verdict::of(r).class(),
            runs => {
                let s = crate::stats::SampleStats::of(runs.to_vec());
                if s.errors > 0 {
                    "error"
                } else if s.judged == 0 {
                    "info"
                } else if s.passed == s.judged {
                    "pass"
                } else if s.passed == 0 {
                    "fail"
                } else {
                    "mixed"
                }
            }
        }
    }

    /// The run it links to: the nominal run, or the worst sample.
    pub fn link(&self) -> Option<&'a RunRecord> {
        match self.runs.as_slice() {
            [] => None,
            [r] => Some(r),
            runs => Some(crate::stats::SampleStats::of(runs.to_vec()).worst),
        }
    }
}

/// The summary matrix: one table per condition, in the grid's order.
pub fn condition_tables(results: &Results) -> Vec<ConditionTable<'_>> {
    let mut conditions: Vec<String> = Vec::new();
    for r in &results.runs {
        let c = r.cell.condition();
        if !conditions.contains(&c) {
            conditions.push(c);
        }
    }
    let controllers: Vec<String> = results
        .grid
        .controllers
        .iter()
        .map(|c| c.label.clone())
        .collect();
    conditions
        .into_iter()
        .map(|condition| {
            let maneuvers = results.grid.maneuvers.clone();
            let cells = maneuvers
                .iter()
                .map(|m| {
                    controllers
                        .iter()
                        .map(|c| MatrixCell {
                            runs: results
                                .runs
                                .iter()
                                .filter(|r| {
                                    &r.cell.maneuver == m
                                        && &r.cell.controller.label == c
                                        && r.cell.condition() == condition
                                })
                                .collect(),
                        })
                        .collect()
                })
                .collect();
            ConditionTable {
                condition,
                maneuvers,
                controllers: controllers.clone(),
                cells,
            }
        })
        .collect()
}

/// A controller's place in the ranking.
#[derive(Clone, Debug, PartialEq)]
pub struct Rank {
    /// The controller's label.
    pub controller: String,
    /// Runs with a verdict (pass, fail or error) and how many passed.
    pub judged: usize,
    /// Passed.
    pub passed: usize,
    /// Runs that ended in a spin.
    pub spins: usize,
    /// Errors.
    pub errors: usize,
    /// passed / judged (0 when nothing was judged).
    pub score: f64,
}

/// The ranking: controllers by score (the share of their judged runs that passed; an error
/// counts as a fail; runs without a criterion are not judged), then by fewer spins, then by
/// name.
pub fn ranking(results: &Results) -> Vec<Rank> {
    let mut ranks: Vec<Rank> = results
        .grid
        .controllers
        .iter()
        .map(|c| {
            let runs: Vec<&RunRecord> = results
                .runs
                .iter()
                .filter(|r| r.cell.controller.label == c.label)
                .collect();
            let verdicts: Vec<Verdict> = runs.iter().map(|r| Verdict::of(r)).collect();
            let judged = verdicts.iter().filter(|v| **v != Verdict::Info).count();
            let passed = verdicts.iter().filter(|v| **v == Verdict::Pass).count();
            let errors = verdicts.iter().filter(|v| **v == Verdict::Error).count();
            let spins = runs
                .iter()
                .filter(|r| r.summary().is_some_and(|s| s.ending == "spun"))
                .count();
            Rank {
                controller: c.label.clone(),
                judged,
                passed,
                spins,
                errors,
                score: if judged > 0 {
                    passed as f64 / judged as f64
                } else {
                    0.0
                },
            }
        })
        .collect();
    ranks.sort_by(|a, b| {
        b.score
            .total_cmp(&a.score)
            .then(a.spins.cmp(&b.spins))
            .then(a.controller.cmp(&b.controller))
    });
    ranks
}

/// A metric of a run's summary by name, if it has it.
pub fn metric(record: &RunRecord, name: &str) -> Option<f64> {
    record
        .summary()?
        .controller
        .statistics
        .iter()
        .chain(record.summary()?.metrics.iter())
        .find(|m| m.name == name)
        .map(|m| m.value)
}
