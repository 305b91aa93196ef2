// The .twmap cache file of a stiffness map: versioned, checksummed, written atomically.
//
// Layout (little-endian):
//   magic        8 bytes  "TWMAP\r\n\x1a" (a text-mode transfer or a foreign file shows at once)
//   version      u32      kTwmapVersion
//   reserved     u32      0
//   payload size u64      bytes after this 32-byte header
//   checksum     u64      FNV-1a 64 of the payload
//   payload      strings (u64 length + bytes): mesh hash, library version, provenance JSON;
//                f64 force; i32 nv, i32 nf; vertices (nv x 3 f64), faces (nf x 3 i32); then the
//                arrays stiffness (nv), displacement (nv x 3), partner displacement (nv x 3),
//                partner, rule, flags (nv i32 each), compliance (nv x 9 f64)
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "fem/stiffness_map.hpp"

namespace tw::io {

constexpr uint32_t kTwmapVersion = 2;  // 2: kMapInner and kMapSolid flags, surface provenance (1 still reads)

// FNV-1a 64-bit hash of bytes, continuing from seed.
uint64_t fnv1a64(const void* data, size_t bytes, uint64_t seed = 14695981039346656037ull);

// Writes map to path through a temporary file in the same folder and a rename, so the target is
// either the old file or the complete new one. Throws TW_ERR_IO naming the path and the cause.
void save_twmap(const fem::StiffnessMap& map, const std::string& path);

// Reads a .twmap file; the mesh is rebuilt without cleaning so every array matches. Throws
// TW_ERR_IO (unreadable, or not a regular file), TW_ERR_PARSE (wrong magic, newer version, truncated, corrupt, absurd
// content) or TW_ERR_MISMATCH (mesh hash differs from the header), naming the file.
fem::StiffnessMapPtr load_twmap(const std::string& path);

// The same from the bytes of a file already in memory; path names it in messages.
fem::StiffnessMapPtr parse_twmap(const std::string& bytes, const std::string& path);

}  // namespace tw::io
