//! Values of one swept option (`--fz`, `--kappa`, ...): a number, a comma list, or
//! `start:stop:count`, and the checks that go with each quantity.
//!
//! The parsers return `Result<_, String>` so that clap can use them as value parsers: clap
//! then reports `invalid value '<value>' for '--<option>': <reason>` and exits with 2.

use std::fmt;

/// Most points one `start:stop:count` may ask for (keeps a typo from eating the memory).
pub const MAX_COUNT: u64 = 1_000_000;

/// The values of one swept quantity, in the order written. Never empty; every value finite.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid(Vec<f64>);

impl Grid {
    /// A grid of one value.
    pub fn single(v: f64) -> Self {
        Grid(vec![v])
    }

    /// The values, in the order written.
    pub fn values(&self) -> &[f64] {
        &self.0
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Always false: a grid has at least one value.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for Grid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|v| v.to_string()).collect();
        f.write_str(&parts.join(","))
    }
}

/// Parse a grid: comma-separated items, each a number or `start:stop:count`.
///
/// `start:stop:count` gives `count` (>= 1) evenly spaced points from `start` to `stop`, both
/// included and exact; `count` 1 gives `start`. Interior points are rounded to the shortest
/// decimal within a few ulps of the exact spacing, so `-0.3:0.3:61` gives -0.29, 0.01, ...
/// rather than 0.010000000000000009.
pub fn parse_grid(text: &str) -> Result<Grid, String> {
    let text = text.trim();
    if text.is_empty() {
        return Err("empty value: expected a number, a comma list or start:stop:count".into());
    }
    let mut values = Vec::new();
    for item in text.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err("empty item in the comma list".into());
        }
        if item.contains(':') {
            values.extend(parse_range(item)?);
        } else {
            values.push(parse_number(item)?);
        }
        if values.len() as u64 > MAX_COUNT {
            return Err(format!("more than {MAX_COUNT} values"));
        }
    }
    Ok(Grid(values))
}

/// A grid of loads Fz, N: as [`parse_grid`], every value >= 0.
pub fn parse_load_grid(text: &str) -> Result<Grid, String> {
    let grid = parse_grid(text)?;
    if let Some(v) = grid.values().iter().find(|v| **v < 0.0) {
        return Err(format!(
            "the load must be >= 0 N (a wheel off the ground has 0), got {v}"
        ));
    }
    Ok(grid)
}

/// One finite number.
pub fn parse_finite(text: &str) -> Result<f64, String> {
    parse_number(text.trim())
}

/// One finite number >= 0 (road friction multiplier).
pub fn parse_non_negative(text: &str) -> Result<f64, String> {
    let v = parse_finite(text)?;
    if v < 0.0 {
        return Err(format!("must be >= 0, got {v}"));
    }
    Ok(v)
}

fn parse_number(item: &str) -> Result<f64, String> {
    match item.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("`{item}` is not a finite number")),
        Err(_) => Err(format!(
            "`{item}` is not a number (expected a number, a comma list or start:stop:count)"
        )),
    }
}

fn parse_range(item: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = item.split(':').map(str::trim).collect();
    let [start, stop, count] = parts[..] else {
        return Err(format!(
            "`{item}`: a range is start:stop:count (three fields), e.g. -0.3:0.3:61"
        ));
    };
    let start = parse_number(start).map_err(|e| format!("range start: {e}"))?;
    let stop = parse_number(stop).map_err(|e| format!("range stop: {e}"))?;
    let count: u64 = count.parse().map_err(|_| {
        format!("range count `{count}` is not a whole number (it is how many points, >= 1)")
    })?;
    if count == 0 {
        return Err(format!("`{item}`: the range count must be at least 1"));
    }
    if count > MAX_COUNT {
        return Err(format!(
            "`{item}`: the range count must be at most {MAX_COUNT}"
        ));
    }
    Ok(linspace(start, stop, count as usize))
}

/// `n` evenly spaced points from `start` to `stop`, both included exactly.
fn linspace(start: f64, stop: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![start];
    }
    let last = n - 1;
    let span = stop - start;
    // Rounding noise of the computation is a few ulps of the larger endpoint.
    let tol = 4.0 * f64::EPSILON * start.abs().max(stop.abs());
    (0..n)
        .map(|i| match i {
            0 => start,
            _ if i == last => stop,
            _ => tidy(start + span * (i as f64 / last as f64), tol),
        })
        .collect()
}

