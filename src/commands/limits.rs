//! `limits`: the bracket of what controller (6) can reach — Theorem 2′'s certified end beside
//! the end proven unreachable by an enclosed root of the linearised loop (docs/limits.md) —
//! with a replayable run of the refuting delay pattern.

use crate::args::FormationArgs;
use crate::error::{emit_json_noting, emit_noting, CliError};
use crate::print::{num, obstruction_text};
use clap::Args;
use pfc_analysis::bracket::{
    delay_bracket, gain_grid, gains_bracket, rate_bracket, DelayBracket, GainsBracket, RateBracket,
};
use pfc_analysis::limits::obstruction::Obstruction;
use pfc_analysis::limits::replay::{refuting_run, RefutingRun};
use pfc_analysis::limits::upper::GainCover;
use pfc_analysis::limits::upper::{delay_upper_end, DeltaSearch, DeltaUpper};
use pfc_analysis::linear::local::LocalRegion;
use pfc_analysis::theorems::search::{delta_ceiling, largest_beta, largest_delta, DelaySteps};
use pfc_analysis::theorems::{self, DecayTheorem, Proven, Scope};
use pfc_analysis::Certificate;
use pfc_analysis::{DelayFrame, DesignProblem, Progress, SearchOptions};
use pfc_models::{DelayBounds, Formation};
use serde::Serialize;
use std::fmt::Write;
use std::path::PathBuf;

/// The arguments of `limits`.
#[derive(Args, Debug, Clone)]
pub struct LimitsArgs {
    #[command(flatten)]
    pub formation: FormationArgs,
    /// The control gain K [1/s]; without it (and with --tau-lo, --tau-hi) the bracket over all gains.
    #[arg(long, allow_hyphen_values = true)]
    pub gain: Option<f64>,
    /// The decay rate β [1/s] of a δ bracket (with --tau-mean or --tau-lo, without --tau-hi).
    #[arg(long, allow_hyphen_values = true)]
    pub beta: Option<f64>,
    /// A δ bracket on [T − δ/2, T + δ/2]: the mean delay T [s].
    #[arg(long, allow_hyphen_values = true, conflicts_with = "tau_lo")]
    pub tau_mean: Option<f64>,
    /// A δ bracket on [A, A + δ] (without --tau-hi), or with --tau-hi a β bracket on [A, B]: τ_lo [s].
    #[arg(long, allow_hyphen_values = true)]
    pub tau_lo: Option<f64>,
    /// The upper delay bound B [s] of a β bracket.
    #[arg(long, allow_hyphen_values = true, requires = "tau_lo")]
    pub tau_hi: Option<f64>,
    /// H of Assumption 1′ for Theorem 2′'s side [m²]; default H₀/4 with H₀ = Σ_j Σ_i ‖c_ji‖² (its region of starts is J(0) < H₀/4, Corollary 2′).
    #[arg(long, allow_hyphen_values = true)]
    pub h: Option<f64>,
    /// Folder for the refuting run (a scenario and its delay CSV that `simulate` replays); default out/limits.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// What the command decided to bracket.
enum Mode {
    Delay { gain: f64, beta: f64, frame: DelayFrame },
    Rate { gain: f64, bounds: DelayBounds },
    Gains { bounds: DelayBounds },
}

impl LimitsArgs {
    fn mode(&self) -> Result<Mode, CliError> {
        let frame = self.tau_mean.map(DelayFrame::TauMean).or(self.tau_lo.map(DelayFrame::TauLo));
        match (self.gain, self.beta, self.tau_hi, frame) {
            (Some(gain), Some(beta), None, Some(frame)) => Ok(Mode::Delay { gain, beta, frame }),
            (Some(gain), None, Some(hi), Some(DelayFrame::TauLo(lo))) => Ok(Mode::Rate { gain, bounds: DelayBounds::new(lo, hi)? }),
            (None, None, Some(hi), Some(DelayFrame::TauLo(lo))) => Ok(Mode::Gains { bounds: DelayBounds::new(lo, hi)? }),
            (_, Some(_), Some(_), _) => Err(CliError::Usage(
                "--beta brackets δ, --tau-hi brackets β: give --gain K --beta B with --tau-mean T or --tau-lo A, or --tau-lo A --tau-hi B".into(),
            )),
            _ => Err(CliError::Usage(
                "choose a bracket: --gain K --beta B with --tau-mean T or --tau-lo A (δ); --gain K --tau-lo A --tau-hi B (β); or --tau-lo A --tau-hi B (β over all gains)".into(),
            )),
        }
    }
}

/// The replay written for the refuting end, if any.
#[derive(Debug, Serialize)]
struct Replay {
    files: Vec<PathBuf>,
    /// The δ of the replayed pattern (s).
    delta: f64,
    /// The δ the proof refutes (s); the replay is widened beyond it when the violation there
    /// would come too late to see.
    refuted_delta: f64,
    /// The β whose envelope the replay leaves (1/s).
    beta: f64,
    /// When the linear prediction says J leaves e^(−2βt)J(0) (s).
    predicted_violation_s: f64,
    /// Why the replay is at another δ or β than the refuted end (null when it is at it).
    why: Option<String>,
}

/// The JSON of a bracket: its kind and case, Theorem 2′'s end, every other theorem's side (by
/// name), the proven-unreachable end, the gap between them and the replay written.
#[derive(Serialize)]
struct BracketOutput<'a, H: Serialize, C: Serialize, R: Serialize> {
    bracket: &'static str,
    #[serde(flatten)]
    header: H,
    certified: Option<C>,
    #[serde(flatten)]
    sides: std::collections::BTreeMap<&'static str, Option<SideJson>>,
    refuted: Option<R>,
    gap: Option<Gap>,
    replay: Option<&'a Replay>,
}

