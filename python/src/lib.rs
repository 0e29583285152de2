//! `trackprep._native`: the trackprep library called in-process from Python.
//!
//! This layer only converts: arguments in, columns out. Columns cross as
//! NumPy arrays that take over the Rust vectors (no copy, no per-element
//! Python object); the Python package (`trackprep/__init__.py`) wraps them
//! in DataFrames. Errors become the subclasses of `trackprep.TrackError`
//! (`InputError`, `FileError`, `ArgumentError`) with the message the command
//! line prints, arguments named as this package's keywords.

use std::path::{Path, PathBuf};

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use trackprep::build::{Build, BuiltColumns, Format, OutputOptions};
use trackprep::columns::{ColumnType, NODE_COLUMNS};
use trackprep::format::csv::{joint_columns, JointValues};
use trackprep::format::mcap::Compression;
use trackprep::geometry::SegmentKind;
use trackprep::input::{SettingsOverride, TrackInput};
use trackprep::lv::climb_table::{climb_table, ClimbOptions, Curve};
use trackprep::lv::criteria_table::{criteria_table, CriteriaOptions};
use trackprep::lv::nadal::{self as limits, ClimbVelocity};
use trackprep::lv::point::gamma_from_degrees;
use trackprep::lv::sweep::{parse_range, sweep_table, SweepOptions};
use trackprep::lv::table::{Cell, Table};
use trackprep::lv::timeseries::Source;
use trackprep::named::Named;
use trackprep::{ArgumentError, Error};

/// The keyword of this package that stands for the library's argument `name`.
fn keyword(name: &'static str) -> &'static str {
    match name {
        "out" => "out_dir",
        other => other,
    }
}

/// `error` as an instance of its class of `trackprep._error` (all
/// subclasses of `TrackError`): the command line's message, with the file,
/// line and column where the error has them, and arguments named as this
/// package's keywords.
fn track_error(py: Python<'_>, error: Error) -> PyErr {
    let made = || -> PyResult<Bound<'_, PyAny>> {
        let mut message = error.to_string();
        let details = PyDict::new(py);
        let class = match &error {
            Error::Input(e) => {
                details.set_item("file", e.file.display().to_string())?;
                details.set_item("line", (e.line > 0).then_some(e.line))?;
                details.set_item("column", (e.column > 0).then_some(e.column))?;
                "InputError"
            }
            Error::Io { path, source } => {
                details.set_item("file", path.display().to_string())?;
                details.set_item("errno", source.raw_os_error())?;
                "FileError"
            }
            Error::InvalidArgument(a) => {
                let name = keyword(a.name);
                message = a.keyword_with(name, |other| keyword(other).to_string());
                details.set_item("argument", name)?;
                details.set_item("value", a.value.as_deref())?;
                "ArgumentError"
            }
            Error::Usage(_) => "ArgumentError",
            _ => "TrackError",
        };
        py.import("trackprep._error")?
            .getattr(class)?
            .call((message,), Some(&details))
    };
    match made() {
        Ok(instance) => PyErr::from_value(instance),
        Err(e) => e,
    }
}

/// A value of a library enumeration, by its name, given as the keyword `option`.
fn choice<T: Named + std::str::FromStr>(
    py: Python<'_>,
    option: &'static str,
    value: Option<&str>,
) -> PyResult<Option<T>> {
    let Some(value) = value else {
        return Ok(None);
    };
    value.parse::<T>().map(Some).map_err(|_| {
        let expected = format!("expected one of {}", T::names().join(", "));
        track_error(py, ArgumentError::value(option, value, expected).into())
    })
}

/// A value of a library enumeration, by its name (`FromStr`).
fn named<T: std::str::FromStr<Err = String>>(
    py: Python<'_>,
    option: &'static str,
    value: &str,
) -> PyResult<T> {
    value
        .parse()
        .map_err(|e| track_error(py, ArgumentError::value(option, value, e).into()))
}

/// A measured series: the file at `path`, or `text` labelled `path`.
fn source(path: PathBuf, text: Option<String>) -> Source {
    match text {
        Some(text) => Source::Text { label: path, text },
        None => Source::File(path),
    }
}

/// A track read by `build`, kept to write its files.
#[pyclass(frozen, module = "trackprep._native")]
struct TrackHandle {
    input: TrackInput,
    /// The irregularities the rails carry (`build(..., irregularities=)`).
    irregularities: Option<std::sync::Arc<trackprep::irregularities::Series>>,
}

