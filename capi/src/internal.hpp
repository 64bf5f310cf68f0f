// Shared plumbing of the C ABI: the process-wide registry, the thread-local
// last error, the catch-all guard every entry point runs in, and logging.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "labecop/error.hpp"
#include "labecop/labecop.h"
#include "labecop/registry.hpp"

namespace lbc_detail {

// Native scenarios, the built-in solvers and (with Lua) the script loader;
// built once, on first use, thread-safely.
const labecop::Registry& registry();

int set_error(int code, const std::string& message, const std::string& file = {}, int line = 0,
              int column = 0);

inline int status_of(labecop::ErrorCode code) { return static_cast<int>(code); }

void log(int level, const std::string& message);
bool log_enabled(int level);

// Runs `body` (returning a status) with every exception turned into a status
// and a last-error message: nothing may unwind through a C caller's frames.
template <class Body>
int guard(Body&& body) noexcept {
  try {
    return body();
  } catch (const labecop::Error& e) {
    return set_error(status_of(e.code()), e.what(), e.file(), e.line(), e.column());
  } catch (const std::bad_alloc&) {
    return set_error(LBC_ENOMEM, "out of memory");
  } catch (const std::exception& e) {
    return set_error(LBC_EINTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return set_error(LBC_EINTERNAL, "internal error: unknown exception");
  }
}

inline int invalid(const std::string& message) { return set_error(LBC_EINVAL, message); }

// LBC_OK when values[0..n) are all finite; else LBC_EINVAL naming the function,
// the argument and the first bad element ("lbc_model_step: state[1] is NaN").
int check_finite(const char* fn, const char* arg, const double* values, std::size_t n);

// LBC_OK when n_particles is in [1, kMaxParticles], the range of [planning]
// particles; else LBC_EINVAL naming the function and the limit.
int check_particle_count(const char* fn, std::size_t n_particles);

// Copies text with its NUL into a caller buffer, or reports the size needed.
int copy_text(const std::string& text, char* buf, std::size_t capacity, std::size_t* needed);

// Zeroes a caller struct of `size` bytes and records its size. The caller's
// struct may be newer (larger) than this library's, never older in ABI 1.
template <class T>
bool init_struct(T* s, std::size_t size) {
  if (s == nullptr || size < sizeof(T) || size > UINT32_MAX) return false;
  std::memset(static_cast<void*>(s), 0, size);
  s->struct_size = static_cast<std::uint32_t>(size);
  return true;
}

// Checks the struct_size of a caller struct; the caller must know every field
// of this version (a newer, larger struct is fine).
template <class T>
bool struct_ok(const T* s) {
  return s != nullptr && s->struct_size >= sizeof(T);
}

}  // namespace lbc_detail
