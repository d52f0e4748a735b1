//! The interface every tire model implements, and the plain data it takes and returns.
//!
//! Axes: ISO-W (ISO 8855 wheel axes at the contact point): x forward in the wheel plane,
//! y to the left, z up. Units: SI. Angles in radians.

use serde::{Deserialize, Serialize};

/// Which side of the vehicle a tire is on (TYRESIDE of a property file).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// Left side of the vehicle (seen from behind, driving forward).
    Left,
    /// Right side of the vehicle.
    Right,
}

/// How longitudinal and lateral slip interact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SlipMode {
    /// Each force from its own slip only (USE_MODE 3): Fx(kappa), Fy(alpha).
    Pure,
    /// Combined slip (USE_MODE 4): each slip reduces the other force.
    Combined,
}

/// The operating point of one tire: load, slips, camber, speed and road friction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TireInput {
    /// Normal load Fz, N (a wheel off the ground has 0 and makes no force).
    pub fz_n: f64,
    /// Longitudinal slip kappa, dimensionless: (Omega * R_e - V_cx) / |V_cx| (ISO, positive
    /// when driving).
    pub kappa: f64,
    /// Slip angle alpha, rad (ISO 8855 / ISO-W, seed eq. 3): tan(alpha) = V_cy / |V_cx|.
    /// A real tire's Fy opposes it: positive alpha gives negative Fy.
    pub alpha_rad: f64,
    /// Inclination (camber) angle gamma, rad, positive rotating the wheel about +x.
    pub gamma_rad: f64,
    /// Longitudinal speed of the wheel centre in the wheel plane V_cx, m/s. Used for the
    /// low-speed fade of offsets below VXLOW and for the speed terms of rolling resistance.
    pub vx_mps: f64,
    /// Road friction multiplier, dimensionless (1.0 = the road the file was measured on).
    /// Scales the peak forces the way LMUX / LMUY do.
    pub mu: f64,
}

impl Default for TireInput {
    fn default() -> Self {
        Self {
            fz_n: 0.0,
            kappa: 0.0,
            alpha_rad: 0.0,
            gamma_rad: 0.0,
            vx_mps: 16.7,
            mu: 1.0,
        }
    }
}

impl TireInput {
    /// The same operating point seen on the other side of the vehicle (y mirrored):
    /// slip angle and camber change sign.
    pub fn mirrored(&self) -> Self {
        Self {
            alpha_rad: -self.alpha_rad,
            gamma_rad: -self.gamma_rad,
            ..*self
        }
    }
}

/// Forces and moments of the road on the tire, at the contact point, in ISO-W axes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TireForces {
    /// Longitudinal force Fx, N.
    pub fx_n: f64,
    /// Lateral force Fy, N.
    pub fy_n: f64,
    /// Normal force Fz, N (the load that was given).
    pub fz_n: f64,
    /// Overturning moment Mx, N*m.
    pub mx_nm: f64,
    /// Rolling resistance moment My, N*m (negative when rolling forward).
    pub my_nm: f64,
    /// Self-aligning moment Mz, N*m.
    pub mz_nm: f64,
}

impl TireForces {
    /// All zero.
    pub const ZERO: Self = Self {
        fx_n: 0.0,
        fy_n: 0.0,
        fz_n: 0.0,
        mx_nm: 0.0,
        my_nm: 0.0,
        mz_nm: 0.0,
    };

    /// The same forces seen on the other side of the vehicle (y mirrored): Fy, Mx and Mz
    /// change sign.
    pub fn mirrored(&self) -> Self {
        Self {
            fy_n: -self.fy_n,
            mx_nm: -self.mx_nm,
            mz_nm: -self.mz_nm,
            ..*self
        }
    }

    /// True when every component is a finite number.
    pub fn is_finite(&self) -> bool {
        [
            self.fx_n, self.fy_n, self.fz_n, self.mx_nm, self.my_nm, self.mz_nm,
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

/// Slip stiffnesses at zero slip (the slope of the force at the point where the
/// Magic Formula's argument is zero: BCD in SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SlipStiffness {
    /// Longitudinal slip stiffness dFx/dkappa, N (per unit slip).
    pub longitudinal_n: f64,
    /// Cornering stiffness -dFy/dalpha, N/rad: the positive magnitude (in ISO-W axes Fy
    /// falls as alpha rises; MF files write it as a negative Kya).
    pub cornering_n_per_rad: f64,
}

/// Peak friction coefficients on the file's road at zero camber: D / Fz of pure slip.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeakFriction {
    /// Longitudinal peak friction coefficient, dimensionless.
    pub mu_x: f64,
    /// Lateral peak friction coefficient, dimensionless.
    pub mu_y: f64,
}

/// Relaxation lengths of the first-order transient slip model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RelaxationLengths {
    /// Longitudinal relaxation length sigma_kappa, m.
    pub longitudinal_m: f64,
    /// Lateral relaxation length sigma_alpha, m.
    pub lateral_m: f64,
}

/// What a model is and how it was set up, for `tire info` and reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TireDescription {
    /// Model name, e.g. "PAC89", "PAC2002", "MF 6.1".
    pub model: String,
    /// How combined slip is computed (e.g. "friction ellipse", "MF weighting functions").
    pub combined_slip: String,
    /// Side the coefficients were measured on.
    pub measured_side: Side,
    /// Side the tire is mounted on (mirrored when it differs from `measured_side`).
    pub mounted_side: Side,
    /// Slip mode used by [`TireModel::forces`].
    pub default_mode: SlipMode,
    /// Anything the user should know about how the file was read (defaults taken, ...).
    pub notes: Vec<String>,
}

/// A steady-state tire model: forces from load, slips, camber, speed and road friction.
///
/// Implementations evaluate without allocating and never return NaN or infinity for finite
/// inputs: a zero or negative load, or a zero road friction, gives zero force.
pub trait TireModel: Send + Sync {
    /// Forces and moments at an operating point, with the slip interaction asked for.
    fn evaluate(&self, input: &TireInput, mode: SlipMode) -> TireForces;

    /// The slip mode the property file asks for (USE_MODE), or combined when it is silent.
    fn default_mode(&self) -> SlipMode;

    /// Forces and moments with the file's slip mode.
    fn forces(&self, input: &TireInput) -> TireForces {
        self.evaluate(input, self.default_mode())
    }

    /// Nominal (rated) load Fz0, N (FNOMIN, scaled by LFZO).
    fn nominal_load_n(&self) -> f64;

    /// Free (unloaded) tire radius R0, m.
    fn unloaded_radius_m(&self) -> f64;

    /// Speed below which slip-independent offsets fade out and slips use a floored
    /// denominator (VXLOW), m/s.
    fn low_speed_threshold_mps(&self) -> f64;

    /// Vertical stiffness of the tire, N/m.
    fn vertical_stiffness_n_per_m(&self) -> f64;

    /// Effective rolling radius R_e at a load and wheel spin rate, m: V_x = Omega * R_e
    /// at free rolling.
    fn effective_rolling_radius_m(&self, fz_n: f64, omega_radps: f64) -> f64;

    /// Slip stiffnesses at a load, zero camber, on the file's road.
    fn slip_stiffness(&self, fz_n: f64) -> SlipStiffness;

    /// Peak friction coefficients at a load, zero camber, on the file's road.
    fn peak_friction(&self, fz_n: f64) -> PeakFriction;

    /// Relaxation lengths at a load and zero camber.
    fn relaxation_lengths(&self, fz_n: f64) -> RelaxationLengths;

    /// What the model is and how it was set up.
    fn describe(&self) -> TireDescription;
}
