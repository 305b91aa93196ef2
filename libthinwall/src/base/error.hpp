// The one exception type used inside libthinwall; capi/ turns it into tw_status + tw_last_error().
#pragma once
#include <stdexcept>
#include <string>

#include "thinwall/thinwall.h"

namespace tw {

// An error with the status the C ABI reports and a message naming the input and the problem.
class Error : public std::runtime_error {
 public:
  Error(tw_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  tw_status status() const noexcept { return status_; }

 private:
  tw_status status_;
};

// Throws TW_ERR_CANCELLED when a progress callback asks to stop; a null callback never cancels.
inline void report_progress(tw_progress_fn progress, void* user, double fraction, const char* stage) {
  if (progress && progress(user, fraction, stage) != 0)
    throw Error(TW_ERR_CANCELLED, std::string("cancelled by the progress callback during ") + stage);
}

}  // namespace tw
