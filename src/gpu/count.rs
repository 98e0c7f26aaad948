//! Operation counts of the step kernel, counted from the kernel itself.
//!
//! The WGSL module is instrumented in naga's IR: every straight-line run of statements (up to
//! a branch, loop, nested block, return, break or continue) adds to per-invocation counters
//! what its expressions compute and what its loads and stores move. Run on any adapter, the
//! instrumented kernel computes the same outputs as the plain one (the counters are integers
//! beside the physics; `tests/op_counts.rs` checks the bits) and leaves in a buffer, per
//! instance, the floating-point operations it executed and the bytes it loaded from and
//! stored to storage and uniform buffers, as 64-bit totals over the dispatches. The counts
//! are dynamic: they follow the branches and loop trips each instance really took.
//!
//! What is counted:
//! - **flops**: each f32 add, subtract, multiply, divide and remainder, per vector
//!   component; `fma` as 2; `dot` of n components as 2n − 1; `length` as 2n; `distance` and
//!   `normalize` as 3n; `cross` as 9; each other arithmetic built-in that rounds (square
//!   root, trigonometric, exponential, logarithm, power) as 1 per component, and counted
//!   again under **special**. Negation, `abs`, `min`, `max`, `clamp`, `floor`, `sign`,
//!   comparisons, selections and conversions count nothing.
//! - **bytes read**: the size of the value of every load through a pointer into a storage or
//!   uniform buffer, apart for the buffers all instances share ([`PER_INSTANCE`] names the
//!   others). Caches decide how much of that reaches memory; this is what the kernel asks
//!   for.
//! - **bytes written**: the size of every value stored into a storage buffer.
//!
//! Function-local and private variables are registers or scratch to the compiler and are not
//! counted as traffic.

use naga::{
    AddressSpace, Arena, BinaryOperator, Block, Expression, Handle, Literal, MathFunction, Module,
    Span, Statement, TypeInner, valid::FunctionInfo,
};

use super::GpuError;

/// Counters kept per instance: flops, special functions, bytes read from shared and from
/// per-instance buffers, bytes written.
pub const COUNTERS: usize = 5;
/// `u32` words per instance in the counter buffer: a (low, high) pair per counter.
pub const WORDS_PER_INSTANCE: usize = 2 * COUNTERS;

/// Operations one instance executed (-, bytes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Floating-point operations (-), by the rules of the module documentation.
    pub flops: u64,
    /// Calls of rounding built-ins (square root, trigonometric, exponential …) (-), also
    /// counted in `flops`.
    pub special: u64,
    /// Bytes loaded from the buffers every instance reads alike (turbine data, polars,
    /// tower, dispatch) (B): cache-resident on a GPU.
    pub bytes_read_shared: u64,
    /// Bytes loaded from the buffers of the instance's own (states, element states, inputs,
    /// wind, outputs) (B).
    pub bytes_read_instance: u64,
    /// Bytes stored to storage buffers (B).
    pub bytes_written: u64,
}

/// The private counters, their names in the instrumented module, in [`OpCounts`] order.
const NAMES: [&str; COUNTERS] = [
    "gale_flops",
    "gale_special",
    "gale_read_shared",
    "gale_read_instance",
    "gale_written",
];

/// The buffers that hold each instance's own data, by their names in `shaders/step.wgsl`;
/// loads from any other buffer count as shared.
pub const PER_INSTANCE: [&str; 5] = ["cases", "states", "aero", "wind", "outputs"];

/// The entry point of a stage as written; instrumenting renames it and wraps it.
const ENTRY: &str = "@compute @workgroup_size(64)\nfn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>)";

/// The wrapper entry point: runs the stage's body, then adds this dispatch's counts of the
/// invocation to its words of the counter buffer (binding 10) with the carry into the high
/// word. The private counters are `u32`: a dispatch may execute at most 2³² − 1 of each.
const WRAPPER: &str = r#"
var<private> gale_flops: u32;
var<private> gale_special: u32;
var<private> gale_read_shared: u32;
var<private> gale_read_instance: u32;
var<private> gale_written: u32;
@group(0) @binding(10) var<storage, read_write> gale_counts: array<u32>;

fn gale_accumulate(i: u32, x: u32) {
    let lo = gale_counts[i];
    let sum = lo + x;
    gale_counts[i] = sum;
    if sum < lo {
        gale_counts[i + 1u] = gale_counts[i + 1u] + 1u;
    }
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    gale_body(gid, nwg);
    let inst = gid.x + gid.y * nwg.x * WORKGROUP_SIZE;
    if inst < disp.n_instances {
        let b = inst * 10u;
        gale_accumulate(b, gale_flops);
        gale_accumulate(b + 2u, gale_special);
        gale_accumulate(b + 4u, gale_read_shared);
        gale_accumulate(b + 6u, gale_read_instance);
        gale_accumulate(b + 8u, gale_written);
    }
}
"#;

