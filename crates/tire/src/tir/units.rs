//! The `[UNITS]` section of a property file and the conversion of dimensional keys to SI.
//!
//! TYDEX / Adams property files state the units of their dimensional quantities (radius,
//! nominal load, stiffness, pressure, ...) in `[UNITS]`. Magic Formula coefficients proper
//! (PCX1, PKY1, ...) are dimensionless and are never converted. PAC89 coefficients (A0..C17)
//! have fixed units of their own (kN, deg, %) that the PAC89 model converts itself.

/// Exponents of the base quantities a key is measured in, e.g. stiffness = force / length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Dimension {
    length: i32,
    force: i32,
    angle: i32,
    mass: i32,
    time: i32,
    pressure: i32,
}

const fn dim(length: i32, force: i32, angle: i32, mass: i32, time: i32) -> Dimension {
    Dimension {
        length,
        force,
        angle,
        mass,
        time,
        pressure: 0,
    }
}

const LENGTH: Dimension = dim(1, 0, 0, 0, 0);
const SPEED: Dimension = dim(1, 0, 0, 0, -1);
const FORCE: Dimension = dim(0, 1, 0, 0, 0);
const STIFFNESS: Dimension = dim(-1, 1, 0, 0, 0);
const DAMPING: Dimension = dim(-1, 1, 0, 0, 1);
const TORSION_STIFFNESS: Dimension = dim(1, 1, -1, 0, 0);
const ANGLE: Dimension = dim(0, 0, 1, 0, 0);
const MASS: Dimension = dim(0, 0, 0, 1, 0);
const INERTIA: Dimension = dim(2, 0, 0, 1, 0);
const TIME: Dimension = dim(0, 0, 0, 0, 1);
const FREQUENCY: Dimension = dim(0, 0, 0, 0, -1);
const ACCELERATION: Dimension = dim(1, 0, 0, 0, -2);
const PRESSURE: Dimension = Dimension {
    length: 0,
    force: 0,
    angle: 0,
    mass: 0,
    time: 0,
    pressure: 1,
};

/// The dimension of a key of a property file, if it has one (upper-case key).
pub(crate) fn dimension_of(section: &str, key: &str) -> Option<Dimension> {
    // MASS in [UNITS] is a unit name, not a mass.
    if section == "UNITS" {
        return None;
    }
    Some(match key {
        "UNLOADED_RADIUS" | "WIDTH" | "RIM_RADIUS" | "RIM_WIDTH" | "BOTTOMING_RADIUS"
        | "BOTTOM_OFFST" | "ROAD_INCREMENT" | "ELLIPS_MAX_STEP" => LENGTH,
        "LONGVL" | "VXLOW" => SPEED,
        "FNOMIN" | "FZMIN" | "FZMAX" => FORCE,
        "VERTICAL_STIFFNESS"
        | "LONGITUDINAL_STIFFNESS"
        | "LATERAL_STIFFNESS"
        | "BOTTOM_STIFF"
        | "DYNAMIC_STIFFNESS" => STIFFNESS,
        "VERTICAL_DAMPING" | "DYNAMIC_DAMPING" => DAMPING,
        "YAW_STIFFNESS" => TORSION_STIFFNESS,
        "INFLPRES" | "NOMPRES" | "PRESMIN" | "PRESMAX" | "IP" | "IP_NOM" => PRESSURE,
        "ALPMIN" | "ALPMAX" | "CAMMIN" | "CAMMAX" => ANGLE,
        "MASS" | "BELT_MASS" | "MBELT" => MASS,
        "IXX" | "IYY" | "BELT_IXX" | "BELT_IYY" => INERTIA,
        "TIME_SWITCH_INTEG" | "HMAX_LOCAL" => TIME,
        "FREQ_LONG" | "FREQ_LAT" | "FREQ_YAW" | "FREQ_WINDUP" => FREQUENCY,
        "GRAVITY" => ACCELERATION,
        _ => return None,
    })
}

/// One base quantity of `[UNITS]`: its key and the unit names understood, with their SI factor.
struct Quantity {
    key: &'static str,
    units: &'static [(&'static str, f64)],
}

