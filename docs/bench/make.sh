#!/usr/bin/env bash
# The benchmark's committed tables and its regression guard. Builds BASE (default HEAD: run this before committing a
# shader or pass change, so the baseline is the revision before it) in a temporary worktree, then times BASE's
# binary and this tree's in ROUNDS rounds of `shadelab bench --only draw` on the default scene (both encodes where
# BASE has `--encode`), the order alternating round by round (each new run also runs `--compare` against the latest
# base run before it, so the comparison itself is exercised). Writes docs/bench/baseline.json (BASE's last run),
# docs/bench/bench.{json,csv,md} (this tree's last run; docs/benchmarks.md includes bench.md), docs/bench/compare.md
# (per row: both medians, the median over the rounds of now/base, each round's two runs paired, and the rounds'
# lowest and highest) and docs/bench/sources.txt, the digest of what the timings depend on (tests/bench.rs fails
# when the shaders, the pass or the timing loop change without this being run again). Run from the repository root
# after `cargo build --release` (SHADELAB names another binary; CARGO_TARGET_DIR is honoured). ROUNDS (default 4, an
# even count so that each binary goes first as often) and FRAMES (60) as arguments after BASE. Takes about twelve
# minutes on 2 cores.
set -euo pipefail
base="${1:-HEAD}"
rounds="${2:-4}"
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
# The order alternates (base then new, new then base, ...): this machine's speed drifts by tens of percent over
# a run's length, and a fixed order would charge the drift to one side. The table pairs each round's two runs.
run_base() {
    "$old" "${sweep[@]}" --out "$work/base-$1" > "$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
}
run_new() {
    "$bin" "${sweep[@]}" --out "$work/new-$1" --compare "$work/base-$2/bench.json" > "$work/compare-$1.txt" 2>&1 ||
        { cat "$work/compare-$1.txt" >&2; exit 1; }
}
for r in $(seq "$rounds"); do
    if (( r % 2 )); then run_base "$r"; run_new "$r" "$r"; else run_new "$r" $((r - 1)); run_base "$r"; fi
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
print("now / base (each round's two runs paired) with the rounds' lowest and highest. The order alternates")
print("round by round; on a shared machine whole runs drift by tens of percent, so read a row by its range.")
print()
print("| variant | build | encode | size | base ms | now ms | now / base | rounds |")
print("|---|---|---|---|---|---|---|---|")
for k in sorted(ratios, key=lambda k: (k[2], k[1], k[0])):
    print(f"| {k[0]} | {k[1]} | {k[2]} | {k[4]} × {k[5]} | {old[k]:.2f} | {new[k]:.2f} | {statistics.median(ratios[k]):.3f} | {min(ratios[k]):.2f}–{max(ratios[k]):.2f} |")
PY
scripts/bench-sources.sh > docs/bench/sources.txt
cat docs/bench/compare.md
