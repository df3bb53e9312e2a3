#!/usr/bin/env bash
# Builds the fuzz harnesses (tests/fuzz) with clang, libFuzzer, ASan and
# UBSan into build-fuzz and fuzzes each for SECONDS from the committed
# corpus: the Fast DDS and the Cyclone DDS reader's decoding of every message
# type, the scenario loader, the pipeline loader and the bag reader's
# metadata.yaml parser.
# New inputs go to build-fuzz/tests/fuzz;
# a crash leaves its input there (crash-*) and fails.
# Usage: deploy/fuzz.sh [SECONDS]   (default 20 each; deploy/test.sh runs 10)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-20}"
build_dir="${SIGMAPLAN_FUZZ_BUILD_DIR:-build-fuzz}"

deploy/bootstrap.sh clang libclang-rt-dev
mkdir -p "${build_dir}"
CC=clang CXX=clang++ cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSIGMAPLAN_FUZZ=ON -DSIGMAPLAN_FUZZ_SECONDS="${seconds}" -DSIGMAPLAN_BUILD_BENCHMARKS=OFF \
  > "${build_dir}/configure.log" || { cat "${build_dir}/configure.log"; exit 1; }
cmake --build "${build_dir}" -j"${SIGMAPLAN_JOBS:-2}" \
  --target fuzz_wire fuzz_wire_cyclonedds fuzz_scenario fuzz_pipeline fuzz_bag_metadata
cd "${build_dir}" &&
  ctest -L fuzz -R '^fuzz_(wire|wire_cyclonedds|scenario|pipeline|bag_metadata)(_dir)?$' \
    --output-on-failure
