#!/usr/bin/env bash
# The test suite's times as a newcomer meets them: a fresh clone of this revision as committed, an empty target
# folder, no display (the tests start their own X server), CI=true (a missing device fails). Times `cargo test
# --locked --no-run` (the build), then `cargo test --locked` (every test, as CI runs them), then touching one
# source file and editing one message, each followed by `cargo test --locked --no-run`. The build runs with
# `--timings`: where its time goes (shadelab's own crates, each dependency by what brings it in) is in the page
# too. Writes docs/tests/times.md. Run from the repository root, after ./scripts/install-system-deps.sh; takes about fifteen
# minutes on 2 cores.
set -euo pipefail
root="$(pwd)"
revision="$(git rev-parse --short=12 HEAD)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
git clone -q "$root" "$work/clone"
export CARGO_TARGET_DIR="$work/target" CI=true
unset DISPLAY WAYLAND_DISPLAY
cd "$work/clone"

now() { date +%s.%N; }
# Runs the command, its output to $work/log (shown if it fails); prints its wall time in seconds.
timed() {
    local start
    start="$(now)"
    "$@" > "$work/log" 2>&1 || { cat "$work/log" >&2; echo "failed: $*" >&2; exit 1; }
    python3 -c 'import sys; print(f"{float(sys.argv[2]) - float(sys.argv[1]):.0f}")' "$start" "$(now)"
}
build="$(timed cargo test --locked --no-run --timings)"
cp "$CARGO_TARGET_DIR/cargo-timings/cargo-timing.html" "$work/timings.html"
cargo metadata --locked --format-version 1 --filter-platform "$(rustc -vV | sed -n 's/^host: //p')" \
    > "$work/metadata.json"
tests="$(timed cargo test --locked)"
cp "$work/log" "$work/tests.log"
touch src/model/scene/framing.rs
touched="$(timed cargo test --locked --no-run)"
edited_file=src/model/scene/framing.rs
grep -q "all its vertices are one point" "$edited_file" || { echo "$edited_file: the message to edit is gone" >&2; exit 1; }
sed -i 's/all its vertices are one point/all its vertices are a single point/' "$edited_file"
edited="$(timed cargo test --locked --no-run)"
size="$(du -sh "$CARGO_TARGET_DIR" | cut -f1)"

python3 - "$work/tests.log" "$revision" "$(nproc)" "$build" "$tests" "$touched" "$edited" "$size" \
    "$work/timings.html" "$work/metadata.json" > "$root/docs/tests/times.md" <<'PY'
import json, re, sys
log, revision, cores, build, tests, touched, edited, size, timings, metadata = sys.argv[1:]
runs, binary = [], None
for line in open(log):
    if m := re.match(r"\s*Running (.+?)( \(|$)", line):
        binary = m.group(1).strip()
    elif m := re.match(r"\s*Doc-tests (.+)$", line):
        binary = f"doc-tests {m.group(1).strip()}"
    elif m := re.match(r"test result: ok\. (\d+) passed; (\d+) failed; (\d+) ignored.*finished in ([\d.]+)s", line):
        runs.append((binary, int(m.group(1)), float(m.group(4))))
total = sum(n for _, n, _ in runs)
print(f"`docs/tests/make.sh`: a fresh clone of revision {revision}, an empty target folder, `CI=true`, no display,")
print(f"on {cores} cores.")
print()
print("| step | seconds |")
print("|---|---|")
print(f"| `cargo test --locked --no-run` (the build) | {build} |")
print(f"| `cargo test --locked` ({total} tests) | {tests} |")
print(f"| the two together | {int(build) + int(tests)} |")
print(f"| touch one source file, then `--no-run` | {touched} |")
print(f"| edit one message, then `--no-run` | {edited} |")
print()
print(f"The target folder after them: {size}. Each test binary's own time (libtest's):")
print()
print("| binary | tests | seconds |")
print("|---|---|---|")
for name, n, secs in runs:
    print(f"| {name} | {n} | {secs:.0f} |")

# The build's units (cargo's --timings): shadelab's own, then the dependencies, each crate's compile seconds
# summed over its units (library, build script, its run) and named by the direct dependencies that bring it in.
units = json.loads(re.search(r"const UNIT_DATA = (\[.*?\]);\n", open(timings).read(), re.S).group(1))
own = [u for u in units if u["name"] == "shadelab"]
deps = [u for u in units if u["name"] != "shadelab"]
deps_end = max(u["start"] + u["duration"] for u in deps)
own_cpu = sum(u["duration"] for u in own)
deps_cpu = sum(u["duration"] for u in deps)
meta = json.load(open(metadata))
names = {p["id"]: p["name"] for p in meta["packages"]}
graph = {n["id"]: [d["pkg"] for d in n["deps"]] for n in meta["resolve"]["nodes"]}
root = meta["resolve"]["root"]
brings = {}
for direct in graph[root]:
    seen, todo = set(), [direct]
    while todo:
        node = todo.pop()
        if node not in seen:
            seen.add(node)
            todo.extend(graph[node])
    for node in seen:
        brings.setdefault(names[node], set()).add(names[direct])
seconds, versions = {}, {}
for u in deps:
    seconds[u["name"]] = seconds.get(u["name"], 0.0) + u["duration"]
    versions.setdefault(u["name"], set()).add(u["version"])
what = {
    "": "the library",
    'shadelab "lib" (test)': "the library's unit tests",
    'suite "test" (test)': "the integration tests (tests/main.rs)",
    'shadelab "bin"': "the binary",
    "build-script": "build.rs, compiled",
}
print()
print(f"Where the build's {build} s go (`--timings`): {len(deps)} dependency units take {deps_cpu:.0f} s of compile")
print(f"time, {deps_cpu / int(cores):.0f} s on {cores} cores at best; the last ends at {deps_end:.0f} s. shadelab's own")
print(f"units take {own_cpu:.0f} s:")
print()
print("| shadelab's unit | starts at (s) | seconds |")
print("|---|---|---|")
for u in sorted(own, key=lambda u: u["start"]):
    target = u["target"].strip()
    name = "build.rs, run (the shaders compiled)" if u["mode"] == "run-custom-build" else what.get(target, target)
    if u["duration"] >= 0.5:
        print(f"| {name} | {u['start']:.0f} | {u['duration']:.0f} |")
print()
print("The dependencies that take longest to compile, and the direct dependencies that bring each in:")
print()
print("| crate | seconds | brought in by |")
print("|---|---|---|")
for name, secs in sorted(seconds.items(), key=lambda kv: -kv[1])[:20]:
    by = sorted(brings.get(name, {"?"}))
    label = name if len(versions[name]) == 1 else f"{name} ({len(versions[name])} versions)"
    print(f"| {label} | {secs:.0f} | {', '.join(by) if len(by) <= 4 else f'{len(by)} of them'} |")
PY
cat "$root/docs/tests/times.md"
