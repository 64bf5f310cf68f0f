// CSV fields as labecop writes and reads them (result files, summaries): one
// record per line, RFC 4180 quoting.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace labecop {

// `s` as one field: quoted when it holds a comma, a quote or a line break,
// with quotes doubled and line breaks turned into spaces (one record per line).
std::string csv_field(std::string_view s);

// A finite number in its shortest round-trip text; "" for NaN and ±inf.
std::string csv_number(double x);

// The fields of one line, quotes removed.
std::vector<std::string> csv_split(std::string_view line);

}  // namespace labecop
