//! PAC89 against its own formulas worked by hand, and against the Magic Formula's closed-form
//! properties: zero-slip slope = BCD, peak = D (times the road friction), odd symmetry without
//! shifts and camber, friction-ellipse combined slip within the pure-slip envelope, TYRESIDE
//! mirroring, the Fx * Fy / k_y aligning-moment term (seed eqs. 6-7) and the low-speed fade.
//!
//! Coefficients: `data/tir/seed_car_pac89.tir` (the Adams/Tire PAC89 example set).

use yawlab_tire::tir::TirFile;
use yawlab_tire::{Pac89, Side, SlipMode, Tire, TireInput, TireModel};

const SEED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../data/tir/seed_car_pac89.tir"
);

fn seed_text() -> String {
    std::fs::read_to_string(SEED).unwrap()
}

/// The seed file with some keys given other values (whole line replaced).
fn with_keys(text: &str, keys: &[(&str, f64)]) -> String {
    text.lines()
        .map(|line| {
            let key = line.split('=').next().unwrap_or("").trim();
            match keys.iter().find(|(k, _)| k.eq_ignore_ascii_case(key)) {
                Some((k, v)) => format!("{k} = {v}"),
                None => line.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn pac89(text: &str) -> Pac89 {
    Pac89::from_tir(&TirFile::parse(text, "test.tir").unwrap()).unwrap()
}

/// The seed set with every horizontal and vertical shift and the camber terms at zero.
fn unshifted() -> Pac89 {
    let zero: Vec<(&str, f64)> = [
        "a8", "a9", "a10", "a11", "a12", "a13", "b9", "b10", "c11", "c12", "c13", "c14", "c15",
        "c16", "c17",
    ]
    .iter()
    .map(|k| (*k, 0.0))
    .collect();
    pac89(&with_keys(&seed_text(), &zero))
}

fn input(fz_n: f64, kappa: f64, alpha_deg: f64, gamma_deg: f64) -> TireInput {
    TireInput {
        fz_n,
        kappa,
        alpha_rad: alpha_deg.to_radians(),
        gamma_rad: gamma_deg.to_radians(),
        vx_mps: 20.0,
        mu: 1.0,
    }
}

fn close(actual: f64, expected: f64, rel: f64) -> bool {
    (actual - expected).abs() <= rel * expected.abs().max(1.0)
}

/// Reference values worked by hand from the PAC89 formulas of the module doc (Adams/Tire
/// help, "PAC89"), in the formulas' own axes (ISO-W Fy and Mz are their negatives), step by step in double precision with Python's `math` module:
/// Fz in kN, alpha and gamma in degrees, kappa in percent. For (Fz, alpha, gamma, kappa) =
/// (4 kN, 4 deg, 0, 5 %): Fy: C = 1.65, D = (a1*4 + a2)*4 = 4456, BCD = a3 sin(2 atan(4/a4))
/// = 1728.683274, B = 0.23511823, E = a6*4 + a7 = 0.689820, Sh = a9*4 + a10 = 0.057477 deg,
/// Sv = a12*4 + a13 = 11.116300 N; Fx: D = 5808.64, BCD = 830.687620, B = 0.08549486,
/// E = 0.018320, Sh = -0.0564 %; Mz: D = 49.586616, BCD = -38.813219, B = -0.33450248,
/// E = -0.934742, Sh = 0.056380, Sv = -3.734713.
#[test]
fn pure_slip_matches_hand_computed_values() {
    let tire = Tire::from_file(SEED).unwrap();
    // (Fz N, alpha deg, gamma deg, kappa, Fy N, Mz N*m, Fx N)
    let cases = [
        (
            4000.0,
            4.0,
            0.0,
            0.05,
            4050.0277111051655,
            -34.929775745095334,
            3599.32071333172,
        ),
        (
            3000.0,
            -2.0,
            1.0,
            -0.10,
            -2111.5292699406455,
            31.58754056907039,
            -4024.7168438462363,
        ),
        (
            2400.0,
            8.0,
            0.0,
            0.005,
            2809.6459395569022,
            -5.876305974214185,
            190.27084730299967,
        ),
    ];
    for (fz, alpha, gamma, kappa, fy, mz, fx) in cases {
        let lateral = tire.evaluate(&input(fz, 0.0, alpha, gamma), SlipMode::Pure);
        let longitudinal = tire.evaluate(&input(fz, kappa, 0.0, 0.0), SlipMode::Pure);
        assert!(
            close(lateral.fy_n, -fy, 1e-10),
            "Fy {} vs {fy}",
            lateral.fy_n
        );
        assert!(
            close(lateral.mz_nm, -mz, 1e-10),
            "Mz {} vs {mz}",
            lateral.mz_nm
        );
        assert!(
            close(longitudinal.fx_n, fx, 1e-10),
            "Fx {} vs {fx}",
            longitudinal.fx_n
        );
    }
}

#[test]
fn zero_slip_slope_is_bcd() {
    // Without shifts the Magic Formula's slope at zero slip is BCD (N/deg, N/%), reported in
    // SI by slip_stiffness. Central difference, step 1e-6 rad / 1e-7: truncation ~1e-9.
    let tire = unshifted();
    for fz in [1500.0, 3000.0, 4000.0, 6000.0] {
        let k = tire.slip_stiffness(fz);
        let h = 1e-6;
        let fy = |a: f64| {
            let mut i = input(fz, 0.0, 0.0, 0.0);
            i.alpha_rad = a;
            tire.evaluate(&i, SlipMode::Pure).fy_n
        };
        let slope = (fy(h) - fy(-h)) / (2.0 * h);
        assert!(
            close(-slope, k.cornering_n_per_rad, 1e-6),
            "{slope} vs {k:?}"
        );
        let fx = |s: f64| tire.evaluate(&input(fz, s, 0.0, 0.0), SlipMode::Pure).fx_n;
        let h = 1e-7;
        let slope = (fx(h) - fx(-h)) / (2.0 * h);
        assert!(close(slope, k.longitudinal_n, 1e-6), "{slope} vs {k:?}");
    }
    // The formula values themselves: BCD_y(4 kN) = 1728.683274 N/deg, BCD_x = 830.687620 N/%.
    let k = tire.slip_stiffness(4000.0);
    assert!(close(
        k.cornering_n_per_rad,
        1728.683274 * 180.0 / std::f64::consts::PI,
        1e-8
    ));
    assert!(close(k.longitudinal_n, 83068.7620, 1e-8));
}

#[test]
fn peak_is_d_times_mu() {
    let tire = unshifted();
    for mu in [1.0, 0.5, 0.2] {
        for fz in [2000.0, 4000.0] {
            let peak = tire.peak_friction(fz);
            let mut max_fy: f64 = 0.0;
            let mut max_fx: f64 = 0.0;
            for i in 0..=6000 {
                let s = i as f64 / 6000.0;
                let mut lat = input(fz, 0.0, 30.0 * s, 0.0);
                lat.mu = mu;
                let mut lon = input(fz, s, 0.0, 0.0);
                lon.mu = mu;
                max_fy = max_fy.max(tire.evaluate(&lat, SlipMode::Pure).fy_n.abs());
                max_fx = max_fx.max(tire.evaluate(&lon, SlipMode::Pure).fx_n);
            }
            // The sweep steps 0.005 deg / 1.7e-4: the maximum sits within 1e-5 of D.
            assert!(
                close(max_fy, mu * peak.mu_y * fz, 1e-5),
                "{max_fy} {mu} {fz}"
            );
            assert!(
                close(max_fx, mu * peak.mu_x * fz, 1e-5),
                "{max_fx} {mu} {fz}"
            );
        }
    }
    // mu keeps the slope: B grows as D shrinks.
    let k1 = tire.slip_stiffness(4000.0);
    let mut i = input(4000.0, 0.0, 0.0, 0.0);
    i.mu = 0.3;
    i.alpha_rad = 1e-6;
    let slope = tire.evaluate(&i, SlipMode::Pure).fy_n / 1e-6;
    assert!(close(-slope, k1.cornering_n_per_rad, 1e-6));
}

#[test]
fn lateral_force_and_aligning_moment_are_odd_without_shifts() {
    let tire = unshifted();
    for alpha in [0.5, 2.0, 6.0, 15.0, 40.0] {
        let p = tire.evaluate(&input(3500.0, 0.0, alpha, 0.0), SlipMode::Pure);
        let m = tire.evaluate(&input(3500.0, 0.0, -alpha, 0.0), SlipMode::Pure);
        assert!(close(p.fy_n, -m.fy_n, 1e-12) && close(p.mz_nm, -m.mz_nm, 1e-12));
        assert!(
            p.fy_n < 0.0,
            "ISO-W: a positive slip angle gives a negative Fy"
        );
    }
}

#[test]
fn combined_slip_reduces_to_pure_and_stays_inside_the_envelope() {
    let tire = Tire::from_file(SEED).unwrap();
    for fz in [1000.0, 2500.0, 5000.0] {
        for i in -20..=20 {
            let kappa = i as f64 * 0.05;
            let pure = tire.evaluate(&input(fz, kappa, 0.0, 0.0), SlipMode::Pure);
            let comb = tire.evaluate(&input(fz, kappa, 0.0, 0.0), SlipMode::Combined);
            assert_eq!(comb.fx_n, pure.fx_n, "alpha = 0: Fx is pure Fx");
            let alpha = i as f64;
            let pure = tire.evaluate(&input(fz, 0.0, alpha, 0.0), SlipMode::Pure);
            let comb = tire.evaluate(&input(fz, 0.0, alpha, 0.0), SlipMode::Combined);
            assert_eq!(comb.fy_n, pure.fy_n, "kappa = 0: Fy is pure Fy");
            for j in -12..=12 {
                let alpha = j as f64 * 1.5;
                let c = tire.evaluate(&input(fz, kappa, alpha, 0.0), SlipMode::Combined);
                let px = tire.evaluate(&input(fz, kappa, alpha, 0.0), SlipMode::Pure);
                let zero = tire.evaluate(&input(fz, 0.0, 0.0, 0.0), SlipMode::Pure);
                // Bounded by the pure curve, or by the zero-slip residual where that is larger.
                assert!(c.fx_n.abs() <= px.fx_n.abs().max(zero.fx_n.abs()) + 1e-9);
                assert!(c.fy_n.abs() <= px.fy_n.abs().max(zero.fy_n.abs()) + 1e-9);
                // And by the friction ellipse of the peaks (plus the residual).
                let peak = tire.peak_friction(fz);
                let ex = (c.fx_n.abs() - zero.fx_n.abs()).max(0.0) / (peak.mu_x * fz);
                let ey = (c.fy_n.abs() - zero.fy_n.abs()).max(0.0) / (peak.mu_y * fz);
                assert!(ex * ex + ey * ey <= 1.0 + 1e-9, "{kappa} {alpha}: {c:?}");
            }
        }
    }
}

#[test]
fn mirrored_on_the_other_side() {
    let left = Tire::from_file(SEED).unwrap();
    let right = left.clone().mounted_on(Side::Right);
    assert_eq!(left.describe().measured_side, Side::Left);
    let i = input(3000.0, 0.04, 3.0, 1.5);
    for mode in [SlipMode::Pure, SlipMode::Combined] {
        let l = left.evaluate(&i, mode);
        let r = right.evaluate(&i.mirrored(), mode);
        assert_eq!(r.fx_n, l.fx_n);
        assert_eq!(r.my_nm, l.my_nm);
        assert_eq!(r.fy_n, -l.fy_n);
        assert_eq!(r.mz_nm, -l.mz_nm);
        assert_eq!(r.mx_nm, -l.mx_nm);
    }
}

#[test]
fn fx_times_deflection_term_in_the_aligning_moment() {
    // Seed eqs. 6-7: the contact patch is deflected by Fy / k_y, and Fx acts at that lateral
    // offset: Mz = Mz' - Fx * Fy / k_y (ISO-W). Compare with a carcass 1e6 times stiffer.
    let text = seed_text();
    let soft = pac89(&text);
    let stiff = pac89(&with_keys(&text, &[("LATERAL_STIFFNESS", 1.9e11)]));
    // alpha = -4 deg (ISO): the wheel slides to the right, so Fy > 0 and Mz < 0.
    let i = input(4000.0, -0.05, -4.0, 0.0);
    let a = soft.evaluate(&i, SlipMode::Combined);
    let b = stiff.evaluate(&i, SlipMode::Combined);
    let expected = -a.fx_n * a.fy_n / 190000.0;
    assert!(
        close(a.mz_nm - b.mz_nm, expected, 1e-5),
        "{} vs {expected}",
        a.mz_nm - b.mz_nm
    );
    // The vertical load acts at the deflected patch: Mx = Fz * Fy / k_y.
    assert!(close(a.mx_nm, 4000.0 * a.fy_n / 190000.0, 1e-9), "{a:?}");
    // Braking (Fx < 0) with Fy > 0 raises the (negative) aligning moment towards zero.
    let free = soft.evaluate(&input(4000.0, 0.0, -4.0, 0.0), SlipMode::Combined);
    assert!(a.fx_n < 0.0 && a.fy_n > 0.0 && free.mz_nm < 0.0 && a.mz_nm > b.mz_nm);
}

#[test]
fn parked_tire_makes_no_creeping_force_and_low_speed_is_continuous() {
    let tire = Tire::from_file(SEED).unwrap();
    let mut parked = input(2400.0, 0.0, 0.0, 0.0);
    parked.vx_mps = 0.0;
    let f = tire.forces(&parked);
    assert_eq!((f.fx_n, f.fy_n, f.mz_nm, f.my_nm), (0.0, 0.0, 0.0, 0.0));
    let vx_low = tire.low_speed_threshold_mps();
    let at = |vx: f64| {
        let mut i = input(2400.0, 0.02, 1.0, 0.5);
        i.vx_mps = vx;
        tire.forces(&i)
    };
    let (below, above) = (at(vx_low - 1e-9), at(vx_low + 1e-9));
    assert!((below.fy_n - above.fy_n).abs() < 1e-4 && (below.fx_n - above.fx_n).abs() < 1e-4);
}

#[test]
fn no_load_or_no_friction_gives_no_force() {
    let tire = Tire::from_file(SEED).unwrap();
    let f = tire.forces(&input(0.0, 0.1, 5.0, 1.0));
    assert_eq!(f, Default::default());
    let mut ice = input(3000.0, 0.1, 5.0, 1.0);
    ice.mu = 0.0;
    let f = tire.forces(&ice);
    assert!(f.is_finite() && f.fx_n == 0.0 && f.fy_n == 0.0 && f.mz_nm == 0.0);
}
