//! Reading inputs with a bound on their size, and writing files that never
//! leaves half a file behind.

use std::io::{Read, Write};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The largest input srmc reads (rules, programs, states, configurations,
/// layouts, checkpoints, job files): far beyond any real one, small enough
/// that `/dev/zero` or an endless pipe is refused instead of filling memory.
pub const MAX_INPUT: u64 = 64 << 20;

/// The largest recording `srmc replay` reads: a robot's hour at 10
/// decisions a second takes about 30 MiB.
pub const MAX_RECORDING: u64 = 1 << 30;

/// All of `reader`, refused once it passes [`MAX_INPUT`] bytes.
pub fn read_all(reader: impl Read) -> std::io::Result<Vec<u8>> {
    read_up_to(reader, MAX_INPUT)
}

/// All of `reader`, refused once it passes `limit` bytes.
fn read_up_to(reader: impl Read, limit: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    reader.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("larger than {} MiB, no srm input is", limit >> 20),
        ));
    }
    Ok(bytes)
}

/// The bytes of file `path`, at most [`MAX_INPUT`].
pub fn read(path: impl AsRef<Path>) -> std::io::Result<Vec<u8>> {
    read_all(std::fs::File::open(path)?)
}

/// Why a text file could not be read.
#[derive(Debug)]
pub enum TextError {
    /// Reading failed, or the file is too large.
    Io(std::io::Error),
    /// The file is not UTF-8: its text with the bad bytes replaced, where
    /// the first of them stands in it, and what is wrong.
    NotUtf8 {
        text: String,
        at: Range<usize>,
        message: String,
    },
}

/// The text of file `path`, at most [`MAX_INPUT`] bytes of UTF-8, without a
/// leading byte-order mark.
pub fn read_text(path: impl AsRef<Path>) -> Result<String, TextError> {
    read_text_up_to(path, MAX_INPUT)
}

/// [`read_text`] of at most `limit` bytes.
pub fn read_text_up_to(path: impl AsRef<Path>, limit: u64) -> Result<String, TextError> {
    let file = std::fs::File::open(path).map_err(TextError::Io)?;
    let bytes = read_up_to(file, limit).map_err(TextError::Io)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let message = format!(
            "the file is not UTF-8 (byte 0x{:02x} at offset {at}); re-save it as UTF-8",
            e.as_bytes()[at]
        );
        // The lossy text replaces the bad bytes with U+FFFD (3 bytes).
        TextError::NotUtf8 {
            text: String::from_utf8_lossy(e.as_bytes()).into_owned(),
            at: at..at + '\u{FFFD}'.len_utf8(),
            message,
        }
    })?;
    Ok(without_bom(text))
}

/// `text` without a leading UTF-8 byte-order mark, which some editors write
/// and which no srm format allows.
pub fn without_bom(text: String) -> String {
    match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    }
}

/// Whether `a` and `b` name the same existing file: an output that would
/// overwrite an input.
pub fn same_file(a: &Path, b: &Path) -> bool {
    matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

/// Says on standard error that `path` cannot be written, and why: the
/// exit code of an I/O error, 2.
pub fn cannot_write(path: &Path, e: &std::io::Error) -> std::process::ExitCode {
    eprintln!("error: cannot write `{}`: {e}", path.display());
    std::process::ExitCode::from(2)
}

/// Writes `bytes` to `path` atomically: into a temporary file in the same
/// directory, flushed to disk, then renamed over `path`. A crash or an
/// interruption leaves either the old file or the new one, never a mix.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes)?;
    file.commit()
}

/// A file written as [`write_atomic`] writes one, but in parts: buffered
/// into a temporary file beside `path`, which [`AtomicFile::commit`] renames
/// over it. Dropped without a commit, it removes the temporary file.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicFile {
    /// Starts writing `path`.
    pub fn create(path: &Path) -> std::io::Result<AtomicFile> {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .ok_or_else(|| std::io::Error::other("not a file path"))?;
        let tmp = dir.join(format!(
            ".{}.tmp{}",
            name.to_string_lossy(),
            std::process::id()
        ));
        let out = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            out: Some(out),
        })
    }

    /// Flushes what was written to disk and puts it in place.
    pub fn commit(mut self) -> std::io::Result<()> {
        let out = self.out.take().expect("not yet committed");
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&self.tmp, &self.path)
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out.as_mut().expect("not yet committed").write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out.as_mut().expect("not yet committed").flush()
    }
}

impl Drop for AtomicFile {
    /// Removes the temporary file, unless it was committed or renamed.
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}

/// `path` as the file `file` names it: relative to `file`'s folder where
/// both can be made absolute, else as given.
pub fn relative_to_file(path: &Path, file: &Path) -> PathBuf {
    let folder = file
        .parent()
        .filter(|f| !f.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let (Ok(path_abs), Ok(folder_abs)) = (std::path::absolute(path), std::path::absolute(folder))
    else {
        return path.to_path_buf();
    };
    pathdiff::diff_paths(&path_abs, &folder_abs).unwrap_or(path_abs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_input_is_refused_at_the_bound() {
        let endless = std::io::repeat(0);
        let e = read_all(endless).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::FileTooLarge);
        let exact = read_all(std::io::repeat(7).take(MAX_INPUT)).unwrap();
        assert_eq!(exact.len() as u64, MAX_INPUT);
    }

    #[test]
    fn text_loses_its_byte_order_mark_and_must_be_utf8() {
        let dir = std::env::temp_dir().join(format!("srmc-fsutil-text-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.toml");
        std::fs::write(&path, "\u{feff}seed = 1\n").unwrap();
        assert_eq!(read_text(&path).unwrap(), "seed = 1\n");
        std::fs::write(&path, b"seed = \xff\n").unwrap();
        let Err(TextError::NotUtf8 { text, at, message }) = read_text(&path) else {
            panic!("not UTF-8 expected")
        };
        assert!(
            message.contains("not UTF-8 (byte 0xff at offset 7)"),
            "{message}"
        );
        assert_eq!(&text[at], "\u{FFFD}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn writes_replace_the_file_and_leave_no_temporary() {
        let dir = std::env::temp_dir().join(format!("srmc-fsutil-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.txt");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.txt")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
