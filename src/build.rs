//! The `build` pipeline: input → track → mesh and joints → files
//! ([`Build`]), or → columns in memory ([`BuiltColumns`]).

use crate::columns::NodeColumns;
use crate::error::Error;
use crate::format::csv::{write_joint_rows, write_nodes_with_progress, WriteStats};
use crate::format::mcap::write::write_mcap;
use crate::format::mcap::Compression;
use crate::format::{Inputs, OutputLock, OutputSet};
use crate::geometry::Track;
use crate::input::{SettingsOverride, TrackInput};
use crate::mesh::Mesh;
use crate::report::{JointLimit, JointRow};
use std::path::{Path, PathBuf};

crate::named::named_enum! {
    /// An output format of `build`.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Format {
        /// `<name>.nodes.csv` and `<name>.joints.csv`.
        Csv => "csv",
        /// `<name>.mcap`: node and joint records, metadata and Foxglove scene messages.
        Mcap => "mcap",
        /// `<name>.nodes.parquet` and `<name>.joints.parquet`: the CSV's columns, typed.
        Parquet => "parquet",
    }
}

/// How a build writes its results.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputOptions {
    /// Formats to write (at least one).
    pub formats: Vec<Format>,
    /// MCAP chunk compression.
    pub compression: Compression,
    /// Encoding of the MCAP node and joint records.
    pub mcap_encoding: crate::format::mcap::Encoding,
    /// Whether the two rails are written too (SPEC section 7): with CSV,
    /// `<name>.rails.csv` and `<name>.rail_joints.csv`.
    pub rails: bool,
    /// Also write `<name>.ancf.csv`, the ANCF mesh ([`crate::ancf`]), whatever the formats.
    pub ancf: bool,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            formats: vec![Format::Csv],
            compression: Compression::Zstd,
            mcap_encoding: crate::format::mcap::Encoding::Protobuf,
            rails: false,
            ancf: false,
        }
    }
}

/// What a build produced.
#[derive(Debug, Clone)]
pub struct BuildOutcome {
    /// The input as read and validated, its `rows` freed once the track was
    /// built from its alignment (a table of a million rows holds 376 MB).
    pub input: TrackInput,
    /// Number of segments.
    pub segments: usize,
    /// Track length [m].
    pub length: f64,
    /// Number of nodes.
    pub node_count: usize,
    /// Files written, in order.
    pub written: Vec<PathBuf>,
    /// Rows and bytes of the node file, when CSV was written.
    pub nodes: Option<WriteStats>,
    /// The joints' summary for the terminal and their worst by each
    /// quantity, made joint by joint as the files were written (the rows
    /// themselves are in the files, never all in memory).
    pub joints: crate::report::JointSummary,
    /// What the user should hear about the track ([`crate::report::warnings`]).
    pub warnings: Vec<crate::report::Warning>,
    /// With the rails written: the joint where a rail kinks most, and that rail.
    pub worst_rail_kink: Option<(crate::rails::RailJoint, crate::rails::Rail)>,
    /// Rows, bytes and largest element errors of the ANCF file, when it was written.
    pub ancf: Option<crate::format::ancf::AncfStats>,
}

/// The folder a build writes to: `out_dir` if given, else the input's folder.
pub fn output_dir(input: &Path, out_dir: Option<&Path>) -> PathBuf {
    match out_dir {
        Some(d) => d.to_path_buf(),
        None => input.parent().map(Path::to_path_buf).unwrap_or_default(),
    }
}

/// A build: the tracks of one file, or tracks already read, written in the
/// requested formats as one output set (all files of all tracks, or none).
/// `<name>.nodes.csv` and `<name>.joints.csv` for CSV, `<name>.mcap` for
/// MCAP, `<name>.nodes.parquet` and `<name>.joints.parquet` for Parquet.
///
/// Nothing is written unless the whole input is valid, and no file is
/// replaced unless every file of the set was written whole.
///
/// ```no_run
/// use trackprep::build::{Build, Format};
///
/// let built = Build::new("data/table1.toml")
///     .out_dir("out")
///     .formats([Format::Csv, Format::Mcap])
///     .run()?;
/// for outcome in &built.outcomes {
///     println!("{}: {} nodes, {:?}", outcome.input.name, outcome.node_count, outcome.written);
/// }
/// # Ok::<(), trackprep::Error>(())
/// ```
pub struct Build<'p> {
    tracks: Tracks,
    out_dir: Option<PathBuf>,
    output: OutputOptions,
    progress: &'p (dyn Fn(Progress) + Sync),
    irregularities: Option<std::sync::Arc<crate::irregularities::measured::Measured>>,
    strict: Option<(f64, f64)>,
    summary_joints: JointLimit,
}

