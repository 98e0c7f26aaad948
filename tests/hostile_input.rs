//! Every reader against hostile bytes (issue 25): random bytes, and valid files that are
//! truncated, spliced and mutated (numbers swapped for NaN, huge, negative or empty values,
//! lines duplicated or dropped, bytes flipped). A reader must return, within a time limit,
//! either a value or an error that names the file; never panic, never hang, never abort on an
//! allocation sized by a field it did not check.
//!
//! Readers: the spec TOML; a `turbine.toml` with its CSV tables (blade, airfoils, tower,
//! blade structure); the OpenFAST import (`.fst`, ElastoDyn and its tower and blade files,
//! AeroDyn and its blade file, airfoil files, ServoDyn, InflowWind); TurbSim `.bts`; and the
//! time-series readers (`.out`, `.outb`, CSV). DISCON.IN is not read by gale (it is handed to
//! the controller library as it is), so it has no reader here.
//!
//! The number of cases per reader is in [`CASES`]; `PROPTEST_CASES` overrides it. The inputs
//! come from a fixed seed ([`SEED`]), so every run tries the same ones; `PROPTEST_RNG_SEED`
//! picks others (sessions ran several thousand per reader that way while fixing). Inputs
//! that once broke a reader are kept in `tests/corpus/` and run by `corpus_inputs_are_refused`.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Cases per reader (-) where `PROPTEST_CASES` is not set.
const CASES: u32 = 500;
/// The seed of the inputs where `PROPTEST_RNG_SEED` is not set (-).
const SEED: u64 = 20_261_218;
/// Longest a reader may take on one input (s).
const LIMIT_S: u64 = 20;

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CASES);
    let base = ProptestConfig::default();
    ProptestConfig {
        cases,
        // Failures found are kept in tests/corpus/ by hand, not in proptest's own files.
        failure_persistence: None,
        // The same inputs on every run, so that CI passes or fails reproducibly;
        // `PROPTEST_RNG_SEED=N` explores others.
        rng_seed: match base.rng_seed {
            RngSeed::Random => RngSeed::Fixed(SEED),
            fixed => fixed,
        },
        ..base
    }
}

/// Runs `f` on its own thread; `Err` where it panics or takes longer than [`LIMIT_S`].
fn within<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> Result<T, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(Duration::from_secs(LIMIT_S)) {
        Ok(v) => Ok(v),
        Err(mpsc::RecvTimeoutError::Timeout) => Err(format!("no answer within {LIMIT_S} s")),
        Err(mpsc::RecvTimeoutError::Disconnected) => Err("the reader panicked".into()),
    }
}

/// One change to a file's bytes.
#[derive(Clone, Debug)]
enum Mutation {
    /// Replace everything by these bytes.
    Random(Vec<u8>),
    /// Keep this fraction of the file.
    Truncate(f64),
    /// Copy `len` bytes from fraction `from` to fraction `to`.
    Splice { from: f64, len: usize, to: f64 },
    /// Replace the numeric token `which` (mod their count) by `with`.
    Number { which: usize, with: &'static str },
    /// Duplicate the line at this fraction.
    DuplicateLine(f64),
    /// Drop the line at this fraction.
    DropLine(f64),
    /// Set the byte at this fraction.
    Flip { at: f64, byte: u8 },
}

const NUMBERS: [&str; 14] = [
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e999",
    "-1",
    "0",
    "-0",
    "",
    "99999999999999999999",
    "4294967297",
    "\"",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => proptest::collection::vec(any::<u8>(), 0..512).prop_map(Mutation::Random),
        2 => (0.0..1.0f64).prop_map(Mutation::Truncate),
        2 => (0.0..1.0f64, 1..400usize, 0.0..1.0f64)
            .prop_map(|(from, len, to)| Mutation::Splice { from, len, to }),
        6 => (any::<usize>(), proptest::sample::select(&NUMBERS[..]))
            .prop_map(|(which, with)| Mutation::Number { which, with }),
        2 => (0.0..1.0f64).prop_map(Mutation::DuplicateLine),
        2 => (0.0..1.0f64).prop_map(Mutation::DropLine),
        1 => (0.0..1.0f64, any::<u8>()).prop_map(|(at, byte)| Mutation::Flip { at, byte }),
    ]
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    proptest::collection::vec(mutation(), 1..4)
}

