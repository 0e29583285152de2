//! The joints report's columns (SPEC section 4), defined once: the key
//! columns, then per quantity [`Q`] its left-hand limit, right-hand limit and
//! jump ([`Side`]), then the station, what changes and the closure
//! ([`JointColumn`]). The CSV header and rows, the MCAP schema and records,
//! the Parquet schema and metadata and the Python package's columns are
//! derived from here; [`JointRow`] is a joint as files hold it.

use super::{Col, ColumnInfo, Unit};
use crate::geometry::{Changed, SegmentKind, State};

/// A quantity of the report: its column stem, unit, meaning and how to read it from a [`State`].
#[derive(Debug, Clone, Copy)]
pub struct Quantity {
    /// Column stem: `<name>_left`, `<name>_right`, `<name>_jump`.
    pub name: &'static str,
    /// SI unit.
    pub unit: Unit,
    /// What it is.
    pub description: &'static str,
    /// The value, `None` where undefined.
    pub value: fn(&State) -> Option<f64>,
}

/// Defines the report's quantities once: the [`Q`] names and the table of
/// [`QUANTITIES`] (name, unit, meaning, value of a state), in column order.
macro_rules! joint_quantities {
    ($($id:ident: $name:literal, $unit:ident, $description:literal, $value:expr;)*) => {
        /// A quantity of the joints report, in column order: index
        /// [`JointRow::values`] and [`QUANTITIES`] with [`Q::index`].
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[allow(missing_docs)]
        pub enum Q {
            $($id),*
        }

        impl Q {
            /// Every quantity, in column order.
            pub const ALL: [Q; [$(Q::$id),*].len()] = [$(Q::$id),*];
        }

        /// The report's quantities, in the SPEC's column order.
        pub static QUANTITIES: [Quantity; Q::COUNT] = [
            $(Quantity {
                name: $name,
                unit: Unit::$unit,
                description: $description,
                value: $value,
            },)*
        ];
    };
}

joint_quantities! {
    CH: "c_h", PerMetre, "horizontal curvature C_H", |s| Some(s.c_h);
    CV: "c_v", PerMetre, "vertical curvature C_V", |s| Some(s.c_v);
    Kappa: "kappa", PerMetre, "signed curvature κ (P1-4)", |s| Some(s.kappa);
    PhiFrenet: "phi_frenet", Radian, "Frenet bank angle (P1-9)", |s| Some(s.phi_frenet);
    PhiLinear: "phi_linear", Radian, "track bank angle φ_t", |s| Some(s.phi_linear);
    TauFrenet: "tau_frenet", PerMetre, "torsion with the Frenet bank angle (P1-4)", |s| Some(s.tau_frenet);
    TauLinear: "tau_linear", PerMetre, "torsion with the track bank angle", |s| Some(s.tau_linear);
    NZ: "n_z", Dimensionless, "z of the Frenet normal", |s| Some(s.normal[2]);
    NZLinear: "n_z_linear", Dimensionless, "z of the track normal", |s| Some(s.n_z_linear);
    BalanceSpeedFrenet: "balance_speed_frenet", MetrePerSecond, "balance speed from the Frenet bank angle (P1-7)", |s| s.balance_speed_frenet;
    BalanceSpeedLinear: "balance_speed_linear", MetrePerSecond, "balance speed from the track bank angle", |s| s.balance_speed_linear;
    BalanceSpeedTrack: "balance_speed_track", MetrePerSecond, "practical balance speed √(g tan φ_t / C_H)", |s| s.balance_speed_track;
    CHRate: "c_h_rate", PerMetreSquared, "dC_H/ds, the slope a transition shape smooths", |s| Some(s.c_h_rate);
    PhiLinearRate: "phi_linear_rate", RadianPerMetre, "dφ_t/ds", |s| Some(s.phi_linear_rate);
}

impl Q {
    /// Number of quantities.
    pub const COUNT: usize = Q::ALL.len();

