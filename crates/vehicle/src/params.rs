//! Vehicle parameters, as read from TOML. Every field says its unit; `validate` (in
//! `validate.rs`) refuses values outside their physical range, naming the key.

use serde::{Deserialize, Serialize};

/// All parameters of one vehicle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    /// Name shown in reports.
    pub name: String,
    /// Masses and inertias.
    pub mass: MassParams,
    /// Wheelbase, tracks, CG position.
    pub geometry: GeometryParams,
    /// Roll and pitch of the sprung mass.
    pub suspension: SuspensionParams,
    /// Wheel spin inertia and unsprung masses.
    pub wheels: WheelParams,
    /// Tire property files and how their slip is integrated.
    pub tires: TireParams,
    /// Steering-wheel to road-wheel geometry.
    pub steering: SteeringParams,
    /// Drive torque sources.
    pub powertrain: PowertrainParams,
    /// Friction brakes.
    pub brakes: BrakeParams,
    /// Aerodynamic drag and downforce.
    #[serde(default)]
    pub aero: AeroParams,
}

/// Masses and inertias.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassParams {
    /// Total vehicle mass, kg (including the unsprung masses).
    pub mass_kg: f64,
    /// Yaw moment of inertia of the whole vehicle about the vertical axis through the CG,
    /// kg*m^2.
    pub yaw_inertia_kgm2: f64,
    /// Roll moment of inertia of the sprung mass about its roll axis, kg*m^2.
    pub roll_inertia_kgm2: f64,
    /// Pitch moment of inertia of the sprung mass about its pitch axis, kg*m^2.
    pub pitch_inertia_kgm2: f64,
}

/// Wheelbase, tracks, CG position.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryParams {
    /// Distance between the axles, m.
    pub wheelbase_m: f64,
    /// Distance from the CG to the rear axle, m (0 < value < wheelbase).
    pub cg_to_rear_axle_m: f64,
    /// Height of the CG above the ground, m.
    pub cg_height_m: f64,
    /// Front track width (wheel centre to wheel centre), m.
    pub track_front_m: f64,
    /// Rear track width, m.
    pub track_rear_m: f64,
    /// Overall body width, m (for cone gates and outlines).
    pub body_width_m: f64,
    /// Overall body length, m.
    pub body_length_m: f64,
}

/// Roll and pitch of the sprung mass: spring-damper degrees of freedom about the roll and
/// pitch axes that carry the load transfer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionParams {
    /// Total roll stiffness (springs and anti-roll bars), N*m/rad.
    pub roll_stiffness_nm_per_rad: f64,
    /// Share of the roll stiffness at the front axle, 0..1 (also splits roll damping).
    pub roll_stiffness_front_share: f64,
    /// Total roll damping, N*m*s/rad.
    pub roll_damping_nms_per_rad: f64,
    /// Roll-centre height at the front axle, m.
    pub roll_centre_height_front_m: f64,
    /// Roll-centre height at the rear axle, m.
    pub roll_centre_height_rear_m: f64,
    /// Pitch stiffness of the suspension, N*m/rad.
    pub pitch_stiffness_nm_per_rad: f64,
    /// Pitch damping, N*m*s/rad.
    pub pitch_damping_nms_per_rad: f64,
    /// Pitch-centre height (anti-dive / anti-squat geometry), m (0: all longitudinal load
    /// transfer through the springs).
    #[serde(default)]
    pub pitch_centre_height_m: f64,
    /// Camber of the front wheels relative to the road per radian of body roll, rad/rad
    /// (ISO 8855 inclination, both wheels alike: 1, the wheels lean with the body; 0, they
    /// stay upright, the default; independent suspensions are typically 0.4-0.8, a beam
    /// axle about 0). It feeds the tires' camber input (camber thrust and the camber terms
    /// of the Magic Formula and PAC89).
    #[serde(default)]
    pub camber_per_roll_front: f64,
    /// Camber of the rear wheels per radian of body roll, rad/rad (as the front's).
    #[serde(default)]
    pub camber_per_roll_rear: f64,
    /// Roll steer of the front wheels: road-wheel angle per radian of body roll, rad/rad
    /// (ISO 8855 signs: in a left turn the body rolls positive, so a negative value steers
    /// the front wheels out of the turn, understeer; default 0).
    #[serde(default)]
    pub roll_steer_front: f64,
    /// Roll steer of the rear wheels, rad/rad (ISO signs as the front's: a positive value
    /// steers them left in a left turn, with the front wheels: understeer; default 0).
    #[serde(default)]
    pub roll_steer_rear: f64,
}