fn at(len: usize, f: f64) -> usize {
    ((len as f64 * f) as usize).min(len)
}

/// Byte ranges of the numeric tokens of `b`.
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let num = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'+' | b'-');
    let mut v = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if num(b[i]) && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let j = (i..b.len()).find(|&j| !num(b[j])).unwrap_or(b.len());
            if b[i..j].iter().any(u8::is_ascii_digit) {
                v.push((i, j));
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    v
}

fn line_bounds(b: &[u8], pos: usize) -> (usize, usize) {
    let s = b[..pos]
        .iter()
        .rposition(|&c| c == b'\n')
        .map_or(0, |i| i + 1);
    let e = b[pos..]
        .iter()
        .position(|&c| c == b'\n')
        .map_or(b.len(), |i| pos + i + 1);
    (s, e)
}

fn apply(original: &[u8], ms: &[Mutation]) -> Vec<u8> {
    let mut b = original.to_vec();
    for m in ms {
        match m {
            Mutation::Random(r) => b = r.clone(),
            Mutation::Truncate(f) => b.truncate(at(b.len(), *f)),
            Mutation::Splice { from, len, to } => {
                let s = at(b.len(), *from);
                let e = (s + len).min(b.len());
                let chunk = b[s..e].to_vec();
                let t = at(b.len(), *to);
                b.splice(t..t, chunk);
            }
            Mutation::Number { which, with } => {
                let n = numbers(&b);
                if !n.is_empty() {
                    let (s, e) = n[which % n.len()];
                    b.splice(s..e, with.bytes());
                }
            }
            Mutation::DuplicateLine(f) if !b.is_empty() => {
                let (s, e) = line_bounds(&b, at(b.len() - 1, *f));
                let line = b[s..e].to_vec();
                b.splice(e..e, line);
            }
            Mutation::DropLine(f) if !b.is_empty() => {
                let (s, e) = line_bounds(&b, at(b.len() - 1, *f));
                b.drain(s..e);
            }
            Mutation::Flip { at: f, byte } if !b.is_empty() => {
                let i = at(b.len() - 1, *f);
                b[i] = *byte;
            }
            _ => {}
        }
    }
    b
}

/// A reader's verdict on one input: fine if it returned, or returned an error naming
/// `file`; a failure message otherwise.
fn judge(result: Result<Result<(), String>, String>, file: &str) -> Result<(), String> {
    match result {
        Err(e) => Err(e),
        Ok(Ok(())) => Ok(()),
        Ok(Err(msg)) if msg.contains(file) => Ok(()),
        Ok(Err(msg)) => Err(format!("the error does not name {file}: {msg}")),
    }
}

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let t = to.join(e.file_name());
        if e.path().is_dir() {
            copy_tree(&e.path(), &t);
        } else {
            std::fs::copy(e.path(), t).unwrap();
        }
    }
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        if e.path().is_dir() {
            v.extend(files(&e.path()));
        } else if !e.file_name().to_string_lossy().ends_with(".md") {
            v.push(e.path());
        }
    }
    v.sort();
    v
}

