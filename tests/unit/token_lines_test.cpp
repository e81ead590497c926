// The tokenizer under the .fap and .pts readers: physical line numbers survive blank lines, CRLF
// and comments, so every parse error can name its line.
#include "io/token_lines.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using quadface::token_lines;

namespace {

std::vector<std::string> tokens_of(const quadface::TokenLine& line) {
    return {line.tokens.begin(), line.tokens.end()};
}

} // namespace

TEST(TokenLines, NumbersPhysicalLinesAndSkipsBlankOnes) {
    const auto lines = token_lines("a b\r\n\n  \t\n c\td \r\n");
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0].number, 1u);
    EXPECT_EQ(tokens_of(lines[0]), (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(lines[1].number, 4u);
    EXPECT_EQ(tokens_of(lines[1]), (std::vector<std::string>{"c", "d"}));
    EXPECT_EQ(quadface::physical_line_count("a b\r\n\n  \t\n c\td \r\n"), 5u);
    EXPECT_TRUE(token_lines("").empty());
}

TEST(TokenLines, ACommentTokenEndsItsLineOnlyWhenAsked) {
    const auto with = token_lines("1 2 # three\n# all comment\n4#5\n", '#');
    ASSERT_EQ(with.size(), 2u);
    EXPECT_EQ(tokens_of(with[0]), (std::vector<std::string>{"1", "2"}));
    // '#' inside a token is not a comment: only a token that starts with it is.
    EXPECT_EQ(with[1].number, 3u);
    EXPECT_EQ(tokens_of(with[1]), (std::vector<std::string>{"4#5"}));
    const auto without = token_lines("1 # 2\n");
    ASSERT_EQ(without.size(), 1u);
    EXPECT_EQ(tokens_of(without[0]), (std::vector<std::string>{"1", "#", "2"}));
}
