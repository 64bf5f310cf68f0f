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

// LBC_OK when the n_rows states in `values` (state_dim() each) are finite and
// states of the model (Model::state_error); else LBC_EINVAL naming the
// function, the row when there are several, and the bad element.
int check_states(const char* fn, const char* arg, const labecop::Model& m, const double* values,
                 std::size_t n_rows);
// The same for one observation (Model::observation_error).
int check_observation(const char* fn, const char* arg, const labecop::Model& m, const double* obs);

// LBC_OK when n_particles is in [1, kMaxParticles], the range of [planning]
// particles; else LBC_EINVAL naming the function and the limit.
int check_particle_count(const char* fn, std::size_t n_particles);

// Copies text with its NUL into a caller buffer, or reports the size needed.
int copy_text(const std::string& text, char* buf, std::size_t capacity, std::size_t* needed);

// ---- struct versions (docs/c-api.md, "Struct versions") ----------------------
//
// A struct that crosses the boundary may come from this header or an older
// one: its struct_size is at least the size of the struct's first published
// version and at most this library's sizeof. Fields only ever grow at the end
// (making the struct larger), so a field lies inside the caller's struct when
// it ends within struct_size; a larger size comes from a newer header whose
// fields this library cannot honour, and is refused.

template <class T>
struct StructVersions;

// The first version of each struct is its size in ABI 1. When a struct grows,
// its first_size becomes the end of its last version-1 field rounded up to the
// struct's alignment, and the new fields are read with has_field.
#define LBC_STRUCT_VERSION_1(T)                            \
  template <>                                              \
  struct StructVersions<T> {                               \
    static constexpr const char* name = #T;                \
    static constexpr std::size_t first_size = sizeof(T);   \
    static constexpr std::size_t current_size = sizeof(T); \
  };
LBC_STRUCT_VERSION_1(lbc_model_info)
LBC_STRUCT_VERSION_1(lbc_budget)
LBC_STRUCT_VERSION_1(lbc_belief_info)
LBC_STRUCT_VERSION_1(lbc_run_stats)
LBC_STRUCT_VERSION_1(lbc_result_row)
LBC_STRUCT_VERSION_1(lbc_registry_entry)
LBC_STRUCT_VERSION_1(lbc_param_info)
LBC_STRUCT_VERSION_1(lbc_model_callbacks)
#undef LBC_STRUCT_VERSION_1

// The end of a struct's last version-1 field, rounded up to the struct's alignment:
// the first version's sizeof, whatever the compiler pads.
constexpr std::size_t first_version_size(std::size_t last_field_end, std::size_t align) {
  return (last_field_end + align - 1) / align * align;
}

// Version 2 appended reused_episodes (docs/c-api.md, "Struct versions").
template <>
struct StructVersions<lbc_plan_stats> {
  static constexpr const char* name = "lbc_plan_stats";
  static constexpr std::size_t first_size = first_version_size(
      offsetof(lbc_plan_stats, num_actions) + sizeof(int), alignof(lbc_plan_stats));
  static constexpr std::size_t current_size = sizeof(lbc_plan_stats);
};

// LBC_OK when `size` is a version of T that this library handles, else
// LBC_EINVAL with a message that starts with `fn` and says which way it is off.
int struct_size_error(const char* fn, const char* type, std::size_t size, std::size_t first_size,
                      std::size_t current_size);

template <class T>
int check_struct_size(const char* fn, std::size_t size) {
  using V = StructVersions<T>;
  if (size >= V::first_size && size <= V::current_size) return LBC_OK;
  return struct_size_error(fn, V::name, size, V::first_size, V::current_size);
}

// Checks a caller struct before the library reads or fills it.
template <class T>
int check_struct(const char* fn, const T* s, const char* arg) {
  if (s == nullptr) return invalid(std::string(fn) + ": " + arg + " is NULL");
  return check_struct_size<T>(fn, s->struct_size);
}

// An init function: zeroes the caller's `size` bytes and records the size.
template <class T>
int init_struct(const char* fn, T* s, std::size_t size) {
  if (s == nullptr) return invalid(std::string(fn) + ": the struct is NULL");
  if (int status = check_struct_size<T>(fn, size)) return status;
  std::memset(static_cast<void*>(s), 0, size);
  s->struct_size = static_cast<std::uint32_t>(size);
  return LBC_OK;
}

// Whether `field` lies inside the caller's version of the struct; for fields
// added after version 1 (every version-1 field is inside once check_struct passed).
template <class T, class F>
bool has_field(const T* s, F T::*field) {
  const auto offset = static_cast<std::size_t>(reinterpret_cast<const char*>(&(s->*field)) -
                                               reinterpret_cast<const char*>(s));
  return offset + sizeof(F) <= s->struct_size;
}

}  // namespace lbc_detail
