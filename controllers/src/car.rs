//! What a controller knows of the car it drives, taken once from the [`Vehicle`]: mass,
//! geometry, steering, tires, and which wheels have motors and brakes with their limits.

use yawlab_sim::Sensors;
use yawlab_tire::{Tire, TireModel};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{PowertrainKind, Vehicle, GRAVITY_MPS2};

/// The actuators of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelActuators {
    /// Largest drive (and regenerative) torque of the wheel's own motor, N*m; `None` when
    /// the wheel has no motor of its own (undriven, or driven through a differential).
    pub motor_max_nm: Option<f64>,
    /// Largest brake torque, N*m.
    pub brake_max_nm: f64,
    /// Largest drive torque the powertrain gives this wheel, N*m (0: undriven).
    pub drive_max_nm: f64,
}

/// The car as the controllers see it.
#[derive(Clone, Debug)]
pub struct Car {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Yaw inertia, kg*m^2.
    pub yaw_inertia_kgm2: f64,
    /// CG to front axle, m.
    pub lf_m: f64,
    /// CG to rear axle, m.
    pub lr_m: f64,
    /// CG height, m.
    pub cg_height_m: f64,
    /// Front and rear track, m.
    pub track_m: [f64; 2],
    /// Share of the roll stiffness at the front axle, 0..1.
    pub roll_front_share: f64,
    /// Steering ratio, dimensionless.
    pub steering_ratio: f64,
    /// Wheel positions relative to the CG (x, y), m (FL, FR, RL, RR).
    pub wheel_position_m: [(f64, f64); 4],
    /// Unloaded tire radius per wheel, m (torque to force).
    pub wheel_radius_m: [f64; 4],
    /// Effective rolling radius per wheel at its static load, m (spin rate to speed, as the
    /// sensors' reference speed is computed).
    pub rolling_radius_m: [f64; 4],
    /// Steady-state roll per unit lateral acceleration, rad/(m/s^2).
    pub roll_gradient_rad_per_mps2: f64,
    /// Steady-state pitch (nose down) per unit deceleration, rad/(m/s^2).
    pub pitch_gradient_rad_per_mps2: f64,
    /// Static wheel loads, N.
    pub static_load_n: [f64; 4],
    /// Actuators per wheel.
    pub actuators: [WheelActuators; 4],
    /// Lag of the drive torque, s.
    pub motor_time_constant_s: f64,
    /// Lag of the brake torque, s.
    pub brake_time_constant_s: f64,
    /// The linear single-track model at the static loads, its axle stiffnesses carrying the
    /// suspension kinematics ([`SingleTrack::from_vehicle`]).
    pub single_track: SingleTrack,
    /// The suspension kinematics and compliance as an equivalent road-wheel steer per N of
    /// axle lateral force in steady cornering, rad/N (front, rear; ISO: positive steers the
    /// axle toward its force; [`Vehicle::steady_kinematic_steer_rad_per_n`]). Both 0 without
    /// kinematics.
    pub kinematic_steer_rad_per_n: [f64; 2],
    /// The four tires (FL, FR, RL, RR), each mounted on its side, for the MPC's
    /// linearisation.
    pub tires: [Tire; 4],
}

impl Car {
    /// The car of a vehicle.
    pub fn of(vehicle: &Vehicle) -> Self {
        let p = vehicle.params();
        let independent = p.powertrain.kind == PowertrainKind::IndependentMotors;
        let driven = p.powertrain.driven.wheels();
        let actuators = std::array::from_fn(|i| WheelActuators {
            motor_max_nm: (independent && driven[i]).then_some(p.powertrain.max_wheel_torque_nm),
            brake_max_nm: if i < 2 {
                p.brakes.max_torque_front_nm
            } else {
                p.brakes.max_torque_rear_nm
            },
            drive_max_nm: if driven[i] {
                p.powertrain.max_wheel_torque_nm
            } else {
                0.0
            },
        });
        Self {
            mass_kg: p.mass.mass_kg,
            yaw_inertia_kgm2: p.mass.yaw_inertia_kgm2,
            lf_m: vehicle.cg_to_front_axle_m(),
            lr_m: p.geometry.cg_to_rear_axle_m,
            cg_height_m: p.geometry.cg_height_m,
            track_m: [p.geometry.track_front_m, p.geometry.track_rear_m],
            roll_front_share: p.suspension.roll_stiffness_front_share,
            steering_ratio: p.steering.ratio,
            wheel_position_m: vehicle.wheel_positions_m(),
            wheel_radius_m: std::array::from_fn(|i| vehicle.tire(i).unloaded_radius_m()),
            rolling_radius_m: yawlab_sim::reference_speed::WheelGeometry::of(vehicle)
                .rolling_radius_m,
            roll_gradient_rad_per_mps2: vehicle.roll_gradient_rad_per_mps2(),
            pitch_gradient_rad_per_mps2: vehicle.pitch_gradient_rad_per_mps2(),
            static_load_n: vehicle.static_loads_n(),
            actuators,
            motor_time_constant_s: p.powertrain.time_constant_s,
            brake_time_constant_s: p.brakes.time_constant_s,
            single_track: SingleTrack::from_vehicle(vehicle),
            kinematic_steer_rad_per_n: vehicle.steady_kinematic_steer_rad_per_n(),
            tires: std::array::from_fn(|i| vehicle.tire(i).clone()),
        }
    }