impl TrackHandle {
    /// The canting of `track`, with the irregularities the rails carry.
    fn canting(&self, track: &trackprep::geometry::Track) -> trackprep::rails::Canting {
        match &self.irregularities {
            Some(series) => trackprep::rails::Canting::with_irregularities(track, series),
            None => trackprep::rails::Canting::of(track),
        }
    }
}

/// The columns of `<name>.rails.csv` of a built track (SPEC section 7):
/// `(name, float64 array)` pairs in file order, with the file's values.
#[pyfunction]
fn rail_columns<'py>(py: Python<'py>, handle: &TrackHandle) -> PyResult<Bound<'py, PyList>> {
    use trackprep::columns::rails::{rail_rows, RAIL_COLUMNS};
    let input = &handle.input;
    let rows = py.detach(|| {
        let track = input.track();
        let mesh = trackprep::mesh::Mesh::new(&track, input.settings.spacing);
        rail_rows(&mesh, &handle.canting(&track))
    });
    let list = PyList::empty(py);
    for c in &RAIL_COLUMNS {
        let values: Vec<f64> = rows.iter().map(|r| (c.value)(r)).collect();
        list.append((c.name, values.into_pyarray(py)))?;
    }
    Ok(list)
}

/// The columns of `<name>.rail_joints.csv` of a built track: `joint` as
/// int64, then float64 arrays, in file order.
#[pyfunction]
fn rail_joint_columns<'py>(py: Python<'py>, handle: &TrackHandle) -> PyResult<Bound<'py, PyList>> {
    use trackprep::columns::rails::RAIL_JOINT_COLUMNS;
    use trackprep::rails::rail_joints;
    let input = &handle.input;
    let joints: Vec<_> = py.detach(|| {
        let track = input.track();
        let canting = handle.canting(&track);
        rail_joints(&track, &canting).collect()
    });
    let list = PyList::empty(py);
    let index: Vec<i64> = joints.iter().map(|j| j.index as i64).collect();
    list.append(("joint", index.into_pyarray(py)))?;
    for c in &RAIL_JOINT_COLUMNS {
        let values: Vec<f64> = joints.iter().map(|j| (c.value)(j)).collect();
        list.append((c.name, values.into_pyarray(py)))?;
    }
    Ok(list)
}

/// The node columns of a built track: `(name, array)` pairs in file order;
/// `kind` as `uint8` codes into [`segment_kinds`].
fn node_arrays<'py>(py: Python<'py>, built: &mut BuiltColumns) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    let mut values = std::mem::take(&mut built.nodes.values).into_iter();
    for column in &NODE_COLUMNS {
        let array = match column.kind {
            ColumnType::Number | ColumnType::Optional => values
                .next()
                .expect("one vector per numeric column")
                .into_pyarray(py)
                .into_any(),
            ColumnType::Segment => std::mem::take(&mut built.nodes.segment)
                .into_iter()
                .map(|s| s as i64)
                .collect::<Vec<i64>>()
                .into_pyarray(py)
                .into_any(),
            ColumnType::Kind => std::mem::take(&mut built.nodes.kind)
                .into_iter()
                .map(SegmentKind::code)
                .collect::<Vec<u8>>()
                .into_pyarray(py)
                .into_any(),
        };
        list.append((column.name, array))?;
    }
    Ok(list)
}

/// The joints report as `(name, values)` pairs: arrays for numbers, lists
/// of `str | None` for words.
fn joint_arrays<'py>(py: Python<'py>, built: &BuiltColumns) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for (name, values) in joint_columns(&built.joints) {
        let values = match values {
            JointValues::Index(v) => v
                .into_iter()
                .map(|i| i as i64)
                .collect::<Vec<i64>>()
                .into_pyarray(py)
                .into_any(),
            JointValues::Number(v) => v.into_pyarray(py).into_any(),
            JointValues::Text(v) => PyList::new(py, v)?.into_any(),
        };
        list.append((name, values))?;
    }
    Ok(list)
}

