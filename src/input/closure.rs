//! What the import of an alignment file reports beside its tracks: where in
//! the file an item is ([`Source`]), and how far each segment's stated start
//! lies from the track built from the segments before it ([`Closure`]).
//!
//! Plain values, shared by the importers that compute them and the track
//! inputs that carry them.

use crate::geometry::alignment::Placement;
use crate::number::{aligned_columns, format_f64, four_digits};
use crate::report::{Warning, WarningKind};
use std::fmt;

/// Where in its file an item is: an IFC entity (`#123`, on its line) or an
/// XML element (its line).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// An IFC entity instance: its id and the 1-based line it starts on.
    Entity {
        /// The `#N` id.
        id: u64,
        /// The line of the file it starts on.
        line: u64,
    },
    /// An XML element: the 1-based line and column of its start tag.
    Element {
        /// Line.
        line: u64,
        /// Column.
        column: u64,
    },
}

impl Source {
    /// The line the item starts on.
    pub fn line(&self) -> u64 {
        match *self {
            Source::Entity { line, .. } | Source::Element { line, .. } => line,
        }
    }
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Source::Entity { id, .. } => write!(f, "#{id}"),
            Source::Element { line, .. } => write!(f, "line {line}"),
        }
    }
}

/// The misfit between a segment's stated start and the end of the curve integrated up to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closure {
    /// 1-based index of the horizontal segment.
    pub segment: usize,
    /// Its start station [m].
    pub station: f64,
    /// The segment in the file.
    pub source: Source,
    /// Distance from the integrated position to the stated start point [m] (in plan).
    pub distance: f64,
    /// Stated minus integrated direction [rad], in (−π, π].
    pub direction: f64,
    /// The same two misfits [m, rad] against the segment before it alone,
    /// laid out from that segment's own stated start: where the file
    /// contradicts itself, as opposed to what the misfits before carry.
    pub local: [f64; 2],
    /// Whether this is the end the file states for its last segment
    /// (`segment` is then one past the last).
    pub is_end: bool,
    /// The length of the segment before [m] (in stations): the one that
    /// takes the misfit up under stated placement.
    pub length: f64,
}

impl Closure {
    /// Under stated placement, the largest turn of the tangent [rad] and the
    /// largest curvature [1/m] the blend adds inside the segment before,
    /// which the node columns leave out: 1.5|δ|/L and 6|δ|/L² (see
    /// [`crate::geometry::placement`]).
    pub fn blend_bounds(&self) -> [f64; 2] {
        crate::geometry::placement::Blend {
            delta: [self.local[0], 0.0, 0.0],
            start: self.station - self.length,
            length: self.length,
        }
        .bounds()
    }
}

