// .twmap read/write (layout in twmap.hpp).
#include "io/twmap.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/json.hpp"
#include "mesh/build.hpp"

namespace tw::io {

namespace {

constexpr char kMagic[8] = {'T', 'W', 'M', 'A', 'P', '\r', '\n', '\x1a'};
constexpr size_t kHeaderBytes = 32;

// Appends the payload fields in file order.
class Writer {
 public:
  template <class T>
  void scalar(T value) { bytes(&value, sizeof value); }
  void string(const std::string& s) {
    scalar<uint64_t>(s.size());
    bytes(s.data(), s.size());
  }
  template <class T>
  void array(const T* data, size_t count) { bytes(data, sizeof(T) * count); }
  const std::vector<char>& data() const { return data_; }

 private:
  void bytes(const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    data_.insert(data_.end(), c, c + n);
  }
  std::vector<char> data_;
};

// Reads payload fields, refusing reads past the end as a truncated file.
class Reader {
 public:
  Reader(const char* data, size_t size, const std::string& path) : p_(data), end_(data + size), path_(path) {}
  template <class T>
  T scalar() {
    T value;
    bytes(&value, sizeof value);
    return value;
  }
  std::string string(const char* what) {
    const uint64_t n = scalar<uint64_t>();
    if (n > static_cast<uint64_t>(end_ - p_)) fail(std::string("the ") + what + " runs past the end of the file");
    std::string s(p_, p_ + n);
    p_ += n;
    return s;
  }
  template <class T>
  void array(T* out, size_t count, const char* what) {
    if (count > static_cast<size_t>(end_ - p_) / sizeof(T))
      fail(std::string("the ") + what + " array runs past the end of the file");
    bytes(out, sizeof(T) * count);
  }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  [[noreturn]] void fail(const std::string& problem) const {
    throw Error(Status::parse, path_ + ": not a valid .twmap file: " + problem);
  }

