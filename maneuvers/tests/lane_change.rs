//! ISO 3888-1 double lane change and ISO 3888-2 obstacle avoidance, closed loop.
//!
//! Invariants checked:
//! - the course follows the standard's figures for the car's body width b (lane widths
//!   1.1 b + 0.25, 1.2 b + 0.25, 1.3 b + 0.25; ISO 3888-2: b + 1 and at least 3 m; the
//!   side-lane offsets as documented in `lane_change`);
//! - the passive seed car passes ISO 3888-1 at 80 km/h on mu = 1 (no cone hit, run
//!   completed), the requirement of the issue;
//! - where it cannot (mu = 0.3 at 80 km/h, or 120 km/h) the run is reported as failing with
//!   cones hit (a result, not an error);
//! - the mirrored run is the mirror image of the unmirrored one (y -> -y, within 1e-6 m: the
//!   plant is left-right symmetric);
//! - a cone is hit exactly when it lies under the car's outline (a car driven through a
//!   cone hits it; a cone 1 cm beside the outline is not hit);
//! - ISO 3888-2 runs with the throttle released at the first gate and reports its metrics.

use yawlab_maneuvers::lane_change::{
    body_corners, cones_hit, outline_distance_m, LaneChange, LaneChangeSpec, Layout,
};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{run, Cone, Ending, Maneuver, Passive, Report, RunResult, RunSettings};
use yawlab_vehicle::{load_vehicle, Vehicle};

fn seed_car() -> Vehicle {
    load_vehicle("seed_car").expect("the seed car preset loads")
}

fn metric(report: &Report, name: &str) -> f64 {
    report
        .metrics
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no metric {name} in {report:?}"))
        .value
}

fn run_passive(vehicle: &Vehicle, maneuver: &LaneChange) -> RunResult {
    run(vehicle, maneuver, &mut Passive, &RunSettings::default())
}

fn summary(r: &RunResult) -> String {
    let metrics: Vec<String> = r
        .report
        .metrics
        .iter()
        .map(|m| format!("{} = {:.3} {}", m.name, m.value, m.unit))
        .collect();
    format!("{:?}; {}", r.ending, metrics.join("; "))
}

#[test]
fn iso_3888_1_course_is_sized_from_the_body_width() {
    let car = seed_car();
    let b = car.params().geometry.body_width_m;
    let m = LaneChange::iso_3888_1(&ManeuverOptions::default()).with_vehicle(&car);
    let layout = m.layout();
    let [l1, l3, l5] = layout.lanes;
    assert!((l1.width_m - (1.1 * b + 0.25)).abs() < 1e-12);
    assert!((l3.width_m - (1.2 * b + 0.25)).abs() < 1e-12);
    assert!((l5.width_m - (1.3 * b + 0.25)).abs() < 1e-12);
    // Sections 15, 30, 25, 25, 15 m from the first gate at x = 0.
    let gates = [
        l1.x_start_m,
        l1.x_end_m,
        l3.x_start_m,
        l3.x_end_m,
        l5.x_start_m,
        l5.x_end_m,
    ];
    assert_eq!(gates, [0.0, 15.0, 45.0, 70.0, 95.0, 110.0]);
    // 3.5 m between the centre lines of lanes 1 and 3 (to the left); lane 5 on lane 1's.
    assert!((l3.centre_y_m - l1.centre_y_m - 3.5).abs() < 1e-12);
    assert!((l5.centre_y_m - l1.centre_y_m).abs() < 1e-12);
    // Cones on both edges of every lane, at most 3 m apart, first and last gate included.
    for lane in layout.lanes {
        for edge in [-0.5, 0.5] {
            let y = lane.centre_y_m + edge * lane.width_m;
            let mut xs: Vec<f64> = layout
                .cones
                .iter()
                .filter(|c| (c.y_m - y).abs() < 1e-9 && c.x_m >= lane.x_start_m - 1e-9)
                .filter(|c| c.x_m <= lane.x_end_m + 1e-9)
                .map(|c| c.x_m)
                .collect();
            xs.sort_by(f64::total_cmp);
            assert!((xs[0] - lane.x_start_m).abs() < 1e-9);
            assert!((xs[xs.len() - 1] - lane.x_end_m).abs() < 1e-9);
            assert!(xs.windows(2).all(|w| w[1] - w[0] <= 3.0 + 1e-9));
        }
    }
    assert_eq!(layout.boundaries.len(), 6);
    // The reference path runs through the middle of every lane.
    for lane in layout.lanes {
        let mid = 0.5 * (lane.x_start_m + lane.x_end_m);
        let p = layout.path.project(mid, lane.centre_y_m);
        assert!(p.lateral_m.abs() < 1e-6, "{lane:?}: {}", p.lateral_m);
    }
    // Without a vehicle the course uses the default width; driver and verdict use the car's.
    let sedan = load_vehicle("sedan").unwrap();
    let default_width = LaneChange::iso_3888_1(&ManeuverOptions::default());
    let for_sedan = default_width.layout_for(&sedan);
    assert_eq!(for_sedan.body_width_m, sedan.params().geometry.body_width_m);
    assert_eq!(
        for_sedan,
        default_width.clone().with_vehicle(&sedan).layout().clone()
    );
}

