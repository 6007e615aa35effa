//! The binary OpenFAST reader against an independent reader (weio), for
//! every channel of NREL's certification files Test23.outb and Test24.outb
//! and of the small files written by flexdrive's own writer; reference data
//! from `validation/tools/openfast_reference.py` (format in its docstring).
//!
//! Tolerances. Both readers decode `(code − offset) / scale` in float64 from
//! the same float32 fields, so they agree exactly (measured: 0 for every
//! value of every file). A wrong layout or scaling is off by at least one
//! int16 code (the file's resolution `1/scale`, 1/65535 of the channel's
//! range), so every check uses a tolerance far below one code:
//! * extremes and end values (17 digits): 10⁻⁶ code (exact for time and
//!   float64 channels);
//! * samples written with 9 digits: their printing error 5·10⁻⁹·|x|, which
//!   the test asserts to be below 0.1 code for every varying channel (the
//!   tightest is RtArea of Test24, 12 400 m² with a 91 m² range: 0.04 code);
//! * full-length sums `Σ(x − min)`, `Σ(x − min)²`, `Σ k(x − min)/n`:
//!   5·10⁻¹³ relative (numpy's pairwise against our sequential summation
//!   differ by at most about n·ε ≈ 5·10⁻¹³; measured 7·10⁻¹⁴); the test asserts
//!   that this is below 10⁻² code for the first sum, so one sample off by
//!   a hundredth of a code anywhere in any channel fails.

use std::collections::HashMap;
use std::path::PathBuf;

use platform::{FileId, OpenFastOutput, OutputFormat};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/openfast")
        .join(name)
}

struct ChanRef {
    name: String,
    unit: String,
    /// min, max, first, last, s1, s2, sk
    stats: [f64; 7],
}

#[derive(Default)]
struct Reference {
    header: HashMap<String, String>,
    chans: Vec<ChanRef>,
    values: HashMap<String, Vec<f64>>,
    stride: usize,
    subsets: HashMap<String, Vec<f64>>,
}

fn nums(cells: &[&str]) -> Vec<f64> {
    cells.iter().map(|s| s.parse::<f64>().unwrap()).collect()
}

fn reference(name: &str) -> Reference {
    let text = std::fs::read_to_string(data(name)).unwrap();
    let mut r = Reference::default();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let cells: Vec<&str> = line.split('\t').collect();
        match cells[0] {
            "chan" => r.chans.push(ChanRef {
                name: cells[2].into(),
                unit: cells[3].into(),
                stats: nums(&cells[4..11]).try_into().unwrap(),
            }),
            "values" => {
                r.values.insert(cells[1].into(), nums(&cells[2..]));
            }
            "subset" => {
                r.subsets.insert(cells[1].into(), nums(&cells[2..]));
            }
            "stride" => r.stride = cells[1].parse().unwrap(),
            key => {
                r.header.insert(key.into(), cells[1..].join("\t"));
            }
        }
    }
    r
}

/// Our full-length statistics, as the script computes them.
fn stats(x: &[f64]) -> [f64; 7] {
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let n = x.len() as f64;
    let (mut s1, mut s2, mut sk) = (0.0, 0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let d = v - min;
        s1 += d;
        s2 += d * d;
        sk += k as f64 * d;
    }
    [min, max, x[0], x[x.len() - 1], s1, s2, sk / n]
}

/// Largest absolute and relative sample difference seen, for the report.
#[derive(Default, Debug)]
struct Worst {
    /// samples: absolute, relative, in int16 codes
    abs: f64,
    rel: f64,
    codes: f64,
    /// extremes and end values (17 digits): absolute
    ends: f64,
    /// full-length sums: relative
    sums: f64,
}

impl Worst {
    fn see(&mut self, ours: f64, theirs: f64, code: Option<f64>) {
        let d = (ours - theirs).abs();
        self.abs = self.abs.max(d);
        if theirs != 0.0 {
            self.rel = self.rel.max(d / theirs.abs());
        }
        if let Some(c) = code {
            self.codes = self.codes.max(d / c);
        }
    }
}

/// Compare one file with its reference; returns the worst sample difference.
fn compare(file: &str, digits_exact: bool) -> Worst {
    let ours = OpenFastOutput::read(data(file)).unwrap();
    let r = reference(&file.replace(".outb", ".reference.txt"));
    assert_eq!(r.header["file"], file);
    let id: i16 = r.header["file_id"].parse().unwrap();
    assert_eq!(
        ours.format(),
        OutputFormat::Binary(FileId::from_code(id).unwrap())
    );
    assert_eq!(
        r.header["channels"].parse::<usize>().unwrap(),
        ours.channels().len()
    );
    assert_eq!(r.header["samples"].parse::<usize>().unwrap(), ours.len());
    assert_eq!(r.header["description"], ours.description());
    assert_eq!(r.chans.len(), ours.channels().len());
    let mut worst = Worst::default();
    for (c, cr) in r.chans.iter().enumerate() {
        assert_eq!(cr.name, ours.channels()[c], "{file} channel {c}");
        assert_eq!(cr.unit, ours.units()[c], "{file} channel {c}");
        let x = &ours.columns()[c];
        // one code of a varying int16 channel; None for time, float64 and
        // constant channels (a constant's precision is its stored offset's)
        let code = match (c, ours.scales()) {
            (0, _) | (_, None) => None,
            _ if cr.stats[0] == cr.stats[1] => None,
            (_, Some(s)) => Some(s[c - 1].resolution()),
        };
        check_stats(file, &cr.name, &stats(x), &cr.stats, code, &mut worst);
        if let Some(v) = r.values.get(&cr.name) {
            check_samples(
                file,
                &cr.name,
                x.iter().copied(),
                v,
                code,
                digits_exact,
                &mut worst,
            );
        }
        if let Some(v) = r.subsets.get(&cr.name) {
            let every = x.iter().copied().step_by(r.stride);
            check_samples(file, &cr.name, every, v, code, digits_exact, &mut worst);
        }
        assert!(
            r.values.contains_key(&cr.name) || r.subsets.contains_key(&cr.name),
            "{file}: no samples of {}",
            cr.name
        );
    }
    worst
}