/// What a [`Build`] builds.
enum Tracks {
    /// Every track of a file ([`crate::input::read_tracks`]): one for a
    /// table, one per alignment of an IFC or LandXML file, or the one named.
    File {
        path: PathBuf,
        overrides: SettingsOverride,
        alignment: Option<String>,
    },
    /// Tracks already read (the tracks of one file, or made in memory, e.g.
    /// a segment table fitted to a survey), with their own settings.
    Read(Vec<TrackInput>),
}

/// What a [`Build::run`] produced.
#[derive(Debug, Clone)]
pub struct Built {
    /// One outcome per track, in file order.
    pub outcomes: Vec<BuildOutcome>,
    /// Of an IFC or LandXML file: its alignments, one per outcome (empty otherwise).
    pub alignments: Vec<crate::input::import::ImportedAlignment>,
}

impl Build<'static> {
    /// A build of every track of the file at `path`, into its folder, as CSV.
    pub fn new(path: impl Into<PathBuf>) -> Build<'static> {
        Build::of(Tracks::File {
            path: path.into(),
            overrides: SettingsOverride::default(),
            alignment: None,
        })
    }

    /// A build of tracks already read and validated, into the folder of
    /// the first, as CSV.
    pub fn of_inputs(inputs: Vec<TrackInput>) -> Build<'static> {
        Build::of(Tracks::Read(inputs))
    }

    fn of(tracks: Tracks) -> Build<'static> {
        Build {
            tracks,
            out_dir: None,
            output: OutputOptions::default(),
            progress: &|_| {},
            irregularities: None,
            strict: None,
            summary_joints: JointLimit::Worst(10),
        }
    }
}

impl<'p> Build<'p> {
    /// Settings that override the file's (a build of tracks already read
    /// keeps theirs).
    pub fn overrides(mut self, settings: SettingsOverride) -> Self {
        if let Tracks::File { overrides, .. } = &mut self.tracks {
            *overrides = settings;
        }
        self
    }

    /// Of an IFC or LandXML file, build only the alignment called `name`
    /// (`None`: all of them).
    pub fn alignment(mut self, name: Option<&str>) -> Self {
        if let Tracks::File { alignment, .. } = &mut self.tracks {
            *alignment = name.map(str::to_string);
        }
        self
    }

