// Scene::load_ply: Stanford PLY meshes (Assimp's PLY importer), checked
// first by a walk of our own through the file's structure, with file:line
// errors.
//
// Why the walk: Assimp 5.2.5 (Debian 12) reads a truncated binary file past
// its end without a word (the missing bytes become coordinates and vertex
// indices), repeats the last record of an ASCII file that has fewer records
// than its header declares, keeps face indices beyond the vertex list (only
// aiProcess_ValidateDataStructure notices them, in a message without the
// file's face or line) and stores per-face ("wedge") texture coordinates per
// vertex, so that where two faces give a vertex different uvs, as at every
// seam of a photogrammetry texture atlas, one of them sees the other's uvs.
// The walk reads the header (the PLY format: Turk, "The PLY Polygon File
// Format", 1994) and every record as the header declares it, checks sizes,
// numbers and indices, and keeps the wedge texture coordinates; the values
// themselves (positions, colours, per-vertex uvs, the texture name) and the
// triangulation of polygons are Assimp's.
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/mesh.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/render/scene.h"
#include "scene_impl.h"

namespace beeview::render {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

// The PLY scalar type names (both spellings of the format's description).
bool parse_type(std::string_view name, PlyType& out) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [n, t] : kNames)
    if (name == n) return out = t, true;
  return false;
}

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 1;
}

bool is_float(PlyType t) { return t == PlyType::Float32 || t == PlyType::Float64; }

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count_type = PlyType::UInt8;  // lists only
  PlyType type = PlyType::Float32;      // the value (lists: each item)
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  int line = 0;                   // of its header record
  std::vector<PlyProperty> properties;
  int first_line = 0;             // ASCII: the line of its first record (0: none or binary)
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

// What the walk learnt of a PLY file.
struct PlyScan {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  int texture_line = 0;           // of the header's "comment TextureFile NAME" (0: none)
  std::string texture_name;
  std::uint64_t vertex_count = 0;
  std::uint64_t face_count = 0;
  std::size_t face_element = 0;   // index in elements (face_count > 0)
  // Per-face texture coordinates (the face element's "texcoord" list, as
  // Meshlab and Agisoft write them): u, v per corner of every face in file
  // order; empty when the file has none.
  std::vector<float> wedge_uv;
  bool blank_lines = false;       // ASCII: blank lines among the records (then record lines are unknown)
  std::vector<std::string> warnings;

  // The line of record `index` of an element (ASCII, one record per line), 0 where unknown.
  int line_of(std::size_t element, std::uint64_t index) const {
    const PlyElement& e = elements[element];
    if (format != PlyFormat::Ascii || blank_lines || e.first_line == 0) return 0;
    const std::uint64_t line = static_cast<std::uint64_t>(e.first_line) + index;
    return line > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ? 0 : static_cast<int>(line);
  }
};

// Buffered reading of the file: lines for the header and ASCII records, bytes
// for binary records.
class PlyReader {
 public:
  explicit PlyReader(const std::string& path) : in_(path, std::ios::binary), buffer_(1 << 20) {
    in_.seekg(0, std::ios::end);
    size_ = in_ ? static_cast<std::uint64_t>(in_.tellg()) : 0;
    in_.seekg(0);
  }
  bool is_open() const { return static_cast<bool>(in_); }

  // One line without its '\n' (and a '\r' before it); false at the end of
  // the file. A line longer than max_bytes sets too_long.
  bool line(std::string& out, std::size_t max_bytes, bool& too_long) {
    out.clear();
    too_long = false;
    bool any = false;
    while (true) {
      if (pos_ == end_ && !fill()) break;
      any = true;
      const char* start = buffer_.data() + pos_;
      const void* nl = std::memchr(start, '\n', end_ - pos_);
      const std::size_t n = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - start) : end_ - pos_;
      if (out.size() + n > max_bytes) {
        too_long = true;
        return true;
      }
      out.append(start, n);
      pos_ += n;
      if (nl) {
        ++pos_;
        break;
      }
    }
    if (!out.empty() && out.back() == '\r') out.pop_back();
    return any;
  }

  // Exactly n bytes (n <= the buffer size); false if the file ends first.
  bool bytes(void* out, std::size_t n) {
    char* dst = static_cast<char*>(out);
    while (n > 0) {
      if (pos_ == end_ && !fill()) return false;
      const std::size_t k = std::min(n, end_ - pos_);
      std::memcpy(dst, buffer_.data() + pos_, k);
      pos_ += k, dst += k, n -= k;
    }
    return true;
  }

  // Skips n bytes; false if the file ends first.
  bool skip(std::uint64_t n) {
    const std::size_t here = end_ - pos_;
    if (n <= here) {
      pos_ += static_cast<std::size_t>(n);
      return true;
    }
    n -= here;
    pos_ = end_ = 0;
    if (n > size_ - offset_) {
      offset_ = size_;
      return false;
    }
    offset_ += n;
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset_));
    return static_cast<bool>(in_);
  }

  // True if nothing but the end of the file follows.
  bool at_end() { return pos_ == end_ && !fill(); }
  // Bytes left from here to the end of the file.
  std::uint64_t remaining() const {
    const std::uint64_t here = offset_ - (end_ - pos_);
    return size_ > here ? size_ - here : 0;
  }

 private:
  bool fill() {
    in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    pos_ = 0;
    end_ = static_cast<std::size_t>(in_.gcount());
    offset_ += end_;
    return end_ > 0;
  }
  std::ifstream in_;
  std::vector<char> buffer_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t offset_ = 0;  // of buffer_'s end in the file
  std::uint64_t size_ = 0;    // of the file, when opened
};