#[test]
fn iso_3888_2_course_is_sized_from_the_body_width() {
    let car = seed_car();
    let b = car.params().geometry.body_width_m;
    let m = LaneChange::iso_3888_2(&ManeuverOptions::default()).with_vehicle(&car);
    let [l1, l3, l5] = m.layout().lanes;
    assert!((l1.width_m - (1.1 * b + 0.25)).abs() < 1e-12);
    assert!((l3.width_m - (b + 1.0)).abs() < 1e-12);
    assert!((l5.width_m - (1.3 * b + 0.25).max(3.0)).abs() < 1e-12);
    assert_eq!(
        [
            l1.x_end_m,
            l3.x_start_m,
            l3.x_end_m,
            l5.x_start_m,
            l5.x_end_m
        ],
        [12.0, 25.5, 36.5, 49.0, 61.0]
    );
    // A 1 m gap between lane 1's left edge and lane 3's right edge; lanes 1 and 5 share
    // their right edge.
    let gap = (l3.centre_y_m - 0.5 * l3.width_m) - (l1.centre_y_m + 0.5 * l1.width_m);
    assert!((gap - 1.0).abs() < 1e-12);
    let right = |l: yawlab_maneuvers::lane_change::Lane| l.centre_y_m - 0.5 * l.width_m;
    assert!((right(l5) - right(l1)).abs() < 1e-12);
}

#[test]
fn passive_seed_car_passes_iso_3888_1_at_80_kmh() {
    let car = seed_car();
    let m = LaneChange::iso_3888_1(&ManeuverOptions::default()).with_vehicle(&car);
    assert_eq!(m.speed_mps(), 80.0 / 3.6);
    let r = run_passive(&car, &m);
    let text = summary(&r);
    assert_eq!(r.ending, Ending::Finished, "{text}");
    assert_eq!(metric(&r.report, "cones hit"), 0.0, "{text}");
    assert_eq!(metric(&r.report, "course completed"), 1.0, "{text}");
    assert_eq!(r.report.passed(), Some(true), "{text}");
    // Some clearance left, and a real lane change (not a straight run past the cones).
    assert!(
        metric(&r.report, "smallest cone clearance") > 0.05,
        "{text}"
    );
    assert!(
        metric(&r.report, "peak lateral acceleration") > 5.0,
        "{text}"
    );
    // Throttle held (ISO 3888-1): the speed is held to the first gate, then the pedal; the
    // swerves' tire drag slows the car (80 to 76.3 km/h) and nothing drives it back up.
    let entry = metric(&r.report, "speed at the first gate");
    let exit = metric(&r.report, "speed at the last gate");
    assert!(
        (entry - 80.0).abs() < 0.5,
        "speed held to the first gate: {text}"
    );
    assert!(
        (74.0..79.0).contains(&exit),
        "pedal held, not the speed: {text}"
    );
}

#[test]
fn seed_car_fails_iso_3888_1_where_it_cannot_make_it() {
    let car = seed_car();
    for options in [
        ManeuverOptions {
            mu: Some(0.3),
            ..ManeuverOptions::default()
        },
        ManeuverOptions {
            speed_kmh: Some(120.0),
            ..ManeuverOptions::default()
        },
    ] {
        let m = LaneChange::iso_3888_1(&options).with_vehicle(&car);
        let r = run_passive(&car, &m);
        let text = summary(&r);
        assert_eq!(r.report.passed(), Some(false), "{options:?}: {text}");
        assert!(metric(&r.report, "cones hit") > 0.0, "{options:?}: {text}");
    }
}

