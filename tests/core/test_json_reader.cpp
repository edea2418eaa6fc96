// The JSON reader (core/include/beeview/core/json_reader.h): typed fields,
// the line of every error, unknown keys.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/core/json_reader.h"
#include "test_util.h"

using namespace beeview;

namespace {

// Runs f, expects an InputError and returns it.
template <class F>
InputError error_of(F&& f) {
  return beeview::test::input_error_of(std::forward<F>(f));
}

// Replaces every "\n" by "\r\n".
std::string crlf(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
  return out;
}

// A sky with a colour and a sun, numbered by line.
const std::string kSky =
    "{\n"                                       // 1
    "  \"name\": \"dusk\",\n"                   // 2
    "  \"radius_m\": 2000,\n"                   // 3
    "  \"sky\": {\n"                            // 4
    "    \"horizon\": [0.8, 0.9, 1.0],\n"       // 5
    "    \"colour\":\n"                         // 6
    "      [0.2,\n"                             // 7
    "       0.4, 0.9]\n"                        // 8
    "  },\n"                                    // 9
    "  \"border\": {\"lateral\": [\n"           // 10
    "    [0, 150],\n"                           // 11
    "    [10, 151],\n"                          // 12
    "    [20, \"x\"],\n"                        // 13
    "    [30, 160]]},\n"                        // 14
    "  \"shadows\": true\n"                     // 15
    "}\n";

}  // namespace

// A type error, a range error and an unknown key each name the line of their
// key; the message is "file:line: field: reason".
TEST(JsonReader, KeyOnLineNIsReportedOnLineN) {
  const std::string text = "{\n  \"a\": 1,\n  \"b\": \"two\",\n  \"c\": -3,\n  \"dd\": 4\n}\n";
  const JsonReader doc(text, "x.json");
  const JsonObject root = doc.root({"a", "b", "c", "d", "dd"});
  EXPECT_EQ(root.number("a"), 1.0);

  const InputError type = error_of([&] { root.number("b"); });
  EXPECT_STREQ(type.what(), "x.json:3: b: must be a number, got string");
  EXPECT_EQ(type.line(), 3);

  const InputError range = error_of([&] { root.number("c", JsonRange::at_least(0)); });
  EXPECT_STREQ(range.what(), "x.json:4: c: must be >= 0, got -3");

  const InputError unknown = error_of([&] { JsonReader(text, "x.json").root({"a", "b", "c"}); });
  EXPECT_EQ(unknown.line(), 5);
  EXPECT_EQ(unknown.field(), "dd");
  EXPECT_STREQ(unknown.what(), "x.json:5: dd: unknown key (known keys: a, b, c)");

  // A missing key: the line of the object that lacks it.
  const InputError missing = error_of([&] { root.number("d"); });
  EXPECT_STREQ(missing.what(), "x.json:1: d: missing (required number)");
}

// Nested objects and arrays: dotted fields and the line of each element
// (a member's value on the line after its key is reported on the key's line).
TEST(JsonReader, NestedFieldsAndArrayElementsNameTheirLines) {
  const JsonReader doc(kSky, "sky.json");
  const JsonObject root = doc.root({"name", "radius_m", "sky", "border", "shadows"});
  const JsonObject sky = root.object("sky", {"horizon", "colour"});
  EXPECT_EQ(sky.line(), 4);
  EXPECT_EQ(sky.numbers("colour", 3), (std::vector<double>{0.2, 0.4, 0.9}));

  const InputError colour = error_of([&] { sky.numbers("colour", 3, JsonRange::closed(0, 0.5)); });
  EXPECT_STREQ(colour.what(), "sky.json:8: sky.colour[2]: must be in [0, 0.5], got 0.9");
  const InputError length = error_of([&] { sky.numbers("colour", 4); });
  EXPECT_STREQ(length.what(), "sky.json:6: sky.colour: must be an array of 4 numbers, got 3 elements");

  const JsonArray lateral = root.object("border", {"lateral"}).array("lateral");
  ASSERT_EQ(lateral.size(), 4u);
  EXPECT_EQ(lateral.line(), 10);
  EXPECT_EQ(lateral.line_of(3), 14);
  EXPECT_EQ(lateral.numbers(1, 2), (std::vector<double>{10, 151}));
  const InputError pair = error_of([&] { lateral.numbers(2, 2); });
  EXPECT_STREQ(pair.what(), "sky.json:13: border.lateral[2][1]: must be a number, got string");
  const InputError what = error_of([&] { lateral.numbers(3, 3, {}, "triple of numbers [e, a, w]"); });
  EXPECT_STREQ(what.what(), "sky.json:14: border.lateral[3]: must be a triple of numbers [e, a, w], got 2 elements");

  // Fields named after the fact (a constructor's validation): the longest present prefix.
  EXPECT_EQ(doc.line_of("border.lateral[1].elevation_deg"), 12);
  EXPECT_EQ(doc.line_of("sky.colour[1]"), 8);
  EXPECT_EQ(doc.line_of("sky.colour"), 6);
  EXPECT_EQ(doc.line_of("shadows"), 15);
  EXPECT_EQ(doc.line_of("nowhere.else"), 0);
  EXPECT_EQ(doc.line_of(""), 0);
  EXPECT_STREQ(error_of([&] { doc.fail("border.lateral[3].azimuth_deg", "too wide"); }).what(),
               "sky.json:14: border.lateral[3].azimuth_deg: too wide");

  const InputError wrong = error_of([&] { root.object("shadows", {"x"}); });
  EXPECT_STREQ(wrong.what(), "sky.json:15: shadows: must be an object {x}, got boolean");
  EXPECT_TRUE(root.boolean("shadows"));
  EXPECT_EQ(root.string("name"), "dusk");
  EXPECT_EQ(root.string_or("name", "x"), "dusk");
}

