//! The printer layer's shared pieces: the one number formatter, the progress spinner, and the
//! proven-unreachable end of a bracket in JSON and in words (every design command and `limits`
//! print it alike).

use indicatif::{ProgressBar, ProgressStyle};
use pfc_analysis::bracket::Unreachable;
use pfc_analysis::limits::obstruction::{Obstruction, ObstructionPattern, RootProof};
use pfc_analysis::limits::upper::{DeltaUpper, GainCover};

/// A number as a reader writes it: plain for 0.01 ≤ |x| < 10⁴, scientific otherwise
/// (`1e-12`, not `0.000000000001`; `1.35385e8`, not `135385469.1341`).
pub fn num(x: f64) -> String {
    crate::render::figures::tick_label(x)
}

/// A spinner on stderr showing solves, K and δ (hidden with --json).
pub fn progress_bar(json: bool) -> ProgressBar {
    let bar = if json { ProgressBar::hidden() } else { ProgressBar::new_spinner() };
    bar.set_style(ProgressStyle::with_template("{spinner} {msg}").expect("valid template"));
    bar
}

/// The refuted end in words, under the bracket.
pub fn delay_refuted_text(refuted: Option<&DeltaUpper>) -> String {
    match refuted {
        Some(DeltaUpper::Refuted { delta, rigid_slower_than_beta, obstruction, .. }) => format!(
            "  unreachable from δ = {} s, proven (docs/limits.md): {}{}\n",
            num(*delta),
            obstruction_text(obstruction),
            if *rigid_slower_than_beta {
                "; the rigid rotation decays slower than β, so no δ > 0 reaches it"
            } else {
                ""
            }
        ),
        Some(DeltaUpper::NotFound { searched_up_to }) => {
            format!("  unreachable none proven up to δ = {} s\n", num(*searched_up_to))
        }
        None => String::new(),
    }
}

/// The proven-unreachable end of β in words.
pub fn rate_refuted_text(refuted: Option<&Obstruction>) -> String {
    match refuted {
        Some(o) => format!(
            "  unreachable every β above {} 1/s, proven (docs/limits.md): {}\n",
            num(o.refutes_above()),
            obstruction_text(o)
        ),
        None => "  unreachable none proven\n".into(),
    }
}

/// The cover of every gain that proves no gain reaches `beta`, in words (open: the caller adds
/// what follows inside the parenthesis and closes it).
pub fn cover_text(beta: f64, cover: &GainCover) -> String {
    format!(
        "for every a = NK > 0 an equal delay in the interval leaves a shape root right of −{} ({} pieces, re-checked",
        num(beta),
        cover.pieces.len()
    )
}

/// The pattern and root of an obstruction, in words.
pub fn obstruction_text(o: &Obstruction) -> String {
    let root = o.root();
    let pattern = match &o.pattern {
        ObstructionPattern::Equal { tau } => format!("every pair at τ = {} s", num(*tau)),
        ObstructionPattern::PerPair { taus } => {
            let (lo, hi) = taus.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| (a.min(*t), b.max(*t)));
            format!("one constant delay per pair, from {} to {} s", num(lo), num(hi))
        }
    };
    let kind = match &o.proof {
        RootProof::Shape { .. } => "shape root of (L1)".to_string(),
        RootProof::Leak(l) => format!("root of Δ̂ (L7), shape fraction {:.2e}", l.shape_fraction),
    };
    format!(
        "{pattern}: {kind} s* = {} (disc radius {:.1e}), predictor bounds [{}, {}] s",
        complex_text(root.re, root.im),
        root.radius,
        num(o.tau_lo),
        num(o.tau_hi)
    )
}

/// `−4.2333e-3 ± 3.4289e-2i`, or `−9.9895e-3` for a real root (a conjugate pair is one mode).
fn complex_text(re: f64, im: f64) -> String {
    let real = format!("{re:.4e}");
    let real = real.strip_prefix('-').map_or(real.clone(), |r| format!("−{r}"));
    if im == 0.0 {
        real
    } else {
        format!("{real} ± {:.4e}i", im.abs())
    }
}

/// The proven-unreachable end of a bracket in words, one line (or none when not searched).
pub fn unreachable_text(end: &Unreachable) -> String {
    match end {
        Unreachable::Delay(upper) => delay_refuted_text(upper.as_ref()),
        Unreachable::Rate { obstruction, .. } => rate_refuted_text(Some(obstruction)),
        Unreachable::AllGains { beta_at_least, cover } => format!(
            "  unreachable no gain reaches β ≥ {} 1/s, proven (docs/limits.md): {})\n",
            num(*beta_at_least),
            cover_text(*beta_at_least, cover)
        ),
        Unreachable::NoneFound => rate_refuted_text(None),
        Unreachable::Failed { error } => format!("  unreachable not known: its search failed ({error})\n"),
    }
}
