#!/usr/bin/env bash
# Reruns committed experiments at this checkout's commit, from a clean
# worktree of it, one at a time, and compares each with its committed
# results/<EXPERIMENT>/seed0 byte for byte (the files git keeps, run.json
# aside). With --take, the rerun replaces the committed
# run: its files that git does not ignore are copied in, and committed files
# it no longer writes are removed. Commit them yourself, with the reports
# regenerated (`make reports`).
#
#   scripts/rerun_committed.sh [--take] [--binary PATH] EXPERIMENT...
#
# EXPERIMENT is a name under experiments/ (sim_reach_Obj_simdemo,
# leaderboard, ...). The binary (default target/release/o2a) must be built
# from this commit (`o2a --version` names it, and run.json records it under
# `builds`), so the worktree does not need a build of its own; vendor/ is
# linked into it, and O2A_DATA (unset: this checkout's ../shared/data) names
# the data. Run nothing else meanwhile: the times in run.json are the
# ones `scripts/thesis_time.py` adds up, and two runs at once double them.
# Exits 1 if any rerun differs from its committed run or fails.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
take=0 bin=target/release/o2a
while [ $# -gt 0 ]; do
  case $1 in
    --take) take=1; shift ;;
    --binary) bin=$2; shift 2 ;;
    -*) echo "$1: unknown option (--take, --binary PATH)" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || { echo "usage: $0 [--take] [--binary PATH] EXPERIMENT..." >&2; exit 2; }
commit=$(git rev-parse HEAD)
built=$("$bin" --version 2>/dev/null | sed -n 's/.*(built from \(.*\))$/\1/p')
[ "$built" = "$commit" ] || {
  echo "$bin is built from '${built:-unknown}', this checkout is at $commit: cargo build --release here (with crates/ and Cargo.* as committed), then rerun" >&2
  exit 2
}
for e in "$@"; do
  [ -f "experiments/$e.yaml" ] || { echo "experiments/$e.yaml: no such experiment file" >&2; exit 2; }
done
tmp=$(mktemp -d)
wt=$tmp/worktree out=$tmp/out
git worktree add -q --detach "$wt" "$commit" || exit 2
trap 'git worktree remove --force "$wt"; git worktree prune' EXIT
[ -d vendor ] && ln -s "$root/vendor" "$wt/vendor"
# Where it finds vendor/'s shared libraries (its rpath is relative).
mkdir -p "$wt/target/release" && cp "$bin" "$wt/target/release/o2a"
# The worktree lies elsewhere: it finds the data this checkout finds.
if [ -z "${O2A_DATA:-}" ] && [ -d "$root/../shared/data" ]; then
  export O2A_DATA=$(cd "$root/../shared/data" && pwd)
fi
status=0
for e in "$@"; do
  s=$(date +%s)
  if grep -q '^kind: *leaderboard' "experiments/$e.yaml"; then cmd=leaderboard; else cmd=run; fi
  (cd "$wt" && ./target/release/o2a $cmd "experiments/$e.yaml" --out "$out") > "$tmp/$e.log" 2>&1
  rc=$?
  if [ $rc -ne 0 ]; then
    echo "$e: FAILED (rc=$rc, log $tmp/$e.log)"; status=1; continue
  fi
  new=$out/$e/seed0 old=results/$e/seed0
  # The files a commit would hold (git ignores the checkpoints, vectors and
  # weights), run.json aside: on one side only, or different.
  { (cd "$new" && find . -type f -printf '%P\n'); [ -d "$old" ] && (cd "$old" && find . -type f -printf '%P\n'); } |
    sort -u | while read -r f; do
      [ "$f" = run.json ] && continue
      git check-ignore -q "$old/$f" && continue
      cmp -s "$old/$f" "$new/$f" 2>/dev/null || echo "$f"
    done > "$tmp/$e.diff"
  n=$(wc -l < "$tmp/$e.diff")
  if [ "$n" -eq 0 ]; then verdict="byte-identical to $old"; else verdict="$n files differ from $old ($tmp/$e.diff)"; status=1; fi
  echo "$e: $verdict; $(( $(date +%s) - s )) s"
  if [ $take -eq 1 ]; then
    mkdir -p "$old"
    (cd "$new" && find . -type f -printf '%P\n') | while read -r f; do
      git check-ignore -q "$old/$f" && continue
      mkdir -p "$(dirname "$old/$f")" && cp "$new/$f" "$old/$f"
    done
    git ls-files "$old" | while read -r f; do
      [ -e "$new/${f#"$old"/}" ] || git rm -q "$f"
    done
  fi
done
echo "outputs and logs in $tmp"
exit $status
