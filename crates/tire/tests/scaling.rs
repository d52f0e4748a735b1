//! `Tire::with_cornering_stiffness_scaled` on every shipped tire: the lateral force's slope
//! at zero slip scales by the factor (LKY of the Magic Formulas, A3 of PAC89), its peak
//! does not, and a factor of 1 changes nothing.

use yawlab_tire::{SlipMode, Tire, TireInput, TireModel};

fn tires() -> Vec<(String, Tire)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tir");
    let mut tires: Vec<(String, Tire)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "tir"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            (name, Tire::from_file(&p).unwrap_or_else(|e| panic!("{e}")))
        })
        .collect();
    tires.sort_by(|a, b| a.0.cmp(&b.0));
    tires
}

fn fy(tire: &Tire, alpha_rad: f64) -> f64 {
    tire.evaluate(
        &TireInput {
            fz_n: tire.nominal_load_n(),
            kappa: 0.0,
            alpha_rad,
            gamma_rad: 0.0,
            vx_mps: 20.0,
            mu: 1.0,
        },
        SlipMode::Pure,
    )
    .fy_n
}

/// dFy/dalpha at zero slip, N/rad (central difference).
fn slope(tire: &Tire) -> f64 {
    let h = 1e-5;
    (fy(tire, h) - fy(tire, -h)) / (2.0 * h)
}

/// Largest |Fy| over slip angles up to 30 deg, N.
fn peak(tire: &Tire) -> f64 {
    (0..=300)
        .map(|i| fy(tire, (i as f64 * 0.1).to_radians()).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_slope_at_zero_slip_scales_and_the_peak_stays() {
    let tires = tires();
    assert!(tires.len() >= 5, "{} tire files", tires.len());
    for (name, tire) in tires {
        let same = tire.clone().with_cornering_stiffness_scaled(1.0);
        assert_eq!(slope(&same), slope(&tire), "{name}");
        for factor in [0.85, 1.15] {
            let scaled = tire.clone().with_cornering_stiffness_scaled(factor);
            let ratio = slope(&scaled) / slope(&tire);
            // Exactly the factor at the curve's centre; the shift Sh of the centre from
            // zero slip (a fraction of a degree) leaves a small difference at zero.
            assert!(
                (ratio / factor - 1.0).abs() < 0.01,
                "{name} x{factor}: slope ratio {ratio}"
            );
            let (p0, p1) = (peak(&tire), peak(&scaled));
            assert!(
                (p1 / p0 - 1.0).abs() < 0.01,
                "{name} x{factor}: peak {p0} -> {p1}"
            );
        }
    }
}
