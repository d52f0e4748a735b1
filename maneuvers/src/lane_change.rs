//! ISO 3888-1 double lane change and ISO 3888-2 obstacle avoidance ("moose test"), closed
//! loop: a [`PathFollower`] drives through cone-lined lanes sized from the car's width.
//!
//! # Course (unmirrored: the car swerves to the left, +y, first)
//!
//! | section | ISO 3888-1 | ISO 3888-2 |
//! |---|---|---|
//! | 1 entry lane | 15 m, 1.1 b + 0.25 | 12 m, 1.1 b + 0.25 |
//! | 2 transition | 30 m | 13.5 m |
//! | 3 side lane | 25 m, 1.2 b + 0.25 | 11 m, b + 1 |
//! | 4 transition | 25 m | 12.5 m |
//! | 5 exit lane | 15 m, 1.3 b + 0.25 | 12 m, 1.3 b + 0.25, at least 3 m |
//!
//! b is the body width of the car (`GeometryParams::body_width_m`, mirrors excluded). Figures
//! from `/work/shared/docs/maneuvers.md`. Where the public sources disagree (marked
//! \[verify\] there) a documented choice is made and kept as a field of [`LaneChangeSpec`]:
//!
//! - ISO 3888-1 side-lane offset ("3.5 m, \[verify\] where measured"): 3.5 m between the
//!   **centre lines** of lanes 1 and 3 ([`LaneOffset::iso_3888_1`]). Reading it between the
//!   left edges or between the right edges moves lane 3 by (w3 - w1) / 2 = 0.05 b (about
//!   8 cm) either way; Project Chrono's ISO 3888 demo helper reads it as 3.5 m from lane 1's
//!   centre line to lane 3's near (right) edge, w3 / 2 further (1.1 m for the seed car). Set
//!   [`LaneChangeSpec::side_lane`] for another reading.
//! - ISO 3888-2 side-lane offset: a 1 m **gap** between lane 1's left edge and lane 3's right
//!   edge ([`LaneOffset::iso_3888_2`]), as in Chrono's helper.
//! - Exit lane: ISO 3888-1 centred on lane 1's centre line; ISO 3888-2 sharing lane 1's right
//!   (far-from-the-obstacle) edge, as in Chrono's helper ([`LaneChangeSpec::exit_alignment`]).
//! - ISO 3888-2 exit lane at least 3 m wide ([`LaneWidth::min_m`]).
//!
//! The lanes start at x = 0 (the first gate); the car's CG starts [`LaneChangeSpec::run_in_m`]
//! before it at y = 0, heading +x, at the entry speed. Cones stand on both edges of each lane
//! from its first to its last gate, at most [`LaneChangeSpec::cone_spacing_m`] apart; the
//! course's boundaries are the six lane edges. The mirrored maneuver (`options.mirrored`)
//! negates every y (the car swerves right first) and mirrors the road.
//!
//! # Driver
//!
//! A [`PathFollower`] on a reference path through the lane centres: straight in the lanes,
//! quintic blends (`10 t^3 - 15 t^4 + 6 t^5`, continuous curvature) over the transitions,
//! each blend reaching [`LaneChangeSpec::blend_into_lanes_m`] into the lanes on either side
//! (a driver starts to turn before the gate), optionally moved toward the inside of the
//! swerve ([`LaneChangeSpec::line_shift_fraction`], 0 by default).
//!
//! Tuning (ISO 3888-1): shortest look-ahead 3 m, preview 0.15 s (3.3 m at 80 km/h), blends
//! reaching 7 m into the lanes. With these the passive seed car passes at 80 km/h on mu 1
//! with about 0.14 m to the nearest cone and 8 m/s^2 of peak lateral acceleration. The
//! follower's own defaults (4 m, 0.8 s: 18 m at 80 km/h) cut the corners and hit cones;
//! blends shorter than about 6 m ask for more grip than the car has. ISO 3888-2 uses the same
//! follower with 5 m blends (the side lane is only 11 m long); with it the seed car passes
//! up to about 55 km/h. ISO 3888-1 holds the entry speed to the first gate and the throttle
//! from there ([`Longitudinal::HoldThenThrottle`]: the drive torque that held the speed,
//! fixed; a car that a stability controller slows in the course is not driven back up to
//! speed); ISO 3888-2 releases the throttle when the CG reaches the first gate
//! ([`Longitudinal::HoldThenCoast`]).
//!
//! # Vehicle width
//!
//! [`Maneuver::course`] has no vehicle argument, so the course is laid out for the width
//! given with [`LaneChange::with_vehicle`] (or [`LaneChange::with_body_width`]); without one
//! it uses [`DEFAULT_BODY_WIDTH_M`]. [`Maneuver::driver`] and [`Maneuver::evaluate`] do have
//! the vehicle: without a width set they lay the course out for that vehicle, so the driver's
//! path and the verdict are always right for the car; only the course recorded by the runner
//! (plots, the `lateral_error_m` channel, the left-the-course check) then uses the default.
//! Callers that know the vehicle (the `maneuver` command) should call `with_vehicle`.
//!
//! # Episode end
//!
//! - Finished: the CG has covered the course and [`LaneChangeSpec::run_out_m`] after it.
//! - Completed: the duration ran out first (default: twice the time to cover run-in,
//!   course and run-out at the entry speed, +15 % when coasting; the margin lets a car that
//!   a stability controller slows down finish the course).
//! - Left the course (termination): the CG is more than [`LaneChangeSpec::leave_course_m`]
//!   from the reference path.
//! - Spun (termination, by the runner).
//!
//! # Metrics
//!
//! Cones hit (pass: none; a cone is hit when it lies under the car's outline, a
//! `body_length_m` x `body_width_m` rectangle centred on the CG and turned by the yaw angle,
//! see [`cones_hit`]), course completed (pass: the car's rear passed the last gate without
//! spinning or leaving the course), smallest cone clearance, peak lateral error to the path,
//! peak sideslip (deg), peak yaw rate (deg/s), peak lateral acceleration, speed at the first
//! and the last gate, and the body width the gates were sized for. A speed at a gate the car
//! never reached, and the clearance when no cone came near, are left out (no NaN or
//! infinity in a report).