    /// The folder to write to, instead of the input's.
    pub fn out_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.out_dir = Some(dir.into());
        self
    }

    /// The formats to write (at least one).
    pub fn formats(mut self, formats: impl IntoIterator<Item = Format>) -> Self {
        self.output.formats = formats.into_iter().collect();
        self
    }

    /// The MCAP chunk compression.
    pub fn compression(mut self, compression: Compression) -> Self {
        self.output.compression = compression;
        self
    }

    /// The encoding of the MCAP node and joint records.
    pub fn mcap_encoding(mut self, encoding: crate::format::mcap::Encoding) -> Self {
        self.output.mcap_encoding = encoding;
        self
    }

    /// Formats, compression and encoding at once.
    pub fn output(mut self, output: OutputOptions) -> Self {
        self.output = output;
        self
    }

    /// Calls `progress` as the node records are written (for a progress bar).
    pub fn progress<'q>(self, progress: &'q (dyn Fn(Progress) + Sync)) -> Build<'q> {
        Build {
            tracks: self.tracks,
            out_dir: self.out_dir,
            output: self.output,
            progress,
            irregularities: self.irregularities,
            strict: self.strict,
            summary_joints: self.summary_joints,
        }
    }

    /// How many joints the outcomes' [`BuildOutcome::joints`] summary shows
    /// (the worst 10 of each cause by default).
    pub fn summary_joints(mut self, limit: JointLimit) -> Self {
        self.summary_joints = limit;
        self
    }

    /// Irregularities the rails carry (SPEC 8; with the rails written): the
    /// series must cover every track built.
    pub fn irregularities(
        mut self,
        measured: Option<crate::irregularities::measured::Measured>,
    ) -> Self {
        self.irregularities = measured.map(std::sync::Arc::new);
        self
    }

    /// Refuse an alignment file where a segment's stated start lies more
    /// than `distance` [m] or `angle` [rad] from the end of the segment before
    /// it (the closure warnings made errors; `None`: warn only).
    pub fn strict(mut self, limits: Option<(f64, f64)>) -> Self {
        self.strict = limits;
        self
    }

    /// Reads the file (where the build has one), builds every track and
    /// writes their files as one output set.
    pub fn run(self) -> Result<Built, Error> {
        check_formats(&self.output)?;
        check_irregularities(&self.output, self.irregularities.as_deref())?;
        let (inputs, alignments) = match self.tracks {
            Tracks::File {
                path,
                overrides,
                alignment,
            } => crate::input::read_tracks(&path, &overrides, alignment.as_deref())?,
            Tracks::Read(inputs) => (inputs, Vec::new()),
        };
        if let Some(limits) = self.strict {
            crate::input::closure::refuse_misfits(&inputs, &alignments, limits)?;
        }
        let Some(first) = inputs.first() else {
            return Ok(Built {
                outcomes: Vec::new(),
                alignments,
            });
        };
        let lock = OutputLock::acquire(&output_dir(&first.path, self.out_dir.as_deref()))?;
        let mut files = input_files(first);
        if let Some(m) = &self.irregularities {
            files.add(&m.path);
        }
        let mut set = OutputSet::new(&lock, &files);
        let mut outcomes = Vec::with_capacity(inputs.len());
        for input in inputs {
            outcomes.push(stage_build(
                input,
                &mut set,
                &self.output,
                self.progress,
                self.irregularities.as_deref(),
                self.summary_joints,
            )?);
        }
        let written = set.commit()?;
        // Each outcome lists its own files: the set writes them in staging order.
        let mut written = written.into_iter();
        for o in &mut outcomes {
            let n = output_paths(&o.input.name, Path::new(""), &self.output).len();
            o.written = written.by_ref().take(n).collect();
        }
        Ok(Built {
            outcomes,
            alignments,
        })
    }

    /// Builds every track and stages its files in `set`, a set the caller
    /// commits (with files of its own, as `convert` does); the outcomes'
    /// `written` are left empty and the build's folder is the set's.
    pub fn stage(self, set: &mut OutputSet<'_>) -> Result<Vec<BuildOutcome>, Error> {
        check_formats(&self.output)?;
        check_irregularities(&self.output, self.irregularities.as_deref())?;
        let inputs = match self.tracks {
            Tracks::File {
                path,
                overrides,
                alignment,
            } => crate::input::read_tracks(&path, &overrides, alignment.as_deref())?.0,
            Tracks::Read(inputs) => inputs,
        };
        inputs
            .into_iter()
            .map(|input| {
                stage_build(
                    input,
                    set,
                    &self.output,
                    self.progress,
                    self.irregularities.as_deref(),
                    self.summary_joints,
                )
            })
            .collect()
    }
}

/// The joints report of `input`'s track, with the closures of an alignment file.
fn joint_rows(track: &Track, input: &TrackInput) -> Vec<JointRow> {
    let stated = input.settings.placement == crate::input::Placement::Stated;
    JointSource::new(track, &input.closures, stated)
        .all()
        .collect()
}

/// The joints report of a track, with the closures of an alignment file,
/// made row by row wherever a writer needs them: a report of a million
/// joints is 730 MB of rows, which no writer holds.
#[derive(Debug, Clone, Copy)]
pub struct JointSource<'a> {
    track: &'a Track,
    closures: &'a [crate::input::closure::Closure],
    /// Stated placement: a joint carries the segment misfit (what the
    /// segment before takes up, and the kink at the joint), else the track misfit.
    stated: bool,
}

impl<'a> JointSource<'a> {
    /// The joints of `track`, with `closures` (in order of station) on
    /// theirs: the segment misfits under `stated` placement, else the track misfits.
    pub fn new(
        track: &'a Track,
        closures: &'a [crate::input::closure::Closure],
        stated: bool,
    ) -> Self {
        JointSource {
            track,
            closures,
            stated,
        }
    }

