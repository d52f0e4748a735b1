//! End-to-end tests of the `compare` binary: a synthetic trace in our format compared with
//! itself and with a perturbed, resampled, renamed copy; output formats; errors and exit codes.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

const MAP: &str = "time=t,x_m=X_pos,y_m=Y_pos,yaw_rate_radps=yaw_rate_degps*0.017453292519943295";

fn compare(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_compare"))
        .args(args)
        .output()
        .expect("run the compare binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A file in this test binary's scratch directory with the given contents.
fn write(name: &str, text: &str) -> String {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare_cli");
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write a test file");
    path.to_string_lossy().into_owned()
}

const SPEED_MPS: f64 = 20.0;

/// A single lane change at 20 m/s: 3.5 m to the left between 1 s and 3 s, along
/// y = w (tau - sin(2 pi tau) / (2 pi)), whose curvature starts and ends at zero (a yaw rate
/// without jumps). Returns y and its first two time derivatives.
fn lateral(t: f64) -> (f64, f64, f64) {
    let (t0, dur, w) = (1.0, 2.0, 3.5);
    if t <= t0 {
        (0.0, 0.0, 0.0)
    } else if t >= t0 + dur {
        (w, 0.0, 0.0)
    } else {
        let tau = (t - t0) / dur;
        let ph = 2.0 * PI * tau;
        (
            w * (tau - ph.sin() / (2.0 * PI)),
            w / dur * (1.0 - ph.cos()),
            w / (dur * dur) * 2.0 * PI * ph.sin(),
        )
    }
}

/// y, yaw rate (rad/s) at time t.
fn path(t: f64) -> (f64, f64) {
    let (y, dy, ddy) = lateral(t);
    let slope = dy / SPEED_MPS;
    (y, ddy / SPEED_MPS / (1.0 + slope * slope))
}

/// The perturbation added to B's lateral position, m.
fn perturbation(t: f64) -> f64 {
    0.02 * (2.0 * PI * 1.3 * t).sin()
}

/// Our trace format: 1 kHz over 5 s, with a constant speed channel.
fn our_trace() -> String {
    let mut s = String::from("time_s,x_m,y_m,yaw_rate_radps,vx_mps\n");
    for i in 0..=5000 {
        let t = i as f64 / 1000.0;
        let (y, r) = path(t);
        writeln!(s, "{t},{},{y},{r},{SPEED_MPS}", SPEED_MPS * t).unwrap();
    }
    s
}

/// The same run as another tool would export it: 400 Hz from 1.3 ms, other names, yaw rate in
/// deg/s, and the lateral position perturbed by a small sinusoid.
fn other_trace() -> String {
    let mut s = String::from("t,X_pos,Y_pos,yaw_rate_degps,steer_deg\n");
    for i in 0..=2000 {
        let t = 0.0013 + i as f64 / 400.0;
        let (y, r) = path(t);
        let x = SPEED_MPS * t;
        writeln!(s, "{t},{x},{},{},0.5", y + perturbation(t), r.to_degrees()).unwrap();
    }
    s
}

fn json(args: &[&str]) -> Value {
    let mut full = args.to_vec();
    full.push("--json");
    let o = compare(&full);
    assert!(
        o.status.success(),
        "compare {full:?} failed: {}",
        stderr(&o)
    );
    serde_json::from_slice(&o.stdout).expect("--json prints JSON")
}

fn channel<'a>(report: &'a Value, name: &str) -> &'a Value {
    report["channels"]
        .as_array()
        .expect("channels")
        .iter()
        .find(|c| c["channel"] == name)
        .unwrap_or_else(|| panic!("no channel {name} in {report}"))
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Failure with exit status 1 and a message containing all of `parts`.
fn fails_with(args: &[&str], parts: &[&str]) {
    let o = compare(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "compare {args:?}: {err}");
    assert!(o.stdout.is_empty(), "{}", stdout(&o));
    assert!(err.starts_with("error: "), "{err}");
    for p in parts {
        assert!(err.contains(p), "compare {args:?}: {err:?} lacks {p:?}");
    }
}

fn usage_error(args: &[&str]) {
    let o = compare(args);
    assert_eq!(o.status.code(), Some(2), "compare {args:?}: {}", stderr(&o));
}

#[test]
fn a_trace_compared_with_itself_agrees_exactly() {
    let a = write("self.csv", &our_trace());
    let r = json(&[&a, &a]);
    assert_eq!(r["compared"]["samples"], 5001);
    assert_eq!(num(&r["compared"]["t_start_s"]), 0.0);
    assert_eq!(num(&r["compared"]["t_end_s"]), 5.0);
    for name in ["x_m", "y_m", "yaw_rate_radps"] {
        let c = channel(&r, name);
        assert_eq!(c["n"], 5001);
        let r2 = num(&c["r2"]);
        assert!((1.0 - 1e-12..=1.0).contains(&r2), "{name}: r2 {r2}");
        assert_eq!(num(&c["rms_diff"]), 0.0, "{name}");
        assert_eq!(num(&c["max_abs_diff"]), 0.0, "{name}");
        assert_eq!(c["mean_a"], c["mean_b"]);
    }
    // A constant channel: r^2 undefined, null in JSON.
    let vx = channel(&r, "vx_mps");
    assert!(vx["r2"].is_null(), "{vx}");
    assert_eq!(num(&vx["rms_diff"]), 0.0);
    assert_eq!(num(&vx["mean_a"]), SPEED_MPS);
    assert_eq!(r["only_in_a"], serde_json::json!([]));

    // The table: a header row, one row per channel, n/a for the constant one.
    let o = compare(&[&a, &a]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("compared: 5001 of A's samples, t 0 .. 5 s"),
        "{text}"
    );
    let header = text
        .lines()
        .find(|l| l.starts_with("channel"))
        .expect("header row");
    for col in [
        "n",
        "r^2",
        "RMS diff",
        "max |diff|",
        "at t [s]",
        "mean A",
        "mean B",
    ] {
        assert!(header.contains(col), "{header}");
    }
    let row = |name: &str| -> Vec<String> {
        text.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no row {name} in\n{text}"))
            .split_whitespace()
            .map(String::from)
            .collect()
    };
    assert_eq!(row("y_m")[1..5], ["5001", "1.000000000", "0", "0"]);
    assert_eq!(row("vx_mps")[2], "n/a");
    assert!(!text.contains("NaN"), "{text}");
}

#[test]
fn a_perturbed_resampled_renamed_copy_agrees_as_expected() {
    let a = write("ours.csv", &our_trace());
    let b = write("other.csv", &other_trace());
    let r = json(&[&a, &b, "--map", MAP]);
    // A's samples inside B's range [0.0013, 5.0013] s: 0.002 .. 5 s.
    let compared: Vec<f64> = (2..=5000).map(|i| i as f64 / 1000.0).collect();
    assert_eq!(r["compared"]["samples"], compared.len());
    assert!(
        (num(&r["compared"]["t_start_s"]) - 0.002).abs() < 1e-12,
        "{r}"
    );
    assert!((num(&r["compared"]["t_end_s"]) - 5.0).abs() < 1e-12, "{r}");
    assert_eq!(r["b"]["time_column"], "t");
    assert_eq!(r["b"]["samples"], 2001);

    // y: r^2 just below 1, RMS that of the perturbation at the compared times within 1 %.
    let y = channel(&r, "y_m");
    assert_eq!(y["b_column"], "Y_pos");
    let r2 = num(&y["r2"]);
    assert!(r2 > 0.999 && r2 < 1.0 - 1e-9, "y r2 {r2}");
    let expected = (compared
        .iter()
        .map(|&t| perturbation(t).powi(2))
        .sum::<f64>()
        / compared.len() as f64)
        .sqrt();
    let rms = num(&y["rms_diff"]);
    assert!(
        (rms / expected - 1.0).abs() < 0.01,
        "y RMS {rms} vs {expected}"
    );
    let max = num(&y["max_abs_diff"]);
    assert!((max - 0.02).abs() < 0.02 * 0.01, "y max {max}");
    // Eq. 8 by hand from the perturbation model: r^2 = cov^2 / (var A var B).
    let ya: Vec<f64> = compared.iter().map(|&t| path(t).0).collect();
    let yb: Vec<f64> = compared
        .iter()
        .map(|&t| path(t).0 + perturbation(t))
        .collect();
    let m = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (m(&ya), m(&yb));
    let sab: f64 = ya.iter().zip(&yb).map(|(a, b)| (a - ma) * (b - mb)).sum();
    let saa: f64 = ya.iter().map(|a| (a - ma).powi(2)).sum();
    let sbb: f64 = yb.iter().map(|b| (b - mb).powi(2)).sum();
    let r2_model = sab * sab / (saa * sbb);
    assert!((r2 - r2_model).abs() < 1e-6, "y r2 {r2} vs {r2_model}");

    // x: linear, so interpolation is exact up to rounding.
    let x = channel(&r, "x_m");
    assert!(num(&x["r2"]) > 1.0 - 1e-12);
    assert!(
        num(&x["rms_diff"]) < 1e-9 && num(&x["max_abs_diff"]) < 1e-9,
        "{x}"
    );
    // Yaw rate converted from deg/s (peak 0.27 rad/s): nearly perfectly correlated, off only
    // by the interpolation error, largest at the kinks where the lane change ends.
    let yr = channel(&r, "yaw_rate_radps");
    assert!((num(&yr["b_factor"]) - PI / 180.0).abs() < 1e-15);
    assert!(num(&yr["r2"]) > 1.0 - 1e-6, "{yr}");
    assert!(num(&yr["rms_diff"]) < 1e-4, "{yr}");
    assert!(num(&yr["max_abs_diff"]) < 1e-3, "{yr}");

    // What was not paired.
    assert_eq!(r["only_in_a"], serde_json::json!(["vx_mps"]));
    assert_eq!(r["only_in_b"], serde_json::json!(["steer_deg"]));

    // The same with the scale written as a divisor and x in mm.
    let mm = other_trace()
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return l.replace("X_pos", "X_mm");
            }
            let mut cells: Vec<String> = l.split(',').map(String::from).collect();
            cells[1] = (cells[1].parse::<f64>().unwrap() * 1000.0).to_string();
            cells.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let b_mm = write("other_mm.csv", &mm);
    let r = json(&[
        &a,
        &b_mm,
        "--map",
        "time=t,x_m=X_mm/1000",
        "--channels",
        "x_m",
    ]);
    assert_eq!(r["channels"].as_array().unwrap().len(), 1);
    let x = channel(&r, "x_m");
    assert!(num(&x["rms_diff"]) < 1e-9, "{x}");
    assert_eq!(num(&x["b_factor"]), 0.001);
}

