//! Drivers: a closed-loop path follower with a speed controller, and open-loop profiles.

use yawlab_tire::TireModel;
use yawlab_vehicle::{DrivenAxles, Vehicle, VehicleOutputs, VehicleState};

use crate::controller::DriverRequest;
use crate::path::Path;

/// What a driver does with the pedals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Longitudinal {
    /// Hold a speed with a PI controller on the drive and brake torques, m/s.
    HoldSpeed(f64),
    /// Hold the entry speed until `release_s`, then coast (throttle released).
    HoldThenCoast {
        /// Speed held, m/s.
        speed_mps: f64,
        /// Time the throttle is released, s.
        release_s: f64,
    },
    /// Hold the entry speed until `release_s`, then hold the throttle: the drive and brake
    /// torques the speed controller asked for at that instant stay fixed (a pedal held
    /// still, not a speed held: a car that slows in the course is not driven back up to
    /// speed, ISO 3888-1's "throttle held").
    HoldThenThrottle {
        /// Speed held, m/s.
        speed_mps: f64,
        /// Time from which the pedal is held where it is, s.
        release_s: f64,
    },
    /// No drive or brake torque.
    Coast,
    /// A fixed drive torque per wheel, N*m (FL, FR, RL, RR), for open-loop torque runs.
    WheelTorques([f64; 4]),
    /// Hold `speed_mps` (as [`Longitudinal::HoldSpeed`]) until `brake_start_s`, then an
    /// open-loop brake application: no drive torque, and per wheel a brake torque ramped
    /// linearly from 0 at `brake_start_s` to `brake_torque_nm` at `brake_start_s + ramp_s`
    /// and held there (a full pedal for straight-line and split-mu braking runs). The
    /// torques are the driver's request; the plant's actuators lag and clamp them.
    HoldThenBrake {
        /// Speed held before braking, m/s.
        speed_mps: f64,
        /// Time the brake application starts, s.
        brake_start_s: f64,
        /// Brake application time, 0 to the full torques, s (0: a step).
        ramp_s: f64,
        /// Full brake torque per wheel, N*m (FL, FR, RL, RR).
        brake_torque_nm: [f64; 4],
    },
}

/// A driver: turns the vehicle's state into a request for steering, drive and brakes.
pub trait Driver: Send {
    /// Back to the initial state.
    fn reset(&mut self);
    /// The request at one instant (called every plant step).
    fn update(&mut self, state: &VehicleState, outputs: &VehicleOutputs) -> DriverRequest;
}

/// Vehicle figures a driver needs, taken once from the vehicle.
#[derive(Clone, Copy, Debug)]
struct CarFigures {
    mass_kg: f64,
    wheelbase_m: f64,
    cg_to_rear_m: f64,
    steering_ratio: f64,
    wheel_radius_m: f64,
    driven: [bool; 4],
    brake_share: [f64; 4],
    max_steering_wheel_rad: f64,
    /// Largest drive torque of a driven wheel, N*m.
    max_drive_nm: f64,
    /// Largest brake torque per wheel, N*m.
    max_brake_nm: [f64; 4],
}

impl CarFigures {
    fn of(vehicle: &Vehicle) -> Self {
        let p = vehicle.params();
        let driven = match p.powertrain.driven {
            DrivenAxles::Front => [true, true, false, false],
            DrivenAxles::Rear => [false, false, true, true],
            DrivenAxles::All => [true; 4],
        };
        let loads = vehicle.static_loads_n();
        let total: f64 = loads.iter().sum();
        Self {
            mass_kg: p.mass.mass_kg,
            wheelbase_m: p.geometry.wheelbase_m,
            cg_to_rear_m: p.geometry.cg_to_rear_axle_m,
            steering_ratio: p.steering.ratio,
            wheel_radius_m: vehicle.tire(0).unloaded_radius_m(),
            driven,
            brake_share: loads.map(|l| l / total),
            max_steering_wheel_rad: p.steering.max_road_wheel_angle_rad * p.steering.ratio,
            max_drive_nm: p.powertrain.max_wheel_torque_nm,
            max_brake_nm: [
                p.brakes.max_torque_front_nm,
                p.brakes.max_torque_front_nm,
                p.brakes.max_torque_rear_nm,
                p.brakes.max_torque_rear_nm,
            ],
        }
    }
}

