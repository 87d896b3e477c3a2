//! The analysis modules form no import cycle: shared data (`lmi_data`, `certificate`) sits at
//! the bottom, the decision vocabulary (`decision`) below the searches (`search`), the
//! decision itself (`theorem2`) and the entry points (`design`) on top.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// `crate::m` references outside comments and test modules, per top-level module.
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut graph = BTreeMap::new();
    let mut files: Vec<_> = std::fs::read_dir(&src).unwrap().map(|e| e.unwrap().path()).collect();
    let folders: Vec<_> = files.iter().filter(|p| p.is_dir()).cloned().collect();
    for folder in folders {
        files.extend(std::fs::read_dir(folder).unwrap().map(|e| e.unwrap().path()));
    }
    for path in files.into_iter().filter(|p| p.extension().is_some_and(|e| e == "rs")) {
        // a folder is one module: sdp/, search/
        let parent = path.parent().unwrap();
        let module = if parent != src {
            parent.file_name().unwrap().to_string_lossy().into_owned()
        } else {
            path.file_stem().unwrap().to_string_lossy().into_owned()
        };
        if module == "lib" || module == "testing" {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        let deps: &mut BTreeSet<String> = graph.entry(module.clone()).or_default();
        for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
            for part in line.split("crate::").skip(1) {
                let dep: String = part.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
                if !dep.is_empty() && dep != module && dep != "testing" {
                    deps.insert(dep);
                }
            }
        }
    }
    graph
}

#[test]
fn analysis_modules_import_each_other_without_a_cycle() {
    let graph = imports();
    // Kahn's algorithm: repeatedly remove modules all of whose imports are removed.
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
    assert!(graph["lmi_data"].iter().all(|d| d == "error" || d == "theorem"), "{:?}", graph["lmi_data"]);
    assert!(!graph["decision"].contains("search"), "the decision vocabulary sits below the searches");
}
