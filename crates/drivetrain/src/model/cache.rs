//! A cache of Craig–Bampton reductions, so that a model reduced once is
//! reused by every later run of the same model (a lifetime set runs the same
//! reduction thousands of times).
//!
//! Entries are content-addressed: the key of a reduction is the SHA-256 of
//! everything its result depends on — the component's stiffness and mass
//! matrices (every stored index and value), its boundary DOFs, the
//! reduction options, the cms file-format version and this crate's version
//! — so a changed description, mesh file or setting gives a new key and can
//! never meet an old entry. An entry is one cms `FDXCMS` file
//! (`<key>.fdxcms`, with recovery data) whose component name is the key.
//! Loading checks the file (magic, version, sizes, hash of every byte,
//! finite and symmetric matrices, [`cms::io`]), that it names its key and
//! that its size and boundary are the job's; an entry that fails is
//! reported, removed and rebuilt, never used. Entries are written
//! atomically (a temporary file renamed into place), so concurrent runs
//! (a Slurm array) can share one folder.
//!
//! Cost: hashing is O(nnz(K) + nnz(M)); a hit costs reading the file, a
//! miss one reduction plus writing it.
use std::path::{Path, PathBuf};

use cms::io::ComponentMeta;
use cms::{CbOptions, CraigBampton, ReductionJob, reduce_all};
use fe_core::{CscMatrix, Substructure};
use sha2::{Digest, Sha256};

/// Where reductions are cached.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum ReductionCache {
    /// No cache: every reduction is computed (the library's default).
    #[default]
    Off,
    /// Entries in this folder (created when needed).
    Dir(PathBuf),
}

impl ReductionCache {
    /// The command line's default folder: `$FLEXDRIVE_CACHE_DIR`, else
    /// `$XDG_CACHE_HOME/flexdrive/reductions`, else
    /// `$HOME/.cache/flexdrive/reductions`; `None` when none is set.
    pub fn default_dir() -> Option<PathBuf> {
        let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
        if let Some(d) = var("FLEXDRIVE_CACHE_DIR") {
            return Some(PathBuf::from(d));
        }
        let base = var("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .or_else(|| var("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
        Some(base.join("flexdrive").join("reductions"))
    }
}

/// What the cache did while a model was built.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CacheReport {
    /// Reductions read from the cache.
    pub hits: usize,
    /// Reductions computed and stored.
    pub stored: usize,
    /// Entries found unusable (corrupt, stale, unreadable) and rebuilt, or
    /// that could not be written, each with the reason.
    pub problems: Vec<String>,
}

