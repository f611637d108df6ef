//! A PLY point cloud (as `fkin workspace --ply` writes: a `vertex` element
//! with float x, y, z; ASCII or binary little-endian) read for display.

use std::path::Path;

use crate::CliError;

/// At most this many points are read (the page draws them all).
const MAX_POINTS: usize = 20_000_000;

/// The points as little-endian `f32` triples, ready to send.
#[derive(Debug)]
pub struct Cloud {
    /// Number of points.
    pub points: usize,
    /// `12 · points` bytes.
    pub bytes: Vec<u8>,
}

/// Reads the vertex positions of a PLY file.
pub fn read_ply(path: &Path) -> Result<Cloud, CliError> {
    // Bounded: `/dev/zero` or an endless pipe filled the memory (a stream
    // is read to one byte past the limit). Twenty million points of three
    // doubles are 480 MB as binary.
    let read = crate::source::read_file(path, crate::source::FILE_LIMIT);
    let raw = read.map_err(|e| CliError(format!("cannot read cloud '{}': {e}", path.display())))?;
    parse_ply(&raw).map_err(|e| CliError(format!("{}: {e}", path.display())))
}

#[derive(Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Binary,
}

/// Parses PLY bytes; errors say what is wrong in words.
pub fn parse_ply(raw: &[u8]) -> Result<Cloud, String> {
    const END: &[u8] = b"end_header\n";
    let end = raw
        .windows(END.len())
        .position(|w| w == END)
        .ok_or("not a PLY file: no 'end_header' line")?;
    let header = std::str::from_utf8(&raw[..end]).map_err(|_| "PLY header is not text")?;
    let body = &raw[end + END.len()..];
    let mut lines = header.lines();
    if lines.next().map(str::trim) != Some("ply") {
        return Err("not a PLY file: it does not start with 'ply'".into());
    }
    let mut encoding = None;
    let mut vertices: Option<usize> = None;
    let mut in_vertex = false;
    let mut before_vertex = true;
    // Byte size of each vertex property, and which of x, y, z (offset, is_double) it is.
    let mut size = 0usize;
    let mut xyz: [Option<(usize, bool)>; 3] = [None; 3];
    let mut props = 0usize;
    for (n, line) in lines.enumerate() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let at = || format!("PLY header line {}", n + 2);
        match words.as_slice() {
            ["format", "ascii", _] => encoding = Some(Encoding::Ascii),
            ["format", "binary_little_endian", _] => encoding = Some(Encoding::Binary),
            ["format", f, ..] => {
                return Err(format!(
                    "{}: format '{f}' is not supported (ascii or binary_little_endian)",
                    at()
                ))
            }
            ["comment", ..] | ["obj_info", ..] | [] => {}
            ["element", name, count] => {
                if *name == "vertex" {
                    let c: usize = count
                        .parse()
                        .map_err(|_| format!("{}: bad vertex count '{count}'", at()))?;
                    if c > MAX_POINTS {
                        return Err(format!("{c} points is more than the {MAX_POINTS} shown"));
                    }
                    vertices = Some(c);
                    in_vertex = true;
                } else {
                    if vertices.is_none() {
                        before_vertex = false;
                    }
                    in_vertex = false;
                }
            }
            ["property", "list", ..] if in_vertex => {
                return Err(format!(
                    "{}: list properties of vertices are not supported",
                    at()
                ))
            }
            ["property", ty, name] if in_vertex => {
                let (bytes, double) = match *ty {
                    "float" | "float32" => (4, false),
                    "double" | "float64" => (8, true),
                    "char" | "uchar" | "int8" | "uint8" => (1, false),
                    "short" | "ushort" | "int16" | "uint16" => (2, false),
                    "int" | "uint" | "int32" | "uint32" => (4, false),
                    _ => return Err(format!("{}: unknown property type '{ty}'", at())),
                };
                let axis = match *name {
                    "x" => Some(0),
                    "y" => Some(1),
                    "z" => Some(2),
                    _ => None,
                };
                if let Some(a) = axis {
                    if !matches!(*ty, "float" | "float32" | "double" | "float64") {
                        return Err(format!("{}: vertex '{name}' must be float or double", at()));
                    }
                    xyz[a] = Some(if encoding == Some(Encoding::Ascii) {
                        (props, double)
                    } else {
                        (size, double)
                    });
                }
                size += bytes;
                props += 1;
            }
            ["property", ..] => {}
            _ => return Err(format!("{}: cannot read '{line}'", at())),
        }
    }
    let encoding = encoding.ok_or("PLY header has no 'format' line")?;
    let count = vertices.ok_or("PLY file has no vertex element")?;
    if !before_vertex {
        return Err("the vertex element must come first in the PLY file".into());
    }
    let [Some(x), Some(y), Some(z)] = xyz else {
        return Err("PLY vertices need x, y and z properties".into());
    };
    let mut bytes = Vec::with_capacity(12 * count);
    let mut push = |v: f64, i: usize| -> Result<(), String> {
        if !v.is_finite() {
            return Err(format!("point {} is not finite", i + 1));
        }
        bytes.extend_from_slice(&(v as f32).to_le_bytes());
        Ok(())
    };
    match encoding {
        Encoding::Binary => {
            if body.len() < size * count {
                return Err(format!(
                    "PLY file is cut short: {count} points need {} bytes, it has {}",
                    size * count,
                    body.len()
                ));
            }
            for (i, rec) in body.chunks_exact(size).take(count).enumerate() {
                for (off, double) in [x, y, z] {
                    let v = if double {
                        f64::from_le_bytes(rec[off..off + 8].try_into().map_err(|_| "bad record")?)
                    } else {
                        f64::from(f32::from_le_bytes(
                            rec[off..off + 4].try_into().map_err(|_| "bad record")?,
                        ))
                    };
                    push(v, i)?;
                }
            }
        }
        Encoding::Ascii => {
            let text = std::str::from_utf8(body).map_err(|_| "PLY body is not text")?;
            let mut rows = text.lines().filter(|l| !l.trim().is_empty());
            for i in 0..count {
                let row = rows
                    .next()
                    .ok_or_else(|| format!("PLY file is cut short: {i} of {count} points"))?;
                let cells: Vec<&str> = row.split_whitespace().collect();
                for (col, _) in [x, y, z] {
                    let cell = cells
                        .get(col)
                        .ok_or_else(|| format!("point {}: too few values", i + 1))?;
                    let v: f64 = cell
                        .parse()
                        .map_err(|_| format!("point {}: '{cell}' is not a number", i + 1))?;
                    push(v, i)?;
                }
            }
        }
    }
    Ok(Cloud {
        points: count,
        bytes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn floats(c: &Cloud) -> Vec<f32> {
        c.bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect()
    }

    #[test]
    fn reads_what_fkin_workspace_writes_in_both_encodings() {
        let pts = vec![[0.5, -1.25, 2.0], [3.0, 0.0, -0.125]];
        for enc in [
            fkin::workspace::cloud::PlyEncoding::Ascii,
            fkin::workspace::cloud::PlyEncoding::BinaryLittleEndian,
        ] {
            let mut buf = Vec::new();
            fkin::workspace::cloud::write_ply(&mut buf, &pts, enc).unwrap();
            let c = parse_ply(&buf).unwrap();
            assert_eq!(c.points, 2);
            assert_eq!(floats(&c), vec![0.5, -1.25, 2.0, 3.0, 0.0, -0.125]);
        }
    }

    #[test]
    fn double_properties_and_extra_columns() {
        let mut buf = b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty uchar r\nproperty double x\nproperty double y\nproperty double z\nend_header\n".to_vec();
        buf.push(7);
        for v in [1.5f64, 2.5, -3.5] {
            buf.extend_from_slice(&v.to_le_bytes());
        }
        assert_eq!(floats(&parse_ply(&buf).unwrap()), vec![1.5, 2.5, -3.5]);
    }

    #[test]
    fn truncated_and_malformed_files_are_errors() {
        let short = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
        assert!(parse_ply(short).unwrap_err().contains("cut short"));
        assert!(parse_ply(b"hello").unwrap_err().contains("end_header"));
        let no_z = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n";
        assert!(parse_ply(no_z).unwrap_err().contains("x, y and z"));
        let nan = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 nan 2\n";
        assert!(parse_ply(nan).unwrap_err().contains("not finite"));
    }
}
