//! Scenario files (TOML or JSON): everything `simulate` needs to reproduce a run.
//!
//! ```toml
//! name = "example1-n4-predictor"
//! [formation]            # kind = "circle" (n, radius) | "points" (points) | "twelve"
//! kind = "circle"
//! n = 4
//! radius = 6.0
//! [frames]               # kind = "identity" | "given" (angles, radians) | "seeded" (seed)
//! kind = "seeded"
//! seed = 1
//! [initial]              # kind = "paper" (seed, d_max) | "points" (points)
//! kind = "paper"
//! seed = 1
//! d_max = 15.0
//! [controller]
//! gain = 5.0e-3
//! gamma = 1.0
//! convention = "corrected"   # or "printed"
//! # tau_lo, tau_hi: the predictor's bounds; default: the delay bounds below
//! [delay]                # pattern = "constant" (tau) | "per_pair" (taus) | "random" (seed, dwell)
//! lo = 120.0             #   | "square" (half_period, seed?) | "sinusoid" (period, seed?) | "replay" (file)
//! hi = 180.0
//! pattern = "random"
//! seed = 7
//! dwell = 2.0
//! [simulation]
//! duration = 300.0
//! dt = 0.01
//! history = "rest"       # or "constant_velocity" (velocities = [[vx, vy], …])
//! output_every = 10      # CSV / figure sampling, in steps
//! ```

use crate::controller::{Controller, PerpConvention};
use crate::delay::{DelayBounds, DelayPattern, ReplayTable};
use crate::error::{num, positive, ModelError, Result};
use crate::formation::{Formation, Vec2};
use crate::frames::Frames;
use crate::initial::paper_random;
use crate::sim::{InitialHistory, System};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A scenario file (TOML or JSON) as written: the format in the module docs. [`ScenarioFile::build`]
/// checks it and makes it a [`Scenario`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    #[serde(default)]
    /// The run's name: output file names derive from it (no path separators, `..` or newlines).
    pub name: Option<String>,
    #[serde(default)]
    /// Free text for the reader.
    pub description: Option<String>,
    /// The target formation.
    pub formation: FormationSpec,
    #[serde(default)]
    /// The agents' local frames (default: identity).
    pub frames: FramesSpec,
    /// The initial positions.
    pub initial: InitialSpec,
    /// The control law (6).
    pub controller: ControllerSpec,
    /// The delays.
    pub delay: DelaySpec,
    /// Duration, step, history and output sampling.
    pub simulation: SimulationSpec,
}

/// `[formation]`, tagged by `kind`: `circle` (n, radius) | `points` (points) | `twelve`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FormationSpec {
    /// A regular polygon.
    Circle {
        /// The number of agents.
        n: usize,
        /// The radius (m).
        radius: f64,
    },
    /// Given target points.
    Points {
        /// The target points `c_i`.
        #[serde(deserialize_with = "strict_pairs")]
        points: Vec<[f64; 2]>,
    },
    /// Example 2's twelve-agent shape (no further keys).
    Twelve {},
}

/// `[frames]`, tagged by `kind`: `identity` | `given` (angles) | `seeded` (seed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FramesSpec {
    /// Every local frame is the global one.
    Identity {},
    /// Given angles.
    Given {
        /// θ_i in radians, one per agent.
        angles: Vec<f64>,
    },
    /// Uniformly drawn angles.
    Seeded {
        /// The seed of the draws.
        seed: u64,
    },
}

impl Default for FramesSpec {
    fn default() -> Self {
        Self::Identity {}
    }
}

/// `[initial]`, tagged by `kind`: `paper` (seed, d_max: the paper's random start) | `points` (points).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum InitialSpec {
    /// The paper's random start `q_i(0) = d_max (Θ − ½)`.
    Paper {
        /// The seed.
        seed: u64,
        /// D_max (m), the largest distance between agents (default 15).
        #[serde(default = "default_d_max")]
        d_max: f64,
    },
    /// Given positions.
    Points {
        /// `q_i(0)`.
        #[serde(deserialize_with = "strict_pairs")]
        points: Vec<[f64; 2]>,
    },
}

