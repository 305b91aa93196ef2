// glTF 2 structure checks and the importer restriction in front of assimp (assimp_guard.hpp).
#include "mesh/assimp_guard.hpp"

#include <strings.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include <assimp/BaseImporter.h>
#include <assimp/Importer.hpp>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/json.hpp"

namespace tw {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534A;     // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;      // "BIN\0"
constexpr uint64_t kNoBinChunk = UINT64_MAX;

[[noreturn]] void not_gltf(const std::string& path, const std::string& problem) {
  throw Error(Status::parse, path + ": not a valid glTF 2 file: " + problem);
}

uint32_t u32_at(const std::string& bytes, size_t at) {
  uint32_t value;
  std::memcpy(&value, bytes.data() + at, 4);  // glTF is little-endian, as every target here
  return value;
}

// The JSON chunk of a .glb, checked for layout; bin_bytes gets the BIN chunk's length (or kNoBinChunk).
std::string glb_json_chunk(const std::string& path, const std::string& bytes, uint64_t& bin_bytes) {
  if (bytes.size() < 12) not_gltf(path, std::to_string(bytes.size()) + " bytes, shorter than the 12-byte GLB header");
  if (u32_at(bytes, 0) != kGlbMagic) not_gltf(path, "the first 4 bytes are not the GLB magic 'glTF'");
  if (u32_at(bytes, 4) != 2) not_gltf(path, "GLB version " + std::to_string(u32_at(bytes, 4)) + ", not 2");
  if (u32_at(bytes, 8) != bytes.size())
    not_gltf(path, "the GLB header's length is " + std::to_string(u32_at(bytes, 8)) + " bytes but the file has " +
                       std::to_string(bytes.size()));
  std::string json;
  bin_bytes = kNoBinChunk;
  size_t at = 12;
  for (int chunk = 0; at < bytes.size(); ++chunk) {
    const std::string which = "GLB chunk " + std::to_string(chunk);
    if (bytes.size() - at < 8) not_gltf(path, which + "'s 8-byte header is cut off by the end of the file");
    const uint32_t length = u32_at(bytes, at), type = u32_at(bytes, at + 4);
    if (length % 4 != 0) not_gltf(path, which + "'s length " + std::to_string(length) + " is not a multiple of 4");
    if (length > bytes.size() - at - 8) not_gltf(path, which + " (" + std::to_string(length) + " bytes) runs past the end of the file");
    if (chunk == 0 && type != kJsonChunk) not_gltf(path, "the first GLB chunk is not the JSON chunk");
    if (chunk > 0 && type == kJsonChunk) not_gltf(path, which + " is a second JSON chunk");
    if (chunk > 1 && type == kBinChunk) not_gltf(path, which + " is a BIN chunk that is not the second chunk");
    if (chunk == 0) json = bytes.substr(at + 8, length);
    if (chunk == 1 && type == kBinChunk) bin_bytes = length;
    at += 8 + static_cast<size_t>(length);
  }
  if (at == 12) not_gltf(path, "the GLB file has no JSON chunk");
  return json;
}

// The document's version and buffers (each a data URI, the GLB's BIN chunk, or a regular file
// beside path holding at least byteLength bytes: assimp would open and read any path, a FIFO too);
// returns the document.
json::Json check_gltf_document(const std::string& path, const std::string& text, bool binary, uint64_t bin_bytes) {
  const json::Json doc = json::parse(text, binary ? path + " (GLB JSON chunk)" : path);
  const json::Json* asset = json::find(doc, "asset");
  const json::Json* version = asset ? json::find(*asset, "version") : nullptr;
  if (!version || !version->is_string()) not_gltf(path, "no asset.version string in the JSON");
  const std::string v = version->get<std::string>();
  if (v.compare(0, 2, "2.") != 0) not_gltf(path, "asset.version is '" + v + "', not 2.x");
  const json::Json* buffers = json::find(doc, "buffers");
  if (buffers && !buffers->is_array()) not_gltf(path, "'buffers' is not an array");
  for (size_t b = 0; buffers && b < buffers->size(); ++b) {
    const std::string which = "buffer " + std::to_string(b);
    const json::Json& buffer = (*buffers)[b];
    const json::Json* length = json::find(buffer, "byteLength");
    if (!length || !length->is_number_unsigned() || length->get<uint64_t>() < 1)
      not_gltf(path, which + " has no byteLength of at least 1");
    const uint64_t bytes = length->get<uint64_t>();
    const json::Json* uri = json::find(buffer, "uri");
    if (!uri) {
      if (!binary || b != 0 || bin_bytes == kNoBinChunk || bytes > bin_bytes)
        not_gltf(path, which + " has no uri and is not the GLB's BIN chunk (or is longer than it)");
      continue;
    }
    if (!uri->is_string()) not_gltf(path, which + "'s uri is not a string");
    const std::string name = uri->get<std::string>();
    if (name.compare(0, 5, "data:") == 0) continue;
    const std::string file = (fs::path(path).parent_path() / name).string();
    require_regular_file(file);
    std::error_code error;
    const uintmax_t size = fs::file_size(file, error);
    if (error || size < bytes)
      not_gltf(path, which + "'s file " + file + " has fewer than its byteLength of " + std::to_string(bytes) + " bytes");
  }
  return doc;
}

// An unsigned integer member of object (absent: fallback; anything else: refused).
uint64_t count_member(const std::string& path, const json::Json& object, const char* key, const std::string& which,
                      uint64_t fallback) {
  const json::Json* member = json::find(object, key);
  if (!member) return fallback;
  if (!member->is_number_unsigned()) not_gltf(path, which + "'s " + key + " is not a non-negative integer");
  return member->get<uint64_t>();
}

// Bytes of one element of an accessor (0 for an unknown component or element type).
uint64_t element_bytes(uint64_t component_type, const std::string& type) {
  const uint64_t component = component_type == 5120 || component_type == 5121   ? 1
                             : component_type == 5122 || component_type == 5123 ? 2
                             : component_type == 5125 || component_type == 5126 ? 4
                                                                                : 0;
  const uint64_t components = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" || type == "MAT2" ? 4
                              : type == "MAT3" ? 9 : type == "MAT4" ? 16 : 0;
  return component * components;
}

// Every accessor inside its buffer view and every buffer view inside its buffer (assimp allocates
// count elements before it looks), with at most 2^31 elements.
void check_gltf_ranges(const std::string& path, const json::Json& doc) {
  const json::Json* buffers = json::find(doc, "buffers");
  const json::Json* views = json::find(doc, "bufferViews");
  const json::Json* accessors = json::find(doc, "accessors");
  if ((views && !views->is_array()) || (accessors && !accessors->is_array()))
    not_gltf(path, "'bufferViews' or 'accessors' is not an array");
  const size_t buffer_count = buffers ? buffers->size() : 0, view_count = views ? views->size() : 0;
  for (size_t v = 0; v < view_count; ++v) {
    const std::string which = "bufferView " + std::to_string(v);
    const uint64_t buffer = count_member(path, (*views)[v], "buffer", which, UINT64_MAX);
    if (buffer >= buffer_count) not_gltf(path, which + " names no buffer of the file");
    const uint64_t capacity = (*buffers)[buffer]["byteLength"].get<uint64_t>();
    const uint64_t offset = count_member(path, (*views)[v], "byteOffset", which, 0);
    const uint64_t length = count_member(path, (*views)[v], "byteLength", which, 0);
    if (offset > capacity || length > capacity - offset)
      not_gltf(path, which + " (offset " + std::to_string(offset) + ", " + std::to_string(length) +
                         " bytes) runs past the end of buffer " + std::to_string(buffer));
  }
  for (size_t a = 0; accessors && a < accessors->size(); ++a) {
    const std::string which = "accessor " + std::to_string(a);
    const json::Json& accessor = (*accessors)[a];
    const json::Json* type = json::find(accessor, "type");
    const uint64_t element = element_bytes(count_member(path, accessor, "componentType", which, 0),
                                           type && type->is_string() ? type->get<std::string>() : "");
    if (element == 0) not_gltf(path, which + " has an unknown componentType or type");
    const uint64_t count = count_member(path, accessor, "count", which, 0);
    if (count < 1 || count > (1ull << 31)) not_gltf(path, which + "'s count " + std::to_string(count) + " is not in 1..2^31");
    const uint64_t view = count_member(path, accessor, "bufferView", which, UINT64_MAX);
    if (view == UINT64_MAX) continue;
    if (view >= view_count) not_gltf(path, which + " names no bufferView of the file");
    const uint64_t length = count_member(path, (*views)[view], "byteLength", which, 0);
    const uint64_t stride = std::max(element, count_member(path, (*views)[view], "byteStride", which, 0));
    const uint64_t offset = count_member(path, accessor, "byteOffset", which, 0);
    if (stride > 255 || offset > length || (count - 1) * stride + element > length - offset)
      not_gltf(path, which + " (" + std::to_string(count) + " elements of " + std::to_string(element) +
                         " bytes) runs past the end of bufferView " + std::to_string(view));
  }
}

}  // namespace

