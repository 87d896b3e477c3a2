//! The command line's modules in three layers: arguments (`args`, `requests`) → commands (one
//! module each, none importing another) → printers (`print`, `certificate_files`, `error`,
//! `output`, `render`); only `cli` knows every command. No import cycle anywhere in src/.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The code of a file without its test modules and comment lines.
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let code = text.split("#[cfg(test)]").next().unwrap_or("").to_string();
    code.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n")
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files.into_iter().filter(|p| p.extension().is_some_and(|e| e == "rs")).collect()
}

/// The modules `code` names after `prefix` (`crate::`, `super::`).
fn named(code: &str, prefix: &str) -> BTreeSet<String> {
    code.split(prefix)
        .skip(1)
        .map(|part| part.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect::<String>())
        .filter(|m| !m.is_empty())
        .collect()
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Top-level modules of src/ (a folder is one module) and the modules each imports.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for entry in std::fs::read_dir(src()).unwrap().map(|e| e.unwrap().path()) {
        let (module, files) = if entry.is_dir() {
            (entry.file_name().unwrap().to_string_lossy().into_owned(), rust_files(&entry))
        } else if entry.extension().is_some_and(|e| e == "rs") {
            (entry.file_stem().unwrap().to_string_lossy().into_owned(), vec![entry.clone()])
        } else {
            continue;
        };
        if module == "lib" || module == "main" {
            continue;
        }
        let deps = graph.entry(module.clone()).or_default();
        for f in files {
            deps.extend(named(&code(&f), "crate::").into_iter().filter(|d| *d != module));
        }
    }
    graph
}

#[test]
fn src_modules_import_each_other_without_a_cycle() {
    let graph = graph();
    let mut left: BTreeSet<String> = graph.keys().cloned().collect();
    loop {
        let ready: Vec<String> = left
            .iter()
            .filter(|m| graph[*m].iter().all(|d| !left.contains(d) || !graph.contains_key(d)))
            .cloned()
            .collect();
        if ready.is_empty() {
            break;
        }
        for m in ready {
            left.remove(&m);
        }
    }
    let cycle: Vec<String> = left.iter().map(|m| format!("{m} -> {:?}", graph[m])).collect();
    assert!(left.is_empty(), "modules on an import cycle:\n{}", cycle.join("\n"));
    for layer in ["args", "requests", "print", "certificate_files"] {
        assert!(!graph[layer].contains("commands"), "{layer} is below the commands: {:?}", graph[layer]);
    }
}

/// The other commands a command's code imports.
fn commands_imported(code: &str, commands: &BTreeSet<String>) -> Vec<String> {
    let mut imported = named(code, "super::");
    imported.extend(named(code, "crate::commands::"));
    imported.into_iter().filter(|m| commands.contains(m)).collect()
}

/// The functions of `text` (at most one level of nesting, as `impl` blocks) over `max` lines.
fn long_functions(text: &str, max: usize) -> Vec<(String, usize)> {
    let mut long = Vec::new();
    let mut open: Option<(String, usize, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        let is_fn = trimmed.starts_with("fn ") || trimmed.contains("fn ") && trimmed.starts_with("pub");
        if open.is_none() && indent <= 4 && is_fn && !trimmed.ends_with(';') && !trimmed.ends_with('}') {
            open = Some((trimmed.split('(').next().unwrap_or(trimmed).to_string(), i, indent));
        }
        if let Some((name, start, indent)) = &open {
            if i > *start && line.len() == *indent + 1 && line.ends_with('}') {
                if i - start + 1 > max {
                    long.push((name.clone(), i - start + 1));
                }
                open = None;
            }
        }
    }
    long
}

fn command_files() -> (Vec<PathBuf>, BTreeSet<String>) {
    let files = rust_files(&src().join("commands"));
    let names = files.iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    (files, names)
}

#[test]
fn no_command_imports_another_command() {
    let (files, names) = command_files();
    for path in files.iter().filter(|p| !p.ends_with("mod.rs")) {
        let others = commands_imported(&code(path), &names);
        assert!(others.is_empty(), "{} imports the commands {others:?}", path.display());
    }
}

#[test]
fn a_command_importing_another_is_caught() {
    let names: BTreeSet<String> = ["design", "limits"].map(String::from).into();
    assert_eq!(commands_imported("use super::design::num;\nuse crate::print::num;", &names), ["design"]);
    assert_eq!(commands_imported("let x = crate::commands::limits::run();", &names), ["limits"]);
    assert!(commands_imported("use crate::args::DesignArgs;", &names).is_empty());
}

/// A function of a command is a screen at most: the command line's functions stay within 80 lines.
#[test]
fn no_function_in_the_commands_is_over_80_lines() {
    let (files, _) = command_files();
    for path in files {
        let long = long_functions(&std::fs::read_to_string(&path).unwrap(), 80);
        assert!(long.is_empty(), "{}: {long:?}", path.display());
    }
}

#[test]
fn a_long_function_is_caught_at_top_level_and_in_an_impl() {
    let body = |n: usize| (0..n).map(|i| format!("    let x{i} = {i};\n")).collect::<String>();
    let top = format!("pub fn long(a: u8) -> u8 {{\n{}    a\n}}\n", body(85));
    assert_eq!(long_functions(&top, 80), [("pub fn long".to_string(), 88)]);
    let inner = format!("impl X {{\n    fn short() {{}}\n    fn long() {{\n{}    }}\n}}\n", body(79));
    assert_eq!(long_functions(&inner, 80), [("fn long".to_string(), 81)]);
    assert!(long_functions(&format!("fn ok() {{\n{}}}\n", body(70)), 80).is_empty());
}
