//! NumPy `.npy` files of `f64` (little-endian `<f8`, C order): written as a
//! stream, read back whole.
//!
//! The format (NumPy Enhancement Proposal 1, "A simple file format for NumPy
//! arrays", format version 1.0): the magic `\x93NUMPY`, the version bytes
//! `1 0`, a little-endian `u16` header length, then a Python dict literal
//! `{'descr': '<f8', 'fortran_order': False, 'shape': (N,), }` padded with
//! spaces and ended by `\n` so that the data starts at a multiple of 64
//! bytes, then the raw data. `numpy.load(path)` and `pandas` read the files
//! without any parser of ours; the writer produces the same bytes as
//! `numpy.save` (checked against files numpy wrote, `tests/npy.rs`).
//!
//! Streaming: [`NpyWriter`] reserves the header, appends samples through a
//! buffer and writes the final shape into the header at [`NpyWriter::finish`]
//! (the header of a 1-D or 2-D `<f8` array has the same padded length, 128
//! bytes, for any length up to 10^40), so memory stays constant however long
//! the series. Cost: one `memcpy`-like conversion per sample.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::{CoreError, Result};

/// Magic string of the format.
const MAGIC: &[u8; 6] = b"\x93NUMPY";
/// Data alignment NumPy uses for the header (bytes).
const ALIGN: usize = 64;

/// The complete header (magic to `\n`) of a C-order `<f8` array of `shape`.
pub fn npy_header(shape: &[usize]) -> Vec<u8> {
    let dims = match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {dims}, }}");
    // magic (6) + version (2) + length (2) + dict + '\n' is a multiple of ALIGN
    let unpadded = MAGIC.len() + 4 + dict.len() + 1;
    dict.push_str(&" ".repeat(unpadded.next_multiple_of(ALIGN) - unpadded));
    dict.push('\n');
    let mut h = Vec::with_capacity(10 + dict.len());
    h.extend_from_slice(MAGIC);
    h.extend_from_slice(&[1, 0]);
    h.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h
}

/// Header length reserved by the streaming writer: the padded header of any
/// 1-D or 2-D `<f8` array with dimensions below 10^20.
const RESERVED: usize = 128;

/// A streaming writer of one `.npy` array of `f64`: 1-D (`columns == 1`) or
/// 2-D with `columns` values per row, rows appended in order.
///
/// The file is written to a temporary name beside `path` and renamed on
/// [`finish`](Self::finish); a writer dropped without `finish` removes it,
/// so no half-written `.npy` is ever left under `path`.
pub struct NpyWriter {
    out: Option<BufWriter<File>>,
    tmp: PathBuf,
    path: PathBuf,
    columns: usize,
    values: u64,
}

impl NpyWriter {
    /// Start an array at `path` with `columns` values per row (1 for a 1-D array).
    pub fn create(path: &Path, columns: usize) -> Result<Self> {
        if columns == 0 {
            return Err(CoreError::InvalidArgument(format!(
                "{}: an .npy array needs at least one column",
                path.display()
            )));
        }
        let tmp = crate::output::temp_path(path);
        let io = |e: std::io::Error| CoreError::InvalidArgument(format!("{}: {e}", tmp.display()));
        let mut out = BufWriter::with_capacity(1 << 16, File::create(&tmp).map_err(io)?);
        out.write_all(&[b' '; RESERVED]).map_err(io)?;
        Ok(NpyWriter {
            out: Some(out),
            tmp,
            path: path.to_path_buf(),
            columns,
            values: 0,
        })
    }

    /// Append values (any number; rows are complete at `finish`).
    pub fn push(&mut self, values: &[f64]) -> Result<()> {
        let out = self.out.as_mut().ok_or_else(|| {
            CoreError::InvalidArgument(format!("{}: writer already finished", self.path.display()))
        })?;
        let io =
            |e: std::io::Error| CoreError::InvalidArgument(format!("{}: {e}", self.tmp.display()));
        if values.len() < 64 {
            for v in values {
                out.write_all(&v.to_le_bytes()).map_err(io)?;
            }
            self.values += values.len() as u64;
            return Ok(());
        }
        // long pushes are converted in blocks of 512 values, so that the
        // buffered writer sees one 4 KiB copy instead of 512 small ones
        let mut bytes = [0u8; 8 * 512];
        for block in values.chunks(512) {
            for (b, v) in bytes.chunks_exact_mut(8).zip(block) {
                b.copy_from_slice(&v.to_le_bytes());
            }
            out.write_all(&bytes[..8 * block.len()]).map_err(io)?;
        }
        self.values += values.len() as u64;
        Ok(())
    }

    /// Write the final header and move the file into place.
    pub fn finish(mut self) -> Result<()> {
        let io = |e: std::io::Error, p: &Path| {
            CoreError::InvalidArgument(format!("{}: {e}", p.display()))
        };
        let cols = self.columns as u64;
        if self.values % cols != 0 {
            return Err(CoreError::InvalidArgument(format!(
                "{}: {} values do not fill rows of {cols}",
                self.path.display(),
                self.values
            )));
        }
        let rows = usize::try_from(self.values / cols).map_err(|_| {
            CoreError::InvalidArgument(format!("{}: too many rows", self.path.display()))
        })?;
        let shape = if self.columns == 1 {
            vec![rows]
        } else {
            vec![rows, self.columns]
        };
        let header = npy_header(&shape);
        debug_assert_eq!(header.len(), RESERVED);
        let Some(out) = self.out.take() else {
            return Err(CoreError::InvalidArgument(format!(
                "{}: writer already finished",
                self.path.display()
            )));
        };
        let tmp = self.tmp.clone();
        let done = (|| {
            let mut file = out.into_inner().map_err(|e| io(e.into_error(), &tmp))?;
            file.seek(SeekFrom::Start(0)).map_err(|e| io(e, &tmp))?;
            file.write_all(&header).map_err(|e| io(e, &tmp))?;
            file.flush().map_err(|e| io(e, &tmp))?;
            drop(file);
            std::fs::rename(&tmp, &self.path).map_err(|e| io(e, &self.path))
        })();
        if done.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        done
    }
}

