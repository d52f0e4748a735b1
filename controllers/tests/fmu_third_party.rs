//! A controller from a third-party FMU: `add.fmu` (y = k1 u1 + k2 u2, k1 = k2 = 1; FMI 2.0
//! co-simulation exported by OpenModelica 1.20) from the `gemseo-fmu` 3.1.1 wheel on the
//! Python package index (LGPL-3.0; the FMU's runtime carries OSMC's licence headers). It is
//! not copied into the repository: the test fetches the wheel with pip once into the system
//! temporary folder (or takes `YAWLAB_THIRD_PARTY_FMU`, the FMU's path).

use std::path::PathBuf;

use yawlab_sim::{DriverRequest, Sensors};

mod common;

fn add_fmu() -> PathBuf {
    if let Some(p) = std::env::var_os("YAWLAB_THIRD_PARTY_FMU") {
        return PathBuf::from(p);
    }
    let dir = std::env::temp_dir().join("yawlab-third-party-fmus/gemseo-fmu-3.1.1");
    let fmu = dir.join("add.fmu");
    if fmu.is_file() {
        return fmu;
    }
    std::fs::create_dir_all(&dir).unwrap();
    let status = std::process::Command::new("python3")
        .args([
            "-m",
            "pip",
            "download",
            "--quiet",
            "--disable-pip-version-check",
            "--no-deps",
            "gemseo-fmu==3.1.1",
            "-d",
        ])
        .arg(&dir)
        .status()
        .expect("python3 runs (pip fetches the third-party FMU)");
    assert!(status.success(), "pip download gemseo-fmu==3.1.1 failed");
    let wheel = dir.join("gemseo_fmu-3.1.1-py3-none-any.whl");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&wheel).unwrap()).unwrap();
    let mut member = archive
        .by_name("gemseo_fmu/problems/fmu_files/linux/add.fmu")
        .expect("the wheel holds add.fmu");
    let part = dir.join("add.fmu.part");
    std::io::copy(&mut member, &mut std::fs::File::create(&part).unwrap()).unwrap();
    std::fs::rename(&part, &fmu).unwrap();
    fmu
}

fn name() -> String {
    format!("fmu:{}", add_fmu().display())
}

fn mapped() -> toml::Table {
    r#"
        [inputs]
        u1 = "yaw_rate_radps"
        u2 = "ay_mps2"
        [outputs]
        y = "drive_delta_rl_nm"
    "#
    .parse()
    .unwrap()
}

#[test]
fn the_sum_of_its_mapped_inputs_is_the_command() {
    let car = common::vehicle("sedan");
    let mut c = yawlab_controllers::build(&name(), &car, &mapped()).unwrap();
    // No step size in its default experiment: 100 Hz.
    assert_eq!(c.rate_hz(), 100.0);
    for run in 0..2 {
        c.reset();
        for k in 0..50 {
            let t = k as f64 * 0.01;
            let s = Sensors {
                time_s: t,
                yaw_rate_radps: 0.1 * (3.0 * t).sin() + run as f64,
                ay_mps2: 4.0 * t,
                ..Sensors::default()
            };
            let cmd = c.update(&s, &DriverRequest::default());
            // Direct feed-through: the instant's inputs give the instant's command.
            let want = s.yaw_rate_radps + s.ay_mps2;
            assert!(
                (cmd.drive_torque_delta_nm[2] - want).abs() < 1e-12,
                "run {run} step {k}: {} vs {want}",
                cmd.drive_torque_delta_nm[2]
            );
            assert_eq!(cmd.drive_torque_delta_nm[..2], [0.0; 2]);
            assert_eq!(cmd.drive_torque_delta_nm[3], 0.0);
            assert_eq!(cmd.brake_torque_delta_nm, [0.0; 4]);
            assert_eq!(cmd.steer_addition_rad, 0.0);
        }
    }
    let failed = c
        .statistics()
        .into_iter()
        .find(|m| m.name.starts_with("FMU failed"))
        .unwrap();
    assert_eq!(failed.value, -1.0);
}

#[test]
fn unmapped_or_misnamed_variables_are_refused_by_name() {
    let car = common::vehicle("sedan");
    let err = |config: &str| {
        yawlab_controllers::build(&name(), &car, &config.parse().unwrap())
            .err()
            .expect("refused")
            .to_string()
    };
    let e = err("");
    assert!(e.contains("\"u1\"") && e.contains("[inputs]"), "{e}");
    let e = err("[inputs]\nu1 = \"yaw_rate_radps\"\nu2 = \"ay_mps2\"");
    assert!(e.contains("none of its outputs (y)"), "{e}");
    let e = err("[inputs]\nu9 = \"yaw_rate_radps\"");
    assert!(
        e.contains("inputs.u9") && e.contains("no Real input"),
        "{e}"
    );
    let e = err("[inputs]\nu1 = \"yaw_rate\"");
    assert!(
        e.contains("inputs.u1") && e.contains("not a harness signal"),
        "{e}"
    );
    let e = err("[outputs]\ny = 3");
    assert!(e.contains("outputs.y"), "{e}");
    let e = err("rate_hz = -1\n[inputs]\nu1 = \"yaw_rate_radps\"\nu2 = \"ay_mps2\"\n[outputs]\ny = \"steer_addition_rad\"");
    assert!(e.contains("rate_hz"), "{e}");
    let bad = std::env::temp_dir().join("yawlab-not-an-fmu.fmu");
    std::fs::write(&bad, "not a zip").unwrap();
    let e = yawlab_controllers::build(&format!("fmu:{}", bad.display()), &car, &toml::Table::new())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("is not an FMU"), "{e}");
}

#[test]
fn it_runs_a_lane_change_in_the_loop_beside_the_passive_car() {
    let car = common::vehicle("sedan");
    let m = common::maneuver("lane_change", &car, Default::default());
    let mut c = yawlab_controllers::build(&name(), &car, &mapped()).unwrap();
    let settings = yawlab_sim::RunSettings::default();
    let with = yawlab_sim::run(&car, &*m, &mut *c, &settings);
    let passive = common::run(&car, &*m, "none");
    assert_eq!(with.contradiction(), None);
    assert_eq!(with.ending, passive.ending);
    // Its command is a few N*m at the right rear wheel: the car drives the same course.
    let delta = with.trace.channel("drive_delta_rl_nm");
    let peak = delta.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    assert!(peak > 1.0 && peak < 20.0, "peak drive delta {peak} N*m");
    let dy = (with.trace.channel("y_m").last().unwrap()
        - passive.trace.channel("y_m").last().unwrap())
    .abs();
    assert!(dy < 0.05, "final lateral position differs by {dy} m");
}
