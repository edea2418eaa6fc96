#!/usr/bin/env bash
# A real Slurm cluster on this host renders the demo season (docs/seasons.md).
#
# Brings up munged + slurmctld + two slurmd "nodes" (one CPU each) from
# Debian's packages, on loopback only, everything under one temporary folder,
# and stops and removes all of it on exit (a trap). Then, through the cluster:
#   1. a 4-task job array from `beeview season slurm` gives exactly the frames
#      of a single-process render (byte-identical), and `season verify` passes;
#      a deliberately deleted frame makes verify fail and name it;
#   2. SIGKILL of a running shard, then `scontrol requeue` of that array task;
#   3. SIGKILL of another shard, then `sbatch --array=k` of only that index;
#      after 2 and 3 the frame set is complete and identical, no temporary is
#      left, and verify passes.
# If Slurm cannot start here, the test says why and fails (it is never skipped).
#
# Usage: season_on_slurm.sh BEEVIEW_EXE SOURCE_DIR
# Needs root (slurmd runs the tasks as their user) and the packages slurmctld,
# slurmd, slurm-client and munge (scripts/install-deps.sh installs them).
set -euo pipefail
BEEVIEW=$1
SRC=$2
SHARDS=4

fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "== $* ($(( $(date +%s) - T0 )) s)"; }
T0=$(date +%s)

[ "$(id -u)" -eq 0 ] || fail "the local Slurm cluster needs root (slurmd); run the tests as root"
for c in pgrep ps munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$c" >/dev/null || fail "Slurm is not installed ('$c' not found): run scripts/install-deps.sh"
done

BASE=$(mktemp -d /tmp/beeview-slurm.XXXXXX)
chmod 755 "$BASE"  # munged requires o+x on its socket's folders
export SLURM_CONF=$BASE/slurm.conf
export BEEVIEW_CACHE_DIR=$BASE/cache
MUNGE_SOCKET=$BASE/munge/munge.socket.2

alive() { [ -e "/proc/$1" ] && [ "$(ps -o stat= -p "$1" 2>/dev/null | cut -c1)" != Z ]; }

