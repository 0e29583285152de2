//! The Foxglove messages trackprep writes, as typed records serialized straight
//! to JSON (no intermediate JSON tree, whose per-object overhead would make the
//! scene of a track with thousands of joints weigh tens of megabytes).
//!
//! Field names and meanings are those of Foxglove's `foxglove.SceneUpdate` and
//! `foxglove.PosesInFrame` JSON Schemas, which the file ships.

use super::FRAME_ID;
use crate::geometry::quaternion;
use crate::mesh::Node;
use crate::number::format_f64;
use crate::report::JointRow;
use serde::Serialize;

/// `time` / `duration`.
#[derive(Serialize)]
struct Time {
    sec: u64,
    nsec: u64,
}

impl Time {
    fn from_ns(ns: u64) -> Time {
        Time {
            sec: ns / 1_000_000_000,
            nsec: ns % 1_000_000_000,
        }
    }
}

/// `foxglove.Vector3` / `foxglove.Point3`.
#[derive(Serialize)]
struct Vec3 {
    x: f64,
    y: f64,
    z: f64,
}

impl From<[f64; 3]> for Vec3 {
    fn from(p: [f64; 3]) -> Vec3 {
        Vec3 {
            x: p[0],
            y: p[1],
            z: p[2],
        }
    }
}

/// `foxglove.Quaternion`.
#[derive(Serialize)]
struct Quat {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

/// `foxglove.Pose`.
#[derive(Serialize)]
struct Pose {
    position: Vec3,
    orientation: Quat,
}

impl Pose {
    /// A pose from a position and a quaternion [w, x, y, z].
    fn new(position: [f64; 3], q: [f64; 4]) -> Pose {
        Pose {
            position: position.into(),
            orientation: Quat {
                x: q[1],
                y: q[2],
                z: q[3],
                w: q[0],
            },
        }
    }

    fn at(position: [f64; 3]) -> Pose {
        Pose::new(position, [1.0, 0.0, 0.0, 0.0])
    }
}

/// `foxglove.Color`.
#[derive(Serialize, Clone, Copy)]
struct Color {
    r: f64,
    g: f64,
    b: f64,
    a: f64,
}

/// `foxglove.LinePrimitive`.
#[derive(Serialize)]
struct Line {
    /// 0 = LINE_STRIP.
    #[serde(rename = "type")]
    kind: u8,
    pose: Pose,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Vec3>,
    color: Color,
    colors: [Color; 0],
    indices: [u32; 0],
}

/// `foxglove.SpherePrimitive`.
#[derive(Serialize)]
struct Sphere {
    pose: Pose,
    size: Vec3,
    color: Color,
}

/// `foxglove.TextPrimitive`.
#[derive(Serialize)]
struct Text {
    pose: Pose,
    billboard: bool,
    font_size: f64,
    scale_invariant: bool,
    color: Color,
    text: String,
}

/// An empty list of a primitive trackprep does not draw.
type None0 = [u8; 0];

/// `foxglove.SceneEntity`; the joints' spheres and labels are made as
/// they are serialized ([`JointMarks`]).
#[derive(Serialize)]
struct Entity<S = Vec<Sphere>, T = Vec<Text>> {
    timestamp: Time,
    frame_id: &'static str,
    id: &'static str,
    lifetime: Time,
    frame_locked: bool,
    metadata: None0,
    arrows: None0,
    cubes: None0,
    spheres: S,
    cylinders: None0,
    lines: Vec<Line>,
    triangles: None0,
    texts: T,
    models: None0,
}

impl<S: Default, T: Default> Entity<S, T> {
    fn new(id: &'static str, t0: u64) -> Entity<S, T> {
        Entity {
            timestamp: Time::from_ns(t0),
            frame_id: FRAME_ID,
            id,
            lifetime: Time { sec: 0, nsec: 0 },
            frame_locked: false,
            metadata: [],
            arrows: [],
            cubes: [],
            spheres: S::default(),
            cylinders: [],
            lines: Vec::new(),
            triangles: [],
            texts: T::default(),
            models: [],
        }
    }
}

/// `foxglove.SceneUpdate`.
#[derive(Serialize)]
pub struct SceneUpdate<'a> {
    deletions: None0,
    entities: Entities<'a>,
}

/// The scene's entities: the centerline, the joints, then the rails.
struct Entities<'a> {
    centerline: Entity,
    joints: Entity<JointMarks<'a, Sphere>, JointMarks<'a, Text>>,
    rails: Vec<Entity>,
}

impl Serialize for Entities<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        let mut seq = serializer.serialize_seq(Some(2 + self.rails.len()))?;
        seq.serialize_element(&self.centerline)?;
        seq.serialize_element(&self.joints)?;
        for rail in &self.rails {
            seq.serialize_element(rail)?;
        }
        seq.end()
    }
}

/// A sphere (`P` = [`Sphere`]) or a label ([`Text`]) at every joint, made
/// from the joints as the list is serialized: the scene of a million joints
/// holds no list of them.
struct JointMarks<'a, P> {
    marks: Option<(crate::build::JointSource<'a>, f64)>,
    kind: std::marker::PhantomData<P>,
}

