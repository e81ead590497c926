#include "quadface/error.hpp"
#include "quadface/job_file.hpp"

#include <gtest/gtest.h>

using quadface::JobFile;
using quadface::JobOptionSpec;

namespace {

const std::vector<std::string> types{"sheet", "turntable"};

std::optional<std::vector<JobOptionSpec>> lookup(std::string_view command) {
    if (command == "turntable") {
        return std::vector<JobOptionSpec>{{"output", true, false},
                                          {"frame-count", true, false},
                                          {"fps", true, false},
                                          {"t", true, false},
                                          {"expression", true, true},
                                          {"quiet", false, false},
                                          {"help", false, false}};
    }
    if (command == "sheet") {
        return std::vector<JobOptionSpec>{{"output", true, false}};
    }
    return std::nullopt;
}

JobFile parse(const std::string& text) {
    return quadface::parse_job_file(text, "jobs/x.json", lookup, types);
}

std::string error_of(const std::string& text) {
    try {
        parse(text);
    } catch (const quadface::Error& e) {
        EXPECT_EQ(e.kind(), quadface::ErrorKind::Input);
        return e.what();
    }
    ADD_FAILURE() << "no error for " << text;
    return {};
}

} // namespace

TEST(JobFile, KeysBecomeArguments) {
    const JobFile job = parse(R"({
  "version": 1,
  "command": "turntable",
  "description": "a test",
  "output": "out/t_####.png",
  "frame_count": 48,
  "fps": 12.5,
  "t": [0.25, 1],
  "expression": ["joy", "anger"],
  "quiet": true,
  "inputs": "a.fap"
})");
    EXPECT_EQ(job.command, "turntable");
    const std::vector<std::string> expected{
        "--expression", "joy", "--expression", "anger", "--fps", "12.5", "--frame-count", "48",
        "--output", "out/t_####.png", "--quiet", "--t", "0.25,1", "--", "a.fap"};
    EXPECT_EQ(job.argv, expected);
    EXPECT_EQ(job.option_lines.at("fps"), 7u);
    EXPECT_EQ(job.inputs_line, 11u);
    EXPECT_EQ(job.locate("--fps: 'x' is not a finite number"),
              "jobs/x.json:7: --fps: 'x' is not a finite number");
    EXPECT_EQ(job.locate("option '--frame-count' needs a value"),
              "jobs/x.json:6: option '--frame-count' needs a value");
    EXPECT_EQ(job.locate("a.fap: cannot open file"), "jobs/x.json:11: a.fap: cannot open file");
    EXPECT_EQ(job.locate("no device"), "jobs/x.json: no device");
    // An error about the file an option names points at that option's key.
    EXPECT_EQ(job.locate("out/t_####.png: output directory out does not exist"),
              "jobs/x.json:5: out/t_####.png: output directory out does not exist");
}

TEST(JobFile, FalseSwitchIsOmitted) {
    const JobFile job = parse(R"({"command": "sheet"})");
    EXPECT_TRUE(job.argv.empty());
    const JobFile quiet = parse("{\"command\": \"turntable\", \"quiet\": false}");
    EXPECT_TRUE(quiet.argv.empty());
}

TEST(JobFile, ErrorsNameFileAndLine) {
    EXPECT_EQ(error_of("{\n \"command\": \"sheet\",\n \"outptu\": \"a.png\"\n}"),
              "jobs/x.json:3: unknown key 'outptu' for a 'sheet' job (keys: inputs, output)");
    EXPECT_EQ(error_of("{\n\n \"command\": \"movie\"\n}"),
              "jobs/x.json:3: unknown job type 'movie' (sheet, turntable)");
    EXPECT_EQ(error_of("{\"output\": \"a.png\"}").rfind("jobs/x.json:1: missing \"command\"", 0),
              0u);
    EXPECT_EQ(error_of("{\"command\": \"turntable\",\n\"quiet\": 1}"),
              "jobs/x.json:2: 'quiet' is a switch: use true or false, not number");
    EXPECT_EQ(error_of("{\"command\": \"turntable\",\n\n\"fps\": true}"),
              "jobs/x.json:3: 'fps' needs a string or a number, not boolean");
    EXPECT_EQ(error_of("{\"command\": \"turntable\",\n\"fps\": {\"a\": 1}}"),
              "jobs/x.json:2: 'fps' needs a string or a number, not object");
    EXPECT_EQ(error_of("{\"command\": \"turntable\",\n\"fps\": []}"),
              "jobs/x.json:2: 'fps' is an empty list");
    EXPECT_EQ(error_of("{\"command\": \"sheet\",\n\"output\": \"a\",\n\"output\": \"b\"}"),
              "jobs/x.json:3: key 'output' appears more than once");
    EXPECT_EQ(error_of("{\"command\": \"turntable\",\n\"fps\": 1,\n\"help\": true}").substr(0, 14),
              "jobs/x.json:3:");
    EXPECT_EQ(error_of("{\"command\": \"sheet\",\n\"version\": 2}"),
              "jobs/x.json:2: \"version\" must be 1 (the only job-file version)");
    EXPECT_EQ(error_of("[1, 2]"), "jobs/x.json:1: a job file is a JSON object, not array");
    EXPECT_EQ(error_of("{\n\"command\": \"sheet\",\n\"output\": \"a\" \"b\"\n}"),
              "jobs/x.json:3: malformed JSON");
    EXPECT_EQ(error_of("{\"command\": \"sheet\",\n \"inputs\": [3]}"),
              "jobs/x.json:2: \"inputs\" must be a file name or a list of file names");
}

// Found by job_file_fuzz: the JSON parser stops at a NUL byte, so whatever follows it is not part
// of the document and must not be scanned (it held a key with a raw control character).
TEST(JobFile, TextAfterANulByteIsNotScannedForKeys) {
    const std::string text = std::string("{\"command\": \"sheet\"}") + '\0' + "{\"a\x0f\": 1}";
    EXPECT_EQ(parse(text).command, "sheet");
}
