//! The FMI 2.0 co-simulation entry points of the gangway and vessel FMUs.
//! Each is a thin C layer over [`gangway_sim::fmi::Instance`]: it checks its
//! pointers, runs inside [`component::guarded`] (a panic never unwinds into
//! the master: it is `fmi2Fatal`), and logs why a call failed.
//! Model-exchange and input-derivative functions are not supported; they
//! return `fmi2Error` and say so.

//!
//! # Safety
//!
//! Every entry point is called by an FMI 2.0 master, and relies on what the
//! standard asks of it (FMI 2.0.4, section 2.1): a component argument is null
//! or a pointer `fmi2Instantiate` returned and `fmi2FreeInstance` has not yet
//! freed; an array argument is null or holds the number of elements its count
//! argument names; a string argument is null or a NUL-terminated string; an
//! FMU state is null or one this library made and has not freed; and calls
//! on one component do not overlap. Within that contract each entry point
//! checks the rest itself: null pointers, counts, references, and the
//! component's own magic number ([`component::component`]).
#![deny(unsafe_op_in_unsafe_fn)]

pub mod component;

use component::*;
use gangway_sim::fmi::{Category, FmuError, Instance, Snapshot};
use std::ffi::{c_char, c_int, c_void, CString};

type Comp = *mut c_void;

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Comp {
    caught(std::ptr::null_mut(), || {
        // SAFETY: null (None) or the master's callback table, as FMI asks
        let callbacks = unsafe { functions.as_ref() };
        let logger = callbacks.and_then(|f| f.logger);
        let env = callbacks.map_or(std::ptr::null_mut(), |f| f.component_environment);
        // SAFETY: a string argument: null or NUL-terminated
        let name = unsafe { text(instance_name, "instanceName") }
            .unwrap_or("gangway")
            .to_string();
        let refuse = |why: String| {
            // a component only to reach the logger with the reason
            let c = Component::new(
                Instance::new(gangway_sim::fmi::ModelKind::Gangway, &name, Default::default()),
                logger,
                env,
                true,
            );
            c.log(FMI2_ERROR, Category::Error, &format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse("this FMU is for co-simulation only (fmi2CoSimulation)".into());
        }
        let made = (|| -> Result<Instance, FmuError> {
            // SAFETY: string arguments: null or NUL-terminated
            let kind = kind_of(unsafe { text(guid, "fmuGUID") }?)?;
            // SAFETY: as above
            let folder = resource_folder(unsafe { text(resource_location, "fmuResourceLocation") }?)?;
            if !folder.is_dir() {
                return Err(FmuError::new(format!(
                    "fmuResourceLocation {} is not a folder",
                    folder.display()
                )));
            }
            Ok(Instance::new(kind, &name, folder))
        })();
        match made {
            Ok(inst) => Box::into_raw(Box::new(Component::new(inst, logger, env, logging_on != 0))) as Comp,
            Err(e) => refuse(e.0),
        }
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Comp) {
    caught((), || {
        // SAFETY: a component argument: null or live (its tag is checked)
        if unsafe { component(c) }.is_some() {
            // SAFETY: ours, made by Box::into_raw in fmi2Instantiate, and freed
            // once: the master frees an instance once
            drop(unsafe { Box::from_raw(c as *mut Component) });
        }
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Comp,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    guarded(c, "fmi2SetDebugLogging", |comp| {
        let mut names = Vec::new();
        if n_categories > 0 {
            if categories.is_null() {
                return Err(FmuError::new("the category array is null"));
            }
            for k in 0..n_categories {
                // SAFETY: not null, and it holds `n_categories` strings
                let name = unsafe { text(*categories.add(k), "a category") }?;
                if !Category::ALL.iter().any(|c| c.name() == name) {
                    return Err(FmuError::new(format!(
                        "no log category '{name}' (there are {})",
                        Category::ALL.map(|c| c.name()).join(", ")
                    )));
                }
                names.push(name.to_string());
            }
        }
        comp.logging_on = logging_on != 0;
        comp.categories = names;
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Comp,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi2Boolean,
    _stop_time: f64,
) -> Fmi2Status {
    guarded(c, "fmi2SetupExperiment", |_| {
        if start_time != 0.0 {
            return Err(FmuError::new(format!(
                "startTime {start_time} s: a session starts at 0 s (its scenario's timeline is from 0)"
            )));
        }
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2EnterInitializationMode", |comp| {
        comp.inst.enter_initialization().map(|_| FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2ExitInitializationMode", |comp| {
        comp.inst.exit_initialization().map(|_| FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2Terminate", |comp| comp.inst.terminate().map(|_| FMI2_OK))
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2Reset", |comp| {
        comp.inst.reset();
        Ok(FMI2_OK)
    })
}

/// Gets `nvr` values through `get` into `out`.
///
/// # Safety
/// `c` is null or a live component; `vr` and `out` are null or hold `nvr`
/// elements.
unsafe fn get_values<T: Copy>(
    c: Comp,
    what: &str,
    vr: *const u32,
    nvr: usize,
    out: *mut T,
    get: impl Fn(&mut Instance, u32) -> Result<T, FmuError>,
) -> Fmi2Status {
    guarded(c, what, |comp| {
        // SAFETY: `vr` holds `nvr` references (the caller's contract)
        let refs = unsafe { refs(vr, nvr) }?;
        if nvr > 0 && out.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        for (k, r) in refs.iter().enumerate() {
            // SAFETY: not null, and it holds `nvr` values; k < nvr
            unsafe { *out.add(k) = get(&mut comp.inst, *r)? };
        }
        Ok(FMI2_OK)
    })
}

/// Sets `nvr` values from `values` through `set`.
///
/// # Safety
/// `c` is null or a live component; `vr` and `values` are null or hold `nvr`
/// elements.
unsafe fn set_values<T: Copy>(
    c: Comp,
    what: &str,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    set: impl Fn(&mut Instance, u32, T) -> Result<(), FmuError>,
) -> Fmi2Status {
    guarded(c, what, |comp| {
        // SAFETY: `vr` holds `nvr` references (the caller's contract)
        let refs = unsafe { refs(vr, nvr) }?;
        if nvr > 0 && values.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        for (k, r) in refs.iter().enumerate() {
            // SAFETY: not null, and it holds `nvr` values; k < nvr
            set(&mut comp.inst, *r, unsafe { *values.add(k) })?;
        }
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: Comp, vr: *const u32, nvr: usize, value: *mut f64) -> Fmi2Status {
    // SAFETY: the caller's contract is get_values' own
    unsafe { get_values(c, "fmi2GetReal", vr, nvr, value, |i, r| i.get_real(r)) }
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(c: Comp, vr: *const u32, nvr: usize, value: *mut c_int) -> Fmi2Status {
    // SAFETY: the caller's contract is get_values' own
    unsafe { get_values(c, "fmi2GetInteger", vr, nvr, value, |i, r| i.get_integer(r)) }
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(c: Comp, vr: *const u32, nvr: usize, value: *mut Fmi2Boolean) -> Fmi2Status {
    // SAFETY: the caller's contract is get_values' own
    unsafe {
        get_values(c, "fmi2GetBoolean", vr, nvr, value, |i, r| {
            i.get_boolean(r).map(c_int::from)
        })
    }
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: Comp, vr: *const u32, nvr: usize, value: *mut *const c_char) -> Fmi2Status {
    guarded(c, "fmi2GetString", |comp| {
        // SAFETY: `vr` holds `nvr` references (the caller's contract)
        let refs = unsafe { refs(vr, nvr) }?;
        if nvr > 0 && value.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        let mut held = Vec::with_capacity(nvr);
        for r in refs {
            let s = comp.inst.get_string(*r)?;
            held.push(CString::new(s.replace('\0', " ")).unwrap_or_default());
        }
        for (k, s) in held.iter().enumerate() {
            // SAFETY: not null, and it holds `nvr` pointers; k < nvr
            unsafe { *value.add(k) = s.as_ptr() };
        }
        // valid until the next call, as FMI asks
        comp.strings = held;
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: Comp, vr: *const u32, nvr: usize, value: *const f64) -> Fmi2Status {
    // SAFETY: the caller's contract is set_values' own
    unsafe { set_values(c, "fmi2SetReal", vr, nvr, value, |i, r, x| i.set_real(r, x)) }
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(c: Comp, vr: *const u32, nvr: usize, value: *const c_int) -> Fmi2Status {
    // SAFETY: the caller's contract is set_values' own
    unsafe { set_values(c, "fmi2SetInteger", vr, nvr, value, |i, r, x| i.set_integer(r, x)) }
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(c: Comp, vr: *const u32, nvr: usize, value: *const Fmi2Boolean) -> Fmi2Status {
    // SAFETY: the caller's contract is set_values' own
    unsafe { set_values(c, "fmi2SetBoolean", vr, nvr, value, |i, r, x| i.set_boolean(r, x != 0)) }
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(c: Comp, vr: *const u32, nvr: usize, value: *const *const c_char) -> Fmi2Status {
    guarded(c, "fmi2SetString", |comp| {
        // SAFETY: `vr` holds `nvr` references (the caller's contract)
        let refs = unsafe { refs(vr, nvr) }?;
        if nvr > 0 && value.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        for (k, r) in refs.iter().enumerate() {
            // SAFETY: not null, it holds `nvr` strings (k < nvr), each
            // NUL-terminated
            let s = unsafe { text(*value.add(k), "a string value") }?;
            comp.inst.set_string(*r, s)?;
        }
        Ok(FMI2_OK)
    })
}

/// Puts `snap` where `state` points: a new state when it is null, else
/// over the one there (FMI: a non-null state is overwritten in place).
///
/// # Safety
/// `state` is valid, and null or a state of this library.
unsafe fn store(state: *mut *mut c_void, snap: Snapshot) {
    // SAFETY: `state` is valid (this function's contract)
    let old = unsafe { *state } as *mut Snapshot;
    if old.is_null() {
        // SAFETY: as above
        unsafe { *state = Box::into_raw(Box::new(snap)) as *mut c_void };
    } else {
        // SAFETY: a state of this library, not yet freed
        unsafe { *old = snap };
    }
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Comp, state: *mut *mut c_void) -> Fmi2Status {
    guarded(c, "fmi2GetFMUstate", |comp| {
        if state.is_null() {
            return Err(FmuError::new("the state pointer is null"));
        }
        // SAFETY: not null, and null or ours where it points (FMI's contract)
        unsafe { store(state, comp.inst.snapshot()) };
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Comp, state: *mut c_void) -> Fmi2Status {
    guarded(c, "fmi2SetFMUstate", |comp| {
        // SAFETY: an FMU state argument: null (refused) or one of ours
        let snap = unsafe { (state as *const Snapshot).as_ref() }.ok_or_else(|| FmuError::new("the state is null"))?;
        comp.inst.restore(snap);
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Comp, state: *mut *mut c_void) -> Fmi2Status {
    guarded(c, "fmi2FreeFMUstate", |_| {
        // SAFETY: read only once `state` is known not null
        if !state.is_null() && !unsafe { *state }.is_null() {
            // SAFETY: ours, made by Box::into_raw in `store`, and nulled
            // below so that it is freed once
            unsafe {
                drop(Box::from_raw(*state as *mut Snapshot));
                *state = std::ptr::null_mut();
            }
        }
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: Comp, state: *mut c_void, size: *mut usize) -> Fmi2Status {
    guarded(c, "fmi2SerializedFMUstateSize", |comp| {
        // SAFETY: an FMU state argument: null (refused) or one of ours
        let snap = unsafe { (state as *const Snapshot).as_ref() }.ok_or_else(|| FmuError::new("the state is null"))?;
        if size.is_null() {
            return Err(FmuError::new("the size pointer is null"));
        }
        let len = comp.inst.serialize_snapshot(snap)?.len();
        // SAFETY: not null, and the master's to write
        unsafe { *size = len };
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Comp,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    guarded(c, "fmi2SerializeFMUstate", |comp| {
        // SAFETY: an FMU state argument: null (refused) or one of ours
        let snap = unsafe { (state as *const Snapshot).as_ref() }.ok_or_else(|| FmuError::new("the state is null"))?;
        let data = comp.inst.serialize_snapshot(snap)?;
        if bytes.is_null() || size < data.len() {
            return Err(FmuError::new(format!(
                "the buffer holds {size} bytes; the state needs {}",
                data.len()
            )));
        }
        // SAFETY: `bytes` is not null and holds `size` ≥ data.len() bytes; a
        // buffer of ours and one of the master's do not overlap
        unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), bytes as *mut u8, data.len()) };
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Comp,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi2Status {
    guarded(c, "fmi2DeSerializeFMUstate", |comp| {
        if bytes.is_null() || state.is_null() {
            return Err(FmuError::new("a null buffer or state pointer"));
        }
        // SAFETY: not null, and it holds `size` bytes (the caller's contract)
        let data = unsafe { std::slice::from_raw_parts(bytes as *const u8, size) };
        let snap = comp.inst.deserialize_snapshot(data)?;
        // SAFETY: not null, and null or ours where it points
        unsafe { store(state, snap) };
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Comp,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    guarded(c, "fmi2DoStep", |comp| {
        let r = comp.inst.do_step(current_communication_point, communication_step_size);
        comp.last_step = if r.is_ok() { FMI2_OK } else { FMI2_ERROR };
        r.map(|_| FMI2_OK)
    })
}

fn unsupported(c: Comp, what: &str) -> Fmi2Status {
    guarded(c, what, |_| {
        Err(FmuError::new(
            "not supported by this FMU (co-simulation without input or output derivatives, directional derivatives or asynchronous steps)",
        ))
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: Comp,
    _unknown: *const u32,
    _n_unknown: usize,
    _known: *const u32,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    unsupported(c, "fmi2GetDirectionalDerivative")
}

#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: Comp,
    _vr: *const u32,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    unsupported(c, "fmi2SetRealInputDerivatives")
}

#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: Comp,
    _vr: *const u32,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    unsupported(c, "fmi2GetRealOutputDerivatives")
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: Comp) -> Fmi2Status {
    unsupported(c, "fmi2CancelStep")
}

/// fmi2StatusKind
const DO_STEP_STATUS: c_int = 0;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Comp, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status {
    guarded(c, "fmi2GetStatus", |comp| {
        if value.is_null() || kind != DO_STEP_STATUS {
            return Err(FmuError::new(
                "only fmi2DoStepStatus is asked with fmi2GetStatus (steps are synchronous)",
            ));
        }
        // SAFETY: not null, and the master's to write
        unsafe { *value = comp.last_step };
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Comp, kind: c_int, value: *mut f64) -> Fmi2Status {
    guarded(c, "fmi2GetRealStatus", |comp| {
        if value.is_null() || kind != LAST_SUCCESSFUL_TIME {
            return Err(FmuError::new("only fmi2LastSuccessfulTime is a Real status"));
        }
        // SAFETY: not null, and the master's to write
        unsafe { *value = comp.inst.time_s().unwrap_or(0.0) };
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Comp, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
    unsupported(c, "fmi2GetIntegerStatus")
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Comp, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    guarded(c, "fmi2GetBooleanStatus", |_| {
        if value.is_null() || kind != TERMINATED {
            return Err(FmuError::new("only fmi2Terminated is a Boolean status"));
        }
        // the model never asks to end the simulation
        // SAFETY: not null, and the master's to write
        unsafe { *value = 0 };
        Ok(FMI2_OK)
    })
}

/// # Safety
/// The FMI 2.0 caller's contract in the crate's documentation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: Comp, _kind: c_int, _value: *mut *const c_char) -> Fmi2Status {
    unsupported(c, "fmi2GetStringStatus")
}

// keep the discard status named for readers of the status table
const _: Fmi2Status = FMI2_DISCARD;
