#!/usr/bin/env bash
# Measures a GPU once: builds gale (or takes a built binary), prints the card, and runs
# `gale bench --suite` (parity with the CPU, pipeline builds, instance-steps/s at 1k, 10k
# and 100k instances with each mapping and layout, the wait/host split, the fraction of the
# card's peak, and projected DLC 1.2 and 10,000-case times). Anyone lent a GPU runs it once
# and pastes the printed table into their notes.
#
#   benches/gpu-suite.sh [OUT_DIR]              builds with cargo, writes OUT_DIR (default
#                                               gale-bench-suite/)
#   GALE_BIN=path/to/gale benches/gpu-suite.sh  uses a release binary built elsewhere (a
#                                               machine with no network cannot fetch crates)
#
# Extra arguments for the suite go in GALE_SUITE_ARGS, e.g. GALE_SUITE_ARGS="--sizes 1000,10000".
# On a machine without a Vulkan loader, unpack Debian's libvulkan1 first (a `.gl/` folder of
# .deb files in the repository root is unpacked here if present).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-gale-bench-suite}"
mkdir -p "$out"

if compgen -G ".gl/*.deb" > /dev/null; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
fi
icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$icd" ]; then
    export VK_DRIVER_FILES="$icd"
fi

bin="${GALE_BIN:-}"
if [ -z "$bin" ]; then
    start=$(date +%s)
    cargo build --release --bin gale
    echo "build: $(( $(date +%s) - start )) s"
    bin=target/release/gale
fi

echo "== card"
if command -v nvidia-smi > /dev/null; then
    nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm,power.limit --format=csv
fi
"$bin" --version
echo "host: $(nproc) threads, $(uname -m)"

echo "== gale bench --suite"
# shellcheck disable=SC2086
"$bin" bench --suite --backend gpu --out "$out" ${GALE_SUITE_ARGS:-} 2>&1 | tee "$out/suite.log"
echo "== written: $out/suite.json, $out/suite.md, $out/suite.log"
