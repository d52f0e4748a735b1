//! The FMU state behind FMI's opaque `FMUstate` pointers, for both versions' get, set, free,
//! serialize and deserialize functions: a boxed [`Snapshot`].

use std::ffi::c_void;

use crate::instance::{slice, slice_mut, Status};
use crate::model::Model;
use crate::plant::Snapshot;

/// Save the model's state into `*state`: a new snapshot when it is null, else the one it
/// points to overwritten (FMI 2.0 section 2.1.8, FMI 3.0 section 3.2.4).
///
/// # Safety
/// `state` is null or valid for the call; a non-null `*state` came from this module.
pub unsafe fn get(model: &dyn Model, state: *mut *mut c_void) -> Result<Status, String> {
    store(state, model.snapshot()?)
}

/// Restore the model from a state this module made.
///
/// # Safety
/// `state` is null or came from this module and was not freed.
pub unsafe fn set(model: &mut dyn Model, state: *mut c_void) -> Result<Status, String> {
    let snapshot = (state as *const Snapshot)
        .as_ref()
        .ok_or("a null FMU state")?;
    model.restore(snapshot)?;
    Ok(Status::Ok)
}

/// Free `*state` and null it.
///
/// # Safety
/// As [`set`], for `*state`.
pub unsafe fn free(state: *mut *mut c_void) -> Result<Status, String> {
    if let Some(state) = state.as_mut() {
        if !state.is_null() {
            drop(Box::from_raw(*state as *mut Snapshot));
            *state = std::ptr::null_mut();
        }
    }
    Ok(Status::Ok)
}

/// Write a state's bytes into a buffer of `size` bytes.
///
/// # Safety
/// As [`set`]; `out` holds `size` writable bytes.
pub unsafe fn serialize(state: *mut c_void, out: *mut u8, size: usize) -> Result<Status, String> {
    let snapshot = (state as *const Snapshot)
        .as_ref()
        .ok_or("a null FMU state")?;
    let bytes = snapshot.to_bytes();
    if size < bytes.len() {
        return Err(format!(
            "a buffer of {size} bytes for {} bytes",
            bytes.len()
        ));
    }
    slice_mut(out, bytes.len())?.copy_from_slice(&bytes);
    Ok(Status::Ok)
}

/// Read serialized bytes into `*state` (as [`get`] stores).
///
/// # Safety
/// `bytes` holds `size` bytes; `state` as in [`get`].
pub unsafe fn deserialize(
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Result<Status, String> {
    store(state, Snapshot::from_bytes(slice(bytes, size)?)?)
}

unsafe fn store(state: *mut *mut c_void, snapshot: Snapshot) -> Result<Status, String> {
    let state = state.as_mut().ok_or("a null FMU-state pointer")?;
    match (*state as *mut Snapshot).as_mut() {
        Some(existing) => *existing = snapshot,
        None => *state = Box::into_raw(Box::new(snapshot)) as *mut c_void,
    }
    Ok(Status::Ok)
}
