//! Invariant: in its linear range (a_y of 0.5-1.5 m/s^2, a few percent of the tires'
//! friction) the plant corners in steady state as the linear single-track model with the
//! same cornering stiffnesses ([`SingleTrack::from_vehicle`]), and its wheel loads obey the
//! moment balance of the whole car.
//!
//! Reference: the single-track model of `bicycle.rs` (Gillespie 1992 ch. 6, Rajamani 2012
//! sec. 3.5): `r = v delta / (L + U v^2)`, `beta = l_r r / v - m v r l_f / (L C_r)`,
//! `U = (m / L) (l_r / C_f - l_f / C_r)`; `delta` is the mean road-wheel angle, the
//! steering-wheel angle over the steering ratio.
//!
//! The single-track model leaves out the tires' aligning moment. The plant has it, and it is
//! first order in a_y: the pneumatic trail `t = (dMz/dalpha) / C` (sedan 30 mm front, 20 mm
//! rear; seed car 17 / 12 mm; ev_awd 33 / 27 mm) moves each axle's lateral force behind the
//! axle. In the
//! model's moment balance that is the lever arms `l_f' = l_f - t_f`, `l_r' = l_r + t_r`:
//! `U' = (m / L') (l_r' / C_f - l_f' / C_r)`, `r = v delta / (L + U' v^2)`,
//! `beta = l_r r / v - m v r l_f' / (L' C_r)` ("the model with trail" below, `dMz/dalpha` of
//! the same tire at the same loads). The trail doubles the U of the nearly neutral seed car
//! (1.0e-4 becomes 2.0e-4 rad/(m/s^2)) and raises ev_awd's by 43 % (6.5e-4 becomes 9.3e-4)
//! and the sedan's by 24 %. At 20 m/s a second effect not in the model appears: the drag couple
//! `D h_d / L` moves 34 N (seed car) / 31 N (sedan) / 26 N (ev_awd) from the front axle to
//! the rear, which changes the axle cornering
//! stiffnesses; the model is then evaluated at the axle loads the car runs with
//! ([`SingleTrack::with_wheel_loads`] at the mean wheel load of each axle). The 2 % of the
//! issue holds against the bare model at 10 m/s (there `U v^2 << L`), not at 20 m/s (yaw
//! rate -2.7 % seed car, -4.5 % sedan, -5.1 % ev_awd), where the reference is therefore the
//! model with trail at the running loads.
//!
//! Tolerances, from the measured gaps and what makes them:
//! - 10 m/s, bare model, every preset: yaw rate and sideslip within 2 % (measured: seed car
//!   r -0.62 %, beta +0.96 %; sedan r -1.21 %, beta +0.92 %; ev_awd r -1.42 %, beta
//!   +1.15 %).
//! - 20 m/s, model with trail at the running loads, every preset: yaw rate within 2 %
//!   (seed -0.35 %, sedan -1.42 %, ev_awd -1.39 %; at the static loads -1.17 %, -1.79 % and
//!   -1.61 %). The sideslip there is near its sign change (beta = 0 at 19.5 m/s for the seed
//!   car, 17.8 m/s for the sedan, 16.0 m/s for ev_awd), so its error is measured against the
//!   rear slip angle `alpha_r = beta - l_r r / v` of the model: within 4 % of it (measured
//!   2.5 %, 2.4 % and 2.0 %). What is left is the lateral load transfer acting through the
//!   load-dependent offsets of the tires (PAC89 a9, a12; PAC2002 PHY2, PVY2), the static
//!   camber of the sedan and ev_awd and the Ackermann geometry:
//! - the same vehicles without Ackermann, camber, load transfer (CG 2 cm above the ground,
//!   roll centres on the ground, 1 kg unsprung masses) and drag are the linear model:
//!   yaw rate within 0.5 % (measured <= 0.24 %), sideslip within 1 % of alpha_r (<= 0.77 %),
//!   U within 10 % (seed +5.9 %, sedan +1.9 %, ev_awd +2.7 %; the seed car's U is tiny, so
//!   0.13 % of yaw rate is 4 % of U).
//! - U of the presets, from three steady states at 20 m/s (least-squares slope of
//!   `delta - L r / v` over a_y): understeer as the model says, within 20 % of the model with
//!   trail at the running loads (measured seed car +12.7 %, sedan +12.1 %, ev_awd +14.6 %;
//!   the rest is the load transfer above). Against the bare model it is +179 %, +42 % and
//!   +67 %: the ~10 % of the issue does not hold, the trail and, for the nearly neutral seed
//!   car, the drag's load shift being the gap (at the static loads with trail: +42 %, +15 %
//!   and +17 %). ev_awd has the least margin: U measured 1.087e-3 rad/(m/s^2) against
//!   9.49e-4 with trail at the running loads, a gap of 1.39e-4, about the sedan's (1.47e-4),
//!   on a smaller U (55 % front weight against the sedan's 61 %); without the static camber
//!   the gap is 1.09e-4 (+11.5 %), without the camber and with a 50 % roll-stiffness split
//!   0.84e-4 (+8.9 %), and the clean car is within 2.7 %. (At an earlier 52 % front weight,
//!   U 5.5e-4 with trail, the same size of gap was +23.3 % and failed.)
//! - Wheel loads: the lateral moment balance in steady cornering to 1e-6 relative, the
//!   longitudinal one at cruise (the drag couple unloads the front axle by D h_d / L: 76.3 N
//!   seed car, 69.7 N sedan, 59.6 N ev_awd at 30 m/s) to 1 N; both hold to the printed
//!   digits. (Found by
//!   the longitudinal test: the plant loaded the front axle by D h_d / L instead; fixed.)
//!
//! Runs: 7 s at 2 ms steps (identical to 1 ms to 4 digits here: the fastest mode kept, the
//! 20 ms load-transfer lag, is 10 steps), from straight running at the target speed, which
//! a P controller on the driven wheels holds.

