//! A batch: sources expanded to files, up-to-date files skipped, the rest
//! converted in parallel, and the summary.

use super::{convert_file, is_toml, output_name, Converted, Options, Source};
use crate::columns::Q;
use crate::error::{ArgumentError, Error, InputError};
use crate::format::{Inputs, OutputLock};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::HashMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::SystemTime;

/// Suffixes of the files `convert` and `build` write; folders and globs never yield them as sources.
pub const OUTPUT_SUFFIXES: [&str; 4] = [".nodes.csv", ".joints.csv", ".table.csv", ".mcap"];

/// How progress is shown while the batch runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A progress bar on standard error (a terminal).
    Bar,
    /// One line per finished file on standard error.
    Lines,
    /// Nothing.
    Quiet,
}

/// What happened to one file.
#[derive(Debug)]
pub enum Status {
    /// Converted; its outputs are written.
    Converted(Converted),
    /// Its outputs were newer than its sources: nothing done.
    UpToDate,
    /// Refused; nothing was written for it.
    Failed(Error),
}

/// One file of the batch.
#[derive(Debug)]
pub struct FileResult {
    /// The source file.
    pub path: PathBuf,
    /// What it was read as, when known.
    pub source: Option<Source>,
    /// The outcome.
    pub status: Status,
}

impl FileResult {
    /// Whether the file failed.
    pub fn failed(&self) -> bool {
        matches!(self.status, Status::Failed(_))
    }
}

/// Whether a folder or glob entry is a survey file: `.csv`, `.toml`, `.ifc`
/// or `.xml`, not hidden, not an output of trackprep.
fn is_survey_file(path: &Path) -> bool {
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().to_lowercase()) else {
        return false;
    };
    !name.starts_with('.')
        && (name.ends_with(".csv")
            || name.ends_with(".toml")
            || crate::input::import::FileKind::of(path).is_some())
        && !OUTPUT_SUFFIXES.iter().any(|s| name.ends_with(s))
}

