#!/usr/bin/env bash
# The test command's second half (issue 21): the engine, the CLI and the tests built
# with AddressSanitizer and UndefinedBehaviorSanitizer (clang) into build-sanitize/,
# the test suite run there (every CPU test, and the GPU tests that reach code no CPU
# test does), then each parser's fuzz target fuzzed for a bounded time on the seed
# corpus under tests/fuzz/corpus. A sanitizer report anywhere — in a test or in a
# `facsimile` a test runs — or a fuzzer finding fails it.
#
#   scripts/sanitize.sh [SECONDS_PER_FUZZ_TARGET]   (default 30)
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds="${1:-30}"
build=build-sanitize
here="$PWD"

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DFACSIMILE_SANITIZE=ON -DFACSIMILE_FUZZ=ON
# Left out here, each run by the plain build's suite, and not built: the GPU tests
# whose code a test kept reaches too, the slowest under ASan (3-10 minutes each):
#   flow_parity_test, flow_stage_parity_test, flow_accuracy_test: the whole flow at
#     full size; flow_finite_test, flow_slots_test and cli_test's flows reach it;
#   region_tracking_test, frame_tracker_lookahead_test, action_units_flow_test: the
#     tracking loop and the AUs from its flows; track_run_test and track_cli_test;
#   render_cli_test, render_show_test: render_offscreen_test and view_test;
#   synth_cli_test, demo_loop_test (the 34 closed-loop sequences): track_run_test
#     renders its synth folder, and `facsimile demo` is the main job's.
left_out='^(flow_parity_test|flow_stage_parity_test|flow_accuracy_test|region_tracking_test|frame_tracker_lookahead_test|action_units_flow_test|render_cli_test|render_show_test|synth_cli_test|demo_loop_test)$'
# Each test is the executable of its name.
mapfile -t tests < <(ctest --test-dir "$build" -N -E "$left_out" | sed -n 's/^ *Test *#[0-9]*: //p')
cmake --build "$build" --parallel "$(nproc)" --target facsimile facsimile_keep_libraries_loaded "${tests[@]}"

# Reports go to files as well as to the test's output, so that one from a child
# process whose exit code a test expects to be non-zero is not lost; exit code 86 is
# no refusal's. The suppressions (tests/sanitize/) are for Mesa's and LLVM's own
# allocations only, each explained there.
reports="$here/$build/sanitizer-reports"
rm -rf "$reports" && mkdir -p "$reports"
common="exitcode=86:log_path=$reports/report:print_summary=1"
export ASAN_OPTIONS="$common:detect_leaks=1:strict_init_order=1:check_initialization_order=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="$common:suppressions=$here/tests/sanitize/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="$common:print_stacktrace=1:halt_on_error=1:suppressions=$here/tests/sanitize/ubsan.supp"
# Every library kept loaded to exit, so that a leak is reported with its library's
# name (tests/sanitize/keep_libraries_loaded.cpp says why).
export LD_PRELOAD="$here/$build/tests/libfacsimile_keep_libraries_loaded.so"

failed=""
ctest --test-dir "$build" --output-on-failure --timeout 1500 -j "$(nproc)" -E "$left_out" || failed="the sanitized tests"

fuzz_work="$build/fuzz"
for target in regions_json pts flo glb image video; do
  [ -n "$failed" ] && break
  mkdir -p "$fuzz_work/$target/corpus" "$fuzz_work/$target/findings"
  if ! "$build/tests/fuzz/${target}_fuzz" -max_total_time="$fuzz_seconds" -timeout=20 -rss_limit_mb=4096 \
       -print_final_stats=1 -artifact_prefix="$fuzz_work/$target/findings/" \
       "$fuzz_work/$target/corpus" "tests/fuzz/corpus/$target" > "$fuzz_work/$target/log" 2>&1; then
    tail -40 "$fuzz_work/$target/log"
    failed="the $target fuzz target (the input is in $fuzz_work/$target/findings/: fix it, keep it under tests/fuzz/findings/$target/)"
  fi
  echo "fuzzed $target for ${fuzz_seconds} s:" \
    "$(grep -E "stat::number_of_executed_units|stat::new_units_added" "$fuzz_work/$target/log" | tr -s ' \n' ' ')"
done

if [ -n "$(ls -A "$reports")" ]; then
  for report in "$reports"/*; do echo "== $report"; head -80 "$report"; done
  failed="${failed:-a child process} (sanitizer reports in $reports)"
fi
if [ -n "$failed" ]; then
  echo "sanitize: failed: $failed" >&2
  exit 1
fi
echo "sanitize: the sanitized tests passed with no sanitizer report, and no fuzz target found anything"
