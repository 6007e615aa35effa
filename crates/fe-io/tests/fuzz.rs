//! The parser never panics: random bytes, random keyword soup, and
//! mutations (delete, duplicate, flip, insert, truncate) of valid files must
//! give `Ok` or `Err`, and every `Err` prints as one `file:line: ...` line.

use proptest::prelude::*;

const SAMPLES: [&str; 3] = [
    include_str!("data/frame.inp"),
    include_str!("data/plate_s8r.inp"),
    include_str!("data/mixed.inp"),
];

fn check(bytes: &[u8]) {
    match fe_io::parse_inp_bytes(bytes, "fuzz.inp") {
        Ok(r) => {
            // What was read can be written and read back.
            if let Ok(text) = fe_io::inp_string(&r.mesh) {
                let back = fe_io::parse_inp(&text, "again.inp");
                assert!(
                    back.is_ok(),
                    "re-read failed: {:?}",
                    back.err().map(|e| e.to_string())
                );
            }
            let _ = fe_io::vtu_string(&r.mesh, &[]);
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.contains('\n'), "multi-line error: {msg:?}");
            assert!(
                msg.starts_with("fuzz.inp:"),
                "error without location: {msg:?}"
            );
        }
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize, usize),
    Duplicate(usize, usize),
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let tokens = prop::sample::select(vec![
        &b","[..],
        b"\n",
        b"*",
        b"**",
        b"=",
        b"nan",
        b"-1",
        b"0",
        b"1e999",
        b"*NODE\n",
        b"*ELEMENT, TYPE=S8R\n",
        b"GENERATE",
        b"\r",
        b"\x00",
        b"\xff",
        b" ",
        b"99999999999999999999",
        b"*INCLUDE, INPUT=x\n",
        b"*STEP\n",
        b"*END STEP\n",
        b"ENCASTRE",
    ]);
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (any::<usize>(), 1usize..80).prop_map(|(a, n)| Mutation::Duplicate(a, n)),
        (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Mutation::Flip(a, b)),
        (any::<usize>(), tokens).prop_map(|(a, t)| Mutation::Insert(a, t.to_vec())),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(mut v: Vec<u8>, muts: &[Mutation]) -> Vec<u8> {
    for m in muts {
        let len = v.len().max(1);
        match m {
            Mutation::Delete(a, n) => {
                let a = a % len;
                let b = (a + n).min(v.len());
                if a < b {
                    v.drain(a..b);
                }
            }
            Mutation::Duplicate(a, n) => {
                let a = a % len;
                let b = (a + n).min(v.len());
                if a < b {
                    let chunk = v[a..b].to_vec();
                    v.splice(b..b, chunk);
                }
            }
            Mutation::Flip(a, b) => {
                if !v.is_empty() {
                    let a = a % v.len();
                    v[a] ^= b;
                }
            }
            Mutation::Insert(a, t) => {
                let a = a % (v.len() + 1);
                v.splice(a..a, t.iter().copied());
            }
            Mutation::Truncate(a) => v.truncate(a % len),
        }
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&bytes);
    }

    #[test]
    fn random_keyword_soup_never_panics(lines in prop::collection::vec(
        prop::sample::select(vec![
            "*NODE", "*NODE, NSET=A", "1, 0, 0, 0", "2, 1, 0, 0", "3, 1, 1, 0", "2, 2", "1, 1, 2",
            "*ELEMENT, TYPE=B31, ELSET=E", "*ELEMENT, TYPE=S8", "*ELEMENT, TYPE=B32, ELSET=E",
            "1, 2, 3,", "*NSET, NSET=A, GENERATE", "1, 3, 1", "*ELSET, ELSET=E", "E", "A",
            "*MATERIAL, NAME=M", "*ELASTIC", "1e9, 0.3", "*DENSITY", "1000", "*BEAM SECTION, ELSET=E, MATERIAL=M, SECTION=CIRC",
            "*BEAM SECTION, ELSET=E, MATERIAL=M, SECTION=PIPE", "0.1, 0.01", "0.1", "0, 0, 1",
            "*SHELL SECTION, ELSET=E, MATERIAL=M", "*BOUNDARY", "A, 1, 6", "1, ENCASTRE",
            "*STEP", "*FREQUENCY", "5", "*STATIC", "*END STEP", "** c", "", "*HEADING", "*BEAM GENERAL SECTION, ELSET=E, MATERIAL=M,",
            "KY=1", "1, 1, 0, 1, 1",
        ]),
        0..40,
    )) {
        check(lines.join("\n").as_bytes());
    }

    #[test]
    fn mutated_samples_never_panic(
        which in 0usize..3,
        muts in prop::collection::vec(mutation(), 1..6),
    ) {
        let v = apply(SAMPLES[which].as_bytes().to_vec(), &muts);
        check(&v);
    }
}

/// Exhaustive single edits of the mixed sample: every truncation point,
/// every one-byte deletion and every one-byte duplication. Some edits keep
/// the file valid (e.g. deleting a blank), most do not: both outcomes must
/// occur, and none may panic.
#[test]
fn every_truncation_deletion_and_duplication() {
    let src = SAMPLES[2].as_bytes();
    let (mut oks, mut errs) = (0, 0);
    for i in 0..=src.len() {
        let variants = [
            src[..i].to_vec(),
            [&src[..i], &src[(i + 1).min(src.len())..]].concat(),
            [&src[..i], &src[i.saturating_sub(1)..]].concat(),
        ];
        for v in variants {
            match fe_io::parse_inp_bytes(&v, "fuzz.inp") {
                Ok(_) => oks += 1,
                Err(e) => {
                    errs += 1;
                    let m = e.to_string();
                    assert!(m.starts_with("fuzz.inp:") && !m.contains('\n'), "{m:?}");
                }
            }
            check(&v);
        }
    }
    assert!(oks > 100 && errs > 100, "ok {oks}, err {errs}");
}
