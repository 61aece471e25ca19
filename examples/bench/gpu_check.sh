#!/usr/bin/env bash
# The GPU check of examples/bench/README.md ("GPU check"): on a machine with an NVIDIA GPU, the
# share of the device's memory bandwidth that the grid-256 level-3 table reaches on Vulkan and
# OpenCL (goal >= 70 %), and the time of 1M limit points with du and dv, the inputs of their
# normals (goal <= 1 ms), in one run of a few minutes, with no preparation on that machine.
#
#   bash examples/bench/gpu_check.sh prepare   # here (Debian 12): builds hnuss into build-gpu/
#                                              # and copies it with the libraries a bare CUDA
#                                              # machine lacks into .gpu/ (git-ignored, ~10 MB)
#   bash examples/bench/gpu_check.sh           # there (carry .gpu): prints the figures; with
#                                              # OUT set, also writes $OUT/gpu_check.json
#
# On the GPU machine the script finds NVIDIA's OpenCL and Vulkan drivers (an ICD file is written
# for OpenCL where the image has none) and reads the device's name to look up its peak memory
# bandwidth (PEAK_GBS=... overrides; unknown devices get GB/s alone). Without an NVIDIA GPU it
# still runs, on whatever devices the backends find (PoCL, lavapipe), and says so.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)

if [ "${1:-}" = "prepare" ]; then
    cmake -S . -B build-gpu -G Ninja -DCMAKE_BUILD_TYPE=Release -DHNUSS_TESTS=OFF -DHNUSS_BENCHMARKS=OFF >/dev/null
    cmake --build build-gpu --target hnuss -j"$(nproc)"
    rm -rf .gpu && mkdir -p .gpu/bin .gpu/lib
    cp build-gpu/hnuss .gpu/bin/
    # The libraries a CUDA image lacks (OpenSubdiv, the OpenCL and Vulkan loaders, OpenMP's
    # runtime, and what they need); the C and C++ runtimes there are newer and stay.
    ldd build-gpu/hnuss | awk '$3 ~ /^\// {print $3}' | while read -r lib; do
        case "$(basename "$lib")" in
            libc.so*|libm.so*|libstdc++.so*|libgcc_s.so*|ld-linux*|libpthread.so*|libdl.so*|librt.so*) ;;
            *) cp -L "$lib" .gpu/lib/ ;;
        esac
    done
    grep -qx '/.gpu/' .git/info/exclude 2>/dev/null || echo '/.gpu/' >> .git/info/exclude
    echo "gpu_check: .gpu/ holds hnuss and $(ls .gpu/lib | wc -l) libraries ($(du -sh .gpu | cut -f1)); carry .gpu"
    exit 0
fi

hnuss="$root/build/hnuss"
if [ -x .gpu/bin/hnuss ]; then
    hnuss="$root/.gpu/bin/hnuss"
    export LD_LIBRARY_PATH="$root/.gpu/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
[ -x "$hnuss" ] || { echo "gpu_check: no hnuss: run 'bash examples/bench/gpu_check.sh prepare' here, or build build/hnuss"; exit 1; }

# The device and its drivers.
gpu=""
if command -v nvidia-smi >/dev/null 2>&1; then
    gpu=$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1 || true)
    nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.memory --format=csv || true
    # OpenCL: NVIDIA's ICD is the driver's libnvidia-opencl; point the loader at it if the image
    # registers none.
    if [ -z "$(ls /etc/OpenCL/vendors 2>/dev/null)" ] && [ -z "${OCL_ICD_VENDORS:-}" ]; then
        lib=$(ldconfig -p | awk '/libnvidia-opencl.so.1/ {print $NF; exit}')
        if [ -n "$lib" ]; then
            mkdir -p /tmp/gpu_check_icd && echo "$lib" > /tmp/gpu_check_icd/nvidia.icd
            export OCL_ICD_VENDORS=/tmp/gpu_check_icd
        fi
    fi
    # Vulkan: the driver's ICD where the image keeps it.
    for icd in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json /usr/share/vulkan/icd.d/nvidia_icd.json \
               /etc/vulkan/icd.d/nvidia_icd.json; do
        if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$icd" ]; then export VK_DRIVER_FILES="$icd"; fi
    done
else
    echo "gpu_check: no NVIDIA GPU here (no nvidia-smi): the figures below are of the devices the backends find"
fi
mkdir -p "${POCL_CACHE_DIR:=/tmp/gpu_check_pocl}" && export POCL_CACHE_DIR

"$hnuss" info --backends
json=$(mktemp)
# GRID, LIMIT: smaller runs for a try of the script itself (the check is 256 and 1000000).
"$hnuss" bench --grid "${GRID:-256}" --level 3 --lengths 3 --limit "${LIMIT:-1000000}" --repeat 20 --json > "$json"

GPU_NAME="$gpu" PEAK_GBS="${PEAK_GBS:-}" python3 - "$json" <<'EOF'
import json, os, sys
d = json.load(open(sys.argv[1]))
name = os.environ.get("GPU_NAME", "")
# Nominal peak memory bandwidth, GB/s, by the name nvidia-smi gives (vendors' data sheets).
peaks = [("H200", 4800), ("H100 PCIe", 2000), ("H100 NVL", 3900), ("H100", 3350), ("A100-SXM4-80GB", 2039),
         ("A100 80GB PCIe", 1935), ("A100", 1555), ("L40S", 864), ("L4", 300), ("RTX 4090", 1008)]
peak = float(os.environ["PEAK_GBS"]) if os.environ.get("PEAK_GBS") else next((p for k, p in peaks if k in name), None)
print(f"device: {name or 'no NVIDIA GPU'}; peak memory bandwidth: " + (f"{peak:.0f} GB/s" if peak else "unknown (set PEAK_GBS)"))
print(f"table: {d.get('mesh', '?')}, level {d['level']}, {d.get('vertices', '?')} control vertices")
result = {"device": name, "peakGbPerSecond": peak, "table": [], "limit": []}
for e in d["evaluations"]:
    if e.get("library") != "hnuss" or e["backend"] not in ("opencl", "vulkan", "openmp"):
        continue
    if not e.get("available"):
        print(f"  {e['backend']:7s} {e['precision']:6s}: not available ({e.get('why', '')})")
        continue
    share = e["gbPerSecond"] / peak if peak else None
    print(f"  {e['backend']:7s} {e['precision']:6s}: {e['medianMs']:.3f} ms, {e['gbPerSecond']:.0f} GB/s" +
          (f", {100 * share:.0f} % of the peak (goal >= 70 % on the GPU backends)" if share is not None and e['backend'] != 'openmp' else ""))
    result["table"].append({**e, "peakShare": share})
lim = d.get("limit", {})
print(f"limit: {lim.get('locations', '?')} locations, positions + du + dv (the normals' inputs)")
for e in lim.get("evaluations", []):
    if not e.get("available", True):
        print(f"  {e['backend']:7s}: not available ({e.get('why', '')})")
        continue
    print(f"  {e['backend']:7s}: {e['medianMs']:.3f} ms (goal <= 1 ms on the GPU backends), {e['gbPerSecond']:.0f} GB/s")
    result["limit"].append(e)
out = os.environ.get("OUT")
if out:
    json.dump({"check": result, "bench": d}, open(os.path.join(out, "gpu_check.json"), "w"), indent=1)
EOF
rm -f "$json"
