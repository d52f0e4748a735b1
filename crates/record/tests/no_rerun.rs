//! Without the `rerun` feature, `write_rrd` says so and writes nothing.
#![cfg(not(feature = "rerun"))]

use std::path::Path;

use yawlab_record::{write_rrd, BodyOutline, RecordError, SUPPORTED};
use yawlab_sim::{Course, Trace};

#[test]
fn write_rrd_reports_the_missing_rerun_support() {
    assert_eq!(SUPPORTED, cfg!(feature = "rerun"));
    let file = Path::new(env!("CARGO_TARGET_TMPDIR")).join("yawlab-record-unsupported.rrd");
    let _ = std::fs::remove_file(&file);
    let body = BodyOutline {
        length_m: 4.5,
        width_m: 1.8,
    };
    let err = write_rrd(&file, "x", &Trace::new(), &Course::default(), body).unwrap_err();
    assert!(matches!(err, RecordError::NoRerunSupport { .. }), "{err:?}");
    let message = err.to_string();
    assert!(
        message.contains("no Rerun support") && message.contains("`rerun`"),
        "{message}"
    );
    assert!(!file.exists());
}
