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
        // slip stiffness times the step (twice, for margin), plus rounding.
        let h = 1e-7;
        for (name, tire) in TIRES.iter() {
            let i = p.input(tire);
            let k = tire.slip_stiffness(i.fz_n.max(1.0));
            let stiff = 2.0 * k.longitudinal_n.abs().max(k.cornering_n_per_rad.abs()) * 2.0 * h
                + 1e-6 * i.fz_n.max(1.0);
            for mode in [SlipMode::Pure, SlipMode::Combined] {
                let a = tire.evaluate(&TireInput { kappa: -h, ..i }, mode);
                let b = tire.evaluate(&TireInput { kappa: h, ..i }, mode);
                prop_assert!((a.fx_n - b.fx_n).abs() <= stiff, "{name} {mode:?} {p:?}: {a:?} {b:?}");
                prop_assert!((a.fy_n - b.fy_n).abs() <= stiff, "{name} {mode:?} {p:?}: {a:?} {b:?}");
                let a = tire.evaluate(&TireInput { alpha_rad: -h, ..i }, mode);
                let b = tire.evaluate(&TireInput { alpha_rad: h, ..i }, mode);
                prop_assert!((a.fx_n - b.fx_n).abs() <= stiff, "{name} {mode:?} {p:?}: {a:?} {b:?}");
                prop_assert!((a.fy_n - b.fy_n).abs() <= stiff, "{name} {mode:?} {p:?}: {a:?} {b:?}");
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
