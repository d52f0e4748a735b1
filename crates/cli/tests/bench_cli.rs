//! End-to-end tests of the `bench` binary: a small grid (2 controllers x 2 maneuvers x 2
//! roads) gives its report files, the same results whatever `--jobs`, error cells for runs
//! that cannot be built, and `--baseline` exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use yawlab_bench::results::Results;
use yawlab_bench::runner::Outcome;

const SMALL: [&str; 6] = [
    "--controllers",
    "none,pid",
    "--maneuvers",
    "lane_change,step_steer",
    "--roads",
    "dry,snow",
];

fn bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bench"))
        .args(args)
        .output()
        .expect("run the bench binary")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh folder of this test binary's temporary space.
fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bench_cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The small grid into `out` with `jobs` threads; must succeed.
fn small(out: &Path, jobs: &str, extra: &[&str]) -> Output {
    let out_s = out.to_str().unwrap();
    let mut args: Vec<&str> = SMALL.to_vec();
    args.extend(["--vehicles", "seed_car", "--out", out_s, "--jobs", jobs]);
    args.extend(extra);
    bench(&args)
}

#[test]
fn a_small_grid_writes_its_report_the_same_whatever_the_jobs() {
    let (one, two) = (tmp("jobs1"), tmp("jobs2"));
    for (dir, jobs) in [(&one, "1"), (&two, "2")] {
        let o = small(dir, jobs, &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        // Not a terminal: a plain line per run.
        assert_eq!(stderr(&o).matches("] ").count(), 8, "{}", stderr(&o));
    }
    let a = Results::read(&one.join("results.json")).unwrap();
    let b = Results::read(&two.join("results.json")).unwrap();
    assert_eq!(a.runs.len(), 8);
    assert_eq!((a.jobs, b.jobs), (1, 2));
    assert_eq!(a.without_timing(), b.without_timing());
    // Every run simulated, with its trace.
    for run in &a.runs {
        assert!(matches!(run.outcome, Outcome::Ran { .. }), "{}", run.id);
        let csv = one.join("runs").join(&run.id).join("trace.csv");
        assert!(csv.metadata().unwrap().len() > 10_000, "{}", csv.display());
    }
    // The JSON round-trips.
    let text = std::fs::read_to_string(one.join("results.json")).unwrap();
    let back: Results = serde_json::from_str(&text).unwrap();
    assert_eq!(back.to_json(), text);
    // The Markdown has the matrix: a table per condition with a row per maneuver.
    let md = std::fs::read_to_string(one.join("report.md")).unwrap();
    for heading in [
        "### seed_car, dry, nominal",
        "### seed_car, snow, nominal",
        "## Ranking",
    ] {
        assert!(md.contains(heading), "{heading}\n{md}");
    }
    assert!(md.contains("| maneuver | none | pid |"), "{md}");
    assert!(md.contains("| lane_change | pass | pass |"), "{md}");
    check_html(&one, a.runs.len());
}

#[test]
fn a_sampled_grid_gives_pass_rates_and_the_same_results_whatever_the_jobs() {
    let (one, two) = (tmp("samples1"), tmp("samples2"));
    for (dir, jobs) in [(&one, "1"), (&two, "2")] {
        let o = small(dir, jobs, &["--samples", "3", "--seed", "5"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let a = Results::read(&one.join("results.json")).unwrap();
    let b = Results::read(&two.join("results.json")).unwrap();
    assert_eq!(a.runs.len(), 24);
    assert_eq!((a.grid.samples, a.grid.seed), (Some(3), 5));
    assert_eq!(a.without_timing(), b.without_timing());
    // Each run carries its draw; the passive car and the PID meet the same ones.
    for run in &a.runs {
        let draw = run.cell.draw.as_ref().expect("a draw");
        assert!(
            run.id.ends_with(&format!("/s{}", draw.sample)),
            "{}",
            run.id
        );
        let twin = run.id.replacen("none/", "pid/", 1);
        let other = a.runs.iter().find(|r| r.id == twin).unwrap();
        assert_eq!(other.cell.draw.as_ref(), Some(draw));
    }
    // Traces only for each cell's worst and median sample: 1 or 2 of 3 per cell.
    let traces = a
        .runs
        .iter()
        .filter(|r| one.join("runs").join(&r.id).join("trace.csv").exists())
        .count();
    assert!((8..=16).contains(&traces), "{traces} traces");
    let md = std::fs::read_to_string(one.join("report.md")).unwrap();
    assert!(md.contains("## Samples"), "{md}");
    assert!(md.contains("3 samples per cell, drawn with seed 5"), "{md}");
    assert!(md.contains(" pass ("), "pass rates in the matrix\n{md}");
    // One matrix cell per cell of the grid, linked to its worst sample's page; the
    // criteria's distributions over the samples plotted against their limits, and no run
    // plotted on the page itself (it stays small whatever the number of samples).
    check_html(&one, 8);
    let html = std::fs::read_to_string(one.join("index.html")).unwrap();
    assert!(html.contains("<h3>Distributions</h3>"));
    assert!(html.contains("share of samples (%)"), "a distribution plot");
    assert!(!html.contains("<section class=\"run\""));
    let pages = a
        .runs
        .iter()
        .filter(|r| one.join("runs").join(&r.id).join("index.html").exists())
        .count();
    assert_eq!(pages, traces, "a page beside each trace");
    // Against itself: no change. Against a doctored baseline in which a cell that failed
    // every sample passed them all: its pass rate (0 of 3) is below the baseline's interval
    // (3 of 3: 44-100 %), a regression, exit 3.
    let results = one.join("results.json");
    let o = small(
        &tmp("samples3"),
        "2",
        &[
            "--samples",
            "3",
            "--seed",
            "5",
            "--baseline",
            results.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("0 regressions"), "{}", stderr(&o));
    let mut doctored = Results::read(&results).unwrap();
    let group = doctored
        .runs
        .iter()
        .map(|r| r.cell.group_id())
        .find(|g| {
            a.runs
                .iter()
                .filter(|r| &r.cell.group_id() == g)
                .all(|r| r.summary().is_some_and(|s| s.passed == Some(false)))
        })
        .expect("a cell that fails every sample (the passive car on snow)");
    for r in doctored
        .runs
        .iter_mut()
        .filter(|r| r.cell.group_id() == group)
    {
        if let Outcome::Ran { summary } = &mut r.outcome {
            summary.passed = Some(true);
        }
    }
    let path = one.join("doctored.json");
    std::fs::write(&path, doctored.to_json()).unwrap();
    let o = small(
        &tmp("samples4"),
        "2",
        &[
            "--samples",
            "3",
            "--seed",
            "5",
            "--baseline",
            path.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "Regression: {group} pass rate: 3/3 (44-100 %) -> 0/3 (0-56 %)"
        )),
        "{}",
        stderr(&o)
    );
}

/// `index.html` parses as XML; its matrix has a coloured, linked cell per run, each link
/// leads to that run's section (on the page, or for a sampled grid on the run's own page,
/// `runs/<id>/index.html`, well-formed too), and each section has its plots as SVG
/// elements.
fn check_html(dir: &Path, matrix_cells: usize) {
    fn parse(text: &str) -> roxmltree::Document<'_> {
        roxmltree::Document::parse_with_options(
            text,
            roxmltree::ParsingOptions {
                allow_dtd: true,
                ..roxmltree::ParsingOptions::default()
            },
        )
        .expect("the page is well-formed")
    }
    let text = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let doc = parse(&text);
    let cells: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("td") && n.attribute("class").is_some())
        .filter(|n| {
            n.ancestors()
                .any(|a| a.attribute("class") == Some("matrix"))
        })
        .collect();
    assert_eq!(cells.len(), matrix_cells);
    let check_section = |section: roxmltree::Node, target: &str| {
        // Six plots per run: trajectory, yaw rate, sideslip, steering, torques, friction.
        let svgs = section
            .descendants()
            .filter(|n| n.has_tag_name("svg"))
            .count();
        assert_eq!(svgs, 6, "{target}");
        // Every plot has labelled axes with units.
        for svg in section.descendants().filter(|n| n.has_tag_name("svg")) {
            let labels: Vec<&str> = svg
                .descendants()
                .filter(|n| n.attribute("class") == Some("axis"))
                .filter_map(|n| n.text())
                .collect();
            assert_eq!(labels.len(), 2, "{target}");
            assert!(labels.iter().all(|l| l.contains('(')), "{labels:?}");
        }
    };
    for cell in &cells {
        let class = cell.attribute("class").unwrap();
        assert!(
            ["pass", "fail", "error", "info", "mixed"].contains(&class),
            "{class}"
        );
        let link = cell.first_element_child().unwrap();
        let href = link.attribute("href").unwrap();
        if let Some(target) = href.strip_prefix('#') {
            let section = doc
                .descendants()
                .find(|n| n.attribute("id") == Some(target))
                .unwrap_or_else(|| panic!("no section {target}"));
            check_section(section, target);
        } else {
            let page =
                std::fs::read_to_string(dir.join(href)).unwrap_or_else(|e| panic!("{href}: {e}"));
            let page = parse(&page);
            let section = page
                .descendants()
                .find(|n| n.attribute("class") == Some("run"))
                .unwrap_or_else(|| panic!("no section in {href}"));
            check_section(section, href);
            // Its trace beside it, and the way back.
            let trace = href.replace("index.html", "trace.csv");
            assert!(dir.join(&trace).exists(), "{trace}");
            let back = page
                .descendants()
                .find(|n| n.has_tag_name("a"))
                .and_then(|a| a.attribute("href"))
                .unwrap();
            let back = dir.join(href).parent().unwrap().join(back);
            assert!(back.exists(), "{}", back.display());
        }
    }
    // The passive car on snow fails the lane change: a red (or, sampled, a mixed) cell.
    assert!(cells
        .iter()
        .any(|c| matches!(c.attribute("class"), Some("fail" | "mixed"))));
}

#[test]
fn a_run_that_cannot_be_built_is_an_error_cell_and_the_rest_goes_on() {
    let dir = tmp("error_cell");
    let grid = dir.join("grid.toml");
    std::fs::write(
        &grid,
        "controllers = [\"none\"]\nmaneuvers = [\"step_steer\"]\nvehicles = [\"seed_car\"]\n\
         roads = [\"dry\"]\n[[controller]]\nlabel = \"broken\"\nkind = \"pid\"\n\
         config = \"missing.toml\"\n",
    )
    .unwrap();
    let out = dir.join("report");
    let o = bench(&[
        "--grid",
        grid.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = Results::read(&out.join("results.json")).unwrap();
    assert_eq!(r.runs.len(), 2);
    assert!(matches!(r.runs[0].outcome, Outcome::Ran { .. }));
    match &r.runs[1].outcome {
        Outcome::Error { message } => assert!(message.contains("missing.toml"), "{message}"),
        other => panic!("{other:?}"),
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| step_steer | pass | error |"), "{md}");
}

#[test]
fn the_baseline_gates_on_a_pass_that_turned_into_a_fail() {
    let dir = tmp("baseline");
    let first = dir.join("first");
    let o = small(&first, "2", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let results = first.join("results.json");
    // Against itself: nothing changed, exit 0.
    let again = dir.join("again");
    let o = small(&again, "2", &["--baseline", results.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("0 regressions"), "{}", stderr(&o));
    // A doctored baseline where a failing run passed: a regression, exit 3, named.
    let mut doctored = Results::read(&results).unwrap();
    let failing = doctored
        .runs
        .iter_mut()
        .find_map(|r| match &mut r.outcome {
            Outcome::Ran { summary } if summary.passed == Some(false) => {
                summary.passed = Some(true);
                Some(r.id.clone())
            }
            _ => None,
        })
        .expect("the small grid has a failing run (the passive car on snow)");
    let path = dir.join("doctored.json");
    std::fs::write(&path, doctored.to_json()).unwrap();
    let o = small(
        &dir.join("now"),
        "2",
        &["--baseline", path.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("Regression: {failing} verdict: pass -> FAIL")),
        "{}",
        stderr(&o)
    );
    let md = std::fs::read_to_string(dir.join("now").join("report.md")).unwrap();
    assert!(md.contains("## Changes against the baseline"), "{md}");
    // A criterion the baseline had and the run no longer reports: listed as worse, and
    // not a regression (exit 0).
    let mut doctored = Results::read(&results).unwrap();
    let id = match &mut doctored.runs[0].outcome {
        Outcome::Ran { summary } => {
            summary
                .metrics
                .push(yawlab_sim::Metric::check("extra", 1.0, "m", "<= 2 m", true));
            doctored.runs[0].id.clone()
        }
        other => panic!("{other:?}"),
    };
    std::fs::write(&path, doctored.to_json()).unwrap();
    let o = small(
        &dir.join("gone"),
        "2",
        &["--baseline", path.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("Worse: {id} extra: 1 m -> not measured")),
        "{}",
        stderr(&o)
    );
    // A file that is not a results file: exit 1, named.
    std::fs::write(&path, "{}").unwrap();
    let o = small(
        &dir.join("bad"),
        "2",
        &["--baseline", path.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("doctored.json"), "{}", stderr(&o));
}

#[test]
fn unknown_names_are_usage_errors_with_the_valid_ones() {
    let o = bench(&[
        "--controllers",
        "nope",
        "--out",
        tmp("usage").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown controller 'nope'") && stderr(&o).contains("pid"));
    let o = bench(&["--roads", "ice", "--out", tmp("usage2").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("snow"), "{}", stderr(&o));
}

#[test]
fn the_random_sweep_writes_its_endings_and_refuses_bad_counts() {
    let out = tmp("random");
    let o = bench(&[
        "--random",
        "12",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("12 scenarios in"), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("random.json")).unwrap();
    let records: Vec<yawlab_bench::sweep::SweepRecord> = serde_json::from_str(&text).unwrap();
    assert_eq!(records.len(), 12);
    assert!(records
        .iter()
        .all(|r| ["completed", "spun", "left_course", "finished"].contains(&r.ending.as_str())));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| ending | runs |"), "{md}");
    for bad in ["0", "-3"] {
        let o = bench(&["--random", bad, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(1), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains("--random"), "{}", stderr(&o));
    }
    // Not with a grid's options.
    let o = bench(&["--random", "3", "--quick"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // --samples bad: refused naming the key.
    let o = bench(&["--quick", "--samples", "0", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("--samples"), "{}", stderr(&o));
}