/// Certified against refuted, and their ratio.
#[derive(Serialize)]
struct Gap {
    certified: Option<f64>,
    refuted: f64,
    ratio: f64,
}

fn gap((certified, refuted): (Option<f64>, Option<f64>)) -> Option<Gap> {
    refuted.map(|r| Gap { certified, refuted: r, ratio: certified.unwrap_or(0.0) / r })
}

#[derive(Serialize)]
struct DelayHeader {
    #[serde(rename = "N")]
    n: usize,
    #[serde(rename = "K")]
    k: f64,
    beta: f64,
    frame: DelayFrame,
}

#[derive(Serialize)]
struct RateHeader {
    #[serde(rename = "N")]
    n: usize,
    #[serde(rename = "K")]
    k: f64,
    tau_lo: f64,
    tau_hi: f64,
}

#[derive(Serialize)]
struct GainsHeader {
    #[serde(rename = "N")]
    n: usize,
    tau_lo: f64,
    tau_hi: f64,
    estimate: Option<f64>,
}

/// Theorem 2′'s end of a δ bracket.
#[derive(Serialize)]
struct DelayCertified<'a> {
    theorem: &'static str,
    delta: f64,
    tau_lo: f64,
    tau_hi: f64,
    certificate: &'a Certificate,
}

/// Theorem 2′'s end of a β bracket.
#[derive(Serialize)]
struct RateCertified<'a> {
    theorem: &'static str,
    beta: f64,
    certificate: &'a Certificate,
}

/// Theorem 2′'s best over the gains, and its grid.
#[derive(Serialize)]
struct GainsCertified {
    theorem: &'static str,
    beta: f64,
    #[serde(rename = "K")]
    k: f64,
    grid: Vec<GridPoint>,
}

#[derive(Serialize)]
struct GridPoint {
    #[serde(rename = "K")]
    k: f64,
    beta: Option<f64>,
}

#[derive(Serialize)]
struct RateRefuted<'a> {
    beta_above: f64,
    obstruction: &'a Obstruction,
}

#[derive(Serialize)]
struct GainsRefuted<'a> {
    beta_at_least: f64,
    cover: &'a GainCover,
}

/// One theorem's side of a bracket beside Theorem 2′'s: the certificate its search found, with
/// its check (`None`: none certified, or N above the theorem's limit).
struct Side {
    theorem: &'static dyn DecayTheorem,
    proven: Option<Proven>,
}

/// The theorems whose side `limits` shows beside Theorem 2′'s: every sound theorem that is not
/// an LMI of the paper's Algorithms 1–2 (today Theorem N, then Theorem L).
fn side_theorems() -> impl Iterator<Item = &'static dyn DecayTheorem> {
    theorems::ALL.into_iter().filter(|t| t.lmi().is_none() && t.scope() != Scope::Refuted)
}

