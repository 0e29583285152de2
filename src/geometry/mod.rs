//! Track geometry: the alignment's three layouts ([`alignment`]) of
//! elements ([`element`]), their laws ([`laws`], [`shape`]), Euler-angle
//! frames ([`frame`]), the SPEC quantities at a point ([`quantities`]), one
//! segment's closed forms ([`segment`]) and the whole track ([`track`]).
//!
//! Conventions are SPEC section 2: frame A(ψ, θ, φ) = R_z(ψ)·R_y(−θ)·R_x(−φ),
//! ψ' = C_H cosθ, θ' = C_V, r(s) = r0 + ∫ t ds. Geometry has its own plain
//! types: no files, no line numbers.

pub mod alignment;
pub mod element;
pub mod frame;
pub mod jet;
pub mod laws;
pub mod limits;
pub mod offset;
pub mod placement;
pub mod polynomial;
pub mod quadrature;
pub mod quantities;
pub mod segment;
pub mod shape;
pub mod track;

pub use alignment::{Alignment, TrackSettings};
pub use frame::{normal, quaternion, tangent};
pub use segment::{Changed, Limit, Segment, SegmentKind, State};
pub use track::Track;
