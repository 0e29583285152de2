//! `trackprep check`: a track design against a standard's limits (a
//! [`profile::Profile`]) at a speed, with the first seed paper's joint
//! discontinuities beside them.
//!
//! Every quantity is computed from the built track, not from the table's
//! labels. With B the cant base, g gravity, v the speed [m/s], C_H the
//! horizontal curvature and e the cant (both signed, > 0 to the left):
//! - equilibrium cant e_eq = B·v²·C_H/g (the linear form the standards use:
//!   11.8·V²/R mm for B = 1.5 m, V in km/h, R in m);
//! - σ = sign(C_H) (sign(e) on a tangent): the curve's sense;
//! - cant deficiency I = σ(e_eq(v) − e), cant excess E = σ(e − e_eq(v_min));
//! - cant gradient |de/du|, rate of change of cant |de/du|·v, rate of change
//!   of cant deficiency |B v² C_H'/g − de/du|·v (u the station, v constant
//!   within a speed range);
//! - at joints: |ΔI| where C_H or e jumps;
//! - FRA: unbalance E_u = 0.0007·D·V² − E_a (D degrees of curve per 100 ft
//!   of arc, V mph, E inches), elevation |e|, runoff |e(u + w) − e(u)|.

pub mod plot;
pub mod profile;
pub mod render;
pub mod speed;
mod surface;

use crate::geometry::{Segment, Track};
use crate::irregularities::Series;
use profile::{Level, Profile, Quantity, Rule};
use speed::SpeedProfile;

/// What a check needs besides the track and the profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The line speed.
    pub speed: SpeedProfile,
    /// The lowest speed [m/s], for cant excess.
    pub min_speed: Option<f64>,
    /// Which limits fail the check: maximum ones only, or recommended ones too.
    pub fail_level: Level,
}

/// A station range where a rule is broken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// First station [m].
    pub s_start: f64,
    /// Last station [m].
    pub s_end: f64,
    /// The worst value in the range [SI].
    pub value: f64,
    /// Where the worst value is [m].
    pub at: f64,
}

/// The worst value of a rule's quantity over the track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    /// The value [SI].
    pub value: f64,
    /// Its station [m].
    pub at: f64,
    /// The stretch over which the quantity keeps that value (the worst
    /// samples one after another): first and last station [m].
    pub range: (f64, f64),
}

/// One rule checked.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleResult {
    /// The rule.
    pub rule: Rule,
    /// Why it was not checked, where it was not (no speed in its band, no `--min-speed`).
    pub skipped: Option<Skipped>,
    /// The worst value where it applies.
    pub worst: Option<Worst>,
    /// Every range that breaks it.
    pub violations: Vec<Violation>,
    /// Whether it fails the check (broken, and of a failing level).
    pub fails: bool,
}

impl RuleResult {
    /// limit − worst for an upper bound, worst − limit for a lower one [SI].
    pub fn margin(&self) -> Option<f64> {
        self.worst.map(|w| {
            if self.rule.is_min {
                w.value - self.rule.limit
            } else {
                self.rule.limit - w.value
            }
        })
    }
}

/// Why a rule was not checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// The kind of reason, as the summary counts them.
    pub kind: SkipKind,
    /// The reason in words: `no speed in 200 < V ≤ 230 km/h`.
    pub why: String,
}

/// The kinds of reason a rule was not checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum SkipKind {
    /// No speed checked lies in the rule's speed band.
    NoSpeedInBand,
    /// A cant excess rule without `--min-speed`.
    NeedsMinSpeed,
    /// A rule on the irregularities without `--irregularities`.
    NeedsIrregularities,
    /// Nothing of what the rule bounds on this track (no curve, no transition, no joint where the deficiency jumps).
    NothingToCheck,
}

impl SkipKind {
    /// How the summary line names the kind, after its count `n`.
    pub fn summary(self, n: usize) -> &'static str {
        match (self, n) {
            (SkipKind::NoSpeedInBand, 1) => "with no speed in its band",
            (SkipKind::NoSpeedInBand, _) => "with no speed in their band",
            (SkipKind::NeedsMinSpeed, 1) => "needs --min-speed",
            (SkipKind::NeedsMinSpeed, _) => "need --min-speed",
            (SkipKind::NeedsIrregularities, 1) => "needs --irregularities",
            (SkipKind::NeedsIrregularities, _) => "need --irregularities",
            (SkipKind::NothingToCheck, _) => "with nothing to check on this track",
        }
    }

    /// The kind's name in JSON.
    pub fn name(self) -> &'static str {
        match self {
            SkipKind::NoSpeedInBand => "no_speed_in_band",
            SkipKind::NeedsMinSpeed => "needs_min_speed",
            SkipKind::NeedsIrregularities => "needs_irregularities",
            SkipKind::NothingToCheck => "nothing_to_check",
        }
    }
}

