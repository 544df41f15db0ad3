#!/bin/bash
# A real single-node Slurm on loopback (Debian's slurm-wlm and munge, started here, stopped at
# the end): a four-task job array of scripts/slurm-sequence.sh over the bundled terrain's first
# 200 vertices, then pbrt-vismap verify and a byte-for-byte comparison with a single run; then
# the array again, which resumes (nothing left to render), and a damaged shard repaired by a
# rerun. Exit 77 (ctest: skipped) with the reason where a prerequisite is missing (not root, Slurm
# or munge not installed), a failure instead where PBRT_REQUIRE_ALL is set (CI and the project's
# machines, where scripts/install-deps.sh installs them). Daemons that do not start with the
# configuration written here, or a node that does not come up, are failures everywhere.
#
# usage: test_slurm.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
src=$2
pbrt=$build/bin/pbrt
vismap=$build/bin/pbrt-vismap

skip() {
  if [ -n "${PBRT_REQUIRE_ALL:-}" ] && [ "${PBRT_REQUIRE_ALL}" != 0 ]; then
    echo "FAILED: $* (PBRT_REQUIRE_ALL is set, so a missing prerequisite fails)"
    exit 1
  fi
  echo "SKIPPED: $* (PBRT_REQUIRE_ALL=1 makes this a failure)"
  exit 77
}
fail() {
  echo "FAILED: $*"
  for log in "$T"/*.log; do [ -f "$log" ] && { echo "--- $log"; tail -20 "$log"; }; done
  exit 1
}

[ "$(id -u)" = 0 ] || skip "needs root to start munged, slurmctld and slurmd"
for tool in munged slurmctld slurmd sbatch sinfo squeue; do
  command -v "$tool" >/dev/null ||
    skip "$tool is not installed (scripts/install-deps.sh installs slurm-wlm and munge)"
done

T=$(mktemp -d /tmp/pbrt-slurm.XXXXXX)
cleanup() {
  scancel --user=root >/dev/null 2>&1
  pids=""
  for pid in "$T"/slurmd.pid "$T"/slurmctld.pid "$T"/munge/munged.pid; do
    [ -f "$pid" ] && pids="$pids $(cat "$pid")"
  done
  # The daemons started here, by pid file or, before one is written, by their config path.
  pids="$pids $(pgrep -f "$T" 2>/dev/null | tr '\n' ' ')"
  for pid in $pids; do kill "$pid" 2>/dev/null; done
  for _ in $(seq 20); do
    alive=""
    for pid in $pids; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ -z "$alive" ] && break
    sleep 0.25
  done
  for pid in $pids; do kill -9 "$pid" 2>/dev/null; done
  rm -rf "$T"
}
trap cleanup EXIT

# munge, with its own key and socket.
mkdir -p "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
munged --force --key-file="$T/munge/munge.key" --socket="$T/munge/munge.socket" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/munge.log" \
  --seed-file="$T/munge/seed" >/dev/null 2>&1 || fail "munged does not start: $(tail -3 "$T/munge.log" 2>/dev/null)"

ports=$(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1",0)) for x in s]
print(" ".join(str(x.getsockname()[1]) for x in s))')
set -- $ports
mkdir -p "$T/state" "$T/spool"
cat > "$T/slurm.conf" <<CONF
ClusterName=pbrttest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$1
SlurmdPort=$2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm.conf
slurmctld -f "$SLURM_CONF" >/dev/null 2>&1 || fail "slurmctld does not start: $(tail -3 "$T/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" -N localhost >/dev/null 2>&1 || fail "slurmd does not start: $(tail -3 "$T/slurmd.log" 2>/dev/null)"
for _ in $(seq 240); do
  state=$(sinfo -h -o %t 2>/dev/null | head -1)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the Slurm node did not come up (state '${state:-none}'): $(tail -3 "$T/slurmd.log" 2>/dev/null)"

scene=$src/scenes/default.pbrt
frames=0:200

# The reference: one run.
mkdir -p "$T/single"
(cd "$T/single" && "$pbrt" --quiet --frames $frames "$scene") || fail "the single run failed"

# The array: four shards.
PBRT=$pbrt timeout 200 sbatch --wait --array=0-3 --output="$T/task-%a.log" \
  "$src/scripts/slurm-sequence.sh" "$scene" "$T/shards" --frames $frames >/dev/null ||
  fail "the job array failed"
"$vismap" verify "$T/shards" > "$T/verify.log" || fail "verify found frames to rerun"
cat "$T/verify.log"
single=$(cd "$T/single" && ls *.vismap | sort)
sharded=$(cd "$T/shards" && ls *.vismap | sort)
[ "$(echo "$single" | wc -w)" = 200 ] || fail "the single run wrote $(echo "$single" | wc -w) vismaps, not 200"
[ "$single" = "$sharded" ] || fail "the shards wrote other files than the single run"
for f in $single; do
  cmp -s "$T/single/$f" "$T/shards/$f" || fail "$f differs from the single run's"
done
echo "4 shards: $(echo "$single" | wc -l) files, byte-identical to a single run"

# A damaged shard: a file lost, one corrupted; verify names them; the array again (as a
# requeue would run it) resumes and renders only those.
rm "$T/shards/default.60.vismap"
printf 'x' >> "$T/shards/default.130.vismap"
if "$vismap" verify "$T/shards" > "$T/verify2.log"; then fail "verify missed the damage"; fi
grep -q "frames to rerun: 60, 130" "$T/verify2.log" || fail "verify did not name frames 60 and 130: $(cat "$T/verify2.log")"
PBRT=$pbrt timeout 200 sbatch --wait --array=0-3 --output="$T/task2-%a.log" \
  "$src/scripts/slurm-sequence.sh" "$scene" "$T/shards" --frames $frames >/dev/null ||
  fail "the second job array failed"
"$vismap" verify "$T/shards" || fail "verify after the rerun"
for f in $single; do
  cmp -s "$T/single/$f" "$T/shards/$f" || fail "$f differs after the rerun"
done
grep -q $'frame\t60\trendered' "$T/shards/shard-1-of-4.manifest" || fail "frame 60 was not rerendered"
grep -q $'frame\t61\tresumed' "$T/shards/shard-1-of-4.manifest" || fail "frame 61 was rendered again"
echo "rerun: the two damaged frames rendered again, the rest resumed"
exit 0
