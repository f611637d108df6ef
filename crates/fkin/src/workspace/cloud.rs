//! Point-cloud writers: PLY (binary little-endian or ASCII), CSV and NumPy
//! `.npy`. Each writes to any [`std::io::Write`]; wrap files in a
//! [`std::io::BufWriter`].

use std::io::{self, Write};

use crate::math::Vec3;

/// The PLY encodings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlyEncoding {
    /// `format binary_little_endian 1.0`, `float` (32-bit) coordinates.
    BinaryLittleEndian,
    /// `format ascii 1.0`, the same header and shortest round-trip decimals.
    Ascii,
}

/// Writes a PLY point cloud: `element vertex N` with `property float x`,
/// `y`, `z`, as MeshLab, CloudCompare and Open3D read it.
///
/// # Errors
/// Any error of `out`.
pub fn write_ply(out: &mut impl Write, points: &[Vec3], encoding: PlyEncoding) -> io::Result<()> {
    let format = match encoding {
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
        PlyEncoding::Ascii => "ascii",
    };
    write!(
        out,
        "ply\nformat {format} 1.0\ncomment fkin workspace sample cloud, metres, base frame\n\
         element vertex {}\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
        points.len()
    )?;
    match encoding {
        PlyEncoding::BinaryLittleEndian => {
            let mut buf = Vec::with_capacity(12 * 4096);
            for chunk in points.chunks(4096) {
                buf.clear();
                for p in chunk {
                    for c in p {
                        buf.extend_from_slice(&(*c as f32).to_le_bytes());
                    }
                }
                out.write_all(&buf)?;
            }
        }
        PlyEncoding::Ascii => {
            for p in points {
                writeln!(out, "{} {} {}", p[0] as f32, p[1] as f32, p[2] as f32)?;
            }
        }
    }
    Ok(())
}

/// Writes `x,y,z` then one line per point, shortest round-trip decimals.
///
/// # Errors
/// Any error of `out`.
pub fn write_csv(out: &mut impl Write, points: &[Vec3]) -> io::Result<()> {
    writeln!(out, "x,y,z")?;
    for p in points {
        writeln!(out, "{},{},{}", p[0], p[1], p[2])?;
    }
    Ok(())
}

/// The header of a `.npy` v1.0 file of `rows × 3` little-endian `f64`,
/// padded with spaces to a multiple of 64 bytes (newline included).
pub fn npy_header(rows: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, 3), }}");
    // magic (6) + version (2) + header length (2) + dict + padding + '\n'.
    let unpadded = 10 + dict.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    let len = dict.len() + pad + 1;
    let mut h = Vec::with_capacity(10 + len);
    h.extend_from_slice(b"\x93NUMPY\x01\x00");
    h.extend_from_slice(&(len as u16).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h.resize(h.len() + pad, b' ');
    h.push(b'\n');
    h
}

/// Writes a NumPy `.npy` (format 1.0) array of shape `(N, 3)`, dtype `<f8`.
///
/// # Errors
/// Any error of `out`.
pub fn write_npy(out: &mut impl Write, points: &[Vec3]) -> io::Result<()> {
    out.write_all(&npy_header(points.len()))?;
    let mut buf = Vec::with_capacity(24 * 4096);
    for chunk in points.chunks(4096) {
        buf.clear();
        for p in chunk {
            for c in p {
                buf.extend_from_slice(&c.to_le_bytes());
            }
        }
        out.write_all(&buf)?;
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_aligned_and_parsable() {
        for rows in [0, 1, 12345, usize::MAX / 4] {
            let h = npy_header(rows);
            assert_eq!(h.len() % 64, 0);
            assert_eq!(&h[..8], b"\x93NUMPY\x01\x00");
            let len = u16::from_le_bytes([h[8], h[9]]) as usize;
            assert_eq!(len + 10, h.len());
            assert_eq!(h.last(), Some(&b'\n'));
            let text = std::str::from_utf8(&h[10..]).unwrap();
            assert!(text.contains(&format!("'shape': ({rows}, 3)")), "{text}");
        }
    }

    #[test]
    fn npy_body_round_trips() {
        let pts = [[1.0, -2.5, 3.25], [0.1, 0.2, 0.3]];
        let mut buf = Vec::new();
        write_npy(&mut buf, &pts).unwrap();
        let body = &buf[npy_header(2).len()..];
        assert_eq!(body.len(), 48);
        let v: Vec<f64> = body
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(v, vec![1.0, -2.5, 3.25, 0.1, 0.2, 0.3]);
    }

    #[test]
    fn ply_binary_header_and_size() {
        let pts = [[1.0, 2.0, 3.0]; 5];
        let mut buf = Vec::new();
        write_ply(&mut buf, &pts, PlyEncoding::BinaryLittleEndian).unwrap();
        let text = String::from_utf8_lossy(&buf);
        let end = text.find("end_header\n").unwrap() + "end_header\n".len();
        assert!(text.starts_with("ply\nformat binary_little_endian 1.0\n"));
        assert!(text.contains("element vertex 5\nproperty float x\n"));
        assert_eq!(buf.len() - end, 5 * 12);
        assert_eq!(
            f32::from_le_bytes(buf[end + 4..end + 8].try_into().unwrap()),
            2.0
        );
    }

    #[test]
    fn csv_round_trips_exactly() {
        let pts = [[0.1 + 0.2, -1e-300, 12345.678901234567]];
        let mut buf = Vec::new();
        write_csv(&mut buf, &pts).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let line = text.lines().nth(1).unwrap();
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(v, pts[0].to_vec());
    }
}
