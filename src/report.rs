//! The discontinuity report: left- and right-hand limits at every joint and their jumps (SPEC section 4).

use crate::geometry::{Changed, SegmentKind, State, Track};

/// A quantity of the report: its column stem, unit, meaning and how to read it from a [`State`].
pub struct Quantity {
    /// Column stem: `<name>_left`, `<name>_right`, `<name>_jump`.
    pub name: &'static str,
    /// SI unit, `1` for dimensionless.
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// The value, `None` where undefined.
    pub value: fn(&State) -> Option<f64>,
}

/// The report's quantities, in the SPEC's column order.
pub const QUANTITIES: [Quantity; 14] = [
    Quantity {
        name: "c_h",
        unit: "1/m",
        description: "horizontal curvature C_H",
        value: |s| Some(s.c_h),
    },
    Quantity {
        name: "c_v",
        unit: "1/m",
        description: "vertical curvature C_V",
        value: |s| Some(s.c_v),
    },
    Quantity {
        name: "kappa",
        unit: "1/m",
        description: "signed curvature κ (P1-4)",
        value: |s| Some(s.kappa),
    },
    Quantity {
        name: "phi_frenet",
        unit: "rad",
        description: "Frenet bank angle (P1-9)",
        value: |s| Some(s.phi_frenet),
    },
    Quantity {
        name: "phi_linear",
        unit: "rad",
        description: "track bank angle φ_t",
        value: |s| Some(s.phi_linear),
    },
    Quantity {
        name: "tau_frenet",
        unit: "1/m",
        description: "torsion with the Frenet bank angle (P1-4)",
        value: |s| Some(s.tau_frenet),
    },
    Quantity {
        name: "tau_linear",
        unit: "1/m",
        description: "torsion with the track bank angle",
        value: |s| Some(s.tau_linear),
    },
    Quantity {
        name: "n_z",
        unit: "1",
        description: "z of the Frenet normal",
        value: |s| Some(s.normal[2]),
    },
    Quantity {
        name: "n_z_linear",
        unit: "1",
        description: "z of the track normal",
        value: |s| Some(s.n_z_linear),
    },
    Quantity {
        name: "balance_speed_frenet",
        unit: "m/s",
        description: "balance speed from the Frenet bank angle (P1-7)",
        value: |s| s.balance_speed_frenet,
    },
    Quantity {
        name: "balance_speed_linear",
        unit: "m/s",
        description: "balance speed from the track bank angle",
        value: |s| s.balance_speed_linear,
    },
    Quantity {
        name: "balance_speed_track",
        unit: "m/s",
        description: "practical balance speed √(g tan φ_t / C_H)",
        value: |s| s.balance_speed_track,
    },
    Quantity {
        name: "c_h_rate",
        unit: "1/m²",
        description: "dC_H/ds, the slope a transition shape smooths",
        value: |s| Some(s.c_h_rate),
    },
    Quantity {
        name: "phi_linear_rate",
        unit: "rad/m",
        description: "dφ_t/ds",
        value: |s| Some(s.phi_linear_rate),
    },
];

/// The index in [`QUANTITIES`] of the quantity called `name`.
pub fn quantity_index(name: &str) -> Option<usize> {
    QUANTITIES.iter().position(|q| q.name == name)
}

/// One joint: an interior breakpoint, where one segment ends and the next begins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Index of the joint's point in the merged list of breakpoints (the first joint is 1).
    pub index: usize,
    /// Arc length [m].
    pub s: f64,
    /// Station [m].
    pub station: f64,
    /// Which layouts change here.
    pub changed: Changed,
    /// Kind of the segment ending here.
    pub left_kind: SegmentKind,
    /// Kind of the segment starting here.
    pub right_kind: SegmentKind,
    /// Left-hand limits (end of the left segment).
    pub left: State,
    /// Right-hand limits (start of the right segment).
    pub right: State,
}

impl Joint {
    /// right − left of a quantity, `None` if either side is undefined.
    pub fn jump(&self, q: &Quantity) -> Option<f64> {
        Some((q.value)(&self.right)? - (q.value)(&self.left)?)
    }

