//! Yaw-moment allocation: from a yaw moment (or per-wheel longitudinal force changes) to the
//! torque commands of the wheels the car actually has actuators on.
//!
//! - Per-wheel limits ([`Allocator::force_bounds`]): each wheel's longitudinal force
//!   change lies within its actuators (its own motor both ways, up to the motor's torque;
//!   its brake up to the brake torque the driver left, and back down to none by releasing
//!   the driver's brake) and within the friction limit of its wheel: `mu Fz` (with `Fz`
//!   estimated from the measured accelerations) less what its lateral force takes, on the
//!   friction circle, `|F_driver + dF| <= sqrt((mu Fz)^2 - Fy^2)`, where each axle's lateral
//!   force is its share of `m a_y` (`l_r / L` on the front axle, `l_f / L` on the rear,
//!   split between its wheels by load). At a front wheel at least 20 % of `mu Fz` is kept
//!   available, so a saturated front axle can still be braked to slow the car; a saturated
//!   rear axle gets nothing (braking or driving it would swing the rear out).
//! - A yaw moment ([`Allocator::allocate_moment`]) goes first to torque vectoring where an
//!   axle has a motor on each wheel (the same force forward on one side as back on the other,
//!   so the driver's total drive torque is kept), and what the motors cannot give to
//!   differential braking: the outer front wheel against oversteer (a moment opposing the
//!   reference yaw rate), the inner rear wheel against understeer, each overflowing to the
//!   other wheel of its side.
//! - The wheel-slip limiter ([`SlipLimiter`], ABS and traction control) scales back the
//!   brake torque of a wheel whose brake slip is beyond the configured limit, and the drive
//!   torque of a wheel whose drive slip is (halving the wheel's torque every control step
//!   while it is; recovering within 0.2 s once it is not). It acts on the wheel's whole
//!   torque, the driver's included, as the ABS and traction control of an ESC unit do: a
//!   torque the controller adds never locks a braked wheel or spins a driven one, and a
//!   driver's panic stop does not lock the wheels either.

use yawlab_sim::{ActuatorCommand, DriverRequest, Sensors};

use crate::car::Car;
use crate::estimator::Estimate;

/// Which actuators a controller may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Actuators {
    /// Motors where the car has them, brakes for the rest.
    Auto,
    /// Friction brakes only.
    Brakes,
    /// Wheel motors only.
    Motors,
}

impl Actuators {
    /// The words of the `allocation` parameter.
    pub const WORDS: &'static [&'static str] = &["auto", "brakes", "motors"];

    /// From a word of [`Actuators::WORDS`].
    pub fn from_word(w: &str) -> Self {
        match w {
            "brakes" => Self::Brakes,
            "motors" => Self::Motors,
            _ => Self::Auto,
        }
    }

    fn motors(self) -> bool {
        self != Self::Brakes
    }

    fn brakes(self) -> bool {
        self != Self::Motors
    }
}

/// Per-wheel longitudinal force-change limits, N: `(lowest, highest)`, lowest <= 0 <=
/// highest.
pub type ForceBounds = [(f64, f64); 4];

/// The wheel-slip limiter (see the module documentation).
#[derive(Clone, Debug)]
pub struct SlipLimiter {
    /// |kappa| beyond which the wheel's torque is cut back.
    pub slip_limit: f64,
    brake_gain: [f64; 4],
    drive_gain: [f64; 4],
    /// Control steps in which the limiter cut back some wheel.
    pub interventions: u64,
}

impl SlipLimiter {
    /// A limiter at `slip_limit` (dimensionless, > 0).
    pub fn new(slip_limit: f64) -> Self {
        Self {
            slip_limit,
            brake_gain: [1.0; 4],
            drive_gain: [1.0; 4],
            interventions: 0,
        }
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.brake_gain = [1.0; 4];
        self.drive_gain = [1.0; 4];
        self.interventions = 0;
    }

