#include "slung/io/column_store.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "slung/io/run_folder.hpp"

namespace slung::io {

ColumnStore::ColumnStore(const std::filesystem::path& dir, std::size_t columns)
    : dir_(dir), cols_(std::max<std::size_t>(columns, 1)) {
  // About 1 MB of rows per block, and at least 64 rows.
  block_rows_ = std::max<std::size_t>(64, (1u << 17) / cols_);
  block_.resize(block_rows_ * cols_);
  transposed_.reserve(block_rows_ * cols_);
  fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd_ < 0) {
    // A filesystem without O_TMPFILE: a named temporary, unlinked at once.
    std::string name = (dir / ".columns.tmp.XXXXXX").string();
    fd_ = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd_ >= 0) ::unlink(name.c_str());
  }
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("cannot write {} (the run's column store): {}",
                                         short_path(dir.string()), std::strerror(errno)));
}

ColumnStore::~ColumnStore() {
  if (fd_ >= 0) ::close(fd_);
}

void ColumnStore::add_row(const double* row) {
  if (tail_rows_ > 0) throw std::logic_error("ColumnStore: a row after flush()");
  std::copy(row, row + cols_, block_.begin() + static_cast<std::ptrdiff_t>(in_block_ * cols_));
  ++rows_;
  if (++in_block_ == block_rows_) write_block();
}

void ColumnStore::flush() {
  if (in_block_ > 0) write_block();
}

void ColumnStore::write_block() {
  // Transposed: column c of the block is contiguous.
  const std::size_t n = in_block_;
  std::vector<double>& t = transposed_;  // reused: no allocation per block
  t.resize(n * cols_);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < cols_; ++c) t[c * n + r] = block_[r * cols_ + c];
  const char* p = reinterpret_cast<const char*>(t.data());
  std::size_t left = t.size() * sizeof(double);
  while (left > 0) {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0)
      throw std::runtime_error(fmt::format("cannot write {} (the run's column store): {}",
                                           short_path(dir_.string()),
                                           std::strerror(w < 0 ? errno : ENOSPC)));
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  bytes_ += static_cast<long long>(t.size() * sizeof(double));
  if (n == block_rows_)
    ++full_blocks_;
  else
    tail_rows_ = n;  // the last block (flush())
  in_block_ = 0;
}

std::vector<double> ColumnStore::column(std::size_t c) const {
  std::vector<double> out;
  if (c >= cols_) return out;
  out.resize(rows_ - in_block_);
  long long off = 0;
  std::size_t at = 0;
  for (std::size_t b = 0; b < full_blocks_ + (tail_rows_ > 0 ? 1 : 0); ++b) {
    const std::size_t n = b < full_blocks_ ? block_rows_ : tail_rows_;
    char* p = reinterpret_cast<char*>(out.data() + at);
    std::size_t left = n * sizeof(double);
    long long pos = off + static_cast<long long>(c * n * sizeof(double));
    while (left > 0) {
      const ssize_t r = ::pread(fd_, p, left, pos);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0)
        throw std::runtime_error(fmt::format("cannot read back {} (the run's column store): {}",
                                             short_path(dir_.string()),
                                             r < 0 ? std::strerror(errno) : "short file"));
      p += r;
      pos += r;
      left -= static_cast<std::size_t>(r);
    }
    at += n;
    off += static_cast<long long>(n * cols_ * sizeof(double));
  }
  // Rows not yet written.
  for (std::size_t r = 0; r < in_block_; ++r) out.push_back(block_[r * cols_ + c]);
  return out;
}

}  // namespace slung::io
