//! What a command returns when it does not succeed, with its exit code, and the one way a
//! command writes to standard output (a failed write is an error, not a panic). Every command
//! uses this module; none uses the argument parser.

/// Why a command did not succeed; [`CliError::exit_code`] is the process's exit code.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{}", command_line_words(&.0.to_string()))]
    Model(#[from] pfc_models::ModelError),
    #[error("{}", command_line_words(&.0.to_string()))]
    Analysis(#[from] pfc_analysis::AnalysisError),
    #[error("{0}")]
    Usage(String),
    /// `certify`: the certificate was checked and its condition (said here) is not proven.
    #[error("{0}")]
    NotProven(String),
    /// A design command ran and certified nothing (no gain, no δ, no β).
    #[error("{0}")]
    NothingCertified(String),
    #[error("cannot write {path}: {source}")]
    Write { path: String, source: std::io::Error },
    /// Standard output failed; `written` says what the command had written before.
    #[error("cannot write to standard output: {source}{}", if written.is_empty() { String::new() } else { format!("; {written}") })]
    Stdout { source: std::io::Error, written: String },
    /// The command ran and found what it looks for (a fuzzed property that fails).
    #[error("{0}")]
    Failed(String),
}

/// The libraries' messages name what to change in their own terms; on the command line each
/// of these terms is set by a flag, which the message names instead.
const FLAG_WORDS: [(&str, &str); 8] = [
    ("search parameter rate_tolerance", "--rate-tolerance"),
    ("the lower delay bound τ_lo", "the lower delay bound τ_lo (--tau-lo)"),
    ("the upper delay bound τ_hi", "the upper delay bound τ_hi (--tau-hi)"),
    ("the mean delay τ̄", "the mean delay τ̄ (--tau-mean)"),
    ("; use H <= ", "; use --h <= "),
    ("use the decomposed formulation", "use --formulation decomposed"),
    ("with the decomposed formulation", "with --formulation decomposed"),
    ("use the full formulation", "use --formulation full"),
];

/// A library message in the command line's words ([`FLAG_WORDS`]).
fn command_line_words(message: &str) -> String {
    FLAG_WORDS.iter().fold(message.to_string(), |m, (library, flag)| m.replace(library, flag))
}

impl CliError {
    /// 1: the check ran and did not prove the claim (or found a counterexample); 2: the input,
    /// a resource limit, or a write (a file or standard output) failed.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::NotProven(_) | CliError::NothingCertified(_) | CliError::Failed(_) => 1,
            _ => 2,
        }
    }
}

/// Prints text on stdout; a failed write becomes [`CliError::Stdout`].
pub fn emit(text: &str) -> Result<(), CliError> {
    emit_noting(text, "")
}

/// Prints text on stdout; a failed write becomes [`CliError::Stdout`] saying what the
/// command had `written` already (the output folder, the certificate), so that the user
/// knows what exists although the summary was lost.
pub fn emit_noting(text: &str, written: &str) -> Result<(), CliError> {
    crate::output::emit(text).map_err(|source| CliError::Stdout { source, written: written.into() })
}

/// Prints one JSON object (and a newline) on stdout.
pub fn emit_json(value: &impl serde::Serialize) -> Result<(), CliError> {
    emit_json_noting(value, "")
}

/// [`emit_json`] with what was written ([`emit_noting`]).
pub fn emit_json_noting(value: &impl serde::Serialize, written: &str) -> Result<(), CliError> {
    emit_noting(&(serde_json::to_string_pretty(value).expect("outputs serialise") + "\n"), written)
}

/// An error message as printed: every line longer than [`MESSAGE_LINE`] characters (a parser
/// quoting a 200 KB line of the input) is cut, saying how much was left out.
pub fn shorten(message: &str) -> String {
    message
        .lines()
        .map(|line| match line.char_indices().nth(MESSAGE_LINE) {
            Some((cut, _)) => {
                format!("{}… ({} more characters)", &line[..cut], line[cut..].chars().count())
            }
            None => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The longest line of an error message that is printed whole.
pub const MESSAGE_LINE: usize = 1000;

#[cfg(test)]
mod flag_words {
    use super::*;

    /// The libraries name quantities; the command line names the flags that set them.
    #[test]
    fn library_terms_become_flags_on_the_command_line() {
        let e = CliError::from(pfc_analysis::AnalysisError::DelayBounds(
            "the lower delay bound τ_lo must be a finite number ≥ 0 (in s), got NaN".into(),
        ));
        assert!(e.to_string().contains("τ_lo (--tau-lo)"), "{e}");
        assert_eq!(
            command_line_words("use the decomposed formulation (it fits)"),
            "use --formulation decomposed (it fits)"
        );
        assert_eq!(command_line_words("in the decomposed formulation"), "in the decomposed formulation");
    }
}
