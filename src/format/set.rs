//! The outputs of one run, written as a set: every file is produced to a
//! temporary file beside its target first, and only when all of them are
//! complete and synced are they renamed into place. A run that fails at any
//! point leaves every previous output as it was and no temporary file behind.
//!
//! Two further rules hold for every set:
//! - an output never replaces a file the same run reads (its inputs are
//!   named when the set is made, and compared by identity, not by name);
//! - a run holds an advisory lock on the output folder while it writes, so
//!   two runs writing the same folder take turns instead of interleaving
//!   their files (the second waits, and says so on standard error);
//! - no two outputs of one run have the same path: every set claims its
//!   paths from the run's lock before it writes, and a path claimed twice is
//!   an error naming both claimants, so one output never silently replaces
//!   another;
//! - a temporary file carries the pid of the process writing it
//!   (`.<name>.<pid>.<random>.tmp`), so a run that takes the folder's lock
//!   removes the temporaries that killed runs left there.

use crate::error::{ArgumentError, Error};
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;
use tempfile::NamedTempFile;

/// The buffered temporary file a writer fills; it can seek (MCAP needs to).
pub type TempWriter = BufWriter<Writeback>;

/// A temporary file that asks the kernel to start writing its pages to disk
/// as soon as every [`Writeback::STEP`] bytes are written.
///
/// Every output is synced before it is renamed into place. Left to itself,
/// the kernel holds a file's pages in memory until that sync, and the run
/// then waits for the whole file to reach the disk (0.23 s for a 391 MB node
/// file on this project's bench machine) with nothing left to overlap it.
/// Started early, the disk writes while the run is still computing, and the
/// final sync waits only for the last pages. It is a hint: the sync before
/// the rename is what makes the file durable, as before.
#[derive(Debug)]
pub struct Writeback {
    file: NamedTempFile,
    /// The offset the next write goes to.
    position: u64,
    /// Where the range not yet handed to the kernel for writeback starts.
    started: u64,
}

impl Writeback {
    /// How many new bytes make a range worth starting writeback for.
    pub const STEP: u64 = 8 << 20;

    fn new(file: NamedTempFile) -> Writeback {
        Writeback {
            file,
            position: 0,
            started: 0,
        }
    }

    /// Starts writeback of the bytes written since the last start, once there are [`Writeback::STEP`] of them.
    fn start_writeback(&mut self) {
        if self.position < self.started + Self::STEP {
            return;
        }
        #[cfg(target_os = "linux")]
        {
            use std::os::fd::AsRawFd;
            // SAFETY: a plain system call on a descriptor this value owns; it
            // only schedules writeback, and an error (an old kernel, a file
            // system without it) just leaves the pages to the final sync.
            unsafe {
                libc::sync_file_range(
                    self.file.as_file().as_raw_fd(),
                    self.started as libc::off64_t,
                    (self.position - self.started) as libc::off64_t,
                    libc::SYNC_FILE_RANGE_WRITE,
                );
            }
        }
        self.started = self.position;
    }

    fn into_inner(self) -> NamedTempFile {
        self.file
    }
}

impl Write for Writeback {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.position += n as u64;
        self.start_writeback();
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Seek for Writeback {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        // A writer that goes back to patch a header re-dirties pages that
        // may already be on their way; the final sync writes them again.
        // Writeback resumes once writing has gone a step past `started`.
        self.position = self.file.seek(to)?;
        Ok(self.position)
    }
}

