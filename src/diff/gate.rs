//! The gates: which differences fail a diff (exit code 1).
//!
//! Two independent gates, either of which fails the diff:
//! - `--fail-on`: `any` change beyond tolerance (a changed value or segment
//!   kind, an added or removed joint), only the `worse` ones
//!   ([`super::compare::is_worse`], on matched joints), or `none`;
//! - `--max-jump q=limit`: an absolute bound on |jump of q| at every joint of
//!   the new report, added joints included, whatever the old report says.

use super::{Comparison, JointRow, JointStatus, Report, Side, QUANTITY_COUNT};
use crate::columns::Q;

crate::named::named_enum! {
    /// Which changes fail the diff.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum FailOn {
        /// Any change beyond tolerance, added and removed joints included.
        #[default]
        Any => "any",
        /// Only a jump whose magnitude grows, or a balance speed that falls, at a matched joint.
        Worse => "worse",
        /// No change fails; only `--max-jump` limits can.
        None => "none",
    }
}

/// Why a joint fails the diff.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reason {
    /// `--fail-on any`: the joint is only in the new report.
    Added,
    /// `--fail-on any`: the joint is only in the old report.
    Removed,
    /// `--fail-on any`: this many values or segment kinds changed.
    Changed(usize),
    /// `--fail-on worse`: the change at this index of the joint's changes is worse.
    Worse(usize),
    /// `--max-jump`: |jump| of the quantity exceeds the limit.
    MaxJump {
        /// The quantity.
        quantity: Q,
        /// The jump in the new report.
        jump: f64,
        /// The limit given.
        limit: f64,
    },
}

/// A failing joint and why it fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Index of the joint in [`Comparison::joints`].
    pub joint: usize,
    /// Why it fails.
    pub reason: Reason,
}

/// Every failure of `comparison` under `fail_on` and the jump limits, in joint order.
///
/// An undefined jump (a balance speed next to a tangent) is not checked
/// against a limit: there is no value to bound.
pub fn failures(
    comparison: &Comparison,
    new: &Report,
    fail_on: FailOn,
    max_jump: &[Option<f64>; QUANTITY_COUNT],
) -> Vec<Failure> {
    let mut out = Vec::new();
    for (k, j) in comparison.joints.iter().enumerate() {
        let mut push = |reason| out.push(Failure { joint: k, reason });
        match (fail_on, j.status()) {
            (FailOn::Any, JointStatus::Added) => push(Reason::Added),
            (FailOn::Any, JointStatus::Removed) => push(Reason::Removed),
            (FailOn::Any, JointStatus::Changed) => push(Reason::Changed(
                j.changes.len() + j.left_kind_changed as usize + j.right_kind_changed as usize,
            )),
            (FailOn::Worse, _) => {
                for (c, change) in j.changes.iter().enumerate() {
                    if change.worse {
                        push(Reason::Worse(c));
                    }
                }
            }
            _ => {}
        }
        if let Some(n) = &j.new {
            for reason in over_limits(n, new, max_jump) {
                push(reason);
            }
        }
    }
    out
}

/// The jump limits `joint` of `report` exceeds.
pub fn over_limits<'a>(
    joint: &'a JointRow,
    report: &'a Report,
    max_jump: &'a [Option<f64>; QUANTITY_COUNT],
) -> impl Iterator<Item = Reason> + 'a {
    Q::ALL.into_iter().filter_map(move |q| {
        let limit = max_jump[q.index()]?;
        let jump = joint.value(q, Side::Jump).filter(|_| report.has(q))?;
        (jump.abs() > limit).then_some(Reason::MaxJump {
            quantity: q,
            jump,
            limit,
        })
    })
}