std::vector<std::string_view> split_blanks(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;
constexpr std::size_t kMaxRecordLineBytes = std::size_t{1} << 20;

// The header, up to and including end_header.
PlyScan read_header(const std::string& path, PlyReader& in, int& line_no) {
  PlyScan scan;
  std::string line;
  bool too_long = false;
  std::size_t header_bytes = 0;
  bool format_seen = false;
  auto next = [&]() {
    if (!in.line(line, kMaxHeaderBytes, too_long))
      throw InputError(path, line_no, "", "the header has no end_header line");
    ++line_no;
    header_bytes += line.size() + 1;
    if (too_long || header_bytes > kMaxHeaderBytes)
      throw InputError(path, line_no, "", "no end_header in the first 1 MiB: not a PLY header");
  };
  next();
  if (line != "ply" && line != "PLY") throw InputError(path, 1, "", "not a PLY file: the first line is not 'ply'");
  while (true) {
    next();
    const std::vector<std::string_view> t = split_blanks(line);
    if (t.empty()) throw InputError(path, line_no, "", "blank line in the header");
    const std::string_view key = t[0];
    if (!format_seen) {
      // Assimp's reader expects the format on the second line.
      if (key != "format") throw InputError(path, line_no, "format", "the second line must be 'format ...'");
      if (t.size() != 3) throw InputError(path, line_no, "format", "expects 'format TYPE 1.0'");
      if (t[1] == "ascii") scan.format = PlyFormat::Ascii;
      else if (t[1] == "binary_little_endian") scan.format = PlyFormat::BinaryLittleEndian;
      else if (t[1] == "binary_big_endian") scan.format = PlyFormat::BinaryBigEndian;
      else
        throw InputError(path, line_no, "format",
                         "unknown format '" + std::string(t[1]) +
                             "' (ascii, binary_little_endian or binary_big_endian)");
      if (t[2] != "1.0") throw InputError(path, line_no, "format", "unknown version '" + std::string(t[2]) + "' (1.0)");
      format_seen = true;
      continue;
    }
    if (key == "end_header") {
      if (t.size() != 1) throw InputError(path, line_no, "end_header", "unexpected text after end_header");
      break;
    }
    if (key == "comment") {
      // Photogrammetry tools (Meshlab, Agisoft Metashape) name the texture
      // image in a comment; Assimp reads it too (as the material's diffuse
      // texture), but only the last one, and without its line.
      if (t.size() >= 2 && t[1] == "TextureFile") {
        if (scan.texture_line != 0)
          throw InputError(path, line_no, "TextureFile",
                           "a second texture (the first is on line " + std::to_string(scan.texture_line) +
                               "): beeview reads PLY files with one texture");
        std::string_view rest = std::string_view(line).substr(line.find("TextureFile") + 11);
        while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
        while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t')) rest.remove_suffix(1);
        if (rest.empty()) throw InputError(path, line_no, "TextureFile", "names no file");
        scan.texture_line = line_no;
        scan.texture_name = std::string(rest);
      }
      continue;
    }
    if (key == "obj_info") continue;
    if (key == "element") {
      if (t.size() != 3) throw InputError(path, line_no, "element", "expects 'element NAME COUNT'");
      PlyElement e;
      e.name = std::string(t[1]);
      e.line = line_no;
      const auto r = std::from_chars(t[2].data(), t[2].data() + t[2].size(), e.count);
      if (r.ec != std::errc() || r.ptr != t[2].data() + t[2].size())
        throw InputError(path, line_no, "element", "count '" + std::string(t[2]) + "' is not a whole number >= 0");
      for (const PlyElement& other : scan.elements)
        if (other.name == e.name)
          throw InputError(path, line_no, "element",
                           "a second '" + e.name + "' element (the first is on line " + std::to_string(other.line) + ")");
      scan.elements.push_back(std::move(e));
      continue;
    }
    if (key == "property") {
      if (scan.elements.empty()) throw InputError(path, line_no, "property", "a property before any element");
      PlyProperty p;
      std::string_view name;
      if (t.size() >= 2 && t[1] == "list") {
        if (t.size() != 5) throw InputError(path, line_no, "property", "expects 'property list COUNT_TYPE TYPE NAME'");
        if (!parse_type(t[2], p.count_type) || is_float(p.count_type))
          throw InputError(path, line_no, "property",
                           "list count type '" + std::string(t[2]) + "' is not an integer type");
        if (!parse_type(t[3], p.type))
          throw InputError(path, line_no, "property", "unknown type '" + std::string(t[3]) + "'");
        p.list = true;
        name = t[4];
      } else {
        if (t.size() != 3) throw InputError(path, line_no, "property", "expects 'property TYPE NAME'");
        if (!parse_type(t[1], p.type))
          throw InputError(path, line_no, "property", "unknown type '" + std::string(t[1]) + "'");
        name = t[2];
      }
      p.name = std::string(name);
      for (const PlyProperty& other : scan.elements.back().properties)
        if (other.name == p.name)
          throw InputError(path, line_no, "property",
                           "element '" + scan.elements.back().name + "' has a second property '" + p.name + "'");
      scan.elements.back().properties.push_back(std::move(p));
      continue;
    }
    throw InputError(path, line_no, "", "unknown header line '" + std::string(key) + "'");
  }
  if (!format_seen) throw InputError(path, line_no, "format", "the header has no format line");
  return scan;
}

bool is_vertex_indices(const PlyProperty& p) {
  return p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

// Checks the face and vertex elements the renderer needs.
void check_elements(const std::string& path, PlyScan& scan) {
  bool have_vertex = false, have_face = false;
  for (std::size_t i = 0; i < scan.elements.size(); ++i) {
    const PlyElement& e = scan.elements[i];
    if (e.name == "vertex") {
      have_vertex = true;
      scan.vertex_count = e.count;
      for (const char* axis : {"x", "y", "z"})
        if (std::none_of(e.properties.begin(), e.properties.end(),
                         [&](const PlyProperty& p) { return !p.list && p.name == axis; }))
          throw InputError(path, e.line, "vertex", std::string("the vertex element has no property '") + axis + "'");
      if (e.count > std::numeric_limits<std::uint32_t>::max())
        throw InputError(path, e.line, "vertex", "more than 2^32 - 1 vertices");
    } else if (e.name == "face") {
      if (!have_vertex)  // (Assimp's reader refuses such a file, without its line)
        throw InputError(path, e.line, "face", "the face element comes before the vertex element");
      have_face = true;
      scan.face_count = e.count;
      scan.face_element = i;
      const auto vi = std::find_if(e.properties.begin(), e.properties.end(), is_vertex_indices);
      if (vi == e.properties.end())
        throw InputError(path, e.line, "face", "the face element has no list property 'vertex_indices'");
      if (is_float(vi->type))
        throw InputError(path, e.line, vi->name, "vertex indices must have an integer type");
      if (std::count_if(e.properties.begin(), e.properties.end(), is_vertex_indices) > 1)
        throw InputError(path, e.line, "face", "the face element has both vertex_indices and vertex_index");
      for (const PlyProperty& p : e.properties)
        if (p.name == "texcoord" && (!p.list || !is_float(p.type)))
          throw InputError(path, e.line, "texcoord", "per-face texture coordinates must be a list of float or double");
    }
  }
  if (!have_vertex) throw InputError(path, 0, "vertex", "the header declares no vertex element");
  if (!have_face || scan.face_count == 0)
    throw InputError(path, 0, "face", "no faces: the scene has no triangles to render");
}

// ---- the records ------------------------------------------------------------

// One decoded value: integers exactly, floating-point values as doubles.
struct PlyValue {
  bool is_int;
  std::int64_t i;
  double d;
};

const char* type_name(PlyType t) {
  switch (t) {
    case PlyType::Int8: return "char";
    case PlyType::UInt8: return "uchar";
    case PlyType::Int16: return "short";
    case PlyType::UInt16: return "ushort";
    case PlyType::Int32: return "int";
    case PlyType::UInt32: return "uint";
    case PlyType::Float32: return "float";
    case PlyType::Float64: return "double";
  }
  return "?";
}

bool in_range(PlyType t, std::int64_t v) {
  switch (t) {
    case PlyType::Int8: return v >= -128 && v <= 127;
    case PlyType::UInt8: return v >= 0 && v <= 255;
    case PlyType::Int16: return v >= -32768 && v <= 32767;
    case PlyType::UInt16: return v >= 0 && v <= 65535;
    case PlyType::Int32: return v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max();
    case PlyType::UInt32: return v >= 0 && v <= std::numeric_limits<std::uint32_t>::max();
    default: return true;
  }
}

// Where a record is, for errors: the element, the record's number and (ASCII) line.
struct Where {
  const std::string& path;
  const PlyElement& element;
  std::uint64_t index;
  int line;
  std::string record() const { return element.name + " " + std::to_string(index) + " (counting from 0)"; }
};

// A number of an ASCII record, as its property's type allows: integers for
// the integer types (in their range), finite decimal numbers within the float
// range for float and double (Assimp stores every value as a float).
PlyValue parse_ascii_value(std::string_view token, PlyType type, const std::string& property, const Where& w) {
  std::string_view s = token;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const bool signed_twice = s.size() < token.size() && !s.empty() && (s.front() == '-' || s.front() == '+');
  PlyValue v{!is_float(type), 0, 0};
  if (v.is_int) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v.i);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || s.empty() || signed_twice)
      throw InputError(w.path, w.line, property,
                       w.record() + ": '" + std::string(token) + "' is not an integer (" + type_name(type) + ")");
    if (!in_range(type, v.i))
      throw InputError(w.path, w.line, property,
                       w.record() + ": " + std::string(token) + " is out of the " + type_name(type) + " range");
    v.d = static_cast<double>(v.i);
    return v;
  }
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v.d, std::chars_format::general);
  const bool whole = !s.empty() && !signed_twice && r.ptr == s.data() + s.size();
  if (r.ec == std::errc::result_out_of_range && whole) {
    v.d = std::strtod(std::string(s).c_str(), nullptr);  // underflow to 0 or overflow to inf
  } else if (r.ec != std::errc() || !whole) {
    throw InputError(w.path, w.line, property, w.record() + ": '" + std::string(token) + "' is not a number");
  }
  if (!std::isfinite(v.d))
    throw InputError(w.path, w.line, property, w.record() + ": '" + std::string(token) + "' is not a finite number");
  if (std::fabs(v.d) > std::numeric_limits<float>::max())
    throw InputError(w.path, w.line, property,
                     w.record() + ": " + std::string(token) + " is beyond the float range (PLY values are read as floats)");
  return v;
}

