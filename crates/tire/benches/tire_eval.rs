//! One combined-slip evaluation of each model, against a baseline measured in the same run:
//! one bare Magic Formula curve `D sin(C atan(B x - E (B x - atan(B x))))`.
//!
//! Run: `cargo bench -p yawlab-tire --bench tire_eval`. Each iteration evaluates one operating
//! point out of 64 spread over loads and slips, so nothing is constant-folded.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use yawlab_tire::{elementary, SlipMode, Tire, TireInput, TireModel};

const FILES: [&str; 6] = [
    "seed_car_pac89.tir",
    "Sedan_Pac02Tire.tir",
    "335_65R22_5_G275MSA_70psi.tir",
    "MagicFormula52_Paramerters.tir",
    "MagicFormula61_Paramerters.tir",
    "MagicFormula62_Paramerters.tir",
];

fn inputs(fz0: f64) -> Vec<TireInput> {
    (0..64)
        .map(|i| {
            let s = i as f64 / 63.0;
            TireInput {
                fz_n: fz0 * (0.5 + s),
                kappa: -0.2 + 0.4 * s,
                alpha_rad: 0.15 - 0.3 * ((i * 7 % 64) as f64 / 63.0),
                gamma_rad: 0.01,
                vx_mps: 20.0,
                mu: 1.0,
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("tire_eval");
    let xs: Vec<f64> = (0..64).map(|i| -0.2 + 0.4 * i as f64 / 63.0).collect();
    let mut k = 0usize;
    group.bench_function("baseline: one Magic Formula curve", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            let (bb, cc, dd, ee) = black_box((10.0, 1.6, 4000.0, 0.3));
            let bx = bb * xs[k];
            black_box(dd * (cc * (bx - ee * (bx - bx.atan())).atan()).sin())
        })
    });
    // 24 curves (four wheels, six curves each: a PAC89 combined-slip evaluation) one after
    // another with libm, and as lanes ([`elementary::magic_sine`]).
    let lanes: Vec<[f64; 24]> = (0..64)
        .map(|k| std::array::from_fn(|l| xs[(k + l) & 63]))
        .collect();
    let mut k = 0usize;
    group.bench_function("24 curves: libm, one after another", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            let (bb, cc, dd, ee) = black_box((10.0, 1.6, 4000.0, 0.3));
            black_box(lanes[k].map(|x| {
                let bx = bb * x;
                dd * (cc * (bx - ee * (bx - bx.atan())).atan()).sin()
            }))
        })
    });
    let mut k = 0usize;
    group.bench_function("24 curves: lanes", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            let (bb, cc, dd, ee) = black_box(([10.0; 24], [1.6; 24], [4000.0; 24], [0.3; 24]));
            black_box(elementary::magic_sine(&dd, &cc, &bb, &ee, &lanes[k]))
        })
    });
    // Four wheels (left and right mounted) one at a time and at once (`FourTires::evaluate`).
    for file in ["seed_car_pac89.tir", "Sedan_Pac02Tire.tir"] {
        let path = format!("{}/../../data/tir/{file}", env!("CARGO_MANIFEST_DIR"));
        let left = Tire::from_file(&path).unwrap();
        let right = left.clone().mounted_on(yawlab_tire::Side::Right);
        let tires = [&left, &right, &left, &right];
        let set = yawlab_tire::FourTires::new(tires.map(Tire::clone));
        let points = inputs(left.nominal_load_n());
        let quads: Vec<[TireInput; 4]> = (0..64)
            .map(|k| std::array::from_fn(|w| points[(k + 16 * w) & 63]))
            .collect();
        let mut k = 0usize;
        group.bench_function(format!("four tires one at a time ({file})"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                let q = black_box(&quads[k]);
                black_box([0, 1, 2, 3].map(|w| tires[w].evaluate(&q[w], SlipMode::Combined)))
            })
        });
        let mut k = 0usize;
        group.bench_function(format!("four tires at once ({file})"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                black_box(set.evaluate(black_box(&quads[k]), SlipMode::Combined))
            })
        });
    }
    for file in FILES {
        let path = format!("{}/../../data/tir/{file}", env!("CARGO_MANIFEST_DIR"));
        let tire = Tire::from_file(&path).unwrap();
        let points = inputs(tire.nominal_load_n());
        let name = format!("{} combined ({file})", tire.describe().model);
        let mut k = 0usize;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                black_box(tire.evaluate(black_box(&points[k]), SlipMode::Combined))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
