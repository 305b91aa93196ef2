// Shared plumbing of the C ABI: error capture, argument checks and handle wrappers.
#pragma once
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <type_traits>

#include "base/error.hpp"
#include "thinwall/thinwall.h"

namespace tw::capi {

// The rooms' status codes are the C ABI's.
static_assert(int(Status::ok) == TW_OK && int(Status::invalid_argument) == TW_ERR_INVALID_ARGUMENT &&
              int(Status::io) == TW_ERR_IO && int(Status::parse) == TW_ERR_PARSE && int(Status::mesh) == TW_ERR_MESH &&
              int(Status::singular) == TW_ERR_SINGULAR && int(Status::plugin) == TW_ERR_PLUGIN &&
              int(Status::cancelled) == TW_ERR_CANCELLED && int(Status::out_of_memory) == TW_ERR_OUT_OF_MEMORY &&
              int(Status::internal) == TW_ERR_INTERNAL && int(Status::mismatch) == TW_ERR_MISMATCH,
              "base/error.hpp Status must equal tw_status");
static_assert(std::is_same_v<ProgressFn, tw_progress_fn>, "base/error.hpp ProgressFn must be tw_progress_fn");

// Stores the message returned by tw_last_error() on this thread.
void set_last_error(const std::string& message);

// Runs body (which may throw); returns TW_OK or the status of what it threw, with the message stored.
template <class Body>
tw_status guard(Body&& body) noexcept {
  try {
    set_last_error("");
    body();
    return TW_OK;
  } catch (const Error& e) {
    set_last_error(e.what());
    return static_cast<tw_status>(e.status());
  } catch (const std::bad_alloc&) {
    set_last_error("out of memory");
    return TW_ERR_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    set_last_error(std::string("internal error: ") + e.what());
    return TW_ERR_INTERNAL;
  } catch (...) {
    set_last_error("internal error: unknown exception");
    return TW_ERR_INTERNAL;
  }
}

// Throws TW_ERR_INVALID_ARGUMENT naming the argument when a required pointer is null.
inline void require(const void* pointer, const char* function, const char* argument) {
  if (!pointer)
    throw Error(tw::Status::invalid_argument, std::string(function) + ": " + argument + " is NULL");
}

// Refuses a NULL out pointer (naming the function) and clears *out: a failed call leaves NULL.
template <class T>
void reset_out(T** out, const char* function) {
  require(out, function, "out");
  *out = nullptr;
}

// Throws TW_ERR_INVALID_ARGUMENT unless value is finite (and positive when asked).
inline void require_finite(double value, const char* function, const char* argument, bool positive = false) {
  if (!std::isfinite(value) || (positive && !(value > 0)))
    throw Error(tw::Status::invalid_argument, std::string(function) + ": " + argument + " = " +
                                             std::to_string(value) +
                                             (positive ? " must be a positive finite number" : " must be finite"));
}

// Copies a caller's option struct over the defaults, checking its struct_size: an older, shorter
// struct keeps the defaults for the fields it lacks; a struct larger than ours is refused.
template <class Options>
Options read_options(const Options* given, void (*defaults)(Options*), const char* function) {
  Options options;
  defaults(&options);
  if (!given) return options;
  if (given->struct_size < sizeof(size_t) || given->struct_size > sizeof(Options))
    throw Error(tw::Status::invalid_argument,
                std::string(function) + ": options struct_size " + std::to_string(given->struct_size) +
                    " is not valid (this library's struct has " + std::to_string(sizeof(Options)) +
                    " bytes; call the _options_default function first)");
  std::memcpy(static_cast<void*>(&options), given, given->struct_size);
  options.struct_size = sizeof(Options);
  return options;
}

// Starts a tw_*_options_default function: zeroes the caller's struct and sets its struct_size;
// false (nothing to fill) when o is NULL.
template <class Options>
bool clear_options(Options* o) noexcept {
  if (!o) return false;
  std::memset(static_cast<void*>(o), 0, sizeof *o);
  o->struct_size = sizeof *o;
  return true;
}

// A C accessor that hands out one value of a handle: refuses a NULL handle or out pointer
// (naming them), then stores get(*handle) in *out; returns the tw_status of guard().
template <class Handle, class Out, class Get>
tw_status view(const char* function, Handle handle, const char* handle_name, Out* out, const char* out_name,
               Get&& get) noexcept {
  return guard([&] {
    require(handle, function, handle_name);
    require(out, function, out_name);
    *out = get(*handle);
  });
}

// A C accessor that hands out a view of a handle's array: refuses a NULL out (naming it; *out is
// NULL on every failure), then stores get(of(handle, function)) in *out; of refuses a NULL handle.
template <class Handle, class T, class Of, class Get>
tw_status view_of(Handle handle, const T** out, const char* function, Of&& of, Get&& get) noexcept {
  return guard([&] {
    require(out, function, "out");
    *out = nullptr;
    *out = get(of(handle, function));
  });
}

// Copies an output struct of ours into a caller's struct of possibly older, shorter size.
template <class Out>
void write_struct(const Out& value, Out* caller, const char* function) {
  require(caller, function, "output struct");
  if (caller->struct_size < sizeof(size_t) || caller->struct_size > sizeof(Out))
    throw Error(tw::Status::invalid_argument, std::string(function) + ": struct_size " +
                                             std::to_string(caller->struct_size) + " is not valid (expected " +
                                             std::to_string(sizeof(Out)) + ")");
  size_t size = caller->struct_size;
  std::memcpy(static_cast<void*>(caller), &value, size);
  caller->struct_size = size;
}

}  // namespace tw::capi
