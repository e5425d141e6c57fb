#!/bin/sh
# The nightly validation: runs the full `sphlab validate` into a dated folder, compares it with
# the previous night's report, and points `latest` at it. For a scheduler, e.g. cron:
#   30 2 * * *  cd /path/to/sphlab && validate/nightly.sh >> output/nightly/cron.log 2>&1
# Usage: validate/nightly.sh [--sphlab build/sphlab] [--root output/nightly] [--keep 30]
#                            [-- extra sphlab validate arguments, e.g. --quick]
# Writes ROOT/YYYY-MM-DD/{report.html,report.json,junit.xml,validate.log}. Exit status: that of
# `sphlab validate` (0 every check passed, 1 a check failed, 2 bad input), so a CI job goes red.
set -eu
sphlab=build/sphlab
root=output/nightly
keep=30
while [ $# -gt 0 ]; do
  case "$1" in
    --sphlab) sphlab=$2; shift 2 ;;
    --root) root=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "nightly.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -x "$sphlab" ] || { echo "nightly.sh: no program at $sphlab (build first)" >&2; exit 2; }

day=$(date -u +%Y-%m-%d)
out="$root/$day"
mkdir -p "$root"
# The latest earlier report, if any, to compare with.
previous=$(ls -d "$root"/????-??-?? 2>/dev/null | grep -v "/$day\$" | sort | tail -n 1 || true)
set -- validate --out "$out" "$@"
if [ -n "$previous" ] && [ -f "$previous/report.json" ]; then
  set -- "$@" --compare "$previous/report.json"
fi
mkdir -p "$out"
status=0
"$sphlab" "$@" > "$out/validate.log" 2>&1 || status=$?
ln -sfn "$day" "$root/latest"
# Keep the newest $keep dated folders.
ls -d "$root"/????-??-?? | sort | head -n -"$keep" | while read -r old; do rm -rf "$old"; done
tail -n 3 "$out/validate.log"
exit $status