    /// The joint as a row of the report.
    pub fn row(&self) -> JointRow {
        let mut values = [[None; 3]; QUANTITIES.len()];
        for (v, q) in values.iter_mut().zip(&QUANTITIES) {
            *v = [(q.value)(&self.left), (q.value)(&self.right), self.jump(q)];
        }
        JointRow {
            index: self.index,
            s: self.s,
            left_kind: self.left_kind,
            right_kind: self.right_kind,
            values,
            station: Some(self.station),
            changed: Some(self.changed),
        }
    }
}

/// One row of the discontinuity report, as written to and read from files.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRow {
    /// Index of the joint's point in the table.
    pub index: usize,
    /// Arc length [m].
    pub s: f64,
    /// Kind of the segment ending here.
    pub left_kind: SegmentKind,
    /// Kind of the segment starting here.
    pub right_kind: SegmentKind,
    /// Per quantity of [`QUANTITIES`]: left, right and jump (`None` where undefined).
    pub values: [[Option<f64>; 3]; QUANTITIES.len()],
    /// Station [m], where the report gives it.
    pub station: Option<f64>,
    /// Which layouts change here, where the report gives it.
    pub changed: Option<Changed>,
}

/// The sides of a report value, in column order.
pub const SIDES: [&str; 3] = ["left", "right", "jump"];

impl JointRow {
    /// The value of quantity `name` on `side` (0 left, 1 right, 2 jump).
    pub fn value(&self, name: &str, side: usize) -> Option<f64> {
        let i = QUANTITIES.iter().position(|q| q.name == name)?;
        self.values[i][side]
    }
}

/// Every joint of the track, in order.
pub fn joints(track: &Track) -> Vec<Joint> {
    let segments = track.segments();
    (1..segments.len())
        .filter_map(|k| {
            let (left, right) = track.joint_limits(k)?;
            Some(Joint {
                index: k,
                s: segments[k].s_start,
                station: segments[k].station_start,
                changed: segments[k].changed,
                left_kind: segments[k - 1].kind,
                right_kind: segments[k].kind,
                left,
                right,
            })
        })
        .collect()
}

/// A number with four significant digits for people: fixed where that reads well, else with an exponent.
pub(crate) fn human(x: Option<f64>) -> String {
    match x {
        None => "—".to_string(),
        Some(0.0) => "0".to_string(),
        Some(x) if (1e-3..1e5).contains(&x.abs()) => {
            let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
            format!("{x:+.digits$}")
        }
        Some(x) => format!("{x:+.3e}"),
    }
}

/// Rows of cells as text columns padded to their widest cell, two spaces apart.
pub fn aligned<const N: usize>(rows: &[[String; N]]) -> String {
    let mut widths = [0usize; N];
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut text = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .zip(widths)
            .map(|(cell, w)| format!("{cell}{}", " ".repeat(w - cell.chars().count())))
            .collect();
        text.push_str(cells.join("  ").trim_end());
        text.push('\n');
    }
    text
}

/// A short table of the joints for the terminal: kinds on each side and the
/// jumps of φ_frenet, C_V, τ_frenet and the balance speeds.
pub fn summary(joints: &[JointRow]) -> String {
    let jump = |j: &JointRow, name: &str| human(j.value(name, 2));
    let header = [
        "joint",
        "s [m]",
        "left → right",
        "Δφ_frenet [rad]",
        "ΔC_V [1/m]",
        "Δτ_frenet [1/m]",
        "Δv_frenet [m/s]",
        "Δv_track [m/s]",
    ];
    let mut rows: Vec<[String; 8]> = vec![header.map(String::from)];
    for j in joints {
        rows.push([
            j.index.to_string(),
            crate::number::format_f64(j.s),
            format!("{} → {}", j.left_kind.name(), j.right_kind.name()),
            jump(j, "phi_frenet"),
            jump(j, "c_v"),
            jump(j, "tau_frenet"),
            jump(j, "balance_speed_frenet"),
            jump(j, "balance_speed_track"),
        ]);
    }
    let mut text = aligned(&rows);
    if joints.is_empty() {
        text.push_str("(no joints: the table has a single segment)\n");
    }
    text
}
