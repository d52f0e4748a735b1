//! Range checks of [`VehicleParams`]: every number finite and physically possible, each
//! refusal naming the dotted key, the value and what is allowed.
//!
//! The checks run in field order and stop at the first failure. Rules that compare two
//! fields (the CG between the axles, the body at least as wide as the tracks, ...) are
//! checked at the later field, after the one it depends on has passed.

use crate::params::VehicleParams;
use crate::VehicleError;

/// Largest accepted mean road-wheel angle, rad (about 69 deg).
const MAX_ROAD_WHEEL_ANGLE_RAD: f64 = 1.2;
/// Lowest accepted roll- or pitch-centre height, m (below the ground).
const MIN_CENTRE_HEIGHT_M: f64 = -0.5;
/// Largest accepted static camber magnitude, rad (about 11.5 deg).
const MAX_STATIC_CAMBER_RAD: f64 = 0.2;
/// Largest accepted camber change per roll, rad/rad (a suspension that leans its wheels 1.5
/// times the body's roll, or recovers 1.5 times it, is beyond any car's).
const MAX_CAMBER_PER_ROLL: f64 = 1.5;
/// Largest accepted roll steer, rad/rad (cars: up to about 0.3).
const MAX_ROLL_STEER: f64 = 1.0;
/// Largest accepted camber change per bump travel, rad/m (cars: up to about 1).
const MAX_CAMBER_PER_BUMP: f64 = 3.0;
/// Largest accepted quadratic camber change, rad/m^2.
const MAX_CAMBER_PER_BUMP2: f64 = 50.0;
/// Largest accepted bump steer, rad/m of toe (cars: within about 0.1).
const MAX_BUMP_STEER: f64 = 1.0;
/// Largest accepted compliance steer, rad/N (about 11 deg/kN; cars: below 0.5 deg/kN).
const MAX_COMPLIANCE_STEER: f64 = 2e-4;
/// Largest accepted lateral compliance, m/N (1 mm per newton; cars: about 1e-5).
const MAX_LATERAL_COMPLIANCE: f64 = 1e-3;
/// Largest accepted rolling resistance coefficient, dimensionless.
const MAX_ROLLING_RESISTANCE: f64 = 0.1;

