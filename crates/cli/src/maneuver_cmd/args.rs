//! The `maneuver` command line (clap) and the controllers it can choose from.

use std::path::PathBuf;

use clap::{Parser, ValueEnum};

use crate::grid;

/// Vehicle used when `--vehicle` is not given.
pub const DEFAULT_VEHICLE: &str = "seed_car";

/// Controller used when `--controller` is not given.
pub const DEFAULT_CONTROLLER: &str = "none";

/// Plant step used when `--step` is not given, s.
pub const DEFAULT_STEP_S: f64 = yawlab_vehicle::DEFAULT_STEP_S;

const UNITS: &str = "\
Units: speed in km/h, time in s, friction dimensionless (1.0 = the road the tire files were
measured on). Traces are SI throughout (m, s, rad, N, N*m), axes ISO 8855 (x forward,
y left, z up): see the column names of trace.csv.";

const OUTPUT: &str = "\
Output: the folder (default out/<MANEUVER>/, created) receives
  trace.csv      every channel at every recorded step, header of channel names (time_s first)
  recording.rrd  a Rerun recording (built with the default `rerun` feature): the course and the
                 car top-down, and the signals over time; open it with `rerun recording.rrd`
  summary.json   the summary below, with full-precision numbers
and a summary table is printed: the maneuver's metrics with their criteria and PASS/FAIL,
the overall verdict, how the run ended, simulated and wall time, the real-time factor,
the controller's call count and call times, and the files written.";

const EXIT: &str = "\
Exit status: 0 the run was simulated and its files written, whatever the verdict: a car
that fails a criterion, spins or leaves the course is a result, not an error; 1 a file
cannot be read or written (the message names the file, and the key for a parameter file);
2 a usage error: an unknown maneuver, controller or vehicle preset (the valid names are
listed), or a bad option value.";

/// `maneuver`: run a standard maneuver in closed loop.
#[derive(Debug, Parser)]
#[command(
    name = "maneuver",
    version,
    about = "Run a standard maneuver in closed loop: print its metrics and verdict, write \
             the trace (CSV) and a JSON summary",
    long_about = format!(
        "Run a standard maneuver (ISO 3888 lane changes, FMVSS 126 sine with dwell, ISO 7401,\n\
         ISO 4138, the seed paper's runs) with a vehicle, its tires and a stability controller,\n\
         in closed loop: print its metrics and verdict, write the trace (CSV) and a JSON\n\
         summary.\n\n{UNITS}"
    ),
    after_help = "Run `maneuver --list` for the maneuvers and controllers. More with '--help'.",
    after_long_help = format!(
        "{OUTPUT}\n\n{EXIT}\n\nExamples:\n  \
         maneuver --list\n  \
         maneuver lane_change\n  \
         maneuver lane_change --mu 0.3 --speed 60 --out out/lc_wet\n  \
         maneuver seed_torque_split --split-mu 1.0,0.3 --mirror\n  \
         maneuver step_steer --vehicle sedan --duration 5\n  \
         maneuver sine_with_dwell --controller mpc --vehicle ev_awd\n  \
         maneuver split_mu_braking --controller pid --controller-config pid.toml --sensors ideal\n  \
         maneuver lane_change --vehicle my_car.toml --tire data/tir/mf_185_80R14.tir"
    ),
    arg_required_else_help = true
)]
pub struct Cli {
    /// Maneuver to run (see --list).
    #[arg(value_name = "MANEUVER", required_unless_present = "list")]
    pub maneuver: Option<String>,

    /// List the maneuvers (name and description) and the controllers, then exit.
    #[arg(short, long)]
    pub list: bool,

    /// Stability controller: none (the passive car), pid, lqr, mpc, or fmu:PATH (a
    /// co-simulation FMU, FMI 2.0 or 3.0, fed by name; see the README) (see --list).
    #[arg(short, long, value_name = "NAME", default_value = DEFAULT_CONTROLLER)]
    pub controller: String,

    /// The controller's parameters, a TOML table (keys, units, defaults and ranges in
    /// controllers/PARAMETERS.md;
    /// an optional `controller = "NAME"` must match --controller).
    #[arg(long, value_name = "FILE.toml")]
    pub controller_config: Option<std::path::PathBuf>,

    /// What the controller measures: production sensors (noise, offsets, gyro drift,
    /// quantisation, 10 ms delay, body-frame accelerations, the speed estimated from the
    /// wheels; no sideslip) or ideal ones (the true signals and the true sideslip).
    #[arg(long, value_enum, default_value_t = SensorChoice::Production)]
    pub sensors: SensorChoice,

    /// Seed of the production sensors' noise (a run is bit-identical for the same seed).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,

    /// Vehicle: a preset (seed_car, sedan, ev_awd) or a parameter file (.toml).
    #[arg(long, value_name = "PRESET|FILE.toml", default_value = DEFAULT_VEHICLE)]
    pub vehicle: String,

    /// Tire property file mounted on all four wheels, replacing the vehicle's tires.
    #[arg(long, value_name = "FILE.tir")]
    pub tire: Option<PathBuf>,

    /// Entry speed, km/h, > 0 and at most 250 (what the plant and its tire files are
    /// validated for) [default: the maneuver's].
    #[arg(long, value_name = "KM/H", allow_hyphen_values = true, value_parser = parse_speed)]
    pub speed: Option<f64>,

