//! ISO 4138 steady-state circular driving, constant-radius method: the understeer gradient.
//!
//! # Description
//! The car drives on a circle of `radius_m` (default 100 m), closed loop: the
//! [`PathFollower`] (pure pursuit) follows a polyline of the circle and holds a speed.
//! After `settle_s` the steering-wheel angle, lateral acceleration, yaw rate, speed and
//! sideslip are averaged over `average_s`: one steady-state point. One run is one speed;
//! [`ConstantRadius::run_series`] raises the speed in steps of at most
//! `ay_step_mps2` (0.5 m/s^2) of lateral acceleration, one run per step, until
//! `ay_max_mps2` or until the car can no longer hold the circle.
//!
//! # Metrics
//! ISO 4138 defines the understeer gradient
//! `U = d(delta_H / i_s) / d a_y - d(L / R) / d a_y` (rad of road-wheel angle per m/s^2),
//! `delta_H` the steering-wheel angle, `i_s` the overall steering ratio, `L` the wheelbase and
//! `R` the path radius. On a constant radius the second term vanishes in principle; we use
//! the measured radius of the CG path `R = v_x / r` in it, so the small drift of the
//! pure-pursuit path with speed is accounted for. The series fits a least-squares line to
//! `delta_H / i_s - L / R` against `a_y` over the points with `a_y <= linear_limit_mps2`
//! (4 m/s^2, the linear range); its slope is `U`. A single run reports its point and the
//! secant `(delta_H / i_s - L / R) / a_y`, equal to `U` for a linear vehicle.
//!
//! Signals are multiplied by the side (a right-hand circle reports the same numbers). No
//! criterion: ISO 4138 only measures.
//!
//! # Starting state and ending
//! On the circle's start point, tangent to it, at the run's speed. Ends after
//! `settle_s + average_s`, or as left the course when the CG is more than
//! `max_deviation_m` from the circle.
//!
//! # Arguments
//! Radius 100 m. \[verify\] The figure we have is "typ. 100 m" (docs/maneuvers.md, "ISO 4138
//! steady-state circular driving"); ISO 4138 allows other radii (40 m is also common), so it
//! is the `radius_m` field. A single run's speed is `ManeuverOptions::speed_kmh`, or the
//! speed for `single_ay_mps2` (4 m/s^2) on the circle.

use std::f64::consts::PI;

use yawlab_sim::{
    run, Controller, Course, Driver, Ending, Longitudinal, Maneuver, Metric, Path, PathFollower,
    Report, RunSettings, SampleContext, Start, Trace,
};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{Road, Vehicle, VehicleOutputs};

use crate::filters::{linear_fit, mean_between};
use crate::ManeuverOptions;

/// Arc length between the points of the circle's polyline, m (a 2 m chord on a 100 m
/// radius lies 5 mm inside the arc).
pub const CHORD_M: f64 = 2.0;

/// ISO 4138 constant-radius circular driving (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantRadius {
    /// Circle radius, m (default: 100).
    pub radius_m: f64,
    /// Speed of a single run, m/s (default: the speed for `single_ay_mps2`).
    pub speed_mps: f64,
    /// Lateral acceleration whose speed a single run uses when no speed is given, m/s^2
    /// (default: 4.0).
    pub single_ay_mps2: f64,
    /// Time to settle on the circle before averaging, s (default: 6.0).
    pub settle_s: f64,
    /// Averaging window, s (default: 2.0).
    pub average_s: f64,
    /// Lateral-acceleration step between the speeds of the series, m/s^2 (default: 0.5).
    pub ay_step_mps2: f64,
    /// Highest lateral acceleration the series asks for, m/s^2 (default: 7.0).
    pub ay_max_mps2: f64,
    /// Upper end of the range the understeer gradient is fitted over, m/s^2 (default: 4.0).
    pub linear_limit_mps2: f64,
    /// Distance from the circle at which a run ends as left the course, m (default: 5.0).
    pub max_deviation_m: f64,
    side: f64,
    road: Road,
    duration_s: Option<f64>,
}

