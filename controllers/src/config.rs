//! Controller parameters: each controller declares its parameters ([`ParamSpec`]: key,
//! unit, default, valid range, one line of documentation); a TOML table (the file of
//! `--controller-config`) overrides any of them, and anything else is refused naming the key.

use thiserror::Error;

/// What kind of value a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    /// A finite number in `[min, max]`.
    Number {
        /// Default value.
        default: f64,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// A whole number in `[min, max]`.
    Integer {
        /// Default value.
        default: i64,
        /// Smallest accepted value.
        min: i64,
        /// Largest accepted value.
        max: i64,
    },
    /// `true` or `false`.
    Bool {
        /// Default value.
        default: bool,
    },
    /// One of a list of words.
    Choice {
        /// Default word.
        default: &'static str,
        /// The accepted words.
        options: &'static [&'static str],
    },
}

/// One parameter of a controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Key in the TOML table.
    pub key: &'static str,
    /// Unit ("-" for dimensionless, "" for words and flags).
    pub unit: &'static str,
    /// Kind, default and range.
    pub kind: ParamKind,
    /// What it does, in one line.
    pub doc: &'static str,
}

impl ParamSpec {
    /// A number parameter.
    pub const fn number(
        key: &'static str,
        unit: &'static str,
        default: f64,
        min: f64,
        max: f64,
        doc: &'static str,
    ) -> Self {
        Self {
            key,
            unit,
            kind: ParamKind::Number { default, min, max },
            doc,
        }
    }

    /// A whole-number parameter.
    pub const fn integer(
        key: &'static str,
        default: i64,
        min: i64,
        max: i64,
        doc: &'static str,
    ) -> Self {
        Self {
            key,
            unit: "-",
            kind: ParamKind::Integer { default, min, max },
            doc,
        }
    }

    /// A flag.
    pub const fn flag(key: &'static str, default: bool, doc: &'static str) -> Self {
        Self {
            key,
            unit: "",
            kind: ParamKind::Bool { default },
            doc,
        }
    }

    /// A choice among words.
    pub const fn choice(
        key: &'static str,
        default: &'static str,
        options: &'static [&'static str],
        doc: &'static str,
    ) -> Self {
        Self {
            key,
            unit: "",
            kind: ParamKind::Choice { default, options },
            doc,
        }
    }

    /// The default, as written in TOML.
    pub fn default_text(&self) -> String {
        match self.kind {
            ParamKind::Number { default, .. } => format!("{default}"),
            ParamKind::Integer { default, .. } => format!("{default}"),
            ParamKind::Bool { default } => format!("{default}"),
            ParamKind::Choice { default, .. } => format!("\"{default}\""),
        }
    }

    /// The valid range, in words.
    pub fn range_text(&self) -> String {
        match self.kind {
            ParamKind::Number { min, max, .. } => range_words(min, max),
            ParamKind::Integer { min, max, .. } => format!("{min} to {max}"),
            ParamKind::Bool { .. } => "true or false".into(),
            ParamKind::Choice { options, .. } => options
                .iter()
                .map(|o| format!("\"{o}\""))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }
}

fn range_words(min: f64, max: f64) -> String {
    match (min.is_finite(), max.is_finite()) {
        (true, true) => format!("{min} to {max}"),
        (true, false) => format!(">= {min}"),
        (false, true) => format!("<= {max}"),
        (false, false) => "any finite number".into(),
    }
}

/// A parameter value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A number (also whole numbers).
    Number(f64),
    /// A flag.
    Bool(bool),
    /// A word.
    Word(String),
}