/// A model folder copied once, whose files are mutated one at a time and restored.
struct Deck {
    _dir: tempfile::TempDir,
    root: PathBuf,
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Deck {
    fn new(from: &Path) -> Deck {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("deck");
        copy_tree(from, &root);
        let files = files(&root)
            .into_iter()
            .map(|p| {
                let b = std::fs::read(&p).unwrap();
                (p, b)
            })
            .collect();
        Deck {
            _dir: dir,
            root,
            files,
        }
    }

    /// Writes `ms` applied to file `k` (mod the count), runs `read`, restores the file.
    fn check(
        &self,
        k: usize,
        ms: &[Mutation],
        read: impl FnOnce(PathBuf) -> Result<(), String> + Send + 'static,
    ) -> Result<(), String> {
        let (path, original) = &self.files[k % self.files.len()];
        std::fs::write(path, apply(original, ms)).unwrap();
        let root = self.root.clone();
        let verdict = within(move || read(root));
        std::fs::write(path, original).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        judge(verdict, &name).map_err(|e| format!("{}: {e}", path.display()))
    }
}

fn spec_text() -> &'static str {
    "name = \"hostile\"\nturbine = \"nrel5mw\"\nwind_speeds = \"4:24:2\"\nseeds = 2\nsweep_seed = 7\nduration_s = 600.0\ntransient_s = 60.0\ndt_s = 0.0125\ncontroller_dt_s = 0.0125\ndecimation = 4\nwind_class = \"I\"\nturbulence_class = \"B\"\nlifetime_years = 20.0\ntimeseries = [\"ws12.00_s0\"]\ntimeseries_format = [\"csv\", \"outb\"]\n[turbulence]\ngrid = 15\nsize_m = 145.0\ndt_s = 0.05\nshear_exponent = 0.2\n[initial]\nrotor_speed_rpm = 9.0\npitch_deg = 0.0\n[wohler]\nRootMyc1 = 10.0\n[model]\ntower = \"modal\"\ntower_modes = 4\nblade_modes = 2\n"
}

fn small_bts() -> Vec<u8> {
    let (ny, nz, nt, n_tower) = (4, 3, 6, 2);
    gale::wind::bts::Bts {
        id: 7,
        nz,
        ny,
        n_tower,
        nt,
        dz: 10.0,
        dy: 10.0,
        dt: 0.05,
        u_hub: 11.4,
        z_hub: 90.0,
        z_bottom: 75.0,
        slope: [1000.0, 1000.0, 1000.0],
        offset: [-11000.0, 0.0, 0.0],
        description: "hostile-input test field".into(),
        grid: (0..nt * nz * ny * 3)
            .map(|i| (i * 37 % 2000) as i16)
            .collect(),
        tower: (0..nt * n_tower * 3)
            .map(|i| (i * 11 % 2000) as i16)
            .collect(),
    }
    .to_bytes()
}

fn small_series() -> (Vec<f64>, Vec<Vec<f64>>) {
    let time: Vec<f64> = (0..40).map(|k| k as f64 * 0.05).collect();
    let rows = time
        .iter()
        .map(|t| {
            (0..gale::model::channels::CHANNELS.len())
                .map(|c| (t * c as f64).sin() * 1e3)
                .collect()
        })
        .collect();
    (time, rows)
}

fn series_bytes(format: gale::ensemble::spec::TimeseriesFormat) -> Vec<u8> {
    let (time, rows) = small_series();
    gale::ensemble::sweep::timeseries_bytes(format, "hostile-input test", &time, &rows).unwrap()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn spec_toml(ms in mutations()) {
        let text = apply(spec_text().as_bytes(), &ms);
        let v = within(move || {
            let text = String::from_utf8_lossy(&text).into_owned();
            gale::ensemble::Spec::parse(&text, "hostile.toml")
                .and_then(|s| s.wind_speed_list("hostile.toml").map(|_| ()))
                .map_err(|e| e.to_string())
        });
        judge(v, "hostile.toml").map_err(TestCaseError::fail)?;
    }

    #[test]
    fn bts(ms in mutations()) {
        let bytes = apply(&small_bts(), &ms);
        let v = within(move || {
            gale::wind::bts::Bts::parse("field.bts", &bytes).map(|_| ()).map_err(|e| e.to_string())
        });
        judge(v, "field.bts").map_err(TestCaseError::fail)?;
    }

    #[test]
    fn openfast_out(ms in mutations()) {
        let bytes = apply(&series_bytes(gale::ensemble::spec::TimeseriesFormat::Out), &ms);
        let v = within(move || {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            gale::io::timeseries::parse_out("case.out", &text).map(|_| ()).map_err(|e| e.to_string())
        });
        judge(v, "case.out").map_err(TestCaseError::fail)?;
    }

    #[test]
    fn openfast_outb(ms in mutations()) {
        let bytes = apply(&series_bytes(gale::ensemble::spec::TimeseriesFormat::Outb), &ms);
        let v = within(move || {
            gale::io::timeseries::parse_outb("case.outb", &bytes).map(|_| ()).map_err(|e| e.to_string())
        });
        judge(v, "case.outb").map_err(TestCaseError::fail)?;
    }

    #[test]
    fn timeseries_csv(ms in mutations()) {
        let bytes = apply(&series_bytes(gale::ensemble::spec::TimeseriesFormat::Csv), &ms);
        let v = within(move || {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            gale::io::timeseries::parse_csv("case.csv", &text).map(|_| ()).map_err(|e| e.to_string())
        });
        judge(v, "case.csv").map_err(TestCaseError::fail)?;
    }
}

