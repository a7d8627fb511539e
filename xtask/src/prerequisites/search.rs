//! Where the builds and tests will find what they need, searched exactly as the program that uses
//! it searches, over a [`Machine`] so that the searches can be tested on listings of real machines.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What a search may look at: environment variables, folders and files.
pub trait Machine {
    fn var(&self, name: &str) -> Option<String>;
    /// The names in the folder `dir`; none when it is not a folder.
    fn entries(&self, dir: &Path) -> Vec<String>;
    fn is_dir(&self, path: &Path) -> bool;
    /// Whether `path` is a shared library this machine's 64-bit programs can load.
    fn is_library(&self, path: &Path) -> bool;
    fn is_executable(&self, path: &Path) -> bool;
    /// What `llvm-config --prefix` prints (clang-sys asks it first).
    fn llvm_prefix(&self) -> Option<PathBuf>;
}

/// The machine this runs on.
pub struct ThisMachine;

impl Machine for ThisMachine {
    fn var(&self, name: &str) -> Option<String> {
        std::env::var(name).ok()
    }

    fn entries(&self, dir: &Path) -> Vec<String> {
        let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
        entries.flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect()
    }

    fn is_dir(&self, path: &Path) -> bool {
        path.is_dir()
    }

    fn is_library(&self, path: &Path) -> bool {
        // clang-sys loads only an ELF of the build's class: 64-bit here (EI_CLASS = 2).
        let mut header = [0u8; 5];
        std::fs::File::open(path).and_then(|mut f| std::io::Read::read_exact(&mut f, &mut header)).is_ok()
            && header == *b"\x7fELF\x02"
    }

    fn is_executable(&self, path: &Path) -> bool {
        std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    }

    fn llvm_prefix(&self) -> Option<PathBuf> {
        let program = self.var("LLVM_CONFIG_PATH").unwrap_or_else(|| "llvm-config".into());
        let output = Command::new(program).arg("--prefix").output().ok().filter(|o| o.status.success())?;
        let text = String::from_utf8(output.stdout).ok()?;
        text.lines().next().map(PathBuf::from)
    }
}

/// The file names clang-sys 1.9 accepts as libclang on Linux when bindgen loads it at run time
/// (bindgen's default `runtime` feature): `libclang.so`, `libclang-N.so`, `libclang.so.N`,
/// `libclang-N.so.N`. It passes over `libclang-cpp.so.N`, the C++ library that stock LLVM packages
/// ship and that bindgen cannot use.
pub fn is_libclang_name(name: &str) -> bool {
    if name.contains("-cpp.") {
        return false;
    }
    ["libclang.so", "libclang-*.so", "libclang.so.*", "libclang-*.so.*"].iter().any(|pattern| matches(pattern, name))
}

/// The folders clang-sys searches on Linux after `llvm-config --prefix` and the library path
/// variables, in its order.
const LINUX_FOLDERS: [&str; 7] = [
    "/usr/local/llvm*/lib*",
    "/usr/local/lib*/*/*",
    "/usr/local/lib*/*",
    "/usr/local/lib*",
    "/usr/lib*/*/*",
    "/usr/lib*/*",
    "/usr/lib*",
];

/// The libclang that bindgen (in fmi-sys) will load, found where clang-sys looks: only in
/// `LIBCLANG_PATH` (a folder or the file itself) when that is set; else under `llvm-config
/// --prefix`, in `LD_LIBRARY_PATH` and `LIBRARY_PATH`, and in the system's library folders.
pub fn find_libclang(machine: &dyn Machine) -> Option<PathBuf> {
    let found = |dir: &Path| {
        let mut names: Vec<String> = machine.entries(dir).into_iter().filter(|n| is_libclang_name(n)).collect();
        names.sort();
        names.into_iter().map(|name| dir.join(name)).find(|path| machine.is_library(path))
    };
    if let Some(given) = machine.var("LIBCLANG_PATH") {
        let given = PathBuf::from(given);
        let is_named_file = given.file_name().is_some_and(|n| is_libclang_name(&n.to_string_lossy()))
            && !machine.is_dir(&given)
            && machine.is_library(&given);
        return if is_named_file { Some(given) } else { found(&given) };
    }
    let mut folders = Vec::new();
    if let Some(prefix) = machine.llvm_prefix() {
        folders.extend(["bin", "lib", "lib64"].map(|sub| prefix.join(sub)));
    }
    for variable in ["LD_LIBRARY_PATH", "LIBRARY_PATH"] {
        if let Some(paths) = machine.var(variable) {
            folders.extend(std::env::split_paths(&paths));
        }
    }
    for pattern in LINUX_FOLDERS {
        folders.extend(expand(machine, pattern));
    }
    folders.iter().find_map(|dir| found(dir))
}

/// The first executable `name` in the folders of `PATH`: the program a command of that name runs.
pub fn find_program(machine: &dyn Machine, name: &str) -> Option<PathBuf> {
    let paths = machine.var("PATH")?;
    std::env::split_paths(&paths).map(|dir| dir.join(name)).find(|path| machine.is_executable(path))
}

/// The folders that an absolute `pattern` with `*` in some components names, sorted per level.
fn expand(machine: &dyn Machine, pattern: &str) -> Vec<PathBuf> {
    let mut paths = vec![PathBuf::from("/")];
    for component in pattern.split('/').filter(|c| !c.is_empty()) {
        paths = paths
            .into_iter()
            .flat_map(|dir| {
                let mut names: Vec<String> = if component.contains('*') {
                    machine.entries(&dir).into_iter().filter(|n| matches(component, n)).collect()
                } else {
                    vec![component.to_string()]
                };
                names.sort();
                names.into_iter().map(move |n| dir.join(n))
            })
            .filter(|path| machine.is_dir(path))
            .collect();
    }
    paths
}

/// Whether `name` matches `pattern`, in which `*` stands for any run of characters.
fn matches(pattern: &str, name: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == name,
        Some((head, rest)) => {
            let Some(tail) = name.strip_prefix(head) else { return false };
            (0..=tail.len()).filter(|&i| tail.is_char_boundary(i)).any(|i| matches(rest, &tail[i..]))
        }
    }
}

#[cfg(test)]
#[path = "search_tests.rs"]
mod tests;