impl<P> Default for JointMarks<'_, P> {
    fn default() -> Self {
        JointMarks {
            marks: None,
            kind: std::marker::PhantomData,
        }
    }
}

impl<P: Serialize + JointMark> Serialize for JointMarks<'_, P> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.marks {
            None => serializer.collect_seq(std::iter::empty::<P>()),
            Some((joints, size)) => {
                let track = joints.track();
                serializer.collect_seq(joints.all().map(|j| {
                    let p: [f64; 3] = track.segments()[j.index].position_start.into();
                    P::at(&j, p, size)
                }))
            }
        }
    }
}

/// A mark of a joint at its position `p`, of the scene's `size`.
trait JointMark {
    fn at(j: &JointRow, p: [f64; 3], size: f64) -> Self;
}

impl JointMark for Sphere {
    fn at(_: &JointRow, p: [f64; 3], size: f64) -> Sphere {
        Sphere {
            pose: Pose::at(p),
            size: [size; 3].into(),
            color: Color {
                r: 1.0,
                g: 0.3,
                b: 0.2,
                a: 0.9,
            },
        }
    }
}

impl JointMark for Text {
    fn at(j: &JointRow, p: [f64; 3], size: f64) -> Text {
        let jump = j
            .jump(crate::columns::Q::PhiFrenet)
            .map_or("—".to_string(), |v| format!("{v:+.4}"));
        Text {
            pose: Pose::at([p[0], p[1], p[2] + size]),
            billboard: true,
            font_size: 14.0,
            scale_invariant: true,
            color: Color {
                r: 1.0,
                g: 1.0,
                b: 1.0,
                a: 1.0,
            },
            text: format!(
                "joint {} s={} m {}→{} Δφ_frenet={jump} rad",
                j.index,
                format_f64(j.s),
                j.left_kind.name(),
                j.right_kind.name()
            ),
        }
    }
}

/// `foxglove.PosesInFrame`.
#[derive(Serialize)]
pub struct PosesInFrame {
    timestamp: Time,
    frame_id: &'static str,
    poses: Vec<Pose>,
}

/// A line strip through `points`.
fn strip(points: Vec<Vec3>, color: Color) -> Line {
    Line {
        kind: 0,
        pose: Pose::at([0.0; 3]),
        thickness: 3.0,
        scale_invariant: true,
        points,
        color,
        colors: [],
        indices: [],
    }
}

/// The centerline through `line` (thinned nodes) as a line strip, each
/// joint as a labelled sphere, and with `rails` both rails (as the build
/// places them) as line strips through the same nodes (SPEC section 7).
pub fn scene<'a>(
    joints: &crate::build::JointSource<'a>,
    line: &[Node],
    t0: u64,
    rails: Option<&crate::rails::Canting>,
) -> SceneUpdate<'a> {
    let track = joints.track();
    let mut centerline = Entity::new("centerline", t0);
    let blue = Color {
        r: 0.2,
        g: 0.6,
        b: 1.0,
        a: 1.0,
    };
    centerline.lines.push(strip(
        line.iter().map(|n| n.position.into()).collect(),
        blue,
    ));
    let mut entities = Vec::new();
    if let Some(canting) = rails {
        let points: Vec<[crate::rails::RailPoint; 2]> = line
            .iter()
            .map(|n| crate::rails::rails_at_node(track, n, canting))
            .collect();
        let grey = Color {
            r: 0.85,
            g: 0.85,
            b: 0.8,
            a: 1.0,
        };
        for (k, id) in ["left_rail", "right_rail"].into_iter().enumerate() {
            let mut rail = Entity::new(id, t0);
            let at = |p: &[crate::rails::RailPoint; 2]| -> Vec3 {
                let v = p[k].position;
                [v.x, v.y, v.z].into()
            };
            rail.lines
                .push(strip(points.iter().map(at).collect(), grey));
            entities.push(rail);
        }
    }
    let size = (track.length() / 200.0).clamp(0.5, 50.0);
    let mut markers: Entity<JointMarks<Sphere>, JointMarks<Text>> = Entity::new("joints", t0);
    markers.spheres.marks = Some((*joints, size));
    markers.texts.marks = Some((*joints, size));
    SceneUpdate {
        deletions: [],
        entities: Entities {
            centerline,
            joints: markers,
            rails: entities,
        },
    }
}

/// The track frames A(ψ, θ, φ_linear) at `nodes`, or with `frenet` the Frenet frames A(ψ, θ, φ_frenet).
pub fn frames(nodes: &[Node], frenet: bool, t0: u64) -> PosesInFrame {
    let poses = nodes
        .iter()
        .map(|n| {
            let st = &n.state;
            let q = if frenet {
                let q = quaternion(st.psi, st.theta, st.phi_frenet);
                [q.w, q.i, q.j, q.k]
            } else {
                st.quaternion
            };
            Pose::new(n.position, q)
        })
        .collect();
    PosesInFrame {
        timestamp: Time::from_ns(t0),
        frame_id: FRAME_ID,
        poses,
    }
}
