//! Motion trajectories on the track surface (SPEC section 7, P1 Appendix A):
//! a point that moves along the track with a lateral offset y(S) from the
//! centreline — hunting, sliding toward the low rail, flange climb — traces
//!
//!   D(S) = r(S) + y(S)·n_t(S),
//!
//! S the centreline's station, n_t the track frame's lateral axis (+ to the
//! left, in the track plane). Per node of the mesh, [`Trajectory::rows`]
//! gives D, its arc length s_D, curvature κ_D and principal normal n_D with
//! respect to s_D, the bank φ_D of its osculating plane, and the specific
//! force at a constant forward speed V = dS/dt:
//!
//!   f = d²D/dt² + g·ẑ = V²·d²D/dS² + g·ẑ,
//!
//! exact, since dD/dt = V·dD/dS and dV/dt = 0 (with s_D as the parameter the
//! point's speed ṡ_D = β·V varies along the curve: V²·D_SS = ṡ_D²·κ_D·n_D +
//! s̈_D·T, the centrifugal term of P1 plus the tangential acceleration
//! s̈_D = V²·β·β_S). Its components along n_t and b_t are the lateral and
//! normal accelerations a vehicle at the point feels, set beside the usual
//! estimate V²·C_H − g·e/B. D and its derivatives come from the track
//! frame's angles and their exact derivatives ([`Segment::frame_jet`],
//! [`offset_point`](crate::geometry::offset::offset_point)); see docs/trajectory.md for the paper's case in numbers.

pub mod offset;
pub mod plot;

pub use crate::columns::trajectory::TrajectoryRow;
pub use offset::{Offset, Spline};

use crate::error::{ArgumentError, Error};
use crate::geometry::jet::split;
use crate::geometry::quadrature::gauss_legendre;
use crate::geometry::quantities::{phi_frenet, Angle};
use crate::geometry::{Segment, Track};
use crate::mesh::{Mesh, Node};
use nalgebra::Vector3;

/// A motion trajectory over the nodes of a track's mesh.
///
/// ```
/// use std::path::Path;
/// use trackprep::input::{read_track, SettingsOverride};
/// use trackprep::trajectory::{Offset, Trajectory};
///
/// let input = read_track(Path::new("data/table1.toml"), &SettingsOverride::default())?;
/// let track = input.track();
/// let offset = Offset::parse("sin:0.005:20")?;
/// let trajectory = Trajectory::new(&track, 1.0, &offset, 100.0 / 3.6)?;
/// let rows: Vec<_> = trajectory.rows().collect();
/// assert_eq!(rows.len(), 79);
/// // On the tangent the hunting sine is the only curvature, A·(2π/L)² at its crests.
/// let crest = 0.005 * (std::f64::consts::TAU / 20.0).powi(2);
/// let tangent = rows.iter().take_while(|r| r.station < 30.0);
/// assert!(tangent.map(|r| r.kappa_d).all(|k| k <= crest * (1.0 + 1e-9)));
/// # Ok::<(), trackprep::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Trajectory<'a> {
    mesh: Mesh<'a>,
    offset: &'a Offset,
    /// The track's canting, with the irregularities of the surface if any.
    canting: crate::rails::Canting,
    /// V = dS/dt [m/s].
    speed: f64,
    /// The track's first station S0.
    start: f64,
}