#[test]
fn mirrored_run_mirrors_the_unmirrored_one() {
    let car = seed_car();
    let left = LaneChange::iso_3888_1(&ManeuverOptions::default()).with_vehicle(&car);
    let right = LaneChange::iso_3888_1(&ManeuverOptions {
        mirrored: true,
        ..ManeuverOptions::default()
    })
    .with_vehicle(&car);
    let (cl, cr) = (left.course(), right.course());
    assert_eq!(cl.cones.len(), cr.cones.len());
    for (a, b) in cl.cones.iter().zip(&cr.cones) {
        assert_eq!((a.x_m, -a.y_m), (b.x_m, b.y_m));
    }
    assert!(right.description().contains("right"));

    let (a, b) = (run_passive(&car, &left), run_passive(&car, &right));
    assert_eq!(a.ending, b.ending);
    assert_eq!(a.trace.len(), b.trace.len());
    let worst = |name: &str, sign: f64| {
        a.trace
            .channel(name)
            .iter()
            .zip(b.trace.channel(name))
            .map(|(p, q)| (p - sign * q).abs())
            .fold(0.0, f64::max)
    };
    assert!(
        worst("x_m", 1.0) < 1e-6,
        "x differs by {}",
        worst("x_m", 1.0)
    );
    assert!(
        worst("y_m", -1.0) < 1e-6,
        "y differs by {}",
        worst("y_m", -1.0)
    );
    assert!(worst("yaw_rad", -1.0) < 1e-6);
    for (ma, mb) in a.report.metrics.iter().zip(&b.report.metrics) {
        assert_eq!(ma.name, mb.name);
        assert!(
            (ma.value - mb.value).abs() < 1e-6,
            "{} {} {}",
            ma.name,
            ma.value,
            mb.value
        );
    }
}

#[test]
fn a_cone_is_hit_exactly_when_it_is_under_the_outline() {
    let (length, width) = (3.8, 1.66);
    // Driven straight along y = 0 from x = -10 to x = 10, sampled every 1 mm.
    let n = 20_001;
    let x: Vec<f64> = (0..n)
        .map(|i| -10.0 + 20.0 * i as f64 / (n - 1) as f64)
        .collect();
    let y = vec![0.0; n];
    let yaw = vec![0.0; n];
    let cones = [
        Cone { x_m: 0.0, y_m: 0.0 }, // straight through: hit
        Cone {
            x_m: 2.0,
            y_m: 0.5 * width - 0.01,
        }, // 1 cm inside the side: hit
        Cone {
            x_m: 4.0,
            y_m: 0.5 * width + 0.01,
        }, // 1 cm beside the side: no
        Cone {
            x_m: 10.0 + 0.5 * length + 0.01,
            y_m: 0.0,
        }, // 1 cm ahead at the end: no
        Cone {
            x_m: -6.0,
            y_m: -0.5 * width - 0.01,
        }, // 1 cm beside, right: no
    ];
    let check = cones_hit(&x, &y, &yaw, length, width, 0.0, &cones);
    assert_eq!(check.hit, [true, true, false, false, false]);
    assert_eq!(check.count(), 2);
    // Only two poses, 20 m apart: the cone between them is still found.
    let sparse = cones_hit(
        &[-10.0, 10.0],
        &[0.0, 0.0],
        &[0.0, 0.0],
        length,
        width,
        0.0,
        &cones[..1],
    );
    assert_eq!(sparse.hit, [true]);
    // A cone of 2 cm radius 1 cm beside the outline is touched.
    let wide = cones_hit(&x, &y, &yaw, length, width, 0.02, &cones[2..3]);
    assert_eq!(wide.hit, [true]);

    // Turned by the yaw angle: a car heading +y at the origin.
    let pose = (0.0, 0.0, std::f64::consts::FRAC_PI_2);
    let corners = body_corners(pose, length, width);
    let front_left = corners[0];
    assert!((front_left.0 + 0.5 * width).abs() < 1e-12);
    assert!((front_left.1 - 0.5 * length).abs() < 1e-12);
    // 1 cm diagonally beyond the front-left corner: outside by 1 cm.
    let d = std::f64::consts::FRAC_1_SQRT_2 * 0.01;
    let beyond = (front_left.0 - d, front_left.1 + d);
    assert!((outline_distance_m(pose, length, width, beyond) - 0.01).abs() < 1e-12);
    assert!(outline_distance_m(pose, length, width, (0.0, 0.0)) < 0.0);
    let corner_cones = [
        Cone {
            x_m: beyond.0,
            y_m: beyond.1,
        },
        Cone {
            x_m: front_left.0 + d,
            y_m: front_left.1 - d,
        },
    ];
    let check = cones_hit(&[0.0], &[0.0], &[pose.2], length, width, 0.0, &corner_cones);
    assert_eq!(check.hit, [false, true]);
}