/// PI speed control through the drive and brake torques.
#[derive(Clone, Copy, Debug)]
pub struct SpeedController {
    car: CarFigures,
    /// Proportional gain, (m/s^2) per (m/s).
    pub kp_per_s: f64,
    /// Integral gain, (m/s^2) per (m/s * s).
    pub ki_per_s2: f64,
    integral: f64,
}

impl SpeedController {
    fn new(car: CarFigures) -> Self {
        Self {
            car,
            kp_per_s: 2.0,
            ki_per_s2: 0.5,
            integral: 0.0,
        }
    }

    /// Drive and brake torques per wheel to reach `target_mps` from `speed_mps`, for a step
    /// of `dt_s`; each within its actuator's limit (a pedal asks for at most all there is).
    fn torques(&mut self, target_mps: f64, speed_mps: f64, dt_s: f64) -> ([f64; 4], [f64; 4]) {
        let error = target_mps - speed_mps;
        self.integral = (self.integral + error * dt_s).clamp(-5.0, 5.0);
        let accel = self.kp_per_s * error + self.ki_per_s2 * self.integral;
        let total_nm = self.car.mass_kg * accel * self.car.wheel_radius_m;
        let mut drive = [0.0; 4];
        let mut brake = [0.0; 4];
        if total_nm >= 0.0 {
            let n = self.car.driven.iter().filter(|d| **d).count() as f64;
            for (d, driven) in drive.iter_mut().zip(self.car.driven) {
                if driven {
                    *d = (total_nm / n).min(self.car.max_drive_nm);
                }
            }
        } else {
            for ((b, share), max) in brake
                .iter_mut()
                .zip(self.car.brake_share)
                .zip(self.car.max_brake_nm)
            {
                *b = (-total_nm * share).min(max);
            }
        }
        (drive, brake)
    }
}

/// Pedal work shared by all drivers.
#[derive(Clone, Copy, Debug)]
struct Pedals {
    longitudinal: Longitudinal,
    speed: SpeedController,
    last_time_s: Option<f64>,
    /// The pedal's last torques (drive, brake), N*m, where
    /// [`Longitudinal::HoldThenThrottle`] holds them.
    held: ([f64; 4], [f64; 4]),
}

impl Pedals {
    fn new(car: CarFigures, longitudinal: Longitudinal) -> Self {
        Self {
            longitudinal,
            speed: SpeedController::new(car),
            last_time_s: None,
            held: ([0.0; 4], [0.0; 4]),
        }
    }

    fn reset(&mut self) {
        self.speed.integral = 0.0;
        self.last_time_s = None;
        self.held = ([0.0; 4], [0.0; 4]);
    }

    fn request(&mut self, state: &VehicleState) -> ([f64; 4], [f64; 4], Option<f64>) {
        let dt = self
            .last_time_s
            .map_or(0.0, |t| (state.time_s - t).max(0.0));
        self.last_time_s = Some(state.time_s);
        match self.longitudinal {
            Longitudinal::HoldSpeed(v) => {
                let (d, b) = self.speed.torques(v, state.vx_mps, dt);
                (d, b, Some(v))
            }
            Longitudinal::HoldThenCoast {
                speed_mps,
                release_s,
            } => {
                if state.time_s < release_s {
                    let (d, b) = self.speed.torques(speed_mps, state.vx_mps, dt);
                    (d, b, Some(speed_mps))
                } else {
                    ([0.0; 4], [0.0; 4], None)
                }
            }
            Longitudinal::HoldThenThrottle {
                speed_mps,
                release_s,
            } => {
                if state.time_s < release_s {
                    self.held = self.speed.torques(speed_mps, state.vx_mps, dt);
                    (self.held.0, self.held.1, Some(speed_mps))
                } else {
                    (self.held.0, self.held.1, None)
                }
            }
            Longitudinal::Coast => ([0.0; 4], [0.0; 4], None),
            Longitudinal::WheelTorques(t) => (t, [0.0; 4], None),
            Longitudinal::HoldThenBrake {
                speed_mps,
                brake_start_s,
                ramp_s,
                brake_torque_nm,
            } => {
                if state.time_s < brake_start_s {
                    let (d, b) = self.speed.torques(speed_mps, state.vx_mps, dt);
                    (d, b, Some(speed_mps))
                } else {
                    let applied = if ramp_s > 0.0 {
                        ((state.time_s - brake_start_s) / ramp_s).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    ([0.0; 4], brake_torque_nm.map(|t| applied * t), None)
                }
            }
        }
    }
}

/// A closed-loop path follower: pure pursuit from the rear axle to a point a speed-dependent
/// distance ahead on the path (`lookahead = max(min, preview_time * speed)`), with a speed
/// controller on the pedals.
#[derive(Clone, Debug)]
pub struct PathFollower {
    path: Path,
    car: CarFigures,
    pedals: Pedals,
    /// Segment of the last projection, where the next one starts searching.
    hint: usize,
    /// Shortest look-ahead distance, m.
    pub min_lookahead_m: f64,
    /// Look-ahead time, s (distance = time * speed).
    pub preview_time_s: f64,
}

impl PathFollower {
    /// Follow `path` in `vehicle`, with the given pedal behaviour.
    pub fn new(vehicle: &Vehicle, path: Path, longitudinal: Longitudinal) -> Self {
        let car = CarFigures::of(vehicle);
        Self {
            path,
            car,
            pedals: Pedals::new(car, longitudinal),
            hint: 0,
            min_lookahead_m: 4.0,
            preview_time_s: 0.8,
        }
    }

