// Writes small glTF 2.0 files for the tests: the JSON built with nlohmann,
// one binary buffer (embedded as a base64 data URI, written next to the file,
// or as a GLB's BIN chunk).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace beeview::test {

inline std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

class GltfWriter {
 public:
  nlohmann::json doc;
  std::string bin;  // buffers[0]'s bytes

  GltfWriter() {
    doc["asset"] = {{"version", "2.0"}};
    doc["scene"] = 0;
    doc["scenes"] = nlohmann::json::array({nlohmann::json::object({{"nodes", nlohmann::json::array()}})});
    doc["nodes"] = nlohmann::json::array();
  }
  // A float accessor of `components` per element (type "SCALAR", "VEC2", "VEC3", "VEC4").
  int floats(const std::vector<float>& v, const std::string& type, int components) {
    const int view = add_view(std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)));
    nlohmann::json a = {{"bufferView", view}, {"componentType", 5126}, {"count", v.size() / components}, {"type", type}};
    if (type == "VEC3") {
      std::vector<float> lo(3, 1e30f), hi(3, -1e30f);
      for (std::size_t i = 0; i < v.size(); ++i) lo[i % 3] = std::min(lo[i % 3], v[i]), hi[i % 3] = std::max(hi[i % 3], v[i]);
      a["min"] = lo;
      a["max"] = hi;
    }
    return add_accessor(a);
  }
  int indices(const std::vector<std::uint32_t>& v) {
    const int view = add_view(std::string(reinterpret_cast<const char*>(v.data()), v.size() * 4));
    return add_accessor({{"bufferView", view}, {"componentType", 5125}, {"count", v.size()}, {"type", "SCALAR"}});
  }
  int bytes_view(const std::string& bytes) { return add_view(bytes); }
  // A mesh of one triangle primitive; attributes: name -> accessor.
  int mesh(const nlohmann::json& attributes, int indices_accessor, int material) {
    nlohmann::json p = {{"attributes", attributes}};
    if (indices_accessor >= 0) p["indices"] = indices_accessor;
    if (material >= 0) p["material"] = material;
    doc["meshes"].push_back({{"primitives", nlohmann::json::array({p})}});
    return static_cast<int>(doc["meshes"].size()) - 1;
  }
  int node(const nlohmann::json& n, bool root) {
    doc["nodes"].push_back(n);
    const int i = static_cast<int>(doc["nodes"].size()) - 1;
    if (root) doc["scenes"][0]["nodes"].push_back(i);
    return i;
  }
  int push(const char* array, const nlohmann::json& item) {
    doc[array].push_back(item);
    return static_cast<int>(doc[array].size()) - 1;
  }
  // .gltf text; bin_uri "": buffers[0] embedded as a data URI, else that URI
  // (the caller writes `bin` there).
  std::string gltf(const std::string& bin_uri = "") {
    nlohmann::json d = doc;
    if (!bin.empty())
      d["buffers"] = {{{"byteLength", bin.size()},
                       {"uri", bin_uri.empty() ? "data:application/octet-stream;base64," + base64(bin) : bin_uri}}};
    return d.dump(1);
  }
  // The same as a binary .glb (buffers[0] = the BIN chunk).
  std::string glb() {
    nlohmann::json d = doc;
    std::string b = bin;
    while (b.size() % 4) b.push_back('\0');
    if (!bin.empty()) d["buffers"] = {{{"byteLength", bin.size()}}};
    std::string json = d.dump();
    while (json.size() % 4) json.push_back(' ');
    std::string out = "glTF";
    auto u32 = [&](std::uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + json.size() + (b.empty() ? 0 : 8 + b.size())));
    u32(static_cast<std::uint32_t>(json.size()));
    u32(0x4E4F534A);  // JSON
    out += json;
    if (!b.empty()) {
      u32(static_cast<std::uint32_t>(b.size()));
      u32(0x004E4942);  // BIN
      out += b;
    }
    return out;
  }

 private:
  int add_view(const std::string& bytes) {
    while (bin.size() % 4) bin.push_back('\0');
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}});
    bin += bytes;
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  int add_accessor(const nlohmann::json& a) {
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
};

}  // namespace beeview::test
