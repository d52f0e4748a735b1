//! Magic Formula (PAC2002 / MF 5.2, MF 6.1, MF 6.2) against its own formulas, a peer
//! implementation (mfeval) and the invariants the vehicle relies on.

use yawlab_tire::tir::TirFile;
use yawlab_tire::{
    detect_format, MagicFormula, MfVersion, Side, SlipMode, Tire, TireError, TireFormat, TireInput,
    TireModel,
};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tir");

/// Every shipped Magic Formula file and the version it must be read as.
const MF_FILES: [(&str, MfVersion); 9] = [
    ("Sedan_Pac02Tire", MfVersion::Pac2002),
    ("Generic_Pac02Tire", MfVersion::Pac2002),
    ("HMMWV_Pac02Tire", MfVersion::Pac2002),
    ("mf_185_80R14", MfVersion::Pac2002),
    ("335_65R22_5_G275MSA_70psi", MfVersion::Mf52),
    ("MagicFormula52_Paramerters", MfVersion::Mf52),
    ("MagicFormula61_Paramerters", MfVersion::Mf61),
    ("MagicFormula62_Paramerters", MfVersion::Mf62),
    ("PacejkaBook_Defaults", MfVersion::Mf61),
];

/// Coefficients that shift the pure-slip curves away from the origin (and camber's own
/// shifts, irrelevant at zero camber but zeroed for clarity).
const SHIFT_KEYS: [&str; 11] = [
    "PHX1", "PHX2", "PVX1", "PVX2", "PHY1", "PHY2", "PHY3", "PVY1", "PVY2", "PVY3", "PVY4",
];

