# Warnings for the project's own code: on and fatal. Eigen comes in through its imported
# target, whose include directory CMake passes with -isystem, so its own warnings stay silent.
function(wam_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Werror -Wdouble-promotion -Wshadow -Wpedantic -Wnon-virtual-dtor
    # GoogleTest's INSTANTIATE_TYPED_TEST_SUITE_P leaves its variadic name-generator argument
    # empty, which clang's -Wpedantic reports (GCC does not).
    $<$<CXX_COMPILER_ID:Clang>:-Wno-gnu-zero-variadic-macro-arguments>)
endfunction()