/// Each side's largest δ below the bracket's proven upper end (searched once, for every side).
fn delay_sides(
    formation: &Formation,
    (gain, beta, frame): (f64, f64, DelayFrame),
    upper: &DeltaUpper,
) -> Result<Vec<Side>, CliError> {
    let steps = DelaySteps { ceiling: delta_ceiling(Some(upper)), ..DelaySteps::DEFAULT };
    let mut sides = Vec::new();
    for theorem in side_theorems() {
        let proven = match theorem.fits(formation.n()) {
            Ok(()) => largest_delta(theorem, formation, gain, beta, frame, steps)?.proven,
            Err(_) => None,
        };
        sides.push(Side { theorem, proven });
    }
    Ok(sides)
}

/// Each side's largest β on the interval.
fn rate_sides(formation: &Formation, gain: f64, bounds: DelayBounds) -> Result<Vec<Side>, CliError> {
    let mut sides = Vec::new();
    for theorem in side_theorems() {
        let proven = match theorem.fits(formation.n()) {
            Ok(()) => largest_beta(theorem, formation, gain, bounds, 0.02)?.proven,
            Err(_) => None,
        };
        sides.push(Side { theorem, proven });
    }
    Ok(sides)
}

/// A side as JSON: its interval, β, constant and (Theorem N) region.
#[derive(Serialize)]
struct SideJson {
    theorem: &'static str,
    tau_lo: f64,
    tau_hi: f64,
    delta: f64,
    beta: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    c_squared: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    region: Option<LocalRegion>,
}

fn sides_json(sides: &[Side]) -> std::collections::BTreeMap<&'static str, Option<SideJson>> {
    sides
        .iter()
        .map(|s| {
            let json = s.proven.as_ref().map(|p| {
                let (_, _, beta, lo, hi) = p.certificate.case();
                let region = p.proof.region().cloned();
                let c_squared = if region.is_some() { None } else { p.proof.j_constant() };
                SideJson { theorem: s.theorem.name(), tau_lo: lo, tau_hi: hi, delta: hi - lo, beta, c_squared, region }
            });
            (s.theorem.name(), json)
        })
        .collect()
}

fn sides_text(sides: &[Side]) -> String {
    sides.iter().map(side_text).collect()
}

fn side_text(side: &Side) -> String {
    let (name, symbol, title) = (side.theorem.name(), side.theorem.symbol(), side.theorem.title());
    let Some(p) = &side.proven else {
        let limit = side.theorem.limits().max_agents.map_or(String::new(), |m| format!(" (or N > {m})"));
        return format!("  {name:<10} none certified by Theorem {symbol}{limit}\n");
    };
    let (_, _, beta, lo, hi) = p.certificate.case();
    let interval = format!("δ_{symbol} = {} s on [{}, {}] s at β = {} 1/s", num(hi - lo), num(lo), num(hi), num(beta));
    match p.proof.region() {
        Some(r) => format!(
            "  {name:<10} {interval} (Theorem {symbol}, the real loop, {}): starts at rest with J(0) ≤ J* = {:.3e} m² (‖y(0)‖ ≤ r* = {:.3e} m), J(t) ≤ c′² e^(−2βt) J(0), c′ = {:.3}\n",
            title.trim_start_matches(&format!("Theorem {symbol}, ")),
            r.cost_radius,
            r.radius,
            r.constant
        ),
        None => format!(
            "  {name:<10} {interval} ({title}, {}): J(t) ≤ c² e^(−2βt) J(0) to first order, c² = {}\n",
            match side.theorem.scope() {
                Scope::LinearisedLoop => "the linearised loop only",
                _ => "the real loop",
            },
            p.proof.j_constant().map_or("—".into(), |c| format!("{c:.3e}"))
        ),
    }
}

/// The longest refuting run written (s).
const MAX_REPLAY_S: f64 = 20_000.0;

/// The offset of the exciting start (m).
const START_SIZE_M: f64 = 0.3;

/// The most agents `limits` brackets: its obstruction search over one delay per ordered pair
/// costs about (N(N − 1))³ (N = 13 took 14 s, N = 20 over a minute).
pub const MAX_AGENTS: usize = 12;

/// The largest a = NK (1/s) the estimate of the best rate over all gains scans
/// ([`pfc_analysis::limits::upper::best_rate_over_gains`]): an estimate at it is the scan's cap,
/// not a result.
const ESTIMATE_CAP: f64 = 10.0;

