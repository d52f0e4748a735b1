//! `tire eval`: forces and moments over the full grid of the swept options, as CSV.

use std::io::Write;

use serde::Serialize;
use yawlab_tire::{TireInput, TireModel};

use crate::grid::Grid;
use crate::tire_cmd::{load, slip_mode, EvalArgs};

/// One CSV row; the field names are the header.
#[derive(Debug, Serialize)]
struct Row {
    fz: f64,
    kappa: f64,
    alpha: f64,
    gamma: f64,
    fx: f64,
    fy: f64,
    mz: f64,
    mx: f64,
    my: f64,
}

/// The CSV header `tire eval` writes.
pub const HEADER: &str = "fz,kappa,alpha,gamma,fx,fy,mz,mx,my";

/// Run `tire eval`.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let loaded = load(&args.file, args.side)?;
    let tire = &loaded.tire;
    let fz = args
        .fz
        .clone()
        .unwrap_or_else(|| Grid::single(tire.nominal_load_n()));
    let vx = args.vx.unwrap_or_else(|| loaded.reference_speed_mps());
    let mode = slip_mode(args.mode);

    let mut csv = csv::Writer::from_writer(out);
    for &fz_n in fz.values() {
        for &kappa in args.kappa.values() {
            for &alpha_rad in args.alpha.values() {
                for &gamma_rad in args.gamma.values() {
                    let input = TireInput {
                        fz_n,
                        kappa,
                        alpha_rad,
                        gamma_rad,
                        vx_mps: vx,
                        mu: args.mu,
                    };
                    let f = match mode {
                        Some(m) => tire.evaluate(&input, m),
                        None => tire.forces(&input),
                    };
                    csv.serialize(Row {
                        fz: fz_n,
                        kappa,
                        alpha: alpha_rad,
                        gamma: gamma_rad,
                        fx: f.fx_n,
                        fy: f.fy_n,
                        mz: f.mz_nm,
                        mx: f.mx_nm,
                        my: f.my_nm,
                    })?;
                }
            }
        }
    }
    csv.flush()?;
    Ok(())
}
