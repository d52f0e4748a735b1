//! The plant behind the FMU, in safe Rust: parameters and inputs by value reference, the
//! communication step as whole plant steps, outputs, and the state to save and restore.
//! Every refusal is an `Err` with the reason in words; the C functions turn it into an FMI
//! error status and a log message.

use yawlab_vehicle::{
    Road, Vehicle, VehicleInput, VehicleOutputs, VehicleState, DEFAULT_STEP_S, STATE_LEN,
};

use crate::variables::{by_vr, Causality, Kind, Parameter, Variable, INPUTS, PARAMETERS};

/// The plant step, s: a communication step is a whole number of these.
pub const PLANT_STEP_S: f64 = DEFAULT_STEP_S;

/// What the importer may do now (the FMI co-simulation states this FMU distinguishes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// After instantiation or reset: parameters and inputs may be set.
    Instantiated,
    /// Between entering and exiting initialization mode: the same, and outputs read.
    Initialization,
    /// Stepping.
    Step,
    /// After terminate: outputs may be read.
    Terminated,
}

/// The plant and where it stands.
#[derive(Clone, Debug)]
pub struct Plant {
    vehicle: Vehicle,
    parameters: [f64; PARAMETERS],
    inputs: [f64; INPUTS],
    road: Road,
    state: VehicleState,
    start_time_s: f64,
    phase: Phase,
    /// Outputs at the current state and inputs, computed when first read.
    outputs: Option<VehicleOutputs>,
}

/// What [`Plant::snapshot`] saves: everything a step depends on.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    parameters: [f64; PARAMETERS],
    inputs: [f64; INPUTS],
    state: VehicleState,
    start_time_s: f64,
    phase: Phase,
}

/// Bytes a serialized [`Snapshot`] starts with (format and version).
const SNAPSHOT_MAGIC: &[u8; 8] = b"yawlab1\0";
/// Length of a serialized [`Snapshot`], bytes.
pub const SNAPSHOT_BYTES: usize = 8 + 8 * (PARAMETERS + INPUTS + STATE_LEN + 3);