    /// Road friction multiplier, uniform, >= 0 [default: the maneuver's, 1.0 = dry].
    #[arg(long, value_name = "MU", allow_hyphen_values = true,
          value_parser = grid::parse_non_negative, conflicts_with = "split_mu")]
    pub mu: Option<f64>,

    /// Split-mu road: friction left and right of the line y = 0, each >= 0 (e.g. 1.0,0.2).
    #[arg(long, value_name = "LEFT,RIGHT", allow_hyphen_values = true, value_parser = parse_split_mu)]
    pub split_mu: Option<(f64, f64)>,

    /// Run the mirror image of the maneuver (left and right swapped, road included).
    #[arg(long)]
    pub mirror: bool,

    /// Run only the single trace run of a multi-run maneuver (sine_with_dwell's calibration
    /// and amplitude series, constant_radius's speed series are skipped).
    #[arg(long)]
    pub single: bool,

    /// Run length, s, > 0 [default: the maneuver's].
    #[arg(long, value_name = "S", allow_hyphen_values = true, value_parser = parse_positive)]
    pub duration: Option<f64>,

    /// Plant integration step, s, > 0 and <= 0.1.
    #[arg(long, value_name = "S", default_value_t = DEFAULT_STEP_S, allow_hyphen_values = true,
          value_parser = parse_step)]
    pub step: f64,

    /// Record every N-th plant step in the trace, N >= 1.
    #[arg(long, value_name = "N", default_value_t = 1,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub record_every: u64,

    /// Pace the plant steps to the wall clock, at SPEED times real time (default 1), for
    /// software in the loop; the summary reports deadline misses and the worst lateness.
    #[arg(long, value_name = "SPEED", num_args = 0..=1, default_missing_value = "1",
          value_parser = parse_positive)]
    pub realtime: Option<f64>,

    /// Output folder, created if needed [default: out/<MANEUVER>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `--sensors`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SensorChoice {
    /// Noisy, offset, drifting, delayed signals at automotive levels, the speed estimated
    /// from the wheels; no sideslip.
    Production,
    /// The plant's true signals and sideslip.
    Ideal,
}

impl SensorChoice {
    /// The sensor model, with the noise seed.
    pub fn model(self, seed: u64) -> yawlab_sim::SensorModel {
        match self {
            Self::Production => yawlab_sim::SensorModel::production(seed),
            Self::Ideal => yawlab_sim::SensorModel::ideal(),
        }
    }
}

/// One finite number > 0.
pub fn parse_positive(text: &str) -> Result<f64, String> {
    let v = grid::parse_finite(text)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{text} is not > 0"))
    }
}

/// An entry speed, km/h: > 0 and at most [`yawlab_maneuvers::MAX_SPEED_KMH`].
pub fn parse_speed(text: &str) -> Result<f64, String> {
    let v = parse_positive(text)?;
    if v <= yawlab_maneuvers::MAX_SPEED_KMH {
        Ok(v)
    } else {
        Err(format!(
            "{text} km/h is above {} km/h, the fastest entry speed the plant and its tire files \
             are validated for",
            yawlab_maneuvers::MAX_SPEED_KMH
        ))
    }
}

/// A plant step, s: > 0 and <= 0.1.
pub fn parse_step(text: &str) -> Result<f64, String> {
    let v = parse_positive(text)?;
    if v <= 0.1 {
        Ok(v)
    } else {
        Err(format!("{text} s is longer than 0.1 s"))
    }
}

/// `LEFT,RIGHT`: two friction multipliers, each >= 0.
pub fn parse_split_mu(text: &str) -> Result<(f64, f64), String> {
    let (left, right) = text
        .split_once(',')
        .ok_or_else(|| format!("expected LEFT,RIGHT (two numbers, e.g. 1.0,0.2), got '{text}'"))?;
    Ok((
        grid::parse_non_negative(left.trim())?,
        grid::parse_non_negative(right.trim())?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_well_formed() {
        Cli::command().debug_assert();
    }

    #[test]
    fn defaults() {
        let cli = Cli::try_parse_from(["maneuver", "lane_change"]).unwrap();
        assert_eq!(cli.maneuver.as_deref(), Some("lane_change"));
        assert_eq!(
            (cli.controller.as_str(), cli.vehicle.as_str()),
            ("none", "seed_car")
        );
        assert_eq!((cli.step, cli.record_every), (0.001, 1));
        assert!(cli.speed.is_none() && cli.mu.is_none() && cli.split_mu.is_none());
        assert!(cli.duration.is_none() && cli.out.is_none() && cli.tire.is_none());
        assert!(!cli.mirror && !cli.list);
    }

    #[test]
    fn list_needs_no_maneuver() {
        let cli = Cli::try_parse_from(["maneuver", "--list"]).unwrap();
        assert!(cli.list && cli.maneuver.is_none());
        let e = Cli::try_parse_from(["maneuver", "--mirror"]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn split_mu_parses_and_conflicts_with_mu() {
        let cli = Cli::try_parse_from(["maneuver", "x", "--split-mu", "1.0, 0.2"]).unwrap();
        assert_eq!(cli.split_mu, Some((1.0, 0.2)));
        let e = Cli::try_parse_from(["maneuver", "x", "--split-mu", "1,0.2", "--mu", "0.3"])
            .unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn bad_values_are_usage_errors_naming_the_option() {
        for (opt, val) in [
            ("--speed", "0"),
            ("--speed", "-10"),
            ("--speed", "1e9"),
            ("--mu", "-0.5"),
            ("--mu", "nan"),
            ("--split-mu", "0.5"),
            ("--split-mu", "1,-1"),
            ("--duration", "0"),
            ("--step", "0.5"),
            ("--step", "fast"),
            ("--record-every", "0"),
        ] {
            let e = Cli::try_parse_from(["maneuver", "x", opt, val]).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{opt} {val}");
            let msg = e.to_string();
            assert!(msg.contains(opt) && msg.contains(val), "{msg}");
        }
        // The speed's limit is named.
        let e = Cli::try_parse_from(["maneuver", "x", "--speed", "1e9"]).unwrap_err();
        assert!(e.to_string().contains("250 km/h"), "{e}");
    }
}
