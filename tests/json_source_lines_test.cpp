// Line numbers of JSON values by pointer, for error messages that point into a file.
#include <gtest/gtest.h>

#include "core/util/json_source_lines.hpp"

using rotorlab::JsonSourceLines;

TEST(JsonSourceLines, FindsTheLineOfEveryValue) {
  const std::string text =
      "{\n"
      "  \"a\": 1,\n"
      "  \"list\": [\n"
      "    {\"name\": \"x\"},\n"
      "    {\"name\": \"y\",\n"
      "     \"deep\": {\"k/ey\": [true, \"s\\\"t\"]}}\n"
      "  ],\n"
      "  \"esc\\u0061ped\": null\n"
      "}\n";
  const JsonSourceLines lines(text);
  EXPECT_EQ(lines.line(""), 1);
  EXPECT_EQ(lines.line("/a"), 2);
  EXPECT_EQ(lines.line("/list"), 3);
  EXPECT_EQ(lines.line("/list/0/name"), 4);
  EXPECT_EQ(lines.line("/list/1"), 5);
  EXPECT_EQ(lines.line("/list/1/deep/k~1ey/1"), 6);  // '/' in a key is escaped as ~1
  EXPECT_EQ(lines.line("/escaped"), 8);               // keys are compared decoded
}

TEST(JsonSourceLines, AMissingValueIsReportedAtItsParent) {
  const JsonSourceLines lines("{\n \"a\":\n  {\n   \"b\": 2}}");
  EXPECT_EQ(lines.line("/a/missing/deeper"), 3);
  EXPECT_EQ(lines.line("/nothing"), 1);
}

TEST(JsonSourceLines, PointerChildrenAndOffsets) {
  EXPECT_EQ(rotorlab::json_pointer_child("/a", "b~/c"), "/a/b~0~1c");
  EXPECT_EQ(rotorlab::line_of_offset("ab\ncd\nef", 0), 1);
  EXPECT_EQ(rotorlab::line_of_offset("ab\ncd\nef", 3), 2);
  EXPECT_EQ(rotorlab::line_of_offset("ab\ncd\nef", 100), 3);
}