    /// Cut back the command of a wheel (driver's `brake_nm` and `drive_nm` plus the
    /// controller's changes in `command`) by its slip; `dt_s` is the control period.
    pub fn limit(
        &mut self,
        command: &mut ActuatorCommand,
        driver: &DriverRequest,
        slips: &[f64; 4],
        dt_s: f64,
    ) {
        let mut cut = false;
        let recover = 5.0 * dt_s;
        for (i, slip) in slips.iter().enumerate() {
            let brake = driver.brake_torque_nm[i] + command.brake_torque_delta_nm[i];
            if brake > 0.0 && *slip < -self.slip_limit {
                self.brake_gain[i] *= 0.5;
                cut = true;
            } else {
                self.brake_gain[i] = (self.brake_gain[i] + recover).min(1.0);
            }
            let drive = driver.drive_torque_nm[i] + command.drive_torque_delta_nm[i];
            if drive > 0.0 && *slip > self.slip_limit {
                self.drive_gain[i] *= 0.5;
                cut = true;
            } else {
                self.drive_gain[i] = (self.drive_gain[i] + recover).min(1.0);
            }
            if self.brake_gain[i] < 1.0 && brake > 0.0 {
                command.brake_torque_delta_nm[i] =
                    self.brake_gain[i] * brake - driver.brake_torque_nm[i];
            }
            if self.drive_gain[i] < 1.0 && drive > 0.0 {
                command.drive_torque_delta_nm[i] =
                    self.drive_gain[i] * drive - driver.drive_torque_nm[i];
            }
        }
        if cut {
            self.interventions += 1;
        }
    }
}

/// What an allocation did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Allocation {
    /// The torque commands.
    pub command: ActuatorCommand,
    /// The force changes applied, N (from the driver's request as the allocation used it:
    /// with the drive torque cut while the understeer deceleration holds it).
    pub force_change_n: [f64; 4],
    /// Their yaw moment about the CG, N*m.
    pub yaw_moment_nm: f64,
    /// The limits the force changes were kept within, N ([`Allocator::force_bounds`]; with
    /// [`crate::core::Core::finish`], widened by the drive torque the traction control may
    /// take from a wheel driven through a differential).
    pub bounds_n: ForceBounds,
}

/// The allocator of one controller.
#[derive(Clone, Debug)]
pub struct Allocator {
    car: Car,
    /// Which actuators are used.
    pub actuators: Actuators,
    /// The slip limiter.
    pub limiter: SlipLimiter,
}

impl Allocator {
    /// An allocator for `car` with the actuators and slip limit chosen.
    pub fn new(car: &Car, actuators: Actuators, slip_limit: f64) -> Self {
        Self {
            car: car.clone(),
            actuators,
            limiter: SlipLimiter::new(slip_limit),
        }
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.limiter.reset();
    }

    /// The driver's longitudinal force per wheel, N (drive minus brake torque over the
    /// radius).
    pub fn driver_force_n(&self, driver: &DriverRequest) -> [f64; 4] {
        std::array::from_fn(|i| {
            (driver.drive_torque_nm[i] - driver.brake_torque_nm[i]) / self.car.wheel_radius_m[i]
        })
    }

    /// The per-wheel force-change limits (see the module documentation), N.
    pub fn force_bounds(&self, driver: &DriverRequest, e: &Estimate) -> ForceBounds {
        let car = &self.car;
        let fd = self.driver_force_n(driver);
        let l = car.wheelbase_m();
        let axle_fy = [
            car.mass_kg * e.ay_mps2 * car.lr_m / l,
            car.mass_kg * e.ay_mps2 * car.lf_m / l,
        ];
        let axle_fz = [
            e.wheel_load_n[0] + e.wheel_load_n[1],
            e.wheel_load_n[2] + e.wheel_load_n[3],
        ];
        std::array::from_fn(|i| {
            let r = car.wheel_radius_m[i];
            let a = car.actuators[i];
            let brake_left = (a.brake_max_nm - driver.brake_torque_nm[i]).max(0.0) / r;
            let (mut lo, mut hi) = (0.0, 0.0);
            if let (Some(max), true) = (a.motor_max_nm, self.actuators.motors()) {
                lo = ((-max - driver.drive_torque_nm[i]) / r).min(0.0);
                hi = ((max - driver.drive_torque_nm[i]) / r).max(0.0);
            }
            if self.actuators.brakes() {
                lo -= brake_left;
                hi += driver.brake_torque_nm[i].max(0.0) / r;
            }
            let peak = e.mu * e.wheel_load_n[i];
            let fy = axle_fy[i / 2] * e.wheel_load_n[i] / axle_fz[i / 2].max(1.0);
            // A saturated front axle keeps 20 % for braking (slowing the car steadies it);
            // a saturated rear axle keeps none (braking or driving it would swing the rear).
            let floor = if i < 2 { 0.04 * peak * peak } else { 0.0 };
            let grip = (peak * peak - fy * fy).max(floor).sqrt();
            lo = lo.max(-grip - fd[i]).min(0.0);
            hi = hi.min(grip - fd[i]).max(0.0);
            // A wheel the slip limiter is holding back takes no more in that direction.
            if self.limiter.brake_gain[i] < 1.0 {
                lo = 0.0;
            }
            if self.limiter.drive_gain[i] < 1.0 {
                hi = hi.min(driver.brake_torque_nm[i].max(0.0) / r);
            }
            (lo, hi)
        })
    }

