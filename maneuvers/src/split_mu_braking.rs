//! ISO 14512 straight-ahead braking on a split-mu surface, open loop: the yaw the unequal
//! braking forces of the two sides make.
//!
//! # Description
//! The car straddles the line y = 0 that divides a high-friction surface on its left (mu
//! 1.0, y > 0) from a low-friction one on its right (mu 0.2; the other way round when
//! mirrored): it starts at the origin
//! heading +x, so its left wheels run on the high side and its right wheels on the low side
//! (see [`Road::split_mu`]). It drives straight at the test speed (held by the driver's speed
//! controller); at `brake_start_s` the driver releases the throttle and applies a full brake
//! pedal: each wheel's brake torque request is ramped in linearly over `brake_ramp_s` (the
//! brake application time) to the level [`SplitMuBraking::brake_torques_nm`] gives, and held
//! until the car stops. The steering wheel is held at 0 throughout (fixed steering, open
//! loop): nobody corrects the yaw.
//!
//! The left wheels brake harder than the right ones, so the braking forces make a yaw
//! moment `(F_x,left - F_x,right) * track / 2` that turns the car toward the high-friction
//! side (left, positive yaw, in the default orientation). A stability controller is judged
//! by how little of that heading change it lets through and how short it keeps the
//! stopping distance.
//!
//! # Inputs
//! Open loop: steering-wheel angle 0; [`Longitudinal::HoldThenBrake`]: the speed held until
//! `brake_start_s` (0.5 s), then no drive torque and the brake torques ramped in over 0.2 s.
//! The full request per wheel is sized so that, on a road that carries it, it alone would
//! decelerate the car at `target_deceleration_mps2` (default 0.8 g = 7.85 m/s^2), torque =
//! force * unloaded tire radius. It is split front/rear by the dynamic axle loads at that
//! deceleration (the ideal brake distribution, `(l_r + z h) / L` on the front axle at
//! `z = a / g`, which a proportioning valve or electronic brake-force distribution
//! approximates; `brake_front_share` overrides it), half to each wheel of an axle, and
//! clamped to the vehicle's `brakes.max_torque_front_nm` / `max_torque_rear_nm`. The
//! driver's request is the same on both sides; the pedal does not know the road.
//!
//! 0.8 g is a panic stop for the passive car (no ABS): on the low side (mu 0.2) the
//! request is several times what the tires can carry, so the low-side wheels lock (with
//! yawlab's presets the front one about 0.25 s after the brake start, the rear one about
//! 0.5 s after it), while on the high side (mu 1.0) it stays below the tires' peak, so
//! those wheels keep rolling and braking: the largest sustained side-to-side force
//! difference the brakes can make without locking the high side (ISO 14512 limits a car
//! without ABS to braking efforts up to the locking limit of the high-friction wheels,
//! which this default respects). The passive car cannot hold that yaw moment with its
//! locked low-side wheels: the seed car and the sedan spin toward the high side (the
//! runner's sideslip limit) 1.3 s and 1.6 s after the brake start, the heading already
//! about 60 deg. With a request of about 0.3 g the low-side wheels still lock but the car
//! does not spin; it yaws about 10 deg and runs off the course before it stops. On a
//! uniform mu 1.0 road the 0.8 g request stays below the road's limit and the car stops
//! straight at about the target (measured mean deceleration 2-3 % below it, the brake
//! build-up taking from it and rolling resistance and drag adding to it).
//!
//! # Metrics
//! Measured from the sample at `brake_start_s`; "at stop" is the first sample with the
//! speed below `stop_speed_mps` (0.5 m/s), where the run ends. Angles and lateral offsets
//! are signed (positive: left), so the mirrored run reports the negated values.
//! - yaw-rate peak: the yaw rate of largest magnitude after the brake start, deg/s;
//! - heading change (yaw angle) `heading_window_s` (2 s) after the brake start and at
//!   stop, from the heading at the brake start, deg (the value at stop when the car stops
//!   sooner);
//! - lateral deviation of the CG at stop from the straight line it started on, m;
//! - stopping distance: the CG's path length from the brake start to the stop, m;
//! - time to stop from the brake start, s (a run that does not stop reports both as
//!   "distance braked, not stopped" and "time braked, not stopped", up to its end, and its
//!   mean deceleration as "mean deceleration, not stopped");
//! - mean deceleration: the speed lost from the brake start to the stop over the time to
//!   stop, m/s^2; and the mean fully developed deceleration of ECE R13 / UN R13-H,
//!   `(v_b^2 - v_e^2) / (2 (s_e - s_b))` between `v_b = 0.8 v_0` and `v_e = 0.1 v_0`,
//!   which leaves out the brake build-up;
//! - sideslip peak at the CG, deg, and the number of wheels that locked (spin below
//!   0.01 rad/s while the car moved faster than 2 m/s).
//!
//! # Criteria
//! ISO 14512 only measures: it has no pass/fail. The checks here are yawlab's limits, chosen
//! for what a stability-control user expects of a controlled car, not the standard's:
//! |heading change| <= 8 deg within 2 s of the brake start (`heading_limit_2s_deg`, a
//! driver can still catch that with a normal steering correction), |heading change| at
//! stop <= 15 deg (`heading_limit_stop_deg`), and |lateral deviation| at stop <= 1.75 m
//! (`lateral_limit_m`, half a 3.5 m lane: the car stays in its lane). The passive car is not
//! expected to meet them on split mu. A run that does not stop within the duration, spins
//! (the runner's sideslip limit) or leaves the course (`leave_course_m`, 7 m, two lane
//! widths, off the start line) fails a "run completed" check, and its "at stop" figures are
//! those of its last sample.
//!
//! # Options
//! - `split_mu` (left, right) overrides the default 1.0 / 0.2; `mu` alone gives a uniform
//!   road (a straight-line braking run on one friction, the reference the split-mu run is
//!   compared with).
//! - `mirrored` swaps the sides: the high side on the right, the car yaws right.
//! - `speed_kmh`: the test speed (default 100 km/h, ISO 14512's).
//! - `duration_s`: the longest run (default 8 s, enough to stop from 100 km/h at 0.4 g).
//!
//! \[verify\] The text of ISO 14512:1999 was not at hand, only its scope (open loop,
//! straight-line braking on split friction, valid up to full ABS operation, or up to the
//! locking limit of the high-friction wheels without ABS). The 100 km/h test speed, the
//! brake start at 0.5 s, the 0.2 s application time, the 2 s evaluation time and the 0.8 g
//! request are this module's choices (fields), to be checked against the standard.

