#include "quadface/job_file.hpp"

#include "io/json_file.hpp"
#include "quadface/error.hpp"

#include <algorithm>
#include <set>

namespace quadface {

namespace {

using nlohmann::json;

std::string normalise_key(std::string key) {
    std::replace(key.begin(), key.end(), '_', '-');
    return key;
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i) {
        out += (i ? std::string(separator) : std::string()) + items[i];
    }
    return out;
}

const char* type_name(const json& value) { return value.type_name(); }

} // namespace

std::vector<std::pair<std::string, std::size_t>> top_level_key_lines(std::string_view text) {
    std::vector<std::pair<std::string, std::size_t>> keys;
    std::size_t line = 1;
    int depth = 0;
    bool root_is_object = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
        } else if (c == '{' || c == '[') {
            if (depth == 0) {
                root_is_object = c == '{';
            }
            ++depth;
        } else if (c == '}' || c == ']') {
            if (--depth == 0) {
                // The document ends here. nlohmann's parser stops at a NUL byte, so text after
                // it (never parsed, maybe not JSON) must not be scanned for keys either.
                break;
            }
        } else if (c == '"') {
            const std::size_t start = i;
            const std::size_t start_line = line;
            for (++i; i < text.size() && text[i] != '"'; ++i) {
                if (text[i] == '\\') {
                    ++i;
                }
            }
            if (depth != 1 || !root_is_object) {
                continue;
            }
            std::size_t j = i + 1;
            while (j < text.size() && (text[j] == ' ' || text[j] == '\t' || text[j] == '\r' ||
                                       text[j] == '\n')) {
                ++j;
            }
            if (j < text.size() && text[j] == ':') {
                // Decode escapes with the real parser; the token is valid JSON.
                const std::string raw(text.substr(start, i - start + 1));
                keys.emplace_back(json::parse(raw).get<std::string>(), start_line);
            }
        }
    }
    return keys;
}

std::string JobFile::locate(const std::string& message) const {
    std::size_t best_len = 0;
    std::size_t best_line = 0;
    for (const auto& [name, line] : option_lines) {
        const std::string flag = "--" + name;
        std::size_t pos = message.find(flag);
        while (pos != std::string::npos) {
            const std::size_t end = pos + flag.size();
            const bool whole = end == message.size() || message[end] == '\'' ||
                               message[end] == ':' || message[end] == ' ' || message[end] == '=';
            if (whole && flag.size() > best_len) {
                best_len = flag.size();
                best_line = line;
            }
            pos = message.find(flag, pos + 1);
        }
    }
    if (best_line == 0) {
        // Errors about a file an option names start with that path ("out: output path is a
        // directory"): map them to the option's line too.
        for (std::size_t i = 0; i + 1 < argv.size() && argv[i] != "--"; ++i) {
            const auto it = argv[i].size() > 2 ? option_lines.find(argv[i].substr(2))
                                               : option_lines.end();
            const std::string& value = argv[i + 1];
            if (it != option_lines.end() && !value.empty() && value.rfind("--", 0) != 0 &&
                message.rfind(value + ":", 0) == 0) {
                best_line = it->second;
                break;
            }
        }
    }
    if (best_line == 0) {
        for (const auto& input : inputs) {
            if (!input.empty() && message.find(input) != std::string::npos) {
                best_line = inputs_line;
                break;
            }
        }
    }
    if (best_line == 0) {
        return source + ": " + message;
    }
    return source + ":" + std::to_string(best_line) + ": " + message;
}

