// Version, errors and logging of the C ABI.
#include <mutex>
#include <string>

#include "internal.hpp"
#include "labecop/version.hpp"

// The header's macros and the engine's error codes must agree.
static_assert(LBC_EINVAL == static_cast<int>(labecop::ErrorCode::invalid));
static_assert(LBC_ENOTFOUND == static_cast<int>(labecop::ErrorCode::not_found));
static_assert(LBC_ECONFIG == static_cast<int>(labecop::ErrorCode::config));
static_assert(LBC_ESCRIPT == static_cast<int>(labecop::ErrorCode::script));
static_assert(LBC_EUNSUPPORTED == static_cast<int>(labecop::ErrorCode::unsupported));
static_assert(LBC_EMODEL == static_cast<int>(labecop::ErrorCode::model));
static_assert(LBC_EIO == static_cast<int>(labecop::ErrorCode::io));
static_assert(LBC_ECANCELLED == static_cast<int>(labecop::ErrorCode::cancelled));

namespace {
constexpr bool same_text(const char* a, const char* b) {
  return *a == *b && (*a == '\0' || same_text(a + 1, b + 1));
}
}  // namespace
static_assert(same_text(LBC_VERSION_STRING, LABECOP_PROJECT_VERSION),
              "LBC_VERSION_* in labecop.h must match project(VERSION) in CMakeLists.txt");

namespace lbc_detail {

namespace {

struct LastError {
  std::string message;
  std::string file;
  lbc_error view{LBC_OK, "", nullptr, 0, 0};
};

LastError& last() {
  thread_local LastError e;
  return e;
}

struct LogState {
  std::mutex mutex;
  lbc_log_fn fn = nullptr;
  void* payload = nullptr;
  int max_level = LBC_LOG_INFO;
};

LogState& log_state() {
  static LogState s;
  return s;
}

}  // namespace

int set_error(int code, const std::string& message, const std::string& file, int line, int column) {
  try {
    LastError& e = last();
    e.message = message;
    e.file = file;
    e.view.code = code;
    e.view.message = e.message.c_str();
    e.view.file = e.file.empty() ? nullptr : e.file.c_str();
    e.view.line = line;
    e.view.column = column;
  } catch (...) {
    // Out of memory while recording the message: keep the code at least.
    last().view.code = code;
  }
  return code;
}

bool log_enabled(int level) {
  LogState& s = log_state();
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.fn != nullptr && level <= s.max_level;
}

void log(int level, const std::string& message) {
  lbc_log_fn fn;
  void* payload;
  {
    LogState& s = log_state();
    std::lock_guard<std::mutex> lock(s.mutex);
    if (!s.fn || level > s.max_level) return;
    fn = s.fn;
    payload = s.payload;
  }
  fn(level, message.c_str(), payload);
}

int copy_text(const std::string& text, char* buf, std::size_t capacity, std::size_t* needed) {
  const std::size_t size = text.size() + 1;
  if (needed) *needed = size;
  if (capacity < size || buf == nullptr) {
    if (buf && capacity > 0) buf[0] = '\0';
    return set_error(LBC_EBUFSIZE, "the buffer holds " + std::to_string(capacity) + " bytes; " +
                                       std::to_string(size) + " are needed");
  }
  std::memcpy(buf, text.c_str(), size);
  return LBC_OK;
}

int struct_size_error(const char* fn, const char* type, std::size_t size, std::size_t first_size,
                      std::size_t current_size) {
  const std::string head = std::string(fn) + ": " + type + " struct_size " + std::to_string(size);
  if (size > current_size)
    return invalid(head + " is newer than this library (" LBC_VERSION_STRING ", size " +
                   std::to_string(current_size) + "): link a newer liblabecop");
  return invalid(head + " is smaller than its first version (size " + std::to_string(first_size) +
                 "): fill the struct with its init function, passing sizeof");
}

}  // namespace lbc_detail

using namespace lbc_detail;

extern "C" {

LBC_API int lbc_version_number(void) {
  return LBC_VERSION_MAJOR * 10000 + LBC_VERSION_MINOR * 100 + LBC_VERSION_PATCH;
}

LBC_API const char* lbc_version_string(void) { return LBC_VERSION_STRING; }

LBC_API int lbc_abi_version(void) { return LBC_ABI_VERSION; }

LBC_API const char* lbc_build_info(void) {
  static const std::string info = std::string("labecop ") + labecop::version_string() + " (" +
                                  labecop::git_describe() + ", " + labecop::build_type() + ", " +
                                  labecop::compiler() + ")";
  return info.c_str();
}

LBC_API const lbc_error* lbc_last_error(void) { return &last().view; }

LBC_API void lbc_clear_error(void) { set_error(LBC_OK, ""); }

LBC_API const char* lbc_status_name(int status) {
  switch (status) {
    case LBC_OK:
      return "LBC_OK";
    case LBC_EINTERNAL:
      return "LBC_EINTERNAL";
    case LBC_EINVAL:
      return "LBC_EINVAL";
    case LBC_ENOTFOUND:
      return "LBC_ENOTFOUND";
    case LBC_ECONFIG:
      return "LBC_ECONFIG";
    case LBC_ESCRIPT:
      return "LBC_ESCRIPT";
    case LBC_EUNSUPPORTED:
      return "LBC_EUNSUPPORTED";
    case LBC_EMODEL:
      return "LBC_EMODEL";
    case LBC_EIO:
      return "LBC_EIO";
    case LBC_ECANCELLED:
      return "LBC_ECANCELLED";
    case LBC_EBUFSIZE:
      return "LBC_EBUFSIZE";
    case LBC_ENOMEM:
      return "LBC_ENOMEM";
    case LBC_ERUNFAILED:
      return "LBC_ERUNFAILED";
    default:
      return "LBC_E?";
  }
}

LBC_API void lbc_set_log_handler(lbc_log_fn fn, void* payload, int max_level) {
  try {
    LogState& s = log_state();
    std::lock_guard<std::mutex> lock(s.mutex);
    s.fn = fn;
    s.payload = payload;
    s.max_level = max_level;
  } catch (...) {
  }
}

}  // extern "C"
