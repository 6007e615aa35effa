//! Output files written atomically: a temporary file in the same folder is
//! written completely and then renamed over the target, so an interrupted or
//! failed run never leaves a half-written file behind.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{CoreError, Result};

fn io_err(path: &Path, e: std::io::Error) -> CoreError {
    CoreError::InvalidArgument(format!("{}: {e}", path.display()))
}

/// The temporary sibling used while writing `path`.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
}

/// Write `bytes` to `path` atomically (temp file, flush, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let res = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(path, e));
    }
    Ok(())
}

/// Write a CSV file atomically: one header line, then one line per row.
/// Numbers are written with Rust's shortest round-trip representation.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<()> {
    let mut s = String::with_capacity(rows.len() * header.len() * 12 + 64);
    s.push_str(&header.join(","));
    s.push('\n');
    for r in rows {
        if r.len() != header.len() {
            return Err(CoreError::Dimension {
                context: "write_csv row length",
                expected: header.len(),
                got: r.len(),
            });
        }
        for (j, v) in r.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            s.push_str(&format!("{v}"));
        }
        s.push('\n');
    }
    write_atomic(path, s.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_and_no_temp_left() {
        let dir = std::env::temp_dir().join(format!("fe-core-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.csv");
        write_csv(&p, &["t", "x"], &[vec![0.0, 1.5], vec![0.1, -2.0]]).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "t,x\n0,1.5\n0.1,-2\n");
        assert!(write_csv(&p, &["t"], &[vec![0.0, 1.0]]).is_err());
        assert!(!temp_path(&p).exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
