//! Direct writes (`O_DIRECT`) of a large output's bytes, on a thread of
//! their own, for [`super::Writeback`].
//!
//! A buffered write copies every byte into the page cache, and on this
//! project's machine (a VM) that copy into fresh pages is the largest single
//! cost of a CSV build: a 1 M-node nodes.csv (403 MB) spent 37 % of its
//! samples in the kernel's `copy_folio_from_iter_atomic`, and `dd` of 420 MB
//! took 0.6–1.3 s of system time buffered against 0.09 s with `O_DIRECT`.
//! A direct write hands the bytes to the disk from the writer's own buffer.
//! The buffers are filled on the caller's thread and written, in order and
//! at their offsets, by an I/O thread, so the workers keep formatting while
//! the disk writes; only the last partial block (and anything after a seek)
//! is written the ordinary way. The final sync before the rename still makes
//! the file durable (it flushes the disk's cache and the file's metadata).
//!
//! Where the file system refuses `O_DIRECT` (tmpfs on older kernels, some
//! network file systems), nothing changes: every byte is written buffered.

use std::fs::File;
use std::io;
use std::os::fd::AsRawFd;
use std::os::unix::fs::FileExt;
use std::sync::mpsc::{channel, Receiver, Sender};
use std::thread::JoinHandle;

/// The alignment of a direct write's buffer, offset and length: the largest
/// logical block size in common use.
const ALIGN: usize = 4096;

/// The bytes of one buffer (a multiple of [`ALIGN`]).
const CAPACITY: usize = 2 << 20;

/// Buffers in use at once: one filling, the others being written or ready.
const BUFFERS: usize = 3;

/// A buffer whose window `[start, start + CAPACITY)` is aligned to [`ALIGN`].
#[derive(Debug)]
struct Aligned {
    bytes: Vec<u8>,
    start: usize,
}

impl Aligned {
    fn new() -> Aligned {
        let bytes = vec![0u8; CAPACITY + ALIGN];
        let start = bytes.as_ptr().align_offset(ALIGN);
        Aligned { bytes, start }
    }

    fn window(&mut self) -> &mut [u8] {
        &mut self.bytes[self.start..self.start + CAPACITY]
    }
}

/// A buffer's bytes to write at a file offset, or the buffer back with the outcome.
type Job = (Aligned, usize, u64);

/// Sets or clears `O_DIRECT` on `file`'s open file description.
fn set_direct(file: &File, on: bool) -> io::Result<()> {
    let fd = file.as_raw_fd();
    // SAFETY: fcntl on a descriptor `file` owns, reading and setting its status flags only.
    let flags = unsafe { libc::fcntl(fd, libc::F_GETFL) };
    if flags < 0 {
        return Err(io::Error::last_os_error());
    }
    let flags = if on {
        flags | libc::O_DIRECT
    } else {
        flags & !libc::O_DIRECT
    };
    // SAFETY: as above.
    if unsafe { libc::fcntl(fd, libc::F_SETFL, flags) } < 0 {
        return Err(io::Error::last_os_error());
    }
    Ok(())
}

/// The direct writer of one file, from an aligned offset on.
#[derive(Debug)]
pub(crate) struct Direct {
    /// The buffer being filled, and how many bytes it holds.
    current: Option<Aligned>,
    len: usize,
    /// The file offset of the current buffer's first byte (aligned).
    offset: u64,
    /// Buffers free to fill.
    free: Vec<Aligned>,
    /// Buffers sent to the I/O thread and not yet back.
    pending: usize,
    jobs: Option<Sender<Job>>,
    done: Receiver<(Aligned, io::Result<()>)>,
    thread: Option<JoinHandle<()>>,
}