/// Check every parameter; `file` names the parameter file (or preset) in the error.
///
/// Returns the first violation found, in field order, as [`VehicleError::Invalid`].
pub(crate) fn validate(p: &VehicleParams, file: &str) -> Result<(), VehicleError> {
    let c = Checker { file };

    let m = &p.mass;
    c.positive("mass.mass_kg", m.mass_kg, "kg")?;
    c.positive("mass.yaw_inertia_kgm2", m.yaw_inertia_kgm2, "kg*m^2")?;
    c.positive("mass.roll_inertia_kgm2", m.roll_inertia_kgm2, "kg*m^2")?;
    c.positive("mass.pitch_inertia_kgm2", m.pitch_inertia_kgm2, "kg*m^2")?;

    let g = &p.geometry;
    c.positive("geometry.wheelbase_m", g.wheelbase_m, "m")?;
    c.rule(
        "geometry.cg_to_rear_axle_m",
        g.cg_to_rear_axle_m,
        g.cg_to_rear_axle_m > 0.0 && g.cg_to_rear_axle_m < g.wheelbase_m,
        || {
            format!(
                "the CG must lie between the axles: 0 < cg_to_rear_axle_m < \
                 geometry.wheelbase_m = {}",
                g.wheelbase_m
            )
        },
    )?;
    c.positive("geometry.cg_height_m", g.cg_height_m, "m")?;
    c.positive("geometry.track_front_m", g.track_front_m, "m")?;
    c.positive("geometry.track_rear_m", g.track_rear_m, "m")?;
    let widest_track = g.track_front_m.max(g.track_rear_m);
    c.rule(
        "geometry.body_width_m",
        g.body_width_m,
        g.body_width_m >= widest_track,
        || {
            format!(
                "must be >= the wider track, max(geometry.track_front_m, \
                 geometry.track_rear_m) = {widest_track} m"
            )
        },
    )?;
    c.rule(
        "geometry.body_length_m",
        g.body_length_m,
        g.body_length_m >= g.wheelbase_m,
        || format!("must be >= geometry.wheelbase_m = {} m", g.wheelbase_m),
    )?;

    let s = &p.suspension;
    let h = g.cg_height_m;
    c.positive(
        "suspension.roll_stiffness_nm_per_rad",
        s.roll_stiffness_nm_per_rad,
        "N*m/rad",
    )?;
    c.share(
        "suspension.roll_stiffness_front_share",
        s.roll_stiffness_front_share,
    )?;
    c.non_negative(
        "suspension.roll_damping_nms_per_rad",
        s.roll_damping_nms_per_rad,
        "N*m*s/rad",
    )?;
    for (key, v) in [
        (
            "suspension.roll_centre_height_front_m",
            s.roll_centre_height_front_m,
        ),
        (
            "suspension.roll_centre_height_rear_m",
            s.roll_centre_height_rear_m,
        ),
    ] {
        c.rule(key, v, (MIN_CENTRE_HEIGHT_M..h).contains(&v), || {
            format!(
                "the roll centre must lie below the CG: {MIN_CENTRE_HEIGHT_M} m <= value < \
                 geometry.cg_height_m = {h} m"
            )
        })?;
    }
    c.positive(
        "suspension.pitch_stiffness_nm_per_rad",
        s.pitch_stiffness_nm_per_rad,
        "N*m/rad",
    )?;
    c.non_negative(
        "suspension.pitch_damping_nms_per_rad",
        s.pitch_damping_nms_per_rad,
        "N*m*s/rad",
    )?;
    c.rule(
        "suspension.pitch_centre_height_m",
        s.pitch_centre_height_m,
        (MIN_CENTRE_HEIGHT_M..=h).contains(&s.pitch_centre_height_m),
        || format!("must be in [{MIN_CENTRE_HEIGHT_M}, geometry.cg_height_m = {h}] m"),
    )?;

    for (key, v) in [
        ("suspension.camber_per_roll_front", s.camber_per_roll_front),
        ("suspension.camber_per_roll_rear", s.camber_per_roll_rear),
    ] {
        c.rule(
            key,
            v,
            (-MAX_CAMBER_PER_ROLL..=MAX_CAMBER_PER_ROLL).contains(&v),
            || {
                format!(
                    "must be in [-{MAX_CAMBER_PER_ROLL}, {MAX_CAMBER_PER_ROLL}] rad of camber \
                     per rad of roll (1: the wheels lean with the body)"
                )
            },
        )?;
    }

    for (key, v) in [
        ("suspension.roll_steer_front", s.roll_steer_front),
        ("suspension.roll_steer_rear", s.roll_steer_rear),
    ] {
        c.rule(
            key,
            v,
            (-MAX_ROLL_STEER..=MAX_ROLL_STEER).contains(&v),
            || {
                format!(
                    "must be in [-{MAX_ROLL_STEER}, {MAX_ROLL_STEER}] rad of road-wheel angle \
                     per rad of roll"
                )
            },
        )?;
    }

    let symmetric = [
        (
            "suspension.camber_per_bump_front_rad_per_m",
            s.camber_per_bump_front_rad_per_m,
            MAX_CAMBER_PER_BUMP,
            "rad of camber per m of bump",
        ),
        (
            "suspension.camber_per_bump_rear_rad_per_m",
            s.camber_per_bump_rear_rad_per_m,
            MAX_CAMBER_PER_BUMP,
            "rad of camber per m of bump",
        ),
        (
            "suspension.camber_per_bump2_front_rad_per_m2",
            s.camber_per_bump2_front_rad_per_m2,
            MAX_CAMBER_PER_BUMP2,
            "rad of camber per m^2 of bump",
        ),
        (
            "suspension.camber_per_bump2_rear_rad_per_m2",
            s.camber_per_bump2_rear_rad_per_m2,
            MAX_CAMBER_PER_BUMP2,
            "rad of camber per m^2 of bump",
        ),
        (
            "suspension.bump_steer_front_rad_per_m",
            s.bump_steer_front_rad_per_m,
            MAX_BUMP_STEER,
            "rad of toe-in per m of bump",
        ),
        (
            "suspension.bump_steer_rear_rad_per_m",
            s.bump_steer_rear_rad_per_m,
            MAX_BUMP_STEER,
            "rad of toe-in per m of bump",
        ),
        (
            "suspension.compliance_steer_front_rad_per_n",
            s.compliance_steer_front_rad_per_n,
            MAX_COMPLIANCE_STEER,
            "rad of road-wheel angle per N of lateral force",
        ),
        (
            "suspension.compliance_steer_rear_rad_per_n",
            s.compliance_steer_rear_rad_per_n,
            MAX_COMPLIANCE_STEER,
            "rad of road-wheel angle per N of lateral force",
        ),
    ];
    for (key, v, max, unit) in symmetric {
        c.rule(key, v, (-max..=max).contains(&v), || {
            format!("must be in [-{max}, {max}] {unit}")
        })?;
    }
    for (key, v) in [
        (
            "suspension.lateral_compliance_front_m_per_n",
            s.lateral_compliance_front_m_per_n,
        ),
        (
            "suspension.lateral_compliance_rear_m_per_n",
            s.lateral_compliance_rear_m_per_n,
        ),
    ] {
        c.rule(key, v, (0.0..=MAX_LATERAL_COMPLIANCE).contains(&v), || {
            format!("must be in [0, {MAX_LATERAL_COMPLIANCE}] m/N")
        })?;
    }
    // Compliance acts through the tires' slip states (params doc).
    if p.tires.slip_dynamics != crate::params::SlipDynamicsParam::Relaxation {
        for (key, v) in [
            (
                "suspension.compliance_steer_front_rad_per_n",
                s.compliance_steer_front_rad_per_n,
            ),
            (
                "suspension.compliance_steer_rear_rad_per_n",
                s.compliance_steer_rear_rad_per_n,
            ),
            (
                "suspension.lateral_compliance_front_m_per_n",
                s.lateral_compliance_front_m_per_n,
            ),
            (
                "suspension.lateral_compliance_rear_m_per_n",
                s.lateral_compliance_rear_m_per_n,
            ),
        ] {
            c.rule(key, v, v == 0.0, || {
                "must be 0 with tires.slip_dynamics = \"steady_state\" (compliance acts \
                 through the tires' slip states: use \"relaxation\")"
                    .to_string()
            })?;
        }
    }

    let w = &p.wheels;
    c.positive("wheels.spin_inertia_kgm2", w.spin_inertia_kgm2, "kg*m^2")?;
    c.rule(
        "wheels.unsprung_mass_kg",
        w.unsprung_mass_kg,
        w.unsprung_mass_kg > 0.0 && 4.0 * w.unsprung_mass_kg < m.mass_kg,
        || {
            format!(
                "must be > 0 kg, and the four corners lighter than the car: \
                 4 * value < mass.mass_kg = {} kg",
                m.mass_kg
            )
        },
    )?;
    for (key, v) in [
        ("wheels.static_camber_front_rad", w.static_camber_front_rad),
        ("wheels.static_camber_rear_rad", w.static_camber_rear_rad),
    ] {
        c.rule(key, v, v.abs() < MAX_STATIC_CAMBER_RAD, || {
            format!(
                "must be in ({m}, {MAX_STATIC_CAMBER_RAD}) rad",
                m = -MAX_STATIC_CAMBER_RAD
            )
        })?;
    }

    let t = &p.tires;
    for (key, name) in [("tires.front", &t.front), ("tires.rear", &t.rear)] {
        if name.trim().is_empty() {
            return Err(c.invalid(key, "''".to_string(), "must name a tire property file"));
        }
    }
    c.rule(
        "tires.rolling_resistance_fallback",
        t.rolling_resistance_fallback,
        (0.0..=MAX_ROLLING_RESISTANCE).contains(&t.rolling_resistance_fallback),
        || format!("must be in [0, {MAX_ROLLING_RESISTANCE}] (dimensionless)"),
    )?;

    let st = &p.steering;
    c.positive("steering.ratio", st.ratio, "(dimensionless)")?;
    c.share("steering.ackermann", st.ackermann)?;
    c.rule(
        "steering.max_road_wheel_angle_rad",
        st.max_road_wheel_angle_rad,
        st.max_road_wheel_angle_rad > 0.0 && st.max_road_wheel_angle_rad < MAX_ROAD_WHEEL_ANGLE_RAD,
        || format!("must be in (0, {MAX_ROAD_WHEEL_ANGLE_RAD}) rad"),
    )?;

    let pt = &p.powertrain;
    c.positive(
        "powertrain.max_wheel_torque_nm",
        pt.max_wheel_torque_nm,
        "N*m",
    )?;
    c.lag("powertrain.time_constant_s", pt.time_constant_s)?;

    let b = &p.brakes;
    c.positive("brakes.max_torque_front_nm", b.max_torque_front_nm, "N*m")?;
    c.positive("brakes.max_torque_rear_nm", b.max_torque_rear_nm, "N*m")?;
    c.lag("brakes.time_constant_s", b.time_constant_s)?;

    let a = &p.aero;
    c.non_negative("aero.drag_area_m2", a.drag_area_m2, "m^2")?;
    c.non_negative("aero.downforce_area_m2", a.downforce_area_m2, "m^2")?;
    c.share("aero.downforce_front_share", a.downforce_front_share)?;
    if a.drag_area_m2 > 0.0 || a.downforce_area_m2 > 0.0 {
        c.rule(
            "aero.air_density_kg_per_m3",
            a.air_density_kg_per_m3,
            a.air_density_kg_per_m3 > 0.0,
            || "must be > 0 kg/m^3 when aero.drag_area_m2 or aero.downforce_area_m2 is > 0".into(),
        )?;
    } else {
        c.non_negative(
            "aero.air_density_kg_per_m3",
            a.air_density_kg_per_m3,
            "kg/m^3",
        )?;
    }
    c.non_negative("aero.drag_height_m", a.drag_height_m, "m")?;
    Ok(())
}