impl Plant {
    /// A plant at the variables' start values, in [`Phase::Instantiated`].
    pub fn new(vehicle: Vehicle) -> Self {
        let mut parameters = [0.0; PARAMETERS];
        let mut inputs = [0.0; INPUTS];
        for v in crate::variables::variables() {
            match v.kind {
                Kind::Parameter(p) => parameters[p as usize] = v.start.unwrap_or(0.0),
                Kind::Input(i) => inputs[i] = v.start.unwrap_or(0.0),
                _ => {}
            }
        }
        let mut plant = Self {
            state: VehicleState::default(),
            vehicle,
            parameters,
            inputs,
            road: Road::default(),
            start_time_s: 0.0,
            phase: Phase::Instantiated,
            outputs: None,
        };
        plant.start(0.0);
        plant
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The state now.
    pub fn state(&self) -> &VehicleState {
        &self.state
    }

    /// The road the parameters describe.
    pub fn road(&self) -> &Road {
        &self.road
    }

    /// Back to the start values, [`Phase::Instantiated`] (fmi2Reset, fmi3Reset).
    pub fn reset(&mut self) {
        *self = Self::new(self.vehicle.clone());
    }

    /// Set the start time, s (fmi2SetupExperiment, fmi3EnterInitializationMode).
    pub fn set_start_time(&mut self, start_time_s: f64) -> Result<(), String> {
        if !start_time_s.is_finite() {
            return Err(format!("the start time {start_time_s} s is not finite"));
        }
        if self.phase == Phase::Step || self.phase == Phase::Terminated {
            return Err("the start time is set before the simulation starts".into());
        }
        self.start(start_time_s);
        Ok(())
    }

    /// Enter initialization mode.
    pub fn enter_initialization(&mut self) -> Result<(), String> {
        self.expect(&[Phase::Instantiated], "enter initialization mode")?;
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// Leave initialization mode: the simulation starts from the parameters.
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        self.expect(&[Phase::Initialization], "exit initialization mode")?;
        self.start(self.start_time_s);
        self.phase = Phase::Step;
        Ok(())
    }

    /// Terminate.
    pub fn terminate(&mut self) -> Result<(), String> {
        self.expect(&[Phase::Step, Phase::Initialization], "terminate")?;
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Set a variable. Parameters only before the simulation starts; inputs at any time
    /// before terminate; outputs and time never. Values outside the variable's range, or not
    /// finite, are refused.
    pub fn set(&mut self, vr: u32, value: f64) -> Result<(), String> {
        let v = variable(vr)?;
        match v.kind {
            Kind::Parameter(p) => {
                if !matches!(self.phase, Phase::Instantiated | Phase::Initialization) {
                    return Err(format!(
                        "parameter {} is fixed once the simulation runs: set it before \
                         leaving initialization mode",
                        v.name
                    ));
                }
                check_range(v, value)?;
                self.parameters[p as usize] = value;
                self.start(self.start_time_s);
            }
            Kind::Input(i) => {
                if self.phase == Phase::Terminated {
                    return Err(format!("input {} is set after terminate", v.name));
                }
                check_range(v, value)?;
                // Bit for bit, as the controller FMU's inputs: a zero that changed sign
                // is a new input.
                if self.inputs[i].to_bits() != value.to_bits() {
                    self.inputs[i] = value;
                    self.outputs = None;
                }
            }
            Kind::Time | Kind::Output(_) | Kind::Wheel(..) | Kind::Signal(_) | Kind::Command(_) => {
                return Err(format!(
                    "{} (value reference {vr}) is an {}: it cannot be set",
                    v.name,
                    if v.causality == Causality::Independent {
                        "independent variable"
                    } else {
                        "output"
                    }
                ));
            }
        }
        Ok(())
    }

    /// Read a variable.
    pub fn get(&mut self, vr: u32) -> Result<f64, String> {
        let v = variable(vr)?;
        Ok(match v.kind {
            Kind::Time => self.state.time_s,
            Kind::Parameter(p) => self.parameters[p as usize],
            Kind::Input(i) => self.inputs[i],
            Kind::Output(get) => get(self.outputs()),
            Kind::Wheel(get, i) => get(&self.outputs().wheels)[i],
            Kind::Signal(_) | Kind::Command(_) => {
                return Err(format!("{} is not a plant variable", v.name))
            }
        })
    }

    /// The outputs at the current state and inputs.
    pub fn outputs(&mut self) -> &VehicleOutputs {
        if self.outputs.is_none() {
            let input = self.input();
            self.outputs = Some(self.vehicle.outputs(&self.state, &input, &self.road));
        }
        self.outputs.as_ref().expect("computed above")
    }

    /// The plant's input from the input variables.
    pub fn input(&self) -> VehicleInput {
        let u = &self.inputs;
        VehicleInput {
            steering_wheel_angle_rad: u[0],
            steer_addition_rad: u[1],
            drive_torque_nm: [u[2], u[3], u[4], u[5]],
            brake_torque_nm: [u[6], u[7], u[8], u[9]],
        }
    }

    /// Advance from `time_s` (s, the importer's current communication point) by `h_s`
    /// (s, a whole number of plant steps, within 1e-9 relative), the inputs held.
    /// Returns the time reached, s. A state that stops being finite is an error (the
    /// state stays where it was).
    pub fn do_step(&mut self, time_s: f64, h_s: f64) -> Result<f64, String> {
        self.expect(&[Phase::Step], "step")?;
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(format!("the communication step size {h_s} s is not > 0"));
        }
        let steps = (h_s / PLANT_STEP_S).round();
        if steps < 1.0 || (steps * PLANT_STEP_S - h_s).abs() > 1e-9 * h_s {
            return Err(format!(
                "the communication step size {h_s} s is not a whole number of the plant's \
                 {PLANT_STEP_S} s steps"
            ));
        }
        let now = self.state.time_s;
        if !time_s.is_finite() || (time_s - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(format!(
                "the communication point {time_s} s is not the FMU's time {now} s (to go \
                 back, restore a saved FMU state)"
            ));
        }
        let input = self.input();
        let mut next = self.state;
        for _ in 0..steps as u64 {
            self.vehicle
                .step(&mut next, &input, &self.road, PLANT_STEP_S);
        }
        if !next.is_finite() {
            return Err(format!(
                "the plant's state stopped being finite in the step from {now} s (inputs \
                 {input:?}); the state stays at {now} s"
            ));
        }
        self.state = next;
        self.outputs = None;
        Ok(self.state.time_s)
    }

    /// Everything a step depends on, to restore later.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            parameters: self.parameters,
            inputs: self.inputs,
            state: self.state,
            start_time_s: self.start_time_s,
            phase: self.phase,
        }
    }

    /// Go back to a snapshot.
    pub fn restore(&mut self, s: &Snapshot) {
        self.parameters = s.parameters;
        self.inputs = s.inputs;
        self.start_time_s = s.start_time_s;
        self.road = road(&self.parameters);
        self.state = s.state;
        self.phase = s.phase;
        self.outputs = None;
    }

    fn expect(&self, phases: &[Phase], what: &str) -> Result<(), String> {
        crate::model::expect_phase(self.phase, phases, what)
    }

    /// The road and the initial state from the parameters, at `start_time_s`.
    fn start(&mut self, start_time_s: f64) {
        let p = &self.parameters;
        self.road = road(p);
        self.start_time_s = start_time_s;
        self.state = self.vehicle.initial_state(
            p[Parameter::InitialSpeed as usize],
            p[Parameter::InitialX as usize],
            p[Parameter::InitialY as usize],
            p[Parameter::InitialYaw as usize],
        );
        self.state.time_s = start_time_s;
        self.outputs = None;
    }
}