use yawlab_sim::signal::{interpolate, peak_abs};
use yawlab_sim::{
    Cone, Controller, Course, Driver, Ending, Longitudinal, Maneuver, Metric, Path, PathFollower,
    PathHint, Report, RunSettings, SampleContext, Start, Trace,
};
use yawlab_vehicle::{Road, Vehicle, VehicleOutputs};

use crate::ManeuverOptions;

/// Body width the course is laid out for when no vehicle is given, m (the seed car's).
pub const DEFAULT_BODY_WIDTH_M: f64 = 1.66;

/// Sampling step of the reference path, m.
const PATH_STEP_M: f64 = 0.25;

/// Largest pose change between two checked poses of the cone test, m (longer steps between
/// recorded samples are subdivided).
const CONE_CHECK_STEP_M: f64 = 0.05;

/// A lane width sized from the body width b: `max(factor * b + add_m, min_m)`, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneWidth {
    /// Multiple of the body width.
    pub factor: f64,
    /// Added width, m.
    pub add_m: f64,
    /// Smallest width, m (0: none).
    pub min_m: f64,
}

impl LaneWidth {
    /// `factor * b + add_m`, without a minimum.
    pub const fn new(factor: f64, add_m: f64) -> Self {
        Self {
            factor,
            add_m,
            min_m: 0.0,
        }
    }

    /// The width for body width `body_width_m`, m.
    pub fn of(&self, body_width_m: f64) -> f64 {
        (self.factor * body_width_m + self.add_m).max(self.min_m)
    }
}

/// A line along a lane, used to place one lane relative to another (in the unmirrored
/// course: left is +y, the side the car swerves to first).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LaneLine {
    /// The centre line.
    Centre,
    /// The left edge (+y side).
    LeftEdge,
    /// The right edge (-y side).
    RightEdge,
}

impl LaneLine {
    /// Offset of this line from the lane's centre line for a lane of `width_m`, m.
    fn offset_m(self, width_m: f64) -> f64 {
        match self {
            LaneLine::Centre => 0.0,
            LaneLine::LeftEdge => 0.5 * width_m,
            LaneLine::RightEdge => -0.5 * width_m,
        }
    }
}

/// Where the side lane (section 3) lies: its line `to` is `distance_m` to the left of lane
/// 1's line `from`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneOffset {
    /// Lateral distance, m.
    pub distance_m: f64,
    /// The line of lane 1 it is measured from.
    pub from: LaneLine,
    /// The line of lane 3 it is measured to.
    pub to: LaneLine,
}

