//! Finding the files that a scene names: relative to the directory of the file that names them,
//! then the `<path>` directories (latest first), then the directories of the files that
//! included it (innermost first), as Mitsuba's file resolver chain does.

use std::path::{Path, PathBuf};

/// The file (or, with `want_dir`, directory) `name` in the first of `dirs` that holds it, as
/// an absolute path; an error listing the directories searched where none does.
pub(crate) fn resolve(name: &str, dirs: &[PathBuf], want_dir: bool) -> Result<PathBuf, String> {
    let kind = if want_dir { "directory" } else { "file" };
    let fits = |p: &Path| if want_dir { p.is_dir() } else { p.is_file() };
    let given = Path::new(name);
    if name.is_empty() {
        return Err(format!("empty {kind} name"));
    }
    if given.is_absolute() {
        return if fits(given) {
            Ok(given.to_path_buf())
        } else {
            Err(format!("{kind} \"{name}\" not found"))
        };
    }
    for dir in dirs {
        let candidate = dir.join(given);
        if fits(&candidate) {
            return Ok(std::path::absolute(&candidate).unwrap_or(candidate));
        }
    }
    let searched: Vec<String> = dirs
        .iter()
        .map(|d| match d.as_os_str().is_empty() {
            true => ".".to_owned(),
            false => d.display().to_string(),
        })
        .collect();
    Err(format!(
        "{kind} \"{name}\" not found (searched {})",
        searched.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn search_order() {
        let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let dirs = [here.join("no-such-dir"), here.join("src")];
        let found = resolve("lib.rs", &dirs, false).unwrap();
        assert!(found.is_absolute() && found.ends_with("src/lib.rs"));
        assert!(resolve("xml", &dirs, true).unwrap().ends_with("src/xml"));
        assert!(resolve("xml", &dirs, false).is_err());
        let e = resolve("missing.obj", &dirs, false).unwrap_err();
        assert!(
            e.contains("missing.obj") && e.contains("no-such-dir"),
            "{e}"
        );
    }
}