/// Functions of the wrapper, not instrumented.
const UNCOUNTED: [&str; 2] = ["main", "gale_accumulate"];

/// The step stage with the per-instance buffers laid out by `layout`, instrumented.
pub fn counted_step_module(layout: super::layout::Layout) -> Result<Module, GpuError> {
    instrument(&super::shaders::step_source(layout))
}

/// Instruments a stage whose entry point is `main(gid, nwg)` with `@workgroup_size(64)`,
/// written on two lines exactly as in `shaders/step.wgsl`, and which declares `disp` (with
/// `n_instances`) and `WORKGROUP_SIZE`; binding 10 of group 0 must be free. The result is
/// validated.
pub fn instrument(source: &str) -> Result<Module, GpuError> {
    let bad = |m: String| GpuError::Unsupported(format!("operation counting: {m}"));
    if source.matches(ENTRY).count() != 1 {
        return Err(bad(format!(
            "the stage must have one entry point written `{}`",
            ENTRY.replace('\n', " ")
        )));
    }
    let text = source.replace(ENTRY, "fn gale_body(gid: vec3<u32>, nwg: vec3<u32>)") + WRAPPER;
    let mut module =
        naga::front::wgsl::parse_str(&text).map_err(|e| bad(e.emit_to_string(&text)))?;
    let info = validate(&module).map_err(|e| bad(e.emit_to_string(&text)))?;
    let counters = NAMES.map(|name| {
        module
            .global_variables
            .iter()
            .find(|(_, g)| g.name.as_deref() == Some(name))
            .map(|(h, _)| h)
            .expect("the wrapper declares every counter")
    });
    let handles: Vec<_> = module.functions.iter().map(|(h, _)| h).collect();
    for h in handles {
        if UNCOUNTED.contains(&module.functions[h].name.as_deref().unwrap_or("")) {
            continue;
        }
        let mut f = std::mem::take(&mut module.functions[h]);
        let original = f.expressions.clone();
        let body = std::mem::take(&mut f.body);
        let mut cx = Instrument {
            types: &module.types,
            gctx: module.to_ctx(),
            info: &info[h],
            counters,
            globals: &module.global_variables,
            exprs: &mut f.expressions,
        };
        let body = cx.block(body, &original);
        f.body = body;
        module.functions[h] = f;
    }
    validate(&module).map_err(|e| bad(format!("the instrumented module is invalid: {e:?}")))?;
    Ok(module)
}

fn validate(
    module: &Module,
) -> Result<naga::valid::ModuleInfo, Box<naga::WithSpan<naga::valid::ValidationError>>> {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(module)
    .map_err(Box::new)
}

/// Counts of one run of statements: flops, special, read, written.
type Tally = [u32; COUNTERS];

/// The instrumentation of one function: its original expressions are read from a copy, and
/// the counters' expressions are appended to its arena.
struct Instrument<'a> {
    types: &'a naga::UniqueArena<naga::Type>,
    gctx: naga::proc::GlobalCtx<'a>,
    info: &'a FunctionInfo,
    counters: [Handle<naga::GlobalVariable>; COUNTERS],
    globals: &'a Arena<naga::GlobalVariable>,
    exprs: &'a mut Arena<Expression>,
}

/// The global variable a pointer expression points into, through its accesses; `None` for a
/// pointer of another origin (a function argument), counted as the instance's own.
fn root_global(
    mut e: Handle<Expression>,
    exprs: &Arena<Expression>,
) -> Option<Handle<naga::GlobalVariable>> {
    loop {
        match exprs[e] {
            Expression::GlobalVariable(g) => return Some(g),
            Expression::Access { base, .. } | Expression::AccessIndex { base, .. } => e = base,
            _ => return None,
        }
    }
}

