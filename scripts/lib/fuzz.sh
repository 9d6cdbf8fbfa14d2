# The fuzz build (tests/fuzz/), for scripts/fuzz and scripts/test. Sourced, not run.
# clang++ with ASan + UBSan as the asan preset has them, libFuzzer's coverage on the whole tree
# (WAM_FUZZ=ON), and only what the fuzz targets need (no GoogleTest tests, no benchmarks).
fuzz_build_dir=build/fuzz
fuzz_cmake_args=(
  -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++
  "-DCMAKE_CXX_FLAGS=-O1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  -DCMAKE_CXX_FLAGS_DEBUG=-g1 "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
  -DWAM_FUZZ=ON -DWAM_BUILD_TESTS=OFF -DWAM_BUILD_BENCH=OFF -DWAM_CHECK_NOEXCEPT=OFF
)
# The targets: tests/fuzz/fuzz_<name>.cpp.
fuzz_targets() {
  local f
  for f in tests/fuzz/fuzz_*.cpp; do
    f=${f##*/fuzz_}
    echo "${f%.cpp}"
  done
}
