//! The seed paper's open-loop torque runs (its Figures 8 and 9): drive torque on the two rear
//! wheels, no steering, no controller.
//!
//! - `seed_straight` (Figure 8): the same torque on both rear wheels; the car "will go
//!   straight ahead". Pass: the CG never drifts more than [`SeedRun::drift_limit_m`]
//!   (1 mm) sideways, which a left-right symmetric plant must meet.
//! - `seed_torque_split` (Figure 9): different torques on the two rear wheels; the car
//!   "performs a curve", "smooth and slowly". Pass: it turns toward the side with less torque
//!   (the wheel with more torque pushes its side ahead).
//!
//! The paper does not give the torques; the defaults are 100 N*m on both wheels for the
//! straight run and 100 N*m left / 150 N*m right for the split run (fields, so they can be
//! changed). The torques act through the plant's powertrain: on the seed car's independent
//! rear motors as given; a car with an open differential averages them (and then goes
//! straight), a front-driven car ignores them.
//!
//! # Start, options, end
//!
//! From rest at the origin heading +x (or at `options.speed_kmh`), 10 s by default
//! (`options.duration_s`), road from the options. Mirrored: the split torques swap sides (the
//! car turns right). The run completes after the duration (the runner ends it early only on
//! a spin).
//!
//! # Metrics
//!
//! Final x and y of the CG, heading change (deg), final speed, and the peak lateral drift
//! (straight) or the turn radius and direction (split). The radius is estimated two ways:
//! a least-squares circle through the CG positions of the last [`SeedRun::fit_window_s`]
//! (the algebraic fit of Kasa, 1976: `x^2 + y^2 + D x + E y + F = 0`, linear in D, E, F),
//! and speed over yaw rate at the last sample (`R = V / r`, steady-state path curvature with
//! a constant sideslip). A radius that cannot be estimated (a straight path, no yaw rate) is
//! left out of the report.

use yawlab_sim::signal::peak_abs;
use yawlab_sim::{Driver, Ending, Longitudinal, Maneuver, Metric, OpenLoop, Report, Start, Trace};
use yawlab_vehicle::{Road, Vehicle};

use crate::ManeuverOptions;

/// Which of the seed paper's runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeedVariant {
    /// Figure 8: equal rear torques.
    Straight,
    /// Figure 9: unequal rear torques.
    TorqueSplit,
}

/// One of the seed paper's torque runs (see the module doc).
#[derive(Clone, Debug)]
pub struct SeedRun {
    variant: SeedVariant,
    road: Road,
    mu_text: String,
    /// Drive torque on the rear-left wheel, N*m (default: 100; split mirrored: 150).
    pub torque_rear_left_nm: f64,
    /// Drive torque on the rear-right wheel, N*m (default: 100 straight, 150 split; split
    /// mirrored: 100).
    pub torque_rear_right_nm: f64,
    /// Speed at the start, m/s (default: 0, from rest).
    pub start_speed_mps: f64,
    /// Duration, s (default: 10).
    pub duration_s: f64,
    /// Largest lateral drift of the straight run, m (default: 0.001).
    pub drift_limit_m: f64,
    /// Time span at the end of the run the turn circle is fitted to, s (default: 2).
    pub fit_window_s: f64,
}

impl SeedRun {
    fn new(variant: SeedVariant, torques: (f64, f64), options: &ManeuverOptions) -> Self {
        let (left, right) = if options.mirrored {
            (torques.1, torques.0)
        } else {
            torques
        };
        let mu_text = match options.split_mu {
            Some((l, r)) => format!("split mu {l}/{r}"),
            None => format!("mu {}", options.mu.unwrap_or(1.0)),
        };
        Self {
            variant,
            road: options.road(),
            mu_text,
            torque_rear_left_nm: left,
            torque_rear_right_nm: right,
            start_speed_mps: options.speed_mps(0.0),
            duration_s: options.duration_s.unwrap_or(10.0),
            drift_limit_m: 1e-3,
            fit_window_s: 2.0,
        }
    }

    /// Figure 8 (`seed_straight`): 100 N*m on both rear wheels, no steering.
    pub fn straight(options: &ManeuverOptions) -> Self {
        Self::new(SeedVariant::Straight, (100.0, 100.0), options)
    }

    /// Figure 9 (`seed_torque_split`): 100 N*m rear left, 150 N*m rear right (swapped when
    /// mirrored), no steering.
    pub fn torque_split(options: &ManeuverOptions) -> Self {
        Self::new(SeedVariant::TorqueSplit, (100.0, 150.0), options)
    }

    /// Which run this is.
    pub fn variant(&self) -> SeedVariant {
        self.variant
    }

    /// The side the car should turn to: +1 left, -1 right, 0 straight (equal torques).
    pub fn expected_turn(&self) -> f64 {
        let d = self.torque_rear_right_nm - self.torque_rear_left_nm;
        if d == 0.0 {
            0.0
        } else {
            d.signum()
        }
    }
}

