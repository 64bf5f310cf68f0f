#include "result_writer.hpp"

#include <filesystem>
#include <iterator>

#include "csv_writer.hpp"
#include "jsonl_writer.hpp"
#include "labecop/error.hpp"

namespace labecop::experiment_detail {

namespace fs = std::filesystem;

ResultWriter::ResultWriter(const std::string& path, bool append) : path_(path) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  had_content_ = append && fs::exists(p, ec) && fs::file_size(p, ec) > 0;
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_)
    throw Error(ErrorCode::io, "cannot open the result file '" + path + "' for writing", path);
}

void ResultWriter::write_line(const std::string& line) {
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw Error(ErrorCode::io, "writing the result file '" + path_ + "' failed", path_);
}

std::unique_ptr<ResultWriter> open_result_writer(const std::string& path, bool append) {
  if (is_jsonl_path(path)) return std::make_unique<JsonlWriter>(path, append);
  return std::make_unique<CsvWriter>(path, append);
}

void drop_torn_last_line(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return;
  std::ifstream in(path, std::ios::binary);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  if (!content.empty() && content.back() != '\n') {
    const auto last = content.find_last_of('\n');
    fs::resize_file(path, last == std::string::npos ? 0 : last + 1, ec);
  }
}

}  // namespace labecop::experiment_detail
