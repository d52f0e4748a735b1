//! yawlab's command-line tools. The `tire` binary is a thin shell over [`tire_cmd`], the
//! `compare` binary over [`compare`].
//!
//! - [`grid`]: values of a swept option (number, comma list, `start:stop:count`).
//! - [`tire_cmd`]: the `tire` command line (clap), loading a file, dispatch.
//! - [`eval`]: `tire eval`, forces over a grid as CSV.
//! - [`info`]: `tire info`, the key figures of a file.
//! - [`compare`]: `compare`, agreement of two traces per channel (r^2, RMS, max difference).
//! - [`bench_cmd`]: `bench`, a grid of controllers x maneuvers x conditions as a report.
#![warn(missing_docs)]

pub mod bench_cmd;
pub mod compare;
pub mod eval;
pub mod grid;
pub mod info;
pub mod maneuver_cmd;
pub mod tire_cmd;

/// The exit status of a command's run: 0 on success or a closed output pipe, else the error
/// (with its causes) on stderr and 1. Usage errors never get here: clap exits with 2.
pub fn finish(result: anyhow::Result<()>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_message(&e));
            std::process::ExitCode::from(1)
        }
    }
}

/// True when an error is a closed output pipe (`tire eval ... | head`): not worth reporting.
pub fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            || e.downcast_ref::<csv::Error>().is_some_and(|c| {
                matches!(c.kind(), csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::BrokenPipe)
            })
            || e.downcast_ref::<serde_json::Error>()
                .and_then(|j| j.io_error_kind())
                .is_some_and(|k| k == std::io::ErrorKind::BrokenPipe)
    })
}

/// The message of an error and of its causes, each cause once: causes whose text the message
/// already shows (as `TireError::Io` does with the OS error) are not repeated.
pub fn error_message(err: &anyhow::Error) -> String {
    let mut msg = err.to_string();
    for cause in err.chain().skip(1) {
        let text = cause.to_string();
        if !msg.contains(&text) {
            msg.push_str(": ");
            msg.push_str(&text);
        }
    }
    msg
}