/// Why a controller could not be built.
#[derive(Debug, Error, PartialEq)]
pub enum ConfigError {
    /// No controller of that name.
    #[error("unknown controller '{name}'; the controllers are: {known}")]
    UnknownController {
        /// The name asked for.
        name: String,
        /// The valid names, comma separated.
        known: String,
    },
    /// A key the controller does not take.
    #[error("unknown key '{key}': controller '{controller}' takes {known}")]
    UnknownKey {
        /// Controller name.
        controller: String,
        /// The key.
        key: String,
        /// The keys it takes, comma separated.
        known: String,
    },
    /// A value of the wrong kind, out of range or not finite.
    #[error("{key} = {value}: {why}")]
    Invalid {
        /// The key.
        key: String,
        /// The value as written.
        value: String,
        /// What is allowed.
        why: String,
    },
    /// `controller = "NAME"` names another controller.
    #[error("controller = \"{written}\" does not match the controller chosen, '{chosen}'")]
    Mismatch {
        /// The name in the table.
        written: String,
        /// The controller chosen.
        chosen: String,
    },
    /// A controller from a file (an FMU) that cannot be loaded or fed.
    #[error("controller '{controller}': {why}")]
    Load {
        /// Controller name (`fmu:PATH`).
        controller: String,
        /// Why.
        why: String,
    },
    /// The vehicle cannot carry this controller (e.g. no actuator to allocate to).
    #[error("controller '{controller}' cannot drive this vehicle: {why}")]
    Vehicle {
        /// Controller name.
        controller: String,
        /// Why.
        why: String,
    },
}

/// The parameters of one controller, read and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    values: Vec<(&'static str, Value)>,
}

impl Params {
    /// The defaults of `specs`, overridden by `table`; every key of `table` must be in
    /// `specs` (or be `controller`, which must equal `controller`).
    pub fn read(
        controller: &str,
        specs: &[ParamSpec],
        table: &toml::Table,
    ) -> Result<Self, ConfigError> {
        for (key, value) in table {
            if key == "controller" {
                let written = value
                    .as_str()
                    .map_or_else(|| value.to_string(), String::from);
                if written != controller {
                    return Err(ConfigError::Mismatch {
                        written,
                        chosen: controller.into(),
                    });
                }
            } else if !specs.iter().any(|s| s.key == key) {
                let known = if specs.is_empty() {
                    "no parameters".to_string()
                } else {
                    specs.iter().map(|s| s.key).collect::<Vec<_>>().join(", ")
                };
                return Err(ConfigError::UnknownKey {
                    controller: controller.into(),
                    key: key.clone(),
                    known,
                });
            }
        }
        let mut values = Vec::with_capacity(specs.len());
        for spec in specs {
            let value = match table.get(spec.key) {
                None => default_value(spec),
                Some(v) => check(spec, v)?,
            };
            values.push((spec.key, value));
        }
        Ok(Self { values })
    }

    fn get(&self, key: &str) -> &Value {
        self.values
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v)
            .unwrap_or_else(|| panic!("parameter {key} is not declared"))
    }

    /// A number (or whole number) parameter. Panics if `key` is not declared as one: a
    /// programming error of the controller, not a user error.
    pub fn number(&self, key: &str) -> f64 {
        match self.get(key) {
            Value::Number(v) => *v,
            v => panic!("parameter {key} is not a number: {v:?}"),
        }
    }

    /// A whole-number parameter (see [`Params::number`]).
    pub fn integer(&self, key: &str) -> usize {
        self.number(key) as usize
    }

    /// A flag parameter (see [`Params::number`]).
    pub fn flag(&self, key: &str) -> bool {
        match self.get(key) {
            Value::Bool(v) => *v,
            v => panic!("parameter {key} is not a flag: {v:?}"),
        }
    }

    /// A word parameter (see [`Params::number`]).
    pub fn word(&self, key: &str) -> &str {
        match self.get(key) {
            Value::Word(v) => v,
            v => panic!("parameter {key} is not a word: {v:?}"),
        }
    }
}

fn default_value(spec: &ParamSpec) -> Value {
    match spec.kind {
        ParamKind::Number { default, .. } => Value::Number(default),
        ParamKind::Integer { default, .. } => Value::Number(default as f64),
        ParamKind::Bool { default } => Value::Bool(default),
        ParamKind::Choice { default, .. } => Value::Word(default.into()),
    }
}

