#include "io/json_reader.hpp"
#include "quadface/error.hpp"

#include <gtest/gtest.h>

#include <functional>

using namespace quadface;

namespace {

const std::string sample = R"({
  "schema": "quadface.test",
  "version": 1,
  "regions": {
    "jaw": {
      "a0": 1.5,
      "a1": "x"
    },
    "brow": {"a0": 2}
  },
  "points": [
    {"fdp": "4.1"},
    {
      "fdp": 7
    }
  ]
})";

std::string error_of(const std::function<void()>& read) {
    try {
        read();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return {};
}

TEST(JsonReader, LinesOfMembersAndElements) {
    const auto doc = JsonDocument::parse(sample, "t.json");
    EXPECT_EQ(doc.line_of("schema"), 2u);
    EXPECT_EQ(doc.line_of("version"), 3u);
    EXPECT_EQ(doc.line_of("regions"), 4u);
    EXPECT_EQ(doc.line_of("regions.jaw"), 5u);
    EXPECT_EQ(doc.line_of("regions.jaw.a0"), 6u);
    EXPECT_EQ(doc.line_of("regions.jaw.a1"), 7u);
    EXPECT_EQ(doc.line_of("regions.brow.a0"), 9u);
    EXPECT_EQ(doc.line_of("points[0]"), 12u);
    EXPECT_EQ(doc.line_of("points[1].fdp"), 14u);
    // Unrecorded paths fall back to their nearest ancestor.
    EXPECT_EQ(doc.line_of("regions.jaw.a7"), 5u);
    EXPECT_EQ(doc.line_of("nothing"), 1u); // the document's own line
}

TEST(JsonReader, ErrorsNameFileLineAndField) {
    const auto doc = JsonDocument::parse(sample, "t.json");
    const JsonField root = doc.root();
    EXPECT_EQ(error_of([&] { root.at("regions").at("jaw").at("a1").number(); }),
              "t.json:7: regions.jaw.a1 must be a number");
    EXPECT_EQ(error_of([&] { root.at("regions").at("jaw").at("a2"); }),
              "t.json:5: regions.jaw.a2 is missing");
    EXPECT_EQ(error_of([&] { root.at("points").elements()[1].at("fdp").string(); }),
              "t.json:14: points[1].fdp must be a non-empty string");
    EXPECT_EQ(error_of([&] { root.at("regions").at("jaw").only_keys({"a0"}); }),
              "t.json:7: regions.jaw.a1 is an unknown key (expected a0)");
    EXPECT_EQ(error_of([&] { root.at("regions").at("brow").at("a0").number_in(0, 1); }),
              "t.json:9: regions.brow.a0 must be a number in [0, 1]");
    EXPECT_EQ(error_of([&] { root.at("points").elements(3); }),
              "t.json:11: points must be an array of at least 3 elements");
    EXPECT_EQ(error_of([&] { root.at("version").string(); }),
              "t.json:3: version must be a non-empty string");
    EXPECT_EQ(error_of([&] { expect_header(root, "quadface.other", 1); }),
              "t.json:2: schema must be \"quadface.other\"");
    EXPECT_EQ(error_of([&] { expect_header(root, "quadface.test", 2); }),
              "t.json:3: version 1 is not supported; this build reads version 2");
    EXPECT_NO_THROW(expect_header(root, "quadface.test", 1));
    EXPECT_EQ(error_of([&] { doc.root().at("regions").elements(); }),
              "t.json:4: regions must be an array");
}

TEST(JsonReader, TypedReadsAcceptWhatTheyPromise) {
    const auto doc = JsonDocument::parse(
        R"({"n": -2.5, "i": 4000000000, "big": 18446744073709551615, "s": "", "b": false})",
        "t.json");
    const JsonField root = doc.root();
    EXPECT_EQ(root.at("n").number(), -2.5);
    EXPECT_EQ(root.at("i").integer_in(0, 0xffffffffLL), 4000000000LL);
    EXPECT_EQ(error_of([&] { root.at("n").integer_in(0, 9); }),
              "t.json:1: n must be an integer");
    EXPECT_EQ(error_of([&] { root.at("big").integer_in(0, 9); }),
              "t.json:1: big must be an integer in [0, 9]");
    EXPECT_EQ(root.at("s").string(true), "");
    EXPECT_FALSE(root.at("b").boolean());
    EXPECT_TRUE(root.has("b"));
    EXPECT_FALSE(root.find("missing").has_value());
    EXPECT_EQ(root.members().size(), 5u);
}

TEST(JsonReader, MalformedTextKeepsTheParserMessage) {
    EXPECT_EQ(error_of([] { JsonDocument::parse("{\n  \"a\": NaN\n}", "bad.json"); }),
              "bad.json:2: malformed JSON (NaN and Infinity are not JSON numbers)");
    EXPECT_EQ(error_of([] { JsonDocument::parse("{\"a\":\n 1e999}", "big.json"); }),
              "big.json:2: number 1e999 is out of range (not a finite double)");
}

TEST(JsonReader, AKeyGivenTwiceIsAnErrorAtItsSecondPlace) {
    EXPECT_EQ(error_of([] { JsonDocument::parse("{\"a\": {\"b\": 1,\n \"b\": 2}}", "d.json"); }),
              "d.json:2: key 'a.b' appears more than once");
    EXPECT_EQ(error_of([] { JsonDocument::parse("{\"a\": 1,\n\n\"a\": 1}", "d.json"); }),
              "d.json:3: key 'a' appears more than once");
    // The same key in different objects is fine.
    EXPECT_NO_THROW(JsonDocument::parse(R"({"p": [{"a": 1}, {"a": 2}], "q": {"a": 3}})", "ok.json"));
    // A key with a dot in it is its own key, not the member of another object.
    EXPECT_NO_THROW(JsonDocument::parse(R"({"x": {"y": 1}, "x.y": 2})", "dots.json"));
    EXPECT_NO_THROW(JsonDocument::parse(R"({"x.y": 2, "x": {"y": 1}})", "dots.json"));
}

TEST(JsonReader, NumbersAtLineEndsAndCrlf) {
    const auto doc = JsonDocument::parse("{\r\n\"a\": 1\r\n,\"b\": [\r\n{\"c\": 2}\r\n]}", "t.json");
    EXPECT_EQ(doc.line_of("a"), 2u);
    EXPECT_EQ(doc.line_of("b"), 3u);
    EXPECT_EQ(doc.line_of("b[0].c"), 4u);
}

} // namespace