fn text(name: &str) -> String {
    let bytes = std::fs::read(format!("{DATA}/{name}.tir")).expect("shipped file");
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The file text with `KEY = value` lines replaced (keys any case; an empty value removes
/// the line; a key that is absent is appended, unless set to 0, which absent means).
fn edited(name: &str, changes: &[(&str, &str)]) -> String {
    let mut out = String::new();
    let mut seen = vec![false; changes.len()];
    for line in text(name).lines() {
        let key = line
            .split_once('=')
            .map(|(k, _)| k.trim().to_ascii_uppercase())
            .unwrap_or_default();
        match changes
            .iter()
            .position(|(k, _)| k.eq_ignore_ascii_case(&key))
        {
            Some(i) => {
                seen[i] = true;
                if !changes[i].1.is_empty() {
                    out.push_str(&format!("{key} = {}\n", changes[i].1));
                }
            }
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    for (i, (k, v)) in changes.iter().enumerate() {
        if !seen[i] && *v != "0" && !v.is_empty() {
            out.push_str(&format!("{k} = {v}\n"));
        }
    }
    out
}

#[allow(clippy::result_large_err)] // TireError is the crate's error type
fn parse(text: &str, name: &str) -> Result<MagicFormula, TireError> {
    let file = TirFile::parse(text, name)?;
    match detect_format(&file)? {
        TireFormat::MagicFormula(v) => MagicFormula::from_tir(&file, v),
        TireFormat::Pac89 => panic!("{name} is not a Magic Formula file"),
    }
}

fn load(name: &str) -> MagicFormula {
    parse(&text(name), name).unwrap_or_else(|e| panic!("{e}"))
}

fn with(name: &str, changes: &[(&str, &str)]) -> MagicFormula {
    parse(&edited(name, changes), name).unwrap_or_else(|e| panic!("{e}"))
}

fn without_shifts(name: &str, extra: &[&str]) -> MagicFormula {
    let changes: Vec<(&str, &str)> = SHIFT_KEYS.iter().chain(extra).map(|k| (*k, "0")).collect();
    with(name, &changes)
}

fn number(name: &str, key: &str) -> f64 {
    TirFile::parse(&text(name), name)
        .unwrap()
        .number(key)
        .unwrap()
        .unwrap_or(0.0)
}

/// True when the file has ply-steer / conicity offsets (PHY1, PVY1, ...): not mirror-symmetric.
fn asymmetric(name: &str) -> bool {
    ["PHY1", "PHY2", "PVY1", "PVY2", "QSX1", "QDZ6", "QHZ1"]
        .iter()
        .any(|k| number(name, k) != 0.0)
}

fn input(fz: f64, kappa: f64, alpha: f64, gamma: f64, vx: f64) -> TireInput {
    TireInput {
        fz_n: fz,
        kappa,
        alpha_rad: alpha,
        gamma_rad: gamma,
        vx_mps: vx,
        mu: 1.0,
    }
}

fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Maximum of |f| over [lo, hi]: a dense sweep, then golden-section refinement around the
/// best sample (the Magic Formula has one peak per side of the origin).
fn peak_abs(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 20_000;
    let step = (hi - lo) / n as f64;
    let (mut best_x, mut best) = (lo, 0.0);
    for i in 0..=n {
        let x = lo + i as f64 * step;
        let v = f(x).abs();
        if v > best {
            (best_x, best) = (x, v);
        }
    }
    let (mut a, mut b) = (best_x - step, best_x + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if f(c).abs() > f(d).abs() {
            b = d;
        } else {
            a = c;
        }
    }
    best.max(f(0.5 * (a + b)).abs())
}

#[test]
fn every_shipped_mf_file_loads_as_its_version() {
    for (name, version) in MF_FILES {
        let tire = load(name);
        assert_eq!(tire.version(), version, "{name}");
        assert_eq!(tire.describe().model, version.name(), "{name}");
        // Through the generic entry point as well.
        let t = Tire::from_file(format!("{DATA}/{name}.tir")).unwrap();
        assert!(matches!(t, Tire::MagicFormula(_)), "{name}");
        let fz = tire.nominal_load_n();
        let f = tire.forces(&input(fz, 0.05, -0.05, 0.02, 20.0));
        assert!(
            f.is_finite() && f.fx_n > 0.0 && f.fy_n > 0.0,
            "{name}: {f:?}"
        );
    }
    // The documented defaults of the one file without TYRESIDE / with FE_METHOD.
    let d = load("335_65R22_5_G275MSA_70psi").describe();
    assert_eq!(d.measured_side, Side::Left);
    assert!(d.combined_slip.contains("FE_METHOD"), "{}", d.combined_slip);
    let d = load("Sedan_Pac02Tire").describe();
    assert!(
        d.combined_slip.contains("friction ellipse"),
        "{}",
        d.combined_slip
    );
    let d = load("MagicFormula61_Paramerters").describe();
    assert_eq!(d.combined_slip, "MF weighting functions (Gxa, Gyk, SVyk)");
    assert_eq!(
        load("PacejkaBook_Defaults").describe().measured_side,
        Side::Left
    );
}

/// The slope of the pure-slip force at zero slip equals the slip stiffness of the formula
/// (Kxk = Bx Cx Dx, Kya = By Cy Dy), for loads around nominal. Shifts are zeroed so that the
/// zero of the Magic Formula's argument is at zero slip; central differences, h = 1e-6,
/// whose truncation error is ~1e-10 relative: tolerance 1e-6.
#[test]
fn zero_slip_slope_equals_slip_stiffness() {
    for (name, _) in MF_FILES {
        let tire = without_shifts(name, &[]);
        let vx = 30.0;
        for factor in [0.5, 1.0, 1.6] {
            let fz = factor * tire.nominal_load_n();
            let k = tire.slip_stiffness(fz);
            assert!(k.longitudinal_n > 0.0, "{name}: {k:?}");
            assert!(k.cornering_n_per_rad > 0.0, "{name}: {k:?}");
            let h = 1e-6;
            let fx = |kappa| {
                tire.evaluate(&input(fz, kappa, 0.0, 0.0, vx), SlipMode::Pure)
                    .fx_n
            };
            let fy = |alpha| {
                tire.evaluate(&input(fz, 0.0, alpha, 0.0, vx), SlipMode::Pure)
                    .fy_n
            };
            let slope_x = (fx(h) - fx(-h)) / (2.0 * h);
            let slope_y = (fy(h) - fy(-h)) / (2.0 * h);
            assert!(
                rel_err(slope_x, k.longitudinal_n) < 1e-6,
                "{name} Fz={fz}: dFx/dkappa {slope_x} vs Kxk {}",
                k.longitudinal_n
            );
            // ISO-W: dFy/dalpha = Kya < 0; slip_stiffness reports its magnitude.
            assert!(
                rel_err(-slope_y, k.cornering_n_per_rad) < 1e-6,
                "{name} Fz={fz}: dFy/dalpha {slope_y} vs Kya {}",
                k.cornering_n_per_rad
            );
        }
    }
}

/// Without shifts and camber the pure-slip peak is D = mu_peak Fz, and the road friction
/// multiplier scales it like LMUX / LMUY. The peak is located by a sweep and refined, so the
/// only error left is the optimiser's (~1e-12): tolerance 1e-6.
#[test]
fn pure_slip_peak_equals_d_times_mu() {
    for (name, _) in MF_FILES {
        let tire = without_shifts(name, &[]);
        for factor in [0.6, 1.0, 1.4] {
            let fz = factor * tire.nominal_load_n();
            let peak = tire.peak_friction(fz);
            for mu in [1.0, 0.5] {
                let at = |kappa: f64, alpha: f64| {
                    let i = TireInput {
                        mu,
                        ..input(fz, kappa, alpha, 0.0, 30.0)
                    };
                    tire.evaluate(&i, SlipMode::Pure)
                };
                let fx_peak = peak_abs(|k| at(k, 0.0).fx_n, -3.0, 3.0);
                let fy_peak = peak_abs(|a| at(0.0, a).fy_n, -1.5, 1.5);
                let (dx, dy) = (mu * peak.mu_x * fz, mu * peak.mu_y * fz);
                assert!(
                    rel_err(fx_peak, dx) < 1e-6,
                    "{name} Fz={fz} mu={mu}: max|Fx0| {fx_peak} vs Dx {dx}"
                );
                assert!(
                    rel_err(fy_peak, dy) < 1e-6,
                    "{name} Fz={fz} mu={mu}: max|Fy0| {fy_peak} vs Dy {dy}"
                );
            }
        }
    }
}

/// With the shifts, camber and the curvature asymmetry PEY3 (Ey depends on sgn(alpha_y)
/// through it) zeroed, Fy0 is odd in alpha. Exact up to rounding: tolerance 1e-12 relative.
#[test]
fn lateral_force_is_odd_without_shifts_and_camber() {
    for (name, _) in MF_FILES {
        let tire = without_shifts(name, &["PEY3"]);
        let fz = tire.nominal_load_n();
        for alpha in [0.01, 0.05, 0.1, 0.3, 0.8] {
            let f = |a| {
                tire.evaluate(&input(fz, 0.0, a, 0.0, 30.0), SlipMode::Pure)
                    .fy_n
            };
            let (p, n) = (f(alpha), f(-alpha));
            assert!(
                (p + n).abs() <= 1e-12 * p.abs(),
                "{name} alpha={alpha}: {p} vs {n}"
            );
        }
    }
}

/// Combined slip with the other slip zero is pure slip (Gxa(0) = Gyk(0) = 1, SVyk(0) = 0;
/// the friction ellipse likewise): equal to 1e-12 relative, with the files' own shifts,
/// with and without camber.
#[test]
fn combined_slip_reduces_to_pure_slip() {
    for (name, _) in MF_FILES {
        let tire = load(name);
        let fz = tire.nominal_load_n();
        for gamma in [0.0, 0.03] {
            for s in [-1.0, -0.2, -0.05, -0.01, 0.0, 0.01, 0.05, 0.2, 1.0] {
                let ix = input(fz, s, 0.0, gamma, 25.0);
                let (c, p) = (
                    tire.evaluate(&ix, SlipMode::Combined),
                    tire.evaluate(&ix, SlipMode::Pure),
                );
                assert!(
                    (c.fx_n - p.fx_n).abs() <= 1e-12 * p.fx_n.abs().max(1.0),
                    "{name} kappa={s} gamma={gamma}: {} vs {}",
                    c.fx_n,
                    p.fx_n
                );
                let iy = input(fz, 0.0, s * 0.5, gamma, 25.0);
                let (c, p) = (
                    tire.evaluate(&iy, SlipMode::Combined),
                    tire.evaluate(&iy, SlipMode::Pure),
                );
                assert!(
                    (c.fy_n - p.fy_n).abs() <= 1e-12 * p.fy_n.abs().max(1.0),
                    "{name} alpha={} gamma={gamma}: {} vs {}",
                    s * 0.5,
                    c.fy_n,
                    p.fy_n
                );
            }
        }
    }
}

/// The weighting functions of combined slip are `cos(..) / G0` (eqs. 4.E51, 4.E59), a cosine
/// over its value at zero slip, so combined slip never exceeds `|F0| / G0` (plus SVyk for
/// Fy). G0 differs from 1 only through the shifts RHX1, RHY1 + RHY2 dfz; it is recomputed
/// here from the file (eqs. 4.E52 and 4.E60-4.E65 at zero camber):
///
/// |Fx| <= |Fx0| / Gxa0 and |Fy| <= |Fy0| / Gyk0 + |SVyk|max, with |SVyk| <= |muy| Fz
/// (|RVY1| + |RVY2 dfz|) (eq. 4.E67), over kappa in [-1, 1] x alpha in [-0.3, 0.3] at three
/// loads, with 1e-9 relative + 1e-6 N for rounding. (The Generic PAC2002 file has RHY1 =
/// 0.028, so its Gyk reaches 1.07: combined Fy can exceed pure Fy by that much.) For the
/// friction ellipse, |F| <= max(|F0|, |F0(slip = 0)|) (see `combined`).
#[test]
fn combined_slip_does_not_exceed_pure_slip() {
    let g0 = |c: f64, b: f64, e: f64, sh: f64| {
        let x = b * sh;
        (c * (x - e * (x - x.atan())).atan()).cos()
    };
    for (name, _) in MF_FILES {
        let tire = load(name);
        let file = TirFile::parse(&text(name), name).unwrap();
        let n = |k| file.number(k).unwrap().unwrap_or(0.0);
        let scale = |k| file.number(k).unwrap().unwrap_or(1.0);
        // The input's slip angle is the file's (ISO) one.
        let sign = 1.0;
        let desc = tire.describe().combined_slip;
        let fe_x = desc.contains("friction ellipse") && !desc.starts_with("Fx: MF");
        let fe_y = desc.contains("friction ellipse") && !desc.starts_with("Fx: friction");
        let (lxal, lyka) = (scale("LXAL"), scale("LYKA"));
        let fz0 = tire.nominal_load_n();
        for factor in [0.5, 1.0, 1.5] {
            let fz = factor * fz0;
            let dfz = (fz - fz0) / fz0;
            let svyk_max = if fe_y {
                0.0
            } else {
                tire.peak_friction(fz).mu_y * fz * (n("RVY1").abs() + (n("RVY2") * dfz).abs())
            };
            let pure =
                |kappa, alpha| tire.evaluate(&input(fz, kappa, alpha, 0.0, 25.0), SlipMode::Pure);
            let (fx_res, fy_res) = (pure(0.0, 0.0).fx_n.abs(), pure(0.0, 0.0).fy_n.abs());
            for i in 0..=40 {
                let kappa = -1.0 + 0.05 * i as f64;
                for j in 0..=30 {
                    let alpha = -0.3 + 0.02 * j as f64;
                    let inp = input(fz, kappa, alpha, 0.0, 25.0);
                    let c = tire.evaluate(&inp, SlipMode::Combined);
                    let p = tire.evaluate(&inp, SlipMode::Pure);
                    let bound_x = if fe_x {
                        p.fx_n.abs().max(fx_res)
                    } else {
                        let bxa = n("RBX1") / (1.0 + (n("RBX2") * kappa).powi(2)).sqrt() * lxal;
                        let exa = (n("REX1") + n("REX2") * dfz).min(1.0);
                        p.fx_n.abs() / g0(n("RCX1"), bxa, exa, n("RHX1"))
                    };
                    let bound_y = if fe_y {
                        p.fy_n.abs().max(fy_res)
                    } else {
                        let a = sign * alpha;
                        let byk =
                            n("RBY1") / (1.0 + (n("RBY2") * (a - n("RBY3"))).powi(2)).sqrt() * lyka;
                        let eyk = (n("REY1") + n("REY2") * dfz).min(1.0);
                        let shyk = n("RHY1") + n("RHY2") * dfz;
                        p.fy_n.abs() / g0(n("RCY1"), byk, eyk, shyk) + svyk_max
                    };
                    assert!(
                        c.fx_n.abs() <= bound_x * (1.0 + 1e-9) + 1e-6,
                        "{name} {inp:?}: Fx {} vs Fx0 {} (bound {bound_x})",
                        c.fx_n,
                        p.fx_n
                    );
                    assert!(
                        c.fy_n.abs() <= bound_y * (1.0 + 1e-9) + 1e-6,
                        "{name} {inp:?}: Fy {} vs Fy0 {} (bound {bound_y})",
                        c.fy_n,
                        p.fy_n
                    );
                }
            }
        }
    }
}

/// Mounted on the side it was not measured on, a tire evaluates the mirrored input and
/// returns mirrored forces: Fy, Mz, Mx flip, Fx, My keep their values (exactly). Most files
/// are asymmetric (ply steer, conicity, camber terms), so this is not trivially true.
#[test]
fn mounted_on_the_other_side_mirrors() {
    for (name, other) in [
        ("Sedan_Pac02Tire", Side::Right),
        ("MagicFormula52_Paramerters", Side::Right),
        ("MagicFormula61_Paramerters", Side::Left),
        ("PacejkaBook_Defaults", Side::Right),
    ] {
        let measured = load(name);
        let measured_side = measured.describe().measured_side;
        assert_ne!(measured_side, other);
        let mounted = load(name).mounted_on(other);
        let same = load(name).mounted_on(measured_side);
        let inp = input(measured.nominal_load_n(), 0.04, 0.06, 0.03, 20.0);
        let a = mounted.forces(&inp);
        let b = measured.forces(&inp.mirrored());
        assert_eq!(a.fx_n, b.fx_n, "{name}");
        assert_eq!(a.my_nm, b.my_nm, "{name}");
        assert_eq!(a.fy_n, -b.fy_n, "{name}");
        assert_eq!(a.mz_nm, -b.mz_nm, "{name}");
        assert_eq!(a.mx_nm, -b.mx_nm, "{name}");
        // Mounting on the measured side changes nothing ...
        assert_eq!(same.forces(&inp), measured.forces(&inp), "{name}");
        // ... and where the tire is not symmetric, mirroring is visible (Pacejka's book
        // defaults have no offsets: mirror-symmetric).
        let plain = measured.forces(&inp);
        if asymmetric(name) {
            assert!((a.fy_n - plain.fy_n).abs() > 1.0, "{name}: {a:?} {plain:?}");
        }
        assert_eq!(mounted.describe().mounted_side, other);
    }
    // A negative USE_MODE mirrors the characteristics on the measured side.
    let tire = with("Sedan_Pac02Tire", &[("USE_MODE", "-4")]);
    let plain = load("Sedan_Pac02Tire");
    let inp = input(4000.0, 0.02, 0.05, 0.02, 20.0);
    assert_eq!(tire.forces(&inp), plain.forces(&inp.mirrored()).mirrored());
    let back = with("Sedan_Pac02Tire", &[("USE_MODE", "-4")]).mounted_on(Side::Right);
    assert_eq!(back.forces(&inp), plain.forces(&inp));
}

/// Peer values: MagicFormula61 / 62 / 52_Paramerters.tir (the mfeval 4.0 example files) at
/// Fz = FNOMIN, kappa = 0.05, ISO slip angle 0.05 rad, gamma = 0, Vx = LONGVL, INFLPRES =
/// NOMPRES, combined slip. The expected numbers were computed with a line-by-line Python
/// transcription of mfeval 4.0's `+mfeval/Solver.m` (calculateBasic, calculateFx0,
/// calculateFy0, calculateMz0, calculateFx, calculateFy, calculateMx, calculateMy,
/// calculateMz; useMode 111, so no alpha*, limits checked but not reached, Vx above VXLOW),
/// with mfeval's readTIR defaults for absent keys, in double precision.
///
/// These files use the ISO slip angle (negative cornering stiffness), so mfeval's alpha =
/// +0.05 is our `alpha_rad = -0.05` (see the module documentation of `mf`); forces and
/// moments are ISO-W in both. Tolerance 1e-6 relative: the remaining differences (~2e-9 on
/// Mz) come from mfeval's cos(alpha') = Vcx / (Vc + 1e-6) where we use cos(alpha).
#[test]
fn matches_mfeval_at_a_published_example_point() {
    // name, [Fx, Fy, Mz, Mx, My]
    let cases = [
        (
            "MagicFormula61_Paramerters",
            [
                6335.546410764523,
                -4857.123840971596,
                -159.27212170188326,
                44.263898914509525,
                -27.74387104128,
            ],
        ),
        (
            "MagicFormula62_Paramerters",
            [
                6335.546410764523,
                -4857.123840971596,
                -159.27212170188326,
                44.263898914509525,
                -27.74387104128,
            ],
        ),
        (
            "MagicFormula52_Paramerters",
            [
                5562.155749021088,
                -3288.2090233311933,
                71.33707199258626,
                -45.06499761509159,
                -37.6664,
            ],
        ),
    ];
    for (name, expected) in cases {
        let tire = load(name);
        let fz = number(name, "FNOMIN");
        let vx = number(name, "LONGVL");
        let f = tire.evaluate(&input(fz, 0.05, 0.05, 0.0, vx), SlipMode::Combined);
        let got = [f.fx_n, f.fy_n, f.mz_nm, f.mx_nm, f.my_nm];
        for (what, (g, e)) in ["Fx", "Fy", "Mz", "Mx", "My"]
            .iter()
            .zip(got.iter().zip(expected))
        {
            assert!(rel_err(*g, e) < 1e-6, "{name} {what}: {g} vs mfeval {e}");
        }
    }
    // The cornering stiffness mfeval reports (Kya, output column 26) is -141694.275 N/rad in
    // its ISO convention for MF 6.1; ours is dFy/d(alpha_rad).
    let k = load("MagicFormula61_Paramerters").slip_stiffness(6752.0);
    assert!(rel_err(k.cornering_n_per_rad, 141694.27508456522) < 1e-12);
    assert!(rel_err(k.longitudinal_n, 339976.43392) < 1e-12);
}

/// MF 6.1 pressure dependence: at INFLPRES = 1.2 NOMPRES (dpi = 0.2) and Fz = Fz0 the
/// cornering stiffness (eq. 4.E25) changes by (1 + PPY1 dpi) sin(PKY4 atan(1 / (PKY2 (1 +
/// PPY2 dpi)))) / sin(PKY4 atan(1 / PKY2)), and by exactly (1 + PPY1 dpi) when PPY2 = 0;
/// Kxk by (1 + PPX1 dpi + PPX2 dpi^2). Tolerance 1e-12 relative (same arithmetic).
#[test]
fn inflation_pressure_changes_stiffness_by_the_formula_factor() {
    let name = "MagicFormula61_Paramerters";
    let p0 = number(name, "NOMPRES");
    let dpi = 0.2;
    let (ppy1, ppy2, pky2, pky4) = (
        number(name, "PPY1"),
        number(name, "PPY2"),
        number(name, "PKY2"),
        number(name, "PKY4"),
    );
    let (ppx1, ppx2) = (number(name, "PPX1"), number(name, "PPX2"));
    let fz0 = number(name, "FNOMIN");

    let nominal = load(name);
    let high = load(name).with_inflation_pressure(1.2 * p0);
    assert_eq!(high.inflation_pressure_pa(), Some(1.2 * p0));
    let (k0, k1) = (nominal.slip_stiffness(fz0), high.slip_stiffness(fz0));
    let expected_y = (1.0 + ppy1 * dpi) * (pky4 * (1.0 / (pky2 * (1.0 + ppy2 * dpi))).atan()).sin()
        / (pky4 * (1.0 / pky2).atan()).sin();
    let ratio_y = k1.cornering_n_per_rad / k0.cornering_n_per_rad;
    assert!(
        rel_err(ratio_y, expected_y) < 1e-12,
        "{ratio_y} vs {expected_y}"
    );
    let ratio_x = k1.longitudinal_n / k0.longitudinal_n;
    let expected_x = 1.0 + ppx1 * dpi + ppx2 * dpi * dpi;
    assert!(
        rel_err(ratio_x, expected_x) < 1e-12,
        "{ratio_x} vs {expected_x}"
    );

    // Without PPY2 the factor is (1 + PPY1 dpi) alone.
    let flat0 = with(name, &[("PPY2", "0")]);
    let flat1 = with(name, &[("PPY2", "0")]).with_inflation_pressure(1.2 * p0);
    let ratio = flat1.slip_stiffness(fz0).cornering_n_per_rad
        / flat0.slip_stiffness(fz0).cornering_n_per_rad;
    assert!(rel_err(ratio, 1.0 + ppy1 * dpi) < 1e-12, "{ratio}");

    // INFLPRES in the file and with_inflation_pressure are the same thing.
    let from_file = with(name, &[("INFLPRES", &format!("{}", 1.2 * p0))]);
    let inp = input(fz0, 0.03, 0.04, 0.02, 20.0);
    assert_eq!(from_file.forces(&inp), high.forces(&inp));
    // And pressure does change the forces.
    assert!((nominal.forces(&inp).fy_n - high.forces(&inp).fy_n).abs() > 10.0);

    // MF 5.2 has no pressure dependence.
    let t52 = load("MagicFormula52_Paramerters");
    assert_eq!(t52.inflation_pressure_pa(), None);
    let f = t52.forces(&inp);
    assert_eq!(
        load("MagicFormula52_Paramerters")
            .with_inflation_pressure(4e5)
            .forces(&inp),
        f
    );
}

/// The contract every model keeps: no load, no force; no friction, no friction force;
/// finite everything for finite (even extreme) inputs.
#[test]
fn degenerate_and_extreme_inputs_stay_finite() {
    let extremes = [-1e9, -1e3, -1.0, -1e-12, 0.0, 1e-12, 0.3, 1.0, 1e3, 1e9];
    for (name, _) in MF_FILES {
        let tire = load(name);
        let fz0 = tire.nominal_load_n();
        for mode in [SlipMode::Pure, SlipMode::Combined] {
            let f = tire.evaluate(&input(0.0, 0.2, 0.1, 0.05, 20.0), mode);
            assert_eq!(f, Default::default(), "{name}");
            let f = tire.evaluate(&input(-500.0, 0.2, 0.1, 0.05, 20.0), mode);
            assert_eq!(
                (f.fx_n, f.fy_n, f.mz_nm, f.mx_nm, f.my_nm),
                (0.0, 0.0, 0.0, 0.0, 0.0)
            );
            let dry = TireInput {
                mu: 0.0,
                ..input(fz0, 0.2, 0.1, 0.05, 20.0)
            };
            let f = tire.evaluate(&dry, mode);
            assert!(f.is_finite(), "{name}: {f:?}");
            assert_eq!((f.fx_n, f.fy_n, f.mz_nm), (0.0, 0.0, 0.0), "{name}");
            for &fz in &[1e-9, 1.0, fz0, 50.0 * fz0, 1e12] {
                for &kappa in &extremes {
                    for &alpha in &extremes {
                        for &vx in &[-50.0, -0.5, 0.0, 0.3, 25.0, 1e6] {
                            for &mu in &[1e-7, 0.5, 1.0, 1e6] {
                                let i = TireInput {
                                    fz_n: fz,
                                    kappa,
                                    alpha_rad: alpha,
                                    gamma_rad: alpha * 0.1,
                                    vx_mps: vx,
                                    mu,
                                };
                                let f = tire.evaluate(&i, mode);
                                assert!(f.is_finite(), "{name} {i:?}: {f:?}");
                            }
                        }
                    }
                }
            }
        }
        for fz in [-1.0, 0.0, 1.0, fz0, 1e12] {
            assert!(tire.slip_stiffness(fz).longitudinal_n.is_finite());
            assert!(tire.peak_friction(fz).mu_y.is_finite());
            let r = tire.relaxation_lengths(fz);
            assert!(r.longitudinal_m.is_finite() && r.lateral_m.is_finite() && r.lateral_m >= 0.0);
            for omega in [-1e9, 0.0, 50.0, 1e9] {
                let re = tire.effective_rolling_radius_m(fz, omega);
                assert!(re.is_finite() && re > 0.0, "{name}: {re}");
            }
        }
    }
}

/// Below VXLOW the slip-independent offsets fade: a free-rolling, parked tire makes no
/// force that would creep the car, and rolling resistance vanishes at standstill.
#[test]
fn offsets_fade_at_standstill() {
    for (name, _) in MF_FILES {
        let tire = load(name);
        let f = tire.forces(&input(tire.nominal_load_n(), 0.0, 0.0, 0.0, 0.0));
        assert!(f.fx_n.abs() < 1e-9 && f.fy_n.abs() < 1e-9, "{name}: {f:?}");
        assert!(f.mz_nm.abs() < 1e-9 && f.my_nm == 0.0, "{name}: {f:?}");
        // At speed the same tire has its offsets (ply steer, conicity).
        if asymmetric(name) {
            let g = tire.forces(&input(tire.nominal_load_n(), 0.0, 0.0, 0.0, 20.0));
            assert!(g.fy_n != 0.0, "{name}: {g:?}");
        }
    }
}

#[test]
fn use_mode_selects_outputs_slip_mode_and_relaxation() {
    let t = load("MagicFormula61_Paramerters"); // 124
    assert_eq!(t.default_mode(), SlipMode::Combined);
    assert!(t.wants_relaxation());
    assert!(load("PacejkaBook_Defaults").wants_relaxation()); // 114
    assert!(load("MagicFormula52_Paramerters").wants_relaxation()); // 14
    let t = load("Sedan_Pac02Tire"); // 4
    assert!(!t.wants_relaxation());
    assert_eq!(t.default_mode(), SlipMode::Combined);

    let inp = input(9000.0, 0.05, 0.05, 0.02, 20.0);
    let pure = with("MagicFormula52_Paramerters", &[("USE_MODE", "3")]);
    assert_eq!(pure.default_mode(), SlipMode::Pure);
    assert_eq!(
        pure.forces(&inp),
        load("MagicFormula52_Paramerters").evaluate(&inp, SlipMode::Pure)
    );

    let fx_only = with("MagicFormula52_Paramerters", &[("USE_MODE", "1")]);
    let f = fx_only.forces(&inp);
    assert!(f.fx_n > 0.0 && f.my_nm < 0.0);
    assert_eq!((f.fy_n, f.mx_nm, f.mz_nm), (0.0, 0.0, 0.0));
    let fy_only = with("MagicFormula52_Paramerters", &[("USE_MODE", "12")]);
    assert!(fy_only.wants_relaxation());
    let f = fy_only.forces(&inp);
    assert!(f.fy_n < 0.0 && f.mz_nm != 0.0);
    assert_eq!((f.fx_n, f.my_nm), (0.0, 0.0));
    let none = with("MagicFormula52_Paramerters", &[("USE_MODE", "0")]);
    let f = none.forces(&inp);
    assert_eq!(f.fz_n, 9000.0);
    assert_eq!(
        (f.fx_n, f.fy_n, f.mx_nm, f.my_nm, f.mz_nm),
        (0.0, 0.0, 0.0, 0.0, 0.0)
    );

    for bad in ["7", "4.5"] {
        let e = parse(&edited("Sedan_Pac02Tire", &[("USE_MODE", bad)]), "s.tir").unwrap_err();
        assert!(
            matches!(e, TireError::BadValue { ref key, .. } if key == "USE_MODE"),
            "{e}"
        );
    }
}

#[test]
fn missing_and_invalid_coefficients_are_reported() {
    for (name, key) in [
        ("MagicFormula61_Paramerters", "PKY1"),
        ("MagicFormula61_Paramerters", "QDZ1"),
        ("Sedan_Pac02Tire", "FNOMIN"),
        ("Sedan_Pac02Tire", "PKY2"),
        ("MagicFormula52_Paramerters", "PCX1"),
        // MF 6.1 with nonzero PP* coefficients needs NOMPRES.
        ("MagicFormula61_Paramerters", "NOMPRES"),
    ] {
        let e = parse(&edited(name, &[(key, "")]), name).unwrap_err();
        assert!(
            matches!(e, TireError::Missing { key: ref k, .. } if k == key),
            "{name} without {key}: {e}"
        );
    }
    // Without any PP* coefficient NOMPRES may be absent.
    let no_pp: Vec<(&str, &str)> = [
        "PPX1", "PPX2", "PPX3", "PPX4", "PPY1", "PPY2", "PPY3", "PPY4", "PPY5", "PPZ1", "PPZ2",
        "PPMX1", "NOMPRES",
    ]
    .iter()
    .map(|k| (*k, ""))
    .collect();
    assert!(parse(&edited("MagicFormula61_Paramerters", &no_pp), "x").is_ok());

    for (key, value) in [
        ("FNOMIN", "0"),
        ("UNLOADED_RADIUS", "-0.3"),
        ("VXLOW", "-1"),
        ("TYRESIDE", "'MIDDLE'"),
        ("FE_METHOD", "'MAYBE'"),
    ] {
        let e = parse(&edited("Sedan_Pac02Tire", &[(key, value)]), "s.tir").unwrap_err();
        assert!(
            matches!(e, TireError::BadValue { key: ref k, .. } if k == key),
            "{key} = {value}: {e}"
        );
    }
    // VXLOW absent: 1 m/s, and said so.
    let t = with("Sedan_Pac02Tire", &[("VXLOW", "")]);
    assert_eq!(t.low_speed_threshold_mps(), 1.0);
    assert!(t.describe().notes.iter().any(|n| n.contains("VXLOW")));
}

/// Relaxation lengths: PAC2002 / MF 5.2 from PTX / PTY, MF 6.x from K / C, and the
/// documented default for a file without either. Same arithmetic: 1e-12 relative.
#[test]
fn relaxation_lengths_follow_the_version() {
    // Sedan (PAC2002) at Fz = Fz0' (dfz = 0): sigma_kappa = PTX1 LSGKP R0 Fz0'/FNOMIN,
    // sigma_alpha = PTY1 sin(2 atan(1 / PTY2)) R0 LFZO LSGAL.
    let name = "Sedan_Pac02Tire";
    let t = load(name);
    let (r0, lfzo) = (number(name, "UNLOADED_RADIUS"), number(name, "LFZO"));
    let s = t.relaxation_lengths(t.nominal_load_n());
    let sx = number(name, "PTX1") * r0 * lfzo;
    let sy = number(name, "PTY1") * (2.0 * (1.0 / number(name, "PTY2")).atan()).sin() * r0 * lfzo;
    assert!(rel_err(s.longitudinal_m, sx) < 1e-12, "{s:?} {sx}");
    assert!(rel_err(s.lateral_m, sy) < 1e-12, "{s:?} {sy}");

    // MF 6.1 at Fz0: Kxk / LONGITUDINAL_STIFFNESS and Kya / LATERAL_STIFFNESS.
    let name = "MagicFormula61_Paramerters";
    let t = load(name);
    let fz0 = t.nominal_load_n();
    let k = t.slip_stiffness(fz0);
    let s = t.relaxation_lengths(fz0);
    let sx = k.longitudinal_n / number(name, "LONGITUDINAL_STIFFNESS");
    let sy = k.cornering_n_per_rad / number(name, "LATERAL_STIFFNESS");
    assert!(rel_err(s.longitudinal_m, sx) < 1e-12, "{s:?} {sx}");
    assert!(rel_err(s.lateral_m, sy) < 1e-12, "{s:?} {sy}");

    // The truck file has PTX = PTY = 0 and no carcass stiffness: 0.5 R0 and R0.
    let name = "335_65R22_5_G275MSA_70psi";
    let t = load(name);
    let r0 = number(name, "UNLOADED_RADIUS");
    let s = t.relaxation_lengths(t.nominal_load_n());
    assert_eq!((s.longitudinal_m, s.lateral_m), (0.5 * r0, r0));
    assert!(t
        .describe()
        .notes
        .iter()
        .any(|n| n.contains("relaxation length")));
}

/// Effective rolling radius from BREFF / DREFF / FREFF, Q_RE0, Q_V1 and the vertical
/// stiffness (eq. 7 of Besselink et al. 2010), not the R0 - Fz / (3 Cz) estimate.
#[test]
fn effective_rolling_radius_uses_the_file_coefficients() {
    let name = "MagicFormula61_Paramerters";
    let t = load(name);
    let get = |k| number(name, k);
    let (r0, fz0, cz, v0) = (
        get("UNLOADED_RADIUS"),
        get("FNOMIN"),
        get("VERTICAL_STIFFNESS"),
        get("LONGVL"),
    );
    let omega = v0 / r0;
    let r_omega = r0 * (get("Q_RE0") + get("Q_V1"));
    let expected = r_omega - fz0 / cz * (get("DREFF") * get("BREFF").atan() + get("FREFF"));
    let re = t.effective_rolling_radius_m(fz0, omega);
    assert!(rel_err(re, expected) < 1e-12, "{re} vs {expected}");
    assert!((re - (r0 - fz0 / cz / 3.0)).abs() > 1e-4);
    assert_eq!(t.vertical_stiffness_n_per_m(), cz);
    // Free rolling radius grows with load less than the deflection: R_e < R0 under load.
    for (name, _) in MF_FILES {
        let t = load(name);
        let re = t.effective_rolling_radius_m(t.nominal_load_n(), 50.0);
        assert!(
            re < t.unloaded_radius_m() * 1.01 && re > 0.8 * t.unloaded_radius_m(),
            "{name}"
        );
    }
}

/// Physical signs in ISO-W for every file: driving slip pushes forward, a positive slip angle
/// (the wheel sliding to the left) pushes right and the aligning moment turns the wheel
/// towards its motion (Mz > 0), rolling resistance opposes rolling.
#[test]
fn signs_are_physical() {
    for (name, _) in MF_FILES {
        let tire = load(name);
        let fz = tire.nominal_load_n();
        let rolls = number(name, "QSY1") > 0.0; // Sedan_Pac02Tire has no rolling resistance
        let f = tire.forces(&input(fz, 0.1, 0.0, 0.0, 20.0));
        assert!(
            f.fx_n > 0.0 && (f.my_nm < 0.0 || !rolls && f.my_nm == 0.0),
            "{name}: {f:?}"
        );
        let f = tire.forces(&input(fz, -0.1, 0.0, 0.0, 20.0));
        assert!(f.fx_n < 0.0, "{name}: {f:?}");
        let f = tire.forces(&input(fz, 0.0, 0.03, 0.0, 20.0));
        assert!(f.fy_n < 0.0 && f.mz_nm > 0.0, "{name}: {f:?}");
        let f = tire.forces(&input(fz, 0.0, 0.0, 0.0, -20.0));
        assert!(f.my_nm > 0.0 || !rolls && f.my_nm == 0.0, "{name}: {f:?}");
    }
}