impl<'a> Trajectory<'a> {
    /// The trajectory of `offset` on `track`, at nodes at most `spacing`
    /// apart (the mesh of `build`), at the forward speed `speed` = dS/dt
    /// [m/s]. An error if the offset does not cover the track or leaves it
    /// (|y| > B/2 anywhere: off the rails), or the speed is not a finite
    /// number ≥ 0.
    pub fn new(
        track: &'a Track,
        spacing: f64,
        offset: &'a Offset,
        speed: f64,
    ) -> Result<Trajectory<'a>, Error> {
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(
                ArgumentError::value("speed", speed, "expected a finite speed ≥ 0 [m/s]").into(),
            );
        }
        let (first, last) = track.stations();
        offset.check(first, last, track.settings().cant_base / 2.0)?;
        let mesh = Mesh::try_new(track, spacing).map_err(|e| Error::Usage(e.to_string()))?;
        Ok(Trajectory {
            mesh,
            offset,
            canting: crate::rails::Canting::of(track),
            speed,
            start: first,
        })
    }

    /// The same trajectory on the track surface carrying `series` (SPEC 8):
    /// the rails' irregularities, interpolated across the surface at the
    /// point's offset ([`crate::rails::Canting::surface_point`]).
    pub fn with_irregularities(mut self, series: &crate::irregularities::Series) -> Self {
        self.canting = crate::rails::Canting::with_irregularities(self.mesh.track(), series);
        self
    }

    /// Number of rows (the mesh's nodes).
    pub fn len(&self) -> usize {
        self.mesh.len()
    }

    /// Whether there are no rows (never, for a track).
    pub fn is_empty(&self) -> bool {
        self.mesh.is_empty()
    }

    /// The trajectory at every node, in order, computed as they are taken.
    pub fn rows(&self) -> impl Iterator<Item = TrajectoryRow> + '_ {
        let segments = self.mesh.track().segments();
        // The segment and the distance along it of the last node.
        let mut previous: Option<(usize, f64)> = None;
        let mut s_d = f64::NAN;
        self.mesh.iter().map(move |node| {
            let t = node.state.station - segments[node.segment].station_start;
            s_d = match previous {
                None => node.state.s,
                // The interval from the last node lies in the last node's
                // segment: at a joint this node starts the next one.
                Some((k, ta)) => {
                    let seg = &segments[k];
                    let tb = if k == node.segment { t } else { seg.length() };
                    s_d + self.arc_length(seg, ta, tb)
                }
            };
            previous = Some((node.segment, t));
            self.row(&node, t, s_d)
        })
    }

    /// The row of `node`, `t` along its segment, `s_d` its arc length.
    fn row(&self, node: &Node, t: f64, s_d: f64) -> TrajectoryRow {
        let track = self.mesh.track();
        let seg = &track.segments()[node.segment];
        let settings = track.settings();
        let frame = seg.frame_jet(t, node.state.psi);
        let y = self.offset.jet(node.state.station, self.start);
        // About the track centre r_c: the nodes lifted by the cant pivot (SPEC 7).
        let side = if t >= seg.length() {
            crate::geometry::Limit::Left
        } else {
            crate::geometry::Limit::Right
        };
        let p = self.canting.surface_point(
            Vector3::from(node.position),
            &frame,
            side,
            y,
            node.state.station,
        );
        let kappa_d = p.kappa();
        let n_d = (kappa_d > 0.0).then(|| (p.curvature / kappa_d).into());
        let theta_d = Angle::new(p.theta());
        let phi_d = phi_frenet(p.c_h(), p.c_v(), &theta_d, 1.0);
        let [tangent, ..] = split(&frame.tangent());
        let [lateral, ..] = split(&frame.lateral());
        let normal = tangent.cross(&lateral);
        let g = settings.gravity;
        let v2 = self.speed * self.speed;
        let force = p.d_uu * v2 + Vector3::z() * g;
        let cant = seg.cant_at(t);
        TrajectoryRow {
            station: node.state.station,
            s_d,
            position: p.position.into(),
            kappa_d,
            n_d,
            phi_d,
            a_lateral: force.dot(&lateral),
            a_normal: force.dot(&normal),
            a_lateral_estimate: v2 * node.state.c_h - g * cant / settings.cant_base,
            offset: y.v,
            centreline_kappa: node.state.kappa.abs(),
            phi_t: node.state.phi_linear,
        }
    }

    /// ∫ |dD/dS| dS over [ta, tb] of `seg`: Gauss–Legendre on the exact
    /// derivative, split where the offset's third derivative may jump (a
    /// spline's points) and into panels short against its wavelength.
    fn arc_length(&self, seg: &Segment, ta: f64, tb: f64) -> f64 {
        if tb <= ta {
            return 0.0;
        }
        let (a, b) = (seg.station_start + ta, seg.station_start + tb);
        let mut cuts = vec![ta];
        cuts.extend(
            self.offset
                .knots_between(a, b)
                .iter()
                .map(|k| k - seg.station_start),
        );
        cuts.push(tb);
        let longest = self.offset.panel_length();
        cuts.windows(2)
            .map(|w| {
                let panels = ((w[1] - w[0]) / longest).ceil().max(1.0) as usize;
                gauss_legendre(w[0], w[1], panels, |t| [self.beta(seg, t), 0.0])[0]
            })
            .sum()
    }

    /// β = |dD/dS| at distance `t` along `seg`. ψ turns D's derivatives about
    /// ẑ and leaves their lengths, so the frame is taken at ψ = 0: no
    /// heading integration (a quadrature from the segment start, on some
    /// segments) per quadrature point.
    fn beta(&self, seg: &Segment, t: f64) -> f64 {
        let frame = seg.frame_jet(t, 0.0);
        let station = seg.station_at(t);
        let y = self.offset.jet(station, self.start);
        self.canting
            .surface_point(
                Vector3::zeros(),
                &frame,
                crate::geometry::Limit::Right,
                y,
                station,
            )
            .d_u
            .norm()
    }
}