void check_gltf(const std::string& path, const std::string& lower_extension) {
  if (lower_extension != ".glb" && lower_extension != ".gltf") return;
  const std::string bytes = read_regular_file(path);
  const bool binary = lower_extension == ".glb";
  uint64_t bin_bytes = kNoBinChunk;
  const std::string text = binary ? glb_json_chunk(path, bytes, bin_bytes) : bytes;
  check_gltf_ranges(path, check_gltf_document(path, text, binary, bin_bytes));
}

void check_collada(const std::string& path, const std::string& lower_extension) {
  if (lower_extension != ".dae") return;
  const std::string text = read_regular_file(path);
  // XML 1.0 has no control characters but tab, line feed and carriage return.
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
      throw Error(Status::parse, path + ": not a valid COLLADA (XML) file: byte " + std::to_string(i) +
                                    " is the control character " + std::to_string(c));
  }
  // The index lists: assimp's reader neither advances past nor refuses a character that is not
  // a digit or a space, and appends indices until memory runs out (a 917-byte file took 12 GB).
  for (const char* name : {"p", "vcount", "v", "h"}) {
    const std::string open = std::string("<") + name;
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
      const size_t after = at + open.size();
      if (after >= text.size() || (text[after] != '>' && !std::isspace(static_cast<unsigned char>(text[after])))) continue;
      const size_t start = text.find('>', after), end = text.find('<', after);
      if (start == std::string::npos || start > end || text[start - 1] == '/') continue;
      for (size_t i = start + 1; i < std::min(end, text.size()); ++i)
        if (!std::isdigit(static_cast<unsigned char>(text[i])) && !std::isspace(static_cast<unsigned char>(text[i])))
          throw Error(Status::parse, path + ": COLLADA <" + name + "> index list holds '" + text[i] + "' at byte " +
                                        std::to_string(i) + " (only digits and spaces)");
    }
  }
  // The sizes and offsets assimp allocates by: a count="\xff2" sized an array of none that the
  // values were then written into (fuzz_mesh finding). Each must be a plain unsigned decimal.
  for (const char* name : {" count=\"", " stride=\"", " offset=\"", " set=\""}) {
    const std::string key = name;
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
      const size_t start = at + key.size(), end = text.find('"', start);
      bool plain = end != std::string::npos && end > start && end - start <= 10;
      for (size_t i = start; plain && i < end; ++i) plain = std::isdigit(static_cast<unsigned char>(text[i])) != 0;
      if (!plain)
        throw Error(Status::parse, path + ": COLLADA attribute" + key.substr(0, key.size() - 1) + " at byte " +
                                      std::to_string(at + 1) + " is not an unsigned decimal of at most 10 digits");
    }
  }
}

