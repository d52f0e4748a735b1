//! The vehicle reference speed of an ABS / ESC unit: the car's forward speed estimated
//! from the four wheel speeds and the measured longitudinal acceleration, as production
//! brake-control units do (they have no ground-speed sensor).
//!
//! Each wheel's speed is turned into a speed of the CG along the body: `omega R` (R the
//! rolling radius the unit is calibrated with), divided by `cos(delta)` at a steered front
//! wheel, plus `r y` (a wheel on the inside of a turn rolls slower than the CG moves). Which
//! wheels to trust depends on what each wheel is doing, which the unit knows (it commands
//! the brakes and reads the drive torque):
//!
//! - wheels with neither drive nor brake torque roll freely: their mean (the middle two when
//!   all four do);
//! - otherwise, when the wheels are braked and none driven, the fastest wheel (braked wheels
//!   run slower than the car); when driven and none braked, the slowest (driven wheels run
//!   faster); else the mean of the middle two.
//!
//! The estimate then moves toward that candidate only as fast as the measured acceleration
//! makes plausible: `v + (a_x - A) dt <= v+ <= v + (a_x + A) dt`, `A` =
//! [`PLAUSIBILITY_MPS2`] (the accelerometer's offset, a grade, the body's pitch). So when
//! every wheel slips (all four braked into ABS, or spinning on ice) the estimate follows the
//! accelerometer, and drifts by at most `A` per second from it, which is what makes the
//! slip of such a wheel hard to know. This is the slew-rate-limited wheel-speed filter of
//! ABS reference-speed estimation (for example the European patent application EP 0 348
//! 072, "Vehicle speed estimation in anti-lock braking systems", and US 5 058 019, "Vehicle
//! speed estimation using wheel speed measurements"; Bosch *Automotive Handbook*, the ABS
//! chapter).

/// Torque below which a wheel counts as rolling freely, N*m.
pub const FREE_TORQUE_NM: f64 = 20.0;
/// How far the estimate's slope may stray from the measured acceleration, m/s^2.
pub const PLAUSIBILITY_MPS2: f64 = 1.5;

/// What the estimate needs to know of the car (as a brake-control unit is calibrated).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelGeometry {
    /// Rolling radius of each wheel the unit assumes, m (FL, FR, RL, RR).
    pub rolling_radius_m: [f64; 4],
    /// Wheel positions relative to the CG, (x, y), m.
    pub position_m: [(f64, f64); 4],
    /// Steering ratio (steering-wheel angle over mean front road-wheel angle).
    pub steering_ratio: f64,
}

impl WheelGeometry {
    /// The geometry of a vehicle: the effective rolling radius of each tire at its static
    /// load.
    pub fn of(vehicle: &yawlab_vehicle::Vehicle) -> Self {
        let loads = vehicle.static_loads_n();
        Self {
            rolling_radius_m: std::array::from_fn(|i| {
                let tire = vehicle.tire(i);
                use yawlab_tire::TireModel;
                // At 20 m/s, a representative speed (the radius hardly depends on it).
                let omega = 20.0 / tire.unloaded_radius_m();
                tire.effective_rolling_radius_m(loads[i], omega)
            }),
            position_m: vehicle.wheel_positions_m(),
            steering_ratio: vehicle.params().steering.ratio,
        }
    }
}

/// The reference-speed estimate of one run.
#[derive(Clone, Debug)]
pub struct ReferenceSpeed {
    geometry: WheelGeometry,
    speed_mps: Option<f64>,
    last_time_s: f64,
}

impl ReferenceSpeed {
    /// An estimate for a car of this geometry, not yet started.
    pub fn new(geometry: WheelGeometry) -> Self {
        Self {
            geometry,
            speed_mps: None,
            last_time_s: 0.0,
        }
    }

    /// Each wheel's speed turned into the CG's forward speed, m/s (see the module
    /// documentation).
    pub fn wheel_candidates(
        &self,
        wheel_speed_radps: &[f64; 4],
        yaw_rate_radps: f64,
        steering_wheel_angle_rad: f64,
    ) -> [f64; 4] {
        let g = &self.geometry;
        let delta = steering_wheel_angle_rad / g.steering_ratio;
        let cos_front = delta.cos().max(0.5);
        std::array::from_fn(|i| {
            let rolled = wheel_speed_radps[i] * g.rolling_radius_m[i];
            let along = if i < 2 { rolled / cos_front } else { rolled };
            along + yaw_rate_radps * g.position_m[i].1
        })
    }

