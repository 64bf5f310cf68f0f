// The CLI's side of the C ABI's conventions: text out of caller buffers, and
// lbc_last_error() printed the way the CLI reports problems.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "labecop/labecop.h"

namespace cli {

// Reads text from one of the ABI's buffer functions, called as
// fn(buf, capacity, &needed): a size query, then the fill. Returns its status.
template <class BufferFn>
int read_text(BufferFn fn, std::string& out) {
  std::size_t needed = 0;
  int status = fn(nullptr, 0, &needed);
  if (status != LBC_OK && status != LBC_EBUFSIZE) return status;
  std::vector<char> buf(needed);
  status = fn(buf.data(), buf.size(), &needed);
  if (status == LBC_OK) out.assign(buf.data());
  return status;
}

// Prints this thread's lbc_last_error() on stderr: configuration problems as
// they come (one per line, file:line:col: error: ...), anything else as
// "labecop-cli: [file:line:col: ]message".
void print_last_error();

}  // namespace cli