PlyValue decode_binary(const unsigned char* b, PlyType type, bool big_endian) {
  unsigned char le[8];
  const std::size_t n = type_size(type);
  for (std::size_t k = 0; k < n; ++k) le[k] = big_endian ? b[n - 1 - k] : b[k];
  PlyValue v{!is_float(type), 0, 0};
  switch (type) {
    case PlyType::Int8: v.i = static_cast<std::int8_t>(le[0]); break;
    case PlyType::UInt8: v.i = le[0]; break;
    case PlyType::Int16: { std::int16_t x; std::memcpy(&x, le, 2); v.i = x; break; }
    case PlyType::UInt16: { std::uint16_t x; std::memcpy(&x, le, 2); v.i = x; break; }
    case PlyType::Int32: { std::int32_t x; std::memcpy(&x, le, 4); v.i = x; break; }
    case PlyType::UInt32: { std::uint32_t x; std::memcpy(&x, le, 4); v.i = x; break; }
    case PlyType::Float32: { float x; std::memcpy(&x, le, 4); v.d = x; break; }
    case PlyType::Float64: { double x; std::memcpy(&x, le, 8); v.d = x; break; }
  }
  if (v.is_int) v.d = static_cast<double>(v.i);
  return v;
}

// What the walk does with a face's lists: vertex_indices are checked,
// texcoord is kept.
struct FaceCheck {
  std::uint64_t vertex_count;
  std::vector<float>* wedge_uv;
  std::int64_t corners = -1;  // of the current face's vertex_indices
  std::int64_t texcoords = -1;
  const PlyProperty* texcoord_property = nullptr;
};

