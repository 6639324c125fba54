#!/usr/bin/env bash
# Runs committed experiments with two o2a binaries on this machine and
# compares what they write byte for byte (every file but run.json, figures
# included): the check that a refactor changed no result.
#
#   scripts/compare_binaries.sh OLD_BINARY NEW_BINARY EXPERIMENT...
#
# EXPERIMENT is a name under experiments/ (e.g. graded_reach_push). Outputs go
# to a temporary folder (kept, and printed); exits 1 if any experiment differs.
# Also prints how many files differ from the committed results/<EXPERIMENT>,
# which another CPU changes in the last digits (README: "Every run writes").
set -uo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 3 ] || { echo "usage: $0 OLD_BINARY NEW_BINARY EXPERIMENT..." >&2; exit 2; }
old=$1 new=$2; shift 2
for b in "$old" "$new"; do [ -x "$b" ] || { echo "$b: not an executable o2a binary" >&2; exit 2; }; done
tmp=$(mktemp -d)
mkdir -p "$tmp/old" "$tmp/new"
status=0
for e in "$@"; do
  f=experiments/$e.yaml
  [ -f "$f" ] || { echo "$f: no such experiment file" >&2; exit 2; }
  s=$(date +%s)
  "$old" run "$f" --out "$tmp/old" --force > "$tmp/$e.old.log" 2>&1; a=$?
  "$new" run "$f" --out "$tmp/new" --force > "$tmp/$e.new.log" 2>&1; b=$?
  diff -r -x run.json -x checkpoints -x '*.lock' "$tmp/old/$e" "$tmp/new/$e" > "$tmp/$e.diff" 2>&1; d=$?
  c=$(diff -rq -x run.json -x checkpoints -x '*.lock' -x '*.png' -x '*.svg' -x '*.npy' -x weights.safetensors "results/$e" "$tmp/new/$e" 2>/dev/null | wc -l)
  verdict=identical; [ "$a$b$d" = "000" ] || { verdict=DIFFERENT; status=1; }
  echo "$e: old rc=$a, new rc=$b, $verdict (diff in $tmp/$e.diff); $c files differ from results/$e; $(( $(date +%s) - s )) s"
done
echo "outputs in $tmp"
exit $status