/// An informative line of the report: a quantity the seed paper puts beside the limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Informative {
    /// The quantity.
    pub quantity: Quantity,
    /// The largest value (the smallest balance speed) and where.
    pub worst: Option<Worst>,
}

/// The result of a check.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The profile checked against.
    pub profile: Profile,
    /// Which levels fail.
    pub fail_level: Level,
    /// One result per rule, in profile order.
    pub results: Vec<RuleResult>,
    /// Joint quantities no rule bounds, for information.
    pub informative: Vec<Informative>,
    /// Remarks on the inputs (a cant base other than the profile's, …).
    pub remarks: Vec<String>,
    /// First and last station [m].
    pub stations: (f64, f64),
    /// Highest speed checked at [m/s].
    pub max_speed: f64,
}

impl Outcome {
    /// Whether a rule of a failing level is broken.
    pub fn failed(&self) -> bool {
        self.results.iter().any(|r| r.fails)
    }
}

/// Largest station step between samples inside a segment [m].
const STEP: f64 = 1.0;
/// Fewest samples per segment interval count.
const MIN_INTERVALS: usize = 4;
/// The number of sample intervals of a segment `length` long.
fn intervals(length: f64) -> usize {
    ((length / STEP).ceil() as usize).max(MIN_INTERVALS)
}

/// Relative slack on a limit: a value equal to it up to rounding holds.
const SLACK: f64 = 1e-9;

/// The track's values at one point, from one side.
#[derive(Debug, Clone, Copy)]
struct Point {
    station: f64,
    c_h: f64,
    c_h_rate: f64,
    e: f64,
    e_rate: f64,
    v: f64,
}

struct Context<'a> {
    track: &'a Track,
    b: f64,
    g: f64,
    min_speed: Option<f64>,
}

impl<'a> Context<'a> {
    fn new(track: &'a Track, min_speed: Option<f64>) -> Self {
        let settings = track.settings();
        Context {
            track,
            b: settings.cant_base,
            g: settings.gravity,
            min_speed,
        }
    }

    /// The curve's sense at a point: σ = sign(C_H), sign(e) on a tangent.
    fn sense(p: &Point) -> f64 {
        if p.c_h != 0.0 {
            p.c_h.signum()
        } else if p.e != 0.0 {
            p.e.signum()
        } else {
            1.0
        }
    }

    fn equilibrium(&self, v: f64, c_h: f64) -> f64 {
        self.b * v * v * c_h / self.g
    }

    fn deficiency(&self, p: &Point) -> f64 {
        Self::sense(p) * (self.equilibrium(p.v, p.c_h) - p.e)
    }

    /// The value of an along-track quantity at `p`; `None` where it does not apply.
    fn value(&self, q: Quantity, p: &Point, window: Option<f64>) -> Option<f64> {
        Some(match q {
            Quantity::Cant | Quantity::Elevation => p.e.abs(),
            Quantity::CantDeficiency => self.deficiency(p),
            Quantity::CantExcess => {
                let v = self.min_speed?;
                Self::sense(p) * (p.e - self.equilibrium(v, p.c_h))
            }
            Quantity::CantGradient => p.e_rate.abs(),
            Quantity::CantRate => p.e_rate.abs() * p.v,
            Quantity::CantDeficiencyRate => {
                (self.b * p.v * p.v * p.c_h_rate / self.g - p.e_rate).abs() * p.v
            }
            Quantity::Radius => {
                if p.c_h == 0.0 {
                    return None;
                }
                1.0 / p.c_h.abs()
            }
            Quantity::Unbalance => {
                let mph = p.v / 0.44704;
                // Degree of curve per 100 ft of arc.
                let degrees = (100.0 * 0.3048 * p.c_h.abs()).to_degrees();
                let actual = Self::sense(p) * p.e / 0.0254;
                (0.0007 * degrees * mph * mph - actual) * 0.0254
            }
            Quantity::Runoff => {
                let w = window?;
                let (_, last) = self.track.stations();
                if p.station + w > last + 1e-9 {
                    return None;
                }
                (cant_at(self.track, p.station + w) - p.e).abs()
            }
            Quantity::Speed => p.v,
            Quantity::CantDeficiencyChange
            | Quantity::TransitionLength
            | Quantity::FrenetBankJump
            | Quantity::TorsionJump
            | Quantity::BalanceSpeed
            | Quantity::RailKink => return None,
            _ => return None,
        })
    }
}

