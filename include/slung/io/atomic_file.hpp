// A file written under a temporary name in its folder and renamed into place by commit(), so a
// crash, a full disk or an exception never leaves a file that looks complete
// (../shared/design/LOGS.md). Every write and the close are checked.
#pragma once

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

namespace slung::io {

class AtomicFile {
 public:
  // Opens FINAL.tmp.PID.N (unique per process and file) for writing; throws std::runtime_error
  // ("cannot write FILE: reason").
  explicit AtomicFile(const std::filesystem::path& final_path);
  // Not committed: closes and removes the temporary.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return f_; }
  // Checked writes: throw std::runtime_error on a short write (the temporary stays until the
  // destructor removes it).
  void write(const void* data, std::size_t n);
  void write(const std::string& s) { write(s.data(), s.size()); }
  // Flushes and closes (checked), then renames the temporary to the final name.
  void commit() {
    close();
    publish();
  }
  // The two halves of commit(), for a set of files that appear together: close() every one
  // (any failure throws and the destructors remove the temporaries), then publish() each.
  void close();
  void publish();
  const std::filesystem::path& path() const { return final_; }

 private:
  [[noreturn]] void fail(const char* what);
  std::filesystem::path final_, tmp_;
  std::FILE* f_ = nullptr;
  bool closed_ = false;  // closed, not yet published
};

// text -> p through an AtomicFile.
void write_text_file(const std::filesystem::path& p, const std::string& text);

}  // namespace slung::io