/// Builds the errors for one file.
struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn invalid(&self, key: &str, value: String, allowed: impl Into<String>) -> VehicleError {
        VehicleError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            value,
            allowed: allowed.into(),
        }
    }

    /// `v` must be finite and satisfy `ok`; `allowed` describes the rule.
    fn rule(
        &self,
        key: &str,
        v: f64,
        ok: bool,
        allowed: impl FnOnce() -> String,
    ) -> Result<(), VehicleError> {
        if !v.is_finite() {
            Err(self.invalid(
                key,
                v.to_string(),
                format!("must be a finite number ({})", allowed()),
            ))
        } else if !ok {
            Err(self.invalid(key, v.to_string(), allowed()))
        } else {
            Ok(())
        }
    }

    fn positive(&self, key: &str, v: f64, unit: &str) -> Result<(), VehicleError> {
        self.rule(key, v, v > 0.0, || format!("must be > 0 {unit}"))
    }

    fn non_negative(&self, key: &str, v: f64, unit: &str) -> Result<(), VehicleError> {
        self.rule(key, v, v >= 0.0, || format!("must be >= 0 {unit}"))
    }

    fn share(&self, key: &str, v: f64) -> Result<(), VehicleError> {
        self.rule(key, v, (0.0..=1.0).contains(&v), || {
            "must be in [0, 1] (dimensionless)".into()
        })
    }

    fn lag(&self, key: &str, v: f64) -> Result<(), VehicleError> {
        self.rule(key, v, v >= 0.0, || "must be >= 0 s (0: no lag)".into())
    }
}
