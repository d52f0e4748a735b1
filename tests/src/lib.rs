//! Helpers shared by yawlab's end-to-end tests: where the shipped data and the test data are.

use std::path::PathBuf;

/// The repository's root folder.
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// The shipped tire property files, `data/tir/*.tir`, sorted by name.
pub fn shipped_tir_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo_root().join("data/tir"))
        .expect("data/tir exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "tir"))
        .collect();
    files.sort();
    files
}

/// A file of the deliberately broken property files in `tests/data/broken`.
pub fn broken_tir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/broken")
        .join(name)
}
