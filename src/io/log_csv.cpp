#include "slung/io/log_csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>

namespace slung::io {

namespace fs = std::filesystem;

std::string read_file_text(const fs::path& p) {
  std::error_code ec;
  if (fs::is_directory(p, ec))
    throw LogReadError(fmt::format("{}: is a folder, not a file", p.string()));
  std::ifstream in(p, std::ios::binary);
  if (!in) throw LogReadError(fmt::format("cannot read {}", p.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw LogReadError(fmt::format("cannot read {}", p.string()));
  return ss.str();
}

namespace {

// A value echoed in a message: at most about 80 characters.
std::string clip(std::string_view v) {
  return v.size() <= 80 ? std::string(v) : std::string(v.substr(0, 77)) + "...";
}

std::string_view next_line(std::string_view text, std::size_t& pos) {
  const std::size_t end = text.find('\n', pos);
  std::string_view line =
      text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
  pos = end == std::string_view::npos ? text.size() : end + 1;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

}  // namespace

LogTable read_log_csv(const fs::path& file, std::size_t max_rows) {
  const std::string text = read_file_text(file);
  const std::string_view all(text);
  std::size_t pos = 0;
  LogTable log;
  const std::string_view header = next_line(all, pos);
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    log.columns.emplace_back(header.substr(start, comma - start));
    start = comma + 1;
  }
  if (log.columns.empty() || log.columns.front() != "t")
    throw LogReadError(fmt::format("{}: the first column must be t", file.string()));

  std::vector<std::size_t> line_starts;
  while (pos < all.size()) {
    const std::size_t at = pos;
    if (!next_line(all, pos).empty()) line_starts.push_back(at);
  }
  const std::size_t n = line_starts.size();
  log.rows_total = n;
  if (n > max_rows && max_rows >= 2) log.stride = (n - 1 + max_rows - 2) / (max_rows - 1);
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < n; i += log.stride) keep.push_back(i);
  if (n > 0 && keep.back() != n - 1) keep.push_back(n - 1);

  log.data.assign(log.columns.size(), {});
  for (auto& c : log.data) c.reserve(keep.size());
  for (const std::size_t row : keep) {
    std::size_t p = line_starts[row];
    const std::string_view line = next_line(all, p);
    std::size_t col = 0, s = 0;
    while (s <= line.size()) {
      const std::size_t comma = std::min(line.find(',', s), line.size());
      if (col >= log.columns.size()) break;
      const char* b = line.data() + s;
      const char* e = line.data() + comma;
      double v = 0;
      const auto [ptr, ec] = std::from_chars(b, e, v);
      if (ec != std::errc() || ptr != e) {
        if (ec == std::errc::result_out_of_range) {
          v = std::strtod(std::string(b, e).c_str(), nullptr);
        } else {
          throw LogReadError(fmt::format(
              "{} line {}: '{}' in column {} is not a number", file.string(), row + 2,
              clip(std::string_view(b, static_cast<std::size_t>(e - b))), log.columns[col]));
        }
      }
      log.data[col++].push_back(v);
      s = comma + 1;
    }
    if (col != log.columns.size() || s <= line.size())
      throw LogReadError(fmt::format("{} line {}: {} fields, the header has {}", file.string(),
                                     row + 2, std::count(line.begin(), line.end(), ',') + 1,
                                     log.columns.size()));
  }
  return log;
}

}  // namespace slung::io
