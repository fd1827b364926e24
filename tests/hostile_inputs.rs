//! Hostile input: no reader may panic, abort on allocation or run without end, whatever file
//! it is given. Two parts:
//!
//! 1. **Regressions** (`tests/hostile_regressions.rs`, under the default limits): every input
//!    that once crashed or hung a reader must now be refused with an error naming it.
//! 2. **Seeded mutation fuzzing** of the shipped files: the scene files, the suites, an
//!    exported JSON scene and the OMPL.app fixture (`.cfg` and both `.dae`). Each case mutates
//!    one file (byte flips, deleted or repeated spans, numbers replaced by extreme values,
//!    deep nesting) and hands it to its reader under `catch_unwind`; any panic fails the test
//!    and prints the case's seed and the input. The case count per file is
//!    `CAGEBENCH_FUZZ_CASES` (default 120); `CAGEBENCH_FUZZ_SEED` picks another fixed seed.
//!    A crash found this way belongs in part 1.
//!
//! The readers run under tight limits ([`cagebench::limits`]) so that a mutated radius cannot
//! make one case take minutes: refusing is the behaviour under test too.

use cagebench::families::load_scene;
use cagebench::limits::{self, Limits};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn tight_limits() {
    limits::set(Limits {
        discs: 2e5,
        vertices: 2e5,
        centres: 2e6,
        cells: 1e6,
        samples: 1e5,
        cases: 1e4,
        memory: 1e9,
        coordinate: 1e12,
        work: 2e8,
    });
}

fn write(dir: &Path, name: &str, text: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// One mutation of `input`, chosen by `rng`.
fn mutate(input: &[u8], rng: &mut ChaCha8Rng) -> Vec<u8> {
    const EXTREMES: [&str; 12] = [
        "1e308",
        "-1e308",
        "1e-300",
        "0",
        "-0",
        "-1",
        "nan",
        "inf",
        "18446744073709551615",
        "9223372036854775808",
        "1e400",
        "\"x\"",
    ];
    let mut v = input.to_vec();
    let rounds = rng.random_range(1..=3);
    for _ in 0..rounds {
        if v.is_empty() {
            v.extend_from_slice(b"[");
        }
        let at = rng.random_range(0..v.len());
        match rng.random_range(0..6) {
            0 => v[at] ^= 1 << rng.random_range(0..8),
            1 => {
                let end = (at + rng.random_range(1..64)).min(v.len());
                v.drain(at..end);
            }
            2 => {
                let end = (at + rng.random_range(1..64)).min(v.len());
                let span = v[at..end].to_vec();
                v.splice(at..at, span);
            }
            3 | 4 => {
                // Replace the number token around `at` (if any) by an extreme value.
                let is_num = |b: u8| b.is_ascii_digit() || matches!(b, b'.' | b'-' | b'e' | b'+');
                let mut s = at;
                while s > 0 && is_num(v[s - 1]) {
                    s -= 1;
                }
                let mut e = at;
                while e < v.len() && is_num(v[e]) {
                    e += 1;
                }
                let x = EXTREMES[rng.random_range(0..EXTREMES.len())];
                v.splice(s..e, x.bytes());
            }
            _ => {
                // Deep nesting of whatever bracket kind the format uses.
                let (open, close): (&[u8], &[u8]) = match rng.random_range(0..3) {
                    0 => (b"[", b"]"),
                    1 => (b"{\"a\":", b"}"),
                    _ => (b"<node>", b"</node>"),
                };
                let depth = rng.random_range(100..3000);
                let mut ins = open.repeat(depth);
                ins.extend(close.repeat(depth));
                v.splice(at..at, ins);
            }
        }
    }
    v
}

fn cases() -> usize {
    std::env::var("CAGEBENCH_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(120)
}

fn seed() -> u64 {
    std::env::var("CAGEBENCH_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20261216)
}

/// Fuzzes one reader over mutations of `original`, written as `name` into `dir` (beside the
/// files it refers to). Returns how many cases ran and how many inputs the reader accepted.
fn fuzz(
    dir: &Path,
    name: &str,
    original: &[u8],
    salt: u64,
    load: &dyn Fn(&Path) -> Result<(), String>,
) -> (usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed() ^ salt);
    let n = cases();
    let mut accepted = 0;
    for k in 0..n {
        let input = mutate(original, &mut rng);
        let p = write(dir, name, &input);
        let outcome = catch_unwind(AssertUnwindSafe(|| load(&p)));
        accepted += usize::from(matches!(outcome, Ok(Ok(()))));
        if outcome.is_err() {
            let keep = std::env::temp_dir().join(format!("cagebench-fuzz-crash-{salt}-{k}-{name}"));
            let _ = std::fs::write(&keep, &input);
            panic!(
                "{name}: case {k} (seed {}, salt {salt}) panicked; input kept in {}",
                seed(),
                keep.display()
            );
        }
    }
    (n, accepted)
}

#[test]
fn seeded_mutations_of_the_shipped_files_never_panic() {
    tight_limits();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene_load = |p: &Path| {
        load_scene(&p.display().to_string())
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    // (cases, accepted) over all readers.
    let mut total = (0, 0);
    let add = |t: &mut (usize, usize), (n, ok): (usize, usize)| {
        t.0 += n;
        t.1 += ok;
    };
    let mut salt = 0u64;
    let mut files: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    for f in &files {
        salt += 1;
        let text = std::fs::read(f).unwrap();
        add(&mut total, fuzz(d, "scene.toml", &text, salt, &scene_load));
    }
    // Suites: parsed, checked and expanded (cases listed), never run.
    let mut suites: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("scenarios/suites"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    suites.sort();
    let registry = cagebench::harness::Registry::standard();
    let suite_load = |p: &Path| {
        cagebench::harness::run::list_cases(p, None, &registry)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    for f in &suites {
        salt += 1;
        let text = std::fs::read(f).unwrap();
        add(&mut total, fuzz(d, "suite.toml", &text, salt, &suite_load));
    }
    // An exported JSON scene.
    let json = cagebench::interop::export::export_json(&load_scene("paper:R=15").unwrap()).unwrap();
    salt += 1;
    add(
        &mut total,
        fuzz(d, "scene.json", json.as_bytes(), salt, &scene_load),
    );
    // The OMPL.app fixture: the .cfg, then each .dae beside an intact .cfg.
    let fx = Path::new(ROOT).join("tests/fixtures/ompl");
    for f in [
        "planar.cfg",
        "planar_robot.dae",
        "planar_world.dae",
        "planar.path",
    ] {
        std::fs::copy(fx.join(f), d.join(f)).unwrap();
    }
    let cfg_load = |_: &Path| scene_load(&d.join("planar.cfg"));
    for f in ["planar.cfg", "planar_robot.dae", "planar_world.dae"] {
        salt += 1;
        let text = std::fs::read(fx.join(f)).unwrap();
        add(&mut total, fuzz(d, f, &text, salt, &cfg_load));
        std::fs::copy(fx.join(f), d.join(f)).unwrap();
    }
    eprintln!(
        "fuzz: {} mutated inputs, {} accepted, the rest refused; no panic",
        total.0, total.1
    );
    assert!(total.0 >= 1000, "{total:?}");
    // Mutations that keep a file valid must occur, or the readers were never reached.
    assert!(total.1 >= 50, "{total:?}");
}