use yawlab_tire::{SlipMode, Tire, TireInput, TireModel};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{
    load_vehicle, load_vehicle_parts, DrivenAxles, Road, Vehicle, VehicleInput, VehicleOutputs,
    VehicleParams, VehicleState, GRAVITY_MPS2,
};

const PRESETS: [&str; 3] = ["seed_car", "sedan", "ev_awd"];
const DT_S: f64 = 2e-3;
const RUN_S: f64 = 7.0;

/// dMz/dalpha of one tire at a load, N*m/rad (central difference; offsets cancel).
fn aligning_stiffness(tire: &Tire, fz_n: f64, vx_mps: f64) -> f64 {
    let h = 1e-4;
    let mz = |alpha_rad: f64| {
        tire.evaluate(
            &TireInput {
                fz_n,
                alpha_rad,
                vx_mps,
                ..TireInput::default()
            },
            SlipMode::Combined,
        )
        .mz_nm
    };
    (mz(h) - mz(-h)) / (2.0 * h)
}

/// The single-track model, optionally with the axles' pneumatic trails in its moment
/// balance (see the module documentation).
struct Linear {
    st: SingleTrack,
    lf_eff_m: f64,
    lr_eff_m: f64,
}

impl Linear {
    /// At the static wheel loads.
    fn new(vehicle: &Vehicle, vx_mps: f64, with_trail: bool) -> Self {
        let loads = vehicle.static_loads_n();
        Self::at_loads(vehicle, loads[0], loads[2], vx_mps, with_trail)
    }

    /// At the mean wheel loads of the front and of the rear axle of a steady state.
    fn at_loads_of(vehicle: &Vehicle, ss: &Steady, with_trail: bool) -> Self {
        let fz = ss.out.wheels.fz_n;
        let (front, rear) = (0.5 * (fz[0] + fz[1]), 0.5 * (fz[2] + fz[3]));
        Self::at_loads(vehicle, front, rear, ss.state.vx_mps, with_trail)
    }

