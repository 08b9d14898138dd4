#!/usr/bin/env bash
# The digest of what the committed timings depend on — the shaders, build.rs that compiles them, the forward
# pass and its recording (src/gpu/render), the targets (src/gpu/capture), the specialization constants and how
# colour is stored (variant.rs), and the benchmark's sweep and timing loop (src/studies/bench's mod.rs and
# runner.rs, not how its report is printed) — one line a file. docs/bench/make.sh and docs/peer/make.sh write it
# beside their tables (sources.txt); tests/bench.rs fails when it no longer matches, naming the files, so a
# shader or pass change comes with its timings measured again.
set -euo pipefail
cd "$(dirname "$0")/.."
digest() { if command -v sha256sum >/dev/null; then sha256sum; else shasum -a 256; fi; }
more=(build.rs src/model/shading/variant.rs src/studies/bench/mod.rs src/studies/bench/runner.rs)
find shaders src/gpu/render src/gpu/capture -type f \( -name '*.vert' -o -name '*.frag' -o -name '*.geom' \
    -o -name '*.glsl' -o -name '*.rs' \) -print | { cat; printf '%s\n' "${more[@]}"; } | LC_ALL=C sort |
    while read -r f; do
        printf '%s  %s\n' "$(digest < "$f" | cut -d' ' -f1)" "$f"
    done