/// The widest delay interval, τ_hi/τ_lo, of the all-gains bracket, whose cover of every gain
/// slows down as τ_lo → 0 (N = 2 on [0, 20] s ran past 60 s, N = 4 took 51 s).
const GAINS_MAX_RATIO: f64 = 100.0;

/// The most agents of the all-gains bracket: Theorem 2′'s bisection of β at each of its 10 gains
/// (N = 4 on [120, 180] s: 17 s, N = 8: 49 s, N = 12: over 200 s).
pub const GAINS_MAX_AGENTS: usize = 8;

/// Refuses, from N alone and before anything is built, a bracket above [`MAX_AGENTS`] or one
/// whose Theorem 2′ side would not fit the memory limit.
fn fits(n: usize) -> Result<(), CliError> {
    if n > MAX_AGENTS {
        return Err(CliError::Usage(format!(
            "limits brackets at most N = {MAX_AGENTS} agents (got {n}): its search for a refuting pattern tries one delay per ordered pair and costs about (N(N − 1))³, about {} times the cost at N = 12 (N = 13 took 14 s, N = 20 over a minute)",
            pfc_models::error::num(((n * (n - 1)) as f64 / 132.0).powi(3))
        )));
    }
    Ok(pfc_analysis::lmi::theorem2::check_lmi_memory(
        n,
        pfc_analysis::Formulation::default(),
        pfc_analysis::Theorem::Corrected,
    )?)
}

/// Refuses, before any work, what `limits` would not compute: non-finite or non-positive
/// gains and rates, bad delay placements, degenerate intervals, a formation whose H₀
/// underflows, and an output folder it may not replace.
fn validate(args: &LimitsArgs, mode: &Mode, formation: &Formation, out: &std::path::Path) -> Result<(), CliError> {
    use crate::requests::{delay_interval, positive};
    match *mode {
        Mode::Delay { gain, beta, frame } => {
            positive("--gain", "the gain K", gain, "1/s")?;
            positive("--beta", "the decay rate β", beta, "1/s")?;
            match frame {
                DelayFrame::TauMean(t) => positive("--tau-mean", "the mean delay τ̄", t, "s")?,
                DelayFrame::TauLo(a) => delay_interval(a, a + 1.0)?,
            }
        }
        Mode::Rate { gain, bounds } => {
            positive("--gain", "the gain K", gain, "1/s")?;
            delay_interval(bounds.lo(), bounds.hi())?;
        }
        Mode::Gains { bounds } => {
            delay_interval(bounds.lo(), bounds.hi())?;
            gains_limits(formation.n(), bounds)?;
        }
    }
    if let Some(h) = args.h {
        positive("--h", "H of Assumption 1′", h, "m²")?;
    }
    let h0 = pfc_analysis::lmi::region::default_h(formation, pfc_analysis::Theorem::Paper);
    if !(h0.is_normal() && h0 > 0.0) {
        return Err(CliError::Usage(format!(
            "the formation's H₀ = Σ_j Σ_i ‖c_ji‖² (the default H) is {} m²: its points are too close together (largest |coordinate| {} m) for the squared distances to be represented; express them in a smaller unit",
            num(h0),
            num(pfc_models::formation::largest_coordinate(formation.points()))
        )));
    }
    crate::output::check_replaceable_dir(out, "limits")
        .map_err(|source| CliError::Write { path: out.display().to_string(), source })
}

/// The all-gains bracket's limits, before any work: N ≤ [`GAINS_MAX_AGENTS`] and τ_lo > 0 with
/// τ_hi ≤ [`GAINS_MAX_RATIO`] τ_lo.
fn gains_limits(n: usize, bounds: DelayBounds) -> Result<(), CliError> {
    if n > GAINS_MAX_AGENTS {
        return Err(CliError::Usage(format!(
            "the bracket over all gains takes at most N = {GAINS_MAX_AGENTS} agents (got {n}): it bisects β with Theorem 2′ at each of 10 gains, whose cost grows with N (N = 4 on [120, 180] s: 17 s, N = 8: 49 s, N = 12: over 200 s); give a --gain for the β bracket at one gain"
        )));
    }
    if !(bounds.lo() > 0.0 && bounds.hi() <= GAINS_MAX_RATIO * bounds.lo()) {
        return Err(CliError::Usage(format!(
            "the bracket over all gains covers every a = NK by root enclosures, a search that slows down as τ_lo → 0 (N = 2 on [0, 20] s ran past 60 s); it runs for 0 < τ_lo and τ_hi ≤ {} τ_lo (τ_hi/τ_lo ≤ {}), got [{}, {}] s: give a larger --tau-lo, or a --gain for the β bracket at one gain",
            num(GAINS_MAX_RATIO),
            num(GAINS_MAX_RATIO),
            num(bounds.lo()),
            num(bounds.hi())
        )));
    }
    Ok(())
}

