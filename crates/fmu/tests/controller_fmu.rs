//! The yaw-rate PID exported as a controller FMU and run back through `--controller
//! fmu:PATH`: the same closed loop as `--controller pid`, trace for trace to 1e-12, for
//! FMI 2.0 and 3.0, on the dry road and at the limit (low friction, split friction); FMPy
//! validates the FMU; the MPC, whose state cannot be copied, is refused by name.

use std::path::{Path, PathBuf};
use std::process::Command;

use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{RunResult, RunSettings};

fn out_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("yawlab-controller-fmu");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn export(controller: &str, fmi: &str, test: &str) -> Result<PathBuf, String> {
    // One file per test: the tests run at once.
    let out = out_dir().join(format!("{test}_{controller}_sedan_fmi{fmi}.fmu"));
    let o = Command::new(env!("CARGO_BIN_EXE_fmu"))
        .args([
            "export",
            "--vehicle",
            "sedan",
            "--fmi",
            fmi,
            "--controller",
            controller,
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    if o.status.success() {
        Ok(out)
    } else {
        Err(String::from_utf8_lossy(&o.stderr).into_owned())
    }
}

fn run(controller: &str, maneuver: &str, options: &ManeuverOptions) -> RunResult {
    let vehicle = yawlab_vehicle::load_vehicle("sedan").unwrap();
    let options = ManeuverOptions {
        body_width_m: Some(vehicle.params().geometry.body_width_m),
        ..options.clone()
    };
    let m = yawlab_maneuvers::build(maneuver, &options).unwrap();
    let mut c = yawlab_controllers::build(controller, &vehicle, &toml::Table::new())
        .unwrap_or_else(|e| panic!("{controller}: {e}"));
    yawlab_sim::run(&vehicle, m.as_ref(), c.as_mut(), &RunSettings::default())
}

/// The largest difference over every trace channel but the solver's wall-clock time.
fn max_difference(a: &RunResult, b: &RunResult) -> (f64, String) {
    assert_eq!(a.trace.names(), b.trace.names());
    let mut worst = (0.0, String::new());
    for name in a.trace.names() {
        if name == "solver_time_s" {
            continue;
        }
        for (x, y) in a.trace.channel(name).iter().zip(b.trace.channel(name)) {
            let d = (x - y).abs();
            if d > worst.0 {
                worst = (d, name.to_string());
            }
        }
    }
    worst
}

#[test]
fn the_pid_as_an_fmu_gives_the_pids_trace() {
    let cases = [
        ("lane_change", ManeuverOptions::default()),
        (
            "lane_change",
            ManeuverOptions {
                mu: Some(0.5),
                ..ManeuverOptions::default()
            },
        ),
        ("split_mu_braking", ManeuverOptions::default()),
    ];
    for fmi in ["2", "3"] {
        let fmu = export("pid", fmi, "trace").unwrap();
        let name = format!("fmu:{}", fmu.display());
        for (maneuver, options) in &cases {
            let own = run("pid", maneuver, options);
            let passive = run("none", maneuver, options);
            let through_fmu = run(&name, maneuver, options);
            assert_eq!(
                own.trace.len(),
                through_fmu.trace.len(),
                "FMI {fmi} {maneuver}"
            );
            let (d, channel) = max_difference(&own, &through_fmu);
            eprintln!(
                "FMI {fmi} {maneuver} mu {:?}: largest difference {d} ({channel})",
                options.mu
            );
            assert!(
                d <= 1e-12,
                "FMI {fmi} {maneuver} mu {:?}: {channel} differs by {d}",
                options.mu
            );
            assert_eq!(own.ending, through_fmu.ending);
            // The PID acts here (the comparison is not of two idle controllers): its
            // trace is not the passive car's.
            let acting = own
                .trace
                .channel("yaw_rate_radps")
                .iter()
                .zip(passive.trace.channel("yaw_rate_radps"))
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(acting > 1e-3, "{maneuver}: the PID does nothing ({acting})");
            let failed = through_fmu
                .controller_statistics
                .iter()
                .find(|m| m.name.starts_with("FMU failed"))
                .unwrap();
            assert_eq!(failed.value, -1.0, "the FMU did not fail");
        }
    }
}

#[test]
fn fmpy_validates_the_controller_fmu_and_the_mpc_is_refused() {
    let python = std::env::var("YAWLAB_PYTHON").unwrap_or_else(|_| "python3".into());
    for fmi in ["2", "3"] {
        let fmu = export("pid", fmi, "validate").unwrap();
        let o = Command::new(&python)
            .args([
                "-c",
                "import sys, json; from fmpy.validation import validate_fmu; \
                 print(json.dumps(validate_fmu(sys.argv[1])))",
            ])
            .arg(&fmu)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let problems = String::from_utf8_lossy(&o.stdout);
        assert_eq!(problems.trim(), "[]", "FMI {fmi}: {problems}");
    }
    let e = export("mpc", "2", "validate").unwrap_err();
    assert!(e.contains("mpc") && e.contains("cannot be copied"), "{e}");
    let e = export("no_such", "2", "validate").unwrap_err();
    assert!(e.contains("unknown controller 'no_such'"), "{e}");
}

#[test]
fn the_importer_reports_what_the_fmu_logged() {
    use yawlab_controllers::fmu::binary::Slave;
    use yawlab_controllers::fmu::description::{parse, Version};
    for (fmi, version, platform) in [
        ("2", Version::V2, "linux64"),
        ("3", Version::V3, "x86_64-linux"),
    ] {
        let fmu = export("pid", fmi, "logged").unwrap();
        let dir = out_dir().join(format!("logged_unpacked_{fmi}"));
        zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap())
            .unwrap()
            .extract(&dir)
            .unwrap();
        let d = parse(
            &std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap(),
            "modelDescription.xml",
        )
        .unwrap();
        let binary = dir.join(format!("binaries/{platform}/yawlab_fmu.so"));
        let mut slave =
            Slave::instantiate(version, &binary, &dir.join("resources"), &d.token, "t").unwrap();
        slave.initialize(0.0).unwrap();
        // A communication point that is not the FMU's time: an error status, and the FMU's
        // logged reason (a message with a '%' in it would survive too) in the error.
        let e = slave.do_step(5.0, 0.01).unwrap_err();
        assert!(
            e.contains("returned error") && e.contains("is not the FMU's time"),
            "{e}"
        );
        let e = Slave::instantiate(version, &binary, &dir.join("resources"), "{wrong}", "t")
            .err()
            .unwrap();
        assert!(
            e.contains("did not instantiate") && e.contains("token"),
            "{e}"
        );
    }
}

#[test]
fn a_bench_grid_runs_the_pid_fmu_beside_the_pid() {
    use yawlab_bench::grid::Grid;
    use yawlab_bench::runner::{run_grid, RunOptions};
    let fmu = export("pid", "2", "grid").unwrap();
    let dir = out_dir().join("grid");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(&fmu, dir.join("pid.fmu")).unwrap();
    // The FMU's path is relative to the grid file.
    let grid_file = dir.join("grid.toml");
    std::fs::write(
        &grid_file,
        "controllers = [\"pid\"]\nmaneuvers = [\"lane_change\", \"sine_with_dwell\"]\n\
         vehicles = [\"sedan\"]\nroads = [\"dry\", \"wet\"]\nspeeds = [\"nominal\"]\n\
         [[controller]]\nlabel = \"pid_fmu\"\nkind = \"fmu:pid.fmu\"\n",
    )
    .unwrap();
    let grid = Grid::from_file(&grid_file, Grid::quick()).unwrap();
    let options = RunOptions {
        jobs: 2,
        folder: None,
        cancel: None,
    };
    let records = run_grid(&grid, &options, &|_, _| {}).unwrap();
    assert_eq!(records.len(), 8);
    let summaries: Vec<_> = records
        .iter()
        .map(|r| {
            r.summary()
                .unwrap_or_else(|| panic!("{}: {:?}", r.id, r.outcome))
        })
        .collect();
    for s in &summaries {
        if s.controller.name == "pid" {
            let twin = summaries
                .iter()
                .find(|t| {
                    t.controller.name != "pid"
                        && t.maneuver.name == s.maneuver.name
                        && t.road == s.road
                })
                .expect("the FMU's cell");
            assert_eq!(s.metrics, twin.metrics, "{}", s.maneuver.name);
            assert_eq!(s.ending, twin.ending);
        }
    }
    let e = Grid::from_file(&grid_file, Grid::quick()).map(|mut g| {
        g.controllers[1].kind = "fmu:".into();
        g.check()
    });
    assert!(matches!(e, Ok(Err(_))), "an empty FMU path is refused");
}
