//! Every maneuver of the catalogue, run by the passive car on a dry and a snowy road, reports
//! only finite numbers (a value that cannot be measured is left out, never NaN), for its
//! single run and for its whole procedure.

use yawlab_maneuvers::{build, names, ManeuverOptions};
use yawlab_sim::{run, Passive, RunSettings};
use yawlab_vehicle::load_vehicle;

#[test]
fn every_report_of_the_catalogue_is_finite() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let settings = RunSettings::default();
    for name in names() {
        for mu in [1.0, 0.3] {
            let options = ManeuverOptions {
                mu: Some(mu),
                body_width_m: Some(vehicle.params().geometry.body_width_m),
                ..ManeuverOptions::default()
            };
            let m = build(name, &options).unwrap();
            let result = run(&vehicle, &*m, &mut Passive, &settings);
            let series = m.series_report(&vehicle, &mut Passive, &settings);
            for report in std::iter::once(&result.report).chain(series.as_ref()) {
                for metric in &report.metrics {
                    assert!(
                        metric.value.is_finite(),
                        "{name} on mu {mu}: {} = {}",
                        metric.name,
                        metric.value
                    );
                }
            }
        }
    }
}