pub fn limits_cmd(args: &LimitsArgs) -> Result<(), CliError> {
    let mode = args.mode()?;
    let formation = args.formation.formation(&fits)?;
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("out/limits"));
    validate(args, &mode, &formation, &out)?;
    let bar = crate::print::progress_bar(args.json);
    bar.enable_steady_tick(std::time::Duration::from_millis(250));
    let result = match mode {
        Mode::Delay { gain, beta, frame } => delay_cmd(args, &formation, (gain, beta, frame), &out, &bar),
        Mode::Rate { gain, bounds } => rate_cmd(args, &formation, gain, bounds, &out, &bar),
        Mode::Gains { bounds } => gains_cmd(args, &formation, bounds, &bar),
    };
    bar.finish_and_clear();
    result
}

/// A progress callback showing Theorem 2′'s solves on `bar`.
fn solves<'a>(bar: &'a indicatif::ProgressBar, phase: &'static str) -> impl FnMut(Progress) + 'a {
    move |p: Progress| bar.set_message(format!("{phase}: Theorem 2′ solve {}", p.solves))
}

/// Prints the bracket (a note of the files written if stdout fails); exit 1 when neither end
/// is proven.
fn finish<J: Serialize>(text_or_json: Result<String, J>, written: &str, proven: bool) -> Result<(), CliError> {
    match text_or_json {
        Ok(text) => emit_noting(&text, written)?,
        Err(json) => emit_json_noting(&json, written)?,
    }
    if proven {
        Ok(())
    } else {
        Err(CliError::NothingCertified(
            "neither end of the bracket is proven: nothing certified and nothing refuted".into(),
        ))
    }
}

fn written_note(replay: Option<&Replay>, out: &std::path::Path) -> String {
    replay.map_or(String::new(), |_| format!("the refuting run was written to {}", out.display()))
}

fn delay_cmd(
    args: &LimitsArgs,
    formation: &Formation,
    (gain, beta, frame): (f64, f64, DelayFrame),
    out: &std::path::Path,
    bar: &indicatif::ProgressBar,
) -> Result<(), CliError> {
    let problem = DesignProblem::corrected(formation.clone(), beta, args.h, frame)?;
    bar.set_message("Theorem 2′ and the obstruction search");
    let result =
        delay_bracket(&problem, gain, &SearchOptions::default(), DeltaSearch::DEFAULT, &mut solves(bar, "δ bracket"))?;
    bar.set_message("the toolkit's other theorems (Theorem N, Theorem L)");
    let sides = delay_sides(formation, (gain, beta, frame), &result.refuted)?;
    bar.set_message("writing the refuting run");
    let replay = match &result.refuted {
        DeltaUpper::Refuted { delta, obstruction, .. } => {
            write_replay(formation, obstruction, beta, *delta, Some((gain, frame)), out)?
        }
        DeltaUpper::NotFound { .. } => None,
    };
    let proven = result.certified_delta().is_some() || result.refuted_delta().is_some();
    let note = written_note(replay.as_ref(), out);
    if !args.json {
        let text = human_delay(formation.n(), gain, beta, frame, &result, replay.as_ref()) + &sides_text(&sides);
        return finish::<()>(Ok(text), &note, proven);
    }
    let out = BracketOutput {
        bracket: "delay",
        header: DelayHeader { n: formation.n(), k: gain, beta, frame },
        certified: result.certified.certified.as_ref().map(|c| DelayCertified {
            theorem: "corrected",
            delta: c.delta_max,
            tau_lo: c.certificate.tau_lo,
            tau_hi: c.certificate.tau_hi,
            certificate: &c.certificate,
        }),
        sides: sides_json(&sides),
        refuted: matches!(result.refuted, DeltaUpper::Refuted { .. }).then_some(&result.refuted),
        gap: gap((result.certified_delta(), result.refuted_delta())),
        replay: replay.as_ref(),
    };
    finish(Err(out), &note, proven)
}