void check_corner_count(std::int64_t n, const std::string& property, const Where& w) {
  if (n < 3)
    throw InputError(w.path, w.line, property,
                     w.record() + ": a face needs at least 3 corners, got " + std::to_string(n));
}

void check_vertex_index(std::int64_t index, std::int64_t corner, const FaceCheck& fc, const std::string& property,
                        const Where& w) {
  if (index < 0 || static_cast<std::uint64_t>(index) >= fc.vertex_count)
    throw InputError(w.path, w.line, property,
                     w.record() + ", corner " + std::to_string(corner) + " (also from 0): vertex " + std::to_string(index) +
                         " does not exist: the file has " + std::to_string(fc.vertex_count) +
                         (fc.vertex_count == 1 ? " vertex (0)"
                                               : " vertices (0 to " + std::to_string(fc.vertex_count - 1) + ")"));
}

// Texture coordinates are finite and within +-1e6 (as SceneBuilder::add_mesh wants them).
void push_texcoord(double t, const std::string& property, const Where& w, std::vector<float>& out) {
  if (!(std::fabs(t) <= 1e6))
    throw InputError(w.path, w.line, property, w.record() + ": a texture coordinate is not finite or beyond +-1e6");
  out.push_back(static_cast<float>(t));
}

void check_texcoord_count(const FaceCheck& fc, const Where& w) {
  if (fc.texcoords >= 0 && fc.corners >= 0 && fc.texcoords != 2 * fc.corners)
    throw InputError(w.path, w.line, fc.texcoord_property->name,
                     w.record() + ": " + std::to_string(fc.texcoords) + " texture coordinates for " +
                         std::to_string(fc.corners) + " corners (2 per corner expected)");
}