/// An advisory lock on an output folder, held until dropped.
///
/// The lock is taken on the folder itself (an `flock` of its descriptor), so
/// it leaves no lock file behind. It is per open descriptor: one lock per
/// folder and run, shared by everything the run writes there. It also keeps
/// the run's register of output paths ([`OutputLock::claim`]).
#[derive(Debug)]
pub struct OutputLock {
    dir: PathBuf,
    _handle: File,
    /// The folder this run created, removed again if the run leaves it empty.
    created: Option<PathBuf>,
    /// Every output path claimed in this run (by [`claim_key`]), with what claimed it.
    claims: Mutex<HashMap<PathBuf, String>>,
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // A failed run leaves no empty `--out` folder behind; `remove_dir`
        // refuses a folder that holds anything, so written files are safe.
        if let Some(dir) = &self.created {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

impl OutputLock {
    /// Creates `dir` if needed and locks it, waiting for another run that holds it.
    pub fn acquire(dir: &Path) -> Result<OutputLock, Error> {
        // An empty folder name is the current folder, and stays empty in the paths written.
        let fs_dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if crate::input::file::is_stdin(fs_dir) {
            return Err(ArgumentError::value(
                "out",
                "-",
                "this command writes a set of files, so its output must be a folder, \
                 not standard output (leave ",
            )
            .then_name()
            .then(" out to write beside the input)")
            .into());
        }
        let mut created = None;
        match std::fs::metadata(fs_dir) {
            Ok(m) if !m.is_dir() => {
                return Err(ArgumentError::within(
                    "out",
                    format!(
                        "{}: exists and is not a folder: the output folder (",
                        fs_dir.display()
                    ),
                    ") must be a folder, or a path that does not exist yet",
                )
                .into())
            }
            Ok(_) => {}
            Err(_) => {
                std::fs::create_dir_all(fs_dir).map_err(|e| {
                    Error::Usage(format!(
                        "{}: cannot create the output folder: {e}",
                        fs_dir.display()
                    ))
                })?;
                created = Some(fs_dir.to_path_buf());
            }
        }
        let handle = lock_handle(fs_dir)?;
        match handle.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let _ = writeln!(
                    std::io::stderr(),
                    "trackprep: waiting for another run writing to {}",
                    fs_dir.display()
                );
                handle.lock().map_err(|e| Error::io(fs_dir, e))?;
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(Error::io(fs_dir, e)),
        }
        // Holding the lock, no other run is writing here: a temporary left
        // by a process that no longer exists is a killed run's.
        remove_stale_temporaries(fs_dir);
        Ok(OutputLock {
            dir: dir.to_path_buf(),
            _handle: handle,
            created,
            claims: Mutex::new(HashMap::new()),
        })
    }

    /// The locked folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Claims `paths` for `source` (what writes them, as messages name it)
    /// for the rest of the run. A path claimed before in this run, or twice
    /// in `paths`, is an error naming both claimants, and then none of
    /// `paths` is claimed. Paths are compared by [`claim_key`] (`d/./x` is `d/x`).
    pub fn claim(&self, paths: &[PathBuf], source: &str) -> Result<(), Error> {
        // A panic elsewhere while the register was held leaves it whole: use it.
        let mut claims = self.claims.lock().unwrap_or_else(|e| e.into_inner());
        let mut new: Vec<PathBuf> = Vec::with_capacity(paths.len());
        for path in paths {
            let key = claim_key(path);
            let first = match claims.get(&key) {
                Some(first) => Some(first.as_str()),
                None => new.contains(&key).then_some(source),
            };
            if let Some(first) = first {
                return Err(claimed_twice(path, first, source).into());
            }
            new.push(key);
        }
        for key in new {
            claims.insert(key, source.to_string());
        }
        Ok(())
    }
}

/// The error for `path`, claimed by `first` and then by `second`.
fn claimed_twice(path: &Path, first: &str, second: &str) -> ArgumentError {
    let who = if first == second {
        format!("{first} would write this file twice")
    } else {
        format!("both {first} and {second} would write this file")
    };
    ArgumentError::within(
        "out",
        format!(
            "{}: {who}: refused, so that one output does not replace another \
             (nothing of {second} is written; rename one of them, or write them into different ",
            path.display()
        ),
        " folders)",
    )
}

/// The form of `path` in which two paths to one file of a folder compare
/// equal: without `.` components (`d/./x` and `./d/x` are `d/x`). Every
/// path of a lock is in its one folder, so nothing else can differ.
fn claim_key(path: &Path) -> PathBuf {
    path.components()
        .filter(|c| !matches!(c, Component::CurDir))
        .collect()
}

#[cfg(unix)]
fn lock_handle(dir: &Path) -> Result<File, Error> {
    File::open(dir).map_err(|e| Error::io(dir, e))
}

#[cfg(not(unix))]
fn lock_handle(dir: &Path) -> Result<File, Error> {
    // Folders cannot be opened as files here: lock a hidden file inside instead.
    let path = dir.join(".trackprep.lock");
    std::fs::OpenOptions::new()
        .create(true)
        .write(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| Error::io(&path, e))
}

/// The identity of an existing file: device and inode where there are such,
/// else its canonical path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum FileId {
    #[cfg(unix)]
    Inode(u64, u64),
    #[cfg_attr(unix, allow(dead_code))]
    Path(PathBuf),
}

