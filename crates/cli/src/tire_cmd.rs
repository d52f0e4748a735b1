//! The `tire` command line: its options (clap), loading the file, and dispatch.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand, ValueEnum};
use yawlab_tire::tir::TirFile;
use yawlab_tire::{Side, SlipMode, Tire};

use crate::grid::{self, Grid};

/// Speed used when `--vx` is not given and the file has no (positive) LONGVL, m/s.
pub const DEFAULT_VX_MPS: f64 = 16.7;

const UNITS: &str = "\
Units: SI throughout. Load and forces in N, moments in N*m, slip angle alpha and camber
gamma in radians, longitudinal slip kappa dimensionless (0.1 = 10 %), speed in m/s.
Axes: ISO-W (ISO 8855 wheel axes at the contact point): x forward in the wheel plane,
y to the left, z up. Positive kappa (driving) gives positive Fx. The slip angle is ISO's,
tan(alpha) = V_cy / |V_cx|: a positive alpha (the wheel sliding to its left) gives a
negative Fy. Cornering stiffness is reported as the positive magnitude -dFy/dalpha.";

const RANGES: &str = "\
Swept options (--fz, --kappa, --alpha, --gamma) take
  a number            4000
  a comma list        3000,4000,5000
  start:stop:count    -0.3:0.3:61   count >= 1 evenly spaced points, both ends
                                    included and exact; count 1 gives start
or a comma list mixing numbers and ranges (0:0.1:11,0.2). The output is the full grid,
one row per combination, nested in the order fz, kappa, alpha, gamma (gamma varies
fastest). Values may start with '-' (--alpha -0.1 or --alpha=-0.1).";

const EXIT: &str = "\
Exit status: 0 success; 1 the file cannot be read or is not a supported tire (the message
names the file, line and key); 2 a usage error (the message names the option and value).";

/// `tire`: evaluate and inspect tire property files.
#[derive(Debug, Parser)]
#[command(
    name = "tire",
    version,
    about = "Evaluate and inspect Magic Formula tire property files (.tir)",
    long_about = format!(
        "Evaluate and inspect Magic Formula tire property files (.tir): PAC89, PAC2002 / \
         MF 5.2, MF 6.1, MF 6.2.\n\n{UNITS}"
    ),
    after_help = "Run `tire eval --help` for the range syntax of the swept options.",
    after_long_help = format!(
        "{RANGES}\n\n{EXIT}\n\nExamples:\n  \
         tire info data/tir/seed_car_pac89.tir\n  \
         tire eval data/tir/seed_car_pac89.tir --fz 4000 --kappa -0.3:0.3:61 > fx.csv\n  \
         tire eval data/tir/Sedan_Pac02Tire.tir --fz 2000,4000,6000 --alpha -0.2:0.2:41"
    ),
    arg_required_else_help = true
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Forces and moments over a grid of operating points, as CSV on stdout.
    #[command(
        long_about = format!(
            "Forces and moments over a grid of operating points, as CSV on stdout.\n\n\
             Header: fz,kappa,alpha,gamma,fx,fy,mz,mx,my\n  \
             fz, fx, fy in N; mz, mx, my in N*m; kappa dimensionless; alpha, gamma in rad.\n\
             Numbers have full precision (the shortest text that reads back to the same f64).\n\n\
             {UNITS}"
        ),
        after_help = "--fz, --kappa, --alpha, --gamma take a number, a comma list or \
                      start:stop:count (count points, both ends included).\n\
                      SI units, angles in radians, ISO-W axes. More with '--help'.",
        after_long_help = format!(
            "{RANGES}\n\n{EXIT}\n\nExamples:\n  \
             tire eval FILE.tir --fz 4000 --kappa -0.3:0.3:61\n  \
             tire eval FILE.tir --fz 2000:6000:3 --alpha -0.2:0.2:41 --gamma 0,0.05\n  \
             tire eval FILE.tir --kappa 0.1 --alpha=-0.05 --mode pure --mu 0.6"
        )
    )]
    Eval(EvalArgs),
    /// Model type and key figures of a file (table, or JSON with --json).
    #[command(long_about = format!(
        "Model type and key figures of a file: model, combined-slip method, sides, default\n\
         slip mode, nominal load Fz0, unloaded radius, vertical stiffness, VXLOW, and at Fz0\n\
         (zero camber, the file's road): peak friction, slip and cornering stiffness,\n\
         relaxation lengths, effective rolling radius; then the model's notes.\n\n{UNITS}"
    ))]
    Info(InfoArgs),
}

/// Slip interaction to evaluate with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// Each force from its own slip only: Fx(kappa), Fy(alpha).
    Pure,
    /// Combined slip: each slip reduces the other force.
    Combined,
    /// What the file's USE_MODE asks for.
    File,
}

/// Side of the vehicle to mount the tire on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SideArg {
    /// Left side (seen from behind, driving forward).
    Left,
    /// Right side.
    Right,
}

impl From<SideArg> for Side {
    fn from(s: SideArg) -> Self {
        match s {
            SideArg::Left => Side::Left,
            SideArg::Right => Side::Right,
        }
    }
}