/// A least-squares circle through points (the algebraic fit `x^2 + y^2 + D x + E y + F = 0`):
/// centre (x, y) and radius, m; `None` for fewer than three points or (nearly) collinear
/// ones.
pub fn fit_circle(x: &[f64], y: &[f64]) -> Option<((f64, f64), f64)> {
    let n = x.len().min(y.len());
    if n < 3 {
        return None;
    }
    // Centre the data for conditioning.
    let mx = x[..n].iter().sum::<f64>() / n as f64;
    let my = y[..n].iter().sum::<f64>() / n as f64;
    // Normal equations A^T A p = A^T b for rows [u, v, 1] p = -(u^2 + v^2).
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for i in 0..n {
        let (u, v) = (x[i] - mx, y[i] - my);
        let row = [u, v, 1.0];
        let b = -(u * u + v * v);
        for a in 0..3 {
            for c in 0..3 {
                m[a][c] += row[a] * row[c];
            }
            r[a] += row[a] * b;
        }
    }
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d0 = det(&m);
    let scale = m[0][0] * m[1][1] * m[2][2];
    if !d0.is_finite() || d0.abs() <= 1e-12 * scale.abs() {
        return None;
    }
    // Cramer's rule.
    let solve = |k: usize| {
        let mut mk = m;
        for (row, rv) in mk.iter_mut().zip(r) {
            row[k] = rv;
        }
        det(&mk) / d0
    };
    let (dd, ee, ff) = (solve(0), solve(1), solve(2));
    let (cu, cv) = (-0.5 * dd, -0.5 * ee);
    let radius2 = cu * cu + cv * cv - ff;
    (radius2 > 0.0).then(|| ((cu + mx, cv + my), radius2.sqrt()))
}

impl Maneuver for SeedRun {
    fn name(&self) -> &str {
        match self.variant {
            SeedVariant::Straight => "seed_straight",
            SeedVariant::TorqueSplit => "seed_torque_split",
        }
    }

    fn description(&self) -> String {
        let figure = match self.variant {
            SeedVariant::Straight => "seed paper Fig. 8",
            SeedVariant::TorqueSplit => "seed paper Fig. 9",
        };
        format!(
            "{figure}: rear drive torques {} N*m left / {} N*m right, no steering, from {:.0} km/h, {} s, {}",
            self.torque_rear_left_nm,
            self.torque_rear_right_nm,
            self.start_speed_mps * 3.6,
            self.duration_s,
            self.mu_text
        )
    }

    fn road(&self) -> Road {
        self.road.clone()
    }

    fn start(&self) -> Start {
        Start::at_origin(self.start_speed_mps)
    }

    fn duration_s(&self) -> f64 {
        self.duration_s
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let torques = [
            0.0,
            0.0,
            self.torque_rear_left_nm,
            self.torque_rear_right_nm,
        ];
        Box::new(OpenLoop::new(
            vehicle,
            |_| 0.0,
            Longitudinal::WheelTorques(torques),
        ))
    }

    fn evaluate(&self, _vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let (t, x, y, yaw) = (
            trace.time(),
            trace.channel("x_m"),
            trace.channel("y_m"),
            trace.channel("yaw_rad"),
        );
        let last = |c: &[f64]| c.last().copied().unwrap_or(f64::NAN);
        let heading_change = last(yaw) - yaw.first().copied().unwrap_or(0.0);
        let mut metrics = vec![
            Metric::info("final x", last(x), "m"),
            Metric::info("final y (lateral drift)", last(y), "m"),
            Metric::info("heading change", heading_change.to_degrees(), "deg"),
            Metric::info(
                "final speed",
                last(trace.channel("speed_mps")) * 3.6,
                "km/h",
            ),
        ];
        match self.variant {
            SeedVariant::Straight => {
                let drift = peak_abs(y);
                metrics.push(Metric::check(
                    "peak lateral drift",
                    drift,
                    "m",
                    &format!("< {} m over the run", self.drift_limit_m),
                    drift < self.drift_limit_m,
                ));
            }
            SeedVariant::TorqueSplit => {
                let t_end = last(t);
                let from = t.partition_point(|v| *v < t_end - self.fit_window_s);
                let radius_fit = fit_circle(&x[from..], &y[from..]).map(|c| c.1);
                let yaw_rate = last(trace.channel("yaw_rate_radps"));
                let radius_rate = last(trace.channel("speed_mps")) / yaw_rate.abs();
                let turn = if heading_change == 0.0 {
                    0.0
                } else {
                    heading_change.signum()
                };
                let expected = self.expected_turn();
                if let Some(radius) = radius_fit {
                    metrics.push(Metric::info(
                        &format!("turn radius (circle fit, last {} s)", self.fit_window_s),
                        radius,
                        "m",
                    ));
                }
                if radius_rate.is_finite() {
                    metrics.push(Metric::info(
                        "turn radius (speed / yaw rate at the end)",
                        radius_rate,
                        "m",
                    ));
                }
                metrics.push(Metric::check(
                    "turn direction",
                    turn,
                    "+1 left, -1 right",
                    &format!("{expected:+} (toward the rear wheel with less torque)"),
                    expected != 0.0 && turn == expected,
                ));
            }
        }
        // A run that spun or left the course did not do what the seed paper's run does,
        // whichever way it turned (found by the bench's random sweep: the torque split on
        // mu 0.16 at 51 m/s spun and passed).
        if matches!(ending, Ending::Spun | Ending::LeftCourse) {
            metrics.push(Metric::incomplete(
                "the run ends without a spin, on the course",
            ));
        }
        Report { metrics }
    }
}
