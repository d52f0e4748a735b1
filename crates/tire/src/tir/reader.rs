//! Reader of TYDEX / Adams tire property files (`.tir`).
//!
//! The format: `[SECTION]` headers, `KEY = value` lines, `$` comments (anywhere outside a
//! quoted string), `!` comments, quoted strings `'...'`, and tables (`{pen fz}` headers
//! followed by rows of numbers, as in `[SHAPE]`) which are skipped. Keys are case-insensitive
//! and stored in upper case. Values of keys with a dimension (radius, nominal load, stiffness,
//! pressure, ...) are converted to SI with the file's `[UNITS]` as they are read; every
//! other number is kept as written.

use std::path::Path;

use super::units::{dimension_of, UnitSystem};
use crate::TireError;

/// A value on the right of `=`.
#[derive(Clone, Debug, PartialEq)]
pub enum TirValue {
    /// A number; for dimensional keys already converted to SI.
    Number(f64),
    /// A quoted string (quotes removed) or an unquoted word that is not a number.
    Text(String),
}

/// One `KEY = value` line.
#[derive(Clone, Debug, PartialEq)]
pub struct TirEntry {
    /// Section the key is in, upper case, without brackets.
    pub section: String,
    /// Key, upper case.
    pub key: String,
    /// The parsed value.
    pub value: TirValue,
    /// The value as written (for error messages).
    pub raw: String,
    /// 1-based line number.
    pub line: usize,
}

/// A parsed property file: its entries in file order, and the name it is reported under.
#[derive(Clone, Debug)]
pub struct TirFile {
    name: String,
    entries: Vec<TirEntry>,
}

impl TirFile {
    /// Read and parse a file from disk.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, TireError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| TireError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        // Property files are ASCII; accept Latin-1 comments without failing.
        let text = String::from_utf8_lossy(&bytes);
        Self::parse(&text, &path.display().to_string())
    }

    /// Parse the text of a file; `name` is used in error messages.
    pub fn parse(text: &str, name: &str) -> Result<Self, TireError> {
        let mut units = UnitSystem::default();
        let mut section = String::new();
        let mut entries: Vec<TirEntry> = Vec::new();
        for (index, raw_line) in text.lines().enumerate() {
            let line_no = index + 1;
            let line = strip_comment(raw_line).trim();
            if line.is_empty() {
                continue;
            }
            let syntax = |reason: &str| TireError::Syntax {
                file: name.to_string(),
                line: line_no,
                reason: reason.to_string(),
                text: raw_line.trim_end().to_string(),
            };
            if let Some(rest) = line.strip_prefix('[') {
                let Some(header) = rest.strip_suffix(']') else {
                    return Err(syntax("section header without closing ']'"));
                };
                let header = header.trim();
                if header.is_empty() {
                    return Err(syntax("empty section name"));
                }
                section = header.to_ascii_uppercase();
                continue;
            }
            let Some((key, value)) = line.split_once('=') else {
                if is_table_row(line) {
                    continue;
                }
                return Err(syntax("expected KEY = value"));
            };
            let key = key.trim().to_ascii_uppercase();
            if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(syntax("a key is letters, digits and '_'"));
            }
            let raw = value.trim().to_string();
            let mut parsed = parse_value(&raw).map_err(syntax)?;
            if let Some(first) = entries
                .iter()
                .find(|e| e.section == section && e.key == key)
            {
                return Err(TireError::Duplicate {
                    file: name.to_string(),
                    line: line_no,
                    section,
                    key,
                    first_line: first.line,
                });
            }
            if section == "UNITS" {
                if let TirValue::Text(unit) = &parsed {
                    units.set(&key, unit).map_err(|e| TireError::UnknownUnit {
                        file: name.to_string(),
                        line: line_no,
                        key: key.clone(),
                        value: unit.clone(),
                        known: e.known,
                    })?;
                }
            } else if let (TirValue::Number(v), Some(d)) =
                (&mut parsed, dimension_of(&section, &key))
            {
                *v *= units.factor(d);
            }
            entries.push(TirEntry {
                section: section.clone(),
                key,
                value: parsed,
                raw,
                line: line_no,
            });
        }
        Ok(Self {
            name: name.to_string(),
            entries,
        })
    }

    /// The name the file is reported under (its path when read from disk).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// All entries in file order.
    pub fn entries(&self) -> &[TirEntry] {
        &self.entries
    }

    /// The entry for `key` (any case) in any section but `[UNITS]`, first occurrence.
    pub fn entry(&self, key: &str) -> Option<&TirEntry> {
        let key = key.to_ascii_uppercase();
        self.entries
            .iter()
            .find(|e| e.key == key && e.section != "UNITS")
    }

    /// The entry for `key` in `section` (both any case).
    pub fn entry_in(&self, section: &str, key: &str) -> Option<&TirEntry> {
        let key = key.to_ascii_uppercase();
        let section = section.to_ascii_uppercase();
        self.entries
            .iter()
            .find(|e| e.key == key && e.section == section)
    }

    /// A number, if the key is present; an error if it is present but not a number.
    pub fn number(&self, key: &str) -> Result<Option<f64>, TireError> {
        match self.entry(key) {
            None => Ok(None),
            Some(e) => self.as_number(e).map(Some),
        }
    }

    /// A number, or `default` when the key is absent (an error if present but not a number).
    pub fn number_or(&self, key: &str, default: f64) -> Result<f64, TireError> {
        Ok(self.number(key)?.unwrap_or(default))
    }

    /// A number that must be present: `section` and `model` go into the error message.
    pub fn require(&self, section: &str, key: &str, model: &str) -> Result<f64, TireError> {
        self.number(key)?.ok_or_else(|| TireError::Missing {
            file: self.name.clone(),
            section: section.to_string(),
            key: key.to_ascii_uppercase(),
            model: model.to_string(),
        })
    }

    /// A text value, if present (numbers are returned as written).
    pub fn text(&self, key: &str) -> Option<&str> {
        self.entry(key).map(|e| match &e.value {
            TirValue::Text(t) => t.as_str(),
            TirValue::Number(_) => e.raw.as_str(),
        })
    }

    /// The number held by an entry, or a [`TireError::BadNumber`] naming it.
    pub fn as_number(&self, e: &TirEntry) -> Result<f64, TireError> {
        match e.value {
            TirValue::Number(v) => Ok(v),
            TirValue::Text(_) => Err(TireError::BadNumber {
                file: self.name.clone(),
                line: e.line,
                section: e.section.clone(),
                key: e.key.clone(),
                value: e.raw.clone(),
            }),
        }
    }

    /// An error about the value of an entry, naming file, line, key and value.
    pub fn bad_value(&self, e: &TirEntry, reason: impl Into<String>) -> TireError {
        TireError::BadValue {
            file: self.name.clone(),
            line: e.line,
            section: e.section.clone(),
            key: e.key.clone(),
            value: e.raw.clone(),
            reason: reason.into(),
        }
    }
}

