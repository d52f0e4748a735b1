//! The plant's `bmw_320i` preset against CommonRoad's multi-body model (the peer) on the same
//! car at 80 km/h: step steer, pulse steer, sine with dwell and a slow steer ramp at constant
//! speed (ISO 4138's constant-speed method). The peer's traces are committed in
//! `tests/validation/commonroad/` with the script that made them
//! (`tests/validation/commonroad_reference.py`, commonroad-vehicle-models 3.0.2); the plant
//! is given the peer's own road-wheel angle at each step's midpoint.
//!
//! Variants of the peer (the script's doc; `tests/validation/commonroad_mb.md`, section 9),
//! each the one before with one structural difference taken out: `shipped` (the package as
//! installed), `iso` (its camber given to its tire with the ISO sign, its sgn(camber) offsets
//! zeroed), `axis` (slip angles at the roll axis on the ground instead of at the swaying
//! sprung CG), `yaw` (its yaw equation about the whole car's CG), `lever` (no overturning
//! lever from the tires' lateral deflection, which the plant does not have). The goals are
//! asserted against `lever`; each step's effect, the evidence that the difference it takes
//! out is what it is, is asserted too.

use std::path::PathBuf;

use yawlab_cli::compare::stats::{r_squared, rms_diff};
use yawlab_vehicle::{load_vehicle, Road, Vehicle, VehicleInput};

const SPEED_MPS: f64 = 80.0 / 3.6;
/// The peer's acceleration-to-torque radius (`R_w`), m, and the ramp's speed-hold gain
/// (the script's `SPEED_GAIN`), 1/s.
const PEER_WHEEL_RADIUS_M: f64 = 0.344;
const SPEED_GAIN: f64 = 2.0;
const DT_S: f64 = 1e-3;

/// One trace: time and the channels, in the CSV's column order.
struct Trace {
    t: Vec<f64>,
    delta: Vec<f64>,
    /// yaw rate, ay, sideslip, roll.
    channels: [Vec<f64>; 4],
}

fn reference(maneuver: &str, variant: &str) -> Trace {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("validation/commonroad")
        .join(format!("{maneuver}_{variant}.csv"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (made by commonroad_reference.py)", path.display()));
    let mut trace = Trace {
        t: Vec::new(),
        delta: Vec::new(),
        channels: Default::default(),
    };
    for (n, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.starts_with("t_s") {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|x| {
                x.parse()
                    .unwrap_or_else(|e| panic!("{}:{}: {x}: {e}", path.display(), n + 1))
            })
            .collect();
        assert_eq!(v.len(), 7, "{}:{}", path.display(), n + 1);
        trace.t.push(v[0]);
        trace.delta.push(v[1]);
        for (c, &x) in trace.channels.iter_mut().zip(&[v[3], v[4], v[5], v[6]]) {
            c.push(x);
        }
    }
    trace
}

/// The peer's road-wheel angle at `t`, linear between its samples.
fn angle_at(peer: &Trace, t: f64) -> f64 {
    let dt = peer.t[1] - peer.t[0];
    let k = ((t / dt).floor() as usize).min(peer.t.len() - 2);
    let w = (t - peer.t[k]) / dt;
    peer.delta[k] + w * (peer.delta[k + 1] - peer.delta[k])
}

/// The plant on the peer's steering, sampled at the peer's times.
fn plant(car: &Vehicle, peer: &Trace, hold_speed: bool) -> Trace {
    let road = Road::uniform(1.0);
    let ratio = car.params().steering.ratio;
    let mut s = car.initial_state(SPEED_MPS, 0.0, 0.0, 0.0);
    let mut out = Trace {
        t: Vec::new(),
        delta: Vec::new(),
        channels: Default::default(),
    };
    let every = ((peer.t[1] - peer.t[0]) / DT_S).round() as usize;
    let steps = ((peer.t[peer.t.len() - 1] / DT_S).round()) as usize;
    for k in 0..=steps {
        let t = k as f64 * DT_S;
        let mut input = VehicleInput {
            steering_wheel_angle_rad: angle_at(
                peer,
                (t + 0.5 * DT_S).min(peer.t[peer.t.len() - 1]),
            ) * ratio,
            ..VehicleInput::default()
        };
        if hold_speed {
            // The peer's law: torque m R_w a on the rear axle, half per wheel.
            let accel = (SPEED_GAIN * (SPEED_MPS - s.vx_mps)).max(0.0);
            let torque = 0.5 * car.params().mass.mass_kg * PEER_WHEEL_RADIUS_M * accel;
            input.drive_torque_nm = [0.0, 0.0, torque, torque];
        }
        if k % every == 0 {
            let o = car.outputs(&s, &input, &road);
            out.t.push(t);
            out.delta.push(o.road_wheel_angle_rad);
            let values = [o.yaw_rate_radps, o.ay_mps2, o.sideslip_rad, o.roll_rad];
            for (c, x) in out.channels.iter_mut().zip(values) {
                c.push(x);
            }
        }
        if k < steps {
            car.step(&mut s, &input, &road, DT_S);
        }
    }
    out
}

/// A channel's figures: r^2, RMS difference and the plant's steady value over the peer's
/// (the mean over the last 0.5 s; `None` where the maneuver ends at rest).
#[derive(Debug, Clone, Copy)]
struct Figures {
    r2: f64,
    rms: f64,
    steady_ratio: Option<f64>,
}

fn figures(peer: &Trace, ours: &Trace, channel: usize, steady: bool) -> Figures {
    let (a, b) = (&peer.channels[channel], &ours.channels[channel]);
    assert_eq!(a.len(), b.len());
    let tail = (0.5 / (peer.t[1] - peer.t[0])).round() as usize;
    let mean = |x: &[f64]| x[x.len() - tail..].iter().sum::<f64>() / tail as f64;
    Figures {
        r2: r_squared(a, b).expect("both traces vary"),
        rms: rms_diff(a, b).unwrap(),
        steady_ratio: steady.then(|| mean(b) / mean(a)),
    }
}

const MANEUVERS: [(&str, bool, bool); 4] = [
    // name, ends in a steady state, speed held
    ("step_steer", true, false),
    ("pulse_steer", false, false),
    ("sine_with_dwell", false, false),
    ("steer_ramp", true, true),
];

fn table(variant: &str) -> Vec<(&'static str, [Figures; 4])> {
    table_of(&load_vehicle("bmw_320i").unwrap(), variant)
}

fn table_of(car: &Vehicle, variant: &str) -> Vec<(&'static str, [Figures; 4])> {
    MANEUVERS
        .iter()
        .map(|&(name, steady, hold)| {
            let peer = reference(name, variant);
            let ours = plant(car, &peer, hold);
            (
                name,
                std::array::from_fn(|c| figures(&peer, &ours, c, steady)),
            )
        })
        .collect()
}

/// The table as Markdown rows (the README's): per channel r^2 and RMS (rad/s, m/s^2, rad,
/// rad), then the steady yaw-rate and roll ratios.
fn print(variant: &str, rows: &[(&str, [Figures; 4])]) {
    for (name, f) in rows {
        let cells: Vec<String> = f
            .iter()
            .map(|f| format!("{:.5} / {:.2e}", f.r2, f.rms))
            .collect();
        let steady = match (f[YAW].steady_ratio, f[ROLL].steady_ratio) {
            (Some(y), Some(r)) => format!("{y:.4} / {r:.4}"),
            _ => "-".into(),
        };
        eprintln!("| {name} | {variant} | {} | {steady} |", cells.join(" | "));
    }
}

fn row<'a>(rows: &'a [(&str, [Figures; 4])], maneuver: &str) -> &'a [Figures; 4] {
    &rows.iter().find(|(n, _)| *n == maneuver).unwrap().1
}