    fn at_loads(
        vehicle: &Vehicle,
        front_n: f64,
        rear_n: f64,
        vx_mps: f64,
        with_trail: bool,
    ) -> Self {
        let mut st = SingleTrack::with_wheel_loads(
            vehicle.params(),
            vehicle.tire(0),
            vehicle.tire(2),
            front_n,
            rear_n,
        );
        let (nf, nr) = if with_trail {
            (
                2.0 * aligning_stiffness(vehicle.tire(0), front_n, vx_mps),
                2.0 * aligning_stiffness(vehicle.tire(2), rear_n, vx_mps),
            )
        } else {
            (0.0, 0.0)
        };
        // The trail is the tires' own (their M_z over their F_y): it takes the tires'
        // stiffness, before the suspension kinematics act on the axles' as
        // SingleTrack::from_vehicle folds them in (none: as is).
        let (lf_eff_m, lr_eff_m) = (
            st.lf_m - nf / st.cf_n_per_rad,
            st.lr_m + nr / st.cr_n_per_rad,
        );
        let [kf, kr] = vehicle.steady_kinematic_steer_rad_per_n();
        st.cf_n_per_rad /= 1.0 - st.cf_n_per_rad * kf;
        st.cr_n_per_rad /= 1.0 - st.cr_n_per_rad * kr;
        Self {
            lf_eff_m,
            lr_eff_m,
            st,
        }
    }

    fn understeer_gradient(&self) -> f64 {
        let (cf, cr) = (self.st.cf_n_per_rad, self.st.cr_n_per_rad);
        self.st.mass_kg / (self.lf_eff_m + self.lr_eff_m)
            * (self.lr_eff_m / cf - self.lf_eff_m / cr)
    }

    fn yaw_rate(&self, vx: f64, delta: f64) -> f64 {
        vx * delta / (self.st.wheelbase_m() + self.understeer_gradient() * vx * vx)
    }

    fn sideslip(&self, vx: f64, delta: f64) -> f64 {
        let r = self.yaw_rate(vx, delta);
        let l_eff = self.lf_eff_m + self.lr_eff_m;
        self.st.lr_m * r / vx
            - self.st.mass_kg * vx * r * self.lf_eff_m / (l_eff * self.st.cr_n_per_rad)
    }

    /// Rear slip angle beta - l_r r / v, rad.
    fn rear_slip(&self, vx: f64, delta: f64) -> f64 {
        self.sideslip(vx, delta) - self.st.lr_m * self.yaw_rate(vx, delta) / vx
    }
}

fn driven_wheels(vehicle: &Vehicle) -> &'static [usize] {
    match vehicle.params().powertrain.driven {
        DrivenAxles::Front => &[0, 1],
        DrivenAxles::Rear => &[2, 3],
        DrivenAxles::All => &[0, 1, 2, 3],
    }
}

/// A steady state: the plant after `RUN_S` at speed `v` (held by a P controller on the
/// driven wheels) and road-wheel angle `delta`.
struct Steady {
    state: VehicleState,
    out: VehicleOutputs,
}

fn steady_state(vehicle: &Vehicle, v: f64, delta: f64) -> Steady {
    let road = Road::uniform(1.0);
    let mut s = vehicle.initial_state(v, 0.0, 0.0, 0.0);
    let mut input = VehicleInput {
        steering_wheel_angle_rad: delta * vehicle.params().steering.ratio,
        ..VehicleInput::default()
    };
    let driven = driven_wheels(vehicle);
    let steps = (RUN_S / DT_S).round() as usize;
    let mut r_one_second_before = f64::NAN;
    for k in 0..steps {
        // 2 kN*m per m/s of error on each driven wheel, plus a feed-forward of the order
        // of the rolling resistance and drag.
        let torque = 2000.0 * (v - s.vx_mps) + 40.0;
        for &i in driven {
            input.drive_torque_nm[i] = torque;
        }
        vehicle.step(&mut s, &input, &road, DT_S);
        if k + 1 == steps - (1.0 / DT_S) as usize {
            r_one_second_before = s.yaw_rate_radps;
        }
    }
    let out = vehicle.outputs(&s, &input, &road);
    if delta != 0.0 {
        assert!(
            (s.yaw_rate_radps / r_one_second_before - 1.0).abs() < 1e-6,
            "not steady: yaw rate {} one second before, {} at the end",
            r_one_second_before,
            s.yaw_rate_radps
        );
    }
    assert!(
        (s.vx_mps / v - 1.0).abs() < 2e-3,
        "speed held: {} m/s",
        s.vx_mps
    );
    assert!(
        (out.road_wheel_angle_rad - delta).abs() < 1e-15,
        "road-wheel angle = steering-wheel angle / ratio"
    );
    Steady { state: s, out }
}

