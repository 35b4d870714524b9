//! The FMI 2.0 co-simulation entry points of the gangway and vessel FMUs.
//! Each is a thin C layer over [`gangway_sim::fmu::Instance`]: it checks its
//! pointers, runs inside [`component::guarded`] (a panic never unwinds into
//! the master: it is `fmi2Fatal`), and logs why a call failed.
//! Model-exchange and input-derivative functions are not supported; they
//! return `fmi2Error` and say so.

// The entry points are called from C with C's raw pointers; each checks them
// before use.
#![allow(clippy::missing_safety_doc)]

pub mod component;

use component::*;
use gangway_sim::fmu::{Category, FmuError, Instance, Snapshot};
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
        let callbacks = functions.as_ref();
        let logger = callbacks.and_then(|f| f.logger);
        let env = callbacks.map_or(std::ptr::null_mut(), |f| f.component_environment);
        let name = text(instance_name, "instanceName").unwrap_or("gangway").to_string();
        let refuse = |why: String| {
            // a component only to reach the logger with the reason
            let c = Component::new(
                Instance::new(gangway_sim::fmu::ModelKind::Gangway, &name, Default::default()),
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
            let kind = kind_of(text(guid, "fmuGUID")?)?;
            let folder = resource_folder(text(resource_location, "fmuResourceLocation")?)?;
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

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Comp) {
    caught((), || {
        if component(c).is_some() {
            drop(Box::from_raw(c as *mut Component));
        }
    })
}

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
                let name = text(*categories.add(k), "a category")?;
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

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2EnterInitializationMode", |comp| {
        comp.inst.enter_initialization().map(|_| FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2ExitInitializationMode", |comp| {
        comp.inst.exit_initialization().map(|_| FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2Terminate", |comp| comp.inst.terminate().map(|_| FMI2_OK))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Comp) -> Fmi2Status {
    guarded(c, "fmi2Reset", |comp| {
        comp.inst.reset();
        Ok(FMI2_OK)
    })
}

/// Gets `nvr` values through `get` into `out`.
unsafe fn get_values<T: Copy>(
    c: Comp,
    what: &str,
    vr: *const u32,
    nvr: usize,
    out: *mut T,
    get: impl Fn(&mut Instance, u32) -> Result<T, FmuError>,
) -> Fmi2Status {
    guarded(c, what, |comp| {
        let refs = refs(vr, nvr)?;
        if nvr > 0 && out.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        for (k, r) in refs.iter().enumerate() {
            *out.add(k) = get(&mut comp.inst, *r)?;
        }
        Ok(FMI2_OK)
    })
}

/// Sets `nvr` values from `values` through `set`.
unsafe fn set_values<T: Copy>(
    c: Comp,
    what: &str,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    set: impl Fn(&mut Instance, u32, T) -> Result<(), FmuError>,
) -> Fmi2Status {
    guarded(c, what, |comp| {
        let refs = refs(vr, nvr)?;
        if nvr > 0 && values.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        for (k, r) in refs.iter().enumerate() {
            set(&mut comp.inst, *r, *values.add(k))?;
        }
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: Comp, vr: *const u32, nvr: usize, value: *mut f64) -> Fmi2Status {
    get_values(c, "fmi2GetReal", vr, nvr, value, |i, r| i.get_real(r))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(c: Comp, vr: *const u32, nvr: usize, value: *mut c_int) -> Fmi2Status {
    get_values(c, "fmi2GetInteger", vr, nvr, value, |i, r| i.get_integer(r))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(c: Comp, vr: *const u32, nvr: usize, value: *mut Fmi2Boolean) -> Fmi2Status {
    get_values(c, "fmi2GetBoolean", vr, nvr, value, |i, r| {
        i.get_boolean(r).map(c_int::from)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(c: Comp, vr: *const u32, nvr: usize, value: *mut *const c_char) -> Fmi2Status {
    guarded(c, "fmi2GetString", |comp| {
        let refs = refs(vr, nvr)?;
        if nvr > 0 && value.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        let mut held = Vec::with_capacity(nvr);
        for r in refs {
            let s = comp.inst.get_string(*r)?;
            held.push(CString::new(s.replace('\0', " ")).unwrap_or_default());
        }
        for (k, s) in held.iter().enumerate() {
            *value.add(k) = s.as_ptr();
        }
        // valid until the next call, as FMI asks
        comp.strings = held;
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: Comp, vr: *const u32, nvr: usize, value: *const f64) -> Fmi2Status {
    set_values(c, "fmi2SetReal", vr, nvr, value, |i, r, x| i.set_real(r, x))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(c: Comp, vr: *const u32, nvr: usize, value: *const c_int) -> Fmi2Status {
    set_values(c, "fmi2SetInteger", vr, nvr, value, |i, r, x| i.set_integer(r, x))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(c: Comp, vr: *const u32, nvr: usize, value: *const Fmi2Boolean) -> Fmi2Status {
    set_values(c, "fmi2SetBoolean", vr, nvr, value, |i, r, x| i.set_boolean(r, x != 0))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(c: Comp, vr: *const u32, nvr: usize, value: *const *const c_char) -> Fmi2Status {
    guarded(c, "fmi2SetString", |comp| {
        let refs = refs(vr, nvr)?;
        if nvr > 0 && value.is_null() {
            return Err(FmuError::new("the value array is null"));
        }
        for (k, r) in refs.iter().enumerate() {
            let s = text(*value.add(k), "a string value")?;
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
    let old = *state as *mut Snapshot;
    if old.is_null() {
        *state = Box::into_raw(Box::new(snap)) as *mut c_void;
    } else {
        *old = snap;
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Comp, state: *mut *mut c_void) -> Fmi2Status {
    guarded(c, "fmi2GetFMUstate", |comp| {
        if state.is_null() {
            return Err(FmuError::new("the state pointer is null"));
        }
        store(state, comp.inst.snapshot());
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Comp, state: *mut c_void) -> Fmi2Status {
    guarded(c, "fmi2SetFMUstate", |comp| {
        let snap = (state as *const Snapshot)
            .as_ref()
            .ok_or_else(|| FmuError::new("the state is null"))?;
        comp.inst.restore(snap);
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Comp, state: *mut *mut c_void) -> Fmi2Status {
    guarded(c, "fmi2FreeFMUstate", |_| {
        if !state.is_null() && !(*state).is_null() {
            drop(Box::from_raw(*state as *mut Snapshot));
            *state = std::ptr::null_mut();
        }
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: Comp, state: *mut c_void, size: *mut usize) -> Fmi2Status {
    guarded(c, "fmi2SerializedFMUstateSize", |comp| {
        let snap = (state as *const Snapshot)
            .as_ref()
            .ok_or_else(|| FmuError::new("the state is null"))?;
        if size.is_null() {
            return Err(FmuError::new("the size pointer is null"));
        }
        *size = comp.inst.serialize_snapshot(snap)?.len();
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Comp,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    guarded(c, "fmi2SerializeFMUstate", |comp| {
        let snap = (state as *const Snapshot)
            .as_ref()
            .ok_or_else(|| FmuError::new("the state is null"))?;
        let data = comp.inst.serialize_snapshot(snap)?;
        if bytes.is_null() || size < data.len() {
            return Err(FmuError::new(format!(
                "the buffer holds {size} bytes; the state needs {}",
                data.len()
            )));
        }
        std::ptr::copy_nonoverlapping(data.as_ptr(), bytes as *mut u8, data.len());
        Ok(FMI2_OK)
    })
}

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
        let data = std::slice::from_raw_parts(bytes as *const u8, size);
        store(state, comp.inst.deserialize_snapshot(data)?);
        Ok(FMI2_OK)
    })
}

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

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Comp, kind: c_int, value: *mut Fmi2Status) -> Fmi2Status {
    guarded(c, "fmi2GetStatus", |comp| {
        if value.is_null() || kind != DO_STEP_STATUS {
            return Err(FmuError::new(
                "only fmi2DoStepStatus is asked with fmi2GetStatus (steps are synchronous)",
            ));
        }
        *value = comp.last_step;
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Comp, kind: c_int, value: *mut f64) -> Fmi2Status {
    guarded(c, "fmi2GetRealStatus", |comp| {
        if value.is_null() || kind != LAST_SUCCESSFUL_TIME {
            return Err(FmuError::new("only fmi2LastSuccessfulTime is a Real status"));
        }
        *value = comp.inst.time_s().unwrap_or(0.0);
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Comp, _kind: c_int, _value: *mut c_int) -> Fmi2Status {
    unsupported(c, "fmi2GetIntegerStatus")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Comp, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    guarded(c, "fmi2GetBooleanStatus", |_| {
        if value.is_null() || kind != TERMINATED {
            return Err(FmuError::new("only fmi2Terminated is a Boolean status"));
        }
        // the model never asks to end the simulation
        *value = 0;
        Ok(FMI2_OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: Comp, _kind: c_int, _value: *mut *const c_char) -> Fmi2Status {
    unsupported(c, "fmi2GetStringStatus")
}

// keep the discard status named for readers of the status table
const _: Fmi2Status = FMI2_DISCARD;
