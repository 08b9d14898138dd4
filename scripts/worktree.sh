# Sourced by the measuring scripts that time other builds of shadelab beside this tree's (docs/bench/make.sh,
# docs/peer/residual.sh): a temporary folder $work holding a worktree $tree of a revision, removed on exit, and
# builds of that worktree in this tree's target folder (only shadelab itself is compiled again). Needs $root
# (the repository root) set.
target="$(realpath -m "${CARGO_TARGET_DIR:-$root/target}")"
work="$(mktemp -d)"
tree="$work/tree"
cleanup_worktree() {
    git -C "$root" worktree remove --force "$tree" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup_worktree EXIT

# Checks out REV into $tree.
worktree_at() {
    git -C "$root" worktree add --detach "$tree" "$1" >/dev/null
}

# Builds $tree as it is now into $work/NAME.
build_worktree() {
    (cd "$tree" && CARGO_TARGET_DIR="$target" cargo build --release --quiet)
    cp "$target/release/shadelab" "$work/$1"
}

# Builds this tree again, so the target folder's binary is its own once more.
rebuild_here() {
    (cd "$root" && touch build.rs && CARGO_TARGET_DIR="$target" cargo build --release --quiet)
}