/// An along-track quantity over the track [SI], in runs of (station,
/// value) where it is defined, sampled as [`check`] samples it (the
/// runoff with `window`).
pub fn series(
    track: &Track,
    options: &Options,
    quantity: Quantity,
    window: Option<f64>,
) -> Vec<Vec<(f64, f64)>> {
    let ctx = Context::new(track, options.min_speed);
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    for seg in track.segments() {
        let length = seg.length();
        let n = intervals(length);
        for j in 0..=n {
            let t = length * j as f64 / n as f64;
            let station = seg.station_at(t);
            let v = options.speed.at(station, j < n);
            match ctx.value(quantity, &point(seg, t, v), window) {
                Some(value) => run.push((station, value)),
                None if !run.is_empty() => runs.push(std::mem::take(&mut run)),
                None => {}
            }
        }
        // A break at each joint, so a jump shows as one.
        if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    runs
}

/// The cant at `station`, from the segment that starts there.
fn cant_at(track: &Track, station: f64) -> f64 {
    let seg = track.segment_at(station);
    seg.cant_at((station - seg.station_start).clamp(0.0, seg.length()))
}

fn point(seg: &Segment, t: f64, v: f64) -> Point {
    Point {
        station: seg.station_at(t),
        c_h: seg.c_h_at(t),
        c_h_rate: seg.c_h_rate_at(t),
        e: seg.cant_at(t),
        e_rate: seg.cant_rate_at(t),
        v,
    }
}

/// Where a quantity is evaluated.
fn is_along_track(q: Quantity) -> bool {
    !q.is_surface()
        && !matches!(
            q,
            Quantity::CantDeficiencyChange
                | Quantity::TransitionLength
                | Quantity::FrenetBankJump
                | Quantity::TorsionJump
                | Quantity::BalanceSpeed
                | Quantity::RailKink
        )
}

/// Whether `rule` applies where the line speed is `v`: a cant excess rule's
/// band is that of the slow trains it is about (`min_speed`).
fn applies(rule: &Rule, v: f64, min_speed: Option<f64>) -> bool {
    match (rule.quantity, min_speed) {
        (Quantity::CantExcess, Some(slow)) => rule.applies_at(slow),
        _ => rule.applies_at(v),
    }
}

/// Whether `value` breaks `rule`.
fn breaks(rule: &Rule, value: f64) -> bool {
    let slack = SLACK * rule.limit.abs() + 1e-15;
    if rule.is_min {
        value < rule.limit - slack
    } else {
        value > rule.limit + slack
    }
}

/// Whether `a` is worse than `b` for `rule`.
fn worse(rule: &Rule, a: f64, b: f64) -> bool {
    if rule.is_min {
        a < b
    } else {
        a > b
    }
}

/// A rule's state while the samples go by.
struct Tracker {
    worst: Option<Worst>,
    violations: Vec<Violation>,
    open: Option<Violation>,
    applied: bool,
    /// Station of the sample seen last.
    last: f64,
}

impl Tracker {
    fn new() -> Self {
        Tracker {
            worst: None,
            violations: Vec::new(),
            open: None,
            applied: false,
            last: f64::NAN,
        }
    }

    /// A value of the rule's quantity at `at`, over `range` (a sample's
    /// station, a joint's, or a transition's stations).
    fn see(&mut self, rule: &Rule, value: f64, at: f64, range: (f64, f64)) {
        self.applied = true;
        match self.worst.as_mut() {
            Some(w) if !worse(rule, value, w.value) => {
                // The worst value held on from the sample before: its stretch grows.
                let same = (value - w.value).abs() <= SLACK * w.value.abs().max(1e-12);
                if same && w.range.1 == self.last {
                    w.range.1 = range.1;
                }
            }
            _ => self.worst = Some(Worst { value, at, range }),
        }
        self.last = range.1;
    }

    fn close(&mut self, end: f64) {
        if let Some(mut v) = self.open.take() {
            v.s_end = v.s_end.max(end);
            self.violations.push(v);
        }
    }
}

/// Checks `track` against `profile` with `options`.
///
/// ```
/// use trackprep::check::{check, profile, speed::SpeedProfile, Options};
///
/// # fn main() -> Result<(), trackprep::Error> {
/// let path = "data/check/line_160.toml".as_ref();
/// let input = trackprep::input::read_track(path, &Default::default())?;
/// let en13803 = profile::load("en13803")?;
/// let at = |kmh: f64| Options {
///     speed: SpeedProfile::constant(kmh / 3.6),
///     min_speed: None,
///     fail_level: profile::Level::Maximum,
/// };
/// // Designed for 160 km/h: it meets the limits there, not at 200 km/h.
/// assert!(!check(&input.track(), &en13803, &at(160.0)).failed());
/// let outcome = check(&input.track(), &en13803, &at(200.0));
/// assert!(outcome.failed());
/// let broken: Vec<_> = outcome.results.iter().filter(|r| r.fails).collect();
/// assert!(!broken.is_empty() && broken.iter().all(|r| !r.violations.is_empty()));
/// # Ok(()) }
/// ```
pub fn check(track: &Track, profile: &Profile, options: &Options) -> Outcome {
    check_with(track, profile, options, None)
}

/// Checks `track` with the irregularities `series` against `profile`: as
/// [`check`], and the surface rules (warp, twist, deviations, standard
/// deviations) on the design plus the irregularities.
pub fn check_with(
    track: &Track,
    profile: &Profile,
    options: &Options,
    series: Option<&Series>,
) -> Outcome {
    let ctx = Context::new(track, options.min_speed);
    let rules = &profile.rules;
    let mut trackers: Vec<Tracker> = rules.iter().map(|_| Tracker::new()).collect();
    let speed = &options.speed;
    // Along the track: every segment sampled at most STEP apart, at its ends
    // (its own limits) and at every speed change, a chunk of samples at a
    // time, so that memory does not grow with a segment's length.
    let mut chunk: Vec<(f64, f64)> = Vec::with_capacity(SAMPLE_CHUNK + 1);
    for seg in track.segments() {
        let mut samples = Samples::new(seg, speed);
        let mut scans: Vec<Scan> = rules.iter().map(|_| Scan::default()).collect();
        while samples.next_chunk(&mut chunk) {
            for (k, rule) in rules.iter().enumerate() {
                if is_along_track(rule.quantity) {
                    scan(&ctx, rule, seg, &chunk, &mut scans[k], &mut trackers[k]);
                }
            }
        }
        for (k, rule) in rules.iter().enumerate() {
            if is_along_track(rule.quantity) {
                refine_extremes(&ctx, rule, seg, &scans[k].peaks, &mut trackers[k]);
            }
        }
    }
    for tracker in &mut trackers {
        tracker.close(f64::NEG_INFINITY);
    }
    for (tracker, rule) in trackers.iter_mut().zip(rules) {
        merge(rule, &mut tracker.violations);
    }
    // Runoff windows end w after the station they start at.
    for (k, rule) in rules.iter().enumerate() {
        if let (Quantity::Runoff, Some(w)) = (rule.quantity, rule.window) {
            for v in &mut trackers[k].violations {
                v.s_end += w;
            }
        }
    }
    joint_rules(track, &ctx, rules, speed, &mut trackers);
    transition_rules(track, rules, speed, &mut trackers);
    surface::rules(track, series, rules, speed, &mut trackers);
    let results = rules
        .iter()
        .zip(trackers)
        .map(|(rule, t)| {
            let skip = |kind, why: String| Some(Skipped { kind, why });
            let skipped = if t.applied {
                None
            } else if rule.quantity == Quantity::CantExcess && options.min_speed.is_none() {
                skip(SkipKind::NeedsMinSpeed, "needs --min-speed".to_string())
            } else if rule.quantity.needs_irregularities() && series.is_none() {
                skip(
                    SkipKind::NeedsIrregularities,
                    "needs --irregularities".to_string(),
                )
            } else if (rule.speed_above.is_some() || rule.speed_up_to.is_some())
                && !speed
                    .ranges
                    .iter()
                    .any(|r| applies(rule, r.2, options.min_speed))
            {
                skip(
                    SkipKind::NoSpeedInBand,
                    format!("no speed in {}", rule.band()),
                )
            } else {
                let why = match rule.quantity {
                    Quantity::CantDeficiencyChange => {
                        "no joint where the curvature or the cant jumps"
                    }
                    Quantity::TransitionLength => "no transition",
                    Quantity::Radius => "no curve",
                    _ if rule.on == Some(profile::Alignment::Tangent) => "no tangent track",
                    _ if rule.on == Some(profile::Alignment::Curve) => "no curved track",
                    _ => "nowhere on this track",
                };
                skip(SkipKind::NothingToCheck, why.to_string())
            };
            let fails = !t.violations.is_empty() && rule.level >= options.fail_level;
            RuleResult {
                rule: rule.clone(),
                skipped,
                worst: t.worst,
                violations: t.violations,
                fails,
            }
        })
        .collect();
    let informative = informative(track, rules);
    let mut remarks = Vec::new();
    if let Some(b) = profile.cant_base {
        if (b - ctx.b).abs() > 1e-9 {
            remarks.push(format!(
                "the profile's cant limits are for a cant base of {} m; this track's is {} m (--cant-base)",
                crate::number::format_f64(b),
                crate::number::format_f64(ctx.b)
            ));
        }
    }
    Outcome {
        profile: profile.clone(),
        fail_level: options.fail_level,
        results,
        informative,
        remarks,
        stations: track.stations(),
        max_speed: speed.max(),
    }
}

/// Samples a chunk of the along-track scan holds at most.
const SAMPLE_CHUNK: usize = 4096;

/// The samples of a segment, (t, speed), in order, a chunk at a time: the
/// grid of [`intervals`] and each speed change at its own station exactly
/// (a change on a grid point is one sample point, keeping its exact
/// station), a change inside the segment twice, with the speed before and
/// after it.
struct Samples<'a> {
    seg: &'a Segment,
    speed: &'a SpeedProfile,
    /// Grid intervals, and the next grid point.
    n: usize,
    j: usize,
    /// The speed changes inside the segment, and the next one.
    breaks: Vec<f64>,
    b: usize,
    /// The last point, which a change close to it may still replace.
    pending: Option<(f64, f64)>,
    close_t: f64,
}

