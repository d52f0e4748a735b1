//! What the C functions of both FMI versions share: the instance behind the opaque pointer,
//! its logger, loading the vehicle from the FMU's resources, and the guard every C function
//! runs its body in (a refusal becomes an error status and a log message; a panic becomes a
//! fatal status, never an unwind into the importing process).

use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::controller_model::ControllerModel;
use crate::model::Model;
use crate::plant::Plant;

/// FMI status codes (the same numbers in FMI 2.0 and 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// fmi2OK / fmi3OK.
    Ok = 0,
    /// fmi2Warning / fmi3Warning.
    Warning = 1,
    /// fmi2Discard / fmi3Discard.
    Discard = 2,
    /// fmi2Error / fmi3Error.
    Error = 3,
    /// fmi2Fatal / fmi3Fatal.
    Fatal = 4,
}

/// FMI 2.0's logger: variadic, with a printf format (this FMU passes the message as the
/// format with `%` doubled and no arguments, so a `%` is never read as a conversion).
pub type Fmi2Logger = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: i32,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// FMI 3.0's logger.
pub type Fmi3Logger = unsafe extern "C" fn(
    env: *mut c_void,
    status: i32,
    category: *const c_char,
    message: *const c_char,
);

/// Where log messages go.
#[derive(Clone, Copy, Debug)]
pub enum Logger {
    /// FMI 2.0's callback and its component environment.
    Fmi2(Option<Fmi2Logger>, *mut c_void),
    /// FMI 3.0's callback and its instance environment.
    Fmi3(Option<Fmi3Logger>, *mut c_void),
}

impl Logger {
    /// Log `message` under `category` with `status` for the instance `name`.
    pub fn log(&self, name: &CStr, status: Status, category: &str, message: &str) {
        let category = CString::new(category).unwrap_or_default();
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let format = CString::new(message.to_string_lossy().replace('%', "%%")).unwrap_or_default();
        // SAFETY: the importer gave these callbacks for this use; the strings live for the
        // call.
        unsafe {
            match *self {
                // The message is the format, `%` written `%%`, with no arguments: an
                // importer that prints the format unexpanded shows it whole.
                Logger::Fmi2(Some(f), env) => f(
                    env,
                    name.as_ptr(),
                    status as i32,
                    category.as_ptr(),
                    format.as_ptr(),
                ),
                Logger::Fmi3(Some(f), env) => {
                    f(env, status as i32, category.as_ptr(), message.as_ptr())
                }
                _ => {}
            }
        }
    }
}

/// The FMU's own file in `resources/`: what kind of model it holds and the token the
/// binary checks.
pub const CONFIG_FILE: &str = "yawlab_fmu.toml";

/// The contents of [`CONFIG_FILE`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The GUID / instantiation token the model description carries.
    pub token: String,
    /// The vehicle parameter file, relative to `resources/`.
    pub vehicle: String,
    /// The stability controller this FMU holds, if it is a controller FMU (else the plant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<ControllerConfig>,
}

/// A controller FMU's controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Its name in the registry (`none`, `pid`, `lqr`).
    pub name: String,
    /// Its parameters (a TOML table, as `--controller-config` takes).
    #[serde(default)]
    pub parameters: toml::Table,
}

/// One instance of the FMU.
pub struct Instance {
    /// The instance name the importer gave.
    pub name: CString,
    /// Where log messages go.
    pub logger: Logger,
    /// Debug logging on (the `logCalls` category).
    pub debug: bool,
    /// The categories debug logging is limited to (empty: all).
    pub categories: Vec<String>,
    /// The model: the plant or a controller.
    pub model: Box<dyn Model>,
    /// Set after a panic: every later call returns fatal.
    pub fatal: bool,
}