show_logs() {
  for f in "$BASE"/log/*.log "$BASE"/munge/munged.log; do
    [ -f "$f" ] && { echo "--- tail of $f"; tail -n 15 "$f"; }
  done
  for f in "$BASE"/t*/logs/*.out; do
    [ -f "$f" ] && { echo "--- tail of $f"; tail -n 5 "$f"; }
  done
}

cleanup() {
  local rc=$?
  set +e
  [ -n "${WATCHDOG:-}" ] && kill $(pgrep -P "$WATCHDOG") "$WATCHDOG" 2>/dev/null  # the subshell and its sleep
  [ $rc -ne 0 ] && [ -d "$BASE/log" ] && show_logs >&2
  if [ -f "$BASE/run/slurmctld.pid" ]; then
    scancel --user="$(id -un)" 2>/dev/null  # first: slurmstepd outlives `scontrol shutdown`
    scontrol shutdown 2>/dev/null
  fi
  [ -S "$MUNGE_SOCKET" ] && munged -s --socket="$MUNGE_SOCKET" 2>/dev/null
  local pids=()
  for f in "$BASE"/run/*.pid "$BASE"/munge/munged.pid; do [ -f "$f" ] && pids+=("$(cat "$f")"); done
  for p in $(pgrep -x slurmstepd); do grep -qz "SLURM_CONF=$SLURM_CONF" "/proc/$p/environ" 2>/dev/null && pids+=("$p"); done
  for p in $(pgrep -f "$BASE/"); do [ "$p" != $$ ] && pids+=("$p"); done
  local left=()
  for _ in $(seq 50); do  # 5 s for a clean exit, then SIGKILL
    left=()
    for p in "${pids[@]}"; do alive "$p" && left+=("$p"); done
    [ ${#left[@]} -eq 0 ] && break
    sleep 0.1
  done
  for p in "${left[@]}"; do kill -KILL "$p" 2>/dev/null; done
  rm -rf "$BASE"
  exit $rc
}
trap cleanup EXIT
trap 'echo "FAIL: interrupted or past the 8-minute deadline" >&2; exit 1' INT TERM
# A deadline well inside CTest's 900 s, so that the trap (not CTest's kill) stops the cluster.
# Every wait below is bounded too (timeout, polling limits), since bash runs the trap only
# between commands.
( sleep 480; kill -TERM $$ 2>/dev/null ) &
WATCHDOG=$!

# Free loopback ports for slurmctld and the two slurmd (tests may run concurrently).
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }  # nothing accepts a connection
PORT=0
for _ in $(seq 50); do
  p=$(( 20000 + RANDOM % 12000 ))  # below the ephemeral ports (32768 and up)
  if port_free "$p" && port_free $((p + 1)) && port_free $((p + 2)); then PORT=$p; break; fi
done
[ "$PORT" -ne 0 ] || fail "no three free loopback ports found"

# --- munge ----------------------------------------------------------------
mkdir -p "$BASE"/{munge,state,run,log,spool/n1,spool/n2}
chmod 755 "$BASE/munge"
mungekey -c -k "$BASE/munge/munge.key" -b 1024 >/dev/null 2>&1 || fail "mungekey could not create a key"
munged --socket="$MUNGE_SOCKET" --key-file="$BASE/munge/munge.key" --log-file="$BASE/munge/munged.log" \
  --pid-file="$BASE/munge/munged.pid" --seed-file="$BASE/munge/munged.seed" ||
  fail "Slurm cannot start on this machine: munged did not start (see above)"
munge -S "$MUNGE_SOCKET" -n | unmunge -S "$MUNGE_SOCKET" >/dev/null ||
  fail "Slurm cannot start on this machine: munge's self-test failed"

# --- Slurm: one controller, two one-CPU nodes, loopback only ---------------
HOST=$(hostname -s)
# slurmctld binds to its host name's address: without one (a bare chroot has
# no /etc/hosts) every Slurm command would wait minutes for it.
getent hosts "$HOST" >/dev/null ||
  fail "Slurm cannot start on this machine: its host name '$HOST' does not resolve (add '127.0.0.1 $HOST' to /etc/hosts)"
cat >"$SLURM_CONF" <<EOF
ClusterName=beeviewtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET,cred_expire=10
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
StateSaveLocation=$BASE/state
SlurmdSpoolDir=$BASE/spool/%n
SlurmctldPidFile=$BASE/run/slurmctld.pid
SlurmdPidFile=$BASE/run/slurmd-%n.pid
SlurmctldLogFile=$BASE/log/slurmctld.log
SlurmdLogFile=$BASE/log/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MailProg=/bin/true
MpiDefault=none
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
SlurmdTimeout=10
NodeName=n1 NodeHostname=$HOST NodeAddr=127.0.0.1 Port=$((PORT + 1)) CPUs=1 Boards=1 SocketsPerBoard=1 CoresPerSocket=1 ThreadsPerCore=1 RealMemory=1000
NodeName=n2 NodeHostname=$HOST NodeAddr=127.0.0.1 Port=$((PORT + 2)) CPUs=1 Boards=1 SocketsPerBoard=1 CoresPerSocket=1 ThreadsPerCore=1 RealMemory=1000
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
# No cgroups needed (containers, chroots and CI runners often have none): the
# v1 plugin named outright skips the autodetection that needs /sys/fs/cgroup,
# and nothing above (linuxproc, task/none, no accounting) creates a cgroup.
cat >"$(dirname "$SLURM_CONF")/cgroup.conf" <<EOF
CgroupPlugin=cgroup/v1
CgroupAutomount=no
EOF
slurmctld || fail "Slurm cannot start on this machine: slurmctld did not start"
slurmd -N n1 && slurmd -N n2 || fail "Slurm cannot start on this machine: slurmd did not start"
for _ in $(seq 100); do
  [ "$(sinfo -h -N -o %T 2>/dev/null | grep -c '^idle$')" = 2 ] && break
  sleep 0.2
done
[ "$(sinfo -h -N -o %T | grep -c '^idle$')" = 2 ] ||
  fail "Slurm cannot start on this machine: the two nodes are not idle after 20 s ($(sinfo -h -N -o '%N %T' | tr '\n' ' '))"
step "cluster up: slurmctld on 127.0.0.1:$PORT, nodes n1 n2 idle"

# --- the season: the demo season on a small demo terrain --------------------
"$BEEVIEW" demo-scene --out "$BASE/scene" --triangles 20000 --texture-px 256 >/dev/null 2>&1 ||
  fail "beeview demo-scene failed"
make_season() {  # folder: a copy of data/seasons/demo whose scene is $BASE/scene
  mkdir -p "$1"
  cp "$SRC/data/seasons/demo/"{hive_approach.csv,circling.csv} "$1/"
  sed "s|\"flights\"|\"scene\": \"$BASE/scene/scene.obj\", \"flights\"|" "$SRC/data/seasons/demo/season.json" >"$1/season.json"
}
no_temporaries() { ! find "$1" -name '*.tmp*' | grep -q .; }
same_frames() {  # every frame of ref/out, and no other, byte-identical in $1/out; the same flight.json
  diff -r -x flight.json "$BASE/ref/out" "$1/out" >/dev/null || { diff -rq -x flight.json "$BASE/ref/out" "$1/out" | head; return 1; }
  local f
  for f in "$BASE"/ref/out/*/flight.json; do  # equal but for the track's path (ref/ versus $1/)
    cmp -s <(sed "s|$BASE/ref/|SEASON/|g" "$f") <(sed "s|$1/|SEASON/|g" "$1/out/${f#"$BASE/ref/out/"}") ||
      { echo "flight.json differs: ${f#"$BASE/ref/out/"}"; return 1; }
  done
}
verify() { "$BEEVIEW" season verify "$1/season.json" >"$1/verify.txt" 2>&1; }

