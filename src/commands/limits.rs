//! `limits`: the bracket of what controller (6) can reach — every sound theorem's certified end
//! beside the end proven unreachable by an enclosed root of the linearised loop (docs/limits.md),
//! one [`Bracket`] — with a replayable run of the refuting delay pattern.

use crate::args::FormationArgs;
use crate::error::{emit_json_noting, emit_noting, CliError};
use crate::print::{cover_text, num, obstruction_text, unreachable_text};
use clap::Args;
use pfc_analysis::bracket::{
    delay_bracket, gain_grid, gains_bracket, rate_bracket, Bracket, CertifiedEnd, GainsBracket, LmiSearch, Quantity,
    Unreachable,
};
use pfc_analysis::limits::obstruction::Obstruction;
use pfc_analysis::limits::replay::{refuting_run, RefutingRun};
use pfc_analysis::limits::upper::{delay_upper_end, DeltaSearch, DeltaUpper};
use pfc_analysis::lmi::region::Region;
use pfc_analysis::theorems::{self, by_name, DecayTheorem, Scope};
use pfc_analysis::{DelayFrame, Progress, SearchOptions};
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

/// The JSON of a bracket: its case, every theorem's end (by name), the proven-unreachable end,
/// each theorem's gap and the replay written.
#[derive(Serialize)]
struct BracketOutput<'a, H: Serialize> {
    bracket: &'static str,
    #[serde(flatten)]
    header: H,
    #[serde(flatten)]
    ends: &'a Bracket,
    replay: Option<&'a Replay>,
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
    /// The LMI theorem's β at each gain of its grid.
    grid: Vec<GridPoint>,
}

#[derive(Serialize)]
struct GridPoint {
    #[serde(rename = "K")]
    k: f64,
    beta: Option<f64>,
}

/// The theorems whose ends `limits` shows: every sound one (Theorem 2′, Theorem N, Theorem L).
fn sound_theorems() -> Vec<&'static dyn DecayTheorem> {
    theorems::ALL.into_iter().filter(|t| t.scope() != Scope::Refuted).collect()
}

/// One theorem's end in words: its interval and β, what it proves, and what it rests on.
fn end_text(end: &CertifiedEnd, quantity: Quantity, formation: &Formation) -> String {
    let theorem = end.theorem();
    let (name, symbol, title) = (theorem.name(), theorem.symbol(), theorem.title());
    let Some(p) = &end.proven else {
        let why = end.not_searched.as_ref().map_or(String::new(), |w| format!(": not searched ({w})"));
        return format!("  {name:<10} none certified by Theorem {symbol}{why}\n");
    };
    let (_, _, beta, lo, hi) = p.certificate.case();
    let value = end.value.unwrap_or(f64::NAN);
    let interval = match quantity {
        Quantity::Delay => {
            format!("δ_{symbol} = {} s on [{}, {}] s at β = {} 1/s", num(value), num(lo), num(hi), num(beta))
        }
        Quantity::Rate => format!("β_{symbol} = {} 1/s on [{}, {}] s", num(value), num(lo), num(hi)),
    };
    let source = title.trim_start_matches(&format!("Theorem {symbol}, "));
    match (p.proof.region(), p.certificate.lmi()) {
        (Some(r), _) => format!(
            "  {name:<10} {interval} (Theorem {symbol}, the real loop, {source}): starts at rest with J(0) ≤ J* = {:.3e} m² (‖y(0)‖ ≤ r* = {:.3e} m), J(t) ≤ c′² e^(−2βt) J(0), c′ = {:.3}\n",
            r.cost_radius,
            r.radius,
            r.constant
        ),
        (None, Some(lmi)) => format!(
            "  {name:<10} {interval} (Theorem {symbol}, the real loop, {source}; certificate checked rigorously): {}\n",
            Region::of(formation, lmi.h).text()
        ),
        (None, None) => format!(
            "  {name:<10} {interval} ({title}, {}): J(t) ≤ c² e^(−2βt) J(0) to first order, c² = {}\n",
            match theorem.scope() {
                Scope::LinearisedLoop => "the linearised loop only",
                _ => "the real loop",
            },
            p.proof.j_constant().map_or("—".into(), |c| format!("{c:.3e}"))
        ),
    }
}