    /// Turn force changes (N, within [`Allocator::force_bounds`]) into torque commands,
    /// then through the slip limiter; `dt_s` is the control period. A force forward first
    /// releases the driver's brake, then drives the wheel's motor; a force back first
    /// takes the motor's regenerative torque, then brakes.
    pub fn apply_forces(
        &mut self,
        df: [f64; 4],
        driver: &DriverRequest,
        e: &Estimate,
        s: &Sensors,
        dt_s: f64,
    ) -> Allocation {
        let car = &self.car;
        let mut command = ActuatorCommand::default();
        for (i, f) in df.iter().enumerate() {
            let torque = f * car.wheel_radius_m[i];
            let motor = match (car.actuators[i].motor_max_nm, self.actuators.motors()) {
                (Some(max), true) => Some(max),
                _ => None,
            };
            let brake = if self.actuators.brakes() {
                driver.brake_torque_nm[i].max(0.0)
            } else {
                0.0
            };
            let drive = driver.drive_torque_nm[i];
            if torque >= 0.0 {
                let release = torque.min(brake);
                command.brake_torque_delta_nm[i] = -release;
                if let Some(max) = motor {
                    command.drive_torque_delta_nm[i] =
                        (drive + torque - release).clamp(-max, max) - drive;
                }
            } else {
                let regen = motor.map_or(0.0, |max| (drive + torque).clamp(-max, max) - drive);
                command.drive_torque_delta_nm[i] = regen;
                let rest = regen - torque;
                if rest > 1e-9 {
                    command.brake_torque_delta_nm[i] = rest;
                }
            }
        }
        let slips = car.wheel_slips(s);
        self.limiter.limit(&mut command, driver, &slips, dt_s);
        let arms = car.yaw_arms_m(e.road_wheel_angle_rad);
        let applied: [f64; 4] = std::array::from_fn(|i| {
            (command.drive_torque_delta_nm[i] - command.brake_torque_delta_nm[i])
                / car.wheel_radius_m[i]
        });
        Allocation {
            command,
            force_change_n: applied,
            yaw_moment_nm: (0..4).map(|i| arms[i] * applied[i]).sum(),
            bounds_n: self.force_bounds(driver, e),
        }
    }

