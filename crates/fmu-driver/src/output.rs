//! Writing the results all or nothing.

use std::path::{Path, PathBuf};

/// Writes every `(file name, contents)` into `folder`: each first to a hidden temporary file beside
/// its target, and only when all of them are written are they renamed into place, so a failure
/// leaves no partial file and a reader never sees half of one. Returns the files' paths.
pub fn write_all_or_nothing(folder: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(folder).map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
    let staged: Vec<(PathBuf, PathBuf)> =
        files.iter().map(|(name, _)| (folder.join(format!(".{name}.partial")), folder.join(name))).collect();
    let written = staged.iter().zip(files).try_for_each(|((temporary, _), (_, contents))| {
        std::fs::write(temporary, contents).map_err(|e| format!("cannot write {}: {e}", temporary.display()))
    });
    let moved = written.and_then(|()| {
        staged.iter().try_for_each(|(temporary, target)| {
            std::fs::rename(temporary, target).map_err(|e| format!("cannot move {} into place: {e}", target.display()))
        })
    });
    if moved.is_err() {
        for (temporary, _) in &staged {
            // Best effort, and most do not exist: the error that got us here is the one to report.
            let _ = std::fs::remove_file(temporary);
        }
    }
    moved.map(|()| staged.into_iter().map(|(_, target)| target).collect())
}

/// Four significant digits, in plain notation where that stays short.
pub fn significant(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return value.to_string();
    }
    let exponent = value.abs().log10().floor() as i32;
    if (-3..4).contains(&exponent) {
        format!("{value:.*}", (3 - exponent).max(0) as usize)
    } else {
        format!("{value:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits() {
        assert_eq!(significant(6.532_18), "6.532");
        assert_eq!(significant(0.083_456), "0.08346");
        assert_eq!(significant(0.009_624_9), "0.009625");
        assert_eq!(significant(123.456), "123.5");
        assert_eq!(significant(2.5e-5), "2.500e-5");
        assert_eq!(significant(0.0), "0");
    }

    #[test]
    fn all_or_nothing() {
        let folder = tempfile::tempdir().unwrap();
        let files = [("a.txt".to_string(), b"a".to_vec()), ("b.txt".to_string(), b"b".to_vec())];
        let written = write_all_or_nothing(folder.path(), &files).unwrap();
        assert_eq!(written, [folder.path().join("a.txt"), folder.path().join("b.txt")]);
        assert_eq!(std::fs::read(&written[1]).unwrap(), b"b");
        // A file name that cannot be written: nothing is left, not even the first file.
        let other = tempfile::tempdir().unwrap();
        let bad = [("c.txt".to_string(), b"c".to_vec()), ("no/such/d.txt".to_string(), b"d".to_vec())];
        assert!(write_all_or_nothing(other.path(), &bad).is_err());
        assert_eq!(std::fs::read_dir(other.path()).unwrap().count(), 0);
    }
}
