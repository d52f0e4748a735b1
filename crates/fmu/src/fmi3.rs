//! The FMI 3.0 C functions (all 75 of the standard's `fmi3Functions.h`: an importer such as
//! FMPy looks every one of them up). The FMU is co-simulation only, without event mode,
//! clocks or intermediate updates: the functions of model exchange, scheduled execution,
//! clocks and events return `fmi3Error` with the reason logged. Each function runs its body
//! in [`guard`]: a refusal is `fmi3Error` with the reason logged, a panic `fmi3Fatal`.
//!
//! Safety: the FMI 3.0 standard is the contract. Pointers come from the importer and are
//! valid for the call with the lengths it passes; the instance pointer is one this library
//! returned and has not freed.
// Each function is the standard's namesake: the standard documents it.
#![allow(missing_docs, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, c_void};
use std::panic::catch_unwind;
use std::path::PathBuf;

use crate::fmu_state;
use crate::instance::{
    free_handle, get_reals, guard, instantiate, no_variables_of, set_reals, slice, text,
    Fmi3Logger, Instance, Logger, Status,
};
use crate::plant::SNAPSHOT_BYTES;

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    logging_on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> i32 {
    guard(instance, "fmi3SetDebugLogging", |i| {
        let names = slice(categories, n_categories)?
            .iter()
            .map(|&p| text(p).unwrap_or_default())
            .collect();
        i.set_debug_logging(logging_on, names)?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    env: *mut c_void,
    log_message: Option<Fmi3Logger>,
) -> *mut c_void {
    let logger = Logger::Fmi3(log_message, env);
    instantiate(
        "fmi3InstantiateModelExchange",
        instance_name,
        logger,
        |_| Err("this FMU is for co-simulation only".into()),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate: *const u32,
    _n_required_intermediate: usize,
    env: *mut c_void,
    log_message: Option<Fmi3Logger>,
    _intermediate_update: *mut c_void,
) -> *mut c_void {
    let logger = Logger::Fmi3(log_message, env);
    instantiate(
        "fmi3InstantiateCoSimulation",
        instance_name,
        logger,
        |name| {
            if event_mode_used {
                return Err("this FMU has no event mode (hasEventMode is false)".to_string());
            }
            let folder = text(resource_path)
                .ok_or("no resource path given: the FMU's resources hold its vehicle")?;
            let token = text(token).unwrap_or_default();
            Instance::load(name, logger, logging_on, &PathBuf::from(folder), &token)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    env: *mut c_void,
    log_message: Option<Fmi3Logger>,
    _clock_update: *mut c_void,
    _lock_preemption: *mut c_void,
    _unlock_preemption: *mut c_void,
) -> *mut c_void {
    let logger = Logger::Fmi3(log_message, env);
    instantiate(
        "fmi3InstantiateScheduledExecution",
        instance_name,
        logger,
        |_| Err("this FMU is for co-simulation only".into()),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    let _ = catch_unwind(|| free_handle(instance));
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: bool,
    _stop_time: f64,
) -> i32 {
    guard(instance, "fmi3EnterInitializationMode", |i| {
        i.model.set_start_time(start_time)?;
        i.model.enter_initialization()?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> i32 {
    guard(instance, "fmi3ExitInitializationMode", |i| {
        i.model.exit_initialization()?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> i32 {
    guard(instance, "fmi3Terminate", |i| {
        i.model.terminate()?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> i32 {
    guard(instance, "fmi3Reset", |i| {
        i.model.reset();
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *mut f64,
    n_values: usize,
) -> i32 {
    guard(instance, "fmi3GetFloat64", |i| {
        if n_values != nvr {
            return Err(format!(
                "{n_values} values for {nvr} value references (every variable is a scalar)"
            ));
        }
        get_reals(&mut *i.model, vr, values, nvr)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> i32 {
    guard(instance, "fmi3SetFloat64", |i| {
        if n_values != nvr {
            return Err(format!(
                "{n_values} values for {nvr} value references (every variable is a scalar)"
            ));
        }
        set_reals(&mut *i.model, vr, values, nvr)
    }) as i32
}

/// Getters and setters of a type this FMU has no variables of.
macro_rules! no_variables {
    ($($get:ident, $set:ident, $t:ty, $kind:literal;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: *mut c_void,
            vr: *const u32,
            nvr: usize,
            _values: *mut $t,
            _n_values: usize,
        ) -> i32 {
            guard(instance, stringify!($get), |_| no_variables_of($kind, vr, nvr)) as i32
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: *mut c_void,
            vr: *const u32,
            nvr: usize,
            _values: *const $t,
            _n_values: usize,
        ) -> i32 {
            guard(instance, stringify!($set), |_| no_variables_of($kind, vr, nvr)) as i32
        }
    )*};
}

no_variables! {
    fmi3GetFloat32, fmi3SetFloat32, f32, "Float32";
    fmi3GetInt8, fmi3SetInt8, i8, "Int8";
    fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8";
    fmi3GetInt16, fmi3SetInt16, i16, "Int16";
    fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16";
    fmi3GetInt32, fmi3SetInt32, i32, "Int32";
    fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32";
    fmi3GetInt64, fmi3SetInt64, i64, "Int64";
    fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64";
    fmi3GetBoolean, fmi3SetBoolean, bool, "Boolean";
    fmi3GetString, fmi3SetString, *const c_char, "String";
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> i32 {
    guard(instance, "fmi3GetBinary", |_| {
        no_variables_of("Binary", vr, nvr)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> i32 {
    guard(instance, "fmi3SetBinary", |_| {
        no_variables_of("Binary", vr, nvr)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _values: *mut bool,
) -> i32 {
    guard(instance, "fmi3GetClock", |_| {
        no_variables_of("Clock", vr, nvr)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: *mut c_void,
    vr: *const u32,
    nvr: usize,
    _values: *const bool,
) -> i32 {
    guard(instance, "fmi3SetClock", |_| {
        no_variables_of("Clock", vr, nvr)
    }) as i32
}

/// Functions of features this FMU does not have: each is an error with the reason.
macro_rules! unsupported {
    ($($name:ident($($arg:ident: $t:ty),*) $why:literal;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: *mut c_void $(, $arg: $t)*) -> i32 {
            $(let _ = $arg;)*
            guard(instance, stringify!($name), |_| Err($why.to_string())) as i32
        }
    )*};
}

unsupported! {
    fmi3EnterEventMode() "this FMU has no event mode (hasEventMode is false)";
    fmi3GetNumberOfVariableDependencies(_vr: u32, _n: *mut usize)
        "this FMU gives no dependency information (every output may depend on every input)";
    fmi3GetVariableDependencies(_dependent: u32, _element: *mut usize, _independents: *mut u32,
        _element_independents: *mut usize, _kinds: *mut i32, _n: usize)
        "this FMU gives no dependency information (every output may depend on every input)";
    fmi3GetDirectionalDerivative(_unknowns: *const u32, _n_unknowns: usize, _knowns: *const u32,
        _n_knowns: usize, _seed: *const f64, _n_seed: usize, _sensitivity: *mut f64,
        _n_sensitivity: usize)
        "this FMU provides no directional derivatives";
    fmi3GetAdjointDerivative(_unknowns: *const u32, _n_unknowns: usize, _knowns: *const u32,
        _n_knowns: usize, _seed: *const f64, _n_seed: usize, _sensitivity: *mut f64,
        _n_sensitivity: usize)
        "this FMU provides no adjoint derivatives";
    fmi3EnterConfigurationMode() "this FMU has no structural parameters";
    fmi3ExitConfigurationMode() "this FMU has no structural parameters";
    fmi3GetIntervalDecimal(_vr: *const u32, _nvr: usize, _intervals: *mut f64, _q: *mut i32)
        "this FMU has no clocks";
    fmi3GetIntervalFraction(_vr: *const u32, _nvr: usize, _counters: *mut u64,
        _resolutions: *mut u64, _q: *mut i32)
        "this FMU has no clocks";
    fmi3GetShiftDecimal(_vr: *const u32, _nvr: usize, _shifts: *mut f64) "this FMU has no clocks";
    fmi3GetShiftFraction(_vr: *const u32, _nvr: usize, _counters: *mut u64, _resolutions: *mut u64)
        "this FMU has no clocks";
    fmi3SetIntervalDecimal(_vr: *const u32, _nvr: usize, _intervals: *const f64)
        "this FMU has no clocks";
    fmi3SetIntervalFraction(_vr: *const u32, _nvr: usize, _counters: *const u64,
        _resolutions: *const u64)
        "this FMU has no clocks";
    fmi3SetShiftDecimal(_vr: *const u32, _nvr: usize, _shifts: *const f64) "this FMU has no clocks";
    fmi3SetShiftFraction(_vr: *const u32, _nvr: usize, _counters: *const u64,
        _resolutions: *const u64)
        "this FMU has no clocks";
    fmi3EvaluateDiscreteStates() "this FMU has no event mode (hasEventMode is false)";
    fmi3UpdateDiscreteStates(_need_update: *mut bool, _terminate: *mut bool,
        _nominals_changed: *mut bool, _values_changed: *mut bool, _next_defined: *mut bool,
        _next_time: *mut f64)
        "this FMU has no event mode (hasEventMode is false)";
    fmi3EnterContinuousTimeMode() "this FMU is for co-simulation only";
    fmi3CompletedIntegratorStep(_no_set_prior: bool, _enter_event: *mut bool,
        _terminate: *mut bool)
        "this FMU is for co-simulation only";
    fmi3SetTime(_time: f64) "this FMU is for co-simulation only";
    fmi3SetContinuousStates(_x: *const f64, _n: usize) "this FMU is for co-simulation only";
    fmi3GetContinuousStateDerivatives(_dx: *mut f64, _n: usize)
        "this FMU is for co-simulation only";
    fmi3GetEventIndicators(_z: *mut f64, _n: usize) "this FMU is for co-simulation only";
    fmi3GetContinuousStates(_x: *mut f64, _n: usize) "this FMU is for co-simulation only";
    fmi3GetNominalsOfContinuousStates(_x: *mut f64, _n: usize)
        "this FMU is for co-simulation only";
    fmi3GetNumberOfEventIndicators(_n: *mut usize) "this FMU is for co-simulation only";
    fmi3GetNumberOfContinuousStates(_n: *mut usize) "this FMU is for co-simulation only";
    fmi3GetOutputDerivatives(_vr: *const u32, _nvr: usize, _orders: *const i32,
        _values: *mut f64, _n_values: usize)
        "this FMU provides no output derivatives (maxOutputDerivativeOrder is 0)";
    fmi3ActivateModelPartition(_clock: u32, _time: f64) "this FMU is for co-simulation only";
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: *mut c_void) -> i32 {
    guard(instance, "fmi3EnterStepMode", |i| {
        // Without event mode the FMU is in step mode once initialized.
        if i.model.phase() == crate::plant::Phase::Step {
            Ok(Status::Ok)
        } else {
            Err(format!(
                "cannot enter step mode in {:?} mode",
                i.model.phase()
            ))
        }
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> i32 {
    guard(instance, "fmi3DoStep", |i| {
        for flag in [event_handling_needed, terminate_simulation, early_return] {
            if let Some(f) = flag.as_mut() {
                *f = false;
            }
        }
        let result = i
            .model
            .do_step(current_communication_point, communication_step_size);
        if let Some(t) = last_successful_time.as_mut() {
            *t = i.model.time_s();
        }
        result?;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: *mut c_void, state: *mut *mut c_void) -> i32 {
    guard(instance, "fmi3GetFMUState", |i| {
        fmu_state::get(&*i.model, state)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: *mut c_void, state: *mut c_void) -> i32 {
    guard(instance, "fmi3SetFMUState", |i| {
        fmu_state::set(&mut *i.model, state)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: *mut c_void, state: *mut *mut c_void) -> i32 {
    guard(instance, "fmi3FreeFMUState", |_| fmu_state::free(state)) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: *mut c_void,
    _state: *mut c_void,
    size: *mut usize,
) -> i32 {
    guard(instance, "fmi3SerializedFMUStateSize", |_| {
        *size.as_mut().ok_or("a null size pointer")? = SNAPSHOT_BYTES;
        Ok(Status::Ok)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: *mut c_void,
    state: *mut c_void,
    serialized: *mut u8,
    size: usize,
) -> i32 {
    guard(instance, "fmi3SerializeFMUState", |_| {
        fmu_state::serialize(state, serialized, size)
    }) as i32
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: *mut c_void,
    serialized: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> i32 {
    guard(instance, "fmi3DeserializeFMUState", |_| {
        fmu_state::deserialize(serialized, size, state)
    }) as i32
}
