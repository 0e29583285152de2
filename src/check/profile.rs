//! Design profiles: the limits of a standard as data (TOML), each with its source.
//!
//! The profiles shipped with trackprep live in `profiles/*.toml` and are
//! compiled in; a user's own profile is a file of the same form.

use crate::error::{ArgumentError, Error, InputError};
use crate::input::LineIndex;
use serde::Deserialize;
use std::path::Path;

/// What a rule bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// |e|, the cant (super-elevation) [m].
    Cant,
    /// I = equilibrium cant at the speed − e, in the curve's sense [m].
    CantDeficiency,
    /// E = e − equilibrium cant at the minimum speed, in the curve's sense [m].
    CantExcess,
    /// |de/ds| [m/m].
    CantGradient,
    /// |de/dt| = |de/ds|·v [m/s].
    CantRate,
    /// |dI/dt| = |dI/ds|·v [m/s].
    CantDeficiencyRate,
    /// |ΔI| across a joint where the curvature or the cant jumps [m].
    CantDeficiencyChange,
    /// R = 1/|C_H| where the track curves [m].
    Radius,
    /// Length of each transition: a run of segments whose curvature changes [m].
    TransitionLength,
    /// |e| as FRA's elevation of the outer rail [m].
    Elevation,
    /// FRA's unbalance E_u = 0.0007·D·V² − E_a [m] (D in degrees, V in mph, E in inches).
    Unbalance,
    /// |e(s + w) − e(s)| over a window w (FRA: 31 ft) [m].
    Runoff,
    /// The speed [m/s].
    Speed,
    /// |Δφ_frenet| at a joint [rad].
    FrenetBankJump,
    /// |Δτ_frenet| at a joint [1/m].
    TorsionJump,
    /// The practical balance speed √(g R tan φ_t) at each side of a joint [m/s].
    BalanceSpeed,
    /// The larger rail's kink at a joint: the angle between its tangents
    /// either side (SPEC section 7) [rad].
    RailKink,
    /// The largest difference of the total cross level (design cant plus
    /// irregularity) between two points less than `window` apart (FRA's
    /// warp: 62 ft) [m].
    Warp,
    /// |c(s) − c(s − l)|/l, the twist of the total cross level c over a base
    /// l = `window` (EN 13848-1) [m/m].
    Twist,
    /// The larger rail's vertical irregularity at the middle of a chord of
    /// `window` minus the mean of its ends (FRA: deviation from uniform
    /// profile at the mid-ordinate of a 62 ft chord) [m]; needs irregularities.
    ProfileDeviation,
    /// The same for the rails' lateral irregularity (FRA: alinement
    /// deviation from uniformity) [m]; needs irregularities.
    AlignmentDeviation,
    /// |cross-level irregularity|, the deviation from the design cross level
    /// (FRA, on tangent track: from zero cross level) [m]; needs irregularities.
    CrossLevelDeviation,
    /// The larger rail's standard deviation of vertical irregularity in
    /// EN 13848 band D1 (3–25 m), per section of `window` (200 m by default) [m].
    SdVerticalD1,
    /// The same in band D2 (25–70 m) [m].
    SdVerticalD2,
    /// The same in band D3 (70–150 m) [m].
    SdVerticalD3,
    /// The larger rail's standard deviation of lateral irregularity in D1 (3–25 m) [m].
    SdLateralD1,
    /// The same in band D2 (25–70 m) [m].
    SdLateralD2,
    /// The same in band D3 (70–200 m) [m].
    SdLateralD3,
}

/// The dimension of a quantity, which fixes the units a rule may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// m
    Length,
    /// m/m
    Gradient,
    /// m/s of a cant
    CantRate,
    /// m/s of a vehicle
    Speed,
    /// rad
    Angle,
    /// 1/m
    PerLength,
}

