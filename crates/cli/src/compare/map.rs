//! `--map` entries: which column of B stands for a channel of A, and a unit conversion.
//!
//! Syntax of one entry: `A_NAME=B_NAME`, `A_NAME=B_NAME*FACTOR` or `A_NAME=B_NAME/DIVISOR`,
//! for example `x_m=X_pos`, `yaw_rate_radps=yaw_rate_degps*0.0174533`, `x_m=X_mm/1000`,
//! `y_m=Y_iso*-1`. The key `time` stands for the time column whatever it is called in A
//! (`time=t`, `time=t_ms/1000`). The factor is the text after the last `*` or `/` when that
//! text is a number, so B names holding `*` or `/` (`speed km/h`) still work.

use std::fmt;

/// A unit conversion applied to B's column: multiply or divide by a finite, non-zero number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    /// Multiply by this.
    Mul(f64),
    /// Divide by this.
    Div(f64),
}

impl Scale {
    /// No conversion.
    pub const ONE: Scale = Scale::Mul(1.0);

    /// Apply to a value.
    pub fn apply(self, v: f64) -> f64 {
        match self {
            Scale::Mul(f) => v * f,
            Scale::Div(d) => v / d,
        }
    }

    /// The multiplier it amounts to.
    pub fn factor(self) -> f64 {
        match self {
            Scale::Mul(f) => f,
            Scale::Div(d) => 1.0 / d,
        }
    }

    /// True when it changes nothing.
    pub fn is_one(self) -> bool {
        self.factor() == 1.0
    }

    /// As written after a column name: `""`, `"*FACTOR"` or `"/DIVISOR"`.
    pub fn suffix(self) -> String {
        match self {
            s if s.is_one() => String::new(),
            Scale::Mul(v) => format!("*{v}"),
            Scale::Div(v) => format!("/{v}"),
        }
    }
}

/// One `--map` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct MapEntry {
    /// Channel name in A, or `time` for the time column.
    pub a: String,
    /// Column name in B.
    pub b: String,
    /// Conversion from B's unit to A's.
    pub scale: Scale,
}

impl MapEntry {
    /// True when the entry maps the time column (key `time`, or A's time column's name).
    pub fn is_time(&self, a_time: &str) -> bool {
        self.a == "time" || self.a == a_time
    }
}

impl fmt::Display for MapEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}{}", self.a, self.b, self.scale.suffix())
    }
}

/// Parse one entry (clap value parser for `--map`, whose commas clap splits on).
pub fn parse_map_entry(s: &str) -> Result<MapEntry, String> {
    let Some((a, rhs)) = s.split_once('=') else {
        return Err(format!(
            "'{s}' is not A_NAME=B_NAME, A_NAME=B_NAME*FACTOR or A_NAME=B_NAME/DIVISOR"
        ));
    };
    let a = a.trim();
    if a.is_empty() {
        return Err(format!("'{s}': no channel name before '='"));
    }
    let (b, scale) = split_scale(rhs.trim())?;
    if b.is_empty() {
        return Err(format!("'{s}': no column name of B after '='"));
    }
    Ok(MapEntry {
        a: a.to_string(),
        b: b.to_string(),
        scale,
    })
}

/// Split `NAME*NUMBER` or `NAME/NUMBER` at the last operator followed by a number.
fn split_scale(rhs: &str) -> Result<(&str, Scale), String> {
    let Some(at) = rhs.rfind(['*', '/']) else {
        return Ok((rhs, Scale::ONE));
    };
    let number = rhs[at + 1..].trim();
    let Ok(v) = number.parse::<f64>() else {
        // Not a number: the operator is part of the name, unless nothing else could be.
        if rhs[at + 1..].trim().is_empty() {
            return Err(format!("'{rhs}': no number after '{}'", &rhs[at..at + 1]));
        }
        return Ok((rhs, Scale::ONE));
    };
    if !v.is_finite() || v == 0.0 {
        return Err(format!(
            "'{rhs}': the factor must be a finite non-zero number, not {number}"
        ));
    }
    let name = rhs[..at].trim();
    let scale = if rhs.as_bytes()[at] == b'*' {
        Scale::Mul(v)
    } else {
        Scale::Div(v)
    };
    Ok((name, scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(a: &str, b: &str, scale: Scale) -> MapEntry {
        MapEntry {
            a: a.into(),
            b: b.into(),
            scale,
        }
    }

    #[test]
    fn entries_parse() {
        assert_eq!(
            parse_map_entry("x_m=X_pos"),
            Ok(entry("x_m", "X_pos", Scale::ONE))
        );
        assert_eq!(
            parse_map_entry(" time = t "),
            Ok(entry("time", "t", Scale::ONE))
        );
        assert_eq!(
            parse_map_entry("yaw_rate_radps=yaw_rate_degps*0.0174533"),
            Ok(entry(
                "yaw_rate_radps",
                "yaw_rate_degps",
                Scale::Mul(0.0174533)
            ))
        );
        assert_eq!(
            parse_map_entry("x_m=X_mm/1000"),
            Ok(entry("x_m", "X_mm", Scale::Div(1000.0)))
        );
        assert_eq!(
            parse_map_entry("y_m=Y*-1"),
            Ok(entry("y_m", "Y", Scale::Mul(-1.0)))
        );
        assert_eq!(
            parse_map_entry("y_m=Y * 2e-3"),
            Ok(entry("y_m", "Y", Scale::Mul(2e-3)))
        );
        // Operators inside names.
        assert_eq!(
            parse_map_entry("vx_mps=speed km/h/3.6"),
            Ok(entry("vx_mps", "speed km/h", Scale::Div(3.6)))
        );
        assert_eq!(
            parse_map_entry("vx_mps=km/h"),
            Ok(entry("vx_mps", "km/h", Scale::ONE))
        );
        assert_eq!(parse_map_entry("a=b=c"), Ok(entry("a", "b=c", Scale::ONE)));
    }

    #[test]
    fn bad_entries_are_refused() {
        for bad in [
            "x_m",
            "=X",
            "x_m=",
            "x_m=X*",
            "x_m=X/0",
            "x_m=X*inf",
            "x_m=X*nan",
            "x=*2",
        ] {
            assert!(parse_map_entry(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn scales_apply_and_print() {
        assert_eq!(Scale::Div(1000.0).apply(2500.0), 2.5);
        assert_eq!(Scale::Mul(-1.0).apply(2.0), -2.0);
        assert!(Scale::ONE.is_one() && !Scale::Div(2.0).is_one());
        assert_eq!(
            parse_map_entry("x_m=X_mm/1000").unwrap().to_string(),
            "x_m=X_mm/1000"
        );
        assert_eq!(parse_map_entry("x_m=X").unwrap().to_string(), "x_m=X");
        assert!(entry("time", "t", Scale::ONE).is_time("time_s"));
        assert!(entry("time_s", "t", Scale::ONE).is_time("time_s"));
        assert!(!entry("x_m", "t", Scale::ONE).is_time("time_s"));
    }
}
