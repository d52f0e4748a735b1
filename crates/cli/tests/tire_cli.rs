//! End-to-end tests of the `tire` binary: output shape, grid order, exit codes and messages.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tir");
const HEADER: &str = "fz,kappa,alpha,gamma,fx,fy,mz,mx,my";

fn data(name: &str) -> String {
    format!("{DATA}/{name}")
}

fn tire(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tire"))
        .args(args)
        .output()
        .expect("run the tire binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Run and require success; the CSV rows (header checked and dropped), parsed.
fn eval_rows(args: &[&str]) -> Vec<Vec<f64>> {
    let mut full = vec!["eval"];
    full.extend_from_slice(args);
    let o = tire(&full);
    assert!(o.status.success(), "tire {full:?} failed: {}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER));
    lines
        .map(|l| {
            let row: Vec<f64> = l
                .split(',')
                .map(|v| {
                    v.parse()
                        .unwrap_or_else(|_| panic!("bad number {v:?} in {l:?}"))
                })
                .collect();
            assert_eq!(row.len(), 9, "{l}");
            row
        })
        .collect()
}

/// Run `tire info --json` on a file and parse it.
fn info_json(file: &str) -> serde_json::Value {
    let o = tire(&["info", "--json", file]);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).expect("info --json prints JSON")
}

fn shipped_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(DATA)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "tir"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "shipped .tir files: {files:?}");
    files
}

fn assert_no_panic(o: &Output) {
    let err = stderr(o);
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
}

#[test]
fn kappa_sweep_prints_a_header_and_61_rows_of_the_grid() {
    let rows = eval_rows(&[
        &data("seed_car_pac89.tir"),
        "--fz",
        "4000",
        "--kappa",
        "-0.3:0.3:61",
    ]);
    assert_eq!(rows.len(), 61);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], 4000.0);
        assert!(
            (r[1] - (-0.3 + 0.01 * i as f64)).abs() < 1e-12,
            "row {i}: {r:?}"
        );
        assert_eq!((r[2], r[3]), (0.0, 0.0));
        assert!(r.iter().all(|v| v.is_finite()));
    }
    assert_eq!(rows[0][1], -0.3);
    assert_eq!(rows[30][1], 0.0);
    assert_eq!(rows[60][1], 0.3);
}

#[test]
fn the_output_is_the_full_grid_nested_fz_kappa_alpha_gamma() {
    let rows = eval_rows(&[
        &data("seed_car_pac89.tir"),
        "--fz",
        "3000,5000",
        "--kappa",
        "-0.1:0.1:3",
        "--alpha",
        "0,0.05",
        "--gamma",
        "0.01",
    ]);
    assert_eq!(rows.len(), 2 * 3 * 2);
    let mut expected = Vec::new();
    for fz in [3000.0, 5000.0] {
        for kappa in [-0.1, 0.0, 0.1] {
            for alpha in [0.0, 0.05] {
                expected.push([fz, kappa, alpha, 0.01]);
            }
        }
    }
    let got: Vec<[f64; 4]> = rows.iter().map(|r| [r[0], r[1], r[2], r[3]]).collect();
    assert_eq!(got, expected);
}

#[test]
fn defaults_are_one_point_at_the_nominal_load() {
    let file = data("seed_car_pac89.tir");
    let rows = eval_rows(&[&file]);
    assert_eq!(rows.len(), 1);
    let fz0 = info_json(&file)["nominal_load_n"].as_f64().unwrap();
    assert_eq!(rows[0][..4], [fz0, 0.0, 0.0, 0.0]);
}

#[test]
fn every_option_is_accepted() {
    for mode in ["pure", "combined", "file"] {
        for side in ["left", "right"] {
            let rows = eval_rows(&[
                &data("seed_car_pac89.tir"),
                "--fz=4000",
                "--kappa=-0.05",
                "--alpha",
                "-0.05",
                "--gamma",
                "-0.02",
                "--vx",
                "10",
                "--mu",
                "0.8",
                "--mode",
                mode,
                "--side",
                side,
            ]);
            assert_eq!(rows.len(), 1);
            assert_eq!(rows[0][..4], [4000.0, -0.05, -0.05, -0.02]);
        }
    }
}

/// Needs the PAC89 model (crates/tire): the sign of Fx follows kappa.
#[test]
fn fx_has_the_sign_of_kappa() {
    let rows = eval_rows(&[
        &data("seed_car_pac89.tir"),
        "--fz",
        "4000",
        "--kappa",
        "-0.3:0.3:61",
    ]);
    let (first, last) = (&rows[0], &rows[60]);
    assert_eq!((first[1], last[1]), (-0.3, 0.3));
    assert!(first[4] < 0.0, "fx at kappa -0.3: {}", first[4]);
    assert!(last[4] > 0.0, "fx at kappa 0.3: {}", last[4]);
}