    /// The track.
    pub fn track(&self) -> &'a Track {
        self.track
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.track.segments().len().saturating_sub(1)
    }

    /// Whether the track has no joint.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every row, in order.
    pub fn all(&self) -> impl Iterator<Item = JointRow> + 'a {
        self.rows(0..self.len())
    }

    /// The rows of the joints at `positions` (0 is the first joint), in order.
    pub fn rows(&self, positions: std::ops::Range<usize>) -> impl Iterator<Item = JointRow> + 'a {
        let (track, segments) = (self.track, self.track.segments());
        // Joint p starts segment p + 1: the closures the joints before
        // the range took are those whose threshold the previous one reached.
        let mut cursor = ClosureCursor {
            closures: self.closures,
            stated: self.stated,
        };
        if let Some(previous) = positions.start.checked_sub(1) {
            let station = segments[previous + 1].station_start;
            let taken = self
                .closures
                .partition_point(|c| c.station - closure_tol(c.station) <= station);
            cursor.closures = &self.closures[taken..];
        }
        positions.map(move |p| {
            let mut row = crate::report::joint(track, p + 1)
                .expect("an interior breakpoint is a joint")
                .row();
            cursor.attach(&mut row);
            row
        })
    }
}

/// How near a joint's station is to a closure's to be its joint.
fn closure_tol(station: f64) -> f64 {
    1e-9 * station.abs().max(1.0)
}

/// The closures not yet put on a joint, as the joints go by in order: each
/// closure of an alignment file goes on the joint at its station (both in
/// order of station; a segment start is always a joint, unless the segment
/// before it was left out as zero-length).
struct ClosureCursor<'a> {
    closures: &'a [crate::input::closure::Closure],
    stated: bool,
}

impl ClosureCursor<'_> {
    /// Puts on joint `j` (the next in order) each closure at its station
    /// (the last of several), and drops those it has passed.
    fn attach(&mut self, j: &mut JointRow) {
        while let Some((c, rest)) = self.closures.split_first() {
            let misfit = match self.stated {
                true => c.local,
                false => [c.distance, c.direction],
            };
            let station = c.station;
            let tol = closure_tol(station);
            if j.station.is_some_and(|s| s < station - tol) {
                break;
            }
            if j.station.is_some_and(|s| (s - station).abs() <= tol) {
                j.closure = Some(misfit);
            }
            self.closures = rest;
        }
    }
}

/// A track built in memory, column by column, without writing a file: what
/// the files of a [`Build`] hold, for in-process callers (the Python package).
#[derive(Debug, Clone)]
pub struct BuiltColumns {
    /// Number of segments.
    pub segments: usize,
    /// Track length [m].
    pub length: f64,
    /// The node file's columns.
    pub nodes: NodeColumns,
    /// The joints report, row by row.
    pub joints: Vec<JointRow>,
    /// What the user should hear about the track ([`crate::report::warnings`]).
    pub warnings: Vec<String>,
}

impl BuiltColumns {
    /// Builds `input` and meshes it into columns: the values
    /// `<name>.nodes.csv` and `<name>.joints.csv` would hold.
    pub fn of(input: &TrackInput) -> BuiltColumns {
        let track = Track::new(&input.alignment);
        let mesh = Mesh::new(&track, input.settings.spacing);
        BuiltColumns {
            segments: track.segments().len(),
            length: track.length(),
            nodes: NodeColumns::of(&mesh),
            joints: joint_rows(&track, input),
            warnings: crate::report::warnings(&track)
                .into_iter()
                .map(|w| w.text)
                .collect(),
        }
    }
}

/// How far the writing of a build is: node records written so far, and in all
/// (the node count times the number of formats that write every node).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Node records written.
    pub done: u64,
    /// Node records to write.
    pub total: u64,
}

fn check_formats(output: &OutputOptions) -> Result<(), Error> {
    if output.formats.is_empty() {
        return Err(Error::Usage(
            "no output format: expected csv, mcap, parquet or a list such as csv,mcap".into(),
        ));
    }
    Ok(())
}