void walk_ascii(const std::string& path, PlyReader& in, int& line_no, PlyScan& scan) {
  std::string line;
  bool too_long = false;
  for (std::size_t ei = 0; ei < scan.elements.size(); ++ei) {
    PlyElement& e = scan.elements[ei];
    const bool is_face = ei == scan.face_element && scan.face_count > 0;
    FaceCheck fc{scan.vertex_count, &scan.wedge_uv};
    for (std::uint64_t r = 0; r < e.count; ++r) {
      bool got = false;
      while ((got = in.line(line, kMaxRecordLineBytes, too_long))) {
        ++line_no;
        if (too_long) throw InputError(path, line_no, e.name, "a line longer than 1 MiB");
        if (line.find_first_not_of(" \t") != std::string::npos) break;
        if (r > 0) scan.blank_lines = true;  // (blank lines before an element's first record move no line)
      }
      if (!got)
        throw InputError(path, line_no, e.name,
                         "the file is truncated: it ends after " + std::to_string(r) + " of the " +
                             std::to_string(e.count) + " " + e.name + " records the header declares");
      if (r == 0) e.first_line = line_no;
      const std::vector<std::string_view> t = split_blanks(line);
      const Where w{path, e, r, line_no};
      std::size_t k = 0;
      auto take = [&](const std::string& property) -> std::string_view {
        if (k >= t.size())
          throw InputError(path, line_no, property,
                           w.record() + ": the line ends before property '" + property + "'");
        return t[k++];
      };
      fc.corners = fc.texcoords = -1;
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          parse_ascii_value(take(p.name), p.type, p.name, w);
          continue;
        }
        const PlyValue n = parse_ascii_value(take(p.name), p.count_type, p.name, w);
        if (n.i < 0) throw InputError(path, line_no, p.name, w.record() + ": negative list length");
        const bool indices = is_face && is_vertex_indices(p);
        const bool texcoord = is_face && p.name == "texcoord";
        if (indices) check_corner_count(n.i, p.name, w), fc.corners = n.i;
        if (texcoord) fc.texcoords = n.i, fc.texcoord_property = &p;
        if (static_cast<std::uint64_t>(n.i) > t.size() - k)
          throw InputError(path, line_no, p.name,
                           w.record() + ": the list has " + std::to_string(n.i) + " items, the line only " +
                               std::to_string(t.size() - k));
        for (std::int64_t j = 0; j < n.i; ++j) {
          const PlyValue v = parse_ascii_value(t[k++], p.type, p.name, w);
          if (indices) check_vertex_index(v.i, j, fc, p.name, w);
          if (texcoord) push_texcoord(v.d, p.name, w, scan.wedge_uv);
        }
      }
      if (k != t.size())
        throw InputError(path, line_no, e.name,
                         w.record() + ": " + std::to_string(t.size() - k) +
                             " values after the last property (one record per line)");
      if (is_face) check_texcoord_count(fc, w);
    }
  }
  while (in.line(line, kMaxRecordLineBytes, too_long)) {
    ++line_no;
    if (too_long || line.find_first_not_of(" \t") != std::string::npos) {
      scan.warnings.push_back(path + ":" + std::to_string(line_no) +
                              ": text after the last record the header declares; ignored");
      break;
    }
  }
}