/// The shortest decimal within `tol` of `v` (`v` itself if none is shorter).
fn tidy(v: f64, tol: f64) -> f64 {
    for digits in 0..17 {
        if let Ok(w) = format!("{v:.digits$e}").parse::<f64>() {
            if (w - v).abs() <= tol {
                return w;
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vals(s: &str) -> Vec<f64> {
        parse_grid(s).unwrap().values().to_vec()
    }

    #[test]
    fn a_number() {
        assert_eq!(vals("4000"), [4000.0]);
        assert_eq!(vals(" -0.25 "), [-0.25]);
        assert_eq!(vals("1e-3"), [1e-3]);
    }

    #[test]
    fn a_comma_list_keeps_order() {
        assert_eq!(vals("3000,4000, 5000"), [3000.0, 4000.0, 5000.0]);
        assert_eq!(vals("0.1,-0.1"), [0.1, -0.1]);
    }

    #[test]
    fn a_range_has_exact_endpoints_and_count() {
        let v = vals("-0.3:0.3:61");
        assert_eq!(v.len(), 61);
        assert_eq!(v[0], -0.3);
        assert_eq!(v[60], 0.3);
        assert_eq!(v[30], 0.0);
        assert_eq!(v[31], 0.01);
        assert_eq!(v[29], -0.01);
        assert!(v.windows(2).all(|w| w[1] > w[0]));
        for (i, x) in v.iter().enumerate() {
            let exact = -0.3 + 0.01 * i as f64;
            assert!((x - exact).abs() < 1e-15, "{i}: {x}");
        }
        // Odd endpoints stay exact too.
        let v = vals("0.1:0.7:7");
        assert_eq!((v[0], v[6]), (0.1, 0.7));
        assert_eq!(v[1], 0.2);
        // Descending.
        assert_eq!(vals("1:0:3"), [1.0, 0.5, 0.0]);
        // Spacing that is not a short decimal is kept to full precision.
        let v = vals("0:1:4");
        assert!((v[1] - 1.0 / 3.0).abs() < 1e-15 && (v[2] - 2.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn count_one_gives_start() {
        assert_eq!(vals("2:5:1"), [2.0]);
        assert_eq!(vals("2:5:2"), [2.0, 5.0]);
    }

    #[test]
    fn ranges_and_numbers_mix_in_a_list() {
        assert_eq!(vals("0:1:3,5"), [0.0, 0.5, 1.0, 5.0]);
    }

    #[test]
    fn errors_say_what_is_wrong() {
        let err = |s: &str| parse_grid(s).unwrap_err();
        assert!(err("0:1:0").contains("at least 1"), "{}", err("0:1:0"));
        assert!(err("0:1:2.5").contains("whole number"));
        assert!(err("0:1:-3").contains("whole number"));
        assert!(err("abc").contains("not a number"));
        assert!(err("nan").contains("finite"));
        assert!(err("inf").contains("finite"));
        assert!(err("0:nan:3").contains("stop"));
        assert!(err("x:1:3").contains("start"));
        assert!(err("0:1").contains("start:stop:count"));
        assert!(err("0:1:2:3").contains("start:stop:count"));
        assert!(err("1,,2").contains("empty item"));
        assert!(err("").contains("empty"));
        assert!(err("0:1:2000000").contains("at most"));
    }

    #[test]
    fn load_must_not_be_negative() {
        assert_eq!(parse_load_grid("0,4000").unwrap().values(), [0.0, 4000.0]);
        assert!(parse_load_grid("-100:100:3").unwrap_err().contains(">= 0"));
    }

    #[test]
    fn scalars() {
        assert_eq!(parse_finite("-16.7"), Ok(-16.7));
        assert!(parse_finite("NaN").is_err());
        assert_eq!(parse_non_negative("0"), Ok(0.0));
        assert!(parse_non_negative("-0.5").unwrap_err().contains(">= 0"));
    }
}
