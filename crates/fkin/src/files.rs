//! Reading files and streams with a bound (the files a robot description
//! names: includes, YAML, models; a robot file given as a pipe or device):
//! a device, a pipe or a file growing without end is read to at most one
//! byte past the limit, whatever its size claims, and never fills the
//! memory.

use std::io::Read;
use std::path::Path;

/// The bytes of `path`, or `None` when it holds more than `limit` bytes.
///
/// # Errors
/// Opening or reading the file.
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    read_at_most(std::fs::File::open(path)?, limit)
}

/// What `reader` gives, or `None` when it gives more than `limit` bytes
/// (it is read to one byte past the limit, no further): a pipe or a
/// device such as `/dev/zero` as well as a file.
///
/// # Errors
/// Reading.
pub fn read_at_most(reader: impl Read, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut bytes = Vec::new();
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Ok(None);
    }
    Ok(Some(bytes))
}

#[cfg(any(feature = "xacro", feature = "sdf", feature = "mjcf"))]
/// The text of `path`, at most `limit` bytes of UTF-8; beyond the limit,
/// or not UTF-8, an error that says which (and, for UTF-8, at which line
/// and column the first bad byte is).
pub(crate) fn read_text_bounded(path: &Path, limit: u64) -> std::io::Result<String> {
    let Some(bytes) = read_bounded(path, limit)? else {
        return Err(std::io::Error::other(format!(
            "more than {} MiB (a device or an endless stream?)",
            limit >> 20
        )));
    };
    String::from_utf8(bytes).map_err(|e| {
        let (line, column, what) = crate::diagnostic::not_utf8(&e);
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("{what} at line {line}, column {column} (the file must be UTF-8 text)"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_device_is_read_to_the_limit_only() {
        let zero = Path::new("/dev/zero");
        assert_eq!(read_bounded(zero, 1 << 10).unwrap(), None);
        let ten: &[u8] = &[7; 10];
        assert_eq!(read_at_most(ten, 10).unwrap().as_deref(), Some(ten));
        assert_eq!(read_at_most(ten, 9).unwrap(), None);
    }

    #[cfg(any(feature = "xacro", feature = "sdf", feature = "mjcf"))]
    #[test]
    fn an_endless_device_is_no_text() {
        let zero = Path::new("/dev/zero");
        let e = read_text_bounded(zero, 1 << 20).unwrap_err();
        assert!(e.to_string().starts_with("more than 1 MiB"), "{e}");
        let dir = std::env::temp_dir();
        let e = read_text_bounded(&dir, 1 << 20).unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
    }
}
