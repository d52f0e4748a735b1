//! What `compare` reports, and its three renderings: an aligned table, CSV and JSON.

use std::io::Write;

use serde::Serialize;

/// One of the two traces.
#[derive(Clone, Debug, Serialize)]
pub struct TraceInfo {
    /// The file as given.
    pub file: String,
    /// Name of its time column.
    pub time_column: String,
    /// Factor applied to its time column to get seconds (from `--map time=...`).
    pub time_factor: f64,
    /// `""`, or the conversion as written (`/1000`), for the table.
    #[serde(skip)]
    pub time_suffix: String,
    /// Number of samples (rows).
    pub samples: usize,
    /// First time, s.
    pub t_start_s: f64,
    /// Last time, s.
    pub t_end_s: f64,
}

/// The samples compared: A's samples inside B's time range and the window.
#[derive(Clone, Debug, Serialize)]
pub struct Compared {
    /// How many.
    pub samples: usize,
    /// Time of the first, s.
    pub t_start_s: f64,
    /// Time of the last, s.
    pub t_end_s: f64,
}

/// The figures of one channel. Differences are B - A, in A's units.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelReport {
    /// Channel name (A's).
    pub channel: String,
    /// Samples compared.
    pub n: usize,
    /// Squared correlation (the seed paper's eq. 8); `None` (n/a, null) for a constant channel.
    pub r2: Option<f64>,
    /// RMS of B - A.
    pub rms_diff: f64,
    /// Largest |B - A|.
    pub max_abs_diff: f64,
    /// Time of the first sample with the largest |B - A|, s.
    pub max_abs_diff_time_s: f64,
    /// Mean of A over the compared samples.
    pub mean_a: f64,
    /// Mean of B (converted, interpolated) over the compared samples.
    pub mean_b: f64,
    /// B's column compared with it.
    pub b_column: String,
    /// Factor applied to B's column (from `--map`).
    pub b_factor: f64,
    /// B's column with its conversion as written (`X_mm/1000`), for the table.
    #[serde(skip)]
    pub b_expr: String,
}

/// Everything `compare` reports (also its JSON shape).
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The reference trace, whose sample times are compared.
    pub a: TraceInfo,
    /// The trace interpolated at A's times.
    pub b: TraceInfo,
    /// `--from`, s.
    pub from_s: Option<f64>,
    /// `--to`, s.
    pub to_s: Option<f64>,
    /// The samples compared.
    pub compared: Compared,
    /// One entry per channel compared.
    pub channels: Vec<ChannelReport>,
    /// A's channels without a counterpart in B (not compared).
    pub only_in_a: Vec<String>,
    /// B's columns without a counterpart in A (not compared).
    pub only_in_b: Vec<String>,
}

/// The header row of `--csv`.
pub const CSV_HEADER: [&str; 10] = [
    "channel",
    "n",
    "r2",
    "rms_diff",
    "max_abs_diff",
    "max_abs_diff_time_s",
    "mean_a",
    "mean_b",
    "b_column",
    "b_factor",
];

impl Report {
    /// Pretty JSON, full precision, then a newline.
    pub fn write_json(&self, out: &mut dyn Write) -> anyhow::Result<()> {
        serde_json::to_writer_pretty(&mut *out, self)?;
        writeln!(out)?;
        Ok(())
    }

