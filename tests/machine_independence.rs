//! The same answers on every machine. The C library picks its own variant of
//! `pow`, `sin`, `exp`, `log10`… by the processor it runs on (glibc: FMA,
//! AVX2 or SSE2 code), and those variants differ in their last bits, which a
//! closed loop carries into every figure. So the model takes each
//! transcendental function from the `libm` crate (nalgebra's too, by its
//! `libm-force` feature), the same code on every machine and every OS.
//!
//! Here a run with glibc told to hide FMA and AVX (`GLIBC_TUNABLES`), as on a
//! processor without them, must write the same trace, byte for byte, as a run
//! with them. With the C library's functions, `amc-contact`'s trace differed
//! 3.02 s into the run and `bumper`'s 2.65 s in. On a processor without FMA
//! the two runs pick the same variants, and the test shows nothing.

mod scratch;
use scratch::scratch;
use std::path::Path;
use std::process::Command;

/// Both spellings: glibc 2.33 renamed the features (`AVX2_Usable` → `AVX2`);
/// a name it does not know it ignores.
const HIDE_FMA_AND_AVX: &str =
    "glibc.cpu.hwcaps=-AVX2_Usable,-FMA_Usable,-AVX_Usable,-AVX512F_Usable,-AVX2,-FMA,-AVX,-AVX512F";

fn trace(scenario: &str, out: &Path, tunables: Option<&str>) -> Vec<u8> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gangway-sim"));
    cmd.args([
        "run",
        scenario,
        "--duration",
        "8",
        "--sample-hz",
        "500",
        "--no-plots",
        "--out",
    ])
    .arg(out)
    .env_remove("GLIBC_TUNABLES");
    if let Some(t) = tunables {
        cmd.env("GLIBC_TUNABLES", t);
    }
    let run = cmd.output().expect("runs gangway-sim");
    assert!(
        run.status.success(),
        "{scenario}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    std::fs::read(out.join("trace.csv")).expect("trace.csv written")
}

#[test]
#[cfg_attr(
    not(all(target_os = "linux", target_env = "gnu")),
    ignore = "needs glibc: its tunables choose the C library's variants"
)]
fn a_run_writes_the_same_trace_whichever_variants_the_c_library_picks() {
    // where the processor has neither, the two runs pick the same variants
    // and compare nothing: say so rather than pass in silence
    let cpu = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let has = |f: &str| cpu.split_whitespace().any(|w| w == f);
    if !has("fma") && !has("avx") {
        eprintln!("SKIPPED: this processor has neither FMA nor AVX, so hiding them changes no variant");
        return;
    }
    let dir = scratch("machine-independence");
    for scenario in ["amc-contact", "bumper"] {
        let with = trace(scenario, &dir.join(format!("{scenario}-all")), None);
        let without = trace(
            scenario,
            &dir.join(format!("{scenario}-hidden")),
            Some(HIDE_FMA_AND_AVX),
        );
        assert!(with.len() > 100_000, "{scenario}: a trace of 8 s at 500 Hz");
        if let Some(at) = with.iter().zip(&without).position(|(a, b)| a != b) {
            let line = with[..at].iter().filter(|b| **b == b'\n').count() + 1;
            panic!("{scenario}: the traces differ from line {line} with FMA and AVX hidden");
        }
        assert_eq!(with.len(), without.len(), "{scenario}: the traces' lengths");
    }
}