// Strings may hold braces, brackets, commas, colons, quotes (escaped), escaped
// backslashes and "\n" escapes: none of them moves a line or ends a value.
TEST(JsonReader, StringsWithBracesQuotesAndEscapesDoNotShiftLines) {
  const std::string text =
      "{\"a\": \"}{][,:\\\"\", \"b\\\"q\": \"\\\\\", \"c\": \"\\n\\n\\n\\\\\\\"{\",\n"  // 1
      " \"d\\u00fcr\": {\"e\": \"[\\\"\\\\\"},\n"                                        // 2
      " \"\\ud83d\\ude00\": [\"]\", \"\\\"]\",\n"                                         // 3
      "   {\"f\": \"x\"}],\n"                                                            // 4
      " \"g\": \"last\", \"bad\": 1\n"                                                   // 5
      "}\n";
  const JsonReader doc(text, "s.json");
  const JsonObject root = doc.root({"a", "b\"q", "c", "d\xC3\xBCr", "\xF0\x9F\x98\x80", "g", "bad"});
  EXPECT_EQ(root.string("a"), "}{][,:\"");
  EXPECT_EQ(root.line_of("b\"q"), 1);
  EXPECT_EQ(root.string("c"), "\n\n\n\\\"{");
  EXPECT_EQ(root.line_of("d\xC3\xBCr"), 2);  // the key decoded as nlohmann decodes it
  const JsonArray emoji = root.array("\xF0\x9F\x98\x80");
  EXPECT_EQ(emoji.line(), 3);
  EXPECT_EQ(emoji.string(1), "\"]");
  EXPECT_EQ(emoji.line_of(2), 4);
  const InputError f = error_of([&] { emoji.object(2, {"f"}).number("f"); });
  EXPECT_EQ(f.line(), 4);
  EXPECT_EQ(f.field(), "\xF0\x9F\x98\x80[2].f");
  EXPECT_EQ(root.line_of("g"), 5);
  const InputError bad = error_of([&] { JsonReader(text, "s.json").root({"a", "b\"q", "c", "d\xC3\xBCr",
                                                                         "\xF0\x9F\x98\x80", "g"}); });
  EXPECT_EQ(bad.line(), 5);
  EXPECT_EQ(bad.field(), "bad");
}

// CRLF line ends (and a UTF-8 byte order mark) give the same lines as LF.
TEST(JsonReader, CrlfFilesHaveTheSameLines) {
  for (const std::string& text : {crlf(kSky), "\xEF\xBB\xBF" + crlf(kSky)}) {
    const JsonReader doc(text, "w.json");
    const JsonObject root = doc.root({"name", "radius_m", "sky", "border", "shadows"});
    EXPECT_EQ(root.line_of("radius_m"), 3);
    EXPECT_EQ(error_of([&] { root.object("sky", {"horizon", "colour"}).numbers("colour", 3, JsonRange::closed(0, 0.5)); })
                  .line(),
              8);
    EXPECT_EQ(error_of([&] { root.object("border", {"lateral"}).array("lateral").numbers(2, 2); }).line(), 13);
    EXPECT_EQ(error_of([&] { JsonReader(text, "w.json").root({"name", "radius_m", "sky", "border"}); }).line(), 15);
  }
  const InputError syntax = error_of([] { JsonReader(crlf("{\n  \"a\": 1,\n  \"b\": ,\n}\n"), "w.json"); });
  EXPECT_EQ(syntax.line(), 3);
}