fn check(spec: &ParamSpec, v: &toml::Value) -> Result<Value, ConfigError> {
    let invalid = |why: String| ConfigError::Invalid {
        key: spec.key.into(),
        value: v.to_string(),
        why,
    };
    let unit = if spec.unit.is_empty() || spec.unit == "-" {
        String::new()
    } else {
        format!(" {}", spec.unit)
    };
    match spec.kind {
        ParamKind::Number { min, max, .. } => {
            let x = match v {
                toml::Value::Float(x) => *x,
                toml::Value::Integer(i) => *i as f64,
                _ => return Err(invalid(format!("expected a number{unit}"))),
            };
            if !x.is_finite() {
                return Err(invalid(format!(
                    "not a finite number (allowed: {}{unit})",
                    spec.range_text()
                )));
            }
            if x < min || x > max {
                return Err(invalid(format!(
                    "out of range (allowed: {}{unit})",
                    spec.range_text()
                )));
            }
            Ok(Value::Number(x))
        }
        ParamKind::Integer { min, max, .. } => match v {
            toml::Value::Integer(i) if (min..=max).contains(i) => Ok(Value::Number(*i as f64)),
            toml::Value::Integer(_) => Err(invalid(format!(
                "out of range (allowed: {})",
                spec.range_text()
            ))),
            _ => Err(invalid(format!(
                "expected a whole number ({})",
                spec.range_text()
            ))),
        },
        ParamKind::Bool { .. } => match v {
            toml::Value::Boolean(b) => Ok(Value::Bool(*b)),
            _ => Err(invalid("expected true or false".into())),
        },
        ParamKind::Choice { options, .. } => match v.as_str() {
            Some(w) if options.contains(&w) => Ok(Value::Word(w.into())),
            _ => Err(invalid(format!("expected one of {}", spec.range_text()))),
        },
    }
}

/// The parameter table of `specs` as Markdown (key, unit, default, range, meaning), for
/// `--list` style help and the README.
pub fn markdown_table(specs: &[ParamSpec]) -> String {
    let mut s = String::from("| key | unit | default | range | meaning |\n|---|---|---|---|---|\n");
    for p in specs {
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            p.key,
            p.unit,
            p.default_text(),
            p.range_text(),
            p.doc.replace('|', "\\|")
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPECS: [ParamSpec; 4] = [
        ParamSpec::number("kp", "N*m/(rad/s)", 100.0, 0.0, f64::INFINITY, "gain"),
        ParamSpec::integer("horizon", 20, 2, 200, "steps"),
        ParamSpec::flag("on", true, "flag"),
        ParamSpec::choice("mode", "auto", &["auto", "brakes"], "mode"),
    ];

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn defaults_and_overrides() {
        let p = Params::read("x", &SPECS, &table("")).unwrap();
        assert_eq!(
            (p.number("kp"), p.integer("horizon"), p.flag("on")),
            (100.0, 20, true)
        );
        let p = Params::read(
            "x",
            &SPECS,
            &table("controller = 'x'\nkp = 5\nhorizon = 40\non = false\nmode = 'brakes'"),
        )
        .unwrap();
        assert_eq!((p.number("kp"), p.integer("horizon")), (5.0, 40));
        assert_eq!((p.flag("on"), p.word("mode")), (false, "brakes"));
    }

    #[test]
    fn bad_values_name_the_key() {
        for (text, key) in [
            ("kq = 1", "kq"),
            ("kp = -1.0", "kp"),
            ("kp = nan", "kp"),
            ("kp = 'big'", "kp"),
            ("horizon = 1", "horizon"),
            ("horizon = 2.5", "horizon"),
            ("on = 1", "on"),
            ("mode = 'motors'", "mode"),
        ] {
            let e = Params::read("x", &SPECS, &table(text)).unwrap_err();
            assert!(e.to_string().contains(key), "{text}: {e}");
        }
        let e = Params::read("x", &SPECS, &table("controller = 'y'")).unwrap_err();
        assert!(matches!(e, ConfigError::Mismatch { .. }), "{e}");
    }
}
