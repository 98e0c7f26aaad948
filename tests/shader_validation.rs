//! Every WGSL stage parses and validates with naga, and every struct shared with Rust has
//! the same size on both sides. A broken shader or a drifted struct fails here, before any
//! GPU run.

use gale::gpu::shaders;
use gale::kernel::rosco::{Biquad, Demand, Ekf, Lpf1, Measured, RoscoState};
use gale::kernel::rosco_tables::RoscoHeader;
use gale::kernel::types::{
    BladeMode, CaseInput, Dispatch, Element, InstanceState, Params, PolarRow, TowerMode, TowerNode,
};

fn validate(name: &str, src: &str) -> naga::Module {
    let module = match naga::front::wgsl::parse_str(src) {
        Ok(m) => m,
        Err(e) => panic!("{name}: WGSL parse error:\n{}", e.emit_to_string(src)),
    };
    let mut v = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    );
    if let Err(e) = v.validate(&module) {
        panic!("{name}: naga validation error:\n{}", e.emit_to_string(src));
    }
    module
}

fn struct_size(module: &naga::Module, name: &str) -> u32 {
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() == Some(name)
            && let naga::TypeInner::Struct { span, .. } = ty.inner
        {
            return span;
        }
    }
    panic!("struct {name} not found in the WGSL module");
}

#[test]
fn every_stage_validates() {
    for (name, src) in shaders::stages() {
        validate(name, &src);
    }
}

#[test]
fn shared_structs_match_rust_layout() {
    let module = validate("step", &shaders::step_source(gale::gpu::Layout::default()));
    let pairs = [
        ("Params", std::mem::size_of::<Params>()),
        ("Element", std::mem::size_of::<Element>()),
        ("PolarRow", std::mem::size_of::<PolarRow>()),
        ("CaseInput", std::mem::size_of::<CaseInput>()),
        ("InstanceState", std::mem::size_of::<InstanceState>()),
        ("Dispatch", std::mem::size_of::<Dispatch>()),
        ("TowerNode", std::mem::size_of::<TowerNode>()),
        ("TowerMode", std::mem::size_of::<TowerMode>()),
        ("BladeMode", std::mem::size_of::<BladeMode>()),
    ];
    for (name, rust) in pairs {
        assert_eq!(
            struct_size(&module, name) as usize,
            rust,
            "{name}: WGSL and Rust sizes differ"
        );
    }
    let module = validate(
        "step with ROSCO",
        &shaders::step_source_with(gale::gpu::Layout::default(), true),
    );
    let pairs = [
        ("Lpf1", std::mem::size_of::<Lpf1>()),
        ("Biquad", std::mem::size_of::<Biquad>()),
        ("Ekf", std::mem::size_of::<Ekf>()),
        ("Measured", std::mem::size_of::<Measured>()),
        ("Demand", std::mem::size_of::<Demand>()),
        ("RoscoState", std::mem::size_of::<RoscoState>()),
        ("RoscoHeader", std::mem::size_of::<RoscoHeader>()),
    ];
    for (name, rust) in pairs {
        assert_eq!(
            struct_size(&module, name) as usize,
            rust,
            "{name}: WGSL and Rust sizes differ"
        );
    }
}

/// Field names must agree too, in order: a swapped pair of f32 fields keeps the size and
/// breaks the physics.
#[test]
fn shared_struct_fields_match_rust_order() {
    let module = validate("step", &shaders::step_source(gale::gpu::Layout::default()));
    let types = include_str!("../src/kernel/types.rs");
    for name in [
        "Params",
        "Element",
        "PolarRow",
        "CaseInput",
        "InstanceState",
        "Dispatch",
        "TowerNode",
        "TowerMode",
        "BladeMode",
    ] {
        assert_same_fields(&module, types, name);
    }
    let module = validate(
        "step with ROSCO",
        &shaders::step_source_with(gale::gpu::Layout::default(), true),
    );
    let rosco = include_str!("../src/kernel/rosco.rs");
    for name in ["Lpf1", "Biquad", "Ekf", "Measured", "Demand", "RoscoState"] {
        assert_same_fields(&module, rosco, name);
    }
    assert_same_fields(
        &module,
        include_str!("../src/kernel/rosco_tables.rs"),
        "RoscoHeader",
    );
}

/// The fields of struct `name` in `module` and in the Rust source `rust_src`, in order.
fn assert_same_fields(module: &naga::Module, rust_src: &str, name: &str) {
    let wgsl: Vec<String> = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .map(|(_, t)| match &t.inner {
            naga::TypeInner::Struct { members, .. } => members
                .iter()
                .map(|m| m.name.clone().unwrap_or_default())
                .collect(),
            _ => Vec::new(),
        })
        .unwrap_or_default();
    let start = rust_src
        .find(&format!("pub struct {name} {{"))
        .unwrap_or_else(|| panic!("{name} not in the Rust source"));
    let body = &rust_src[start..start + rust_src[start..].find("\n}").unwrap_or(0)];
    let rust: Vec<String> = body
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub "))
        .filter_map(|l| l.split(':').next())
        .filter(|f| !f.starts_with("struct"))
        .map(|f| f.trim().to_string())
        .collect();
    assert_eq!(
        wgsl, rust,
        "{name}: field order differs between WGSL and Rust"
    );
}