// An unknown key is refused on its own line; the first one in the file is
// named (not the first in nlohmann's sorted order); '_' keys are comments.
TEST(JsonReader, UnknownKeysAreRefusedInFileOrderAndCommentsAllowed) {
  const std::string text =
      "{\"_comment\": \"anything\",\n"
      " \"zeta\": 1,\n"
      " \"alpha\": 2,\n"
      " \"sun\": {\"_note\": 0, \"elevation_deg\": 3,\n"
      "         \"colour\": 4}}\n";
  const InputError top = error_of([&] { JsonReader(text, "k.json").root({"sun"}); });
  EXPECT_EQ(top.field(), "zeta");
  EXPECT_EQ(top.line(), 2);
  const JsonObject root = JsonReader(text, "k.json").root({"zeta", "alpha", "sun"});
  const InputError nested = error_of([&] { root.object("sun", {"elevation_deg"}); });
  EXPECT_STREQ(nested.what(), "k.json:5: sun.colour: unknown key (known keys: elevation_deg)");
  EXPECT_NO_THROW(root.object("sun", {"elevation_deg", "colour"}));
  // A key list made at run time (e.g. from a table of names).
  JsonKeys runtime = {"zeta", "alpha"};
  runtime.push_back("sun");
  EXPECT_NO_THROW(JsonReader(text, "k.json").root(runtime));
  // Reading a key the object was not opened with is a bug in the reader, not bad input.
  EXPECT_THROW(root.number("beta"), std::logic_error);
  EXPECT_THROW(root.has("_comment"), std::logic_error);
}

// Optional values, booleans, ranges, syntax errors and repeated keys.
TEST(JsonReader, OptionalValuesRangesAndSyntaxErrors) {
  const JsonReader doc("{\"x\": 0.5, \"on\": \"yes\", \"x\": 7,\n \"n\": []}", "o.json");
  const JsonObject root = doc.root({"x", "y", "on", "n", "s"});
  EXPECT_EQ(root.number("x"), 7.0);  // a repeated key: the last one, as nlohmann keeps it
  EXPECT_EQ(root.number_or("y", -1.5, JsonRange::above(0)), -1.5);
  EXPECT_EQ(root.string_or("s", "none"), "none");
  EXPECT_TRUE(root.boolean_or("y", true));
  EXPECT_FALSE(root.has("y"));
  EXPECT_STREQ(error_of([&] { root.number_or("x", 1, JsonRange::left_open(0, 1)); }).what(),
               "o.json:1: x: must be in (0, 1], got 7");
  EXPECT_STREQ(error_of([&] { root.number("x", JsonRange::right_open(-540, 7)); }).what(),
               "o.json:1: x: must be in [-540, 7), got 7");
  EXPECT_STREQ(error_of([&] { root.boolean("on"); }).what(), "o.json:1: on: must be true or false, got string");
  EXPECT_STREQ(error_of([&] { root.string("y"); }).what(), "o.json:1: y: missing (required string)");
  EXPECT_TRUE(root.array("n").empty());
  EXPECT_EQ(root.array("n").line(), 2);
  EXPECT_THROW(root.array("n").number(0), std::out_of_range);

  EXPECT_STREQ(error_of([] { JsonReader("[1, 2]", "a.json").root({}, "a season manifest"); }).what(),
               "a.json:1: a season manifest must be a JSON object, got array");
  const InputError syntax = error_of([] { JsonReader("{\n\n  \"a\": tru}", "b.json"); });
  EXPECT_EQ(syntax.line(), 3);
  EXPECT_NE(std::string(syntax.what()).find("invalid JSON"), std::string::npos);
  EXPECT_EQ(error_of([] { JsonReader("{\"a\":\n 1e999}", "c.json"); }).line(), 2);  // overflow
  EXPECT_EQ(error_of([] { JsonReader::load("/nonexistent/file.json"); }).file(), "/nonexistent/file.json");
}

// Deep nesting is scanned without recursion.
TEST(JsonReader, DeepNestingIsScannedWithoutRecursion) {
  const int depth = 100000;
  const std::string text = "{\"a\":\n" + std::string(depth, '[') + "1" + std::string(depth, ']') + "}";
  const JsonReader doc(text, "d.json");
  const JsonObject root = doc.root({"a"});
  EXPECT_EQ(root.array("a").line(), 1);
  EXPECT_EQ(doc.line_of("a[0][0][0]"), 2);
  EXPECT_EQ(root.array("a").array(0).line(), 2);
}