    /// The driver's request as the actuators can carry it out, clamped as the plant clamps
    /// it: each driven wheel's drive torque within the powertrain's limit both ways, an
    /// undriven wheel's none, each brake torque within 0 and the brake's limit. So this is
    /// what the driver's request does.
    pub fn effective_request(&self, d: &yawlab_sim::DriverRequest) -> yawlab_sim::DriverRequest {
        yawlab_sim::DriverRequest {
            drive_torque_nm: std::array::from_fn(|i| {
                let max = self.actuators[i].drive_max_nm;
                d.drive_torque_nm[i].clamp(-max, max)
            }),
            brake_torque_nm: std::array::from_fn(|i| {
                d.brake_torque_nm[i].clamp(0.0, self.actuators[i].brake_max_nm)
            }),
            ..*d
        }
    }

    /// Wheelbase, m.
    pub fn wheelbase_m(&self) -> f64 {
        self.lf_m + self.lr_m
    }

    /// True when some wheel has a motor of its own.
    pub fn has_motors(&self) -> bool {
        self.actuators.iter().any(|a| a.motor_max_nm.is_some())
    }

    /// Mean front road-wheel angle of a steering-wheel angle, rad.
    pub fn road_wheel_angle_rad(&self, steering_wheel_angle_rad: f64) -> f64 {
        steering_wheel_angle_rad / self.steering_ratio
    }

    /// The axles' steer from the suspension kinematics at a lateral acceleration (m/s^2),
    /// rad (front, rear; ISO, added to the road-wheel angle): in steady cornering each axle
    /// carries the force `m_a a_y` of its share of the mass (`m l_r / L` front, `m l_f / L`
    /// rear), and steers by [`Car::kinematic_steer_rad_per_n`] times it. So the tires' slip
    /// angles are `alpha_f = beta + l_f r / v_x - delta - s_f` and `alpha_r = beta - l_r r /
    /// v_x - s_r`.
    pub fn kinematic_steer_rad(&self, ay_mps2: f64) -> [f64; 2] {
        let l = self.wheelbase_m();
        let axle_mass = [self.mass_kg * self.lr_m / l, self.mass_kg * self.lf_m / l];
        std::array::from_fn(|a| self.kinematic_steer_rad_per_n[a] * axle_mass[a] * ay_mps2)
    }

    /// How much of a wheel's lateral-force change its tire makes when the kinematics steer
    /// the axle with its force, dimensionless: `1 / (1 + C lambda_w)` for a tire slope `C`
    /// (N/rad, ISO: <= 0) and the steer per N of the wheel's own force `lambda_w = 2 lambda`
    /// (each wheel carries half of its axle's force), kept at 0.2 or more (a strongly
    /// oversteering compliance would otherwise invert the slope). 1 without kinematics.
    pub fn kinematic_force_share(&self, axle: usize, slope_n_per_rad: f64) -> f64 {
        let lambda = self.kinematic_steer_rad_per_n[axle];
        1.0 / (1.0 + 2.0 * lambda * slope_n_per_rad).max(0.2)
    }