void walk_binary(const std::string& path, PlyReader& in, PlyScan& scan) {
  const bool big = scan.format == PlyFormat::BinaryBigEndian;
  unsigned char buf[8];
  for (std::size_t ei = 0; ei < scan.elements.size(); ++ei) {
    const PlyElement& e = scan.elements[ei];
    const bool is_face = ei == scan.face_element && scan.face_count > 0;
    auto truncated = [&](std::uint64_t r, bool inside) {
      return InputError(path, 0, e.name,
                        "the file is truncated: it ends " +
                            (inside ? "inside " + e.name + " " + std::to_string(r) + " (counting from 0) of the "
                                    : "after " + std::to_string(r) + " of the ") +
                            std::to_string(e.count) + " " + e.name + " records the header declares");
    };
    const bool fixed = std::none_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) { return p.list; });
    if (fixed) {  // every record the same size: check the length at once
      std::uint64_t size = 0;
      for (const PlyProperty& p : e.properties) size += type_size(p.type);
      const std::uint64_t left = in.remaining();
      if (size > 0 && e.count > left / size) throw truncated(left / size, left % size != 0);
      if (!in.skip(size * e.count)) throw truncated(0, false);
      continue;
    }
    FaceCheck fc{scan.vertex_count, &scan.wedge_uv};
    for (std::uint64_t r = 0; r < e.count; ++r) {
      const Where w{path, e, r, 0};
      fc.corners = fc.texcoords = -1;
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          if (!in.skip(type_size(p.type))) throw truncated(r, true);
          continue;
        }
        if (!in.bytes(buf, type_size(p.count_type))) throw truncated(r, true);
        const PlyValue n = decode_binary(buf, p.count_type, big);
        if (n.i < 0) throw InputError(path, 0, p.name, w.record() + ": negative list length");
        const bool indices = is_face && is_vertex_indices(p);
        const bool texcoord = is_face && p.name == "texcoord";
        if (indices) check_corner_count(n.i, p.name, w), fc.corners = n.i;
        if (texcoord) fc.texcoords = n.i, fc.texcoord_property = &p;
        if (!indices && !texcoord) {
          if (!in.skip(static_cast<std::uint64_t>(n.i) * type_size(p.type))) throw truncated(r, true);
          continue;
        }
        for (std::int64_t j = 0; j < n.i; ++j) {
          if (!in.bytes(buf, type_size(p.type))) throw truncated(r, true);
          const PlyValue v = decode_binary(buf, p.type, big);
          if (indices) check_vertex_index(v.i, j, fc, p.name, w);
          if (texcoord) push_texcoord(v.d, p.name, w, scan.wedge_uv);
        }
      }
      if (is_face) check_texcoord_count(fc, w);
    }
  }
  if (!in.at_end())
    scan.warnings.push_back(path + ": " + std::to_string(in.remaining()) +
                            " bytes after the last record the header declares; ignored");
}

PlyScan scan_ply(const std::string& path) {
  PlyReader in(path);
  if (!in.is_open()) throw InputError(path, 0, "", "cannot open scene file for reading");
  int line_no = 0;
  PlyScan scan = read_header(path, in, line_no);
  check_elements(path, scan);
  if (scan.format == PlyFormat::Ascii)
    walk_ascii(path, in, line_no, scan);
  else
    walk_binary(path, in, scan);
  return scan;
}

const PlyElement& element(const PlyScan& scan, const std::string& name) {
  for (const PlyElement& e : scan.elements)
    if (e.name == name) return e;
  return scan.elements.front();  // not reached: check_elements found it
}

// The name under which the file holds a value Assimp reads by one of several names.
std::string property_name(const PlyScan& scan, std::initializer_list<const char*> names) {
  for (const PlyProperty& p : element(scan, "vertex").properties)
    for (const char* n : names)
      if (p.name == n) return p.name;
  return *names.begin();
}

}  // namespace

