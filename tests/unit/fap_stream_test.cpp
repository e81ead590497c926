#include "quadface/error.hpp"
#include "quadface/fap_stream.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <unistd.h>

using namespace quadface;

namespace {

// A mask line with the given FAP numbers set; `width` 68 or 69.
std::string mask_line(std::initializer_list<int> on, std::size_t width = 68,
                      const char* separator = " ") {
    std::string line;
    for (std::size_t i = 1; i <= width; ++i) {
        bool set = false;
        for (int f : on) {
            set = set || static_cast<std::size_t>(f) == i;
        }
        if (i > 1) {
            line += separator;
        }
        line += set ? '1' : '0';
    }
    return line;
}

FapStream random_stream(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> value(-200000, 200000);
    std::uniform_int_distribution<int> frames(0, 40);
    std::bernoulli_distribution on(0.4);
    FapStream s;
    s.name = "random_" + std::to_string(seed);
    const double fps_choices[] = {25.0, 30.0, 29.97, 12.5, 60.0, 1.0 / 3.0};
    s.fps = fps_choices[seed % 6];
    const int n = frames(rng);
    for (int f = 0; f < n; ++f) {
        FapFrame frame;
        for (std::size_t i = 2; i < fap_count; ++i) {
            if (on(rng)) {
                frame.mask.set(i);
                frame.value[i] = value(rng);
            }
        }
        s.frames.push_back(frame);
    }
    return s;
}

// The error message for parsing `text` (fails the test if it parses).
std::string parse_error(const std::string& text) {
    try {
        parse_fap_stream(text, "bad.fap");
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        return e.what();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return {};
}

double value_of(const FapFrame& frame, int fap) {
    return frame.value[static_cast<std::size_t>(fap - 1)];
}
bool has(const FapFrame& frame, int fap) {
    return frame.mask.test(static_cast<std::size_t>(fap - 1));
}

const std::string header = "2.1 test 25 1\n";

} // namespace

TEST(FapStream, RandomStreamsRoundTripLosslessly) {
    for (unsigned seed = 1; seed <= 60; ++seed) {
        const FapStream original = random_stream(seed);
        const std::string text = format_fap_stream(original);
        const FapStream back = parse_fap_stream(text, "random.fap");
        ASSERT_EQ(back.name, original.name);
        ASSERT_EQ(back.fps, original.fps) << "seed " << seed;
        ASSERT_EQ(back.frames.size(), original.frames.size());
        for (std::size_t f = 0; f < original.frames.size(); ++f) {
            ASSERT_EQ(back.frames[f], original.frames[f]) << "seed " << seed << " frame " << f;
        }
        // Writing what was read gives the same bytes.
        EXPECT_EQ(format_fap_stream(back), text);
    }
}

TEST(FapStream, WriterIsStrict) {
    FapStream s;
    s.name = "two words";
    s.fps = 25;
    FapFrame frame;
    frame.mask.set(0); // FAP 1 and 2: never written
    frame.value[0] = 7;
    frame.mask.set(1);
    frame.value[1] = 3;
    frame.mask.set(2);
    frame.value[2] = 199.6; // rounded to an integer
    frame.mask.set(67);
    frame.value[67] = -12.4;
    s.frames.push_back(frame);
    const std::string text = format_fap_stream(s);
    EXPECT_EQ(text, "2.1 two_words 25 1\n" + mask_line({3, 68}) + "\n0 200 -12\n");

    s.frames[0].value[2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(format_fap_stream(s), Error);
    s.frames[0].value[2] = 0;
    s.fps = -1;
    EXPECT_THROW(format_fap_stream(s), Error);
}

TEST(FapStream, FileRoundTripIsAtomicAndLossless) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("quadface_fap_stream_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "clip.fap").string();
    const FapStream original = random_stream(7);
    write_fap_stream(path, original);
    const FapStream back = read_fap_stream(path);
    ASSERT_EQ(back.frames.size(), original.frames.size());
    for (std::size_t f = 0; f < original.frames.size(); ++f) {
        EXPECT_EQ(back.frames[f], original.frames[f]);
    }
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) {
        ++files;
    }
    EXPECT_EQ(files, 1u) << "a temporary file was left behind";
    std::filesystem::remove_all(dir);
    try {
        read_fap_stream(path);
        FAIL() << "a missing file was read";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Input);
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    }
}

// --- dialects (reference/mpeg4.md §4) ----------------------------------------------------------

