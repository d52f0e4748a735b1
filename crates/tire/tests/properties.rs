//! Property tests over every shipped model: for any load, slip, camber, speed and road
//! friction the forces are finite, bounded by a small multiple of mu * Fz, and continuous
//! across zero slip and across the low-speed threshold VXLOW.

use std::sync::LazyLock;

use proptest::prelude::*;
use yawlab_tire::{SlipMode, Tire, TireForces, TireInput, TireModel};

static TIRES: LazyLock<Vec<(String, Tire)>> = LazyLock::new(|| {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tir");
    let mut tires: Vec<(String, Tire)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "tir"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            let tire = Tire::from_file(&p).unwrap_or_else(|e| panic!("{e}"));
            (name, tire)
        })
        .collect();
    tires.sort_by(|a, b| a.0.cmp(&b.0));
    tires
});

/// An operating point with the load given as a fraction of the tire's nominal load.
#[derive(Clone, Copy, Debug)]
struct Point {
    load: f64,
    kappa: f64,
    alpha: f64,
    gamma: f64,
    vx: f64,
    mu: f64,
}

impl Point {
    fn input(&self, tire: &Tire) -> TireInput {
        TireInput {
            fz_n: self.load * tire.nominal_load_n(),
            kappa: self.kappa,
            alpha_rad: self.alpha,
            gamma_rad: self.gamma,
            vx_mps: self.vx,
            mu: self.mu,
        }
    }
}

fn point() -> impl Strategy<Value = Point> {
    (
        0.0..3.0f64,
        -1.0..1.0f64,
        -1.4..1.4f64,
        -0.15..0.15f64,
        -60.0..60.0f64,
        0.1..1.2f64,
    )
        .prop_map(|(load, kappa, alpha, gamma, vx, mu)| Point {
            load,
            kappa,
            alpha,
            gamma,
            vx,
            mu,
        })
}