impl Snapshot {
    /// The snapshot as bytes: a magic tag, then little-endian f64s.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(SNAPSHOT_BYTES);
        out.extend_from_slice(SNAPSHOT_MAGIC);
        let phase = match self.phase {
            Phase::Instantiated => 0.0,
            Phase::Initialization => 1.0,
            Phase::Step => 2.0,
            Phase::Terminated => 3.0,
        };
        let state = self.state.to_array();
        let times = [self.state.time_s, self.start_time_s, phase];
        let numbers = self
            .parameters
            .iter()
            .chain(&self.inputs)
            .chain(&state)
            .chain(&times);
        for x in numbers {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out
    }

    /// Read [`Snapshot::to_bytes`]' output.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() != SNAPSHOT_BYTES || &bytes[..8] != SNAPSHOT_MAGIC {
            return Err(format!(
                "not a serialized yawlab plant state ({} bytes; expected {SNAPSHOT_BYTES} \
                 starting with {:?})",
                bytes.len(),
                String::from_utf8_lossy(SNAPSHOT_MAGIC)
            ));
        }
        let mut numbers = bytes[8..]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")));
        let mut take = || numbers.next().expect("length checked");
        let parameters = std::array::from_fn(|_| take());
        let inputs = std::array::from_fn(|_| take());
        let state: [f64; STATE_LEN] = std::array::from_fn(|_| take());
        let (time_s, start_time_s, phase) = (take(), take(), take());
        let phase = match phase {
            0.0 => Phase::Instantiated,
            1.0 => Phase::Initialization,
            2.0 => Phase::Step,
            3.0 => Phase::Terminated,
            other => return Err(format!("a serialized state with phase {other}")),
        };
        Ok(Self {
            parameters,
            inputs,
            state: VehicleState::from_array(&state, time_s),
            start_time_s,
            phase,
        })
    }
}

fn variable(vr: u32) -> Result<&'static Variable, String> {
    by_vr(vr).ok_or_else(|| format!("no variable has value reference {vr}"))
}

fn check_range(v: &Variable, value: f64) -> Result<(), String> {
    let (min, max) = (v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        let unit = if v.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", v.unit)
        };
        Err(format!(
            "{} = {value} is outside [{min}, {max}]{unit}",
            v.name
        ))
    }
}

