// The one JSON reading path (ident/core/json_document.h): located parse errors, locations of values
// and keys counted in UTF-8 characters, the nesting limit, numbers beyond a double, repeated keys,
// and messages that survive a NUL inside a key.

#include "ident/core/json_document.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const JsonFileKind kKind{"test file", {{"/parameters", "parameter"}}};

std::string error_of(const std::string& text) {
  try {
    parse_json(text, "t.json", kKind);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << text.substr(0, 80);
  return "";
}

// n nested arrays around a number: "[[[1]]]" for n = 3.
std::string nested_arrays(int n) { return std::string(n, '[') + "1" + std::string(n, ']'); }

TEST(JsonDocument, LocatesValuesAndKeysByJsonPointer) {
  const std::string text = "{\n  \"a\": {\"b\": [10, {\"c/d\": true}]},\n  \"e~f\": null\n}";
  const ParsedJson<nlohmann::json> parsed = parse_json(text, "t.json", kKind);
  const JsonDocument& doc = parsed.document;
  EXPECT_EQ(format_location(doc.at("")), "t.json:1:1: ");
  EXPECT_EQ(format_location(doc.at("/a")), "t.json:2:8: ");
  EXPECT_EQ(format_location(doc.key_at("/a")), "t.json:2:3: ");
  EXPECT_EQ(format_location(doc.at("/a/b/0")), "t.json:2:15: ");
  EXPECT_EQ(format_location(doc.at("/a/b/1")), "t.json:2:19: ");
  EXPECT_EQ(format_location(doc.key_at(json_pointer("/a/b/1", "c/d"))), "t.json:2:20: ");
  EXPECT_EQ(format_location(doc.key_at(json_pointer("", "e~f"))), "t.json:3:3: ");
  // A missing member is located at its nearest ancestor.
  EXPECT_FALSE(doc.contains("/a/missing"));
  EXPECT_EQ(format_location(doc.at("/a/missing/deeper")), "t.json:2:8: ");
  EXPECT_THAT(doc.error("/a/b/0", "expected a string").what(), StartsWith("t.json:2:15: at /a/b/0: expected a string"));
  // No text: the file only, and the pointer says where.
  EXPECT_EQ(format_location(JsonDocument("mem.json").at("/a")), "mem.json: ");
  EXPECT_EQ(std::string(JsonDocument().error("/x", "bad").what()), "at /x: bad");
}

TEST(JsonDocument, ColumnsCountUtf8CharactersNotBytes) {
  // "Ölprüfstand – Ä" has 15 characters and 20 bytes; the stray ',' after it is character 28 of the line.
  const std::string text = "{\"note\": \"\xC3\x96lpr\xC3\xBC" "fstand \xE2\x80\x93 \xC3\x84\",, \"x\": 1}";
  EXPECT_THAT(error_of(text), StartsWith("t.json:1:28: test file is not valid JSON: syntax error while parsing object key"));
  // And a value's location after multibyte characters on an earlier line and on its own line.
  const std::string located = "{\"\xC3\xA4\": 1,\n \"\xE2\x82\xAC\xE2\x82\xAC\": [true]}";
  const ParsedJson<nlohmann::json> parsed = parse_json(located, "t.json", kKind);
  EXPECT_EQ(format_location(parsed.document.at("/\xE2\x82\xAC\xE2\x82\xAC/0")), "t.json:2:9: ");
}

TEST(JsonDocument, ParseErrorsNameTheTokenAndWhatWasExpected) {
  EXPECT_THAT(error_of("{\"a\": 1 \"b\": 2}"),
              StartsWith("t.json:1:9: test file is not valid JSON: syntax error while parsing object - unexpected "
                         "string literal; expected '}'"));
  EXPECT_THAT(error_of(""), StartsWith("t.json:1:1: test file is not valid JSON"));
  EXPECT_THAT(error_of("{\"a\": [1, 2}"), StartsWith("t.json:1:12: test file is not valid JSON"));
}

TEST(JsonDocument, NestingUpToTheLimitIsReadDeeperIsALocatedError) {
  EXPECT_NO_THROW(parse_json(nested_arrays(kMaxJsonNesting), "t.json", kKind));
  // Level 257 opens at character 257; the error comes from the scan, before nlohmann parses.
  EXPECT_THAT(error_of(nested_arrays(kMaxJsonNesting + 1)),
              StartsWith("t.json:1:257: test file: objects and arrays nest deeper than 256 levels here"));
  // 100 000 levels (a stack overflow for any recursive reader): the same error, found in linear time.
  EXPECT_THAT(error_of(" " + nested_arrays(100000)), StartsWith("t.json:1:258: test file: objects and arrays nest"));
  // Objects count as levels too, and a malformed text before the deep part is reported first.
  std::string objects;
  for (int i = 0; i < 300; ++i) objects += "{\"k\": ";
  EXPECT_THAT(error_of(objects), StartsWith("t.json:1:1537: test file: objects and arrays nest deeper"));
  EXPECT_THAT(error_of("[1 2, " + nested_arrays(300) + "]"), HasSubstr("not valid JSON"));
}

TEST(JsonDocument, NumbersBeyondADoubleAreLocatedAtTheLiteral) {
  EXPECT_THAT(error_of("{\n  \"a\": [1, -2e400]\n}"),
              StartsWith("t.json:2:12: number out of the range of a double (-2e400)"));
  EXPECT_NO_THROW(parse_json("[1e-400, 1.7e308]", "t.json", kKind));  // underflow to 0 and the largest: fine
}

TEST(JsonDocument, RepeatedKeysAreErrorsAtTheSecondNamingTheFirst) {
  EXPECT_THAT(error_of("{\"a\": {\"b\": 1,\n \"b\": 2}}"),
              StartsWith("t.json:2:2: duplicate key \"b\" (first given at line 1, column 8)"));
  EXPECT_THAT(error_of("{\"parameters\": {\"x\": 1, \"x\": 2}}"),
              StartsWith("t.json:1:25: duplicate parameter 'x' (first given at line 1, column 17)"));
  // The repeated member's value does not take over the first one's locations.
  const JsonDocument doc("{\"a\": [1], \"a\": {\"z\": 0}}", "t.json");
  EXPECT_EQ(format_location(doc.at("/a/0")), "t.json:1:8: ");
  EXPECT_FALSE(doc.contains("/a/z"));
  ASSERT_EQ(doc.duplicate_keys().size(), 1u);
  EXPECT_EQ(doc.duplicate_keys()[0].pointer, "/a");
}

TEST(JsonDocument, AKeyWithANulDoesNotCutTheMessage) {
  const ParsedJson<nlohmann::json> parsed = parse_json("{\"a\\u0000b\": 1}", "t.json", kKind);
  const std::string key = parsed.value.items().begin().key();
  ASSERT_EQ(key.size(), 3u);
  const InputError e = parsed.document.error(json_pointer("", key), "unknown key \"" + key + "\"; expected c");
  EXPECT_EQ(std::string(e.what()), "t.json:1:14: at /a\\u0000b: unknown key \"a\\u0000b\"; expected c");
}

TEST(JsonPointer, EscapesTildeAndSlash) {
  EXPECT_EQ(json_pointer("/a", "b/c~d"), "/a/b~1c~0d");
  EXPECT_EQ(json_pointer("", std::size_t{3}), "/3");
}

}  // namespace
}  // namespace hydroid