/// Reads a track source and builds every track of it.
///
/// `path` names a file (CSV, TOML, IFC, LandXML); otherwise `text` holds a
/// segment table as CSV, labelled `label` in messages and named `name`.
/// Returns one tuple per track: (handle, name, segments, length [m],
/// warnings, node columns, joint columns).
#[pyfunction]
#[pyo3(signature = (path=None, text=None, label="DataFrame", name="dataframe", spacing=None,
    cant_base=None, gravity=None, bank_formula=None, bank_interpolation=None,
    stationing=None, alignment=None, cant_pivot=None, placement=None, irregularities=None,
    irregularities_text=None, irregularities_layout=None))]
#[allow(clippy::too_many_arguments)]
fn build<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    text: Option<String>,
    label: &str,
    name: &str,
    spacing: Option<f64>,
    cant_base: Option<f64>,
    gravity: Option<f64>,
    bank_formula: Option<&str>,
    bank_interpolation: Option<&str>,
    stationing: Option<&str>,
    alignment: Option<String>,
    cant_pivot: Option<&str>,
    placement: Option<&str>,
    irregularities: Option<PathBuf>,
    irregularities_text: Option<String>,
    irregularities_layout: Option<PathBuf>,
) -> PyResult<Bound<'py, PyList>> {
    let overrides = SettingsOverride {
        spacing,
        cant_base,
        gravity,
        bank_formula: choice(py, "bank_formula", bank_formula)?,
        bank_interpolation: choice(py, "bank_interpolation", bank_interpolation)?,
        stationing: choice(py, "stationing", stationing)?,
        cant_pivot: choice(py, "cant_pivot", cant_pivot)?,
        placement: choice(py, "placement", placement)?,
    };
    let label = label.to_string();
    let name = name.to_string();
    // The work runs without the interpreter lock: other Python threads go on.
    // Per track: its input, its columns and, of an alignment file, the alignment's name.
    type Built = (
        Vec<(TrackInput, BuiltColumns, Option<String>)>,
        Option<std::sync::Arc<trackprep::irregularities::Series>>,
    );
    let built: Result<Built, Error> = py.detach(move || {
        use trackprep::irregularities::measured::{parse, read, Layout};
        let layout = Layout::load_or_default(irregularities_layout.as_deref())?;
        let measured = match (irregularities, irregularities_text) {
            (_, Some(text)) => Some(parse(
                Path::new("irregularities DataFrame"),
                &text,
                &layout,
            )?),
            (Some(path), None) => Some(read(&path, &layout)?),
            (None, None) => None,
        };
        let (inputs, alignments) = match (path, text) {
            (Some(path), _) => {
                trackprep::input::read_tracks(&path, &overrides, alignment.as_deref())?
            }
            (None, Some(text)) => {
                if alignment.is_some() {
                    return Err(ArgumentError::new(
                        "alignment",
                        "applies to IFC and LandXML files; a DataFrame is a segment table",
                    )
                    .into());
                }
                let input =
                    trackprep::input::read_table_text(Path::new(&label), &name, &text, &overrides)?;
                (vec![input], Vec::new())
            }
            (None, None) => return Err(Error::Usage("build needs a path or a table".into())),
        };
        if let Some(m) = &measured {
            for input in &inputs {
                let (start, end) = input.track().stations();
                m.check_covers(start, end)?;
            }
        }
        let built = inputs
            .into_iter()
            .enumerate()
            .map(|(k, input)| {
                let mut columns = BuiltColumns::of(&input);
                let alignment = alignments.get(k);
                // The closure warnings `build` prints, at its default tolerances.
                if let Some(a) = alignment {
                    let (_, warnings) =
                        trackprep::input::closure::alignment_report(&a.label(), &input, 1e-3, 1e-6);
                    columns
                        .warnings
                        .extend(warnings.into_iter().map(|w| w.text));
                }
                let name = alignment.and_then(|a| a.name.clone());
                (input, columns, name)
            })
            .collect();
        Ok((built, measured.map(|m| std::sync::Arc::new(m.series))))
    });
    let (built, series) = built.map_err(|e| track_error(py, e))?;
    let list = PyList::empty(py);
    for (input, mut columns, alignment) in built {
        let nodes = node_arrays(py, &mut columns)?;
        let joints = joint_arrays(py, &columns)?;
        let name = input.name.clone();
        let handle = Py::new(
            py,
            TrackHandle {
                input,
                irregularities: series.clone(),
            },
        )?;
        list.append((
            handle,
            name,
            columns.segments,
            columns.length,
            columns.warnings,
            nodes,
            joints,
            alignment,
        ))?;
    }
    Ok(list)
}