impl Instrument<'_> {
    /// The block with its counts added: what a run of statements without control flow
    /// computes is added once, before the statement that ends the run (a branch, loop,
    /// nested block, return, break, continue or kill) or at the end of the block. Every
    /// statement of such a run executes once the run is entered, so the totals are exact.
    fn block(&mut self, block: Block, exprs: &Arena<Expression>) -> Block {
        let mut out = Block::with_capacity(block.len());
        let mut run: Tally = [0; COUNTERS];
        for (stmt, span) in block.span_into_iter() {
            match &stmt {
                Statement::Emit(range) => {
                    for h in range.clone() {
                        for (k, v) in self.expression(h, exprs).iter().enumerate() {
                            run[k] += v;
                        }
                    }
                }
                Statement::Store { pointer, value } if self.is_buffer(*pointer, false) => {
                    run[4] += self.size(*value);
                }
                _ => {}
            }
            let ends_run = matches!(
                stmt,
                Statement::Block(_)
                    | Statement::If { .. }
                    | Statement::Switch { .. }
                    | Statement::Loop { .. }
                    | Statement::Return { .. }
                    | Statement::Break
                    | Statement::Continue
                    | Statement::Kill
            );
            if ends_run {
                self.add(&mut out, std::mem::take(&mut run));
            }
            let stmt = match stmt {
                Statement::Block(b) => Statement::Block(self.block(b, exprs)),
                Statement::If {
                    condition,
                    accept,
                    reject,
                } => Statement::If {
                    condition,
                    accept: self.block(accept, exprs),
                    reject: self.block(reject, exprs),
                },
                Statement::Switch { selector, cases } => Statement::Switch {
                    selector,
                    cases: cases
                        .into_iter()
                        .map(|mut c| {
                            c.body = self.block(std::mem::take(&mut c.body), exprs);
                            c
                        })
                        .collect(),
                },
                Statement::Loop {
                    body,
                    continuing,
                    break_if,
                } => Statement::Loop {
                    body: self.block(body, exprs),
                    continuing: self.block(continuing, exprs),
                    break_if,
                },
                other => other,
            };
            out.push(stmt, span);
        }
        self.add(&mut out, run);
        out
    }

    /// Appends the statements that add `tally` to the counters.
    fn add(&mut self, out: &mut Block, tally: Tally) {
        for (k, &n) in tally.iter().enumerate() {
            if n == 0 {
                continue;
            }
            let span = Span::UNDEFINED;
            let ptr = self
                .exprs
                .append(Expression::GlobalVariable(self.counters[k]), span);
            let lit = self
                .exprs
                .append(Expression::Literal(Literal::U32(n)), span);
            let load = self.exprs.append(Expression::Load { pointer: ptr }, span);
            let sum = self.exprs.append(
                Expression::Binary {
                    op: BinaryOperator::Add,
                    left: load,
                    right: lit,
                },
                span,
            );
            out.push(
                Statement::Emit(naga::Range::new_from_bounds(load, sum)),
                span,
            );
            out.push(
                Statement::Store {
                    pointer: ptr,
                    value: sum,
                },
                span,
            );
        }
    }

    /// The counts of evaluating expression `h`.
    fn expression(&self, h: Handle<Expression>, exprs: &Arena<Expression>) -> Tally {
        let float_lanes = |e: Handle<Expression>| {
            let inner = self.info[e].ty.inner_with(self.types);
            let float = matches!(
                inner.scalar(),
                Some(naga::Scalar {
                    kind: naga::ScalarKind::Float,
                    ..
                })
            );
            match inner {
                _ if !float => 0,
                TypeInner::Vector { size, .. } => *size as u32,
                _ => 1,
            }
        };
        let mut t = [0; COUNTERS];
        match &exprs[h] {
            Expression::Binary { op, .. } => {
                if matches!(
                    op,
                    BinaryOperator::Add
                        | BinaryOperator::Subtract
                        | BinaryOperator::Multiply
                        | BinaryOperator::Divide
                        | BinaryOperator::Modulo
                ) {
                    t[0] = float_lanes(h);
                }
            }
            Expression::Math { fun, arg, .. } => {
                let m = float_lanes(*arg);
                use MathFunction as M;
                let (flops, special) = match fun {
                    _ if m == 0 => (0, 0),
                    M::Fma => (2 * m, 0),
                    M::Dot => (2 * m - 1, 0),
                    M::Length => (2 * m, 1),
                    M::Distance | M::Normalize => (3 * m, 1),
                    M::Cross => (9, 0),
                    M::Sqrt
                    | M::InverseSqrt
                    | M::Sin
                    | M::Cos
                    | M::Tan
                    | M::Sinh
                    | M::Cosh
                    | M::Tanh
                    | M::Asin
                    | M::Acos
                    | M::Atan
                    | M::Atan2
                    | M::Asinh
                    | M::Acosh
                    | M::Atanh
                    | M::Exp
                    | M::Exp2
                    | M::Log
                    | M::Log2
                    | M::Pow => (m, m),
                    _ => (0, 0),
                };
                t[0] = flops;
                t[1] = special;
            }
            Expression::Load { pointer } if self.is_buffer(*pointer, true) => {
                let own = root_global(*pointer, exprs)
                    .and_then(|g| self.globals[g].name.as_deref())
                    .is_none_or(|name| PER_INSTANCE.contains(&name));
                t[if own { 3 } else { 2 }] = self.size(h);
            }
            _ => {}
        }
        t
    }

    /// Whether `pointer` points into a storage buffer (or, when `uniform`, a uniform one).
    fn is_buffer(&self, pointer: Handle<Expression>, uniform: bool) -> bool {
        let space = match self.info[pointer].ty.inner_with(self.types) {
            TypeInner::Pointer { space, .. } | TypeInner::ValuePointer { space, .. } => *space,
            _ => return false,
        };
        matches!(space, AddressSpace::Storage { .. }) || (uniform && space == AddressSpace::Uniform)
    }

    /// Bytes of the value of expression `h`.
    fn size(&self, h: Handle<Expression>) -> u32 {
        self.info[h].ty.inner_with(self.types).size(self.gctx)
    }
}