 private:
  void bytes(void* out, size_t n) {
    if (n > static_cast<size_t>(end_ - p_)) fail("truncated");
    std::memcpy(out, p_, n);
    p_ += n;
  }
  const char* p_;
  const char* end_;
  std::string path_;
};

std::vector<char> payload_of(const fem::StiffnessMap& map) {
  const Mesh& mesh = *map.mesh;
  const size_t nv = static_cast<size_t>(mesh.vertex_count()), nf = static_cast<size_t>(mesh.face_count());
  Writer w;
  w.string(mesh.hash);
  w.string(TW_LIBRARY_VERSION);
  w.string(map.provenance_json);
  w.scalar<double>(map.force);
  w.scalar<int32_t>(mesh.vertex_count());
  w.scalar<int32_t>(mesh.face_count());
  w.array(mesh.vertices.data(), 3 * nv);
  w.array(mesh.faces.data(), 3 * nf);
  w.array(map.stiffness.data(), nv);
  w.array(map.displacement.data(), 3 * nv);
  w.array(map.partner_displacement.data(), 3 * nv);
  w.array(map.partner.data(), nv);
  w.array(map.rule.data(), nv);
  w.array(map.flags.data(), nv);
  w.array(map.compliance.data(), 9 * nv);
  return w.data();
}

// The 32-byte header followed by the payload.
std::string file_bytes(const std::vector<char>& payload) {
  char header[kHeaderBytes] = {};
  std::memcpy(header, kMagic, 8);
  const uint32_t version = kTwmapVersion, reserved = 0;
  const uint64_t size = payload.size(), checksum = fnv1a64(payload.data(), payload.size());
  std::memcpy(header + 8, &version, 4);
  std::memcpy(header + 12, &reserved, 4);
  std::memcpy(header + 16, &size, 8);
  std::memcpy(header + 24, &checksum, 8);
  std::string bytes(header, kHeaderBytes);
  bytes.append(payload.data(), payload.size());
  return bytes;
}

// Every per-vertex entry must be one a computed map can hold; the first that is not is named.
void validate_arrays(const fem::StiffnessMap& map, const Reader& r) {
  const int32_t nv = static_cast<int32_t>(map.stiffness.size());
  auto finite = [](const std::vector<double>& a, size_t start, size_t count) {
    for (size_t k = start; k < start + count; ++k)
      if (!std::isfinite(a[k])) return false;
    return true;
  };
  for (int32_t v = 0; v < nv; ++v) {
    const std::string vertex = "vertex " + std::to_string(v) + ": ";
    const int32_t flags = map.flags[v], partner = map.partner[v];
    const int32_t kind = flags & (fem::kMapPaired | fem::kMapSingle | fem::kMapClamped);
    const double s = map.stiffness[v];
    if (partner < -1 || partner >= nv) r.fail(vertex + "partner " + std::to_string(partner) + " is out of range");
    if (partner == v) r.fail(vertex + "is its own partner");
    if (flags & ~(fem::kMapPaired | fem::kMapSingle | fem::kMapClamped | fem::kMapInner | fem::kMapSolid))
      r.fail(vertex + "has unknown flags " + std::to_string(flags));
    if (map.rule[v] < kAntipodeNone || map.rule[v] > kAntipodeHorizontal)
      r.fail(vertex + "unknown antipode rule " + std::to_string(map.rule[v]));
    if ((flags & fem::kMapSolid) && !(flags & fem::kMapInner)) r.fail(vertex + "is SOLID without INNER");
    if (flags & fem::kMapInner) {  // never a contact: stiffness NaN, no partner, no load case
      if (kind || partner != -1 || !std::isnan(s)) r.fail(vertex + "is INNER but has a load case, a partner or a stiffness");
      continue;
    }
    if (kind != fem::kMapPaired && kind != fem::kMapSingle && kind != fem::kMapClamped)
      r.fail(vertex + "flags " + std::to_string(flags) + " are not exactly one of PAIRED, SINGLE, CLAMPED");
    if (kind == fem::kMapClamped) {
      if (!(std::isinf(s) && s > 0)) r.fail(vertex + "is CLAMPED but its stiffness is " + std::to_string(s) + ", not +inf");
      continue;
    }
    if (!(std::isfinite(s) && s > 0)) r.fail(vertex + "stiffness " + std::to_string(s) + " is not a positive finite number");
    if (kind == fem::kMapPaired && partner < 0) r.fail(vertex + "is PAIRED without a partner");
    if (!finite(map.displacement, 3 * size_t(v), 3) || !finite(map.partner_displacement, 3 * size_t(v), 3) ||
        !finite(map.compliance, 9 * size_t(v), 9))
      r.fail(vertex + "has a non-finite displacement or compliance");
  }
}

}  // namespace

uint64_t fnv1a64(const void* data, size_t bytes, uint64_t seed) {
  uint64_t h = seed;
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

void save_twmap(const fem::StiffnessMap& map, const std::string& path) {
  write_file_atomically(path, file_bytes(payload_of(map)));
}

fem::StiffnessMapPtr load_twmap(const std::string& path) {
  // The magic is checked on the first bytes before the whole file is read.
  require_regular_file(path);
  std::string head(kHeaderBytes, '\0');
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(Status::io, path + ": cannot open the stiffness map file (" + std::strerror(errno) + ")");
    in.read(&head[0], kHeaderBytes);
    head.resize(static_cast<size_t>(in.gcount()));
  }
  if (head.size() < 8 || std::memcmp(head.data(), kMagic, 8) != 0)
    Reader(head.data(), head.size(), path).fail("wrong magic (this is not a thinwall stiffness map)");
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(Status::io, path + ": cannot read the file size (" + ec.message() + ")");
  return parse_twmap(read_regular_file(path, size), path);
}

fem::StiffnessMapPtr parse_twmap(const std::string& bytes, const std::string& path) {
  const std::string& file = bytes;
  Reader header(file.data(), file.size(), path);
  if (file.size() < 8 || std::memcmp(file.data(), kMagic, 8) != 0)
    header.fail("wrong magic (this is not a thinwall stiffness map)");
  if (file.size() < kHeaderBytes)
    header.fail("truncated header (" + std::to_string(file.size()) + " of " + std::to_string(kHeaderBytes) + " bytes)");
  uint32_t version;
  uint64_t size, checksum;
  std::memcpy(&version, file.data() + 8, 4);
  std::memcpy(&size, file.data() + 16, 8);
  std::memcpy(&checksum, file.data() + 24, 8);
  if (version > kTwmapVersion)
    header.fail("format version " + std::to_string(version) + " is newer than this library reads (" +
                std::to_string(kTwmapVersion) + "); upgrade thinwall or recompute the map");
  if (version == 0) header.fail("format version 0 does not exist");
  if (size != file.size() - kHeaderBytes)
    header.fail("truncated or padded: the header announces " + std::to_string(size) + " payload bytes, the file has " +
                std::to_string(file.size() - kHeaderBytes));
  if (fnv1a64(file.data() + kHeaderBytes, size) != checksum) header.fail("checksum mismatch (the file is corrupt)");

  Reader r(file.data() + kHeaderBytes, size, path);
  auto map = std::make_shared<fem::StiffnessMap>();
  const std::string hash = r.string("mesh hash");
  r.string("library version");
  map->provenance_json = r.string("provenance");
  map->force = r.scalar<double>();
  const int32_t nv = r.scalar<int32_t>(), nf = r.scalar<int32_t>();
  if (nv <= 0 || nf <= 0) r.fail(std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces");
  const size_t per_vertex = 8 * (3 + 1 + 3 + 3 + 9) + 4 * 3, expected = per_vertex * nv + 12ull * nf;
  if (r.remaining() != expected)
    r.fail("the payload holds " + std::to_string(r.remaining()) + " bytes of arrays, " + std::to_string(nv) +
           " vertices and " + std::to_string(nf) + " faces need " + std::to_string(expected));
  Vertices vertices(nv, 3);
  Faces faces(nf, 3);
  r.array(vertices.data(), 3 * size_t(nv), "vertex");
  r.array(faces.data(), 3 * size_t(nf), "face");
  map->stiffness.resize(nv);
  map->displacement.resize(3 * size_t(nv));
  map->partner_displacement.resize(3 * size_t(nv));
  map->partner.resize(nv);
  map->rule.resize(nv);
  map->flags.resize(nv);
  map->compliance.resize(9 * size_t(nv));
  r.array(map->stiffness.data(), nv, "stiffness");
  r.array(map->displacement.data(), 3 * size_t(nv), "displacement");
  r.array(map->partner_displacement.data(), 3 * size_t(nv), "partner displacement");
  r.array(map->partner.data(), nv, "partner");
  r.array(map->rule.data(), nv, "rule");
  r.array(map->flags.data(), nv, "flag");
  r.array(map->compliance.data(), 9 * size_t(nv), "compliance");

  if (!(map->force > 0) || !std::isfinite(map->force)) r.fail("force " + std::to_string(map->force) + " N");
  for (int64_t k = 0; k < faces.size(); ++k)
    if (faces.data()[k] < 0 || faces.data()[k] >= nv) r.fail("face " + std::to_string(k / 3) + " has a vertex out of range");
  validate_arrays(*map, r);
  bool provenance_is_object = false;
  try {
    provenance_is_object = json::parse(map->provenance_json, path + " provenance").is_object();
  } catch (const Error&) {
  }
  if (!provenance_is_object) r.fail("the provenance is not a JSON object");

  MeshOptions options;
  options.clean = 0;
  options.check_units = 0;
  options.remesh = 0;
  map->mesh = build_mesh(std::move(vertices), std::move(faces), options, path);
  if (map->mesh->hash != hash)
    throw Error(Status::mismatch, path + ": the mesh stored in the file hashes to " + map->mesh->hash +
                                     ", its header names mesh " + hash);
  return map;
}

}  // namespace tw::io
