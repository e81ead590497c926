#include "quadface/job_file.hpp"

#include "io/json_reader.hpp"
#include "quadface/error.hpp"

#include <algorithm>
#include <map>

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
    const JsonDocument doc = JsonDocument::parse(text, job.source);
    const json& root = doc.root().json();
    auto fail = [&](std::size_t line, const std::string& problem) -> void {
        throw_input(job.source + ":" + std::to_string(line) + ": " + problem);
    };
    if (!root.is_object()) {
        fail(1, "a job file is a JSON object, not " + std::string(type_name(root)));
    }
    auto line_for = [&](const std::string& raw) {
        const std::size_t line = doc.line_of(raw);
        return line == 0 ? std::size_t{1} : line;
    };
    // Equal keys are refused by the reader; keys equal once '_' reads as '-' are refused here,
    // at the later of the two.
    std::map<std::string, std::pair<std::string, std::size_t>> seen;
    for (const auto& [raw, value] : root.items()) {
        const auto [it, fresh] = seen.emplace(normalise_key(raw), std::pair{raw, line_for(raw)});
        if (!fresh) {
            const bool later = line_for(raw) >= it->second.second;
            fail(std::max(line_for(raw), it->second.second),
                 "key '" + (later ? raw : it->second.first) + "' appears more than once");
        }
    }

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
