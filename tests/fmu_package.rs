//! `gangway-sim fmu`: the package's files, its model description, and the
//! errors for a file that is not the FMI library or a scene that does not load.

mod scratch;

use gangway_sim::fmi::{description::model_description, ModelKind};
use std::io::Read;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gangway-sim");

fn fmu(args: &[&str]) -> std::process::Output {
    Command::new(BIN).arg("fmu").args(args).output().expect("runs")
}

/// A stand-in for the library: an ELF header and the entry point's name.
fn fake_library(dir: &std::path::Path) -> std::path::PathBuf {
    let p = dir.join("libfake.so");
    std::fs::write(&p, b"\x7fELF....fmi2DoStep....").expect("write");
    p
}

#[test]
fn the_package_holds_its_description_library_and_resources() {
    let dir = scratch::scratch("fmu-package");
    let lib = fake_library(&dir);
    for (kind, name) in [(ModelKind::Gangway, "gangway"), (ModelKind::Vessel, "vessel")] {
        let out = dir.join(format!("{name}.fmu"));
        let r = fmu(&[
            "--model",
            name,
            "--library",
            lib.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let said = String::from_utf8_lossy(&r.stdout);
        assert!(said.contains(&kind.guid()), "{said}");
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).expect("package")).expect("a zip file");
        let names: Vec<String> = zip.file_names().map(|n| n.expect("a name").into_owned()).collect();
        let want_lib = format!("binaries/linux64/{name}.so");
        for f in [
            "modelDescription.xml",
            want_lib.as_str(),
            "resources/rao.toml",
            "resources/scenarios/amc-loaded.toml",
        ] {
            assert!(names.iter().any(|n| n == f), "{name}: {f} missing from {names:?}");
        }
        if kind == ModelKind::Gangway {
            for f in [
                "resources/gangway.urdf",
                "resources/params.toml",
                "resources/exercises/emergency.toml",
            ] {
                assert!(names.iter().any(|n| n == f), "{f} missing");
            }
        }
        assert!(
            names.iter().all(|n| !n.starts_with('/') && !n.contains("..")),
            "{names:?}"
        );
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .expect("description")
            .read_to_string(&mut xml)
            .expect("text");
        assert_eq!(xml, model_description(kind));
        let mut bytes = Vec::new();
        zip.by_name(&want_lib)
            .expect("library")
            .read_to_end(&mut bytes)
            .expect("bytes");
        assert_eq!(bytes, std::fs::read(&lib).expect("lib"));
        // the same inputs give the same bytes
        let again = dir.join("again.fmu");
        assert!(fmu(&[
            "--model",
            name,
            "--library",
            lib.to_str().unwrap(),
            "--out",
            again.to_str().unwrap()
        ])
        .status
        .success());
        assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
    }
}

#[test]
fn a_file_that_is_not_the_library_or_a_bad_scene_is_refused_by_name() {
    let dir = scratch::scratch("fmu-refused");
    let out = dir.join("x.fmu");
    let r = fmu(&["--library", "Cargo.toml", "--out", out.to_str().unwrap()]);
    assert!(!r.status.success());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("Cargo.toml") && err.contains("not an FMI 2.0 library"),
        "{err}"
    );
    let params = dir.join("bad.toml");
    std::fs::write(&params, "[simulation]\ndt_s = -1.0\n").expect("write");
    let lib = fake_library(&dir);
    let r = Command::new(BIN)
        .args([
            "--params",
            params.to_str().unwrap(),
            "fmu",
            "--library",
            lib.to_str().unwrap(),
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(!r.status.success());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("bad.toml"), "{err}");
    assert!(!out.exists(), "no package is left behind");
    let r = fmu(&["--library", dir.join("missing.so").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&r.stderr).contains("missing.so"));
}
