//! The report folder: `index.html`, `report.md` and `results.json` (the runs' `trace.csv`
//! files are written by the runner as they finish; a sampled grid's worst and median
//! samples get a page each, `runs/<id>/index.html`), with the changes against a baseline.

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
    let mut files = vec![
        ("results.json".to_string(), results.to_json()),
        (
            "report.md".to_string(),
            crate::markdown::report(results, changes),
        ),
        (
            "index.html".to_string(),
            crate::html::page(results, changes),
        ),
    ];
    // A sampled grid's worst and median samples have pages of their own.
    for (id, page) in crate::html::run_pages(results) {
        let dir = folder.join("runs").join(&id);
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
        files.push((format!("runs/{id}/index.html"), page));
    }
    for (name, text) in files {
        // Written whole under a temporary name, then renamed: an interrupted run never
        // leaves half a file under the real name.
        let path = folder.join(name);
        let part = path.with_file_name(format!(
            ".{}.part",
            path.file_name().unwrap_or_default().to_string_lossy()
        ));
        std::fs::write(&part, text)
            .and_then(|()| std::fs::rename(&part, &path))
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    Ok(comparison)
}