impl<'a> Samples<'a> {
    fn new(seg: &'a Segment, speed: &'a SpeedProfile) -> Self {
        let length = seg.length();
        Samples {
            seg,
            speed,
            n: intervals(length),
            j: 0,
            breaks: speed.breaks_within(seg.station_start, seg.station_end),
            b: 0,
            pending: None,
            close_t: 1e-12 * (1.0 + length),
        }
    }

    /// The next (t, station) of the grid and the changes merged in t (a grid
    /// point before a change at the same t).
    fn next_point(&mut self) -> Option<(f64, f64)> {
        let length = self.seg.length();
        let grid = (self.j <= self.n).then(|| length * self.j as f64 / self.n as f64);
        let change = self
            .breaks
            .get(self.b)
            .map(|&b| (b - self.seg.station_start, b));
        match (grid, change) {
            (Some(t), Some((tb, _))) if t.total_cmp(&tb).is_le() => {
                self.j += 1;
                Some((t, self.seg.station_at(t)))
            }
            (_, Some(c)) => {
                self.b += 1;
                Some(c)
            }
            (Some(t), None) => {
                self.j += 1;
                Some((t, self.seg.station_at(t)))
            }
            (None, None) => None,
        }
    }

    /// The next sample point, once no later point can replace it.
    fn next_final(&mut self) -> Option<(f64, f64)> {
        loop {
            let Some((t, station)) = self.next_point() else {
                return self.pending.take();
            };
            match self.pending {
                Some(last) if (t - last.0).abs() <= self.close_t => {
                    if self.speed.at(station, false) != self.speed.at(station, true) {
                        self.pending = Some((t, station));
                    }
                }
                _ => {
                    if let Some(done) = self.pending.replace((t, station)) {
                        return Some(done);
                    }
                }
            }
        }
    }

