//! The Rerun SDK side: what is logged where (see the crate docs and `ENTITY_PATHS`).

use std::path::Path;

use re_sdk::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial2DView, Tabs, TimeSeriesView, Vertical,
};
use re_sdk::log::TimeColumn;
use re_sdk::{RecordingStream, RecordingStreamBuilder};
use re_sdk_types::archetypes::{LineStrips2D, Points2D, Scalars, SeriesLines};
use yawlab_sim::{Course, Trace};

use crate::{signals, thin, BodyOutline, RecordError, APPLICATION_ID, BODY_RATE_HZ, TIMELINE};

const CONE_COLOR: [u8; 3] = [255, 140, 0];
const BOUNDARY_COLOR: [u8; 3] = [200, 200, 200];
const PATH_COLOR: [u8; 3] = [90, 200, 120];
const TRAJECTORY_COLOR: [u8; 3] = [80, 160, 255];
const BODY_COLOR: [u8; 3] = [235, 60, 60];

/// Plot colours of the wheels fl, fr, rl, rr.
const WHEEL_COLORS: [[u8; 3]; 4] = [[230, 70, 70], [70, 180, 70], [70, 120, 230], [240, 160, 40]];
const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// Plot colours of the other signals: the measured or true value, a reference, request or
/// estimate beside it, and the controller's reference (beside the single-track one).
const SIGNAL_COLOR: [u8; 3] = [70, 120, 230];
const SECOND_COLOR: [u8; 3] = [240, 160, 40];
const THIRD_COLOR: [u8; 3] = [70, 180, 70];

/// The line colour of a signal: the wheel's, or by its role in a shared plot.
fn signal_color(path: &str) -> [u8; 3] {
    if let Some(w) = WHEELS.iter().position(|w| path.contains(&format!("/{w}/"))) {
        return WHEEL_COLORS[w];
    }
    match path {
        "signals/yaw_rate/reference_degps"
        | "signals/sideslip/estimate_deg"
        | "signals/yaw_moment/requested_nm" => SECOND_COLOR,
        "signals/yaw_rate/controller_reference_degps" => THIRD_COLOR,
        _ => SIGNAL_COLOR,
    }
}

/// A 2D view point: world (x, y) with y flipped for Rerun's y-down 2D views.
fn view_point((x, y): (f64, f64)) -> [f32; 2] {
    [x as f32, -y as f32]
}

pub(crate) fn write(
    path: &Path,
    recording_name: &str,
    trace: &Trace,
    course: &Course,
    body: BodyOutline,
) -> Result<(), RecordError> {
    let fail = |action: &'static str| {
        move |e: &dyn std::fmt::Display| RecordError::Rerun {
            action,
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    };
    let rec = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_name(recording_name)
        // The caller asked for a file: the RERUN=off environment variable does not apply.
        .enabled(true)
        .with_default_blueprint(blueprint())
        .save(path)
        .map_err(|e| fail("create")(&e))?;
    // Only the simulated time: no wall-clock `log_time` / `log_tick` timelines.
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);

    log_all(&rec, trace, course, body).map_err(|e| fail("write")(&*e))?;

    rec.flush_blocking().map_err(|e| fail("flush")(&e))?;
    // Dropping the last handle ends the stream: the file sink writes the footer and closes
    // the file before this returns.
    drop(rec);
    Ok(())
}

type LogResult = Result<(), Box<dyn std::error::Error + Send + Sync>>;

fn log_all(rec: &RecordingStream, trace: &Trace, course: &Course, body: BodyOutline) -> LogResult {
    log_course(rec, course)?;
    if trace.is_empty() {
        return Ok(());
    }
    log_car(rec, trace, body)?;
    log_signals(rec, trace)
}

fn log_course(rec: &RecordingStream, course: &Course) -> LogResult {
    if !course.cones.is_empty() {
        rec.log_static(
            "world/course/cones",
            &Points2D::new(course.cones.iter().map(|c| view_point((c.x_m, c.y_m))))
                .with_radii([0.15])
                .with_colors([CONE_COLOR])
                .with_draw_order(10.0),
        )?;
    }
    let boundaries: Vec<Vec<[f32; 2]>> = course
        .boundaries
        .iter()
        .filter(|b| b.len() >= 2)
        .map(|b| b.iter().copied().map(view_point).collect())
        .collect();
    if !boundaries.is_empty() {
        rec.log_static(
            "world/course/boundaries",
            &LineStrips2D::new(boundaries)
                .with_radii([0.05])
                .with_colors([BOUNDARY_COLOR])
                .with_draw_order(5.0),
        )?;
    }
    if let Some(p) = &course.path {
        let strip: Vec<[f32; 2]> = p.points().iter().copied().map(view_point).collect();
        rec.log_static(
            "world/course/path",
            &LineStrips2D::new([strip])
                .with_radii([0.03])
                .with_colors([PATH_COLOR])
                .with_draw_order(6.0),
        )?;
    }
    Ok(())
}