    /// Update with one reading (measured wheel speeds, yaw rate, steering-wheel angle and
    /// longitudinal acceleration, at `time_s`, and each wheel's drive and brake torque,
    /// N*m); returns the estimate, m/s (>= 0).
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        time_s: f64,
        wheel_speed_radps: &[f64; 4],
        yaw_rate_radps: f64,
        steering_wheel_angle_rad: f64,
        ax_mps2: f64,
        drive_torque_nm: &[f64; 4],
        brake_torque_nm: &[f64; 4],
    ) -> f64 {
        let c = self.wheel_candidates(wheel_speed_radps, yaw_rate_radps, steering_wheel_angle_rad);
        let driven: [bool; 4] = std::array::from_fn(|i| drive_torque_nm[i].abs() > FREE_TORQUE_NM);
        let braked: [bool; 4] = std::array::from_fn(|i| brake_torque_nm[i] > FREE_TORQUE_NM);
        let (mut sum, mut free) = (0.0, 0);
        for i in 0..4 {
            if !driven[i] && !braked[i] {
                sum += c[i];
                free += 1;
            }
        }
        let mut sorted = c;
        sorted.sort_by(f64::total_cmp);
        let middle = 0.5 * (sorted[1] + sorted[2]);
        let any_driven = driven.iter().any(|d| *d);
        let any_braked = braked.iter().any(|b| *b);
        let candidate = match free {
            4 => middle,
            1..=3 => sum / free as f64,
            _ if any_braked && !any_driven => sorted[3],
            _ if any_driven && !any_braked => sorted[0],
            _ => middle,
        };
        let v = match self.speed_mps {
            None => candidate,
            Some(v) => {
                let dt = (time_s - self.last_time_s).clamp(0.0, 0.1);
                let lo = v + (ax_mps2 - PLAUSIBILITY_MPS2) * dt;
                let hi = v + (ax_mps2 + PLAUSIBILITY_MPS2) * dt;
                candidate.clamp(lo.min(hi), hi)
            }
        };
        let v = if v.is_finite() { v.max(0.0) } else { candidate };
        self.speed_mps = Some(v);
        self.last_time_s = time_s;
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> WheelGeometry {
        WheelGeometry {
            rolling_radius_m: [0.3; 4],
            position_m: [(1.2, 0.8), (1.2, -0.8), (-1.4, 0.8), (-1.4, -0.8)],
            steering_ratio: 16.0,
        }
    }

    #[test]
    fn free_rolling_wheels_in_a_turn_give_the_speed() {
        let e = ReferenceSpeed::new(geometry());
        // 20 m/s, yaw rate 0.5 rad/s to the left: the left wheels roll at 20 - 0.4.
        let (v, r) = (20.0, 0.5);
        let w = [
            (v - r * 0.8) / 0.3,
            (v + r * 0.8) / 0.3,
            (v - r * 0.8) / 0.3,
            (v + r * 0.8) / 0.3,
        ];
        for c in e.wheel_candidates(&w, r, 0.0) {
            assert!((c - v).abs() < 1e-12, "{c}");
        }
    }

    #[test]
    fn braking_follows_the_fastest_wheel_within_the_plausible_slope() {
        let mut e = ReferenceSpeed::new(geometry());
        let dt = 0.01;
        let mut v_true = 25.0;
        let mut v = 0.0;
        for k in 0..300 {
            let t = k as f64 * dt;
            // Braking at 8 m/s^2; from 1 s on all four wheels lock up to 30 % slip but the
            // front right, which runs at 5 %.
            let slip = if t < 1.0 {
                [0.05; 4]
            } else {
                [0.3, 0.05, 0.3, 0.3]
            };
            let w = slip.map(|s| v_true * (1.0 - s) / 0.3);
            v = e.update(t, &w, 0.0, 0.0, -8.0, &[0.0; 4], &[1000.0; 4]);
            v_true -= 8.0 * dt;
        }
        // The least-slipping wheel (5 %) sets the estimate.
        assert!(
            (v - 0.95 * (v_true + 8.0 * dt)).abs() < 0.05,
            "{v} vs {v_true}"
        );
        // All four locked: the estimate follows the accelerometer and its band.
        let mut e = ReferenceSpeed::new(geometry());
        e.update(
            0.0,
            &[25.0 / 0.3; 4],
            0.0,
            0.0,
            -8.0,
            &[0.0; 4],
            &[1000.0; 4],
        );
        let v = e.update(0.1, &[0.0; 4], 0.0, 0.0, -8.0, &[0.0; 4], &[1000.0; 4]);
        assert!((v - (25.0 - 0.1 * 9.5)).abs() < 1e-9, "{v}");
    }

    #[test]
    fn a_spinning_driven_axle_is_not_taken_for_the_speed() {
        // Rear-wheel drive, the rear wheels spinning at 30 % slip while the car decelerates
        // in a turn: the free front wheels give the speed.
        let mut e = ReferenceSpeed::new(geometry());
        let mut v = 0.0;
        let mut truth = 20.0;
        for k in 0..50 {
            let t = k as f64 * 0.01;
            truth = 20.0 - 2.0 * t;
            let w = [
                truth / 0.3,
                truth / 0.3,
                1.3 * truth / 0.3,
                1.3 * truth / 0.3,
            ];
            let (drive, brake) = ([0.0, 0.0, 500.0, 500.0], [0.0; 4]);
            v = e.update(t, &w, 0.0, 0.0, -2.0, &drive, &brake);
        }
        assert!((v - truth).abs() < 1e-9, "{v} vs {truth}");
    }
}
