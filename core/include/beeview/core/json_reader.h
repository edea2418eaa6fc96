// beeview core: reading a JSON input file (species, skydome, georeference,
// effects, season manifest) into typed values, with errors that name the file,
// the line and the dotted field.
//
//   const JsonReader doc = JsonReader::load("quad.skydome.json");
//   const JsonObject root = doc.root({"panorama", "radius_m", "centre_m"}, "a skydome file");
//   const double radius_m = root.number("radius_m", JsonRange::above(0));
//   const std::vector<double> centre_m = root.numbers("centre_m", 3);
//
// Every object is opened with the list of its keys: any other key is an error
// ("unknown key", on the key's line), so that a misspelt key cannot silently
// leave a default in place; keys starting with '_' are comments and always
// allowed. Reading a key that was not declared is a programming error
// (std::logic_error).
//
// Every error is a beeview::InputError(file, line, field, message): file is the
// reader's label, line the 1-based line of the offending key (object members)
// or value (array elements, the top level), field the dotted path
// ("border.lateral[3]", "haze.colour"). A missing key is reported on the line
// of the object that lacks it.
//
// Views (JsonObject, JsonArray) share the parsed document: they stay valid
// after the JsonReader they came from is gone. Nothing here prints.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "beeview/core/input_error.h"

namespace beeview {

namespace detail {
struct JsonDocument;
}

class JsonObject;
class JsonArray;

// The keys an object may have: a braced list of names ({"lat_deg", "lon_deg"})
// or a list made at run time (e.g. the quality presets' names).
using JsonKeys = std::vector<std::string>;

// The allowed values of a number: an interval whose ends may be open or
// infinite. The default allows every (finite) number.
struct JsonRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;

  // [min, max].
  static JsonRange closed(double min, double max) { return {min, max, false, false}; }
  // (min, max].
  static JsonRange left_open(double min, double max) { return {min, max, true, false}; }
  // [min, max).
  static JsonRange right_open(double min, double max) { return {min, max, false, true}; }
  // (min, +inf): e.g. above(0) for a positive distance.
  static JsonRange above(double min) { return {min, std::numeric_limits<double>::infinity(), true, false}; }
  // [min, +inf).
  static JsonRange at_least(double min) { return {min, std::numeric_limits<double>::infinity(), false, false}; }

  // Whether v is inside (NaN never is).
  bool contains(double v) const;
  // The interval as an error message shows it: "[-90, 90]", "(0, 90]", "> 0", ">= 1".
  std::string describe() const;
};

// One parsed JSON file.
class JsonReader {
 public:
  // Parses `text`; `label` names it in errors (a path, or "<built-in honeybee>").
  // Throws InputError(label, line, "", "invalid JSON: ...") with the line of
  // the syntax error (or of the token nlohmann names, e.g. a number that
  // overflows a double).
  JsonReader(const std::string& text, std::string label);
  // Reads and parses the file at `path` (the label is the path). Throws
  // InputError if it cannot be read or is not JSON.
  static JsonReader load(const std::string& path);

  // The top-level value as an object whose keys may be `keys` (and '_'
  // comments). Throws InputError "<what> must be a JSON object, got array"
  // otherwise, or "unknown key" on the first (in file order) undeclared key.
  JsonObject root(const JsonKeys& keys, const std::string& what = "the file") const;

  // Line (1-based) of the value named by a dotted field ("border.lateral[1].elevation_deg"):
  // of its longest prefix present in the file ("border.lateral[1]" here, a
  // pair), 0 if not even its first component is (or the field is empty).
  int line_of(const std::string& field) const;
  // Throws InputError(label, line_of(field), field, message): for checks made
  // on values after they were read (e.g. a constructor's validation), so that
  // they too name the line.
  [[noreturn]] void fail(const std::string& field, const std::string& message) const;

  const std::string& label() const;
  // The parsed document (nlohmann::json, keys sorted; no positions).
  const nlohmann::json& json() const;

 private:
  std::shared_ptr<const detail::JsonDocument> doc_;
};

// What JsonObject and JsonArray share: where the value is.
class JsonView {
 public:
  // Dotted field of this value ("" for the top level).
  const std::string& field() const { return field_; }
  // Line (1-based) of this value: its key's line for an object member, else
  // the line where the value starts.
  int line() const { return line_; }
  // The file's label.
  const std::string& file() const;
  // The value itself, for what the typed accessors do not cover.
  const nlohmann::json& json() const { return *value_; }
  // Throws InputError(file, line(), field(), message).
  [[noreturn]] void fail(const std::string& message) const;

