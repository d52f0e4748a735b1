//! Reading a trace from CSV: a header row of column names, then one row of numbers per
//! sample, with a strictly increasing time column.
//!
//! Our own traces (`time_s,x_m,y_m,...`) and other tools' CSV exports read the same way.
//! The delimiter is a comma, or a tab or semicolon when the header has no comma. Cells and
//! names are trimmed; a UTF-8 byte-order mark is ignored; blank lines are skipped. Only the
//! columns asked for are parsed, so text columns elsewhere do no harm. Errors name the file,
//! the line and the column.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context};

/// A CSV file read into memory with its header parsed; the cells are parsed on demand by
/// [`CsvTable::read_columns`].
#[derive(Debug)]
pub struct CsvTable {
    path: PathBuf,
    names: Vec<String>,
    delimiter: u8,
    data: Vec<u8>,
}

/// The columns of a [`CsvTable`] that were asked for, as numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// The time column, strictly increasing.
    pub time: Vec<f64>,
    /// The other columns asked for, in the order asked.
    pub values: Vec<Vec<f64>>,
}

const BOM: &str = "\u{feff}";

impl CsvTable {
    /// Read a file and its header row.
    pub fn open(path: &Path) -> anyhow::Result<Self> {
        let data =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        Self::from_bytes(path, data)
    }

    /// A table from the bytes of a file; `path` is only used in messages.
    pub fn from_bytes(path: &Path, data: Vec<u8>) -> anyhow::Result<Self> {
        let shown = path.display();
        let first_line = data.split(|&c| c == b'\n').next().unwrap_or_default();
        let delimiter = if first_line.contains(&b',') {
            b','
        } else if first_line.contains(&b'\t') {
            b'\t'
        } else if first_line.contains(&b';') {
            b';'
        } else {
            b','
        };
        let mut reader = reader(&data, delimiter);
        let header = reader
            .byte_headers()
            .map_err(|e| anyhow!("{shown}:1: cannot read the header row: {e}"))?;
        let mut names: Vec<String> = header
            .iter()
            .map(|n| String::from_utf8_lossy(n).trim().to_string())
            .collect();
        if let Some(first) = names.first_mut() {
            if let Some(rest) = first.strip_prefix(BOM) {
                *first = rest.trim().to_string();
            }
        }
        if names.iter().all(|n| n.is_empty()) {
            bail!("{shown}: empty file: no header row of column names");
        }
        for (i, name) in names.iter().enumerate() {
            if name.is_empty() {
                continue;
            }
            if let Some(j) = names[..i].iter().position(|m| m == name) {
                bail!(
                    "{shown}:1: column '{name}' appears twice (columns {} and {})",
                    j + 1,
                    i + 1
                );
            }
        }
        Ok(CsvTable {
            path: path.to_path_buf(),
            names,
            delimiter,
            data,
        })
    }

    /// The file as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Column names, in file order (trimmed; a column without a name is `""`).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Index of the column with this name.
    pub fn index(&self, name: &str) -> Option<usize> {
        if name.is_empty() {
            return None;
        }
        self.names.iter().position(|n| n == name)
    }

    /// The named columns, quoted and comma separated, for messages.
    pub fn list_names(&self, skip: Option<usize>) -> String {
        let mut s = String::new();
        for (i, n) in self.names.iter().enumerate() {
            if n.is_empty() || Some(i) == skip {
                continue;
            }
            if !s.is_empty() {
                s.push_str(", ");
            }
            let _ = write!(s, "{n}");
        }
        if s.is_empty() {
            s.push_str("(none)");
        }
        s
    }

    /// Parse the time column and the columns `cols` (indices into [`Self::names`]) of every
    /// row. Every row must have as many cells as the header; the cells read must be finite
    /// numbers; time must increase strictly; there must be at least one row.
    pub fn read_columns(&self, time: usize, cols: &[usize]) -> anyhow::Result<Columns> {
        let shown = self.path.display();
        let mut reader = reader(&self.data, self.delimiter);
        let mut record = csv::ByteRecord::new();
        let mut out = Columns {
            time: Vec::new(),
            values: vec![Vec::new(); cols.len()],
        };
        let mut prev: Option<(f64, u64)> = None;
        loop {
            match reader.read_byte_record(&mut record) {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => {
                    let line = e
                        .position()
                        .map_or(String::new(), |p| format!(":{}", p.line()));
                    bail!("{shown}{line}: cannot read: {e}");
                }
            }
            let line = record.position().map_or(0, |p| p.line());
            if record.len() != self.names.len() {
                bail!(
                    "{shown}:{line}: {} cells, but the header has {} columns",
                    record.len(),
                    self.names.len()
                );
            }
            let t = self.number(&record, time, line)?;
            if let Some((t_prev, line_prev)) = prev {
                if t <= t_prev {
                    bail!(
                        "{shown}:{line}: time ('{}') {t} is not after {t_prev} on line \
                         {line_prev}: time must increase strictly",
                        self.names[time]
                    );
                }
            }
            prev = Some((t, line));
            out.time.push(t);
            for (&c, v) in cols.iter().zip(&mut out.values) {
                v.push(self.number(&record, c, line)?);
            }
        }
        if out.time.is_empty() {
            bail!("{shown}: no data rows after the header");
        }
        Ok(out)
    }