Scene Scene::load_ply(const std::string& path, const SceneOptions& options) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path)) throw InputError(path, 0, "", "no such scene file");
  PlyScan scan = scan_ply(path);
  std::size_t vertex_element = 0;
  for (std::size_t i = 0; i < scan.elements.size(); ++i)
    if (scan.elements[i].name == "vertex") vertex_element = i;

  // The file's structure is sound: Assimp reads the values, without any
  // post-processing, so that its faces are the file's, in order.
  Assimp::Importer importer;
  const aiScene* ai = nullptr;
  try {
    ai = importer.ReadFile(path, 0);
  } catch (const std::exception& e) {
    throw InputError(path, 0, "", std::string("cannot read PLY: ") + e.what());
  }
  if (!ai) throw InputError(path, 0, "", std::string("cannot read PLY: ") + importer.GetErrorString());
  if (ai->mNumMeshes != 1 || !ai->mMeshes[0])
    throw InputError(path, 0, "", "cannot read PLY: the reader found " + std::to_string(ai->mNumMeshes) + " meshes");
  const aiMesh& raw = *ai->mMeshes[0];
  if (raw.mNumVertices != scan.vertex_count || raw.mNumFaces != scan.face_count)
    throw InputError(path, 0, "",
                     "cannot read PLY: the reader found " + std::to_string(raw.mNumVertices) + " vertices and " +
                         std::to_string(raw.mNumFaces) + " faces, the header declares " +
                         std::to_string(scan.vertex_count) + " and " + std::to_string(scan.face_count));
  const std::size_t nv = raw.mNumVertices;

  // Values: finite positions (the walk checked ASCII; binary floats may be
  // NaN), colours in [0, 1], texture coordinates within +-1e6.
  for (std::size_t i = 0; i < nv; ++i) {
    const aiVector3D& p = raw.mVertices[i];
    const float xyz[3] = {p.x, p.y, p.z};
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(xyz[c]))
        throw InputError(path, scan.line_of(vertex_element, i), std::string(1, "xyz"[c]),
                         "vertex " + std::to_string(i) + " (counting from 0): the coordinate is not finite");
  }
  const aiColor4D* colours = raw.mColors[0];
  if (colours)
    for (std::size_t i = 0; i < nv; ++i) {
      const float rgb[3] = {colours[i].r, colours[i].g, colours[i].b};
      for (int c = 0; c < 3; ++c)
        if (!(rgb[c] >= 0 && rgb[c] <= 1))
          throw InputError(path, scan.line_of(vertex_element, i),
                           c == 0 ? property_name(scan, {"red", "r"})
                                  : c == 1 ? property_name(scan, {"green", "g"}) : property_name(scan, {"blue", "b"}),
                           "vertex " + std::to_string(i) + " (counting from 0): colour " + std::to_string(rgb[c]) +
                               " is outside [0, 1]");
    }
  const bool wedge = !scan.wedge_uv.empty();
  const aiVector3D* vertex_uv = wedge ? nullptr : raw.mTextureCoords[0];
  if (vertex_uv)
    for (std::size_t i = 0; i < nv; ++i)
      if (!(std::fabs(vertex_uv[i].x) <= 1e6f && std::fabs(vertex_uv[i].y) <= 1e6f))
        throw InputError(path, scan.line_of(vertex_element, i), property_name(scan, {"texture_u", "s", "u"}),
                         "vertex " + std::to_string(i) + " (counting from 0): the texture coordinate is not finite or "
                                                         "beyond +-1e6");
  // Faces as the walk checked them (a last check: indices Assimp might have changed).
  std::vector<std::uint32_t> corners;     // the file's faces, flat
  std::vector<std::size_t> face_start;    // per face, into corners (and wedge_uv / 2); one more at the end
  corners.reserve(3 * static_cast<std::size_t>(raw.mNumFaces));
  face_start.reserve(raw.mNumFaces + 1);
  bool polygons = false;
  for (std::size_t f = 0; f < raw.mNumFaces; ++f) {
    const aiFace& face = raw.mFaces[f];
    face_start.push_back(corners.size());
    if (face.mNumIndices < 3)
      throw InputError(path, scan.line_of(scan.face_element, f), "vertex_indices",
                       "face " + std::to_string(f) + " (counting from 0): fewer than 3 corners");
    polygons = polygons || face.mNumIndices > 3;
    for (unsigned k = 0; k < face.mNumIndices; ++k) {
      if (face.mIndices[k] >= nv)
        throw InputError(path, scan.line_of(scan.face_element, f), "vertex_indices",
                         "face " + std::to_string(f) + " (counting from 0): a vertex that does not exist");
      corners.push_back(face.mIndices[k]);
    }
  }
  face_start.push_back(corners.size());
  if (wedge && scan.wedge_uv.size() != 2 * corners.size())
    throw InputError(path, 0, "texcoord", "the per-face texture coordinates do not match the faces' corners");

  // Triangles, with the corner of the file's face each of their corners is.
  std::vector<std::uint32_t> tris;
  std::vector<std::size_t> tri_corner;  // per triangle corner, into corners
  if (!polygons) {
    tris = corners;
    tri_corner.resize(corners.size());
    for (std::size_t k = 0; k < corners.size(); ++k) tri_corner[k] = k;
  } else {
    // Assimp's triangulation (ear clipping in the polygon's plane, so
    // concave polygons too) turns each face of n corners into n - 2
    // triangles, in order; each triangle's corners are its face's.
    try {
      ai = importer.ApplyPostProcessing(aiProcess_Triangulate);
    } catch (const std::exception& e) {
      throw InputError(path, 0, "", std::string("cannot triangulate: ") + e.what());
    }
    if (!ai || ai->mNumMeshes != 1) throw InputError(path, 0, "", "cannot triangulate the faces");
    const aiMesh& m = *ai->mMeshes[0];
    std::size_t t = 0;
    for (std::size_t f = 0; f + 1 < face_start.size(); ++f) {
      const std::size_t begin = face_start[f], n = face_start[f + 1] - begin;
      for (std::size_t k = 0; k + 2 < n; ++k, ++t) {
        const bool ok = t < m.mNumFaces && m.mFaces[t].mNumIndices == 3;
        for (unsigned c = 0; c < 3; ++c) {
          const std::uint32_t v = ok ? m.mFaces[t].mIndices[c] : 0;
          const auto at = std::find(corners.begin() + begin, corners.begin() + begin + n, v);
          if (!ok || at == corners.begin() + begin + n)
            throw InputError(path, scan.line_of(scan.face_element, f), "vertex_indices",
                             "face " + std::to_string(f) + " (counting from 0): the polygon's triangulation does "
                                                           "not keep to its corners");
          tris.push_back(v);
          tri_corner.push_back(static_cast<std::size_t>(at - corners.begin()));
        }
      }
    }
    if (t != m.mNumFaces) throw InputError(path, 0, "", "cannot triangulate the faces: the triangle count differs");
  }

  // The texture (named in the header; Assimp's material names the same file).
  SceneBuilder b;
  const bool has_uv = wedge || vertex_uv;
  Material material{"ply", {0.8f, 0.8f, 0.8f}, -1, TextureWrap::Repeat};
  if (!scan.texture_name.empty() && has_uv) {
    const fs::path tex = fs::path(path).parent_path() / scan.texture_name;
    std::error_code ec;
    if (!fs::exists(tex, ec)) {
      const std::string where = fs::path(path).parent_path().empty() ? std::string("the current folder")
                                                                      : fs::path(path).parent_path().string();
      throw InputError(path, scan.texture_line, "TextureFile",
                       "no such texture file '" + scan.texture_name + "'" +
                           (fs::path(scan.texture_name).is_absolute() ? std::string() : " (looked in " + where + ")"));
    }
    try {
      material.texture = b.add_texture(Texture::load(tex.string()));
    } catch (const InputError& e) {
      throw InputError(path, scan.texture_line, "TextureFile", e.what());
    }
  }
  if (!scan.texture_name.empty() && !has_uv)
    scan.warnings.push_back(path + ":" + std::to_string(scan.texture_line) + ": TextureFile '" + scan.texture_name +
                            "' is not used: the file has no texture coordinates");
  if (scan.texture_name.empty() && has_uv)
    scan.warnings.push_back(path + ": texture coordinates but no 'comment TextureFile' line: no texture is seen");
  const int mat = b.add_material(material);

  // The vertices the triangles use, in beeview's axes.
  std::vector<std::int32_t> vmap(nv, -1);
  std::vector<double> positions;
  std::vector<float> rgb, uvs;
  std::vector<std::uint32_t> triangles(tris.size());
  std::vector<std::int32_t> uv_triangles;
  double largest_m = 0;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const std::uint32_t v = tris[k];
    if (vmap[v] < 0) {
      vmap[v] = static_cast<std::int32_t>(positions.size() / 3);
      const aiVector3D& p = raw.mVertices[v];
      const Eigen::Vector3d w = detail::to_world_axes(p.x, p.y, p.z, options.axes);
      positions.insert(positions.end(), {w.x(), w.y(), w.z()});
      largest_m = std::max({largest_m, std::fabs(w.x()), std::fabs(w.y()), std::fabs(w.z())});
      if (colours) rgb.insert(rgb.end(), {colours[v].r, colours[v].g, colours[v].b});
      if (vertex_uv) uvs.insert(uvs.end(), {vertex_uv[v].x, vertex_uv[v].y});
    }
    triangles[k] = static_cast<std::uint32_t>(vmap[v]);
  }
  if (vertex_uv) uv_triangles.assign(triangles.begin(), triangles.end());
  if (wedge) {  // one uv pair per triangle corner
    uvs.resize(2 * tris.size());
    uv_triangles.resize(tris.size());
    for (std::size_t k = 0; k < tris.size(); ++k) {
      uvs[2 * k] = scan.wedge_uv[2 * tri_corner[k]];
      uvs[2 * k + 1] = scan.wedge_uv[2 * tri_corner[k] + 1];
      uv_triangles[k] = static_cast<std::int32_t>(k);
    }
  }
  // Assimp keeps coordinates as floats (24-bit mantissa): far from the
  // file's origin (UTM coordinates) that is coarse.
  const float largest_f = static_cast<float>(largest_m);
  const double spacing_m = static_cast<double>(std::nextafter(largest_f, std::numeric_limits<float>::infinity())) - largest_f;
  if (spacing_m > 1e-3) {
    char note[200];
    std::snprintf(note, sizeof note,
                  ": coordinates up to %.0f m are read as floats, %.3g m apart there: shift the mesh nearer to its "
                  "origin for finer positions",
                  largest_m, spacing_m);
    scan.warnings.push_back(path + note);
  }
  try {
    b.add_mesh(std::move(positions), std::move(uvs), std::move(triangles), std::move(uv_triangles), mat,
               std::move(rgb));
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, "", e.what());
  }
  Scene scene = std::move(b).build(options.filter);
  scene.warnings_ = std::move(scan.warnings);
  return scene;
}

}  // namespace beeview::render