/// `[controller]`: the gain, γ, the c⊥ convention, and the bounds the predictor uses (default:
/// the delay section's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// K > 0.
    pub gain: f64,
    /// γ ∈ [0, 1].
    pub gamma: f64,
    #[serde(default)]
    /// The c⊥ sign of (8) (default: corrected).
    pub convention: PerpConvention,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// τ_lo the predictor integrals of (6) use (default: the delay section's `lo`).
    pub tau_lo: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// τ_hi the predictor integrals of (6) use (default: the delay section's `hi`).
    pub tau_hi: Option<f64>,
}

/// `[delay]`: the bounds beside a [`DelayPattern`] tagged by `pattern` (module docs), whose
/// `replay` names a CSV file instead of holding the table. Keys the pattern does not use are
/// refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DelaySpec {
    /// τ_lo (s).
    pub lo: f64,
    /// τ_hi (s).
    pub hi: f64,
    /// The pattern and its keys.
    #[serde(flatten)]
    pub pattern: DelayPattern<ReplayFile>,
}

/// A `replay` pattern's file: a CSV, relative to the scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplayFile {
    /// The path, relative to the scenario file's folder.
    pub file: String,
}

/// `[simulation]` `history`: what the agents did before t = 0.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HistoryKind {
    /// `q(s) = q(0)`, `u(s) = 0` for s < 0.
    #[default]
    Rest,
    /// Constant velocities (the `velocities` key) for s < 0.
    ConstantVelocity,
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time (s); `dt` must divide it.
    pub duration: f64,
    /// The step (s).
    pub dt: f64,
    #[serde(default)]
    /// `rest` (default) or `constant_velocity` (with `velocities`).
    pub history: HistoryKind,
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "strict_pairs_opt")]
    /// For `constant_velocity`: `v_i`, one per agent.
    pub velocities: Option<Vec<[f64; 2]>>,
    #[serde(default = "default_every")]
    /// Write every k-th step to the CSV (default 1).
    pub output_every: usize,
}

/// `[[x, y], …]` with exactly two numbers per vector, in TOML as in JSON (serde's `[f64; 2]`
/// would silently drop extra elements in TOML).
fn strict_pairs<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Vec<[f64; 2]>, D::Error> {
    let rows: Vec<Vec<f64>> = Vec::deserialize(d)?;
    rows.iter()
        .enumerate()
        .map(|(k, r)| match r[..] {
            [x, y] => Ok([x, y]),
            _ => Err(serde::de::Error::custom(format!(
                "2-D vector {} has {} elements, expected exactly 2 ([x, y])",
                k + 1,
                r.len()
            ))),
        })
        .collect()
}

/// [`strict_pairs`] for an optional key.
fn strict_pairs_opt<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Option<Vec<[f64; 2]>>, D::Error> {
    strict_pairs(d).map(Some)
}

/// The largest scenario file read, in bytes.
pub const MAX_SCENARIO_BYTES: u64 = 16 << 20;

/// The largest replay CSV read, in bytes.
pub const MAX_REPLAY_BYTES: u64 = 256 << 20;

/// Reads a text file of at most `cap` bytes, without reading further than that. Only regular
/// files are opened (a FIFO without a writer would block for ever, a device may never end);
/// larger files, files with NUL bytes (not text) and files whose bytes would not fit the memory
/// limit are refused with `what` in the message. A leading byte-order mark is dropped.
pub fn read_capped(path: &Path, cap: u64, what: &str) -> Result<String> {
    use std::io::Read;
    let fail = |why: String| ModelError::Input(format!("cannot read {what} {}: {why}", path.display()));
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    regular_file(&meta).map_err(|why| fail(why.into()))?;
    if meta.len() > cap {
        return Err(ModelError::Limit(format!(
            "{what} {} has {} bytes, above the limit of {cap} bytes",
            path.display(),
            meta.len()
        )));
    }
    crate::sim::check_memory(
        meta.len() as f64,
        &format!("reading {what} {} ({} bytes)", path.display(), meta.len()),
        "use a smaller file",
    )?;
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    // the file opened is still a regular one (not a FIFO put there since the check)
    regular_file(&file.metadata().map_err(|e| fail(e.to_string()))?).map_err(|why| fail(why.into()))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize + 1);
    let mut chunk = vec![0u8; 64 << 10];
    let mut reader = file.take(cap + 1);
    loop {
        let got = match reader.read(&mut chunk) {
            Ok(0) => break,
            Ok(k) => k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(fail(e.to_string())),
        };
        if chunk[..got].contains(&0) {
            return Err(fail("it contains NUL bytes, so it is not a text file".into()));
        }
        bytes.extend_from_slice(&chunk[..got]);
        if bytes.len() as u64 > cap {
            return Err(ModelError::Limit(format!(
                "{what} {} is longer than the limit of {cap} bytes",
                path.display()
            )));
        }
    }
    let text = String::from_utf8(bytes).map_err(|_| fail("it is not UTF-8 text".into()))?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Regular files only: why another kind of file is refused.
