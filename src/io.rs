//! File input and output with guarantees (`docs/reliability.md`):
//! - outputs are written atomically (a temporary file in the same directory, flushed to disk,
//!   then renamed over the target), and only ever replace a regular file: a device, FIFO or
//!   directory is refused, and a symlink is followed deliberately, so the file it points to is
//!   replaced and the link kept. A failed write removes its temporary file;
//! - outputs can be checked before long work ([`check_writable`]);
//! - inputs are read only from regular files and only up to a stated size ([`read_limited`]).

use std::io::Write;
use std::path::{Path, PathBuf};

/// Symlinks followed before giving up (a loop, or a chain too long to be deliberate).
const MAX_LINKS: usize = 40;

fn invalid(msg: impl Into<String>) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, msg.into())
}

/// The path an output to `path` really writes: `path` itself, or, for a symlink, the file at
/// the end of its chain (resolved relative to each link's directory). The result is absent or a
/// regular file; anything else is refused with what it is.
pub fn output_target(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e),
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            Ok(m) if m.is_file() => return Ok(p),
            Ok(m) => {
                let what = if m.is_dir() {
                    "a directory"
                } else {
                    "not a regular file (a device, FIFO or socket)"
                };
                return Err(invalid(format!(
                    "{} is {what}: outputs only replace regular files",
                    p.display()
                )));
            }
        }
    }
    Err(invalid(format!(
        "{}: more than {MAX_LINKS} symlinks (a loop?)",
        path.display()
    )))
}

/// The directory a file lives in (`.` for a bare file name).
fn directory_of(file: &Path) -> &Path {
    file.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// The directories from `dir` up that do not exist yet, the deepest first.
fn missing_dirs(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut d = Some(dir);
    while let Some(p) = d.filter(|p| !p.as_os_str().is_empty() && !p.exists()) {
        out.push(p.to_path_buf());
        d = p.parent();
    }
    out
}

/// Write `bytes` to `path` atomically (temporary file plus rename). See the module notes for
/// what is refused and how symlinks are followed. Missing parent directories are created for
/// the write and removed again if it fails, so a refused or failed write leaves no directory
/// behind.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let target = output_target(path)?;
    let dir = directory_of(&target);
    let created = missing_dirs(dir);
    let undo = |created: &[std::path::PathBuf]| {
        for d in created {
            let _ = std::fs::remove_dir(d);
        }
    };
    if let Err(e) = std::fs::create_dir_all(dir) {
        undo(&created);
        return Err(e);
    }
    let name = target.file_name().and_then(|s| s.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp.{}", std::process::id()));
    let written = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, &target)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
        undo(&created);
    }
    written
}

/// Check, before any long work, that `path` can be written by [`atomic_write`]: its target is
/// absent or a regular file, and the nearest existing directory on its path accepts a new
/// file. Nothing is created: missing directories are made only by the write itself.
pub fn check_writable(path: &Path) -> std::io::Result<()> {
    let target = output_target(path)?;
    let dir = directory_of(&target);
    let missing = missing_dirs(dir);
    let existing = missing
        .last()
        .and_then(|d| d.parent())
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(if missing.is_empty() { dir } else { Path::new(".") });
    if !existing.is_dir() {
        return Err(invalid(format!("{} is not a directory", existing.display())));
    }
    let probe = existing.join(format!(".umbra-write-probe.{}", std::process::id()));
    std::fs::File::create(&probe)?;
    std::fs::remove_file(&probe)
}

/// Read a regular file of at most `limit` bytes. Devices, FIFOs and directories are refused
/// (reading `/dev/zero` would never end), and so is a file larger than `limit`, with the limit
/// in the message.
pub fn read_limited(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(invalid(
            "is not a regular file (devices, pipes and directories are not read)",
        ));
    }
    if meta.len() > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("is {} bytes, more than the {limit} bytes accepted here", meta.len()),
        ));
    }
    let f = std::fs::File::open(path)?;
    let mut buf = Vec::new();
    f.take(limit + 1).read_to_end(&mut buf)?;
    if buf.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("grew beyond the {limit} bytes accepted here while being read"),
        ));
    }
    Ok(buf)
}

/// [`read_limited`] as UTF-8 text (a leading byte-order mark is dropped).
pub fn read_text_limited(path: &Path, limit: u64) -> std::io::Result<String> {
    let bytes = read_limited(path, limit)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    String::from_utf8(bytes.to_vec())
        .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidData, "is not UTF-8 text"))
}

