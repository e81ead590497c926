#include "quadface/scene.hpp"

#include "quadface/conformity.hpp"
#include "quadface/error.hpp"

#include <filesystem>
#include <set>

namespace quadface {

const Fdt* find_expression_fdt(const FdtLibrary& library, std::string_view name) {
    if (const Fdt* fdt = library.find(name)) {
        return fdt;
    }
    if (const ExpressionAus* known = find_expression(name)) {
        if (const Fdt* fdt = library.find(known->name)) {
            return fdt;
        }
        for (auto alias : known->aliases) {
            if (const Fdt* fdt = library.find(alias)) {
                return fdt;
            }
        }
    }
    if (name == "neutral") {
        static const Fdt neutral = Fdt::neutral();
        return &neutral;
    }
    return nullptr;
}

const Fdt& expression_fdt(const FdtLibrary& library, std::string_view name) {
    if (const Fdt* fdt = find_expression_fdt(library, name)) {
        return *fdt;
    }
    return library.at(name); // Error(Usage) listing the known names
}

Expressions::Expressions(FdtLibrary library, std::string library_path, WhissellTable whissell,
                         PlutchikTable plutchik)
    : library_(std::move(library)), library_path_(std::move(library_path)),
      whissell_(std::move(whissell)), plutchik_(std::move(plutchik)) {}

Expressions Expressions::load(const ExpressionFiles& files) {
    return Expressions(files.fdt.empty() ? FdtLibrary{} : load_fdt_library(files.fdt), files.fdt,
                       files.whissell.empty() ? WhissellTable{}
                                              : read_whissell_file(files.whissell),
                       files.plutchik.empty() ? PlutchikTable{}
                                              : read_plutchik_file(files.plutchik));
}

const Fdt* Expressions::find(std::string_view name) const {
    return find_expression_fdt(library_, name);
}

bool Expressions::is_expression(std::string_view name) const {
    return name == "neutral" || library_.find(name) != nullptr || find_expression(name) != nullptr;
}

Resolved Expressions::resolve(std::string_view name, double t) const {
    if (name == "neutral") {
        return {{}, "expression"};
    }
    if (is_expression(name)) {
        return {{{std::string(name), t}}, "expression"};
    }
    if (const WhissellWord* word = whissell_.find(name)) {
        // Paper eq. 7: the word is its family's expression at a_I / a_E; t scales it like any
        // expression, so t = 1 shows the word itself.
        const double word_t = whissell_.intensity(word->word);
        return {{{word->expression, t * word_t}},
                "Whissell word of " + word->expression + ", t = a_I/a_E = " +
                    std::to_string(word_t)};
    }
    if (plutchik_.find(name) != nullptr) {
        return {plutchik_.resolve(name, t), "Plutchik dyad"};
    }
    std::string known;
    for (const auto& n : library_.names()) {
        known += (known.empty() ? "" : ", ") + n;
    }
    throw_usage("unknown expression '" + std::string(name) + "': '" + std::string(name) +
                "' is not an expression (" + (known.empty() ? "no FDT library" : known) +
                "), a Whissell word or a Plutchik dyad");
}

bool Expressions::available(const std::vector<BlendPart>& parts) const {
    for (const auto& part : parts) {
        if (find(part.expression) == nullptr) {
            return false;
        }
    }
    return true;
}

void Expressions::require(const std::vector<BlendPart>& parts) const {
    for (const auto& part : parts) {
        if (find(part.expression) == nullptr) {
            throw_usage("no FDT for expression '" + part.expression + "'" +
                        (library_path_.empty() ? std::string(" (no FDT library given)")
                                               : " in " + library_path_));
        }
    }
}

Fdt Expressions::blend(const std::vector<BlendPart>& parts, double scale) const {
    require(parts);
    std::vector<WeightedFdt> weighted;
    weighted.reserve(parts.size());
    for (const auto& part : parts) {
        weighted.push_back({find(part.expression), part.weight * scale});
    }
    return quadface::blend(weighted);
}

SceneHead make_scene_head(HeadAsset asset, std::string name) {
    SceneHead head;
    head.name = name.empty() ? asset.name : std::move(name);
    head.neutral = make_neutral_face(asset);
    head.asset = std::move(asset);
    return head;
}

std::vector<SceneHead> load_scene_heads(const std::vector<std::string>& dirs) {
    std::vector<SceneHead> heads;
    std::set<std::string> names;
    for (const auto& dir : dirs) {
        HeadAsset asset = load_head(dir);
        std::string name =
            asset.name.empty() ? std::filesystem::path(dir).filename().string() : asset.name;
        // Two heads of one name (two imports of MakeHuman) stay pickable.
        const std::string base = name;
        for (int k = 2; !names.insert(name).second; ++k) {
            name = base + "-" + std::to_string(k);
        }
        heads.push_back(make_scene_head(std::move(asset), name));
    }
    return heads;
}

const SceneHead& Scene::head(std::string_view name) const {
    if (heads.empty()) {
        throw_usage("the scene has no head");
    }
    if (name.empty()) {
        return heads.front();
    }
    for (const auto& h : heads) {
        if (h.name == name) {
            return h;
        }
    }
    std::string known;
    for (const auto& h : heads) {
        known += (known.empty() ? "" : ", ") + h.name;
    }
    throw_usage("unknown head '" + std::string(name) + "' (known: " + known + ")");
}

FapFrame Scene::faps(const SceneHead& h, const Fdt& fdt) const {
    return fdt_to_fap(fdt, h.neutral);
}

} // namespace quadface
