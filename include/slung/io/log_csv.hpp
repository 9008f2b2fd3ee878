// Reading a run folder's log.csv (../shared/design/LOGS.md) back: the header, then every row
// (or every stride-th row and the last, to bound memory for the report). A row with the wrong
// number of fields (a truncated file) or a field that is not a number is an error naming the
// file, the line and the column.
#pragma once

#include <cstddef>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace slung::io {

// Bad input: a file that is missing, unreadable or not a log.csv.
struct LogReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LogTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // column-major, the kept rows
  std::size_t rows_total = 0;             // rows in the file
  std::size_t stride = 1;                 // every stride-th row kept (and the last)
};

LogTable read_log_csv(const std::filesystem::path& file,
                      std::size_t max_rows = std::numeric_limits<std::size_t>::max());

// The whole text of a file; throws LogReadError when it cannot be read.
std::string read_file_text(const std::filesystem::path& p);

}  // namespace slung::io
