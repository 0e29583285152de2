//! Generated segment tables of realistic main-line layout, for benchmarks and tests.
//!
//! The layout repeats tangent → spiral → curve → spiral with lengths, radii
//! and cant drawn from ranges common on main lines (radii 400–3000 m, cant for
//! a 120 km/h design speed capped at 150 mm, spirals 60–150 m), with the grade
//! changing at about one point in three (|grade| ≤ 1.5 %), so spirals and curves
//! with a vertical curvature occur too. A seed makes a table reproducible.
//!
//! Built with the `synthetic` feature only (the tests, benchmarks and
//! examples turn it on through their dev-dependency on trackprep itself).

pub mod network;

use crate::input::{Location, TablePoint};

/// A small deterministic generator (xorshift64*) with uniform and normal
/// draws: layout variety and measurement noise, reproducible from a seed.
/// The one generator of trackprep's tests and benchmarks.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator seeded with `seed` (any value, 0 included).
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Uniform in (0, 1): never 0, for logarithms.
    pub fn uniform(&mut self) -> f64 {
        self.next_f64() + 0.5 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// A table at least `length` metres long, reproducible from `seed`.
pub fn main_line(length: f64, seed: u64) -> Vec<TablePoint> {
    let mut rng = Rng::new(seed);
    let mut points = Vec::new();
    let mut s = 0.0;
    let mut theta = 0.0;
    let mut push = |s: f64, c: f64, e: f64, theta: f64| {
        points.push(TablePoint {
            s,
            curvature: c,
            superelevation: e,
            theta,
            origin: Location::default(),
        })
    };
    push(0.0, 0.0, 0.0, 0.0);
    let design_speed: f64 = 120.0 / 3.6;
    while s < length {
        let next_theta = |rng: &mut Rng, theta: f64| {
            if rng.next_f64() < 1.0 / 3.0 {
                rng.range(-0.015, 0.015).atan()
            } else {
                theta
            }
        };
        // Tangent.
        s += rng.range(300.0, 2000.0);
        theta = next_theta(&mut rng, theta);
        push(s, 0.0, 0.0, theta);
        // Spiral into a curve, left or right.
        let radius = rng.range(400.0, 3000.0);
        let sign = if rng.next_f64() < 0.5 { 1.0 } else { -1.0 };
        let c = sign / radius;
        let cant = (1.5 * design_speed * design_speed / (9.81 * radius)).min(0.15) * sign;
        s += rng.range(60.0, 150.0);
        theta = next_theta(&mut rng, theta);
        push(s, c, cant, theta);
        // Curve body, then the spiral out to the next tangent.
        s += rng.range(200.0, 1500.0);
        push(s, c, cant, theta);
        s += rng.range(60.0, 150.0);
        theta = next_theta(&mut rng, theta);
        push(s, 0.0, 0.0, theta);
    }
    points
}

/// Standard deviations of the synthetic measurement noise of [`survey`]:
/// curvature [1/m], cant [m], θ [rad].
pub const SURVEY_NOISE: [f64; 3] = [3e-5, 2e-3, 2e-4];

/// C, e and θ of `table` at `s`, linear between its points (held at the ends).
pub fn table_at(table: &[TablePoint], s: f64) -> [f64; 3] {
    let k = table
        .partition_point(|p| p.s <= s)
        .clamp(1, table.len() - 1);
    let (a, b) = (&table[k - 1], &table[k]);
    let w = ((s - a.s) / (b.s - a.s)).clamp(0.0, 1.0);
    let lerp = |x: f64, y: f64| x + (y - x) * w;
    [
        lerp(a.curvature, b.curvature),
        lerp(a.superelevation, b.superelevation),
        lerp(a.theta, b.theta),
    ]
}

/// A survey of `table`: `count` samples `ds` metres apart, stationed from
/// `start`, with normal noise of [`SURVEY_NOISE`] × `scale` drawn from `seed`;
/// each sample located on its own line of a CSV file (line 2 on).
pub fn survey(
    table: &[TablePoint],
    count: usize,
    ds: f64,
    start: f64,
    scale: f64,
    seed: u64,
) -> Vec<TablePoint> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|i| {
            let s = i as f64 * ds;
            let v = table_at(table, s);
            TablePoint {
                s: start + s,
                curvature: v[0] + scale * SURVEY_NOISE[0] * rng.normal(),
                superelevation: v[1] + scale * SURVEY_NOISE[1] * rng.normal(),
                theta: v[2] + scale * SURVEY_NOISE[2] * rng.normal(),
                origin: Location {
                    line: i as u64 + 2,
                    s_column: 1,
                    curvature_column: 2,
                    superelevation_column: 3,
                },
            }
        })
        .collect()
}

/// A table as CSV text with the SI columns `s,curvature,superelevation,theta`.
pub fn to_csv(points: &[TablePoint]) -> String {
    let rows: Vec<crate::input::TableRow> = points.iter().copied().map(Into::into).collect();
    crate::input::csv::table_text(&rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{validate::check_points, Settings};

    #[test]
    fn generated_tables_are_valid_and_reproducible() {
        let a = main_line(50_000.0, 7);
        assert_eq!(a, main_line(50_000.0, 7));
        assert_ne!(a, main_line(50_000.0, 8));
        assert!(a.last().unwrap().s >= 50_000.0);
        check_points(std::path::Path::new("gen"), &a, &Settings::default()).unwrap();
        assert!(a
            .windows(2)
            .any(|w| w[0].theta != w[1].theta && w[0].curvature != w[1].curvature));
    }
}
