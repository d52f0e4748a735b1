//! Do no harm, over a reduced grid (every controller beside the passive car on the sine
//! with dwell's full procedure, split-mu braking and the lane change, on the three presets,
//! wet and split friction, at the standard's speed): no controlled run spins or leaves the
//! course where the passive car did not, none fails a maneuver the passive car passes, and
//! every criterion the passive car meets and a controller does not is a documented trade-off
//! for one the controller fixes in the same run.

use yawlab_bench::grid::{ControllerEntry, Grid, RoadCondition, SpeedCondition};
use yawlab_bench::harm::{harms, HarmKind};
use yawlab_bench::runner::{run_grid, RunOptions};

#[test]
fn controllers_do_no_harm_beyond_documented_trade_offs() {
    let grid = Grid {
        controllers: ["none", "pid", "lqr", "mpc"]
            .into_iter()
            .map(ControllerEntry::named)
            .collect(),
        maneuvers: ["sine_with_dwell", "split_mu_braking", "lane_change"]
            .map(String::from)
            .to_vec(),
        vehicles: ["seed_car", "sedan", "ev_awd"].map(String::from).to_vec(),
        roads: vec![RoadCondition::Wet, RoadCondition::SplitMu],
        speeds: vec![SpeedCondition::Nominal],
        ..Grid::quick()
    };
    let options = RunOptions {
        jobs: 0,
        folder: None,
        cancel: None,
    };
    let records = run_grid(&grid, &options, &|_, _| {}).unwrap();
    assert_eq!(records.len(), 72);
    assert!(
        records.iter().all(|r| r.summary().is_some()),
        "every cell ran"
    );
    let found = harms(&records);
    let mut trade_offs = 0;
    for h in &found {
        eprintln!("{}: {:?}", h.run, h.kind);
        if let HarmKind::Criterion {
            trade_off: Some(_), ..
        } = h.kind
        {
            trade_offs += 1;
        }
    }
    eprintln!(
        "{} findings, {trade_offs} documented trade-offs",
        found.len()
    );
    let unexplained: Vec<_> = found.iter().filter(|h| h.unexplained()).collect();
    assert!(unexplained.is_empty(), "harm: {unexplained:#?}");
}
