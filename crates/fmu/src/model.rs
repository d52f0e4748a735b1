//! What the C functions drive: a [`Model`], the plant ([`crate::plant::Plant`]) or a
//! stability controller ([`crate::controller_model::ControllerModel`]), behind one
//! interface so both FMI versions' functions serve either.

use crate::plant::{Phase, Plant, Snapshot};

/// A model an FMU instance runs: variables by value reference, the FMI co-simulation
/// phases, communication steps, and (where it can) its state saved and restored.
pub trait Model: Send {
    /// Back to the start values, instantiated (fmi2Reset, fmi3Reset).
    fn reset(&mut self);
    /// Set the start time, s.
    fn set_start_time(&mut self, start_time_s: f64) -> Result<(), String>;
    /// Enter initialization mode.
    fn enter_initialization(&mut self) -> Result<(), String>;
    /// Leave initialization mode.
    fn exit_initialization(&mut self) -> Result<(), String>;
    /// Terminate.
    fn terminate(&mut self) -> Result<(), String>;
    /// Set a variable.
    fn set(&mut self, vr: u32, value: f64) -> Result<(), String>;
    /// Read a variable.
    fn get(&mut self, vr: u32) -> Result<f64, String>;
    /// Advance from `time_s` by `h_s`; the time reached, s.
    fn do_step(&mut self, time_s: f64, h_s: f64) -> Result<f64, String>;
    /// The model's time, s.
    fn time_s(&self) -> f64;
    /// What the importer may do now.
    fn phase(&self) -> Phase;
    /// Its state, to restore later (`Err`: this model cannot).
    fn snapshot(&self) -> Result<Snapshot, String>;
    /// Restore a state [`Model::snapshot`] made.
    fn restore(&mut self, snapshot: &Snapshot) -> Result<(), String>;
}

impl Model for Plant {
    fn reset(&mut self) {
        Plant::reset(self);
    }
    fn set_start_time(&mut self, start_time_s: f64) -> Result<(), String> {
        Plant::set_start_time(self, start_time_s)
    }
    fn enter_initialization(&mut self) -> Result<(), String> {
        Plant::enter_initialization(self)
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        Plant::exit_initialization(self)
    }
    fn terminate(&mut self) -> Result<(), String> {
        Plant::terminate(self)
    }
    fn set(&mut self, vr: u32, value: f64) -> Result<(), String> {
        Plant::set(self, vr, value)
    }
    fn get(&mut self, vr: u32) -> Result<f64, String> {
        Plant::get(self, vr)
    }
    fn do_step(&mut self, time_s: f64, h_s: f64) -> Result<f64, String> {
        Plant::do_step(self, time_s, h_s)
    }
    fn time_s(&self) -> f64 {
        self.state().time_s
    }
    fn phase(&self) -> Phase {
        Plant::phase(self)
    }
    fn snapshot(&self) -> Result<Snapshot, String> {
        Ok(Plant::snapshot(self))
    }
    fn restore(&mut self, snapshot: &Snapshot) -> Result<(), String> {
        Plant::restore(self, snapshot);
        Ok(())
    }
}

/// The phase checks both models share: `Err` naming `what` unless the phase is one of
/// `allowed`.
pub fn expect_phase(phase: Phase, allowed: &[Phase], what: &str) -> Result<(), String> {
    if allowed.contains(&phase) {
        Ok(())
    } else {
        Err(format!(
            "cannot {what} in {phase:?} mode (allowed in {allowed:?})"
        ))
    }
}
