// Greta AU and face libraries (scenes/expressions/greta-*.json): rejections are
// Error(Input) naming the file; an accepted library's expressions combine into finite FAP frames.
//
// Input: the AU library, the separator line "--quadface-facelibrary--", then the face library
// (seed: the two files of scenes/expressions/ joined). The loader reads files, so each input is
// written to scratch files.
#include "fuzz_support.hpp"

#include "quadface/greta.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    static const std::filesystem::path base = [] {
        const std::filesystem::path shm = "/dev/shm";
        return (std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path()) /
               ("quadface-greta-fuzz-" + std::to_string(::getpid()));
    }();
    static const std::string au_path = base.string() + "-au.json";
    static const std::string face_path = base.string() + "-face.json";
    const std::string_view input = fuzz::as_text(data, size);
    constexpr std::string_view separator = "\n--quadface-facelibrary--\n";
    const auto at = input.find(separator);
    const std::string_view au = input.substr(0, at);
    const std::string_view face =
        at == std::string_view::npos ? std::string_view{} : input.substr(at + separator.size());
    std::ofstream(au_path, std::ios::binary | std::ios::trunc)
        .write(au.data(), static_cast<std::streamsize>(au.size()));
    std::ofstream(face_path, std::ios::binary | std::ios::trunc)
        .write(face.data(), static_cast<std::streamsize>(face.size()));

    GretaLibrary library;
    // The message names whichever of the two files is broken.
    if (!fuzz::accepted("quadface-greta-fuzz-",
                        [&] { library = load_greta_library(au_path, face_path); })) {
        return 0;
    }
    for (const auto& [name, aus] : library.expressions) {
        const FapFrame frame = greta_expression_faps(library, name);
        for (double v : frame.value) {
            fuzz::require(std::isfinite(v), "an accepted expression has a non-finite FAP value");
        }
    }
    return 0;
}