impl LaneOffset {
    /// ISO 3888-1: 3.5 m between the lane centre lines (see the module doc).
    pub const fn iso_3888_1() -> Self {
        Self {
            distance_m: 3.5,
            from: LaneLine::Centre,
            to: LaneLine::Centre,
        }
    }

    /// ISO 3888-2: a 1 m gap from lane 1's left edge to lane 3's right edge.
    pub const fn iso_3888_2() -> Self {
        Self {
            distance_m: 1.0,
            from: LaneLine::LeftEdge,
            to: LaneLine::RightEdge,
        }
    }
}

/// What the driver does with the throttle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Throttle {
    /// Hold the entry speed until the CG reaches the first gate, then hold the throttle
    /// where it is (ISO 3888-1: the pedal, not the speed, is held through the course).
    Held,
    /// Hold the entry speed until the CG reaches the first gate, then coast (ISO 3888-2).
    ReleasedAtEntry,
}

/// The figures of a lane-change course and its driver (see the module doc for the sources).
#[derive(Clone, Debug, PartialEq)]
pub struct LaneChangeSpec {
    /// Maneuver name, as chosen on the command line.
    pub name: &'static str,
    /// Standard, in words.
    pub standard: &'static str,
    /// Entry speed when the options give none, km/h (default: 80).
    pub default_speed_kmh: f64,
    /// Lengths of the five sections (lane, transition, lane, transition, lane), m.
    pub section_lengths_m: [f64; 5],
    /// Widths of the three lanes (sections 1, 3, 5).
    pub lane_widths: [LaneWidth; 3],
    /// Where the side lane lies.
    pub side_lane: LaneOffset,
    /// The line the exit lane shares with the entry lane.
    pub exit_alignment: LaneLine,
    /// Throttle behaviour.
    pub throttle: Throttle,
    /// Distance from the CG's start to the first gate, m (default: 10).
    pub run_in_m: f64,
    /// Distance driven past the last gate, m (default: 15).
    pub run_out_m: f64,
    /// Largest distance between cones along a lane edge, m (default: 3).
    pub cone_spacing_m: f64,
    /// Radius of a cone's footprint, m (default: 0: a cone is a point).
    pub cone_radius_m: f64,
    /// How far each transition's blend reaches into the lanes before and after it, m
    /// (default: 7 for ISO 3888-1, 5 for ISO 3888-2; at most half the side lane).
    pub blend_into_lanes_m: f64,
    /// How much of each lane's spare half-width (`(w - b) / 2`) the driver's line moves
    /// toward the inside of the swerve: lanes 1 and 5 toward the side lane, the side lane
    /// toward lanes 1 and 5 (0: the lane centres, 1: the body touches the edge), 0..1.
    pub line_shift_fraction: f64,
    /// Path follower's shortest look-ahead, m (default: 3).
    pub min_lookahead_m: f64,
    /// Path follower's look-ahead time, s (default: 0.15).
    pub preview_time_s: f64,
    /// The run ends as "left the course" when the CG is this far from the path, m
    /// (default: 3).
    pub leave_course_m: f64,
}

impl LaneChangeSpec {
    /// ISO 3888-1 double lane change.
    pub fn iso_3888_1() -> Self {
        Self {
            name: "lane_change",
            standard: "ISO 3888-1 double lane change",
            default_speed_kmh: 80.0,
            section_lengths_m: [15.0, 30.0, 25.0, 25.0, 15.0],
            lane_widths: [
                LaneWidth::new(1.1, 0.25),
                LaneWidth::new(1.2, 0.25),
                LaneWidth::new(1.3, 0.25),
            ],
            side_lane: LaneOffset::iso_3888_1(),
            exit_alignment: LaneLine::Centre,
            throttle: Throttle::Held,
            run_in_m: 10.0,
            run_out_m: 15.0,
            cone_spacing_m: 3.0,
            cone_radius_m: 0.0,
            blend_into_lanes_m: 7.0,
            line_shift_fraction: 0.0,
            min_lookahead_m: 3.0,
            preview_time_s: 0.15,
            leave_course_m: 3.0,
        }
    }

