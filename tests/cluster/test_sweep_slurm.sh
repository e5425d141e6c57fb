#!/usr/bin/env bash
# The `cluster` test: a tiny Roche sweep run by the local backend (GNU parallel) and by the
# Slurm backend (a job array and an afterok collect job) gives the same sweep.csv, but for the
# wall times. Skipped (exit 77, ctest's SKIP_RETURN_CODE) when no Slurm controller answers:
# tests/cluster/slurm_localhost.sh start brings one up on this machine (SLURM_CONF defaults to
# its /tmp/sphlab-slurm/slurm.conf).
#   test_sweep_slurm.sh SPHLAB_BINARY SOURCE_DIR
set -u
sphlab=$1
source_dir=$2
if [ -z "${SLURM_CONF:-}" ] && [ -f /tmp/sphlab-slurm/slurm.conf ]; then
  export SLURM_CONF=/tmp/sphlab-slurm/slurm.conf
fi
if ! command -v scontrol >/dev/null || ! timeout 10 scontrol ping 2>/dev/null | grep -q UP; then
  echo "SKIP: no Slurm controller answers (scontrol ping, SLURM_CONF=${SLURM_CONF:-unset});" \
       "start one with tests/cluster/slurm_localhost.sh start and export SLURM_CONF"
  exit 77
fi
work=$(mktemp -d /tmp/sphlab-cluster-XXXXXX)
trap 'rm -rf "$work"' EXIT
export SPHLAB_CACHE=$work/cache
# Two members at once on one thread each in both backends: the same runs to the bit.
args=(sweep "$source_dir/scenes/roche.toml" --vary "bodies.moon.position=[11000,0,0],[22000,0,0]"
      --set resolution.particles=300 --set resolution.width=64 --set resolution.height=36
      --set time.end=0.3 --set output.interval=0.05 --jobs 2 --threads 2)
"$sphlab" "${args[@]}" --out "$work/local" || { echo "FAIL: the local sweep failed"; exit 1; }
"$sphlab" "${args[@]}" --out "$work/slurm" --backend slurm ||
  { echo "FAIL: the Slurm sweep was not submitted"; exit 1; }
# The collect job writes sweep.csv after every array task succeeded.
for _ in $(seq 600); do
  [ -f "$work/slurm/sweep.csv" ] && break
  sleep 0.5
done
if [ ! -f "$work/slurm/sweep.csv" ]; then
  echo "FAIL: no sweep.csv from the Slurm backend within 300 s"
  squeue
  cat "$work"/slurm/slurm/*.out 2>/dev/null | tail -20
  exit 1
fi
/usr/bin/python3 - "$work/local/sweep.csv" "$work/slurm/sweep.csv" <<'PY'
import csv, sys
def rows(path):
    table = list(csv.DictReader(open(path)))
    for row in table:
        row.pop("wall_seconds"); row.pop("message")
    return table
local, slurm = rows(sys.argv[1]), rows(sys.argv[2])
print("local:", local)
print("slurm:", slurm)
if local != slurm or not local or any(r["state"] != "done" for r in local):
    print("FAIL: the backends' sweep.csv differ (or a member is not done)")
    sys.exit(1)
print("PASS: local and Slurm sweep.csv agree on", len(local), "members")
PY
