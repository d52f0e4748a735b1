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
    /// Camber change of a front wheel per metre of its bump travel, rad/m (camber positive
    /// with the wheel's top outward, bump positive compressing the spring: a double wishbone
    /// or strut gains negative camber in bump, so typically -0.1 to -0.6 rad/m; 0, the
    /// default). This is CommonRoad's `D_f` as it stands. The travel is the plant's per-wheel
    /// travel (module doc of `plant`): body roll and pitch at the wheel less the tire's
    /// deflection. Camber relative to the road is `camber_per_roll * phi` plus this term.
    #[serde(default)]
    pub camber_per_bump_front_rad_per_m: f64,
    /// Camber change of a rear wheel per metre of bump, rad/m (as the front's; CommonRoad's
    /// `D_r`).
    #[serde(default)]
    pub camber_per_bump_rear_rad_per_m: f64,
    /// Quadratic camber change of a front wheel per square metre of bump, rad/m^2 (camber
    /// top outward; CommonRoad's `E_f` with its sign changed, since its travel is positive
    /// in rebound; default 0).
    #[serde(default)]
    pub camber_per_bump2_front_rad_per_m2: f64,
    /// Quadratic camber change of a rear wheel, rad/m^2 (as the front's; minus CommonRoad's
    /// `E_r`).
    #[serde(default)]
    pub camber_per_bump2_rear_rad_per_m2: f64,
    /// Bump steer of the front wheels: toe-in per metre of a wheel's bump travel, rad/m
    /// (positive: the wheel's front turns toward the car's centreline as it rises; typical
    /// road cars within +-0.05 rad/m; default 0). In body roll the outer wheel rises and
    /// the inner one falls, so toe-in in bump steers an axle into the turn, like positive
    /// roll steer: oversteer at the front (front axles are set to toe-out in bump),
    /// understeer at the rear.
    #[serde(default)]
    pub bump_steer_front_rad_per_m: f64,
    /// Bump steer of the rear wheels: toe-in per metre of bump, rad/m (as the front's).
    #[serde(default)]
    pub bump_steer_rear_rad_per_m: f64,
    /// Lateral-force compliance steer of the front wheels: road-wheel angle per newton of
    /// the wheel's own lateral force, rad/N (ISO 8855 signs: negative turns a wheel away
    /// from the force it carries, understeer at the front; typical -0.2 to -0.05 deg/kN,
    /// i.e. -3.5e-6 to -0.9e-6 rad/N; default 0). Needs `tires.slip_dynamics =
    /// "relaxation"`: the force is the tire's slip state's, so the steer follows it with the
    /// tire's lag and without an algebraic loop.
    #[serde(default)]
    pub compliance_steer_front_rad_per_n: f64,
    /// Compliance steer of the rear wheels, rad/N (ISO signs as the front's: positive turns
    /// a rear wheel toward its force, with the front wheels: understeer).
    #[serde(default)]
    pub compliance_steer_rear_rad_per_n: f64,
    /// Lateral compliance of a front wheel's suspension (bushes, links) in series with its
    /// tire, m/N (typical 2e-6 to 1e-5; default 0). The contact patch's base moves with the
    /// force, which lengthens the tire's lateral relaxation length by `C_alpha * value`
    /// (cornering stiffness at the running load; Pacejka, Tire and Vehicle Dynamics, 3rd ed.,
    /// sec. 7.2): the lag the compliance adds. Needs `tires.slip_dynamics = "relaxation"`.
    #[serde(default)]
    pub lateral_compliance_front_m_per_n: f64,
    /// Lateral compliance of a rear wheel's suspension, m/N (as the front's).
    #[serde(default)]
    pub lateral_compliance_rear_m_per_n: f64,
}

impl SuspensionParams {
    /// The same suspension without kinematics or compliance: every camber, steer and
    /// compliance coefficient zero (roll and pitch stiffness, damping and centres kept).
    pub fn without_kinematics(&self) -> Self {
        Self {
            camber_per_roll_front: 0.0,
            camber_per_roll_rear: 0.0,
            roll_steer_front: 0.0,
            roll_steer_rear: 0.0,
            camber_per_bump_front_rad_per_m: 0.0,
            camber_per_bump_rear_rad_per_m: 0.0,
            camber_per_bump2_front_rad_per_m2: 0.0,
            camber_per_bump2_rear_rad_per_m2: 0.0,
            bump_steer_front_rad_per_m: 0.0,
            bump_steer_rear_rad_per_m: 0.0,
            compliance_steer_front_rad_per_n: 0.0,
            compliance_steer_rear_rad_per_n: 0.0,
            lateral_compliance_front_m_per_n: 0.0,
            lateral_compliance_rear_m_per_n: 0.0,
            ..self.clone()
        }
    }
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