/// Every end of the bracket, one line each.
fn ends_text(b: &Bracket, formation: &Formation) -> String {
    b.certified.iter().map(|e| end_text(e, b.quantity, formation)).collect()
}

/// Each theorem's gap, one line.
fn gaps_text(b: &Bracket, unit: &str, nothing: &str) -> String {
    let gaps = b.gaps();
    if gaps.is_empty() {
        return String::new();
    }
    let refuted = num(gaps[0].refuted);
    let shown: Vec<String> = gaps
        .iter()
        .map(|g| {
            let symbol = by_name(g.theorem).map_or("?", |t| t.symbol());
            match g.certified {
                Some(c) => {
                    format!("Theorem {symbol} [{}, {refuted}) {unit}, certified / refuted = {:.3}", num(c), g.ratio)
                }
                None => format!("Theorem {symbol} none"),
            }
        })
        .collect();
    if gaps.iter().all(|g| g.certified.is_none()) {
        return format!("  gap        {nothing}\n");
    }
    format!("  gap        {}\n", shown.join("; "))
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

/// How `limits` searches Theorem 2′'s end: its H (--h) and the default search.
fn lmi_search<'a>(args: &LimitsArgs, options: &'a SearchOptions) -> LmiSearch<'a> {
    LmiSearch { h: args.h, options }
}

fn delay_cmd(
    args: &LimitsArgs,
    formation: &Formation,
    (gain, beta, frame): (f64, f64, DelayFrame),
    out: &std::path::Path,
    bar: &indicatif::ProgressBar,
) -> Result<(), CliError> {
    bar.set_message("the obstruction search, then every sound theorem (Theorem 2′, N, L)");
    let (theorems, options) = (sound_theorems(), SearchOptions::default());
    let lmi = lmi_search(args, &options);
    let b = delay_bracket(formation, (gain, beta, frame), &theorems, lmi, &mut solves(bar, "δ bracket"))?;
    bar.set_message("writing the refuting run");
    let replay = match &b.unreachable {
        Unreachable::Delay(Some(DeltaUpper::Refuted { delta, obstruction, .. })) => {
            write_replay(formation, obstruction, beta, *delta, Some((gain, frame)), out)?
        }
        _ => None,
    };
    let note = written_note(replay.as_ref(), out);
    if !args.json {
        let text = human_delay(formation, gain, beta, frame, &b, replay.as_ref());
        return finish::<()>(Ok(text), &note, b.proven());
    }
    let header = DelayHeader { n: formation.n(), k: gain, beta, frame };
    finish(Err(BracketOutput { bracket: "delay", header, ends: &b, replay: replay.as_ref() }), &note, b.proven())
}

