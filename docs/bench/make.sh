#!/usr/bin/env bash
# The benchmark's committed tables and its regression guard. Builds BASE (default HEAD: run this before
# committing a shader or pass change, so the baseline is the revision before it) in a temporary worktree, then
# times BASE's binary and this tree's in ROUNDS alternating rounds of `shadelab bench --only draw` on the default
# scene (both encodes where BASE has `--encode`), each round's new run `--compare`d against the base run just
# before it. Writes
# docs/bench/baseline.json (BASE's last run), docs/bench/bench.{json,csv,md} (this tree's last run; docs/benchmarks.md
# includes bench.md), docs/bench/compare.md (per row: both medians and the median over the rounds of now/base)
# and docs/bench/sources.txt, the digest of what the timings depend on (tests/bench.rs fails when the
# shaders, the pass or the timing loop change without this being run again). Run from the repository root after
# `cargo build --release` (SHADELAB names another binary; CARGO_TARGET_DIR is honoured). ROUNDS (default 3) and
# FRAMES (60) as arguments after BASE. Takes about ten minutes on 2 cores.
set -euo pipefail
base="${1:-HEAD}"
rounds="${2:-3}"
frames="${3:-60}"
root="$(pwd)"
bin="$(realpath "${SHADELAB:-target/release/shadelab}")"
base_revision="$(git rev-parse --short=12 "$base")"
. scripts/worktree.sh
cp "$bin" "$work/new"
bin="$work/new"
worktree_at "$base"
build_worktree old
old="$work/old"
rebuild_here
# Both binaries time the same sweep: both encodes, or where BASE is from before `--encode`, the exact one alone
# (a sweep of twice the configurations, round-robin, is not the same measurement); this tree's tables then come
# from one more run of both encodes.
sweep=(bench --frames "$frames" --only draw --validation off)
help="$("$old" bench --help)"
if [[ $help == *--encode* ]]; then sweep+=(--encode exact,driver); fi
for r in $(seq "$rounds"); do
    "$old" "${sweep[@]}" --out "$work/base-$r" > "$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
    "$bin" "${sweep[@]}" --out "$work/new-$r" --compare "$work/base-$r/bench.json" > "$work/compare-$r.txt" 2>&1 ||
        { cat "$work/compare-$r.txt" >&2; exit 1; }
done
tables="$work/new-$rounds"
if [[ " ${sweep[*]} " != *" --encode "* ]]; then
    tables="$work/tables"
    "$bin" "${sweep[@]}" --encode exact,driver --out "$tables" > "$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
fi
cp "$work/base-$rounds/bench.json" docs/bench/baseline.json
cp "$tables/bench.json" "$tables/bench.csv" "$tables/bench.md" docs/bench/
python3 - "$work" "$rounds" "$base_revision" > docs/bench/compare.md <<'PY'
import json, statistics, sys
work, rounds, base = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def rows(path):
    d = json.load(open(path))
    return d["meta"], {(r["variant"], r["build"], r.get("encode", "exact"), r["tessellation"], r["width"], r["height"]): r["gpu_median_ms"] for r in d["rows"]}
ratios = {}
for r in range(1, rounds + 1):
    _, old = rows(f"{work}/base-{r}/bench.json")
    meta, new = rows(f"{work}/new-{r}/bench.json")
    for k in new:
        if k in old:
            ratios.setdefault(k, []).append(new[k] / old[k])
_, old = rows(f"{work}/base-{rounds}/bench.json")
print(f"`docs/bench/make.sh`: `shadelab bench --only draw` on the default scene (both binaries the same sweep), revision")
print(f"{meta['git_revision']} against the baseline {base} (docs/bench/baseline.json), {rounds} alternating rounds of")
print(f"{meta['frames']} frames on {meta['cpu']}; the last round's medians in ms, and the median over the rounds of")
print("now / base (`bench --compare` prints each round's).")
print()
print("| variant | build | encode | size | base ms | now ms | now / base |")
print("|---|---|---|---|---|---|---|")
for k in sorted(ratios, key=lambda k: (k[2], k[1], k[0])):
    print(f"| {k[0]} | {k[1]} | {k[2]} | {k[4]} × {k[5]} | {old[k]:.2f} | {new[k]:.2f} | {statistics.median(ratios[k]):.3f} |")
PY
scripts/bench-sources.sh > docs/bench/sources.txt
cat docs/bench/compare.md
