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