/// The cache key of a reduction job (64 hex digits).
pub fn key(job: &ReductionJob<'_>) -> String {
    let mut h = Sha256::new();
    h.update(b"flexdrive craig-bampton cache\0");
    h.update(env!("CARGO_PKG_VERSION").as_bytes());
    h.update(cms::io::VERSION.to_le_bytes());
    for a in [job.k, job.m] {
        hash_matrix(&mut h, a);
    }
    for &b in &job.boundary {
        h.update((b as u64).to_le_bytes());
    }
    // Debug prints every option, floats in round-trip form
    h.update(format!("{:?}", job.options).as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

fn hash_matrix(h: &mut Sha256, a: &CscMatrix) {
    h.update((a.nrows() as u64).to_le_bytes());
    h.update((a.ncols() as u64).to_le_bytes());
    for &p in a.col_ptr() {
        h.update((p as u64).to_le_bytes());
    }
    for &i in a.row_idx() {
        h.update((i as u64).to_le_bytes());
    }
    for &v in a.values() {
        h.update(v.to_le_bytes());
    }
}

/// Reduce every job, reading and writing `cache`: hits are loaded, the
/// rest reduced in parallel ([`reduce_all`]) and stored.
pub fn reduce_all_cached(
    cache: &ReductionCache,
    jobs: &[ReductionJob<'_>],
    report: &mut CacheReport,
) -> Vec<cms::Result<CraigBampton>> {
    let ReductionCache::Dir(dir) = cache else {
        return reduce_all(jobs);
    };
    let keys: Vec<String> = jobs.iter().map(key).collect();
    let mut out: Vec<Option<cms::Result<CraigBampton>>> = jobs
        .iter()
        .zip(&keys)
        .map(|(j, k)| load(dir, k, j, report).map(Ok))
        .collect();
    let misses: Vec<usize> = (0..jobs.len()).filter(|&i| out[i].is_none()).collect();
    let todo: Vec<ReductionJob<'_>> = misses.iter().map(|&i| jobs[i].clone()).collect();
    for (i, r) in misses.into_iter().zip(reduce_all(&todo)) {
        if let Ok(cb) = &r {
            store(dir, &keys[i], cb, report);
        }
        out[i] = Some(r);
    }
    out.into_iter()
        .map(|r| r.unwrap_or_else(|| Err(cms::CmsError::Invalid("reduction missing".into()))))
        .collect()
}

/// [`reduce_all_cached`] of one job.
pub fn reduce_cached(
    cache: &ReductionCache,
    k: &CscMatrix,
    m: &CscMatrix,
    boundary: &[usize],
    options: &CbOptions,
    report: &mut CacheReport,
) -> cms::Result<CraigBampton> {
    let job = ReductionJob {
        k,
        m,
        boundary: boundary.to_vec(),
        options: options.clone(),
    };
    let mut r = reduce_all_cached(cache, std::slice::from_ref(&job), report);
    r.pop()
        .unwrap_or_else(|| Err(cms::CmsError::Invalid("reduction missing".into())))
}

fn entry(dir: &Path, key: &str) -> PathBuf {
    dir.join(format!("{key}.fdxcms"))
}

/// The entry of `key` if it exists and is sound; an unsound entry is
/// reported and removed.
fn load(
    dir: &Path,
    key: &str,
    job: &ReductionJob<'_>,
    report: &mut CacheReport,
) -> Option<CraigBampton> {
    let path = entry(dir, key);
    if !path.exists() {
        return None;
    }
    let why = match cms::io::load(&path) {
        Ok((cb, meta)) => match check(&cb, &meta, key, job) {
            Ok(()) => {
                report.hits += 1;
                return Some(cb);
            }
            Err(why) => why,
        },
        Err(e) => e.to_string(),
    };
    report
        .problems
        .push(format!("cache entry {} rebuilt: {why}", path.display()));
    let _ = std::fs::remove_file(&path);
    None
}

/// A loaded entry is the job's: it names the key, and has the job's size
/// and boundary and recovery data.
fn check(
    cb: &CraigBampton,
    meta: &ComponentMeta,
    key: &str,
    job: &ReductionJob<'_>,
) -> Result<(), String> {
    if meta.name != key {
        return Err(format!("it holds the entry of key {}", meta.name));
    }
    if cb.n_full() != job.k.nrows() || cb.boundary() != job.boundary.as_slice() {
        return Err("its size or boundary is not the reduction's".into());
    }
    if !cb.has_recovery() {
        return Err("it has no recovery data".into());
    }
    Ok(())
}

fn store(dir: &Path, key: &str, cb: &CraigBampton, report: &mut CacheReport) {
    let meta = ComponentMeta {
        name: key.to_string(),
        interface_labels: Vec::new(),
    };
    let done = std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))
        .and_then(|()| cms::io::save(cb, &meta, &entry(dir, key)).map_err(|e| e.to_string()));
    match done {
        Ok(()) => report.stored += 1,
        Err(e) => report.problems.push(format!("reduction not cached: {e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed-free chain of `n` masses `mass` (kg) and springs `k` (N/m).
    fn chain(n: usize, k: f64, mass: f64) -> (CscMatrix, CscMatrix) {
        let mut kt = Vec::new();
        let mut mt = Vec::new();
        for i in 0..n {
            kt.push((i, i, if i + 1 < n { 2.0 * k } else { k }));
            if i + 1 < n {
                kt.push((i, i + 1, -k));
                kt.push((i + 1, i, -k));
            }
            mt.push((i, i, mass));
        }
        (
            CscMatrix::from_triplets(n, n, &kt).unwrap(),
            CscMatrix::from_triplets(n, n, &mt).unwrap(),
        )
    }

    fn dir(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("drivetrain-cache-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn key_changes_with_every_input() {
        let (k, m) = chain(20, 1e6, 2.0);
        let job = |k, m, b: Vec<usize>, n| ReductionJob {
            k,
            m,
            boundary: b,
            options: CbOptions::with_modes(n),
        };
        let a = key(&job(&k, &m, vec![0, 19], 4));
        assert_eq!(a, key(&job(&k, &m, vec![0, 19], 4)));
        assert_eq!(a.len(), 64);
        let mut k2 = k.clone();
        k2.values_mut()[3] *= 1.0 + 1e-15;
        assert_ne!(a, key(&job(&k2, &m, vec![0, 19], 4)));
        let mut m2 = m.clone();
        m2.values_mut()[0] *= 1.0 + 1e-15;
        assert_ne!(a, key(&job(&k, &m2, vec![0, 19], 4)));
        assert_ne!(a, key(&job(&k, &m, vec![19, 0], 4)));
        assert_ne!(a, key(&job(&k, &m, vec![0, 19], 5)));
    }

    #[test]
    fn hit_equals_the_computed_reduction_and_bad_entries_are_rebuilt() {
        let d = dir("hit");
        let cache = ReductionCache::Dir(d.clone());
        let (k, m) = chain(30, 1e6, 2.0);
        let o = CbOptions::with_modes(5);
        let b = [0, 29];
        let mut rep = CacheReport::default();
        let first = reduce_cached(&cache, &k, &m, &b, &o, &mut rep).unwrap();
        assert_eq!((rep.hits, rep.stored), (0, 1));
        let again = reduce_cached(&cache, &k, &m, &b, &o, &mut rep).unwrap();
        assert_eq!((rep.hits, rep.stored), (1, 1));
        assert_eq!(first.kr_dense(), again.kr_dense());
        assert_eq!(first.mr_dense(), again.mr_dense());
        assert_eq!(first.normal_modes(), again.normal_modes());
        assert!(rep.problems.is_empty());
        let job = ReductionJob {
            k: &k,
            m: &m,
            boundary: b.to_vec(),
            options: o.clone(),
        };
        let path = entry(&d, &key(&job));
        // a flipped byte: the file's hash fails, the entry is rebuilt
        let mut bytes = std::fs::read(&path).unwrap();
        let mid = bytes.len() / 2;
        bytes[mid] ^= 0x40;
        std::fs::write(&path, &bytes).unwrap();
        let rebuilt = reduce_cached(&cache, &k, &m, &b, &o, &mut rep).unwrap();
        assert_eq!(rebuilt.kr_dense(), first.kr_dense());
        assert_eq!(rep.problems.len(), 1, "{:?}", rep.problems);
        assert!(rep.problems[0].contains("rebuilt"), "{:?}", rep.problems);
        assert_eq!(rep.stored, 2);
        // a sound file of another reduction under this key: stale, rebuilt
        let (k3, m3) = chain(30, 2e6, 2.0);
        let other = CraigBampton::reduce(&k3, &m3, &b, &o).unwrap();
        let meta = ComponentMeta {
            name: "0".repeat(64),
            interface_labels: Vec::new(),
        };
        cms::io::save(&other, &meta, &path).unwrap();
        let r = reduce_cached(&cache, &k, &m, &b, &o, &mut rep).unwrap();
        assert_eq!(r.kr_dense(), first.kr_dense());
        assert_eq!(rep.problems.len(), 2);
        assert!(
            rep.problems[1].contains("holds the entry of key"),
            "{:?}",
            rep.problems
        );
        // a truncated file
        let len = std::fs::metadata(&path).unwrap().len();
        std::fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .unwrap()
            .set_len(len - 9)
            .unwrap();
        reduce_cached(&cache, &k, &m, &b, &o, &mut rep).unwrap();
        assert_eq!(rep.problems.len(), 3);
        assert_eq!(rep.hits, 1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn off_writes_nothing() {
        let (k, m) = chain(10, 1e6, 2.0);
        let mut rep = CacheReport::default();
        reduce_cached(
            &ReductionCache::Off,
            &k,
            &m,
            &[0],
            &CbOptions::with_modes(2),
            &mut rep,
        )
        .unwrap();
        assert_eq!(rep, CacheReport::default());
    }
}