fn rate_cmd(
    args: &LimitsArgs,
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    out: &std::path::Path,
    bar: &indicatif::ProgressBar,
) -> Result<(), CliError> {
    bar.set_message("Theorem 2′ and the obstruction search");
    let result =
        rate_bracket(formation, gain, args.h, bounds, &SearchOptions::default(), &mut solves(bar, "β bracket"))?;
    bar.set_message("the toolkit's other theorems (Theorem N, Theorem L)");
    let sides = rate_sides(formation, gain, bounds)?;
    let replay = match &result.refuted {
        Some(o) => write_replay(formation, o, shown_rate(o), bounds.delta(), None, out)?,
        None => None,
    };
    let proven = result.certified.beta_max.is_some() || result.refuted.is_some();
    let note = written_note(replay.as_ref(), out);
    if !args.json {
        let text = human_rate(formation.n(), gain, bounds, &result, replay.as_ref()) + &sides_text(&sides);
        return finish::<()>(Ok(text), &note, proven);
    }
    let certified = match (&result.certified.beta_max, &result.certified.certificate) {
        (Some(b), Some(c)) => Some(RateCertified { theorem: "corrected", beta: *b, certificate: c }),
        _ => None,
    };
    let out = BracketOutput {
        bracket: "rate",
        header: RateHeader { n: formation.n(), k: gain, tau_lo: bounds.lo(), tau_hi: bounds.hi() },
        certified,
        sides: sides_json(&sides),
        refuted: result.refuted.as_ref().map(|o| RateRefuted { beta_above: o.refutes_above(), obstruction: o }),
        gap: gap((result.certified.beta_max, result.refuted_beta())),
        replay: replay.as_ref(),
    };
    finish(Err(out), &note, proven)
}

/// The estimate of the best rate over all gains, or `None` when it is at the scan's cap (within
/// 1 %: with tiny delays the best root sits just left of −a at the largest a scanned).
fn estimate(b: &GainsBracket) -> Option<f64> {
    (b.estimate < 0.99 * ESTIMATE_CAP).then_some(b.estimate)
}

fn gains_cmd(
    args: &LimitsArgs,
    formation: &Formation,
    bounds: DelayBounds,
    bar: &indicatif::ProgressBar,
) -> Result<(), CliError> {
    bar.set_message("Theorem 2′ on a grid of gains, then the cover of every gain");
    let gains = gain_grid(formation.n(), 10);
    let options = SearchOptions::default();
    let result = gains_bracket(formation, args.h, bounds, &gains, 0.01, &options, &mut solves(bar, "all gains"))?;
    let proven = result.best_certified().is_some() || result.refuted.is_some();
    if !args.json {
        return finish::<()>(Ok(human_gains(formation.n(), bounds, &result)), "", proven);
    }
    let certified = result.best_certified().map(|(k, beta)| GainsCertified {
        theorem: "corrected",
        beta,
        k,
        grid: result.certified.iter().map(|r| GridPoint { k: r.k, beta: r.beta_max }).collect(),
    });
    let out = BracketOutput {
        bracket: "all_gains",
        header: GainsHeader { n: formation.n(), tau_lo: bounds.lo(), tau_hi: bounds.hi(), estimate: estimate(&result) },
        certified,
        sides: std::collections::BTreeMap::new(),
        refuted: result.refuted.as_ref().map(|c| GainsRefuted { beta_at_least: c.bound, cover: c }),
        gap: gap((result.best_certified().map(|b| b.1), result.refuted_beta())),
        replay: None,
    };
    finish(Err(out), "", proven)
}

/// The β whose envelope a β bracket's replay leaves: twice the refuted end (plus 1e-4 1/s), so
/// that the violation shows within a run of modest length.
fn shown_rate(o: &Obstruction) -> f64 {
    2.0 * o.refutes_above().max(0.0) + 1e-4
}