void keep_only_importers_of_extension(Assimp::Importer& importer, const std::string& path) {
  // The rule of Importer::ReadFile: an importer claims a file when "." + one of its extensions
  // ends the path, compared without case (so "mesh.xml" too).
  auto claims = [&](Assimp::BaseImporter& candidate) {
    std::set<std::string> extensions;
    candidate.GetExtensionList(extensions);
    for (const std::string& extension : extensions) {
      const std::string suffix = "." + extension;
      if (suffix.size() <= path.size() && ::strcasecmp(path.c_str() + path.size() - suffix.size(), suffix.c_str()) == 0)
        return true;
    }
    return false;
  };
  for (size_t i = importer.GetImporterCount(); i-- > 0;) {
    Assimp::BaseImporter* candidate = importer.GetImporter(i);
    if (!candidate || claims(*candidate)) continue;
    importer.UnregisterLoader(candidate);       // gives the importer back to us
    std::unique_ptr<Assimp::BaseImporter> free_it(candidate);
  }
  if (importer.GetImporterCount() == 0)
    throw Error(Status::parse, path + ": no mesh reader for the extension '" + fs::path(path).extension().string() +
                                  "' (STL, OBJ, PLY, OFF, DAE, GLB/GLTF and the other formats assimp reads by extension)");
}

}  // namespace tw