impl Quantity {
    /// Every quantity, in report order.
    pub const ALL: [Quantity; 28] = [
        Quantity::Cant,
        Quantity::CantDeficiency,
        Quantity::CantExcess,
        Quantity::CantGradient,
        Quantity::CantRate,
        Quantity::CantDeficiencyRate,
        Quantity::CantDeficiencyChange,
        Quantity::Radius,
        Quantity::TransitionLength,
        Quantity::Elevation,
        Quantity::Unbalance,
        Quantity::Runoff,
        Quantity::Speed,
        Quantity::FrenetBankJump,
        Quantity::TorsionJump,
        Quantity::BalanceSpeed,
        Quantity::RailKink,
        Quantity::Warp,
        Quantity::Twist,
        Quantity::ProfileDeviation,
        Quantity::AlignmentDeviation,
        Quantity::CrossLevelDeviation,
        Quantity::SdVerticalD1,
        Quantity::SdVerticalD2,
        Quantity::SdVerticalD3,
        Quantity::SdLateralD1,
        Quantity::SdLateralD2,
        Quantity::SdLateralD3,
    ];

    /// The name profiles and reports use.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Cant => "cant",
            Quantity::CantDeficiency => "cant_deficiency",
            Quantity::CantExcess => "cant_excess",
            Quantity::CantGradient => "cant_gradient",
            Quantity::CantRate => "cant_rate",
            Quantity::CantDeficiencyRate => "cant_deficiency_rate",
            Quantity::CantDeficiencyChange => "cant_deficiency_change",
            Quantity::Radius => "radius",
            Quantity::TransitionLength => "transition_length",
            Quantity::Elevation => "elevation",
            Quantity::Unbalance => "unbalance",
            Quantity::Runoff => "runoff",
            Quantity::Speed => "speed",
            Quantity::FrenetBankJump => "frenet_bank_jump",
            Quantity::TorsionJump => "torsion_jump",
            Quantity::BalanceSpeed => "balance_speed",
            Quantity::RailKink => "rail_kink",
            Quantity::Warp => "warp",
            Quantity::Twist => "twist",
            Quantity::ProfileDeviation => "profile_deviation",
            Quantity::AlignmentDeviation => "alignment_deviation",
            Quantity::CrossLevelDeviation => "cross_level_deviation",
            Quantity::SdVerticalD1 => "sd_vertical_d1",
            Quantity::SdVerticalD2 => "sd_vertical_d2",
            Quantity::SdVerticalD3 => "sd_vertical_d3",
            Quantity::SdLateralD1 => "sd_lateral_d1",
            Quantity::SdLateralD2 => "sd_lateral_d2",
            Quantity::SdLateralD3 => "sd_lateral_d3",
        }
    }

    /// Its dimension.
    pub fn dimension(self) -> Dimension {
        match self {
            Quantity::Cant
            | Quantity::CantDeficiency
            | Quantity::CantExcess
            | Quantity::CantDeficiencyChange
            | Quantity::Radius
            | Quantity::TransitionLength
            | Quantity::Elevation
            | Quantity::Unbalance
            | Quantity::Runoff
            | Quantity::Warp
            | Quantity::ProfileDeviation
            | Quantity::AlignmentDeviation
            | Quantity::CrossLevelDeviation
            | Quantity::SdVerticalD1
            | Quantity::SdVerticalD2
            | Quantity::SdVerticalD3
            | Quantity::SdLateralD1
            | Quantity::SdLateralD2
            | Quantity::SdLateralD3 => Dimension::Length,
            Quantity::CantGradient | Quantity::Twist => Dimension::Gradient,
            Quantity::CantRate | Quantity::CantDeficiencyRate => Dimension::CantRate,
            Quantity::Speed | Quantity::BalanceSpeed => Dimension::Speed,
            Quantity::FrenetBankJump | Quantity::RailKink => Dimension::Angle,
            Quantity::TorsionJump => Dimension::PerLength,
        }
    }

    /// Whether it is a quantity of the track surface, evaluated at the
    /// stations of the irregularity series (or of the design alone).
    pub fn is_surface(self) -> bool {
        matches!(
            self,
            Quantity::Warp
                | Quantity::Twist
                | Quantity::ProfileDeviation
                | Quantity::AlignmentDeviation
                | Quantity::CrossLevelDeviation
        ) || self.sd_band().is_some()
    }

    /// Whether it is measured on the irregularities alone, so that a track
    /// without them has nothing to check.
    pub fn needs_irregularities(self) -> bool {
        self.is_surface() && !matches!(self, Quantity::Warp | Quantity::Twist)
    }

    /// Of a standard-deviation quantity: whether it is vertical, and its band (0 = D1).
    pub fn sd_band(self) -> Option<(bool, usize)> {
        Some(match self {
            Quantity::SdVerticalD1 => (true, 0),
            Quantity::SdVerticalD2 => (true, 1),
            Quantity::SdVerticalD3 => (true, 2),
            Quantity::SdLateralD1 => (false, 0),
            Quantity::SdLateralD2 => (false, 1),
            Quantity::SdLateralD3 => (false, 2),
            _ => return None,
        })
    }

    /// The unit a report gives it in where no rule names one.
    pub fn default_unit(self) -> &'static str {
        match self {
            Quantity::Radius | Quantity::TransitionLength => "m",
            _ => match self.dimension() {
                Dimension::Length => "mm",
                Dimension::Gradient => "mm/m",
                Dimension::CantRate => "mm/s",
                Dimension::Speed => "km/h",
                Dimension::Angle => "rad",
                Dimension::PerLength => "1/m",
            },
        }
    }
}

