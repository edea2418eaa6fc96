#include "beeview/core/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace beeview {
namespace detail {

// Line of every value in the file, as a tree: node 0 is the top-level value,
// the children of a node are named by their key (objects) or decimal index
// (arrays). For an object member the line is that of its key.
//
// Hand-written because nlohmann-json 3.11 (the version in Debian 12) keeps no
// source positions in its DOM; positions came with 3.12 (JSON_DIAGNOSTIC_POSITIONS).
class JsonLineMap {
 public:
  // One pass over `text`, which nlohmann has already accepted (so it is not
  // validated again; on anything unexpected the pass stops and the values not
  // reached get their parent's line).
  explicit JsonLineMap(const std::string& text);

  // The child of `node` named `component`, -1 if there is none.
  int child(int node, const std::string& component) const {
    const auto it = children_.find({node, component});
    return it == children_.end() ? -1 : it->second;
  }
  int line(int node) const { return node >= 0 && node < static_cast<int>(lines_.size()) ? lines_[node] : 0; }

 private:
  int add(int parent, std::string component, int line) {
    lines_.push_back(line);
    const int node = static_cast<int>(lines_.size()) - 1;
    // A repeated key: nlohmann keeps the last value, so does the map.
    if (parent >= 0) children_[{parent, std::move(component)}] = node;
    return node;
  }
  std::vector<int> lines_;
  std::map<std::pair<int, std::string>, int> children_;
};

namespace {

void append_utf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The scanner's cursor: position and line (counted at '\n', as nlohmann
// counts them, so CRLF files have the same lines).
struct Cursor {
  const std::string& t;
  std::size_t p = 0;
  int line = 1;

  bool done() const { return p >= t.size(); }
  void skip_blanks() {
    for (; p < t.size(); ++p) {
      const char c = t[p];
      if (c == '\n')
        ++line;
      else if (c != ' ' && c != '\t' && c != '\r')
        break;
    }
  }
  unsigned hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4 && p < t.size(); ++k, ++p) {
      const char c = t[p];
      v = 16 * v + static_cast<unsigned>(c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10);
    }
    return v;
  }
  // A string at p (p at its opening quote), decoded as nlohmann decodes keys
  // (escapes, \u with surrogate pairs, to UTF-8); p moves past the closing quote.
  std::string read_string() {
    std::string out;
    ++p;
    while (p < t.size()) {
      const char c = t[p++];
      if (c == '"') break;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (p >= t.size()) break;
      const char e = t[p++];
      switch (e) {
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF && p + 1 < t.size() && t[p] == '\\' && t[p + 1] == 'u') {
            p += 2;
            const unsigned low = hex4();
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, cp);
          break;
        }
        default: out += e;  // \" \\ \/
      }
    }
    return out;
  }
  // A string value: skipped, not decoded (an escaped quote does not end it).
  void skip_string() {
    ++p;
    while (p < t.size()) {
      const char c = t[p++];
      if (c == '"') return;
      if (c == '\\') ++p;
    }
  }
  // A number, true, false or null.
  void skip_scalar() {
    while (p < t.size() && std::string_view(" \t\r\n,]}").find(t[p]) == std::string_view::npos) ++p;
  }
};

}  // namespace

JsonLineMap::JsonLineMap(const std::string& text) {
  Cursor in{text};
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) in.p = 3;  // nlohmann skips a UTF-8 byte order mark
  struct Open {
    int node;
    bool object;
    std::size_t next_index;
  };
  std::vector<Open> open;  // the containers around the cursor (no recursion: nesting may be deep)
  enum { kValue, kMember, kAfter } state = kValue;
  int parent = -1, key_line = 0;
  std::string component;
  for (;;) {
    in.skip_blanks();
    if (in.done()) return;
    if (state == kValue) {
      const int node = add(parent, std::move(component), key_line > 0 ? key_line : in.line);
      const char c = in.t[in.p];
      state = kAfter;
      if (c == '{' || c == '[') {
        ++in.p;
        open.push_back({node, c == '{', 0});
        in.skip_blanks();
        if (!in.done() && (in.t[in.p] == '}' || in.t[in.p] == ']')) {
          ++in.p;
          open.pop_back();
        } else {
          state = kMember;
        }
      } else if (c == '"') {
        in.skip_string();
      } else {
        in.skip_scalar();
      }
    } else if (state == kMember) {
      Open& o = open.back();
      parent = o.node;
      if (o.object) {
        if (in.t[in.p] != '"') return;
        key_line = in.line;
        component = in.read_string();
        in.skip_blanks();
        if (in.done() || in.t[in.p] != ':') return;
        ++in.p;
      } else {
        key_line = 0;
        component = std::to_string(o.next_index++);
      }
      state = kValue;
    } else {
      if (open.empty()) return;
      const char c = in.t[in.p++];
      if (c == ',')
        state = kMember;
      else if (c == '}' || c == ']')
        open.pop_back();
      else
        return;
    }
  }
}

struct JsonDocument {
  std::string label;
  nlohmann::json value;
  JsonLineMap lines;
};

}  // namespace detail

