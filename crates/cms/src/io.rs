//! Saving and loading a reduced component, so that a large carrier is
//! reduced once and reused across runs.
//!
//! # File format `FDXCMS` version 1 (all integers u64 and floats f64, little-endian)
//! | field | size |
//! |---|---|
//! | magic `b"FDXCMS\r\n"` (the CR LF detects text-mode mangling) | 8 bytes |
//! | version (u32) = 1, flags (u32): bit 0 recovery data present, bit 1 damping present | 8 bytes |
//! | `n_full`, `n_b`, `n_i`, `n_k` | 4 × u64 |
//! | name: length (u64) + UTF-8 bytes | |
//! | interface labels: count (u64, = `n_b` or 0), then per label length + UTF-8 | |
//! | boundary DOFs (component numbering, reduced order) | `n_b` × u64 |
//! | interior DOFs (ascending) | `n_i` × u64 |
//! | fixed-interface eigenvalues ω² (rad²/s²) | `n_k` × f64 |
//! | `K_r`, `M_r` (column-major, `n_r = n_b + n_k`) | 2 × `n_r²` × f64 |
//! | `C_r` if flag bit 1 | `n_r²` × f64 |
//! | `Ψ` (`n_i × n_b`), `Φ` (`n_i × n_k`) if flag bit 0 | |
//! | FNV-1a 64-bit hash of every preceding byte | u64 |
//!
//! Loading checks the magic, version, flags, sizes (boundary ∪ interior =
//! `0..n_full`, no repeats), exact file length, hash, finite values and the
//! symmetry of the reduced matrices; every failure is a [`CmsError::File`]
//! naming the byte offset.

use std::path::Path;

use crate::craig_bampton::{CraigBampton, ReductionStats};
use crate::error::{CmsError, Result};
use crate::sparse_ops::dense_sym_to_csc;

/// File magic.
pub const MAGIC: &[u8; 8] = b"FDXCMS\r\n";
/// Current format version.
pub const VERSION: u32 = 1;

/// Interface description stored with a reduced component.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ComponentMeta {
    /// Component name (e.g. `"carrier"`).
    pub name: String,
    /// One label per interface coordinate (e.g. `"bearing_up.ux"`), or empty.
    pub interface_labels: Vec<String>,
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn put_u64(out: &mut Vec<u8>, v: usize) {
    out.extend_from_slice(&(v as u64).to_le_bytes());
}
fn put_str(out: &mut Vec<u8>, s: &str) {
    put_u64(out, s.len());
    out.extend_from_slice(s.as_bytes());
}
fn put_f64s(out: &mut Vec<u8>, v: &[f64]) {
    for x in v {
        out.extend_from_slice(&x.to_le_bytes());
    }
}

/// Serialize a reduced component (with recovery data when present).
pub fn to_bytes(cb: &CraigBampton, meta: &ComponentMeta) -> Result<Vec<u8>> {
    let (nb, ni, nk) = (cb.boundary.len(), cb.interior.len(), cb.eigenvalues.len());
    if !meta.interface_labels.is_empty() && meta.interface_labels.len() != nb {
        return Err(CmsError::Invalid(format!(
            "{} interface labels for {nb} interface coordinates",
            meta.interface_labels.len()
        )));
    }
    let rec = cb.has_recovery();
    let flags: u32 = u32::from(rec) | (u32::from(cb.cr.is_some()) << 1);
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&flags.to_le_bytes());
    for v in [cb.n_full, nb, ni, nk] {
        put_u64(&mut out, v);
    }
    put_str(&mut out, &meta.name);
    put_u64(&mut out, meta.interface_labels.len());
    for l in &meta.interface_labels {
        put_str(&mut out, l);
    }
    for &d in cb.boundary.iter().chain(&cb.interior) {
        put_u64(&mut out, d);
    }
    put_f64s(&mut out, &cb.eigenvalues);
    put_f64s(&mut out, &cb.kr.to_dense());
    put_f64s(&mut out, &cb.mr.to_dense());
    if let Some(c) = &cb.cr {
        put_f64s(&mut out, &c.to_dense());
    }
    if rec {
        put_f64s(&mut out, &cb.psi);
        put_f64s(&mut out, &cb.phi);
    }
    let h = fnv1a(&out);
    out.extend_from_slice(&h.to_le_bytes());
    Ok(out)
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
    path: &'a str,
}

impl Reader<'_> {
    fn err(&self, message: String) -> CmsError {
        CmsError::File {
            path: self.path.to_string(),
            message: format!("at byte {}: {message}", self.pos),
        }
    }
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.b.len());
        match end {
            Some(e) => {
                let s = &self.b[self.pos..e];
                self.pos = e;
                Ok(s)
            }
            None => Err(self.err(format!("file truncated (wanted {n} more bytes)"))),
        }
    }
    fn u32(&mut self) -> Result<u32> {
        let s = self.take(4)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn usize(&mut self, what: &str, max: usize) -> Result<usize> {
        let s = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        let v = u64::from_le_bytes(a);
        if v > max as u64 {
            return Err(self.err(format!("{what} = {v} exceeds {max}")));
        }
        Ok(v as usize)
    }
    fn string(&mut self) -> Result<String> {
        let n = self.usize("string length", self.b.len())?;
        let s = self.take(n)?.to_vec();
        String::from_utf8(s).map_err(|_| self.err("string is not UTF-8".into()))
    }
    fn f64s(&mut self, n: usize, what: &str) -> Result<Vec<f64>> {
        let bytes = n
            .checked_mul(8)
            .ok_or_else(|| self.err(format!("{what}: size overflow")))?;
        let start = self.pos;
        let s = self.take(bytes)?;
        let v: Vec<f64> = s
            .chunks_exact(8)
            .map(|c| {
                let mut a = [0u8; 8];
                a.copy_from_slice(c);
                f64::from_le_bytes(a)
            })
            .collect();
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            self.pos = start + 8 * i;
            return Err(self.err(format!("{what}: non-finite value at entry {i}")));
        }
        Ok(v)
    }
}

