//! Controller libraries in worker processes (`[controller] isolation = "process"`): each
//! instance's library is loaded by a `gale controller-worker` process of its own, which calls
//! `DISCON` when gale asks it to. A library that segfaults, aborts, calls Fortran `STOP` or
//! hangs then takes down its worker only; gale sees the pipe close (or no answer within the
//! timeout), kills the worker, and fails that case with the cause.
//!
//! The protocol, on the worker's standard input and output (little-endian):
//! - the worker's greeting, after loading: `u32` 0, or a message's length and its bytes;
//! - a call: `u8` 1 and the first [`EXCHANGE`] records of `avrSWAP` (f32);
//! - its answer: `i32` `aviFAIL`, the [`EXCHANGE`] records after the call, `u32` the message
//!   length and its bytes.
//!
//! The worker keeps its own whole `avrSWAP` between calls, so records beyond [`EXCHANGE`],
//! which gale neither sets nor reads, keep what the library leaves there, as in process. The
//! library's own prints go to the worker's standard error, gale's, so they cannot mix with the
//! answers.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, sync_channel};
use std::time::Duration;

use super::CaseStatus;
use super::dll::{DllSpec, Failure, MSG_LEN, SWAP_LEN, call_discon, open_library};

/// Records of `avrSWAP` sent each way per call (-): gale sets records up to 129 and reads
/// 42–47; 200 leaves room for a library's outputs in the range ServoDyn reads.
pub const EXCHANGE: usize = 200;
/// How long a worker may take to start and load its library (s).
const START_TIMEOUT_S: f64 = 60.0;
/// The environment variable naming the `gale` executable that runs workers, for programs
/// other than `gale` that use the library crate (tests, benches).
pub const WORKER_EXE_VAR: &str = "GALE_WORKER_EXE";

/// An answer read from a worker: `aviFAIL`, the records, the message.
type Answer = (i32, Vec<f32>, Vec<u8>);

/// One instance's worker process.
pub struct WorkerLink {
    child: Child,
    stdin: Option<ChildStdin>,
    answers: Receiver<std::io::Result<Answer>>,
    timeout: Duration,
    library: PathBuf,
    dead: bool,
    /// The request of a call, kept so that a call allocates nothing on gale's side.
    req: Vec<u8>,
    // The folder of the library's output files, removed when the link drops.
    _dir: tempfile::TempDir,
}

/// The `gale` executable that runs workers: `GALE_WORKER_EXE`, else this program if it is
/// `gale`, else a `gale` beside it or one folder up (a test binary in `target/*/deps`).
pub fn worker_exe() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os(WORKER_EXE_VAR) {
        return Ok(PathBuf::from(p));
    }
    let me = std::env::current_exe().map_err(|e| format!("cannot find this program: {e}"))?;
    let name = format!("gale{}", std::env::consts::EXE_SUFFIX);
    if me.file_name().is_some_and(|n| n == name.as_str()) {
        return Ok(me);
    }
    let dir = me.parent().map(Path::to_path_buf).unwrap_or_default();
    for cand in [dir.join(&name), dir.join("..").join(&name)] {
        if cand.is_file() {
            return Ok(cand);
        }
    }
    Err(format!(
        "isolation = \"process\" needs the gale executable to run the controller's workers; set {WORKER_EXE_VAR}"
    ))
}

fn read_u32(r: &mut impl Read) -> std::io::Result<u32> {
    let mut b = [0u8; 4];
    r.read_exact(&mut b)?;
    Ok(u32::from_le_bytes(b))
}

fn read_answer(r: &mut impl Read) -> std::io::Result<Answer> {
    let fail = read_u32(r)? as i32;
    let mut rec = vec![0u8; EXCHANGE * 4];
    r.read_exact(&mut rec)?;
    let n = read_u32(r)? as usize;
    if n > MSG_LEN {
        return Err(std::io::Error::other(format!(
            "a message of {n} bytes, more than {MSG_LEN}"
        )));
    }
    let mut msg = vec![0u8; n];
    r.read_exact(&mut msg)?;
    let rec = rec
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    Ok((fail, rec, msg))
}