    /// Wheel loads estimated from the measured accelerations, N (FL, FR, RL, RR): the
    /// static loads with the steady longitudinal transfer `m a_x h / L` (off the front
    /// when accelerating) and the lateral transfer `m a_y h / t` per axle, split by the roll
    /// stiffness share (onto the right wheels when `a_y > 0`, a left turn). Never below 5 %
    /// of the static load.
    pub fn wheel_loads_n(&self, ax_mps2: f64, ay_mps2: f64) -> [f64; 4] {
        let m = self.mass_kg;
        let h = self.cg_height_m;
        let long = 0.5 * m * ax_mps2 * h / self.wheelbase_m();
        let lat = m * ay_mps2 * h;
        let lat_f = lat * self.roll_front_share / self.track_m[0];
        let lat_r = lat * (1.0 - self.roll_front_share) / self.track_m[1];
        let delta = [-long - lat_f, -long + lat_f, long - lat_r, long + lat_r];
        std::array::from_fn(|i| {
            (self.static_load_n[i] + delta[i]).max(0.05 * self.static_load_n[i])
        })
    }

    /// Yaw moment about the CG of a unit longitudinal force at each wheel (along the wheel
    /// heading), m: `x sin(delta) - y cos(delta)`, with the front wheels at the road-wheel
    /// angle `delta` (rad) and the rear ones straight.
    pub fn yaw_arms_m(&self, road_wheel_angle_rad: f64) -> [f64; 4] {
        let (s, c) = road_wheel_angle_rad.sin_cos();
        std::array::from_fn(|i| {
            let (x, y) = self.wheel_position_m[i];
            if i < 2 {
                x * s - y * c
            } else {
                -y
            }
        })
    }

    /// Longitudinal slip of each wheel from the measured wheel speeds, yaw rate and
    /// reference speed, dimensionless: `(omega R_e - v_w) / max(|v_w|, 3 m/s)` with `v_w =
    /// v_x - r y` the wheel's speed along the body (steer angle neglected) and `R_e` the
    /// rolling radius.
    pub fn wheel_slips(&self, s: &Sensors) -> [f64; 4] {
        std::array::from_fn(|i| {
            let v = s.speed_mps - s.yaw_rate_radps * self.wheel_position_m[i].1;
            (s.wheel_speed_radps[i] * self.rolling_radius_m[i] - v) / v.abs().max(3.0)
        })
    }

    /// The sideslip bound `atan(0.02 mu g)`, rad (Rajamani, *Vehicle Dynamics and
    /// Control*, 2nd ed., sec. 8), on a road of friction `mu`.
    pub fn sideslip_bound_rad(mu: f64) -> f64 {
        (0.02 * mu * GRAVITY_MPS2).atan()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use yawlab_vehicle::load_vehicle;

    #[test]
    fn loads_balance_and_transfer_the_right_way() {
        let car = Car::of(&load_vehicle("sedan").unwrap());
        let total: f64 = car.static_load_n.iter().sum();
        for (ax, ay) in [(0.0, 0.0), (-5.0, 0.0), (2.0, 6.0), (0.0, -7.0)] {
            let f = car.wheel_loads_n(ax, ay);
            assert!((f.iter().sum::<f64>() - total).abs() < 1e-9 * total);
        }
        let f = car.wheel_loads_n(-5.0, 6.0);
        // Braking loads the front; a left turn the right side.
        assert!(f[0] + f[1] > car.static_load_n[0] + car.static_load_n[1]);
        assert!(f[1] > f[0] && f[3] > f[2]);
        // Moment balance about the CG: sum Fz x = -m a_x h (front loaded when braking).
        let pitch: f64 = (0..4).map(|i| f[i] * car.wheel_position_m[i].0).sum();
        let static_pitch: f64 = (0..4)
            .map(|i| car.static_load_n[i] * car.wheel_position_m[i].0)
            .sum();
        assert!((pitch - static_pitch - car.mass_kg * 5.0 * car.cg_height_m).abs() < 1e-6);
    }

    #[test]
    fn arms_point_the_right_way() {
        let car = Car::of(&load_vehicle("seed_car").unwrap());
        let a = car.yaw_arms_m(0.0);
        // Braking (negative force) on the left wheels turns the car left.
        assert!(a[0] < 0.0 && a[2] < 0.0 && a[1] > 0.0 && a[3] > 0.0);
        assert!((a[3] - 0.5 * car.track_m[1]).abs() < 1e-12);
        assert_eq!(car.actuators[2].motor_max_nm, Some(800.0));
        assert_eq!(car.actuators[0].motor_max_nm, None);
        let sedan = Car::of(&load_vehicle("sedan").unwrap());
        assert!(!sedan.has_motors());
    }
}
