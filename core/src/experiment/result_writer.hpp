// The per-run result file, one writer per format (JSON Lines, CSV) behind one
// interface, as hyperfine's src/export/ does. Every line is flushed as it is
// written, so a killed experiment loses at most the line being written.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include "labecop/experiment.hpp"
#include "records.hpp"

namespace labecop::experiment_detail {

class ResultWriter {
 public:
  virtual ~ResultWriter() = default;
  // The session's provenance record; written first by every session.
  virtual void meta(const Json& record) = 0;
  virtual void run(const RunRecord& record) = 0;
  // The session's summary record; written last.
  virtual void summary(const Json& record) = 0;

 protected:
  // Creates missing directories; appends or truncates.
  ResultWriter(const std::string& path, bool append);
  void write_line(const std::string& line);
  // Whether the file held something before this session opened it.
  bool had_content() const { return had_content_; }

 private:
  std::string path_;
  bool had_content_ = false;
  std::ofstream out_;
};

// The writer for `path`'s format (JSON Lines for *.jsonl, CSV otherwise).
std::unique_ptr<ResultWriter> open_result_writer(const std::string& path, bool append);

// A record is finished when its newline is written (write_line flushes both
// together), so what follows a file's last newline was cut short by a kill:
// this truncates it, as read_result_file skips it, before a session appends.
void drop_torn_last_line(const std::string& path);

}  // namespace labecop::experiment_detail