/// Needs the models (crates/tire): mounting on the other side mirrors y.
#[test]
fn the_other_side_is_the_mirror_image() {
    let file = data("seed_car_pac89.tir");
    let args = |alpha: &'static str, side: &'static str| {
        [
            file.as_str(),
            "--fz",
            "4000",
            "--kappa",
            "0.05",
            "--alpha",
            alpha,
            "--gamma",
            "0",
            "--side",
            side,
        ]
    };
    let left = eval_rows(&args("0.05", "left"));
    let right = eval_rows(&args("-0.05", "right"));
    let (l, r) = (&left[0], &right[0]);
    assert!(l[5] < 0.0, "ISO-W: fy at alpha 0.05 is negative: {}", l[5]);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs());
    assert!(close(r[4], l[4]), "fx {l:?} {r:?}");
    assert!(close(r[5], -l[5]), "fy {l:?} {r:?}");
    assert!(close(r[6], -l[6]), "mz {l:?} {r:?}");
}

#[test]
fn a_missing_file_exits_1_naming_it() {
    let file = data("no_such_tire.tir");
    let o = tire(&["eval", &file, "--fz", "4000"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no_such_tire.tir"), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    assert_no_panic(&o);
}

#[test]
fn a_broken_file_exits_1_naming_file_and_line() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("tire_cli");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "unclosed_header.tir",
            "[MODEL\nPROPERTY_FILE_FORMAT = 'PAC89'\n",
            ":1:",
        ),
        (
            "unknown_format.tir",
            "[MODEL]\nPROPERTY_FILE_FORMAT = 'NOT_A_TIRE'\n",
            "PROPERTY_FILE_FORMAT",
        ),
    ];
    for (name, text, detail) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let path = path.to_str().unwrap();
        for args in [vec!["eval", path], vec!["info", path]] {
            let o = tire(&args);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
            assert!(
                err.contains(name) && err.contains(detail),
                "{args:?}: {err}"
            );
            assert!(o.stdout.is_empty(), "{args:?}");
            assert_no_panic(&o);
        }
    }
}

#[test]
fn bad_values_exit_2_naming_the_option_and_value() {
    let file = data("seed_car_pac89.tir");
    let cases = [
        ("--kappa", "0:0.3:0"),
        ("--kappa", "-0.3:0.3"),
        ("--alpha", "abc"),
        ("--gamma", "nan"),
        ("--fz", "-100"),
        ("--fz", "1000,x"),
        ("--mu", "-1"),
        ("--vx", "inf"),
        ("--mode", "sideways"),
    ];
    for (opt, val) in cases {
        let o = tire(&["eval", &file, opt, val]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{opt} {val}: {err}");
        assert!(err.contains(opt) && err.contains(val), "{opt} {val}: {err}");
        assert!(o.stdout.is_empty());
        assert_no_panic(&o);
    }
    // No file at all is a usage error too.
    assert_eq!(tire(&["eval"]).status.code(), Some(2));
}

#[test]
fn info_reads_every_shipped_file() {
    for path in shipped_files() {
        let path = path.to_str().unwrap();
        let o = tire(&["info", path]);
        let out = stdout(&o);
        assert!(o.status.success(), "{path}: {}", stderr(&o));
        for needle in ["model", "nominal load", "cornering stiffness", "VXLOW"] {
            assert!(out.contains(needle), "{path}: no {needle:?} in\n{out}");
        }
        let json = info_json(path);
        for key in [
            "model",
            "nominal_load_n",
            "unloaded_radius_m",
            "at_nominal_load",
        ] {
            assert!(json.get(key).is_some(), "{path}: no {key} in {json}");
        }
    }
}

/// Needs the models (crates/tire): every shipped file has a positive nominal load, radius
/// and cornering stiffness.
#[test]
fn info_figures_are_physical_for_every_shipped_file() {
    for path in shipped_files() {
        let json = info_json(path.to_str().unwrap());
        let num = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
        let fz0 = num(&json["nominal_load_n"]);
        let r0 = num(&json["unloaded_radius_m"]);
        let c_alpha = num(&json["at_nominal_load"]["slip_stiffness"]["cornering_n_per_rad"]);
        let mu_y = num(&json["at_nominal_load"]["peak_friction"]["mu_y"]);
        assert!(fz0 > 0.0, "{path:?}: Fz0 {fz0}");
        assert!(r0 > 0.1 && r0 < 1.5, "{path:?}: R0 {r0}");
        assert!(c_alpha.abs() > 0.0, "{path:?}: C_alpha {c_alpha}");
        assert!(mu_y > 0.0, "{path:?}: mu_y {mu_y}");
    }
}

#[test]
fn help_explains_units_and_the_range_syntax() {
    for args in [vec!["--help"], vec!["eval", "--help"], vec!["help", "eval"]] {
        let o = tire(&args);
        assert!(o.status.success(), "{args:?}");
        let out = stdout(&o);
        for needle in ["start:stop:count", "radians", "ISO-W", "N*m"] {
            assert!(out.contains(needle), "{args:?}: no {needle:?}");
        }
    }
    let out = stdout(&tire(&["eval", "--help"]));
    assert!(out.contains(HEADER) && out.contains("--fz") && out.contains("--mode"));
    assert_eq!(tire(&[]).status.code(), Some(2));
}