 protected:
  JsonView(std::shared_ptr<const detail::JsonDocument> doc, const nlohmann::json* value, int node,
           std::string field, int line)
      : doc_(std::move(doc)), value_(value), node_(node), field_(std::move(field)), line_(line) {}
  // Child views and their errors.
  struct Child {
    const nlohmann::json* value;  // null: absent
    int node;                     // line-map node, -1 if unknown
    std::string field;
    int line;
  };
  Child child(const nlohmann::json* value, const std::string& component, std::string field) const;
  double to_number(const Child& c, const JsonRange& range) const;
  std::string to_string(const Child& c) const;
  std::vector<double> to_numbers(const Child& c, std::size_t count, const JsonRange& range, const char* what) const;
  JsonObject to_object(const Child& c, const JsonKeys& keys) const;
  JsonArray to_array(const Child& c, const char* what) const;
  [[noreturn]] void fail_at(const Child& c, const std::string& message) const;

  friend class JsonReader;
  std::shared_ptr<const detail::JsonDocument> doc_;
  const nlohmann::json* value_;
  int node_;
  std::string field_;
  int line_;
};

// A JSON object whose keys were declared when it was opened (JsonReader::root,
// JsonObject::object, JsonArray::object). Required accessors throw "missing
// (required number)" etc. when the key is absent, "must be a number, got
// string" when its value has the wrong type.
class JsonObject : public JsonView {
 public:
  // Whether `key` is present.
  bool has(const char* key) const;

  // A number in `range` (a finite double; integers convert exactly up to 2^53).
  double number(const char* key, const JsonRange& range = {}) const;
  // As number(), or `fallback` (not range-checked) when the key is absent.
  double number_or(const char* key, double fallback, const JsonRange& range = {}) const;
  std::string string(const char* key) const;
  std::string string_or(const char* key, const std::string& fallback) const;
  // true or false.
  bool boolean(const char* key) const;
  bool boolean_or(const char* key, bool fallback) const;
  // A list of `count` numbers (any length if count is 0), each in `range`.
  // `what` (e.g. "list [x, y, z] of scene metres") replaces "list of 3
  // numbers" in the messages about the list's type and length.
  std::vector<double> numbers(const char* key, std::size_t count, const JsonRange& range = {},
                              const char* what = nullptr) const;
  // A nested object whose keys may be `keys` (unknown keys are errors).
  JsonObject object(const char* key, const JsonKeys& keys) const;
  // A nested list; `what` ("list of [elevation_deg, azimuth_deg]") names it in messages.
  JsonArray array(const char* key, const char* what = nullptr) const;

  // Dotted field of a member ("border.lateral").
  std::string field_of(const char* key) const;
  // Line of a member's key, or this object's line when the key is absent.
  int line_of(const char* key) const;
  // Throws InputError on the member's line, naming it: for checks that need
  // more than a type and a range (a name from a list, an image that cannot be read).
  [[noreturn]] void fail(const char* key, const std::string& message) const;
  using JsonView::fail;

 private:
  friend class JsonView;
  JsonObject(const JsonView& base, std::vector<std::string> keys) : JsonView(base), keys_(std::move(keys)) {}
  Child member(const char* key) const;
  std::vector<std::string> keys_;
};

// A JSON list; elements are named "field[i]".
class JsonArray : public JsonView {
 public:
  std::size_t size() const { return value_->size(); }
  bool empty() const { return value_->empty(); }

  // Element i (i < size(); std::out_of_range otherwise) as a number in `range`.
  double number(std::size_t i, const JsonRange& range = {}) const;
  std::string string(std::size_t i) const;
  // Element i as a list of `count` numbers (any length if 0); `what` as in JsonObject::numbers.
  std::vector<double> numbers(std::size_t i, std::size_t count, const JsonRange& range = {},
                              const char* what = nullptr) const;
  // Element i as an object whose keys may be `keys`.
  JsonObject object(std::size_t i, const JsonKeys& keys) const;
  JsonArray array(std::size_t i, const char* what = nullptr) const;

  std::string field_of(std::size_t i) const;
  int line_of(std::size_t i) const;
  [[noreturn]] void fail(std::size_t i, const std::string& message) const;
  using JsonView::fail;

 private:
  friend class JsonView;
  explicit JsonArray(const JsonView& base) : JsonView(base) {}
  Child element(std::size_t i) const;
};

}  // namespace beeview