    /// ISO 3888-2 obstacle avoidance.
    pub fn iso_3888_2() -> Self {
        Self {
            name: "obstacle_avoidance",
            standard: "ISO 3888-2 obstacle avoidance",
            default_speed_kmh: 80.0,
            section_lengths_m: [12.0, 13.5, 11.0, 12.5, 12.0],
            lane_widths: [
                LaneWidth::new(1.1, 0.25),
                LaneWidth::new(1.0, 1.0),
                LaneWidth {
                    factor: 1.3,
                    add_m: 0.25,
                    min_m: 3.0,
                },
            ],
            side_lane: LaneOffset::iso_3888_2(),
            exit_alignment: LaneLine::RightEdge,
            throttle: Throttle::ReleasedAtEntry,
            run_in_m: 10.0,
            run_out_m: 15.0,
            cone_spacing_m: 3.0,
            cone_radius_m: 0.0,
            blend_into_lanes_m: 5.0,
            line_shift_fraction: 0.0,
            min_lookahead_m: 3.0,
            preview_time_s: 0.15,
            leave_course_m: 3.0,
        }
    }
}

/// One lane of a laid-out course (world frame, mirrored when the maneuver is).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lane {
    /// World x of its first gate, m.
    pub x_start_m: f64,
    /// World x of its last gate, m.
    pub x_end_m: f64,
    /// World y of its centre line, m.
    pub centre_y_m: f64,
    /// Width, m.
    pub width_m: f64,
}

/// A course laid out for one body width.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Body width the lanes are sized for, m.
    pub body_width_m: f64,
    /// The three lanes.
    pub lanes: [Lane; 3],
    /// The cones.
    pub cones: Vec<Cone>,
    /// The lane edges (left and right of each lane), world polylines, m.
    pub boundaries: Vec<Vec<(f64, f64)>>,
    /// The reference path.
    pub path: Path,
}

impl Layout {
    /// Lay out `spec` for `body_width_m`; `side` is +1, or -1 for the mirrored course.
    pub fn new(spec: &LaneChangeSpec, body_width_m: f64, side: f64) -> Self {
        let [l1, t1, l3, t2, l5] = spec.section_lengths_m;
        let w = spec.lane_widths.map(|lw| lw.of(body_width_m));
        // Centre lines in the unmirrored course, lane 1 on y = 0.
        let c1 = 0.0;
        let from = c1 + spec.side_lane.from.offset_m(w[0]);
        let c3 = from + spec.side_lane.distance_m - spec.side_lane.to.offset_m(w[1]);
        let a = spec.exit_alignment;
        let c5 = c1 + a.offset_m(w[0]) - a.offset_m(w[2]);
        let starts = [0.0, l1 + t1, l1 + t1 + l3 + t2];
        let lengths = [l1, l3, l5];
        let centres = [c1, c3, c5];
        let lanes: [Lane; 3] = std::array::from_fn(|i| Lane {
            x_start_m: starts[i],
            x_end_m: starts[i] + lengths[i],
            centre_y_m: side * centres[i],
            width_m: w[i],
        });

        let mut cones = Vec::new();
        let mut boundaries = Vec::new();
        for lane in &lanes {
            let length = lane.x_end_m - lane.x_start_m;
            let n = (length / spec.cone_spacing_m.max(0.1)).ceil().max(1.0) as usize;
            for edge in [1.0, -1.0] {
                let y = lane.centre_y_m + edge * side * 0.5 * lane.width_m;
                for k in 0..=n {
                    cones.push(Cone {
                        x_m: lane.x_start_m + length * k as f64 / n as f64,
                        y_m: y,
                    });
                }
                boundaries.push(vec![(lane.x_start_m, y), (lane.x_end_m, y)]);
            }
        }

        // Reference path: lane centres joined by quintic blends reaching into the lanes.
        let e = spec
            .blend_into_lanes_m
            .clamp(0.0, (0.5 * l3).min(l1).min(l5));
        let blend1 = (lanes[0].x_end_m - e, lanes[1].x_start_m + e);
        let blend2 = (lanes[1].x_end_m - e, lanes[2].x_start_m + e);
        let shift = |lane: &Lane, toward: f64| {
            let spare = (0.5 * (lane.width_m - body_width_m)).max(0.0);
            lane.centre_y_m + toward * side * spec.line_shift_fraction.clamp(0.0, 1.0) * spare
        };
        let toward_side_lane = (c3 - c1).signum();
        let (y1, y3, y5) = (
            shift(&lanes[0], toward_side_lane),
            shift(&lanes[1], -toward_side_lane),
            shift(&lanes[2], toward_side_lane),
        );
        let centre_line = move |x: f64| {
            y1 + (y3 - y1) * smoothstep((x - blend1.0) / (blend1.1 - blend1.0))
                + (y5 - y3) * smoothstep((x - blend2.0) / (blend2.1 - blend2.0))
        };
        let path = Path::from_function(
            -spec.run_in_m - 5.0,
            lanes[2].x_end_m + spec.run_out_m + 20.0,
            PATH_STEP_M,
            centre_line,
        );
        Self {
            body_width_m,
            lanes,
            cones,
            boundaries,
            path,
        }
    }