namespace {

using detail::JsonDocument;

std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back as v
  return std::string(buf, r.ptr);
}

// "a number", "an object {x, y, z}".
std::string with_article(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string_view("aeiou").find(noun[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + noun;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int line_of_byte(const std::string& text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n'));
}

nlohmann::json parse_text(const std::string& text, const std::string& label) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message names line and column; keep it, prefixed with the file.
    throw InputError(label, line_of_byte(text, e.byte), "", std::string("invalid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // e.g. "number overflow parsing '1e999'": locate the quoted token for the line.
    const std::string msg = e.what();
    int line = 0;
    const auto q1 = msg.find('\''), q2 = msg.rfind('\'');
    if (q1 != std::string::npos && q2 > q1) {
      const auto at = text.find(msg.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) line = line_of_byte(text, at);
    }
    throw InputError(label, line, "", "invalid JSON: " + msg);
  }
}

}  // namespace

// ---- JsonRange ----

bool JsonRange::contains(double v) const {
  const bool above_min = min_open ? v > min : v >= min;
  const bool below_max = max_open ? v < max : v <= max;
  return above_min && below_max;
}

std::string JsonRange::describe() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return (min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) + (max_open ? ")" : "]");
  if (has_min) return (min_open ? "> " : ">= ") + format_number(min);
  if (has_max) return (max_open ? "< " : "<= ") + format_number(max);
  return "any number";
}

// ---- JsonReader ----

JsonReader::JsonReader(const std::string& text, std::string label) {
  nlohmann::json value = parse_text(text, label);
  doc_ = std::make_shared<const JsonDocument>(
      JsonDocument{std::move(label), std::move(value), detail::JsonLineMap(text)});
}

JsonReader JsonReader::load(const std::string& path) { return JsonReader(read_text_file(path), path); }

const std::string& JsonReader::label() const { return doc_->label; }
const nlohmann::json& JsonReader::json() const { return doc_->value; }

JsonObject JsonReader::root(const JsonKeys& keys, const std::string& what) const {
  const JsonView top(doc_, &doc_->value, 0, "", doc_->lines.line(0));
  if (!doc_->value.is_object())
    top.fail(what + " must be a JSON object, got " + doc_->value.type_name());
  return top.to_object({&doc_->value, 0, "", top.line()}, keys);
}

int JsonReader::line_of(const std::string& field) const {
  // Components: "border.lateral[1].elevation_deg" -> border, lateral, 1, elevation_deg.
  int node = 0, line = 0;
  std::size_t i = 0;
  while (i < field.size()) {
    std::size_t end;
    std::string component;
    if (field[i] == '[') {
      end = field.find(']', i);
      if (end == std::string::npos) break;
      component = field.substr(i + 1, end - i - 1);
      ++end;
    } else {
      end = std::min(field.find('.', i), field.find('[', i));
      component = field.substr(i, end == std::string::npos ? std::string::npos : end - i);
    }
    node = doc_->lines.child(node, component);
    if (node < 0) break;
    line = doc_->lines.line(node);
    if (end == std::string::npos) break;
    i = end < field.size() && field[end] == '.' ? end + 1 : end;
  }
  return line;
}

void JsonReader::fail(const std::string& field, const std::string& message) const {
  throw InputError(doc_->label, line_of(field), field, message);
}

// ---- JsonView ----

const std::string& JsonView::file() const { return doc_->label; }

void JsonView::fail(const std::string& message) const { throw InputError(doc_->label, line_, field_, message); }

void JsonView::fail_at(const Child& c, const std::string& message) const {
  throw InputError(doc_->label, c.line, c.field, message);
}

JsonView::Child JsonView::child(const nlohmann::json* value, const std::string& component, std::string field) const {
  Child c{value, -1, std::move(field), line_};  // absent: on this value's line
  if (value && node_ >= 0) {
    c.node = doc_->lines.child(node_, component);
    if (c.node >= 0) c.line = doc_->lines.line(c.node);
  }
  return c;
}

double JsonView::to_number(const Child& c, const JsonRange& range) const {
  if (!c.value) fail_at(c, "missing (required number)");
  if (!c.value->is_number()) fail_at(c, std::string("must be a number, got ") + c.value->type_name());
  const double v = c.value->get<double>();
  if (!std::isfinite(v)) fail_at(c, "must be a finite number, got " + format_number(v));
  if (!range.contains(v)) {
    const bool interval = std::isfinite(range.min) && std::isfinite(range.max);
    fail_at(c, std::string("must be ") + (interval ? "in " : "") + range.describe() + ", got " + format_number(v));
  }
  return v;
}

std::string JsonView::to_string(const Child& c) const {
  if (!c.value) fail_at(c, "missing (required string)");
  if (!c.value->is_string()) fail_at(c, std::string("must be a string, got ") + c.value->type_name());
  return c.value->get<std::string>();
}

std::vector<double> JsonView::to_numbers(const Child& c, std::size_t count, const JsonRange& range,
                                         const char* what) const {
  const std::string noun =
      what ? what : count == 0 ? "array of numbers" : "array of " + std::to_string(count) + " numbers";
  if (!c.value) fail_at(c, "missing (required " + noun + ")");
  if (!c.value->is_array()) fail_at(c, "must be " + with_article(noun) + ", got " + c.value->type_name());
  if (count != 0 && c.value->size() != count)
    fail_at(c, "must be " + with_article(noun) + ", got " + std::to_string(c.value->size()) +
                   (c.value->size() == 1 ? " element" : " elements"));
  const JsonArray list = to_array(c, nullptr);
  std::vector<double> out;
  out.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(list.number(i, range));
  return out;
}

JsonObject JsonView::to_object(const Child& c, const JsonKeys& keys) const {
  const std::string noun = "object {" + joined(keys) + "}";
  if (!c.value) fail_at(c, "missing (required " + noun + ")");
  if (!c.value->is_object()) fail_at(c, "must be " + with_article(noun) + ", got " + c.value->type_name());
  const JsonObject obj(JsonView(doc_, c.value, c.node, c.field, c.line), keys);
  // The first unknown key in the file (nlohmann's objects are sorted by key).
  const Child* first = nullptr;
  Child unknown{nullptr, -1, "", 0};
  for (auto it = c.value->begin(); it != c.value->end(); ++it) {
    const std::string& key = it.key();
    if (!key.empty() && key[0] == '_') continue;  // a comment
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    const Child k = obj.child(&*it, key, obj.field_of(key.c_str()));
    if (!first || k.line < first->line) {
      unknown = k;
      first = &unknown;
    }
  }
  if (first) fail_at(*first, "unknown key (known keys: " + joined(keys) + ")");
  return obj;
}

JsonArray JsonView::to_array(const Child& c, const char* what) const {
  const std::string noun = what ? what : "array";
  if (!c.value) fail_at(c, "missing (required " + noun + ")");
  if (!c.value->is_array()) fail_at(c, "must be " + with_article(noun) + ", got " + c.value->type_name());
  return JsonArray(JsonView(doc_, c.value, c.node, c.field, c.line));
}

// ---- JsonObject ----

JsonView::Child JsonObject::member(const char* key) const {
  if (std::find(keys_.begin(), keys_.end(), key) == keys_.end())
    throw std::logic_error("JsonObject: key '" + field_of(key) + "' read but not declared when the object was opened");
  const auto it = value_->find(key);
  return child(it == value_->end() ? nullptr : &*it, key, field_of(key));
}

bool JsonObject::has(const char* key) const { return member(key).value != nullptr; }

double JsonObject::number(const char* key, const JsonRange& range) const { return to_number(member(key), range); }

double JsonObject::number_or(const char* key, double fallback, const JsonRange& range) const {
  const Child c = member(key);
  return c.value ? to_number(c, range) : fallback;
}

std::string JsonObject::string(const char* key) const { return to_string(member(key)); }

std::string JsonObject::string_or(const char* key, const std::string& fallback) const {
  const Child c = member(key);
  return c.value ? to_string(c) : fallback;
}

bool JsonObject::boolean(const char* key) const {
  const Child c = member(key);
  if (!c.value) fail_at(c, "missing (required true or false)");
  if (!c.value->is_boolean()) fail_at(c, std::string("must be true or false, got ") + c.value->type_name());
  return c.value->get<bool>();
}

bool JsonObject::boolean_or(const char* key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::vector<double> JsonObject::numbers(const char* key, std::size_t count, const JsonRange& range,
                                        const char* what) const {
  return to_numbers(member(key), count, range, what);
}

JsonObject JsonObject::object(const char* key, const JsonKeys& keys) const {
  return to_object(member(key), keys);
}

JsonArray JsonObject::array(const char* key, const char* what) const { return to_array(member(key), what); }

std::string JsonObject::field_of(const char* key) const { return field_.empty() ? key : field_ + "." + key; }

int JsonObject::line_of(const char* key) const { return member(key).line; }

void JsonObject::fail(const char* key, const std::string& message) const { fail_at(member(key), message); }

// ---- JsonArray ----

JsonView::Child JsonArray::element(std::size_t i) const {
  if (i >= value_->size())
    throw std::out_of_range("JsonArray: " + field_of(i) + " read, but the array has " +
                            std::to_string(value_->size()) + " elements");
  return child(&(*value_)[i], std::to_string(i), field_of(i));
}

double JsonArray::number(std::size_t i, const JsonRange& range) const { return to_number(element(i), range); }

std::string JsonArray::string(std::size_t i) const { return to_string(element(i)); }

std::vector<double> JsonArray::numbers(std::size_t i, std::size_t count, const JsonRange& range,
                                       const char* what) const {
  return to_numbers(element(i), count, range, what);
}

JsonObject JsonArray::object(std::size_t i, const JsonKeys& keys) const {
  return to_object(element(i), keys);
}

JsonArray JsonArray::array(std::size_t i, const char* what) const { return to_array(element(i), what); }

std::string JsonArray::field_of(std::size_t i) const { return field_ + "[" + std::to_string(i) + "]"; }

int JsonArray::line_of(std::size_t i) const { return element(i).line; }

void JsonArray::fail(std::size_t i, const std::string& message) const { fail_at(element(i), message); }

}  // namespace beeview