/// Road-wheel angle for a target lateral acceleration, from the bare model.
fn delta_for(vehicle: &Vehicle, v: f64, ay: f64) -> f64 {
    let st = SingleTrack::from_vehicle(vehicle);
    ay / st.lateral_acceleration_gain(v)
}

/// The preset without Ackermann, camber, load transfer and drag.
fn clean(name: &str) -> Vehicle {
    let (mut p, front, rear): (VehicleParams, _, _) = load_vehicle_parts(name).unwrap();
    p.steering.ackermann = 0.0;
    p.wheels.static_camber_front_rad = 0.0;
    p.wheels.static_camber_rear_rad = 0.0;
    p.geometry.cg_height_m = 0.02;
    p.suspension.roll_centre_height_front_m = 0.0;
    p.suspension.roll_centre_height_rear_m = 0.0;
    p.wheels.unsprung_mass_kg = 1.0;
    p.aero.drag_area_m2 = 0.0;
    // No suspension kinematics or compliance either.
    p.suspension = p.suspension.without_kinematics();
    Vehicle::new(p, front, rear).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// Compare one steady state with a model: (yaw-rate error, sideslip error relative to the
/// sideslip, sideslip error relative to the rear slip angle).
fn errors(model: &Linear, ss: &Steady) -> (f64, f64, f64) {
    let vx = ss.state.vx_mps;
    let delta = ss.out.road_wheel_angle_rad;
    let beta_ref = model.sideslip(vx, delta);
    (
        rel(ss.state.yaw_rate_radps, model.yaw_rate(vx, delta)),
        rel(ss.out.sideslip_rad, beta_ref),
        (ss.out.sideslip_rad - beta_ref) / model.rear_slip(vx, delta).abs(),
    )
}

#[test]
fn model_with_trail_reduces_to_the_single_track_model() {
    for name in PRESETS {
        let v = load_vehicle(name).unwrap();
        let bare = Linear::new(&v, 20.0, false);
        let st = SingleTrack::from_vehicle(&v);
        let d = 0.01;
        let (r, r_st) = (
            bare.yaw_rate(20.0, d),
            st.steady_state_yaw_rate_radps(20.0, d),
        );
        assert!(rel(r, r_st).abs() < 1e-12, "{name}: {r} vs {r_st}");
        let (b, b_st) = (
            bare.sideslip(20.0, d),
            st.steady_state_sideslip_rad(20.0, d),
        );
        assert!(rel(b, b_st).abs() < 1e-12, "{name}: {b} vs {b_st}");
        let u_st = st.understeer_gradient_rad_per_mps2();
        assert!(rel(bare.understeer_gradient(), u_st).abs() < 1e-12);
        // The trail is positive (the aligning moment opposes the slip) and a few cm.
        let t = Linear::new(&v, 20.0, true);
        let (tf, tr) = (st.lf_m - t.lf_eff_m, t.lr_eff_m - st.lr_m);
        assert!(
            (0.005..0.06).contains(&tf) && (0.005..0.06).contains(&tr),
            "{name}: {tf} {tr}"
        );
    }
}

#[test]
fn at_10_mps_yaw_rate_and_sideslip_are_the_single_track_models() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let v = 10.0;
        let ss = steady_state(&vehicle, v, delta_for(&vehicle, v, 1.0));
        let model = Linear::new(&vehicle, ss.state.vx_mps, false);
        let (er, eb, _) = errors(&model, &ss);
        eprintln!(
            "{name} 10 m/s a_y {:.3}: yaw rate {:+.3} %, sideslip {:+.3} %",
            ss.out.ay_mps2,
            100.0 * er,
            100.0 * eb
        );
        assert!(
            er.abs() < 0.02,
            "{name}: yaw rate off the single-track model by {:+.2} %",
            100.0 * er
        );
        assert!(
            eb.abs() < 0.02,
            "{name}: sideslip off the single-track model by {:+.2} %",
            100.0 * eb
        );
    }
}