fn regular_file(meta: &std::fs::Metadata) -> std::result::Result<(), &'static str> {
    if meta.is_dir() {
        Err("it is a folder")
    } else if !meta.is_file() {
        Err("it is not a regular file but a FIFO, socket or device (such as /dev/zero), which may block or never \
             end, so it is not a text file that can be read whole; save its content to a file and give that")
    } else {
        Ok(())
    }
}

/// Characters a name may not contain although they are not control characters: format
/// characters (bidirectional overrides and isolates, zero-width spaces and joiners, the BOM,
/// soft hyphen, …) and line or paragraph separators, which make a name look like another.
fn is_invisible(c: char) -> bool {
    matches!(
        c as u32,
        0x00AD | 0x0600..=0x0605 | 0x061C | 0x06DD | 0x070F | 0x0890..=0x0891 | 0x08E2 | 0x180E
            | 0x200B..=0x200F | 0x2028..=0x202E | 0x2060..=0x2064 | 0x2066..=0x206F | 0xFEFF
            | 0xFFF9..=0xFFFB | 0x110BD | 0x110CD | 0x13430..=0x1343F | 0x1BCA0..=0x1BCA3
            | 0x1D173..=0x1D17A | 0xE0001 | 0xE0020..=0xE007F
    )
}

/// A scenario name becomes a folder under `out/`: it must be one plain path component.
pub fn check_name(name: &str) -> Result<()> {
    let bad = |why: &str| {
        Err(err(format!(
            "name {name:?} {why}; the name becomes the output folder out/<name>, so use letters, digits, `-`, `_` and `.`"
        )))
    };
    if name.is_empty() || name.trim().is_empty() {
        return bad("is empty");
    }
    if name.chars().any(char::is_control) {
        return bad("contains a control character (newline, tab, …)");
    }
    if let Some(c) = name.chars().find(|c| is_invisible(*c)) {
        return bad(&format!(
            "contains the invisible character U+{:04X} (a direction override, zero-width or format character)",
            c as u32
        ));
    }
    if name.contains('/') || name.contains('\\') {
        return bad("contains a path separator");
    }
    if name.contains("..") || name == "." {
        return bad("contains `..` or is `.`");
    }
    if Path::new(name).is_absolute() || name.contains(':') {
        return bad("is an absolute path or names a drive");
    }
    if name.len() > 200 {
        return bad("is longer than 200 bytes");
    }
    Ok(())
}

/// A lower bound on N from a scenario's text (TOML or JSON), counted without parsing it:
/// every list of lists in a scenario (`points`, `velocities`) has N entries, and every flat
/// list (`angles`: N, `taus`: N(N − 1)) at most N(N − 1). Strings and comments are skipped,
/// and a `[` that does not start a value (a TOML table header) is skipped to its line's end.
pub fn agents_lower_bound(text: &str) -> usize {
    struct List {
        entries: usize,
        of_lists: bool,
        expecting: bool,
    }
    fn entry(list: Option<&mut List>) {
        if let Some(l) = list.filter(|l| l.expecting) {
            l.entries += 1;
            l.expecting = false;
        }
    }
    let b = text.as_bytes();
    let (mut stack, mut bound, mut value_next, mut k) = (Vec::<List>::new(), 0, false, 0);
    while k < b.len() {
        match b[k] {
            b'#' | b'[' if b[k] == b'#' || (!value_next && stack.is_empty()) => {
                while k < b.len() && b[k] != b'\n' {
                    k += 1;
                }
            }
            b'[' => {
                if let Some(parent) = stack.last_mut() {
                    parent.of_lists = true;
                }
                entry(stack.last_mut());
                stack.push(List { entries: 0, of_lists: false, expecting: true });
                value_next = false;
            }
            b']' => {
                if let Some(l) = stack.pop() {
                    bound = bound.max(if l.of_lists { l.entries } else { agents_of_pairs(l.entries) });
                }
            }
            b',' => {
                if let Some(l) = stack.last_mut() {
                    l.expecting = true;
                }
            }
            b'=' | b':' => value_next = true,
            b'"' | b'\'' => {
                entry(stack.last_mut());
                value_next = false;
                k = string_end(b, k);
                continue;
            }
            c if c.is_ascii_whitespace() => {}
            _ => {
                entry(stack.last_mut());
                value_next = false;
            }
        }
        k += 1;
    }
    bound
}

