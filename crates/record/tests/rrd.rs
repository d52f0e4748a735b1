//! Writes recordings of a synthetic run and checks them with the Rerun CLI of the SDK's
//! version (`pip install rerun-sdk==0.36.3` puts `rerun` on PATH; `RERUN_CLI` may name the
//! executable instead). Without the CLI these tests fail: they do not skip.
#![cfg(feature = "rerun")]

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use yawlab_record::{write_rrd, BodyOutline, RecordError, ENTITY_PATHS, RERUN_VERSION};
use yawlab_sim::{
    ActuatorCommand, Cone, ControllerTelemetry, Course, Path as CoursePath, SampleExtras, Trace,
};
use yawlab_vehicle::{VehicleInput, VehicleOutputs};

const BODY: BodyOutline = BodyOutline {
    length_m: 4.5,
    width_m: 1.8,
};

/// A steady left turn: `n` samples every `dt_s`, at 20 m/s on a 40 m radius, with
/// plausible per-wheel values and a controller at work (telemetry and per-wheel torque
/// changes).
fn synthetic_trace(n: usize, dt_s: f64) -> Trace {
    turn_trace(n, dt_s, true)
}

/// The same turn on the passive car: every controller channel is 0.
fn passive_trace(n: usize, dt_s: f64) -> Trace {
    turn_trace(n, dt_s, false)
}

fn turn_trace(n: usize, dt_s: f64, controlled: bool) -> Trace {
    let (v, radius) = (20.0, 40.0);
    let r = v / radius;
    let mut trace = Trace::new();
    for i in 0..n {
        let t = i as f64 * dt_s;
        let yaw = r * t;
        let mut o = VehicleOutputs {
            time_s: t,
            x_m: radius * yaw.sin(),
            y_m: radius * (1.0 - yaw.cos()),
            yaw_rad: yaw,
            vx_mps: v,
            speed_mps: v,
            yaw_rate_radps: r * (1.0 - (-t).exp()),
            sideslip_rad: -0.01 * (t * 3.0).sin(),
            ay_mps2: v * r,
            road_wheel_angle_rad: 0.06,
            ..Default::default()
        };
        for w in 0..4 {
            let side = if w % 2 == 0 { 1.0 } else { -1.0 };
            o.wheels.fz_n[w] = 3500.0 - side * 600.0;
            o.wheels.fx_n[w] = 100.0 * (t + w as f64).sin();
            o.wheels.fy_n[w] = 2000.0 + side * 300.0;
            o.wheels.kappa[w] = 0.01 * (t * 2.0).cos();
            o.wheels.alpha_rad[w] = 0.03 + 0.002 * w as f64;
            o.wheels.drive_torque_nm[w] = if w < 2 { 150.0 } else { 0.0 };
            o.wheels.brake_torque_nm[w] = 0.0;
        }
        let input = VehicleInput {
            steering_wheel_angle_rad: 0.9 * (t * 0.5).sin(),
            ..Default::default()
        };
        let mut command = ActuatorCommand::default();
        let mut telemetry = ControllerTelemetry::default();
        if controlled {
            command.steer_addition_rad = -0.005;
            // A brake pulse on the rear left wheel, taken off the front drive.
            let brake = 300.0 * (t * 2.0).sin().max(0.0);
            command.brake_torque_delta_nm = [0.0, 0.0, brake, 0.0];
            command.drive_torque_delta_nm = [-0.2 * brake, -0.2 * brake, 0.0, 0.0];
            for w in 0..4 {
                o.wheels.drive_torque_nm[w] += command.drive_torque_delta_nm[w];
                o.wheels.brake_torque_nm[w] = -command.brake_torque_delta_nm[w];
            }
            telemetry = ControllerTelemetry {
                yaw_rate_reference_radps: 0.95 * r,
                sideslip_estimate_rad: -0.012 * (t * 3.0 - 0.1).sin(),
                mu_estimate: 0.9,
                deceleration_request_mps2: 0.5,
                yaw_moment_request_nm: 400.0 * (t * 2.0).sin(),
                yaw_moment_applied_nm: 0.8 * 400.0 * (t * 2.0).sin().max(0.0),
                solver_status: if i % 50 == 49 { 3.0 } else { 1.0 },
                solver_iterations: (5 + i % 7) as f64,
                solver_time_s: 20e-6,
            };
        }
        let extras = SampleExtras {
            yaw_rate_reference_radps: r,
            lateral_error_m: 0.1 * (t * 0.7).sin(),
            telemetry,
        };
        trace.push(&o, &input, &command, &extras);
    }
    trace
}