    /// Position in [`Q::ALL`] and [`QUANTITIES`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The quantity's entry in [`QUANTITIES`].
    pub fn quantity(self) -> &'static Quantity {
        &QUANTITIES[self as usize]
    }

    /// Column stem: `c_h`, `phi_frenet`, ….
    pub fn name(self) -> &'static str {
        self.quantity().name
    }

    /// SI unit.
    pub fn unit(self) -> Unit {
        self.quantity().unit
    }

    /// What it is.
    pub fn description(self) -> &'static str {
        self.quantity().description
    }

    /// The value at `state`, `None` where undefined.
    pub fn value(self, state: &State) -> Option<f64> {
        (self.quantity().value)(state)
    }

    /// The quantity called `name`, for input boundaries (a user's
    /// `--tol NAME=…`, a file's header).
    pub fn from_name(name: &str) -> Option<Q> {
        Q::ALL.into_iter().find(|q| q.name() == name)
    }

    /// The node column of the same quantity, where the node file has one.
    pub fn node_column(self) -> Option<Col> {
        Some(match self {
            Q::CH => Col::CH,
            Q::CV => Col::CV,
            Q::Kappa => Col::Kappa,
            Q::PhiFrenet => Col::PhiFrenet,
            Q::PhiLinear => Col::PhiLinear,
            Q::TauFrenet => Col::TauFrenet,
            Q::TauLinear => Col::TauLinear,
            Q::NZ => Col::NZ,
            Q::NZLinear => Col::NZLinear,
            Q::BalanceSpeedFrenet => Col::BalanceSpeedFrenet,
            Q::BalanceSpeedLinear => Col::BalanceSpeedLinear,
            Q::BalanceSpeedTrack => Col::BalanceSpeedTrack,
            Q::CHRate | Q::PhiLinearRate => return None,
        })
    }

    /// The names, comma-separated, for messages.
    pub fn names() -> String {
        Q::ALL.map(Q::name).join(", ")
    }
}

impl std::str::FromStr for Q {
    type Err = String;

    /// A quantity by its name; the error names the valid ones.
    fn from_str(text: &str) -> Result<Q, String> {
        Q::from_name(text).ok_or_else(|| {
            format!(
                "`{text}` is not a report quantity: expected one of {}",
                Q::names()
            )
        })
    }
}

/// One of the three values a report gives per quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The left-hand limit (end of the segment that ends at the joint).
    Left,
    /// The right-hand limit (start of the segment that starts there).
    Right,
    /// right − left.
    Jump,
}

impl Side {
    /// The three sides in the report's column order.
    pub const ALL: [Side; 3] = [Side::Left, Side::Right, Side::Jump];

    /// The column suffix: `left`, `right` or `jump`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
            Side::Jump => "jump",
        }
    }

    /// Position in [`Side::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The report column of quantity `q` on `side`, e.g. `phi_frenet_jump`.
pub fn column_name(q: Q, side: Side) -> String {
    format!("{}_{}", q.name(), side.name())
}

/// A column of the joints report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointColumn {
    /// `joint`: the index of the joint's point in the merged list of breakpoints (1-based).
    Joint,
    /// `s`: arc length [m].
    S,
    /// `left_kind`: kind of the segment ending at the joint.
    LeftKind,
    /// `right_kind`: kind of the segment starting there.
    RightKind,
    /// `<q>_<side>`: a quantity's limit or jump.
    Value(Q, Side),
    /// `station` [m].
    Station,
    /// `changed`: which layouts change there (`horizontal`, `vertical`, `cant`, joined by `+`).
    Changed,
    /// `closure_position` [m]: of an alignment file, the misfit of the stated
    /// start (with stated placement, what the segment before takes up).
    ClosurePosition,
    /// `closure_direction` [rad]: of an alignment file, the misfit of the
    /// stated direction (with stated placement, the kink at the joint).
    ClosureDirection,
}

impl JointColumn {
    /// The key columns that start every report, before the quantities.
    pub const KEYS: [JointColumn; 4] = [
        JointColumn::Joint,
        JointColumn::S,
        JointColumn::LeftKind,
        JointColumn::RightKind,
    ];

    /// The columns that end a report after the quantities.
    pub const TRAILERS: [JointColumn; 4] = [
        JointColumn::Station,
        JointColumn::Changed,
        JointColumn::ClosurePosition,
        JointColumn::ClosureDirection,
    ];

    /// Every column, in file order.
    pub fn all() -> impl Iterator<Item = JointColumn> {
        let values = Q::ALL
            .into_iter()
            .flat_map(|q| Side::ALL.map(|side| JointColumn::Value(q, side)));
        JointColumn::KEYS
            .into_iter()
            .chain(values)
            .chain(JointColumn::TRAILERS)
    }