use yawlab_sim::signal::{argmax_abs, interpolate};
use yawlab_sim::{
    Course, Driver, Ending, Longitudinal, Maneuver, Metric, OpenLoop, Report, SampleContext, Start,
    Trace,
};
use yawlab_tire::TireModel;
use yawlab_vehicle::{Friction, Road, Vehicle, VehicleOutputs, GRAVITY_MPS2};

use crate::ManeuverOptions;

/// The test speed, km/h (ISO 14512's, \[verify\]: see the module documentation).
pub const DEFAULT_SPEED_KMH: f64 = 100.0;

/// Default split-mu road: (high side on the left, low side on the right).
pub const DEFAULT_SPLIT_MU: (f64, f64) = (1.0, 0.2);

/// Width of a lane, m: the lateral-deviation limit is half of it.
pub const LANE_WIDTH_M: f64 = 3.5;

/// ISO 14512 straight-ahead braking on split mu (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct SplitMuBraking {
    /// Entry speed, held until the brake start, m/s (default: 100 km/h).
    pub speed_mps: f64,
    /// Time the brake application starts, s (default: 0.5).
    pub brake_start_s: f64,
    /// Brake application time: the request ramps from 0 to full in it, s (default: 0.2).
    pub brake_ramp_s: f64,
    /// Deceleration the full brake request alone would give on a road that carries it,
    /// m/s^2 (default: 0.8 g, 7.85 m/s^2, a panic stop).
    pub target_deceleration_mps2: f64,
    /// Front axle's share of the brake torque, 0-1 (default `None`: the ideal distribution
    /// at `target_deceleration_mps2`).
    pub brake_front_share: Option<f64>,
    /// The car has stopped (and the run ends) below this speed, m/s (default: 0.5).
    pub stop_speed_mps: f64,
    /// Time after the brake start of the early heading check, s (default: 2.0).
    pub heading_window_s: f64,
    /// Largest |heading change| within `heading_window_s` of the brake start, deg
    /// (yawlab's limit, default: 8).
    pub heading_limit_2s_deg: f64,
    /// Largest |heading change| at stop, deg (yawlab's limit, default: 15).
    pub heading_limit_stop_deg: f64,
    /// Largest |lateral deviation| at stop, m (yawlab's limit, default: 1.75, half a lane).
    pub lateral_limit_m: f64,
    /// Lateral distance from the start line at which the run ends as left the course, m
    /// (default: 7.0, two lanes).
    pub leave_course_m: f64,
    /// Longest run, s (default: 8).
    pub duration_s: f64,
    road: Road,
    side: f64,
}

