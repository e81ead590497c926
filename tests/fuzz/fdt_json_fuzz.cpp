// FDT JSON (single expression and library files): rejections are Error(Input) naming the
// file; an accepted FDT writes back to JSON that reads to the same FDT.
#include "fuzz_support.hpp"

#include "quadface/fdt.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace quadface;
    const std::string_view text = fuzz::as_text(data, size);
    std::vector<Fdt> fdts;
    fuzz::accepted("lib.json", [&] { fdts = parse_fdt_file(text, "lib.json"); });
    Fdt one;
    if (fuzz::accepted("one.json", [&] { one = fdt_from_json(text, "one.json"); })) {
        fdts.push_back(one);
    }
    for (const Fdt& fdt : fdts) {
        const std::string written = fdt_to_json(fdt);
        Fdt again;
        if (!fuzz::accepted("out.json", [&] { again = fdt_from_json(written, "out.json"); })) {
            fuzz::finding("the writer's output does not read back: " + written.substr(0, 200));
        }
        fuzz::require(fdt_to_json(again) == written, "FDT JSON round trip changed the table");
    }
    return 0;
}