/// Writes `<name>.trajectory.csv`'s text of `trajectory` to `out`: the
/// header, then a row per node. `keep` is called with each row (for a
/// figure drawn beside the file).
pub fn write_csv(
    trajectory: &Trajectory<'_>,
    out: &mut dyn std::io::Write,
    mut keep: impl FnMut(&TrajectoryRow),
) -> std::io::Result<usize> {
    let mut text = Vec::with_capacity(1 << 16);
    text.extend_from_slice(crate::columns::trajectory::header().as_bytes());
    text.push(b'\n');
    let mut rows = 0;
    for row in trajectory.rows() {
        crate::columns::trajectory::push_row(&mut text, &row);
        keep(&row);
        rows += 1;
        if text.len() > 1 << 16 {
            out.write_all(&text)?;
            text.clear();
        }
    }
    out.write_all(&text)?;
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{track_of, Settings, TablePoint};
    use std::f64::consts::TAU;

    fn point(s: f64, curvature: f64, superelevation: f64) -> TablePoint {
        TablePoint {
            s,
            curvature,
            superelevation,
            theta: 0.0,
            origin: Default::default(),
        }
    }

    /// A flat tangent with a hunting sine: D = [S, A sin kS, 0], whose
    /// curvature is |y″|/(1 + y′²)^{3/2} and arc length ∫ √(1 + y′²) dS.
    #[test]
    fn a_sine_on_a_tangent_has_the_plane_curves_curvature_and_length() {
        let track = track_of(
            &[point(0.0, 0.0, 0.0), point(100.0, 0.0, 0.0)],
            Settings::default(),
        )
        .unwrap();
        let (a, l) = (0.05, 25.0);
        let offset = Offset::Sine {
            amplitude: a,
            wavelength: l,
        };
        let trajectory = Trajectory::new(&track, 2.0, &offset, 20.0).unwrap();
        let k = TAU / l;
        let rows: Vec<_> = trajectory.rows().collect();
        assert_eq!(rows.len(), 51);
        for r in &rows {
            let x = r.station;
            let (d1, d2) = (a * k * (k * x).cos(), -a * k * k * (k * x).sin());
            let kappa = d2.abs() / (1.0 + d1 * d1).powf(1.5);
            assert!((r.kappa_d - kappa).abs() <= 1e-12, "{x}: {}", r.kappa_d);
            assert!((r.position[1] - a * (k * x).sin()).abs() < 1e-15);
            // Flat: the osculating plane is the horizontal plane, the force g·ẑ + V²·y″ along n_t.
            assert_eq!(r.phi_d, 0.0);
            assert!((r.a_lateral - 400.0 * d2).abs() < 1e-12);
            assert!((r.a_normal - 9.81).abs() < 1e-14);
        }
        // s_D against a composite Simpson rule on 10⁵ panels.
        let n = 100_000;
        let h = 100.0 / n as f64;
        let f = |x: f64| (1.0 + (a * k * (k * x).cos()).powi(2)).sqrt();
        let simpson: f64 = (0..n)
            .map(|i| {
                let x = i as f64 * h;
                h / 6.0 * (f(x) + 4.0 * f(x + h / 2.0) + f(x + h))
            })
            .sum();
        let s_d = rows.last().unwrap().s_d;
        assert!((s_d - simpson).abs() < 1e-10, "{s_d} vs {simpson}");
        assert!(s_d > 100.0 + 0.25 * (a * k).powi(2) * 100.0 * 0.99);
    }

    #[test]
    fn a_file_is_checked_against_the_track() {
        let track = track_of(
            &[point(0.0, 0.0, 0.0), point(100.0, 0.0, 0.0)],
            Settings::default(),
        )
        .unwrap();
        let path = std::path::Path::new("f.csv");
        let spline = Spline::parse(path, "station,offset\n0,0\n60,0.1\n").unwrap();
        let offset = Offset::Spline(spline);
        let e = Trajectory::new(&track, 1.0, &offset, 20.0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("f.csv:3:1: the offsets end at station 60 m"),
            "{e}"
        );
        let sine = Offset::parse("sin:0.01:20").unwrap();
        let e = Trajectory::new(&track, 1.0, &sine, f64::NAN).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--speed NaN: expected a finite speed ≥ 0 [m/s]"
        );
    }
}