/// A series of irregularities synthesized along the track at `path`, as
/// `trackprep irregularities` writes it: (column name, values) in file order.
#[pyfunction]
#[pyo3(signature = (path, spectrum, seed, band="1:300", spacing=0.25, alignment=None))]
fn irregularities<'py>(
    py: Python<'py>,
    path: PathBuf,
    spectrum: String,
    seed: u64,
    band: &str,
    spacing: f64,
    alignment: Option<String>,
) -> PyResult<Bound<'py, PyList>> {
    use trackprep::irregularities::spectrum::Spectrum;
    use trackprep::irregularities::synthesis::{Band, Synthesis};
    use trackprep::irregularities::Grid;
    let band = band.to_string();
    let series: Result<trackprep::irregularities::Series, Error> = py.detach(move || {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(ArgumentError::value(
                "spacing",
                spacing,
                "expected a positive finite number",
            )
            .into());
        }
        let band = Band::parse(&band)?;
        band.check(spacing)?;
        let spectrum = Spectrum::resolve(&spectrum)?;
        let input = trackprep::input::read_track_named(
            &path,
            &SettingsOverride::default(),
            alignment.as_deref(),
        )?;
        let (start, end) = input.track().stations();
        Ok(Synthesis::new(&spectrum, band, seed).series(&Grid::new(start, end, spacing)))
    });
    let series = series.map_err(|e| track_error(py, e))?;
    let list = PyList::empty(py);
    list.append(("station", series.station.into_pyarray(py)))?;
    for (ch, values) in trackprep::irregularities::Irr::ALL
        .iter()
        .zip(series.values)
    {
        list.append((ch.name(), values.into_pyarray(py)))?;
    }
    Ok(list)
}

/// Writes the files of `tracks` into `out_dir` as the command line's
/// `build` does (one output set: all files or none); returns their paths.
#[pyfunction]
#[pyo3(signature = (tracks, out_dir, formats, compression="zstd", mcap_encoding="protobuf"))]
fn write(
    py: Python<'_>,
    tracks: Vec<Py<TrackHandle>>,
    out_dir: PathBuf,
    formats: Vec<String>,
    compression: &str,
    mcap_encoding: &str,
) -> PyResult<Vec<String>> {
    let mut parsed = Vec::with_capacity(formats.len());
    for f in &formats {
        let format: Format = choice(py, "formats", Some(f))?.expect("a value was given");
        if !parsed.contains(&format) {
            parsed.push(format);
        }
    }
    let output = OutputOptions {
        rails: false,
        formats: parsed,
        compression: choice::<Compression>(py, "compression", Some(compression))?
            .expect("a value was given"),
        mcap_encoding: choice::<trackprep::format::mcap::Encoding>(
            py,
            "mcap_encoding",
            Some(mcap_encoding),
        )?
        .expect("a value was given"),
        ancf: false,
    };
    let inputs: Vec<TrackInput> = tracks.iter().map(|t| t.get().input.clone()).collect();
    let outcomes = py
        .detach(|| {
            Build::of_inputs(inputs)
                .out_dir(out_dir)
                .output(output)
                .run()
        })
        .map_err(|e| track_error(py, e))?;
    Ok(outcomes
        .outcomes
        .iter()
        .flat_map(|o| o.written.iter().map(|p| p.display().to_string()))
        .collect())
}

/// Nadal's limit (tan α − μ)/(1 + μ tan α) (P2-12), α in degrees.
#[pyfunction]
fn nadal(py: Python<'_>, flange_angle: f64, mu: f64) -> PyResult<f64> {
    let alpha = flange_angle.to_radians();
    limits::check_flange_and_friction(alpha, mu).map_err(|e| track_error(py, e))?;
    Ok(limits::nadal_limit(alpha, mu))
}

/// The climb-equation coefficients (c_L, c_V) (P2-11), α in degrees.
#[pyfunction]
fn coefficients(py: Python<'_>, flange_angle: f64, mu: f64) -> PyResult<(f64, f64)> {
    let alpha = flange_angle.to_radians();
    limits::check_flange_and_friction(alpha, mu).map_err(|e| track_error(py, e))?;
    let c = limits::climb_coefficients(alpha, mu);
    Ok((c.c_l, c.c_v))
}