/// Words for how a worker ended: its signal (SIGSEGV, SIGABRT …) or exit code.
fn describe_exit(status: std::process::ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            let name = match sig {
                4 => " (SIGILL, an illegal instruction)",
                6 => " (SIGABRT, an abort)",
                7 => " (SIGBUS, a bus error)",
                8 => " (SIGFPE, an arithmetic exception)",
                9 => " (SIGKILL)",
                11 => " (SIGSEGV, a segmentation fault)",
                _ => "",
            };
            return format!("was killed by signal {sig}{name}");
        }
    }
    match status.code() {
        Some(c) => format!("exited with code {c} (a Fortran STOP or exit in the library)"),
        None => "ended".into(),
    }
}

impl WorkerLink {
    /// Starts a worker for `spec`'s library, with the output name `outname`, and waits for
    /// its greeting. `dir` is kept for the link's life.
    pub fn spawn(spec: &DllSpec, outname: &str, dir: tempfile::TempDir) -> Result<Self, String> {
        let exe = worker_exe()?;
        let mut child = Command::new(&exe)
            .arg("controller-worker")
            .arg(&spec.library)
            .arg(&spec.input)
            .arg(outname)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("{}: cannot start a controller worker: {e}", exe.display()))?;
        let mut stdout = child.stdout.take().expect("stdout is piped");
        let stdin = child.stdin.take();
        let (tx, rx) = sync_channel::<std::io::Result<Answer>>(1);
        let (greet_tx, greet_rx) = sync_channel::<std::io::Result<String>>(1);
        std::thread::Builder::new()
            .name("gale-controller-pipe".into())
            .spawn(move || {
                let greeting = read_u32(&mut stdout).and_then(|n| {
                    let mut m = vec![0u8; (n as usize).min(MSG_LEN)];
                    stdout.read_exact(&mut m)?;
                    Ok(String::from_utf8_lossy(&m).into_owned())
                });
                let ok = greeting.as_ref().is_ok_and(|m| m.is_empty());
                let _ = greet_tx.send(greeting);
                if !ok {
                    return;
                }
                loop {
                    let a = read_answer(&mut stdout);
                    let end = a.is_err();
                    if tx.send(a).is_err() || end {
                        return;
                    }
                }
            })
            .map_err(|e| format!("cannot start a thread for the controller worker: {e}"))?;
        let mut link = WorkerLink {
            child,
            stdin,
            answers: rx,
            timeout: Duration::from_secs_f64(spec.timeout_s),
            library: spec.library.clone(),
            dead: false,
            req: vec![0u8; 1 + EXCHANGE * 4],
            _dir: dir,
        };
        let started = greet_rx.recv_timeout(Duration::from_secs_f64(START_TIMEOUT_S));
        match started {
            Ok(Ok(m)) if m.is_empty() => Ok(link),
            Ok(Ok(m)) => {
                link.stop();
                Err(m)
            }
            Ok(Err(_)) | Err(RecvTimeoutError::Disconnected) => {
                let how = link.stop();
                Err(format!(
                    "{}: the controller worker {how} while loading it",
                    spec.library.display()
                ))
            }
            Err(RecvTimeoutError::Timeout) => {
                link.stop();
                Err(format!(
                    "{}: the controller worker did not load it within {START_TIMEOUT_S} s",
                    spec.library.display()
                ))
            }
        }
    }

    /// Kills the worker if it still runs and reaps it; says how it ended.
    fn stop(&mut self) -> String {
        self.dead = true;
        self.stdin = None;
        if let Ok(Some(st)) = self.child.try_wait() {
            return describe_exit(st);
        }
        // A worker that just crashed may not be reaped yet: give it a moment.
        std::thread::sleep(Duration::from_millis(20));
        if let Ok(Some(st)) = self.child.try_wait() {
            return describe_exit(st);
        }
        let _ = self.child.kill();
        match self.child.wait() {
            Ok(st) => describe_exit(st),
            Err(e) => format!("could not be reaped ({e})"),
        }
    }

    fn crashed(&mut self) -> Failure {
        let how = self.stop();
        Failure {
            status: CaseStatus::ControllerCrashed,
            message: format!(
                "the controller library {}: its worker process {how}",
                self.library.display()
            ),
        }
    }

    /// One call: sends the first [`EXCHANGE`] records of `swap`, receives them back with
    /// `aviFAIL` and the message (into `msg`).
    pub fn call(&mut self, swap: &mut [f32], msg: &mut [u8]) -> Result<i32, Failure> {
        if self.dead {
            return Err(Failure {
                status: CaseStatus::ControllerCrashed,
                message: "the controller worker has already ended".into(),
            });
        }
        self.req[0] = 1;
        for (c, v) in self.req[1..].chunks_exact_mut(4).zip(&swap[..EXCHANGE]) {
            c.copy_from_slice(&v.to_le_bytes());
        }
        let sent = match self.stdin.as_mut() {
            Some(w) => w.write_all(&self.req).and_then(|_| w.flush()),
            None => Err(std::io::ErrorKind::BrokenPipe.into()),
        };
        if sent.is_err() {
            return Err(self.crashed());
        }
        match self.answers.recv_timeout(self.timeout) {
            Ok(Ok((fail, rec, m))) => {
                swap[..EXCHANGE].copy_from_slice(&rec);
                let n = m.len().min(msg.len());
                msg[..n].copy_from_slice(&m[..n]);
                Ok(fail)
            }
            Ok(Err(_)) | Err(RecvTimeoutError::Disconnected) => Err(self.crashed()),
            Err(RecvTimeoutError::Timeout) => {
                self.stop();
                Err(Failure {
                    status: CaseStatus::ControllerTimeout,
                    message: format!(
                        "the controller library {} did not answer within {} s; its worker was killed",
                        self.library.display(),
                        self.timeout.as_secs_f64()
                    ),
                })
            }
        }
    }
}

