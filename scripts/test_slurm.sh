#!/usr/bin/env bash
# The Slurm backend of `o2a sweep` on a real one-node cluster (run by .ci/run
# after the test suite; needs root and Debian's slurm-wlm and munge, which
# `make setup` installs):
#   1. starts munged, slurmctld and slurmd on localhost (2 CPUs) from a
#      generated slurm.conf, everything under one scratch folder;
#   2. runs experiments/sweeps/reach_smoke.yaml (4 cells) with the local
#      backend, then submits it with the Slurm backend and waits (bounded);
#   3. checks every Slurm cell finished with metrics byte-identical to the
#      local backend's;
#   4. submits it again into a second root, cancels one array task mid-run
#      (scancel, once its first checkpoint is written), checks `status` calls
#      it failed, `resubmit --failed` completes it by resuming, and its
#      metrics equal the local run's;
#   5. stops the daemons it started and removes the scratch folder, whatever
#      happened (trap).
# Prints the overhead per cell (submission to finished, against the local
# backend's time).
set -euo pipefail
cd "$(dirname "$0")/.."
O2A=${O2A:-target/release/o2a}
SWEEP=experiments/sweeps/reach_smoke.yaml
say() { printf 'test_slurm: %s\n' "$*"; }
fail() { say "FAIL: $*"; exit 1; }

for c in slurmctld slurmd munged sbatch squeue scancel setpriv; do
  command -v "$c" >/dev/null || fail "$c not found (make setup installs slurm-wlm and munge)"
done
[ "$(id -u)" -eq 0 ] || fail "needs root (slurmd and munged are started here)"
[ -x "$O2A" ] || fail "$O2A not built"
O2A=$(realpath "$O2A")

scratch=$(mktemp -d /tmp/o2a-slurm.XXXXXX)
chmod 755 "$scratch"
pids=()
cleanup() {
  set +e
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then
    scancel --user=root >/dev/null 2>&1
  fi
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 50); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.2
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  rm -rf "$scratch"
}
trap cleanup EXIT

host=$(hostname -s)
mkdir -p "$scratch"/{state,spool,log,munge}
chown munge:munge "$scratch/munge"
cat > "$scratch/slurm.conf" <<EOF
ClusterName=o2atest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CryptoType=crypto/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$scratch/log/jobcomp.txt
MailProg=/bin/true
ReturnToService=2
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$scratch/slurm.conf"

# munged on its own socket, as the munge user (setpriv keeps its PID ours).
sock="$scratch/munge/munge.socket"
setpriv --reuid=munge --regid=munge --init-groups \
  munged -F --socket="$sock" --pid-file="$scratch/munge/munged.pid" \
  --log-file="$scratch/munge/munged.log" --seed-file="$scratch/munge/seed" \
  2>"$scratch/munge/stderr.log" &
pids+=($!)
for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || fail "munged did not start: $(cat "$scratch/munge/munged.log" 2>/dev/null)"
# slurmctld and slurmd find munged through this option of slurm.conf.
echo "AuthInfo=socket=$sock" >> "$SLURM_CONF"
slurmctld -D -i -f "$SLURM_CONF" 2>"$scratch/log/slurmctld.stderr" &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" 2>"$scratch/log/slurmd.stderr" &
pids+=($!)
up=""
for _ in $(seq 100); do
  if sinfo -h -o '%t' 2>/dev/null | grep -q idle; then up=1; break; fi
  sleep 0.2
done
[ -n "$up" ] || fail "the node never became idle: $(tail -5 "$scratch/log/slurmctld.log" "$scratch/log/slurmd.log" 2>&1)"
say "cluster up: $(sinfo -h -o '%P %D %t %c')"

# --- local backend: the reference ---
t0=$(date +%s.%N)
"$O2A" sweep run "$SWEEP" --backend local --jobs 2 --root "$scratch/local" >/dev/null
t_local=$(awk "BEGIN {printf \"%.1f\", $(date +%s.%N) - $t0}")

