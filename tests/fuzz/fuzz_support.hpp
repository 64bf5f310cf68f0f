// What the C ABI fuzz targets share: the oracle for a status (LBC_EINTERNAL is
// a bug by the header's own definition), text fetched as a host fetches it,
// and a reader that turns the fuzzer's bytes into call arguments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "labecop/labecop.h"

namespace labecop_fuzz {

// Stops the fuzzer on what the C ABI promises never to do: report LBC_EINTERNAL ("an
// unexpected internal failure (a bug)"), or fail without a message.
// With LABECOP_FUZZ_VERBOSE set, prints every call and its status (to see what a seed does).
inline int check_status(int status, const char* call) {
  static const bool verbose = std::getenv("LABECOP_FUZZ_VERBOSE") != nullptr;
  if (verbose)
    std::fprintf(stderr, "%s: %s%s%s\n", call, lbc_status_name(status), status ? " " : "",
                 status ? lbc_last_error()->message : "");
  if (status == LBC_OK) return status;
  const lbc_error* error = lbc_last_error();
  if (status == LBC_EINTERNAL || error == nullptr || error->message == nullptr ||
      error->message[0] == '\0' || error->code != status) {
    std::fprintf(stderr, "%s returned %s: %s\n", call, lbc_status_name(status),
                 error && error->message ? error->message : "(no message)");
    std::abort();
  }
  return status;
}

// Asks for a text's length, then copies it, as a host does; get(buf, capacity, &needed).
template <class Get>
void fetch_text(Get&& get) {
  std::size_t needed = 0;
  get(nullptr, 0, &needed);
  if (needed == 0) return;
  std::vector<char> buf(needed);
  get(buf.data(), buf.size(), &needed);
}

// Takes call arguments from the front of the input; zeros once it runs out.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return at_ == size_; }

  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }

  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | byte();
    return v;
  }

  // Any bit pattern: NaN, infinities, subnormals and negative zero included.
  double any_double() {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

  // Mostly ordinary numbers in [-64, 64) in steps of 1/2, sometimes any bit pattern, so
  // that calls get past the argument checks most of the time.
  double number() {
    const std::uint8_t b = byte();
    if (b >= 0xf0) return any_double();
    return (static_cast<double>(b) - 128.0) / 2.0;
  }

  // An index into a table of n choices (n > 0).
  std::size_t pick(std::size_t n) { return byte() % n; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace labecop_fuzz
