// Files of a run directory, written so that nothing is lost or false: each is created afresh and
// exclusively (a file or a symbolic link already at its name is removed first, never followed or
// written through), every write is checked, and a failure (a full disk, an I/O error, a file-size
// limit) is an OutputError naming the file instead of a silently truncated result.
#pragma once
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

namespace aerobif {

/// A result file could not be written: "cannot write FILE: reason" (exit 1, see main.cpp).
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& file, const std::string& reason)
      : std::runtime_error("cannot write " + file.string() + ": " + reason) {}
};

/// A text file written as it goes (a branch table, a log, a time history). Rows reach the disk at
/// each flush(); a failed write throws at the next flush() or at close().
class OutputFile {
 public:
  OutputFile() = default;
  /// Creates `path` afresh (removing what was at the name, without following a link).
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();
  OutputFile(OutputFile&&) noexcept;
  OutputFile& operator=(OutputFile&&) noexcept;

  bool is_open() const { return fd_ >= 0; }
  const std::filesystem::path& path() const { return path_; }
  std::ostream& stream() { return *os_; }
  template <class T>
  OutputFile& operator<<(const T& v) {
    if (!os_) throw OutputError(path_, "written after it was closed (a bug)");
    *os_ << v;
    return *this;
  }
  /// Pushes the buffered text to the file; throws OutputError when the system refused it.
  void flush();
  /// flush(), then closes; throws OutputError on failure.
  void close();

 private:
  void fail(int err);

  std::filesystem::path path_;
  int fd_ = -1;
  std::unique_ptr<std::streambuf> buf_;
  std::unique_ptr<std::ostream> os_;
};

/// Opens `path` for writing as a new file (O_EXCL | O_NOFOLLOW), removing whatever name was there
/// first; returns the descriptor, or throws OutputError.
int create_exclusively(const std::filesystem::path& path);

/// Writes `text` to PATH.tmp (created exclusively), checks every write and the close, then
/// renames it over `path`: a reader sees the old file or the whole new one, never a half-written
/// one; a failure removes the temporary and throws OutputError (the old file stays as it was).
void write_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace aerobif