    /// The next chunk of samples in `out` (cleared first); false when none is left.
    fn next_chunk(&mut self, out: &mut Vec<(f64, f64)>) -> bool {
        out.clear();
        let length = self.seg.length();
        while out.len() < SAMPLE_CHUNK {
            let Some((t, station)) = self.next_final() else {
                break;
            };
            let before = self.speed.at(station, false);
            let after = self.speed.at(station, true);
            if t > 0.0 && t < length && before != after {
                out.push((t, before));
                out.push((t, after));
            } else {
                out.push((t, if t >= length { before } else { after }));
            }
        }
        !out.is_empty()
    }
}

/// A rule's scan of one segment's samples, carried from chunk to chunk.
#[derive(Default)]
struct Scan {
    /// (t, speed, broken) of the sample before.
    previous: Option<(f64, f64, bool)>,
    /// The last two samples and their values, for the peaks across chunks.
    tail: Vec<((f64, f64), Option<f64>)>,
    /// Three consecutive samples whose middle one is worse than both
    /// neighbours, and their values: where [`refine_extremes`] searches.
    peaks: Vec<Peak>,
}

/// Three samples (t, speed) and their values, the middle one a peak.
type Peak = ([(f64, f64); 3], [f64; 3]);

/// The samples of `chunk`, in order, seen by `rule`'s `tracker`: its
/// worst value and the stretches that break it (the ends bisected between
/// samples); the peaks kept in `scan` for [`refine_extremes`].
fn scan(
    ctx: &Context,
    rule: &Rule,
    seg: &Segment,
    chunk: &[(f64, f64)],
    scan: &mut Scan,
    tracker: &mut Tracker,
) {
    let sign = if rule.is_min { -1.0 } else { 1.0 };
    for &(t, v) in chunk {
        let p = point(seg, t, v);
        let value = if applies(rule, v, ctx.min_speed) {
            ctx.value(rule.quantity, &p, rule.window)
        } else {
            None
        };
        if let [a, b] = scan.tail[..] {
            if let Some(peak) = peak(sign, [a, b, ((t, v), value)]) {
                scan.peaks.push(peak);
            }
            scan.tail.remove(0);
        }
        scan.tail.push(((t, v), value));
        let previous = scan.previous;
        let Some(value) = value else {
            // A gap: the worst value's stretch does not run across it.
            tracker.last = f64::NAN;
            if tracker.open.is_some() {
                tracker.close(previous.map_or(p.station, |(pt, _, _)| seg.station_at(pt)));
            }
            scan.previous = Some((t, v, false));
            continue;
        };
        tracker.see(rule, value, p.station, (p.station, p.station));
        let bad = breaks(rule, value);
        let at_value = |tt: f64| {
            ctx.value(rule.quantity, &point(seg, tt, v), rule.window)
                .is_some_and(|x| breaks(rule, x))
        };
        match (bad, previous) {
            (true, prev) => {
                if tracker.open.is_none() {
                    // Where it starts: bisected between the last good sample and this one.
                    let start = match prev {
                        Some((pt, pv, false)) if pv == v && pt < t => {
                            seg.station_at(bisect(pt, t, &at_value, false))
                        }
                        _ => p.station,
                    };
                    tracker.open = Some(Violation {
                        s_start: start,
                        s_end: p.station,
                        value,
                        at: p.station,
                    });
                }
                let open = tracker.open.as_mut().expect("opened above");
                open.s_end = p.station;
                if worse(rule, value, open.value) {
                    open.value = value;
                    open.at = p.station;
                }
            }
            (false, Some((pt, pv, true))) => {
                let end = if pv == v && pt < t {
                    seg.station_at(bisect(pt, t, &at_value, true))
                } else {
                    seg.station_at(pt)
                };
                tracker.close(end);
            }
            // Broken up to the joint before, not after it.
            (false, _) => tracker.close(p.station),
        }
        scan.previous = Some((t, v, bad));
    }
}