JobFile parse_job_file(std::string_view text, std::string_view source, const JobSpecLookup& specs,
                       const std::vector<std::string>& job_types) {
    JobFile job;
    job.source = std::string(source);
    const json root = parse_json_text(text, source);
    auto fail = [&](std::size_t line, const std::string& problem) -> void {
        throw_input(job.source + ":" + std::to_string(line) + ": " + problem);
    };
    if (!root.is_object()) {
        fail(1, "a job file is a JSON object, not " + std::string(type_name(root)));
    }
    const auto key_lines = top_level_key_lines(text);
    std::map<std::string, std::size_t, std::less<>> line_of;
    std::set<std::string> seen;
    for (const auto& [raw, line] : key_lines) {
        const std::string key = normalise_key(raw);
        if (!seen.insert(key).second) {
            fail(line, "key '" + raw + "' appears more than once");
        }
        line_of[raw] = line;
    }
    auto line_for = [&](const std::string& raw) {
        auto it = line_of.find(raw);
        return it == line_of.end() ? std::size_t{1} : it->second;
    };

    if (root.contains("version")) {
        const json& v = root["version"];
        if (!v.is_number_integer() || v.get<long long>() != 1) {
            fail(line_for("version"), "\"version\" must be 1 (the only job-file version)");
        }
    }
    if (!root.contains("command")) {
        fail(1, "missing \"command\": the job type (" + join(job_types, ", ") + ")");
    }
    job.command_line = line_for("command");
    if (!root["command"].is_string()) {
        fail(job.command_line, "\"command\" must be a string (" + join(job_types, ", ") + ")");
    }
    job.command = root["command"].get<std::string>();
    const auto spec = std::find(job_types.begin(), job_types.end(), job.command) != job_types.end()
                          ? specs(job.command)
                          : std::nullopt;
    if (!spec) {
        fail(job.command_line,
             "unknown job type '" + job.command + "' (" + join(job_types, ", ") + ")");
    }

    std::vector<std::string> options;
    for (const auto& [raw_key, value] : root.items()) {
        const std::string key = normalise_key(raw_key);
        const std::size_t line = line_for(raw_key);
        if (key == "version" || key == "command") {
            continue;
        }
        if (key == "description") {
            if (!value.is_string()) {
                fail(line, "\"description\" must be a string");
            }
            continue;
        }
        if (key == "inputs") {
            job.inputs_line = line;
            const json list = value.is_array() ? value : json::array({value});
            for (const auto& item : list) {
                if (!item.is_string()) {
                    fail(line, "\"inputs\" must be a file name or a list of file names");
                }
                job.inputs.push_back(item.get<std::string>());
            }
            continue;
        }
        const auto option = std::find_if(spec->begin(), spec->end(),
                                         [&](const JobOptionSpec& o) { return o.name == key; });
        if (option == spec->end() || key == "help") {
            std::vector<std::string> names{"inputs"};
            for (const auto& o : *spec) {
                if (o.name != "help") {
                    names.push_back(o.name);
                }
            }
            fail(line, "unknown key '" + raw_key + "' for a '" + job.command +
                           "' job (keys: " + join(names, ", ") + ")");
        }
        job.option_lines[key] = line;
        if (!option->takes_value) {
            if (!value.is_boolean()) {
                fail(line, "'" + raw_key + "' is a switch: use true or false, not " +
                               std::string(type_name(value)));
            }
            if (value.get<bool>()) {
                options.push_back("--" + key);
            }
            continue;
        }
        // A named copy: clang 14 cannot capture a structured binding in a lambda.
        const std::string& key_text = raw_key;
        auto scalar = [&](const json& item) -> std::string {
            if (item.is_string()) {
                return item.get<std::string>();
            }
            if (item.is_number()) {
                return item.dump(); // shortest text that reads back to the same number
            }
            fail(line, "'" + key_text + "' needs a string or a number, not " +
                           std::string(type_name(item)));
            return {};
        };
        if (value.is_array()) {
            if (value.empty()) {
                fail(line, "'" + raw_key + "' is an empty list");
            }
            std::vector<std::string> items;
            for (const auto& item : value) {
                items.push_back(scalar(item));
            }
            if (option->repeatable) {
                for (const auto& item : items) {
                    options.push_back("--" + key);
                    options.push_back(item);
                }
            } else {
                options.push_back("--" + key);
                options.push_back(join(items, ","));
            }
        } else {
            options.push_back("--" + key);
            options.push_back(scalar(value));
        }
    }
    job.argv = std::move(options);
    if (!job.inputs.empty()) {
        job.argv.push_back("--");
        job.argv.insert(job.argv.end(), job.inputs.begin(), job.inputs.end());
    }
    return job;
}

} // namespace quadface
