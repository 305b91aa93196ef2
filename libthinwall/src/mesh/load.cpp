// Mesh files: reading through assimp (with our own checks where assimp trusts a file too much,
// and our own OFF reader) and writing STL, PLY, OBJ and OFF.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "base/files.hpp"
#include "mesh/assimp_guard.hpp"
#include "mesh/build.hpp"

namespace tw {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

[[noreturn]] void parse_error(const std::string& path, const std::string& problem) {
  throw Error(Status::parse, path + ": " + problem);
}

std::string read_prefix(const std::string& path, size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string data(bytes, '\0');
  in.read(&data[0], static_cast<std::streamsize>(bytes));
  data.resize(static_cast<size_t>(in.gcount()));
  return data;
}

// Binary STL: 80-byte header, uint32 count, 50 bytes per triangle. assimp reads a binary STL
// only when the size matches exactly; we say what is wrong instead of "unknown representation".
void check_stl(const std::string& path, uintmax_t size) {
  const std::string head = read_prefix(path, 512);
  const size_t start = head.find_first_not_of(" \t\r\n");
  const bool text = start != std::string::npos && head.compare(start, 5, "solid") == 0 &&
                    std::none_of(head.begin(), head.end(), [](char c) { return c == '\0' || (c & 0x80); });
  if (size >= 84 && head.size() >= 84) {
    uint32_t count;
    std::memcpy(&count, head.data() + 80, 4);
    const uint64_t expected = 84 + 50ull * count;
    if (expected == size || text) return;
    parse_error(path, "binary STL header claims " + std::to_string(count) + " triangles (" +
                          std::to_string(expected) + " bytes) but the file has " + std::to_string(size) +
                          " bytes: truncated, or not an STL file");
  }
  if (!text)
    parse_error(path, "not an STL file: " + std::to_string(size) +
                          " bytes, shorter than a binary STL header (84 bytes) and not ASCII 'solid ...'");
}

// A PLY header: elements in file order, each with its properties.
struct PlyProperty {
  std::string name, type, count_type;  // count_type non-empty for a list
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  size_t body = 0;  // offset of the first byte after end_header's line
};

// Width in bytes of a PLY scalar type (0 for an unknown one).
int ply_width(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// PLY is read here (assimp's reader loops forever or aborts on some malformed files): the
// header strictly (printable, known keywords and types, numeric counts that fit the file).
PlyHeader read_ply_header(const std::string& path, const std::string& data) {
  const size_t end = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0 || end == std::string::npos || end > 65536)
    parse_error(path, "not a PLY file (no 'ply' ... 'end_header' header in the first 64 KiB)");
  for (size_t i = 0; i < end; ++i)
    if (!std::isprint(static_cast<unsigned char>(data[i])) && data[i] != '\n' && data[i] != '\r' && data[i] != '\t')
      parse_error(path, "PLY header byte " + std::to_string(i) + " is not printable text");
  PlyHeader h;
  h.body = data.find('\n', end);
  h.body = h.body == std::string::npos ? data.size() : h.body + 1;
  std::istringstream lines(data.substr(0, end));
  std::string line;
  uint64_t minimum = 0, line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    std::istringstream split(line);
    std::vector<std::string> w;
    for (std::string word; split >> word;) w.push_back(word);
    auto bad = [&] { parse_error(path, "PLY header line " + std::to_string(line_number) + " is malformed: '" + line + "'"); };
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info" || (line_number == 1 && w[0] == "ply")) continue;
    if (w[0] == "format") {
      if (w.size() != 3 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian")) bad();
      h.format = w[1];
    } else if (w[0] == "element") {
      if (w.size() != 3 || w[2].find_first_not_of("0123456789") != std::string::npos || w[2].size() > 10) bad();
      h.elements.push_back({w[1], std::stoull(w[2]), {}});
    } else if (w[0] == "property" && !h.elements.empty()) {
      const bool list = w.size() == 5 && w[1] == "list" && ply_width(w[2]) && ply_width(w[3]);
      if (!list && !(w.size() == 3 && ply_width(w[1]))) bad();
      h.elements.back().properties.push_back(list ? PlyProperty{w[4], w[3], w[2]} : PlyProperty{w[2], w[1], ""});
    } else {
      bad();
    }
  }
  if (h.format.empty()) parse_error(path, "PLY header has no format line");
  // Smallest size of one value: a digit and a space in text, the type's width in binary.
  for (const auto& e : h.elements) {
    if (e.properties.empty() && e.count > data.size())
      parse_error(path, "PLY element " + e.name + " claims " + std::to_string(e.count) + " entries of nothing");
    uint64_t bytes = 0;
    for (const auto& p : e.properties) bytes += h.format == "ascii" ? 2 : ply_width(p.count_type.empty() ? p.type : p.count_type);
    minimum += e.count * bytes;
  }
  if (minimum > data.size() - h.body)
    parse_error(path, "PLY header claims elements needing at least " + std::to_string(minimum) +
                          " bytes but the file has " + std::to_string(data.size()) + " bytes: truncated");
  return h;
}

// Reads a PLY file's vertex positions (x, y, z) and faces (vertex_indices / vertex_index lists,
// fanned into triangles); other elements and properties are skipped.
void read_ply(const std::string& path, Vertices& vertices, Faces& faces) {
  const std::string data = read_regular_file(path);
  const PlyHeader h = read_ply_header(path, data);
  const bool ascii = h.format == "ascii", swap = h.format == "binary_big_endian";
  size_t at = h.body;
  std::istringstream text(ascii ? data.substr(at) : std::string());
  auto value = [&](const std::string& type) -> double {
    if (ascii) {
      std::string word;
      if (!(text >> word)) parse_error(path, "the PLY body ends early");
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (end == word.c_str() || *end) parse_error(path, "PLY value '" + word + "' is not a number");
      return v;
    }
    const int width = ply_width(type);
    if (at + width > data.size()) parse_error(path, "the PLY body ends early");
    unsigned char b[8];
    std::memcpy(b, data.data() + at, width);
    at += width;
    if (swap) std::reverse(b, b + width);
    const bool is_signed = type[0] != 'u', is_float = type == "float" || type == "float32" || type == "double" || type == "float64";
    if (is_float && width == 4) { float f; std::memcpy(&f, b, 4); return f; }
    if (is_float) { double d; std::memcpy(&d, b, 8); return d; }
    uint64_t u = 0;
    std::memcpy(&u, b, width);
    if (is_signed && width < 8 && (u >> (8 * width - 1))) u |= ~0ull << (8 * width);
    return is_signed ? static_cast<double>(static_cast<int64_t>(u)) : static_cast<double>(u);
  };
  std::vector<double> points;
  std::vector<int32_t> triangles;
  for (const auto& e : h.elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    for (uint64_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      std::vector<int64_t> polygon;
      for (const auto& p : e.properties) {
        if (p.count_type.empty()) {
          const double v = value(p.type);
          if (is_vertex && (p.name == "x" || p.name == "y" || p.name == "z")) xyz[p.name[0] - 'x'] = v;
          continue;
        }
        const double n = value(p.count_type);
        if (!(n >= 0 && n <= 1e6)) parse_error(path, "PLY list of " + std::to_string(n) + " entries");
        const bool corners = is_face && (p.name == "vertex_indices" || p.name == "vertex_index");
        for (int64_t k = 0; k < static_cast<int64_t>(n); ++k) {
          const double index = value(p.type);
          if (!corners) continue;
          // Checked before the cast: a text index like 4e37 does not fit any integer (fuzz_mesh).
          if (!(index >= 0 && index <= 2147483647))
            parse_error(path, "PLY face " + std::to_string(i) + " uses vertex " + std::to_string(index));
          polygon.push_back(static_cast<int64_t>(index));
        }
      }
      if (is_vertex) points.insert(points.end(), xyz, xyz + 3);
      for (size_t k = 1; k + 1 < polygon.size(); ++k)
        for (int64_t corner : {polygon[0], polygon[k], polygon[k + 1]}) triangles.push_back(static_cast<int32_t>(corner));
    }
  }
  if (points.size() / 3 > 2147483647ull) parse_error(path, "more than 2^31 vertices");
  vertices = Eigen::Map<Vertices>(points.data(), static_cast<int64_t>(points.size() / 3), 3);
  faces = Eigen::Map<Faces>(triangles.data(), static_cast<int64_t>(triangles.size() / 3), 3);
}

// OFF is read here: assimp's reader clamps out-of-range indices and trusts the header's counts.
void read_off(const std::string& path, Vertices& vertices, Faces& faces) {
  std::ifstream in(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream text(data);
  std::string line;
  int64_t line_number = 0;
  // The next line that is neither blank nor a comment, as words; false at the end of the file.
  auto next = [&](std::vector<std::string>& words) {
    while (std::getline(text, line)) {
      ++line_number;
      line = line.substr(0, line.find('#'));
      std::istringstream split(line);
      words.clear();
      for (std::string w; split >> w;) words.push_back(w);
      if (!words.empty()) return true;
    }
    return false;
  };
  auto number = [&](const std::string& word, bool integer) {
    char* end = nullptr;
    errno = 0;
    const double value = integer ? static_cast<double>(std::strtoll(word.c_str(), &end, 10))
                                 : std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || errno == ERANGE)
      parse_error(path, "line " + std::to_string(line_number) + ": '" + word + "' is not a number");
    return value;
  };
  std::vector<std::string> words;
  if (!next(words)) parse_error(path, "the file is empty");
  const std::string& magic = words[0];
  if (magic.size() >= 3 && magic.compare(magic.size() - 3, 3, "OFF") == 0) {
    if (magic != "OFF") parse_error(path, "OFF variant '" + magic + "' is not supported (plain OFF only)");
    words.erase(words.begin());
    if (words.empty() && !next(words)) parse_error(path, "no vertex and face counts after 'OFF'");
  }
  if (words.size() < 2) parse_error(path, "line " + std::to_string(line_number) + ": expected 'vertices faces [edges]'");
  const double nv = number(words[0], true), nf = number(words[1], true);
  // A vertex line needs at least 6 bytes ("0 0 0\n"), a face line 8 ("3 0 1 2\n").
  if (nv < 1 || nf < 1 || nv > 2147483647.0 || nf > 2147483647.0 || 6 * nv + 8 * nf > static_cast<double>(data.size()))
    parse_error(path, "header claims " + std::to_string(static_cast<int64_t>(nv)) + " vertices and " +
                          std::to_string(static_cast<int64_t>(nf)) + " faces, which a file of " +
                          std::to_string(data.size()) + " bytes cannot hold");
  vertices.resize(static_cast<int64_t>(nv), 3);
  for (int64_t v = 0; v < vertices.rows(); ++v) {
    if (!next(words) || words.size() < 3)
      parse_error(path, "vertex " + std::to_string(v) + " (line " + std::to_string(line_number) +
                            ") is missing or has fewer than 3 coordinates");
    for (int k = 0; k < 3; ++k) vertices(v, k) = number(words[k], false);
  }
  std::vector<int32_t> triangles;
  for (int64_t f = 0; f < static_cast<int64_t>(nf); ++f) {
    if (!next(words)) parse_error(path, "face " + std::to_string(f) + " is missing (the header claims " + std::to_string(static_cast<int64_t>(nf)) + ")");
    const double corners = number(words[0], true);
    if (corners < 3 || corners + 1 > static_cast<double>(words.size()))
      parse_error(path, "face " + std::to_string(f) + " (line " + std::to_string(line_number) + ") is malformed");
    std::vector<int32_t> polygon;
    for (int k = 1; k <= static_cast<int>(corners); ++k) {
      const double index = number(words[k], true);
      if (index < 0 || index >= nv)
        parse_error(path, "face " + std::to_string(f) + " (line " + std::to_string(line_number) + ") uses vertex " +
                              words[k] + ", but the file has " + std::to_string(vertices.rows()) + " vertices");
      polygon.push_back(static_cast<int32_t>(index));
    }
    for (size_t k = 1; k + 1 < polygon.size(); ++k) triangles.insert(triangles.end(), {polygon[0], polygon[k], polygon[k + 1]});
  }
  faces = Eigen::Map<Faces>(triangles.data(), static_cast<int64_t>(triangles.size() / 3), 3);
}

// Every triangle of the scene, each node's meshes placed by the node's accumulated transform.
void collect_scene(const aiScene& scene, Vertices& vertices, Faces& faces, int64_t& skipped) {
  std::vector<double> points;
  std::vector<int32_t> triangles;
  auto add_mesh = [&](const aiMesh& mesh, const Eigen::Matrix4d& transform) {
    const int64_t base = static_cast<int64_t>(points.size() / 3);
    if (mesh.mNumVertices > 0 && !mesh.mVertices) throw Error(Status::parse, "a mesh has vertices but no positions");
    if (mesh.mNumFaces > 0 && !mesh.mFaces) throw Error(Status::parse, "a mesh has faces but no face list");
    if (base + mesh.mNumVertices > 2147483647ll) throw Error(Status::mesh, "more than 2^31 vertices");
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& raw = mesh.mVertices[v];  // mVertices checked non-null by the caller
      if (!std::isfinite(raw.x) || !std::isfinite(raw.y) || !std::isfinite(raw.z))
        throw Error(Status::parse, "vertex " + std::to_string(base + v) + " has a non-finite coordinate (" +
                                      std::to_string(raw.x) + ", " + std::to_string(raw.y) + ", " + std::to_string(raw.z) + ")");
      const Eigen::Vector4d p = transform * Eigen::Vector4d(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z, 1);
      points.insert(points.end(), {p[0], p[1], p[2]});
    }
    const bool mirrored = transform.topLeftCorner<3, 3>().determinant() < 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3 || !face.mIndices) {  // points and lines
        ++skipped;
        continue;
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw Error(Status::parse, "face " + std::to_string(f) + " uses vertex " + std::to_string(face.mIndices[k]) +
                                        " of a mesh with " + std::to_string(mesh.mNumVertices));
      // Polygons become triangle fans (as the OFF reader does).
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
        const int32_t a = static_cast<int32_t>(base + face.mIndices[0]), b = static_cast<int32_t>(base + face.mIndices[k]),
                      c = static_cast<int32_t>(base + face.mIndices[k + 1]);
        triangles.insert(triangles.end(), {a, mirrored ? c : b, mirrored ? b : c});
      }
    }
  };
  constexpr int kMaxNodeDepth = 1000;  // recursion below; no real scene nests this deep
  int depth = 0;
  std::function<void(const aiNode&, const Eigen::Matrix4d&)> visit = [&](const aiNode& node, const Eigen::Matrix4d& parent) {
    Eigen::Matrix4d local;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) local(r, c) = node.mTransformation[r][c];
    const Eigen::Matrix4d transform = parent * local;
    for (unsigned m = 0; m < node.mNumMeshes; ++m)
      if (node.mMeshes && scene.mMeshes && node.mMeshes[m] < scene.mNumMeshes && scene.mMeshes[node.mMeshes[m]]) add_mesh(*scene.mMeshes[node.mMeshes[m]], transform);
    if (++depth > kMaxNodeDepth) throw Error(Status::parse, "the scene's node tree is deeper than " + std::to_string(kMaxNodeDepth));
    for (unsigned c = 0; c < node.mNumChildren; ++c)
      if (node.mChildren && node.mChildren[c]) visit(*node.mChildren[c], transform);
    --depth;
  };
  if (scene.mRootNode) {
    visit(*scene.mRootNode, Eigen::Matrix4d::Identity());
  } else {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
      if (scene.mMeshes && scene.mMeshes[m]) add_mesh(*scene.mMeshes[m], Eigen::Matrix4d::Identity());
  }
  vertices = Eigen::Map<Vertices>(points.data(), static_cast<int64_t>(points.size() / 3), 3);
  faces = Eigen::Map<Faces>(triangles.data(), static_cast<int64_t>(triangles.size() / 3), 3);
}