const YAW: usize = 0;
const AY: usize = 1;
const SIDESLIP: usize = 2;
const ROLL: usize = 3;

fn off(ratio: Option<f64>) -> f64 {
    (ratio.unwrap() - 1.0).abs()
}

#[test]
fn bmw_320i_against_commonroad_multibody() {
    let variants = ["shipped", "iso", "axis", "yaw", "lever"];
    let tables: Vec<_> = variants.iter().map(|v| table(v)).collect();
    for (v, t) in variants.iter().zip(&tables) {
        print(v, t);
    }
    let [shipped, iso, axis, yaw, lever] = [0, 1, 2, 3, 4].map(|k| &tables[k]);

    // The goals, against the peer with its four structural differences taken out.
    for maneuver in ["step_steer", "pulse_steer"] {
        let f = row(lever, maneuver);
        assert!(f[YAW].r2 >= 0.9999, "{maneuver} yaw rate r^2 {}", f[YAW].r2);
        assert!(f[AY].r2 >= 0.999, "{maneuver} ay r^2 {}", f[AY].r2);
    }
    for (maneuver, _, _) in MANEUVERS {
        let f = row(lever, maneuver);
        assert!(
            f[SIDESLIP].r2 >= 0.99,
            "{maneuver} sideslip r^2 {}",
            f[SIDESLIP].r2
        );
    }
    let step = row(lever, "step_steer");
    assert!(off(step[YAW].steady_ratio) < 0.01, "{:?}", step[YAW]);
    assert!(off(step[ROLL].steady_ratio) < 0.01, "{:?}", step[ROLL]);

    // Each difference is what it is said to be: taking it out is what closes its gap.
    // The camber's sign sets the steady understeer (as shipped the plant turns 6 % less).
    let (a, b) = (row(shipped, "step_steer"), row(iso, "step_steer"));
    assert!(
        off(a[YAW].steady_ratio) > 0.05 && off(b[YAW].steady_ratio) < 0.03,
        "{a:?} {b:?}"
    );
    // The sprung CG's sway in the slip angles is the transient lateral acceleration's and
    // sideslip's gap (pulse r^2 from about 0.92 / 0.91 to above 0.998), not the yaw rate's.
    let (a, b) = (row(iso, "pulse_steer"), row(axis, "pulse_steer"));
    assert!(a[AY].r2 < 0.95 && b[AY].r2 > 0.998, "{a:?} {b:?}");
    assert!(
        a[SIDESLIP].r2 < 0.95 && b[SIDESLIP].r2 > 0.998,
        "{a:?} {b:?}"
    );
    // The yaw balance about the sprung CG is the steady yaw rate's 2 %.
    let (a, b) = (row(axis, "step_steer"), row(yaw, "step_steer"));
    assert!(
        off(a[YAW].steady_ratio) > 0.015 && off(b[YAW].steady_ratio) < 0.002,
        "{a:?} {b:?}"
    );
    // The tires' overturning lever is the steady roll's 1.3 %.
    let (a, b) = (row(yaw, "step_steer"), row(lever, "step_steer"));
    assert!(
        off(a[ROLL].steady_ratio) > 0.01 && off(b[ROLL].steady_ratio) < 0.002,
        "{a:?} {b:?}"
    );
}