/// Parses `name=value` for `--tol` and `--max-jump`: a report quantity and a non-negative number.
pub fn parse_quantity_value(text: &str) -> Result<(Q, f64), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}` is not NAME=VALUE (e.g. phi_frenet=0.2)"))?;
    let q: Q = name.trim().parse()?;
    match value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok((q, v)),
        Ok(_) => Err(format!(
            "`{}` is not a non-negative finite number",
            value.trim()
        )),
        Err(_) => Err(format!("`{}` is not a number", value.trim())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diff::compare::{compare, Tolerances};
    use crate::diff::SourceKind;
    use crate::geometry::SegmentKind;
    use std::path::PathBuf;

    fn joint(s: f64, phi_jump: f64, v_right: f64) -> JointRow {
        let mut values = [[Some(0.0); 3]; QUANTITY_COUNT];
        values[Q::PhiFrenet.index()] = [Some(0.0), Some(phi_jump), Some(phi_jump)];
        values[Q::BalanceSpeedTrack.index()] = [None, Some(v_right), None];
        JointRow {
            index: 1,
            s,
            left_kind: SegmentKind::Spiral,
            right_kind: SegmentKind::Curve,
            values,
            station: Some(s),
            changed: None,
            closure: None,
        }
    }

    fn report(joints: Vec<JointRow>) -> Report {
        Report {
            path: PathBuf::from("r.csv"),
            kind: SourceKind::JointsCsv,
            header_line: 1,
            quantities: [true; QUANTITY_COUNT],
            joints,
            worst_rail_kink: None,
        }
    }

    fn reasons(old: &Report, new: &Report, fail_on: FailOn, max: &[(Q, f64)]) -> Vec<Reason> {
        let mut limits = [None; QUANTITY_COUNT];
        for (q, v) in max {
            limits[q.index()] = Some(*v);
        }
        let c = compare(old, new, &Tolerances::default(), 1e-6);
        failures(&c, new, fail_on, &limits)
            .into_iter()
            .map(|f| f.reason)
            .collect()
    }

    #[test]
    fn any_fails_on_every_change_worse_only_on_worse_ones() {
        let old = report(vec![joint(10.0, 0.2, 9.0)]);
        let better = report(vec![joint(10.0, 0.1, 9.5), joint(20.0, 0.0, 9.0)]);
        assert_eq!(
            reasons(&old, &better, FailOn::Any, &[]),
            [Reason::Changed(3), Reason::Added]
        );
        assert_eq!(reasons(&old, &better, FailOn::Worse, &[]), []);
        let slower = report(vec![joint(10.0, 0.2, 8.0)]);
        assert_eq!(
            reasons(&old, &slower, FailOn::Worse, &[]),
            [Reason::Worse(0)]
        );
        let sharper = report(vec![joint(10.0, -0.3, 9.0)]);
        // phi_frenet_right and _jump changed; only the jump is a jump.
        assert_eq!(
            reasons(&old, &sharper, FailOn::Worse, &[]),
            [Reason::Worse(1)]
        );
        assert_eq!(reasons(&old, &sharper, FailOn::None, &[]), []);
    }

    #[test]
    fn jump_limits_apply_whatever_the_old_report_says() {
        let same = report(vec![joint(10.0, 0.3, 9.0)]);
        let phi = Q::PhiFrenet;
        assert_eq!(
            reasons(&same, &same, FailOn::None, &[(phi, 0.2)]),
            [Reason::MaxJump {
                quantity: phi,
                jump: 0.3,
                limit: 0.2
            }]
        );
        assert_eq!(reasons(&same, &same, FailOn::Any, &[(phi, 0.3)]), []);
        // An undefined jump is not bounded.
        assert_eq!(
            reasons(&same, &same, FailOn::Any, &[(Q::BalanceSpeedTrack, 0.0)]),
            []
        );
        // A removed joint is not in the new report, so no limit applies to it.
        let none = report(vec![]);
        assert_eq!(reasons(&same, &none, FailOn::None, &[(phi, 0.2)]), []);
    }

    #[test]
    fn quantity_values_parse_with_clear_errors() {
        assert_eq!(
            parse_quantity_value("phi_frenet=0.2"),
            Ok((Q::PhiFrenet, 0.2))
        );
        assert_eq!(parse_quantity_value(" c_v = 1e-4 "), Ok((Q::CV, 1e-4)));
        let e = parse_quantity_value("phi=0.2").unwrap_err();
        assert!(
            e.starts_with("`phi` is not a report quantity: expected one of c_h, c_v"),
            "{e}"
        );
        assert!(parse_quantity_value("phi_frenet")
            .unwrap_err()
            .contains("NAME=VALUE"));
        assert!(parse_quantity_value("c_v=-1")
            .unwrap_err()
            .contains("non-negative"));
        assert!(parse_quantity_value("c_v=x")
            .unwrap_err()
            .contains("not a number"));
    }
}