fn rate_cmd(
    args: &LimitsArgs,
    formation: &Formation,
    gain: f64,
    bounds: DelayBounds,
    out: &std::path::Path,
    bar: &indicatif::ProgressBar,
) -> Result<(), CliError> {
    bar.set_message("the obstruction search, then every sound theorem (Theorem 2′, N, L)");
    let (theorems, options) = (sound_theorems(), SearchOptions::default());
    let b =
        rate_bracket(formation, gain, bounds, &theorems, lmi_search(args, &options), &mut solves(bar, "β bracket"))?;
    let replay = match &b.unreachable {
        Unreachable::Rate { obstruction, .. } => {
            write_replay(formation, obstruction, shown_rate(obstruction), bounds.delta(), None, out)?
        }
        _ => None,
    };
    let note = written_note(replay.as_ref(), out);
    if !args.json {
        return finish::<()>(Ok(human_rate(formation, gain, bounds, &b, replay.as_ref())), &note, b.proven());
    }
    let header = RateHeader { n: formation.n(), k: gain, tau_lo: bounds.lo(), tau_hi: bounds.hi() };
    finish(Err(BracketOutput { bracket: "rate", header, ends: &b, replay: replay.as_ref() }), &note, b.proven())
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
    let theorem: &'static dyn DecayTheorem = &theorems::Corrected;
    let lmi = lmi_search(args, &options);
    let result = gains_bracket(formation, theorem, bounds, &gains, 0.01, lmi, &mut solves(bar, "all gains"))?;
    let proven = result.bracket.proven();
    if !args.json {
        return finish::<()>(Ok(human_gains(formation, bounds, &result)), "", proven);
    }
    let grid = result.grid.iter().map(|r| GridPoint { k: r.k, beta: r.beta_max }).collect();
    let header =
        GainsHeader { n: formation.n(), tau_lo: bounds.lo(), tau_hi: bounds.hi(), estimate: estimate(&result), grid };
    finish(Err(BracketOutput { bracket: "all_gains", header, ends: &result.bracket, replay: None }), "", proven)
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

fn human_delay(
    formation: &Formation,
    gain: f64,
    beta: f64,
    frame: DelayFrame,
    b: &Bracket,
    replay: Option<&Replay>,
) -> String {
    let mut o = String::new();
    writeln!(o, "N = {}, K = {} 1/s, β = {} 1/s, {}", formation.n(), num(gain), num(beta), frame_text(frame)).ok();
    o += &ends_text(b, formation);
    match &b.unreachable {
        Unreachable::Delay(Some(DeltaUpper::Refuted { delta, clear_below, rigid_slower_than_beta, obstruction })) => {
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
            let nothing = if *rigid_slower_than_beta {
                "nothing certified, and nothing can be: this is not conservatism".to_string()
            } else {
                format!("nothing certified below the refuted {} s", num(*delta))
            };
            o += &gaps_text(b, "s", &nothing);
        }
        Unreachable::Delay(Some(DeltaUpper::NotFound { searched_up_to })) => {
            writeln!(
                o,
                "  refuted    nothing: no obstruction found up to δ = {} s (the upper end is not proven)",
                num(*searched_up_to)
            )
            .ok();
        }
        other => o += &unreachable_text(other),
    }
    o + &replay_text(replay)
}

fn human_rate(formation: &Formation, gain: f64, bounds: DelayBounds, b: &Bracket, replay: Option<&Replay>) -> String {
    let mut o = String::new();
    writeln!(
        o,
        "N = {}, K = {} 1/s, delays in [{}, {}] s",
        formation.n(),
        num(gain),
        num(bounds.lo()),
        num(bounds.hi())
    )
    .ok();
    o += &ends_text(b, formation);
    match &b.unreachable {
        Unreachable::Rate { beta, obstruction } => {
            writeln!(o, "  refuted    every β > {} 1/s: {}", num(*beta), obstruction_text(obstruction)).ok();
            o += &gaps_text(b, "1/s", &format!("nothing certified below the refuted {} 1/s", num(*beta)));
        }
        Unreachable::NoneFound => {
            writeln!(o, "  refuted    nothing: no obstruction found (the upper end is not proven)").ok();
        }
        other => o += &unreachable_text(other),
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

fn human_gains(formation: &Formation, bounds: DelayBounds, b: &GainsBracket) -> String {
    let mut o = String::new();
    writeln!(o, "N = {}, delays in [{}, {}] s, every gain K > 0", formation.n(), num(bounds.lo()), num(bounds.hi()))
        .ok();
    match b.best_certified() {
        Some((k, beta)) => writeln!(
            o,
            "  corrected  β_2′ = {} 1/s at K = {} 1/s (Theorem 2′, best on a grid of {} gains)",
            num(beta),
            num(k),
            b.grid.len()
        ),
        None => writeln!(o, "  corrected  none certified by Theorem 2′ on a grid of {} gains", b.grid.len()),
    }
    .ok();
    match &b.bracket.unreachable {
        Unreachable::AllGains { beta_at_least, cover } => writeln!(
            o,
            "  refuted    no gain reaches β ≥ {} 1/s: {}; {})",
            num(*beta_at_least),
            cover_text(*beta_at_least, cover),
            estimate_text(b)
        ),
        _ => writeln!(o, "  refuted    not proven: the cover over gains did not close ({})", estimate_text(b)),
    }
    .ok();
    o + &gaps_text(&b.bracket, "1/s", "nothing certified on the grid")
}