/// The files named by `sources`, in order, each once: a file as given; a
/// folder's survey files (not recursive) sorted by name; a glob's matching
/// survey files in its order. `exclude` (the mapping file) is left out of
/// folders and globs. A source that names nothing is a usage error.
pub fn expand_sources(sources: &[String], exclude: Option<&Path>) -> Result<Vec<PathBuf>, Error> {
    let exclude = exclude.and_then(|p| p.canonicalize().ok());
    let mut files = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut add = |path: PathBuf, files: &mut Vec<PathBuf>| {
        let key = path.canonicalize().unwrap_or_else(|_| path.clone());
        if seen.insert(key) {
            files.push(path);
        }
    };
    for source in sources {
        let path = Path::new(source);
        let mut found = Vec::new();
        if path.is_dir() {
            let entries = std::fs::read_dir(path).map_err(|e| Error::io(path, e))?;
            for entry in entries {
                let entry = entry.map_err(|e| Error::io(path, e))?;
                found.push(entry.path());
            }
            found.sort();
        } else if path.exists() {
            add(path.to_path_buf(), &mut files);
            continue;
        } else if source.contains(['*', '?', '[']) {
            let paths = glob::glob(source)
                .map_err(|e| Error::Usage(format!("`{source}` is not a valid glob: {e}")))?;
            for p in paths {
                found.push(
                    p.map_err(|e| Error::io(e.path(), std::io::Error::other(e.to_string())))?,
                );
            }
        } else {
            return Err(Error::Usage(format!("`{source}`: no such file or folder")));
        }
        let before = files.len();
        for p in found {
            let excluded = exclude.is_some() && p.canonicalize().ok() == exclude;
            if p.is_file() && is_survey_file(&p) && !excluded {
                add(p, &mut files);
            }
        }
        if files.len() == before && !path.is_dir() {
            return Err(Error::Usage(format!(
                "`{source}` matches no survey file (.csv, .toml, .ifc or .xml)"
            )));
        }
    }
    if files.is_empty() {
        return Err(Error::Usage(
            "no survey files to convert: the folders given hold no .csv, .toml, .ifc or .xml file"
                .into(),
        ));
    }
    Ok(files)
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// The files a source's outputs depend on: itself, the mapping file, and the
/// CSV a TOML track file names in `points_file`.
fn dependencies(path: &Path, options: &Options) -> Vec<PathBuf> {
    let mut deps = vec![path.to_path_buf()];
    if let Some(m) = &options.mapping {
        deps.push(m.path.clone());
    }
    if is_toml(path) {
        let points_file = crate::input::read_text(path)
            .ok()
            .and_then(|t| t.parse::<toml::Table>().ok())
            .and_then(|t| t.get("points_file")?.as_str().map(str::to_string));
        if let Some(f) = points_file {
            deps.push(path.parent().unwrap_or(Path::new("")).join(f));
        }
    }
    deps
}

/// The comment line of a converted segment table that records its source.
pub fn source_stamp(path: &Path) -> String {
    let absolute = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    format!("# source: {}", absolute.display())
}

/// Whether the segment table at `table` was converted from `path` (by its source stamp).
fn converted_from(table: &Path, path: &Path) -> bool {
    let Ok(file) = crate::input::file::open_input(table) else {
        return false;
    };
    let stamp = source_stamp(path);
    let mut reader = std::io::BufReader::new(file);
    let mut line = Vec::new();
    // The stamp is among the first comment lines; a few suffice.
    for n in 1..=8 {
        match crate::input::file::read_line_bounded(&mut reader, &mut line, table, n) {
            Ok(true) => {
                if String::from_utf8_lossy(&line).trim_end() == stamp {
                    return true;
                }
            }
            _ => return false,
        }
    }
    false
}

/// Whether every output of `path` exists, is at least as new as every
/// dependency (the rule of `make`), and was converted from this very file
/// (outputs of another file of the same name are not up to date).
pub fn up_to_date(path: &Path, options: &Options) -> bool {
    // An alignment file's outputs are named by its alignments, known only
    // once it is read, and carry no source stamp: it is always converted.
    if crate::input::import::FileKind::of(path).is_some() {
        return false;
    }
    let outputs = super::batch_output_paths(&output_name(path), options);
    let Some(oldest_output) = outputs
        .iter()
        .map(|p| modified(p))
        .collect::<Option<Vec<_>>>()
    else {
        return false;
    };
    let Some(newest_dep) = dependencies(path, options)
        .iter()
        .map(|p| modified(p))
        .collect::<Option<Vec<_>>>()
    else {
        return false;
    };
    let table = outputs.last().expect("the segment table is an output");
    oldest_output.iter().min() >= newest_dep.iter().max() && converted_from(table, path)
}

/// Most worker threads per core: more only adds contention (and, unbounded,
/// can start threads until the machine drowns).
pub const MAX_JOBS_PER_CORE: usize = 4;

/// The worker count for `requested` jobs on this machine, and a note when it was capped.
pub fn job_count(requested: Option<usize>) -> (usize, Option<String>) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match requested {
        None => (cores, None),
        Some(n) if n > cores * MAX_JOBS_PER_CORE => {
            let cap = cores * MAX_JOBS_PER_CORE;
            (
                cap,
                Some(format!(
                    "--jobs {n}: capped at {cap} ({MAX_JOBS_PER_CORE} per core on {cores} cores)"
                )),
            )
        }
        Some(n) => (n.max(1), None),
    }
}

/// Every file a batch reads: its sources, the mapping file and the CSV files
/// TOML sources name.
pub fn batch_inputs(files: &[PathBuf], options: &Options) -> Inputs {
    let mut inputs = Inputs::new();
    for f in files {
        for d in dependencies(f, options) {
            inputs.add(&d);
        }
    }
    inputs
}