/// The closure of one alignment as a table for the terminal, and its
/// warnings: one for each segment that does not close on the segment before
/// it (misfit above `distance` [m] or `angle` [rad]: the place where the
/// file contradicts itself), and, with `integrated` placement, one where the
/// built track, which carries every misfit before, passes farther than that
/// from a stated start. With `stated` placement each segment starts at its
/// stated start, the segment misfit before it is what the segment before
/// takes up (its position) and the kink at the joint (its direction).
pub fn closure_report(
    label: &str,
    closures: &[Closure],
    distance: f64,
    angle: f64,
    placement: Placement,
) -> (String, Vec<Warning>) {
    let stated = placement == Placement::Stated;
    let human = |x: f64| four_digits(Some(x));
    let heads: [&str; 4] = match stated {
        false => ["track misfit [m]", "[rad]", "segment misfit [m]", "[rad]"],
        true => [
            "integrated misfit [m]",
            "[rad]",
            "taken up [m]",
            "kink [rad]",
        ],
    };
    let mut rows: Vec<Vec<String>> = vec![vec![
        "segment".into(),
        "station [m]".into(),
        "entity".into(),
        heads[0].into(),
        heads[1].into(),
        heads[2].into(),
        heads[3].into(),
    ]];
    if stated {
        // What the blend of the segment before adds, which ψ and C_H leave out.
        rows[0].extend(["blend turn [rad]".into(), "blend C [1/m]".into()]);
    }
    let over = |d: f64, a: f64| d > distance || a.abs() > angle;
    let tolerance =
        format!("tolerance {distance} m, {angle} rad: --closure-tolerance, --closure-angle");
    let mut warnings = Vec::new();
    for c in closures {
        let mut row = vec![
            c.segment.to_string(),
            format_f64(c.station),
            c.source.to_string(),
            human(c.distance),
            human(c.direction),
            human(c.local[0]),
            human(c.local[1]),
        ];
        if stated {
            row.extend(c.blend_bounds().map(human));
        }
        rows.push(row);
        if over(c.local[0], c.local[1]) {
            let what = if c.is_end {
                "the end the file states".to_string()
            } else {
                format!("segment {}", c.segment)
            };
            let misfit = format!("{} m and {} rad", human(c.local[0]), human(c.local[1]));
            let taken = match (stated, c.local[1].abs() > angle) {
                (false, _) => String::new(),
                (true, false) => format!(
                    "; segment {} takes up the {} m inside it (stated placement)",
                    c.segment - 1,
                    human(c.local[0]),
                ),
                (true, true) => format!(
                    "; segment {} takes up the {} m inside it and the track kinks by {} rad at the joint \
                     (stated placement)",
                    c.segment - 1,
                    human(c.local[0]),
                    human(c.local[1])
                ),
            };
            warnings.push(Warning {
                kind: WarningKind::SegmentMisfit,
                scope: Some(label.to_string()),
                text: format!(
                    "{label}: {what} ({}, station {} m) lies {misfit} from the end of segment {} \
                     laid out from its own stated start{taken} ({tolerance})",
                    c.source,
                    format_f64(c.station),
                    c.segment - 1,
                ),
                worst: format!(
                    "{what} ({}, station {} m), {misfit} ({tolerance})",
                    c.source,
                    format_f64(c.station)
                ),
                size: (c.local[0] / distance).max(c.local[1].abs() / angle),
            });
        }
    }
    if closures.is_empty() {
        return (
            format!("closure of {label}: one horizontal segment, no joint to check\n"),
            warnings,
        );
    }
    let worst = |f: &dyn Fn(&Closure) -> f64| {
        closures
            .iter()
            .max_by(|a, b| f(a).total_cmp(&f(b)))
            .expect("not empty")
    };
    let (far, turned) = (worst(&|c| c.distance), worst(&|c| c.direction.abs()));
    // Where no segment is off on its own, small misfits can still add up
    // (along one integrated curve: stated placement starts each segment afresh).
    if !stated && warnings.is_empty() && (over(far.distance, 0.0) || over(0.0, turned.direction)) {
        let place = |c: &Closure| format!("{}, station {} m", c.source, format_f64(c.station));
        let text = format!(
            "{label}: the built track passes {} m from the stated point at {} and turns {} rad from the stated direction at {}: \
             the small misfits of the segments before add up ({tolerance})",
            human(far.distance),
            place(far),
            human(turned.direction.abs()),
            place(turned),
        );
        warnings.push(Warning {
            kind: WarningKind::MisfitsAddUp,
            scope: Some(label.to_string()),
            worst: text.clone(),
            text,
            size: 0.0,
        });
    }
    let points = crate::report::counted(closures.len(), "stated point", "stated points");
    let mut text = match stated {
        false => format!(
            "closure of {label}: {points}, largest misfit {} m, {} rad to the built track, \
             {} m, {} rad to the segment before\n",
            human(far.distance),
            human(turned.direction.abs()),
            human(closures.iter().map(|c| c.local[0]).fold(0.0, f64::max)),
            human(
                closures
                    .iter()
                    .map(|c| c.local[1].abs())
                    .fold(0.0, f64::max)
            ),
        ),
        true => {
            let (taken, kink) = (worst(&|c| c.local[0]), worst(&|c| c.local[1].abs()));
            // The segment that takes a misfit up is the one before the stated point.
            let bound = |k: usize| {
                closures
                    .iter()
                    .map(|c| c.blend_bounds()[k])
                    .fold(0.0, f64::max)
            };
            format!(
                "closure of {label}: {points}, each segment placed at its stated start; largest misfit {} m \
                 taken up in segment {} (before {}), largest kink {} rad (at {}); the blends turn the tangent \
                 by up to {} rad and add up to {} 1/m to the curvature, which ψ and C_H leave out; \
                 integrated from the first point the track would pass {} m, {} rad from them\n",
                human(taken.local[0]),
                taken.segment - 1,
                taken.source,
                human(kink.local[1].abs()),
                kink.source,
                human(bound(0)),
                human(bound(1)),
                human(far.distance),
                human(turned.direction.abs()),
            )
        }
    };
    if closures.len() <= 20 {
        let table = match stated {
            true => aligned_columns(&fixed::<9>(rows)),
            false => aligned_columns(&fixed::<7>(rows)),
        };
        text.push_str(&table);
    }
    (text, warnings)
}

