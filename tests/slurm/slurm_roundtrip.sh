#!/bin/bash
# The Slurm round trip: starts a private single-node Slurm (Debian 12's slurmctld, slurmd and
# munge, installed when missing), runs a small sweep through bench/slurm_sweep.sh as a job array
# of 3 shards, and checks the merged folder equals the same sweep run here byte for byte. The
# daemons run from a temporary folder with their own configuration, state, socket and ports, so
# they cannot meet a Slurm or munge the machine already has; they are stopped on any exit.
#   tests/slurm/slurm_roundtrip.sh COBUILD
# Exit 0: identical; 1: a failure (said on stderr); 77: skipped (not root, and Slurm missing).
set -euo pipefail
COBUILD=$(realpath "${1:?usage: slurm_roundtrip.sh COBUILD}")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SCENE="$ROOT/scenes/construction.toml"
SWEEP=(--loss 0,0.5 --failures 0,1 --runs 3 --seed-base 7)
fail() { echo "slurm_roundtrip: FAIL: $*" >&2; exit 1; }
say() { echo "slurm_roundtrip: $*" >&2; }

packages=(slurmctld slurmd slurm-client munge)
if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null ||
   ! command -v sbatch > /dev/null || ! command -v munged > /dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    say "SKIP: Slurm is not installed and installing it needs root (bash run.sh setup)"
    exit 77
  fi
  say "installing ${packages[*]}"
  DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -qq --no-install-recommends \
    "${packages[@]}" > /dev/null || fail "apt-get install ${packages[*]} failed"
fi
[ "$(id -u)" -eq 0 ] || { say "SKIP: slurmd runs jobs as root here; run as root"; exit 77; }
id munge > /dev/null 2>&1 || fail "no munge user (the munge package makes it)"

T=$(mktemp -d /tmp/cobuild_slurm.XXXXXX)
chmod 755 "$T"
pids=()
cleanup() {
  local code=$?
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  if [ -f "$T/munge/munged.pid" ]; then kill "$(cat "$T/munge/munged.pid")" 2> /dev/null || true; fi
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
  done
  if [ "$code" -ne 0 ] && [ -d "$T/log" ]; then
    for log in "$T"/log/*.log "$T"/munge/munged.log "$T"/slurm/logs/*.log; do
      [ -f "$log" ] && { echo "---- $log" >&2; tail -n 20 "$log" >&2; }
    done
  fi
  rm -rf "$T"
  exit "$code"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# munge: a key of our own, its socket in T, run as the munge user.
mkdir -p "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$T/munge"
chmod 755 "$T/munge"  # the socket's folder: every client must reach it
chmod 600 "$T/munge/munge.key"
runuser -u munge -- munged --key-file="$T/munge/munge.key" --socket="$T/munge/munge.socket" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" \
  --seed-file="$T/munge/munged.seed" || fail "munged did not start"
for _ in $(seq 50); do [ -S "$T/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$T/munge/munge.socket" ] || fail "munged made no socket"

# Two free ports above the usual ones.
port_free() { ! (exec 3<> "/dev/tcp/127.0.0.1/$1") 2> /dev/null; }
ctld_port=0 d_port=0
for _ in $(seq 100); do
  p=$((20000 + RANDOM % 20000))
  port_free "$p" && port_free $((p + 1)) && { ctld_port=$p; d_port=$((p + 1)); break; }
done
[ "$ctld_port" -ne 0 ] || fail "no free ports"

node=$(hostname -s)
mkdir -p "$T/etc" "$T/state" "$T/spool" "$T/log"
export SLURM_CONF="$T/etc/slurm.conf"
cat > "$SLURM_CONF" << EOF
ClusterName=cobuildci
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" > "$T/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" > "$T/log/slurmd.out" 2>&1 &
pids+=($!)
ready=""
for _ in $(seq 150); do
  state=$(timeout 5 sinfo -h -n "$node" -o %T 2> /dev/null || true)
  case "$state" in idle*|mixed*|allocated*) ready=1; break ;; esac
  for pid in "${pids[@]}"; do kill -0 "$pid" 2> /dev/null || fail "a Slurm daemon exited"; done
  sleep 0.2
done
[ -n "$ready" ] || fail "the node did not become idle within 30 s (state '$state')"
say "Slurm up on $node (ports $ctld_port, $d_port)"

start=$(date +%s)
"$COBUILD" sweep "$SCENE" "${SWEEP[@]}" --quiet --out "$T/local" > /dev/null ||
  fail "the local sweep failed"
timeout 120 bash "$ROOT/bench/slurm_sweep.sh" -n 3 -o "$T/slurm" -b "$COBUILD" -- \
  "$SCENE" "${SWEEP[@]}" > "$T/log/slurm_sweep.out" 2>&1 ||
  { cat "$T/log/slurm_sweep.out" >&2; fail "bench/slurm_sweep.sh failed or took over 120 s"; }
for k in 1 2 3; do
  [ -f "$T/slurm/shard_$k/manifest.json" ] || fail "shard $k wrote no manifest"
  grep -q "\"index\": $k," "$T/slurm/shard_$k/manifest.json" || fail "shard $k is not shard $k"
done
for file in runs.csv violations.csv table3.md scene.toml; do
  cmp "$T/local/$file" "$T/slurm/merged/$file" ||
    fail "$file of the merged job array differs from the local sweep's"
done
say "OK: 3 array tasks merged equal the local sweep ($(($(wc -l < "$T/local/runs.csv") - 1)) runs, $(($(date +%s) - start)) s)"
