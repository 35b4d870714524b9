//! The FMU package: a zip file with `modelDescription.xml`, the shared
//! library under `binaries/linux64/`, and `resources/` (the URDF, the
//! parameter file, the RAO table, the built-in scenarios and exercises).
//! Nothing in it points back to where it was made.

use super::{description, library_file, ModelKind};
use std::io::Write;
use std::path::Path;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum PackageError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Zip {
        path: String,
        #[source]
        source: zip::result::ZipError,
    },
}

/// What goes into a package besides its model description.
pub struct Contents<'a> {
    pub kind: ModelKind,
    /// The FMI library's bytes (a `cdylib` built from `fmu/`).
    pub library: &'a [u8],
    /// The URDF's and the parameter file's text.
    pub urdf: &'a str,
    pub params: &'a str,
}

/// The files of a package, by path inside it, in the order written.
pub fn files(c: &Contents) -> Vec<(String, Vec<u8>)> {
    let mut out = vec![
        (
            "modelDescription.xml".to_string(),
            description::model_description(c.kind).into_bytes(),
        ),
        (format!("binaries/linux64/{}", library_file(c.kind)), c.library.to_vec()),
        (
            "resources/rao.toml".into(),
            crate::plant::vessel::DEFAULT_RAO_TOML.as_bytes().to_vec(),
        ),
    ];
    if c.kind == ModelKind::Gangway {
        out.push(("resources/gangway.urdf".into(), c.urdf.as_bytes().to_vec()));
        out.push(("resources/params.toml".into(), c.params.as_bytes().to_vec()));
        for (name, text) in crate::drive::exercise::BUILTIN {
            out.push((format!("resources/exercises/{name}.toml"), text.as_bytes().to_vec()));
        }
    }
    for (name, text) in crate::drive::scenario::BUILTIN {
        out.push((format!("resources/scenarios/{name}.toml"), text.as_bytes().to_vec()));
    }
    out
}

/// Writes the package to `path` (through a temporary file beside it, so a
/// failed write leaves no half package).
pub fn write(path: &Path, c: &Contents) -> Result<(), PackageError> {
    let shown = path.display().to_string();
    let io = |source| PackageError::Io {
        path: shown.clone(),
        source,
    };
    let zip_err = |source| PackageError::Zip {
        path: shown.clone(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = tempfile_in(dir).map_err(io)?;
    {
        let file = std::fs::File::create(&tmp).map_err(io)?;
        let mut zip = zip::ZipWriter::new(file);
        // a fixed time stamp: the same inputs give the same bytes
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(0o644);
        for (name, bytes) in files(c) {
            zip.start_file(name, opts).map_err(zip_err)?;
            zip.write_all(&bytes).map_err(io)?;
        }
        zip.finish().map_err(zip_err)?;
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

fn tempfile_in(dir: &Path) -> std::io::Result<std::path::PathBuf> {
    let pid = std::process::id();
    for k in 0..1000u32 {
        let p = dir.join(format!(".fmu-{pid}-{k}.partial"));
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&p) {
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other("no free temporary name"))
}
