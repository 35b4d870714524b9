//! FMI 2.0's C types, the component behind an `fmi2Component` pointer, and
//! the guard every entry point runs its body in: a null or unknown pointer
//! is refused, a panic becomes `fmi2Fatal`, and every message reaches the
//! master's logger.

use gangway_sim::fmi::{Category, FmuError, Instance, ModelKind};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub type Fmi2Status = c_int;
pub const FMI2_OK: Fmi2Status = 0;
pub const FMI2_WARNING: Fmi2Status = 1;
pub const FMI2_DISCARD: Fmi2Status = 2;
pub const FMI2_ERROR: Fmi2Status = 3;
pub const FMI2_FATAL: Fmi2Status = 4;

pub type Fmi2Boolean = c_int;
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2CallbackLogger` (C variadic: the message is passed as `"%s"`'s
/// argument, so a `%` in it is never read as a format).
pub type Logger = unsafe extern "C" fn(
    env: *mut c_void,
    name: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    message: *const c_char,
    ...
);

#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<Logger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    pub component_environment: *mut c_void,
}

/// What an `fmi2Component` points to.
pub struct Component {
    /// A constant that says the pointer is ours (checked on every call).
    tag: u64,
    pub inst: Instance,
    logger: Option<Logger>,
    env: *mut c_void,
    name_c: CString,
    pub logging_on: bool,
    /// Categories switched on by `fmi2SetDebugLogging` (empty: all).
    pub categories: Vec<String>,
    /// The strings `fmi2GetString` handed out, valid until the next call.
    pub strings: Vec<CString>,
    /// A panic happened inside: every later call is `fmi2Fatal`.
    pub poisoned: bool,
    /// The status of the last `fmi2DoStep`, for `fmi2GetStatus`.
    pub last_step: Fmi2Status,
}

const TAG: u64 = 0x6761_6e67_7761_7931;

impl Component {
    pub fn new(inst: Instance, logger: Option<Logger>, env: *mut c_void, logging_on: bool) -> Self {
        let name_c = CString::new(inst.name.replace('\0', " ")).unwrap_or_default();
        Self {
            tag: TAG,
            inst,
            logger,
            env,
            name_c,
            logging_on,
            categories: Vec::new(),
            strings: Vec::new(),
            poisoned: false,
            last_step: FMI2_OK,
        }
    }

    /// Sends `text` to the logger. Errors always go; the rest only with
    /// logging on and its category switched on.
    pub fn log(&self, status: Fmi2Status, category: Category, text: &str) {
        let wanted = status >= FMI2_ERROR
            || (self.logging_on
                && (self.categories.is_empty() || self.categories.iter().any(|c| c == category.name())));
        let Some(logger) = self.logger else { return };
        if !wanted {
            return;
        }
        let cat = CString::new(category.name()).unwrap_or_default();
        let msg = CString::new(text.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the master gave the logger with this environment; every
        // string is a valid NUL-terminated C string that outlives the call.
        unsafe {
            logger(
                self.env,
                self.name_c.as_ptr(),
                status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            )
        };
    }

    /// Forwards the instance's messages to the logger.
    pub fn flush(&mut self) {
        for m in self.inst.take_messages() {
            let status = match m.category {
                Category::Events => FMI2_OK,
                Category::Warning => FMI2_WARNING,
                Category::Error => FMI2_ERROR,
            };
            self.log(status, m.category, &m.text);
        }
    }

    /// Logs `e` as an error and says `fmi2Error`.
    pub fn fail(&self, e: &FmuError) -> Fmi2Status {
        self.log(FMI2_ERROR, Category::Error, &e.0);
        FMI2_ERROR
    }
}

/// The component behind `c`, if it is one of ours.
///
/// # Safety
/// `c` is null or a pointer `fmi2Instantiate` returned and
/// `fmi2FreeInstance` has not freed.
pub unsafe fn component<'a>(c: *mut c_void) -> Option<&'a mut Component> {
    // SAFETY: the caller's contract: null (None here) or a live component
    let comp = unsafe { (c as *mut Component).as_mut() }?;
    (comp.tag == TAG).then_some(comp)
}

/// Runs `body` on the component behind `c`: a null pointer is
/// `fmi2Error`, a panic is `fmi2Fatal` (logged, and the component refuses
/// every later call), the instance's messages are logged.
pub fn guarded(
    c: *mut c_void,
    what: &str,
    body: impl FnOnce(&mut Component) -> Result<Fmi2Status, FmuError>,
) -> Fmi2Status {
    // SAFETY: per the FMI standard the master passes what fmi2Instantiate gave
    let Some(comp) = (unsafe { component(c) }) else {
        return FMI2_ERROR;
    };
    if comp.poisoned {
        comp.log(
            FMI2_FATAL,
            Category::Error,
            &format!("{what}: an earlier call failed fatally"),
        );
        return FMI2_FATAL;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| body(comp)));
    // SAFETY: as above; the closure's borrow has ended
    let Some(comp) = (unsafe { component(c) }) else {
        return FMI2_FATAL;
    };
    match outcome {
        Ok(Ok(status)) => {
            comp.flush();
            status
        }
        Ok(Err(e)) => {
            comp.flush();
            comp.fail(&FmuError::new(format!("{what}: {}", e.0)))
        }
        Err(panic) => {
            comp.poisoned = true;
            let why = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into());
            comp.log(FMI2_FATAL, Category::Error, &format!("{what}: internal error: {why}"));
            FMI2_FATAL
        }
    }
}

/// Runs `body` with no component (a panic is caught and gives `fallback`).
pub fn caught<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// The `nvr` value references at `vr` (an empty slice for `nvr` 0).
///
/// # Safety
/// `vr` points to `nvr` readable values, or `nvr` is 0.
pub unsafe fn refs<'a>(vr: *const u32, nvr: usize) -> Result<&'a [u32], FmuError> {
    if nvr == 0 {
        return Ok(&[]);
    }
    if vr.is_null() {
        return Err(FmuError::new("the value reference array is null"));
    }
    // SAFETY: not null, and the caller's contract gives `nvr` readable values
    Ok(unsafe { std::slice::from_raw_parts(vr, nvr) })
}

/// A C string argument, as UTF-8.
///
/// # Safety
/// `s` is null or a NUL-terminated string.
pub unsafe fn text<'a>(s: *const c_char, what: &str) -> Result<&'a str, FmuError> {
    if s.is_null() {
        return Err(FmuError::new(format!("{what} is null")));
    }
    // SAFETY: not null, and the caller's contract makes it NUL-terminated
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| FmuError::new(format!("{what} is not UTF-8")))
}

/// The model whose GUID `guid` is.
pub fn kind_of(guid: &str) -> Result<ModelKind, FmuError> {
    [ModelKind::Gangway, ModelKind::Vessel]
        .into_iter()
        .find(|k| k.guid() == guid)
        .ok_or_else(|| {
            FmuError::new(format!(
                "fmuGUID {guid} is not this library's (gangway {}, vessel {}): the model description is of another build",
                ModelKind::Gangway.guid(),
                ModelKind::Vessel.guid()
            ))
        })
}

/// The folder a `file:` URI names (`file:///a/b`, `file://localhost/a/b`,
/// `file:/a/b`; percent-escapes decoded).
pub fn resource_folder(uri: &str) -> Result<std::path::PathBuf, FmuError> {
    let bad = || FmuError::new(format!("fmuResourceLocation '{uri}' is not a file: URI of a folder"));
    let rest = uri.strip_prefix("file:").ok_or_else(bad)?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        let slash = r.find('/').ok_or_else(bad)?;
        let host = &r[..slash];
        if !(host.is_empty() || host == "localhost") {
            return Err(bad());
        }
        &r[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(bad());
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' {
            let hex = bytes.get(k + 1..k + 3).ok_or_else(bad)?;
            let hex = std::str::from_utf8(hex).map_err(|_| bad())?;
            out.push(u8::from_str_radix(hex, 16).map_err(|_| bad())?);
            k += 3;
        } else {
            out.push(bytes[k]);
            k += 1;
        }
    }
    let s = String::from_utf8(out).map_err(|_| bad())?;
    Ok(std::path::PathBuf::from(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_of_each_form_name_the_folder() {
        for uri in [
            "file:///tmp/a%20b/resources",
            "file://localhost/tmp/a%20b/resources",
            "file:/tmp/a%20b/resources",
        ] {
            assert_eq!(
                resource_folder(uri).expect(uri),
                std::path::PathBuf::from("/tmp/a b/resources")
            );
        }
        for bad in ["http://x/y", "file://host/x", "file:relative", "file:///x%zz"] {
            assert!(resource_folder(bad).is_err(), "{bad}");
        }
    }
}
