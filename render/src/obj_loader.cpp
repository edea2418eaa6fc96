// Scene::load_obj: Wavefront OBJ and MTL files (tinyobjloader), checked
// first by a scan of our own for what tinyobjloader accepts silently
// (forward references, missing or non-regular mtllib files, undefined
// materials), with file:line errors.
#include "beeview/render/scene.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <streambuf>
#include <string_view>
#include <system_error>
#include <utility>

#ifndef TINYOBJLOADER_USE_DOUBLE
#define TINYOBJLOADER_USE_DOUBLE
#endif
#include <tiny_obj_loader.h>

#include "beeview/core/input_error.h"
#include "beeview/render/camera.h"
#include "sky_packet.h"

#include "scene_impl.h"

namespace beeview::render {

namespace {

// A face record's references: each corner v[/vt[/vn]] must name a vertex (and
// texture coordinate) defined on an earlier line: 1-based, or negative
// (relative to the last one). tinyobjloader drops a face that does not, without
// a word.
struct ForwardRef {  // the largest positive reference beyond what was defined so far
  long index = 0;
  int line = 0, corner = 0;
};
void check_face(const std::string& path, int line_no, const std::string& line, long v_count, long vt_count,
                ForwardRef forward[2]) {
  // Scanned in place (a scene has a face line per triangle or quad: no
  // streams or temporary strings here).
  static const char* const kWhat[2] = {"vertex", "texture coordinate"};
  static const char* const kWhats[2] = {"vertices", "texture coordinates"};
  const char* c = line.c_str() + 1;
  int k = 0;
  auto blank = [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r'; };
  while (true) {
    while (blank(*c)) ++c;
    if (*c == '\0' || *c == '#') break;
    const char* token = c;
    while (*c != '\0' && !blank(*c)) ++c;
    const std::string_view corner(token, static_cast<std::size_t>(c - token));
    ++k;
    const char* p = token;
    for (int part = 0; part < 2 && p < c; ++part) {
      if (part == 1 && *p == '/') {  // v//vn: no texture coordinate
        ++p;
        continue;
      }
      const bool negative = *p == '-';
      if (*p == '-' || *p == '+') ++p;
      long i = 0;
      int digits = 0;
      for (; p < c && *p >= '0' && *p <= '9' && digits < 18; ++p, ++digits) i = 10 * i + (*p - '0');
      if (digits == 0 || (p < c && *p != '/'))
        throw InputError(path, line_no, "f",
                         "corner " + std::to_string(k) + ": '" + std::string(corner) + "' is not v[/vt[/vn]]");
      if (p < c) ++p;  // the '/'
      if (negative) i = -i;
      const long count = part == 0 ? v_count : vt_count;
      if (i == 0 || (i < 0 && -i > count))
        throw InputError(path, line_no, "f",
                         "corner " + std::to_string(k) + " refers to " + kWhat[part] + " " + std::to_string(i) +
                             ", but " + std::to_string(count) + " " + (count == 1 ? kWhat[part] : kWhats[part]) +
                             (count == 1 ? " is" : " are") + " defined before it");
      if (i > count && i > forward[part].index) forward[part] = {i, line_no, k};
    }
  }
  if (k < 3) throw InputError(path, line_no, "f", "a face needs at least 3 corners, got " + std::to_string(k));
}

// The pre-scan below reads the OBJ (and each MTL file it names) once before
// tinyobjloader parses them, only to check and to find line numbers:
// tinyobjloader reads an unparsable number as 0, drops a face with a bad
// reference, opens whatever an mtllib record names (/dev/zero never ends) and
// renders a usemtl name no MTL defines grey, all without a word, and its
// messages carry no line. The parsing itself stays tinyobjloader's; the
// pre-scan follows its reading of the records (tiny_obj_loader.h, 2.0.0rc10:
// LoadObj, LoadMtl) so that both see the same lines and names.

constexpr bool is_blank(char c) { return c == ' ' || c == '\t'; }  // tinyobjloader's IS_SPACE

// Lines as tinyobjloader's safeGetline splits them: a line ends at "\n",
// "\r\n" or a lone "\r", so that the pre-scan's line numbers are its.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}
  bool next(std::string& line) {
    if (rest_ == std::string::npos) {
      if (!std::getline(in_, line)) return false;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find('\r') == std::string::npos) return true;
      buffer_.swap(line);  // old Mac line ends inside: split it further
      rest_ = 0;
    }
    const std::size_t cr = buffer_.find('\r', rest_);
    line.assign(buffer_, rest_, cr == std::string::npos ? std::string::npos : cr - rest_);
    rest_ = cr == std::string::npos ? std::string::npos : cr + 1;
    return true;
  }

