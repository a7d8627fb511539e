//! The searches on listings of real machines (Debian 12 as shipped, and after the packages the
//! project installs), so that a check fooled by a look-alike file cannot come back.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::*;

/// A machine described by its files (every folder above them exists), variables and llvm-config.
#[derive(Default)]
struct Listed {
    files: BTreeSet<PathBuf>,
    variables: BTreeMap<&'static str, String>,
    llvm_prefix: Option<PathBuf>,
}

impl Listed {
    fn with_files(mut self, files: &[&str]) -> Self {
        self.files.extend(files.iter().map(PathBuf::from));
        self
    }

    fn with_var(mut self, name: &'static str, value: &str) -> Self {
        self.variables.insert(name, value.into());
        self
    }
}

impl Machine for Listed {
    fn var(&self, name: &str) -> Option<String> {
        self.variables.get(name).cloned()
    }

    fn entries(&self, dir: &Path) -> Vec<String> {
        let names: BTreeSet<String> = self
            .files
            .iter()
            .filter_map(|f| f.strip_prefix(dir).ok())
            .filter_map(|rest| rest.components().next())
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        names.into_iter().collect()
    }

    fn is_dir(&self, path: &Path) -> bool {
        self.files.iter().any(|f| f != path && f.starts_with(path))
    }

    fn is_library(&self, path: &Path) -> bool {
        self.files.contains(path)
    }

    fn is_executable(&self, path: &Path) -> bool {
        self.files.contains(path)
    }

    fn llvm_prefix(&self) -> Option<PathBuf> {
        self.llvm_prefix.clone()
    }
}

/// Debian 12 with the Rust image's stock LLVM 14 runtime: `libclang-cpp14` and `libllvm14`, no
/// libclang (listed on such a machine, 2026-12-16).
fn stock_debian_12() -> Listed {
    Listed { llvm_prefix: Some("/usr/lib/llvm-14".into()), ..Listed::default() }
        .with_files(&[
            "/usr/lib/llvm-14/lib/libclang-cpp.so.14",
            "/usr/lib/llvm-14/lib/libLLVM-14.so",
            "/usr/lib/llvm-14/lib/libLLVM-14.so.1",
            "/usr/lib/x86_64-linux-gnu/libclang-cpp.so.14",
            "/usr/lib/x86_64-linux-gnu/libLLVM-14.so.1",
            "/usr/lib/x86_64-linux-gnu/libLLVM-15.so.1",
            "/usr/lib/x86_64-linux-gnu/libc.so.6",
            "/usr/local/lib/python3.11/dist-packages/README.txt",
        ])
        .with_var("PATH", "/usr/local/bin:/usr/bin:/bin")
}

/// What `libclang-dev` (through libclang-14-dev and libclang1-14) adds to it (from `dpkg -c`).
const LIBCLANG_DEV_FILES: [&str; 7] = [
    "/usr/lib/llvm-14/lib/libclang-14.so",
    "/usr/lib/llvm-14/lib/libclang.so",
    "/usr/lib/llvm-14/lib/libclang.so.1",
    "/usr/lib/x86_64-linux-gnu/libclang-14.so",
    "/usr/lib/x86_64-linux-gnu/libclang-14.so.1",
    "/usr/lib/x86_64-linux-gnu/libclang-14.so.13",
    "/usr/lib/x86_64-linux-gnu/libclang-14.so.14.0.6",
];

#[test]
fn stock_debian_12_has_no_libclang_although_it_has_libclang_cpp() {
    assert_eq!(find_libclang(&stock_debian_12()), None);
}

#[test]
fn libclang_dev_is_found_under_llvm_config_prefix_first() {
    let machine = stock_debian_12().with_files(&LIBCLANG_DEV_FILES);
    assert_eq!(find_libclang(&machine), Some("/usr/lib/llvm-14/lib/libclang-14.so".into()));
}

#[test]
fn a_versioned_libclang_alone_is_found_in_the_system_folders() {
    let machine = Listed::default().with_files(&["/usr/lib/x86_64-linux-gnu/libclang-14.so.1"]);
    assert_eq!(find_libclang(&machine), Some("/usr/lib/x86_64-linux-gnu/libclang-14.so.1".into()));
    let bsd_style = Listed::default().with_files(&["/usr/local/lib/libclang.so.17.0"]);
    assert_eq!(find_libclang(&bsd_style), Some("/usr/local/lib/libclang.so.17.0".into()));
}

#[test]
fn libclang_path_is_the_only_place_searched_when_set() {
    let elsewhere = stock_debian_12().with_files(&["/opt/llvm/lib/libclang.so"]);
    assert_eq!(
        find_libclang(&elsewhere.with_var("LIBCLANG_PATH", "/opt/llvm/lib")),
        Some("/opt/llvm/lib/libclang.so".into())
    );
    let file = stock_debian_12().with_files(&["/opt/llvm/lib/libclang-17.so"]);
    let file = file.with_var("LIBCLANG_PATH", "/opt/llvm/lib/libclang-17.so");
    assert_eq!(find_libclang(&file), Some("/opt/llvm/lib/libclang-17.so".into()));
    // bindgen looks nowhere else, so a libclang in the system folders does not help.
    let wrong = stock_debian_12().with_files(&LIBCLANG_DEV_FILES).with_var("LIBCLANG_PATH", "/opt/empty");
    assert_eq!(find_libclang(&wrong), None);
    let cpp = stock_debian_12().with_var("LIBCLANG_PATH", "/usr/lib/x86_64-linux-gnu/libclang-cpp.so.14");
    assert_eq!(find_libclang(&cpp), None);
}

#[test]
fn library_path_variables_are_searched() {
    let machine = Listed::default().with_files(&["/home/me/llvm/libclang.so"]);
    assert_eq!(
        find_libclang(&machine.with_var("LD_LIBRARY_PATH", "/nowhere:/home/me/llvm")),
        Some("/home/me/llvm/libclang.so".into())
    );
}

#[test]
fn libclang_names_are_bindgens() {
    for name in ["libclang.so", "libclang-14.so", "libclang.so.1", "libclang-14.so.1", "libclang-14.so.14.0.6"] {
        assert!(is_libclang_name(name), "{name}");
    }
    for name in ["libclang-cpp.so.14", "libclang-cpp.so", "libclang.a", "libclangBasic.a", "libLLVM-14.so", "clang"] {
        assert!(!is_libclang_name(name), "{name}");
    }
}

#[test]
fn a_program_is_the_first_of_its_name_on_path() {
    let stock = stock_debian_12().with_files(&["/usr/bin/python3"]);
    assert_eq!(find_program(&stock, "valgrind"), None);
    assert_eq!(find_program(&stock, "python3"), Some("/usr/bin/python3".into()));
    let with_valgrind = stock.with_files(&["/usr/bin/valgrind", "/usr/local/bin/python3"]);
    assert_eq!(find_program(&with_valgrind, "valgrind"), Some("/usr/bin/valgrind".into()));
    assert_eq!(find_program(&with_valgrind, "python3"), Some("/usr/local/bin/python3".into()));
    assert_eq!(find_program(&Listed::default().with_files(&["/usr/bin/valgrind"]), "valgrind"), None, "no PATH");
}

#[test]
fn patterns_match_as_globs() {
    assert!(matches("lib*", "lib64") && matches("lib*", "lib") && !matches("lib*", "usr"));
    assert!(matches("llvm*", "llvm-14") && !matches("llvm*", "lvm"));
    assert!(matches("libclang-*.so.*", "libclang-14.so.1") && !matches("libclang-*.so.*", "libclang-14.so"));
}
