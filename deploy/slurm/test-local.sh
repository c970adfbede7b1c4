#!/usr/bin/env bash
# The SLURM path run on a real scheduler: a one-node Slurm cluster on localhost runs the shipped
# deploy/slurm/sweep.sbatch as a 3-task job array, `airlube merge` combines the three shards, and
# the merged tables must be byte-identical to the unsharded run of the same sweep (the same
# script run outside Slurm as shard 0/1).
#
#   deploy/slurm/test-local.sh          (as root on Debian 12; .ci/run runs it)
#
# * Slurm and munge come from Debian's packages (slurm-wlm 22.05, munge 0.5) when missing:
#   apt-get, as root, with services kept from starting (policy-rc.d) while installing.
# * Everything else lives in one mktemp folder: the munge key, socket and log of a private munged,
#   the cluster's slurm.conf (its own ports; proctrack/linuxproc, task/none, no cgroups, no
#   accounting, so it runs unprivileged by cgroups in a container), the daemons' state and logs,
#   the job logs and the sweep outputs. The system's munge and Slurm configuration are not used.
# * On every exit the job is cancelled, the daemons this script started are stopped (by their
#   process ids) and the folder is removed (AIRLUBE_SLURM_KEEP=1 keeps the folder); the daemons'
#   logs are printed when something failed. Nothing is written into the repository.
# * Exit status: 0 passed; 1 failed; 77 cannot run here (Slurm missing and no apt-get or not root).
#
# The release binary is target/release/airlube, or under CARGO_TARGET_DIR when that is set (built
# with `cargo build --release` if missing).
set -euo pipefail

repo=$(cd "$(dirname "$0")/../.." && pwd)
say() { echo "slurm-test: $*" >&2; }
PATH="$PATH:/usr/sbin:/sbin"
TIMEOUT_S=${AIRLUBE_SLURM_TIMEOUT_S:-600}

