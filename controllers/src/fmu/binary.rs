//! An FMU's binary, loaded: the co-simulation functions of FMI 2.0 (section 4) or FMI 3.0
//! (section 4), called through `libloading`, one instance per [`Slave`]. Every status
//! other than OK or warning becomes an `Err` carrying what the FMU logged.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

use libloading::Library;

use super::description::Version;

type Fmi2Component = *mut c_void;

#[repr(C)]
struct Fmi2Callbacks {
    // The standard declares the logger variadic; it is read here with its five fixed
    // arguments only (the format is shown as written, `%%` as `%`): on the C calling
    // conventions of the supported platforms a callee may ignore trailing variadic
    // arguments.
    logger: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    allocate_memory: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    free_memory: unsafe extern "C" fn(*mut c_void),
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// Messages an instance logged, kept for the next error.
struct Sink {
    messages: Mutex<Vec<String>>,
}

impl Sink {
    fn push(&self, status: c_int, category: *const c_char, message: *const c_char) {
        // SAFETY: the FMU passes NUL-terminated strings (or null) valid for the call.
        let text = |p: *const c_char| unsafe {
            if p.is_null() {
                String::new()
            } else {
                CStr::from_ptr(p).to_string_lossy().into_owned()
            }
        };
        let line = format!(
            "[{}] {}: {}",
            status_name(status),
            text(category),
            text(message).replace("%%", "%")
        );
        if let Ok(mut m) = self.messages.lock() {
            if m.len() >= 20 {
                m.remove(0);
            }
            m.push(line);
        }
    }

    fn take(&self) -> String {
        match self.messages.lock() {
            Ok(mut m) if !m.is_empty() => {
                let joined = m.join("; ");
                m.clear();
                format!(" (the FMU logged: {joined})")
            }
            _ => String::new(),
        }
    }
}

fn status_name(status: c_int) -> &'static str {
    match status {
        0 => "ok",
        1 => "warning",
        2 => "discard",
        3 => "error",
        4 => "fatal",
        5 => "pending",
        _ => "status?",
    }
}

unsafe extern "C" fn log2(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if let Some(sink) = (env as *const Sink).as_ref() {
        sink.push(status, category, message);
    }
}

unsafe extern "C" fn log3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if let Some(sink) = (env as *const Sink).as_ref() {
        sink.push(status, category, message);
    }
}

type Fmi2Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Fmi2Callbacks,
    c_int,
    c_int,
) -> Fmi2Component;
type Fmi2Setup = unsafe extern "C" fn(Fmi2Component, c_int, f64, f64, c_int, f64) -> c_int;
type Unary = unsafe extern "C" fn(*mut c_void) -> c_int;
type Fmi2Reals = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const f64) -> c_int;
type Fmi2RealsMut = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut f64) -> c_int;
type Fmi2DoStep = unsafe extern "C" fn(Fmi2Component, f64, f64, c_int) -> c_int;
type Free = unsafe extern "C" fn(*mut c_void);