/// The output names of each of `files`, as far as they can meet another's:
/// a file's stem, except for an alignment file whose stem is `Y` where
/// another file's is `Y.…`, or the other way round, whose alignments are
/// read for their names (`t.xml` with an alignment `a` writes `t.a.*`, as
/// `t.a.csv` does). An alignment file that cannot be read has its stem (it
/// fails when converted).
fn file_output_names(files: &[PathBuf]) -> Vec<Vec<String>> {
    let stems: Vec<String> = files.iter().map(|f| output_name(f)).collect();
    let nested = |outer: &str, inner: &str| {
        inner.len() > outer.len()
            && inner.starts_with(outer)
            && inner[outer.len()..].starts_with('.')
    };
    files
        .iter()
        .zip(&stems)
        .map(|(f, stem)| {
            let meets = stems
                .iter()
                .any(|other| nested(stem, other) || nested(other, stem));
            match crate::input::import::FileKind::of(f) {
                Some(kind) if meets => crate::input::alignment_output_names(f, kind)
                    .unwrap_or_else(|_| vec![stem.clone()]),
                _ => vec![stem.clone()],
            }
        })
        .collect()
}

/// For each of `files`, the error that refuses it because its outputs would
/// overwrite those of an earlier file (the first in command-line order keeps
/// its outputs, whatever order the threads run in): the same stem, or an
/// output name in common ([`file_output_names`]).
fn clashes(files: &[PathBuf]) -> Vec<Option<Error>> {
    let names = file_output_names(files);
    let mut stem_owner: HashMap<String, &Path> = HashMap::new();
    let mut name_owner: HashMap<&str, &Path> = HashMap::new();
    let mut clash: Vec<Option<Error>> = Vec::with_capacity(files.len());
    for (f, names) in files.iter().zip(&names) {
        let stem = output_name(f);
        let first = match stem_owner.get(&stem) {
            Some(first) => Some((stem.as_str(), *first)),
            None => names
                .iter()
                .find_map(|n| name_owner.get(n.as_str()).map(|first| (n.as_str(), *first))),
        };
        match first {
            Some((name, first)) => clash.push(Some(
                InputError::new(
                    f,
                    0,
                    0,
                    format!(
                        "its outputs `{name}.*` would overwrite those of {}: rename one, or convert them into different --out folders",
                        first.display()
                    ),
                )
                .into(),
            )),
            None => {
                stem_owner.insert(stem, f);
                for n in names {
                    name_owner.insert(n, f);
                }
                clash.push(None);
            }
        }
    }
    clash
}