 private:
  std::istream& in_;
  std::string buffer_;
  std::size_t rest_ = std::string::npos;  // where the next line starts in buffer_, npos: read another
};

// A stream over text in memory, without a copy.
class TextBuf : public std::streambuf {
 public:
  explicit TextBuf(std::string& text) { setg(text.data(), text.data(), text.data() + text.size()); }
};

// One material as tinyobjloader's LoadMtl pushes it, with the lines of the
// records that set its colour and texture (the last of each; 0 = none).
struct MtlMaterial {
  std::string name;
  int kd_line = 0, map_kd_line = 0;
};

// An MTL file an mtllib record names.
struct MtlFile {
  int obj_line = 0;                     // of the first mtllib record that names it
  std::vector<MtlMaterial> materials;  // in LoadMtl's order
};

// What the pre-scan learnt of an OBJ file.
struct ObjScan {
  std::string obj;                       // the OBJ's path
  std::filesystem::path folder;          // relative mtllib names are looked up here
  std::map<std::string, MtlFile> mtl;    // every mtllib target, by the path it is read from
  std::vector<std::string> warnings;     // in line order, at most kMaxWarnings + 1
};

// A larger mtllib target is refused: MTL files are text of a few kB. The
// read stops there too (a file may grow after the check, and some, in /proc,
// hold more than their size says).
constexpr std::uintmax_t kMaxMtlBytes = std::uintmax_t{256} << 20;
constexpr std::size_t kMaxWarnings = 20;

const char* file_kind(std::filesystem::file_type t) {  // nullptr: no name for it
  switch (t) {
    case std::filesystem::file_type::directory: return "a folder";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::socket: return "a socket";
    default: return nullptr;
  }
}

// Checks an mtllib target before anything opens it: it must be a regular
// file of at most kMaxMtlBytes (opening a FIFO blocks; /dev/zero never ends).
// Errors name the OBJ's mtllib line.
void check_mtl_target(const ObjScan& scan, int line, const std::string& name, const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (st.type() == fs::file_type::not_found) {
    const std::string where = scan.folder.empty() ? std::string("the current folder") : scan.folder.string();
    throw InputError(scan.obj, line, "mtllib",
                     "no such material file '" + name + "'" +
                         (fs::path(name).is_absolute() ? std::string() : " (looked in " + where + ")"));
  }
  if (ec) throw InputError(scan.obj, line, "mtllib", "cannot read material file '" + file + "': " + ec.message());
  if (st.type() != fs::file_type::regular) {
    const char* kind = file_kind(st.type());
    throw InputError(scan.obj, line, "mtllib",
                     "material file '" + file + "' is " +
                         (kind ? std::string(kind) + ", not a regular file" : std::string("not a regular file")));
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw InputError(scan.obj, line, "mtllib", "cannot read material file '" + file + "': " + ec.message());
  if (size > kMaxMtlBytes)
    throw InputError(scan.obj, line, "mtllib",
                     "material file '" + file + "' is " + std::to_string(size) + " bytes; at most 256 MiB are read");
}

// The whole of a checked MTL file, reading at most kMaxMtlBytes + 1 bytes
// (it may have changed since it was checked).
std::string read_mtl(const ObjScan& scan, int line, const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(scan.obj, line, "mtllib", "cannot open material file '" + file + "' for reading");
  std::string text;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxMtlBytes)
      throw InputError(scan.obj, line, "mtllib", "material file '" + file + "' is larger than 256 MiB");
  }
  if (in.bad()) throw InputError(scan.obj, line, "mtllib", "read error in material file '" + file + "'");
  return text;
}

