//! The plant: a four-wheel vehicle with planar motion, roll and pitch of the sprung mass,
//! four wheel spins, transient tire slip and lagged actuators, integrated with RK4 at a
//! fixed step.
//!
//! # Equations (ISO 8855 axes, body frame at the CG)
//!
//! - Planar, with the sprung mass's roll and pitch coupled in (small angles; `a_x = dv_x/dt -
//!   r v_y`, `a_y = dv_y/dt + r v_x` of the body reference point under the CG):
//!   `m a_x + m_s h_theta theta'' = sum Fx_b - D + F_grade,x`,
//!   `m a_y - m_s h_phi phi'' = sum Fy_b + F_grade,y`,
//!   `I_z dr/dt = sum (x_i Fy_b,i - y_i Fx_b,i + Mz_i)`, where `Fx_b, Fy_b` are the tire forces
//!   rotated by the road-wheel angle and `D` the aerodynamic drag.
//! - Roll (positive: left side up) about the roll axis, `h_phi` the sprung CG height above
//!   it: `I_phi phi'' = m_s h_phi (a_y + g sin phi) - K_phi phi - C_phi phi'`.
//! - Pitch (positive: nose down): `I_theta theta'' = -m_s h_theta a_x + m_s g h_theta sin
//!   theta - K_theta theta - C_theta theta'`. With the coupling terms the equations follow from
//!   one Lagrangian, so the energy ([`Vehicle::kinetic_energy_j`] +
//!   [`Vehicle::suspension_energy_j`]) only falls through dissipation.
//! - Normal loads: static share, aerodynamic downforce, and per axle the load transfer
//!   carried by the suspension moments (`K theta + C theta'` over the wheelbase,
//!   `K_phi,i phi + C_phi,i phi'` over the track, split front/rear by the roll-stiffness
//!   share), by the roll-centre / pitch-centre geometry (`m_s,i h_rc,i a_y / t_i`) and by the
//!   unsprung masses. In steady state the totals are the textbook `m a_x h / L` and
//!   `m a_y h / t`. The accelerations in the geometric terms pass a first-order lag of
//!   [`LOAD_TRANSFER_LAG_S`], which keeps the equations explicit (no algebraic loop). A wheel
//!   whose load would be negative has lifted: Fz = 0.
//! - Wheels: `I_w dOmega/dt = T_drive - T_brake - Fx R_e + My`, with the effective rolling
//!   radius `R_e` both in the slip and as Fx's lever (the loaded radius would be the
//!   geometric lever, but with two radii a driven wheel at small slip could return more
//!   power to the body than its motor gives, and a slip-free offset force would create
//!   energy; with one, the tire power `Fx V_sx` is exactly the slip loss).
//! - Brakes: the brake torque opposes the spin. A wheel at rest is held with up to the
//!   brake torque (static friction); a step that would reverse a braked wheel's spin ends
//!   with the wheel locked (`Omega = 0`), so the brakes never drive a wheel backwards.
//! - Tires: transient slip ([`yawlab_tire::transient`]) with the tire's relaxation lengths
//!   (at the loads of the start of each step, shared by its RK4 stages).
//!   At standstill the slip states integrate the slip displacement, so each tire is a
//!   carcass spring (`K / sigma`) that holds a parked car on a grade. Below VXLOW a damper
//!   fades in beside that spring (damping ratio [`LOW_SPEED_DAMPING_RATIO`] of the corner
//!   mass, `F -= c V_s`), so a stopped car settles instead of oscillating on undamped tire
//!   springs, and the slip states are limited to the slip at which the linear force reaches
//!   the peak (the carcass cannot deflect past sliding, so the spring does not wind up while
//!   a locked wheel slides to a stop). The damping is sized for steps up to ~2 ms.
//! - Brake lock: a braked wheel that would stop within a step and that its brake can hold
//!   is locked at the start of the step, so the RK4 stages see the static hold.
//! - Actuators: first-order lags on drive and brake torque, clamped to their limits; an open
//!   differential gives both wheels of an axle the mean of their commands.
//!
//! Suspension kinematics and compliance (every coefficient zero by default, and free when
//! zero; units and signs in [`crate::params::SuspensionParams`]):
//! - camber and steer from body roll (`camber_per_roll_*`, `roll_steer_*`);
//! - camber (linear and quadratic) and toe from each wheel's bump travel
//!   (`camber_per_bump*_*`, `bump_steer_*`). The plant resolves a wheel's travel from the
//!   body's roll and pitch at the wheel, less the tire's deflection under the load transfer
//!   (the tire file's vertical stiffness): `z_i = -y_i phi + x_i theta - dFz_i / k_z`. There
//!   is no heave: downforce and grade move no wheel, and the static position is zero travel;
//! - lateral-force compliance steer (`compliance_steer_*`): the road-wheel angle follows the
//!   force of the tire's slip state, and lateral compliance (`lateral_compliance_*`), which
//!   adds `C_alpha c` to the tire's lateral relaxation length (both need transient slip).
//!
//! Not modelled: the tires' vertical dynamics and unsprung motion (loads are algebraic), the
//! steering system's own compliance.

use yawlab_tire::slip::low_speed_factor;
use yawlab_tire::slip::rolling_direction;
use yawlab_tire::transient::TransientSlip;
use yawlab_tire::{FourTires, RelaxationLengths, SlipMode, Tire, TireForces, TireInput, TireModel};

use crate::corner::{FL, FR, RL, RR};
use crate::input::VehicleInput;
use crate::output::{VehicleOutputs, WheelOutputs};
use crate::params::{PowertrainKind, SlipDynamicsParam, VehicleParams};
use crate::road::Road;
use crate::state::{VehicleState, STATE_LEN};
use crate::VehicleError;

/// Standard gravity, m/s^2.
pub const GRAVITY_MPS2: f64 = 9.806_65;

/// Lag of the accelerations that drive the geometric and unsprung load transfer, s.
pub const LOAD_TRANSFER_LAG_S: f64 = 0.02;

/// Default fixed step of the plant, s (1 kHz).
pub const DEFAULT_STEP_S: f64 = 1e-3;