    /// The path followed.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Road-wheel angle the pure-pursuit law asks for at a state, rad.
    pub fn road_wheel_angle_rad(&self, state: &VehicleState) -> f64 {
        let rear = self.rear_axle(state);
        self.pursue(state, rear, self.path.project(rear.0, rear.1))
    }

    /// The centre of the rear axle, world (x, y), m.
    fn rear_axle(&self, state: &VehicleState) -> (f64, f64) {
        let (s, c) = state.yaw_rad.sin_cos();
        (
            state.x_m - self.car.cg_to_rear_m * c,
            state.y_m - self.car.cg_to_rear_m * s,
        )
    }

    /// The pure-pursuit road-wheel angle from the rear axle (`rear`, world m) and its
    /// projection on the path, rad.
    fn pursue(&self, state: &VehicleState, rear: (f64, f64), here: crate::path::Projection) -> f64 {
        let lookahead = (self.preview_time_s * state.vx_mps.abs()).max(self.min_lookahead_m);
        let target = self.path.point_at(here.station_m + lookahead);
        let (dx, dy) = (target.0 - rear.0, target.1 - rear.1);
        let distance = dx.hypot(dy).max(1e-6);
        let eta = dy.atan2(dx) - state.yaw_rad;
        (2.0 * self.car.wheelbase_m * eta.sin() / distance).atan()
    }
}

impl Driver for PathFollower {
    fn reset(&mut self) {
        self.pedals.reset();
        self.hint = 0;
    }

    fn update(&mut self, state: &VehicleState, _outputs: &VehicleOutputs) -> DriverRequest {
        // The same projection as `road_wheel_angle_rad`, searched from the last one's
        // segment (O(1) per step).
        let rear = self.rear_axle(state);
        let here = self.path.project_near(rear.0, rear.1, self.hint);
        self.hint = here.segment;
        let steering = (self.pursue(state, rear, here) * self.car.steering_ratio).clamp(
            -self.car.max_steering_wheel_rad,
            self.car.max_steering_wheel_rad,
        );
        let (drive, brake, target) = self.pedals.request(state);
        DriverRequest {
            steering_wheel_angle_rad: steering,
            drive_torque_nm: drive,
            brake_torque_nm: brake,
            target_speed_mps: target,
        }
    }
}

/// An open-loop steering-wheel profile (time since the start -> angle, rad) with a pedal
/// behaviour.
pub struct OpenLoop {
    steering: Box<dyn Fn(f64) -> f64 + Send>,
    pedals: Pedals,
}

impl OpenLoop {
    /// Steer by `steering(t)` (steering-wheel angle, rad, at time t, s) in `vehicle`.
    pub fn new(
        vehicle: &Vehicle,
        steering: impl Fn(f64) -> f64 + Send + 'static,
        longitudinal: Longitudinal,
    ) -> Self {
        Self {
            steering: Box::new(steering),
            pedals: Pedals::new(CarFigures::of(vehicle), longitudinal),
        }
    }
}

impl Driver for OpenLoop {
    fn reset(&mut self) {
        self.pedals.reset();
    }