    /// Force changes (N) that give the yaw moment `mz_nm` (N*m, positive turns left), or as
    /// much of it as the bounds allow (see the module documentation). `oversteer` chooses
    /// the front wheels first for braking (true) or the rear ones (false).
    pub fn moment_to_forces(
        &self,
        mz_nm: f64,
        bounds: &ForceBounds,
        driver: &DriverRequest,
        road_wheel_angle_rad: f64,
        oversteer: bool,
    ) -> [f64; 4] {
        let car = &self.car;
        let arms = car.yaw_arms_m(road_wheel_angle_rad);
        let mut df = [0.0; 4];
        let mut left = mz_nm;
        if mz_nm == 0.0 || !mz_nm.is_finite() {
            return df;
        }
        // Torque vectoring on axles with a motor on each wheel: +f on the right wheel,
        // -f on the left (f > 0 turns left).
        if self.actuators.motors() {
            for (l, r) in [(0, 1), (2, 3)] {
                if car.actuators[l].motor_max_nm.is_none()
                    || car.actuators[r].motor_max_nm.is_none()
                {
                    continue;
                }
                let arm = arms[r] - arms[l];
                if arm <= 0.0 {
                    continue;
                }
                // Motor-only ranges (not the brakes) for the zero-sum pair.
                let motor = |i: usize| {
                    let max = car.actuators[i].motor_max_nm.unwrap_or(0.0);
                    let regen = (-max - driver.drive_torque_nm[i]) / car.wheel_radius_m[i];
                    (bounds[i].0.max(regen).min(0.0), bounds[i].1)
                };
                let (lo_l, hi_l) = motor(l);
                let (lo_r, hi_r) = motor(r);
                let f_max = if left > 0.0 {
                    hi_r.min(-lo_l)
                } else {
                    hi_l.min(-lo_r)
                };
                let f = (left.abs() / arm).min(f_max.max(0.0)) * left.signum();
                df[r] += f;
                df[l] -= f;
                left -= f * arm;
            }
        }
        // Differential braking on the side that gives the moment's sign: a negative force
        // at a wheel whose arm has the opposite sign.
        if self.actuators.brakes() && left.abs() > 1e-9 {
            let side: [usize; 2] = if left > 0.0 { [0, 2] } else { [1, 3] };
            let order = if oversteer { side } else { [side[1], side[0]] };
            for i in order {
                let arm = -arms[i] * left.signum();
                if arm <= 1e-3 {
                    continue;
                }
                let room = (bounds[i].0 - df[i]).min(0.0);
                let f = (-(left.abs() / arm)).max(room);
                df[i] += f;
                left -= arms[i] * f;
                if left.abs() < 1e-9 {
                    break;
                }
            }
            // What braking could not give: release the driver's brake on the other side.
            let other: [usize; 2] = if left > 0.0 { [1, 3] } else { [0, 2] };
            for i in other {
                if left.abs() < 1e-9 {
                    break;
                }
                let arm = arms[i] * left.signum();
                if arm <= 1e-3 {
                    continue;
                }
                let room = (bounds[i].1 - df[i]).max(0.0);
                let f = (left.abs() / arm).min(room);
                df[i] += f;
                left -= arms[i] * f;
            }
        }
        df
    }

