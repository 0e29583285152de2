//! Opening the files a run reads, with the limits that keep a hostile input
//! from exhausting memory: folders and devices are refused (`/dev/zero` is
//! never read "until it ends"), whole-file reads stop at [`MAX_INPUT_BYTES`],
//! and line-oriented readers at [`MAX_LINE_BYTES`] per line.

use crate::error::{Error, InputError};
use std::fs::File;
use std::io::{self, BufRead, Read};
use std::path::Path;

/// Largest input file read whole [bytes]: 1 GiB, some 20 million table rows.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// Longest line accepted in a CSV input [bytes]; a segment-table row is under 200.
pub const MAX_LINE_BYTES: usize = 1 << 20;

// How paths are named belongs with the messages that name them.
pub use crate::error::{display_name, is_stdin, STDIN};

/// Opens `path` for reading: a regular file, a pipe or a socket ([`STDIN`]
/// is standard input, unless it is a terminal); a folder or a device is
/// refused with a message naming it.
pub fn open_input(path: &Path) -> Result<File, Error> {
    let file = if is_stdin(path) {
        stdin_file()?
    } else {
        File::open(path).map_err(|e| Error::io(path, e))?
    };
    let kind = file.metadata().map_err(|e| Error::io(path, e))?.file_type();
    if is_stdin(path) && std::io::IsTerminal::is_terminal(&file) {
        return Err(InputError::new(
            path,
            0,
            0,
            "is a terminal: `-` reads the input from a pipe or a redirect \
             (`cat t.csv | trackprep build -`, `trackprep build - < t.csv`)",
        )
        .into());
    }
    if kind.is_dir() {
        return Err(InputError::new(path, 0, 0, "is a folder: expected a file").into());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() || kind.is_block_device() {
            return Err(InputError::new(
                path,
                0,
                0,
                "is a device, not a file: expected a regular file (or a pipe)",
            )
            .into());
        }
    }
    Ok(file)
}

/// Standard input as a [`File`] (a duplicate of descriptor 0), so that it is
/// read through the same limits as any input file.
#[cfg(unix)]
fn stdin_file() -> Result<File, Error> {
    use std::os::fd::AsFd;
    let fd = io::stdin()
        .as_fd()
        .try_clone_to_owned()
        .map_err(|e| Error::io(Path::new(STDIN), e))?;
    Ok(File::from(fd))
}

#[cfg(not(unix))]
fn stdin_file() -> Result<File, Error> {
    Err(Error::Usage(
        "`-` (standard input) is read on Unix systems only: give a file".into(),
    ))
}

/// A reader that fails, instead of reading on, once more than `limit` bytes came through.
#[derive(Debug)]
pub struct Capped<R> {
    inner: R,
    left: u64,
    limit: u64,
}

impl<R: Read> Capped<R> {
    /// `inner`, refused beyond `limit` bytes.
    pub fn new(inner: R, limit: u64) -> Self {
        Capped {
            inner,
            left: limit,
            limit,
        }
    }
}

/// The error a [`Capped`] reader returns past its limit.
fn too_large(limit: u64) -> io::Error {
    io::Error::new(
        io::ErrorKind::FileTooLarge,
        format!("larger than {}: refused", human_bytes(limit)),
    )
}

impl<R: Read> Read for Capped<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.left == 0 {
            // One byte more than the limit tells "exactly at the limit" from "over it".
            let mut probe = [0u8; 1];
            return match self.inner.read(&mut probe)? {
                0 => Ok(0),
                _ => Err(too_large(self.limit)),
            };
        }
        let want = buf.len().min(self.left.min(usize::MAX as u64) as usize);
        let n = self.inner.read(&mut buf[..want])?;
        self.left -= n as u64;
        Ok(n)
    }
}

/// `n` bytes for people: `1 GiB`, `64 KiB`, `123 bytes`.
pub fn human_bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 30 && n % (1 << 30) == 0 => format!("{} GiB", n >> 30),
        n if n >= 1 << 20 && n % (1 << 20) == 0 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 && n % (1 << 10) == 0 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

/// Opens `path` with [`open_input`] and caps it at [`MAX_INPUT_BYTES`].
pub fn open_capped(path: &Path) -> Result<Capped<File>, Error> {
    let file = open_input(path)?;
    if let Ok(meta) = file.metadata() {
        if meta.is_file() && meta.len() > MAX_INPUT_BYTES {
            return Err(InputError::new(
                path,
                0,
                0,
                format!(
                    "{} bytes: expected at most {} (the input limit)",
                    meta.len(),
                    human_bytes(MAX_INPUT_BYTES)
                ),
            )
            .into());
        }
    }
    Ok(Capped::new(file, MAX_INPUT_BYTES))
}