impl FileId {
    fn of(path: &Path) -> Option<FileId> {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let m = std::fs::metadata(path).ok()?;
            Some(FileId::Inode(m.dev(), m.ino()))
        }
        #[cfg(not(unix))]
        {
            path.canonicalize().ok().map(FileId::Path)
        }
    }
}

/// The files a run reads; no output may replace one of them.
#[derive(Debug, Clone, Default)]
pub struct Inputs {
    files: Vec<(PathBuf, FileId)>,
}

impl Inputs {
    /// No inputs.
    pub fn new() -> Inputs {
        Inputs::default()
    }

    /// The inputs `paths` (those that do not exist are not inputs and are skipped).
    pub fn of<P: AsRef<Path>>(paths: impl IntoIterator<Item = P>) -> Inputs {
        let mut inputs = Inputs::new();
        for p in paths {
            inputs.add(p.as_ref());
        }
        inputs
    }

    /// Adds `path` as an input.
    pub fn add(&mut self, path: &Path) {
        if let Some(id) = FileId::of(path) {
            if !self.files.iter().any(|(_, known)| *known == id) {
                self.files.push((path.to_path_buf(), id));
            }
        }
    }

    /// The input that `output` is (the same file, by identity), if any.
    pub fn find(&self, output: &Path) -> Option<&Path> {
        let id = FileId::of(output)?;
        self.files
            .iter()
            .find(|(_, known)| *known == id)
            .map(|(p, _)| p.as_path())
    }

    /// An error if writing `output` would replace one of the inputs.
    pub fn check(&self, output: &Path) -> Result<(), Error> {
        match self.find(output) {
            None => Ok(()),
            Some(input) => Err(ArgumentError::within(
                "out",
                format!(
                    "{}: this output would replace {}, which this run reads: choose another ",
                    output.display(),
                    input.display()
                ),
                " folder (or rename the input)",
            )
            .into()),
        }
    }
}

/// A file written to its temporary name, waiting for the set to commit.
#[derive(Debug)]
struct Staged {
    temp: NamedTempFile,
    path: PathBuf,
}

/// The outputs of a run, staged to temporary files and renamed together by [`OutputSet::commit`].
///
/// Dropping a set without committing removes its temporary files and leaves
/// the targets untouched.
#[derive(Debug)]
pub struct OutputSet<'a> {
    lock: &'a OutputLock,
    inputs: &'a Inputs,
    staged: Vec<Staged>,
    /// The paths this set claimed from the lock (by [`claim_key`]).
    claimed: Vec<PathBuf>,
    /// Subfolders this set created for its files, whose parents gain a name at commit.
    created: Vec<PathBuf>,
}

