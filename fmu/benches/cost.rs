//! What the FMU costs over `gangway-sim run` on the same scenario: 20
//! simulated seconds of `amc-loaded`, once as `run` does it (the runner:
//! trace at 100 Hz, summary, no plots) and once through the FMI entry points
//! at a 10 ms communication step, every output read at every point, as a
//! master does. Run: `cargo bench -p gangway-fmu --bench cost`.

use criterion::{criterion_group, criterion_main, Criterion};
use gangway_fmu::component::{CallbackFunctions, FMI2_CO_SIMULATION, FMI2_OK};
use gangway_fmu::*;
use gangway_sim::fmi::variables::{Base, Causality};
use gangway_sim::fmi::{package, ModelKind};
use std::ffi::{c_int, CString};

const SECONDS: f64 = 20.0;

fn resources(dir: &std::path::Path) {
    for (name, bytes) in package::files(&package::Contents {
        kind: ModelKind::Gangway,
        library: &[],
        urdf: gangway_sim::model::DEFAULT_URDF,
        params: gangway_sim::config::params::DEFAULT_PARAMS_TOML,
    }) {
        if let Some(rel) = name.strip_prefix("resources/") {
            let p = dir.join(rel);
            std::fs::create_dir_all(p.parent().expect("parent")).expect("mkdir");
            std::fs::write(p, bytes).expect("write");
        }
    }
}

/// The FMU through its entry points, 10 ms communication steps.
fn fmu(dir: &std::path::Path) {
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let kind = ModelKind::Gangway;
    let (name, guid) = (CString::new("bench").unwrap(), CString::new(kind.guid()).unwrap());
    let uri = CString::new(format!("file://{}", dir.display())).unwrap();
    let vars = kind.variables();
    let by = |base: Base| -> Vec<u32> {
        vars.iter()
            .filter(|v| v.causality == Causality::Output && v.ty.base() == base)
            .map(|v| v.vr)
            .collect()
    };
    let (reals, ints, bools) = (by(Base::Real), by(Base::Integer), by(Base::Boolean));
    let scenario = vars.iter().find(|v| v.name == "scenario").unwrap().vr;
    let value = CString::new("amc-loaded").unwrap();
    unsafe {
        let c = fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetString(c, &scenario, 1, &value.as_ptr()), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
        let mut r = vec![0.0; reals.len()];
        let mut i = vec![0 as c_int; ints.len()];
        let mut b = vec![0 as c_int; bools.len()];
        let h = 0.01;
        for k in 0..(SECONDS / h).round() as usize {
            assert_eq!(fmi2DoStep(c, k as f64 * h, h, 1), FMI2_OK);
            assert_eq!(fmi2GetReal(c, reals.as_ptr(), reals.len(), r.as_mut_ptr()), FMI2_OK);
            assert_eq!(fmi2GetInteger(c, ints.as_ptr(), ints.len(), i.as_mut_ptr()), FMI2_OK);
            assert_eq!(fmi2GetBoolean(c, bools.as_ptr(), bools.len(), b.as_mut_ptr()), FMI2_OK);
        }
        std::hint::black_box((&r, &i, &b));
        fmi2FreeInstance(c);
    }
}

/// `gangway-sim run amc-loaded --duration 20 --no-plots`, in-process.
fn run(out: &std::path::Path) {
    let scenario = gangway_sim::drive::scenario::Scenario::load("amc-loaded").unwrap();
    let opts = gangway_sim::drive::runner::RunOptions {
        out_dir: out.to_path_buf(),
        duration_s: Some(SECONDS),
        dt_s: None,
        sample_hz: 100.0,
        progress: false,
        controller: None,
        scene: Default::default(),
        plots: false,
        exact_trace: false,
    };
    let stop = std::sync::atomic::AtomicBool::new(false);
    gangway_sim::drive::runner::run(&scenario, &opts, &stop).unwrap();
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    resources(dir.path());
    let out = dir.path().join("run");
    let mut group = c.benchmark_group("amc-loaded, 20 simulated seconds");
    group.sample_size(10);
    group.bench_function("gangway-sim run", |b| b.iter(|| run(&out)));
    group.bench_function("FMU, 10 ms communication step", |b| b.iter(|| fmu(dir.path())));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