TEST(FapStreamDialects, ReferenceExampleWithComment) {
    // §4.4: jaw opens while both lip corners rise.
    const std::string m = mask_line({3, 12, 13});
    const std::string text = "# tiny test: jaw opens while both lip corners rise\n"
                             "2.1 jaw_and_smile 25 3\n" +
                             m + "\n0 0 0 0\n" + m + "\n1 200 60 60\n" + m + "\n2 400 120 120\n";
    const FapStream s = parse_fap_stream(text, "tiny.fap");
    EXPECT_EQ(s.name, "jaw_and_smile");
    EXPECT_EQ(s.fps, 25.0);
    ASSERT_EQ(s.frames.size(), 3u);
    EXPECT_EQ(value_of(s.frames[2], 3), 400);
    EXPECT_EQ(value_of(s.frames[2], 12), 120);
    EXPECT_EQ(value_of(s.frames[1], 13), 60);
    EXPECT_TRUE(has(s.frames[0], 3));
    EXPECT_FALSE(has(s.frames[0], 4));
    EXPECT_EQ(s.frames[0].mask.count(), 3u);
}

TEST(FapStreamDialects, GretaSixtyNineFlagMask) {
    const std::string text = header + mask_line({19, 20}, 69) + "\n0 -450 -450\n";
    const FapStream s = parse_fap_stream(text, "greta.fap");
    ASSERT_EQ(s.frames.size(), 1u);
    EXPECT_EQ(value_of(s.frames[0], 19), -450);
    EXPECT_EQ(value_of(s.frames[0], 20), -450);
    EXPECT_EQ(s.frames[0].mask.count(), 2u);
}

TEST(FapStreamDialects, GretaSingleValueViseme) {
    // GJ bin/1-Welcome_1.fap: FAP 1 masked in, one number for it.
    const std::string text = header + mask_line({1, 31}, 69) + "\n0 0 175\n";
    const FapStream s = parse_fap_stream(text, "welcome.fap");
    EXPECT_FALSE(has(s.frames[0], 1)) << "FAP 1 is read and dropped";
    EXPECT_EQ(value_of(s.frames[0], 31), 175);
}

TEST(FapStreamDialects, StandardVisemeAndExpressionFields) {
    // FAP 1: select1 select2 blend def; FAP 2: select1 int1 select2 int2 init_face def.
    const std::string text =
        header + mask_line({1, 2, 3, 68}) + "\n0  3 7 32 1   1 63 6 20 0 1   210 -5\n";
    const FapStream s = parse_fap_stream(text, "std.fap");
    EXPECT_FALSE(has(s.frames[0], 1));
    EXPECT_FALSE(has(s.frames[0], 2));
    EXPECT_EQ(value_of(s.frames[0], 3), 210);
    EXPECT_EQ(value_of(s.frames[0], 68), -5);
    // Viseme in 4 fields, expression as a single number (10 values would be 4 + 6).
    const std::string mixed = header + mask_line({1, 2, 5}) + "\n0 3 7 32 1 4 -300\n";
    EXPECT_EQ(value_of(parse_fap_stream(mixed, "mixed.fap").frames[0], 5), -300);
    // Expression alone in 6 fields.
    const std::string expr = header + mask_line({2, 5}) + "\n0 1 63 0 0 0 1 77\n";
    EXPECT_EQ(value_of(parse_fap_stream(expr, "expr.fap").frames[0], 5), 77);
}

TEST(FapStreamDialects, CrlfTabsBlankLinesAndTrailingComments) {
    const std::string text = "\r\n# made on Windows\r\n2.1\tC:\\Users\\x\\TempFile\t25\t2\r\n\r\n" +
                             mask_line({3, 4}, 68, "\t") + " \r\n" +
                             "0\t10  -20 # the first frame\r\n" + "   \r\n" + mask_line({3, 4}) +
                             "\r\n1 11 -21\r\n\r\n";
    const FapStream s = parse_fap_stream(text, "crlf.fap");
    EXPECT_EQ(s.name, "C:\\Users\\x\\TempFile");
    ASSERT_EQ(s.frames.size(), 2u);
    EXPECT_EQ(value_of(s.frames[0], 3), 10);
    EXPECT_EQ(value_of(s.frames[0], 4), -20);
    EXPECT_EQ(value_of(s.frames[1], 4), -21);
}

TEST(FapStreamDialects, HeaderNameWithSpaces) {
    const std::string text =
        "2.1 C:\\Documents and Settings\\clip 30 1\n" + mask_line({3}) + "\n0 5\n";
    const FapStream s = parse_fap_stream(text, "spaces.fap");
    EXPECT_EQ(s.name, "C:\\Documents and Settings\\clip");
    EXPECT_EQ(s.fps, 30.0);
}

TEST(FapStreamDialects, HeaderlessStream) {
    // SEMAINE example2.fap starts with a mask line.
    const std::string text = mask_line({48}) + "\n0 100\n" + mask_line({48}) + "\n1 200\n";
    const FapStream s = parse_fap_stream(text, "dir/example2.fap");
    EXPECT_EQ(s.name, "example2");
    EXPECT_EQ(s.fps, 25.0);
    EXPECT_TRUE(s.fps_assumed) << "the 25 fps is assumed, not read";
    ASSERT_EQ(s.frames.size(), 2u);
    EXPECT_EQ(value_of(s.frames[1], 48), 200);
    EXPECT_FALSE(parse_fap_stream("2.1 x 25 1\n" + mask_line({48}) + "\n0 100\n", "h.fap")
                     .fps_assumed);
}

