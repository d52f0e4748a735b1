//! `controllers/PARAMETERS.md` lists every parameter of every controller (key, unit,
//! default, range, meaning) as the code declares them; this test keeps the two in step.
//! After changing a parameter, regenerate the file with
//! `YAWLAB_BLESS=1 cargo test -p yawlab-controllers --test parameters_doc`.

use yawlab_controllers::config::markdown_table;
use yawlab_controllers::{params, CONTROLLERS};

fn document() -> String {
    let mut s = String::from(
        "# Controller parameters\n\n\
         Generated from the code by `controllers/tests/parameters_doc.rs` (which checks that \
         this file is current). Give any of them in a TOML file with \
         `maneuver --controller NAME --controller-config FILE.toml`; a key the controller does \
         not take, a value of the wrong kind, a NaN or a value out of range is refused naming \
         the key. The first parameters of each table are the ones every controller shares.\n",
    );
    for (name, description) in CONTROLLERS {
        let specs = params(name).expect("listed controllers have parameters");
        s.push_str(&format!("\n## `{name}`: {description}\n\n"));
        if specs.is_empty() {
            s.push_str("No parameters.\n");
        } else {
            s.push_str(&markdown_table(&specs));
        }
    }
    s
}

#[test]
fn parameters_md_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("PARAMETERS.md");
    let expected = document();
    if std::env::var_os("YAWLAB_BLESS").is_some() {
        std::fs::write(&path, &expected).unwrap();
    }
    let actual = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        actual == expected,
        "{} is out of date: regenerate it with YAWLAB_BLESS=1 cargo test -p yawlab-controllers \
         --test parameters_doc",
        path.display()
    );
}
