//! Four wheels evaluated at once ([`FourTires::evaluate`], as lanes) give what four
//! single evaluations give, to the few 1e-16 relative by which the lane functions differ from
//! libm, for every shipped property file: over loads (none, light, beyond the cap), slips
//! (locked, spinning, sliding sideways), camber (zero in one lane), friction (none, ice, dry),
//! low speed, both sides mounted, both slip modes.

use yawlab_tire::{FourTires, Side, SlipMode, Tire, TireForces, TireInput, TireModel};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tir");

/// Every shipped property file, sorted.
fn shipped_files() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(DATA)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "tir"))
        .collect();
    files.sort();
    files
}

#[test]
fn four_wheels_at_once_match_one_at_a_time() {
    let files = shipped_files();
    assert!(files.len() >= 6, "{files:?}");
    let loads: [f64; 6] = [0.0, 30.0, 800.0, 4000.0, 7500.0, 40_000.0];
    let slips = [
        (-1.0, 0.0),
        (0.0, 0.0),
        (0.03, -2.0),
        (0.3, 8.0),
        (-0.08, 25.0),
        (2.0, -89.0),
    ];
    for file in &files {
        let left = Tire::from_file(file).unwrap();
        let right = left.clone().mounted_on(Side::Right);
        let tires = [&left, &right, &left, &right];
        let set = FourTires::new(tires.map(Tire::clone));
        let scale_n = left.nominal_load_n() / 4000.0;
        let mut worst = 0.0f64;
        let mut n = 0;
        for (k, &fz) in loads.iter().enumerate() {
            for &(kappa, alpha_deg) in &slips {
                for (mu, vx) in [(1.0, 25.0), (0.3, 12.0), (0.0, 20.0), (1.0, 0.4)] {
                    let inputs: [TireInput; 4] = std::array::from_fn(|w| TireInput {
                        fz_n: scale_n
                            * if w == 1 {
                                loads[(k + 3) % loads.len()]
                            } else {
                                fz * (1.0 - 0.1 * w as f64)
                            },
                        kappa: kappa * (1.0 + 0.2 * w as f64),
                        alpha_rad: (alpha_deg - 3.0 * w as f64).to_radians(),
                        gamma_rad: (1.0 - w as f64).to_radians(),
                        vx_mps: vx,
                        mu: if w == 3 { 0.8 * mu } else { mu },
                    });
                    for mode in [SlipMode::Combined, SlipMode::Pure] {
                        let four = set.evaluate(&inputs, mode);
                        for w in 0..4 {
                            let one = tires[w].evaluate(&inputs[w], mode);
                            let pairs = [
                                (four[w].fx_n, one.fx_n),
                                (four[w].fy_n, one.fy_n),
                                (four[w].fz_n, one.fz_n),
                                (four[w].mx_nm, one.mx_nm),
                                (four[w].my_nm, one.my_nm),
                                (four[w].mz_nm, one.mz_nm),
                            ];
                            for (a, b) in pairs {
                                // Relative to the load (a value that crosses zero keeps the
                                // absolute error of its terms).
                                let d = (a - b).abs() / one.fz_n.max(1.0);
                                assert!(
                                    d < 1e-14,
                                    "{file:?} wheel {w} {mode:?} {:?}: {a} vs {b}",
                                    inputs[w]
                                );
                                worst = worst.max(d);
                                n += 1;
                            }
                        }
                    }
                }
            }
        }
        println!(
            "{}: {n} values, largest difference {worst:.2e} of the load",
            file.file_name().unwrap().to_string_lossy()
        );
    }
}

/// Slip angles given by their tangents (transient slip) give the forces at `atan(tan_alpha)`,
/// and that slip angle back, for every shipped file (PAC89 as lanes, the others one by one).
#[test]
fn slip_tangents_give_the_forces_at_their_angles() {
    let files = shipped_files();
    for file in &files {
        let left = Tire::from_file(file).unwrap();
        let right = left.clone().mounted_on(Side::Right);
        let set = FourTires::new([left.clone(), right.clone(), left.clone(), right]);
        let fz = left.nominal_load_n();
        for tan in [
            [0.0, -0.0, 1e-9, -1e-9],
            [0.05, -0.1, 0.3, -1.5],
            [20.0, -3.0, 0.7, 1e6],
        ] {
            let mut inputs: [TireInput; 4] = std::array::from_fn(|w| TireInput {
                fz_n: fz * (0.6 + 0.2 * w as f64),
                kappa: 0.02 * w as f64 - 0.03,
                alpha_rad: 99.0,
                gamma_rad: 0.01,
                vx_mps: 20.0,
                mu: 0.9,
            });
            let mut forces = [TireForces::ZERO; 4];
            set.evaluate_at_slip_tangents(&mut inputs, &tan, SlipMode::Combined, &mut forces);
            for w in 0..4 {
                let alpha = tan[w].atan();
                let d = ((inputs[w].alpha_rad - alpha) / alpha.abs().max(1e-300)).abs();
                assert!(
                    d < 1e-15,
                    "{file:?} wheel {w}: {} vs {alpha}",
                    inputs[w].alpha_rad
                );
                let one = set[w].evaluate(
                    &TireInput {
                        alpha_rad: alpha,
                        ..inputs[w]
                    },
                    SlipMode::Combined,
                );
                for (a, b) in [
                    (forces[w].fx_n, one.fx_n),
                    (forces[w].fy_n, one.fy_n),
                    (forces[w].mx_nm, one.mx_nm),
                    (forces[w].mz_nm, one.mz_nm),
                ] {
                    assert!((a - b).abs() < 1e-13 * fz, "{file:?} wheel {w}: {a} vs {b}");
                }
            }
        }
    }
}

/// The four tires' relaxation lengths at once are each tire's, for every shipped file.
#[test]
fn relaxation_lengths_at_once_match_one_at_a_time() {
    for file in &shipped_files() {
        let left = Tire::from_file(file).unwrap();
        let right = left.clone().mounted_on(Side::Right);
        let set = FourTires::new([left.clone(), right.clone(), left.clone(), right]);
        let fz0 = left.nominal_load_n();
        for scale in [0.0, 0.01, 0.25, 1.0, 2.5, 12.0] {
            let fz = [
                scale * fz0,
                0.5 * scale * fz0,
                1.5 * scale * fz0,
                2.0 * scale * fz0,
            ];
            let four = set.relaxation_lengths(&fz);
            for w in 0..4 {
                let one = set[w].relaxation_lengths(fz[w]);
                for (a, b) in [
                    (four[w].longitudinal_m, one.longitudinal_m),
                    (four[w].lateral_m, one.lateral_m),
                ] {
                    assert!(
                        (a - b).abs() <= 1e-15 * b.abs(),
                        "{file:?} wheel {w} at {} N: {a} vs {b}",
                        fz[w]
                    );
                }
            }
        }
    }
}
