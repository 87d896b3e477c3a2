//! The analysis modules (a topic folder is one module) form no import cycle, in layers: the
//! trusted base (`rigorous/`) at the bottom, the LMIs (`lmi/`) and the linearised loop
//! (`linear/`) on it, the limits (`limits/`) on the linearised loop, the searches (`search/`) on
//! the LMIs, the entry points (`design`, `bracket`) and the theorem interface (`theorems/`) on top.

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
    // the topic folders in layers: the trusted base at the bottom, the LMIs and the linearised loop
    // on it, the limits on the linearised loop, the searches on the LMIs, the theorems on top
    assert!(graph["rigorous"].is_empty(), "the trusted base imports nothing: {:?}", graph["rigorous"]);
    for above in ["search", "design", "theorems", "bracket", "limits"] {
        assert!(!graph["lmi"].contains(above), "lmi/ sits below {above}: {:?}", graph["lmi"]);
        assert!(!graph["linear"].contains(above), "linear/ sits below {above}: {:?}", graph["linear"]);
    }
    assert!(!graph["linear"].contains("lmi"), "the linearised loop needs no LMI: {:?}", graph["linear"]);
}
