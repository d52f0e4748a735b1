//! ISO 14512 split-mu braking on the passive car (no controller), both presets, 1 ms step.
//!
//! Invariants:
//! - On a uniform mu 1.0 road the car stops straight: a left-right symmetric plant on a
//!   symmetric road with symmetric brake torques makes no yaw (|heading change| < 0.1 deg,
//!   |lateral deviation| < 1 cm; measured exactly 0). Below the road's limit (0.5 g and the
//!   default 0.8 g; the tires' peak is above 1 g) no wheel locks, the mean deceleration
//!   (speed lost from the brake start to the stop over the time it took) is within 10 % of
//!   the requested one (measured -3.2 ... +0.5 %; the brake build-up takes from it,
//!   rolling resistance and drag add to it), the mean fully developed deceleration within
//!   10 % too (+1.0 ... +3.2 %), and the stopping distance within 10 % of
//!   `v0^2 / (2 a_mean)` with the measured mean (+1.5 ... +3.6 %: the deceleration is not
//!   constant). At 0.8 g from 99.6 km/h: seed car 52.0 m in 3.58 s, sedan 51.8 m in
//!   3.55 s.
//! - On split mu (1.0 left / 0.2 right, 0.8 g) the brakes pull harder on the left: while the
//!   car is still nearly straight, the longitudinal tire forces make a positive (leftward)
//!   yaw moment `sum(-y_i F_x,i)` (measured mean 1730 N*m seed car, 3360 N*m sedan, 0.05-0.3 s
//!   after the brake start) and the car yaws left: positive yaw rate and heading change,
//!   moving left, by more than 5 deg within 2 s. The low-side wheels lock, the front one
//!   first (0.26 / 0.24 s after the brake start, the rear 0.56 / 0.47 s), while the
//!   high-side ones still roll. The passive car then spins (measured: ends as spun 1.34 s /
//!   1.62 s after the brake start, heading change 62.4 / 60.8 deg, yaw-rate peak 132 / 88
//!   deg/s), so it fails yawlab's limits. At 0.3 g the seed car does not spin but runs off
//!   the course (7 m) with a heading change of 12 deg.
//! - The mirrored run (sides swapped) is the mirror image: yaw rate (sample by sample),
//!   heading, lateral deviation and sideslip negated, the rest equal, within 1e-6 relative
//!   (measured: exact).
//!
//! The key numbers are printed (`cargo test -p yawlab-maneuvers --test split_mu_braking --
//! --nocapture`).

use yawlab_maneuvers::split_mu_braking::{BrakingResult, SplitMuBraking, DEFAULT_SPEED_KMH};
use yawlab_maneuvers::{build, ManeuverOptions};
use yawlab_sim::{run, Ending, Maneuver, Passive, RunResult, RunSettings, Trace};
use yawlab_vehicle::{load_vehicle, Friction, Road, Vehicle, GRAVITY_MPS2};

const PRESETS: [&str; 2] = ["seed_car", "sedan"];
const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

fn braking_run(vehicle: &Vehicle, m: &SplitMuBraking) -> (RunResult, BrakingResult) {
    let result = run(vehicle, m, &mut Passive, &RunSettings::default());
    let braking = m
        .result(&result.trace)
        .expect("the run reaches the brake start");
    (result, braking)
}

fn metric(result: &RunResult, name: &str) -> f64 {
    result
        .report
        .metrics
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no metric {name}: {:?}", result.report))
        .value
}

/// First time each wheel's spin falls below 0.01 rad/s, s (`None`: it never locks).
fn lock_times(trace: &Trace) -> [Option<f64>; 4] {
    let t = trace.time();
    WHEELS.map(|w| {
        let spin = trace.channel(&format!("wheel_speed_{w}_radps"));
        spin.iter().position(|s| s.abs() < 0.01).map(|i| t[i])
    })
}

fn show(name: &str, label: &str, result: &RunResult, r: &BrakingResult) {
    let locks = lock_times(&result.trace).map(|l| l.map_or("-".to_string(), |t| format!("{t:.3}")));
    eprintln!(
        "{name} {label}: ending {:?}, v0 {:.2} km/h, yaw-rate peak {:.2} deg/s, heading change \
         2 s after brake start {:.3} deg, at stop {:.3} deg, lateral deviation {:.4} m, \
         stopping distance {:.2} m, time to stop {:.3} s, mean deceleration {:.3} m/s^2, MFDD \
         {:.3} m/s^2, sideslip peak {:.2} deg, wheels locked at (fl, fr, rl, rr) {locks:?} s",
        result.ending,
        r.brake_speed_mps * 3.6,
        r.yaw_rate_peak_radps.to_degrees(),
        r.heading_change_window_rad.to_degrees(),
        r.heading_change_stop_rad.to_degrees(),
        r.lateral_deviation_m,
        r.stopping_distance_m,
        r.time_to_stop_s,
        r.mean_deceleration_mps2,
        r.mfdd_mps2,
        r.sideslip_peak_rad.to_degrees(),
    );
}

