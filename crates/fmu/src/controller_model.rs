//! A stability controller behind the FMU (`fmu export --controller pid`): its inputs are the
//! signals of the harness's naming convention (`yawlab_controllers::fmu::signals`), its
//! outputs the per-wheel commands and the telemetry, so `--controller fmu:PATH` runs it as
//! the harness runs the controller itself.
//!
//! Discrete time with direct feed-through: the outputs at a communication point are the
//! controller's update from the inputs set at that point and its state there (computed on a
//! copy when first read); a step to the next point keeps that update. The time the
//! controller sees is the FMU's, the communication point.

use std::sync::OnceLock;

use yawlab_controllers::fmu::signals::{from_values, outputs, signals};
use yawlab_controllers::CopyableController;
use yawlab_sim::{ActuatorCommand, ControllerTelemetry};

use crate::model::{expect_phase, Model};
use crate::plant::{Phase, Snapshot};
use crate::variables::{Causality, Kind, Variable};

/// Value reference of the first input.
pub const INPUT_VR: u32 = 100;
/// Value reference of the first output.
pub const OUTPUT_VR: u32 = 200;

/// The unit of a convention name, from its suffix.
fn unit(name: &str) -> &'static str {
    [
        ("_mps2", "m/s2"),
        ("_radps", "rad/s"),
        ("_mps", "m/s"),
        ("_rad", "rad"),
        ("_nm", "N.m"),
        ("_s", "s"),
    ]
    .iter()
    .find(|(suffix, _)| name.ends_with(suffix))
    .map_or("", |(_, u)| u)
}

/// The controller FMU's variables: time, the signals it reads (all but `time_s`: its time
/// is the communication point), the outputs it gives.
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut v = vec![Variable::time()];
        for (i, (name, _)) in signals().iter().enumerate() {
            if name == "time_s" {
                continue;
            }
            let description = if name.ends_with("_valid") {
                "1 when the value beside it is given, else 0".to_string()
            } else {
                format!("The harness's {name}")
            };
            v.push(Variable {
                unit: unit(name),
                name: name.clone(),
                vr: INPUT_VR + i as u32,
                causality: Causality::Input,
                description,
                start: Some(0.0),
                min: None,
                max: None,
                kind: Kind::Signal(i),
            });
        }
        for (i, (name, _)) in outputs().iter().enumerate() {
            v.push(Variable {
                unit: unit(name),
                description: format!("The controller's {name}"),
                name: name.clone(),
                vr: OUTPUT_VR + i as u32,
                causality: Causality::Output,
                start: None,
                min: None,
                max: None,
                kind: Kind::Command(i),
            });
        }
        v
    })
}

fn variable(vr: u32) -> Result<&'static Variable, String> {
    let t = variables();
    t.binary_search_by_key(&vr, |v| v.vr)
        .map(|i| &t[i])
        .map_err(|_| format!("no variable has value reference {vr}"))
}

/// The controller and where it stands.
pub struct ControllerModel {
    initial: Box<dyn CopyableController>,
    controller: Box<dyn CopyableController>,
    /// The values of every signal of `signals()` (`time_s` is the FMU's time).
    inputs: Vec<f64>,
    /// The update from the current inputs at the current point, on a copy, once read.
    pending: Option<(
        Box<dyn CopyableController>,
        ActuatorCommand,
        ControllerTelemetry,
    )>,
    time_s: f64,
    phase: Phase,
    time_index: usize,
}

impl ControllerModel {
    /// The controller at its start, instantiated.
    pub fn new(controller: Box<dyn CopyableController>) -> Self {
        let signals = signals();
        let time_index = signals
            .iter()
            .position(|(n, _)| n == "time_s")
            .expect("the convention has time_s");
        let mut initial = controller;
        initial.reset();
        Self {
            controller: initial.boxed_copy(),
            initial,
            inputs: vec![0.0; signals.len()],
            pending: None,
            time_s: 0.0,
            phase: Phase::Instantiated,
            time_index,
        }
    }

    fn update(
        &mut self,
    ) -> &(
        Box<dyn CopyableController>,
        ActuatorCommand,
        ControllerTelemetry,
    ) {
        if self.pending.is_none() {
            self.inputs[self.time_index] = self.time_s;
            let (sensors, driver) = from_values(&self.inputs);
            let mut next = self.controller.boxed_copy();
            let command = next.update(&sensors, &driver);
            let telemetry = next.telemetry();
            self.pending = Some((next, command, telemetry));
        }
        self.pending.as_ref().expect("computed above")
    }
}

