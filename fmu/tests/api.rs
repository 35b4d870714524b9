//! The FMI 2.0 entry points called as a master calls them: rolling back
//! with get/set state, serialised states, bad parameters and steps, NaN and
//! huge values on every input, two instances in one process, a vessel from
//! the inputs, and the messages each failure logs.

use gangway_fmu::component::{CallbackFunctions, Logger, FMI2_CO_SIMULATION, FMI2_ERROR, FMI2_OK};
use gangway_fmu::*;
use gangway_sim::fmi::variables::{Causality, Type, Variable};
use gangway_sim::fmi::{package, ModelKind};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

/// The messages logged, per environment pointer (the instance's log).
struct Log(Mutex<Vec<(i32, String, String)>>);

/// The logger as the entry points call it: the format is `"%s"` and the
/// message its one argument (a fixed-argument function is called the same
/// way as a variadic one on this platform's C ABI).
unsafe extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    let log = &*(env as *const Log);
    assert_eq!(CStr::from_ptr(format).to_str(), Ok("%s"));
    let cat = CStr::from_ptr(category).to_string_lossy().into_owned();
    let msg = CStr::from_ptr(message).to_string_lossy().into_owned();
    log.0.lock().expect("log").push((status, cat, msg));
}

/// The package's resources, written to a folder once per test.
fn resources() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("tempdir");
    let files = package::files(&package::Contents {
        kind: ModelKind::Gangway,
        library: &[],
        urdf: gangway_sim::model::DEFAULT_URDF,
        params: gangway_sim::config::params::DEFAULT_PARAMS_TOML,
    });
    for (name, bytes) in files {
        if let Some(rel) = name.strip_prefix("resources/") {
            let p = dir.path().join(rel);
            std::fs::create_dir_all(p.parent().expect("parent")).expect("mkdir");
            std::fs::write(p, bytes).expect("write");
        }
    }
    dir
}

struct Fmu {
    c: *mut c_void,
    log: Box<Log>,
    kind: ModelKind,
    _callbacks: Box<CallbackFunctions>,
}

