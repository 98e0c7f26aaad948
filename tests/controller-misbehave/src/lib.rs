//! A Bladed-style test controller for gale's controller-isolation tests (`tests/isolation.rs`,
//! which builds it with `cargo build --release`).
//!
//! It flies the NREL 5-MW below rated: generator torque k·ω² with the baseline's region-2 gain
//! (0.0255764 N·m/rpm² = 2.332287 N·m·s²/rad²), capped at 43,093.55 N·m, and pitch 0. Its input
//! file (`accINFILE`) holds one word and one number: what to do, and the hub wind speed
//! (avrSWAP record 27, m/s) above which to do it on the third call:
//! `none | error | segv | abort | exit | hang  THRESHOLD`. `error` returns aviFAIL = −1 with a
//! message; `exit` stands for a Fortran `STOP` (exit code 3); `segv` writes to an unmapped
//! address (a real fault: a raised signal would be caught and returned from).

use std::ffi::{CStr, c_char};
use std::sync::Mutex;

/// The library's global state, as a Fortran controller keeps its own.
struct State {
    calls: u32,
    mode: String,
    threshold: f32,
}

static STATE: Mutex<State> = Mutex::new(State {
    calls: 0,
    mode: String::new(),
    threshold: 1.0e9,
});

fn message(msg: *mut c_char, text: &str) {
    // SAFETY: the caller's buffer holds at least 1024 bytes (avrSWAP record 49); the text is
    // shorter and is written NUL-terminated.
    unsafe {
        std::ptr::copy_nonoverlapping(text.as_ptr(), msg.cast::<u8>(), text.len());
        *msg.add(text.len()) = 0;
    }
}

/// `DISCON(avrSWAP, aviFAIL, accINFILE, avcOUTNAME, avcMSG)`.
///
/// # Safety
/// The pointers are those of the Bladed-style interface: `swap` holds at least 47 records,
/// `infile` is NUL-terminated, `msg` holds at least 1024 bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn DISCON(
    swap: *mut f32,
    fail: *mut i32,
    infile: *const c_char,
    _outname: *const c_char,
    msg: *mut c_char,
) {
    // SAFETY: as the function's contract states.
    let (swap, fail) = unsafe { (std::slice::from_raw_parts_mut(swap, 47), &mut *fail) };
    let mut st = STATE.lock().unwrap_or_else(|p| p.into_inner());
    if swap[0] == 0.0 {
        // SAFETY: NUL-terminated, as the contract states.
        let path = unsafe { CStr::from_ptr(infile) }
            .to_string_lossy()
            .into_owned();
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        let mut words = text.split_whitespace();
        match (
            words.next(),
            words.next().and_then(|t| t.parse::<f32>().ok()),
        ) {
            (Some(m), Some(t)) => {
                st.mode = m.to_string();
                st.threshold = t;
            }
            _ => {
                message(msg, "misbehave: cannot read the input file");
                *fail = -1;
                return;
            }
        }
    }
    st.calls += 1;
    if st.calls == 3 && swap[26] > st.threshold {
        match st.mode.as_str() {
            "error" => {
                message(msg, "misbehave: failing on purpose");
                *fail = -1;
                return;
            }
            // SAFETY: none; this is the fault the test wants (address 8 is never mapped).
            "segv" => unsafe { std::ptr::write_volatile(8 as *mut i32, 1) },
            "abort" => std::process::abort(),
            "exit" => std::process::exit(3),
            "hang" => loop {
                std::thread::sleep(std::time::Duration::from_secs(1));
            },
            _ => {}
        }
    }
    let w = swap[19];
    swap[46] = (2.332287 * w * w).min(43093.55);
    swap[41] = 0.0;
    swap[42] = 0.0;
    swap[43] = 0.0;
    *fail = 0;
}
