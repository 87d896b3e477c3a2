//! A number shown to a reader, typed: a real with its unit, a count, a yes/no, or the
//! outcome of a search that gave no number. One formatter ([`Value`]'s `Display`) writes them
//! all, so that no float count, no 0 standing for "none" and no 1 standing for "yes" reaches
//! the report. What other code reads is in [`crate::findings`], never here.

use crate::verdict::plain;
use serde::Serialize;
use std::fmt;

/// One labelled number of a claim's section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Quantity {
    /// What the number is, in words ("largest L2 gain found").
    pub label: String,
    /// The number.
    pub value: Value,
}

/// A value as a reader sees it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Value {
    /// A real number and its unit (`""` for a ratio), shown to four significant digits, in plain
    /// notation from 0.1 to 1e5 ([`plain`]).
    Real {
        /// The number.
        v: f64,
        /// Its unit: `"s"`, `"1/s"`, `"m²"`, `"rad"`, or `""`.
        unit: &'static str,
    },
    /// A count of things.
    Count(usize),
    /// Whether something holds.
    Flag(bool),
    /// A search that ran to its end and certified nothing.
    NoneCertified,
    /// A search or run that failed (its message is in the section's notes).
    Failed,
}

impl Value {
    /// A real with its unit.
    pub fn real(v: f64, unit: &'static str) -> Self {
        Value::Real { v, unit }
    }

    /// A real number without a unit (a ratio).
    pub fn ratio(v: f64) -> Self {
        Value::Real { v, unit: "" }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real { v, unit } if !v.is_finite() => write!(f, "not finite ({v}{})", spaced(unit)),
            Value::Real { v, unit } => write!(f, "{}{}", plain(*v, 4), spaced(unit)),
            Value::Count(n) => write!(f, "{n}"),
            Value::Flag(true) => f.write_str("yes"),
            Value::Flag(false) => f.write_str("no"),
            Value::NoneCertified => f.write_str("none certified"),
            Value::Failed => f.write_str("failed (see the notes)"),
        }
    }
}

/// `" unit"`, or nothing for a ratio.
fn spaced(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_reads_as_a_reader_writes_it() {
        assert_eq!(Value::real(49.88, "s").to_string(), "49.88 s");
        assert_eq!(Value::ratio(0.5).to_string(), "0.5000");
        assert_eq!(Value::real(5.581e-3, "1/s").to_string(), "5.581e-3 1/s");
        assert_eq!(Value::Count(64).to_string(), "64");
        assert_eq!(Value::Flag(true).to_string(), "yes");
        assert_eq!(Value::NoneCertified.to_string(), "none certified");
        assert_eq!(Value::real(f64::NAN, "1/s").to_string(), "not finite (NaN 1/s)");
    }
}
