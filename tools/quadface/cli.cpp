#include "cli.hpp"

#include "quadface/error.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace quadface::cli {

namespace {

std::map<std::string, Command>& registry() {
    static std::map<std::string, Command> commands;
    return commands;
}

const OptionSpec* find_spec(const std::vector<OptionSpec>& spec, std::string_view name) {
    for (const auto& option : spec) {
        if (option.name == name) {
            return &option;
        }
    }
    return nullptr;
}

} // namespace

Registrar::Registrar(Command command) {
    const std::string name = command.name;
    registry().emplace(name, std::move(command));
}

const std::map<std::string, Command>& commands() { return registry(); }

std::vector<OptionSpec> with_common_options(std::vector<OptionSpec> options) {
    options.push_back({"quiet", false, "no progress or informational output on stderr"});
    options.push_back({"json", false, "print a machine-readable JSON report on stdout"});
    options.push_back({"help", false, "show this help"});
    return options;
}

Args::Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& spec) {
    bool options_done = false;
    for (std::size_t i = 0; i < argv.size(); ++i) {
        const std::string& arg = argv[i];
        if (arg.empty()) {
            throw_usage("an empty argument where a file name or value belongs");
        }
        if (options_done || arg.size() < 2 || arg[0] != '-' || arg == "-") {
            positional_.push_back(arg);
            continue;
        }
        if (arg == "--") {
            options_done = true;
            continue;
        }
        std::string name;
        std::optional<std::string> inline_value;
        if (arg.rfind("--", 0) == 0) {
            name = arg.substr(2);
            if (auto eq = name.find('='); eq != std::string::npos) {
                inline_value = name.substr(eq + 1);
                name = name.substr(0, eq);
            }
        } else if (arg.size() == 2 && arg[1] == 'o') {
            name = "output";
        } else if (arg.size() == 2 && arg[1] == 'q') {
            name = "quiet";
        } else if (arg.size() == 2 && arg[1] == 'h') {
            name = "help";
        } else {
            // A negative number is a positional value, not an option.
            char* end = nullptr;
            std::strtod(arg.c_str(), &end);
            if (end != nullptr && *end == '\0') {
                positional_.push_back(arg);
                continue;
            }
            throw_usage("unknown option '" + arg + "'");
        }
        const OptionSpec* option = find_spec(spec, name);
        if (option == nullptr) {
            throw_usage("unknown option '--" + name + "'");
        }
        std::string value;
        if (option->takes_value) {
            if (inline_value) {
                value = *inline_value;
            } else if (i + 1 < argv.size()) {
                value = argv[++i];
            } else {
                throw_usage("option '--" + name + "' needs a value");
            }
        } else if (inline_value) {
            throw_usage("option '--" + name + "' takes no value");
        }
        if (option->takes_value && value.empty() && !option->allows_empty) {
            throw_usage("option '--" + name + "' has an empty value");
        }
        auto& slot = values_[name];
        if (!slot.empty() && !option->repeatable) {
            throw_usage("option '--" + name + "' given more than once");
        }
        slot.push_back(value);
    }
}

bool Args::has(std::string_view name) const { return values_.find(name) != values_.end(); }

std::optional<std::string> Args::get(std::string_view name) const {
    auto it = values_.find(name);
    if (it == values_.end()) {
        return std::nullopt;
    }
    return it->second.back();
}

std::string Args::get_or(std::string_view name, std::string fallback) const {
    auto value = get(name);
    return value ? *value : std::move(fallback);
}

std::vector<std::string> Args::get_all(std::string_view name) const {
    auto it = values_.find(name);
    return it == values_.end() ? std::vector<std::string>{} : it->second;
}

double parse_double(std::string_view text, std::string_view what) {
    const std::string copy(text);
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(copy.c_str(), &end);
    if (copy.empty() || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
        throw_usage(std::string(what) + ": '" + copy + "' is not a finite number");
    }
    return value;
}

long long parse_int(std::string_view text, std::string_view what) {
    long long value = 0;
    const auto* first = text.data();
    const auto* last = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(first, last, value);
    if (text.empty() || ec != std::errc() || ptr != last) {
        throw_usage(std::string(what) + ": '" + std::string(text) + "' is not an integer");
    }
    return value;
}

double Args::get_double(std::string_view name, double fallback, double min, double max) const {
    auto text = get(name);
    if (!text) {
        return fallback;
    }
    const std::string what = "--" + std::string(name);
    const double value = parse_double(*text, what);
    if (value < min || value > max) {
        // %g: std::to_string would print a bound of 1e-12 as 0.000000.
        char bounds[64];
        std::snprintf(bounds, sizeof bounds, "[%g, %g]", min, max);
        throw_usage(what + ": " + *text + " is out of range " + bounds);
    }
    return value;
}

long long Args::get_int(std::string_view name, long long fallback, long long min,
                        long long max) const {
    auto text = get(name);
    if (!text) {
        return fallback;
    }
    const std::string what = "--" + std::string(name);
    const long long value = parse_int(*text, what);
    if (value < min || value > max) {
        throw_usage(what + ": " + *text + " is out of range [" + std::to_string(min) + ", " +
                    std::to_string(max) + "]");
    }
    return value;
}

std::string default_shared_dir() {
    if (const char* env = std::getenv("QUADFACE_SHARED"); env != nullptr && *env != '\0') {
        return env;
    }
    return QUADFACE_DEFAULT_SHARED_DIR;
}

std::string data_dir() {
    if (const char* env = std::getenv("QUADFACE_DATA"); env != nullptr && *env != '\0') {
        return env;
    }
    return QUADFACE_DEFAULT_DATA_DIR;
}

} // namespace quadface::cli