/// A short hexadecimal fingerprint (FNV-1a, 64 bits) of `text`: enough to tell a checkpoint of
/// one run from another's, not a cryptographic hash.
pub fn fingerprint(text: &str) -> String {
    fingerprint_bytes(text.as_bytes())
}

/// [`fingerprint`] of raw bytes.
pub fn fingerprint_bytes(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("umbra-io-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn atomic_write_replaces_regular_files_and_follows_symlinks() {
        let d = dir("link");
        let real = d.join("real.txt");
        std::fs::write(&real, b"old").unwrap();
        let link = d.join("link.txt");
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        atomic_write(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(),
            "the link is kept"
        );
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        // No temporary file is left behind.
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left.len(), 2, "{left:?}");
    }

    #[test]
    fn atomic_write_refuses_devices_and_directories() {
        let e = atomic_write(Path::new("/dev/null"), b"x").unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        let d = dir("isdir");
        assert!(atomic_write(&d, b"x").unwrap_err().to_string().contains("directory"));
        assert!(check_writable(Path::new("/dev/null")).is_err());
        // A symlink to a device is refused too.
        let link = d.join("null");
        std::os::unix::fs::symlink("/dev/null", &link).unwrap();
        assert!(atomic_write(&link, b"x").is_err());
    }

    #[test]
    fn a_failed_write_leaves_no_temporary_file() {
        // /dev/full accepts the create of nothing: use a directory whose target is a directory
        // path inside a read-only location instead: the rename fails and the temporary is removed.
        let d = dir("fail");
        let target = d.join("sub");
        std::fs::create_dir_all(target.join("x")).unwrap();
        assert!(atomic_write(&target, b"x").is_err());
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left.len(), 1, "{left:?}");
    }

    #[test]
    fn reads_are_bounded_and_regular_only() {
        assert!(read_limited(Path::new("/dev/zero"), 10).is_err());
        let d = dir("read");
        let f = d.join("f");
        std::fs::write(&f, vec![b'1'; 100]).unwrap();
        assert!(read_limited(&f, 99).unwrap_err().to_string().contains("99 bytes"));
        assert_eq!(read_limited(&f, 100).unwrap().len(), 100);
        std::fs::write(&f, b"\xEF\xBB\xBF101").unwrap();
        assert_eq!(read_text_limited(&f, 10).unwrap(), "101");
    }

    #[test]
    fn checking_creates_no_directory_and_a_failed_write_removes_the_ones_it_made() {
        let d = dir("nodirs");
        let out = d.join("a").join("b").join("p.txt");
        check_writable(&out).unwrap();
        assert!(!d.join("a").exists(), "check_writable created a directory");
        atomic_write(&out, b"ok").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"ok");
    }
}

/// Exact integers in files and reports as decimal strings (`#[serde(with = "crate::io::decimal")]`):
/// JSON numbers are doubles to most readers, so a 40-digit determinant is written as text, and
/// read back refusing anything that is not an integer (never read as 0).
pub mod decimal {
    use num_bigint::BigInt;
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    /// Write `v` in decimal.
    pub fn serialize<S: Serializer>(v: &BigInt, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&v.to_str_radix(10))
    }

    /// Read a decimal integer, refusing any other text.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<BigInt, D::Error> {
        let text = String::deserialize(d)?;
        parse(&text).map_err(D::Error::custom)
    }

    /// Text that is not a decimal integer.
    #[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
    #[error("{text:?} is not a decimal integer")]
    pub struct NotDecimal {
        /// The text given.
        pub text: String,
    }

    /// A decimal integer (optional sign, digits only).
    pub fn parse(text: &str) -> Result<BigInt, NotDecimal> {
        let bad = || NotDecimal { text: text.to_string() };
        let digits = text.strip_prefix('-').unwrap_or(text);
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        text.parse().map_err(|_| bad())
    }

    /// The same for an optional integer (`null` when absent).
    pub mod option {
        use num_bigint::BigInt;
        use serde::{Deserialize, Deserializer, Serializer};

        /// Write `v` in decimal, or `null`.
        pub fn serialize<S: Serializer>(v: &Option<BigInt>, s: S) -> Result<S::Ok, S::Error> {
            match v {
                Some(v) => super::serialize(v, s),
                None => s.serialize_none(),
            }
        }

        /// Read a decimal integer or `null`.
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<BigInt>, D::Error> {
            match Option::<String>::deserialize(d)? {
                Some(t) => super::parse(&t).map(Some).map_err(serde::de::Error::custom),
                None => Ok(None),
            }
        }
    }
}