// The materials of an MTL file as LoadMtl pushes them: one per newmtl with a
// name, and the last one always (even without a name: then it holds what
// came before any newmtl).
std::vector<MtlMaterial> scan_mtl(std::string& text) {
  TextBuf buf(text);
  std::istream in(&buf);
  LineReader lines(in);
  std::vector<MtlMaterial> out;
  MtlMaterial current;
  std::string line;
  int n = 0;
  while (lines.next(line)) {
    ++n;
    line.erase(line.find_last_not_of(" \t") + 1);
    const char* t = line.c_str();  // as LoadMtl: up to a NUL
    t += std::strspn(t, " \t");
    if (*t == '\0' || *t == '#') continue;
    if (std::strncmp(t, "newmtl", 6) == 0 && is_blank(t[6])) {
      if (!current.name.empty()) out.push_back(std::move(current));
      current = MtlMaterial{t + 7};
    } else if (t[0] == 'K' && t[1] == 'd' && is_blank(t[2])) {
      current.kd_line = n;
    } else if (std::strncmp(t, "map_Kd", 6) == 0 && is_blank(t[6])) {
      current.map_kd_line = n;
    }
  }
  out.push_back(std::move(current));
  return out;
}

// The file names of an mtllib record as LoadObj splits them (SplitString:
// at ' ', '\' takes the next character as it is); empty ones left out.
std::vector<std::string> split_mtllib(const char* s) {
  std::vector<std::string> names;
  std::string name;
  bool escaped = false;
  for (; *s != '\0'; ++s) {
    if (!escaped && *s == '\\') {
      escaped = true;
      continue;
    }
    if (!escaped && *s == ' ') {
      if (!name.empty()) names.push_back(std::move(name));
      name.clear();
      continue;
    }
    escaped = false;
    name += *s;
  }
  if (!name.empty()) names.push_back(std::move(name));
  return names;
}

// The path an mtllib name is read from: relative names from the OBJ's
// folder, absolute names as they are.
std::string mtl_path(const ObjScan& scan, const std::string& name) { return (scan.folder / name).string(); }