/// The counts of every instance from the words of the counter buffer.
pub fn decode(words: &[u32]) -> Vec<OpCounts> {
    words
        .chunks_exact(WORDS_PER_INSTANCE)
        .map(|w| {
            let v = |k: usize| w[2 * k] as u64 | (w[2 * k + 1] as u64) << 32;
            OpCounts {
                flops: v(0),
                special: v(1),
                bytes_read_shared: v(2),
                bytes_read_instance: v(3),
                bytes_written: v(4),
            }
        })
        .collect()
}

/// Mean operations per instance-step of an ensemble, counted by the instrumented kernel.
#[derive(Clone, Debug)]
pub struct Measured {
    /// The adapter the instrumented kernel ran on.
    pub device: String,
    /// Instances counted (-).
    pub instances: usize,
    /// Steps per instance counted (-).
    pub steps: u64,
    /// Floating-point operations per instance-step (-).
    pub flops: f64,
    /// Rounding built-ins per instance-step (-), also in `flops`.
    pub special: f64,
    /// Bytes loaded from the shared buffers per instance-step (B).
    pub bytes_read_shared: f64,
    /// Bytes loaded from the instance's own buffers per instance-step (B).
    pub bytes_read_instance: f64,
    /// Bytes stored to storage buffers per instance-step (B).
    pub bytes_written: f64,
}

/// Runs `prep` through the runner on the instrumented step kernel on `ctx` and averages the
/// counts over its instances and steps.
pub fn measure(
    ctx: super::GpuContext,
    prep: &crate::ensemble::Prepared,
) -> Result<Measured, crate::ensemble::RunError> {
    use crate::ensemble::RunError;
    let gpu = |e: GpuError| RunError::Gpu(e.to_string());
    let device = ctx.device_name();
    let opts = super::GpuOptions {
        counted: Some(counted_step_module(super::layout::Layout::default()).map_err(gpu)?),
        ..super::GpuOptions::default()
    };
    let mut stepper = super::GpuStepper::for_prepared(ctx, prep, opts).map_err(gpu)?;
    let out = crate::ensemble::run(prep, &mut stepper, Default::default(), &mut |_| {})?;
    let counts = stepper
        .op_counts()
        .map_err(gpu)?
        .ok_or_else(|| RunError::Gpu("the instrumented kernel kept no counts".into()))?;
    let per = (counts.len() as u64 * out.steps) as f64;
    let mean = |f: fn(&OpCounts) -> u64| counts.iter().map(f).sum::<u64>() as f64 / per;
    Ok(Measured {
        device,
        instances: counts.len(),
        steps: out.steps,
        flops: mean(|c| c.flops),
        special: mean(|c| c.special),
        bytes_read_shared: mean(|c| c.bytes_read_shared),
        bytes_read_instance: mean(|c| c.bytes_read_instance),
        bytes_written: mean(|c| c.bytes_written),
    })
}

/// FP32 peak (flop/s) and memory bandwidth (B/s) of the data-centre GPUs whose datasheet
/// figures are known here, by adapter name: NVIDIA H100 SXM5 67 TFLOPS and 3.35 TB/s, H100
/// PCIe 51 TFLOPS and 2.0 TB/s, H200 67 TFLOPS and 4.8 TB/s, A100 SXM4 19.5 TFLOPS and
/// 2.039 TB/s (80 GB) or 1.555 TB/s (40 GB). `None` for any other adapter.
pub fn device_peak(name: &str) -> Option<(f64, f64)> {
    let n = name.to_ascii_uppercase();
    if n.contains("H200") {
        Some((67e12, 4.8e12))
    } else if n.contains("H100") && n.contains("PCIE") {
        Some((51e12, 2.0e12))
    } else if n.contains("H100") {
        Some((67e12, 3.35e12))
    } else if n.contains("A100") && n.contains("SXM") {
        Some((
            19.5e12,
            if n.contains("80GB") {
                2.039e12
            } else {
                1.555e12
            },
        ))
    } else {
        None
    }
}
