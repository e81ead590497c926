// Parts and the per-head feature-point file (scenes/heads/<name>/fdp.json).
#include "quadface/error.hpp"
#include "quadface/head.hpp"

#include "head/fdp_vertices.hpp"
#include "io/json_reader.hpp"

#include <array>

namespace quadface {

namespace {

constexpr std::array<std::string_view, part_count> part_names{
    "skin", "eye_left", "eye_right", "teeth", "teeth_lower", "tongue", "mouth_socket",
    "eyelashes", "hidden"};

// The brief's set (issue 4 item 2): groups 2, 3, 4, 5, 8, 9 in full (2.10-2.14 included), the
// head pivot 7.1 and the hairline 11.1-11.3. Group sizes from reference/mpeg4.md §2.
constexpr auto make_required() {
    std::array<FdpId, 14 + 14 + 6 + 4 + 10 + 15 + 1 + 3> ids{};
    std::size_t n = 0;
    auto group = [&](std::uint8_t g, std::uint8_t count) {
        for (std::uint8_t i = 1; i <= count; ++i) {
            ids[n++] = FdpId{g, i};
        }
    };
    group(2, 14);
    group(3, 14);
    group(4, 6);
    group(5, 4);
    group(7, 1);
    group(8, 10);
    group(9, 15);
    group(11, 3);
    return ids;
}
constexpr auto required_ids = make_required();

constexpr auto make_ears() {
    std::array<FdpId, 10> ids{};
    for (std::uint8_t i = 1; i <= 10; ++i) {
        ids[i - 1] = FdpId{10, i};
    }
    return ids;
}
constexpr auto ear_ids = make_ears();

} // namespace

std::string_view part_name(Part part) {
    const auto i = static_cast<std::size_t>(part);
    return i < part_names.size() ? part_names[i] : std::string_view{"unknown"};
}

std::optional<Part> part_from_name(std::string_view name) {
    for (std::size_t i = 0; i < part_names.size(); ++i) {
        if (part_names[i] == name) {
            return static_cast<Part>(i);
        }
    }
    return std::nullopt;
}

std::span<const FdpId> required_fdps() { return required_ids; }
std::span<const FdpId> ear_fdps() { return ear_ids; }

void validate_fdps(const std::map<FdpId, std::uint32_t>& fdp_vertex, bool ears,
                   std::size_t vertex_count, std::string_view source) {
    const std::string where(source);
    auto check = [&](FdpId id) {
        auto it = fdp_vertex.find(id);
        if (it == fdp_vertex.end()) {
            throw_input(where + ": feature point " + id.to_string() + " is missing");
        }
    };
    for (FdpId id : required_ids) {
        check(id);
    }
    if (ears) {
        for (FdpId id : ear_ids) {
            check(id);
        }
    }
    for (const auto& [id, vertex] : fdp_vertex) {
        if (vertex >= vertex_count) {
            throw_input(where + ": feature point " + id.to_string() + " names vertex " +
                        std::to_string(vertex) + ", out of range (the mesh has " +
                        std::to_string(vertex_count) + " vertices)");
        }
    }
}

std::map<FdpId, std::uint32_t> read_fdp_vertices(const JsonField& object) {
    std::map<FdpId, std::uint32_t> out;
    for (const auto& [key, value] : object.members("an object of \"group.index\": vertex")) {
        const auto id = FdpId::parse(key);
        if (!id) {
            value.fail("is not an MPEG-4 feature point");
        }
        out[*id] = static_cast<std::uint32_t>(value.integer_in(0, 0xffffffffLL));
    }
    return out;
}

FdpFile read_fdp_file(const std::string& path, std::size_t vertex_count) {
    const JsonDocument doc = JsonDocument::read(path);
    const JsonField root = doc.root();
    expect_header(root, "quadface.fdp", 1);
    FdpFile file;
    if (const auto head = root.find("head")) {
        file.head = head->string(true);
    }
    if (const auto ears = root.find("ears")) {
        file.ears = ears->boolean();
    }
    file.fdp_vertex = read_fdp_vertices(root.at("fdp"));
    validate_fdps(file.fdp_vertex, file.ears, vertex_count, path);
    return file;
}

bool is_face_vertex(const RegionWeights& weights) {
    float sum = 0.0f;
    for (std::size_t k = 0; k < max_regions_per_vertex; ++k) {
        if (weights.region[k] != no_region) {
            sum += weights.weight[k];
        }
    }
    return sum > 1.0f - 1e-4f;
}

} // namespace quadface