    /// World x of the last gate, m.
    pub fn end_x_m(&self) -> f64 {
        self.lanes[2].x_end_m
    }
}

/// Quintic smoothstep on [0, 1] (0 before, 1 after): zero slope and curvature at both ends.
fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// Signed distance from a world point to the car's outline (a `length_m` x `width_m`
/// rectangle centred on (x, y), turned by `yaw_rad`), m: positive outside, negative inside.
pub fn outline_distance_m(
    pose: (f64, f64, f64),
    length_m: f64,
    width_m: f64,
    point: (f64, f64),
) -> f64 {
    let (x, y, yaw) = pose;
    let (s, c) = yaw.sin_cos();
    let (dx, dy) = (point.0 - x, point.1 - y);
    let along = c * dx + s * dy;
    let across = -s * dx + c * dy;
    let ex = along.abs() - 0.5 * length_m;
    let ey = across.abs() - 0.5 * width_m;
    if ex > 0.0 || ey > 0.0 {
        ex.max(0.0).hypot(ey.max(0.0))
    } else {
        ex.max(ey)
    }
}

/// The four corners of the car's outline at a pose (x, y, yaw), world m: front left, front
/// right, rear left, rear right.
pub fn body_corners(pose: (f64, f64, f64), length_m: f64, width_m: f64) -> [(f64, f64); 4] {
    let (x, y, yaw) = pose;
    let (s, c) = yaw.sin_cos();
    let (a, b) = (0.5 * length_m, 0.5 * width_m);
    [(a, b), (a, -b), (-a, b), (-a, -b)].map(|(u, v)| (x + c * u - s * v, y + s * u + c * v))
}

/// Cone hits and clearance of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct ConeCheck {
    /// Per cone: did the car's outline pass over it.
    pub hit: Vec<bool>,
    /// Smallest distance between the outline and a cone's footprint over the run, m
    /// (negative: how far a cone was inside the outline).
    pub min_clearance_m: f64,
}

impl ConeCheck {
    /// Number of cones hit (each counted once).
    pub fn count(&self) -> usize {
        self.hit.iter().filter(|h| **h).count()
    }
}

/// Which cones the car's outline passed over along the poses (x, y, yaw: world m, rad), for
/// a `length_m` x `width_m` outline centred on the CG and cones of `cone_radius_m` (0: a
/// point). A cone is hit when its footprint touches the outline at any pose; consecutive
/// poses further apart than 5 cm are interpolated, so a sparse trace does not step over a
/// cone.
pub fn cones_hit(
    x: &[f64],
    y: &[f64],
    yaw: &[f64],
    length_m: f64,
    width_m: f64,
    cone_radius_m: f64,
    cones: &[Cone],
) -> ConeCheck {
    let mut hit = vec![false; cones.len()];
    let mut min_clearance = f64::INFINITY;
    let reach = 0.5 * length_m.hypot(width_m) + cone_radius_m;
    let mut check = |pose: (f64, f64, f64)| {
        for (cone, h) in cones.iter().zip(hit.iter_mut()) {
            let (dx, dy) = (cone.x_m - pose.0, cone.y_m - pose.1);
            if dx.abs() > reach + 1.0 || dy.abs() > reach + 1.0 {
                continue;
            }
            let d =
                outline_distance_m(pose, length_m, width_m, (cone.x_m, cone.y_m)) - cone_radius_m;
            min_clearance = min_clearance.min(d);
            if d <= 0.0 {
                *h = true;
            }
        }
    };
    let n = x.len().min(y.len()).min(yaw.len());
    for i in 0..n {
        if i > 0 {
            let moved = (x[i] - x[i - 1]).hypot(y[i] - y[i - 1])
                + 0.5 * length_m.hypot(width_m) * (yaw[i] - yaw[i - 1]).abs();
            let parts = (moved / CONE_CHECK_STEP_M).ceil() as usize;
            for k in 1..parts {
                let f = k as f64 / parts as f64;
                check((
                    x[i - 1] + f * (x[i] - x[i - 1]),
                    y[i - 1] + f * (y[i] - y[i - 1]),
                    yaw[i - 1] + f * (yaw[i] - yaw[i - 1]),
                ));
            }
        }
        check((x[i], y[i], yaw[i]));
    }
    ConeCheck {
        hit,
        min_clearance_m: min_clearance,
    }
}

