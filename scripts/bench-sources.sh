#!/usr/bin/env bash
# The digest of what the committed timings depend on — the shaders, build.rs that compiles them, the forward
# pass and its recording (src/gpu/render) and the timing loop — one line a file. docs/bench/make.sh and
# docs/peer/make.sh write it beside their tables (sources.txt); tests/bench.rs fails when it no longer matches,
# naming the files, so a shader or pass change comes with its timings measured again.
set -euo pipefail
cd "$(dirname "$0")/.."
find shaders src/gpu/render -type f \( -name '*.vert' -o -name '*.frag' -o -name '*.geom' -o -name '*.glsl' \
    -o -name '*.rs' \) -print | { cat; echo build.rs; echo src/studies/bench/runner.rs; } | LC_ALL=C sort |
    while read -r f; do
        printf '%s  %s\n' "$(sha256sum < "$f" | cut -d' ' -f1)" "$f"
    done
