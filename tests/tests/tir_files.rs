//! Every shipped property file loads into a working model, and every broken one is refused
//! with an error that names the file, the line, the key and the value.

use yawlab_tests::{broken_tir, repo_root, shipped_tir_files};
use yawlab_tire::{Tire, TireError, TireInput, TireModel};

#[test]
fn every_shipped_file_loads_and_gives_plausible_forces() {
    let files = shipped_tir_files();
    assert_eq!(
        files.len(),
        11,
        "data/tir holds the eleven files of SOURCES.md"
    );
    let sources = std::fs::read_to_string(repo_root().join("data/tir/SOURCES.md")).unwrap();
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        assert!(sources.contains(&name), "{name} is listed in SOURCES.md");
        let tire = Tire::from_file(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let fz = tire.nominal_load_n();
        assert!(fz > 0.0 && tire.unloaded_radius_m() > 0.1, "{name}");
        // At the nominal load a real tire's peak friction is between 0.3 and 2.
        let peak = tire.peak_friction(fz);
        assert!(
            (0.3..2.0).contains(&peak.mu_x) && (0.3..2.0).contains(&peak.mu_y),
            "{name}: {peak:?}"
        );
        // Driving slip drives; a negative (ISO) slip angle, the wheel sliding to its right,
        // pushes to the left; forces below 2 Fz.
        let at = |kappa: f64, alpha_rad: f64| {
            tire.forces(&TireInput {
                fz_n: fz,
                kappa,
                alpha_rad,
                ..TireInput::default()
            })
        };
        let drive = at(0.1, 0.0);
        let corner = at(0.0, -0.1);
        assert!(
            drive.fx_n > 0.2 * fz && drive.fx_n < 2.0 * fz,
            "{name}: {drive:?}"
        );
        assert!(
            corner.fy_n > 0.2 * fz && corner.fy_n < 2.0 * fz,
            "{name}: {corner:?}"
        );
        assert!(
            at(-0.1, 0.0).fx_n < 0.0 && at(0.0, 0.1).fy_n < 0.0,
            "{name}"
        );
        let k = tire.slip_stiffness(fz);
        assert!(
            k.longitudinal_n > 5.0 * fz && k.cornering_n_per_rad > 5.0 * fz,
            "{name}: {k:?}"
        );
        let r = tire.relaxation_lengths(fz);
        assert!(r.longitudinal_m > 0.0 && r.lateral_m > 0.0, "{name}: {r:?}");
    }
}

/// What a broken file must be refused with: the error kind, the line, and a part of the
/// message (the key or the value).
fn refused(file: &str) -> (TireError, String) {
    let err = Tire::from_file(broken_tir(file)).expect_err(file);
    let msg = err.to_string();
    assert!(msg.contains(file), "the message names the file: {msg}");
    (err, msg)
}

#[test]
fn broken_files_are_refused_with_file_line_key_and_value() {
    let (e, m) = refused("unknown_format.tir");
    assert!(
        matches!(e, TireError::UnknownFormat { line: 23, .. }),
        "{m}"
    );
    assert!(
        m.contains("PROPERTY_FILE_FORMAT") && m.contains("PAC2099"),
        "{m}"
    );

    let (e, m) = refused("missing_coefficient.tir");
    assert!(matches!(e, TireError::Missing { .. }), "{m}");
    assert!(
        m.contains("A7") && m.contains("LATERAL_COEFFICIENTS"),
        "{m}"
    );

    let (e, m) = refused("bad_number.tir");
    assert!(matches!(e, TireError::BadNumber { line: 57, .. }), "{m}");
    assert!(m.contains("B4") && m.contains("1.76e2.5"), "{m}");

    let (e, m) = refused("unknown_unit.tir");
    assert!(matches!(e, TireError::UnknownUnit { line: 16, .. }), "{m}");
    assert!(
        m.contains("LENGTH") && m.contains("furlong") && m.contains("meter"),
        "{m}"
    );

    let (e, m) = refused("unclosed_section.tir");
    assert!(matches!(e, TireError::Syntax { line: 22, .. }), "{m}");

    let (e, m) = refused("unclosed_quote.tir");
    assert!(matches!(e, TireError::Syntax { line: 24, .. }), "{m}");
    assert!(m.contains("closing quote"), "{m}");

    let (e, m) = refused("no_format.tir");
    assert!(matches!(e, TireError::UnknownFormat { line: 0, .. }), "{m}");
    assert!(m.contains("(absent)"), "{m}");

    let (e, m) = refused("negative_radius.tir");
    assert!(matches!(e, TireError::BadValue { line: 27, .. }), "{m}");
    assert!(
        m.contains("UNLOADED_RADIUS") && m.contains("-0.3406"),
        "{m}"
    );

    let (e, m) = refused("duplicate_key.tir");
    assert!(
        matches!(
            e,
            TireError::Duplicate {
                line: 72,
                first_line: 71,
                ..
            }
        ),
        "{m}"
    );
    assert!(m.contains("C5"), "{m}");

    let (e, m) = refused("bad_tyreside.tir");
    assert!(matches!(e, TireError::BadValue { line: 24, .. }), "{m}");
    assert!(m.contains("MIDDLE"), "{m}");

    let (e, m) = refused("bad_fittyp.tir");
    assert!(matches!(e, TireError::UnknownFormat { line: 3, .. }), "{m}");
    assert!(m.contains("FITTYP") && m.contains("99"), "{m}");

    let (e, m) = refused("not_a_tir.tir");
    assert!(matches!(e, TireError::Syntax { line: 1, .. }), "{m}");
}

