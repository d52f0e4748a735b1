//! The elementary functions of `yawlab_tire::elementary` against the C library's (libm), on
//! dense grids over every input range the models use and beyond: the relative difference
//! must stay below 1e-12 (the bound under which the tire results do not move), and in fact
//! stays below a few units in the last place, which is asserted too.

use yawlab_tire::elementary::{self, EXP_LIMIT, REDUCTION_LIMIT};

/// The lane functions, one value at a time (each in lane 2 of a vector of its neighbours'
/// values, so every lane position is exercised over the grid).
fn atan(x: f64) -> f64 {
    elementary::atan(&[0.5 * x, -x, x, 2.0 * x])[2]
}
fn sin(x: f64) -> f64 {
    elementary::sin(&[x, 0.5 * x, -x, x])[0]
}
fn cos(x: f64) -> f64 {
    elementary::cos(&[-x, x, 0.5 * x, x])[1]
}
fn tan(x: f64) -> f64 {
    elementary::tan(&[x, x, x, 3.0 * x])[2]
}
fn exp(x: f64) -> f64 {
    elementary::exp(&[x, -x, 0.5 * x, x])[3]
}
fn magic_cos(x: f64) -> f64 {
    let (c, b, e) = ([1.1; 4], [8.0; 4], [0.6, -0.5, 0.6, -0.5]);
    elementary::magic_cosine(&c, &b, &e, &[x; 4])[3]
}
fn magic_cos_libm(x: f64) -> f64 {
    let (bx, e) = (8.0 * x, -0.5);
    (1.1 * (bx - e * (bx - bx.atan())).atan()).cos()
}
fn magic(x: f64) -> f64 {
    let (d, c, b, e) = (
        [4000.0; 8],
        [1.6; 8],
        [10.0; 8],
        [0.3, -1.0, 0.9, 0.0, 0.3, -1.0, 0.9, 0.0],
    );
    elementary::magic_sine(&d, &c, &b, &e, &[x; 8])[5]
}
fn magic_libm(x: f64) -> f64 {
    let (bx, e) = (10.0 * x, -1.0);
    4000.0 * (1.6 * (bx - e * (bx - bx.atan())).atan()).sin()
}

/// Largest relative difference from libm over the points; a libm zero must be matched by a
/// zero. Returns (difference, the input where it is largest).
fn worst(
    points: impl Iterator<Item = f64>,
    ours: fn(f64) -> f64,
    libm: fn(f64) -> f64,
) -> (f64, f64) {
    let mut w = (0.0, f64::NAN);
    for x in points {
        let (a, b) = (ours(x), libm(x));
        let d = if b == 0.0 {
            assert_eq!(a, 0.0, "at x = {x:e}: {a:e}, libm 0");
            0.0
        } else {
            ((a - b) / b).abs()
        };
        assert!(!d.is_nan(), "at x = {x:e}: {a:e}, libm {b:e}");
        if d > w.0 {
            w = (d, x);
        }
    }
    w
}

/// `n` points evenly over [a, b].
fn linear(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |k| a + (b - a) * k as f64 / n as f64)
}

/// `n` points per decade, both signs, from 10^lo to 10^hi.
fn logarithmic(lo: i32, hi: i32, n: usize) -> impl Iterator<Item = f64> {
    let count = (hi - lo) as usize * n;
    (0..=count).flat_map(move |k| {
        let x = 10f64.powf(lo as f64 + k as f64 / n as f64);
        [x, -x]
    })
}

/// Pseudo-random doubles from a xorshift generator (deterministic), `bits(u64) -> f64`.
fn random(n: usize, map: fn(u64) -> f64) -> impl Iterator<Item = f64> {
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    (0..n).map(move |_| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        map(s)
    })
}

/// Bound of the test: a few units in the last place.
const FEW_ULP: f64 = 1e-15;
/// The bound the tire results need.
const FIDELITY: f64 = 1e-12;

fn check(name: &str, (d, x): (f64, f64)) {
    println!("{name}: largest relative difference from libm {d:.2e} at x = {x:e}");
    // FEW_ULP < FIDELITY: within a few ulp is within the fidelity bound.
    const { assert!(FEW_ULP < FIDELITY) };
    assert!(d < FEW_ULP, "{name}: {d:e} at x = {x:e}");
}

#[test]
fn atan_matches_libm_over_all_finite_inputs() {
    // The slips and B x of the curves (|x| up to ~1e3 in practice), densely.
    check(
        "atan, [-20, 20]",
        worst(linear(-20.0, 20.0, 2_000_000), atan, f64::atan),
    );
    check(
        "atan, |x| in [1e-300, 1e300]",
        worst(logarithmic(-300, 300, 2_000), atan, f64::atan),
    );
    // Around the reduction boundaries tan(pi/8) and tan(3 pi/8), and at 1.
    let t8 = (std::f64::consts::PI / 8.0).tan();
    check(
        "atan, near tan(pi/8)",
        worst(linear(t8 - 1e-9, t8 + 1e-9, 100_000), atan, f64::atan),
    );
    check(
        "atan, near 1",
        worst(linear(1.0 - 1e-9, 1.0 + 1e-9, 100_000), atan, f64::atan),
    );
    let t38 = (3.0 * std::f64::consts::PI / 8.0).tan();
    check(
        "atan, near tan(3 pi/8)",
        worst(linear(t38 - 1e-9, t38 + 1e-9, 100_000), atan, f64::atan),
    );
    // Every bit pattern is equally likely: all exponents, subnormals included.
    check(
        "atan, random bit patterns",
        worst(
            random(1_000_000, f64::from_bits).filter(|x| x.is_finite()),
            atan,
            f64::atan,
        ),
    );
}

