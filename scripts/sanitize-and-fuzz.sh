#!/usr/bin/env bash
# The second build of the CI, with clang in build-asan: the unit tests (the GoogleTest
# binary, command-line tests included, and the reliability tests) under AddressSanitizer +
# UndefinedBehaviorSanitizer,
# then a libFuzzer target per parser for FUZZ_SECONDS each (default 5) from the seed
# inputs in tests/fuzz/corpus. Any sanitizer report, crash or failed check fails the run.
# Optimised at -O1: the sanitizers' slowdown stays small and the build stays short. A unity
# build (CMake's batches of 8 sources as one translation unit) compiles in half the time, as
# each batch parses Eigen, the JSON library and GoogleTest once; it also keeps every source
# free of names that clash with another's (the native build checks each file's own includes).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-5}"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DROTORLAB_SANITIZE=ON -DROTORLAB_FUZZ=ON -DROTORLAB_BUILD_BENCHMARKS=OFF -DCMAKE_UNITY_BUILD=ON >/dev/null
cmake --build build-asan -j"$(nproc)" --target rotorlab rotorlab_tests rotorlab_reliability_tests rotorlab_fuzzers

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Td3.ShortRunLearnsToStayUpLonger, Sac.ShortRunLearnsToStayUpLonger and
# TrainCommand.TrainsUntilItFliesAndEvalAgrees are left out: learning-quality tests of 60k+
# steps through the same code the short Td3, Sac and TrainCommand tests run, most of the
# time here under ASan.
build-asan/tests/rotorlab_tests --gtest_brief=1 \
  --gtest_filter=-Td3.ShortRunLearnsToStayUpLonger:Sac.ShortRunLearnsToStayUpLonger:TrainCommand.TrainsUntilItFliesAndEvalAgrees
build-asan/tests/rotorlab_reliability_tests --gtest_brief=1

# A tiny checkpoint of the current format seeds the checkpoint reader's corpus.
work=build-asan/fuzz
rm -rf "$work" && mkdir -p "$work"
echo '{"hidden_units": 4, "mdp": {"action_history": 0}, "td3": {"batch_size": 4, "critic_warmup": 20, "actor_warmup": 40}}' >"$work/tiny.json"
build-asan/rotorlab train --config "$work/tiny.json" --steps 64 --eval-interval 64 --eval-episodes 2 --out "$work/tiny" >/dev/null 2>&1
for target in training_config model_json gains_json sweep_file trajectory_file checkpoint simulate_input; do
  corpus="$work/$target"
  mkdir -p "$corpus"
  cp tests/fuzz/corpus/"$target"/* "$corpus"/ 2>/dev/null || true
  case "$target" in
    training_config) cp configs/*.json "$corpus"/ ;;
    sweep_file) cp sweeps/*.json tests/sweep/small_sweep.json "$corpus"/ ;;
    checkpoint) cp "$work/tiny/checkpoint" "$corpus"/ ;;
  esac
  echo "fuzzing $target for ${seconds} s"
  build-asan/tests/fuzz/fuzz_"$target" -max_total_time="$seconds" -seed=1 -rss_limit_mb=4096 -print_final_stats=0 \
    -artifact_prefix="$work/$target-" "$corpus" 2>"$work/$target.log" ||
    { tail -40 "$work/$target.log"; echo "fuzz_$target found a problem (input saved as $work/$target-*)"; exit 1; }
done
echo "sanitizers and fuzzing: nothing found"