/// One steady-state point on the circle (sign-adjusted).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CirclePoint {
    /// Speed asked for, m/s.
    pub target_speed_mps: f64,
    /// Mean forward speed, m/s.
    pub speed_mps: f64,
    /// Mean lateral acceleration, m/s^2.
    pub ay_mps2: f64,
    /// Mean yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Mean steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Mean sideslip angle at the CG, rad.
    pub sideslip_rad: f64,
    /// Radius of the CG path, v_x / r, m.
    pub path_radius_m: f64,
    /// Mean distance from the circle (positive: inside), m.
    pub lateral_error_m: f64,
    /// `delta_H / i_s - L / R`: road-wheel angle beyond the kinematic one, rad.
    pub excess_steer_rad: f64,
    /// How the run ended.
    pub ending: Ending,
}

impl CirclePoint {
    /// The secant gradient `(delta_H / i_s - L / R) / a_y`, rad/(m/s^2).
    pub fn secant_gradient(&self) -> f64 {
        self.excess_steer_rad / self.ay_mps2
    }
}

/// The result of [`ConstantRadius::run_series`].
#[derive(Clone, Debug)]
pub struct ConstantRadiusSeries {
    /// The combined metrics: understeer gradient and range, then one group per speed step.
    pub report: Report,
    /// The steady-state points, in the order run (only completed runs).
    pub points: Vec<CirclePoint>,
    /// The understeer gradient fitted over the linear range, rad/(m/s^2) (`None` with fewer
    /// than two points in it).
    pub understeer_gradient_rad_per_mps2: Option<f64>,
    /// Each run's report and ending, in the order run (including a last one that failed).
    pub runs: Vec<(f64, Ending, Report)>,
}

impl ConstantRadius {
    /// The ISO 4138 constant-radius test on a 100 m circle, to the left (right when
    /// mirrored), one run at the speed of `options` (default: 4 m/s^2 on the circle).
    pub fn new(options: &ManeuverOptions) -> Self {
        let radius_m = 100.0;
        let single_ay_mps2 = 4.0;
        Self {
            radius_m,
            speed_mps: options
                .speed_kmh
                .map_or((single_ay_mps2 * radius_m).sqrt(), |v| v / 3.6),
            single_ay_mps2,
            settle_s: 6.0,
            average_s: 2.0,
            ay_step_mps2: 0.5,
            ay_max_mps2: 7.0,
            linear_limit_mps2: 4.0,
            max_deviation_m: 5.0,
            side: options.side(),
            road: options.road(),
            duration_s: options.duration_s,
        }
    }

    /// +1 for a left-hand circle, -1 for a right-hand one (mirrored).
    pub fn side(&self) -> f64 {
        self.side
    }

    /// This test at another speed, m/s.
    pub fn at_speed(&self, speed_mps: f64) -> Self {
        Self {
            speed_mps,
            ..self.clone()
        }
    }

    /// Centre of the circle, world m: the car starts at the origin heading along +x.
    pub fn centre(&self) -> (f64, f64) {
        (0.0, self.side * self.radius_m)
    }

    /// The polyline of the circle from the origin, long enough for the run at its speed plus
    /// the look-ahead, at most one lap (a longer run would need the projection to tell the
    /// laps apart).
    pub fn path(&self) -> Path {
        let lap = 2.0 * PI * self.radius_m;
        let needed = self.speed_mps * (self.duration_s() + 2.0) + 30.0;
        let length = needed.min(lap);
        let n = (length / CHORD_M).ceil().max(2.0) as usize;
        let r = self.radius_m;
        Path::new(
            (0..=n)
                .map(|k| {
                    let angle = length * k as f64 / n as f64 / r;
                    (r * angle.sin(), self.side * r * (1.0 - angle.cos()))
                })
                .collect(),
        )
    }