/// Constants derived once from the parameters.
#[derive(Clone, Debug)]
struct Derived {
    lf_m: f64,
    /// Wheel positions relative to the CG in the body frame (x, y), m.
    position_m: [(f64, f64); 4],
    /// Half tracks, m: front, rear.
    half_track_m: [f64; 2],
    static_load_n: [f64; 4],
    sprung_mass_kg: f64,
    /// The sprung mass's share on each axle, kg: front, rear.
    sprung_mass_axle_kg: [f64; 2],
    /// `m - c^2 / I` of the coupled planar-roll and planar-pitch equations (`c = m_s h`), kg:
    /// roll, pitch.
    reduced_mass_kg: [f64; 2],
    /// Sprung CG height above the roll axis, m.
    roll_arm_m: f64,
    /// Sprung CG height above the pitch centre, m.
    pitch_arm_m: f64,
    /// Unsprung CG height (the wheel centre), m.
    unsprung_height_m: f64,
    /// Per wheel: is it driven, and its brake limit, N*m.
    driven: [bool; 4],
    brake_max_nm: [f64; 4],
    /// Static camber of each wheel in ISO-W (positive rotating about +x), rad.
    camber_rad: [f64; 4],
    /// Camber of each wheel per body roll, rad/rad (ISO-W, roll positive about +x).
    camber_per_roll: [f64; 4],
    /// Road-wheel angle of each wheel per body roll, rad/rad.
    roll_steer: [f64; 4],
    /// Camber of each wheel (ISO-W) per metre of its bump travel, rad/m, and per square
    /// metre, rad/m^2.
    camber_per_bump: [f64; 4],
    camber_per_bump2: [f64; 4],
    /// Road-wheel angle of each wheel per metre of its bump travel, rad/m.
    bump_steer: [f64; 4],
    /// Road-wheel angle of each wheel per newton of its lateral force, rad/N.
    compliance_steer: [f64; 4],
    /// Lateral compliance of each wheel's suspension, m/N.
    lateral_compliance_m_per_n: [f64; 4],
    /// The tires' vertical compliance, m/N (their deflection is not suspension travel).
    tire_compliance_m_per_n: [f64; 4],
    /// Does any wheel's camber or steer follow its travel (then the travel is resolved)?
    travel_kinematics: bool,
    /// Does any wheel's steer follow body roll, travel or force?
    steer_kinematics: bool,
    /// Does any wheel's steer follow its lateral force?
    force_steer: bool,
    /// Rolling resistance coefficient added for tires whose file has none.
    rolling_resistance_fallback: [f64; 4],
    /// Low-speed carcass damping per wheel (longitudinal, lateral), N*s/m.
    low_speed_damping_ns_per_m: [(f64, f64); 4],
}

/// A vehicle: parameters, its four tires (mounted on their sides) and derived constants.
#[derive(Clone, Debug)]
pub struct Vehicle {
    params: VehicleParams,
    tires: FourTires,
    derived: Derived,
}

/// Per-step commands after clamping and powertrain distribution.
#[derive(Clone, Copy, Debug)]
struct Commands {
    steer_rad: [f64; 4],
    /// Sine and cosine of each road-wheel angle (once per step, not per stage).
    steer_sin_cos: [(f64, f64); 4],
    /// Sine and cosine of the road's grade (once per step).
    grade_sin_cos: (f64, f64),
    mean_steer_rad: f64,
    drive_nm: [f64; 4],
    brake_nm: [f64; 4],
}

/// A wheel's kinematics within one evaluation of the equations.
#[derive(Clone, Copy, Debug, Default)]
struct WheelKinematics {
    /// Road-wheel angle (the command's and the roll steer), rad.
    steer_rad: f64,
    /// Sine and cosine of the road-wheel angle.
    sin_d: f64,
    cos_d: f64,
    /// Wheel-centre velocity in the wheel frame, m/s.
    vcx: f64,
    vcy: f64,
    /// Spin, rad/s.
    omega: f64,
    /// Effective rolling radius, m.
    re: f64,
    /// Longitudinal slip velocity, m/s.
    vsx: f64,
    /// The tire's low-speed threshold, m/s.
    vx_low: f64,
}

/// What one evaluation of the equations produces (besides the signals, written only when
/// asked for); written in place by [`Vehicle::evaluate`].
#[derive(Clone, Copy)]
struct Evaluation {
    /// Relaxation lengths used for the tires, m.
    lengths: [RelaxationLengths; 4],
    rates: [f64; STATE_LEN],
    /// Torque on each wheel other than the brake, N*m (for the static brake hold).
    wheel_torque_nm: [f64; 4],
}

impl Evaluation {
    const ZERO: Self = Self {
        lengths: [RelaxationLengths {
            longitudinal_m: 0.0,
            lateral_m: 0.0,
        }; 4],
        rates: [0.0; STATE_LEN],
        wheel_torque_nm: [0.0; 4],
    };
}

impl Vehicle {
    /// Build a vehicle from validated parameters and its front and rear tires (as loaded;
    /// they are mounted on the left and right here).
    pub fn new(params: VehicleParams, front: Tire, rear: Tire) -> Result<Self, VehicleError> {
        crate::validate::validate(&params, &params.name)?;
        let derived = derive(&params, &front, &rear);
        use yawlab_tire::Side;
        let tires = FourTires::new([
            front.clone().mounted_on(Side::Left),
            front.mounted_on(Side::Right),
            rear.clone().mounted_on(Side::Left),
            rear.mounted_on(Side::Right),
        ]);
        let mut v = Self {
            params,
            tires,
            derived,
        };
        for i in 0..4 {
            let tire = &v.tires[i];
            v.derived.low_speed_damping_ns_per_m[i] =
                low_speed_damping(tire, v.derived.static_load_n[i]);
            let probe = tire.forces(&TireInput {
                fz_n: tire.nominal_load_n(),
                vx_mps: 20.0,
                ..TireInput::default()
            });
            if probe.my_nm == 0.0 {
                v.derived.rolling_resistance_fallback[i] =
                    v.params.tires.rolling_resistance_fallback;
            }
        }
        Ok(v)
    }

    /// The parameters.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// The tire of a corner (0 FL, 1 FR, 2 RL, 3 RR), mounted on its side.
    pub fn tire(&self, corner: usize) -> &Tire {
        &self.tires[corner]
    }

    /// Static normal loads on a flat road at rest, N (FL, FR, RL, RR).
    pub fn static_loads_n(&self) -> [f64; 4] {
        self.derived.static_load_n
    }

    /// Distance from the CG to the front axle, m.
    pub fn cg_to_front_axle_m(&self) -> f64 {
        self.derived.lf_m
    }

    /// Wheel positions relative to the CG in the body frame, (x, y) in m.
    pub fn wheel_positions_m(&self) -> [(f64, f64); 4] {
        self.derived.position_m
    }

    /// Steady-state roll of the sprung mass per unit lateral acceleration, rad/(m/s^2):
    /// `m_s h_phi / (K_phi - m_s g h_phi)` (roll moment balance with gravity's overturning
    /// term; positive: left side up in a left turn, `a_y > 0`).
    pub fn roll_gradient_rad_per_mps2(&self) -> f64 {
        let d = &self.derived;
        let c = d.sprung_mass_kg * d.roll_arm_m;
        c / (self.params.suspension.roll_stiffness_nm_per_rad - c * GRAVITY_MPS2)
    }

