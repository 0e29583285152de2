//! The rules on the track surface: warp and twist of the total cross level
//! (design cant plus irregularity), the rails' mid-chord deviations and
//! cross-level deviation (49 CFR 213.55 and 213.63), and the standard
//! deviations in EN 13848's wavelength bands.
//!
//! They are evaluated at the stations of the irregularity series on the
//! track (a recording car's samples), or without a series at the design's
//! stations every [`DESIGN_STEP`], where warp and twist are the cant ramps'.

use super::profile::{Alignment, Quantity, Rule};
use super::speed::SpeedProfile;
use super::{breaks, merge, Tracker, Violation};
use crate::columns::irregularities::Irr;
use crate::geometry::Track;
use crate::irregularities::Series;
use crate::quality::{cross_level, quality, Options};
use std::collections::VecDeque;

/// Station step [m] of the samples without a series.
pub const DESIGN_STEP: f64 = 0.25;

/// The sample stations: the series' on the track, or the design's.
fn stations(track: &Track, series: Option<&Series>) -> Vec<f64> {
    match series {
        Some(s) => crate::quality::stations(track, Some(s), DESIGN_STEP),
        None => {
            let (start, end) = track.stations();
            let grid = crate::irregularities::Grid::new(start, end, DESIGN_STEP);
            (0..grid.len()).map(|i| grid.station(i)).collect()
        }
    }
}

/// Whether `rule` applies at `station`: its speed band, and tangent or curve.
fn applies_at(track: &Track, rule: &Rule, speed: &SpeedProfile, station: f64) -> bool {
    let v = speed.at(station, true).max(speed.at(station, false));
    if !rule.applies_at(v) {
        return false;
    }
    match rule.on {
        None => true,
        Some(on) => {
            let seg = track.segment_at(station);
            let t = (station - seg.station_start).clamp(0.0, seg.length());
            let tangent = seg.c_h_at(t) == 0.0;
            tangent == (on == Alignment::Tangent)
        }
    }
}

/// Checks the surface rules of `rules` on `track` with `series`.
pub(super) fn rules(
    track: &Track,
    series: Option<&Series>,
    rules: &[Rule],
    speed: &SpeedProfile,
    trackers: &mut [Tracker],
) {
    if !rules.iter().any(|r| r.quantity.is_surface()) {
        return;
    }
    let xs = stations(track, series);
    // The total cross level, which warp and twist need, once.
    let cross: Option<Vec<f64>> = rules
        .iter()
        .any(|r| matches!(r.quantity, Quantity::Warp))
        .then(|| xs.iter().map(|&x| cross_level(track, series, x)).collect());
    for (rule, tracker) in rules.iter().zip(trackers.iter_mut()) {
        let q = rule.quantity;
        if !q.is_surface() || (q.needs_irregularities() && series.is_none()) {
            continue;
        }
        if let Some((vertical, band)) = q.sd_band() {
            let series = series.expect("needs irregularities");
            sd_rule(track, series, rule, speed, vertical, band, tracker);
            continue;
        }
        let values: Box<dyn Fn(usize) -> Option<f64>> = match q {
            Quantity::Warp => {
                let c = cross.as_ref().expect("computed for warp");
                let ranges = window_ranges(&xs, c, rule.window.expect("warp has a window"));
                Box::new(move |i| Some(ranges[i]))
            }
            Quantity::Twist => {
                let base = rule.window.expect("twist has a base");
                let xs = &xs;
                Box::new(move |i| crate::quality::twist(track, series, xs[i], base).map(f64::abs))
            }
            Quantity::ProfileDeviation | Quantity::AlignmentDeviation => {
                let s = series.expect("needs irregularities");
                let half = rule.window.expect("a deviation has a chord") / 2.0;
                let (start, end) = track.stations();
                let rails = match q {
                    Quantity::ProfileDeviation => [Irr::VerticalLeft, Irr::VerticalRight],
                    _ => [Irr::LateralLeft, Irr::LateralRight],
                };
                let xs = &xs;
                Box::new(move |i| {
                    let x = xs[i];
                    (x - half >= start - 1e-9 && x + half <= end + 1e-9).then(|| {
                        rails
                            .iter()
                            .map(|&ch| {
                                (s.at(ch, x) - 0.5 * (s.at(ch, x - half) + s.at(ch, x + half)))
                                    .abs()
                            })
                            .fold(0.0, f64::max)
                    })
                })
            }
            Quantity::CrossLevelDeviation => {
                let s = series.expect("needs irregularities");
                let xs = &xs;
                Box::new(move |i| Some(s.at(Irr::CrossLevel, xs[i]).abs()))
            }
            _ => continue,
        };
        // A warp's window reaches past the sample it starts at.
        let reach = match q {
            Quantity::Warp => rule.window.unwrap_or(0.0),
            _ => 0.0,
        };
        for (i, &x) in xs.iter().enumerate() {
            let value = match applies_at(track, rule, speed, x) {
                true => values(i),
                false => None,
            };
            match value {
                Some(v) => {
                    tracker.see(rule, v, x, (x, x));
                    match breaks(rule, v) {
                        true => extend(tracker, x, x + reach, v),
                        false => tracker.close(f64::NEG_INFINITY),
                    }
                }
                None => {
                    tracker.last = f64::NAN;
                    tracker.close(f64::NEG_INFINITY);
                }
            }
        }
        tracker.close(f64::NEG_INFINITY);
        merge(rule, &mut tracker.violations);
    }
}

