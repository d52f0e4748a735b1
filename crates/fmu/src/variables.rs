//! The plant FMU's variables: one table that the model description is written from and the
//! C functions read and write by value reference, so the two cannot disagree.
//!
//! Names follow the trace's channels (`x_m`, `yaw_rate_radps`, `fy_fl_n`, ...): the unit is
//! in the name, SI, ISO 8855 axes; wheels are `fl`, `fr`, `rl`, `rr`.

use std::sync::OnceLock;

use yawlab_vehicle::{VehicleOutputs, WheelOutputs};

/// What a variable is to the importer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable, time.
    Independent,
    /// Fixed before the simulation starts (set in instantiated or initialization mode).
    Parameter,
    /// Set by the importer at any communication point.
    Input,
    /// Computed by the FMU.
    Output,
}

/// The plant's parameters, in value-reference order from [`PARAMETER_VR`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    /// Friction multiplier left of the split line (y > split_y_m).
    MuLeft,
    /// Friction multiplier right of the split line.
    MuRight,
    /// World y of the split line, m.
    SplitY,
    /// Road grade along world x, rad.
    Grade,
    /// Initial forward speed, m/s.
    InitialSpeed,
    /// Initial world x, m.
    InitialX,
    /// Initial world y, m.
    InitialY,
    /// Initial heading, rad.
    InitialYaw,
}

/// Number of parameters.
pub const PARAMETERS: usize = 8;
/// Number of inputs: steering-wheel angle, steer addition, four drive and four brake
/// torque commands.
pub const INPUTS: usize = 10;

/// Value reference of time.
pub const TIME_VR: u32 = 0;
/// Value reference of the first parameter.
pub const PARAMETER_VR: u32 = 1;
/// Value reference of the first input.
pub const INPUT_VR: u32 = 100;
/// Value reference of the first vehicle-level output.
pub const OUTPUT_VR: u32 = 200;
/// Value reference of the first per-wheel output (wheel i's block starts at
/// `WHEEL_VR + 20 i`).
pub const WHEEL_VR: u32 = 300;

/// How a variable's value is found.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// Simulated time, s.
    Time,
    /// A parameter.
    Parameter(Parameter),
    /// Input `i` of [`INPUTS`].
    Input(usize),
    /// A vehicle-level output.
    Output(fn(&VehicleOutputs) -> f64),
    /// A per-wheel output: the array and the wheel.
    Wheel(fn(&WheelOutputs) -> &[f64; 4], usize),
    /// A controller FMU's input: signal `i` of `yawlab_controllers::fmu::signals::signals`.
    Signal(usize),
    /// A controller FMU's output: output `i` of `yawlab_controllers::fmu::signals::outputs`.
    Command(usize),
}

/// One scalar variable (Real in FMI 2.0, Float64 in FMI 3.0).
#[derive(Clone, Debug)]
pub struct Variable {
    /// Name (flat naming convention).
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Causality.
    pub causality: Causality,
    /// Unit symbol ("" for a dimensionless value), defined in the description's
    /// `UnitDefinitions`.
    pub unit: &'static str,
    /// What it is.
    pub description: String,
    /// Start value of parameters and inputs.
    pub start: Option<f64>,
    /// Lowest value accepted (parameters and inputs).
    pub min: Option<f64>,
    /// Highest value accepted.
    pub max: Option<f64>,
    /// Where the value comes from.
    pub kind: Kind,
}

impl Variable {
    /// The independent variable, time (value reference [`TIME_VR`]), every FMU's first.
    pub fn time() -> Self {
        Self {
            name: "time".into(),
            vr: TIME_VR,
            causality: Causality::Independent,
            unit: "s",
            description: "Simulated time".into(),
            start: None,
            min: None,
            max: None,
            kind: Kind::Time,
        }
    }
}

/// Wheel names in value-reference order.
pub const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// Largest steering-wheel angle accepted, rad (two turns: beyond any car's lock; the
/// plant limits the road-wheel angle to its own maximum).
pub const MAX_STEERING_WHEEL_RAD: f64 = 4.0 * std::f64::consts::PI;
/// Largest steer addition accepted, rad (the plant limits the road-wheel angle).
pub const MAX_STEER_ADDITION_RAD: f64 = std::f64::consts::FRAC_PI_2;
/// Largest torque command accepted, N*m (beyond any wheel's actuators; the plant limits
/// drive and brake torque to the vehicle's own maxima).
pub const MAX_TORQUE_NM: f64 = 1.0e5;
/// Largest road grade accepted, rad (45 %).
pub const MAX_GRADE_RAD: f64 = 0.42;

/// The table, in value-reference order.
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// The variable with value reference `vr`.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    let table = variables();
    table
        .binary_search_by_key(&vr, |v| v.vr)
        .ok()
        .map(|i| &table[i])
}

/// The variable named `name`.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