impl Instance {
    /// Load the model from the FMU's `resources` folder, checking the token.
    pub fn load(
        name: CString,
        logger: Logger,
        debug: bool,
        resources: &Path,
        token: &str,
    ) -> Result<Self, String> {
        let config_path = resources.join(CONFIG_FILE);
        let text = std::fs::read_to_string(&config_path)
            .map_err(|e| format!("cannot read {}: {e}", config_path.display()))?;
        let config: Config = toml::from_str(&text)
            .map_err(|e| format!("{}: {}", config_path.display(), e.to_string().trim_end()))?;
        if config.token != token {
            return Err(format!(
                "the token {token:?} is not this FMU's ({:?}): the model description and the \
                 binary do not belong together",
                config.token
            ));
        }
        let vehicle_path = resources.join(&config.vehicle);
        let vehicle = yawlab_vehicle::load_vehicle(&vehicle_path.to_string_lossy())
            .map_err(|e| format!("the FMU's vehicle does not load: {e}"))?;
        let model: Box<dyn Model> = match &config.controller {
            None => Box::new(Plant::new(vehicle)),
            Some(c) => Box::new(ControllerModel::new(
                yawlab_controllers::build_copyable(&c.name, &vehicle, &c.parameters)
                    .map_err(|e| format!("the FMU's controller does not build: {e}"))?,
            )),
        };
        Ok(Self {
            name,
            logger,
            debug,
            categories: Vec::new(),
            model,
            fatal: false,
        })
    }

    /// Log under `category` (errors and warnings always; other categories when debug
    /// logging is on and the category is enabled).
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let enabled = status >= Status::Warning
            || (self.debug
                && (self.categories.is_empty() || self.categories.iter().any(|c| c == category)));
        if enabled {
            self.logger.log(&self.name, status, category, message);
        }
    }

    /// Debug logging on or off, limited to `categories` (empty: all). Unknown categories
    /// are refused.
    pub fn set_debug_logging(&mut self, on: bool, categories: Vec<String>) -> Result<(), String> {
        let known: Vec<&str> = crate::description::LOG_CATEGORIES
            .iter()
            .map(|c| c.0)
            .collect();
        if let Some(c) = categories.iter().find(|c| !known.contains(&c.as_str())) {
            return Err(format!(
                "unknown log category {c:?} (known: {})",
                known.join(", ")
            ));
        }
        self.debug = on;
        self.categories = categories;
        Ok(())
    }
}

/// Run `body` on the instance behind `ptr`: its `Err` is logged and returned as
/// [`Status::Error`]; a panic is caught, logged and returned as [`Status::Fatal`] (and
/// every later call on the instance returns fatal). A null instance is an error.
pub fn guard(
    ptr: *mut c_void,
    function: &str,
    body: impl FnOnce(&mut Instance) -> Result<Status, String>,
) -> Status {
    if ptr.is_null() {
        return Status::Error;
    }
    // SAFETY: a non-null instance pointer is one this library returned from an instantiate
    // function and has not freed (the FMI standard's contract with the importer).
    let instance = unsafe { &mut *(ptr as *mut Instance) };
    if instance.fatal {
        return Status::Fatal;
    }
    if instance.debug {
        instance.log(Status::Ok, "logCalls", function);
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(reason)) => {
            instance.log(
                Status::Error,
                "logStatusError",
                &format!("{function}: {reason}"),
            );
            Status::Error
        }
        Err(panic) => {
            instance.fatal = true;
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into());
            instance.log(
                Status::Fatal,
                "logStatusError",
                &format!("{function}: internal error ({what}); the instance is unusable"),
            );
            Status::Fatal
        }
    }
}

/// A C string argument as text (`None` for null).
///
/// # Safety
/// `s` is null or a NUL-terminated string valid for the call.
pub unsafe fn text(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        Some(CStr::from_ptr(s).to_string_lossy().into_owned())
    }
}

/// The slice behind a C array argument (empty for `n == 0`, whatever the pointer).
///
/// # Safety
/// For `n > 0`, `p` points to `n` valid elements for the call.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("a null array of {n} elements"))
    } else {
        Ok(std::slice::from_raw_parts(p, n))
    }
}

/// The mutable slice behind a C array argument.
///
/// # Safety
/// For `n > 0`, `p` points to `n` valid, writable elements for the call.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("a null array of {n} elements"))
    } else {
        Ok(std::slice::from_raw_parts_mut(p, n))
    }
}

