#pragma once
// The extension of an output path, lower-cased: how the image and video writers pick a format.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace quadface::detail {

inline std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

} // namespace quadface::detail