/// An ISO 3888 lane-change maneuver (see the module doc).
#[derive(Clone, Debug)]
pub struct LaneChange {
    spec: LaneChangeSpec,
    speed_mps: f64,
    road: Road,
    mu_text: String,
    side: f64,
    duration_s: Option<f64>,
    body_width_m: Option<f64>,
    layout: Layout,
    /// Where `check_end` last found the car on the path.
    check_hint: PathHint,
}

/// The ISO 3888-2 result: the highest entry speed with no cone hit, from runs at rising
/// entry speeds.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedSearch {
    /// Each run: entry speed (km/h), whether it passed (no cone hit, course completed), cones
    /// hit.
    pub runs: Vec<(f64, bool, f64)>,
    /// The highest entry speed passed before the first failure, km/h (`None`: none passed).
    pub highest_passing_kmh: Option<f64>,
}

/// Entry speeds tried by [`LaneChange::speed_search`]: from, to, step, km/h.
pub const SPEED_SEARCH_KMH: (f64, f64, f64) = (40.0, 120.0, 2.0);

impl LaneChange {
    /// The same maneuver at another entry speed, m/s.
    pub fn at_speed(&self, speed_mps: f64) -> Self {
        let mut m = self.clone();
        m.speed_mps = speed_mps;
        m
    }

