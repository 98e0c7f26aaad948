//! Controller libraries with the Bladed-style `DISCON` interface (ROSCO, the NREL 5-MW's
//! DISCON), called the way OpenFAST's ServoDyn calls them: at every controller step the
//! measurements go in through the `avrSWAP` array, the generator-torque and pitch demands come
//! back, and the first and last calls are flagged. CPU backend only.
//!
//! A library's state is global, so every instance loads a private copy of the file (as
//! FAST.Farm does), kept in a temporary folder for the case's life and removed afterwards. The
//! original file is loaded once, never called, so that the copies find the libraries it
//! depends on (ROSCO's wheel puts its Fortran runtime beside it through an `$ORIGIN` path).
//! Calls are serialised by one lock: Fortran libraries share their runtime's unit table and
//! I/O between copies.
//!
//! A library that crashes takes the process that called it down. With `isolation =
//! "process"` in `[controller]`, each instance's library runs in a worker process of its own
//! instead ([`super::dll_worker`]): a segmentation fault, an abort, a Fortran `STOP` or a hang
//! then fails only that case (`controller_crashed`, `controller_timeout`), and the sweep goes
//! on.

use std::collections::HashMap;
use std::ffi::c_char;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use crate::kernel::types::{InstanceState, Params};
pub use crate::turbine::DllSpec;

/// `DISCON(avrSWAP, aviFAIL, accINFILE, avcOUTNAME, avcMSG)`.
pub(crate) type Discon =
    unsafe extern "C" fn(*mut f32, *mut i32, *const c_char, *const c_char, *mut c_char);

/// Length of `avrSWAP` (ServoDyn's is of this order; ROSCO reads the size from record 129).
pub(crate) const SWAP_LEN: usize = 3000;
/// Length of the message buffer (-).
pub(crate) const MSG_LEN: usize = 1024;

/// The originals, loaded once each and never called (they anchor the copies' dependencies).
fn anchors() -> &'static Mutex<HashMap<PathBuf, libloading::Library>> {
    static A: OnceLock<Mutex<HashMap<PathBuf, libloading::Library>>> = OnceLock::new();
    A.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The lock every call takes.
fn call_lock() -> &'static Mutex<()> {
    static L: OnceLock<Mutex<()>> = OnceLock::new();
    L.get_or_init(|| Mutex::new(()))
}

/// How a call reaches the library: in gale's process, on a private copy, or in a worker
/// process of its own (`isolation = "process"`, see [`super::dll_worker`]).
enum Link {
    InProcess {
        // Held for their drop, in this order: the library is unloaded before its folder is
        // removed.
        _lib: libloading::Library,
        discon: Discon,
        _dir: tempfile::TempDir,
    },
    Worker(super::dll_worker::WorkerLink),
}

/// How a controller library failed a case.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// `ControllerFailed`, `ControllerCrashed` or `ControllerTimeout`.
    pub status: super::CaseStatus,
    /// What happened, with the library's message where it gave one.
    pub message: String,
}

/// One instance's controller library and its `avrSWAP` state.
pub struct DllController {
    link: Link,
    swap: Vec<f32>,
    infile: Vec<u8>,
    outname: Vec<u8>,
    msg: Vec<u8>,
    called: bool,
    finished: bool,
    /// How the library failed, if it did.
    pub failure: Option<Failure>,
}

fn nul_terminated(s: &str) -> Vec<u8> {
    let mut v = s.as_bytes().to_vec();
    v.push(0);
    v
}

/// Checks that the library and its input file exist.
fn check_files(spec: &DllSpec) -> Result<(), String> {
    if !spec.library.is_file() {
        return Err(format!(
            "{}: the controller library does not exist",
            spec.library.display()
        ));
    }
    if !spec.input.is_file() {
        return Err(format!(
            "{}: the controller's input file does not exist",
            spec.input.display()
        ));
    }
    Ok(())
}