/// Reads a whole input file as text, within [`MAX_INPUT_BYTES`]; a file
/// that is not UTF-8 is an input error naming the line and column (and
/// UTF-16 text, or the encoding an XML file declares, by name), not an I/O
/// error. Standard input ([`STDIN`]) is read once; a second call gives the
/// same text. Lines may be of any length: XML, IFC and TOML need not break
/// theirs (see [`read_csv_text`] for line-oriented formats).
pub fn read_text(path: &Path) -> Result<String, Error> {
    if is_stdin(path) {
        static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
        if let Some(text) = TEXT.get() {
            return Ok(text.clone());
        }
        let text = read_text_once(path)?;
        return Ok(TEXT.get_or_init(|| text).clone());
    }
    read_text_once(path)
}

/// [`read_text`] of a line-oriented file (a CSV table): no line may be
/// longer than [`MAX_LINE_BYTES`].
pub fn read_csv_text(path: &Path) -> Result<String, Error> {
    let text = read_text(path)?;
    check_line_lengths(path, text.as_bytes())?;
    Ok(text)
}

/// A line-oriented input file read as text a chunk of whole lines at a
/// time, with the checks of [`read_csv_text`] (UTF-8, no UTF-16, no line
/// longer than [`MAX_LINE_BYTES`]) but no limit on the file's size: for
/// series far longer than [`MAX_INPUT_BYTES`].
pub struct TextChunks {
    path: std::path::PathBuf,
    file: io::BufReader<File>,
    /// Bytes per chunk, about.
    size: usize,
    /// The file's line the next chunk starts at.
    line: u64,
    /// The bytes after the last chunk's last newline.
    rest: Vec<u8>,
    done: bool,
}

impl TextChunks {
    /// The chunks of the file at `path`, of about `size` bytes each.
    pub fn open(path: &Path, size: usize) -> Result<TextChunks, Error> {
        Ok(TextChunks {
            path: path.to_path_buf(),
            file: io::BufReader::with_capacity(1 << 20, open_input(path)?),
            size,
            line: 1,
            rest: Vec::new(),
            done: false,
        })
    }

    /// The next chunk: its first line's number and its text (whole lines),
    /// or `None` at the end of the file.
    pub fn next_chunk(&mut self) -> Result<Option<(u64, String)>, Error> {
        if self.done {
            return Ok(None);
        }
        let mut bytes = std::mem::take(&mut self.rest);
        let mut buf = vec![0u8; self.size.max(1)];
        loop {
            let n = self
                .file
                .read(&mut buf)
                .map_err(|e| Error::io(&self.path, e))?;
            bytes.extend_from_slice(&buf[..n]);
            if n == 0 {
                self.done = true;
                break;
            }
            if bytes.len() >= self.size && bytes.contains(&b'\n') {
                break;
            }
        }
        if self.line == 1 {
            if let Some((encoding, how)) = wide_encoding(&bytes) {
                return Err(InputError::new(
                    &self.path,
                    1,
                    1,
                    format!(
                        "is {encoding} text ({how}): expected {} in UTF-8 (save the file as UTF-8)",
                        expected_text(&self.path)
                    ),
                )
                .into());
            }
        }
        if !self.done {
            let cut = bytes.iter().rposition(|&b| b == b'\n').expect("checked") + 1;
            self.rest = bytes.split_off(cut);
        }
        if bytes.is_empty() {
            return Ok(None);
        }
        let first = self.line;
        for (k, piece) in bytes.split(|&b| b == b'\n').enumerate() {
            if piece.len() > MAX_LINE_BYTES {
                return Err(long_line(&self.path, first + k as u64));
            }
        }
        self.line += bytes.iter().filter(|&&b| b == b'\n').count() as u64;
        let text = String::from_utf8(bytes).map_err(|e| {
            let offset = e.utf8_error().valid_up_to();
            let bytes = e.into_bytes();
            let text = String::from_utf8_lossy(&bytes[..offset]).into_owned();
            let (line, column) = super::line_column(&text, offset);
            Error::from(InputError::new(
                &self.path,
                first + line - 1,
                column,
                format!(
                    "not UTF-8 text (byte 0x{:02X}): expected {} in UTF-8 (save the file as UTF-8)",
                    bytes[offset],
                    expected_text(&self.path)
                ),
            ))
        })?;
        Ok(Some((first, text)))
    }
}