TEST(FapStreamDialects, DecimalValuesAndAbsoluteFrameNumbers) {
    // Xface reads values with atof; Greta numbers frames absolutely.
    const std::string text =
        "2.1 x 25 2\n" + mask_line({3}) + "\n100 12.5\n" + mask_line({3}) + "\n101 +7\n";
    const FapStream s = parse_fap_stream(text, "dec.fap");
    EXPECT_EQ(value_of(s.frames[0], 3), 12.5);
    EXPECT_EQ(value_of(s.frames[1], 3), 7);
}

TEST(FapStreamDialects, EmptyFramesAndZeroFrameStream) {
    EXPECT_TRUE(parse_fap_stream("2.1 nothing 25 0\n", "zero.fap").frames.empty());
    const FapStream s = parse_fap_stream("2.1 x 25 1\n" + mask_line({}) + "\n0\n", "e.fap");
    ASSERT_EQ(s.frames.size(), 1u);
    EXPECT_EQ(s.frames[0].mask.count(), 0u);
}

// --- malformed files: each names the line ------------------------------------------------------

TEST(FapStreamMalformed, EachIsRejectedNamingTheLine) {
    const std::string m3 = mask_line({3});
    struct Case {
        std::string text;
        std::string expected; // "bad.fap:LINE: ..." prefix and a word of the problem
        std::string word;
    };
    const std::vector<Case> cases{
        {"", "bad.fap:1:", "empty"},
        {"# only a comment\n\n", "bad.fap:1:", "empty"},
        {"0 10 20 30\n" + m3 + "\n0 1\n", "bad.fap:1:", "missing header"},
        {"2.1 x 25\n" + m3 + "\n0 1\n", "bad.fap:1:", "missing header"},
        {"2.1 x -25 1\n" + m3 + "\n0 1\n", "bad.fap:1:", "fps"},
        {"2.1 x 0 1\n" + m3 + "\n0 1\n", "bad.fap:1:", "fps"},
        {"2.1 x nan 1\n" + m3 + "\n0 1\n", "bad.fap:1:", "fps"},
        {"2.1 x 25 1.5\n" + m3 + "\n0 1\n", "bad.fap:1:", "frame count"},
        {"2.1 x 25 99999999999999999999\n" + m3 + "\n0 1\n", "bad.fap:1:", "out of range"},
        {"2.1 x 25 2\n" + m3 + "\n0 1\n", "bad.fap:1:", "header says 2"},
        {header + mask_line({3}, 67) + "\n0 1\n", "bad.fap:2:", "67 flags"},
        {header + mask_line({3}, 70) + "\n0 1\n", "bad.fap:2:", "70 flags"},
        {header + mask_line({3}, 69).substr(0, 135) + " 1\n0 1\n", "bad.fap:2:", "69"},
        {header + "2" + m3.substr(1) + "\n0 1\n", "bad.fap:2:", "0 or 1"},
        {header + "# c\n" + m3 + "\n0\n", "bad.fap:4:", "0 value(s)"},
        {header + m3 + "\n0 1 2\n", "bad.fap:3:", "2 value(s)"},
        {header + m3 + "\n0 abc\n", "bad.fap:3:", "not a number"},
        {header + m3 + "\n0 12x\n", "bad.fap:3:", "not a number"},
        {header + m3 + "\n0 0x10\n", "bad.fap:3:", "not a number"},
        {header + m3 + "\n0 nan\n", "bad.fap:3:", "not finite"},
        {header + m3 + "\n0 -inf\n", "bad.fap:3:", "not finite"},
        {header + m3 + "\n0 1e7\n", "bad.fap:3:", "out of range"},
        {header + m3 + "\n0 1e400\n", "bad.fap:3:", "out of range"},
        {header + m3 + "\n0.5 1\n", "bad.fap:3:", "frame number"},
        {header + m3 + "\n-1 1\n", "bad.fap:3:", "frame number"},
        {header + m3 + "\n", "bad.fap:2:", "without a values line"},
        {"2.1 x 25 2\n" + m3 + "\n0 1\n" + m3 + "\n2 1\n", "bad.fap:5:", "follows 0"},
        {"2.1 x 25 2\n" + m3 + "\n0 1\n" + m3 + "\n0 1\n", "bad.fap:5:", "follows 0"},
        {header + mask_line({1, 3}) + "\n0 1 2 3\n", "bad.fap:3:", "FAP 1 takes 4"},
        {header + mask_line({1, 3}) + "\n0 300 5\n", "bad.fap:3:", "0..255"},
        {header + mask_line({1, 3}) + "\n0 1.5 5\n", "bad.fap:3:", "not an integer"},
    };
    for (const auto& c : cases) {
        const std::string message = parse_error(c.text);
        EXPECT_EQ(message.rfind(c.expected, 0), 0u) << message << "\nfor:\n" << c.text;
        EXPECT_NE(message.find(c.word), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
}