#[test]
fn at_20_mps_yaw_rate_and_sideslip_are_the_models_with_trail() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let v = 20.0;
        let ss = steady_state(&vehicle, v, delta_for(&vehicle, v, 1.0));
        let bare = Linear::new(&vehicle, ss.state.vx_mps, false);
        let trail_static = Linear::new(&vehicle, ss.state.vx_mps, true);
        let trail = Linear::at_loads_of(&vehicle, &ss, true);
        let (er0, _, ea0) = errors(&bare, &ss);
        let (ers, _, eas) = errors(&trail_static, &ss);
        let (er, _, ea) = errors(&trail, &ss);
        eprintln!(
            "{name} 20 m/s a_y {:.3}: yaw rate, sideslip (% of alpha_r) against the bare model \
             {:+.3} %, {:+.3} %; with trail at the static loads {:+.3} %, {:+.3} %; \
             with trail at the running loads {:+.3} %, {:+.3} %",
            ss.out.ay_mps2,
            100.0 * er0,
            100.0 * ea0,
            100.0 * ers,
            100.0 * eas,
            100.0 * er,
            100.0 * ea
        );
        assert!(
            er.abs() < 0.02,
            "{name}: yaw rate off the model with trail by {:+.2} %",
            100.0 * er
        );
        assert!(
            ea.abs() < 0.04,
            "{name}: sideslip off the model with trail by {:+.2} % of alpha_r",
            100.0 * ea
        );
    }
}

#[test]
fn without_ackermann_camber_load_transfer_and_drag_the_plant_is_the_linear_model() {
    for name in PRESETS {
        let vehicle = clean(name);
        for (v, ay) in [(10.0, 1.0), (20.0, 0.5), (20.0, 1.5)] {
            let ss = steady_state(&vehicle, v, delta_for(&vehicle, v, ay));
            let model = Linear::new(&vehicle, ss.state.vx_mps, true);
            let (er, _, ea) = errors(&model, &ss);
            eprintln!(
                "{name} clean {v} m/s a_y {:.3}: yaw rate {:+.3} %, sideslip {:+.3} % of alpha_r",
                ss.out.ay_mps2,
                100.0 * er,
                100.0 * ea
            );
            assert!(
                er.abs() < 0.005,
                "{name} {v} m/s: yaw rate off by {:+.3} %",
                100.0 * er
            );
            assert!(
                ea.abs() < 0.01,
                "{name} {v} m/s: sideslip off by {:+.3} % of alpha_r",
                100.0 * ea
            );
        }
    }
}

/// U from steady states at 20 m/s: least-squares slope of `delta - L r / v` over a_y; and
/// the steady state at a_y = 1 m/s^2 (for the axle loads).
fn measured_understeer_gradient(vehicle: &Vehicle) -> (f64, Steady) {
    let l = vehicle.params().geometry.wheelbase_m;
    let v = 20.0;
    let mut states: Vec<Steady> = [0.5, 1.0, 1.5]
        .iter()
        .map(|&ay| steady_state(vehicle, v, delta_for(vehicle, v, ay)))
        .collect();
    let points: Vec<(f64, f64)> = states
        .iter()
        .map(|ss| {
            let delta = ss.out.road_wheel_angle_rad;
            (
                ss.out.ay_mps2,
                delta - l * ss.state.yaw_rate_radps / ss.state.vx_mps,
            )
        })
        .collect();
    let n = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    (sxy / sxx, states.swap_remove(1))
}

#[test]
fn understeer_gradient_from_three_steady_states() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let u_bare = SingleTrack::from_vehicle(&vehicle).understeer_gradient_rad_per_mps2();
        let u_trail_static = Linear::new(&vehicle, 20.0, true).understeer_gradient();
        let (u, middle) = measured_understeer_gradient(&vehicle);
        let u_trail = Linear::at_loads_of(&vehicle, &middle, true).understeer_gradient();
        eprintln!(
            "{name}: U measured {u:.4e}, single-track {u_bare:.4e} ({:+.1} %), with trail at the static loads \
             {u_trail_static:.4e} ({:+.1} %), at the running loads {u_trail:.4e} ({:+.1} %)",
            100.0 * rel(u, u_bare),
            100.0 * rel(u, u_trail_static),
            100.0 * rel(u, u_trail)
        );
        assert!(
            u_bare > 0.0 && u > 0.0,
            "{name}: understeers as the model says"
        );
        assert!(
            rel(u, u_trail).abs() < 0.20,
            "{name}: U {u:.4e} vs {u_trail:.4e} with trail"
        );

        let vehicle = clean(name);
        let u_trail = Linear::new(&vehicle, 20.0, true).understeer_gradient();
        let (u, _) = measured_understeer_gradient(&vehicle);
        eprintln!(
            "{name} clean: U measured {u:.4e}, with trail {u_trail:.4e} ({:+.1} %)",
            100.0 * rel(u, u_trail)
        );
        assert!(
            rel(u, u_trail).abs() < 0.10,
            "{name} clean: U {u:.4e} vs {u_trail:.4e}"
        );
    }
}