/// Writes the scenario and delay CSV of the obstruction, or of a wider one at the same gain when
/// the violation at `delta` would come too late to see (after [`MAX_REPLAY_S`], or with J below
/// 1e-12 J(0) by then; δ doubled up to 12 times). `widen`: the δ bracket's gain and placement;
/// `None`: a β bracket, whose replay is at [`shown_rate`] instead of the refuted β.
fn write_replay(
    formation: &Formation,
    obstruction: &Obstruction,
    beta: f64,
    delta: f64,
    widen: Option<(f64, DelayFrame)>,
    out: &std::path::Path,
) -> Result<Option<Replay>, CliError> {
    let mut shown_delta = delta;
    let mut run = refuting_run(formation, obstruction, beta, "refutation", START_SIZE_M, MAX_REPLAY_S)
        .map_err(pfc_analysis::AnalysisError::from)?;
    if let Some((gain, frame)) = widen {
        let mut d = delta;
        for _ in 0..12 {
            if run.start.visible(beta, MAX_REPLAY_S) {
                break;
            }
            d *= 2.0;
            let search = DeltaSearch { floor: d, cap: d, ..DeltaSearch::DEFAULT };
            if let Ok(DeltaUpper::Refuted { obstruction, .. }) = delay_upper_end(formation, gain, beta, frame, search) {
                run = refuting_run(formation, &obstruction, beta, "refutation", START_SIZE_M, MAX_REPLAY_S)
                    .map_err(pfc_analysis::AnalysisError::from)?;
                shown_delta = d;
            }
        }
    }
    let why = match widen {
        Some(_) if shown_delta != delta => Some(format!(
            "at the refuted δ = {} s the violation would show only after {} s or with J below 1e-12 J(0); the pattern at the wider δ = {} s, refuted too, shows it sooner",
            num(delta),
            num(MAX_REPLAY_S),
            num(shown_delta)
        )),
        Some(_) => None,
        None => Some(format!(
            "β = {} 1/s is twice the refuted end {} 1/s plus 1e-4 1/s, so that J leaves its envelope within a run of modest length",
            num(beta),
            num(obstruction.refutes_above().max(0.0))
        )),
    };
    let files = write_run(&run, out)?;
    Ok(Some(Replay {
        files,
        delta: shown_delta,
        refuted_delta: delta,
        beta,
        predicted_violation_s: run.start.violation_time,
        why,
    }))
}

fn write_run(run: &RefutingRun, out: &std::path::Path) -> Result<Vec<PathBuf>, CliError> {
    let mut files = crate::output::FileSet::new();
    files.add("refutation.toml", run.scenario.to_toml());
    files.add(run.replay_file.clone(), run.replay_csv.clone());
    files.replace_dir(out, "limits").map_err(|source| CliError::Write { path: out.display().to_string(), source })
}

fn replay_text(replay: Option<&Replay>) -> String {
    match replay {
        Some(r) => format!(
            "  replay     {} (pattern at δ = {} s): J leaves e^(−2βt)J(0) for β = {} 1/s after about {} s (linear prediction){}\n",
            r.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(", "),
            num(r.delta),
            num(r.beta),
            if r.predicted_violation_s >= 10.0 { num(r.predicted_violation_s.round()) } else { num(r.predicted_violation_s) },
            r.why.as_ref().map_or(String::new(), |w| format!("\n             why: {w}"))
        ),
        None => String::new(),
    }
}

fn frame_text(frame: DelayFrame) -> String {
    match frame {
        DelayFrame::TauMean(t) => format!("delays centred on τ̄ = {} s", num(t)),
        DelayFrame::TauLo(a) => format!("delays from τ_lo = {} s", num(a)),
    }
}