/// Loads `path` and finds its `DISCON` procedure.
pub(crate) fn open_library(path: &Path) -> Result<(libloading::Library, Discon), String> {
    // SAFETY: loading a library runs its initialisers; the user named this library as their
    // controller, which is what OpenFAST does with it too.
    let lib = unsafe { libloading::Library::new(path) }.map_err(|e| {
        format!(
            "{}: cannot load the controller library: {e}",
            path.display()
        )
    })?;
    // SAFETY: `DISCON` has the Bladed-style signature `Discon`.
    let discon: Discon = unsafe {
        *lib.get::<Discon>(b"DISCON\0")
            .map_err(|e| format!("{}: no DISCON procedure: {e}", path.display()))?
    };
    Ok((lib, discon))
}

/// Calls `discon` once on the buffers; `fail` receives `aviFAIL`.
pub(crate) fn call_discon(
    discon: Discon,
    swap: &mut [f32],
    fail: &mut i32,
    infile: &[u8],
    outname: &[u8],
    msg: &mut [u8],
) {
    // SAFETY: the buffers have the lengths records 49–51 and 129 announce (the caller keeps
    // `swap` at SWAP_LEN and `msg` at MSG_LEN), the strings are NUL-terminated, and the
    // library stays loaded while `discon` is used.
    unsafe {
        discon(
            swap.as_mut_ptr(),
            fail,
            infile.as_ptr().cast(),
            outname.as_ptr().cast(),
            msg.as_mut_ptr().cast(),
        )
    };
}

impl DllController {
    /// Loads the controller library `spec.library` for instance `instance`: a private copy
    /// in this process, or a worker process where `spec.isolation` says so.
    pub fn load(spec: &DllSpec, instance: usize) -> Result<DllController, String> {
        check_files(spec)?;
        let dir = tempfile::Builder::new()
            .prefix(&format!("gale-controller-{instance}-"))
            .tempdir()
            .map_err(|e| format!("a temporary folder for the controller: {e}"))?;
        let input = spec.input.display().to_string();
        let outname = dir.path().join("gale").display().to_string();
        let link = match spec.isolation {
            crate::turbine::Isolation::Process => {
                Link::Worker(super::dll_worker::WorkerLink::spawn(spec, &outname, dir)?)
            }
            crate::turbine::Isolation::InProcess => {
                let (_lib, discon) = load_private_copy(&spec.library, dir.path())?;
                Link::InProcess {
                    _lib,
                    discon,
                    _dir: dir,
                }
            }
        };
        Ok(DllController {
            link,
            swap: vec![0.0; SWAP_LEN],
            infile: nul_terminated(&input),
            outname: nul_terminated(&outname),
            msg: vec![0; MSG_LEN],
            called: false,
            finished: false,
            failure: None,
        })
    }

    /// One call of the library on the current `avrSWAP`: `aviFAIL`, or how the worker
    /// process failed.
    fn call(&mut self) -> Result<i32, Failure> {
        let mut fail = 0i32;
        self.msg.fill(0);
        match &mut self.link {
            Link::InProcess { discon, .. } => {
                let _guard = call_lock().lock().map_err(|_| Failure {
                    status: super::CaseStatus::ControllerFailed,
                    message: "controller call lock poisoned".into(),
                })?;
                call_discon(
                    *discon,
                    &mut self.swap,
                    &mut fail,
                    &self.infile,
                    &self.outname,
                    &mut self.msg,
                );
            }
            Link::Worker(w) => {
                fail = w.call(&mut self.swap, &mut self.msg)?;
            }
        }
        Ok(fail)
    }