#[test]
fn on_a_uniform_road_the_car_stops_straight_at_the_requested_deceleration() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        for z in [0.5, 0.8] {
            let mut m = SplitMuBraking::new(&ManeuverOptions {
                mu: Some(1.0),
                ..ManeuverOptions::default()
            });
            m.target_deceleration_mps2 = z * GRAVITY_MPS2;
            assert_eq!(m.road(), Road::uniform(1.0));
            let (result, r) = braking_run(&vehicle, &m);
            show(name, &format!("uniform mu 1.0, {z} g"), &result, &r);
            assert_eq!(result.ending, Ending::Finished, "{name}: it stops");
            assert!(r.stopped && r.brake_speed_mps > 0.98 * m.speed_mps);
            assert!(r.heading_change_stop_rad.to_degrees().abs() < 0.1, "{name}");
            assert!(
                r.heading_change_window_rad.to_degrees().abs() < 0.1,
                "{name}"
            );
            assert!(r.lateral_deviation_m.abs() < 0.01, "{name}");
            assert_eq!(
                r.locked, [false; 4],
                "{name}: below the limit no wheel locks"
            );
            let a = r.mean_deceleration_mps2;
            let target = m.target_deceleration_mps2;
            assert!(
                (a / target - 1.0).abs() < 0.10,
                "{name} {z} g: mean deceleration {a} for {target}"
            );
            let v0 = r.brake_speed_mps;
            let ideal = v0 * v0 / (2.0 * a);
            assert!(
                (r.stopping_distance_m / ideal - 1.0).abs() < 0.10,
                "{name} {z} g: stopping distance {} for v0^2 / (2 a) = {ideal}",
                r.stopping_distance_m
            );
            assert!(
                (r.mfdd_mps2 / target - 1.0).abs() < 0.10,
                "{name}: {}",
                r.mfdd_mps2
            );
            assert_eq!(result.report.passed(), Some(true), "{:?}", result.report);
            assert_eq!(metric(&result, "stopping distance"), r.stopping_distance_m);
        }
    }
}

#[test]
fn on_split_mu_the_passive_car_yaws_toward_the_high_friction_side() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let m = SplitMuBraking::new(&ManeuverOptions::default());
        assert_eq!(m.road(), Road::split_mu(1.0, 0.2));
        let (result, r) = braking_run(&vehicle, &m);
        show(name, "split mu 1.0 / 0.2", &result, &r);
        let trace = &result.trace;
        let t = trace.time();

        // The wheels straddle the split line: left on mu 1.0, right on mu 0.2.
        for (w, mu) in WHEELS.iter().zip([1.0, 0.2, 1.0, 0.2]) {
            assert_eq!(trace.channel(&format!("mu_{w}"))[0], mu, "{name} {w}");
        }
        // Physics: while the car is still nearly straight (0.05-0.3 s after the brake start,
        // from when the brake torques reach the road), the harder-braking left side makes a
        // positive yaw moment sum(-y_i Fx_i) (steering 0, so the wheel and body axes agree)
        // and the yaw rate grows positive.
        let positions = vehicle.wheel_positions_m();
        let from = t.partition_point(|v| *v < m.brake_start_s + 0.05);
        let to = t.partition_point(|v| *v < m.brake_start_s + 0.3);
        let fx = WHEELS.map(|w| trace.channel(&format!("fx_{w}_n")));
        let mut moment_sum = 0.0;
        for (i, ti) in t.iter().enumerate().take(to).skip(from) {
            let moment: f64 = fx.iter().zip(positions).map(|(f, (_, y))| -y * f[i]).sum();
            assert!(moment > 0.0, "{name} t = {ti}: braking yaw moment {moment}");
            moment_sum += moment;
        }
        let yaw_rate = trace.channel("yaw_rate_radps");
        eprintln!(
            "{name} split: mean braking yaw moment {:.0} N*m over {:.2}-{:.2} s, yaw rate {:.2} deg/s at {:.2} s",
            moment_sum / (to - from) as f64,
            t[from],
            t[to],
            yaw_rate[to].to_degrees(),
            t[to]
        );
        assert!(yaw_rate[to] > 0.0, "{name}");
        // It yaws left by several degrees and moves left.
        assert!(r.yaw_rate_peak_radps > 0.0, "{name}");
        assert!(
            r.heading_change_window_rad.to_degrees() > 5.0,
            "{name}: heading change {}",
            r.heading_change_window_rad.to_degrees()
        );
        assert!(
            r.heading_change_stop_rad > 0.0 && r.lateral_deviation_m > 0.0,
            "{name}"
        );
        // The low side locks, the front wheel first, while the high side still rolls.
        let locks = lock_times(trace);
        let (fr, rr) = (locks[1].expect("fr locks"), locks[3].expect("rr locks"));
        assert!(fr < rr, "{name}: {locks:?}");
        for high in [locks[0], locks[2]] {
            assert!(!matches!(high, Some(t) if t <= rr), "{name}: {locks:?}");
        }
        // The passive car fails yawlab's limits.
        assert_eq!(result.report.passed(), Some(false), "{name}");
        assert_eq!(
            metric(&result, "heading change 2 s after brake start"),
            r.heading_change_window_rad.to_degrees()
        );
    }
}