impl SplitMuBraking {
    /// The ISO 14512 run from `options`: split mu 1.0 left / 0.2 right unless `split_mu` or
    /// `mu` is given, 100 km/h unless `speed_kmh` is, sides swapped when mirrored.
    pub fn new(options: &ManeuverOptions) -> Self {
        let road = if options.split_mu.is_some() || options.mu.is_some() || options.road.is_some() {
            options.road()
        } else {
            let (high, low) = DEFAULT_SPLIT_MU;
            let road = Road::split_mu(high, low);
            if options.mirrored {
                road.mirrored()
            } else {
                road
            }
        };
        Self {
            speed_mps: options.speed_mps(DEFAULT_SPEED_KMH),
            brake_start_s: 0.5,
            brake_ramp_s: 0.2,
            target_deceleration_mps2: 0.8 * GRAVITY_MPS2,
            brake_front_share: None,
            stop_speed_mps: 0.5,
            heading_window_s: 2.0,
            heading_limit_2s_deg: 8.0,
            heading_limit_stop_deg: 15.0,
            lateral_limit_m: 0.5 * LANE_WIDTH_M,
            leave_course_m: 2.0 * LANE_WIDTH_M,
            duration_s: options.duration_s.unwrap_or(8.0),
            road,
            side: options.side(),
        }
    }

    /// +1, or -1 for the mirrored run.
    pub fn side(&self) -> f64 {
        self.side
    }

    /// Front axle's share of the brake torque in `vehicle`: `brake_front_share`, or the
    /// ideal distribution `(l_r + z h) / L` at `z = target_deceleration_mps2 / g` (capped to
    /// 0-1).
    pub fn front_share(&self, vehicle: &Vehicle) -> f64 {
        self.brake_front_share
            .unwrap_or_else(|| {
                let g = &vehicle.params().geometry;
                let z = self.target_deceleration_mps2 / GRAVITY_MPS2;
                (g.cg_to_rear_axle_m + z * g.cg_height_m) / g.wheelbase_m
            })
            .clamp(0.0, 1.0)
    }