impl<'a> OutputSet<'a> {
    /// A set writing into the folder `lock` holds, that must not replace any of `inputs`.
    pub fn new(lock: &'a OutputLock, inputs: &'a Inputs) -> OutputSet<'a> {
        OutputSet {
            lock,
            inputs,
            staged: Vec::new(),
            claimed: Vec::new(),
            created: Vec::new(),
        }
    }

    /// Claims `paths` for `source` from the run's lock ([`OutputLock::claim`]),
    /// after checking them ([`OutputSet::check`]): a set claims every path it
    /// plans to write before it writes the first, so that a path another set
    /// of the run (or this one, for another source) writes is refused before
    /// anything is. [`OutputSet::stage`] claims a path not claimed yet itself.
    pub fn claim(&mut self, paths: &[PathBuf], source: &str) -> Result<(), Error> {
        for p in paths {
            self.check(p)?;
        }
        self.lock.claim(paths, source)?;
        self.claimed.extend(paths.iter().map(|p| claim_key(p)));
        Ok(())
    }

    /// The folder the set writes into.
    pub fn dir(&self) -> &Path {
        self.lock.dir()
    }

    /// The path of output file `name` in the set's folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.lock.dir().join(name)
    }

    /// An error if `path` may not be written by this set: it is one of the
    /// inputs, a folder, or outside the locked folder.
    pub fn check(&self, path: &Path) -> Result<(), Error> {
        self.inputs.check(path)?;
        if path.is_dir() {
            return Err(Error::Usage(format!(
                "{}: is a folder: cannot write an output file there",
                path.display()
            )));
        }
        if path.parent() != Some(self.lock.dir()) && !in_subfolder(path, self.lock.dir()) {
            return Err(Error::Usage(format!(
                "{}: not in the locked output folder {}",
                path.display(),
                self.lock.dir().display()
            )));
        }
        Ok(())
    }

    /// Writes `path` (in the set's folder) to a temporary file with `write`, synced,
    /// to be renamed over `path` at [`OutputSet::commit`].
    pub fn stage<T>(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut TempWriter) -> Result<T, Error>,
    ) -> Result<T, Error> {
        if self.claimed.contains(&claim_key(path)) {
            self.check(path)?;
        } else {
            self.claim(&[path.to_path_buf()], "another output of this run")?;
        }
        let temp = temp_beside(path)?;
        let mut writer = BufWriter::with_capacity(1 << 20, Writeback::new(temp));
        let value = write(&mut writer)?;
        let temp = writer
            .into_inner()
            .map_err(|e| Error::io(path, e.into_error()))?
            .into_inner();
        temp.as_file().sync_all().map_err(|e| Error::io(path, e))?;
        self.staged.push(Staged {
            temp,
            path: path.to_path_buf(),
        });
        Ok(value)
    }

    /// Stages `path` with the bytes of `staged`, a file this set staged
    /// before: a second name of the same synced temporary file (a hard link)
    /// where the file system allows, else a synced copy. `path` may be in a
    /// subfolder of the set's folder, created if needed.
    pub fn stage_same_bytes(&mut self, path: &Path, staged: &Path) -> Result<(), Error> {
        let from = self
            .staged
            .iter()
            .find(|s| claim_key(&s.path) == claim_key(staged))
            .map(|s| s.temp.path().to_path_buf())
            .ok_or_else(|| {
                Error::Usage(format!(
                    "{}: not an output of this run, so {} cannot take its bytes",
                    staged.display(),
                    path.display()
                ))
            })?;
        if self.claimed.contains(&claim_key(path)) {
            self.check(path)?;
        } else {
            self.claim(&[path.to_path_buf()], "another output of this run")?;
        }
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if !dir.is_dir() {
            let mut missing = Some(dir);
            while let Some(d) = missing.filter(|d| !d.as_os_str().is_empty() && !d.is_dir()) {
                self.created.push(d.to_path_buf());
                missing = d.parent();
            }
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        // This run holds the folder's lock, so temporaries here of processes gone are a killed run's.
        remove_stale_temporaries(dir);
        let linked = with_temp_builder(path, |b| {
            b.make_in(dir, |p| {
                std::fs::hard_link(&from, p)?;
                File::open(p)
            })
        });
        let temp = match linked {
            Ok(temp) => temp,
            Err(_) => {
                let temp = temp_beside(path)?;
                let mut source = File::open(&from).map_err(|e| Error::io(staged, e))?;
                std::io::copy(&mut source, &mut temp.as_file()).map_err(|e| Error::io(path, e))?;
                temp.as_file().sync_all().map_err(|e| Error::io(path, e))?;
                temp
            }
        };
        self.staged.push(Staged {
            temp,
            path: path.to_path_buf(),
        });
        Ok(())
    }

    /// [`OutputSet::stage`] for writers of plain bytes.
    pub fn stage_bytes(&mut self, path: &Path, bytes: &[u8]) -> Result<(), Error> {
        self.stage(path, |w| w.write_all(bytes).map_err(|e| Error::io(path, e)))
    }

    /// Renames every staged file over its target, in the order staged, and
    /// returns the paths. The inputs are checked once more first, in case a
    /// file appeared under an output's name while the set was written.
    pub fn commit(self) -> Result<Vec<PathBuf>, Error> {
        for s in &self.staged {
            self.inputs.check(&s.path)?;
        }
        let mut written = Vec::with_capacity(self.staged.len());
        for Staged { temp, path } in self.staged {
            temp.persist(&path).map_err(|e| Error::io(&path, e.error))?;
            written.push(path);
        }
        // The folders that gained a name: those of the files, and the
        // parents of the folders this set created.
        let mut dirs: Vec<&Path> = Vec::new();
        for d in written
            .iter()
            .chain(&self.created)
            .filter_map(|p| p.parent())
        {
            if !dirs.contains(&d) {
                dirs.push(d);
            }
        }
        for d in dirs {
            sync_dir(if d.as_os_str().is_empty() {
                Path::new(".")
            } else {
                d
            });
        }
        Ok(written)
    }
}

