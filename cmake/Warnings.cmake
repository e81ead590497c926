# Warnings as errors for the project's own targets only (imported targets are SYSTEM).
# Clang's -Wconversion also turns on -Wsign-conversion, which GCC's (the reference compiler)
# does not; the clang builds (fuzzing, sanitizers) keep GCC's meaning so both accept one code base.
function(quadface_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wconversion -Werror
        $<$<CXX_COMPILER_ID:Clang>:-Wno-sign-conversion>)
endfunction()