fn course() -> Course {
    Course {
        cones: (0..10)
            .flat_map(|i| {
                let x = 10.0 * i as f64;
                [Cone { x_m: x, y_m: -1.5 }, Cone { x_m: x, y_m: 1.5 }]
            })
            .collect(),
        boundaries: vec![
            vec![(0.0, -2.5), (100.0, -2.5)],
            vec![(0.0, 2.5), (100.0, 2.5)],
        ],
        path: Some(CoursePath::from_function(0.0, 100.0, 1.0, |x| {
            0.01 * x * x / 10.0
        })),
    }
}

fn out_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("yawlab-record");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The Rerun CLI: `RERUN_CLI`, else `rerun` on PATH, checked to be of the SDK's version.
fn rerun_cli() -> PathBuf {
    let install = format!("pip install rerun-sdk=={RERUN_VERSION}");
    let cli = match std::env::var_os("RERUN_CLI") {
        Some(p) => PathBuf::from(p),
        None => std::env::var_os("PATH")
            .and_then(|paths| {
                std::env::split_paths(&paths)
                    .map(|d| d.join("rerun"))
                    .find(|p| p.is_file())
            })
            .unwrap_or_else(|| {
                panic!("the Rerun CLI (`rerun`) is not on PATH: install it with `{install}`")
            }),
    };
    let out = cli_command(&cli)
        .arg("--version")
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run {}: {e}; install it with `{install}`",
                cli.display()
            )
        });
    let version = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && version.contains(&format!(" {RERUN_VERSION} ")),
        "{} is not the Rerun CLI {RERUN_VERSION} (it says {:?}, {}): install it with `{install}`",
        cli.display(),
        version.trim(),
        String::from_utf8_lossy(&out.stderr).trim(),
    );
    cli
}

fn cli_command(cli: &Path) -> Command {
    let mut c = Command::new(cli);
    // The CLI sends no usage analytics when CI is set (a machine here has no network anyway).
    c.env("CI", "1");
    c
}

/// Runs `rerun rrd <args> FILE`, asserts success and returns stdout and stderr.
fn rrd(cli: &Path, args: &[&str], file: &Path) -> String {
    let out = cli_command(cli)
        .arg("rrd")
        .args(args)
        .arg(file)
        .output()
        .expect("run the Rerun CLI");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success(),
        "`rerun rrd {}` failed on {}:\n{text}",
        args.join(" "),
        file.display()
    );
    text
}

#[test]
fn recording_verifies_and_lists_every_entity() {
    let cli = rerun_cli();
    let file = out_dir().join("synthetic.rrd");
    let trace = synthetic_trace(400, 1e-3 * 5.0);
    write_rrd(&file, "synthetic turn", &trace, &course(), BODY).unwrap();
    assert!(std::fs::metadata(&file).unwrap().len() > 0);

    rrd(&cli, &["verify"], &file);
    let stats = rrd(&cli, &["stats"], &file);
    let found = recording_entities(&stats);
    let expected: BTreeSet<String> = ENTITY_PATHS.iter().map(|e| format!("/{}", e.0)).collect();
    let missing: Vec<&String> = expected.difference(&found).collect();
    let extra: Vec<&String> = found.difference(&expected).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "entities missing: {missing:?}, not documented: {extra:?}\n`rrd stats` said:\n{stats}"
    );
    // What the controller did, beside the vehicle's own signals.
    let mut controller: Vec<String> = [
        "yaw_rate/measured_degps",
        "yaw_rate/reference_degps",
        "yaw_rate/controller_reference_degps",
        "sideslip/true_deg",
        "sideslip/estimate_deg",
        "yaw_moment/requested_nm",
        "yaw_moment/applied_nm",
        "controller/mu_estimate",
        "controller/deceleration_request_mps2",
        "controller/solver_status",
        "controller/solver_iterations",
        "controller/solver_time_ms",
    ]
    .iter()
    .map(|e| format!("/signals/{e}"))
    .collect();
    for w in ["fl", "fr", "rl", "rr"] {
        for q in [
            "drive_torque_nm",
            "brake_torque_nm",
            "drive_delta_nm",
            "brake_delta_nm",
        ] {
            controller.push(format!("/signals/wheels/{w}/{q}"));
        }
    }
    let absent: Vec<&String> = controller.iter().filter(|e| !found.contains(*e)).collect();
    assert!(absent.is_empty(), "missing {absent:?}\n{stats}");
    // The old single sideslip entity is gone (true and estimate share a plot now).
    assert!(!found.contains("/signals/sideslip_deg"), "{found:?}");
    // The recording's only timeline is the simulated time (the blueprint has its own).
    let indexes = section(&stats, "Num chunks per index");
    assert!(
        indexes.iter().any(|l| l.starts_with("time:")),
        "no `time` timeline:\n{stats}"
    );
}

