//! Point-cloud writers: PLY (binary little-endian or ASCII), CSV and NumPy
//! `.npy`, streamed: [`CloudWriter`] writes the header, then points as
//! they come, to any [`std::io::Write`] (wrap files in a
//! [`std::io::BufWriter`]).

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

/// The cloud file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CloudFormat {
    /// PLY in the given encoding.
    Ply(PlyEncoding),
    /// CSV `x,y,z`.
    Csv,
    /// NumPy `.npy`, `<f8`, shape `(N, 3)`.
    Npy,
}

/// A streamed cloud file: the header (which needs the count) at
/// [`CloudWriter::begin`], then points as they come. Memory does not grow
/// with the points.
#[derive(Debug)]
pub struct CloudWriter<W: Write> {
    format: CloudFormat,
    out: W,
    buf: Vec<u8>,
    expected: u64,
    written: u64,
}

impl<W: Write> CloudWriter<W> {
    /// A writer of `format` into `out`.
    pub fn new(format: CloudFormat, out: W) -> Self {
        CloudWriter {
            format,
            out,
            buf: Vec::with_capacity(1 << 16),
            expected: 0,
            written: 0,
        }
    }

    /// Writes the header for `count` points.
    ///
    /// # Errors
    /// Any error of the output.
    pub fn begin(&mut self, count: u64) -> io::Result<()> {
        self.expected = count;
        match self.format {
            CloudFormat::Ply(enc) => self.out.write_all(&ply_header(count, enc)),
            CloudFormat::Csv => self.out.write_all(b"x,y,z\n"),
            CloudFormat::Npy => self.out.write_all(&npy_header_u64(count)),
        }
    }

    /// Writes the next points.
    ///
    /// # Errors
    /// Any error of the output, or more points than announced.
    pub fn points(&mut self, points: &[Vec3]) -> io::Result<()> {
        self.written += points.len() as u64;
        if self.written > self.expected {
            return Err(io::Error::other(format!(
                "{} points written to a cloud announced with {}",
                self.written, self.expected
            )));
        }
        for chunk in points.chunks(2048) {
            self.buf.clear();
            match self.format {
                CloudFormat::Ply(PlyEncoding::BinaryLittleEndian) => {
                    for p in chunk {
                        for c in p {
                            self.buf.extend_from_slice(&(*c as f32).to_le_bytes());
                        }
                    }
                }
                CloudFormat::Ply(PlyEncoding::Ascii) => {
                    for p in chunk {
                        writeln!(self.buf, "{} {} {}", p[0] as f32, p[1] as f32, p[2] as f32)?;
                    }
                }
                CloudFormat::Csv => {
                    for p in chunk {
                        writeln!(self.buf, "{},{},{}", p[0], p[1], p[2])?;
                    }
                }
                CloudFormat::Npy => {
                    for p in chunk {
                        for c in p {
                            self.buf.extend_from_slice(&c.to_le_bytes());
                        }
                    }
                }
            }
            self.out.write_all(&self.buf)?;
        }
        Ok(())
    }

    /// The output.
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.out
    }

    /// Checks that every announced point came and gives the output back.
    ///
    /// # Errors
    /// Fewer points than announced, or a flush error.
    pub fn finish(mut self) -> io::Result<W> {
        if self.written != self.expected {
            return Err(io::Error::other(format!(
                "{} points written to a cloud announced with {}",
                self.written, self.expected
            )));
        }
        self.out.flush()?;
        Ok(self.out)
    }
}

fn ply_header(count: u64, encoding: PlyEncoding) -> Vec<u8> {
    let format = match encoding {
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
        PlyEncoding::Ascii => "ascii",
    };
    format!(
        "ply\nformat {format} 1.0\ncomment fkin workspace sample cloud, metres, base frame\n\
         element vertex {count}\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
    )
    .into_bytes()
}

fn npy_header_u64(rows: u64) -> Vec<u8> {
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

/// Writes a whole cloud at once (a [`CloudWriter`] over `points`).
///
/// # Errors
/// Any error of `out`.
pub fn write_cloud(out: &mut impl Write, points: &[Vec3], format: CloudFormat) -> io::Result<()> {
    let mut w = CloudWriter::new(format, out);
    w.begin(points.len() as u64)?;
    w.points(points)?;
    w.finish().map(|_| ())
}

/// Writes a PLY point cloud: `element vertex N` with `property float x`,
/// `y`, `z`, as MeshLab, CloudCompare and Open3D read it.
///
/// # Errors
/// Any error of `out`.
pub fn write_ply(out: &mut impl Write, points: &[Vec3], encoding: PlyEncoding) -> io::Result<()> {
    write_cloud(out, points, CloudFormat::Ply(encoding))
}

/// Writes `x,y,z` then one line per point, shortest round-trip decimals.
///
/// # Errors
/// Any error of `out`.
pub fn write_csv(out: &mut impl Write, points: &[Vec3]) -> io::Result<()> {
    write_cloud(out, points, CloudFormat::Csv)
}

/// The header of a `.npy` v1.0 file of `rows × 3` little-endian `f64`,
/// padded with spaces to a multiple of 64 bytes (newline included).
pub fn npy_header(rows: usize) -> Vec<u8> {
    npy_header_u64(rows as u64)
}

/// Writes a NumPy `.npy` (format 1.0) array of shape `(N, 3)`, dtype `<f8`.
///
/// # Errors
/// Any error of `out`.
pub fn write_npy(out: &mut impl Write, points: &[Vec3]) -> io::Result<()> {
    write_cloud(out, points, CloudFormat::Npy)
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
    fn streamed_equals_whole_and_counts_are_checked() {
        let pts: Vec<Vec3> = (0..5000)
            .map(|i| [i as f64 * 0.1, -(i as f64), 0.5])
            .collect();
        for format in [
            CloudFormat::Ply(PlyEncoding::BinaryLittleEndian),
            CloudFormat::Ply(PlyEncoding::Ascii),
            CloudFormat::Csv,
            CloudFormat::Npy,
        ] {
            let mut whole = Vec::new();
            write_cloud(&mut whole, &pts, format).unwrap();
            let mut w = CloudWriter::new(format, Vec::new());
            w.begin(5000).unwrap();
            for c in pts.chunks(777) {
                w.points(c).unwrap();
            }
            assert_eq!(w.finish().unwrap(), whole);
            // Fewer or more points than the header says: an error.
            let mut short = CloudWriter::new(format, Vec::new());
            short.begin(5001).unwrap();
            short.points(&pts).unwrap();
            assert!(short.finish().is_err());
            let mut long = CloudWriter::new(format, Vec::new());
            long.begin(10).unwrap();
            assert!(long.points(&pts).is_err());
        }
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