make_season "$BASE/ref"
"$BEEVIEW" season render "$BASE/ref/season.json" --shard 0/1 >"$BASE/ref/render.txt" 2>&1 ||
  fail "the single-process reference render failed: $(cat "$BASE/ref/render.txt")"
FRAMES=$(find "$BASE/ref/out" -name 'frame_*.png' | wc -l)
[ "$FRAMES" -ge 60 ] || fail "the demo season has $FRAMES frames, expected >= 60"
step "reference: $FRAMES frames in one process ($(tail -n 1 "$BASE/ref/render.txt"))"

job_script() {  # folder -> the sbatch script, written by beeview season slurm
  mkdir -p "$1"
  "$BEEVIEW" season slurm "$1/season.json" --shards $SHARDS --cpus-per-task 1 -o "$1/job.sbatch" >/dev/null ||
    fail "beeview season slurm failed"
  grep -q "^#SBATCH --array=0-$((SHARDS - 1))$" "$1/job.sbatch" || fail "job.sbatch has no --array=0-$((SHARDS - 1))"
  grep -q '^#SBATCH --requeue$' "$1/job.sbatch" || fail "job.sbatch has no --requeue"
}
state_of() { scontrol -o show job "$1" 2>/dev/null | grep -oE 'JobState=[A-Z_]+' | head -n 1 | cut -d= -f2; }
restarts_of() { scontrol -o show job "$1" 2>/dev/null | grep -oE 'Restarts=[0-9]+' | head -n 1 | cut -d= -f2; }
wait_job_gone() {  # job id, seconds: until no task of it is pending or running
  for _ in $(seq $(( $2 * 5 ))); do
    squeue -h -j "$1" 2>/dev/null | grep -q . || return 0
    sleep 0.2
  done
  fail "job $1 still queued or running after $2 s: $(squeue -h -j "$1" -o '%i %T %R' | tr '\n' ';')"
}
wait_state() {  # task (jid_k), state, seconds
  for _ in $(seq $(( $3 * 5 ))); do
    [ "$(state_of "$1")" = "$2" ] && return 0
    sleep 0.2
  done
  fail "task $1 is $(state_of "$1"), not $2, after $3 s"
}
# SIGKILL array task k of job jid while it renders: after its first 10 frames
# (its progress line in the log), well before its last.
kill_mid_shard() {  # folder, jid, k
  local log="" pid=""
  for _ in $(seq 600); do
    log=$(ls "$1"/logs/*-"$2"_"$3".out 2>/dev/null || true)
    [ -n "$log" ] && grep -q "shard $3/$SHARDS: 10/" "$log" && break
    sleep 0.05
  done
  [ -n "$log" ] && grep -q "shard $3/$SHARDS: 10/" "$log" || fail "task $2_$3 did not reach its 10th frame in 30 s"
  pid=$(pgrep -f -- "$1/season.json --shard $3/$SHARDS" | head -n 1 || true)
  [ -n "$pid" ] || fail "task $2_$3 finished before it could be killed (shards too short)"
  kill -KILL "$pid" 2>/dev/null || fail "task $2_$3 finished before it could be killed (shards too short)"
  grep -q "^shard $3/$SHARDS: " "$log" && fail "task $2_$3 had already finished when it was killed"
  echo "   killed task $2_$3 (pid $pid) after: $(grep -o "shard $3/$SHARDS: [0-9]*/[0-9]* frames" "$log" | tail -n 1)"
}

# --- 1. a 4-task job array gives the frames of one process ------------------
make_season "$BASE/t1"
job_script "$BASE/t1"
timeout 240 sbatch --wait --quiet "$BASE/t1/job.sbatch" || fail "the job array failed or took over 240 s (exit $?)"
same_frames "$BASE/t1" || fail "t1: the job array's frames differ from the single-process render"
no_temporaries "$BASE/t1" || fail "t1: temporaries left: $(find "$BASE/t1" -name '*.tmp*')"
verify "$BASE/t1" || fail "t1: season verify failed: $(cat "$BASE/t1/verify.txt")"
step "1. 4-task array: $FRAMES frames byte-identical to one process; verify passes"
rm "$BASE/t1/out/circling/frames/frame_000004.png"
verify "$BASE/t1" && fail "season verify passed with a deleted frame"
grep -q "out/circling/frames/frame_000004.png: missing" "$BASE/t1/verify.txt" ||
  fail "season verify did not name the deleted frame: $(cat "$BASE/t1/verify.txt")"
step "1. a deleted frame: season verify exits 1 and names it"

# --- 2. SIGKILL a running shard, then scontrol requeue it --------------------
make_season "$BASE/t2"
job_script "$BASE/t2"
JID=$(sbatch --parsable "$BASE/t2/job.sbatch") || fail "t2: sbatch failed"
kill_mid_shard "$BASE/t2" "$JID" 1
wait_state "${JID}_1" FAILED 30
verify "$BASE/t2" && fail "t2: season verify passed although task 1 was killed"
scontrol requeue "${JID}_1" || fail "scontrol requeue ${JID}_1 failed"
wait_job_gone "$JID" 180
[ "$(state_of "${JID}_1")" = COMPLETED ] || fail "t2: requeued task ${JID}_1 ended $(state_of "${JID}_1")"
[ "$(restarts_of "${JID}_1")" = 1 ] || fail "t2: task ${JID}_1 has Restarts=$(restarts_of "${JID}_1"), expected 1"
for k in 0 2 3; do [ "$(state_of "${JID}_$k")" = COMPLETED ] || fail "t2: task ${JID}_$k ended $(state_of "${JID}_$k")"; done
same_frames "$BASE/t2" || fail "t2: frames after the requeue differ from the single-process render"
no_temporaries "$BASE/t2" || fail "t2: temporaries left: $(find "$BASE/t2" -name '*.tmp*')"
verify "$BASE/t2" || fail "t2: season verify failed: $(cat "$BASE/t2/verify.txt")"
step "2. SIGKILL + scontrol requeue: complete, identical, no temporary, verify passes"

# --- 3. SIGKILL another shard, then resubmit only its array index ------------
make_season "$BASE/t3"
job_script "$BASE/t3"
JID=$(sbatch --parsable "$BASE/t3/job.sbatch") || fail "t3: sbatch failed"
kill_mid_shard "$BASE/t3" "$JID" 2
wait_job_gone "$JID" 180
[ "$(state_of "${JID}_2")" = FAILED ] || fail "t3: killed task ${JID}_2 ended $(state_of "${JID}_2"), not FAILED"
verify "$BASE/t3" && fail "t3: season verify passed although task 2 was killed"
MISSING=$(grep -c ': missing$' "$BASE/t3/verify.txt" || true)
timeout 240 sbatch --wait --quiet --array=2 "$BASE/t3/job.sbatch" || fail "t3: the resubmitted index 2 failed or took over 240 s"
same_frames "$BASE/t3" || fail "t3: frames after the resubmit differ from the single-process render"
no_temporaries "$BASE/t3" || fail "t3: temporaries left: $(find "$BASE/t3" -name '*.tmp*')"
verify "$BASE/t3" || fail "t3: season verify failed: $(cat "$BASE/t3/verify.txt")"
step "3. SIGKILL + sbatch --array=2: $MISSING missing frames rendered; complete, identical, no temporary, verify passes"
echo "PASS: the demo season through a local Slurm cluster ($(( $(date +%s) - T0 )) s)"
