# Warnings as errors for the project's own targets only (imported targets are SYSTEM).
function(quadface_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wconversion -Werror)
endfunction()
