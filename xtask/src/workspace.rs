//! What every command shares: the workspace, cargo, running commands, reading files, writing zips.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// A failure that ends the command with a message.
pub type Result<T = ()> = std::result::Result<T, String>;

/// The workspace root (this crate lives in `xtask/`).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask is inside the workspace").to_path_buf()
}

/// The `cargo` that runs this command, so nested builds use the same toolchain.
pub fn cargo() -> Command {
    let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command.current_dir(workspace_root());
    command
}

/// Runs `command` with inherited output; fails with `what` if it does not succeed.
pub fn execute(command: &mut Command, what: &str) -> Result {
    let status = command.status().map_err(|e| format!("{what}: cannot start {:?}: {e}", command.get_program()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

/// The bytes of the file at `path`.
pub fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// The JSON document in the file at `path`.
pub fn read_json(path: &Path) -> Result<serde_json::Value> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes the zip `path` (the `what`, "FMU" or "SSP", whose lowercase name is the extension) from
/// (name, bytes, compression) entries, in that order, with fixed timestamps and permissions, so
/// that the same entries give the same bytes; next to the target and renamed, so that a reader
/// never sees half of it.
pub fn write_zip(path: &Path, entries: &[(&str, &[u8], CompressionMethod)], what: &str) -> Result {
    let parent = path.parent().ok_or_else(|| format!("the {what} path has no folder"))?;
    std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    let partial = path.with_extension(format!("{}.partial", what.to_lowercase()));
    let file = File::create(&partial).map_err(|e| format!("cannot create {}: {e}", partial.display()))?;
    let mut zip = ZipWriter::new(file);
    for &(name, bytes, compression) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(compression)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        zip.start_file(name, options).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("finishing {}: {e}", partial.display()))?;
    std::fs::rename(&partial, path).map_err(|e| format!("cannot move the {what} into place: {e}"))
}

/// `text` as XML or HTML text or attribute content (in double or single quotes): the SSD, the
/// documentation pages.
pub fn escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&#39;"),
            _ => escaped.push(c),
        }
    }
    escaped
}
