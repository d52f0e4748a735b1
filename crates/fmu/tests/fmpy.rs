//! The plant FMU as an importer sees it, checked with FMPy (`pip install fmpy==0.3.32`;
//! `YAWLAB_PYTHON` may name the Python that has it): the exported FMU validates, replays a
//! closed-loop run's trace, refuses bad calls with FMI error statuses and logged reasons,
//! and restores saved states; for FMI 2.0 and FMI 3.0.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::RunSettings;

const FMPY_VERSION: &str = "0.3.32";

fn python() -> String {
    std::env::var("YAWLAB_PYTHON").unwrap_or_else(|_| "python3".into())
}

fn out_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("yawlab-fmu");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A closed-loop lane change of the sedan with the yaw-rate PID (so the brake commands
/// move), every plant step recorded, as CSV.
fn trace_csv() -> PathBuf {
    let vehicle = yawlab_vehicle::load_vehicle("sedan").unwrap();
    let maneuver = yawlab_maneuvers::build("lane_change", &ManeuverOptions::default()).unwrap();
    let mut pid = yawlab_controllers::build("pid", &vehicle, &toml::Table::new()).unwrap();
    let run = yawlab_sim::run(
        &vehicle,
        maneuver.as_ref(),
        pid.as_mut(),
        &RunSettings::default(),
    );
    let brake = run.trace.channel("brake_command_fl_nm");
    assert!(
        brake.iter().any(|b| *b > 10.0),
        "the PID brakes in this run"
    );
    let path = out_dir().join("lane_change_pid.csv");
    run.trace
        .write_csv(std::fs::File::create(&path).unwrap())
        .unwrap();
    path
}

fn export(fmi: &str) -> PathBuf {
    let out = out_dir().join(format!("sedan_fmi{fmi}.fmu"));
    let o = Command::new(env!("CARGO_BIN_EXE_fmu"))
        .args(["export", "--vehicle", "sedan", "--fmi", fmi, "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("mid-size sedan"));
    out
}

fn check(fmu: &Path, trace: &Path) -> Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fmpy_check.py");
    let install = format!("pip install fmpy=={FMPY_VERSION}");
    let o = Command::new(python())
        .arg(&script)
        .arg(fmu)
        .arg(trace)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}; FMPy: `{install}`", python()));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        !stderr.contains("No module named 'fmpy'"),
        "FMPy is not installed for {}: `{install}`",
        python()
    );
    assert!(o.status.success(), "{stderr}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    serde_json::from_str(stdout.lines().last().unwrap_or_default())
        .unwrap_or_else(|e| panic!("{e}: {stdout}\n{stderr}"))
}

fn checked_version(fmi: &str, trace: &Path) {
    let report = check(&export(fmi), trace);
    assert_eq!(report["fmi_version"], format!("{fmi}.0"));
    assert_eq!(report["problems"], Value::Array(vec![]), "{report}");
    // At the plant's step the FMU is the plant: the trace again, to rounding.
    for (channel, diff) in report["replay"]["1 ms"].as_object().unwrap() {
        let diff = diff.as_f64().unwrap();
        assert!(diff <= 1e-9, "FMI {fmi}, 1 ms: {channel} differs by {diff}");
    }
    // At 10 ms the controller's commands are held as the harness holds them (the PID runs
    // at 100 Hz), but so are the driver's steering and drive torque, which the harness
    // changes every 1 ms: close, not equal (measured: x 0.10 m, y 0.05 m, yaw rate 0.019
    // rad/s over the 8 s lane change).
    let held = &report["replay"]["10 ms"];
    println!("FMI {fmi}, 10 ms, inputs held: {held}");
    for (channel, bound) in [("x_m", 0.3), ("y_m", 0.15), ("yaw_rate_radps", 0.05)] {
        let diff = held[channel].as_f64().unwrap();
        assert!(
            diff > 1e-6 && diff < bound,
            "FMI {fmi}, 10 ms: {channel} differs by {diff}"
        );
    }
    let e = &report["errors"];
    const ERROR: i64 = 3;
    for call in [
        "mu_left=-1",
        "initial_speed_mps=nan",
        "set output x_m",
        "mu_left after initialization",
        "brake_command_fl_nm=-5",
        "steering_wheel_angle_rad=inf",
        "step 1.5 ms",
        "step from 3 s at 0 s",
    ] {
        assert_eq!(e[call].as_i64(), Some(ERROR), "FMI {fmi}: {call}: {e}");
    }
    let log = e["log"].as_str().unwrap();
    for reason in [
        "mu_left = -1 is outside [0, 2]",
        "initial_speed_mps = NaN is outside",
        "x_m (value reference 200) is an output",
        "parameter mu_left is fixed",
        "brake_command_fl_nm = -5 is outside [0, 100000] N.m",
        "steering_wheel_angle_rad = inf is outside",
        "not a whole number of the plant's 0.001 s steps",
        "the communication point 3 s is not the FMU's time 0 s",
    ] {
        assert!(
            log.contains(reason),
            "FMI {fmi}: no {reason:?} in the log:\n{log}"
        );
    }
    let speed = e["speed after 0.5 s"].as_f64().unwrap();
    assert!(speed > 19.0 && speed < 20.0, "{speed}");
    let state = &e["state"];
    assert_eq!(state["same in memory"], Value::Bool(true), "{state}");
    assert_eq!(state["same serialized"], Value::Bool(true), "{state}");
}

#[test]
fn fmi2_and_fmi3_fmus_replay_a_closed_loop_run_and_refuse_bad_calls() {
    let trace = trace_csv();
    checked_version("2", &trace);
    checked_version("3", &trace);
}