fn log_car(rec: &RecordingStream, trace: &Trace, body: BodyOutline) -> LogResult {
    let t = trace.time();
    let (x, y, yaw) = (
        trace.channel("x_m"),
        trace.channel("y_m"),
        trace.channel("yaw_rad"),
    );
    let kept = thin(t, BODY_RATE_HZ);

    let trajectory: Vec<[f32; 2]> = kept.iter().map(|&i| view_point((x[i], y[i]))).collect();
    rec.log_static(
        "world/car/trajectory",
        &LineStrips2D::new([trajectory])
            .with_radii([0.05])
            .with_colors([TRAJECTORY_COLOR])
            .with_draw_order(20.0),
    )?;

    // Two strips a sample: the closed outline and a line from the CG to the front.
    let mut strips: Vec<Vec<[f32; 2]>> = Vec::with_capacity(2 * kept.len());
    for &i in &kept {
        let c = body.corners(x[i], y[i], yaw[i]);
        let mut outline: Vec<[f32; 2]> = c.iter().copied().map(view_point).collect();
        outline.push(outline[0]);
        strips.push(outline);
        let front = (0.5 * (c[0].0 + c[1].0), 0.5 * (c[0].1 + c[1].1));
        strips.push(vec![view_point((x[i], y[i])), view_point(front)]);
    }
    rec.log_static(
        "world/car/body",
        &LineStrips2D::update_fields()
            .with_radii([0.04])
            .with_colors([BODY_COLOR])
            .with_draw_order(30.0),
    )?;
    rec.send_columns(
        "world/car/body",
        [TimeColumn::new_duration_secs(
            TIMELINE,
            kept.iter().map(|&i| t[i]),
        )],
        LineStrips2D::update_fields()
            .with_strips(strips)
            .columns(vec![2; kept.len()])?,
    )?;
    Ok(())
}

fn log_signals(rec: &RecordingStream, trace: &Trace) -> LogResult {
    let time = trace.time();
    for s in signals() {
        let style = SeriesLines::new()
            .with_names([s.label])
            .with_widths([1.5])
            .with_colors([signal_color(s.path)]);
        rec.log_static(s.path, &style)?;
        let values = trace.channel(s.channel).iter().map(|v| v * s.scale);
        rec.send_columns(
            s.path,
            [TimeColumn::new_duration_secs(
                TIMELINE,
                time.iter().copied(),
            )],
            Scalars::new(values).columns_of_unit_batches()?,
        )?;
    }
    Ok(())
}

/// The default layout: the 2D view on the left, tabs of plots on the right.
fn blueprint() -> Blueprint {
    let plot = |name: &str, origin: &str| -> ContainerLike {
        TimeSeriesView::new(name)
            .with_origin(format!("/{origin}"))
            .into()
    };
    let per_wheel = |name: &str, quantity: &str| -> ContainerLike {
        TimeSeriesView::new(name)
            .with_origin("/signals/wheels")
            .with_contents(
                WHEELS
                    .iter()
                    .map(|w| format!("+ /signals/wheels/{w}/{quantity}")),
            )
            .into()
    };
    let vehicle = Vertical::new([
        plot("steering, deg", "signals/steering"),
        plot("speed, km/h", "signals/speed"),
        plot(
            "yaw rate, single-track and controller references, deg/s",
            "signals/yaw_rate",
        ),
        plot(
            "sideslip and the controller's estimate, deg",
            "signals/sideslip",
        ),
        plot(
            "lateral acceleration, m/s²",
            "signals/lateral_acceleration_mps2",
        ),
        plot("distance from the path, m", "signals/lateral_error_m"),
    ])
    .with_name("vehicle");
    let controller = Vertical::new([
        plot(
            "yaw moment requested and applied, N·m",
            "signals/yaw_moment",
        ),
        per_wheel("drive-torque change commanded, N·m", "drive_delta_nm"),
        per_wheel("brake-torque change commanded, N·m", "brake_delta_nm"),
        plot("friction estimate mu", "signals/controller/mu_estimate"),
        plot(
            "understeer deceleration asked, m/s²",
            "signals/controller/deceleration_request_mps2",
        ),
    ])
    .with_name("controller");
    let solver = Vertical::new([
        plot(
            "solver status (0 none, 1 solved, 2 almost, 3 not solved)",
            "signals/controller/solver_status",
        ),
        plot("solver iterations", "signals/controller/solver_iterations"),
        plot("solver time, ms", "signals/controller/solver_time_ms"),
    ])
    .with_name("solver");
    let torques = Vertical::new([
        per_wheel("drive torque at the wheel, N·m", "drive_torque_nm"),
        per_wheel("brake torque at the wheel, N·m", "brake_torque_nm"),
    ])
    .with_name("wheel torques");
    let forces = Vertical::new([
        per_wheel("Fz, N", "fz_n"),
        per_wheel("Fx, N", "fx_n"),
        per_wheel("Fy, N", "fy_n"),
    ])
    .with_name("tire forces");
    let slips = Vertical::new([
        per_wheel("longitudinal slip kappa", "kappa"),
        per_wheel("slip angle alpha, deg", "alpha_deg"),
    ])
    .with_name("tire slips");
    let top_down = Spatial2DView::new("top-down (x right, y up), m").with_origin("/world");
    Blueprint::new(
        Horizontal::new([
            top_down.into(),
            Tabs::new([
                vehicle.into(),
                controller.into(),
                solver.into(),
                torques.into(),
                forces.into(),
                slips.into(),
            ])
            .into(),
        ])
        .with_column_shares([1.0, 1.0]),
    )
}