    /// Run at entry speeds rising by [`SPEED_SEARCH_KMH`] until the first failure after a
    /// pass (ISO 3888-2's result is the highest speed with no cone hit).
    pub fn speed_search(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> SpeedSearch {
        let (from, to, step) = SPEED_SEARCH_KMH;
        let mut search = SpeedSearch {
            runs: Vec::new(),
            highest_passing_kmh: None,
        };
        let n = ((to - from) / step).round() as usize;
        for k in 0..=n {
            let kmh = from + step * k as f64;
            let result = yawlab_sim::run(vehicle, &self.at_speed(kmh / 3.6), controller, settings);
            let passed = result.report.passed() == Some(true);
            let cones = result
                .report
                .metrics
                .iter()
                .find(|m| m.name == "cones hit")
                .map_or(f64::NAN, |m| m.value);
            search.runs.push((kmh, passed, cones));
            if passed {
                search.highest_passing_kmh = Some(kmh);
            } else if search.highest_passing_kmh.is_some() {
                break;
            }
        }
        search
    }

    /// A lane change from its figures and the options (speed, road, direction, duration).
    pub fn new(spec: LaneChangeSpec, options: &ManeuverOptions) -> Self {
        let side = options.side();
        let layout = Layout::new(&spec, DEFAULT_BODY_WIDTH_M, side);
        let mu_text = match options.split_mu {
            Some((l, r)) => format!("split mu {l}/{r}"),
            None => format!("mu {}", options.mu.unwrap_or(1.0)),
        };
        Self {
            speed_mps: options.speed_mps(spec.default_speed_kmh),
            road: options.road(),
            mu_text,
            side,
            duration_s: options.duration_s,
            body_width_m: None,
            layout,
            check_hint: PathHint::default(),
            spec,
        }
    }

    /// ISO 3888-1 double lane change (`lane_change`), 80 km/h, throttle held.
    pub fn iso_3888_1(options: &ManeuverOptions) -> Self {
        Self::new(LaneChangeSpec::iso_3888_1(), options)
    }

    /// ISO 3888-2 obstacle avoidance (`obstacle_avoidance`), 80 km/h, throttle released at
    /// the first gate.
    pub fn iso_3888_2(options: &ManeuverOptions) -> Self {
        Self::new(LaneChangeSpec::iso_3888_2(), options)
    }

    /// Size the gates for `vehicle`'s body width (so [`Maneuver::course`] is exact).
    pub fn with_vehicle(self, vehicle: &Vehicle) -> Self {
        self.with_body_width(vehicle.params().geometry.body_width_m)
    }

    /// Size the gates for a body width b, m.
    pub fn with_body_width(mut self, body_width_m: f64) -> Self {
        self.body_width_m = Some(body_width_m);
        self.layout = Layout::new(&self.spec, body_width_m, self.side);
        self
    }

    /// The figures.
    pub fn spec(&self) -> &LaneChangeSpec {
        &self.spec
    }

    /// The course as [`Maneuver::course`] lays it out (for the width set, or the default).
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The course for `vehicle`: the one set with a width, else laid out for its width.
    pub fn layout_for(&self, vehicle: &Vehicle) -> Layout {
        match self.body_width_m {
            Some(_) => self.layout.clone(),
            None => Layout::new(
                &self.spec,
                vehicle.params().geometry.body_width_m,
                self.side,
            ),
        }
    }

    /// Entry speed, m/s.
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    fn release_s(&self) -> f64 {
        self.spec.run_in_m / self.speed_mps.max(0.1)
    }
}

impl Maneuver for LaneChange {
    /// ISO 3888-2 only: the speed search for the highest entry speed with no cone hit; its
    /// verdict is whether the car passes at the entry speed asked for.
    fn series_report(
        &self,
        vehicle: &Vehicle,
        controller: &mut dyn Controller,
        settings: &RunSettings,
    ) -> Option<Report> {
        if self.spec.name != "obstacle_avoidance" {
            return None;
        }
        let search = self.speed_search(vehicle, controller, settings);
        let asked_kmh = self.speed_mps * 3.6;
        let mut metrics = vec![Metric::info(
            "highest entry speed with no cone hit",
            search.highest_passing_kmh.unwrap_or(0.0),
            "km/h (0: none passed)",
        )];
        metrics.push(Metric::check(
            &format!("passes at the entry speed {asked_kmh:.0} km/h"),
            search.highest_passing_kmh.unwrap_or(0.0),
            "km/h",
            &format!(">= {asked_kmh:.0} km/h"),
            search
                .highest_passing_kmh
                .is_some_and(|v| v >= asked_kmh - 1e-9),
        ));
        for (kmh, passed, cones) in &search.runs {
            metrics.push(Metric::info(
                &format!(
                    "{kmh:.0} km/h: cones hit{}",
                    if *passed { "" } else { " (fail)" }
                ),
                *cones,
                "cones",
            ));
        }
        Some(Report { metrics })
    }

    fn name(&self) -> &str {
        self.spec.name
    }

    fn description(&self) -> String {
        let throttle = match self.spec.throttle {
            Throttle::Held => "throttle held",
            Throttle::ReleasedAtEntry => "throttle released at the first gate",
        };
        format!(
            "{}, {:.0} km/h, {}, swerving {} first, {}",
            self.spec.standard,
            self.speed_mps * 3.6,
            throttle,
            if self.side > 0.0 { "left" } else { "right" },
            self.mu_text
        )
    }

    fn road(&self) -> Road {
        self.road.clone()
    }

    fn start(&self) -> Start {
        Start {
            speed_mps: self.speed_mps,
            x_m: -self.spec.run_in_m,
            y_m: 0.0,
            yaw_rad: 0.0,
        }
    }

    fn duration_s(&self) -> f64 {
        self.duration_s.unwrap_or_else(|| {
            let distance = self.spec.run_in_m + self.layout.end_x_m() + self.spec.run_out_m;
            let margin = match self.spec.throttle {
                Throttle::Held => 1.0,
                Throttle::ReleasedAtEntry => 1.15,
            };
            2.0 * margin * distance / self.speed_mps.max(1.0)
        })
    }

    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let longitudinal = match self.spec.throttle {
            Throttle::Held => Longitudinal::HoldThenThrottle {
                speed_mps: self.speed_mps,
                release_s: self.release_s(),
            },
            Throttle::ReleasedAtEntry => Longitudinal::HoldThenCoast {
                speed_mps: self.speed_mps,
                release_s: self.release_s(),
            },
        };
        let mut follower = PathFollower::new(vehicle, self.layout_for(vehicle).path, longitudinal);
        follower.min_lookahead_m = self.spec.min_lookahead_m;
        follower.preview_time_s = self.spec.preview_time_s;
        Box::new(follower)
    }