/// The smallest N with N(N − 1) ≥ `pairs` (0 for an empty list).
fn agents_of_pairs(pairs: usize) -> usize {
    if pairs == 0 {
        return 0;
    }
    let n = ((1.0 + (1.0 + 4.0 * pairs as f64).sqrt()) / 2.0).ceil() as usize;
    (n.saturating_sub(2)..=n + 1).find(|m| m * m.saturating_sub(1) >= pairs).unwrap_or(n)
}

/// The index just after the string that starts at `k` (`"…"` with escapes, `'…'`, or their
/// TOML triple-quoted forms); an unterminated one-line string ends at its line's end.
fn string_end(b: &[u8], k: usize) -> usize {
    let quote = b[k];
    let triple = b.get(k + 1) == Some(&quote) && b.get(k + 2) == Some(&quote);
    let mut i = k + if triple { 3 } else { 1 };
    while i < b.len() {
        match b[i] {
            b'\\' if quote == b'"' => i += 1,
            c if c == quote && (!triple || (b.get(i + 1) == Some(&quote) && b.get(i + 2) == Some(&quote))) => {
                return i + if triple { 3 } else { 1 };
            }
            b'\n' if !triple => return i,
            _ => {}
        }
        i += 1;
    }
    b.len()
}

fn default_d_max() -> f64 {
    15.0
}

fn default_every() -> usize {
    10
}

/// A scenario made concrete: the system, its delays and the output sampling.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The run's name.
    pub name: String,
    /// The closed-loop system.
    pub system: System,
    /// The delays.
    pub pattern: DelayPattern,
    /// The bounds the delay pattern must respect.
    pub bounds: DelayBounds,
    /// Write every k-th step.
    pub output_every: usize,
}

fn err(msg: impl Into<String>) -> ModelError {
    ModelError::Scenario(msg.into())
}

fn to_vecs(points: &[[f64; 2]]) -> Vec<Vec2> {
    points.iter().map(|p| Vec2::new(p[0], p[1])).collect()
}

impl FormationSpec {
    /// The formation. Errors: bad points or a circle of fewer than two agents.
    pub fn build(&self) -> Result<Formation> {
        match self {
            Self::Circle { n, radius } => Formation::circle(*n, *radius),
            Self::Points { points } => Formation::from_points(to_vecs(points)),
            Self::Twelve {} => Ok(Formation::twelve()),
        }
    }

    /// The number of agents, before anything is built.
    pub fn agents(&self) -> usize {
        match self {
            Self::Circle { n, .. } => *n,
            Self::Points { points } => points.len(),
            Self::Twelve {} => 12,
        }
    }
}

impl FramesSpec {
    /// The frames of `n` agents. Errors: a wrong count of angles.
    pub fn build(&self, n: usize) -> Result<Frames> {
        let frames = match self {
            Self::Identity {} => Frames::identity(n),
            Self::Given { angles } => Frames::given(angles.clone())?,
            Self::Seeded { seed } => Frames::seeded(n, *seed),
        };
        frames.check_len(n)?;
        Ok(frames)
    }
}