fn check_irregularities(
    output: &OutputOptions,
    irregularities: Option<&crate::irregularities::measured::Measured>,
) -> Result<(), Error> {
    if irregularities.is_some() && !(output.rails && output.formats.contains(&Format::Csv)) {
        return Err(crate::ArgumentError::new(
            "irregularities",
            "are added to the rails: it needs ",
        )
        .and("rails")
        .then(" (and the csv format)")
        .into());
    }
    Ok(())
}

/// The files a build of `input` reads: the file named, and the CSV its points came from.
pub fn input_files(input: &TrackInput) -> Inputs {
    Inputs::of([&input.path, &input.points_path])
}

/// The files a build named `name` writes into `dir` under `output`.
pub fn output_paths(name: &str, dir: &Path, output: &OutputOptions) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    if output.formats.contains(&Format::Csv) {
        paths.push(dir.join(format!("{name}.nodes.csv")));
        paths.push(dir.join(format!("{name}.joints.csv")));
        if output.rails {
            paths.push(dir.join(format!("{name}.rails.csv")));
            paths.push(dir.join(format!("{name}.rail_joints.csv")));
        }
    }
    if output.formats.contains(&Format::Mcap) {
        paths.push(dir.join(format!("{name}.mcap")));
    }
    if output.formats.contains(&Format::Parquet) {
        paths.push(dir.join(format!("{name}.nodes.parquet")));
        paths.push(dir.join(format!("{name}.joints.parquet")));
        if output.rails {
            paths.push(dir.join(format!("{name}.rails.parquet")));
            paths.push(dir.join(format!("{name}.rail_joints.parquet")));
        }
    }
    if output.ancf {
        paths.push(dir.join(format!("{name}.ancf.csv")));
    }
    paths
}