    /// The table as CSV (header [`CSV_HEADER`]), full precision (the shortest text that reads
    /// back to the same f64), `n/a` for an undefined r^2.
    pub fn write_csv(&self, out: &mut dyn Write) -> anyhow::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(CSV_HEADER)?;
        for c in &self.channels {
            w.serialize((
                &c.channel,
                c.n,
                R2Cell(c.r2),
                c.rms_diff,
                c.max_abs_diff,
                c.max_abs_diff_time_s,
                c.mean_a,
                c.mean_b,
                &c.b_column,
                c.b_factor,
            ))?;
        }
        w.flush()?;
        Ok(())
    }

    /// A readable table: the two traces, the samples compared, one row per channel.
    pub fn write_table(&self, out: &mut dyn Write) -> anyhow::Result<()> {
        let trace = |label: &str, t: &TraceInfo| {
            format!(
                "{label}: {}: {} samples, t {} .. {} s (time column '{}'{})",
                t.file,
                t.samples,
                fmt_g(t.t_start_s),
                fmt_g(t.t_end_s),
                t.time_column,
                t.time_suffix
            )
        };
        writeln!(out, "{}", trace("A", &self.a))?;
        writeln!(out, "{}", trace("B", &self.b))?;
        let window = match (self.from_s, self.to_s) {
            (None, None) => String::new(),
            (f, t) => format!(
                ", window {} .. {} s",
                f.map_or("-".into(), fmt_g),
                t.map_or("-".into(), fmt_g)
            ),
        };
        writeln!(
            out,
            "compared: {} of A's samples, t {} .. {} s{window}; B interpolated linearly; \
             differences B - A in A's units",
            self.compared.samples,
            fmt_g(self.compared.t_start_s),
            fmt_g(self.compared.t_end_s),
        )?;
        writeln!(out)?;
        let header = [
            "channel",
            "n",
            "r^2",
            "RMS diff",
            "max |diff|",
            "at t [s]",
            "mean A",
            "mean B",
            "B column",
        ];
        let rows: Vec<[String; 9]> = self
            .channels
            .iter()
            .map(|c| {
                [
                    c.channel.clone(),
                    c.n.to_string(),
                    c.r2.map_or("n/a".into(), |v| format!("{v:.9}")),
                    fmt_g(c.rms_diff),
                    fmt_g(c.max_abs_diff),
                    fmt_g(c.max_abs_diff_time_s),
                    fmt_g(c.mean_a),
                    fmt_g(c.mean_b),
                    c.b_expr.clone(),
                ]
            })
            .collect();
        let mut width = header.map(str::len);
        for row in &rows {
            for (w, cell) in width.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        let line = |cells: &[&str]| {
            let mut s = String::new();
            for (i, (cell, w)) in cells.iter().zip(width).enumerate() {
                if i > 0 {
                    s.push_str("  ");
                }
                // Names left-aligned, numbers right-aligned.
                if i == 0 || i == cells.len() - 1 {
                    s.push_str(&format!("{cell:<w$}"));
                } else {
                    s.push_str(&format!("{cell:>w$}"));
                }
            }
            s.trim_end().to_string()
        };
        writeln!(out, "{}", line(&header))?;
        for row in &rows {
            let cells: Vec<&str> = row.iter().map(String::as_str).collect();
            writeln!(out, "{}", line(&cells))?;
        }
        if !self.only_in_a.is_empty() || !self.only_in_b.is_empty() {
            writeln!(out)?;
            let list = |v: &[String]| {
                if v.is_empty() {
                    "-".to_string()
                } else {
                    v.join(", ")
                }
            };
            writeln!(
                out,
                "not compared (no counterpart; pair with --map A_NAME=B_NAME): only in A: {}; \
                 only in B: {}",
                list(&self.only_in_a),
                list(&self.only_in_b)
            )?;
        }
        Ok(())
    }
}

/// r^2 in a CSV cell: the number, or `n/a` when undefined.
struct R2Cell(Option<f64>);

impl Serialize for R2Cell {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            Some(v) => s.serialize_f64(v),
            None => s.serialize_str("n/a"),
        }
    }
}

/// A number with 6 significant digits, like C's `%g`: fixed notation for magnitudes from
/// 1e-4 to below 1e6, else scientific; trailing zeros dropped.
pub fn fmt_g(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return v.to_string();
    }
    let exp = v.abs().log10().floor() as i32;
    if (-4..6).contains(&exp) {
        let decimals = (5 - exp).max(0) as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    } else {
        let s = format!("{v:.5e}");
        match s.split_once('e') {
            Some((mantissa, e)) => format!("{}e{e}", trim_zeros(mantissa)),
            None => s,
        }
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_like_percent_g() {
        assert_eq!(fmt_g(0.0), "0");
        assert_eq!(fmt_g(-0.0), "0");
        assert_eq!(fmt_g(1.0), "1");
        assert_eq!(fmt_g(5.0), "5");
        assert_eq!(fmt_g(0.001), "0.001");
        assert_eq!(fmt_g(-4.56789012), "-4.56789");
        assert_eq!(fmt_g(123456.7), "123457");
        assert_eq!(fmt_g(1234567.0), "1.23457e6");
        assert_eq!(fmt_g(7.0e-3), "0.007");
        assert_eq!(fmt_g(1.5e-5), "1.5e-5");
        assert_eq!(fmt_g(2.0e-12), "2e-12");
    }
}