/// Roll arm h' (sprung CG above the roll axis), m, and sprung mass, kg, from the parameters
/// (as the plant's documentation derives them).
fn roll_arm(vehicle: &Vehicle) -> (f64, f64) {
    let p = vehicle.params();
    let m = p.mass.mass_kg;
    let mu = p.wheels.unsprung_mass_kg;
    let ms = m - 4.0 * mu;
    let r0 = 0.5 * (vehicle.tire(0).unloaded_radius_m() + vehicle.tire(2).unloaded_radius_m());
    let hs = (m * p.geometry.cg_height_m - 4.0 * mu * r0) / ms;
    let (l, lr) = (p.geometry.wheelbase_m, p.geometry.cg_to_rear_axle_m);
    let h_ra = p.suspension.roll_centre_height_front_m * lr / l
        + p.suspension.roll_centre_height_rear_m * (l - lr) / l;
    (hs - h_ra, ms)
}

#[test]
fn steady_cornering_lateral_load_transfer_is_the_moment_balance() {
    // Moments about the car's centreline on the ground: sum over the axles of
    // (Fz_right - Fz_left) t / 2 = m a_y h + m_s h' g sin phi (the sprung CG moves
    // sideways by h' sin phi when rolled; the plant's roll coupling is small-angle, so its
    // drop by h' (1 - cos phi) is not in the inertial term).
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let p = vehicle.params();
        let ss = steady_state(&vehicle, 15.0, delta_for(&vehicle, 15.0, 4.0));
        let fz = ss.out.wheels.fz_n;
        let moment = (fz[1] - fz[0]) * 0.5 * p.geometry.track_front_m
            + (fz[3] - fz[2]) * 0.5 * p.geometry.track_rear_m;
        let (h_arm, ms) = roll_arm(&vehicle);
        let (ay, phi) = (ss.out.ay_mps2, ss.state.roll_rad);
        let expected =
            p.mass.mass_kg * ay * p.geometry.cg_height_m + ms * h_arm * GRAVITY_MPS2 * phi.sin();
        eprintln!("{name}: a_y {ay:.3}, roll {phi:.5}: load-transfer moment {moment:.3} N*m, balance {expected:.3}");
        assert!(
            ay > 3.5 && phi > 0.0,
            "{name}: left turn, rolled to the right (phi > 0)"
        );
        assert!(
            rel(moment, expected).abs() < 1e-6,
            "{name}: {moment} vs {expected}"
        );
    }
}

#[test]
fn cruising_longitudinal_load_transfer_is_the_moment_balance() {
    // Moments about the CG of the whole car, straight at constant speed: the tire forces
    // act at the ground (h below the CG), the drag at drag_height_m, so
    // L (Fz_front - Fz_front,static) = -h sum Fx - (h_d - h) D = -m h a_x - h_d D
    // (sum Fx = m a_x + D). At cruise (a_x = 0) the drag's couple with the drive force
    // unloads the front axle by D h_d / L.
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let p = vehicle.params();
        let ss = steady_state(&vehicle, 30.0, 0.0);
        let fz = ss.out.wheels.fz_n;
        let st = vehicle.static_loads_n();
        let front_change = fz[0] + fz[1] - st[0] - st[1];
        let l = p.geometry.wheelbase_m;
        let expected = (-p.mass.mass_kg * p.geometry.cg_height_m * ss.out.ax_mps2
            - p.aero.drag_height_m * ss.out.drag_n)
            / l;
        eprintln!(
            "{name}: 30 m/s, drag {:.1} N, a_x {:.2e}: front axle load change {front_change:.2} N, balance {expected:.2} N",
            ss.out.drag_n, ss.out.ax_mps2
        );
        assert!(
            (front_change - expected).abs() < 1.0,
            "{name}: {front_change:.2} N vs {expected:.2} N"
        );
    }
}
