//! The rules a segment table must satisfy (SPEC section 1).

use super::{Settings, TablePoint};
use crate::error::InputError;
use crate::output::number::format_f64;
use std::path::Path;

/// Largest |s| accepted [m]: 100,000 km, more than any railway's length, and far
/// inside the range where f64 arc lengths still resolve a millimetre.
pub const MAX_ABS_S: f64 = 1e8;
/// Largest |C_H| accepted [1/m]: a radius of 0.1 m.
pub const MAX_CURVATURE: f64 = 10.0;
/// Most nodes a mesh may have: MCAP numbers messages with 32 bits.
pub const MAX_NODES: u64 = u32::MAX as u64;
/// Largest turn of one segment [rad]: about 16,000 full circles; beyond it the
/// table is not a track, and integrating it would take unbounded time.
pub const MAX_SEGMENT_TURN: f64 = 1e5;

/// Largest gravitational acceleration accepted [m/s²]: more than at the Sun's
/// surface; beyond it the setting is a mistake (a unit, a typo), and balance
/// speeds would leave the range of f64.
pub const MAX_GRAVITY: f64 = 1e3;
/// Largest cant base accepted [m]: rails are 1–2 m apart.
pub const MAX_CANT_BASE: f64 = 10.0;
/// Largest |coordinate| of the origin accepted [m]: projected survey
/// coordinates are below 1e7 m; at 1e8 m an f64 still resolves 15 nm.
pub const MAX_ABS_COORDINATE: f64 = 1e8;
/// Largest |initial heading| accepted [rad].
pub const MAX_ABS_HEADING: f64 = 1e3;

/// Checks the settings against the documented limits; `Err` names the
/// setting out of range (as in `[settings]`) and says what is expected.
pub fn check_settings(settings: &Settings) -> Result<(), (&'static str, String)> {
    let g = settings.gravity;
    if !(g > 0.0 && g <= MAX_GRAVITY) {
        return Err((
            "gravity",
            format!(
                "gravity = {} m/s²: expected 0 < g ≤ {} m/s²",
                format_f64(g),
                format_f64(MAX_GRAVITY)
            ),
        ));
    }
    let b = settings.cant_base;
    if !(b > 0.0 && b <= MAX_CANT_BASE) {
        return Err((
            "cant_base",
            format!(
                "cant_base = {} m: expected 0 < B ≤ {} m",
                format_f64(b),
                format_f64(MAX_CANT_BASE)
            ),
        ));
    }
    if !(settings.spacing > 0.0 && settings.spacing.is_finite()) {
        return Err((
            "spacing",
            format!(
                "spacing = {} m: expected a positive number of metres",
                format_f64(settings.spacing)
            ),
        ));
    }
    if let Some(c) = settings
        .origin
        .iter()
        .find(|c| c.is_nan() || c.abs() > MAX_ABS_COORDINATE)
    {
        return Err((
            "origin",
            format!(
                "origin coordinate {} m: expected |x|, |y|, |z| ≤ {} m",
                format_f64(*c),
                format_f64(MAX_ABS_COORDINATE)
            ),
        ));
    }
    if settings.heading.is_nan() || settings.heading.abs() > MAX_ABS_HEADING {
        return Err((
            "heading",
            format!(
                "heading = {} rad: expected |ψ0| ≤ {} rad",
                format_f64(settings.heading),
                format_f64(MAX_ABS_HEADING)
            ),
        ));
    }
    Ok(())
}

/// Checks at least two points, s strictly increasing, |e| < B; the error names the offending row and column.
pub fn check_points(
    file: &Path,
    points: &[TablePoint],
    settings: &Settings,
) -> Result<(), InputError> {
    check_settings(settings).map_err(|(_, m)| InputError::new(file, 0, 0, m))?;
    if points.len() < 2 {
        let (line, column) = points
            .last()
            .map_or((1, 1), |p| (p.origin.line, p.origin.s_column));
        return Err(InputError::new(
            file,
            line,
            column,
            format!(
                "{} point(s): a segment table needs at least two points (the start and the end of a segment)",
                points.len()
            ),
        ));
    }
    for pair in points.windows(2) {
        let (prev, p) = (&pair[0], &pair[1]);
        if p.s <= prev.s {
            return Err(InputError::new(
                file,
                p.origin.line,
                p.origin.s_column,
                format!(
                    "s = {} m is not greater than s = {} m on line {}: s must be strictly increasing",
                    format_f64(p.s),
                    format_f64(prev.s),
                    prev.origin.line
                ),
            ));
        }
    }
    for p in points {
        if p.s.abs() > MAX_ABS_S {
            return Err(InputError::new(
                file,
                p.origin.line,
                p.origin.s_column,
                format!(
                    "s = {} m: expected |s| ≤ {} m",
                    format_f64(p.s),
                    format_f64(MAX_ABS_S)
                ),
            ));
        }
        if p.curvature.abs() > MAX_CURVATURE {
            return Err(InputError::new(
                file,
                p.origin.line,
                p.origin.curvature_column,
                format!(
                    "curvature {} 1/m: expected |C_H| ≤ {MAX_CURVATURE} 1/m (a radius of at least 0.1 m)",
                    format_f64(p.curvature)
                ),
            ));
        }
        if p.superelevation.abs() >= settings.cant_base {
            return Err(InputError::new(
                file,
                p.origin.line,
                p.origin.superelevation_column,
                format!(
                    "super-elevation {} m: expected |e| < cant base {} m",
                    format_f64(p.superelevation),
                    format_f64(settings.cant_base)
                ),
            ));
        }
    }
    // Counted in f64: a tiny spacing must give a count to print, not a saturated integer.
    let nodes: f64 = 1.0
        + points
            .windows(2)
            .map(|w| ((w[1].s - w[0].s) / settings.spacing).ceil())
            .sum::<f64>();
    if nodes > MAX_NODES as f64 {
        let last = points.last().expect("at least two points");
        return Err(InputError::new(
            file,
            last.origin.line,
            last.origin.s_column,
            format!(
                "{} nodes at spacing {} m: expected at most {MAX_NODES} (MCAP numbers messages with 32 bits); use a larger spacing",
                if nodes < 1e15 { format!("{nodes:.0}") } else { format!("about {nodes:.2e}") },
                format_f64(settings.spacing)
            ),
        ));
    }
    for pair in points.windows(2) {
        let turn = (pair[1].s - pair[0].s) * pair[0].curvature.abs().max(pair[1].curvature.abs());
        if turn > MAX_SEGMENT_TURN {
            let p = &pair[1];
            return Err(InputError::new(
                file,
                p.origin.line,
                p.origin.s_column,
                format!(
                    "the segment ending here turns by up to {turn:.0} rad: expected at most {MAX_SEGMENT_TURN} rad per segment"
                ),
            ));
        }
    }
    Ok(())
}
