//! The FMI 2.0 co-simulation C functions (all 34 of the standard's `fmi2Functions.h`: an
//! importer such as FMPy looks every one of them up). Each one runs its body in
//! [`guard`]: a refusal is `fmi2Error` with the reason logged, a panic `fmi2Fatal`.
//!
//! Safety: the FMI 2.0 standard is the contract. Pointers come from the importer and are
//! valid for the call with the lengths it passes; the instance pointer is one this library
//! returned and has not freed.
// Each function is the standard's namesake: the standard documents it.
#![allow(missing_docs, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void};
use std::panic::catch_unwind;

use crate::fmu_state;
use crate::instance::{
    free_handle, get_reals, guard, instantiate, no_variables_of, path_from_uri, set_reals, slice,
    text, Fmi2Logger, Instance, Logger, Status,
};
use crate::plant::SNAPSHOT_BYTES;

/// fmi2Type: co-simulation.
const FMI2_COSIMULATION: i32 = 1;
/// fmi2StatusKind: last successful time.
const FMI2_LAST_SUCCESSFUL_TIME: i32 = 2;
/// fmi2StatusKind: terminated.
const FMI2_TERMINATED: i32 = 3;

/// fmi2CallbackFunctions.
#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<Fmi2Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, i32)>,
    component_environment: *mut c_void,
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: i32,
    n_categories: usize,
    categories: *const *const c_char,
) -> i32 {
    guard(c, "fmi2SetDebugLogging", |i| {
        let names = slice(categories, n_categories)?
            .iter()
            .map(|&p| text(p).unwrap_or_default())
            .collect();
        i.set_debug_logging(logging_on != 0, names)?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: i32,
    guid: *const c_char,
    resource_location: *const c_char,
    callbacks: *const CallbackFunctions,
    _visible: i32,
    logging_on: i32,
) -> *mut c_void {
    let logger = match callbacks.as_ref() {
        Some(cb) => Logger::Fmi2(cb.logger, cb.component_environment),
        None => Logger::Fmi2(None, std::ptr::null_mut()),
    };
    instantiate("fmi2Instantiate", instance_name, logger, |name| {
        if fmu_type != FMI2_COSIMULATION {
            return Err(format!(
                "this FMU is for co-simulation only (fmuType {fmu_type} asked)"
            ));
        }
        let uri = text(resource_location)
            .ok_or("no resource location given: the FMU's resources hold its vehicle")?;
        let folder = path_from_uri(&uri)?;
        let token = text(guid).unwrap_or_default();
        Instance::load(name, logger, logging_on != 0, &folder, &token)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    let _ = catch_unwind(|| free_handle(c));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: i32,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: i32,
    _stop_time: f64,
) -> i32 {
    guard(c, "fmi2SetupExperiment", |i| {
        i.model.set_start_time(start_time)?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> i32 {
    guard(c, "fmi2EnterInitializationMode", |i| {
        i.model.enter_initialization()?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> i32 {
    guard(c, "fmi2ExitInitializationMode", |i| {
        i.model.exit_initialization()?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> i32 {
    guard(c, "fmi2Terminate", |i| {
        i.model.terminate()?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> i32 {
    guard(c, "fmi2Reset", |i| {
        i.model.reset();
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut f64,
) -> i32 {
    guard(c, "fmi2GetReal", |i| {
        get_reals(&mut *i.model, vr, value, nvr)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const f64,
) -> i32 {
    guard(c, "fmi2SetReal", |i| {
        set_reals(&mut *i.model, vr, value, nvr)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value: *mut i32,
) -> i32 {
    guard(c, "fmi2GetInteger", |_| no_variables_of("Integer", vr, nvr)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value: *mut i32,
) -> i32 {
    guard(c, "fmi2GetBoolean", |_| no_variables_of("Boolean", vr, nvr)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value: *mut *const c_char,
) -> i32 {
    guard(c, "fmi2GetString", |_| no_variables_of("String", vr, nvr)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value: *const i32,
) -> i32 {
    guard(c, "fmi2SetInteger", |_| no_variables_of("Integer", vr, nvr)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value: *const i32,
) -> i32 {
    guard(c, "fmi2SetBoolean", |_| no_variables_of("Boolean", vr, nvr)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _value: *const *const c_char,
) -> i32 {
    guard(c, "fmi2SetString", |_| no_variables_of("String", vr, nvr)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> i32 {
    guard(c, "fmi2GetFMUstate", |i| fmu_state::get(&*i.model, state)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> i32 {
    guard(c, "fmi2SetFMUstate", |i| {
        fmu_state::set(&mut *i.model, state)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> i32 {
    guard(c, "fmi2FreeFMUstate", |_| fmu_state::free(state)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    _state: *mut c_void,
    size: *mut usize,
) -> i32 {
    guard(c, "fmi2SerializedFMUstateSize", |_| {
        *size.as_mut().ok_or("a null size pointer")? = SNAPSHOT_BYTES;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    state: *mut c_void,
    serialized: *mut c_char,
    size: usize,
) -> i32 {
    guard(c, "fmi2SerializeFMUstate", |_| {
        fmu_state::serialize(state, serialized as *mut u8, size)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    serialized: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> i32 {
    guard(c, "fmi2DeSerializeFMUstate", |_| {
        fmu_state::deserialize(serialized as *const u8, size, state)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _unknown: *const u32,
    _n_unknown: usize,
    _known: *const u32,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> i32 {
    guard(c, "fmi2GetDirectionalDerivative", |_| {
        Err(
            "this FMU provides no directional derivatives (providesDirectionalDerivative is false)"
                .into(),
        )
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    _vr: *const u32,
    _nvr: usize,
    _order: *const i32,
    _value: *const f64,
) -> i32 {
    guard(c, "fmi2SetRealInputDerivatives", |_| {
        Err("this FMU does not interpolate inputs (canInterpolateInputs is false)".into())
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const u32,
    _nvr: usize,
    _order: *const i32,
    _value: *mut f64,
) -> i32 {
    guard(c, "fmi2GetRealOutputDerivatives", |_| {
        Err("this FMU provides no output derivatives (maxOutputDerivativeOrder is 0)".into())
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: i32,
) -> i32 {
    guard(c, "fmi2DoStep", |i| {
        i.model
            .do_step(current_communication_point, communication_step_size)?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> i32 {
    guard(c, "fmi2CancelStep", |_| {
        Err("doStep always completes before it returns: there is no step to cancel".into())
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: *mut c_void, _kind: i32, _value: *mut i32) -> i32 {
    guard(c, "fmi2GetStatus", |_| Ok(Status::Discard)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: *mut c_void, kind: i32, value: *mut f64) -> i32 {
    guard(c, "fmi2GetRealStatus", |i| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return Ok(Status::Discard);
        }
        *value.as_mut().ok_or("a null value pointer")? = i.model.time_s();
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: *mut c_void, _kind: i32, _value: *mut i32) -> i32 {
    guard(c, "fmi2GetIntegerStatus", |_| Ok(Status::Discard)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: *mut c_void, kind: i32, value: *mut i32) -> i32 {
    guard(c, "fmi2GetBooleanStatus", |_| {
        if kind != FMI2_TERMINATED {
            return Ok(Status::Discard);
        }
        *value.as_mut().ok_or("a null value pointer")? = 0;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    _kind: i32,
    _value: *mut *const c_char,
) -> i32 {
    guard(c, "fmi2GetStringStatus", |_| Ok(Status::Discard)) as i32
}
