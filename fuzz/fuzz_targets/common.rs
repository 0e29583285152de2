//! What every input target does after parsing: validate, build the track and
//! evaluate its joints and a bounded number of nodes, asserting only finite values.

use std::path::Path;
use trackprep::input::{Settings, TablePoint, TableRow, TrackInput};
use trackprep::mesh::Mesh;

/// Rows of a table (any shapes, stationing and bank interpolation the settings name).
pub fn exercise_rows(rows: Vec<TableRow>, settings: Settings) {
    let Ok(input) = TrackInput::from_rows("fuzz", Path::new("fuzz"), rows, settings) else {
        return;
    };
    let track = input.track();
    for joint in trackprep::report::joints(&track) {
        assert!(joint.left.kappa.is_finite() && joint.right.phi_frenet.is_finite());
        assert!(joint.left.c_h_rate.is_finite() && joint.right.phi_linear_rate.is_finite());
    }
    let mesh = Mesh::new(&track, settings.spacing);
    let mut nodes = Vec::new();
    mesh.nodes_into(0..mesh.len().min(2000), &mut nodes);
    for n in &nodes {
        assert!(
            n.position.iter().all(|c| c.is_finite()),
            "position at s = {}",
            n.state.s
        );
        assert!(n.state.tau_frenet.is_finite() && n.state.psi.is_finite() && n.state.s.is_finite());
    }
}

/// Fully given points.
#[allow(dead_code)]
pub fn exercise(points: &[TablePoint], settings: Settings) {
    exercise_rows(points.iter().copied().map(TableRow::from).collect(), settings);
}