// tinyobjloader reads an unparsable number ("nan", "1.2.3", "abc") as 0
// without a word. Scan the numeric records (v, vt, vn) first: only digits,
// signs, '.', 'e'/'E' and blanks may appear there. Names line and field.
// Also checks every face's references, every mtllib target (and reads the
// MTL files' material names and lines) and notes usemtl names that no mtllib
// before them defines.
ObjScan prescan_obj(const std::string& path) {
  ObjScan scan;
  scan.obj = path;
  scan.folder = std::filesystem::path(path).parent_path();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open scene file for reading");
  LineReader lines(in);
  std::string line;
  int n = 0;
  long v_count = 0, vt_count = 0;
  ForwardRef forward[2];
  std::map<std::string, int> defined;                  // material name -> first mtllib line that defines it
  std::vector<std::pair<int, std::string>> undefined;  // first use of each name not defined before it
  std::set<std::string> undefined_names;
  std::vector<std::pair<int, std::string>> notes;      // (line, warning)
  while (lines.next(line)) {
    ++n;
    const std::size_t first = line.find_first_not_of(" \t");  // LoadObj skips leading blanks
    if (first == std::string::npos) continue;
    if (first > 0) line.erase(0, first);
    if (line.compare(0, 6, "usemtl") == 0) {  // LoadObj: no blank needed after it
      const char* s = line.c_str() + 6;
      s += std::strspn(s, " \t");
      std::string name(s, std::strcspn(s, " \t\r"));
      if (defined.count(name) == 0 && undefined_names.insert(name).second) undefined.emplace_back(n, std::move(name));
      continue;
    }
    if (line.compare(0, 6, "mtllib") == 0 && line.size() > 6 && is_blank(line[6])) {
      const std::vector<std::string> names = split_mtllib(line.c_str() + 7);
      if (names.empty()) notes.emplace_back(n, path + ":" + std::to_string(n) + ": mtllib names no file; ignored");
      for (const std::string& name : names) {
        const std::string file = mtl_path(scan, name);
        auto it = scan.mtl.find(file);
        if (it == scan.mtl.end()) {
          check_mtl_target(scan, n, name, file);
          std::string text = read_mtl(scan, n, file);
          it = scan.mtl.emplace(file, MtlFile{n, scan_mtl(text)}).first;
        }
        for (const MtlMaterial& m : it->second.materials) defined.emplace(m.name, n);
      }
      continue;
    }
    if (line.size() >= 2 && line[0] == 'f' && is_blank(line[1])) {
      check_face(path, n, line, v_count, vt_count, forward);
      continue;
    }
    if (line.size() < 2 || line[0] != 'v') continue;
    if (is_blank(line[1])) ++v_count;
    if (line[1] == 't' && line.size() > 2 && is_blank(line[2])) ++vt_count;
    std::size_t start;
    const char* field;
    if (is_blank(line[1])) {
      start = 1, field = "v";
    } else if ((line[1] == 't' || line[1] == 'n') && line.size() > 2 && is_blank(line[2])) {
      start = 2, field = line[1] == 't' ? "vt" : "vn";
    } else {
      continue;
    }
    int values = 0;
    bool in_token = false;
    for (std::size_t i = start; i < line.size(); ++i) {
      const char c = line[i];
      if (c == ' ' || c == '\t' || c == '\r') {
        in_token = false;
        continue;
      }
      if (c == '#') break;
      if (!((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E'))
        throw InputError(path, n, field, "not a number: '" + line.substr(start + 1) + "'");
      if (!in_token) ++values, in_token = true;
    }
    if (values < (field[1] == 't' ? 1 : 3))
      throw InputError(path, n, field, "expects " + std::string(field[1] == 't' ? "at least 1" : "3") +
                                           " numbers, got " + std::to_string(values));
  }
  const long total[2] = {v_count, vt_count};
  for (int part = 0; part < 2; ++part)
    if (forward[part].index > total[part]) {
      const std::string what = part == 0 ? "vertex" : "texture coordinate";
      const std::string whats = part == 0 ? "vertices" : "texture coordinates";
      throw InputError(path, forward[part].line, "f",
                       "corner " + std::to_string(forward[part].corner) + " refers to " + what + " " +
                           std::to_string(forward[part].index) + ", but the file defines " +
                           std::to_string(total[part]) + " " + (total[part] == 1 ? what : whats));
    }
  // Faces after a usemtl that names no material get the default one, as in
  // the thesis system: not an error, but the user hears of it (once a name).
  for (auto& [line_no, name] : undefined) {
    const auto later = defined.find(name);
    notes.emplace_back(line_no, path + ":" + std::to_string(line_no) + ": usemtl '" + name + "' " +
                                    (later == defined.end()
                                         ? std::string("is not defined in any mtllib file")
                                         : "comes before the mtllib that defines it (line " +
                                               std::to_string(later->second) + ")") +
                                    "; its faces get the default grey material");
  }
  std::stable_sort(notes.begin(), notes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < notes.size() && i < kMaxWarnings; ++i)
    scan.warnings.push_back(std::move(notes[i].second));
  if (notes.size() > kMaxWarnings)
    scan.warnings.push_back(path + ": and " + std::to_string(notes.size() - kMaxWarnings) + " more warnings");
  return scan;
}

// Hands LoadObj the MTL files the pre-scan checked, and only those, from the
// paths it checked (tinyobjloader's own MaterialFileReader would open any
// path, join even an absolute name to the OBJ's folder and split that folder
// at ':'). Every file of an mtllib record is read, in order, each once (the
// Wavefront OBJ format, display/render attributes: "mtllib filename1
// filename2 ...", the first file searched first; LoadMtl keeps a name's first
// definition): LoadObj stops at the first file the reader reports read, so it
// reports none. Notes where each material came from, for errors naming its
// MTL line.
class CheckedMtlReader : public tinyobj::MaterialReader {
 public:
  struct Source {
    std::string file;  // the MTL file (the OBJ where unknown)
    MtlMaterial lines;
  };
  explicit CheckedMtlReader(const ObjScan& scan) : scan_(scan) {}

  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* material_map, std::string* /*warn*/, std::string* /*err*/) override {
    if (failure_ || name.empty()) return false;
    try {
      const std::string file = mtl_path(scan_, name);
      const auto it = scan_.mtl.find(file);
      if (it == scan_.mtl.end() || !read_.insert(file).second) return false;
      std::string text = read_mtl(scan_, it->second.obj_line, file);
      TextBuf buf(text);
      std::istream in(&buf);
      const std::size_t before = materials->size();
      std::string warn, err;
      tinyobj::LoadMtl(material_map, materials, &in, &warn, &err);
      // The pre-scan's lines hold if it saw the same materials (else: line 0).
      const std::vector<MtlMaterial>& seen = it->second.materials;
      bool same = materials->size() - before == seen.size();
      for (std::size_t i = 0; same && i < seen.size(); ++i) same = (*materials)[before + i].name == seen[i].name;
      sources_.resize(materials->size());
      for (std::size_t i = before; i < materials->size(); ++i)
        sources_[i] = {file, same ? seen[i - before] : MtlMaterial{(*materials)[i].name}};
    } catch (...) {
      failure_ = std::current_exception();
    }
    return false;
  }

  // Rethrows what went wrong while reading an MTL file (LoadObj cannot pass it on).
  void rethrow_failure() const {
    if (failure_) std::rethrow_exception(failure_);
  }
  Source source(std::size_t material) const {
    return material < sources_.size() ? sources_[material] : Source{scan_.obj, {}};
  }

 private:
  const ObjScan& scan_;
  std::set<std::string> read_;
  std::vector<Source> sources_;  // by material index
  std::exception_ptr failure_;
};

}  // namespace

Scene Scene::load_obj(const std::string& path, const SceneOptions& options) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path)) throw InputError(path, 0, "", "no such scene file");
  ObjScan scan = prescan_obj(path);
  std::ifstream obj(path, std::ios::binary);
  if (!obj) throw InputError(path, 0, "", "cannot open scene file for reading");
  CheckedMtlReader mtl(scan);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> mats;
  std::string warn, err;
  const bool parsed = tinyobj::LoadObj(&attrib, &shapes, &mats, &warn, &err, &obj, &mtl, /*triangulate=*/true,
                                       /*default_vcols_fallback=*/false);
  mtl.rethrow_failure();
  if (!parsed) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw InputError(path, 0, "", "cannot parse OBJ: " + err);
  }
  // tinyobjloader's `warn` is not passed on: the pre-scan has reported what
  // matters in it (missing MTL files, usemtl names no MTL defines) with lines.

  SceneBuilder b;
  const fs::path base = fs::path(path).parent_path();
  std::vector<int> texture_of_file;  // material index -> builder material
  std::map<std::string, int> loaded;
  for (std::size_t i = 0; i < mats.size(); ++i) {
    const auto& m = mats[i];
    const CheckedMtlReader::Source source = mtl.source(i);
    Material out;
    out.name = m.name;
    out.diffuse = {static_cast<float>(m.diffuse[0]), static_cast<float>(m.diffuse[1]),
                   static_cast<float>(m.diffuse[2])};
    // tinyobjloader reads Kd 1e999 as inf (and 1e39 is inf in float).
    if (!std::isfinite(out.diffuse.r) || !std::isfinite(out.diffuse.g) || !std::isfinite(out.diffuse.b))
      throw InputError(source.file, source.lines.kd_line, "Kd",
                       "material '" + m.name + "': the colour is not finite (beyond the float range)");
    if (!m.diffuse_texname.empty()) {
      const std::string tex = (base / m.diffuse_texname).string();
      auto it = loaded.find(tex);
      if (it == loaded.end()) {
        try {
          it = loaded.emplace(tex, b.add_texture(Texture::load(tex))).first;
        } catch (const InputError& e) {
          throw InputError(source.file, source.lines.map_kd_line, "map_Kd", "material '" + m.name + "': " + e.what());
        }
      }
      out.texture = it->second;
      out.wrap = m.diffuse_texopt.clamp ? TextureWrap::Clamp : TextureWrap::Repeat;
    }
    texture_of_file.push_back(b.add_material(out));
  }
  const int default_material = b.add_material(Material{"(default)", {0.8f, 0.8f, 0.8f}, -1, TextureWrap::Repeat});

  const std::size_t nv = attrib.vertices.size() / 3, nuv = attrib.texcoords.size() / 2;
  for (std::size_t i = 0; i < attrib.vertices.size(); ++i)
    if (!std::isfinite(attrib.vertices[i]))
      throw InputError(path, 0, "v", "vertex " + std::to_string(i / 3 + 1) + " has a non-finite coordinate");
  for (std::size_t i = 0; i < attrib.texcoords.size(); ++i)
    if (!(std::fabs(attrib.texcoords[i]) <= 1e6))
      throw InputError(path, 0, "vt", "texture coordinate " + std::to_string(i / 2 + 1) + " is not finite or beyond +-1e6");

  // One mesh (Embree geometry) per material, each with only the vertices and
  // texture coordinates its triangles use.
  const int n_groups = static_cast<int>(mats.size()) + 1;
  struct Group {
    std::vector<double> positions;
    std::vector<float> uvs;
    std::vector<std::uint32_t> tris;
    std::vector<std::int32_t> uv_tris;
    bool has_uv = false;
  };
  std::vector<Group> groups(n_groups);
  std::vector<std::int32_t> vmap(nv, -1), tmap(nuv, -1);
  std::vector<int> last_group_v(nv, -1), last_group_t(nuv, -1);
  std::size_t face_no = 0;
  for (const auto& shape : shapes) {
    const auto& mesh = shape.mesh;
    std::size_t offset = 0;
    for (std::size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++face_no) {
      const int fv = mesh.num_face_vertices[f];
      if (fv != 3) {  // triangulation leaves only triangles; lines/points are skipped
        offset += fv;
        continue;
      }
      const int mid = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      const int gi = (mid >= 0 && mid < static_cast<int>(mats.size())) ? mid : n_groups - 1;
      Group& g = groups[gi];
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t idx = mesh.indices[offset + k];
        if (idx.vertex_index < 0 || static_cast<std::size_t>(idx.vertex_index) >= nv)
          throw InputError(path, 0, "f", "face " + std::to_string(face_no + 1) + " of shape '" + shape.name +
                                             "' refers to a vertex that does not exist");
        if (idx.texcoord_index >= static_cast<int>(nuv))
          throw InputError(path, 0, "f", "face " + std::to_string(face_no + 1) + " of shape '" + shape.name +
                                             "' refers to a texture coordinate that does not exist");
        const std::size_t v = static_cast<std::size_t>(idx.vertex_index);
        if (last_group_v[v] != gi) {  // first use of this vertex in this group
          last_group_v[v] = gi;
          vmap[v] = static_cast<std::int32_t>(g.positions.size() / 3);
          const Eigen::Vector3d p = detail::to_world_axes(attrib.vertices[3 * v], attrib.vertices[3 * v + 1],
                                                 attrib.vertices[3 * v + 2], options.axes);
          g.positions.insert(g.positions.end(), {p.x(), p.y(), p.z()});
        }
        g.tris.push_back(static_cast<std::uint32_t>(vmap[v]));
        std::int32_t t = -1;
        if (idx.texcoord_index >= 0) {
          const std::size_t ti = static_cast<std::size_t>(idx.texcoord_index);
          if (last_group_t[ti] != gi) {
            last_group_t[ti] = gi;
            tmap[ti] = static_cast<std::int32_t>(g.uvs.size() / 2);
            g.uvs.push_back(static_cast<float>(attrib.texcoords[2 * ti]));
            g.uvs.push_back(static_cast<float>(attrib.texcoords[2 * ti + 1]));
          }
          t = tmap[ti];
          g.has_uv = true;
        }
        g.uv_tris.push_back(t);
      }
      offset += 3;
    }
  }
  bool any_triangle = false;
  for (const Group& g : groups) any_triangle = any_triangle || !g.tris.empty();
  if (!any_triangle) throw InputError(path, 0, "f", "no faces: the scene has no triangles to render");
  for (int gi = 0; gi < n_groups; ++gi) {
    Group& g = groups[gi];
    if (g.tris.empty()) continue;
    const int material = gi < static_cast<int>(mats.size()) ? texture_of_file[gi] : default_material;
    if (!g.has_uv) g.uv_tris.clear();
    b.add_mesh(std::move(g.positions), std::move(g.uvs), std::move(g.tris), std::move(g.uv_tris), material);
  }
  Scene scene = std::move(b).build(options.filter);
  scene.warnings_ = std::move(scan.warnings);
  return scene;
}

}  // namespace beeview::render