fn human_delay(n: usize, gain: f64, beta: f64, frame: DelayFrame, b: &DelayBracket, replay: Option<&Replay>) -> String {
    let mut o = String::new();
    writeln!(o, "N = {n}, K = {} 1/s, β = {} 1/s, {}", num(gain), num(beta), frame_text(frame)).ok();
    match b.certified.certificate() {
        Some(c) => writeln!(
            o,
            "  certified  δ′ = {} s on [{}, {}] s (Theorem 2′, certificate checked rigorously)",
            num(c.delta),
            num(c.tau_lo),
            num(c.tau_hi)
        ),
        None => writeln!(o, "  certified  none: Theorem 2′ certifies no δ at this gain and rate"),
    }
    .ok();
    match &b.refuted {
        DeltaUpper::Refuted { delta, clear_below, rigid_slower_than_beta, obstruction } => {
            writeln!(o, "  refuted    δ = {} s: {}", num(*delta), obstruction_text(obstruction)).ok();
            writeln!(o, "             the root lies right of −β: no bound J(t) ≤ c e^(−2βt) J(0) holds near the formation there (Theorem U)").ok();
            match clear_below {
                Some(c) => writeln!(o, "             no obstruction found at δ = {} s", num(*c)),
                None => writeln!(o, "             already at the search floor {} s", num(DeltaSearch::DEFAULT.floor)),
            }
            .ok();
            if *rigid_slower_than_beta {
                writeln!(o, "             the rigid rotation decays slower than β: unequal delays make it visible at every δ > 0 — the truth is no interval").ok();
            }
            let gap = match b.certified_delta() {
                Some(c) => format!("[{}, {}) s, certified / refuted = {:.3}", num(c), num(*delta), c / delta),
                None if *rigid_slower_than_beta => {
                    "nothing certified, and nothing can be: this is not conservatism".into()
                }
                None => format!("nothing certified below the refuted {} s", num(*delta)),
            };
            writeln!(o, "  gap        {gap}").ok();
        }
        DeltaUpper::NotFound { searched_up_to } => {
            writeln!(
                o,
                "  refuted    nothing: no obstruction found up to δ = {} s (the upper end is not proven)",
                num(*searched_up_to)
            )
            .ok();
        }
    }
    o + &replay_text(replay)
}

fn human_rate(n: usize, gain: f64, bounds: DelayBounds, b: &RateBracket, replay: Option<&Replay>) -> String {
    let mut o = String::new();
    writeln!(o, "N = {n}, K = {} 1/s, delays in [{}, {}] s", num(gain), num(bounds.lo()), num(bounds.hi())).ok();
    match b.certified.beta_max {
        Some(beta) => writeln!(o, "  certified  β′ = {} 1/s (Theorem 2′, certificate checked rigorously)", num(beta)),
        None => writeln!(o, "  certified  none: Theorem 2′ certifies not even β = 0 here"),
    }
    .ok();
    match &b.refuted {
        Some(obstruction) => {
            let up = obstruction.refutes_above();
            writeln!(o, "  refuted    every β > {} 1/s: {}", num(up), obstruction_text(obstruction)).ok();
            let gap = match b.certified.beta_max {
                Some(c) => format!("[{}, {}] 1/s, certified / refuted = {:.3}", num(c), num(up), c / up),
                None => format!("nothing certified below the refuted {} 1/s", num(up)),
            };
            writeln!(o, "  gap        {gap}").ok();
        }
        None => {
            writeln!(o, "  refuted    nothing: no obstruction found (the upper end is not proven)").ok();
        }
    }
    o + &replay_text(replay)
}

fn estimate_text(b: &GainsBracket) -> String {
    match estimate(b) {
        Some(e) => format!("estimate of the supremum {} 1/s", num(e)),
        None => format!(
            "no estimate of the supremum: the scan of a = NK up to {} 1/s found every gain's rate rising to its cap",
            num(ESTIMATE_CAP)
        ),
    }
}

fn human_gains(n: usize, bounds: DelayBounds, b: &GainsBracket) -> String {
    let mut o = String::new();
    writeln!(o, "N = {n}, delays in [{}, {}] s, every gain K > 0", num(bounds.lo()), num(bounds.hi())).ok();
    match b.best_certified() {
        Some((k, beta)) => writeln!(
            o,
            "  certified  β′ = {} 1/s at K = {} 1/s (Theorem 2′, best on a grid of {} gains)",
            num(beta),
            num(k),
            b.certified.len()
        ),
        None => writeln!(o, "  certified  none on a grid of {} gains", b.certified.len()),
    }
    .ok();
    match &b.refuted {
        Some(cover) => writeln!(
            o,
            "  refuted    no gain reaches β ≥ {} 1/s: for every a = NK > 0 an equal delay in the interval leaves a shape root right of −{} ({} pieces, re-checked; {})",
            num(cover.bound),
            num(cover.bound),
            cover.pieces.len(),
            estimate_text(b)
        ),
        None => writeln!(o, "  refuted    not proven: the cover over gains did not close ({})", estimate_text(b)),
    }
    .ok();
    if let (Some((_, c)), Some(up)) = (b.best_certified(), b.refuted_beta()) {
        writeln!(o, "  gap        [{}, {}) 1/s, certified / refuted = {:.3}", num(c), num(up), c / up).ok();
    }
    o
}
