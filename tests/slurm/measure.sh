#!/usr/bin/env bash
# The numbers of docs/cluster.md "Measured on the local cluster": one dataset rendered in one
# process, as an array job of 1, 2 and 4 tasks on tools/slurm-local.sh's cluster
# (wall time from submission until the merge job has ended), and the merge on its own. The
# folders must come out the same bytes. Not a test: run it by hand on a quiet machine.
#
#   tests/slurm/measure.sh QUADFACE WORK [COUNT]    (COUNT samples of balanced-six, default 200)
set -euo pipefail
quadface=$1
work=$2
count=${3:-200}
source=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cluster=$work/cluster

"$source/tools/slurm-local.sh" stop "$cluster"
rm -rf "$work"
mkdir -p "$work"
trap '"$source/tools/slurm-local.sh" stop "$cluster"' EXIT
trap 'exit 1' INT TERM HUP
eval "$("$source/tools/slurm-local.sh" start "$cluster")"
sed "s/\"count\": 1000/\"count\": $count/" "$source/scenes/datasets/balanced-six.json" \
  > "$work/spec.json"

since() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'; }
wait_merge() { # merge job id
  for _ in $(seq 36000); do
    state=$(scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
    case $state in
      COMPLETED) return 0 ;;
      PENDING | RUNNING | COMPLETING | CONFIGURING) sleep 0.1 ;;
      *) echo "measure: merge job $1 ended $state" >&2 && exit 1 ;;
    esac
  done
  echo "measure: merge job $1 not done after an hour" >&2
  exit 1
}

echo "machine: $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg) before"
start=$EPOCHREALTIME
"$quadface" dataset "$work/spec.json" -o "$work/one-process" --quiet
echo "one process, no cluster: $(since "$start") s"

for shards in 1 2 4; do
  start=$EPOCHREALTIME
  out=$("$quadface" slurm "$work/spec.json" -o "$work/shards-$shards" --shards "$shards" --submit)
  [[ $out =~ merge\ job\ ([0-9]+) ]] || exit 1
  wait_merge "${BASH_REMATCH[1]}"
  echo "$shards shard(s), submission to merged: $(since "$start") s"
  diff -r --exclude=slurm "$work/one-process" "$work/shards-$shards" > /dev/null
done

start=$EPOCHREALTIME
"$quadface" slurm --merge "$work/shards-4" --shards 4 --quiet
echo "merge of $count samples on its own: $(since "$start") s"
echo "load $(cut -d' ' -f1-3 /proc/loadavg) after; every folder is the same bytes"