    /// The suspension kinematics and compliance as an equivalent steer per newton of axle
    /// lateral force, rad/N (front, rear; ISO signs: positive steers the axle toward its
    /// force), exact in steady cornering at constant speed, where the roll is the roll
    /// gradient times `a_y` and `a_y` is the axle's force over its share of the mass
    /// (`m l_r / L` front, `m l_f / L` rear): compliance steer `k / 2` (each wheel carries half
    /// the force), roll and bump steer `(eps + h tau) g_phi / m_a` and camber thrust
    /// `-(C_gamma / C_alpha) (c_roll + D tau) g_phi / m_a`, with `tau` the wheel travel per
    /// radian of roll (half the track less the tire's deflection under the load transfer) and
    /// `C_gamma`, `C_alpha` the axle's camber and cornering stiffness at the static loads. An
    /// axle of cornering stiffness `C` then acts as one of `C / (1 - C lambda)`
    /// ([`crate::bicycle::SingleTrack::from_vehicle`]). Both 0 without kinematics.
    pub fn steady_kinematic_steer_rad_per_n(&self) -> [f64; 2] {
        let p = &self.params;
        let d = &self.derived;
        let s = &p.suspension;
        let g_phi = self.roll_gradient_rad_per_mps2();
        let l = p.geometry.wheelbase_m;
        let lr = p.geometry.cg_to_rear_axle_m;
        let axle_mass = [p.mass.mass_kg * lr / l, p.mass.mass_kg * (l - lr) / l];
        let share = [
            s.roll_stiffness_front_share,
            1.0 - s.roll_stiffness_front_share,
        ];
        let rc = [s.roll_centre_height_front_m, s.roll_centre_height_rear_m];
        let compliance = [
            s.compliance_steer_front_rad_per_n,
            s.compliance_steer_rear_rad_per_n,
        ];
        let roll_steer = [s.roll_steer_front, s.roll_steer_rear];
        let bump_steer = [s.bump_steer_front_rad_per_m, s.bump_steer_rear_rad_per_m];
        let camber_roll = [s.camber_per_roll_front, s.camber_per_roll_rear];
        let camber_bump = [
            s.camber_per_bump_front_rad_per_m,
            s.camber_per_bump_rear_rad_per_m,
        ];
        std::array::from_fn(|a| {
            let track = 2.0 * d.half_track_m[a];
            // The load transfer per radian of roll in steady cornering, N/rad.
            let transfer = (share[a] * s.roll_stiffness_nm_per_rad
                + (d.sprung_mass_axle_kg[a] * rc[a]
                    + 2.0 * p.wheels.unsprung_mass_kg * d.unsprung_height_m)
                    / g_phi)
                / track;
            let tau = 0.5 * track - transfer * d.tire_compliance_m_per_n[2 * a];
            let steer = roll_steer[a] + bump_steer[a] * tau;
            let camber = camber_roll[a] + camber_bump[a] * tau;
            let camber_ratio = if camber == 0.0 {
                0.0
            } else {
                self.axle_camber_over_cornering_stiffness(a)
            };
            // Camber thrust is a slip-angle shift (C_gamma / C_alpha) gamma: a steer of minus
            // that.
            0.5 * compliance[a] + (steer - camber_ratio * camber) * g_phi / axle_mass[a]
        })
    }

    /// An axle's camber stiffness over its cornering stiffness at the static loads and
    /// camber, zero slip (ISO: both negative, the ratio positive), rad/rad.
    fn axle_camber_over_cornering_stiffness(&self, axle: usize) -> f64 {
        let (mut c_gamma, mut c_alpha) = (0.0, 0.0);
        let h = 1e-4;
        for i in [2 * axle, 2 * axle + 1] {
            let at = |alpha_rad: f64, dgamma: f64| {
                self.tires[i]
                    .evaluate(
                        &TireInput {
                            fz_n: self.derived.static_load_n[i],
                            alpha_rad,
                            gamma_rad: self.derived.camber_rad[i] + dgamma,
                            vx_mps: 20.0,
                            ..TireInput::default()
                        },
                        SlipMode::Combined,
                    )
                    .fy_n
            };
            c_gamma += (at(0.0, h) - at(0.0, -h)) / (2.0 * h);
            c_alpha += (at(h, 0.0) - at(-h, 0.0)) / (2.0 * h);
        }
        c_gamma / c_alpha
    }

    /// Steady-state pitch of the sprung mass per unit longitudinal deceleration,
    /// rad/(m/s^2): `m_s h_theta / (K_theta - m_s g h_theta)`, so the pitch is this times
    /// `-a_x` (positive: nose down when braking).
    pub fn pitch_gradient_rad_per_mps2(&self) -> f64 {
        let d = &self.derived;
        let c = d.sprung_mass_kg * d.pitch_arm_m;
        c / (self.params.suspension.pitch_stiffness_nm_per_rad - c * GRAVITY_MPS2)
    }
    /// A state driving straight at `speed_mps` along `yaw_rad` from (x, y), wheels rolling
    /// freely, suspension at rest, tire slips zero.
    pub fn initial_state(&self, speed_mps: f64, x_m: f64, y_m: f64, yaw_rad: f64) -> VehicleState {
        let mut s = VehicleState {
            x_m,
            y_m,
            yaw_rad,
            vx_mps: speed_mps,
            ..VehicleState::default()
        };
        for i in 0..4 {
            let fz = self.derived.static_load_n[i];
            let omega_guess = speed_mps / self.tires[i].unloaded_radius_m();
            let re = self.tires[i].effective_rolling_radius_m(fz, omega_guess);
            s.wheel_speed_radps[i] = speed_mps / re;
        }
        s
    }

    /// Advance `state` by one step of `dt_s` with the inputs held (RK4, then the brake lock
    /// and low-speed slip limits). Allocates nothing.
    pub fn step(&self, state: &mut VehicleState, input: &VehicleInput, road: &Road, dt_s: f64) {
        self.step_inner(state, input, road, dt_s);
    }

    /// [`Vehicle::step`], returning the signals at the state it started from, exactly what
    /// [`Vehicle::outputs`] gives there with the same inputs: the first RK4 stage evaluates
    /// that state already, so a loop that wants both pays for one evaluation, not two.
    /// Allocates nothing.
    pub fn step_with_outputs(
        &self,
        state: &mut VehicleState,
        input: &VehicleInput,
        road: &Road,
        dt_s: f64,
    ) -> VehicleOutputs {
        let lagless = self.params.powertrain.time_constant_s <= 0.0
            || self.params.brakes.time_constant_s <= 0.0;
        if lagless {
            // The first stage then sees the commanded torques, not the state's.
            let outputs = self.outputs(state, input, road);
            self.step_inner(state, input, road, dt_s);
            outputs
        } else {
            self.step_inner(state, input, road, dt_s)
        }
    }

