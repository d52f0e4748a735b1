//! FMVSS 126 sine with dwell, the full procedure (calibration, amplitude series to both
//! sides, both stability criteria and the responsiveness criterion), side by side: the
//! passive car fails it (the seed car and the sedan spin out of the dwell), each controller
//! passes it on each preset, with production sensors (noise, bias, no sideslip sensor).

mod common;

use common::{maneuver, metric, series, vehicle, verdict, ACTIVE};
use yawlab_maneuvers::ManeuverOptions;

const R100: &str = "worst yaw-rate ratio 1.00 s after COS";
const R175: &str = "worst yaw-rate ratio 1.75 s after COS";
const LAT: &str = "smallest lateral displacement 1.07 s after BOS (>= 5 A)";

fn check(car: &str, passive_fails: bool) {
    let v = vehicle(car);
    let m = maneuver("sine_with_dwell", &v, ManeuverOptions::default());
    let passive = series(&v, &*m, "none");
    eprintln!(
        "{car} none: ratios {:.1} % / {:.1} %, lateral {:.2} m, passed {:?}",
        metric(&passive, R100),
        metric(&passive, R175),
        metric(&passive, LAT),
        passive.passed()
    );
    if passive_fails {
        assert_eq!(
            verdict(&passive, R100),
            Some(false),
            "{car}: passive should fail"
        );
    }
    for c in ACTIVE {
        let r = series(&v, &*m, c);
        eprintln!(
            "{car} {c}: ratios {:.2} % / {:.2} %, lateral {:.2} m, passed {:?}",
            metric(&r, R100),
            metric(&r, R175),
            metric(&r, LAT),
            r.passed()
        );
        assert_eq!(verdict(&r, R100), Some(true), "{car} {c}: 1.00 s ratio");
        assert_eq!(verdict(&r, R175), Some(true), "{car} {c}: 1.75 s ratio");
        assert_eq!(verdict(&r, LAT), Some(true), "{car} {c}: responsiveness");
        assert_eq!(
            r.passed(),
            Some(true),
            "{car} {c}: every criterion of every run"
        );
        assert!(metric(&r, R100) < 35.0 && metric(&r, R175) < 20.0);
    }
}

#[test]
fn seed_car_passes_with_every_controller() {
    check("seed_car", true);
}

#[test]
fn sedan_passes_with_every_controller() {
    check("sedan", true);
}

#[test]
fn ev_awd_passes_with_every_controller() {
    check("ev_awd", false);
}