/// The getters and setters of the types this FMU has no variables of: nothing to do for no
/// value references, an error naming the first one otherwise.
///
/// # Safety
/// For `nvr > 0`, `vr` points to `nvr` value references valid for the call.
pub unsafe fn no_variables_of(kind: &str, vr: *const u32, nvr: usize) -> Result<Status, String> {
    let vr = slice(vr, nvr)?;
    match vr.first() {
        None => Ok(Status::Ok),
        Some(v) => Err(format!(
            "this FMU has no {kind} variables (value reference {v}); all are Real (Float64)"
        )),
    }
}

/// The folder an FMI 2.0 resource location names: a `file:` URI (`file:///a/b`,
/// `file://localhost/a/b`, `file:/a/b`), percent-escapes decoded.
pub fn path_from_uri(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))
        .ok_or_else(|| format!("the resource location {uri:?} is not a file: URI"))?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3])
                .ok()
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            if let Some(b) = hex {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    let path = String::from_utf8(out)
        .map_err(|_| format!("the resource location {uri:?} is not UTF-8 once decoded"))?;
    Ok(PathBuf::from(path))
}

/// An instantiate function's body: `load` the instance (from the FMU's resources), or log
/// why not through `logger` and return null; a panic is caught (null).
///
/// # Safety
/// `instance_name` is null or a NUL-terminated string valid for the call.
pub unsafe fn instantiate(
    function: &str,
    instance_name: *const c_char,
    logger: Logger,
    load: impl FnOnce(CString) -> Result<Instance, String>,
) -> *mut c_void {
    let name = CString::new(text(instance_name).unwrap_or_default()).unwrap_or_default();
    let loaded = catch_unwind(AssertUnwindSafe(|| load(name.clone())))
        .unwrap_or_else(|_| Err("internal error while loading".into()));
    match loaded {
        Ok(instance) => into_handle(instance),
        Err(reason) => {
            let message = format!("{function}: {reason}");
            let _ = catch_unwind(|| logger.log(&name, Status::Error, "logStatusError", &message));
            std::ptr::null_mut()
        }
    }
}

/// Read the variables `vr` into `values` (the same length).
///
/// # Safety
/// Both arrays hold `n` elements (or `n` is 0).
pub unsafe fn get_reals(
    model: &mut dyn Model,
    vr: *const u32,
    values: *mut f64,
    n: usize,
) -> Result<Status, String> {
    for (v, out) in slice(vr, n)?.iter().zip(slice_mut(values, n)?) {
        *out = model.get(*v)?;
    }
    Ok(Status::Ok)
}

/// Set the variables `vr` to `values` (the same length), in order; the first refusal
/// stops (the ones before it are set).
///
/// # Safety
/// Both arrays hold `n` elements (or `n` is 0).
pub unsafe fn set_reals(
    model: &mut dyn Model,
    vr: *const u32,
    values: *const f64,
    n: usize,
) -> Result<Status, String> {
    for (v, x) in slice(vr, n)?.iter().zip(slice(values, n)?) {
        model.set(*v, *x)?;
    }
    Ok(Status::Ok)
}

/// The instance as the opaque pointer the importer holds.
pub fn into_handle(instance: Instance) -> *mut c_void {
    Box::into_raw(Box::new(instance)) as *mut c_void
}

/// Free an instance the importer no longer holds (null: nothing).
///
/// # Safety
/// `ptr` is null or came from [`into_handle`] and is not used afterwards.
pub unsafe fn free_handle(ptr: *mut c_void) {
    if !ptr.is_null() {
        drop(Box::from_raw(ptr as *mut Instance));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_become_paths() {
        for uri in [
            "file:///tmp/a%20b/resources",
            "file://localhost/tmp/a%20b/resources",
            "file:/tmp/a%20b/resources",
        ] {
            assert_eq!(path_from_uri(uri).unwrap(), Path::new("/tmp/a b/resources"));
        }
        assert!(path_from_uri("http://x/y").is_err());
        assert_eq!(path_from_uri("file:///x%2").unwrap(), Path::new("/x%2"));
    }
}
