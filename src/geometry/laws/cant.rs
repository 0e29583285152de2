//! The cant law of one element and the track bank angle it gives.

use super::fraction;
use crate::geometry::element::{BankFormula, BankInterpolation, CantLaw, Element};
use crate::geometry::jet::Jet;
use crate::geometry::shape::Shape;

/// The cant law of one element and the bank angle it gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cant {
    start: f64,
    end: f64,
    law: CantLaw,
    phi: [f64; 2],
    interpolation: BankInterpolation,
    formula: BankFormula,
    base: f64,
}

impl Cant {
    fn length(&self) -> f64 {
        self.end - self.start
    }

    /// The law of `element` with the settings that turn cant into a bank angle.
    pub fn new(
        element: &Element<CantLaw>,
        interpolation: BankInterpolation,
        formula: BankFormula,
        base: f64,
    ) -> Self {
        Cant {
            start: element.start,
            end: element.end,
            law: element.law,
            phi: [
                formula.bank_angle(element.law.start, base),
                formula.bank_angle(element.law.end, base),
            ],
            interpolation,
            formula,
            base,
        }
    }

    /// Whether φ_t is linear in the station.
    pub fn is_linear(&self) -> bool {
        if self.law.polynomial.is_some() {
            return false;
        }
        (self.law.shape == Shape::Linear
            && matches!(
                self.interpolation,
                BankInterpolation::Angle | BankInterpolation::IfcOpenShell
            ))
            || self.law.start == self.law.end
    }

    /// The cant e at `station` [m].
    pub fn cant(&self, station: f64) -> f64 {
        let x = fraction(station, self.start, self.end);
        if let Some(p) = self.law.polynomial {
            return p.value(x);
        }
        match self.interpolation {
            BankInterpolation::Cant => self.law.shape.blend(self.law.start, self.law.end, x),
            // e follows from the interpolated angle: sin φ_t = e/B (or tan).
            BankInterpolation::Angle | BankInterpolation::IfcOpenShell => {
                let phi = self.law.shape.blend(self.phi[0], self.phi[1], x);
                match self.formula {
                    BankFormula::Asin => self.base * phi.sin(),
                    BankFormula::Atan => self.base * phi.tan(),
                }
            }
        }
    }

    /// de/d(station) at `station` [m/m].
    pub fn cant_rate(&self, station: f64) -> f64 {
        let x = fraction(station, self.start, self.end);
        if let Some(p) = self.law.polynomial {
            return p.slope(x) / self.length();
        }
        let shape = self.law.shape;
        match self.interpolation {
            BankInterpolation::Cant => {
                (self.law.end - self.law.start) * shape.slope(x) / self.length()
            }
            BankInterpolation::Angle | BankInterpolation::IfcOpenShell => {
                let (phi, rate) = self.bank(station);
                match self.formula {
                    BankFormula::Asin => self.base * phi.cos() * rate,
                    BankFormula::Atan => self.base * rate / (phi.cos() * phi.cos()),
                }
            }
        }
    }

    /// Station where the law's second derivative jumps (the middle of a Helmert ramp).
    pub fn kink(&self) -> Option<f64> {
        (self.law.polynomial.is_none()
            && self.law.shape == Shape::Helmert
            && self.law.start != self.law.end)
            .then(|| (self.start + self.end) / 2.0)
    }

    /// e/B at the element's start and end (the Viennese bend's ψ).
    pub fn end_ratios(&self) -> (f64, f64) {
        (self.law.start / self.base, self.law.end / self.base)
    }

    /// φ_t and dφ_t/d(station) at `station`.
    pub fn bank(&self, station: f64) -> (f64, f64) {
        let x = fraction(station, self.start, self.end);
        if let Some(p) = self.law.polynomial {
            let e = p.value(x);
            return (
                self.formula.bank_angle(e, self.base),
                self.formula.bank_angle_per_cant(e, self.base) * p.slope(x) / self.length(),
            );
        }
        let shape = self.law.shape;
        match self.interpolation {
            BankInterpolation::Angle | BankInterpolation::IfcOpenShell => (
                shape.blend(self.phi[0], self.phi[1], x),
                (self.phi[1] - self.phi[0]) * shape.slope(x) / self.length(),
            ),
            BankInterpolation::Cant => {
                let e = shape.blend(self.law.start, self.law.end, x);
                let de = (self.law.end - self.law.start) * shape.slope(x) / self.length();
                (
                    self.formula.bank_angle(e, self.base),
                    self.formula.bank_angle_per_cant(e, self.base) * de,
                )
            }
        }
    }
}