/// Doubles next to the multiples of pi/2 (where the reduced argument cancels most).
fn near_multiples_of_half_pi() -> impl Iterator<Item = f64> {
    (1..60_000i64).step_by(7).flat_map(|k| {
        let x = k as f64 * std::f64::consts::FRAC_PI_2;
        let b = x.to_bits();
        [x, f64::from_bits(b - 1), f64::from_bits(b + 1), -x]
    })
}

#[test]
fn sin_cos_tan_match_libm_within_the_reduction_limit() {
    type Pair = (&'static str, fn(f64) -> f64, fn(f64) -> f64);
    let fns: [Pair; 3] = [
        ("sin", sin, f64::sin),
        ("cos", cos, f64::cos),
        ("tan", tan, f64::tan),
    ];
    for (name, ours, libm) in fns {
        // The Magic Formula's C atan(...) arguments and the slip angles, densely.
        check(
            &format!("{name}, [-10, 10]"),
            worst(linear(-10.0, 10.0, 1_000_000), ours, libm),
        );
        check(
            &format!("{name}, |x| in [1e-300, 1e5]"),
            worst(logarithmic(-300, 5, 2_000), ours, libm),
        );
        check(
            &format!("{name}, near k pi/2"),
            worst(near_multiples_of_half_pi(), ours, libm),
        );
        check(
            &format!("{name}, random in [-1e5, 1e5]"),
            worst(
                random(500_000, |b| {
                    (b >> 11) as f64 / (1u64 << 53) as f64 * 2e5 - 1e5
                }),
                ours,
                libm,
            ),
        );
        // Beyond the limit libm is called: identical.
        let far = worst(
            logarithmic(5, 300, 200).filter(|x| x.abs() > REDUCTION_LIMIT),
            ours,
            libm,
        );
        assert_eq!(far.0, 0.0, "{name} beyond the reduction limit");
        assert!(ours(f64::INFINITY).is_nan() && ours(f64::NAN).is_nan());
    }
}

#[test]
fn exp_matches_libm_over_all_inputs() {
    // The load decays of the tire formulas (exp(-a Fz), arguments of a few units), densely.
    check(
        "exp, [-20, 20]",
        worst(linear(-20.0, 20.0, 2_000_000), exp, f64::exp),
    );
    check(
        "exp, [-708, 708]",
        worst(linear(-EXP_LIMIT, EXP_LIMIT, 1_000_000), exp, f64::exp),
    );
    check(
        "exp, |x| in [1e-300, 708]",
        worst(
            logarithmic(-300, 2, 2_000).filter(|x| x.abs() <= EXP_LIMIT),
            exp,
            f64::exp,
        ),
    );
    // Next to the multiples of ln(2)/2, where the reduction switches n.
    let half_ln2 = std::f64::consts::LN_2 / 2.0;
    let near: Vec<f64> = (-2040..2040)
        .flat_map(|k| {
            let x = k as f64 * half_ln2;
            let b = x.to_bits();
            [x, f64::from_bits(b.wrapping_sub(1)), f64::from_bits(b + 1)]
        })
        .filter(|x| x.abs() <= EXP_LIMIT)
        .collect();
    check(
        "exp, near k ln(2)/2",
        worst(near.into_iter(), exp, f64::exp),
    );
    // Beyond the limit (overflow, underflow to subnormals and zero) libm is called: identical.
    for x in logarithmic(2, 300, 500).filter(|x| x.abs() > EXP_LIMIT) {
        assert_eq!(exp(x).to_bits(), x.exp().to_bits(), "exp({x:e})");
    }
    assert!(exp(f64::NAN).is_nan());
    assert_eq!(exp(f64::NEG_INFINITY), 0.0);
    assert_eq!(exp(f64::INFINITY), f64::INFINITY);
    assert_eq!(exp(0.0), 1.0);
}

#[test]
fn special_values() {
    assert_eq!(atan(0.0).to_bits(), 0.0f64.to_bits());
    assert_eq!(atan(-0.0).to_bits(), (-0.0f64).to_bits());
    assert_eq!(atan(f64::INFINITY), std::f64::consts::FRAC_PI_2);
    assert_eq!(atan(f64::NEG_INFINITY), -std::f64::consts::FRAC_PI_2);
    assert!(atan(f64::NAN).is_nan());
    assert_eq!(sin(0.0), 0.0);
}

#[test]
fn the_magic_formula_matches_libm() {
    // Slips of a curve with B = 10 (a force's slip in rad, or kappa): the peak, the fall
    // beyond it, and far out; E = -1, where the two atan terms do not cancel.
    check(
        "magic formula, x in [-2, 2]",
        worst(linear(-2.0, 2.0, 400_000), magic, magic_libm),
    );
    // The cosine form crosses zero where its argument passes pi/2: there the last bit of the
    // argument decides the value for libm as for the lanes, so it is compared to its scale,
    // 1 (the value's bound).
    let scaled = |x: f64| magic_cos(x) - magic_cos_libm(x) + 1.0;
    check(
        "magic formula, cosine form, x in [-2, 2], difference over 1",
        worst(linear(-2.0, 2.0, 400_000), scaled, |_| 1.0),
    );
    check(
        "magic formula, |x| in [1e-12, 1e6]",
        worst(logarithmic(-12, 6, 2_000), magic, magic_libm),
    );
}