/// The window of three samples as a [`Peak`], if its middle value is worse
/// than both neighbours' at one speed (`sign` · value larger), not a flat
/// stretch with rounding noise.
fn peak(sign: f64, w: [((f64, f64), Option<f64>); 3]) -> Option<Peak> {
    let [((t0, v0), y0), ((t1, v1), y1), ((t2, v2), y2)] = w;
    if v0 != v1 || v1 != v2 || !(t0 < t1 && t1 < t2) {
        return None;
    }
    let (y0, y1, y2) = (y0?, y1?, y2?);
    let (d0, d2) = (sign * (y1 - y0), sign * (y1 - y2));
    let noise = 1e-12 * y1.abs() + 1e-300;
    if d0 < -noise || d2 < -noise || d0.max(d2) <= noise {
        return None;
    }
    Some(([(t0, v0), (t1, v1), (t2, v2)], [y0, y1, y2]))
}

/// The worst values between samples: where a sample is worse than both its
/// neighbours (at one speed, the `peaks` of the scan), the extreme between
/// them is found by golden-section search; it updates the worst value, the
/// violation it lies in, or makes a new one where the samples on either
/// side hold.
fn refine_extremes(
    ctx: &Context,
    rule: &Rule,
    seg: &Segment,
    peaks: &[Peak],
    tracker: &mut Tracker,
) {
    let value = |t: f64, v: f64| ctx.value(rule.quantity, &point(seg, t, v), rule.window);
    // Worse is larger for an upper bound: search for the maximum of `sign · value`.
    let sign = if rule.is_min { -1.0 } else { 1.0 };
    for &([(t0, _), (_, v1), (t2, _)], [_, y1, _]) in peaks {
        // The extreme on [t0, t2], by golden-section search.
        let (t_star, _) = crate::geometry::quadrature::golden_section_min(
            |t| value(t, v1).map_or(f64::INFINITY, |y| -sign * y),
            t0,
            t2,
            60,
            0.0,
        );
        let Some(y_star) = value(t_star, v1) else {
            continue;
        };
        if sign * y_star <= sign * y1 {
            continue;
        }
        let station = seg.station_at(t_star);
        if tracker
            .worst
            .is_none_or(|wst| worse(rule, y_star, wst.value))
        {
            tracker.worst = Some(Worst {
                value: y_star,
                at: station,
                range: (station, station),
            });
        }
        if !breaks(rule, y_star) {
            continue;
        }
        let containing = tracker
            .violations
            .iter_mut()
            .chain(tracker.open.as_mut())
            .find(|v| v.s_start <= station && station <= v.s_end);
        match containing {
            Some(v) => {
                if worse(rule, y_star, v.value) {
                    v.value = y_star;
                    v.at = station;
                }
            }
            None => {
                let bad = |t: f64| value(t, v1).is_some_and(|x| breaks(rule, x));
                let start = seg.station_at(bisect(t0, t_star, &bad, false));
                let end = seg.station_at(bisect(t_star, t2, &bad, true));
                tracker.violations.push(Violation {
                    s_start: start,
                    s_end: end,
                    value: y_star,
                    at: station,
                });
            }
        }
    }
}