    /// The step; returns the first stage's outputs (at the state after the lagless actuators
    /// took their commands).
    fn step_inner(
        &self,
        state: &mut VehicleState,
        input: &VehicleInput,
        road: &Road,
        dt_s: f64,
    ) -> VehicleOutputs {
        let cmd = self.commands(input, road);
        let mut start = *state;
        // Actuators without lag follow their command at once.
        if self.params.powertrain.time_constant_s <= 0.0 {
            start.drive_torque_nm = cmd.drive_nm;
        }
        if self.params.brakes.time_constant_s <= 0.0 {
            start.brake_torque_nm = cmd.brake_nm;
        }
        // A braked wheel that would stop within this step, and that the brake can hold, is
        // locked now: the stages then all see the static hold instead of a brake torque
        // that flips sign as the spin crosses zero (which would chatter).
        let mut outputs = VehicleOutputs::default();
        let yaw0 = YawAngle::new(start.yaw_rad);
        let mut first = Evaluation::ZERO;
        self.evaluate(
            &start,
            yaw0.sin_cos,
            &cmd,
            road,
            None,
            Some(&mut outputs),
            &mut first,
        );
        let lengths = first.lengths;
        let mut locked_any = false;
        for i in 0..4 {
            let w0 = start.wheel_speed_radps[i];
            let t_brake = start.brake_torque_nm[i];
            if t_brake > 0.0
                && w0 != 0.0
                && w0 * (w0 + first.rates[10 + i] * dt_s) <= 0.0
                && first.wheel_torque_nm[i].abs() <= t_brake
            {
                start.wheel_speed_radps[i] = 0.0;
                locked_any = true;
            }
        }
        if locked_any {
            let sin_cos = yaw0.sin_cos;
            self.evaluate(
                &start,
                sin_cos,
                &cmd,
                road,
                Some(&lengths),
                None,
                &mut first,
            );
        }
        let k1 = &first.rates;
        let x0 = start.to_array();
        let t0 = start.time_s;
        let stage = |s: &VehicleState, e: &mut Evaluation| {
            self.evaluate(s, yaw0.near(s.yaw_rad), &cmd, road, Some(&lengths), None, e)
        };
        let (mut e2, mut e3, mut e4) = (Evaluation::ZERO, Evaluation::ZERO, Evaluation::ZERO);
        let s2 = VehicleState::from_array(&axpy(&x0, k1, 0.5 * dt_s), t0 + 0.5 * dt_s);
        stage(&s2, &mut e2);
        let k2 = &e2.rates;
        let s3 = VehicleState::from_array(&axpy(&x0, k2, 0.5 * dt_s), t0 + 0.5 * dt_s);
        stage(&s3, &mut e3);
        let k3 = &e3.rates;
        let s4 = VehicleState::from_array(&axpy(&x0, k3, dt_s), t0 + dt_s);
        stage(&s4, &mut e4);
        let k4 = &e4.rates;
        let mut x1 = x0;
        for j in 0..STATE_LEN {
            x1[j] += dt_s / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        let mut next = VehicleState::from_array(&x1, t0 + dt_s);
        // Brakes never reverse a wheel: a braked wheel whose spin changed sign is locked.
        for i in 0..4 {
            let (w0, w1) = (start.wheel_speed_radps[i], next.wheel_speed_radps[i]);
            let reversed = w0 * w1 < 0.0;
            // Started locked and moved: it may only if the other torques beat the brake.
            let broke_free = w0 == 0.0 && w1 != 0.0;
            if start.brake_torque_nm[i] > 0.0
                && (reversed
                    || broke_free && {
                        let mut e = Evaluation::ZERO;
                        self.evaluate(
                            &next.with_wheel_locked(i),
                            next.yaw_rad.sin_cos(),
                            &cmd,
                            road,
                            Some(&lengths),
                            None,
                            &mut e,
                        );
                        e.wheel_torque_nm[i].abs() <= next.brake_torque_nm[i]
                    })
            {
                next.wheel_speed_radps[i] = 0.0;
            }
            if self.params.brakes.time_constant_s <= 0.0 {
                next.brake_torque_nm[i] = cmd.brake_nm[i];
            }
            if self.params.powertrain.time_constant_s <= 0.0 {
                next.drive_torque_nm[i] = cmd.drive_nm[i];
            }
        }
        self.limit_slip_at_low_speed(&mut next);
        *state = next;
        outputs
    }

    /// Advance many vehicles (same parameters and road) by one step each: `states[i]` with
    /// `inputs[i]`. The lengths must match (extra entries of the longer slice are ignored).
    pub fn step_batch(
        &self,
        states: &mut [VehicleState],
        inputs: &[VehicleInput],
        road: &Road,
        dt_s: f64,
    ) {
        for (s, u) in states.iter_mut().zip(inputs) {
            self.step(s, u, road, dt_s);
        }
    }

    /// The signals at a state with the given inputs (forces, loads, accelerations, ...).
    pub fn outputs(
        &self,
        state: &VehicleState,
        input: &VehicleInput,
        road: &Road,
    ) -> VehicleOutputs {
        let cmd = self.commands(input, road);
        let mut outputs = VehicleOutputs::default();
        self.evaluate(
            state,
            state.yaw_rad.sin_cos(),
            &cmd,
            road,
            None,
            Some(&mut outputs),
            &mut Evaluation::ZERO.clone(),
        );
        outputs
    }

    /// Time derivative of the integrated states at a state with given inputs, in the order
    /// of [`VehicleState::to_array`] (for linearisation by finite differences).
    pub fn state_derivative(
        &self,
        state: &VehicleState,
        input: &VehicleInput,
        road: &Road,
    ) -> [f64; STATE_LEN] {
        let cmd = self.commands(input, road);
        let mut e = Evaluation::ZERO;
        let sin_cos = state.yaw_rad.sin_cos();
        self.evaluate(state, sin_cos, &cmd, road, None, None, &mut e);
        e.rates
    }

    /// Kinetic energy of the vehicle (translation, yaw, roll, pitch, wheel spin, and the
    /// coupling of the sprung mass's roll and pitch with the translation), J.
    pub fn kinetic_energy_j(&self, s: &VehicleState) -> f64 {
        let p = &self.params;
        let d = &self.derived;
        let translation = 0.5 * p.mass.mass_kg * (s.vx_mps * s.vx_mps + s.vy_mps * s.vy_mps);
        let coupling = d.sprung_mass_kg
            * (d.pitch_arm_m * s.vx_mps * s.pitch_rate_radps
                - d.roll_arm_m * s.vy_mps * s.roll_rate_radps);
        let yaw = 0.5 * p.mass.yaw_inertia_kgm2 * s.yaw_rate_radps * s.yaw_rate_radps;
        let roll = 0.5 * p.mass.roll_inertia_kgm2 * s.roll_rate_radps * s.roll_rate_radps;
        let pitch = 0.5 * p.mass.pitch_inertia_kgm2 * s.pitch_rate_radps * s.pitch_rate_radps;
        let wheels: f64 = s
            .wheel_speed_radps
            .iter()
            .map(|w| 0.5 * p.wheels.spin_inertia_kgm2 * w * w)
            .sum();
        translation + coupling + yaw + roll + pitch + wheels
    }

    /// Energy stored in the roll and pitch springs less the work gravity does as the sprung
    /// CG swings out, J (zero at rest).
    pub fn suspension_energy_j(&self, s: &VehicleState) -> f64 {
        let p = &self.params.suspension;
        let d = &self.derived;
        let ms_g = d.sprung_mass_kg * GRAVITY_MPS2;
        0.5 * p.roll_stiffness_nm_per_rad * s.roll_rad * s.roll_rad
            + 0.5 * p.pitch_stiffness_nm_per_rad * s.pitch_rad * s.pitch_rad
            - ms_g * d.roll_arm_m * (1.0 - s.roll_rad.cos())
            - ms_g * d.pitch_arm_m * (1.0 - s.pitch_rad.cos())
    }

    /// Clamp and distribute the commands, turn the steering into road-wheel angles, and take
    /// what the step needs of the road's grade.
    fn commands(&self, u: &VehicleInput, road: &Road) -> Commands {
        let p = &self.params;
        let max_steer = p.steering.max_road_wheel_angle_rad;
        let driver = finite_or_zero(u.steering_wheel_angle_rad) / p.steering.ratio;
        let mean = (driver.clamp(-max_steer, max_steer) + finite_or_zero(u.steer_addition_rad))
            .clamp(-max_steer, max_steer);
        let (left, right) = ackermann(
            mean,
            p.geometry.wheelbase_m,
            p.geometry.track_front_m,
            p.steering.ackermann,
        );
        let t_max = p.powertrain.max_wheel_torque_nm;
        let mut drive = [0.0; 4];
        for ((d, &driven), &command) in drive
            .iter_mut()
            .zip(&self.derived.driven)
            .zip(&u.drive_torque_nm)
        {
            if driven {
                *d = finite_or_zero(command).clamp(-t_max, t_max);
            }
        }
        if p.powertrain.kind == PowertrainKind::OpenDifferential {
            for (l, r) in [(FL, FR), (RL, RR)] {
                let mean = 0.5 * (drive[l] + drive[r]);
                drive[l] = mean;
                drive[r] = mean;
            }
        }
        let mut brake = [0.0; 4];
        for ((b, &max), &command) in brake
            .iter_mut()
            .zip(&self.derived.brake_max_nm)
            .zip(&u.brake_torque_nm)
        {
            *b = finite_or_zero(command).clamp(0.0, max);
        }
        let steer_rad = [left, right, 0.0, 0.0];
        Commands {
            steer_rad,
            // The rear wheels do not steer: sin 0 = 0, cos 0 = 1.
            steer_sin_cos: [left.sin_cos(), right.sin_cos(), (0.0, 1.0), (0.0, 1.0)],
            grade_sin_cos: road.grade_rad.sin_cos(),
            mean_steer_rad: mean,
            drive_nm: drive,
            brake_nm: brake,
        }
    }

    /// The equations of motion at one state, with the sine and cosine of its yaw angle,
    /// written into `evaluation`; the signals there are written into `outputs` when it is
    /// given. `lengths`: the tires' relaxation lengths to use; `None` computes them at this
    /// state's loads (the RK4 stages of a step share the first stage's: the loads hardly
    /// change within a step, and the tire's relaxation-length formula is costly).
    // The inner evaluation's inputs and outputs are distinct, and it writes in place.
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        s: &VehicleState,
        (sin_yaw, cos_yaw): (f64, f64),
        cmd: &Commands,
        road: &Road,
        lengths: Option<&[RelaxationLengths; 4]>,
        mut outputs: Option<&mut VehicleOutputs>,
        evaluation: &mut Evaluation,
    ) {
        let p = &self.params;
        let d = &self.derived;
        let m = p.mass.mass_kg;

        // Aerodynamics.
        let q = 0.5 * p.aero.air_density_kg_per_m3 * s.vx_mps * s.vx_mps;
        let drag = q * p.aero.drag_area_m2;
        let drag_x = -drag * s.vx_mps.signum();
        let downforce = q * p.aero.downforce_area_m2;
        let downforce_axle = [
            downforce * p.aero.downforce_front_share,
            downforce * (1.0 - p.aero.downforce_front_share),
        ];
        // Grade along world x: gravity's components in the body frame.
        let (sin_grade, cos_grade) = cmd.grade_sin_cos;
        let grade_x = -m * GRAVITY_MPS2 * sin_grade * cos_yaw;
        let grade_y = m * GRAVITY_MPS2 * sin_grade * sin_yaw;

        // Normal loads.
        let sus = &p.suspension;
        let ms = d.sprung_mass_kg;
        let mu_wheel = p.wheels.unsprung_mass_kg;
        let ax_l = s.load_transfer_ax_mps2;
        let ay_l = s.load_transfer_ay_mps2;
        let pitch_moment = sus.pitch_stiffness_nm_per_rad * s.pitch_rad
            + sus.pitch_damping_nms_per_rad * s.pitch_rate_radps;
        let longitudinal = (pitch_moment
            - (ms * sus.pitch_centre_height_m + 4.0 * mu_wheel * d.unsprung_height_m) * ax_l
            - drag * s.vx_mps.signum() * p.aero.drag_height_m)
            / p.geometry.wheelbase_m;
        let roll_moment = sus.roll_stiffness_nm_per_rad * s.roll_rad
            + sus.roll_damping_nms_per_rad * s.roll_rate_radps;
        let share = [
            sus.roll_stiffness_front_share,
            1.0 - sus.roll_stiffness_front_share,
        ];
        let ms_axle = d.sprung_mass_axle_kg;
        let rc = [
            sus.roll_centre_height_front_m,
            sus.roll_centre_height_rear_m,
        ];
        let mut fz = [0.0; 4];
        let mut deflection_load_n = [0.0; 4];
        for axle in 0..2 {
            let lateral = (share[axle] * roll_moment
                + (ms_axle[axle] * rc[axle] + 2.0 * mu_wheel * d.unsprung_height_m) * ay_l)
                / (2.0 * d.half_track_m[axle]);
            let long = if axle == 0 {
                longitudinal
            } else {
                -longitudinal
            };
            let (left, right) = (2 * axle, 2 * axle + 1);
            let base_l = d.static_load_n[left] * cos_grade + 0.5 * (downforce_axle[axle] + long);
            let base_r = d.static_load_n[right] * cos_grade + 0.5 * (downforce_axle[axle] + long);
            fz[left] = (base_l - lateral).max(0.0);
            fz[right] = (base_r + lateral).max(0.0);
            // The tires' deflection under the load transfer, lateral and longitudinal, is
            // travel the suspension does not take (not under the downforce or the grade's
            // share: the body has no heave, so those move no wheel).
            let longitudinal_share = 0.5 * long;
            deflection_load_n[left] = fz[left] - base_l + longitudinal_share;
            deflection_load_n[right] = fz[right] - base_r + longitudinal_share;
        }

        // Tires.
        let Evaluation {
            lengths: used_lengths,
            rates,
            wheel_torque_nm: wheel_torque,
        } = evaluation;
        *rates = [0.0; STATE_LEN];
        let mut sum_fx = 0.0;
        let mut sum_fy = 0.0;
        let mut sum_mz = 0.0;
        *wheel_torque = [0.0; 4];
        *used_lengths = Evaluation::ZERO.lengths;
        let relax = p.tires.slip_dynamics == SlipDynamicsParam::Relaxation;
        // The wheels' kinematics and tire inputs, then the four tires at once.
        let mut kin = [WheelKinematics::default(); 4];
        let mut inputs = [TireInput::default(); 4];
        for i in 0..4 {
            let tire = &self.tires[i];
            let (xi, yi) = d.position_m[i];
            // Bump travel: the body's roll and pitch at the wheel less the tire's deflection
            // (resolved only when some kinematics needs it).
            let bump_m = if d.travel_kinematics {
                -yi * s.roll_rad + xi * s.pitch_rad
                    - deflection_load_n[i] * d.tire_compliance_m_per_n[i]
            } else {
                0.0
            };
            // Roll and bump steer add to the commanded angle (no cost when they are zero).
            let (steer, (sin_d, cos_d)) = if !d.steer_kinematics {
                (cmd.steer_rad[i], cmd.steer_sin_cos[i])
            } else {
                // A few mrad from the command: its sine and cosine by the series.
                let extra = d.roll_steer[i] * s.roll_rad + d.bump_steer[i] * bump_m;
                let a = cmd.steer_rad[i] + extra;
                (a, sin_cos_near(cmd.steer_sin_cos[i], a, extra))
            };
            let vbx = s.vx_mps - s.yaw_rate_radps * yi;
            let vby = s.vy_mps + s.yaw_rate_radps * xi;
            let vcx = vbx * cos_d + vby * sin_d;
            let vcy = -vbx * sin_d + vby * cos_d;
            let omega = s.wheel_speed_radps[i];
            let re = tire.effective_rolling_radius_m(fz[i], omega);
            let vsx = vcx - omega * re;
            let vx_low = tire.low_speed_threshold_mps();
            // With transient slip the slip angle is atan of the state, taken with the tires.
            let (kappa, alpha) = if relax {
                (s.tire_slip[i].kappa, 0.0)
            } else {
                let den = vcx.abs().max(vx_low);
                (-vsx / den, (vcy / den).atan())
            };
            let world_x = s.x_m + xi * cos_yaw - yi * sin_yaw;
            let world_y = s.y_m + xi * sin_yaw + yi * cos_yaw;
            let mu = road.mu_at(world_x, world_y);
            inputs[i] = TireInput {
                fz_n: fz[i],
                kappa,
                alpha_rad: alpha,
                gamma_rad: d.camber_rad[i]
                    + d.camber_per_roll[i] * s.roll_rad
                    + (d.camber_per_bump[i] + d.camber_per_bump2[i] * bump_m) * bump_m,
                vx_mps: vcx,
                mu,
            };
            kin[i] = WheelKinematics {
                steer_rad: steer,
                sin_d,
                cos_d,
                vcx,
                vcy,
                omega,
                re,
                vsx,
                vx_low,
            };
        }

        let mut all_forces = [TireForces::ZERO; 4];
        if relax {
            // Lengths at no less than a quarter of the static load: a lifting wheel would
            // otherwise relax faster than the step can follow.
            *used_lengths = match lengths {
                Some(l) => *l,
                None => {
                    let loads = std::array::from_fn(|i| fz[i].max(0.25 * d.static_load_n[i]));
                    let mut l = self.tires.relaxation_lengths(&loads);
                    // The suspension's lateral compliance in series with the carcass adds
                    // `C_alpha c` to the lateral relaxation length (params doc).
                    for (i, li) in l.iter_mut().enumerate() {
                        let c = d.lateral_compliance_m_per_n[i];
                        if c != 0.0 {
                            let k = self.tires[i].slip_stiffness(loads[i]).cornering_n_per_rad;
                            li.lateral_m += c * k.abs();
                        }
                    }
                    l
                }
            };
            let tan_alpha = std::array::from_fn(|i| s.tire_slip[i].tan_alpha);
            self.tires.evaluate_at_slip_tangents(
                &mut inputs,
                &tan_alpha,
                SlipMode::Combined,
                &mut all_forces,
            );
        } else {
            all_forces = self.tires.evaluate(&inputs, SlipMode::Combined);
        }
        // Compliance steer: the force of the slip state turns the wheel, which changes the
        // slip velocities that drive the state (no algebraic loop: the force does not depend
        // on the angle within the evaluation).
        if d.force_steer {
            for i in 0..4 {
                let k = d.compliance_steer[i];
                if k == 0.0 {
                    continue;
                }
                let w = &mut kin[i];
                let (xi, yi) = d.position_m[i];
                let extra = k * all_forces[i].fy_n;
                w.steer_rad += extra;
                (w.sin_d, w.cos_d) = sin_cos_near((w.sin_d, w.cos_d), w.steer_rad, extra);
                let vbx = s.vx_mps - s.yaw_rate_radps * yi;
                let vby = s.vy_mps + s.yaw_rate_radps * xi;
                w.vcx = vbx * w.cos_d + vby * w.sin_d;
                w.vcy = -vbx * w.sin_d + vby * w.cos_d;
                w.vsx = w.vcx - w.omega * w.re;
            }
        }
        for i in 0..4 {
            let (xi, yi) = d.position_m[i];
            let WheelKinematics {
                steer_rad,
                sin_d,
                cos_d,
                vcx,
                vcy,
                omega,
                re,
                vsx,
                vx_low,
            } = kin[i];
            let TireInput {
                kappa,
                alpha_rad: alpha,
                mu,
                ..
            } = inputs[i];
            let f = all_forces[i];
            // Below VXLOW the carcass damping acts beside its spring (module doc).
            let (fx_n, fy_n) = if relax {
                let w = 1.0 - low_speed_factor(vcx, vx_low);
                (
                    f.fx_n - w * d.low_speed_damping_ns_per_m[i].0 * vsx,
                    f.fy_n - w * d.low_speed_damping_ns_per_m[i].1 * vcy,
                )
            } else {
                (f.fx_n, f.fy_n)
            };
            let my = f.my_nm
                - d.rolling_resistance_fallback[i] * fz[i] * re * rolling_direction(vcx, vx_low);
            // Body-frame forces and yaw moment.
            let fxb = fx_n * cos_d - fy_n * sin_d;
            let fyb = fx_n * sin_d + fy_n * cos_d;
            sum_fx += fxb;
            sum_fy += fyb;
            sum_mz += xi * fyb - yi * fxb + f.mz_nm;

            // Wheel spin. Fx acts on the wheel through the effective rolling radius, the
            // radius of the slip: then the tire's power `Fx (V - Omega R_e)` is exactly the
            // slip loss, and no slip-free force can create energy.
            let other = s.drive_torque_nm[i] - fx_n * re + my;
            let t_brake = s.brake_torque_nm[i].max(0.0);
            let brake = if omega > 0.0 {
                -t_brake
            } else if omega < 0.0 {
                t_brake
            } else {
                -other.clamp(-t_brake, t_brake)
            };
            wheel_torque[i] = other;
            rates[10 + i] = (other + brake) / p.wheels.spin_inertia_kgm2;

            // Transient slip, with the low-speed raised relaxation speed.
            if relax {
                let lengths = used_lengths[i];
                let rate = s.tire_slip[i].derivative_with_speed(vsx, vcy, vcx.abs(), &lengths);
                rates[14 + i] = rate.kappa;
                rates[18 + i] = rate.tan_alpha;
            }
            // Actuator lags.
            let tau_d = p.powertrain.time_constant_s;
            if tau_d > 0.0 {
                rates[22 + i] = (cmd.drive_nm[i] - s.drive_torque_nm[i]) / tau_d;
            }
            let tau_b = p.brakes.time_constant_s;
            if tau_b > 0.0 {
                rates[26 + i] = (cmd.brake_nm[i] - s.brake_torque_nm[i]) / tau_b;
            }

            if let Some(out) = outputs.as_deref_mut() {
                let wheels: &mut WheelOutputs = &mut out.wheels;
                wheels.steer_angle_rad[i] = steer_rad;
                wheels.speed_radps[i] = omega;
                wheels.kappa[i] = kappa;
                wheels.alpha_rad[i] = alpha;
                wheels.fz_n[i] = fz[i];
                wheels.fx_n[i] = fx_n;
                wheels.fy_n[i] = fy_n;
                wheels.mz_nm[i] = f.mz_nm;
                wheels.mu[i] = mu;
                wheels.drive_torque_nm[i] = s.drive_torque_nm[i];
                wheels.brake_torque_nm[i] = brake;
            }
        }

        // Planar motion coupled with roll and pitch of the sprung mass (module doc): the
        // sprung CG sits h_phi above the roll axis and h_theta above the pitch centre, so
        // m a_y - c_phi phi'' = sum Fy, I_phi phi'' - c_phi a_y = R_phi (and likewise in
        // pitch with the opposite sign), c = m_s h; solved for the accelerations.
        let g = GRAVITY_MPS2;
        let sum_fx_ext = sum_fx + drag_x + grade_x;
        let sum_fy_ext = sum_fy + grade_y;
        let (i_roll, i_pitch) = (p.mass.roll_inertia_kgm2, p.mass.pitch_inertia_kgm2);
        let c_roll = ms * d.roll_arm_m;
        let c_pitch = ms * d.pitch_arm_m;
        let roll_rhs = c_roll * g * s.roll_rad.sin() - roll_moment;
        let pitch_rhs = c_pitch * g * s.pitch_rad.sin() - pitch_moment;
        let [roll_mass, pitch_mass] = d.reduced_mass_kg;
        let ay_ref = (sum_fy_ext + c_roll * roll_rhs / i_roll) / roll_mass;
        let ax_ref = (sum_fx_ext - c_pitch * pitch_rhs / i_pitch) / pitch_mass;
        let roll_acc = (roll_rhs + c_roll * ay_ref) / i_roll;
        let pitch_acc = (pitch_rhs - c_pitch * ax_ref) / i_pitch;
        // The accelerations of the whole vehicle's CG (what the standards and an
        // accelerometer at the CG report).
        let ax = sum_fx_ext / m;
        let ay = sum_fy_ext / m;
        let yaw_acc = sum_mz / p.mass.yaw_inertia_kgm2;
        rates[0] = s.vx_mps * cos_yaw - s.vy_mps * sin_yaw;
        rates[1] = s.vx_mps * sin_yaw + s.vy_mps * cos_yaw;
        rates[2] = s.yaw_rate_radps;
        rates[3] = ax_ref + s.yaw_rate_radps * s.vy_mps;
        rates[4] = ay_ref - s.yaw_rate_radps * s.vx_mps;
        rates[5] = yaw_acc;
        rates[6] = s.roll_rate_radps;
        rates[7] = roll_acc;
        rates[8] = s.pitch_rate_radps;
        rates[9] = pitch_acc;
        rates[30] = (ax - ax_l) / LOAD_TRANSFER_LAG_S;
        rates[31] = (ay - ay_l) / LOAD_TRANSFER_LAG_S;

        if let Some(out) = outputs {
            *out = VehicleOutputs {
                time_s: s.time_s,
                x_m: s.x_m,
                y_m: s.y_m,
                yaw_rad: s.yaw_rad,
                vx_mps: s.vx_mps,
                vy_mps: s.vy_mps,
                speed_mps: s.speed_mps(),
                yaw_rate_radps: s.yaw_rate_radps,
                yaw_acceleration_radps2: yaw_acc,
                sideslip_rad: s.sideslip_rad(),
                ax_mps2: ax,
                ay_mps2: ay,
                roll_rad: s.roll_rad,
                pitch_rad: s.pitch_rad,
                road_wheel_angle_rad: cmd.mean_steer_rad,
                drag_n: drag,
                wheels: out.wheels,
            };
        }
    }