type Fmi3Instantiate = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const u32,
    usize,
    *mut c_void,
    Option<unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>,
    *const c_void,
) -> *mut c_void;
type Fmi3EnterInit = unsafe extern "C" fn(*mut c_void, bool, f64, f64, bool, f64) -> c_int;
type Fmi3Floats = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> c_int;
type Fmi3FloatsMut = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> c_int;
type Fmi3DoStep = unsafe extern "C" fn(
    *mut c_void,
    f64,
    f64,
    bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> c_int;

/// The functions of one version, resolved from the library.
enum Api {
    V2 {
        setup: Fmi2Setup,
        enter_init: Unary,
        exit_init: Unary,
        set: Fmi2Reals,
        get: Fmi2RealsMut,
        do_step: Fmi2DoStep,
        reset: Unary,
        free: Free,
        // The callbacks the FMU may keep a pointer to: they live as long as the instance.
        _callbacks: Box<Fmi2Callbacks>,
    },
    V3 {
        enter_init: Fmi3EnterInit,
        exit_init: Unary,
        set: Fmi3Floats,
        get: Fmi3FloatsMut,
        do_step: Fmi3DoStep,
        reset: Unary,
        free: Free,
    },
}

/// One co-simulation instance of an FMU's binary.
pub struct Slave {
    api: Api,
    instance: *mut c_void,
    sink: Box<Sink>,
    // Dropped last (after the instance is freed, in `Drop`).
    _library: Library,
}

// SAFETY: the instance is used from one thread at a time (the `&mut self` methods); FMI
// instances are not tied to the thread that made them.
unsafe impl Send for Slave {}

fn symbol<T: Copy>(library: &Library, name: &str, file: &Path) -> Result<T, String> {
    let c = CString::new(name).map_err(|e| e.to_string())?;
    // SAFETY: the symbol is the FMI function of that name, declared with the standard's
    // signature in `T`.
    unsafe {
        library
            .get::<T>(c.as_bytes_with_nul())
            .map(|s| *s)
            .map_err(|e| format!("{}: no function {name} ({e})", file.display()))
    }
}

impl Slave {
    /// Load `binary` and instantiate it (`resources`: the unpacked FMU's resources folder).
    pub fn instantiate(
        version: Version,
        binary: &Path,
        resources: &Path,
        token: &str,
        instance_name: &str,
    ) -> Result<Self, String> {
        // SAFETY: loading runs the library's initialisers; an FMU's binary is trusted code
        // the user chose to run, as in every FMI importer.
        let library = unsafe { Library::new(binary) }
            .map_err(|e| format!("cannot load {}: {e}", binary.display()))?;
        let sink = Box::new(Sink {
            messages: Mutex::new(Vec::new()),
        });
        let env = &*sink as *const Sink as *mut c_void;
        let name = CString::new(instance_name).map_err(|e| e.to_string())?;
        let token_c = CString::new(token).map_err(|e| e.to_string())?;
        let (api, instance) = match version {
            Version::V2 => {
                let instantiate: Fmi2Instantiate = symbol(&library, "fmi2Instantiate", binary)?;
                let callbacks = Box::new(Fmi2Callbacks {
                    logger: log2,
                    allocate_memory: calloc,
                    free_memory: free,
                    step_finished: None,
                    component_environment: env,
                });
                let uri = CString::new(file_uri(resources)).map_err(|e| e.to_string())?;
                // SAFETY: arguments as FMI 2.0 section 2.1.5 asks; the callbacks outlive
                // the instance.
                let instance = unsafe {
                    instantiate(
                        name.as_ptr(),
                        1,
                        token_c.as_ptr(),
                        uri.as_ptr(),
                        &*callbacks,
                        0,
                        0,
                    )
                };
                let api = Api::V2 {
                    setup: symbol(&library, "fmi2SetupExperiment", binary)?,
                    enter_init: symbol(&library, "fmi2EnterInitializationMode", binary)?,
                    exit_init: symbol(&library, "fmi2ExitInitializationMode", binary)?,
                    set: symbol(&library, "fmi2SetReal", binary)?,
                    get: symbol(&library, "fmi2GetReal", binary)?,
                    do_step: symbol(&library, "fmi2DoStep", binary)?,
                    reset: symbol(&library, "fmi2Reset", binary)?,
                    free: symbol(&library, "fmi2FreeInstance", binary)?,
                    _callbacks: callbacks,
                };
                (api, instance)
            }
            Version::V3 => {
                let instantiate: Fmi3Instantiate =
                    symbol(&library, "fmi3InstantiateCoSimulation", binary)?;
                let mut path = resources.to_string_lossy().into_owned();
                if !path.ends_with('/') {
                    path.push('/');
                }
                let path = CString::new(path).map_err(|e| e.to_string())?;
                // SAFETY: arguments as FMI 3.0 section 4.3.1 asks; the sink outlives the
                // instance.
                let instance = unsafe {
                    instantiate(
                        name.as_ptr(),
                        token_c.as_ptr(),
                        path.as_ptr(),
                        false,
                        false,
                        false,
                        false,
                        std::ptr::null(),
                        0,
                        env,
                        Some(log3),
                        std::ptr::null(),
                    )
                };
                let api = Api::V3 {
                    enter_init: symbol(&library, "fmi3EnterInitializationMode", binary)?,
                    exit_init: symbol(&library, "fmi3ExitInitializationMode", binary)?,
                    set: symbol(&library, "fmi3SetFloat64", binary)?,
                    get: symbol(&library, "fmi3GetFloat64", binary)?,
                    do_step: symbol(&library, "fmi3DoStep", binary)?,
                    reset: symbol(&library, "fmi3Reset", binary)?,
                    free: symbol(&library, "fmi3FreeInstance", binary)?,
                };
                (api, instance)
            }
        };
        if instance.is_null() {
            return Err(format!(
                "{} did not instantiate{}",
                binary.display(),
                sink.take()
            ));
        }
        Ok(Self {
            api,
            instance,
            sink,
            _library: library,
        })
    }

    fn check(&self, function: &str, status: c_int) -> Result<(), String> {
        if status == 0 || status == 1 {
            Ok(())
        } else {
            Err(format!(
                "{function} returned {}{}",
                status_name(status),
                self.sink.take()
            ))
        }
    }

    /// Set up and initialize at `start_s` (FMI 2.0: setup experiment, enter and exit
    /// initialization mode; FMI 3.0: enter and exit initialization mode).
    pub fn initialize(&mut self, start_s: f64) -> Result<(), String> {
        let i = self.instance;
        // SAFETY: `i` is this slave's live instance; the functions are the FMU's.
        unsafe {
            match &self.api {
                Api::V2 {
                    setup,
                    enter_init,
                    exit_init,
                    ..
                } => {
                    self.check("fmi2SetupExperiment", setup(i, 0, 0.0, start_s, 0, 0.0))?;
                    self.check("fmi2EnterInitializationMode", enter_init(i))?;
                    self.check("fmi2ExitInitializationMode", exit_init(i))
                }
                Api::V3 {
                    enter_init,
                    exit_init,
                    ..
                } => {
                    let s = enter_init(i, false, 0.0, start_s, false, 0.0);
                    self.check("fmi3EnterInitializationMode", s)?;
                    self.check("fmi3ExitInitializationMode", exit_init(i))
                }
            }
        }
    }

    /// Set the variables `vr` to `values`.
    pub fn set(&mut self, vr: &[u32], values: &[f64]) -> Result<(), String> {
        assert_eq!(vr.len(), values.len(), "one value per reference");
        let i = self.instance;
        // SAFETY: both arrays hold `vr.len()` elements for the call.
        unsafe {
            match &self.api {
                Api::V2 { set, .. } => self.check(
                    "fmi2SetReal",
                    set(i, vr.as_ptr(), vr.len(), values.as_ptr()),
                ),
                Api::V3 { set, .. } => self.check(
                    "fmi3SetFloat64",
                    set(i, vr.as_ptr(), vr.len(), values.as_ptr(), values.len()),
                ),
            }
        }
    }

    /// Read the variables `vr` into `values`.
    pub fn get(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), String> {
        assert_eq!(vr.len(), values.len(), "one value per reference");
        let i = self.instance;
        let n = values.len();
        // SAFETY: both arrays hold `n` elements for the call.
        unsafe {
            match &self.api {
                Api::V2 { get, .. } => {
                    self.check("fmi2GetReal", get(i, vr.as_ptr(), n, values.as_mut_ptr()))
                }
                Api::V3 { get, .. } => self.check(
                    "fmi3GetFloat64",
                    get(i, vr.as_ptr(), n, values.as_mut_ptr(), n),
                ),
            }
        }
    }

    /// Advance from `time_s` by `step_s`.
    pub fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), String> {
        let i = self.instance;
        // SAFETY: `i` is live; the out-pointers are locals.
        unsafe {
            match &self.api {
                Api::V2 { do_step, .. } => self.check("fmi2DoStep", do_step(i, time_s, step_s, 1)),
                Api::V3 { do_step, .. } => {
                    let (mut event, mut terminate, mut early) = (false, false, false);
                    let mut last = 0.0;
                    let s = do_step(
                        i,
                        time_s,
                        step_s,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    );
                    self.check("fmi3DoStep", s)?;
                    if terminate {
                        return Err(format!(
                            "fmi3DoStep at {time_s} s asked to terminate the simulation{}",
                            self.sink.take()
                        ));
                    }
                    Ok(())
                }
            }
        }
    }

    /// Back to the instantiated state (before [`Slave::initialize`]).
    pub fn reset(&mut self) -> Result<(), String> {
        let i = self.instance;
        // SAFETY: `i` is live.
        unsafe {
            match &self.api {
                Api::V2 { reset, .. } => self.check("fmi2Reset", reset(i)),
                Api::V3 { reset, .. } => self.check("fmi3Reset", reset(i)),
            }
        }
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: the instance is live and not used after this.
        unsafe {
            match &self.api {
                Api::V2 { free, .. } | Api::V3 { free, .. } => free(self.instance),
            }
        }
    }
}

/// The `file:` URI of a folder (FMI 2.0's resource location), bytes outside the
/// unreserved set percent-escaped.
pub fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    #[test]
    fn resource_uris_escape() {
        assert_eq!(
            super::file_uri(std::path::Path::new("/tmp/a b/res")),
            "file:///tmp/a%20b/res"
        );
    }
}