/// Deserialize a reduced component; `path` is only used in messages.
pub fn from_bytes(b: &[u8], path: &str) -> Result<(CraigBampton, ComponentMeta)> {
    let mut r = Reader { b, pos: 0, path };
    if r.take(8)? != MAGIC {
        r.pos = 0;
        return Err(r.err("not a flexdrive reduced-component file (bad magic)".into()));
    }
    let version = r.u32()?;
    if version != VERSION {
        return Err(r.err(format!(
            "format version {version}, this build reads {VERSION}"
        )));
    }
    let flags = r.u32()?;
    if flags & !3 != 0 {
        return Err(r.err(format!("unknown flags {flags:#x}")));
    }
    if b.len() < 16 {
        return Err(r.err("file truncated".into()));
    }
    let body = &b[..b.len() - 8];
    let mut stored = [0u8; 8];
    stored.copy_from_slice(&b[b.len() - 8..]);
    if fnv1a(body) != u64::from_le_bytes(stored) {
        return Err(CmsError::File {
            path: path.into(),
            message: "hash mismatch: the file is corrupt or truncated".into(),
        });
    }
    let cap = b.len();
    let n_full = r.usize("n_full", cap)?;
    let nb = r.usize("n_b", n_full)?;
    let ni = r.usize("n_i", n_full)?;
    let nk = r.usize("n_k", cap)?;
    if nb + ni != n_full || nb == 0 {
        return Err(r.err(format!(
            "n_b + n_i = {} + {ni} must equal n_full = {n_full}, n_b ≥ 1",
            nb
        )));
    }
    let name = r.string()?;
    let nl = r.usize("label count", nb)?;
    if nl != 0 && nl != nb {
        return Err(r.err(format!("{nl} labels for {nb} interface coordinates")));
    }
    let mut labels = Vec::with_capacity(nl);
    for _ in 0..nl {
        labels.push(r.string()?);
    }
    let mut seen = vec![false; n_full];
    let mut boundary = Vec::with_capacity(nb);
    let mut interior = Vec::with_capacity(ni);
    for k in 0..n_full {
        let d = r.usize("DOF index", n_full.saturating_sub(1))?;
        if seen[d] {
            return Err(r.err(format!("DOF {d} listed twice")));
        }
        seen[d] = true;
        if k < nb {
            boundary.push(d);
        } else {
            if let Some(&last) = interior.last() {
                if d <= last {
                    return Err(r.err("interior DOFs not ascending".into()));
                }
            }
            interior.push(d);
        }
    }
    let eigenvalues = r.f64s(nk, "eigenvalues")?;
    let nr = nb + nk;
    let nr2 = nr
        .checked_mul(nr)
        .ok_or_else(|| r.err("reduced size overflow".into()))?;
    let kr = r.f64s(nr2, "K_r")?;
    let mr = r.f64s(nr2, "M_r")?;
    let cr = if flags & 2 != 0 {
        Some(r.f64s(nr2, "C_r")?)
    } else {
        None
    };
    let (psi, phi) = if flags & 1 != 0 {
        (r.f64s(ni * nb, "Ψ")?, r.f64s(ni * nk, "Φ")?)
    } else {
        (Vec::new(), Vec::new())
    };
    if r.pos != b.len() - 8 {
        return Err(r.err(format!(
            "{} unexpected bytes before the hash",
            b.len() - 8 - r.pos
        )));
    }
    for (what, a) in [("K_r", &kr), ("M_r", &mr)] {
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for j in 0..nr {
            for i in 0..j {
                if (a[j * nr + i] - a[i * nr + j]).abs() > 1e-12 * scale {
                    return Err(CmsError::File {
                        path: path.into(),
                        message: format!("{what} is not symmetric at ({i}, {j})"),
                    });
                }
            }
        }
    }
    let cb = CraigBampton {
        n_full,
        boundary,
        interior,
        psi,
        phi,
        eigenvalues,
        kr: dense_sym_to_csc(nr, &kr),
        mr: dense_sym_to_csc(nr, &mr),
        cr: cr.map(|c| dense_sym_to_csc(nr, &c)),
        stats: ReductionStats {
            n_full,
            n_interior: ni,
            ..Default::default()
        },
    };
    Ok((
        cb,
        ComponentMeta {
            name,
            interface_labels: labels,
        },
    ))
}

/// Save to `path` (written atomically: temporary file, then rename).
pub fn save(cb: &CraigBampton, meta: &ComponentMeta, path: &Path) -> Result<()> {
    let bytes = to_bytes(cb, meta)?;
    fe_core::output::write_atomic(path, &bytes).map_err(|e| CmsError::File {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Load from `path`.
pub fn load(path: &Path) -> Result<(CraigBampton, ComponentMeta)> {
    let b = std::fs::read(path).map_err(|e| CmsError::File {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    from_bytes(&b, &path.display().to_string())
}