#[test]
fn the_mirrored_run_is_the_mirror_image() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let left = SplitMuBraking::new(&ManeuverOptions::default());
        let right = SplitMuBraking::new(&ManeuverOptions {
            mirrored: true,
            ..ManeuverOptions::default()
        });
        assert_eq!(right.road(), Road::split_mu(0.2, 1.0));
        assert_eq!(right.side(), -1.0);
        let (a_run, a) = braking_run(&vehicle, &left);
        let (b_run, b) = braking_run(&vehicle, &right);
        show(name, "split mu mirrored", &b_run, &b);
        assert_eq!(a_run.ending, b_run.ending, "{name}");
        let close = |x: f64, y: f64, what: &str| {
            assert!(
                (x - y).abs() <= 1e-6 * x.abs().max(y.abs()).max(1e-12),
                "{name} {what}: {x} vs {y}"
            );
        };
        close(
            a.yaw_rate_peak_radps,
            -b.yaw_rate_peak_radps,
            "yaw-rate peak",
        );
        close(
            a.heading_change_window_rad,
            -b.heading_change_window_rad,
            "heading 2 s",
        );
        close(
            a.heading_change_stop_rad,
            -b.heading_change_stop_rad,
            "heading at stop",
        );
        close(
            a.lateral_deviation_m,
            -b.lateral_deviation_m,
            "lateral deviation",
        );
        close(a.sideslip_peak_rad, -b.sideslip_peak_rad, "sideslip peak");
        close(
            a.stopping_distance_m,
            b.stopping_distance_m,
            "stopping distance",
        );
        close(a.time_to_stop_s, b.time_to_stop_s, "time to stop");
        close(
            a.mean_deceleration_mps2,
            b.mean_deceleration_mps2,
            "mean deceleration",
        );
        // Sample by sample too.
        let (ra, rb) = (
            a_run.trace.channel("yaw_rate_radps"),
            b_run.trace.channel("yaw_rate_radps"),
        );
        assert_eq!(ra.len(), rb.len());
        let scale = a.yaw_rate_peak_radps.abs();
        for (x, y) in ra.iter().zip(rb) {
            assert!((x + y).abs() <= 1e-6 * scale, "{name}: yaw rate {x} vs {y}");
        }
        // The report's signed metrics are negated, the rest equal.
        for (ma, mb) in a_run.report.metrics.iter().zip(&b_run.report.metrics) {
            assert_eq!(ma.name, mb.name);
            assert_eq!(ma.pass, mb.pass, "{name} {}", ma.name);
            let signed = ["yaw-rate", "heading", "lateral", "sideslip"]
                .iter()
                .any(|s| ma.name.starts_with(s));
            if ma.value.is_finite() {
                close(
                    ma.value,
                    if signed { -mb.value } else { mb.value },
                    &ma.name,
                );
            }
        }
    }
}