/// SI units per unit of each name a profile may use, by dimension.
const UNITS: [(&str, Dimension, f64); 16] = [
    ("m", Dimension::Length, 1.0),
    ("mm", Dimension::Length, 1e-3),
    ("in", Dimension::Length, 0.0254),
    ("ft", Dimension::Length, 0.3048),
    ("mm/m", Dimension::Gradient, 1e-3),
    ("m/m", Dimension::Gradient, 1.0),
    ("in/ft", Dimension::Gradient, 0.0254 / 0.3048),
    ("mm/s", Dimension::CantRate, 1e-3),
    ("m/s", Dimension::CantRate, 1.0),
    ("in/s", Dimension::CantRate, 0.0254),
    ("km/h", Dimension::Speed, 1.0 / 3.6),
    ("m/s", Dimension::Speed, 1.0),
    ("mph", Dimension::Speed, 0.44704),
    ("rad", Dimension::Angle, 1.0),
    ("mrad", Dimension::Angle, 1e-3),
    ("1/m", Dimension::PerLength, 1.0),
];

/// SI units per `unit` for a quantity of `dimension`, if the unit fits it.
pub fn unit_factor(unit: &str, dimension: Dimension) -> Option<f64> {
    UNITS
        .iter()
        .find(|(name, d, _)| *name == unit && *d == dimension)
        .map(|&(_, _, f)| f)
}

/// The unit names that fit `dimension`, for messages.
fn units_of(dimension: Dimension) -> Vec<&'static str> {
    UNITS
        .iter()
        .filter(|(_, d, _)| *d == dimension)
        .map(|(n, _, _)| *n)
        .collect()
}

/// Whether exceeding a rule fails the check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    /// A recommended (normal design) limit: reported, fails only with `--level recommended`.
    Recommended,
    /// A maximum (exceptional, or mandatory) limit: exceeding it fails.
    #[default]
    Maximum,
}

impl Level {
    /// The name profiles and reports use.
    pub fn name(self) -> &'static str {
        match self {
            Level::Recommended => "recommended",
            Level::Maximum => "maximum",
        }
    }
}

/// One limit of a profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Unique within its profile, e.g. `cant_deficiency_160_200`.
    pub id: String,
    /// What it bounds.
    pub quantity: Quantity,
    /// The bound in SI units: an upper bound (`max`) or, for radius and
    /// transition length, a lower one (`min`).
    pub limit: f64,
    /// Whether `limit` is a lower bound.
    pub is_min: bool,
    /// The unit the profile states it in, and SI units per that unit.
    pub unit: String,
    /// SI units per `unit`.
    pub factor: f64,
    /// Whether exceeding it fails.
    pub level: Level,
    /// Speed band it applies in [m/s]: above `speed_above` (exclusive) and up to `speed_up_to` (inclusive).
    pub speed_above: Option<f64>,
    /// Upper end of the speed band [m/s], inclusive.
    pub speed_up_to: Option<f64>,
    /// The window of a runoff or warp rule, the base of a twist rule, the
    /// chord of a deviation rule, the section of a standard deviation [m].
    pub window: Option<f64>,
    /// Where on the track a surface rule applies: tangent or curved track (both if `None`).
    pub on: Option<Alignment>,
    /// Where the value comes from.
    pub source: String,
}