/// The friction-direction angle γ_c [degrees] of a climb velocity and a
/// forward velocity [m/s] (P2-29).
#[pyfunction]
fn gamma_c(py: Python<'_>, climb_velocity: f64, speed: f64) -> PyResult<f64> {
    limits::gamma_c(climb_velocity, speed)
        .map(f64::to_degrees)
        .map_err(|e| track_error(py, e))
}

/// The spatial L/V limit (P2-33), angles in degrees; `None` where no finite
/// limit exists (friction lock).
#[pyfunction]
#[pyo3(signature = (flange_angle, mu, gamma_c, friction_sense="nadal"))]
fn spatial(
    py: Python<'_>,
    flange_angle: f64,
    mu: f64,
    gamma_c: f64,
    friction_sense: &str,
) -> PyResult<Option<f64>> {
    let sense = named(py, "friction_sense", friction_sense)?;
    let alpha = flange_angle.to_radians();
    limits::check_flange_and_friction(alpha, mu).map_err(|e| track_error(py, e))?;
    let gamma = gamma_from_degrees(gamma_c).map_err(|e| track_error(py, e))?;
    Ok(limits::spatial_limit(alpha, mu, gamma, sense))
}

/// A table as (names, columns, notes): arrays of float64 (NaN where
/// undefined) or bool, lists of str.
fn table_out<'py>(py: Python<'py>, table: Table) -> PyResult<Bound<'py, PyAny>> {
    let columns = PyList::empty(py);
    for k in 0..table.names.len() {
        let cells = table.rows.iter().map(|r| &r[k]);
        let column = match table.rows.first().map(|r| &r[k]) {
            Some(Cell::Text(_)) => PyList::new(
                py,
                cells.map(|c| match c {
                    Cell::Text(t) => *t,
                    _ => "",
                }),
            )?
            .into_any(),
            Some(Cell::Flag(_)) => cells
                .map(|c| matches!(c, Cell::Flag(true)))
                .collect::<Vec<bool>>()
                .into_pyarray(py)
                .into_any(),
            _ => cells
                .map(|c| match c {
                    Cell::Number(Some(x)) => trackprep::columns::as_written(*x),
                    _ => f64::NAN,
                })
                .collect::<Vec<f64>>()
                .into_pyarray(py)
                .into_any(),
        };
        columns.append(column)?;
    }
    Ok((table.names, columns, table.notes)
        .into_pyobject(py)?
        .into_any())
}

/// `trackprep lv --sweep`: ranges as the command line takes them
/// (`"60:80:1"` or one value).
#[pyfunction]
#[pyo3(signature = (flange_angle, mu, speed=None, climb_velocity=None, flange_height=None,
    climb_time=None, friction_sense="nadal"))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    flange_angle: String,
    mu: String,
    speed: Option<String>,
    climb_velocity: Option<f64>,
    flange_height: Option<f64>,
    climb_time: Option<f64>,
    friction_sense: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let sense = named(py, "friction_sense", friction_sense)?;
    let climb = match (climb_velocity, flange_height, climb_time) {
        (Some(v), _, _) => ClimbVelocity::Fixed(v),
        (None, Some(height), Some(time)) => ClimbVelocity::OverFlange { height, time },
        _ => ClimbVelocity::None,
    };
    let table = py
        .detach(|| {
            let options = SweepOptions {
                flange_angles: parse_range("flange-angle", &flange_angle)?,
                mus: parse_range("mu", &mu)?,
                speeds: match &speed {
                    Some(s) => parse_range("speed", s)?,
                    None => Vec::new(),
                },
                climb,
                sense,
            };
            sweep_table(&options)
        })
        .map_err(|e| track_error(py, e))?;
    table_out(py, table)
}

/// `trackprep climb`: the prescribed climb, or with `accelerations` (a
/// path, or CSV text labelled `accelerations_label`) the estimate.
#[pyfunction]
#[pyo3(signature = (flange_angle, speed, flange_height, mu=0.5, radius=None, track=None,
    station=None, bank_angle=0.0, contact_offset=0.0, climb_time=None, profile="cubic",
    wheel_load=None, wheel_mass=None, steps=100, accelerations=None, accelerations_text=None,
    friction_sense="nadal"))]