impl Fmu {
    fn new(kind: ModelKind, res: &std::path::Path, name: &str) -> Fmu {
        let log = Box::new(Log(Mutex::new(Vec::new())));
        let callbacks = Box::new(CallbackFunctions {
            // SAFETY: see `logger`
            logger: Some(unsafe { std::mem::transmute::<*const (), Logger>(logger as *const ()) }),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Log as *mut c_void,
        });
        let name = CString::new(name).expect("name");
        let guid = CString::new(kind.guid()).expect("guid");
        let uri = CString::new(format!("file://{}", res.display())).expect("uri");
        // SAFETY: every pointer is valid for the call
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                uri.as_ptr(),
                &*callbacks,
                0,
                1,
            )
        };
        assert!(!c.is_null(), "instantiated: {:?}", log.0.lock().expect("log"));
        Fmu {
            c,
            log,
            kind,
            _callbacks: callbacks,
        }
    }

    fn var(&self, name: &str) -> &'static Variable {
        self.kind
            .variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    fn set_string(&self, name: &str, value: &str) -> c_int {
        let v = CString::new(value).expect("value");
        let p = v.as_ptr();
        unsafe { fmi2SetString(self.c, &self.var(name).vr, 1, &p) }
    }

    fn set_real(&self, name: &str, x: f64) -> c_int {
        unsafe { fmi2SetReal(self.c, &self.var(name).vr, 1, &x) }
    }

    fn set_integer(&self, name: &str, x: c_int) -> c_int {
        unsafe { fmi2SetInteger(self.c, &self.var(name).vr, 1, &x) }
    }

    fn init(&self) -> c_int {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), FMI2_OK);
            fmi2ExitInitializationMode(self.c)
        }
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }

    /// Every Real output's bits.
    fn outputs(&self) -> Vec<u64> {
        let refs: Vec<u32> = self
            .kind
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == Type::Real)
            .map(|v| v.vr)
            .collect();
        let mut out = vec![0.0; refs.len()];
        assert_eq!(
            unsafe { fmi2GetReal(self.c, refs.as_ptr(), refs.len(), out.as_mut_ptr()) },
            FMI2_OK
        );
        out.iter().map(|x| x.to_bits()).collect()
    }

    fn real(&self, name: &str) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(unsafe { fmi2GetReal(self.c, &self.var(name).vr, 1, &mut x) }, FMI2_OK);
        x
    }

    /// Steps `n` communication steps of `h` from `t`, returning the outputs after each.
    fn run(&self, t: f64, h: f64, n: usize) -> Vec<Vec<u64>> {
        (0..n)
            .map(|k| {
                assert_eq!(self.step(t + k as f64 * h, h), FMI2_OK, "{:?}", self.errors());
                self.outputs()
            })
            .collect()
    }

    fn errors(&self) -> Vec<String> {
        let log = self.log.0.lock().expect("log");
        log.iter()
            .filter(|(s, _, _)| *s >= FMI2_ERROR)
            .map(|(_, _, m)| m.clone())
            .collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn gangway(res: &std::path::Path, scenario: &str) -> Fmu {
    let f = Fmu::new(ModelKind::Gangway, res, "g");
    assert_eq!(f.set_string("scenario", scenario), FMI2_OK);
    assert_eq!(f.init(), FMI2_OK, "{:?}", f.errors());
    f
}

#[test]
fn rolling_back_with_get_and_set_state_steps_again_bit_for_bit() {
    let res = resources();
    let f = gangway(res.path(), "amc-loaded");
    let h = 0.01;
    f.run(0.0, h, 100);
    let mut state: *mut c_void = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut state) }, FMI2_OK);
    let first = f.run(1.0, h, 100);
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, state) }, FMI2_OK);
    let again = f.run(1.0, h, 100);
    assert_eq!(first, again, "the same outputs after rolling back");
    // serialised and read back into a fresh state
    let mut size = 0usize;
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(f.c, state, &mut size) }, FMI2_OK);
    let mut bytes = vec![0 as c_char; size];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(f.c, state, bytes.as_mut_ptr(), size) },
        FMI2_OK
    );
    let other = gangway(res.path(), "amc-loaded");
    let mut read: *mut c_void = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size, &mut read) },
        FMI2_OK,
        "{:?}",
        other.errors()
    );
    assert_eq!(unsafe { fmi2SetFMUstate(other.c, read) }, FMI2_OK);
    assert_eq!(other.run(1.0, h, 100), first, "a serialised state steps on the same");
    // a corrupt state is refused and changes nothing
    bytes[20] ^= 0x55;
    let mut bad: *mut c_void = std::ptr::null_mut();
    let s = unsafe { fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size / 2, &mut bad) };
    assert_eq!(s, FMI2_ERROR);
    assert!(bad.is_null());
    unsafe {
        fmi2FreeFMUstate(f.c, &mut state);
        fmi2FreeFMUstate(other.c, &mut read);
    }
    assert!(state.is_null());
}