#[test]
fn iso_3888_2_runs_and_reports() {
    let car = seed_car();
    let m = LaneChange::iso_3888_2(&ManeuverOptions::default()).with_vehicle(&car);
    assert_eq!(m.name(), "obstacle_avoidance");
    let r = run_passive(&car, &m);
    let text = summary(&r);
    for name in [
        "cones hit",
        "course completed",
        "smallest cone clearance",
        "peak lateral error to the path",
        "peak sideslip",
        "peak yaw rate",
        "peak lateral acceleration",
        "speed at the first gate",
    ] {
        assert!(metric(&r.report, name).is_finite(), "{name}: {text}");
    }
    assert!(r.report.passed().is_some(), "{text}");
    // Throttle released when the CG reaches the first gate (x = 0): the (lagged) drive
    // torque is gone a few motor time constants later.
    let (x, t) = (r.trace.channel("x_m"), r.trace.time());
    let release = t[x
        .iter()
        .position(|v| *v >= 0.0)
        .expect("reached the first gate")];
    let before = x.iter().position(|v| *v >= -5.0).unwrap();
    let after = t.iter().position(|v| *v > release + 0.3).unwrap();
    for wheel in ["rl", "rr"] {
        let drive = r.trace.channel(&format!("drive_torque_{wheel}_nm"));
        assert!(
            drive[before] > 1.0,
            "{wheel}: holding speed before the gate"
        );
        assert!(drive[after..].iter().all(|d| d.abs() < 1.0), "{wheel}");
    }

    // At a lower speed it completes the course, coasting.
    let slow = LaneChange::iso_3888_2(&ManeuverOptions {
        speed_kmh: Some(50.0),
        ..ManeuverOptions::default()
    })
    .with_vehicle(&car);
    let r = run_passive(&car, &slow);
    let text = summary(&r);
    assert_eq!(metric(&r.report, "course completed"), 1.0, "{text}");
    let (entry, exit) = (
        metric(&r.report, "speed at the first gate"),
        metric(&r.report, "speed at the last gate"),
    );
    assert!(exit < entry - 1.0, "coasting: {text}");
}

#[test]
fn leaving_the_course_ends_the_run() {
    let car = seed_car();
    // No grip to speak of: the car slides straight on and leaves the course.
    let m = LaneChange::iso_3888_1(&ManeuverOptions {
        mu: Some(0.1),
        ..ManeuverOptions::default()
    })
    .with_vehicle(&car);
    let r = run_passive(&car, &m);
    assert_eq!(r.ending, Ending::LeftCourse, "{}", summary(&r));
    assert_eq!(metric(&r.report, "course completed"), 0.0);
    assert_eq!(r.report.passed(), Some(false));
}

#[test]
fn spec_changes_move_the_course() {
    let mut spec = LaneChangeSpec::iso_3888_1();
    spec.side_lane.distance_m = 4.0;
    let layout = Layout::new(&spec, 1.8, -1.0);
    assert!((layout.lanes[1].centre_y_m + 4.0).abs() < 1e-12);
    assert_eq!(layout.body_width_m, 1.8);
}

#[test]
fn iso_3888_2_finds_the_highest_entry_speed_with_no_cone_hit() {
    // ISO 3888-2's result is a speed: runs at rising entry speeds (2 km/h steps) until the
    // first failure after a pass. The passive seed car with this driver clears the course
    // up to the mid-50s km/h (see the measurements in the module doc of lane_change).
    let vehicle = yawlab_vehicle::load_vehicle("seed_car").unwrap();
    let m = LaneChange::iso_3888_2(&ManeuverOptions::default()).with_vehicle(&vehicle);
    let settings = yawlab_sim::RunSettings::default();
    let search = m.speed_search(&vehicle, &mut yawlab_sim::Passive, &settings);
    let best = search.highest_passing_kmh.expect("passes at 40 km/h");
    assert!(
        (50.0..=64.0).contains(&best),
        "highest passing speed {best} km/h"
    );
    let (last_kmh, last_passed, last_cones) = *search.runs.last().unwrap();
    assert!(!last_passed && last_cones >= 1.0 && (last_kmh - best - 2.0).abs() < 1e-9);
    assert!(search.runs.iter().take_while(|r| r.0 <= best).all(|r| r.1));
    // As the maneuver's series: fails when asked for 80 km/h, passes when asked for 50.
    use yawlab_sim::Maneuver;
    let report = m
        .series_report(&vehicle, &mut yawlab_sim::Passive, &settings)
        .unwrap();
    assert_eq!(report.passed(), Some(false));
    let slow = LaneChange::iso_3888_2(&ManeuverOptions {
        speed_kmh: Some(50.0),
        ..ManeuverOptions::default()
    })
    .with_vehicle(&vehicle);
    let report = slow
        .series_report(&vehicle, &mut yawlab_sim::Passive, &settings)
        .unwrap();
    assert_eq!(report.passed(), Some(true));
    // ISO 3888-1 has no series.
    let dlc = LaneChange::iso_3888_1(&ManeuverOptions::default());
    assert!(dlc
        .series_report(&vehicle, &mut yawlab_sim::Passive, &settings)
        .is_none());
}