impl Model for ControllerModel {
    fn reset(&mut self) {
        self.controller = self.initial.boxed_copy();
        self.inputs.iter_mut().for_each(|x| *x = 0.0);
        self.pending = None;
        self.time_s = 0.0;
        self.phase = Phase::Instantiated;
    }

    fn set_start_time(&mut self, start_time_s: f64) -> Result<(), String> {
        if !start_time_s.is_finite() {
            return Err(format!("the start time {start_time_s} s is not finite"));
        }
        expect_phase(
            self.phase,
            &[Phase::Instantiated, Phase::Initialization],
            "set the start time",
        )?;
        self.time_s = start_time_s;
        self.pending = None;
        Ok(())
    }

    fn enter_initialization(&mut self) -> Result<(), String> {
        expect_phase(
            self.phase,
            &[Phase::Instantiated],
            "enter initialization mode",
        )?;
        self.phase = Phase::Initialization;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        expect_phase(
            self.phase,
            &[Phase::Initialization],
            "exit initialization mode",
        )?;
        self.phase = Phase::Step;
        Ok(())
    }

    fn terminate(&mut self) -> Result<(), String> {
        expect_phase(
            self.phase,
            &[Phase::Step, Phase::Initialization],
            "terminate",
        )?;
        self.phase = Phase::Terminated;
        Ok(())
    }

    fn set(&mut self, vr: u32, value: f64) -> Result<(), String> {
        let v = variable(vr)?;
        let Kind::Signal(i) = v.kind else {
            return Err(format!(
                "{} (value reference {vr}) is not an input: it cannot be set",
                v.name
            ));
        };
        if self.phase == Phase::Terminated {
            return Err(format!("input {} is set after terminate", v.name));
        }
        if !value.is_finite() {
            return Err(format!("input {} = {value} is not finite", v.name));
        }
        // Bit for bit: -0.0 == 0.0, but a controller may tell them apart (`signum`), so a
        // zero that changed sign is a new input too.
        if self.inputs[i].to_bits() != value.to_bits() {
            self.inputs[i] = value;
            self.pending = None;
        }
        Ok(())
    }

    fn get(&mut self, vr: u32) -> Result<f64, String> {
        let v = variable(vr)?;
        Ok(match v.kind {
            Kind::Time => self.time_s,
            Kind::Signal(i) => self.inputs[i],
            Kind::Command(i) => {
                let (name, output) = outputs().get(i).ok_or_else(|| format!("no output {i}"))?;
                let (_, command, telemetry) = self.update();
                let x = output.value(command, telemetry);
                if !x.is_finite() {
                    return Err(format!("the controller's {name} is {x}"));
                }
                x
            }
            _ => return Err(format!("{} is not a controller variable", v.name)),
        })
    }

    fn do_step(&mut self, time_s: f64, h_s: f64) -> Result<f64, String> {
        expect_phase(self.phase, &[Phase::Step], "step")?;
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(format!("the communication step size {h_s} s is not > 0"));
        }
        let now = self.time_s;
        if !time_s.is_finite() || (time_s - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(format!(
                "the communication point {time_s} s is not the FMU's time {now} s"
            ));
        }
        self.update();
        let (next, _, _) = self.pending.take().expect("updated above");
        self.controller = next;
        // The importer's point plus its step: bit for bit the next point it computed.
        self.time_s = time_s + h_s;
        Ok(self.time_s)
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn phase(&self) -> Phase {
        self.phase
    }

    fn snapshot(&self) -> Result<Snapshot, String> {
        Err("a controller FMU cannot save its state (canGetAndSetFMUstate is false)".into())
    }

    fn restore(&mut self, _snapshot: &Snapshot) -> Result<(), String> {
        Err("a controller FMU cannot restore a state (canGetAndSetFMUstate is false)".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An input that turns from -0.0 to 0.0 is taken: the controller reads the sign of a
    /// zero (`signum`), so the FMU must not keep the old one (it did: the PID FMU then chose
    /// the other wheel where the sedan's quantised yaw rate read 0.0).
    #[test]
    fn a_zero_that_changed_sign_is_a_new_input() {
        let car = yawlab_vehicle::load_vehicle("sedan").unwrap();
        let pid = yawlab_controllers::build_copyable("pid", &car, &toml::Table::new()).unwrap();
        let mut m = ControllerModel::new(pid);
        let yaw = variables()
            .iter()
            .find(|v| v.name == "yaw_rate_radps")
            .expect("the yaw-rate input")
            .vr;
        m.set(yaw, -0.0).unwrap();
        assert!(m.get(yaw).unwrap().is_sign_negative());
        m.set(yaw, 0.0).unwrap();
        assert!(m.get(yaw).unwrap().is_sign_positive());
    }
}