    /// Below VXLOW the carcass cannot deflect past sliding: limit each transient slip to
    /// the slip at which the linear force would reach the peak.
    fn limit_slip_at_low_speed(&self, s: &mut VehicleState) {
        if self.params.tires.slip_dynamics != SlipDynamicsParam::Relaxation {
            return;
        }
        for i in 0..4 {
            let tire = &self.tires[i];
            // Forward speed of the wheel centre (steer neglected: only the size matters).
            let vcx = s.vx_mps - s.yaw_rate_radps * self.derived.position_m[i].1;
            if vcx.abs() >= tire.low_speed_threshold_mps() {
                continue;
            }
            let fz = self.derived.static_load_n[i];
            let k = tire.slip_stiffness(fz);
            let peak = tire.peak_friction(fz);
            let kappa_max = if k.longitudinal_n > 0.0 {
                peak.mu_x * fz / k.longitudinal_n
            } else {
                0.0
            };
            let tan_alpha_max = if k.cornering_n_per_rad > 0.0 {
                peak.mu_y * fz / k.cornering_n_per_rad
            } else {
                0.0
            };
            let t: &mut TransientSlip = &mut s.tire_slip[i];
            t.kappa = t.kappa.clamp(-kappa_max, kappa_max);
            t.tan_alpha = t.tan_alpha.clamp(-tan_alpha_max, tan_alpha_max);
        }
    }
}

