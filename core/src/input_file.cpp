// The one place user-named input files are read (labecop/input_file.hpp).
#include "labecop/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "labecop/error.hpp"

namespace labecop {

namespace fs = std::filesystem;

namespace {

const char* file_type_phrase(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

std::string size_text(std::size_t bytes) {
  if (bytes % (std::size_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

std::string too_large(std::uintmax_t size, const InputFileKind& kind) {
  return "it has " + std::to_string(size) + " bytes, more than the " + size_text(kind.max_bytes) +
         " limit for " + kind.what + "s";
}

std::string prefix(const std::string& path, const InputFileKind& kind) {
  return std::string("cannot read the ") + kind.what + " '" + path + "': ";
}

}  // namespace

std::optional<std::string> input_file_problem(const std::string& path, const InputFileKind& kind,
                                              bool* missing) {
  if (missing) *missing = false;
  std::error_code ec;
  // status follows symbolic links: a link to a regular file is read as that file.
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) {
    if (missing) *missing = true;
    return std::string("no such file");
  }
  if (ec) return ec.message();
  if (st.type() == fs::file_type::directory) return std::string("it is a directory, not a file");
  if (st.type() != fs::file_type::regular)
    return std::string("it is ") + file_type_phrase(st.type()) + ", not a regular file";
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return ec.message();
  if (size > kind.max_bytes) return too_large(size, kind);
  return std::nullopt;
}

std::string read_input_file(const std::string& path, const InputFileKind& kind) {
  bool missing = false;
  if (auto problem = input_file_problem(path, kind, &missing)) {
    if (missing)
      throw Error(ErrorCode::not_found,
                  std::string("cannot open the ") + kind.what + " '" + path + "': no such file",
                  path);
    throw Error(ErrorCode::io, prefix(path, kind) + *problem, path);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::io, prefix(path, kind) + std::strerror(errno), path);
  // The size was checked, but a file can grow (or be /proc-like, with size 0):
  // read in chunks and stop one byte past the cap.
  std::string text;
  char chunk[1 << 16];
  while (in && text.size() <= kind.max_bytes) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw Error(ErrorCode::io, prefix(path, kind) + "a read error", path);
  if (text.size() > kind.max_bytes)
    throw Error(ErrorCode::io,
                prefix(path, kind) + "it grew past the " + size_text(kind.max_bytes) +
                    " limit for " + kind.what + "s",
                path);
  return text;
}

}  // namespace labecop