impl Cant {
    /// φ_t with its first and second derivatives with respect to the
    /// station at `station`: what the rails' and trajectories' curvatures
    /// need (SPEC section 7).
    pub fn bank_jet(&self, station: f64) -> Jet {
        let x = fraction(station, self.start, self.end);
        let l = self.length();
        // e(station) as a jet, where the law is one in e; φ_t = f(e).
        let of_cant = |e: Jet| {
            let f1 = self.formula.bank_angle_per_cant(e.v, self.base);
            let f2 = self.formula.bank_angle_per_cant_second(e.v, self.base);
            Jet::new(
                self.formula.bank_angle(e.v, self.base),
                f1 * e.d1,
                f1 * e.d2 + f2 * e.d1 * e.d1,
            )
        };
        if let Some(p) = self.law.polynomial {
            return of_cant(Jet::new(p.value(x), p.slope(x) / l, p.second(x) / (l * l)));
        }
        let shape = self.law.shape;
        let blend = |a: f64, b: f64| {
            Jet::new(
                shape.blend(a, b, x),
                (b - a) * shape.slope(x) / l,
                (b - a) * shape.curvature(x) / (l * l),
            )
        };
        match self.interpolation {
            BankInterpolation::Angle | BankInterpolation::IfcOpenShell => {
                blend(self.phi[0], self.phi[1])
            }
            BankInterpolation::Cant => of_cant(blend(self.law.start, self.law.end)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::laws::el;

    #[test]
    fn cant_follows_its_shape_in_cant_or_in_angle() {
        let e = el(
            0.0,
            100.0,
            CantLaw {
                start: 0.0,
                end: 0.15,
                shape: Shape::Bloss,
                polynomial: None,
            },
        );
        let by_cant = Cant::new(&e, BankInterpolation::Cant, BankFormula::Asin, 1.5);
        let by_angle = Cant::new(&e, BankInterpolation::Angle, BankFormula::Asin, 1.5);
        for x in [0.0, 25.0, 50.0, 80.0, 100.0] {
            let expect = 0.15 * Shape::Bloss.value(x / 100.0);
            assert!((by_cant.cant(x) - expect).abs() < 1e-16);
            assert!((by_cant.bank(x).0 - (expect / 1.5).asin()).abs() < 1e-16);
            let fd = (by_angle.bank(x + 1e-4).0 - by_angle.bank(x - 1e-4).0) / 2e-4;
            if x > 0.0 && x < 100.0 {
                assert!((by_angle.bank(x).1 - fd).abs() < 1e-10);
                let fd = (by_cant.bank(x + 1e-4).0 - by_cant.bank(x - 1e-4).0) / 2e-4;
                assert!((by_cant.bank(x).1 - fd).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn the_bank_jet_is_the_bank_angle_with_its_derivatives() {
        for polynomial in [
            None,
            crate::geometry::polynomial::Polynomial::new(&[0.0, 0.02, 0.1, -0.05]),
        ] {
            let e = el(
                0.0,
                80.0,
                CantLaw {
                    start: 0.0,
                    end: 0.15,
                    shape: Shape::Bloss,
                    polynomial,
                },
            );
            for interpolation in [BankInterpolation::Cant, BankInterpolation::Angle] {
                for formula in [BankFormula::Asin, BankFormula::Atan] {
                    let c = Cant::new(&e, interpolation, formula, 1.5);
                    for x in [10.0, 33.0, 71.0] {
                        let j = c.bank_jet(x);
                        let h = 1e-3;
                        let (phi, rate) = c.bank(x);
                        assert_eq!(j.v, phi);
                        assert!((j.d1 - rate).abs() < 1e-15, "{interpolation:?} {formula:?}");
                        let fd = (c.bank(x + h).1 - c.bank(x - h).1) / (2.0 * h);
                        assert!((j.d2 - fd).abs() < 1e-10, "{} {fd}", j.d2);
                    }
                }
            }
        }
    }
}