/// A step's starting yaw angle with its sine and cosine, for the sines and cosines of the
/// RK4 stages' yaw angles, which differ from it by a few mrad.
#[derive(Clone, Copy, Debug)]
struct YawAngle {
    yaw_rad: f64,
    sin_cos: (f64, f64),
}

impl YawAngle {
    /// Largest difference from the start taken by [`YawAngle::near`]'s series, rad (the
    /// series' next terms are below 3e-18 there); beyond it libm is called.
    const SERIES_LIMIT_RAD: f64 = 0.01;

    fn new(yaw_rad: f64) -> Self {
        Self {
            yaw_rad,
            sin_cos: yaw_rad.sin_cos(),
        }
    }

    /// Sine and cosine of `yaw_rad`, by the angle-addition formulas from the start's: with
    /// `d = yaw - yaw0` (exact: the two are close), `sin(yaw0 + d) = s0 cos d + c0 sin d`,
    /// `cos(yaw0 + d) = c0 cos d - s0 sin d`, `sin d` and `cos d` by their Taylor series.
    /// Within a few ulp of libm's, for a third of its cost.
    fn near(&self, yaw_rad: f64) -> (f64, f64) {
        sin_cos_near(self.sin_cos, yaw_rad, yaw_rad - self.yaw_rad)
    }
}