    /// The full brake torque request per wheel (FL, FR, RL, RR), N*m: `m a R0` split by
    /// [`SplitMuBraking::front_share`], half per wheel, clamped to the vehicle's brake
    /// limits.
    pub fn brake_torques_nm(&self, vehicle: &Vehicle) -> [f64; 4] {
        let p = vehicle.params();
        let total = p.mass.mass_kg
            * self.target_deceleration_mps2.max(0.0)
            * vehicle.tire(0).unloaded_radius_m();
        let front = self.front_share(vehicle);
        let front_nm = (0.5 * front * total).min(p.brakes.max_torque_front_nm);
        let rear_nm = (0.5 * (1.0 - front) * total).min(p.brakes.max_torque_rear_nm);
        [front_nm, front_nm, rear_nm, rear_nm]
    }

    /// The road in words, e.g. "split mu 1 left / 0.2 right" or "mu 1".
    fn road_text(&self) -> String {
        match &self.road.friction {
            Friction::SplitMu {
                mu_left, mu_right, ..
            } => format!("split mu {mu_left} left / {mu_right} right"),
            Friction::Uniform { mu } => format!("mu {mu}"),
            Friction::Patches { base_mu, .. } => format!("mu {base_mu} with patches"),
        }
    }

    /// Length of the course drawn, m: the approach plus twice the stopping distance at the
    /// target deceleration, and a margin.
    fn course_length_m(&self) -> f64 {
        let a = self.target_deceleration_mps2.max(1.0);
        self.speed_mps * (self.brake_start_s + self.brake_ramp_s)
            + self.speed_mps * self.speed_mps / a
            + 10.0
    }
}

/// What a split-mu braking run measured (signed: positive left).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrakingResult {
    /// Speed at the brake start, m/s.
    pub brake_speed_mps: f64,
    /// Whether the car got below the stop speed.
    pub stopped: bool,
    /// Yaw rate of largest magnitude after the brake start, rad/s.
    pub yaw_rate_peak_radps: f64,
    /// Heading change from the brake start at `heading_window_s` after it (or at stop),
    /// rad.
    pub heading_change_window_rad: f64,
    /// Heading change from the brake start at stop (or at the last sample), rad.
    pub heading_change_stop_rad: f64,
    /// Lateral deviation of the CG from the start line at stop (or at the last sample), m.
    pub lateral_deviation_m: f64,
    /// CG path length from the brake start to the stop, m.
    pub stopping_distance_m: f64,
    /// Time from the brake start to the stop, s.
    pub time_to_stop_s: f64,
    /// Speed lost from the brake start to the stop over the time it took, m/s^2
    /// (positive).
    pub mean_deceleration_mps2: f64,
    /// Mean fully developed deceleration between 0.8 and 0.1 of the brake-start speed,
    /// m/s^2 (NaN when the car did not get to 0.1 of it).
    pub mfdd_mps2: f64,
    /// Sideslip at the CG of largest magnitude after the brake start, rad.
    pub sideslip_peak_rad: f64,
    /// Per wheel (FL, FR, RL, RR): did it lock while the car moved faster than 2 m/s.
    pub locked: [bool; 4],
}

