# Warnings as errors for the project's own targets only (imported targets are SYSTEM).
# Clang's -Wconversion also turns on -Wsign-conversion, which GCC's (the reference compiler)
# does not; the clang builds (fuzzing, sanitizers) keep GCC's meaning so both accept one code base.
# GCC 12 at -O3 (Release) reports -Wrestrict and -Wmaybe-uninitialized inside libstdc++'s
# std::string for ordinary concatenations (GCC bugs 105329 and 105651, fixed in GCC 13); they stay
# warnings there instead of failing the build. The default RelWithDebInfo (-O2) build is clean.
function(quadface_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wconversion -Werror
        $<$<CXX_COMPILER_ID:Clang>:-Wno-sign-conversion>
        $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>,$<CONFIG:Release>>:-Wno-error=restrict;-Wno-error=maybe-uninitialized>)
endfunction()