    /// The name in the header.
    pub fn name(self) -> std::borrow::Cow<'static, str> {
        match self {
            JointColumn::Value(q, side) => column_name(q, side).into(),
            other => other.key_name().expect("a named column").into(),
        }
    }

    /// The name of a column other than a quantity's.
    fn key_name(self) -> Option<&'static str> {
        Some(match self {
            JointColumn::Joint => "joint",
            JointColumn::S => "s",
            JointColumn::LeftKind => "left_kind",
            JointColumn::RightKind => "right_kind",
            JointColumn::Station => "station",
            JointColumn::Changed => "changed",
            JointColumn::ClosurePosition => "closure_position",
            JointColumn::ClosureDirection => "closure_direction",
            JointColumn::Value(..) => return None,
        })
    }

    /// The column called `name`, for reading a header.
    pub fn from_name(name: &str) -> Option<JointColumn> {
        if let Some(c) = JointColumn::KEYS
            .into_iter()
            .chain(JointColumn::TRAILERS)
            .find(|c| c.key_name() == Some(name))
        {
            return Some(c);
        }
        let (q, side) = name.rsplit_once('_')?;
        let side = Side::ALL.into_iter().find(|s| s.name() == side)?;
        Some(JointColumn::Value(Q::from_name(q)?, side))
    }

    /// SI unit.
    pub fn unit(self) -> Unit {
        match self {
            JointColumn::S | JointColumn::Station | JointColumn::ClosurePosition => Unit::Metre,
            JointColumn::ClosureDirection => Unit::Radian,
            JointColumn::Value(q, _) => q.unit(),
            JointColumn::Joint
            | JointColumn::LeftKind
            | JointColumn::RightKind
            | JointColumn::Changed => Unit::Dimensionless,
        }
    }

    /// What it holds.
    pub fn description(self) -> String {
        match self {
            JointColumn::Joint => {
                "index of the joint's point in the merged list of breakpoints".into()
            }
            JointColumn::S => "arc length".into(),
            JointColumn::LeftKind => "kind of the segment ending at the joint".into(),
            JointColumn::RightKind => "kind of the segment starting at the joint".into(),
            JointColumn::Value(q, side) => {
                let what = match side {
                    Side::Left => "left-hand limit",
                    Side::Right => "right-hand limit",
                    Side::Jump => "right − left",
                };
                format!("{}, {what}", q.description())
            }
            JointColumn::Station => "station of the joint".into(),
            JointColumn::Changed => {
                "which layouts change at the joint: horizontal, vertical, cant, joined by +".into()
            }
            JointColumn::ClosurePosition => "of an alignment file: distance from the end of the \
                track before, as placed, to the stated start of the horizontal segment starting \
                here: with stated placement what the segment before takes up inside it, with \
                integrated placement the distance from the one integrated curve"
                .into(),
            JointColumn::ClosureDirection => "of an alignment file: stated direction of the \
                horizontal segment starting here minus the direction of the track before, as \
                placed: with stated placement the kink of the track at the joint (ψ right − left), \
                with integrated placement the misfit to the one integrated curve"
                .into(),
        }
    }
}

/// The joints report's columns for tables and docs.
pub fn column_info() -> Vec<ColumnInfo> {
    JointColumn::all()
        .map(|c| ColumnInfo {
            name: c.name().into_owned(),
            unit: c.unit(),
            description: c.description(),
        })
        .collect()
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
    /// Per quantity ([`Q::index`]): left, right and jump ([`Side::index`]),
    /// `None` where undefined.
    pub values: [[Option<f64>; 3]; Q::COUNT],
    /// Station [m], where the report gives it.
    pub station: Option<f64>,
    /// Which layouts change here, where the report gives it.
    pub changed: Option<Changed>,
    /// Of an alignment file: the misfit of the stated start of the
    /// horizontal segment that starts here against the integrated track,
    /// position [m] and direction [rad] (`None` elsewhere).
    pub closure: Option<[f64; 2]>,
}

impl JointRow {
    /// The value of quantity `q` on `side`, `None` where undefined.
    pub fn value(&self, q: Q, side: Side) -> Option<f64> {
        self.values[q.index()][side.index()]
    }

    /// The jump (right − left) of quantity `q`, `None` where undefined.
    pub fn jump(&self, q: Q) -> Option<f64> {
        self.value(q, Side::Jump)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantities_parse_by_name_and_say_which_names_there_are() {
        assert_eq!(Q::COUNT, 14);
        for q in Q::ALL {
            assert_eq!(q.name().parse::<Q>(), Ok(q));
            assert_eq!(QUANTITIES[q.index()].name, q.name());
        }
        assert_eq!(Q::BalanceSpeedTrack.index(), 11);
        let e = "phi".parse::<Q>().unwrap_err();
        assert!(
            e.starts_with("`phi` is not a report quantity: expected one of c_h, c_v, kappa"),
            "{e}"
        );
    }

    #[test]
    fn columns_read_back_from_their_names() {
        let all: Vec<JointColumn> = JointColumn::all().collect();
        assert_eq!(all.len(), 4 + 3 * Q::COUNT + 4);
        for c in all {
            assert_eq!(JointColumn::from_name(&c.name()), Some(c));
        }
        assert_eq!(
            JointColumn::from_name("c_h_rate_jump"),
            Some(JointColumn::Value(Q::CHRate, Side::Jump))
        );
        assert_eq!(JointColumn::from_name("c_h_rate_up"), None);
        assert_eq!(JointColumn::from_name("phi_jump"), None);
    }
}