/// How many random characters a temporary file's name has (tempfile's default).
const TEMP_RANDOM: usize = 6;

/// A temporary file in the folder of `path`, hidden, named after it and the
/// writing process (`.<name>.<pid>.<random>.tmp`, see [`stale_temporary_pid`]),
/// with the usual 0666-minus-umask mode rather than a temporary file's 0600.
pub(crate) fn temp_beside(path: &Path) -> Result<NamedTempFile, Error> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    with_temp_builder(path, |b| b.tempfile_in(dir)).map_err(|e| Error::io(path, e))
}

/// `make` given the builder of [`temp_beside`]'s names and mode.
fn with_temp_builder<R>(path: &Path, make: impl FnOnce(&tempfile::Builder) -> R) -> R {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.{}.", std::process::id());
    let mut builder = tempfile::Builder::new();
    builder
        .prefix(&prefix)
        .suffix(".tmp")
        .rand_bytes(TEMP_RANDOM);
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    make(&builder)
}

/// Whether `path` is in a subfolder of `dir` (by name: no `..` on the way).
fn in_subfolder(path: &Path, dir: &Path) -> bool {
    path.strip_prefix(dir).is_ok_and(|rest| {
        rest.components().count() > 1
            && rest
                .components()
                .all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
    })
}

/// The pid in the name of a temporary file [`temp_beside`] makes,
/// `.<name>.<pid>.<random>.tmp` (`<name>` not empty, `<pid>` decimal without
/// a leading zero, `<random>` six ASCII letters or digits); `None` for any
/// other name, which is never taken for one of trackprep's temporaries.
fn stale_temporary_pid(file_name: &str) -> Option<u32> {
    let inner = file_name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (rest, random) = inner.rsplit_once('.')?;
    let (name, pid) = rest.rsplit_once('.')?;
    let random_ok =
        random.len() == TEMP_RANDOM && random.bytes().all(|b| b.is_ascii_alphanumeric());
    let pid_ok =
        !pid.is_empty() && !pid.starts_with('0') && pid.bytes().all(|b| b.is_ascii_digit());
    if name.is_empty() || !random_ok || !pid_ok {
        return None;
    }
    // A pid is a positive pid_t.
    pid.parse::<u32>().ok().filter(|&p| p <= i32::MAX as u32)
}