#[test]
fn bad_parameters_and_steps_are_errors_that_name_their_cause() {
    let res = resources();
    let f = Fmu::new(ModelKind::Gangway, res.path(), "bad");
    assert_eq!(f.set_string("scenario", "no-such-scenario"), FMI2_OK);
    assert_eq!(f.init(), FMI2_ERROR);
    assert!(
        f.errors()
            .iter()
            .any(|m| m.contains("scenario") && m.contains("no-such-scenario")),
        "{:?}",
        f.errors()
    );
    let f = Fmu::new(ModelKind::Gangway, res.path(), "bad");
    assert_eq!(f.set_string("scenario", "../../etc/passwd"), FMI2_OK);
    assert_eq!(f.init(), FMI2_ERROR);
    assert!(
        f.errors().iter().any(|m| m.contains("inside the FMU's resources")),
        "{:?}",
        f.errors()
    );
    let f = Fmu::new(ModelKind::Gangway, res.path(), "bad");
    assert_eq!(f.set_string("controller", "turbo"), FMI2_OK);
    assert_eq!(f.init(), FMI2_ERROR);
    assert!(
        f.errors()
            .iter()
            .any(|m| m.contains("controller") && m.contains("turbo")),
        "{:?}",
        f.errors()
    );
    let f = Fmu::new(ModelKind::Gangway, res.path(), "bad");
    assert_eq!(f.set_real("force_target", 20.0), FMI2_OK);
    assert_eq!(f.init(), FMI2_ERROR);
    assert!(
        f.errors().iter().any(|m| m.contains("force_target")),
        "{:?}",
        f.errors()
    );
    let f = Fmu::new(ModelKind::Gangway, res.path(), "bad");
    assert_eq!(f.set_integer("vessel_source", 7), FMI2_ERROR);
    assert!(
        f.errors()
            .iter()
            .any(|m| m.contains("vessel_source") && m.contains("internal")),
        "{:?}",
        f.errors()
    );
    // a step that is not a whole number of 2 ms steps
    let f = gangway(res.path(), "amc");
    assert_eq!(f.step(0.0, 0.003), FMI2_ERROR);
    assert!(
        f.errors()
            .iter()
            .any(|m| m.contains("0.003") && m.contains("whole number")),
        "{:?}",
        f.errors()
    );
    // a step longer than the stated maximum: refused at once, named
    let started = std::time::Instant::now();
    assert_eq!(f.step(0.0, 1e9), FMI2_ERROR);
    assert!(started.elapsed().as_secs_f64() < 5.0, "refused, not run");
    assert!(
        f.errors()
            .iter()
            .any(|m| m.contains("1000000000") && m.contains("maximum of 3600 s")),
        "{:?}",
        f.errors()
    );
    assert_eq!(f.step(0.5, 0.01), FMI2_ERROR, "not the model's time");
    assert_eq!(f.step(0.0, 0.01), FMI2_OK, "the instance goes on");
    // a parameter cannot change once stepping
    assert_eq!(f.set_real("tip_mass", 100.0), FMI2_ERROR);
    assert!(f.errors().iter().any(|m| m.contains("tip_mass") && m.contains("fixed")));
}

#[test]
fn nan_infinity_and_huge_values_on_every_input_are_refused_by_name() {
    let res = resources();
    let f = gangway(res.path(), "amc");
    let reference = gangway(res.path(), "amc");
    let inputs: Vec<&Variable> = ModelKind::Gangway
        .variables()
        .iter()
        .filter(|v| v.causality != Causality::Output && v.ty == Type::Real)
        .collect();
    assert!(inputs.len() > 20);
    for v in &inputs {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300] {
            assert_eq!(f.set_real(&v.name, x), FMI2_ERROR, "{} = {x}", v.name);
            let errs = f.errors();
            assert!(
                errs.last().is_some_and(|m| m.contains(&v.name)),
                "{} = {x}: {errs:?}",
                v.name
            );
        }
    }
    for n in [-5, 1 << 30] {
        assert_eq!(f.set_integer("command.mode", n), FMI2_ERROR);
    }
    // nothing was taken: the instance steps as one that was never fuzzed
    assert_eq!(f.run(0.0, 0.01, 50), reference.run(0.0, 0.01, 50));
}

#[test]
fn two_instances_stepped_in_turn_give_what_each_gives_alone() {
    let res = resources();
    let alone_a = gangway(res.path(), "amc-loaded").run(0.0, 0.01, 150);
    let alone_b = gangway(res.path(), "bumper").run(0.0, 0.01, 150);
    let a = gangway(res.path(), "amc-loaded");
    let b = gangway(res.path(), "bumper");
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for k in 0..150 {
        let t = k as f64 * 0.01;
        ra.extend(a.run(t, 0.01, 1));
        rb.extend(b.run(t, 0.01, 1));
    }
    assert_eq!(ra, alone_a);
    assert_eq!(rb, alone_b);
    assert_ne!(ra, rb);
}