    /// Allocate a yaw moment: [`Allocator::moment_to_forces`], then
    /// [`Allocator::apply_forces`].
    #[allow(clippy::too_many_arguments)]
    pub fn allocate_moment(
        &mut self,
        mz_nm: f64,
        driver: &DriverRequest,
        e: &Estimate,
        s: &Sensors,
        oversteer: bool,
        dt_s: f64,
    ) -> Allocation {
        let bounds = self.force_bounds(driver, e);
        let df = self.moment_to_forces(mz_nm, &bounds, driver, e.road_wheel_angle_rad, oversteer);
        self.apply_forces(df, driver, e, s, dt_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use yawlab_vehicle::load_vehicle;

    fn setup(name: &str, actuators: Actuators) -> (Allocator, Estimate, Sensors) {
        let car = Car::of(&load_vehicle(name).unwrap());
        let e = Estimate {
            vx_mps: 20.0,
            sideslip_rad: 0.0,
            mu: 1.0,
            wheel_load_n: car.static_load_n,
            road_wheel_angle_rad: 0.0,
            ay_mps2: 0.0,
            ax_mps2: 0.0,
        };
        let s = Sensors {
            speed_mps: 20.0,
            wheel_speed_radps: std::array::from_fn(|i| 20.0 / car.rolling_radius_m[i]),
            ..Sensors::default()
        };
        (Allocator::new(&car, actuators, 0.1), e, s)
    }

    #[test]
    fn braking_gives_the_moment_within_the_limits() {
        let (mut a, e, s) = setup("sedan", Actuators::Auto);
        let driver = DriverRequest::default();
        for (mz, oversteer, wheel) in [(-1500.0, true, 1), (1500.0, false, 2), (-800.0, false, 3)] {
            let out = a.allocate_moment(mz, &driver, &e, &s, oversteer, 0.01);
            assert!((out.yaw_moment_nm - mz).abs() < 1e-6, "{mz}: {out:?}");
            // Only brakes (the sedan has no wheel motors), on the wheel the rule picks first.
            assert_eq!(out.command.drive_torque_delta_nm, [0.0; 4]);
            let b = out.command.brake_torque_delta_nm;
            assert!(b[wheel] > 0.0, "{mz}: {b:?}");
            assert!(b.iter().all(|t| *t >= 0.0));
        }
        // A moment beyond the brakes and the grip of one side: everything that side has.
        let out = a.allocate_moment(-1e6, &driver, &e, &s, true, 0.01);
        let b = out.command.brake_torque_delta_nm;
        assert!(
            b[1] > 0.0 && b[3] > 0.0 && b[0] == 0.0 && b[2] == 0.0,
            "{b:?}"
        );
        let bounds = a.force_bounds(&driver, &e);
        for (f, (lo, _)) in out.force_change_n.iter().zip(bounds) {
            assert!(*f >= lo - 1e-9);
        }
    }

    #[test]
    fn motors_vector_torque_and_keep_the_total() {
        let (mut a, e, s) = setup("seed_car", Actuators::Auto);
        let driver = DriverRequest {
            drive_torque_nm: [0.0, 0.0, 200.0, 200.0],
            ..DriverRequest::default()
        };
        let out = a.allocate_moment(400.0, &driver, &e, &s, false, 0.01);
        assert!((out.yaw_moment_nm - 400.0).abs() < 1e-6);
        let d = out.command.drive_torque_delta_nm;
        assert!((d[2] + d[3]).abs() < 1e-9 && d[3] > 0.0, "{d:?}");
        assert_eq!(out.command.brake_torque_delta_nm, [0.0; 4]);
        // Brakes only: the same moment by braking the inner (left) rear wheel.
        a.actuators = Actuators::Brakes;
        let out = a.allocate_moment(400.0, &driver, &e, &s, false, 0.01);
        assert!((out.yaw_moment_nm - 400.0).abs() < 1e-6);
        assert!(out.command.brake_torque_delta_nm[2] > 0.0);
    }

    #[test]
    fn the_slip_limiter_withdraws_brake_from_a_locking_wheel() {
        let (mut a, e, mut s) = setup("sedan", Actuators::Brakes);
        s.wheel_speed_radps[1] *= 0.7; // 30 % brake slip at the front right
        let driver = DriverRequest::default();
        let first = a.allocate_moment(-1500.0, &driver, &e, &s, true, 0.01);
        let mut last = first;
        for _ in 0..5 {
            last = a.allocate_moment(-1500.0, &driver, &e, &s, true, 0.01);
        }
        let (b0, b1) = (
            first.command.brake_torque_delta_nm[1],
            last.command.brake_torque_delta_nm[1],
        );
        assert!(b0 > 0.0 && b1 < 0.05 * b0, "{b0} -> {b1}");
        assert!(a.limiter.interventions >= 1);
        // The moment moves to the other wheel of that side.
        assert!(last.command.brake_torque_delta_nm[3] > 0.0, "{last:?}");
        // ABS: the driver's own brake on a locking wheel is released too.
        a.reset();
        let panic_stop = DriverRequest {
            brake_torque_nm: [1500.0; 4],
            ..DriverRequest::default()
        };
        let mut out = a.allocate_moment(0.0, &panic_stop, &e, &s, true, 0.01);
        for _ in 0..4 {
            out = a.allocate_moment(0.0, &panic_stop, &e, &s, true, 0.01);
        }
        let total = 1500.0 + out.command.brake_torque_delta_nm[1];
        assert!(total < 0.05 * 1500.0, "{total}");
        assert_eq!(out.command.brake_torque_delta_nm[0], 0.0);
    }

    #[test]
    fn releasing_the_drivers_brake_gives_a_moment() {
        let (mut a, e, s) = setup("sedan", Actuators::Brakes);
        let driver = DriverRequest {
            brake_torque_nm: [800.0, 800.0, 300.0, 300.0],
            ..DriverRequest::default()
        };
        // Turn right (negative) while braking: release the left wheels' brakes, or brake
        // the right ones harder.
        let out = a.allocate_moment(-600.0, &driver, &e, &s, true, 0.01);
        assert!((out.yaw_moment_nm + 600.0).abs() < 1e-6, "{out:?}");
        let bounds = a.force_bounds(&driver, &e);
        assert!((bounds[0].1 - 800.0 / 0.344).abs() < 50.0, "{bounds:?}");
    }
}