impl Drop for NpyWriter {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Write a 1-D array in one call (atomically).
pub fn write_npy(path: &Path, data: &[f64]) -> Result<()> {
    let mut w = NpyWriter::create(path, 1)?;
    w.push(data)?;
    w.finish()
}

/// An array read back: its shape and its values in C order.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    /// Dimensions.
    pub shape: Vec<usize>,
    /// Values, row-major.
    pub data: Vec<f64>,
}

/// Parse an `.npy` file of `<f8` in C order (format versions 1.0 and 2.0).
pub fn parse_npy(bytes: &[u8], name: &str) -> Result<NpyArray> {
    let bad = |m: &str| CoreError::InvalidArgument(format!("{name}: not an .npy file of <f8: {m}"));
    if bytes.len() < 10 || &bytes[..6] != MAGIC {
        return Err(bad("no \\x93NUMPY magic"));
    }
    let (len, start): (usize, usize) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        v => return Err(bad(&format!("format version {v}"))),
    };
    let header = bytes
        .get(start..start.saturating_add(len))
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or_else(|| bad("truncated or non-text header"))?;
    let compact: String = header.chars().filter(|c| !c.is_whitespace()).collect();
    if !compact.contains("'descr':'<f8'") {
        return Err(bad("dtype is not little-endian float64 '<f8'"));
    }
    if !compact.contains("'fortran_order':False") {
        return Err(bad("Fortran order"));
    }
    let shape = parse_shape(&compact).ok_or_else(|| bad("unreadable 'shape'"))?;
    let n = shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .ok_or_else(|| bad("shape overflows"))?;
    let body = &bytes[start + len..];
    if body.len() != n.saturating_mul(8) {
        return Err(bad(&format!(
            "{} data bytes for shape {shape:?} ({} expected)",
            body.len(),
            n.saturating_mul(8)
        )));
    }
    let data = body
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect();
    Ok(NpyArray { shape, data })
}

/// The dimensions of `'shape':(…)` in a header without white space.
fn parse_shape(compact: &str) -> Option<Vec<usize>> {
    let start = compact.find("'shape':(")? + "'shape':(".len();
    let end = start + compact[start..].find(')')?;
    compact[start..end]
        .split(',')
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().ok())
        .collect()
}

/// Read an `.npy` file of `<f8`.
pub fn read_npy(path: &Path) -> Result<NpyArray> {
    let bytes = crate::input::read_bounded(path)
        .map_err(|e| CoreError::InvalidArgument(format!("{}: {e}", path.display())))?;
    parse_npy(&bytes, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_fixed_length() {
        for shape in [
            vec![0],
            vec![5],
            vec![usize::MAX],
            vec![3, 2],
            vec![1 << 40, 57],
        ] {
            let h = npy_header(&shape);
            assert_eq!(h.len() % ALIGN, 0);
            assert_eq!(h.len(), RESERVED, "{shape:?}");
            assert_eq!(*h.last().unwrap(), b'\n');
        }
        let h = npy_header(&[5]);
        assert!(String::from_utf8_lossy(&h).contains("'shape': (5,), }"));
    }

    #[test]
    fn stream_round_trip_and_row_check() {
        let dir = std::env::temp_dir().join(format!("fe-core-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.npy");
        let mut w = NpyWriter::create(&p, 3).unwrap();
        for i in 0..1000 {
            let t = i as f64 * 1e-3;
            w.push(&[t, t.sin(), f64::NAN]).unwrap();
        }
        w.finish().unwrap();
        let a = read_npy(&p).unwrap();
        assert_eq!(a.shape, vec![1000, 3]);
        assert_eq!(a.data[3 * 7 + 1], (7e-3f64).sin());
        assert!(a.data[2].is_nan());
        let mut w = NpyWriter::create(&dir.join("b.npy"), 2).unwrap();
        w.push(&[1.0, 2.0, 3.0]).unwrap();
        assert!(w.finish().is_err());
        assert!(
            !dir.join("b.npy").exists(),
            "no partial file under the final name"
        );
        let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(
            leftovers.len(),
            1,
            "the failed writer's temporary file is removed"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn refuses_other_files() {
        assert!(parse_npy(b"hello world", "x").is_err());
        let mut h = npy_header(&[2]);
        h.extend_from_slice(&1.0f64.to_le_bytes());
        assert!(
            parse_npy(&h, "short")
                .unwrap_err()
                .to_string()
                .contains("8 data bytes")
        );
        let mut f4 = npy_header(&[1]);
        let at = f4.windows(3).position(|w| w == b"<f8").unwrap();
        f4[at + 2] = b'4';
        f4.extend_from_slice(&[0; 4]);
        assert!(
            parse_npy(&f4, "f4")
                .unwrap_err()
                .to_string()
                .contains("float64")
        );
    }
}