fn road(p: &[f64; PARAMETERS]) -> Road {
    let (left, right) = (
        p[Parameter::MuLeft as usize],
        p[Parameter::MuRight as usize],
    );
    let mut road = if left == right {
        Road::uniform(left)
    } else {
        let mut r = Road::split_mu(left, right);
        if let yawlab_vehicle::Friction::SplitMu { split_y_m, .. } = &mut r.friction {
            *split_y_m = p[Parameter::SplitY as usize];
        }
        r
    };
    road.grade_rad = p[Parameter::Grade as usize];
    road
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{by_name, INPUT_VR, PARAMETER_VR};

    fn plant() -> Plant {
        Plant::new(yawlab_vehicle::load_vehicle("sedan").unwrap())
    }

    fn vr(name: &str) -> u32 {
        by_name(name).unwrap().vr
    }

    #[test]
    fn steps_as_the_vehicle_steps_and_restores_bit_for_bit() {
        let mut p = plant();
        p.set(vr("initial_speed_mps"), 20.0).unwrap();
        p.enter_initialization().unwrap();
        p.exit_initialization().unwrap();
        p.set(vr("steering_wheel_angle_rad"), 0.5).unwrap();
        p.set(vr("brake_command_fl_nm"), 300.0).unwrap();
        let vehicle = p.vehicle().clone();
        let mut s = vehicle.initial_state(20.0, 0.0, 0.0, 0.0);
        let input = p.input();
        for _ in 0..10 {
            vehicle.step(&mut s, &input, &Road::uniform(1.0), PLANT_STEP_S);
        }
        let t = p.do_step(0.0, 0.005).unwrap();
        let saved = p.snapshot();
        let bytes = saved.to_bytes();
        assert_eq!(bytes.len(), SNAPSHOT_BYTES);
        p.do_step(t, 0.005).unwrap();
        assert_eq!(p.state(), &s);
        assert_eq!(
            p.get(vr("yaw_rate_radps")).unwrap(),
            vehicle.outputs(&s, &input, p.road()).yaw_rate_radps
        );
        let after = *p.state();
        p.restore(&Snapshot::from_bytes(&bytes).unwrap());
        assert_eq!(p.snapshot(), saved);
        p.do_step(t, 0.005).unwrap();
        assert_eq!(p.state(), &after);
    }

    #[test]
    fn refusals_name_the_variable_the_value_and_the_rule() {
        let mut p = plant();
        let e = p.set(vr("mu_left"), f64::NAN).unwrap_err();
        assert!(e.contains("mu_left = NaN is outside [0, 2]"), "{e}");
        let e = p.set(vr("initial_speed_mps"), 1e9).unwrap_err();
        assert!(
            e.contains("initial_speed_mps = 1000000000 is outside"),
            "{e}"
        );
        assert!(p
            .set(INPUT_VR + 6, -1.0)
            .unwrap_err()
            .contains("brake_command_fl_nm = -1"));
        assert!(p.set(vr("x_m"), 1.0).unwrap_err().contains("is an output"));
        assert!(p
            .set(7777, 1.0)
            .unwrap_err()
            .contains("value reference 7777"));
        assert!(p
            .do_step(0.0, 0.001)
            .unwrap_err()
            .contains("cannot step in Instantiated"));
        p.enter_initialization().unwrap();
        p.exit_initialization().unwrap();
        let e = p.set(PARAMETER_VR, 0.5).unwrap_err();
        assert!(e.contains("parameter mu_left is fixed"), "{e}");
        assert!(p
            .do_step(0.0, 0.0015)
            .unwrap_err()
            .contains("not a whole number"));
        assert!(p
            .do_step(0.5, 0.001)
            .unwrap_err()
            .contains("not the FMU's time 0 s"));
        assert!(Snapshot::from_bytes(&[0; 16]).is_err());
        // Nothing refused changed anything.
        assert_eq!(p.get(vr("mu_left")).unwrap(), 1.0);
        assert_eq!(p.get(vr("brake_command_fl_nm")).unwrap(), 0.0);
    }

    #[test]
    fn split_friction_and_grade_reach_the_road() {
        let mut p = plant();
        p.set(vr("mu_left"), 0.2).unwrap();
        p.set(vr("split_y_m"), 1.5).unwrap();
        p.set(vr("grade_rad"), 0.05).unwrap();
        assert_eq!(p.road().mu_at(0.0, 1.6), 0.2);
        assert_eq!(p.road().mu_at(0.0, 1.4), 1.0);
        assert_eq!(p.road().grade_rad, 0.05);
        assert_eq!(p.get(vr("mu_fl")).unwrap(), 1.0);
    }
}