impl Direct {
    /// Direct writes of `file` from `position` on (the bytes before it
    /// written already), or `None` where the file system refuses them.
    pub(crate) fn start(file: &File, position: u64) -> Option<Direct> {
        let offset = position - position % ALIGN as u64;
        let mut first = Aligned::new();
        let len = (position - offset) as usize;
        // The bytes of the partial block before `position`, written buffered: read back.
        file.read_exact_at(&mut first.window()[..len], offset)
            .ok()?;
        let writer = file.try_clone().ok()?;
        set_direct(file, true).ok()?;
        let (jobs, inbox) = channel::<Job>();
        let (outbox, done) = channel();
        let thread = std::thread::Builder::new()
            .name("trackprep-direct-write".into())
            .spawn(move || {
                for (mut buffer, len, offset) in inbox {
                    let result = writer.write_all_at(&buffer.window()[..len], offset);
                    if outbox.send((buffer, result)).is_err() {
                        return;
                    }
                }
            });
        let thread = match thread {
            Ok(t) => t,
            Err(_) => {
                let _ = set_direct(file, false);
                return None;
            }
        };
        Some(Direct {
            current: Some(first),
            len,
            offset,
            free: (1..BUFFERS).map(|_| Aligned::new()).collect(),
            pending: 0,
            jobs: Some(jobs),
            done,
            thread: Some(thread),
        })
    }

    /// Waits for one buffer to come back from the I/O thread.
    fn reclaim(&mut self) -> io::Result<()> {
        let (buffer, result) = self
            .done
            .recv()
            .map_err(|_| io::Error::other("the direct-write thread stopped"))?;
        self.pending -= 1;
        self.free.push(buffer);
        result
    }

    /// Copies `buf` into the buffers, sending each full one to the I/O thread.
    pub(crate) fn write(&mut self, mut buf: &[u8]) -> io::Result<()> {
        while !buf.is_empty() {
            let current = match &mut self.current {
                Some(c) => c,
                None => {
                    if self.free.is_empty() {
                        self.reclaim()?;
                    }
                    self.current.insert(self.free.pop().expect("a free buffer"))
                }
            };
            let n = buf.len().min(CAPACITY - self.len);
            current.window()[self.len..self.len + n].copy_from_slice(&buf[..n]);
            self.len += n;
            buf = &buf[n..];
            if self.len == CAPACITY {
                let full = self.current.take().expect("the current buffer");
                self.send(full, CAPACITY)?;
                self.offset += CAPACITY as u64;
                self.len = 0;
            }
        }
        Ok(())
    }

    fn send(&mut self, buffer: Aligned, len: usize) -> io::Result<()> {
        let jobs = self.jobs.as_ref().expect("the I/O thread runs");
        jobs.send((buffer, len, self.offset))
            .map_err(|_| io::Error::other("the direct-write thread stopped"))?;
        self.pending += 1;
        Ok(())
    }

    /// Writes everything: the whole blocks directly, then, with `O_DIRECT`
    /// cleared on `file`, the last partial block buffered. `file`'s cursor is
    /// left where the bytes end.
    pub(crate) fn finish(mut self, file: &mut File) -> io::Result<()> {
        let whole = self.len - self.len % ALIGN;
        let tail_offset = self.offset + whole as u64;
        let mut tail = Vec::new();
        if let Some(mut current) = self.current.take() {
            tail.extend_from_slice(&current.window()[whole..self.len]);
            if whole > 0 {
                self.send(current, whole)?;
            }
        }
        let mut result = Ok(());
        while self.pending > 0 {
            if let Err(e) = self.reclaim() {
                result = result.and(Err(e));
            }
        }
        self.stop();
        set_direct(file, false)?;
        result?;
        file.write_all_at(&tail, tail_offset)?;
        use std::io::Seek;
        file.seek(io::SeekFrom::Start(tail_offset + tail.len() as u64))?;
        Ok(())
    }

    fn stop(&mut self) {
        self.jobs = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Direct {
    fn drop(&mut self) {
        // A writer dropped on an error: the thread ends once its queue is empty.
        self.stop();
    }
}