    fn course(&self) -> Course {
        Course {
            cones: self.layout.cones.clone(),
            boundaries: self.layout.boundaries.clone(),
            path: Some(self.layout.path.clone()),
        }
    }

    fn check_end(&self, outputs: &VehicleOutputs, sample: &SampleContext) -> Option<Ending> {
        // The runner's distance from the course's path (this layout's); without it, searched
        // from the last call's segment (a stale hint, from another run, only costs one
        // whole-path search: see `Path::project_near`).
        let off = sample.path_lateral_m.unwrap_or_else(|| {
            self.check_hint
                .project(&self.layout.path, outputs.x_m, outputs.y_m)
                .lateral_m
        });
        if off.abs() > self.spec.leave_course_m {
            return Some(Ending::LeftCourse);
        }
        (outputs.x_m >= self.layout.end_x_m() + self.spec.run_out_m).then_some(Ending::Finished)
    }

    fn evaluate(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report {
        let layout = self.layout_for(vehicle);
        let geometry = &vehicle.params().geometry;
        let (x, y, yaw) = (
            trace.channel("x_m"),
            trace.channel("y_m"),
            trace.channel("yaw_rad"),
        );
        let cones = cones_hit(
            x,
            y,
            yaw,
            geometry.body_length_m,
            geometry.body_width_m,
            self.spec.cone_radius_m,
            &layout.cones,
        );
        let hits = cones.count();
        let end_x = layout.end_x_m();
        let reached_end = x
            .last()
            .is_some_and(|x| x - 0.5 * geometry.body_length_m >= end_x);
        let completed = reached_end && matches!(ending, Ending::Completed | Ending::Finished);
        let hint = PathHint::default();
        let lateral_error: Vec<f64> = x
            .iter()
            .zip(y)
            .map(|(x, y)| hint.project(&layout.path, *x, *y).lateral_m)
            .collect();
        let speed = trace.channel("speed_mps");
        // Speed where the CG crosses a gate (x grows along the course, so x stands in for
        // time); `None` when it never got there.
        let speed_at = |gate_x: f64| -> Option<f64> {
            let i = x.iter().position(|v| *v >= gate_x)?;
            Some(if i > 0 {
                interpolate(&x[i - 1..=i], &speed[i - 1..=i], gate_x)
            } else {
                speed[i]
            })
        };
        let mut metrics = vec![
            Metric::check(
                "cones hit",
                hits as f64,
                "cones",
                "0 (no cone under the car's outline)",
                hits == 0,
            ),
            Metric::check(
                "course completed",
                if completed { 1.0 } else { 0.0 },
                "1 = yes",
                "1 (the rear of the car passed the last gate; no spin, did not leave the course)",
                completed,
            ),
        ];
        if cones.min_clearance_m.is_finite() {
            metrics.push(Metric::info(
                "smallest cone clearance",
                cones.min_clearance_m,
                "m (negative: cone under the car)",
            ));
        }
        metrics.extend([
            Metric::info(
                "peak lateral error to the path",
                peak_abs(&lateral_error),
                "m",
            ),
            Metric::info(
                "peak sideslip",
                peak_abs(trace.channel("sideslip_rad")).to_degrees(),
                "deg",
            ),
            Metric::info(
                "peak yaw rate",
                peak_abs(trace.channel("yaw_rate_radps")).to_degrees(),
                "deg/s",
            ),
            Metric::info(
                "peak lateral acceleration",
                peak_abs(trace.channel("ay_mps2")),
                "m/s^2",
            ),
        ]);
        for (name, gate_x) in [
            ("speed at the first gate", layout.lanes[0].x_start_m),
            ("speed at the last gate", end_x),
        ] {
            if let Some(v) = speed_at(gate_x) {
                metrics.push(Metric::info(name, v * 3.6, "km/h"));
            }
        }
        metrics.push(Metric::info(
            "body width the gates are sized for",
            layout.body_width_m,
            "m",
        ));
        Report { metrics }
    }
}
