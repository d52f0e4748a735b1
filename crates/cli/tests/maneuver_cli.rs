//! End-to-end tests of the `maneuver` binary: help, list, exit codes and messages, and the
//! files of a (short) run.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn maneuver(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_maneuver"))
        .args(args)
        .output()
        .expect("run the maneuver binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_no_panic(o: &Output) {
    let err = stderr(o);
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
}

/// A fresh folder of this test binary's temporary space.
fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("maneuver_cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Run and require success; the output folder.
fn run_ok(name: &str, args: &[&str]) -> (PathBuf, String) {
    let out = tmp(name).join("run");
    let mut full: Vec<&str> = args.to_vec();
    let out_str = out.to_str().unwrap().to_string();
    full.extend(["--out", &out_str]);
    let o = maneuver(&full);
    assert_no_panic(&o);
    assert!(
        o.status.success(),
        "maneuver {full:?} failed: {}",
        stderr(&o)
    );
    (out, stdout(&o))
}

fn summary_json(folder: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(folder.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json parses")
}

#[test]
fn help_mentions_the_options_and_their_units() {
    let o = maneuver(&["--help"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let help = stdout(&o);
    for needle in [
        "--controller",
        "--vehicle",
        "--tire",
        "--speed",
        "--mu",
        "--split-mu",
        "--mirror",
        "--duration",
        "--step",
        "--record-every",
        "--out",
        "--list",
        "km/h",
        "KM/H",
        "FILE.toml",
        "FILE.tir",
        "out/<MANEUVER>",
        "trace.csv",
        "summary.json",
        "Exit status",
    ] {
        assert!(help.contains(needle), "--help lacks {needle}:\n{help}");
    }
    // The short help too names the units.
    let short = stdout(&maneuver(&["-h"]));
    assert!(short.contains("km/h") && short.contains(", s,"), "{short}");
}

#[test]
fn no_argument_prints_the_usage_and_fails() {
    let o = maneuver(&[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("Usage"), "{}", stderr(&o));
}

#[test]
fn list_gives_every_maneuver_and_the_controllers() {
    let o = maneuver(&["--list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for (name, description) in yawlab_maneuvers::CATALOGUE {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("--list lacks {name}:\n{text}"));
        assert!(line.contains(description), "{line}");
    }
    assert!(
        text.lines()
            .any(|l| l.split_whitespace().next() == Some("none")),
        "{text}"
    );
    assert!(
        text.contains("seed_car") && text.contains("sedan"),
        "{text}"
    );
}

#[test]
fn an_unknown_maneuver_is_a_usage_error_listing_the_maneuvers() {
    let o = maneuver(&["lane_chnage"]);
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("unknown maneuver 'lane_chnage'"), "{err}");
    for name in yawlab_maneuvers::names() {
        assert!(err.contains(name), "the error does not list {name}:\n{err}");
    }
}

#[test]
fn an_unknown_controller_is_a_usage_error_listing_the_controllers() {
    let o = maneuver(&["seed_straight", "--controller", "esc9000"]);
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("unknown controller 'esc9000'"), "{err}");
    assert!(err.contains("none"), "{err}");
}

#[test]
fn an_unknown_vehicle_preset_is_a_usage_error_listing_the_presets() {
    let o = maneuver(&["seed_straight", "--vehicle", "seed_cra"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("seed_cra") && err.contains("seed_car, sedan"),
        "{err}"
    );
}

#[test]
fn bad_option_values_are_usage_errors() {
    for args in [
        ["seed_straight", "--speed", "-5"],
        ["seed_straight", "--mu", "-0.1"],
        ["seed_straight", "--split-mu", "0.3"],
        ["seed_straight", "--step", "0"],
    ] {
        let o = maneuver(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(args[1]), "{}", stderr(&o));
    }
}

#[test]
fn a_broken_vehicle_file_fails_naming_the_file_and_key() {
    let dir = tmp("broken_vehicle");
    let text = yawlab_vehicle::preset_toml("seed_car").unwrap();
    assert!(text.contains("mass_kg = 980.0"));
    let file = dir.join("negative_mass.toml");
    std::fs::write(&file, text.replace("mass_kg = 980.0", "mass_kg = -980.0")).unwrap();
    let out = dir.join("run");
    let o = maneuver(&[
        "seed_straight",
        "--vehicle",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("negative_mass.toml") && err.contains("mass.mass_kg"),
        "{err}"
    );
    assert!(!out.join("summary.json").exists());
}

#[test]
fn a_missing_vehicle_file_fails_naming_it() {
    let missing = tmp("missing_vehicle").join("no_such_car.toml");
    let o = maneuver(&["seed_straight", "--vehicle", missing.to_str().unwrap()]);
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("no_such_car.toml"), "{err}");
}

#[test]
fn a_bad_tire_file_fails_naming_it() {
    let dir = tmp("bad_tire");
    let file = dir.join("garbage.tir");
    std::fs::write(&file, "this is not a tire property file\n").unwrap();
    let o = maneuver(&["seed_straight", "--tire", file.to_str().unwrap()]);
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("garbage.tir"), "{}", stderr(&o));
}

#[test]
fn an_output_folder_that_cannot_be_made_fails_naming_it() {
    let dir = tmp("bad_out");
    let file = dir.join("a_file");
    std::fs::write(&file, "").unwrap();
    let out = file.join("sub");
    let o = maneuver(&[
        "seed_straight",
        "--duration",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("a_file"), "{}", stderr(&o));
}

#[test]
fn a_run_writes_the_trace_and_the_summary() {
    let (out, table) = run_ok("seed_straight", &["seed_straight", "--duration", "2"]);

    let csv = std::fs::read_to_string(out.join("trace.csv")).expect("trace.csv");
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("time_s,"), "{header}");
    let columns = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2001, "2 s at 1 ms, both ends");
    assert!(rows.iter().all(|r| r.split(',').count() == columns));
    let last_time: f64 = rows
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((last_time - 2.0).abs() < 1e-6, "{last_time}");

    let json = summary_json(&out);
    assert_eq!(json["maneuver"]["name"], "seed_straight");
    assert!(json["metrics"].is_array());
    assert_eq!(json["controller"]["name"], "none");
    assert_eq!(json["vehicle"]["spec"], "seed_car");
    assert_eq!(json["ending"], "completed");
    assert_eq!(json["trace"]["samples"], 2001);
    assert!(json["timing"]["simulated_s"].as_f64().unwrap() > 1.99);
    assert!(json["timing"]["controller"]["calls"].as_u64().unwrap() > 0);
    let files: Vec<&str> = json["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["file"].as_str().unwrap())
        .collect();
    if cfg!(feature = "rerun") {
        assert_eq!(files, ["trace.csv", "recording.rrd", "summary.json"]);
        // The recording opens in the Rerun CLI of the crate's version (CI installs it).
        let rrd = out.join("recording.rrd");
        let verify =
            std::process::Command::new(std::env::var("RERUN_CLI").unwrap_or("rerun".into()))
                .args(["rrd", "verify"])
                .arg(&rrd)
                .env("CI", "1")
                .output()
                .expect("the rerun CLI runs: pip install rerun-sdk==0.36.3");
        assert!(
            verify.status.success(),
            "rerun rrd verify: {}",
            String::from_utf8_lossy(&verify.stderr)
        );
    } else {
        assert_eq!(files, ["trace.csv", "summary.json"]);
    }

    for needle in [
        "seed_straight",
        "seed_car",
        "controller",
        "verdict",
        "ending",
        "completed",
        "rt factor",
        "ctrl calls",
        "trace.csv",
        "summary.json",
    ] {
        assert!(table.contains(needle), "the table lacks {needle}:\n{table}");
    }
    assert!(table.contains(out.to_str().unwrap()), "{table}");
}

#[test]
fn road_speed_direction_and_recording_options_are_taken() {
    let (out, _) = run_ok(
        "options",
        &[
            "seed_straight",
            "--duration",
            "0.2",
            "--mu",
            "0.3",
            "--mirror",
            "--speed",
            "50",
            "--record-every",
            "10",
        ],
    );
    let json = summary_json(&out);
    assert_eq!(json["options"]["mu"], 0.3);
    assert_eq!(json["options"]["mirrored"], true);
    assert_eq!(json["options"]["speed_kmh"], 50.0);
    assert_eq!(json["settings"]["record_every"], 10);
    assert_eq!(json["trace"]["samples"], 21);

    let (out, _) = run_ok(
        "split_mu",
        &[
            "seed_torque_split",
            "--duration",
            "0.1",
            "--split-mu",
            "1.0,0.2",
            "--step",
            "0.002",
            "--tire",
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../data/tir/mf_185_80R14.tir"
            ),
        ],
    );
    let json = summary_json(&out);
    assert_eq!(json["options"]["split_mu"], serde_json::json!([1.0, 0.2]));
    assert_eq!(json["settings"]["step_s"], 0.002);
    assert_eq!(json["vehicle"]["tire_override"], true);
    assert_eq!(json["trace"]["samples"], 51);
}

#[test]
fn the_default_folder_is_out_slash_the_maneuver() {
    let dir = tmp("default_folder");
    let o = Command::new(env!("CARGO_BIN_EXE_maneuver"))
        .args(["seed_straight", "--duration", "0.05"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("out/seed_straight/trace.csv").is_file());
    assert!(dir.join("out/seed_straight/summary.json").is_file());
    assert!(stdout(&o).contains("out/seed_straight/"), "{}", stdout(&o));
}

#[test]
fn controller_parameters_come_from_toml_and_bad_keys_are_named() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("controller_config");
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("none.toml");
    std::fs::write(&good, "controller = \"none\"\n").unwrap();
    let out = dir.join("out");
    let ok = maneuver(&[
        "seed_straight",
        "--duration",
        "0.2",
        "--controller-config",
        good.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "kp = 2.0\n").unwrap();
    let err = maneuver(&[
        "seed_straight",
        "--controller-config",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(err.status.code(), Some(1));
    let msg = String::from_utf8_lossy(&err.stderr);
    assert!(msg.contains("bad.toml") && msg.contains("'kp'"), "{msg}");
    let broken = dir.join("broken.toml");
    std::fs::write(&broken, "kp = = 2\n").unwrap();
    let err = maneuver(&[
        "seed_straight",
        "--controller-config",
        broken.to_str().unwrap(),
    ]);
    assert_eq!(err.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&err.stderr).contains("broken.toml"));
}

#[test]
fn list_describes_every_controller() {
    let o = maneuver(&["--list"]);
    let text = stdout(&o);
    for (name, description) in yawlab_controllers::CONTROLLERS {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("--list lacks {name}:\n{text}"));
        assert!(line.contains(description), "{line}");
    }
    assert!(text.contains("ev_awd"), "{text}");
}

#[test]
fn wrong_controller_parameters_are_refused_naming_the_key() {
    let dir = tmp("controller_parameters");
    for (controller, text, key) in [
        ("pid", "kq = 1.0", "kq"),
        ("pid", "kp = nan", "kp"),
        ("pid", "kp = -5.0", "kp"),
        ("lqr", "q_yaw_rate = 'high'", "q_yaw_rate"),
        ("mpc", "horizon = 1", "horizon"),
        ("mpc", "horizon = 500", "horizon"),
        ("mpc", "steering = 'guessed'", "steering"),
        ("mpc", "controller = 'pid'", "controller"),
    ] {
        let file = dir.join(format!("{key}.toml"));
        std::fs::write(&file, format!("{text}\n")).unwrap();
        let o = maneuver(&[
            "seed_straight",
            "--controller",
            controller,
            "--controller-config",
            file.to_str().unwrap(),
        ]);
        assert_no_panic(&o);
        assert_eq!(o.status.code(), Some(1), "{text}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains(&format!("{key}.toml")) && err.contains(key),
            "{text}: {err}"
        );
    }
}

#[test]
fn a_controller_run_reports_what_the_controller_did() {
    let config = tmp("mpc_config").join("mpc.toml");
    std::fs::write(&config, "horizon = 10\nq_yaw_rate = 300.0\n").unwrap();
    let (folder, table) = run_ok(
        "mpc_run",
        &[
            "sine_with_dwell",
            "--single",
            "--controller",
            "mpc",
            "--controller-config",
            config.to_str().unwrap(),
        ],
    );
    assert!(
        table.contains("QP solves") && table.contains("sensors"),
        "{table}"
    );
    let json = summary_json(&folder);
    let c = &json["controller"];
    assert_eq!(c["name"], "mpc");
    assert_eq!(c["sensors"], "production");
    assert_eq!(c["true_sideslip_given"], false);
    let stats = c["statistics"].as_array().unwrap();
    let stat = |name: &str| {
        stats
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("no {name}"))["value"]
            .as_f64()
            .unwrap()
    };
    assert!(stat("QP solves") > 10.0);
    assert_eq!(stat("QP solved"), stat("QP solves"));
    // The trace has the controller's channels.
    let header = std::fs::read_to_string(folder.join("trace.csv")).unwrap();
    let header = header.lines().next().unwrap();
    for channel in [
        "controller_yaw_rate_reference_radps",
        "controller_sideslip_estimate_rad",
        "yaw_moment_applied_nm",
        "solver_status",
        "brake_delta_fl_nm",
    ] {
        assert!(header.split(',').any(|c| c == channel), "{channel}");
    }
}

#[test]
fn ideal_sensors_give_the_true_sideslip_and_say_so() {
    let (folder, table) = run_ok(
        "ideal_sensors",
        &[
            "lane_change",
            "--controller",
            "pid",
            "--sensors",
            "ideal",
            "--duration",
            "2",
        ],
    );
    assert!(table.contains("true sideslip"), "{table}");
    let json = summary_json(&folder);
    assert_eq!(json["controller"]["sensors"], "ideal");
    assert_eq!(json["controller"]["true_sideslip_given"], true);
    let text = std::fs::read_to_string(folder.join("trace.csv")).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = rows.headers().unwrap().iter().map(String::from).collect();
    let truth = names.iter().position(|n| n == "sideslip_rad").unwrap();
    let estimate = names
        .iter()
        .position(|n| n == "controller_sideslip_estimate_rad")
        .unwrap();
    let speed = names.iter().position(|n| n == "speed_mps").unwrap();
    for row in rows.records().map(|r| r.unwrap()).skip(20) {
        let v = |i: usize| row[i].parse::<f64>().unwrap();
        if v(speed) > 5.0 {
            // Held between controller calls (100 Hz), so within a control period's change.
            assert!((v(estimate) - v(truth)).abs() < 2e-3, "{row:?}");
        }
    }
}

#[test]
fn a_paced_run_takes_its_simulated_time_and_reports_its_lateness() {
    // A 5 s step steer paced to real time (the software-in-the-loop mode).
    let started = std::time::Instant::now();
    let (out, text) = run_ok(
        "paced",
        &[
            "step_steer",
            "--duration",
            "5",
            "--realtime",
            "--controller",
            "pid",
        ],
    );
    let wall = started.elapsed().as_secs_f64();
    let s = summary_json(&out);
    let timing = &s["timing"];
    let simulated = timing["simulated_s"].as_f64().unwrap();
    assert!((simulated - 5.0).abs() < 1e-9, "{simulated}");
    // Paced, the run cannot be faster than the wall clock (the last step is released at
    // 4.999 s); the process's own wall time includes it.
    let run_wall = timing["wall_s"].as_f64().unwrap();
    assert!(run_wall >= 4.999 && wall >= run_wall, "{run_wall} {wall}");
    assert!(timing["realtime_factor"].as_f64().unwrap() <= 1.0003);
    let p = &timing["pacing"];
    assert_eq!(p["speed"].as_f64(), Some(1.0));
    assert_eq!(p["steps"].as_u64(), Some(5001), "{p}");
    let misses = p["deadline_misses"].as_u64().unwrap();
    let worst = p["worst_lateness_s"].as_f64().unwrap();
    assert!(misses <= 5001 && worst.is_finite() && worst >= 0.0, "{p}");
    assert_eq!(misses == 0, worst == 0.0, "{p}");
    assert!(p["worst_release_delay_s"].as_f64().unwrap() >= 0.0);
    assert!(text.contains("deadline misses"), "{text}");
    // Unpaced runs report no pacing; a bad speed is refused naming the option.
    let (fast, _) = run_ok("unpaced", &["step_steer", "--duration", "0.5"]);
    assert!(summary_json(&fast)["timing"].get("pacing").is_none());
    let o = maneuver(&["step_steer", "--realtime", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--realtime"), "{}", stderr(&o));
}
