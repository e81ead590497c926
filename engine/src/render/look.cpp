// Looks and light rigs (quadface/renderer.hpp). The soft front rig is what issue 9 asks of
// expression sheets: brows, eyes and mouth read best when the face is lit evenly from the viewer's
// side with a little modelling from above, and when the background is neither black nor white.
#include "quadface/renderer.hpp"

#include <glm/geometric.hpp>

namespace quadface {

std::optional<Look> look_from_name(std::string_view name) {
    if (name == "painted")
        return Look::Painted;
    if (name == "grey" || name == "gray")
        return Look::Grey;
    return std::nullopt;
}

std::string_view look_name(Look look) {
    return look == Look::Painted ? "painted" : "grey";
}

LightRig LightRig::soft_front() {
    LightRig rig;
    rig.lights[0] = {glm::normalize(glm::vec3(-0.18f, 0.42f, 0.89f)),
                     glm::vec3(0.86f, 0.83f, 0.79f), 0.35f};
    rig.lights[1] = {glm::normalize(glm::vec3(0.75f, -0.05f, 0.66f)),
                     glm::vec3(0.16f, 0.17f, 0.19f), 0.5f};
    rig.lights[2] = {glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(0.0f), 0.0f};
    rig.ambient = glm::vec3(0.21f, 0.21f, 0.22f);
    rig.background = glm::vec3(0.214f); // sRGB 128
    rig.specular = 0.6f;
    return rig;
}

LightRig LightRig::three_point() {
    LightRig rig;
    rig.lights[0] = {glm::normalize(glm::vec3(-0.55f, 0.55f, 0.63f)),
                     glm::vec3(1.00f, 0.96f, 0.90f), 0.0f};
    rig.lights[1] = {glm::normalize(glm::vec3(0.75f, 0.10f, 0.65f)), glm::vec3(0.30f, 0.33f, 0.38f),
                     0.0f};
    rig.lights[2] = {glm::normalize(glm::vec3(0.20f, 0.60f, -0.77f)),
                     glm::vec3(0.55f, 0.55f, 0.60f), 0.0f};
    rig.ambient = glm::vec3(0.07f, 0.07f, 0.08f);
    rig.background = glm::vec3(0.16f, 0.17f, 0.19f);
    rig.specular = 1.0f;
    return rig;
}

std::optional<LightRig> light_rig_from_name(std::string_view name) {
    if (name == "soft")
        return LightRig::soft_front();
    if (name == "three-point")
        return LightRig::three_point();
    return std::nullopt;
}

} // namespace quadface
