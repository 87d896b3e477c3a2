//! The commands a claim's section quotes to reproduce it, built from typed values: a `pfc`
//! command line (`cargo run --release -- …`) or one test of a crate's suite (`cargo test -p …
//! --test suite …`). The report renders them; a test parses every one with the command line's
//! own parser, checks that every test target exists, and runs the cheap ones.

use serde::Serialize;
use std::fmt;

/// A command a reader can run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Command {
    /// `cargo run --release -- <args>`: one `pfc` command.
    Pfc {
        /// The arguments after `--`, e.g. `["max-delay", "--n", "4"]`.
        args: Vec<String>,
    },
    /// `cargo test -p <package> --test <target> <filter>`: the tests of one claim.
    Test {
        /// The crate, e.g. `pfc-verify`.
        package: &'static str,
        /// The integration-test target: every crate has one, `suite`.
        target: &'static str,
        /// The test-name filter, e.g. `lemma1`.
        filter: String,
    },
}

/// The integration-test target of every crate (its tests live in `tests/suite/`).
pub const SUITE: &str = "suite";

impl Command {
    /// A `pfc` command with these arguments.
    pub fn pfc<S: Into<String>>(args: impl IntoIterator<Item = S>) -> Self {
        Command::Pfc { args: args.into_iter().map(Into::into).collect() }
    }

    /// The tests of `package`'s suite whose names contain `filter`.
    pub fn test(package: &'static str, filter: &str) -> Self {
        Command::Test { package, target: SUITE, filter: filter.into() }
    }

    /// `simulate --scenario <path>`: replays a scenario file.
    pub fn simulate(path: &str) -> Self {
        Command::pfc(["simulate", "--scenario", path])
    }
}

impl fmt::Display for Command {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Command::Pfc { args } => write!(f, "cargo run --release -- {}", args.join(" ")),
            Command::Test { package, target, filter } => {
                write!(f, "cargo test -p {package} --test {target} {filter}")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_read_as_the_shell_lines_they_stand_for() {
        assert_eq!(Command::pfc(["max-delay", "--n", "4"]).to_string(), "cargo run --release -- max-delay --n 4");
        assert_eq!(Command::test("pfc-verify", "lemma1").to_string(), "cargo test -p pfc-verify --test suite lemma1");
    }
}
