//! The report folder: `index.html`, `report.md` and `results.json` (the runs' `trace.csv`
//! files are written by the runner as they finish), with the changes against a baseline.

use std::path::Path;

use crate::baseline::{compare, Change};
use crate::results::Results;

/// The changes against a baseline, and the runs in only one of the two.
pub type Comparison = (Vec<Change>, Vec<String>);

/// Write the report of `results` into `folder` (which exists), compared with `baseline` if
/// given; returns that comparison. Errors name the file.
pub fn write(
    folder: &Path,
    results: &Results,
    baseline: Option<&Results>,
) -> Result<Option<Comparison>, String> {
    let comparison = baseline.map(|b| compare(b, results));
    let changes = comparison.as_ref().map(|c| &c.0[..]);
    let files = [
        ("results.json", results.to_json()),
        ("report.md", crate::markdown::report(results, changes)),
        ("index.html", crate::html::page(results, changes)),
    ];
    for (name, text) in files {
        // Written whole under a temporary name, then renamed: an interrupted run never
        // leaves half a file under the real name.
        let path = folder.join(name);
        let part = folder.join(format!(".{name}.part"));
        std::fs::write(&part, text)
            .and_then(|()| std::fs::rename(&part, &path))
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    Ok(comparison)
}
