#!/usr/bin/env bash
# The large-model numbers of docs/benchmarks.md: a 2.09 M-triangle sphere written as OBJ by export-mesh, with its normals and
# without them (normals computed on load), opened by `bench --only load` against tobj's parse of the same file,
# and the peak memory of rendering each once. Run from the repository root after `cargo build --release`
# (SHADELAB names another binary); writes docs/load/{normals,bare}/bench.* and docs/load/summary.md, which the
# docs/benchmarks.md includes. Takes about two minutes.
set -euo pipefail
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
out="$(realpath docs/load)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
"$bin" export-mesh sphere --tessellation 1448 --out normals.obj >/dev/null
# The same file without its `vn` lines and the normal indices of its faces.
grep -v '^vn' normals.obj | sed -E '/^f /s#/([0-9]+)/[0-9]+#/\1#g' > bare.obj
for kind in normals bare; do
    "$bin" bench --only load --scene "$kind.obj" --out "$out/$kind" >/dev/null
done
peak() { # render's arguments (none: the default scene); prints its peak resident memory rendering once, in MB
    /usr/bin/time -f '%M' "$bin" render "$@" --size 800x600 --out "$work/frame.png" 2>&1 >/dev/null | tail -1 |
        awk '{ printf "%.0f", $1 / 1024 }'
}
wall() { # a command; prints the seconds it took
    /usr/bin/time -f '%e' "$@" 2>&1 >/dev/null | tail -1
}
render_s=$(wall "$bin" render --scene normals.obj --size 800x600 --out "$work/render.png")
reference_s=$(wall "$bin" reference --scene normals.obj --size 800x600 --samples 1 --out "$work/reference.png")
"$bin" auto --scene normals.obj --tolerance 0.02 --size 400x300 --frames 3 --out "$work/plan.toml" > "$work/auto.txt" 2>/dev/null
vertices=$(grep -c '^v ' normals.obj)
triangles=$(grep -c '^f ' normals.obj)
# Vertex (52 bytes: position, normal, UV, tangent, colour) and index (3 × 4 bytes a triangle) data as uploaded.
data=$(( (vertices * 52 + triangles * 12) / 1000000 ))
{
    echo "A sphere of $triangles triangles as an OBJ file, by \`docs/load/make.sh\` (\`bench --only load\`, medians of"
    echo "3 runs; the parse is tobj's alone, reading the file included):"
    echo
    for kind in normals bare; do
        echo "- $(grep '^Opening' "$out/$kind/bench.md")"
    done
    echo
    echo "Peak resident memory rendering it once (\`render\`, the whole process: driver and device memory"
    echo "included, which lavapipe keeps in host memory), against the target of twice the vertex and index data"
    echo "($data MB) plus the file:"
    echo
    for kind in normals bare; do
        file_mb=$(( $(stat -c %s "$kind.obj") / 1000000 ))
        target=$(( 2 * data + file_mb ))
        peak_mb=$(peak --scene "$kind.obj")
        verdict="above"
        if (( peak_mb <= target )); then verdict="within"; fi
        parse_mb=$(grep -o 'raised the resident memory by [0-9]* MB' "$out/$kind/bench.md" | grep -o '[0-9]*' || echo '?')
        echo "- $kind.obj ($file_mb MB): $peak_mb MB, $verdict the target of $target MB; parsing it with tobj alone"
        echo "  raised the resident memory by $parse_mb MB."
    done
    echo
    echo "tobj's parse holds its faces, its vertex map and the mesh it returns (the file is streamed, never held"
    echo "whole); rendering the default scene, without a model, peaks at $(peak) MB (the driver, the device and the"
    echo "pipelines)."
    echo
    echo "The exact reference of the model with normals at 800 × 600, one sample a pixel (\`reference --samples 1\`),"
    echo "took ${reference_s} s against ${render_s} s for \`render\` (both the whole command, opening the model"
    echo "included): $(python3 -c "print(round($reference_s / $render_s, 2))") × (the target is ≤ 2 ×)."
    echo
    echo "\`auto --tolerance 0.02 --size 400x300 --frames 3\` on it ends with:"
    echo
    echo "    $(grep '^whole scene' "$work/auto.txt")"
} > "$out/summary.md"