/// Whether a process with id `pid` exists (one of another user counts).
#[cfg(unix)]
fn process_exists(pid: u32) -> bool {
    // SAFETY: signal 0 only checks that the process exists and may be signalled.
    let r = unsafe { libc::kill(pid as libc::pid_t, 0) };
    r == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

/// Removes from `dir` the temporary files ([`temp_beside`]) of processes that
/// no longer exist: what a killed run left behind. Called with the folder's
/// lock held, when no other run writes there; only regular files named as
/// trackprep names its temporaries are touched, and those of a live process
/// (this one, or a pid reused since) stay. Best effort: an error leaves the file.
fn remove_stale_temporaries(dir: &Path) {
    #[cfg(unix)]
    {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(pid) = name.to_str().and_then(stale_temporary_pid) else {
                continue;
            };
            let is_file = entry.file_type().is_ok_and(|t| t.is_file());
            if is_file && !process_exists(pid) {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// Syncs a folder so the renames in it survive a power cut; best effort, as
/// not every file system supports it.
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn nothing_is_replaced_until_every_file_is_staged() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
        std::fs::write(&a, "old a").unwrap();
        std::fs::write(&b, "old b").unwrap();
        let lock = OutputLock::acquire(dir.path()).unwrap();
        let none = Inputs::new();
        let mut set = OutputSet::new(&lock, &none);
        set.stage_bytes(&a, b"new a").unwrap();
        let err = set
            .stage(&b, |_| {
                Err::<(), _>(Error::Usage("second file failed".into()))
            })
            .unwrap_err();
        assert!(err.to_string().contains("second file failed"));
        drop(set);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "old b");
        assert_eq!(names(dir.path()), ["a.csv", "b.csv"]);

        // The paths stay claimed for the failed run: the next run writes them.
        drop(lock);
        let lock = OutputLock::acquire(dir.path()).unwrap();
        let mut set = OutputSet::new(&lock, &none);
        set.stage_bytes(&a, b"new a").unwrap();
        set.stage_bytes(&b, b"new b").unwrap();
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        assert_eq!(set.commit().unwrap(), vec![a.clone(), b.clone()]);
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "new b");
        assert_eq!(names(dir.path()), ["a.csv", "b.csv"]);
    }

    /// Writes past several writeback steps, with a seek back to patch a
    /// header as MCAP does, give exactly the bytes written.
    #[test]
    fn early_writeback_keeps_every_byte() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.bin");
        let lock = OutputLock::acquire(dir.path()).unwrap();
        let none = Inputs::new();
        let mut set = OutputSet::new(&lock, &none);
        let step = Writeback::STEP as usize;
        let data: Vec<u8> = (0..step * 5 / 2).map(|i| (i % 251) as u8).collect();
        set.stage(&path, |w| {
            for piece in data.chunks(100_003) {
                w.write_all(piece).unwrap();
            }
            w.seek(SeekFrom::Start(10)).unwrap();
            w.write_all(b"header").unwrap();
            w.seek(SeekFrom::End(0)).unwrap();
            w.write_all(&data[..step]).unwrap();
            Ok(())
        })
        .unwrap();
        let mut expected = data.clone();
        expected[10..16].copy_from_slice(b"header");
        expected.extend_from_slice(&data[..step]);
        set.commit().unwrap();
        assert!(std::fs::read(&path).unwrap() == expected);
    }

    /// A second name of a staged file, in a subfolder made for it, appears
    /// only at commit, with the same bytes; a failed set leaves neither.
    #[test]
    fn a_file_staged_under_a_second_name_appears_with_its_set() {
        let dir = tempfile::tempdir().unwrap();
        let lock = OutputLock::acquire(dir.path()).unwrap();
        let none = Inputs::new();
        let file = dir.path().join("t.nodes.parquet");
        let part = dir.path().join("nodes/line=t/part-0.parquet");
        let mut set = OutputSet::new(&lock, &none);
        set.stage_bytes(&file, b"bytes").unwrap();
        set.stage_same_bytes(&part, &file).unwrap();
        assert!(!part.exists() && !file.exists());
        drop(set);
        assert!(temporaries_in(&part).is_empty() && !part.exists());
        // The paths stay claimed for the failed run: the next run writes them.
        drop(lock);
        let lock = OutputLock::acquire(dir.path()).unwrap();
        let mut set = OutputSet::new(&lock, &none);
        let err = set.stage_same_bytes(&part, &file).unwrap_err().to_string();
        assert!(err.contains("not an output of this run"), "{err}");
        let outside = dir.path().join("../elsewhere/part-0.parquet");
        set.stage_bytes(&file, b"bytes").unwrap();
        assert!(set.stage_same_bytes(&outside, &file).is_err());
        set.stage_same_bytes(&part, &file).unwrap();
        set.commit().unwrap();
        assert_eq!(std::fs::read(&part).unwrap(), b"bytes");
        assert_eq!(std::fs::read(&file).unwrap(), b"bytes");
        assert_eq!(names(part.parent().unwrap()), ["part-0.parquet"]);
    }

    fn temporaries_in(path: &Path) -> Vec<String> {
        names(path.parent().unwrap())
            .into_iter()
            .filter(|n| n.ends_with(".tmp"))
            .collect()
    }

    #[test]
    fn an_output_may_not_replace_an_input_even_by_another_name() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("t.csv");
        std::fs::write(&input, "s,curvature,superelevation\n").unwrap();
        let alias = dir.path().join("t.nodes.csv");
        std::fs::hard_link(&input, &alias).unwrap();
        let lock = OutputLock::acquire(dir.path()).unwrap();
        let inputs = Inputs::of([&input]);
        let mut set = OutputSet::new(&lock, &inputs);
        let err = set.stage_bytes(&alias, b"nodes").unwrap_err().to_string();
        assert!(err.contains("which this run reads"), "{err}");
        assert_eq!(
            std::fs::read_to_string(&input).unwrap(),
            "s,curvature,superelevation\n"
        );
    }

    #[test]
    fn a_file_is_not_an_output_folder() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("f");
        std::fs::write(&file, "x").unwrap();
        let err = OutputLock::acquire(&file).unwrap_err().to_string();
        assert!(err.contains("is not a folder"), "{err}");
    }

    #[test]
    fn the_lock_is_exclusive_between_handles() {
        let dir = tempfile::tempdir().unwrap();
        let _held = OutputLock::acquire(dir.path()).unwrap();
        let other = lock_handle(dir.path()).unwrap();
        assert!(matches!(
            other.try_lock(),
            Err(std::fs::TryLockError::WouldBlock)
        ));
    }

    #[test]
    fn a_path_is_claimed_once_per_run_whatever_its_spelling() {
        let dir = tempfile::tempdir().unwrap();
        let lock = OutputLock::acquire(dir.path()).unwrap();
        let none = Inputs::new();
        let x = dir.path().join("t.a.nodes.csv");
        let y = dir.path().join("t.a.joints.csv");
        let mut first = OutputSet::new(&lock, &none);
        first.claim(&[x.clone(), y.clone()], "t.a.csv").unwrap();
        // Another set of the run, the same file spelt with `.`: refused, naming both.
        let dotted = dir.path().join(".").join("t.a.nodes.csv");
        let z = dir.path().join("t.a.mcap");
        let mut second = OutputSet::new(&lock, &none);
        let err = second
            .claim(&[z.clone(), dotted], "t.xml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("t.a.nodes.csv: both t.a.csv and t.xml would write this file"),
            "{err}"
        );
        // A refused claim claims nothing: its other path is still free.
        second.claim(std::slice::from_ref(&z), "t.xml").unwrap();
        // Staging claims a path no set claimed, and refuses one another set did.
        let err = second.stage_bytes(&y, b"joints").unwrap_err().to_string();
        assert!(err.contains("both t.a.csv and another output"), "{err}");
        second.stage_bytes(&z, b"mcap").unwrap();
        first.stage_bytes(&x, b"nodes").unwrap();
        // One claim naming a path twice is refused too.
        let w = dir.path().join("w.csv");
        let err = OutputSet::new(&lock, &none)
            .claim(&[w.clone(), w.clone()], "w")
            .unwrap_err()
            .to_string();
        assert!(err.contains("w would write this file twice"), "{err}");
        assert_eq!(second.commit().unwrap(), vec![z]);
        assert_eq!(first.commit().unwrap(), vec![x]);
        assert_eq!(names(dir.path()), ["t.a.mcap", "t.a.nodes.csv"]);
        // The register is the run's: a new run (a new lock) may write the paths again.
        drop(lock);
        let lock = OutputLock::acquire(dir.path()).unwrap();
        OutputSet::new(&lock, &none).claim(&[y], "t.a.csv").unwrap();
    }

    #[test]
    fn only_names_of_trackprep_temporaries_carry_a_pid() {
        assert_eq!(
            stale_temporary_pid(".t.nodes.csv.4242.aB3xYz.tmp"),
            Some(4242)
        );
        assert_eq!(stale_temporary_pid(".t.4242.aB3xYz.tmp"), Some(4242));
        for other in [
            ".t.nodes.csv.aB3xYz.tmp",     // the former name, without a pid
            "t.nodes.csv.4242.aB3xYz.tmp", // not hidden
            "..4242.aB3xYz.tmp",           // no name
            ".t.04242.aB3xYz.tmp",         // not a pid as written
            ".t.4242.aB3xY.tmp",           // five random characters
            ".t.4242.aB3x-z.tmp",
            ".t.4242.aB3xYz.tmp~",
            ".t.99999999999.aB3xYz.tmp", // not a pid_t
            ".t.-1.aB3xYz.tmp",
        ] {
            assert_eq!(stale_temporary_pid(other), None, "{other}");
        }
        // What `temp_beside` makes is one.
        let dir = tempfile::tempdir().unwrap();
        let temp = temp_beside(&dir.path().join("t.nodes.csv")).unwrap();
        let name = temp.path().file_name().unwrap().to_str().unwrap();
        assert_eq!(
            stale_temporary_pid(name),
            Some(std::process::id()),
            "{name}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn taking_the_lock_removes_temporaries_of_dead_processes_only() {
        let dir = tempfile::tempdir().unwrap();
        // A pid that existed and is gone: a child that has been waited for.
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let stale = format!(".t.nodes.csv.{dead}.aB3xYz.tmp");
        let live = format!(".t.nodes.csv.{}.aB3xYz.tmp", std::process::id());
        let untouched = [
            ".t.nodes.csv.aB3xYz.tmp".to_string(),
            format!(".notes.{dead}.txt"),
            "t.nodes.csv".to_string(),
        ];
        for n in untouched.iter().chain([&stale, &live]) {
            std::fs::write(dir.path().join(n), "x").unwrap();
        }
        // A folder under a temporary's name is not a temporary.
        let folder = format!(".d.{dead}.aB3xYz.tmp");
        std::fs::create_dir(dir.path().join(&folder)).unwrap();
        let _lock = OutputLock::acquire(dir.path()).unwrap();
        let mut expected: Vec<String> = untouched.to_vec();
        expected.extend([live, folder]);
        expected.sort();
        assert_eq!(names(dir.path()), expected);
    }
}