fn build() -> Vec<Variable> {
    let max_speed_mps = yawlab_maneuvers::MAX_SPEED_KMH / 3.6;
    let max_mu = yawlab_maneuvers::MAX_MU;
    let mut v = vec![Variable::time()];
    let parameters: [(&str, &str, &str, f64, f64, f64, Parameter); PARAMETERS] = [
        (
            "mu_left",
            "",
            "Road friction multiplier left of the split line (y > split_y_m); equal to mu_right for a uniform road",
            1.0,
            0.0,
            max_mu,
            Parameter::MuLeft,
        ),
        (
            "mu_right",
            "",
            "Road friction multiplier right of the split line (y <= split_y_m)",
            1.0,
            0.0,
            max_mu,
            Parameter::MuRight,
        ),
        (
            "split_y_m",
            "m",
            "World y of the line between the two frictions",
            0.0,
            -1.0e6,
            1.0e6,
            Parameter::SplitY,
        ),
        (
            "grade_rad",
            "rad",
            "Road grade along world x (positive uphill towards +x)",
            0.0,
            -MAX_GRADE_RAD,
            MAX_GRADE_RAD,
            Parameter::Grade,
        ),
        (
            "initial_speed_mps",
            "m/s",
            "Forward speed at the start (wheels rolling freely)",
            0.0,
            0.0,
            max_speed_mps,
            Parameter::InitialSpeed,
        ),
        (
            "initial_x_m",
            "m",
            "World x of the CG at the start",
            0.0,
            -1.0e6,
            1.0e6,
            Parameter::InitialX,
        ),
        (
            "initial_y_m",
            "m",
            "World y of the CG at the start",
            0.0,
            -1.0e6,
            1.0e6,
            Parameter::InitialY,
        ),
        (
            "initial_yaw_rad",
            "rad",
            "Heading at the start, from world x (positive turns left)",
            0.0,
            -std::f64::consts::PI,
            std::f64::consts::PI,
            Parameter::InitialYaw,
        ),
    ];
    for (i, (name, unit, what, start, min, max, p)) in parameters.into_iter().enumerate() {
        v.push(Variable {
            name: name.into(),
            vr: PARAMETER_VR + i as u32,
            causality: Causality::Parameter,
            unit,
            description: what.into(),
            start: Some(start),
            min: Some(min),
            max: Some(max),
            kind: Kind::Parameter(p),
        });
    }
    let mut inputs: Vec<(String, &'static str, String, f64, f64)> = vec![
        (
            "steering_wheel_angle_rad".into(),
            "rad",
            "Steering-wheel angle (positive turns left); the steering ratio makes the road-wheel angle".into(),
            -MAX_STEERING_WHEEL_RAD,
            MAX_STEERING_WHEEL_RAD,
        ),
        (
            "steer_addition_rad".into(),
            "rad",
            "Road-wheel angle added to the driver's (active front steering)".into(),
            -MAX_STEER_ADDITION_RAD,
            MAX_STEER_ADDITION_RAD,
        ),
    ];
    for w in WHEELS {
        inputs.push((
            format!("drive_command_{w}_nm"),
            "N.m",
            format!("Drive torque asked of the {w} wheel (negative: regeneration; ignored on wheels the powertrain does not drive)"),
            -MAX_TORQUE_NM,
            MAX_TORQUE_NM,
        ));
    }
    for w in WHEELS {
        inputs.push((
            format!("brake_command_{w}_nm"),
            "N.m",
            format!("Brake torque asked of the {w} wheel (>= 0)"),
            0.0,
            MAX_TORQUE_NM,
        ));
    }
    for (i, (name, unit, what, min, max)) in inputs.into_iter().enumerate() {
        v.push(Variable {
            name,
            vr: INPUT_VR + i as u32,
            causality: Causality::Input,
            unit,
            description: what,
            start: Some(0.0),
            min: Some(min),
            max: Some(max),
            kind: Kind::Input(i),
        });
    }
    type Out = (
        &'static str,
        &'static str,
        &'static str,
        fn(&VehicleOutputs) -> f64,
    );
    let outputs: [Out; 15] = [
        ("x_m", "m", "World x of the CG", |o| o.x_m),
        ("y_m", "m", "World y of the CG", |o| o.y_m),
        ("yaw_rad", "rad", "Heading", |o| o.yaw_rad),
        ("vx_mps", "m/s", "Forward velocity of the CG (body frame)", |o| o.vx_mps),
        ("vy_mps", "m/s", "Lateral velocity of the CG (body frame)", |o| o.vy_mps),
        ("speed_mps", "m/s", "Speed over the ground", |o| o.speed_mps),
        ("yaw_rate_radps", "rad/s", "Yaw rate (a yaw-rate sensor's true value)", |o| {
            o.yaw_rate_radps
        }),
        ("yaw_acceleration_radps2", "rad/s2", "Yaw acceleration", |o| {
            o.yaw_acceleration_radps2
        }),
        ("sideslip_rad", "rad", "Sideslip angle at the CG", |o| o.sideslip_rad),
        ("ax_mps2", "m/s2", "Longitudinal acceleration at the CG, body frame, without gravity (an accelerometer's true value)", |o| o.ax_mps2),
        ("ay_mps2", "m/s2", "Lateral acceleration at the CG, body frame (an accelerometer's true value)", |o| o.ay_mps2),
        ("roll_rad", "rad", "Roll angle of the sprung mass (positive: left side up)", |o| o.roll_rad),
        ("pitch_rad", "rad", "Pitch angle of the sprung mass (positive: nose down)", |o| o.pitch_rad),
        ("road_wheel_angle_rad", "rad", "Mean front road-wheel angle (driver and addition)", |o| {
            o.road_wheel_angle_rad
        }),
        ("drag_n", "N", "Aerodynamic drag force (>= 0)", |o| o.drag_n),
    ];
    for (i, (name, unit, what, get)) in outputs.into_iter().enumerate() {
        v.push(output(
            name.into(),
            OUTPUT_VR + i as u32,
            unit,
            what.into(),
            Kind::Output(get),
        ));
    }
    type WheelOut = (
        &'static str,
        &'static str,
        &'static str,
        fn(&WheelOutputs) -> &[f64; 4],
    );
    let wheel: [WheelOut; 11] = [
        (
            "steer_angle_{w}_rad",
            "rad",
            "road-wheel steering angle",
            |w| &w.steer_angle_rad,
        ),
        (
            "wheel_speed_{w}_radps",
            "rad/s",
            "spin rate (a wheel-speed sensor's true value)",
            |w| &w.speed_radps,
        ),
        (
            "kappa_{w}",
            "",
            "longitudinal slip the tire is evaluated with",
            |w| &w.kappa,
        ),
        (
            "alpha_{w}_rad",
            "rad",
            "slip angle the tire is evaluated with",
            |w| &w.alpha_rad,
        ),
        ("fz_{w}_n", "N", "normal load", |w| &w.fz_n),
        (
            "fx_{w}_n",
            "N",
            "longitudinal tire force (wheel axes)",
            |w| &w.fx_n,
        ),
        ("fy_{w}_n", "N", "lateral tire force (wheel axes)", |w| {
            &w.fy_n
        }),
        ("mz_{w}_nm", "N.m", "aligning moment", |w| &w.mz_nm),
        (
            "mu_{w}",
            "",
            "road friction multiplier under the wheel",
            |w| &w.mu,
        ),
        (
            "drive_torque_{w}_nm",
            "N.m",
            "drive torque acting at the wheel (after the lag and limits)",
            |w| &w.drive_torque_nm,
        ),
        (
            "brake_torque_{w}_nm",
            "N.m",
            "brake torque acting at the wheel (signed: it opposes the spin)",
            |w| &w.brake_torque_nm,
        ),
    ];
    for (i, w) in WHEELS.iter().enumerate() {
        for (j, (name, unit, what, get)) in wheel.iter().enumerate() {
            v.push(output(
                name.replace("{w}", w),
                WHEEL_VR + 20 * i as u32 + j as u32,
                unit,
                format!("{}: {what}", w.to_uppercase()),
                Kind::Wheel(*get, i),
            ));
        }
    }
    v
}