/// Sine and cosine of `angle_rad`, which is `d` from an angle whose sine and cosine are
/// `(s0, c0)` (exact: the caller knows the difference), by the angle-addition formulas with
/// `sin d`, `cos d` by their Taylor series for `|d|` up to [`YawAngle::SERIES_LIMIT_RAD`]
/// (within a few ulp of libm's), libm beyond.
fn sin_cos_near((s0, c0): (f64, f64), angle_rad: f64, d: f64) -> (f64, f64) {
    if d.is_nan() || d.abs() > YawAngle::SERIES_LIMIT_RAD {
        return angle_rad.sin_cos();
    }
    let d2 = d * d;
    let sin_d = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0)));
    let cos_d = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0)));
    (s0 * cos_d + c0 * sin_d, c0 * cos_d - s0 * sin_d)
}

impl YawAngle {}

impl VehicleState {
    /// The same state with one wheel's spin set to zero.
    fn with_wheel_locked(&self, i: usize) -> Self {
        let mut s = *self;
        s.wheel_speed_radps[i] = 0.0;
        s
    }
}

/// Damping ratio of the tire carcass at standstill (module doc), dimensionless.
pub const LOW_SPEED_DAMPING_RATIO: f64 = 0.3;

/// Carcass damping (longitudinal, lateral) of a wheel at standstill, N*s/m: the damping ratio
/// [`LOW_SPEED_DAMPING_RATIO`] of the corner mass `Fz / g` on the carcass springs `K / sigma`
/// (slip stiffness over relaxation length) at the static load.
fn low_speed_damping(tire: &Tire, fz_n: f64) -> (f64, f64) {
    let k = tire.slip_stiffness(fz_n);
    let sigma = tire.relaxation_lengths(fz_n);
    let mass = fz_n / GRAVITY_MPS2;
    let c = |stiffness: f64, length: f64| {
        let spring = stiffness / length.max(yawlab_tire::transient::MIN_RELAXATION_LENGTH_M);
        2.0 * LOW_SPEED_DAMPING_RATIO * (spring.max(0.0) * mass).sqrt()
    };
    (
        c(k.longitudinal_n, sigma.longitudinal_m),
        c(k.cornering_n_per_rad, sigma.lateral_m),
    )
}

