//! What controller (6) cannot reach, proven (docs/limits.md): obstructions (a delay pattern with
//! an enclosed root right of −β), the upper ends of δ and β searched from them, and the
//! replays that show a violation.

pub mod obstruction;
pub mod replay;
pub mod upper;
