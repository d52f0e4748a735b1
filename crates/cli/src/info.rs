//! `tire info`: the model type and key figures of a file, as a table or JSON.

use std::io::Write;

use serde::Serialize;
use yawlab_tire::{
    PeakFriction, RelaxationLengths, Side, SlipMode, SlipStiffness, TireDescription, TireModel,
};

use crate::tire_cmd::{load, InfoArgs, Loaded};

/// Everything `tire info` reports (also its JSON shape). SI units, radians.
#[derive(Debug, Serialize)]
pub struct TireInfo {
    /// The file as given on the command line.
    pub file: String,
    /// Model, combined-slip method, sides, default mode and notes.
    #[serde(flatten)]
    pub description: TireDescription,
    /// Nominal load Fz0, N.
    pub nominal_load_n: f64,
    /// Unloaded radius R0, m.
    pub unloaded_radius_m: f64,
    /// Vertical stiffness, N/m.
    pub vertical_stiffness_n_per_m: f64,
    /// VXLOW, m/s.
    pub low_speed_threshold_mps: f64,
    /// Speed used by `eval` without `--vx` and for free rolling below, m/s.
    pub reference_speed_mps: f64,
    /// Where `reference_speed_mps` comes from: "LONGVL" or "default".
    pub reference_speed_from: &'static str,
    /// Figures at the nominal load, zero camber, on the file's road.
    pub at_nominal_load: AtLoad,
}

/// Figures of a tire at one load, zero camber, on the file's road.
#[derive(Debug, Serialize)]
pub struct AtLoad {
    /// The load, N.
    pub fz_n: f64,
    /// Peak friction coefficients.
    pub peak_friction: PeakFriction,
    /// Slip stiffnesses (N per unit slip, N/rad).
    pub slip_stiffness: SlipStiffness,
    /// Longitudinal slip stiffness per percent of slip, N/%.
    pub longitudinal_slip_stiffness_n_per_percent: f64,
    /// Cornering stiffness per degree, N/deg.
    pub cornering_stiffness_n_per_deg: f64,
    /// Relaxation lengths, m.
    pub relaxation_lengths: RelaxationLengths,
    /// Effective rolling radius with the wheel not spinning, m.
    pub rolling_radius_standstill_m: f64,
    /// Wheel spin rate of free rolling at the reference speed, rad/s.
    pub free_rolling_omega_radps: f64,
    /// Effective rolling radius free rolling at the reference speed, m.
    pub rolling_radius_free_rolling_m: f64,
}

impl TireInfo {
    /// Gather the figures of a loaded tire.
    pub fn new(file: String, loaded: &Loaded) -> Self {
        let tire = &loaded.tire;
        let fz0 = tire.nominal_load_n();
        let v = loaded.reference_speed_mps();
        let slip = tire.slip_stiffness(fz0);
        let (omega, re) = free_rolling(tire, fz0, v);
        TireInfo {
            file,
            description: tire.describe(),
            nominal_load_n: fz0,
            unloaded_radius_m: tire.unloaded_radius_m(),
            vertical_stiffness_n_per_m: tire.vertical_stiffness_n_per_m(),
            low_speed_threshold_mps: tire.low_speed_threshold_mps(),
            reference_speed_mps: v,
            reference_speed_from: if loaded.longvl_mps.is_some() {
                "LONGVL"
            } else {
                "default"
            },
            at_nominal_load: AtLoad {
                fz_n: fz0,
                peak_friction: tire.peak_friction(fz0),
                slip_stiffness: slip,
                longitudinal_slip_stiffness_n_per_percent: slip.longitudinal_n / 100.0,
                cornering_stiffness_n_per_deg: slip.cornering_n_per_rad.to_radians(),
                relaxation_lengths: tire.relaxation_lengths(fz0),
                rolling_radius_standstill_m: tire.effective_rolling_radius_m(fz0, 0.0),
                free_rolling_omega_radps: omega,
                rolling_radius_free_rolling_m: re,
            },
        }
    }