/// Builds `input` and stages its files in `set` (nothing is renamed into
/// place until the caller commits the set); `written` is left empty.
/// `progress` is called as node records are written.
fn stage_build(
    input: TrackInput,
    set: &mut OutputSet<'_>,
    output: &OutputOptions,
    progress: &(dyn Fn(Progress) + Sync),
    irregularities: Option<&crate::irregularities::measured::Measured>,
    summary_joints: JointLimit,
) -> Result<BuildOutcome, Error> {
    let paths = output_paths(&input.name, set.dir(), output);
    // Refuse a bad output path, or one another output of the run has, before the work, not after it.
    set.claim(&paths, &crate::input::file::display_name(&input.path))?;
    let mut input = input;
    let points = input.rows.len();
    // The alignment holds all a build needs: the rows go before the track is made.
    input.rows = Vec::new();
    let track = Track::new(&input.alignment);
    let canting = match irregularities {
        Some(m) => {
            let (start, end) = track.stations();
            m.check_covers(start, end)?;
            crate::rails::Canting::with_irregularities(&track, &m.series)
        }
        None => crate::rails::Canting::of(&track),
    };
    let mesh = Mesh::new(&track, input.settings.spacing);
    let stated = input.settings.placement == crate::input::Placement::Stated;
    let joints = JointSource::new(&track, &input.closures, stated);
    let mut summary = crate::report::JointSummary::new(summary_joints);
    for row in joints.all() {
        summary.push(&row);
    }
    let mut nodes = None;
    let mut paths = paths.into_iter();
    // Every format writes every node once, and so does the ANCF file.
    let passes = [Format::Csv, Format::Mcap, Format::Parquet]
        .iter()
        .filter(|f| output.formats.contains(f))
        .count() as u64
        + u64::from(output.ancf);
    let total = mesh.len() as u64 * passes;
    let mut offset = 0;
    progress(Progress { done: 0, total });
    if output.formats.contains(&Format::Csv) {
        let (nodes_path, joints_path) = (paths.next(), paths.next());
        let (nodes_path, joints_path) = (
            nodes_path.expect("csv paths"),
            joints_path.expect("csv paths"),
        );
        nodes = Some(set.stage(&nodes_path, |w| {
            let report = |done| progress(Progress { done, total });
            write_nodes_with_progress(&mesh, w, &report).map_err(|e| Error::io(&nodes_path, e))
        })?);
        offset += mesh.len() as u64;
        set.stage(&joints_path, |w| {
            write_joint_rows(joints.all(), w).map_err(|e| Error::io(&joints_path, e))
        })?;
        if output.rails {
            let (rails_path, rail_joints_path) = (
                paths.next().expect("rails paths"),
                paths.next().expect("rails paths"),
            );
            set.stage(&rails_path, |w| {
                crate::format::csv::write_rails(&mesh, &canting, w)
                    .map_err(|e| Error::io(&rails_path, e))
            })?;
            set.stage(&rail_joints_path, |w| {
                crate::format::csv::write_rail_joints(&track, &canting, w)
                    .map_err(|e| Error::io(&rail_joints_path, e))
            })?;
        }
    }
    if output.formats.contains(&Format::Mcap) {
        let path = paths.next().expect("mcap path");
        set.stage(&path, |w| {
            let report = |done| {
                progress(Progress {
                    done: offset + done,
                    total,
                })
            };
            write_mcap(
                &mesh,
                &joints,
                &input,
                crate::format::mcap::write::McapOptions {
                    compression: output.compression,
                    encoding: output.mcap_encoding,
                    rails: output.rails.then_some(&canting),
                    points,
                },
                &path,
                w,
                &report,
            )
        })?;
        offset += mesh.len() as u64;
    }
    if output.formats.contains(&Format::Parquet) {
        let (nodes_path, joints_path) = (paths.next(), paths.next());
        let (nodes_path, joints_path) = (
            nodes_path.expect("parquet paths"),
            joints_path.expect("parquet paths"),
        );
        set.stage(&nodes_path, |w| {
            let report = |done| {
                progress(Progress {
                    done: offset + done,
                    total,
                })
            };
            crate::format::parquet::write_nodes(&mesh, w, &report)
                .map_err(|e| Error::io(&nodes_path, e))
        })?;
        set.stage(&joints_path, |w| {
            crate::format::parquet::write_joint_rows(joints.all(), w)
                .map_err(|e| Error::io(&joints_path, e))
        })?;
        if output.rails {
            let (rails_path, rail_joints_path) = (
                paths.next().expect("rails paths"),
                paths.next().expect("rails paths"),
            );
            set.stage(&rails_path, |w| {
                crate::format::parquet::write_rails(&mesh, &canting, w)
                    .map_err(|e| Error::io(&rails_path, e))
            })?;
            set.stage(&rail_joints_path, |w| {
                crate::format::parquet::write_rail_joints(&track, &canting, w)
                    .map_err(|e| Error::io(&rail_joints_path, e))
            })?;
        }
        offset += mesh.len() as u64;
    }
    let mut ancf = None;
    if output.ancf {
        let path = paths.next().expect("ancf path");
        ancf = Some(set.stage(&path, |w| {
            let report = |done| {
                progress(Progress {
                    done: offset + done,
                    total,
                })
            };
            crate::format::ancf::write_ancf(&mesh, w, &report).map_err(|e| Error::io(&path, e))
        })?);
    }
    Ok(BuildOutcome {
        segments: track.segments().len(),
        length: track.length(),
        node_count: mesh.len(),
        input,
        written: Vec::new(),
        nodes,
        joints: summary,
        warnings: crate::report::warnings(&track),
        worst_rail_kink: match output.rails {
            true => crate::rails::worst_kink(&track, &canting),
            false => None,
        },
        ancf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_build_writes_each_tracks_files_and_checks_formats_before_reading() {
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let dir = tempfile::tempdir().unwrap();
        let built = Build::new(data.join("import/two_alignments.xml"))
            .out_dir(dir.path())
            .formats([Format::Csv, Format::Parquet])
            .run()
            .unwrap();
        assert_eq!(built.outcomes.len(), 2);
        assert_eq!(built.alignments.len(), 2);
        for o in &built.outcomes {
            assert_eq!(o.written.len(), 4, "{:?}", o.written);
            assert!(o.written.iter().all(|p| p.exists()
                && p.file_name()
                    .unwrap()
                    .to_string_lossy()
                    .starts_with(&o.input.name)));
        }
        let e = Build::new(data.join("no such file.csv"))
            .formats([])
            .run()
            .unwrap_err();
        assert!(e.to_string().starts_with("no output format"), "{e}");
    }
}
