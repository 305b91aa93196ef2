// Files in and out: inputs must be regular files (refused by type before any read), outputs
// go only onto regular files or new paths, written whole through an unnamed temporary.
#pragma once
#include <cstdint>
#include <string>

namespace tw {

// Largest text input (URDF, override JSON) read whole: far above any real one.
constexpr uint64_t kMaxTextFileBytes = 64ull << 20;

// Throws TW_ERR_IO naming path and what it is unless path (symlinks followed) is an existing
// regular file: a directory, FIFO, socket or device is refused without opening it.
void require_regular_file(const std::string& path);

// The whole content of the regular file at path (checked as above on the opened descriptor, so a
// FIFO never blocks); TW_ERR_IO when it is larger than max_bytes or cannot be read.
std::string read_regular_file(const std::string& path, uint64_t max_bytes = UINT64_MAX);

// Throws TW_ERR_IO unless path is new or an existing regular file (not a symlink, directory,
// FIFO, socket or device, which a rename would replace or a write would go through).
void require_output_target(const std::string& path);

// Writes bytes to path atomically: an unnamed temporary in the same folder (O_TMPFILE; a named
// path.tmp.<pid>.<n> where the file system lacks it), flushed to disk, then renamed over path.
// Every error path removes the temporary; TW_ERR_IO names path and the cause.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace tw