/// Sorts violations and joins those that overlap or touch.
fn merge(rule: &Rule, violations: &mut Vec<Violation>) {
    violations.sort_by(|a, b| a.s_start.total_cmp(&b.s_start));
    let mut out: Vec<Violation> = Vec::with_capacity(violations.len());
    for v in violations.drain(..) {
        match out.last_mut() {
            Some(last)
                if v.s_start <= last.s_end
                    && last.s_start != last.s_end
                    && v.s_start != v.s_end =>
            {
                if worse(rule, v.value, last.value) {
                    last.value = v.value;
                    last.at = v.at;
                }
                last.s_end = last.s_end.max(v.s_end);
            }
            _ => out.push(v),
        }
    }
    *violations = out;
}

/// The t in [a, b] where `bad` changes, by bisection: `bad(a)` is `from_bad`.
fn bisect(mut a: f64, mut b: f64, bad: &dyn Fn(f64) -> bool, from_bad: bool) -> f64 {
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if bad(m) == from_bad {
            a = m;
        } else {
            b = m;
        }
    }
    if from_bad {
        a
    } else {
        b
    }
}

/// The rules evaluated at joints: the abrupt change of cant deficiency,
/// and the Frenet bank and torsion jumps and balance speeds where a profile bounds them.
fn joint_rules(
    track: &Track,
    ctx: &Context,
    rules: &[Rule],
    speed: &SpeedProfile,
    trackers: &mut [Tracker],
) {
    let segments = track.segments();
    for joint in crate::report::joints_of(track) {
        let left_seg = &segments[joint.index - 1];
        let right_seg = &segments[joint.index];
        let station = right_seg.station_start;
        let (v_left, v_right) = (speed.at(station, false), speed.at(station, true));
        let v = v_left.max(v_right);
        let left = point(left_seg, left_seg.length(), v_left);
        let right = point(right_seg, 0.0, v_right);
        let range = (station, station);
        for (k, rule) in rules.iter().enumerate() {
            if !rule.applies_at(v) {
                continue;
            }
            let value = match rule.quantity {
                Quantity::CantDeficiencyChange => {
                    if left.c_h == right.c_h && left.e == right.e {
                        continue;
                    }
                    (ctx.deficiency(&right) - ctx.deficiency(&left)).abs()
                }
                Quantity::FrenetBankJump => (joint.right.phi_frenet - joint.left.phi_frenet).abs(),
                Quantity::TorsionJump => (joint.right.tau_frenet - joint.left.tau_frenet).abs(),
                Quantity::RailKink => {
                    let canting = crate::rails::Canting::of(track);
                    match crate::rails::rail_joint(track, joint.index, &canting) {
                        Some(j) => j.worst_kink().0,
                        None => continue,
                    }
                }
                Quantity::BalanceSpeed => {
                    let sides = [
                        joint.left.balance_speed_track,
                        joint.right.balance_speed_track,
                    ];
                    match sides
                        .iter()
                        .flatten()
                        .filter(|v| **v > 0.0)
                        .copied()
                        .reduce(f64::min)
                    {
                        Some(v) => v,
                        None => continue,
                    }
                }
                _ => continue,
            };
            let t = &mut trackers[k];
            t.see(rule, value, station, range);
            if breaks(rule, value) {
                t.violations.push(Violation {
                    s_start: station,
                    s_end: station,
                    value,
                    at: station,
                });
            }
        }
    }
}

