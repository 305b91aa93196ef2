#!/usr/bin/env bash
# Runs every fuzz target for FUZZ_SECONDS (default 60) on a scratch copy of its seed corpus
# (tests/fuzz/corpus/<target>/, plus tests/fuzz/regressions/<target>/). A finding stops the run
# with exit 1 and says where the reproducer is and how to turn it into a regression file.
# usage: tests/fuzz/run.sh BUILD_DIR [TARGET...]   (default: the 4 targets CI runs; fuzz_mesh covers
# every mesh format, fuzz_mesh_assimp, for longer runs on glb/gltf/dae alone, shares its corpus)
set -euo pipefail
build=${1:?usage: run.sh BUILD_DIR [TARGET...]}
shift
here=$(cd "$(dirname "$0")" && pwd)
seconds=${FUZZ_SECONDS:-60}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_mesh fuzz_urdf fuzz_twmap fuzz_plugin_answer)
work="$build/fuzz-work"
mkdir -p "$work"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp}
status=0
for target in "${targets[@]}"; do
  corpus="$work/$target"
  mkdir -p "$corpus" "$work/artifacts"
  seeds_of=${target/#fuzz_mesh_assimp/fuzz_mesh}
  seeds=("$here/corpus/$seeds_of")
  [ -d "$here/regressions/$seeds_of" ] && seeds+=("$here/regressions/$seeds_of")
  echo "== $target: ${seconds} s"
  if ! "$build/bin/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -seed="${FUZZ_SEED:-1}" -print_final_stats=1 -artifact_prefix="$work/artifacts/$target-" "$corpus" "${seeds[@]}" \
      > "$work/$target.log" 2>&1; then
    tail -40 "$work/$target.log"
    echo "$target: FINDING; reproducer in $work/artifacts/ (copy it to tests/fuzz/regressions/$target/" \
         "after the fix: the normal tests replay that folder)"
    status=1
  else
    grep -E '^(stat::number_of_executed_units|stat::new_units_added)' "$work/$target.log" | tr '\n' ' '
    echo
  fi
done
if [ $status -eq 0 ]; then echo "fuzz: ${#targets[@]} passed, 0 failed"; else echo "fuzz: FAILED"; fi
exit $status