/// Converts `files` into `options.out_dir` with `options.jobs` threads and
/// returns one result per file, in the order given. A failing (or panicking)
/// file is a result, never the end of the batch; two files with the same
/// output name would overwrite each other, so the later ones fail, decided
/// before any is converted ([`clashes`]).
pub fn run(
    files: &[PathBuf],
    options: &Options,
    progress: Progress,
) -> Result<Vec<FileResult>, Error> {
    let lock = OutputLock::acquire(&options.out_dir)?;
    let inputs = batch_inputs(files, options);
    // An output that would replace a file the batch reads stops the batch before anything is written.
    for f in files {
        for out in super::batch_output_paths(&output_name(f), options) {
            if let Some(input) = inputs.find(&out) {
                return Err(ArgumentError::within(
                    "out",
                    format!(
                        "{}: converting {} would replace {}, which this batch reads: choose another ",
                        out.display(),
                        f.display(),
                        input.display()
                    ),
                    " folder",
                )
                .into());
            }
        }
    }
    let clash = clashes(files);
    let (threads, capped) = job_count(options.jobs);
    if let (Some(note), false) = (capped, progress == Progress::Quiet) {
        let _ = writeln!(std::io::stderr(), "trackprep: note: {note}");
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::Usage(format!("cannot start {threads} worker threads: {e}")))?;
    let bar = match progress {
        Progress::Bar => {
            let bar = ProgressBar::new(files.len() as u64);
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} files {elapsed_precise} {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            Some(bar)
        }
        _ => None,
    };
    let done = AtomicUsize::new(0);
    let total = files.len();
    let items: Vec<(&PathBuf, Option<Error>)> = files.iter().zip(clash).collect();
    let results: Vec<FileResult> = pool.install(|| {
        items
            .into_par_iter()
            .map(|(path, clash)| {
                let result = match clash {
                    Some(e) => FileResult {
                        path: path.clone(),
                        source: None,
                        status: Status::Failed(e),
                    },
                    None => {
                        // On a terminal, a long sampled fit shows how far it is.
                        let fitting = |f: f64| {
                            if let Some(bar) = &bar {
                                bar.set_message(format!(
                                    "{}: fitting {:.0} %",
                                    path.display(),
                                    f * 100.0
                                ));
                            }
                        };
                        one(path, options, &lock, &inputs, &fitting)
                    }
                };
                let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                let status = match &result.status {
                    Status::Converted(_) => "converted",
                    Status::UpToDate => "up to date",
                    Status::Failed(_) => "failed",
                };
                match (&bar, progress) {
                    (Some(bar), _) => {
                        bar.set_message(format!("{}: {status}", path.display()));
                        bar.inc(1);
                    }
                    (None, Progress::Lines) => {
                        let _ = writeln!(
                            std::io::stderr(),
                            "[{k}/{total}] {}: {status}",
                            path.display()
                        );
                    }
                    _ => {}
                }
                result
            })
            .collect()
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    Ok(results)
}

/// One file: skipped if up to date, else converted, a panic caught as a failure.
fn one(
    path: &Path,
    options: &Options,
    lock: &OutputLock,
    inputs: &Inputs,
    progress: &(dyn Fn(f64) + Sync),
) -> FileResult {
    if !options.force && up_to_date(path, options) {
        return FileResult {
            path: path.to_path_buf(),
            source: None,
            status: Status::UpToDate,
        };
    }
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        convert_file(path, options, lock, inputs, progress)
    }));
    let (source, status) = match outcome {
        Ok(Ok((source, converted))) => (Some(source), Status::Converted(converted)),
        Ok(Err(failure)) => (failure.source, Status::Failed(failure.error)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            (
                None,
                Status::Failed(
                    InputError::new(
                        path,
                        0,
                        0,
                        format!("internal error, please report it: {what}"),
                    )
                    .into(),
                ),
            )
        }
    };
    FileResult {
        path: path.to_path_buf(),
        source,
        status,
    }
}

/// The summary: one row per file (file, input, segments, length, worst joint,
/// status), aligned; `worst` names the quantity of the worst-joint column.
pub fn summary(results: &[FileResult], worst: Q) -> String {
    let header = [
        "file".to_string(),
        "input".to_string(),
        "segments".to_string(),
        "length [m]".to_string(),
        format!("worst joint (|Δ{}|)", worst.name()),
        "status".to_string(),
    ];
    let mut rows = vec![header];
    for r in results {
        let source = r.source.map_or("—".to_string(), |s| s.to_string());
        let row = match &r.status {
            Status::Converted(c) => [
                r.path.display().to_string(),
                source,
                c.segments.to_string(),
                crate::number::millimetres(c.length),
                c.worst.map_or("—".to_string(), |w| {
                    let note = if w.frenet_vertical {
                        " (vertical curve on straight track)"
                    } else {
                        ""
                    };
                    // A jump that rounds to zero is 0, not -0.0000.
                    let jump = match format!("{:+.4}", w.jump) {
                        j if j.trim_start_matches(['+', '-']) == "0.0000" => "0".to_string(),
                        j => j,
                    };
                    format!(
                        "#{} at {} m: {jump}{note}",
                        w.index,
                        crate::number::millimetres(w.s)
                    )
                }),
                "converted".to_string(),
            ],
            Status::UpToDate => [
                r.path.display().to_string(),
                source,
                "—".into(),
                "—".into(),
                "—".into(),
                "up to date".into(),
            ],
            Status::Failed(_) => [
                r.path.display().to_string(),
                source,
                "—".into(),
                "—".into(),
                "—".into(),
                "FAILED".into(),
            ],
        };
        rows.push(row);
    }
    crate::number::aligned_columns(&rows)
}