/// Road-wheel angles (left, right) for a mean angle: `ackermann` = 1 gives the ideal
/// Ackermann angles about the rear axle, 0 parallel steer.
fn ackermann(mean_rad: f64, wheelbase_m: f64, track_m: f64, ackermann: f64) -> (f64, f64) {
    let t = mean_rad.tan();
    let half = 0.5 * track_m;
    let ideal_left = (wheelbase_m * t / (wheelbase_m - half * t)).atan();
    let ideal_right = (wheelbase_m * t / (wheelbase_m + half * t)).atan();
    (
        mean_rad + ackermann * (ideal_left - mean_rad),
        mean_rad + ackermann * (ideal_right - mean_rad),
    )
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

fn axpy(x: &[f64; STATE_LEN], k: &[f64; STATE_LEN], h: f64) -> [f64; STATE_LEN] {
    let mut out = *x;
    for j in 0..STATE_LEN {
        out[j] += h * k[j];
    }
    out
}

/// `m - c^2 / I`, kg (see [`Derived::reduced_mass_kg`]).
fn reduced_mass(m: f64, c: f64, i: f64) -> f64 {
    m - c * c / i
}

fn derive(p: &VehicleParams, front: &Tire, rear: &Tire) -> Derived {
    let g = &p.geometry;
    let lr = g.cg_to_rear_axle_m;
    let lf = g.wheelbase_m - lr;
    let m = p.mass.mass_kg;
    let front_each = m * GRAVITY_MPS2 * lr / g.wheelbase_m / 2.0;
    let rear_each = m * GRAVITY_MPS2 * lf / g.wheelbase_m / 2.0;
    let unsprung = p.wheels.unsprung_mass_kg;
    let sprung = m - 4.0 * unsprung;
    let unsprung_height = 0.5 * (front.unloaded_radius_m() + rear.unloaded_radius_m());
    let sprung_height = (m * g.cg_height_m - 4.0 * unsprung * unsprung_height) / sprung;
    let s = &p.suspension;
    let roll_axis_height = s.roll_centre_height_front_m * lr / g.wheelbase_m
        + s.roll_centre_height_rear_m * lf / g.wheelbase_m;
    let roll_arm = sprung_height - roll_axis_height;
    let pitch_arm = sprung_height - s.pitch_centre_height_m;
    let driven = p.powertrain.driven.wheels();
    let w = &p.wheels;
    let travel_kinematics = [
        s.camber_per_bump_front_rad_per_m,
        s.camber_per_bump_rear_rad_per_m,
        s.camber_per_bump2_front_rad_per_m2,
        s.camber_per_bump2_rear_rad_per_m2,
        s.bump_steer_front_rad_per_m,
        s.bump_steer_rear_rad_per_m,
    ]
    .iter()
    .any(|&v| v != 0.0);
    let force_steer =
        s.compliance_steer_front_rad_per_n != 0.0 || s.compliance_steer_rear_rad_per_n != 0.0;
    Derived {
        lf_m: lf,
        position_m: [
            (lf, 0.5 * g.track_front_m),
            (lf, -0.5 * g.track_front_m),
            (-lr, 0.5 * g.track_rear_m),
            (-lr, -0.5 * g.track_rear_m),
        ],
        half_track_m: [0.5 * g.track_front_m, 0.5 * g.track_rear_m],
        static_load_n: [front_each, front_each, rear_each, rear_each],
        sprung_mass_kg: sprung,
        sprung_mass_axle_kg: [sprung * lr / g.wheelbase_m, sprung * lf / g.wheelbase_m],
        reduced_mass_kg: [
            reduced_mass(m, sprung * roll_arm, p.mass.roll_inertia_kgm2),
            reduced_mass(m, sprung * pitch_arm, p.mass.pitch_inertia_kgm2),
        ],
        roll_arm_m: roll_arm,
        pitch_arm_m: pitch_arm,
        unsprung_height_m: unsprung_height,
        driven,
        brake_max_nm: [
            p.brakes.max_torque_front_nm,
            p.brakes.max_torque_front_nm,
            p.brakes.max_torque_rear_nm,
            p.brakes.max_torque_rear_nm,
        ],
        // Top outward: left wheels lean to +y (negative ISO rotation about x), right to -y.
        camber_rad: [
            -w.static_camber_front_rad,
            w.static_camber_front_rad,
            -w.static_camber_rear_rad,
            w.static_camber_rear_rad,
        ],
        // Roll about +x leans the body's top to -y, the wheels' with it by the gain.
        camber_per_roll: [
            p.suspension.camber_per_roll_front,
            p.suspension.camber_per_roll_front,
            p.suspension.camber_per_roll_rear,
            p.suspension.camber_per_roll_rear,
        ],
        roll_steer: [
            p.suspension.roll_steer_front,
            p.suspension.roll_steer_front,
            p.suspension.roll_steer_rear,
            p.suspension.roll_steer_rear,
        ],
        camber_per_bump: sided(
            s.camber_per_bump_front_rad_per_m,
            s.camber_per_bump_rear_rad_per_m,
        ),
        camber_per_bump2: sided(
            s.camber_per_bump2_front_rad_per_m2,
            s.camber_per_bump2_rear_rad_per_m2,
        ),
        bump_steer: sided(s.bump_steer_front_rad_per_m, s.bump_steer_rear_rad_per_m),
        compliance_steer: per_axle(
            s.compliance_steer_front_rad_per_n,
            s.compliance_steer_rear_rad_per_n,
        ),
        lateral_compliance_m_per_n: per_axle(
            s.lateral_compliance_front_m_per_n,
            s.lateral_compliance_rear_m_per_n,
        ),
        tire_compliance_m_per_n: {
            let c = |t: &Tire| 1.0 / t.vertical_stiffness_n_per_m();
            [c(front), c(front), c(rear), c(rear)]
        },
        travel_kinematics,
        steer_kinematics: travel_kinematics
            || force_steer
            || s.roll_steer_front != 0.0
            || s.roll_steer_rear != 0.0,
        force_steer,
        rolling_resistance_fallback: [0.0; 4],
        low_speed_damping_ns_per_m: [(0.0, 0.0); 4],
    }
}

/// A front and a rear value on the four wheels (FL, FR, RL, RR).
fn per_axle(front: f64, rear: f64) -> [f64; 4] {
    [front, front, rear, rear]
}

/// A front and a rear value given top-outward or toe-in (the same on both sides of the car)
/// as ISO rotations about +x or +z of each wheel: the left wheel's is the opposite.
fn sided(front: f64, rear: f64) -> [f64; 4] {
    [-front, front, -rear, rear]
}

#[cfg(test)]
mod tests {
    use super::YawAngle;

    /// The stages' yaw sines and cosines are libm's to a few ulp, for starting angles all
    /// round the circle (and beyond) and differences up to the series' limit and past it.
    #[test]
    fn stage_yaw_sin_cos_match_libm() {
        let mut worst = 0.0f64;
        for k in -2000..=2000 {
            let yaw0 = k as f64 * 0.0137;
            let start = YawAngle::new(yaw0);
            for j in -100..=100 {
                let yaw = yaw0 + j as f64 * 1.3e-4;
                let (s, c) = start.near(yaw);
                let (sl, cl) = yaw.sin_cos();
                worst = worst.max((s - sl).abs()).max((c - cl).abs());
            }
        }
        println!("largest difference from libm: {worst:.2e}");
        assert!(worst < 1e-15, "{worst:e}");
    }
}