/// Options of `tire eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Tire property file.
    #[arg(value_name = "FILE.tir")]
    pub file: PathBuf,
    /// Normal load Fz, N, >= 0 [default: the file's nominal load Fz0].
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = grid::parse_load_grid)]
    pub fz: Option<Grid>,
    /// Longitudinal slip kappa, dimensionless (ISO: positive driving, -1 locked wheel).
    #[arg(long, value_name = "SLIP", default_value = "0", allow_hyphen_values = true,
          value_parser = grid::parse_grid)]
    pub kappa: Grid,
    /// Slip angle alpha, rad (ISO: tan(alpha) = V_cy / |V_cx|; positive alpha gives negative Fy).
    #[arg(long, value_name = "RAD", default_value = "0", allow_hyphen_values = true,
          value_parser = grid::parse_grid)]
    pub alpha: Grid,
    /// Inclination (camber) angle gamma, rad, positive rotating the wheel about +x.
    #[arg(long, value_name = "RAD", default_value = "0", allow_hyphen_values = true,
          value_parser = grid::parse_grid)]
    pub gamma: Grid,
    /// Forward speed of the wheel centre Vx, m/s [default: the file's LONGVL, else 16.7].
    #[arg(long, value_name = "M/S", allow_hyphen_values = true, value_parser = grid::parse_finite)]
    pub vx: Option<f64>,
    /// Road friction multiplier, >= 0 (1 = the road the file was measured on).
    #[arg(long, value_name = "MU", default_value = "1.0", allow_hyphen_values = true,
          value_parser = grid::parse_non_negative)]
    pub mu: f64,
    /// Slip interaction.
    #[arg(long, value_enum, default_value_t = ModeArg::File)]
    pub mode: ModeArg,
    /// Mount the tire on this side (mirrored if measured on the other) [default: as measured].
    #[arg(long, value_enum)]
    pub side: Option<SideArg>,
}

/// Options of `tire info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Tire property file.
    #[arg(value_name = "FILE.tir")]
    pub file: PathBuf,
    /// Print JSON (full precision, SI field names) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Mount the tire on this side (mirrored if measured on the other) [default: as measured].
    #[arg(long, value_enum)]
    pub side: Option<SideArg>,
}

/// A tire read from a file, with what the CLI needs besides the model.
pub struct Loaded {
    /// The model, mounted as asked.
    pub tire: Tire,
    /// The file's LONGVL (reference speed), m/s, when present and positive.
    pub longvl_mps: Option<f64>,
}

impl Loaded {
    /// Speed to evaluate at when none is given: LONGVL, else [`DEFAULT_VX_MPS`].
    pub fn reference_speed_mps(&self) -> f64 {
        self.longvl_mps.unwrap_or(DEFAULT_VX_MPS)
    }
}

/// Read a file, build its model and mount it.
pub fn load(path: &Path, side: Option<SideArg>) -> anyhow::Result<Loaded> {
    let file = TirFile::read(path)?;
    let mut tire = Tire::from_tir(&file)?;
    if let Some(side) = side {
        tire = tire.mounted_on(side.into());
    }
    let longvl_mps = file.number("LONGVL")?.filter(|v| *v > 0.0);
    Ok(Loaded { tire, longvl_mps })
}

/// The slip mode to pass to the model, or `None` for the file's own.
pub fn slip_mode(mode: ModeArg) -> Option<SlipMode> {
    match mode {
        ModeArg::Pure => Some(SlipMode::Pure),
        ModeArg::Combined => Some(SlipMode::Combined),
        ModeArg::File => None,
    }
}

/// Run a parsed command line, writing the result to `out`.
pub fn run(cli: &Cli, out: &mut dyn Write) -> anyhow::Result<()> {
    match &cli.command {
        Command::Eval(args) => crate::eval::run(args, out),
        Command::Info(args) => crate::info::run(args, out),
    }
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
    fn negative_values_and_defaults_parse() {
        let cli = Cli::try_parse_from([
            "tire",
            "eval",
            "x.tir",
            "--kappa",
            "-0.3:0.3:61",
            "--alpha",
            "-0.1",
        ])
        .unwrap();
        let Command::Eval(a) = cli.command else {
            panic!("not eval")
        };
        assert_eq!(a.kappa.len(), 61);
        assert_eq!(a.alpha.values(), [-0.1]);
        assert_eq!(a.gamma.values(), [0.0]);
        assert_eq!(
            (a.fz, a.vx, a.mu, a.mode, a.side),
            (None, None, 1.0, ModeArg::File, None)
        );
    }

    #[test]
    fn bad_values_are_usage_errors_naming_the_option() {
        for (opt, val) in [
            ("--kappa", "0:1:0"),
            ("--fz", "-1"),
            ("--mu", "-0.5"),
            ("--alpha", "nan"),
            ("--vx", "fast"),
        ] {
            let e = Cli::try_parse_from(["tire", "eval", "x.tir", opt, val]).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            let msg = e.to_string();
            assert!(msg.contains(opt) && msg.contains(val), "{msg}");
        }
    }
}