/// Transitions: each horizontal element whose curvature changes (the
/// spiral segments of one element, which other layouts' breakpoints may
/// split), with its stations.
pub fn transitions(track: &Track) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<(f64, f64)> = None;
    for seg in track.segments() {
        let spiral = seg.kind == crate::geometry::SegmentKind::Spiral;
        if seg.changed.horizontal {
            out.extend(open.take());
        }
        match (spiral, open.as_mut()) {
            (true, Some(run)) => run.1 = seg.station_end,
            (true, None) => open = Some((seg.station_start, seg.station_end)),
            (false, _) => out.extend(open.take()),
        }
    }
    out.extend(open);
    out
}

/// The highest speed over stations [a, b].
fn max_speed_over(speed: &SpeedProfile, a: f64, b: f64) -> f64 {
    speed
        .ranges
        .iter()
        .filter(|r| r.0 < b && r.1 > a)
        .map(|r| r.2)
        .fold(speed.at(a, true), f64::max)
}

fn transition_rules(track: &Track, rules: &[Rule], speed: &SpeedProfile, trackers: &mut [Tracker]) {
    for (a, b) in transitions(track) {
        let v = max_speed_over(speed, a, b);
        for (k, rule) in rules.iter().enumerate() {
            if rule.quantity != Quantity::TransitionLength || !rule.applies_at(v) {
                continue;
            }
            let length = b - a;
            let t = &mut trackers[k];
            t.see(rule, length, a, (a, b));
            if breaks(rule, length) {
                t.violations.push(Violation {
                    s_start: a,
                    s_end: b,
                    value: length,
                    at: a,
                });
            }
        }
    }
}

/// The joint quantities of the seed paper no rule bounds: the largest
/// Frenet bank and torsion jumps, the lowest balance speed at a joint.
fn informative(track: &Track, rules: &[Rule]) -> Vec<Informative> {
    let wanted = [
        Quantity::FrenetBankJump,
        Quantity::TorsionJump,
        Quantity::BalanceSpeed,
    ];
    let wanted: Vec<Quantity> = wanted
        .into_iter()
        .filter(|q| !rules.iter().any(|r| r.quantity == *q))
        .collect();
    // One pass over the joints, made one at a time, for every quantity.
    let mut worsts: Vec<Option<Worst>> = vec![None; wanted.len()];
    for j in crate::report::joints_of(track) {
        for (&q, worst) in wanted.iter().zip(&mut worsts) {
            {
                let value = match q {
                    Quantity::FrenetBankJump => {
                        Some((j.right.phi_frenet - j.left.phi_frenet).abs())
                    }
                    Quantity::TorsionJump => Some((j.right.tau_frenet - j.left.tau_frenet).abs()),
                    _ => [j.left.balance_speed_track, j.right.balance_speed_track]
                        .into_iter()
                        .flatten()
                        .filter(|v| *v > 0.0)
                        .reduce(f64::min),
                };
                let Some(value) = value else { continue };
                let lower = q == Quantity::BalanceSpeed;
                let better = worst.is_none_or(|w| {
                    if lower {
                        value < w.value
                    } else {
                        value > w.value
                    }
                });
                if better {
                    *worst = Some(Worst {
                        value,
                        at: j.station,
                        range: (j.station, j.station),
                    });
                }
            }
        }
    }
    wanted
        .into_iter()
        .zip(worsts)
        .map(|(quantity, worst)| Informative { quantity, worst })
        .collect()
}
