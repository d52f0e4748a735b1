//! Do no harm: each controlled run against the passive car's run of the same cell (same
//! maneuver, vehicle, road and speed; in a sampled grid, the same sample, whose draw is the
//! same). A controller does harm when
//!
//! - its run ends worse: the car spins or leaves the course where the passive car did not;
//! - its verdict is lost: the passive car passes the maneuver and the controlled car fails
//!   it;
//! - a criterion is lost: the passive car meets it, the controlled car does not.
//!
//! A lost criterion is a trade-off, not harm, when it is one of the [`TRADE_OFFS`] (each with
//! its physics) and the controller fixes, in the same run, a criterion the passive car
//! failed, or the passive car's spin.
//!
//! A passive pass that measures nothing is not a pass to lose: the [`EMPTY_PASSES`] (a ratio
//! whose denominator, another metric of the same run, is next to zero) are not judged.

use std::collections::HashMap;

use yawlab_sim::Metric;

use crate::runner::RunRecord;
use crate::summary::Summary;

/// Criteria a controller may lose for one it fixes: (maneuver, a part of the criterion's
/// name, why).
pub const TRADE_OFFS: [(&str, &str, &str); 2] = [
    (
        "split_mu_braking",
        "lateral deviation at stop",
        "the passive car spins and stops sideways within about 1.6 m of its line; kept from \
         spinning by the controller but with nobody steering, the controlled car keeps some \
         of its heading change (5-18 deg) and drifts 4-7 m sideways before it stops or leaves \
         the 7 m wide area",
    ),
    (
        "sine_with_dwell",
        "lateral displacement",
        "the yaw control brakes the outer front wheel against the oversteer of the dwell \
         (which fixes the yaw-rate ratios the passive car fails); that braking takes speed and \
         front lateral force in the first 1.07 s, and on split or low friction near the limit \
         the displacement falls below 1.83 m",
    ),
];

/// Passive passes that measure nothing: (maneuver, a part of the criterion's name, the
/// name part of the metric of the same run it divides by, the least magnitude of that
/// metric, in its unit, that makes the criterion a measurement, why).
///
/// FMVSS 126 judges the yaw rate after the steer as a share of the first yaw-rate peak
/// after the steering reversal; a car that never answers the reversal (its front axle
/// saturated, it keeps sliding the first way) has a peak near zero and ratios that compare
/// nothing, and meets the criterion by not turning back at all. 2 deg/s is about the yaw
/// rate a controller's deadband ignores.
pub const EMPTY_PASSES: [(&str, &str, &str, f64, &str); 1] = [(
    "sine_with_dwell",
    "yaw-rate ratio",
    "first yaw-rate peak after reversal",
    2.0,
    "the car did not answer the steering reversal (first yaw-rate peak below 2 deg/s)",
)];

/// The criteria of a run of `maneuver` that pass without measuring anything
/// ([`EMPTY_PASSES`]), by name.
pub fn empty_passes<'a>(maneuver: &str, metrics: &'a [Metric]) -> Vec<&'a str> {
    let value = |name: &str| metrics.iter().find(|m| m.name == name).map(|m| m.value);
    metrics
        .iter()
        .filter(|m| m.pass == Some(true))
        .filter(|m| {
            EMPTY_PASSES.iter().any(|(man, part, by, least, _)| {
                if *man != maneuver || !m.name.contains(part) {
                    return false;
                }
                // The denominator of the same run: the same prefix (a series' "L 5.0 A
                // (63.2 deg): ") before the criterion's part.
                let prefix = &m.name[..m.name.find(part).unwrap_or(0)];
                value(&format!("{prefix}{by}")).is_some_and(|v| v.abs() < *least)
            })
        })
        .map(|m| m.name.as_str())
        .collect()
}

/// What kind of harm.
#[derive(Clone, Debug, PartialEq)]
pub enum HarmKind {
    /// The controlled run spun or left the course; the passive run did not.
    Ending {
        /// The passive run's ending.
        passive: String,
        /// The controlled run's ending.
        controlled: String,
    },
    /// The passive car passed, the controlled car failed.
    Verdict,
    /// A criterion the passive car met and the controlled car did not.
    Criterion {
        /// The criterion's metric name.
        name: String,
        /// The passive and the controlled value, in the metric's unit.
        values: (f64, f64),
        /// Why it is a trade-off, when it is one (a [`TRADE_OFFS`] entry, with a criterion
        /// the passive car failed fixed in the same run).
        trade_off: Option<&'static str>,
    },
}

/// One controlled run that did harm.
#[derive(Clone, Debug, PartialEq)]
pub struct Harm {
    /// The controlled run's id.
    pub run: String,
    /// What it did.
    pub kind: HarmKind,
}