    fn update(&mut self, state: &VehicleState, _outputs: &VehicleOutputs) -> DriverRequest {
        let (drive, brake, target) = self.pedals.request(state);
        DriverRequest {
            steering_wheel_angle_rad: (self.steering)(state.time_s),
            drive_torque_nm: drive,
            brake_torque_nm: brake,
            target_speed_mps: target,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car() -> CarFigures {
        CarFigures {
            mass_kg: 1000.0,
            wheelbase_m: 2.5,
            cg_to_rear_m: 1.25,
            steering_ratio: 15.0,
            wheel_radius_m: 0.3,
            driven: [false, false, true, true],
            brake_share: [0.25; 4],
            max_steering_wheel_rad: 9.0,
            max_drive_nm: 1000.0,
            max_brake_nm: [2000.0; 4],
        }
    }

    fn at(time_s: f64, vx_mps: f64) -> VehicleState {
        VehicleState {
            time_s,
            vx_mps,
            ..VehicleState::default()
        }
    }

    #[test]
    fn hold_then_brake_holds_the_speed_then_ramps_the_brake_torques_in() {
        let full = [1000.0, 1000.0, 500.0, 500.0];
        let brake = Longitudinal::HoldThenBrake {
            speed_mps: 20.0,
            brake_start_s: 0.5,
            ramp_s: 0.2,
            brake_torque_nm: full,
        };
        let mut pedals = Pedals::new(car(), brake);
        let mut hold = Pedals::new(car(), Longitudinal::HoldSpeed(20.0));
        // Before the brake start: exactly the speed hold.
        for (t, v) in [(0.0, 20.0), (0.1, 19.5), (0.3, 20.4), (0.49, 19.9)] {
            assert_eq!(
                pedals.request(&at(t, v)),
                hold.request(&at(t, v)),
                "t = {t}"
            );
        }
        // From the brake start: no drive, the brakes ramped in linearly, then held.
        for (t, applied) in [(0.5, 0.0), (0.55, 0.25), (0.6, 0.5), (0.7, 1.0), (3.0, 1.0)] {
            let (drive, brake, target) = pedals.request(&at(t, 15.0));
            assert_eq!(drive, [0.0; 4], "t = {t}");
            assert_eq!(target, None, "t = {t}");
            for (b, f) in brake.iter().zip(full) {
                assert!((b - applied * f).abs() < 1e-9, "t = {t}: {brake:?}");
            }
        }
        // A ramp of 0 is a step.
        let step = Longitudinal::HoldThenBrake {
            speed_mps: 20.0,
            brake_start_s: 0.5,
            ramp_s: 0.0,
            brake_torque_nm: full,
        };
        let mut pedals = Pedals::new(car(), step);
        assert_eq!(pedals.request(&at(0.5, 20.0)).1, full);
    }

    #[test]
    fn hold_then_throttle_holds_the_speed_then_the_pedal_where_it_was() {
        let throttle = Longitudinal::HoldThenThrottle {
            speed_mps: 20.0,
            release_s: 0.5,
        };
        let mut pedals = Pedals::new(car(), throttle);
        let mut hold = Pedals::new(car(), Longitudinal::HoldSpeed(20.0));
        let mut last = ([0.0; 4], [0.0; 4]);
        for (t, v) in [(0.0, 20.0), (0.1, 19.5), (0.3, 19.8), (0.49, 19.9)] {
            let (d, b, target) = pedals.request(&at(t, v));
            assert_eq!((d, b, target), hold.request(&at(t, v)), "t = {t}");
            last = (d, b);
        }
        assert!(last.0.iter().any(|d| *d > 0.0), "{last:?}");
        // From the release: the last torques, whatever the speed does; no speed aimed for.
        for (t, v) in [(0.5, 19.0), (1.0, 15.0), (3.0, 25.0)] {
            let (d, b, target) = pedals.request(&at(t, v));
            assert_eq!((d, b), last, "t = {t}");
            assert_eq!(target, None, "t = {t}");
        }
        // A reset forgets the held pedal and the speed controller's state.
        pedals.reset();
        let mut fresh = Pedals::new(car(), Longitudinal::HoldSpeed(20.0));
        assert_eq!(
            pedals.request(&at(0.0, 19.0)),
            fresh.request(&at(0.0, 19.0))
        );
    }
}