/// Tangent or curved track, for the rules a standard states for one of them (FRA's alinement).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Alignment {
    /// Where the design curvature is zero.
    Tangent,
    /// Where it is not (curves and transitions).
    Curve,
}

impl Alignment {
    /// The name profiles and reports use.
    pub fn name(self) -> &'static str {
        match self {
            Alignment::Tangent => "tangent",
            Alignment::Curve => "curve",
        }
    }
}

impl Rule {
    /// Whether the rule applies at speed `v` [m/s].
    pub fn applies_at(&self, v: f64) -> bool {
        self.speed_above.is_none_or(|a| v > a) && self.speed_up_to.is_none_or(|b| v <= b)
    }

    /// The speed band in km/h, for reports: `160 < V ≤ 200 km/h`, or empty.
    pub fn band(&self) -> String {
        let kmh = |v: f64| crate::number::format_f64((v * 3.6 * 1e6).round() / 1e6);
        match (self.speed_above, self.speed_up_to) {
            (None, None) => String::new(),
            (Some(a), None) => format!("V > {} km/h", kmh(a)),
            (None, Some(b)) => format!("V ≤ {} km/h", kmh(b)),
            (Some(a), Some(b)) => format!("{} < V ≤ {} km/h", kmh(a), kmh(b)),
        }
    }
}