tmp=""
pids=()
policy_made=0
jid=""
status=1
cleanup() {
  local rc=$?
  set +e
  if [ -n "$jid" ]; then scancel "$jid" 2>/dev/null; fi
  # Daemons in reverse start order: slurmd, slurmctld, munged.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill -TERM "${pids[i]}" 2>/dev/null
    for _ in $(seq 50); do kill -0 "${pids[i]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${pids[i]}" 2>/dev/null
    wait "${pids[i]}" 2>/dev/null
  done
  if [ "$policy_made" = 1 ]; then rm -f /usr/sbin/policy-rc.d; fi
  if [ -n "$tmp" ] && [ -d "$tmp" ]; then
    if [ "$status" != 0 ]; then
      for f in "$tmp"/log/* "$tmp"/jobs/*; do
        [ -f "$f" ] && { echo "----- ${f#"$tmp"/}"; tail -n 40 "$f"; } >&2
      done
    fi
    if [ "${AIRLUBE_SLURM_KEEP:-0}" = 1 ]; then say "kept $tmp"; else rm -rf "$tmp"; fi
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- Slurm and munge from Debian's packages -------------------------------------------------
missing() { for c in slurmctld slurmd sbatch squeue scontrol scancel munged; do
  command -v "$c" >/dev/null || return 0; done; return 1; }
if missing; then
  if ! command -v apt-get >/dev/null || [ "$(id -u)" != 0 ]; then
    say "cannot run here: Slurm and munge are not installed and installing them needs apt-get as root"
    exit 77
  fi
  say "installing slurm-wlm and munge from Debian's packages"
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d && chmod 755 /usr/sbin/policy-rc.d
    policy_made=1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
  if [ "$policy_made" = 1 ]; then rm -f /usr/sbin/policy-rc.d; policy_made=0; fi
  if missing; then say "slurm-wlm and munge were installed but a command is still missing"; exit 1; fi
fi

# Cargo's target folder: CARGO_TARGET_DIR when set (relative to the clone if relative), else
# the clone's target/.
target="${CARGO_TARGET_DIR:-target}"
case "$target" in /*) ;; *) target="$repo/$target" ;; esac
bin="$target/release/airlube"
if [ ! -x "$bin" ]; then
  say "building the release binary"
  (cd "$repo" && cargo build --release --quiet)
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/airlube-slurm.XXXXXX")
mkdir -p "$tmp"/{munge,log,state,spool,jobs,out}
chmod 700 "$tmp"

# --- munge: a private key, socket and daemon ------------------------------------------------
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
munged -F --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.log" >>"$tmp/log/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || { say "munged did not start"; exit 1; }
echo test | munge --socket="$socket" | unmunge --socket="$socket" >/dev/null \
  || { say "munge round trip failed"; exit 1; }

# --- a one-node cluster on localhost ----------------------------------------------------------
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ctld_port=""
for p in $(seq 16817 2 16899); do
  if port_free "$p" && port_free $((p + 1)); then ctld_port=$p; break; fi
done
[ -n "$ctld_port" ] || { say "no free port pair in 16817-16900"; exit 1; }
host=$(hostname -s)
# The node as slurmd sees the hardware (CPUs, sockets, cores, memory), named after the host.
node=$(slurmd -C | head -n 1)
case "$node" in NodeName=*) ;; *) say "slurmd -C printed no node line: $node"; exit 1 ;; esac
node="NodeName=$host ${node#* }"
export SLURM_CONF="$tmp/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=airlube-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$((ctld_port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/state/slurmctld.pid
SlurmdPidFile=$tmp/spool/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmdParameters=config_overrides
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=airlube Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
# In the foreground (-D) as children of this script, so that it can stop them by process id.
slurmctld -D -f "$SLURM_CONF" >>"$tmp/log/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >>"$tmp/log/slurmd.log" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 100); do
  if sinfo -h -N -o '%T' 2>/dev/null | grep -qx 'idle'; then up=1; break; fi
  sleep 0.2
done
[ "$up" = 1 ] || { say "the node did not come up idle: $(sinfo -h -N -o '%N %T %E' 2>&1)"; exit 1; }
say "cluster up: $(sinfo --version), $(munged --version 2>&1 | awk '{print $1}'), node $host, ports $ctld_port/$((ctld_port + 1))"

# --- the shipped job array, 3 tasks -----------------------------------------------------------
export PATH="$target/release:$PATH" OUT_ROOT="$tmp/out/sharded" AIRLUBE_SHARDS=3
start=$(date +%s)
jid=$(sbatch --parsable --array=0-2 --chdir="$repo" \
  --output="$tmp/jobs/airlube-sweep-%A_%a.out" "$repo/deploy/slurm/sweep.sbatch")
jid=${jid%%;*}
say "submitted job array $jid (3 tasks)"
while [ -n "$(squeue -h -j "$jid" -o '%i' 2>/dev/null)" ]; do
  if [ $(($(date +%s) - start)) -gt "$TIMEOUT_S" ]; then
    say "the job array did not finish in $TIMEOUT_S s"
    exit 1
  fi
  sleep 1
done
# Each task's final state and exit code, as the controller recorded them.
states=$(scontrol -o show job "$jid" | tr ' ' '\n' \
  | grep -E '^(ArrayTaskId|JobState|RunTime|ExitCode)=' | paste -d' ' - - - - | sort)
say "the array finished in $(($(date +%s) - start)) s:"
echo "$states" | sed 's/^/  /' >&2
n_ok=$(echo "$states" | grep -c 'JobState=COMPLETED .*ExitCode=0:0' || true)
[ "$n_ok" = 3 ] || { say "$n_ok of 3 array tasks completed with exit code 0"; exit 1; }
jid=""
for k in 0 1 2; do
  [ -f "$OUT_ROOT/shard-$k/shard.json" ] || { say "shard $k wrote no shard.json"; exit 1; }
done

# --- merge, and the unsharded run of the same script ------------------------------------------
airlube merge --out "$tmp/out/merged" "$OUT_ROOT"/shard-{0,1,2} >/dev/null
OUT_ROOT="$tmp/out/whole" AIRLUBE_SHARDS=1 SLURM_ARRAY_TASK_ID=0 \
  bash "$repo/deploy/slurm/sweep.sbatch" >"$tmp/jobs/unsharded.out" 2>&1
whole="$tmp/out/whole/shard-0"
failed=0
for f in samples.parquet samples.csv designs.parquet designs.csv summary.json robust.png robust.svg; do
  if cmp -s "$whole/$f" "$tmp/out/merged/$f"; then
    say "identical: $f ($(wc -c <"$whole/$f") bytes)"
  else
    say "DIFFERENT: $f (merged vs unsharded)"; failed=1
  fi
done
[ "$failed" = 0 ] || exit 1
rows=$(($(wc -l <"$whole/samples.csv") - 1))
say "passed: 3 Slurm array tasks merged = the unsharded sweep ($rows rows), byte for byte"
status=0