#[test]
fn a_missing_magic_formula_coefficient_is_named() {
    // The sedan's PAC2002 file without its cornering stiffness PKY1.
    let text = std::fs::read_to_string(repo_root().join("data/tir/Sedan_Pac02Tire.tir")).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("PKY1"))
        .map(|l| format!("{l}\n"))
        .collect();
    let file = yawlab_tire::tir::TirFile::parse(&text, "sedan_without_pky1.tir").unwrap();
    let err = Tire::from_tir(&file).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, TireError::Missing { .. }), "{msg}");
    assert!(
        msg.contains("sedan_without_pky1.tir") && msg.contains("PKY1"),
        "{msg}"
    );
}

#[test]
fn a_file_that_is_not_there() {
    let err = Tire::from_file(broken_tir("does_not_exist.tir")).unwrap_err();
    assert!(matches!(err, TireError::Io { .. }));
    assert!(err.to_string().contains("does_not_exist.tir"));
}

#[test]
fn units_section_converts_dimensional_keys_to_si() {
    // The seed file written in millimetres and kilonewtons is the same tire.
    let si = std::fs::read_to_string(repo_root().join("data/tir/seed_car_pac89.tir")).unwrap();
    let replaced: String = si
        .lines()
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            match key {
                "LENGTH" => "LENGTH = 'mm'".to_string(),
                "FORCE" => "FORCE = 'kN'".to_string(),
                "UNLOADED_RADIUS" => "UNLOADED_RADIUS = 340.6".to_string(),
                "VERTICAL_STIFFNESS" => "VERTICAL_STIFFNESS = 0.2 $ kN/mm".to_string(),
                "LATERAL_STIFFNESS" => "LATERAL_STIFFNESS = 0.19 $ kN/mm".to_string(),
                _ => l.to_string(),
            }
        })
        .map(|l| l + "\n")
        .collect();
    let parse = |text: &str| {
        Tire::from_tir(&yawlab_tire::tir::TirFile::parse(text, "t.tir").unwrap()).unwrap()
    };
    let (a, b) = (parse(&si), parse(&replaced));
    assert!((b.unloaded_radius_m() - 0.3406).abs() < 1e-12);
    assert!((b.vertical_stiffness_n_per_m() - 2e5).abs() < 1e-6);
    let i = TireInput {
        fz_n: 3000.0,
        kappa: -0.05,
        alpha_rad: 0.07,
        ..TireInput::default()
    };
    let (fa, fb) = (a.forces(&i), b.forces(&i));
    assert!((fa.mz_nm - fb.mz_nm).abs() < 1e-9 && (fa.my_nm - fb.my_nm).abs() < 1e-9);
    assert!(
        (a.effective_rolling_radius_m(3000.0, 50.0) - b.effective_rolling_radius_m(3000.0, 50.0))
            .abs()
            < 1e-12
    );
}
