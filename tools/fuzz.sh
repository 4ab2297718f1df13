#!/bin/sh
# Runs every libFuzzer target for FUZZ_SECONDS each (docs/fuzzing.md). Called by `make fuzz`.
#   tools/fuzz.sh BUILD_DIR SECONDS [TARGET...]
# Each target's corpus lives in BUILD_DIR/fuzz/corpus/<name> (kept between runs, so coverage
# accumulates); it is seeded from tests/fuzz/seeds/<name>, the real files of config/, scenarios/,
# tests/data/ and ../shared/data (cut to a few frames, so one execution stays fast), and every
# stored crash input. A crash stops the run with exit 1 and leaves the input in
# BUILD_DIR/fuzz/crashes/<name>/: add it to tests/fuzz/regressions/<name>/ with the fix.
# The last libFuzzer status line of each target (executions, cov, ft) is appended to
# BUILD_DIR/fuzz/summary.txt.
set -eu
build=$1
seconds=$2
shift 2
src=$(cd "$(dirname "$0")/.." && pwd)
shared=${ACA_SHARED_DIR:-$src/../shared}/data
targets=${*:-config_text scenario_text bvh cad60 utkinect fakenect can_master perception ukf}
out=$build/fuzz
mkdir -p "$out"
summary=$out/summary.txt
echo "# $(date -u +%Y-%m-%dT%H:%MZ) ${seconds} s each" >> "$summary"

# seed NAME FILE...: copies existing files into the corpus under their basename.
seed() {
  dir=$out/corpus/$1
  shift
  for f in "$@"; do [ -f "$f" ] && cp -f "$f" "$dir/" || true; done
}

# BVH with its hierarchy and only the first few frames of its motion.
cut_bvh() {
  awk -v keep=4 '
    /^Frames:/ { print "Frames: " keep; next }
    motion && /^Frame Time:/ { print; data = 1; next }
    /^MOTION/ { motion = 1 }
    data { if (n++ < keep) print; next }
    { print }' "$1"
}

prepare() {
  name=$1
  dir=$out/corpus/$name
  mkdir -p "$dir" "$out/crashes/$name"
  seed "$name" "$src"/tests/fuzz/seeds/"$name"/* "$src"/tests/fuzz/regressions/"$name"/*
  case $name in
    config_text) seed "$name" "$src"/config/*.toml "$src"/tests/data/bad_configs/*.toml ;;
    scenario_text) seed "$name" "$src"/scenarios/*.toml "$src"/tests/data/bad_scenarios/*.toml \
                     "$src"/tests/budget/*.toml ;;
    bvh) for f in "$shared"/mocap/cmu/*.bvh; do
           [ -f "$f" ] && cut_bvh "$f" > "$dir/$(basename "$f")"; done ;;
    cad60) for f in "$shared"/skeleton/cad60/[0-9]*.txt; do
             [ -f "$f" ] && head -n 6 "$f" > "$dir/$(basename "$f")"; done ;;
    utkinect) f=$shared/skeleton/utkinect/joints_s01_e01.txt
              [ -f "$f" ] && head -n 12 "$f" > "$dir/joints_s01_e01.txt" ;;
    fakenect) # INDEX text, NUL, then the one file every INDEX name gets: a real frame
              for rec in openiss-walkin openiss-twopeople; do
                idx=$shared/kinect/$rec/INDEX.txt
                [ -f "$idx" ] || continue
                { head -n 2 "$idx"; printf '\0'; cat "$shared/kinect/$rec/$(head -n 1 "$idx")"; } \
                  > "$dir/$rec"
              done ;;
    perception) # flags byte (learn 1 frame, model fit, prior), then a real frame's 16-bit values
                for rec in openiss-walkin openiss-twopeople; do
                  idx=$shared/kinect/$rec/INDEX.txt
                  [ -f "$idx" ] || continue
                  { printf '\014'; tail -c 614400 "$shared/kinect/$rec/$(sed -n 60p "$idx")"; } \
                    > "$dir/$rec"
                done ;;
  esac
}

status=0
for name in $targets; do
  prepare "$name"
  dict=$src/tests/fuzz/dict/$name.dict
  dict_arg=""
  [ -f "$dict" ] && dict_arg="-dict=$dict"
  log=$out/$name.log
  echo "fuzz_$name: ${seconds} s" >&2
  # -max_len: the depth targets need a whole frame (614400 bytes) to reach their full input.
  case $name in fakenect|perception) max_len=-max_len=700000 ;; *) max_len="" ;; esac
  if nice "$build/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 \
       -rss_limit_mb=2048 -artifact_prefix="$out/crashes/$name/" $dict_arg $max_len \
       "$out/corpus/$name" > "$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  line=$(grep -E '#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$log" | tail -n 1 || true)
  execs=$(grep -E 'stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
  echo "$name $result execs=${execs:-?} last: $line" | tee -a "$summary" >&2
  if [ "$result" = FAILED ]; then
    grep -E 'ERROR|runtime error|property violated|SUMMARY' "$log" | head -n 5 >&2 || true
    echo "  crash input(s) in $out/crashes/$name/, log $log" >&2
  fi
done
exit $status
