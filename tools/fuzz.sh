#!/bin/sh
# Fuzzes heliotrope's libFuzzer targets (fuzz/*.cc) for a given time each, from the
# committed seed corpus (fuzz/corpus/NAME). Needs Debian's clang-14 and libclang-rt-14-dev
# (tools/deps.sh installs them). New interesting inputs go to build/fuzz/fuzz/work/NAME;
# a crash or failed property stops that target and leaves its input in
# build/fuzz/fuzz/NAME_fuzz-crash-*; reproduce it with `build/fuzz/fuzz/NAME_fuzz FILE`.
#
#   tools/fuzz.sh [SECONDS] [NAME...]     NAME: estimators, config, cases_csv (default: all)
#   tools/fuzz.sh 600                     ten minutes each
#   tools/fuzz.sh --merge                 add the work corpora's new coverage to fuzz/corpus
set -eu
cd "$(dirname "$0")/.."
seconds=60
merge=false
case "${1:-}" in
  --merge) merge=true; shift ;;
  ''|*[!0-9]*) ;;
  *) seconds=$1; shift ;;
esac
targets=${*:-"estimators config cases_csv"}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
status=0
for name in $targets; do
  bin=build/fuzz/fuzz/${name}_fuzz
  [ -x "$bin" ] || { echo "tools/fuzz.sh: no fuzz target $name (estimators, config, cases_csv)" >&2; exit 2; }
  work=build/fuzz/fuzz/work/$name
  mkdir -p "$work"
  if $merge; then
    "$bin" -merge=1 "fuzz/corpus/$name" "$work"
    continue
  fi
  echo "== $name: $seconds s" >&2
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build/fuzz/fuzz/${name}_fuzz-" "$work" "fuzz/corpus/$name" || status=1
done
exit $status
