// .twmap read/write (layout in twmap.hpp).
#include "io/twmap.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "error.hpp"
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
    throw Error(TW_ERR_PARSE, path_ + ": not a valid .twmap file: " + problem);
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

[[noreturn]] void io_error(const std::string& path, const std::string& what) {
  throw Error(TW_ERR_IO, path + ": " + what + ": " + std::strerror(errno));
}

// Writes header and payload to a new file at tmp and flushes it to the disk.
void write_file(const std::string& tmp, const std::string& path, const std::vector<char>& payload) {
  std::FILE* f = std::fopen(tmp.c_str(), "wbx");
  if (!f) io_error(path, "cannot create the temporary file " + tmp);
  char header[kHeaderBytes] = {};
  std::memcpy(header, kMagic, 8);
  const uint32_t version = kTwmapVersion, reserved = 0;
  const uint64_t size = payload.size(), checksum = fnv1a64(payload.data(), payload.size());
  std::memcpy(header + 8, &version, 4);
  std::memcpy(header + 12, &reserved, 4);
  std::memcpy(header + 16, &size, 8);
  std::memcpy(header + 24, &checksum, 8);
  const bool ok = std::fwrite(header, 1, kHeaderBytes, f) == kHeaderBytes &&
                  std::fwrite(payload.data(), 1, payload.size(), f) == payload.size() && std::fflush(f) == 0 &&
                  ::fsync(fileno(f)) == 0;
  const int saved = errno;
  if (std::fclose(f) != 0 || !ok) {
    if (!ok) errno = saved;
    io_error(path, "cannot write the temporary file " + tmp);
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
  const std::vector<char> payload = payload_of(map);
  static std::atomic<unsigned> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  try {
    write_file(tmp, path, payload);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw Error(TW_ERR_IO, path + ": cannot rename the temporary file " + tmp + " into place: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

fem::StiffnessMapPtr load_twmap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) io_error(path, "cannot open the stiffness map file");
  std::vector<char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) io_error(path, "cannot read the stiffness map file");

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
  for (int32_t v = 0; v < nv; ++v) {
    if (map->partner[v] < -1 || map->partner[v] >= nv) r.fail("vertex " + std::to_string(v) + " has a partner out of range");
    if (map->flags[v] & ~(TW_MAP_PAIRED | TW_MAP_SINGLE | TW_MAP_CLAMPED | TW_MAP_INNER | TW_MAP_SOLID))
      r.fail("vertex " + std::to_string(v) + " has unknown flags");
    if (map->rule[v] < TW_ANTIPODE_NONE || map->rule[v] > TW_ANTIPODE_HORIZONTAL)
      r.fail("vertex " + std::to_string(v) + " has an unknown antipode rule");
  }

  tw_mesh_options options;
  tw_mesh_options_default(&options);
  options.clean = 0;
  options.check_units = 0;
  options.remesh = 0;
  map->mesh = build_mesh(std::move(vertices), std::move(faces), options, path);
  if (map->mesh->hash != hash)
    throw Error(TW_ERR_MISMATCH, path + ": the mesh stored in the file hashes to " + map->mesh->hash +
                                     ", its header names mesh " + hash);
  return map;
}

}  // namespace tw::io