#[test]
fn options_set_the_road_speed_and_end() {
    let default = SplitMuBraking::new(&ManeuverOptions::default());
    assert_eq!(default.speed_mps, DEFAULT_SPEED_KMH / 3.6);
    assert_eq!(default.start().speed_mps, 100.0 / 3.6);
    assert_eq!((default.start().y_m, default.start().yaw_rad), (0.0, 0.0));
    assert_eq!(default.duration_s(), 8.0);
    assert_eq!((default.brake_start_s, default.brake_ramp_s), (0.5, 0.2));
    assert!((default.target_deceleration_mps2 - 0.8 * GRAVITY_MPS2).abs() < 1e-12);
    let d = default.description();
    assert!(d.contains("ISO 14512") && d.contains("100 km/h"), "{d}");
    assert!(d.contains("split mu 1 left / 0.2 right"), "{d}");

    // split_mu overrides, mirrored swaps it (as for every maneuver); mu alone is uniform.
    let split = |l, r, mirrored| {
        SplitMuBraking::new(&ManeuverOptions {
            split_mu: Some((l, r)),
            mirrored,
            ..ManeuverOptions::default()
        })
        .road()
    };
    assert_eq!(split(0.9, 0.1, false), Road::split_mu(0.9, 0.1));
    assert_eq!(split(0.9, 0.1, true), Road::split_mu(0.1, 0.9));
    let uniform = SplitMuBraking::new(&ManeuverOptions {
        mu: Some(0.5),
        speed_kmh: Some(60.0),
        duration_s: Some(5.0),
        ..ManeuverOptions::default()
    });
    assert!(matches!(uniform.road().friction, Friction::Uniform { mu } if mu == 0.5));
    assert_eq!(uniform.start().speed_mps, 60.0 / 3.6);
    assert_eq!(uniform.duration_s(), 5.0);

    // The catalogue builds it.
    let built = build("split_mu_braking", &ManeuverOptions::default()).unwrap();
    assert_eq!(built.name(), "split_mu_braking");
    assert_eq!(built.road(), default.road());
    assert!(yawlab_maneuvers::names().contains(&"split_mu_braking"));

    // The brake request: the front share of the ideal distribution, within the brakes.
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let p = vehicle.params();
        let t = default.brake_torques_nm(&vehicle);
        assert_eq!((t[0], t[2]), (t[1], t[3]), "{name}: the same on both sides");
        assert!(t[0] <= p.brakes.max_torque_front_nm && t[2] <= p.brakes.max_torque_rear_nm);
        let share = default.front_share(&vehicle);
        assert!((t[0] / (t[0] + t[2]) - share).abs() < 1e-12, "{name}");
        let g = &p.geometry;
        let ideal = (g.cg_to_rear_axle_m + 0.8 * g.cg_height_m) / g.wheelbase_m;
        assert!((share - ideal).abs() < 1e-12, "{name}: {share} vs {ideal}");
        // A request beyond the brakes is clamped to them.
        let mut hard = default.clone();
        hard.target_deceleration_mps2 = 5.0 * GRAVITY_MPS2;
        hard.brake_front_share = Some(0.6);
        let t = hard.brake_torques_nm(&vehicle);
        assert_eq!(t[0], p.brakes.max_torque_front_nm, "{name}");
        assert_eq!(t[2], p.brakes.max_torque_rear_nm, "{name}");
        eprintln!(
            "{name}: front share {share:.3}, full request {:.0} N*m front / {:.0} N*m rear per wheel",
            default.brake_torques_nm(&vehicle)[0],
            default.brake_torques_nm(&vehicle)[2]
        );
    }
}

#[test]
fn a_run_that_does_not_stop_fails_the_completion_check() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let m = SplitMuBraking::new(&ManeuverOptions {
        mu: Some(1.0),
        duration_s: Some(1.5),
        ..ManeuverOptions::default()
    });
    let (result, r) = braking_run(&vehicle, &m);
    assert_eq!(result.ending, Ending::Completed);
    assert!(!r.stopped);
    let completed = result
        .report
        .metrics
        .iter()
        .find(|m| m.name == "run completed")
        .expect("a completion check");
    assert_eq!(completed.pass, Some(false));
    assert_eq!(result.report.passed(), Some(false));
    // A run that ends before the brake start has nothing else to report.
    let short = SplitMuBraking::new(&ManeuverOptions {
        duration_s: Some(0.2),
        ..ManeuverOptions::default()
    });
    let result = run(&vehicle, &short, &mut Passive, &RunSettings::default());
    assert_eq!(result.report.metrics.len(), 1);
    assert_eq!(result.report.passed(), Some(false));
}

#[test]
fn a_car_that_runs_off_the_course_ends_as_left_course() {
    // At 0.3 g the seed car's low-side wheels still lock, but it does not spin: it yaws
    // left and runs off sideways before it stops.
    let vehicle = load_vehicle("seed_car").unwrap();
    let mut m = SplitMuBraking::new(&ManeuverOptions::default());
    m.target_deceleration_mps2 = 0.3 * GRAVITY_MPS2;
    let (result, r) = braking_run(&vehicle, &m);
    show("seed_car", "split mu, 0.3 g", &result, &r);
    assert_eq!(result.ending, Ending::LeftCourse);
    assert!(r.lateral_deviation_m > m.leave_course_m && !r.stopped);
    assert!(r.heading_change_window_rad > 0.0);
    assert!(result
        .report
        .metrics
        .iter()
        .any(|m| m.name == "run completed" && m.pass == Some(false)));
}
