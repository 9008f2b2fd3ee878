// The logged columns of a long run kept on disk instead of in memory: rows are gathered into
// blocks of about 1 MB and each block is written column by column to an unlinked temporary file,
// so a column reads back with one read per block, and memory does not grow with the run.
// Every write is checked (std::runtime_error naming the folder). The file has no name from the
// moment it is made, so nothing is left behind however the process ends.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace slung::io {

class ColumnStore {
 public:
  // A store of `columns` columns in a temporary file in dir.
  ColumnStore(const std::filesystem::path& dir, std::size_t columns);
  ~ColumnStore();
  ColumnStore(const ColumnStore&) = delete;
  ColumnStore& operator=(const ColumnStore&) = delete;

  void add_row(const double* row);  // columns() values
  void flush();                     // writes the partial block (once, at the end)
  std::size_t rows() const { return rows_; }
  std::size_t columns() const { return cols_; }
  // Column c, every row added so far (flush() first).
  std::vector<double> column(std::size_t c) const;

 private:
  void write_block();
  std::filesystem::path dir_;
  std::size_t cols_, block_rows_;
  std::vector<double> block_;  // row-major, up to block_rows_ rows
  std::vector<double> transposed_;
  std::size_t in_block_ = 0, rows_ = 0;
  std::size_t full_blocks_ = 0, tail_rows_ = 0;  // written: blocks of block_rows_, the last
  int fd_ = -1;
  long long bytes_ = 0;
};

}  // namespace slung::io