    /// The steady-state point of a trace (its last `average_s`).
    pub fn point(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Option<CirclePoint> {
        let t = trace.time();
        let end = *t.last()?;
        let from = end - self.average_s;
        let mean = |name: &str| self.side * mean_between(t, trace.channel(name), from, end);
        let speed = mean_between(t, trace.channel("vx_mps"), from, end);
        let yaw_rate = mean("yaw_rate_radps");
        let steer = mean("steering_wheel_angle_rad");
        let p = vehicle.params();
        let path_radius = speed / yaw_rate;
        Some(CirclePoint {
            target_speed_mps: self.speed_mps,
            speed_mps: speed,
            ay_mps2: mean("ay_mps2"),
            yaw_rate_radps: yaw_rate,
            steering_wheel_angle_rad: steer,
            sideslip_rad: mean("sideslip_rad"),
            path_radius_m: path_radius,
            lateral_error_m: mean("lateral_error_m"),
            excess_steer_rad: steer / p.steering.ratio - p.geometry.wheelbase_m / path_radius,
            ending,
        })
    }

    /// The speeds of the series, m/s: `sqrt(a_y R)` for `a_y = ay_step, 2 ay_step, ...,
    /// ay_max`.
    pub fn series_speeds_mps(&self) -> Vec<f64> {
        let n = (self.ay_max_mps2 / self.ay_step_mps2 + 1e-9).floor() as usize;
        (1..=n)
            .map(|k| (k as f64 * self.ay_step_mps2 * self.radius_m).sqrt())
            .collect()
    }

    /// The understeer gradient of points: the slope of `excess_steer_rad` against `ay_mps2`
    /// over the points with `a_y <= linear_limit_mps2`, rad/(m/s^2).
    pub fn understeer_gradient(&self, points: &[CirclePoint]) -> Option<f64> {
        let linear: Vec<&CirclePoint> = points
            .iter()
            .filter(|p| p.ay_mps2 <= self.linear_limit_mps2 + 1e-9)
            .collect();
        let ay: Vec<f64> = linear.iter().map(|p| p.ay_mps2).collect();
        let steer: Vec<f64> = linear.iter().map(|p| p.excess_steer_rad).collect();
        linear_fit(&ay, &steer).map(|(slope, _)| slope)
    }

    /// The ISO 4138 series: one run per speed of [`Self::series_speeds_mps`], each with
    /// `controller` and `settings`, stopping after the first run that does not complete
    /// (left the circle or spun) or whose lateral acceleration fell below the previous
    /// one's (the limit is passed). Returns the points and the understeer gradient.
    pub fn run_series(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> ConstantRadiusSeries {
        let mut points: Vec<CirclePoint> = Vec::new();
        let mut runs = Vec::new();
        for speed in self.series_speeds_mps() {
            let step = self.at_speed(speed);
            let result = run(vehicle, &step, controller, settings);
            let point = step.point(vehicle, &result.trace, result.ending);
            runs.push((speed, result.ending, result.report));
            let Some(point) = point.filter(|_| result.ending == Ending::Completed) else {
                break;
            };
            let passed_limit = points
                .last()
                .is_some_and(|last| point.ay_mps2 < last.ay_mps2);
            points.push(point);
            if passed_limit {
                break;
            }
        }
        let gradient = self.understeer_gradient(&points);
        let model = SingleTrack::from_vehicle(vehicle);
        let max_ay = points.iter().fold(f64::NAN, |m, p| m.max(p.ay_mps2));
        let mut metrics = vec![
            Metric::info(
                "understeer gradient",
                gradient.map_or(f64::NAN, f64::to_degrees),
                "deg/(m/s^2)",
            ),
            Metric::info(
                "single-track understeer gradient",
                model.understeer_gradient_rad_per_mps2().to_degrees(),
                "deg/(m/s^2)",
            ),
            Metric::info(
                "steering-wheel angle gradient",
                gradient.map_or(f64::NAN, |u| (u * model.steering_ratio).to_degrees()),
                "deg/(m/s^2)",
            ),
            Metric::info("fitted up to", self.linear_limit_mps2, "m/s^2"),
            Metric::info("highest steady lateral acceleration", max_ay, "m/s^2"),
            Metric::info("speed steps run", runs.len() as f64, ""),
        ];
        for p in &points {
            let tag = format!("{:.1} km/h", p.target_speed_mps * 3.6);
            metrics.push(Metric::info(
                &format!("{tag}: lateral acceleration"),
                p.ay_mps2,
                "m/s^2",
            ));
            metrics.push(Metric::info(
                &format!("{tag}: steering-wheel angle"),
                p.steering_wheel_angle_rad.to_degrees(),
                "deg",
            ));
            metrics.push(Metric::info(
                &format!("{tag}: sideslip"),
                p.sideslip_rad.to_degrees(),
                "deg",
            ));
        }
        if let Some((speed, ending, _)) = runs.last().filter(|(_, e, _)| *e != Ending::Completed) {
            metrics.push(Metric::info(
                &format!("{:.1} km/h: run ended early ({ending:?})", speed * 3.6),
                *speed * 3.6,
                "km/h",
            ));
        }
        ConstantRadiusSeries {
            report: Report { metrics },
            points,
            understeer_gradient_rad_per_mps2: gradient,
            runs,
        }
    }
}

impl Maneuver for ConstantRadius {
    fn series_report(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> Option<Report> {
        Some(ConstantRadius::run_series(self, vehicle, controller, settings).report)
    }

    fn name(&self) -> &str {
        "constant_radius"
    }

    fn description(&self) -> String {
        format!(
            "ISO 4138 constant radius, {} m {} circle, {:.1} km/h, closed loop",
            self.radius_m,
            if self.side > 0.0 { "left" } else { "right" },
            self.speed_mps * 3.6
        )
    }

    fn road(&self) -> Road {
        self.road.clone()
    }

    fn start(&self) -> Start {
        Start::at_origin(self.speed_mps)
    }

    fn duration_s(&self) -> f64 {
        self.duration_s.unwrap_or(self.settle_s + self.average_s)
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        Box::new(PathFollower::new(
            vehicle,
            self.path(),
            Longitudinal::HoldSpeed(self.speed_mps),
        ))
    }

    fn course(&self) -> Course {
        Course {
            path: Some(self.path()),
            ..Course::default()
        }
    }

    fn check_end(&self, outputs: &VehicleOutputs, _: &SampleContext) -> Option<Ending> {
        let (cx, cy) = self.centre();
        let distance = (outputs.x_m - cx).hypot(outputs.y_m - cy);
        ((distance - self.radius_m).abs() > self.max_deviation_m).then_some(Ending::LeftCourse)
    }

    fn evaluate(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let Some(p) = self.point(vehicle, trace, ending) else {
            return Report::default();
        };
        let model = SingleTrack::from_vehicle(vehicle);
        let mut metrics = vec![
            Metric::info("speed", p.speed_mps * 3.6, "km/h"),
            Metric::info("lateral acceleration", p.ay_mps2, "m/s^2"),
            Metric::info(
                "steering-wheel angle",
                p.steering_wheel_angle_rad.to_degrees(),
                "deg",
            ),
            Metric::info("path radius", p.path_radius_m, "m"),
            Metric::info("distance from the circle", p.lateral_error_m, "m"),
            Metric::info("sideslip", p.sideslip_rad.to_degrees(), "deg"),
            Metric::info(
                "steer beyond Ackermann (delta_H / i_s - L / R)",
                p.excess_steer_rad.to_degrees(),
                "deg",
            ),
            Metric::info(
                "secant understeer gradient",
                p.secant_gradient().to_degrees(),
                "deg/(m/s^2)",
            ),
            Metric::info(
                "single-track understeer gradient",
                model.understeer_gradient_rad_per_mps2().to_degrees(),
                "deg/(m/s^2)",
            ),
        ];
        if ending != Ending::Completed {
            metrics.push(Metric::incomplete(
                "the car stays on the circle for the full duration",
            ));
        }
        Report { metrics }
    }
}