// OBJ objects, groups, smoothing groups and materials are blanked out before assimp sees the
// file: the geometry does not depend on them (indices are global), and assimp builds a mesh of
// some 36 KB per usemtl/o/g line, which a file of many such lines turns into gigabytes and minutes.
std::string obj_geometry_only(std::string text) {
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const size_t word = text.find_first_not_of(" \t", start);
    if (word < end) {
      const size_t word_end = std::min(end, text.find_first_of(" \t\r", word));
      const std::string keyword = text.substr(word, word_end - word);
      if (keyword == "usemtl" || keyword == "mtllib" || keyword == "o" || keyword == "g" || keyword == "s")
        std::fill(text.begin() + static_cast<std::ptrdiff_t>(start), text.begin() + static_cast<std::ptrdiff_t>(end), ' ');
    }
    start = end + 1;
  }
  return text;
}

// Reads path through assimp; memory, when given, is the file's content to read instead (format
// from the path's extension).
void read_with_assimp(const std::string& path, Vertices& vertices, Faces& faces, const std::string* memory = nullptr) {
  Assimp::Importer importer;
  keep_only_importers_of_extension(importer, path);
  // Coordinates as the file stores them (as URDF tools read COLLADA), no Y-up rotation.
  importer.SetPropertyInteger(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  // No post-processing: assimp's steps abort() on some malformed files (a PLY found by fuzz_mesh);
  // collect_scene checks the indices and makes polygons into triangle fans itself. Vertices are
  // neither joined nor dropped here (build_mesh counts that).
  const unsigned flags = 0;
  const aiScene* scene = memory ? importer.ReadFileFromMemory(memory->data(), memory->size(), flags,
                                                              lower_extension(path).substr(1).c_str())
                                : importer.ReadFile(path, flags);
  if (!scene) {
    std::string why = importer.GetErrorString();
    parse_error(path, "cannot read the file (" + (why.empty() ? std::string("unknown format") : why) + ")");
  }
  int64_t skipped = 0;
  try {
    collect_scene(*scene, vertices, faces, skipped);
  } catch (const Error& e) {
    throw Error(e.status(), path + ": " + e.what());
  }
  if (faces.rows() == 0)
    parse_error(path, "the file holds no faces with three or more corners (" + std::to_string(scene->mNumMeshes) + " meshes, " +
                          std::to_string(skipped) + " point or line primitives)");
}

void write_stl(const Mesh& mesh, std::ostream& out) {
  char header[80] = "binary STL written by thinwall";
  out.write(header, 80);
  const uint32_t count = static_cast<uint32_t>(mesh.face_count());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (int32_t f = 0; f < mesh.face_count(); ++f) {
    const Eigen::Vector3d p = mesh.vertices.row(mesh.faces(f, 0)), q = mesh.vertices.row(mesh.faces(f, 1)),
                          r = mesh.vertices.row(mesh.faces(f, 2));
    const Eigen::Vector3f values[4] = {(q - p).cross(r - p).normalized().cast<float>(), p.cast<float>(),
                                       q.cast<float>(), r.cast<float>()};
    for (const auto& v : values) out.write(reinterpret_cast<const char*>(v.data()), 12);
    const uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

void write_ply(const Mesh& mesh, std::ostream& out) {
  out << "ply\nformat binary_little_endian 1.0\ncomment written by thinwall\nelement vertex "
      << mesh.vertex_count() << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << mesh.face_count() << "\nproperty list uchar int vertex_indices\nend_header\n";
  out.write(reinterpret_cast<const char*>(mesh.vertices.data()), sizeof(double) * mesh.vertices.size());
  for (int32_t f = 0; f < mesh.face_count(); ++f) {
    const unsigned char three = 3;
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(mesh.faces.row(f).data()), 12);
  }
}

void write_text(const Mesh& mesh, std::ostream& out, bool obj) {
  out.precision(17);
  if (!obj) out << "OFF\n" << mesh.vertex_count() << ' ' << mesh.face_count() << " 0\n";
  else out << "# written by thinwall\n";
  for (int32_t v = 0; v < mesh.vertex_count(); ++v)
    out << (obj ? "v " : "") << mesh.vertices(v, 0) << ' ' << mesh.vertices(v, 1) << ' ' << mesh.vertices(v, 2) << '\n';
  const int base = obj ? 1 : 0;
  for (int32_t f = 0; f < mesh.face_count(); ++f)
    out << (obj ? "f " : "3 ") << mesh.faces(f, 0) + base << ' ' << mesh.faces(f, 1) + base << ' '
        << mesh.faces(f, 2) + base << '\n';
}

}  // namespace

void read_mesh_file(const std::string& path, double scale, Vertices& vertices, Faces& faces) {
  require_regular_file(path);
  if (!std::ifstream(path, std::ios::binary))
    throw Error(Status::io, path + ": cannot open the file (" + std::strerror(errno) + ")");
  std::error_code error;
  const uintmax_t size = fs::file_size(path, error);
  if (error) throw Error(Status::io, path + ": cannot read the file size (" + error.message() + ")");
  if (size == 0) parse_error(path, "the file is empty");
  const std::string ext = lower_extension(path);
  if (ext == ".stl") check_stl(path, size);
  check_gltf(path, ext);
  check_collada(path, ext);
  if (ext == ".off") {
    read_off(path, vertices, faces);
  } else if (ext == ".obj") {
    const std::string geometry = obj_geometry_only(read_regular_file(path));
    read_with_assimp(path, vertices, faces, &geometry);
  } else if (ext == ".ply") {
    read_ply(path, vertices, faces);
  } else {
    read_with_assimp(path, vertices, faces);
  }
  check_arrays(vertices, faces, path, Status::parse);
  vertices *= scale;
}

void write_mesh_file(const Mesh& mesh, const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".ply" && ext != ".obj" && ext != ".off")
    throw Error(Status::invalid_argument,
                path + ": cannot write format '" + ext + "' (the extension must be .stl, .ply, .obj or .off)");
  require_output_target(path);
  std::ostringstream out(std::ios::binary);
  if (ext == ".stl") write_stl(mesh, out);
  else if (ext == ".ply") write_ply(mesh, out);
  else write_text(mesh, out, ext == ".obj");
  write_file_atomically(path, out.str());
}

}  // namespace tw