impl Drop for WorkerLink {
    /// Closes the worker's input, which ends it, and reaps it (killing it if it lingers).
    fn drop(&mut self) {
        if self.dead {
            return;
        }
        self.stdin = None;
        for _ in 0..50 {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The worker's side (`gale controller-worker LIBRARY INPUT OUTNAME`): loads the library and
/// answers calls on standard input and output until its input closes. Returns the exit code.
pub fn worker_main(library: &Path, input: &str, outname: &str) -> i32 {
    let mut proto = match protocol_output() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("gale controller-worker: {e}");
            return 2;
        }
    };
    let greet = |out: &mut std::fs::File, m: &str| {
        let _ = out.write_all(&(m.len() as u32).to_le_bytes());
        let _ = out.write_all(m.as_bytes());
        let _ = out.flush();
    };
    let (_lib, discon) = match open_library(library) {
        Ok(l) => l,
        Err(e) => {
            let e: String = e.chars().take(MSG_LEN / 2).collect();
            greet(&mut proto, &e);
            return 1;
        }
    };
    greet(&mut proto, "");
    let nul = |s: &str| {
        let mut v = s.as_bytes().to_vec();
        v.push(0);
        v
    };
    let (infile, outname) = (nul(input), nul(outname));
    let mut swap = vec![0.0f32; SWAP_LEN];
    let mut msg = vec![0u8; MSG_LEN];
    let mut stdin = std::io::stdin().lock();
    let mut req = vec![0u8; 1 + EXCHANGE * 4];
    loop {
        if stdin.read_exact(&mut req).is_err() || req[0] != 1 {
            return 0;
        }
        for (v, c) in swap.iter_mut().zip(req[1..].chunks_exact(4)) {
            *v = f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        }
        let mut fail = 0i32;
        msg.fill(0);
        call_discon(discon, &mut swap, &mut fail, &infile, &outname, &mut msg);
        let end = msg.iter().position(|&b| b == 0).unwrap_or(msg.len());
        let mut ans = Vec::with_capacity(8 + EXCHANGE * 4 + end);
        ans.extend_from_slice(&fail.to_le_bytes());
        for v in &swap[..EXCHANGE] {
            ans.extend_from_slice(&v.to_le_bytes());
        }
        ans.extend_from_slice(&(end as u32).to_le_bytes());
        ans.extend_from_slice(&msg[..end]);
        if proto.write_all(&ans).and_then(|_| proto.flush()).is_err() {
            return 0;
        }
    }
}

/// The protocol's output: the standard output as it was, after which the standard output
/// is pointed at the standard error, so that whatever the library prints lands there.
#[cfg(unix)]
fn protocol_output() -> Result<std::fs::File, String> {
    use std::os::fd::FromRawFd;
    // SAFETY: plain descriptor calls on descriptors 1 and 2, which every process has; the
    // duplicate is owned by the File from here on.
    unsafe {
        let fd = libc::dup(1);
        if fd < 0 || libc::dup2(2, 1) < 0 {
            return Err("cannot set up the worker's output".into());
        }
        Ok(std::fs::File::from_raw_fd(fd))
    }
}

#[cfg(not(unix))]
fn protocol_output() -> Result<std::fs::File, String> {
    Err("controller workers need a Unix system".into())
}