/// Wheel spin inertia and unsprung masses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelParams {
    /// Spin inertia of one wheel with its tire (and the drive line share it carries),
    /// kg*m^2.
    pub spin_inertia_kgm2: f64,
    /// Unsprung mass of one wheel corner, kg (part of `mass.mass_kg`).
    pub unsprung_mass_kg: f64,
    /// Static camber of the front wheels, rad (positive: top of the wheel outward).
    #[serde(default)]
    pub static_camber_front_rad: f64,
    /// Static camber of the rear wheels, rad (positive: top of the wheel outward).
    #[serde(default)]
    pub static_camber_rear_rad: f64,
}

/// How tire slip is integrated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SlipDynamicsParam {
    /// First-order relaxation of kappa and alpha (default; needed at low speed).
    #[default]
    Relaxation,
    /// Steady-state slip (only well-posed above a few m/s).
    SteadyState,
}

/// Tire property files and how their slip is integrated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TireParams {
    /// Property file of the front tires (relative to the TOML file's folder, or a shipped
    /// file's name such as `seed_car_pac89.tir`).
    pub front: String,
    /// Property file of the rear tires.
    pub rear: String,
    /// Slip integration.
    #[serde(default)]
    pub slip_dynamics: SlipDynamicsParam,
    /// Rolling resistance coefficient used when a tire file has none, dimensionless
    /// (My = -c Fz R).
    #[serde(default)]
    pub rolling_resistance_fallback: f64,
}

/// Steering-wheel to road-wheel geometry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringParams {
    /// Steering ratio: steering-wheel angle / mean front road-wheel angle, dimensionless.
    pub ratio: f64,
    /// Ackermann fraction, 0..1 (1: ideal Ackermann, 0: parallel steer).
    pub ackermann: f64,
    /// Largest road-wheel angle, rad (the mean angle is clamped to it).
    pub max_road_wheel_angle_rad: f64,
}

/// Which wheels a powertrain drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DrivenAxles {
    /// Front wheels.
    Front,
    /// Rear wheels.
    Rear,
    /// All four wheels.
    All,
}

impl DrivenAxles {
    /// Whether each wheel is driven (FL, FR, RL, RR).
    pub fn wheels(self) -> [bool; 4] {
        match self {
            DrivenAxles::Front => [true, true, false, false],
            DrivenAxles::Rear => [false, false, true, true],
            DrivenAxles::All => [true; 4],
        }
    }
}

/// The drive torque source.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PowertrainKind {
    /// One motor per driven wheel, each with its own torque command (torque vectoring).
    IndependentMotors,
    /// One motor per driven axle through an open differential: each wheel gets half the
    /// axle's torque, the mean of the two wheels' commands.
    OpenDifferential,
}

/// Drive torque sources.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowertrainParams {
    /// Motor arrangement.
    pub kind: PowertrainKind,
    /// Driven wheels.
    pub driven: DrivenAxles,
    /// Largest drive torque at one wheel, N*m (regenerative torque is limited to the same).
    pub max_wheel_torque_nm: f64,
    /// First-order lag of the drive torque, s.
    pub time_constant_s: f64,
}

/// Friction brakes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakeParams {
    /// Largest brake torque at one front wheel, N*m.
    pub max_torque_front_nm: f64,
    /// Largest brake torque at one rear wheel, N*m.
    pub max_torque_rear_nm: f64,
    /// First-order lag of the brake torque, s.
    pub time_constant_s: f64,
}

/// Aerodynamic drag and downforce (all zero by default).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroParams {
    /// Drag coefficient times frontal area, m^2.
    #[serde(default)]
    pub drag_area_m2: f64,
    /// Lift (downforce positive) coefficient times frontal area, m^2.
    #[serde(default)]
    pub downforce_area_m2: f64,
    /// Share of the downforce on the front axle, 0..1.
    #[serde(default = "half")]
    pub downforce_front_share: f64,
    /// Air density, kg/m^3 (default: 1.2041, ISA at 20 C).
    #[serde(default = "air_density")]
    pub air_density_kg_per_m3: f64,
    /// Height at which the drag acts, m (pitching moment; default: 0, at the ground).
    #[serde(default)]
    pub drag_height_m: f64,
}

fn half() -> f64 {
    0.5
}

fn air_density() -> f64 {
    1.2041
}
