# The one definition of what the shaders and the C++ side must agree on: the per-head parameter
# block of deform.comp (texel offsets; deform.hpp documents each stage's content) and the part ids
# the shaders test (quadface::Part). CMake writes them into one header, quadface/gpu_layout.h,
# that both GLSL (glslangValidator -I) and C++ include, so the two cannot drift; the C++ side
# static_asserts its enums against it (render/gpu_layout_check.cpp).
set(QF_HEAD_PARAM_TEXELS 136) # 128 + the identity texels (issue 19)
set(QF_PARAM_FDT_TEXEL 0)     # 16 regions × 3 texels of displacement-map coefficients
set(QF_PARAM_FAP_TEXEL 48)    # 68 FAP displacements
set(QF_PARAM_RIGID_TEXEL 116) # jaw, left eye, right eye, head: 3 row texels each
# Issue 19: the identity stage's coefficients (slot 0 weighs the basis mean: 1 for a person, 0
# for the generic neutral), 4 per texel; the basis holds QF_IDENTITY_SLOTS texels per vertex.
set(QF_PARAM_IDENTITY_TEXEL 128)
set(QF_IDENTITY_SLOTS 32)
set(QF_REGION_COUNT 16)
set(QF_FAP_COUNT 68)
set(QF_PART_SKIN 0)
set(QF_PART_EYE_LEFT 1)
set(QF_PART_EYE_RIGHT 2)
set(QF_PART_TEETH 3)
set(QF_PART_TEETH_LOWER 4)
set(QF_PART_TONGUE 5)
set(QF_PART_MOUTH_SOCKET 6)
set(QF_PART_EYELASHES 7)
set(QF_PART_HIDDEN 8)

set(QUADFACE_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
configure_file(${PROJECT_SOURCE_DIR}/shaders/gpu_layout.h.in
    ${QUADFACE_GENERATED_DIR}/quadface/gpu_layout.h @ONLY)