    /// One controller step at `time` (s): the measurements of `s` in, the generator torque
    /// and pitch demands out into `s` (applied directly, as ServoDyn applies a library's pitch
    /// without an actuator; the blades' individual demands, records 42–44, averaged, as gale
    /// pitches the blades together). `wind` is the hub-height wind speed handed to
    /// the library (m/s). An error carries the library's message.
    pub fn step(
        &mut self,
        p: &Params,
        s: &mut InstanceState,
        time: f64,
        wind: f32,
    ) -> Result<(), String> {
        // The same measurements the built-in ROSCO gets.
        let m = super::rosco::RoscoController::measured(p, s, time, wind);
        let w = &mut self.swap;
        let set = |w: &mut Vec<f32>, record: usize, v: f32| w[record - 1] = v;
        set(w, 1, if self.called { 1.0 } else { 0.0 });
        set(w, 2, m.time);
        set(w, 3, p.ctrl_dt);
        set(w, 4, m.pitch);
        set(w, 10, 0.0); // pitch actuator: position
        set(w, 14, s.gen_tq * m.gen_speed); // measured shaft power (W)
        set(w, 15, m.gen_power); // measured electrical power (W)
        set(w, 20, m.gen_speed);
        set(w, 21, m.rot_speed);
        set(w, 23, s.gen_tq);
        set(w, 24, 0.0); // yaw error
        set(w, 27, m.hub_wind);
        // Individual pitch announced (ROSCO refuses an IPC-enabled DISCON.IN otherwise); gale
        // pitches the blades together, to the mean of the three demands.
        set(w, 28, 1.0);
        set(w, 33, s.pitch);
        set(w, 34, s.pitch);
        set(w, 35, 1.0); // generator contactor
        set(w, 49, MSG_LEN as f32);
        set(w, 50, (self.infile.len() - 1) as f32);
        set(w, 51, (self.outname.len() - 1) as f32);
        set(w, 60, s.azimuth.rem_euclid(std::f32::consts::TAU));
        set(w, 61, p.n_blades as f32);
        set(w, 129, SWAP_LEN as f32);
        let fail = match self.call() {
            Ok(f) => f,
            Err(f) => {
                self.failure = Some(f.clone());
                return Err(f.message);
            }
        };
        self.called = true;
        if fail < 0 {
            let end = self
                .msg
                .iter()
                .position(|&b| b == 0)
                .unwrap_or(self.msg.len());
            let msg = String::from_utf8_lossy(&self.msg[..end]).trim().to_string();
            let msg = format!(
                "the controller library failed with input {} (aviFAIL {fail}): {msg}",
                String::from_utf8_lossy(&self.infile[..self.infile.len() - 1])
            );
            return Err(self.failed(super::CaseStatus::ControllerFailed, msg));
        }
        let w = &self.swap;
        let torque = w[46];
        let nb = (p.n_blades as usize).clamp(1, 3);
        let pitch = w[41..41 + nb].iter().sum::<f32>() / nb as f32;
        if !(torque.is_finite() && pitch.is_finite()) {
            let msg = format!(
                "the controller library returned torque {torque} N·m and pitch {pitch} rad"
            );
            return Err(self.failed(super::CaseStatus::ControllerFailed, msg));
        }
        s.gen_tq = torque;
        s.pitch = pitch;
        Ok(())
    }

    /// Records a failure; gives back its message.
    fn failed(&mut self, status: super::CaseStatus, message: String) -> String {
        self.failure = Some(Failure {
            status,
            message: message.clone(),
        });
        message
    }

    /// The last call (`avrSWAP(1)` = −1), once; errors are ignored, as the run is over.
    pub fn finish(&mut self) {
        if self.called && !self.finished && self.failure.is_none() {
            self.finished = true;
            self.swap[0] = -1.0;
            let _ = self.call();
        }
    }
}

/// Loads a private copy of `lib_path`, made in `dir`, after loading the original once as the
/// anchor of its dependencies.
fn load_private_copy(lib_path: &Path, dir: &Path) -> Result<(libloading::Library, Discon), String> {
    {
        let mut a = anchors()
            .lock()
            .map_err(|_| "controller anchor lock poisoned".to_string())?;
        if !a.contains_key(lib_path) {
            let (l, _) = open_library(lib_path)?;
            a.insert(lib_path.to_path_buf(), l);
        }
    }
    let name = lib_path
        .file_name()
        .map(Path::new)
        .unwrap_or(Path::new("discon.so"));
    let copy = dir.join(name);
    std::fs::copy(lib_path, &copy).map_err(|e| {
        format!(
            "{}: cannot copy the controller library: {e}",
            lib_path.display()
        )
    })?;
    open_library(&copy)
        .map_err(|e| e.replace(&copy.display().to_string(), &lib_path.display().to_string()))
}

impl Drop for DllController {
    /// The last call; then the fields drop in order, the library before its folder.
    fn drop(&mut self) {
        self.finish();
    }
}
