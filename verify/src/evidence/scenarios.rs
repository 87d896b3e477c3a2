//! The paper's Section 6 runs, as shipped in `scenarios/`, so that every number a checker
//! reports is reproduced by `pfc simulate --scenario scenarios/<name>.toml`.

use crate::command::Command;
use pfc_models::scenario::{Scenario, ScenarioFile};
use std::path::Path;

/// `(file name, TOML text)` of every shipped Section 6 scenario.
pub const SECTION6: [(&str, &str); 12] = [
    ("example1-n4-gamma0", include_str!("../../../scenarios/example1-n4-gamma0.toml")),
    ("example1-n4-gamma1", include_str!("../../../scenarios/example1-n4-gamma1.toml")),
    ("example1-n6-gamma0", include_str!("../../../scenarios/example1-n6-gamma0.toml")),
    ("example1-n6-gamma1", include_str!("../../../scenarios/example1-n6-gamma1.toml")),
    ("example1-n8-gamma0", include_str!("../../../scenarios/example1-n8-gamma0.toml")),
    ("example1-n8-gamma1", include_str!("../../../scenarios/example1-n8-gamma1.toml")),
    ("example2-k0.4e-3-gamma0", include_str!("../../../scenarios/example2-k0.4e-3-gamma0.toml")),
    ("example2-k0.4e-3-gamma1", include_str!("../../../scenarios/example2-k0.4e-3-gamma1.toml")),
    ("example2-k1.7e-3-gamma0", include_str!("../../../scenarios/example2-k1.7e-3-gamma0.toml")),
    ("example2-k1.7e-3-gamma1", include_str!("../../../scenarios/example2-k1.7e-3-gamma1.toml")),
    ("example2-k10e-3-gamma0", include_str!("../../../scenarios/example2-k10e-3-gamma0.toml")),
    ("example2-k10e-3-gamma1", include_str!("../../../scenarios/example2-k10e-3-gamma1.toml")),
];

/// The parsed file of a shipped scenario.
pub fn file(name: &str) -> ScenarioFile {
    let text = SECTION6.iter().find(|(n, _)| *n == name).map(|(_, t)| *t).expect("a shipped scenario");
    ScenarioFile::parse(text).expect("shipped scenarios parse (tested)")
}

/// A scenario file made concrete; shipped ones never use relative files.
pub fn build(file: &ScenarioFile) -> Scenario {
    file.build(Path::new(".")).expect("shipped scenarios build (tested)")
}

/// The command that reproduces a shipped scenario.
pub fn command(name: &str) -> Command {
    Command::simulate(&format!("scenarios/{name}.toml"))
}
