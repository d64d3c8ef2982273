#!/usr/bin/env bash
# stinr slurm on a real Slurm (docs/scale.md): this script starts a one-node cluster itself from
# Debian's packages (munge with a generated key, slurmctld and slurmd on 127.0.0.1 with a
# generated slurm.conf, in its own folder, as root), submits a simulated 64-frame video as 4
# shards, kills one running task (scancel --signal=KILL) and sends another the signal Slurm
# gives before a time limit, and checks that the merged output is cmp-identical to one process
# over every window and that both tasks resumed from their checkpoints. Every daemon it started
# is stopped by its pid, whatever happens.
#   slurm.sh STINR TMPDIR
# Ends with "slurm: N passed, N failed"; exit 77 (skipped) unless root with the packages.
set -u
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

if [ "$(id -u)" != 0 ]; then echo "slurm: skipped (the daemons run as root: run the tests as root)"; exit 77; fi
for p in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel; do
  command -v $p >/dev/null || { echo "slurm: skipped ($p missing: scripts/setup.sh installs munge slurmctld slurmd slurm-client)"; exit 77; }
done

pids=()
cleanup() {
  [ -n "${SLURM_CONF:-}" ] && scancel --quiet --user=root >/dev/null 2>&1
  sleep 1
  for pid in "${pids[@]}"; do pkill -TERM -P "$pid" 2>/dev/null; kill -TERM "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
  done
  if [ -n "${C:-}" ] && [ -d "$C" ]; then
    mkdir -p "$T/cluster_logs" && cp "$C"/*.log "$C"/*.out "$C"/slurm.conf "$T/cluster_logs/" 2>/dev/null
    rm -rf "$C"
  fi
}
trap cleanup EXIT
die() { bad "$*"; echo "slurm: $pass passed, $fail failed"; exit 1; }
# wait_for SECONDS TEST...: until TEST succeeds, or fail.
wait_for() {
  local n=$1
  shift
  for _ in $(seq 1 $((n * 5))); do "$@" && return 0; sleep 0.2; done
  return 1
}

# The cluster: munge, slurmctld and slurmd on free ports, every file in a short folder of its own
# (a Unix socket's path must stay under 108 bytes, which a deep build tree can pass); its logs
# are copied into $T/cluster_logs when the test ends, and the folder removed.
C=$(mktemp -d /tmp/stinr-slurm.XXXXXX) || { echo "slurm: cannot make a folder in /tmp"; exit 1; }
mkdir -p $C/state $C/spool && chmod 700 $C
mungekey -c -k $C/munge.key >/dev/null 2>&1 || die "mungekey failed"
munged -F -f --socket=$C/munge.sock --key-file=$C/munge.key --pid-file=$C/munged.pid --seed-file=$C/munged.seed \
  --log-file=$C/munged.log >$C/munged.out 2>&1 &
pids+=($!)
wait_for 10 test -S $C/munge.sock || die "munged did not start: $(tail -2 $C/munged.out)"
read -r p1 p2 < <(/usr/bin/python3 -c "
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(('127.0.0.1', 0))
print(*[x.getsockname()[1] for x in s])")
host=$(hostname -s)
cat >$C/slurm.conf <<EOF
ClusterName=stinrtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$p1
SlurmdPort=$p2
AuthType=auth/munge
AuthInfo=socket=$C/munge.sock
CredType=cred/munge
StateSaveLocation=$C/state
SlurmdSpoolDir=$C/spool
SlurmctldPidFile=$C/slurmctld.pid
SlurmdPidFile=$C/slurmd.pid
SlurmctldLogFile=$C/slurmctld.log
SlurmdLogFile=$C/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$C/slurm.conf
slurmctld -D -i -f $C/slurm.conf >$C/slurmctld.out 2>&1 &
pids+=($!)
slurmd -D -f $C/slurm.conf >$C/slurmd.out 2>&1 &
pids+=($!)
wait_for 30 sh -c 'sinfo -h -o %t 2>/dev/null | grep -q idle' || die "the node did not come up: $(tail -2 $C/slurmctld.log $C/slurmd.log 2>/dev/null)"
ok

# The video, and one process over every window (11 windows of 8 frames, overlapping by 2).
$S simulate --scene hydra --frames 64 --size 32 32 --photons 20 --seed 4 --out sim >/dev/null 2>&1 || die "cannot simulate"
A="--psf sim/psf.png --meas sim/meas --method inr --preset tiny --iters 1500 --warm-start 30 --window 8 --device cpu --save npy"
STINR_THREADS=1 $S reconstruct $A --out whole >/dev/null 2>err.txt || die "one process: $(tail -1 err.txt)"

# Refused before anything is submitted or written.
expect_refused() {  # PATTERN CMD...
  local pat=$1
  shift
  "$@" >out.txt 2>err.txt
  local rc=$?
  [ $rc = 2 ] && grep -Eq -- "$pat" err.txt && ok || bad "$* -> exit $rc: $(tail -1 err.txt) (expected '$pat')"
}
expect_refused "at most 11 shards.*nothing was submitted" $S slurm submit $A --out big --shards 12
expect_refused "--iters.*nothing was submitted" $S slurm submit ${A/--iters 1500/--iters -5} --out badopt --shards 2
expect_refused "sets the shards and checkpoints itself" $S slurm submit $A --shard 0/2 --out badshard --shards 2
# Every number and name the scripts carry (fixed 2026-12-25): out of range, or a character a shell or an
# #SBATCH line would read, refused by name; a submit that sbatch refuses leaves nothing behind.
expect_refused "--cpus-per-shard -1: must be in \[1, 4096\]" $S slurm submit $A --out v1 --shards 2 --cpus-per-shard -1
expect_refused "--checkpoint-every 0: must be in" $S slurm submit $A --out v1 --shards 2 --checkpoint-every 0
expect_refused "--checkpoint-every -7: must be in" $S slurm submit $A --out v1 --shards 2 --checkpoint-every -7
expect_refused "--warn-seconds -5: must be in" $S slurm submit $A --out v1 --shards 2 --warn-seconds -5
expect_refused "--max-restarts -1: must be in" $S slurm submit $A --out v1 --shards 2 --max-restarts -1
expect_refused "--partition 'debug\?touch injected': a Slurm partition name" $S slurm submit $A --out v1 --shards 2 --partition "$(printf 'debug\ntouch injected')"
expect_refused "--time '1:00; rm': a Slurm time limit" $S slurm submit $A --out v1 --shards 2 --time "1:00; rm"
expect_refused "--out .*v 1: the job scripts name it in #SBATCH lines" $S slurm submit $A --out "v 1" --shards 2
expect_refused "sbatch" $S slurm submit $A --out v2 --shards 2 -- --no-such-sbatch-option
[ ! -e v1.slurm ] && [ ! -e "v 1.slurm" ] && [ ! -e v2.slurm ] && [ ! -e v2 ] && [ ! -e injected ] && ok || bad "a refused submission left files: $(ls -d v*.slurm injected 2>&1 | tr '\n' ' ')"
[ ! -e big.slurm ] && [ ! -e badopt.slurm ] && [ ! -e badshard.slurm ] && [ -z "$(squeue -h)" ] && ok || bad "a refused submission left files or jobs"

# 4 shards; task 1 killed and task 2 signalled as before a time limit, each after a checkpoint.
$S slurm submit $A --out rec --shards 4 --checkpoint-every 100 >submit.txt 2>err.txt || die "submit: $(tail -1 err.txt)"
grep -q "4 shard(s) as job array" submit.txt && ok || bad "submit: $(cat submit.txt)"
expect_refused "holds a submission already" $S slurm submit $A --out rec --shards 4
task() { /usr/bin/python3 -c "import json; print(json.load(open('rec.slurm/submit.json'))['tasks'][$1])"; }
running() { [ "$(squeue -h -j "$1" -o %T 2>/dev/null)" = RUNNING ]; }
wait_for 60 test -d rec.slurm/shard_1.checkpoint || die "shard 1 wrote no checkpoint: $(tail -3 rec.slurm/shard_1.log)"
running "$(task 1)" || die "shard 1 is not running at its checkpoint (too fast to kill?)"
scancel --signal=KILL "$(task 1)"
wait_for 20 sh -c "$S slurm status rec | grep -q 'shard 1 .*cancelled.*checkpoint'" && ok || bad "status after the kill: $($S slurm status rec)"
wait_for 60 test -d rec.slurm/shard_2.checkpoint || die "shard 2 wrote no checkpoint"
if running "$(task 2)" && [ ! -f rec.slurm/shard_2/shard.json ]; then
  scancel --batch --signal=USR1 "$(task 2)"
  wait_for 30 grep -q "time limit near" rec.slurm/shard_2.log && ok || bad "shard 2 did not see the signal: $(tail -2 rec.slurm/shard_2.log)"
  # Slurm makes a requeued job wait (about two minutes) before it is eligible; the test lets it go at once.
  wait_for 30 sh -c "[ \"\$(squeue -h -j $(task 2) -o %T)\" = PENDING ]" && scontrol update jobid="$(task 2)" StartTime=now
else
  bad "shard 2 finished before it could be signalled"
fi
wait_for 300 test -f rec/run.json || die "no merge after 300 s: $($S slurm status rec); $(tail -3 rec.slurm/merge.log)"
ok

# The merged output is one process's, bit for bit (loss.csv but for its seconds; run.json aside).
d=""
for f in whole/*; do
  b=$(basename "$f")
  case "$b" in
    run.json) ;;
    loss.csv) cmp -s <(cut -d, -f1,2,4- "$f") <(cut -d, -f1,2,4- "rec/$b") || d="$d $b" ;;
    *) cmp -s "$f" "rec/$b" || d="$d $b" ;;
  esac
done
[ -z "$d" ] && ok || bad "merged against one process:$d differ"
# Both tasks resumed from their checkpoints, not from zero.
grep -Eq "resuming .*shard_1 from its checkpoint: step [1-9][0-9]*" rec.slurm/shard_1.log && ok || bad "shard 1 did not resume: $(grep -E 'restart|resum' rec.slurm/shard_1.log)"
grep -q "restart 1" rec.slurm/shard_1.log && ok || bad "shard 1 was not requeued"
grep -Eq "resuming .*shard_2 from its checkpoint: step [1-9][0-9]*" rec.slurm/shard_2.log && ok || bad "shard 2 did not resume: $(grep -E 'restart|resum|limit' rec.slurm/shard_2.log)"
grep -q "shard 1 .* requeued" rec.slurm/merge.log && ok || bad "the merge job did not requeue shard 1: $(cat rec.slurm/merge.log)"
$S slurm status rec >status.txt 2>&1
grep -q "4 of 4 shard(s) done, merged into rec/" status.txt && ok || bad "status: $(cat status.txt)"

echo "slurm: $pass passed, $fail failed"
[ $fail = 0 ]