fn both_modes(tire: &Tire, i: &TireInput) -> [TireForces; 2] {
    [
        tire.evaluate(i, SlipMode::Pure),
        tire.evaluate(i, SlipMode::Combined),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn forces_are_finite_and_bounded_by_friction(p in point()) {
        for (name, tire) in TIRES.iter() {
            let i = p.input(tire);
            for f in both_modes(tire, &i) {
                prop_assert!(f.is_finite(), "{name} {p:?}: {f:?}");
                // Peak friction of real tires is below ~1.8; 2.5 mu Fz leaves room for the
                // load-dependent offsets without letting a runaway formula through.
                let bound = 2.5 * p.mu * i.fz_n + 1e-9;
                prop_assert!(f.fx_n.abs() <= bound, "{name} {p:?}: Fx {f:?}");
                prop_assert!(f.fy_n.abs() <= bound, "{name} {p:?}: Fy {f:?}");
                // Moments: lever arms are below the tire radius.
                let arm = tire.unloaded_radius_m();
                prop_assert!(f.mz_nm.abs() <= 2.5 * arm * i.fz_n.max(1.0), "{name} {p:?}: {f:?}");
                prop_assert!(f.mx_nm.abs() <= 2.5 * arm * i.fz_n.max(1.0), "{name} {p:?}: {f:?}");
            }
        }
    }

    #[test]
    fn any_input_of_finite_numbers_gives_finite_forces(
        fz in -1e5..1e6f64, kappa in -50.0..50.0f64, alpha in -3.2..3.2f64,
        gamma in -1.0..1.0f64, vx in -100.0..100.0f64, mu in -1.0..3.0f64,
    ) {
        let i = TireInput { fz_n: fz, kappa, alpha_rad: alpha, gamma_rad: gamma, vx_mps: vx, mu };
        for (name, tire) in TIRES.iter() {
            for f in both_modes(tire, &i) {
                prop_assert!(f.is_finite(), "{name} {i:?}: {f:?}");
            }
        }
    }

    #[test]
    fn continuous_across_zero_slip(p in point()) {
        // Step 2e-7 across zero of one slip, the other held: the change is at most the
        // slip stiffness times the step (twice, for margin), plus rounding, or, where the
        // force is steeper than that (in combined slip the other slip's vertical shift, e.g.
        // MF 6.1's SVyk, can make dFy/dkappa several times the slip stiffnesses), no more
        // than the change over ten times the step scales down to (a jump would not scale).
        let h = 1e-7;
        for (name, tire) in TIRES.iter() {
            let i = p.input(tire);
            let k = tire.slip_stiffness(i.fz_n.max(1.0));
            let rounding = 1e-6 * i.fz_n.max(1.0);
            let stiff = 2.0 * k.longitudinal_n.abs().max(k.cornering_n_per_rad.abs()) * 2.0 * h
                + rounding;
            for mode in [SlipMode::Pure, SlipMode::Combined] {
                let at = |kappa: f64, alpha: f64| {
                    tire.evaluate(&TireInput { kappa, alpha_rad: alpha, ..i }, mode)
                };
                for (a, b, a10, b10) in [
                    (at(-h, i.alpha_rad), at(h, i.alpha_rad), at(-10.0 * h, i.alpha_rad), at(10.0 * h, i.alpha_rad)),
                    (at(i.kappa, -h), at(i.kappa, h), at(i.kappa, -10.0 * h), at(i.kappa, 10.0 * h)),
                ] {
                    let fx_bound = stiff.max(0.2 * (a10.fx_n - b10.fx_n).abs() + rounding);
                    let fy_bound = stiff.max(0.2 * (a10.fy_n - b10.fy_n).abs() + rounding);
                    prop_assert!((a.fx_n - b.fx_n).abs() <= fx_bound, "{name} {mode:?} {p:?}: {a:?} {b:?}");
                    prop_assert!((a.fy_n - b.fy_n).abs() <= fy_bound, "{name} {mode:?} {p:?}: {a:?} {b:?}");
                }
            }
        }
    }

    #[test]
    fn continuous_across_the_low_speed_threshold(p in point(), sign in prop::bool::ANY) {
        for (name, tire) in TIRES.iter() {
            let v = tire.low_speed_threshold_mps() * if sign { 1.0 } else { -1.0 };
            let i = p.input(tire);
            let a = tire.forces(&TireInput { vx_mps: v * (1.0 - 1e-9), ..i });
            let b = tire.forces(&TireInput { vx_mps: v * (1.0 + 1e-9), ..i });
            let tol = 1e-5 * i.fz_n.max(1.0);
            prop_assert!((a.fx_n - b.fx_n).abs() <= tol, "{name} {p:?}: {a:?} {b:?}");
            prop_assert!((a.fy_n - b.fy_n).abs() <= tol, "{name} {p:?}: {a:?} {b:?}");
            prop_assert!((a.mz_nm - b.mz_nm).abs() <= tol, "{name} {p:?}: {a:?} {b:?}");
            prop_assert!((a.my_nm - b.my_nm).abs() <= tol, "{name} {p:?}: {a:?} {b:?}");
        }
    }
}

/// The points the property tests once found (kept so they are checked on every run, not
/// only when the random search meets them again): PAC89 at a load of a few newtons on a
/// low-friction road (its load-independent shift a13 exceeded the friction bound), and MF 6.1
/// in combined slip at 7 deg camber, where Fy is steep in kappa through SVyk.
#[test]
fn points_the_property_tests_found() {
    let find = |file: &str| {
        &TIRES
            .iter()
            .find(|(n, _)| n == file)
            .unwrap_or_else(|| panic!("{file}"))
            .1
    };
    let pac89 = find("seed_car_pac89.tir");
    let p = Point {
        load: 0.00014398746156957546,
        kappa: 0.0,
        alpha: 0.0,
        gamma: 0.0,
        vx: 41.84790121192843,
        mu: 0.1,
    };
    let i = p.input(pac89);
    for f in both_modes(pac89, &i) {
        let bound = 2.5 * p.mu * i.fz_n + 1e-9;
        assert!(f.fx_n.abs() <= bound && f.fy_n.abs() <= bound, "{f:?}");
    }
    let mf61 = find("MagicFormula61_Paramerters.tir");
    let i = Point {
        load: 2.7753788063932228,
        kappa: 0.0,
        alpha: 0.0,
        gamma: 0.1214053836081397,
        vx: 39.620535110286546,
        mu: 1.0609441017088022,
    }
    .input(mf61);
    let fy = |kappa: f64| {
        mf61.evaluate(&TireInput { kappa, ..i }, SlipMode::Combined)
            .fy_n
    };
    // Linear across zero: the change over 2e-7 is a tenth of the change over 2e-6.
    let (small, large) = (fy(1e-7) - fy(-1e-7), fy(1e-6) - fy(-1e-6));
    assert!((small / large - 0.1).abs() < 1e-3, "{small} {large}");
}