impl SplitMuBraking {
    /// The braking figures of a trace (`None` when it does not reach the brake start).
    pub fn result(&self, trace: &Trace) -> Option<BrakingResult> {
        let t = trace.time();
        let (x, y, yaw, speed) = (
            trace.channel("x_m"),
            trace.channel("y_m"),
            trace.channel("yaw_rad"),
            trace.channel("speed_mps"),
        );
        let start = t.partition_point(|v| *v < self.brake_start_s - 1e-9);
        if start >= t.len() {
            return None;
        }
        let stop = (start..t.len()).find(|&i| speed[i] < self.stop_speed_mps);
        let end = stop.unwrap_or(t.len() - 1);
        // Path length from the brake start, per sample.
        let mut distance = vec![0.0; end + 1 - start];
        for i in start + 1..=end {
            distance[i - start] =
                distance[i - 1 - start] + (x[i] - x[i - 1]).hypot(y[i] - y[i - 1]);
        }
        let v0 = speed[start];
        let (t0, yaw0) = (t[start], yaw[start]);
        let window_end = (t0 + self.heading_window_s).min(t[end]);
        let heading_window = interpolate(&t[..=end], &yaw[..=end], window_end) - yaw0;
        // Distance where the speed first falls to a level (interpolated).
        let distance_at = |level: f64| -> Option<f64> {
            let k = (start..=end).find(|&i| speed[i] <= level)?;
            if k == start {
                return Some(0.0);
            }
            let f = (speed[k - 1] - level) / (speed[k - 1] - speed[k]);
            let (d0, d1) = (distance[k - 1 - start], distance[k - start]);
            Some(d0 + f * (d1 - d0))
        };
        let (vb, ve) = (0.8 * v0, 0.1 * v0);
        let mfdd = match (distance_at(vb), distance_at(ve)) {
            (Some(sb), Some(se)) if se > sb => (vb * vb - ve * ve) / (2.0 * (se - sb)),
            _ => f64::NAN,
        };
        let time_to_stop = t[end] - t0;
        let yaw_rate = &trace.channel("yaw_rate_radps")[start..=end];
        let locked = std::array::from_fn(|w| {
            let name = ["fl", "fr", "rl", "rr"][w];
            let spin = trace.channel(&format!("wheel_speed_{name}_radps"));
            (start..=end).any(|i| spin[i].abs() < 0.01 && speed[i] > 2.0)
        });
        Some(BrakingResult {
            brake_speed_mps: v0,
            stopped: stop.is_some(),
            yaw_rate_peak_radps: argmax_abs(yaw_rate).map_or(0.0, |(_, v)| v),
            heading_change_window_rad: heading_window,
            heading_change_stop_rad: yaw[end] - yaw0,
            lateral_deviation_m: y[end] - self.start().y_m,
            stopping_distance_m: distance[end - start],
            time_to_stop_s: time_to_stop,
            mean_deceleration_mps2: if time_to_stop > 0.0 {
                (v0 - speed[end]) / time_to_stop
            } else {
                f64::NAN
            },
            mfdd_mps2: mfdd,
            sideslip_peak_rad: argmax_abs(&trace.channel("sideslip_rad")[start..=end])
                .map_or(0.0, |(_, v)| v),
            locked,
        })
    }
}

impl Maneuver for SplitMuBraking {
    fn name(&self) -> &str {
        "split_mu_braking"
    }

    fn description(&self) -> String {
        format!(
            "ISO 14512 straight-ahead braking, {:.0} km/h, {}, full brake at {} s ({:.2} m/s^2 request, applied in {} s), steering wheel fixed",
            self.speed_mps * 3.6,
            self.road_text(),
            self.brake_start_s,
            self.target_deceleration_mps2,
            self.brake_ramp_s
        )
    }

    fn road(&self) -> Road {
        self.road.clone()
    }

    fn start(&self) -> Start {
        Start::at_origin(self.speed_mps)
    }

    fn duration_s(&self) -> f64 {
        self.duration_s
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        Box::new(OpenLoop::new(
            vehicle,
            |_| 0.0,
            Longitudinal::HoldThenBrake {
                speed_mps: self.speed_mps,
                brake_start_s: self.brake_start_s,
                ramp_s: self.brake_ramp_s,
                brake_torque_nm: self.brake_torques_nm(vehicle),
            },
        ))
    }

    /// The edges of a lane of [`LANE_WIDTH_M`] centred on the start line, and the split
    /// line of a split-mu road (drawn only: nothing checks them).
    fn course(&self) -> Course {
        let (y0, length) = (self.start().y_m, self.course_length_m());
        let half = 0.5 * LANE_WIDTH_M;
        let mut boundaries = vec![
            vec![(0.0, y0 + half), (length, y0 + half)],
            vec![(0.0, y0 - half), (length, y0 - half)],
        ];
        if let Friction::SplitMu { split_y_m, .. } = self.road.friction {
            boundaries.push(vec![(0.0, split_y_m), (length, split_y_m)]);
        }
        Course {
            boundaries,
            ..Course::default()
        }
    }