fn read_text_once(path: &Path) -> Result<String, Error> {
    let mut bytes = Vec::new();
    let mut file = open_capped(path)?;
    // A regular file's size is known: read it into one allocation of that size.
    if let Some(len) = file
        .inner
        .metadata()
        .ok()
        .filter(|m| m.is_file())
        .map(|m| m.len())
    {
        bytes.reserve_exact(len as usize + 1);
    }
    file.read_to_end(&mut bytes)
        .map_err(|e| size_error(path, e))?;
    // Before the line limit: a UTF-16 file has other lines than it seems.
    if let Some((encoding, how)) = wide_encoding(&bytes) {
        return Err(InputError::new(
            path,
            1,
            1,
            format!(
                "is {encoding} text ({how}): expected {} in UTF-8 (save the file as UTF-8)",
                expected_text(path)
            ),
        )
        .into());
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let bytes = e.into_bytes();
        let text = String::from_utf8_lossy(&bytes[..offset]).into_owned();
        let (line, column) = super::line_column(&text, offset);
        let declared = declared_encoding(&text)
            .map(|d| format!("; the file declares encoding=\"{d}\""))
            .unwrap_or_default();
        InputError::new(
            path,
            line,
            column,
            format!(
                "not UTF-8 text (byte 0x{:02X}{declared}): expected {} in UTF-8 (save the file as UTF-8)",
                bytes[offset],
                expected_text(path)
            ),
        )
        .into()
    })
}

/// What a text input named `path` is expected to be, by its extension, for messages.
fn expected_text(path: &Path) -> &'static str {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("xml" | "landxml") => "a LandXML file",
        Some("ifc") => "an IFC file",
        Some("csv") => "a CSV file",
        Some("toml") => "a TOML file",
        _ => "a text file (a CSV segment table or a TOML track file)",
    }
}

/// The encoding of `bytes` if it is UTF-16 or UTF-32 text (which no input of
/// trackprep is, but editors on Windows save as "Unicode"): by a byte-order
/// mark, or, without one, by the zero bytes of two ASCII characters at the
/// start (`<?` of an XML declaration is `3C 00 3F 00` in UTF-16LE; XML 1.0
/// appendix F detects encodings the same way).
fn wide_encoding(bytes: &[u8]) -> Option<(&'static str, &'static str)> {
    let ascii = |b: u8| b != 0 && b.is_ascii();
    let (le, be) = ("little-endian", "big-endian");
    let (le_bom, be_bom) = (
        "little-endian, with a byte-order mark",
        "big-endian, with a byte-order mark",
    );
    match bytes {
        [0xFF, 0xFE, 0, 0, ..] => Some(("UTF-32", le_bom)),
        [0, 0, 0xFE, 0xFF, ..] => Some(("UTF-32", be_bom)),
        [0xFF, 0xFE, ..] => Some(("UTF-16", le_bom)),
        [0xFE, 0xFF, ..] => Some(("UTF-16", be_bom)),
        [a, 0, b, 0, ..] if ascii(*a) && ascii(*b) => Some(("UTF-16", le)),
        [0, a, 0, b, ..] if ascii(*a) && ascii(*b) => Some(("UTF-16", be)),
        _ => None,
    }
}

/// The encoding an XML declaration at the start of `text` names
/// (`<?xml version="1.0" encoding="ISO-8859-1"?>`), if any.
fn declared_encoding(text: &str) -> Option<&str> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text).trim_start();
    let declaration = &text[..text.find("?>")?];
    let declaration = declaration.strip_prefix("<?xml")?;
    let rest = &declaration[declaration.find("encoding")? + "encoding".len()..];
    let rest = rest.trim_start().strip_prefix('=')?.trim_start();
    let quote = rest.chars().next().filter(|c| *c == '"' || *c == '\'')?;
    let rest = &rest[1..];
    let value = &rest[..rest.find(quote)?];
    let plausible = !value.is_empty()
        && value.len() <= 40
        && value
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-_.:".contains(&b));
    plausible.then_some(value)
}

/// An I/O error while reading `path`, or the input limit as an input error.
fn size_error(path: &Path, e: io::Error) -> Error {
    if e.kind() == io::ErrorKind::FileTooLarge {
        InputError::new(
            path,
            0,
            0,
            format!(
                "{e}: expected at most {} (the input limit)",
                human_bytes(MAX_INPUT_BYTES)
            ),
        )
        .into()
    } else {
        Error::io(path, e)
    }
}