/// A breaking sample at `x` with value `v`: the tracker's open stretch
/// extended to `end` (its worst value kept; every surface rule is an upper
/// bound), or a stretch opened.
fn extend(tracker: &mut Tracker, x: f64, end: f64, v: f64) {
    match tracker.open.as_mut() {
        Some(o) => {
            o.s_end = end;
            if v > o.value {
                o.value = v;
                o.at = x;
            }
        }
        None => {
            tracker.open = Some(Violation {
                s_start: x,
                s_end: end,
                value: v,
                at: x,
            })
        }
    }
}

/// For each sample i, max − min of `c` over the samples at stations in
/// [x_i, x_i + w): the largest difference between two points less than w
/// apart that starts at x_i (monotone queues, linear time).
fn window_ranges(xs: &[f64], c: &[f64], w: f64) -> Vec<f64> {
    let n = xs.len();
    let mut out = vec![0.0; n];
    let (mut hi, mut lo): (VecDeque<usize>, VecDeque<usize>) = (VecDeque::new(), VecDeque::new());
    let mut r = 0;
    for i in 0..n {
        while r < n && xs[r] < xs[i] + w {
            while hi.back().is_some_and(|&k| c[k] <= c[r]) {
                hi.pop_back();
            }
            hi.push_back(r);
            while lo.back().is_some_and(|&k| c[k] >= c[r]) {
                lo.pop_back();
            }
            lo.push_back(r);
            r += 1;
        }
        while hi.front().is_some_and(|&k| k < i) {
            hi.pop_front();
        }
        while lo.front().is_some_and(|&k| k < i) {
            lo.pop_front();
        }
        out[i] = c[*hi.front().expect("i is in its window")] - c[*lo.front().expect("i is in")];
    }
    out
}

/// A standard-deviation rule: per section of `rule.window` (200 m by
/// default), the larger rail's standard deviation in the band, seen over
/// the section where the rule applies at the section's middle.
fn sd_rule(
    track: &Track,
    series: &Series,
    rule: &Rule,
    speed: &SpeedProfile,
    vertical: bool,
    band: usize,
    tracker: &mut Tracker,
) {
    let options = Options {
        section: rule.window.unwrap_or(200.0),
        ..Options::default()
    };
    let rails = match vertical {
        true => [0, 1],
        false => [2, 3],
    };
    for row in quality(track, Some(series), &options) {
        let middle = 0.5 * (row.start + row.end);
        let value = rails
            .iter()
            .filter_map(|&c| row.sd[c][band])
            .reduce(f64::max);
        let (Some(value), true) = (value, applies_at(track, rule, speed, middle)) else {
            continue;
        };
        tracker.see(rule, value, middle, (row.start, row.end));
        if breaks(rule, value) {
            tracker.violations.push(Violation {
                s_start: row.start,
                s_end: row.end,
                value,
                at: middle,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_range_is_the_largest_difference_less_than_w_apart() {
        let xs: Vec<f64> = (0..10).map(f64::from).collect();
        let c = [0.0, 1.0, 5.0, 2.0, 2.0, 0.0, 7.0, 1.0, 1.0, 3.0];
        let got = window_ranges(&xs, &c, 3.0);
        let brute: Vec<f64> = (0..10)
            .map(|i| {
                let w: Vec<f64> = (i..10)
                    .filter(|&j| xs[j] < xs[i] + 3.0)
                    .map(|j| c[j])
                    .collect();
                w.iter().cloned().fold(f64::MIN, f64::max)
                    - w.iter().cloned().fold(f64::MAX, f64::min)
            })
            .collect();
        assert_eq!(got, brute);
        assert_eq!(got[0], 5.0);
        assert_eq!(got[5], 7.0);
    }
}