    fn check_end(&self, outputs: &VehicleOutputs, _: &SampleContext) -> Option<Ending> {
        if (outputs.y_m - self.start().y_m).abs() > self.leave_course_m {
            return Some(Ending::LeftCourse);
        }
        (outputs.time_s >= self.brake_start_s - 1e-9 && outputs.speed_mps < self.stop_speed_mps)
            .then_some(Ending::Finished)
    }

    fn evaluate(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let Some(r) = self.result(trace) else {
            return Report {
                metrics: vec![Metric::incomplete(&format!(
                    "the run reaches the brake start at {} s",
                    self.brake_start_s
                ))],
            };
        };
        let torques = self.brake_torques_nm(vehicle);
        let heading_2s = r.heading_change_window_rad.to_degrees();
        let heading_stop = r.heading_change_stop_rad.to_degrees();
        let lateral = r.lateral_deviation_m;
        let mut metrics = vec![
            Metric::info("speed at brake start", r.brake_speed_mps * 3.6, "km/h"),
            Metric::info("brake torque request, front wheel", torques[0], "N*m"),
            Metric::info("brake torque request, rear wheel", torques[2], "N*m"),
            Metric::info(
                "yaw-rate peak",
                r.yaw_rate_peak_radps.to_degrees(),
                "deg/s",
            ),
            Metric::check(
                &format!(
                    "heading change {} s after brake start",
                    self.heading_window_s
                ),
                heading_2s,
                "deg",
                &format!(
                    "|value| <= {} deg (yawlab's limit; ISO 14512 has none)",
                    self.heading_limit_2s_deg
                ),
                heading_2s.abs() <= self.heading_limit_2s_deg,
            ),
            Metric::check(
                "heading change at stop",
                heading_stop,
                "deg",
                &format!(
                    "|value| <= {} deg (yawlab's limit; ISO 14512 has none)",
                    self.heading_limit_stop_deg
                ),
                heading_stop.abs() <= self.heading_limit_stop_deg,
            ),
            Metric::check(
                "lateral deviation at stop",
                lateral,
                "m",
                &format!(
                    "|value| <= {} m, half a {LANE_WIDTH_M} m lane (yawlab's limit; ISO 14512 has none)",
                    self.lateral_limit_m
                ),
                lateral.abs() <= self.lateral_limit_m,
            ),
        ];
        // A run that left the area or ran out of time did not stop: its distance and time
        // are those braked until it ended, named so.
        let completed = r.stopped && ending == Ending::Finished;
        let (distance, time, decel) = if completed {
            ("stopping distance", "time to stop", "mean deceleration")
        } else {
            (
                "distance braked, not stopped",
                "time braked, not stopped",
                "mean deceleration, not stopped",
            )
        };
        metrics.extend([
            Metric::info(distance, r.stopping_distance_m, "m"),
            Metric::info(time, r.time_to_stop_s, "s"),
            Metric::info(decel, r.mean_deceleration_mps2, "m/s^2"),
            Metric::info(
                "mean fully developed deceleration (0.8-0.1 v0)",
                r.mfdd_mps2,
                "m/s^2",
            ),
            Metric::info("sideslip peak", r.sideslip_peak_rad.to_degrees(), "deg"),
            Metric::info(
                "wheels locked",
                r.locked.iter().filter(|l| **l).count() as f64,
                "",
            ),
        ]);
        if !completed {
            metrics.push(Metric::incomplete(&format!(
                "the car stops (speed < {} m/s) within {} s without spinning or leaving the course",
                self.stop_speed_mps, self.duration_s
            )));
        }
        // A run that never slowed to 0.1 v0 (it spun first, or ran out of time) has no mean
        // fully developed deceleration: left out (no NaN in a report).
        metrics.retain(|m| m.value.is_finite());
        Report { metrics }
    }
}