/// A profile: a standard's limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Its name (`en13803`), as `--profile` takes it.
    pub name: String,
    /// What it is, with the edition of the standard.
    pub title: String,
    /// The cant base B [m] its cant limits are for, where it states one.
    pub cant_base: Option<f64>,
    /// Notes on sources and choices, printed with the report.
    pub notes: Vec<String>,
    /// Its rules, in file order.
    pub rules: Vec<Rule>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProfileFile {
    name: String,
    title: String,
    cant_base: Option<toml::Spanned<f64>>,
    #[serde(default)]
    notes: Vec<String>,
    #[serde(rename = "rule", default)]
    rules: Vec<toml::Spanned<RuleFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleFile {
    id: String,
    quantity: Quantity,
    max: Option<toml::Spanned<f64>>,
    min: Option<toml::Spanned<f64>>,
    unit: toml::Spanned<String>,
    #[serde(default)]
    level: Level,
    speed_above: Option<toml::Spanned<f64>>,
    speed_up_to: Option<toml::Spanned<f64>>,
    window: Option<f64>,
    on: Option<Alignment>,
    source: String,
}

/// The profiles shipped with trackprep: (name, TOML text).
pub const BUILTIN: [(&str, &str); 12] = [
    ("en13803", include_str!("../../profiles/en13803.toml")),
    ("tsi-inf", include_str!("../../profiles/tsi-inf.toml")),
    (
        "tsi-inf-mixed",
        include_str!("../../profiles/tsi-inf-mixed.toml"),
    ),
    (
        "fra-213-class-1",
        include_str!("../../profiles/fra-213-class-1.toml"),
    ),
    (
        "fra-213-class-2",
        include_str!("../../profiles/fra-213-class-2.toml"),
    ),
    (
        "fra-213-class-3",
        include_str!("../../profiles/fra-213-class-3.toml"),
    ),
    (
        "fra-213-class-4",
        include_str!("../../profiles/fra-213-class-4.toml"),
    ),
    (
        "fra-213-class-5",
        include_str!("../../profiles/fra-213-class-5.toml"),
    ),
    (
        "fra-213-class-6",
        include_str!("../../profiles/fra-213-class-6.toml"),
    ),
    (
        "fra-213-class-7",
        include_str!("../../profiles/fra-213-class-7.toml"),
    ),
    (
        "fra-213-class-8",
        include_str!("../../profiles/fra-213-class-8.toml"),
    ),
    (
        "fra-213-class-9",
        include_str!("../../profiles/fra-213-class-9.toml"),
    ),
];

/// A profile by name (one of [`BUILTIN`]) or, where `name` ends in `.toml`
/// or names an existing file, read from that file.
pub fn load(name: &str) -> Result<Profile, Error> {
    if let Some((builtin, text)) = BUILTIN.iter().find(|(n, _)| *n == name) {
        return parse(Path::new(&format!("<profile {builtin}>")), text);
    }
    let path = Path::new(name);
    if name.ends_with(".toml") || path.is_file() {
        let text = crate::input::read_text(path)?;
        return parse(path, &text);
    }
    let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
    Err(ArgumentError::value(
        "profile",
        name,
        format!(
            "no such profile: expected one of {} or a profile file (.toml)",
            names.join(", ")
        ),
    )
    .into())
}

/// Parses a profile's TOML `text`, read from `path` (used in messages).
pub fn parse(path: &Path, text: &str) -> Result<Profile, Error> {
    let lines = LineIndex::new(text);
    let at = |span: std::ops::Range<usize>, message: String| -> Error {
        let (line, column) = lines.locate(span.start);
        InputError::new(path, line, column, message).into()
    };
    let file: ProfileFile = toml::from_str(text).map_err(|e| {
        at(
            e.span().unwrap_or(0..0),
            format!("profile: {}", e.message().trim()),
        )
    })?;
    let cant_base = match file.cant_base {
        Some(b) => {
            let (span, b) = (b.span(), *b.get_ref());
            if !(b.is_finite() && b > 0.0 && b <= 10.0) {
                return Err(at(
                    span,
                    format!("cant_base {b}: expected a length in metres above 0 and up to 10"),
                ));
            }
            Some(b)
        }
        None => None,
    };
    let mut rules: Vec<Rule> = Vec::new();
    let mut ids = std::collections::HashSet::new();
    for spanned in file.rules {
        let span = spanned.span();
        let r = spanned.into_inner();
        let bad = |m: String| at(span.clone(), format!("rule `{}`: {m}", r.id));
        if !ids.insert(r.id.clone()) {
            return Err(bad(
                "the id is used twice: expected each rule's id once".into()
            ));
        }
        let lower = matches!(
            r.quantity,
            Quantity::Radius | Quantity::TransitionLength | Quantity::BalanceSpeed
        );
        let (limit, is_min) = match (&r.max, &r.min) {
            (Some(v), None) if !lower => (v, false),
            (None, Some(v)) if lower => (v, true),
            _ => {
                return Err(bad(format!(
                    "expected `{}` = a number for {}",
                    if lower { "min" } else { "max" },
                    r.quantity.name()
                )))
            }
        };
        let bad_at =
            |span: std::ops::Range<usize>, m: String| at(span, format!("rule `{}`: {m}", r.id));
        let dimension = r.quantity.dimension();
        let Some(factor) = unit_factor(r.unit.get_ref(), dimension) else {
            return Err(bad_at(
                r.unit.span(),
                format!(
                    "unit `{}` does not fit {}: expected one of {}",
                    r.unit.get_ref(),
                    r.quantity.name(),
                    units_of(dimension).join(", ")
                ),
            ));
        };
        let (limit_span, limit) = (limit.span(), *limit.get_ref());
        // No railway quantity comes near 1e9 in SI units; beyond, the value is a slip.
        if !(limit.is_finite() && limit >= 0.0 && limit * factor <= 1e9) {
            return Err(bad_at(
                limit_span,
                format!("limit {limit}: expected a number ≥ 0 (and below 1e9 in SI units)"),
            ));
        }
        let kmh = |v: &Option<toml::Spanned<f64>>,
                   what: &str,
                   lowest: f64|
         -> Result<Option<f64>, Error> {
            match v {
                Some(s) => {
                    let v = *s.get_ref();
                    if !(v.is_finite() && v >= lowest && v <= 1000.0) {
                        return Err(bad_at(
                            s.span(),
                            format!("{what} {v}: expected a speed in km/h from {lowest} to 1000"),
                        ));
                    }
                    Ok(Some(v / 3.6))
                }
                None => Ok(None),
            }
        };
        let (above, up_to) = (
            kmh(&r.speed_above, "speed_above", 0.0)?,
            kmh(&r.speed_up_to, "speed_up_to", 1e-9)?,
        );
        if let (Some(a), Some(b)) = (above, up_to) {
            if a >= b {
                let span = r.speed_above.as_ref().map_or(span.clone(), |s| s.span());
                return Err(bad_at(
                    span,
                    "speed_above ≥ speed_up_to: an empty speed band".into(),
                ));
            }
        }
        let needs_window = matches!(
            r.quantity,
            Quantity::Runoff
                | Quantity::Warp
                | Quantity::Twist
                | Quantity::ProfileDeviation
                | Quantity::AlignmentDeviation
        );
        let may_window = needs_window || r.quantity.sd_band().is_some();
        let window = match r.window {
            Some(w) if may_window && w.is_finite() && w > 0.0 && w <= 1e5 => Some(w),
            None if !needs_window => None,
            Some(_) | None if may_window => {
                return Err(bad(format!(
                    "a {} rule needs `window` = a length above 0 and up to 100000 in metres",
                    r.quantity.name()
                )))
            }
            _ => return Err(bad(
                "`window` belongs to runoff, warp, twist, deviation and standard-deviation rules"
                    .into(),
            )),
        };
        if r.on.is_some() && !r.quantity.is_surface() {
            return Err(bad(
                "`on` belongs to warp, twist, deviation and standard-deviation rules".into(),
            ));
        }
        if r.source.trim().is_empty() {
            return Err(bad("no source: expected where the value comes from".into()));
        }
        rules.push(Rule {
            id: r.id.clone(),
            quantity: r.quantity,
            limit: limit * factor,
            is_min,
            unit: r.unit.get_ref().clone(),
            factor,
            level: r.level,
            speed_above: above,
            speed_up_to: up_to,
            window,
            on: r.on,
            source: r.source.clone(),
        });
    }
    Ok(Profile {
        name: file.name,
        title: file.title,
        cant_base,
        notes: file.notes,
        rules,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_profile_reads_and_cites_a_source_for_each_rule() {
        for (name, _) in BUILTIN {
            let p = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(p.name, name);
            assert!(!p.rules.is_empty(), "{name}");
            for r in &p.rules {
                assert!(r.source.len() > 10, "{name} {}: {}", r.id, r.source);
            }
        }
    }

    #[test]
    fn a_profile_error_names_the_line_and_what_was_expected() {
        let text = "name = \"x\"\ntitle = \"X\"\n[[rule]]\nid = \"a\"\nquantity = \"cant\"\nmax = 150\nunit = \"mm/s\"\nsource = \"mine\"\n";
        let e = parse(Path::new("p.toml"), text).unwrap_err().to_string();
        assert!(e.starts_with("p.toml:7:8:"), "{e}");
        assert!(
            e.contains("unit `mm/s` does not fit cant: expected one of m, mm, in, ft"),
            "{e}"
        );
        let e = parse(
            Path::new("p.toml"),
            &text.replace("quantity = \"cant\"", "quantity = \"cnat\""),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("p.toml:5:") && e.contains("unknown variant `cnat`"),
            "{e}"
        );
        let text = text.replace("mm/s", "mm");
        let e = parse(
            Path::new("p.toml"),
            &text.replace("max = 150", "max = 1e300"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("p.toml:6:7:") && e.contains("below 1e9 in SI units"),
            "{e}"
        );
        let e = parse(
            Path::new("p.toml"),
            &text.replace("max = 150", "max = 150\nspeed_up_to = 0"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("speed_up_to 0: expected a speed in km/h from"),
            "{e}"
        );
        let e = parse(Path::new("p.toml"), &format!("cant_base = 0\n{text}"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("p.toml:1:13:"), "{e}");
        let e = parse(Path::new("p.toml"), &text.replace("max = 150", "min = 150"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected `max` = a number for cant"), "{e}");
    }

    #[test]
    fn units_convert_to_si() {
        let text = "name = \"x\"\ntitle = \"X\"\n[[rule]]\nid = \"a\"\nquantity = \"elevation\"\nmax = 7\nunit = \"in\"\nspeed_above = 100\nsource = \"49 CFR 213.329\"\n";
        let p = parse(Path::new("p.toml"), text).unwrap();
        assert!((p.rules[0].limit - 0.1778).abs() < 1e-15);
        assert!(p.rules[0].applies_at(101.0 / 3.6) && !p.rules[0].applies_at(100.0 / 3.6));
        assert_eq!(p.rules[0].band(), "V > 100 km/h");
    }
}