#[allow(clippy::too_many_arguments)]
fn climb<'py>(
    py: Python<'py>,
    flange_angle: f64,
    speed: f64,
    flange_height: f64,
    mu: f64,
    radius: Option<f64>,
    track: Option<PathBuf>,
    station: Option<f64>,
    bank_angle: f64,
    contact_offset: f64,
    climb_time: Option<f64>,
    profile: &str,
    wheel_load: Option<f64>,
    wheel_mass: Option<f64>,
    steps: usize,
    accelerations: Option<PathBuf>,
    accelerations_text: Option<String>,
    friction_sense: &str,
) -> PyResult<Bound<'py, PyAny>> {
    if radius.is_some() && track.is_some() {
        return Err(track_error(
            py,
            Error::Usage("give radius or track, not both".into()),
        ));
    }
    if track.is_some() != station.is_some() {
        return Err(track_error(
            py,
            Error::Usage("track and station go together: give both or neither".into()),
        ));
    }
    let curve = match (radius, track, station) {
        (Some(r), _, _) => Curve::Radius(r),
        (None, Some(path), Some(station)) => Curve::Track { path, station },
        _ => Curve::Tangent,
    };
    let options = ClimbOptions {
        flange_angle,
        mu,
        speed,
        curve,
        bank_angle,
        contact_offset,
        flange_height,
        sense: named(py, "friction_sense", friction_sense)?,
        accelerations: accelerations.map(|path| source(path, accelerations_text)),
        climb_time,
        profile: named(py, "profile", profile)?,
        wheel_load,
        wheel_mass,
        steps,
    };
    let table = py
        .detach(|| climb_table(&options))
        .map_err(|e| track_error(py, e))?;
    table_out(py, table)
}

/// `trackprep criteria`: the exceedances of measured L and V (a path, or CSV
/// text labelled `measured`). Returns the table and whether any exceedance
/// is a violation.
#[pyfunction]
#[pyo3(signature = (measured, flange_angle, mu=0.5, speed=None, axle_sum_limit=1.5,
    aar_limit=1.0, aar_duration=0.05, jnr_limit=0.8, jnr_constant=0.04, fra_distance=1.524,
    measured_text=None))]
#[allow(clippy::too_many_arguments)]
fn criteria<'py>(
    py: Python<'py>,
    measured: PathBuf,
    flange_angle: f64,
    mu: f64,
    speed: Option<f64>,
    axle_sum_limit: f64,
    aar_limit: f64,
    aar_duration: f64,
    jnr_limit: f64,
    jnr_constant: f64,
    fra_distance: f64,
    measured_text: Option<String>,
) -> PyResult<(Bound<'py, PyAny>, bool)> {
    let options = CriteriaOptions {
        measured: source(measured, measured_text),
        flange_angle,
        mu,
        speed,
        axle_sum_limit,
        aar_limit,
        aar_duration,
        jnr_limit,
        jnr_constant,
        fra_distance,
    };
    let (table, violation) = py
        .detach(|| criteria_table(&options))
        .map_err(|e| track_error(py, e))?;
    Ok((table_out(py, table)?, violation))
}

/// Checks a Parquet file that `build` wrote: its columns are a node file's
/// or a joints report's, and its bytes and footer match the checksums
/// written with them. Returns the table, `"nodes"` or `"joints"`.
#[pyfunction]
fn verify_parquet(py: Python<'_>, path: PathBuf) -> PyResult<&'static str> {
    py.detach(|| trackprep::format::parquet::open_verified(&path).map(|(_, table, _)| table.name()))
        .map_err(|e| track_error(py, e))
}

/// The node columns' units and descriptions, in file order: (name, unit, description).
#[pyfunction]
fn node_column_info() -> Vec<(&'static str, &'static str, &'static str)> {
    NODE_COLUMNS
        .iter()
        .map(|c| (c.name, c.unit.symbol(), c.description))
        .collect()
}

/// The segment kinds, the values of `kind`, in the order of their codes.
#[pyfunction]
fn segment_kinds() -> Vec<&'static str> {
    SegmentKind::ALL.map(SegmentKind::name).to_vec()
}

/// The trackprep library called in-process.
#[pymodule]
mod _native {
    #[pymodule_export]
    use super::{
        build, climb, coefficients, criteria, gamma_c, irregularities, nadal, node_column_info,
        rail_columns, rail_joint_columns, segment_kinds, spatial, sweep, verify_parquet, write,
        TrackHandle,
    };
}