    /// Cell `col` of a record as a finite number.
    fn number(&self, record: &csv::ByteRecord, col: usize, line: u64) -> anyhow::Result<f64> {
        let cell = record.get(col).unwrap_or_default();
        let text = std::str::from_utf8(cell).map(str::trim);
        match text.map(str::parse::<f64>) {
            Ok(Ok(v)) if v.is_finite() => Ok(v),
            _ => {
                let shown = String::from_utf8_lossy(cell);
                let what = if shown.trim().is_empty() {
                    "an empty cell"
                } else {
                    "not a finite number"
                };
                bail!(
                    "{}:{line}: column '{}' (column {}): '{}' is {what}",
                    self.path.display(),
                    self.names[col],
                    col + 1,
                    shown.trim()
                )
            }
        }
    }
}

fn reader(data: &[u8], delimiter: u8) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(data)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> anyhow::Result<CsvTable> {
        CsvTable::from_bytes(Path::new("t.csv"), text.as_bytes().to_vec())
    }

    fn err(r: anyhow::Result<impl std::fmt::Debug>) -> String {
        format!("{:#}", r.unwrap_err())
    }

    #[test]
    fn reads_our_format_and_others() {
        let t = table("time_s,x_m,y_m\n0,1,2\n0.5,1.5,2.5\n\n1,2,3\n").unwrap();
        assert_eq!(t.names(), ["time_s", "x_m", "y_m"]);
        let c = t.read_columns(0, &[2, 1]).unwrap();
        assert_eq!(c.time, [0.0, 0.5, 1.0]);
        assert_eq!(c.values, [vec![2.0, 2.5, 3.0], vec![1.0, 1.5, 2.0]]);
        // BOM, spaces, semicolons, a text column that is not read.
        let t = table("\u{feff} Time ; X pos ;gear\n 0 ; 1e-3 ;D\n1;2;R\n").unwrap();
        assert_eq!(t.names(), ["Time", "X pos", "gear"]);
        assert_eq!(t.read_columns(0, &[1]).unwrap().values, [vec![1e-3, 2.0]]);
        // Tabs.
        let t = table("t\ty\n0\t1\n").unwrap();
        assert_eq!(t.index("y"), Some(1));
        assert_eq!(t.index(""), None);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let t = table("time_s,x_m\n0,1\n1,abc\n").unwrap();
        assert_eq!(
            err(t.read_columns(0, &[1])),
            "t.csv:3: column 'x_m' (column 2): 'abc' is not a finite number"
        );
        let t = table("time_s,x_m\n0,1\n1,\n").unwrap();
        assert!(err(t.read_columns(0, &[1]))
            .contains("t.csv:3: column 'x_m' (column 2): '' is an empty cell"));
        let t = table("time_s,x_m\n0,1\n1,NaN\n").unwrap();
        assert!(err(t.read_columns(0, &[1])).starts_with("t.csv:3: column 'x_m'"));
        let t = table("time_s,x_m\n0,1\n0.1,1\n0.1,2\n").unwrap();
        assert_eq!(
            err(t.read_columns(0, &[1])),
            "t.csv:4: time ('time_s') 0.1 is not after 0.1 on line 3: time must increase strictly"
        );
        let t = table("time_s,x_m\n0,1\n1,2,3\n").unwrap();
        assert_eq!(
            err(t.read_columns(0, &[1])),
            "t.csv:3: 3 cells, but the header has 2 columns"
        );
        let t = table("time_s,x_m\n").unwrap();
        assert_eq!(
            err(t.read_columns(0, &[1])),
            "t.csv: no data rows after the header"
        );
        assert_eq!(
            err(table("")),
            "t.csv: empty file: no header row of column names"
        );
        assert_eq!(
            err(table("t,x,y,x\n")),
            "t.csv:1: column 'x' appears twice (columns 2 and 4)"
        );
        // Bad cells in columns not read do not matter.
        let t = table("time_s,x_m,note\n0,1,a\n1,2,b\n").unwrap();
        assert!(t.read_columns(0, &[1]).is_ok());
        assert_eq!(t.list_names(Some(0)), "x_m, note");
    }
}