const QUANTITIES: [Quantity; 6] = [
    Quantity {
        key: "LENGTH",
        units: &[
            ("meter", 1.0),
            ("meters", 1.0),
            ("metre", 1.0),
            ("m", 1.0),
            ("millimeter", 1e-3),
            ("mm", 1e-3),
            ("centimeter", 1e-2),
            ("cm", 1e-2),
            ("kilometer", 1e3),
            ("km", 1e3),
            ("inch", 0.0254),
            ("in", 0.0254),
            ("foot", 0.3048),
            ("ft", 0.3048),
        ],
    },
    Quantity {
        key: "FORCE",
        units: &[
            ("newton", 1.0),
            ("n", 1.0),
            ("kilonewton", 1e3),
            ("kn", 1e3),
            ("pound_force", 4.448_221_615_260_5),
            ("lbf", 4.448_221_615_260_5),
            ("kilogram_force", 9.806_65),
            ("kgf", 9.806_65),
            ("ounce_force", 0.278_013_850_953_78),
        ],
    },
    Quantity {
        key: "ANGLE",
        units: &[
            ("radian", 1.0),
            ("radians", 1.0),
            ("rad", 1.0),
            ("degree", std::f64::consts::PI / 180.0),
            ("degrees", std::f64::consts::PI / 180.0),
            ("deg", std::f64::consts::PI / 180.0),
        ],
    },
    Quantity {
        key: "MASS",
        units: &[
            ("kg", 1.0),
            ("kilogram", 1.0),
            ("gram", 1e-3),
            ("g", 1e-3),
            ("tonne", 1e3),
            ("megagram", 1e3),
            ("pound_mass", 0.453_592_37),
            ("lbm", 0.453_592_37),
            ("slug", 14.593_902_94),
            ("kpound_mass", 453.592_37),
        ],
    },
    Quantity {
        key: "TIME",
        units: &[
            ("second", 1.0),
            ("seconds", 1.0),
            ("sec", 1.0),
            ("s", 1.0),
            ("millisecond", 1e-3),
            ("ms", 1e-3),
            ("minute", 60.0),
            ("min", 60.0),
            ("hour", 3600.0),
        ],
    },
    Quantity {
        key: "PRESSURE",
        units: &[
            ("pascal", 1.0),
            ("pa", 1.0),
            ("kilopascal", 1e3),
            ("kpa", 1e3),
            ("megapascal", 1e6),
            ("mpa", 1e6),
            ("bar", 1e5),
            ("psi", 6_894.757_293_168),
        ],
    },
];

/// SI factors of the base quantities of one file (1.0 where `[UNITS]` is silent: SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct UnitSystem {
    length: f64,
    force: f64,
    angle: f64,
    mass: f64,
    time: f64,
    /// Explicit PRESSURE unit; when absent, pressure is force / length^2.
    pressure: Option<f64>,
}

impl Default for UnitSystem {
    fn default() -> Self {
        Self {
            length: 1.0,
            force: 1.0,
            angle: 1.0,
            mass: 1.0,
            time: 1.0,
            pressure: None,
        }
    }
}

/// Why a `[UNITS]` entry was refused: the list of units that would have been understood.
pub(crate) struct UnknownUnit {
    pub(crate) known: String,
}

impl UnitSystem {
    /// Record the unit of one `[UNITS]` key. Keys that are not base quantities are ignored.
    pub(crate) fn set(&mut self, key: &str, unit: &str) -> Result<(), UnknownUnit> {
        let Some(quantity) = QUANTITIES.iter().find(|q| q.key == key) else {
            return Ok(());
        };
        let wanted = unit.trim().to_ascii_lowercase();
        let Some(&(_, factor)) = quantity.units.iter().find(|(name, _)| *name == wanted) else {
            let known: Vec<&str> = quantity.units.iter().map(|(n, _)| *n).collect();
            return Err(UnknownUnit {
                known: known.join(", "),
            });
        };
        match key {
            "LENGTH" => self.length = factor,
            "FORCE" => self.force = factor,
            "ANGLE" => self.angle = factor,
            "MASS" => self.mass = factor,
            "TIME" => self.time = factor,
            _ => self.pressure = Some(factor),
        }
        Ok(())
    }

    /// Factor that turns a value of this dimension, in the file's units, into SI.
    pub(crate) fn factor(&self, d: Dimension) -> f64 {
        let pressure = self
            .pressure
            .unwrap_or(self.force / (self.length * self.length));
        self.length.powi(d.length)
            * self.force.powi(d.force)
            * self.angle.powi(d.angle)
            * self.mass.powi(d.mass)
            * self.time.powi(d.time)
            * pressure.powi(d.pressure)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn millimetre_and_kilonewton_stiffness() {
        let mut u = UnitSystem::default();
        assert!(u.set("LENGTH", "'mm'".trim_matches('\'')).is_ok());
        assert!(u.set("FORCE", "kN").is_ok());
        // 200 kN/mm = 2e8 N/m
        let f = u.factor(dimension_of("VERTICAL", "VERTICAL_STIFFNESS").unwrap());
        assert!((200.0 * f - 2e8).abs() < 1e-3);
        // pressure derived from force / length^2: 1 kN/mm^2 = 1e9 Pa
        let p = u.factor(dimension_of("OPERATING_CONDITIONS", "INFLPRES").unwrap());
        assert!((p - 1e9).abs() < 1e-3);
    }

    #[test]
    fn unknown_unit_lists_known_ones() {
        let mut u = UnitSystem::default();
        let err = u.set("ANGLE", "grad").err().unwrap();
        assert!(err.known.contains("degree"));
    }

    #[test]
    fn mass_in_units_is_not_a_mass() {
        assert!(dimension_of("UNITS", "MASS").is_none());
        assert!(dimension_of("INERTIA", "MASS").is_some());
    }
}
