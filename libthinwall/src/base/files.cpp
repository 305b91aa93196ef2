// Input type checks and atomic output (files.hpp).
#include "base/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "base/error.hpp"

namespace tw {
namespace {

// What a non-regular file is, for messages.
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

[[noreturn]] void io_error(const std::string& path, const std::string& what, int error) {
  throw Error(Status::io, path + ": " + what + " (" + std::strerror(error) + ")");
}

void refuse_type(const std::string& path, mode_t mode) {
  if (!S_ISREG(mode))
    throw Error(Status::io, path + ": is " + std::string(kind_of(mode)) + ", not a regular file");
}

// Closes a descriptor when it goes out of scope.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

bool write_all(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return ::fsync(fd) == 0;
}

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

}  // namespace

void require_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) io_error(path, "cannot open the file", errno);
  refuse_type(path, st.st_mode);
}

std::string read_regular_file(const std::string& path, uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type check follows on the descriptor.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) io_error(path, "cannot open the file", errno);
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) io_error(path, "cannot read the file's status", errno);
  refuse_type(path, st.st_mode);
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    throw Error(Status::io, path + ": the file has " + std::to_string(st.st_size) + " bytes, more than the " +
                               std::to_string(max_bytes) + " this reader accepts");
  ::fcntl(file.fd, F_SETFL, ::fcntl(file.fd, F_GETFL) & ~O_NONBLOCK);
  std::string data(static_cast<size_t>(st.st_size), '\0');
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::read(file.fd, &data[done], data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) io_error(path, "cannot read the file", errno);
    if (n == 0) break;  // shrank while reading
    done += static_cast<size_t>(n);
  }
  data.resize(done);
  return data;
}

void require_output_target(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    io_error(path, "cannot examine the output path", errno);
  }
  if (!S_ISREG(st.st_mode))
    throw Error(Status::io, path + ": refusing to write over " + std::string(kind_of(st.st_mode)) +
                               " (output goes only onto a regular file or a new path)");
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  require_output_target(path);
  std::string folder = std::filesystem::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  // An unnamed file leaves nothing behind if the process dies before it is linked.
  Descriptor file{::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644)};
  std::string tmp = temporary_name(path);
  const bool unnamed = file.fd >= 0;
  if (!unnamed) file.fd = ::open(tmp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
  if (file.fd < 0) io_error(path, "cannot create a temporary file in " + folder, errno);
  bool named = !unnamed;
  try {
    if (!write_all(file.fd, bytes)) io_error(path, "cannot write the temporary file", errno);
    if (unnamed) {
      const std::string self = "/proc/self/fd/" + std::to_string(file.fd);
      if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) != 0)
        io_error(path, "cannot name the temporary file " + tmp, errno);
      named = true;
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) io_error(path, "cannot rename " + tmp + " into place", errno);
  } catch (...) {
    if (named) ::unlink(tmp.c_str());
    throw;
  }
}

}  // namespace tw