fn output(name: String, vr: u32, unit: &'static str, description: String, kind: Kind) -> Variable {
    Variable {
        name,
        vr,
        causality: Causality::Output,
        unit,
        description,
        start: None,
        min: None,
        max: None,
        kind,
    }
}

/// The units the variables use, with their SI base-unit exponents (kg, m, s) for the
/// description's `UnitDefinitions`.
pub const UNITS: [(&str, [i32; 3]); 9] = [
    ("s", [0, 0, 1]),
    ("m", [0, 1, 0]),
    ("rad", [0, 0, 0]),
    ("m/s", [0, 1, -1]),
    ("rad/s", [0, 0, -1]),
    ("m/s2", [0, 1, -2]),
    ("rad/s2", [0, 0, -2]),
    ("N", [1, 1, -2]),
    ("N.m", [1, 2, -2]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_unique_sorted_and_names_unique() {
        let t = variables();
        assert!(t.windows(2).all(|w| w[0].vr < w[1].vr));
        let mut names: Vec<&str> = t.iter().map(|v| v.name.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), t.len());
        assert_eq!(t.len(), 1 + PARAMETERS + INPUTS + 15 + 4 * 11);
        assert_eq!(
            by_vr(WHEEL_VR + 20 + 1).unwrap().name,
            "wheel_speed_fr_radps"
        );
        assert_eq!(by_name("brake_command_rr_nm").unwrap().vr, INPUT_VR + 9);
        let units: Vec<&str> = UNITS.iter().map(|u| u.0).collect();
        assert!(t
            .iter()
            .all(|v| v.unit.is_empty() || units.contains(&v.unit)));
    }
}