/// An error at the first line of `bytes` longer than [`MAX_LINE_BYTES`].
fn check_line_lengths(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    for (line, piece) in (1u64..).zip(bytes.split(|&b| b == b'\n')) {
        if piece.len() > MAX_LINE_BYTES {
            return Err(long_line(path, line));
        }
    }
    Ok(())
}

fn long_line(path: &Path, line: u64) -> Error {
    InputError::new(
        path,
        line,
        0,
        format!(
            "line longer than {}: expected rows of a CSV table",
            human_bytes(MAX_LINE_BYTES as u64)
        ),
    )
    .into()
}

/// Reads one line (with its `\n`) into `buf`, which is cleared first; `Ok(false)`
/// at the end of the input. A line longer than [`MAX_LINE_BYTES`] is an input
/// error at `line`, found without holding more than that many bytes.
pub fn read_line_bounded(
    reader: &mut impl BufRead,
    buf: &mut Vec<u8>,
    path: &Path,
    line: u64,
) -> Result<bool, Error> {
    buf.clear();
    let mut limited = reader.take(MAX_LINE_BYTES as u64 + 1);
    let n = limited
        .read_until(b'\n', buf)
        .map_err(|e| size_error(path, e))?;
    if n > MAX_LINE_BYTES && buf.last() != Some(&b'\n') {
        return Err(long_line(path, line));
    }
    Ok(n > 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_capped_reader_fails_past_its_limit_and_not_at_it() {
        let mut exact = Vec::new();
        Capped::new(&b"12345"[..], 5)
            .read_to_end(&mut exact)
            .unwrap();
        assert_eq!(exact, b"12345");
        let err = Capped::new(&b"123456"[..], 5)
            .read_to_end(&mut Vec::new())
            .unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::FileTooLarge);
        assert!(err.to_string().contains("larger than 5 bytes"), "{err}");
    }

    #[cfg(unix)]
    #[test]
    fn devices_and_folders_are_refused() {
        let e = open_input(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(e.contains("is a device"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let e = open_input(dir.path()).unwrap_err().to_string();
        assert!(e.contains("is a folder"), "{e}");
    }

    #[test]
    fn wide_and_declared_encodings_are_named() {
        let utf16le: Vec<u8> = "<?xml version=\"1.0\"?>"
            .encode_utf16()
            .flat_map(|u| u.to_le_bytes())
            .collect();
        assert_eq!(wide_encoding(&utf16le), Some(("UTF-16", "little-endian")));
        let utf16be: Vec<u8> = "s,c".encode_utf16().flat_map(|u| u.to_be_bytes()).collect();
        assert_eq!(wide_encoding(&utf16be), Some(("UTF-16", "big-endian")));
        assert_eq!(
            wide_encoding(b"\xff\xfes\x00"),
            Some(("UTF-16", "little-endian, with a byte-order mark"))
        );
        assert_eq!(
            wide_encoding(b"\xff\xfe\x00\x00s\x00\x00\x00"),
            Some(("UTF-32", "little-endian, with a byte-order mark"))
        );
        for text in [
            &b"s,curvature"[..],
            b"",
            b"a",
            b"\xef\xbb\xbf<?xml",
            b"\x89\xff\x00\x13",
        ] {
            assert_eq!(wide_encoding(text), None, "{text:?}");
        }
        assert_eq!(
            declared_encoding("<?xml version=\"1.0\" encoding='ISO-8859-1'?>\n<LandXML"),
            Some("ISO-8859-1")
        );
        assert_eq!(
            declared_encoding("<?xml version=\"1.0\"?><a encoding=\"x\"/>"),
            None
        );
        assert_eq!(declared_encoding("ISO-10303-21;"), None);
    }

    #[test]
    fn long_lines_are_refused_with_their_line_number() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let mut text = b"s,curvature,superelevation\n0,0,0\n".to_vec();
        text.extend(std::iter::repeat_n(b'1', MAX_LINE_BYTES + 1));
        std::fs::write(&path, &text).unwrap();
        let e = read_csv_text(&path).unwrap_err().to_string();
        assert!(e.contains("t.csv:3: line longer than 1 MiB"), "{e}");
        // Other formats need not break their lines.
        assert_eq!(read_text(&path).unwrap().len(), text.len());
        let mut reader = io::BufReader::new(&text[..]);
        let mut buf = Vec::new();
        assert!(read_line_bounded(&mut reader, &mut buf, &path, 1).unwrap());
        assert!(read_line_bounded(&mut reader, &mut buf, &path, 2).unwrap());
        let e = read_line_bounded(&mut reader, &mut buf, &path, 3).unwrap_err();
        assert!(e.to_string().contains(":3: line longer"), "{e}");
    }
}