fn turbine_deck() -> &'static Deck {
    static D: std::sync::OnceLock<Deck> = std::sync::OnceLock::new();
    D.get_or_init(|| Deck::new(&manifest().join("ensembles/turbines/nrel5mw")))
}

fn nrel2p8_deck() -> &'static Deck {
    static D: std::sync::OnceLock<Deck> = std::sync::OnceLock::new();
    D.get_or_init(|| Deck::new(&manifest().join("ensembles/turbines/nrel2p8")))
}

fn openfast_deck() -> &'static Deck {
    static D: std::sync::OnceLock<Deck> = std::sync::OnceLock::new();
    D.get_or_init(|| Deck::new(&manifest().join("tests/data/openfast/r-test-5mw")))
}

/// One deck at a time: they are mutated in place.
static DECK_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn load_turbine(root: PathBuf) -> Result<(), String> {
    gale::turbine::Turbine::load(&root.join("turbine.toml").display().to_string())
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn import_fst(root: PathBuf) -> Result<(), String> {
    let fst = root.join("5MW_Land_DLL_WTurb/5MW_Land_DLL_WTurb.fst");
    let opts = gale::turbine::openfast::ImportOptions::default();
    let imp = gale::turbine::openfast::import(&fst, &opts).map_err(|e| e.to_string())?;
    imp.turbine(&fst).map(|_| ()).map_err(|e| e.to_string())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn turbine_toml_and_tables(k in any::<usize>(), ms in mutations()) {
        let _g = DECK_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        turbine_deck().check(k, &ms, load_turbine).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn elastodyn_tables(k in any::<usize>(), ms in mutations()) {
        let _g = DECK_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        nrel2p8_deck().check(k, &ms, load_turbine).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn openfast_model(k in any::<usize>(), ms in mutations()) {
        let _g = DECK_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        openfast_deck().check(k, &ms, import_fst).map_err(TestCaseError::fail)?;
    }
}

/// Which model folder a found input mutates.
#[derive(Clone, Copy, Debug)]
enum DeckKind {
    /// `ensembles/turbines/nrel5mw` through `Turbine::load`.
    Turbine,
    /// `ensembles/turbines/nrel2p8` (ElastoDyn tables) through `Turbine::load`.
    Nrel2p8,
    /// The r-test 5-MW deck through the OpenFAST import.
    OpenFast,
}

/// Inputs the property tests found with random seeds while issue 25's fixes were made, as
/// proptest reported them (the file index `k` and the mutations), replayed on every run. Each
/// once panicked or gave an error that did not name the file to fix.
fn found_inputs() -> Vec<(DeckKind, usize, Vec<Mutation>)> {
    use DeckKind::*;
    use Mutation::*;
    let n = |which: usize, with: &'static str| Number { which, with };
    vec![
        (OpenFast, 101770775465, vec![Random(vec![])]),
        (Nrel2p8, 17371578322039633416, vec![Truncate(0.0)]),
        (
            OpenFast,
            9347549432203371506,
            vec![n(3798172874606049558, "-1")],
        ),
        (Turbine, 16873090994685200360, vec![Truncate(0.0)]),
        (
            Nrel2p8,
            15495629072151003700,
            vec![Truncate(0.3299300252484226)],
        ),
        (
            OpenFast,
            5636533156610460316,
            vec![n(2608379437798891907, "NaN")],
        ),
        (
            Turbine,
            13313951164841161700,
            vec![DuplicateLine(0.5057893391572901)],
        ),
        (
            OpenFast,
            6081978667956342508,
            vec![n(5775782452023611400, "1e308")],
        ),
        (
            Nrel2p8,
            13350751808080919224,
            vec![DropLine(0.7994350646033203)],
        ),
        (
            OpenFast,
            14079690411789157408,
            vec![n(12077174047179438771, "99999999999999999999")],
        ),
        (
            OpenFast,
            3518953873751988124,
            vec![DuplicateLine(0.5966903187303092)],
        ),
        (
            OpenFast,
            16450445199338190205,
            vec![n(1435285103292661225, "1e308")],
        ),
        (
            OpenFast,
            17414830983324709405,
            vec![n(14930976318511441956, "1e308")],
        ),
        (
            OpenFast,
            4617442677836208521,
            vec![n(395126839119708307, "1e308")],
        ),
        (
            OpenFast,
            12846756793806028910,
            vec![DropLine(0.9121042699418426), n(6373469060164050145, "NaN")],
        ),
        (
            Turbine,
            3617276327970835451,
            vec![n(9461174702463121718, "1e308")],
        ),
        (
            OpenFast,
            3305027471456032157,
            vec![
                Truncate(0.9230358620367287),
                n(7680118718018834945, "99999999999999999999"),
            ],
        ),
    ]
}

#[test]
fn found_inputs_are_refused() {
    let _g = DECK_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    let mut failures = Vec::new();
    let found = found_inputs();
    for (kind, k, ms) in &found {
        let verdict = match kind {
            DeckKind::Turbine => turbine_deck().check(*k, ms, load_turbine),
            DeckKind::Nrel2p8 => nrel2p8_deck().check(*k, ms, load_turbine),
            DeckKind::OpenFast => openfast_deck().check(*k, ms, import_fst),
        };
        if let Err(e) = verdict {
            failures.push(format!("{kind:?} k = {k}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!("{} found inputs replayed", found.len());
}

/// The inputs in `tests/corpus/<reader>/`, each found once to break a reader or written to
/// probe one, must be refused with an error that names the file, without a panic.
#[test]
fn corpus_inputs_are_refused() {
    let corpus = manifest().join("tests/corpus");
    let mut n = 0;
    for reader in std::fs::read_dir(&corpus).unwrap().flatten() {
        if !reader.path().is_dir() {
            continue;
        }
        for f in std::fs::read_dir(reader.path()).unwrap().flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            if name.ends_with(".md") {
                continue;
            }
            let bytes = std::fs::read(f.path()).unwrap();
            let kind = reader.file_name().to_string_lossy().into_owned();
            let origin = name.clone();
            let v = within(move || -> Result<(), String> {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                match kind.as_str() {
                    "spec" => gale::ensemble::Spec::parse(&text, &origin)
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    "bts" => gale::wind::bts::Bts::parse(&origin, &bytes)
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    "out" => gale::io::timeseries::parse_out(&origin, &text)
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    "outb" => gale::io::timeseries::parse_outb(&origin, &bytes)
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    "csv" => gale::io::timeseries::parse_csv(&origin, &text)
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    other => panic!("tests/corpus/{other}: no reader of that name"),
                }
            });
            match v {
                Ok(Err(msg)) => assert!(
                    msg.contains(&name),
                    "{name}: the error does not name the file: {msg}"
                ),
                Ok(Ok(())) => panic!("{}: read without an error", f.path().display()),
                Err(e) => panic!("{}: {e}", f.path().display()),
            }
            n += 1;
        }
    }
    assert!(n > 0, "the corpus is empty");
    eprintln!("{n} corpus inputs refused");
}