fn check_stats(
    file: &str,
    name: &str,
    ours: &[f64; 7],
    theirs: &[f64; 7],
    code: Option<f64>,
    worst: &mut Worst,
) {
    for i in 0..4 {
        let tol = code.map_or(0.0, |c| 1e-6 * c);
        let d = (ours[i] - theirs[i]).abs();
        worst.ends = worst.ends.max(d);
        assert!(
            d <= tol,
            "{file} {name} stat {i}: {} vs {} ({d} > {tol})",
            ours[i],
            theirs[i]
        );
    }
    for i in 4..7 {
        let tol = 5e-13 * theirs[i].abs();
        let d = (ours[i] - theirs[i]).abs();
        if theirs[i] != 0.0 {
            worst.sums = worst.sums.max(d / theirs[i].abs());
        }
        assert!(
            d <= tol,
            "{file} {name} sum {i}: {} vs {} ({d} > {tol})",
            ours[i],
            theirs[i]
        );
    }
    // one sample off by 1e-2 code changes Σ(x − min) by 1e-2 code: detected
    if let Some(code) = code {
        assert!(
            5e-13 * theirs[4].abs() < 1e-2 * code,
            "{file} {name}: sum check too coarse"
        );
    }
}

fn check_samples(
    file: &str,
    name: &str,
    ours: impl Iterator<Item = f64>,
    theirs: &[f64],
    code: Option<f64>,
    exact: bool,
    worst: &mut Worst,
) {
    let mut n = 0;
    for (k, (a, b)) in ours.zip(theirs).enumerate() {
        let tol = if exact { 0.0 } else { 5e-9 * b.abs() };
        let fine = code.is_none_or(|c| tol < 0.1 * c);
        assert!(exact || fine, "{file} {name}: 9 digits too coarse");
        assert!(
            (a - b).abs() <= tol,
            "{file} {name} sample {k}: {a} vs weio {b} (tolerance {tol})"
        );
        worst.see(a, *b, code);
        n += 1;
    }
    assert_eq!(n, theirs.len(), "{file} {name}: sample counts");
}

#[test]
fn nrel_certification_files_match_weio_for_every_channel() {
    for file in ["Test23.outb", "Test24.outb"] {
        let w = compare(file, false);
        eprintln!("{file}: largest difference from weio: {w:?}");
    }
}

#[test]
fn files_written_by_flexdrive_read_back_by_weio() {
    for file in [
        "flexdrive_f64.outb",
        "flexdrive_i16.outb",
        "flexdrive_i16_long.outb",
        // a whole `drivetrain simulate --format outb` result (105 channels)
        "flexdrive_simulate.outb",
    ] {
        let w = compare(file, true);
        eprintln!("{file}: largest difference from weio: {w:?}");
    }
    // weio's reading of our int16 files against the exact float64 originals,
    // within the derived int16 round-trip bound of each channel
    let exact = reference("flexdrive_f64.reference.txt");
    for file in ["flexdrive_i16", "flexdrive_i16_long"] {
        let packed = reference(&format!("{file}.reference.txt"));
        let ours = OpenFastOutput::read(data(&format!("{file}.outb"))).unwrap();
        let scales = ours.scales().unwrap();
        for (c, (e, p)) in exact.chans.iter().zip(&packed.chans).enumerate().skip(1) {
            let bound = scales[c - 1].round_trip_bound();
            let (ve, vp) = (&exact.values[&e.name], &packed.values[&p.name]);
            let err = ve
                .iter()
                .zip(vp)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "{file} {}: int16 round trip {err:e} (bound {bound:e})",
                p.name
            );
            assert!(err <= bound, "{file} {}: {err} > {bound}", p.name);
        }
    }
}

#[test]
fn committed_flexdrive_files_are_what_the_writer_writes_now() {
    // the files written by the example must still be what the writer gives
    // for the data the float64 file holds (a writer change shows here)
    let f64_file = OpenFastOutput::read(data("flexdrive_f64.outb")).unwrap();
    let bytes = std::fs::read(data("flexdrive_f64.outb")).unwrap();
    assert_eq!(
        f64_file.to_outb(platform::OutbEncoding::Float64).unwrap(),
        bytes
    );
    let i16_bytes = std::fs::read(data("flexdrive_i16.outb")).unwrap();
    assert_eq!(
        f64_file.to_outb(platform::OutbEncoding::Int16).unwrap(),
        i16_bytes
    );
}

#[test]
fn file_id_1_with_int32_time_codes_matches_weio() {
    // packed by the reference script as OpenFAST's WrBinFAST does (neither
    // writer writes FileID 1); non-uniform time
    let w = compare("fileid1_handmade.outb", true);
    eprintln!("fileid1_handmade.outb: largest difference from weio: {w:?}");
    let o = OpenFastOutput::read(data("fileid1_handmade.outb")).unwrap();
    let t = o.times();
    let (d0, d1) = (t[1] - t[0], t[2] - t[1]);
    assert!(
        (d1 - d0).abs() > 1e-4,
        "time steps {d0} and {d1} should differ"
    );
}