impl Harm {
    /// True for harm that is not a documented trade-off.
    pub fn unexplained(&self) -> bool {
        !matches!(
            self.kind,
            HarmKind::Criterion {
                trade_off: Some(_),
                ..
            }
        )
    }
}

fn bad(ending: &str) -> bool {
    matches!(ending, "spun" | "left_course")
}

/// The criteria of a run that have a verdict, by name.
fn verdicts(s: &Summary) -> HashMap<&str, (bool, f64)> {
    s.metrics
        .iter()
        .filter_map(|m| m.pass.map(|p| (m.name.as_str(), (p, m.value))))
        .collect()
}

/// Every harm of the controlled runs of `records` against their passive runs (controller
/// kind `none`); cells without a passive run are not judged.
pub fn harms(records: &[RunRecord]) -> Vec<Harm> {
    let key = |r: &RunRecord| {
        let c = &r.cell;
        (
            c.maneuver.clone(),
            c.vehicle.clone(),
            c.road.name(),
            c.speed.name(),
            // A sample meets the passive car's sample of the same draw.
            c.draw.as_ref().map(|d| d.sample),
        )
    };
    let passive: HashMap<_, &Summary> = records
        .iter()
        .filter(|r| r.cell.controller.kind == "none")
        .filter_map(|r| r.summary().map(|s| (key(r), s)))
        .collect();
    let mut out = Vec::new();
    for r in records.iter().filter(|r| r.cell.controller.kind != "none") {
        let (Some(s), Some(p)) = (r.summary(), passive.get(&key(r))) else {
            continue;
        };
        if bad(&s.ending) && !bad(&p.ending) {
            out.push(Harm {
                run: r.id.clone(),
                kind: HarmKind::Ending {
                    passive: p.ending.clone(),
                    controlled: s.ending.clone(),
                },
            });
        }
        if p.passed == Some(true) && s.passed == Some(false) {
            out.push(Harm {
                run: r.id.clone(),
                kind: HarmKind::Verdict,
            });
        }
        let (mut pv, sv) = (verdicts(p), verdicts(s));
        for name in empty_passes(&r.cell.maneuver, &p.metrics) {
            pv.remove(name);
        }
        // What the controller fixes: a criterion the passive car failed, or its spin.
        let fixes = pv
            .iter()
            .any(|(name, (pass, _))| !pass && sv.get(name).is_some_and(|(p, _)| *p))
            || (p.ending == "spun" && s.ending != "spun");
        let mut lost: Vec<_> = sv
            .iter()
            .filter(|(name, (pass, _))| !pass && pv.get(*name).is_some_and(|(p, _)| *p))
            .collect();
        lost.sort_by(|a, b| a.0.cmp(b.0));
        for (name, (_, value)) in lost {
            let trade_off = TRADE_OFFS
                .iter()
                .find(|(m, part, _)| *m == r.cell.maneuver && name.contains(part))
                .filter(|_| fixes)
                .map(|(_, _, why)| *why);
            out.push(Harm {
                run: r.id.clone(),
                kind: HarmKind::Criterion {
                    name: name.to_string(),
                    values: (pv[name].1, *value),
                    trade_off,
                },
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ratio_over_a_peak_near_zero_is_an_empty_pass() {
        let run = |prefix: &str, peak_degps: f64| {
            vec![
                Metric::info(
                    &format!("{prefix}first yaw-rate peak after reversal"),
                    peak_degps,
                    "deg/s",
                ),
                Metric::check(
                    &format!("{prefix}yaw-rate ratio 1.00 s after COS"),
                    0.02,
                    "%",
                    "<= 35 %",
                    true,
                ),
                Metric::check(
                    &format!("{prefix}lateral displacement 1.07 s after BOS"),
                    3.2,
                    "m",
                    ">= 1.83 m",
                    true,
                ),
            ]
        };
        let mut metrics = run("L 17.0 A (214.9 deg): ", 0.5);
        metrics.extend(run("L 4.0 A (50.6 deg): ", 25.0));
        assert_eq!(
            empty_passes("sine_with_dwell", &metrics),
            vec!["L 17.0 A (214.9 deg): yaw-rate ratio 1.00 s after COS"]
        );
        // The single run's names have no prefix; a peak in the other direction counts by
        // its magnitude; other maneuvers have no empty passes.
        assert_eq!(empty_passes("sine_with_dwell", &run("", -0.1)).len(), 1);
        assert!(empty_passes("sine_with_dwell", &run("", -3.0)).is_empty());
        assert!(empty_passes("lane_change", &run("", 0.1)).is_empty());
    }
}