/// The non-empty lines of a section of `rerun rrd stats` (a title, a dashed underline, then
/// lines up to an empty one).
fn section<'a>(stats: &'a str, title: &str) -> Vec<&'a str> {
    let mut lines = stats.lines().skip_while(|l| l.trim() != title).skip(2);
    let mut out = Vec::new();
    for l in lines.by_ref() {
        if l.trim().is_empty() {
            break;
        }
        out.push(l.trim());
    }
    assert!(
        !out.is_empty(),
        "no section {title:?} in `rrd stats`:\n{stats}"
    );
    out
}

/// The recording's entity paths in `rrd stats` ("Num chunks per entity"), without the
/// recording properties and the blueprint's entities.
fn recording_entities(stats: &str) -> BTreeSet<String> {
    section(stats, "Num chunks per entity")
        .into_iter()
        .filter_map(|l| l.rsplit_once(": ").map(|(path, _)| path.to_string()))
        .filter(|p| {
            !(p == "/__properties"
                || p == "/viewport"
                || p.starts_with("/view/")
                || p.starts_with("/container/"))
        })
        .collect()
}

/// The passive car (every controller channel 0) records the same entities.
#[test]
fn passive_car_recording_verifies_with_every_entity() {
    let cli = rerun_cli();
    let file = out_dir().join("passive.rrd");
    let trace = passive_trace(200, 0.01);
    for name in yawlab_sim::CONTROLLER_CHANNELS {
        assert!(trace.channel(name).iter().all(|&v| v == 0.0), "{name}");
    }
    write_rrd(&file, "passive turn", &trace, &course(), BODY).unwrap();
    rrd(&cli, &["verify"], &file);
    let stats = rrd(&cli, &["stats"], &file);
    let found = recording_entities(&stats);
    let expected: BTreeSet<String> = ENTITY_PATHS.iter().map(|e| format!("/{}", e.0)).collect();
    assert_eq!(found, expected, "`rrd stats` said:\n{stats}");
}

#[test]
fn course_entities_appear_only_when_the_course_has_them() {
    let cli = rerun_cli();
    let file = out_dir().join("no-course.rrd");
    write_rrd(
        &file,
        "no course",
        &synthetic_trace(50, 0.01),
        &Course::default(),
        BODY,
    )
    .unwrap();
    rrd(&cli, &["verify"], &file);
    let found = recording_entities(&rrd(&cli, &["stats"], &file));
    assert!(
        !found.iter().any(|p| p.starts_with("/world/course")),
        "{found:?}"
    );
    assert!(found.contains("/world/car/body"), "{found:?}");
    assert_eq!(found.len(), ENTITY_PATHS.len() - 3, "{found:?}");
}

#[test]
fn empty_trace_writes_the_course_only() {
    let cli = rerun_cli();
    let file = out_dir().join("empty.rrd");
    write_rrd(&file, "empty", &Trace::new(), &course(), BODY).unwrap();
    rrd(&cli, &["verify"], &file);
    let found = recording_entities(&rrd(&cli, &["stats"], &file));
    let expected: BTreeSet<String> = ["cones", "boundaries", "path"]
        .iter()
        .map(|e| format!("/world/course/{e}"))
        .collect();
    assert_eq!(found, expected);
}

/// A 10 s run at 1 kHz: the size stays moderate (it is printed for the record).
#[test]
fn ten_seconds_at_one_kilohertz_stays_small() {
    let cli = rerun_cli();
    let file = out_dir().join("10s-1kHz.rrd");
    let started = std::time::Instant::now();
    write_rrd(
        &file,
        "10 s at 1 kHz",
        &synthetic_trace(10_001, 1e-3),
        &course(),
        BODY,
    )
    .unwrap();
    let took = started.elapsed();
    let size = std::fs::metadata(&file).unwrap().len();
    eprintln!(
        "10 s at 1 kHz: {size} bytes ({:.2} MiB) written in {took:?}",
        size as f64 / 1048576.0
    );
    assert!(size < 12 * 1024 * 1024, "{size} bytes");
    rrd(&cli, &["verify"], &file);
}

#[test]
fn unwritable_path_and_bad_outline_are_errors() {
    let trace = synthetic_trace(10, 0.01);
    let file = out_dir().join("no-such-dir").join("x.rrd");
    let err = write_rrd(&file, "x", &trace, &course(), BODY).unwrap_err();
    assert!(
        matches!(
            err,
            RecordError::Rerun {
                action: "create",
                ..
            }
        ),
        "{err}"
    );
    let bad = BodyOutline {
        length_m: f64::NAN,
        width_m: 1.8,
    };
    let err = write_rrd(&out_dir().join("bad.rrd"), "x", &trace, &course(), bad).unwrap_err();
    assert!(matches!(err, RecordError::InvalidOutline { .. }), "{err}");
}
