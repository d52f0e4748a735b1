//! A sampled grid's statistics per cell: the pass rate with its 95 % Wilson interval, the
//! median and the worst value of each criterion over the samples, and which sample was the
//! worst and which the median one (the report plots those two).

use crate::matrix::Verdict;
use crate::runner::RunRecord;

/// The standard normal quantile of 97.5 % (a two-sided 95 % interval).
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The 95 % Wilson score interval of a proportion, `passes` of `n` (`(0, 1)` when `n` is 0):
/// `(p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)`, `p = passes / n` (Wilson,
/// "Probable inference, the law of succession, and statistical inference", JASA 22, 1927).
/// Unlike the normal approximation it stays within [0, 1] and is not empty at 0 or n
/// passes.
pub fn wilson_interval(passes: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (passes as f64, n as f64);
    let p = k / n;
    let z2 = Z_95 * Z_95;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = Z_95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    // At 0 and n passes the ends are 0 and 1 exactly (the formula leaves a rounding hair).
    let lo = if passes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if passes as f64 == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}

/// One criterion over a cell's samples.
#[derive(Clone, Debug, PartialEq)]
pub struct CriterionStats {
    /// The metric's name.
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// Its criterion, in words.
    pub criterion: String,
    /// The median of its values over the samples.
    pub median: f64,
    /// The worst value: the highest where the criterion wants it low, the lowest where it
    /// wants it high, the largest magnitude for `|value|` criteria.
    pub worst: f64,
    /// Its values over the samples, ascending.
    pub values: Vec<f64>,
    /// The limit its criterion names (the first number after the comparison), if any.
    pub limit: Option<f64>,
    /// Samples that met it.
    pub passes: usize,
    /// Samples that report it.
    pub n: usize,
}

/// A cell's samples (one for a nominal run).
#[derive(Clone, Debug)]
pub struct SampleStats<'a> {
    /// The samples, in index order.
    pub runs: Vec<&'a RunRecord>,
    /// Samples with a verdict (pass, fail or error).
    pub judged: usize,
    /// Samples that passed.
    pub passed: usize,
    /// Samples that could not be simulated.
    pub errors: usize,
    /// The 95 % Wilson interval of the pass rate `passed / judged`.
    pub interval: (f64, f64),
    /// Every criterion that all the simulated samples report (per-run names that depend on
    /// the sample, such as a sine with dwell's amplitudes, are left to the runs).
    pub criteria: Vec<CriterionStats>,
    /// The worst sample: an error before a fail before a pass, then the most failed
    /// criteria, then the lowest index.
    pub worst: &'a RunRecord,
    /// The median sample in that order.
    pub median: &'a RunRecord,
}

/// Ordering of a sample from worst to best: its verdict, then how many criteria it failed.
fn badness(r: &RunRecord) -> (u8, usize) {
    let verdict = match Verdict::of(r) {
        Verdict::Error => 0,
        Verdict::Fail => 1,
        Verdict::Info => 2,
        Verdict::Pass => 3,
    };
    let failed = r.summary().map_or(0, |s| {
        s.metrics.iter().filter(|m| m.pass == Some(false)).count()
    });
    (verdict, usize::MAX - failed)
}

impl<'a> SampleStats<'a> {
    /// The statistics of a cell's samples (`runs` not empty, in index order).
    pub fn of(runs: Vec<&'a RunRecord>) -> Self {
        assert!(!runs.is_empty(), "a cell has at least one sample");
        let verdicts: Vec<Verdict> = runs.iter().map(|r| Verdict::of(r)).collect();
        let judged = verdicts.iter().filter(|v| **v != Verdict::Info).count();
        let passed = verdicts.iter().filter(|v| **v == Verdict::Pass).count();
        let errors = verdicts.iter().filter(|v| **v == Verdict::Error).count();
        let mut order: Vec<usize> = (0..runs.len()).collect();
        order.sort_by_key(|&i| (badness(runs[i]), i));
        let worst = runs[order[0]];
        let median = runs[order[order.len() / 2]];
        let criteria = criteria(&runs);
        Self {
            interval: wilson_interval(passed, judged),
            runs,
            judged,
            passed,
            errors,
            criteria,
            worst,
            median,
        }
    }

    /// The 95 % interval in words, `lo-hi %` (`-` when nothing was judged).
    pub fn interval_text(&self) -> String {
        if self.judged > 0 {
            format!(
                "{:.0}-{:.0} %",
                100.0 * self.interval.0,
                100.0 * self.interval.1
            )
        } else {
            "-".into()
        }
    }

    /// The pass rate, passed / judged (`None` when nothing was judged).
    pub fn pass_rate(&self) -> Option<f64> {
        (self.judged > 0).then(|| self.passed as f64 / self.judged as f64)
    }
}