impl InitialSpec {
    /// `q_i(0)` of `n` agents. Errors: a bad `d_max`, a wrong count of points.
    pub fn build(&self, n: usize) -> Result<Vec<Vec2>> {
        match self {
            Self::Paper { seed, d_max } => paper_random(n, *d_max, *seed),
            Self::Points { points } => Ok(to_vecs(points)),
        }
    }
}

impl DelaySpec {
    /// A `replay` section: delays read from `file` (relative to the scenario file).
    pub fn replay(bounds: DelayBounds, file: &str) -> Self {
        Self { lo: bounds.lo(), hi: bounds.hi(), pattern: DelayPattern::Replay(ReplayFile { file: file.into() }) }
    }

    /// The delay bounds and pattern, with a replay file read; `base` is the scenario file's
    /// folder (for `replay`).
    pub fn build(&self, pairs: usize, base: &Path) -> Result<(DelayBounds, DelayPattern)> {
        let bounds = DelayBounds::new(self.lo, self.hi)?;
        let pattern = self.pattern.clone().map_replay(|r| {
            let text = read_capped(&base.join(&r.file), MAX_REPLAY_BYTES, "[delay] replay file")?;
            ReplayTable::from_csv(&text, pairs)
        })?;
        pattern.validate(&bounds, pairs)?;
        Ok((bounds, pattern))
    }
}

impl ScenarioFile {
    /// Parses TOML, or JSON when the text starts with `{` (after a byte-order mark, if any).
    /// A key given twice is an error in both.
    pub fn parse(text: &str) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.trim_start().starts_with('{') {
            crate::json::check_unique_keys(text).map_err(|e| err(format!("invalid JSON: {e}")))?;
            serde_json::from_str(text).map_err(|e| err(format!("invalid JSON: {e}")))
        } else {
            toml::from_str(text).map_err(|e| err(format!("invalid TOML: {e}")))
        }
    }

    /// The file as TOML (what `parse` reads back to the same value).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Refuses, before allocating anything, a run whose memory estimate is above the limit
    /// ([`crate::sim::memory_limit_mib`]) and a `dt` that does not divide `duration` (replay
    /// scenarios included: the fuzzer rounds its run lengths up to the step grid).
    fn check_size(&self) -> Result<()> {
        let s = &self.simulation;
        positive("dt", s.dt)?;
        positive("duration", s.duration)?;
        crate::sim::check_step_grid(s.duration, s.dt)?;
        let steps = (s.duration / s.dt).round();
        let n = self.formation.agents();
        let estimate = crate::sim::memory_estimate(n, steps, false, s.output_every);
        crate::sim::check_memory(
            estimate,
            &format!("a run of N = {n} agents over {} steps (duration / dt)", num(steps)),
            "make the run smaller (fewer agents, a shorter duration, a larger dt or output_every)",
        )
    }

    /// Builds the run; `base` is the folder that relative file names refer to.
    pub fn build(&self, base: &Path) -> Result<Scenario> {
        let name = self.name.clone().unwrap_or_else(|| "scenario".into());
        check_name(&name)?;
        self.check_size()?;
        let formation = self.formation.build()?;
        let n = formation.n();
        let frames = self.frames.build(n)?;
        let initial = self.initial.build(n)?;
        let (bounds, pattern) = self.delay.build(n * (n - 1), base)?;
        let c = &self.controller;
        let predictor = DelayBounds::new(c.tau_lo.unwrap_or(bounds.lo()), c.tau_hi.unwrap_or(bounds.hi()))?;
        let controller = Controller::new(c.gain, c.gamma, c.convention, predictor)?;
        let s = &self.simulation;
        let history = match (s.history, &s.velocities) {
            (HistoryKind::Rest, None) => InitialHistory::AtRest,
            (HistoryKind::Rest, Some(_)) => {
                return Err(err("[simulation] `velocities` needs history = \"constant_velocity\""))
            }
            (HistoryKind::ConstantVelocity, Some(v)) => InitialHistory::ConstantVelocity(to_vecs(v)),
            (HistoryKind::ConstantVelocity, None) => {
                return Err(err("[simulation] history = \"constant_velocity\" needs the key `velocities`"))
            }
        };
        if s.output_every == 0 {
            return Err(err("[simulation] output_every must be at least 1"));
        }
        let system = System { formation, frames, initial, controller, history, duration: s.duration, dt: s.dt };
        system.validate()?;
        Ok(Scenario { name, system, pattern, bounds, output_every: s.output_every })
    }
}

