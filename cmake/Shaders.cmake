# Compiles GLSL in shaders/ to SPIR-V at build time and embeds it as C arrays (glslangValidator
# --vn); --depfile tracks #includes so editing an included file rebuilds (reference/style.md §4).
# No .spv is committed or read at run time. quadface/gpu_layout.h (cmake/GpuLayout.cmake) is on the
# include path, shared with the C++ side.
function(quadface_embed_shaders target)
    set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/shaders)
    file(MAKE_DIRECTORY ${out_dir})
    foreach(src IN LISTS ARGN)
        get_filename_component(name ${src} NAME)
        string(MAKE_C_IDENTIFIER "spv_${name}" var)
        set(out ${out_dir}/${name}.h)
        add_custom_command(OUTPUT ${out}
            COMMAND Vulkan::glslangValidator -V --target-env vulkan1.2 --quiet
                    -I${PROJECT_SOURCE_DIR}/shaders -I${QUADFACE_GENERATED_DIR} --vn ${var} --depfile ${out}.d
                    -o ${out} ${PROJECT_SOURCE_DIR}/${src}
            DEPENDS ${PROJECT_SOURCE_DIR}/${src}
            DEPFILE ${out}.d
            COMMENT "glslangValidator ${src}"
            VERBATIM)
        target_sources(${target} PRIVATE ${out})
    endforeach()
    target_include_directories(${target} PRIVATE ${out_dir})
endfunction()