/// The criteria every simulated sample reports, in the first one's order.
fn criteria(runs: &[&RunRecord]) -> Vec<CriterionStats> {
    let summaries: Vec<_> = runs.iter().filter_map(|r| r.summary()).collect();
    let Some(first) = summaries.first() else {
        return Vec::new();
    };
    first
        .metrics
        .iter()
        .filter(|m| m.pass.is_some())
        .filter_map(|m| {
            let found: Vec<(f64, bool)> = summaries
                .iter()
                .filter_map(|s| {
                    s.metrics
                        .iter()
                        .find(|x| x.name == m.name)
                        .and_then(|x| x.pass.map(|p| (x.value, p)))
                })
                .collect();
            if found.len() != summaries.len() {
                return None;
            }
            let mut values: Vec<f64> = found.iter().map(|(v, _)| *v).collect();
            values.sort_by(f64::total_cmp);
            let n = values.len();
            let median = if n % 2 == 1 {
                values[n / 2]
            } else {
                0.5 * (values[n / 2 - 1] + values[n / 2])
            };
            let criterion = m.criterion.clone().unwrap_or_default();
            let worst = match crate::baseline::wanted_direction(&criterion) {
                Some((_, true)) => values
                    .iter()
                    .copied()
                    .max_by(|a, b| a.abs().total_cmp(&b.abs())),
                Some((d, false)) if d > 0.0 => values.first().copied(),
                _ => values.last().copied(),
            }
            .unwrap_or(f64::NAN);
            Some(CriterionStats {
                name: m.name.clone(),
                unit: m.unit.clone(),
                limit: criterion_limit(&criterion),
                criterion,
                median,
                worst,
                values,
                passes: found.iter().filter(|(_, p)| *p).count(),
                n,
            })
        })
        .collect()
}

/// The number a criterion compares with: the first number after its comparison (`<= 35 %
/// ...` -> 35, `|value| <= 8 deg` -> 8, `>= 1.83 m` -> 1.83), or a leading number (`0 (no
/// cone ...)` -> 0); `None` when it names none.
pub fn criterion_limit(criterion: &str) -> Option<f64> {
    let c = criterion.trim_start();
    let c = c.strip_prefix("|value|").map_or(c, str::trim_start);
    let c = c.trim_start_matches(['<', '>', '=', ' ']);
    let number: String = c
        .chars()
        .take_while(|ch| ch.is_ascii_digit() || ".-+e".contains(*ch))
        .collect();
    number.parse().ok()
}

/// The records grouped by cell ([`crate::grid::Cell::group_id`]), in the grid's order.
pub fn by_cell(runs: &[RunRecord]) -> Vec<SampleStats<'_>> {
    let mut groups: Vec<(String, Vec<&RunRecord>)> = Vec::new();
    let mut index = std::collections::HashMap::new();
    for r in runs {
        let id = r.cell.group_id();
        let i = *index.entry(id.clone()).or_insert_with(|| {
            groups.push((id, Vec::new()));
            groups.len() - 1
        });
        groups[i].1.push(r);
    }
    groups
        .into_iter()
        .map(|(_, runs)| SampleStats::of(runs))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wilson_interval_against_hand_computed_cases() {
        // 8 of 10: p = 0.8, z^2 = 3.84146; centre (0.8 + 0.19207) / 1.38415 = 0.71674, half
        // 1.95996 sqrt(0.016 + 0.0096036) / 1.38415 = 0.22658: (0.4902, 0.9433).
        let (lo, hi) = wilson_interval(8, 10);
        assert!((lo - 0.4902).abs() < 5e-4, "{lo}");
        assert!((hi - 0.9433).abs() < 5e-4, "{hi}");
        // 0 of 20: (0, z^2 / (n + z^2)) = (0, 0.1611); 20 of 20 its mirror.
        let (lo, hi) = wilson_interval(0, 20);
        assert_eq!(lo, 0.0);
        assert!((hi - 3.8415 / 23.8415).abs() < 1e-4, "{hi}");
        let (lo, hi) = wilson_interval(20, 20);
        assert!((lo - 20.0 / 23.8415).abs() < 1e-4, "{lo}");
        assert!((hi - 1.0).abs() < 1e-12);
        assert_eq!(wilson_interval(0, 0), (0.0, 1.0));
        // It narrows as n grows, around the same rate.
        let (a, b) = wilson_interval(80, 100);
        assert!(a > 0.49 && b < 0.94 && a < 0.8 && b > 0.8);
    }

    #[test]
    fn limits_come_from_the_criterion() {
        assert_eq!(criterion_limit("<= 35 % in every run"), Some(35.0));
        assert_eq!(
            criterion_limit("|value| <= 8 deg (yawlab's limit)"),
            Some(8.0)
        );
        assert_eq!(criterion_limit(">= 1.83 m (amplitude >= 5 A)"), Some(1.83));
        assert_eq!(
            criterion_limit("0 (no cone under the car's outline)"),
            Some(0.0)
        );
        assert_eq!(criterion_limit("BOS, reversal and COS found"), None);
    }
}