/// The closure of one alignment's profile as a line for the terminal (none
/// without stated heights), and a warning for each vertical segment whose
/// stated start height lies more than `distance` [m] from the end of the one
/// before, laid out from its own stated start (the misfit stated placement
/// takes up inside it). Gradient kinks are listed, not warned about (`angle`
/// is not used): each vertical segment keeps its stated gradient.
pub fn profile_report(
    label: &str,
    closures: &[Closure],
    distance: f64,
    angle: f64,
    placement: Placement,
) -> (String, Vec<Warning>) {
    let human = |x: f64| four_digits(Some(x));
    let Some(taken) = closures
        .iter()
        .max_by(|a, b| a.local[0].total_cmp(&b.local[0]))
    else {
        return (String::new(), Vec::new());
    };
    let kink = closures
        .iter()
        .max_by(|a, b| a.local[1].abs().total_cmp(&b.local[1].abs()))
        .expect("not empty");
    let far = closures
        .iter()
        .max_by(|a, b| a.distance.total_cmp(&b.distance))
        .expect("not empty");
    let mut warnings = Vec::new();
    let tolerance =
        format!("tolerance {distance} m, {angle} rad: --closure-tolerance, --closure-angle");
    // Heights only: a gradient kink is the file's own break of grade, which
    // the profile keeps (each segment starts at its stated gradient).
    let _ = angle;
    for c in closures {
        if c.local[0] > distance {
            let misfit = format!("{} m and {} rad", human(c.local[0]), human(c.local[1]));
            warnings.push(Warning {
                kind: WarningKind::SegmentMisfit,
                scope: Some(label.to_string()),
                text: format!(
                    "{label}: vertical segment {} ({}, station {} m) states a height and gradient {misfit} \
                     from the end of vertical segment {} laid out from its own stated start{} ({tolerance})",
                    c.segment,
                    c.source,
                    format_f64(c.station),
                    c.segment - 1,
                    match (c.is_end, placement) {
                        (true, _) => "; a closing segment: checked, not placed",
                        (false, Placement::Stated) => "; taken up inside that segment (stated placement)",
                        (false, Placement::Integrated) => "",
                    }
                ),
                worst: format!(
                    "vertical segment {} ({}, station {} m), {misfit} ({tolerance})",
                    c.segment,
                    c.source,
                    format_f64(c.station)
                ),
                size: c.local[0] / distance,
            });
        }
    }
    let placed = match placement {
        Placement::Stated => "each vertical segment placed at its stated start height; ",
        Placement::Integrated => "",
    };
    let turn = closures
        .iter()
        .filter(|c| !c.is_end)
        .map(|c| 1.5 * c.local[0] / c.length)
        .fold(0.0, f64::max);
    let text = format!(
        "profile of {label}: {}, {placed}largest height misfit {} m (vertical segment {} before {}), \
         largest gradient kink {} rad (at {}); the blends change the gradient angle by up to {} rad, \
         which θ leaves out; integrated from the first height the profile would pass {} m from them\n",
        crate::report::counted(closures.len(), "stated height", "stated heights"),
        human(taken.local[0]),
        taken.segment - 1,
        taken.source,
        human(kink.local[1].abs()),
        kink.source,
        human(match placement {
            Placement::Stated => turn,
            Placement::Integrated => 0.0,
        }),
        human(far.distance),
    );
    (text, warnings)
}

