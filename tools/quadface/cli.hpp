#pragma once
// The command line: one file per subcommand, each registering a Command at static-init time.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadface::cli {

struct OptionSpec {
    std::string name;      ///< without the leading "--"
    bool takes_value;      ///< --name VALUE (or --name=VALUE) vs a plain flag
    std::string help;
    bool repeatable = false;
    /// An empty VALUE is refused unless it means something (a title of none): an empty file
    /// name would reach the user as an error about "" that names nothing.
    bool allows_empty = false;
};

/// Parsed arguments of one subcommand. Unknown options, missing values and bad numbers are
/// Error(Usage) naming the option.
class Args {
public:
    Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& spec);

    bool has(std::string_view name) const;
    std::optional<std::string> get(std::string_view name) const;
    std::string get_or(std::string_view name, std::string fallback) const;
    std::vector<std::string> get_all(std::string_view name) const;
    /// A finite number; `min`/`max` bound it inclusively (error names the option).
    double get_double(std::string_view name, double fallback, double min, double max) const;
    long long get_int(std::string_view name, long long fallback, long long min,
                      long long max) const;
    const std::vector<std::string>& positional() const { return positional_; }

private:
    std::map<std::string, std::vector<std::string>, std::less<>> values_;
    std::vector<std::string> positional_;
};

/// Parses a finite double from text or throws Error(Usage) naming `what`.
double parse_double(std::string_view text, std::string_view what);
long long parse_int(std::string_view text, std::string_view what);

struct Command {
    std::string name;
    std::string summary;
    std::string usage; ///< e.g. "quadface check FDT... [--json]"
    std::vector<OptionSpec> options;
    std::function<int(const Args&)> run;
};

/// Adds a command to the dispatcher; use through a file-scope `const Registrar`.
struct Registrar {
    explicit Registrar(Command command);
};

const std::map<std::string, Command>& commands();

/// Common options every subcommand accepts.
std::vector<OptionSpec> with_common_options(std::vector<OptionSpec> options);

/// The project's data folder (scenes/): $QUADFACE_DATA, else the source tree's scenes/.
std::string data_dir();

/// The shared folder beside the checkout (heads/ict-facekit-light.tar.xz lies there):
/// $QUADFACE_SHARED, else ../shared relative to the source tree.
std::string default_shared_dir();

} // namespace quadface::cli
