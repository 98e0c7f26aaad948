//! Peak memory of a run does not grow with the simulated duration: load channels stream into
//! statistics and rainflow, so a steady-wind ensemble of 60 s needs no more memory than one of
//! 15 s; and generated turbulence goes to temporary files and comes back chunk by chunk, the
//! generator holding a fixed budget of spectra, so a turbulent ensemble of 60 s needs no more
//! than one of 15 s either. Measured with a counting global allocator (bytes live at the peak,
//! above those live when the run starts); the tests take turns, as they share the counter.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwards to the system allocator with the caller's layout.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// One test at a time: they share LIVE and PEAK.
static TURN: Mutex<()> = Mutex::new(());

fn peak_of_run(duration: f64) -> usize {
    let text = format!(
        "name = \"memory\"\nwind_speeds = [6.0, 10.0, 14.0, 20.0]\nduration_s = {duration}\ntransient_s = 5.0\ndt_s = 0.0125\ndecimation = 4\n"
    );
    peak_of(&text, 4, 0)
}

/// Peak bytes above the start of running `text` (`cases` cases) on the CPU, the turbulence
/// generator holding `block_bytes` of spectra (0: its default).
fn peak_of(text: &str, cases: usize, block_bytes: usize) -> usize {
    let spec = gale::ensemble::Spec::parse(text, "<memory test>").unwrap();
    let prep = gale::ensemble::prepare(&spec, "<memory test>").unwrap();
    let mut stepper = gale::ensemble::CpuStepper::new(
        prep.model.clone(),
        prep.inputs.clone(),
        prep.initial.clone(),
        prep.initial_aero.clone(),
    );
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let out = gale::ensemble::run(
        &prep,
        &mut stepper,
        gale::ensemble::RunOptions {
            field_block_bytes: block_bytes,
            ..Default::default()
        },
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(out.results.len(), cases);
    assert!(
        out.results
            .iter()
            .all(|r| r.status == gale::ensemble::CaseStatus::Ok)
    );
    PEAK.load(Ordering::Relaxed) - base
}

#[test]
fn peak_memory_does_not_grow_with_duration() {
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let short = peak_of_run(15.0);
    let long = peak_of_run(60.0);
    eprintln!("peak above the start: 15 s {short} bytes, 60 s {long} bytes");
    // Four times the duration: a series held in memory would take 4× (3 × 3,600 samples ×
    // 24 channels × 4 cases × 4 bytes more than the 15 s run at least). Allow 10 % for the
    // rainflow residues, whose size depends on the signal.
    assert!(
        long as f64 <= 1.10 * short as f64 + 4096.0,
        "{long} vs {short}"
    );
}

fn peak_of_turbulent_run(duration: f64) -> usize {
    // Two cases in their own class-B fields on a coarse 5 × 5 grid; the generator's block of
    // spectra is 32 KiB, which both durations fill (nt/2 frequencies × 16 bytes per series).
    let text = format!(
        "name = \"memory\"\nwind_speeds = [8.0, 16.0]\nduration_s = {duration}\ntransient_s = 5.0\ndt_s = 0.0125\ndecimation = 4\nturbulence_class = \"B\"\n[turbulence]\ngrid = 5\nsize_m = 145.0\ndt_s = 0.05\n"
    );
    peak_of(&text, 2, 32 << 10)
}

#[test]
fn peak_memory_of_turbulent_runs_does_not_grow_with_duration() {
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    let short = peak_of_turbulent_run(15.0);
    let long = peak_of_turbulent_run(60.0);
    eprintln!("turbulent, peak above the start: 15 s {short} bytes, 60 s {long} bytes");
    // Held in memory, the two fields would take 4× as much at 60 s: 2 × 75 series × 1,302
    // slices × 4 bytes = 781 kB against 241 kB (and their spectra 16 bytes per value).
    assert!(
        long as f64 <= 1.10 * short as f64 + 4096.0,
        "{long} vs {short}"
    );
}