/// The closure report of an alignment file's track `input` (labelled
/// `label`): the horizontal one ([`closure_report`]) and, with stated
/// placement, the profile's ([`profile_report`]) after it.
pub fn alignment_report(
    label: &str,
    input: &crate::input::TrackInput,
    distance: f64,
    angle: f64,
) -> (String, Vec<Warning>) {
    let placement = input.settings.placement;
    let notes = input.notes.iter().map(|(_, m)| Warning {
        kind: WarningKind::Contradiction,
        scope: Some(label.to_string()),
        text: m.clone(),
        worst: m.clone(),
        size: 0.0,
    });
    let (mut text, mut warnings) =
        closure_report(label, &input.closures, distance, angle, placement);
    if placement == Placement::Stated {
        let (more, also) =
            profile_report(label, &input.profile_closures, distance, angle, placement);
        text.push_str(&more);
        warnings.extend(also);
        if let Some(worst) = input
            .cant_closures
            .iter()
            .max_by(|a, b| a.local[0].total_cmp(&b.local[0]))
        {
            let human = |x: f64| four_digits(Some(x));
            text.push_str(&format!(
                "cant of {label}: {}, largest jump of e {} m (at cant segment {}, {}, station {} m), kept: each segment keeps its stated cant\n",
                crate::report::counted(input.cant_closures.len(), "cant joint", "cant joints"),
                human(worst.local[0]),
                worst.segment,
                worst.source,
                format_f64(worst.station),
            ));
            for c in input.cant_closures.iter().filter(|c| c.local[0] > distance) {
                let text = format!(
                    "{label}: cant segment {} ({}, station {} m) starts {} m of cant away from the end of the one before: the cant jumps there (tolerance {distance} m: --closure-tolerance)",
                    c.segment,
                    c.source,
                    format_f64(c.station),
                    human(c.local[0]),
                );
                warnings.push(Warning {
                    kind: WarningKind::Contradiction,
                    scope: Some(label.to_string()),
                    worst: text.clone(),
                    text,
                    size: c.local[0] / distance,
                });
            }
        }
    }
    warnings.splice(0..0, notes);
    (text, warnings)
}

/// `rows`, each of `N` cells, as arrays.
fn fixed<const N: usize>(rows: Vec<Vec<String>>) -> Vec<[String; N]> {
    rows.into_iter()
        .map(|r| r.try_into().expect("every row has the header's cells"))
        .collect()
}

/// The first segment misfit beyond `limits` (distance [m], angle [rad]) of
/// an alignment file's tracks, as an error at the segment's line: what
/// `--strict` makes of the closure warnings.
pub fn refuse_misfits(
    inputs: &[crate::input::TrackInput],
    alignments: &[crate::input::import::ImportedAlignment],
    limits: (f64, f64),
) -> Result<(), crate::error::InputError> {
    for (input, a) in inputs.iter().zip(alignments) {
        let (_, warnings) = alignment_report(&a.label(), input, limits.0, limits.1);
        if let Some((line, m)) = input.notes.first() {
            return Err(crate::error::InputError::new(
                &input.path,
                *line,
                0,
                format!("{m} (--strict)"),
            ));
        }
        if let Some(w) = warnings.first() {
            let line = input
                .closures
                .iter()
                .chain(&input.profile_closures)
                .find(|c| c.local[0] > limits.0 || c.local[1].abs() > limits.1)
                .map_or(a.source.line(), |c| c.source.line());
            return Err(crate::error::InputError::new(
                &input.path,
                line,
                0,
                format!("{} (--strict)", w.text),
            ));
        }
    }
    Ok(())
}