/// The line without its comment: `$` anywhere outside quotes, `!` likewise.
fn strip_comment(line: &str) -> &str {
    let mut in_quote = false;
    for (i, c) in line.char_indices() {
        match c {
            '\'' | '"' => in_quote = !in_quote,
            '$' | '!' if !in_quote => return &line[..i],
            _ => {}
        }
    }
    line
}

/// A line of a table section: a `{column names}` header or a row of numbers.
fn is_table_row(line: &str) -> bool {
    line.starts_with('{') || line.split_whitespace().all(|w| w.parse::<f64>().is_ok())
}

/// Parse the right-hand side of `KEY = value` (comment already removed).
fn parse_value(raw: &str) -> Result<TirValue, &'static str> {
    if raw.is_empty() {
        return Err("no value after '='");
    }
    let quote = raw.chars().next().filter(|c| *c == '\'' || *c == '"');
    if let Some(q) = quote {
        let inner = &raw[1..];
        let Some(end) = inner.find(q) else {
            return Err("quoted string without closing quote");
        };
        if !inner[end + 1..].trim().is_empty() {
            return Err("text after the closing quote");
        }
        return Ok(TirValue::Text(inner[..end].to_string()));
    }
    // Fortran-style exponents (1.0D+03) appear in some exports.
    let normalized = raw.replace(['D', 'd'], "e");
    match normalized.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(TirValue::Number(v)),
        Ok(_) => Err("the number is not finite"),
        Err(_) => Ok(TirValue::Text(raw.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "$ header comment\r\n\
[UNITS]\r\n\
LENGTH = 'mm' $ millimetres\r\n\
MASS = 'kg'\r\n\
[dimension]\r\n\
unloaded_radius = 300.0 ! trailing bang comment\r\n\
[SHAPE]\r\n\
{radial width}\r\n\
 1.0 0.0\r\n\
 0.9 1.0\r\n\
[MODEL]\r\n\
PROPERTY_FILE_FORMAT = 'PAC2002' $ quoted\r\n\
FITTYP = 1.0D+01\r\n\
[INERTIA]\r\n\
MASS = 9.3\r\n";

    #[test]
    fn parses_sections_comments_units_and_tables() {
        let f = TirFile::parse(SAMPLE, "sample.tir").unwrap();
        assert_eq!(f.number("UNLOADED_RADIUS").unwrap(), Some(0.3));
        assert_eq!(f.text("property_file_format"), Some("PAC2002"));
        assert_eq!(f.number("FITTYP").unwrap(), Some(10.0));
        // MASS: the [UNITS] one is a unit, the [INERTIA] one a mass.
        assert_eq!(f.number("MASS").unwrap(), Some(9.3));
        assert_eq!(
            f.entry_in("UNITS", "MASS").unwrap().value,
            TirValue::Text("kg".into())
        );
        assert_eq!(f.entry("UNLOADED_RADIUS").unwrap().line, 6);
    }

    #[test]
    fn text_where_a_number_is_needed_names_line_and_key() {
        let f = TirFile::parse("[VERTICAL]\nFNOMIN = 4e3x\n", "bad.tir").unwrap();
        let msg = f.number("FNOMIN").unwrap_err().to_string();
        assert_eq!(msg, "bad.tir:2: [VERTICAL] FNOMIN = 4e3x: not a number");
    }

    #[test]
    fn syntax_errors_name_the_line() {
        let e = TirFile::parse("[MODEL\n", "x.tir").unwrap_err().to_string();
        assert!(e.starts_with("x.tir:1:"), "{e}");
        let e = TirFile::parse("[A]\nKEY 1.0 word\n", "x.tir")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.tir:2:"), "{e}");
        let e = TirFile::parse("[A]\nKEY = 'open\n", "x.tir")
            .unwrap_err()
            .to_string();
        assert!(e.contains("closing quote"), "{e}");
    }

    #[test]
    fn duplicate_key_in_a_section_is_refused() {
        let e = TirFile::parse("[A]\nK = 1\nk = 2\n", "d.tir")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("d.tir:3") && e.contains("first at line 2"),
            "{e}"
        );
    }
}