#[test]
fn the_vessel_fmu_drives_the_gangway_through_its_inputs() {
    let res = resources();
    let internal = gangway(res.path(), "amc");
    let vessel = Fmu::new(ModelKind::Vessel, res.path(), "v");
    assert_eq!(vessel.set_string("scenario", "amc"), FMI2_OK);
    assert_eq!(vessel.init(), FMI2_OK, "{:?}", vessel.errors());
    let g = Fmu::new(ModelKind::Gangway, res.path(), "g");
    assert_eq!(g.set_string("scenario", "amc"), FMI2_OK);
    assert_eq!(g.set_integer("vessel_source", 2), FMI2_OK);
    let names: Vec<String> = ["dof", "dof_rate", "dof_acc"]
        .iter()
        .flat_map(|p| (0..6).map(move |k| format!("vessel.{p}[{k}]")))
        .collect();
    let feed = |g: &Fmu| {
        for n in &names {
            assert_eq!(g.set_real(n, vessel.real(n)), FMI2_OK);
        }
    };
    feed(&g);
    assert_eq!(g.init(), FMI2_OK, "{:?}", g.errors());
    let (h, n) = (0.01, 3000);
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let t = k as f64 * h;
        assert_eq!(internal.step(t, h), FMI2_OK);
        // the gangway steps on the vessel's outputs at t, as a master connects them
        assert_eq!(g.step(t, h), FMI2_OK, "{:?}", g.errors());
        assert_eq!(vessel.step(t, h), FMI2_OK);
        if t > 3.0 {
            let d = (g.real("tip.z") - internal.real("tip.z")).abs();
            worst = worst.max(d);
        }
        // the held motion's end, against the vessel's own at that time
        assert!((g.real("ship.heave") - vessel.real("vessel.dof[2]")).abs() < 1e-6);
        feed(&g);
    }
    // held over 10 ms, the motion is the internal one to within millimetres
    assert!(worst < 2e-3, "tip z differs by {worst} m");
    assert!(worst > 0.0, "the inputs, not the internal sea, drove it");
}

#[test]
fn inputs_reach_the_session_as_actions_and_refusals_are_logged() {
    let res = resources();
    let f = gangway(res.path(), "amc");
    let get_bool = |name: &str| {
        let mut b: c_int = -1;
        assert_eq!(unsafe { fmi2GetBoolean(f.c, &f.var(name).vr, 1, &mut b) }, FMI2_OK);
        b
    };
    let get_int = |name: &str| {
        let mut i: c_int = -1;
        assert_eq!(unsafe { fmi2GetInteger(f.c, &f.var(name).vr, 1, &mut i) }, FMI2_OK);
        i
    };
    assert_eq!(get_int("control.mode"), 2, "amc starts in AMC");
    assert_eq!(get_bool("fault_active.pump_trip"), 0);
    let on: c_int = 1;
    assert_eq!(
        unsafe { fmi2SetBoolean(f.c, &f.var("fault.pump_trip").vr, 1, &on) },
        FMI2_OK
    );
    f.run(0.0, 0.01, 10);
    assert_eq!(get_bool("fault_active.pump_trip"), 1, "the switch injected the fault");
    // bumper mode with no platform in the scene: refused, with the reason logged
    assert_eq!(f.set_integer("command.mode", 3), FMI2_OK);
    f.run(0.1, 0.01, 1);
    assert_eq!(get_int("control.mode"), 2);
    let log = f.log.0.lock().expect("log").clone();
    assert!(
        log.iter()
            .any(|(_, c, m)| c == "logEvents" && m.contains("fault.pump_trip")),
        "{log:?}"
    );
    assert!(
        log.iter()
            .any(|(_, c, m)| c == "logStatusWarning" && m.contains("command.mode") && m.contains("no platform")),
        "{log:?}"
    );
    assert_eq!(f.set_integer("command.mode", 1), FMI2_OK);
    f.run(0.11, 0.01, 1);
    assert_eq!(get_int("control.mode"), 1, "joint mode");
    let off: c_int = 0;
    assert_eq!(
        unsafe { fmi2SetBoolean(f.c, &f.var("fault.pump_trip").vr, 1, &off) },
        FMI2_OK
    );
    f.run(0.12, 0.01, 1);
    assert_eq!(get_bool("fault_active.pump_trip"), 0, "the switch cleared it");
}
