//! Which adapter `auto`, `gpu` and `--device` take (a plain function of the adapters'
//! descriptions, so no GPU is needed), and the command line's account of it: on a machine
//! whose only adapter is a software rasteriser (lavapipe, as CI installs it), `gale` runs on
//! the CPU, says why, and Mesa prints nothing.

use std::process::Command;

use gale::gpu::adapter::{AdapterSummary, DevicePick, choose};
use wgpu::{Backend, DeviceType};

fn a(name: &str, t: DeviceType) -> AdapterSummary {
    AdapterSummary {
        name: name.into(),
        device_type: t,
        backend: Backend::Vulkan,
    }
}

fn lavapipe() -> AdapterSummary {
    a("llvmpipe (LLVM 15.0.6, 256 bits)", DeviceType::Cpu)
}

#[test]
fn auto_passes_over_software_adapters() {
    let c = choose(&[lavapipe()], None, false).unwrap();
    assert_eq!(c.chosen, None);
    assert_eq!(c.passed_over.len(), 1);
    assert!(c.passed_over[0].contains("software"), "{:?}", c.passed_over);
    // --backend gpu takes it.
    let c = choose(&[lavapipe()], None, true).unwrap();
    assert_eq!(c.chosen, Some(0));
    assert!(c.passed_over.is_empty());
}

#[test]
fn hardware_is_ranked_discrete_integrated_virtual() {
    let list = [
        lavapipe(),
        a("Intel(R) Graphics", DeviceType::IntegratedGpu),
        a("NVIDIA H100 80GB HBM3", DeviceType::DiscreteGpu),
        a("virtio", DeviceType::VirtualGpu),
    ];
    for allow_software in [false, true] {
        let c = choose(&list, None, allow_software).unwrap();
        assert_eq!(c.chosen, Some(2));
        assert_eq!(c.passed_over.len(), 3);
        assert!(c.passed_over[0].starts_with("[0] llvmpipe"));
    }
    let c = choose(&list[..2], None, false).unwrap();
    assert_eq!(c.chosen, Some(1));
    let c = choose(&[list[3].clone(), list[1].clone()], None, false).unwrap();
    assert_eq!(c.chosen, Some(1), "integrated before virtual");
}

#[test]
fn device_picks_by_index_or_name_and_names_the_choices_otherwise() {
    let list = [
        lavapipe(),
        a("NVIDIA H100 80GB HBM3", DeviceType::DiscreteGpu),
    ];
    let pick = DevicePick::parse("0");
    assert_eq!(pick, DevicePick::Index(0));
    // A named adapter is taken even if it is software: the user asked for it.
    assert_eq!(choose(&list, Some(&pick), false).unwrap().chosen, Some(0));
    let pick = DevicePick::parse("h100");
    assert_eq!(choose(&list, Some(&pick), false).unwrap().chosen, Some(1));
    let err = choose(&list, Some(&DevicePick::Index(2)), false).unwrap_err();
    assert!(
        err.contains("--device 2") && err.contains("[1] NVIDIA H100"),
        "{err}"
    );
    let err = choose(&list, Some(&DevicePick::parse("radeon")), false).unwrap_err();
    assert!(
        err.contains("radeon") && err.contains("[0] llvmpipe"),
        "{err}"
    );
    let two = [list[1].clone(), list[1].clone()];
    let err = choose(&two, Some(&DevicePick::parse("nvidia")), false).unwrap_err();
    assert!(err.contains("2 adapters"), "{err}");
    assert_eq!(choose(&[], None, true).unwrap().chosen, None);
}

/// `gale steady` for a second of steady wind, with `extra` arguments.
fn steady(extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gale"));
    c.args([
        "steady",
        "--wind",
        "8",
        "--settle",
        "0.5",
        "--average",
        "0.5",
    ])
    .args(extra);
    c
}

/// `gale steady` with the default backend, as a new user runs it, with `XDG_RUNTIME_DIR`
/// unset: a software adapter is never taken, the choice is said in one line, and Mesa's
/// warning does not appear.
#[test]
fn default_backend_says_its_choice_and_mesa_is_quiet() {
    let out = steady(&[])
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .expect("gale runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(!err.contains("XDG_RUNTIME_DIR"), "Mesa spoke:\n{err}");
    let line = err
        .lines()
        .find(|l| l.contains("GPU adapter") || l.contains("running on the CPU"))
        .unwrap_or_else(|| panic!("no line on the backend choice:\n{err}"));
    match line.split_once(" chosen") {
        Some((chosen, _)) => assert!(
            !chosen.contains(", Cpu)"),
            "auto took a software adapter: {line}"
        ),
        None => assert!(line.contains("running on the CPU"), "{line}"),
    }
    // Where lavapipe is installed (CI), it is named as passed over.
    if gale::gpu::gpu_required() {
        assert!(line.contains("passed over"), "{line}");
    }
}

#[test]
fn device_with_cpu_backend_is_refused() {
    let out = steady(&["--backend", "cpu", "--device", "0"])
        .output()
        .expect("gale runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--device") && err.contains("--backend cpu"),
        "{err}"
    );
}
