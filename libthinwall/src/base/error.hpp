// The one exception type used inside libthinwall, its status codes and the progress callback;
// capi/ turns an Error into tw_status + tw_last_error().
#pragma once
#include <stdexcept>
#include <string>

namespace tw {

// What went wrong, one value per tw_status of the C ABI (capi/guard.hpp asserts they are equal).
enum class Status : int {
  ok = 0,
  invalid_argument = 1,  // a null pointer, wrong struct size, NaN, absurd parameter
  io = 2,                // a file cannot be opened, read or written
  parse = 3,             // a file's content is malformed
  mesh = 4,              // a mesh unfit for the operation
  singular = 5,          // a finite element model that cannot be solved
  plugin = 6,            // a plugin that cannot be loaded or that failed
  cancelled = 7,         // a progress callback asked to stop
  out_of_memory = 8,     // an allocation failed
  internal = 9,          // a bug in thinwall
  mismatch = 10          // a cache file or handle that belongs to other inputs
};

// An error with its status and a message naming the input and the problem.
class Error : public std::runtime_error {
 public:
  Error(Status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  Status status() const noexcept { return status_; }

 private:
  Status status_;
};

// Progress callback (the signature of tw_progress_fn): fraction in [0,1] and a stage name;
// non-zero asks to stop.
using ProgressFn = int (*)(void* user, double fraction, const char* stage);

// Throws Status::cancelled when a progress callback asks to stop; a null callback never cancels.
inline void report_progress(ProgressFn progress, void* user, double fraction, const char* stage) {
  if (progress && progress(user, fraction, stage) != 0)
    throw Error(Status::cancelled, std::string("cancelled by the progress callback during ") + stage);
}

}  // namespace tw
