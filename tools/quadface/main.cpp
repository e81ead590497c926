// quadface: one program, many subcommands (DESIGN.md "Command line").
// Exit codes: 0 ok, 1 runtime failure, 2 usage or bad input, 3 no usable Vulkan device,
// 130 interrupted by Ctrl-C (only complete output files are left).
#include "cli.hpp"

#include "quadface/error.hpp"
#include "quadface/interrupt.hpp"

#include <cstdio>
#include <malloc.h>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <string_view>

namespace {

void print_overview() {
    std::cout << "usage: quadface <command> [options]\n\ncommands:\n";
    for (const auto& [name, command] : quadface::cli::commands()) {
        std::cout << "  " << name << std::string(12 - std::min<std::size_t>(name.size(), 11), ' ')
                  << command.summary << "\n";
    }
    std::cout << "\nquadface <command> --help shows a command's options.\n"
                 "exit codes: 0 ok, 1 runtime failure, 2 usage or bad input, "
                 "3 no usable Vulkan device, 130 interrupted (Ctrl-C)\n";
}

void print_help(const quadface::cli::Command& command) {
    std::cout << "usage: " << command.usage << "\n\n" << command.summary << "\n\noptions:\n";
    for (const auto& option : quadface::cli::with_common_options(command.options)) {
        std::string left = "--" + option.name + (option.takes_value ? " VALUE" : "");
        std::cout << "  " << left << std::string(left.size() < 24 ? 24 - left.size() : 1, ' ')
                  << option.help << "\n";
    }
}

/// Error messages quote user text (JSON keys, file names) that may hold newlines or terminal
/// control bytes; escape them so every message stays the one line the exit-code contract promises.
std::string one_line(std::string_view message) {
    std::string out;
    out.reserve(message.size());
    for (const char c : message) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '\n') {
            out += "\\n";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c == '\t') {
            out += "\\t";
        } else if (u < 0x20 || u == 0x7f) {
            constexpr char hex[] = "0123456789abcdef";
            out += "\\x";
            out += hex[u >> 4];
            out += hex[u & 0xf];
        } else {
            out += c;
        }
    }
    return out;
}

/// Keeps freed memory in the process for the next frame instead of handing it back. lavapipe and
/// the renderer allocate and free buffers of 0.1-30 MB every frame and band; under glibc's default
/// policy (such blocks mapped and unmapped, the heap trimmed at 128 KiB free) every one of their
/// pages faults in again: `crowd --count 256 --tile 128` took 106k page faults and 0.56 s of
/// system time, with these settings 71k and 0.39 s, for 4 % more peak memory (docs/performance.md
/// "Start-up and page faults").
void keep_freed_memory() {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

} // namespace

int main(int argc, char** argv) {
    keep_freed_memory();
    std::ios::sync_with_stdio(true);
    if (argc < 2) {
        print_overview();
        return 2;
    }
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
        print_overview();
        return 0;
    }
    const auto& all = quadface::cli::commands();
    auto it = all.find(name);
    if (it == all.end()) {
        std::cerr << "quadface: error: unknown command '" << one_line(name)
                  << "' (run 'quadface --help' for the list)\n";
        return 2;
    }
    const auto& command = it->second;
    try {
        const std::vector<std::string> rest(argv + 2, argv + argc);
        const quadface::cli::Args args(rest, quadface::cli::with_common_options(command.options));
        if (args.has("help")) {
            print_help(command);
            return 0;
        }
        return command.run(args);
    } catch (const quadface::Interrupted& e) {
        std::cerr << "quadface " << name << ": " << e.what() << "\n";
        return quadface::interrupted_exit_code;
    } catch (const quadface::Error& e) {
        std::cerr << "quadface " << name << ": error: " << one_line(e.what()) << "\n";
        return quadface::exit_code_for(e.kind());
    } catch (const std::bad_alloc&) {
        std::cerr << "quadface " << name << ": error: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "quadface " << name << ": error: " << one_line(e.what()) << "\n";
        return 1;
    }
}