/// Reads and builds a scenario file. Before parsing, N is bounded from below by counting the
/// file's longest list ([`agents_lower_bound`]), and a scenario too large for the memory
/// limit at that N is refused at once.
pub fn load(path: &Path) -> Result<Scenario> {
    let text = read_capped(path, MAX_SCENARIO_BYTES, "scenario file")?;
    let n = agents_lower_bound(&text);
    crate::sim::check_memory(
        crate::sim::memory_estimate(n, 1.0, false, 1),
        &format!("the scenario {} lists at least N = {n} agents (counted from its longest list before parsing); a run of them", path.display()),
        "give fewer agents",
    )?;
    let file = ScenarioFile::parse(&text)?;
    file.build(path.parent().unwrap_or(Path::new(".")))
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "t"
[formation]
kind = "circle"
n = 4
radius = 6.0
[frames]
kind = "seeded"
seed = 3
[initial]
kind = "paper"
seed = 1
[controller]
gain = 5e-3
gamma = 1.0
[delay]
lo = 120.0
hi = 180.0
pattern = "random"
seed = 2
dwell = 2.0
[simulation]
duration = 10.0
dt = 0.01
"#;

    #[test]
    fn a_good_scenario_builds() {
        let s = ScenarioFile::parse(GOOD).unwrap().build(Path::new(".")).unwrap();
        assert_eq!(s.system.formation.n(), 4);
        assert_eq!(s.output_every, 10);
        let again = ScenarioFile::parse(&ScenarioFile::parse(GOOD).unwrap().to_toml()).unwrap();
        assert_eq!(again, ScenarioFile::parse(GOOD).unwrap());
    }

    #[test]
    fn json_scenarios_build_like_toml_ones() {
        let file = ScenarioFile::parse(GOOD).unwrap();
        let json = serde_json::to_string(&file).unwrap();
        assert_eq!(ScenarioFile::parse(&json).unwrap(), file);
        assert!(ScenarioFile::parse(&json.replace("\"dwell\"", "\"dwel\"")).is_err());
    }

    #[test]
    fn unknown_or_misplaced_keys_are_errors() {
        let typo = GOOD.replace("dwell = 2.0", "dwel = 2.0");
        assert!(ScenarioFile::parse(&typo).unwrap_err().to_string().contains("dwel"));
        let misplaced = GOOD.replace("dwell = 2.0", "dwell = 2.0\ntau = 150.0");
        let e = ScenarioFile::parse(&misplaced).unwrap_err();
        assert!(e.to_string().contains("`tau`"), "{e}");
        let stray = GOOD.replace("kind = \"circle\"\nn = 4\nradius = 6.0", "kind = \"twelve\"\nn = 4");
        let e = ScenarioFile::parse(&stray).unwrap_err();
        assert!(e.to_string().contains("`n`"), "{e}");
        let missing = GOOD.replace("dwell = 2.0", "");
        let e = ScenarioFile::parse(&missing).unwrap_err();
        assert!(e.to_string().contains("`dwell`"), "{e}");
    }

    #[test]
    fn bad_values_are_errors() {
        for (from, to) in [
            ("n = 4", "n = 1"),
            ("lo = 120.0", "lo = 200.0"),
            ("dt = 0.01", "dt = 0.0"),
            ("gain = 5e-3", "gain = nan"),
            ("gamma = 1.0", "gamma = -1.0"),
        ] {
            let text = GOOD.replace(from, to);
            assert!(ScenarioFile::parse(&text).and_then(|f| f.build(Path::new("."))).is_err(), "{to} accepted");
        }
    }

    #[test]
    fn two_d_vectors_with_extra_elements_are_rejected_in_toml_as_in_json() {
        let text = GOOD.replace(
            "kind = \"circle\"\nn = 4\nradius = 6.0",
            "kind = \"points\"\npoints = [[0.0, 0.0, 9.0], [1.0, 0.0], [0.0, 1.0]]",
        );
        let e = ScenarioFile::parse(&text).unwrap_err().to_string();
        assert!(e.contains("expected exactly 2"), "{e}");
        let good = GOOD.replace(
            "kind = \"circle\"\nn = 4\nradius = 6.0",
            "kind = \"points\"\npoints = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]",
        );
        let mut json: serde_json::Value = serde_json::to_value(ScenarioFile::parse(&good).unwrap()).unwrap();
        json["formation"]["points"][0] = serde_json::json!([0.0, 0.0, 9.0]);
        assert!(ScenarioFile::parse(&json.to_string()).is_err());
        json["formation"]["points"][0] = serde_json::json!([0.0]);
        assert!(ScenarioFile::parse(&json.to_string()).is_err());
    }

    #[test]
    fn names_that_are_not_one_plain_folder_name_are_rejected() {
        for bad in ["/abs/path", "../../x", "a/b", "a\\b", "..", ".", "", "two\nlines", "tab\there", "C:x"] {
            let text = GOOD.replace("name = \"t\"", &format!("name = {bad:?}"));
            let e = ScenarioFile::parse(&text).unwrap().build(Path::new(".")).unwrap_err().to_string();
            assert!(e.contains("name"), "{bad:?}: {e}");
        }
        for good in ["example2-k0.4e-3-gamma0", "example1-n4-gamma0-constant-152s", "a_b.c"] {
            check_name(good).unwrap();
        }
    }

    #[test]
    fn dt_must_divide_duration() {
        for (duration, ok) in [("10.0", true), ("10.005", false), ("10.0000001", false), ("0.005", false)] {
            let text = GOOD.replace("duration = 10.0", &format!("duration = {duration}"));
            let r = ScenarioFile::parse(&text).unwrap().build(Path::new("."));
            assert_eq!(r.is_ok(), ok, "{duration}: {r:?}");
            if !ok {
                assert!(r.unwrap_err().to_string().contains("does not divide"));
            }
        }
        crate::sim::check_step_grid(600.0, 0.2).unwrap();
        crate::sim::check_step_grid(0.3, 0.1).unwrap();
    }

    #[test]
    fn runs_above_the_memory_limit_are_refused_before_allocating() {
        for (from, to) in [("duration = 10.0", "duration = 1e6"), ("n = 4", "n = 20000")] {
            let text = GOOD.replace(from, to);
            let e = ScenarioFile::parse(&text).unwrap().build(Path::new(".")).unwrap_err().to_string();
            assert!(e.contains("MiB") && e.contains(crate::sim::MEMORY_LIMIT_ENV), "{to}: {e}");
        }
    }

    #[cfg(unix)]
    #[test]
    fn endless_or_binary_files_are_refused_at_once() {
        let e = load(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        let binary = std::env::temp_dir().join(format!("pfc-nul-{}", std::process::id()));
        std::fs::write(&binary, b"name = \"x\"\0").unwrap();
        let e = read_capped(&binary, 100, "x").unwrap_err().to_string();
        assert!(e.contains("NUL"), "{e}");
        std::fs::remove_file(&binary).unwrap();
    }

    #[test]
    fn the_agents_of_a_scenario_are_bounded_from_its_longest_list_without_parsing_it() {
        assert_eq!(agents_lower_bound(GOOD), 0, "a circle lists no points");
        let points = GOOD.replace(
            "kind = \"circle\"\nn = 4\nradius = 6.0",
            "kind = \"points\" # [not, a, list]\npoints = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [\n  1.0, 1.0], # ]\n]",
        );
        assert_eq!(agents_lower_bound(&points), 4);
        let file = ScenarioFile::parse(&points).unwrap();
        let json = serde_json::to_string(&file).unwrap();
        assert_eq!(agents_lower_bound(&json), 4, "{json}");
        let taus = GOOD.replace(
            "pattern = \"random\"\nseed = 2\ndwell = 2.0",
            "pattern = \"per_pair\"\ntaus = [1, 2, 3, 4, 5, 6, 7]",
        );
        assert_eq!(agents_lower_bound(&taus), 4, "7 pairs need N(N - 1) >= 7");
        assert_eq!(agents_lower_bound("description = \"[[1,2],[3,4],[5,6]]\"\n"), 0, "strings are skipped");
    }
}