    /// The aligned table `tire info` prints.
    pub fn table(&self) -> String {
        let d = &self.description;
        let a = &self.at_nominal_load;
        let text = |label: &str, value: &str| (label.to_string(), value.to_string(), String::new());
        let num = |label: &str, value: f64, unit: &str| {
            (label.to_string(), fmt_num(value), unit.to_string())
        };
        let speed_from = match self.reference_speed_from {
            "LONGVL" => "m/s (LONGVL)".to_string(),
            _ => "m/s (no LONGVL in the file: default)".to_string(),
        };
        let general = vec![
            text("file", &self.file),
            text("model", &d.model),
            text("combined slip", or_dash(&d.combined_slip)),
            text("measured side", side(d.measured_side)),
            text("mounted side", side(d.mounted_side)),
            text("default slip mode", mode(d.default_mode)),
            num("nominal load Fz0", self.nominal_load_n, "N"),
            num("unloaded radius R0", self.unloaded_radius_m, "m"),
            num("vertical stiffness", self.vertical_stiffness_n_per_m, "N/m"),
            num(
                "low-speed threshold VXLOW",
                self.low_speed_threshold_mps,
                "m/s",
            ),
            num("reference speed", self.reference_speed_mps, &speed_from),
        ];
        let at_load = vec![
            num("peak friction mu_x", a.peak_friction.mu_x, ""),
            num("peak friction mu_y", a.peak_friction.mu_y, ""),
            num(
                "longitudinal slip stiffness",
                a.slip_stiffness.longitudinal_n,
                &format!(
                    "N per unit slip ({} N/%)",
                    fmt_num(a.longitudinal_slip_stiffness_n_per_percent)
                ),
            ),
            num(
                "cornering stiffness",
                a.slip_stiffness.cornering_n_per_rad,
                &format!("N/rad ({} N/deg)", fmt_num(a.cornering_stiffness_n_per_deg)),
            ),
            num(
                "relaxation length, longitudinal",
                a.relaxation_lengths.longitudinal_m,
                "m",
            ),
            num(
                "relaxation length, lateral",
                a.relaxation_lengths.lateral_m,
                "m",
            ),
            num(
                "rolling radius, standstill",
                a.rolling_radius_standstill_m,
                "m",
            ),
            num(
                "rolling radius, free rolling",
                a.rolling_radius_free_rolling_m,
                &format!(
                    "m (at {} m/s, {} rad/s)",
                    fmt_num(self.reference_speed_mps),
                    fmt_num(a.free_rolling_omega_radps)
                ),
            ),
        ];
        const INDENT: &str = "  ";
        let label_w = general
            .iter()
            .map(|r| r.0.len())
            .chain(at_load.iter().map(|r| INDENT.len() + r.0.len()))
            .max()
            .unwrap_or(0)
            + 2;
        let all = general.iter().chain(&at_load);
        let value_w = all
            .filter(|r| !r.2.is_empty())
            .map(|r| r.1.len())
            .max()
            .unwrap_or(0)
            + 1;
        let line =
            |out: &mut String, (label, value, unit): &(String, String, String), indent: &str| {
                let lw = label_w - indent.len();
                let row = if unit.is_empty() {
                    format!("{indent}{label:<lw$}{value}")
                } else {
                    format!("{indent}{label:<lw$}{value:<value_w$}{unit}")
                };
                out.push_str(row.trim_end());
                out.push('\n');
            };
        let mut out = String::new();
        for r in &general {
            line(&mut out, r, "");
        }
        out.push_str(&format!(
            "\nat Fz0 = {} N, zero camber, the file's road:\n",
            fmt_num(a.fz_n)
        ));
        for r in &at_load {
            line(&mut out, r, INDENT);
        }
        out.push_str("\nnotes:");
        if d.notes.is_empty() {
            out.push_str(" (none)\n");
        } else {
            out.push('\n');
            for n in &d.notes {
                out.push_str(&format!("  - {n}\n"));
            }
        }
        out
    }
}

/// Spin rate and effective rolling radius of free rolling at speed `v_mps`: the fixed point
/// of `omega = v / R_e(fz, omega)`, started from the unloaded radius.
fn free_rolling(tire: &impl TireModel, fz_n: f64, v_mps: f64) -> (f64, f64) {
    let r0 = tire.unloaded_radius_m();
    if !(r0 > 0.0 && r0.is_finite()) {
        return (0.0, tire.effective_rolling_radius_m(fz_n, 0.0));
    }
    let mut re = r0;
    let mut omega = v_mps / r0;
    for _ in 0..50 {
        let next = tire.effective_rolling_radius_m(fz_n, omega);
        if !(next > 0.0 && next.is_finite()) {
            return (omega, next);
        }
        let converged = (next - re).abs() <= 1e-12 * re;
        re = next;
        omega = v_mps / re;
        if converged {
            break;
        }
    }
    (omega, re)
}

fn side(s: Side) -> &'static str {
    match s {
        Side::Left => "left",
        Side::Right => "right",
    }
}

fn mode(m: SlipMode) -> &'static str {
    match m {
        SlipMode::Pure => "pure",
        SlipMode::Combined => "combined",
    }
}

fn or_dash(s: &str) -> &str {
    if s.trim().is_empty() {
        "-"
    } else {
        s
    }
}

/// A number for reading: 6 significant digits, no trailing zeros.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return v.to_string();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..9).contains(&mag) {
        return format!("{v:.5e}");
    }
    let decimals = (5 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Run `tire info`.
pub fn run(args: &InfoArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let loaded = load(&args.file, args.side)?;
    let info = TireInfo::new(args.file.display().to_string(), &loaded);
    if args.json {
        serde_json::to_writer_pretty(&mut *out, &info)?;
        writeln!(out)?;
    } else {
        out.write_all(info.table().as_bytes())?;
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_well() {
        assert_eq!(fmt_num(4000.0), "4000");
        assert_eq!(fmt_num(0.3406), "0.3406");
        assert_eq!(fmt_num(200000.0), "200000");
        assert_eq!(fmt_num(1.0 / 3.0), "0.333333");
        assert_eq!(fmt_num(-872.664_6), "-872.665");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(1.5e-7), "1.50000e-7");
    }
}