wait_done() {  # root, bound in seconds
  local root=$1 bound=$2
  for _ in $(seq $((bound * 2))); do
    if "$O2A" sweep status "$SWEEP" --root "$root" | tail -1 | grep -q ': 4 done$'; then return 0; fi
    sleep 0.5
  done
  "$O2A" sweep status "$SWEEP" --root "$root"
  return 1
}

same_metrics() {  # root
  for i in 0 1 2 3; do
    a=$(ls "$scratch"/local/sweeps/reach_smoke/cell_$i/*/*/metrics.csv)
    b=$(ls "$1"/sweeps/reach_smoke/cell_$i/*/*/metrics.csv)
    cmp -s "$a" "$b" || fail "cell $i: $b differs from the local backend's $a"
  done
}

# --- Slurm backend ---
t0=$(date +%s.%N)
"$O2A" sweep run "$SWEEP" --backend slurm --root "$scratch/slurm"
wait_done "$scratch/slurm" 180 || fail "the Slurm sweep did not finish within 180 s"
t_slurm=$(awk "BEGIN {printf \"%.1f\", $(date +%s.%N) - $t0}")
same_metrics "$scratch/slurm"
say "4 cells on Slurm match the local backend byte for byte"
say "wall time: local backend (2 workers) ${t_local} s, Slurm (throttle 2) ${t_slurm} s; overhead per cell $(awk "BEGIN {printf \"%.2f\", ($t_slurm - $t_local) / 2}") s (4 cells, two at a time)"

# --- kill one array task mid-run, resubmit it ---
"$O2A" sweep run "$SWEEP" --backend slurm --root "$scratch/kill" >/dev/null
job=$(cut -f1 "$scratch/kill/sweeps/reach_smoke/jobs.tsv" | head -1)
ckpt="$scratch/kill/sweeps/reach_smoke/cell_0"
killed=""
for _ in $(seq 600); do
  if find "$ckpt" -name 'run*.bin' 2>/dev/null | grep -q .; then
    scancel "${job}_0"
    killed=1
    break
  fi
  sleep 0.05
done
[ -n "$killed" ] || fail "cell 0 never wrote a checkpoint to cancel it after"
say "cancelled array task ${job}_0 after its first checkpoint"
for _ in $(seq 100); do
  squeue -h -r -j "$job" -o '%i' | grep -q "^${job}_0$" || break
  sleep 0.2
done
# the other cells go on; wait for them, then cell 0 must be failed
for _ in $(seq 360); do
  n=$(squeue -h -r -j "$job" | wc -l)
  [ "$n" -eq 0 ] && break
  sleep 0.5
done
"$O2A" sweep status "$SWEEP" --root "$scratch/kill" | grep -E '^cell +0 +failed' \
  || fail "status does not call the cancelled cell failed: $("$O2A" sweep status "$SWEEP" --root "$scratch/kill")"
t0=$(date +%s.%N)
"$O2A" sweep resubmit "$SWEEP" --failed --root "$scratch/kill"
wait_done "$scratch/kill" 120 || fail "the resubmitted cell did not finish within 120 s"
grep -q '"resumed": [1-9]' "$scratch"/kill/sweeps/reach_smoke/cell_0/*/*/run.json \
  || fail "the resubmitted cell did not resume from its checkpoint"
t_resub=$(awk "BEGIN {printf \"%.1f\", $(date +%s.%N) - $t0}")
same_metrics "$scratch/kill"
say "the cancelled cell resumed and finished with the local backend's metrics (resubmission to done: ${t_resub} s)"
"$O2A" sweep collect "$SWEEP" --root "$scratch/kill" >/dev/null
[ "$(wc -l < "$scratch/kill/sweeps/reach_smoke/metrics.csv")" -gt 4 ] || fail "collect wrote no metrics"
say "passed"