#[test]
fn csv_output_channels_and_window() {
    let a = write("win_a.csv", &our_trace());
    let b = write("win_b.csv", &other_trace());
    let o = compare(&[
        &a,
        &b,
        "--map",
        MAP,
        "--csv",
        "--channels",
        "y_m,x_m",
        "--from",
        "1",
        "--to",
        "2.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("channel,n,r2,rms_diff,max_abs_diff,max_abs_diff_time_s,mean_a,mean_b,b_column,b_factor")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2, "{text}");
    assert_eq!((rows[0][0], rows[1][0]), ("y_m", "x_m"));
    for row in &rows {
        assert_eq!(row[1], "1501", "{text}"); // 1.000 .. 2.500 s at 1 kHz
        for cell in &row[2..8] {
            cell.parse::<f64>()
                .unwrap_or_else(|_| panic!("{cell:?} in {text}"));
        }
        let t: f64 = row[5].parse().unwrap();
        assert!((1.0..=2.5).contains(&t));
    }
    assert_eq!(rows[1][8], "X_pos");

    // A constant channel is n/a in CSV too.
    let s = write("win_self.csv", &our_trace());
    let o = compare(&[&s, &s, "--csv", "--channels", "vx_mps"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stdout(&o).lines().nth(1).unwrap().split(',').nth(2),
        Some("n/a")
    );
}

#[test]
fn time_column_is_found_by_name_or_option() {
    // `Time` auto-detected in B, `--time` naming it in both.
    let a = write("tc_a.csv", "time_s,x_m\n0,0\n1,1\n2,4\n");
    let b = write("tc_b.csv", "Time,x_m\n0,0\n2,4\n");
    let r = json(&[&a, &b]);
    assert_eq!(r["b"]["time_column"], "Time");
    assert_eq!(r["compared"]["samples"], 3);
    // B interpolated at 1 s: 2 (linear between 0 and 4), so the difference there is 1.
    let x = channel(&r, "x_m");
    assert_eq!(num(&x["max_abs_diff"]), 1.0);
    assert_eq!(num(&x["max_abs_diff_time_s"]), 1.0);
    let c = write("tc_c.csv", "clock,x_m\n0,0\n1,1\n2,4\n");
    let d = write("tc_d.csv", "clock,x_m\n0,0\n1,1\n2,4\n");
    assert_eq!(json(&[&c, &d, "--time", "clock"])["compared"]["samples"], 3);
    // B's time in ms.
    let e = write("tc_e.csv", "t_ms,x_m\n0,0\n1000,1\n2000,4\n");
    let r = json(&[&a, &e, "--map", "time=t_ms/1000"]);
    assert_eq!(num(&channel(&r, "x_m")["rms_diff"]), 0.0);
    assert_eq!(num(&r["b"]["t_end_s"]), 2.0);
}

#[test]
fn bad_inputs_name_file_line_and_column() {
    let good = write("err_good.csv", &our_trace());
    let missing = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare_cli/no_such.csv");
    let missing = missing.to_string_lossy().into_owned();
    fails_with(&[&good, &missing], &["cannot read", "no_such.csv"]);

    let bad = write("err_cell.csv", "time_s,x_m,y_m\n0,0,0\n0.001,1,oops\n");
    fails_with(
        &[&good, &bad],
        &[
            "err_cell.csv:3:",
            "column 'y_m'",
            "'oops'",
            "not a finite number",
        ],
    );

    let bad = write("err_notime.csv", "clock,x_m\n0,0\n1,1\n");
    fails_with(
        &[&good, &bad],
        &[
            "err_notime.csv:1:",
            "no time column",
            "time_s",
            "--map time=NAME",
        ],
    );
    fails_with(
        &[&bad, &good],
        &["err_notime.csv:1:", "no time column", "--time NAME"],
    );
    fails_with(
        &[&good, &good, "--time", "clock"],
        &["err_good.csv:1:", "no column 'clock'"],
    );

    let bad = write("err_time.csv", "time_s,x_m\n0,0\n0.002,1\n0.001,2\n");
    fails_with(
        &[&good, &bad],
        &["err_time.csv:4:", "time must increase", "line 3"],
    );

    let bad = write("err_ragged.csv", "time_s,x_m\n0,0\n0.001\n");
    fails_with(
        &[&good, &bad],
        &["err_ragged.csv:3:", "1 cells", "2 columns"],
    );

    let other = write("err_other.csv", &other_trace());
    fails_with(
        &[&good, &other, "--map", "time=t,x=X_pos"],
        &[
            "--map x=X_pos",
            "no channel 'x'",
            "x_m, y_m, yaw_rate_radps, vx_mps",
        ],
    );
    fails_with(
        &[&good, &other, "--map", "time=t,x_m=Xpos"],
        &[
            "no column 'Xpos'",
            "X_pos, Y_pos, yaw_rate_degps, steer_deg",
        ],
    );
    fails_with(
        &[&good, &good, "--channels", "x_m,psi"],
        &[
            "--channels",
            "no channel 'psi'",
            "x_m, y_m, yaw_rate_radps, vx_mps",
        ],
    );
    fails_with(
        &[&good, &other, "--map", "time=t", "--channels", "x_m"],
        &[
            "'x_m' is not in",
            "err_other.csv",
            "--map x_m=B_NAME",
            "X_pos",
        ],
    );
    fails_with(
        &[&good, &other, "--map", "time=t"],
        &["no channel in common", "--map"],
    );

    // Too little overlap: disjoint times, or a window outside the data.
    let late = write("err_late.csv", "time_s,x_m\n10,0\n11,1\n");
    fails_with(
        &[&good, &late],
        &["overlap in 0 of A's samples", "at least 2"],
    );
    fails_with(
        &[&good, &good, "--from", "4.9995"],
        &["overlap in 1 of A's samples", "--from 4.9995"],
    );

    let empty = write("err_empty.csv", "");
    fails_with(&[&good, &empty], &["err_empty.csv", "empty file"]);
    let header_only = write("err_header.csv", "time_s,x_m\n");
    fails_with(&[&good, &header_only], &["err_header.csv", "no data rows"]);
}

#[test]
fn usage_errors_exit_2() {
    let good = write("usage.csv", &our_trace());
    usage_error(&[]);
    usage_error(&[&good]);
    usage_error(&[&good, &good, "--csv", "--json"]);
    usage_error(&[&good, &good, "--map", "x_m"]);
    usage_error(&[&good, &good, "--map", "x_m=X*"]);
    usage_error(&[&good, &good, "--map", "x_m=X/0"]);
    usage_error(&[&good, &good, "--map", "x_m=a,x_m=b"]);
    usage_error(&[&good, &good, "--from", "2", "--to", "1"]);
    usage_error(&[&good, &good, "--from", "soon"]);
    usage_error(&[&good, &good, "--channels", "x_m,x_m"]);
    usage_error(&[&good, &good, "--bogus"]);
    let o = compare(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let help = stdout(&o);
    for part in [
        "--map",
        "B_NAME*FACTOR",
        "x_m=X_mm/1000",
        "eq. 8",
        "Exit status",
    ] {
        assert!(help.contains(part), "--help lacks {part}:\n{help}");
    }
}
