#pragma once
// Shared checks of the libFuzzer targets. A parser may reject any input, but only the way the
// project promises (DESIGN.md "THE BAR"): a quadface::Error of the expected kind whose message
// names the file. Anything else (another exception type, a crash, a sanitizer report,
// an anonymous message) is a finding, reported through abort() so libFuzzer saves
// the input.
#include "quadface/error.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

namespace quadface::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
    std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
    std::abort();
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// Runs `parse`; a rejection must be Error(`kind`) with a message containing `source`.
/// Returns whether the input was accepted.
template <typename F>
bool accepted(std::string_view source, F&& parse, ErrorKind kind = ErrorKind::Input) {
    try {
        parse();
        return true;
    } catch (const Error& e) {
        const std::string_view message = e.what();
        if (e.kind() != kind) {
            finding("wrong error kind " + std::to_string(static_cast<int>(e.kind())) + ": " +
                    std::string(message));
        }
        // A newline may come from user text the message quotes (a JSON key "a\nb"); the CLI
        // escapes those when it prints (tools/quadface/main.cpp one_line). An empty message or
        // one that ends in a newline is the engine's own doing.
        if (message.empty() || message.back() == '\n') {
            finding("empty message or one ending in a newline: " + std::string(message));
        }
        if (!source.empty() && message.find(source) == std::string_view::npos) {
            finding("message does not name '" + std::string(source) +
                    "': " + std::string(message));
        }
        return false;
    } catch (const std::exception& e) {
        finding(std::string("exception that is not quadface::Error: ") + e.what());
    }
}

/// A check on the accepted value.
inline void require(bool condition, const char* what) {
    if (!condition) {
        finding(what);
    }
}

} // namespace quadface::fuzz
