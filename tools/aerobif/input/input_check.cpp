#include "aerobif/input/input_check.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <sys/stat.h>

#include "aerobif/input/input_error.hpp"

namespace aerobif {

namespace {
std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= (std::uintmax_t{1} << 20)) return fmt::format("{:.3g} MiB", double(bytes) / double(1 << 20));
  return fmt::format("{} bytes", bytes);
}
}  // namespace

void check_input_file(const std::filesystem::path& path, const std::string& file, const std::string& key,
                      std::uintmax_t max_bytes) {
  // The message names `path` itself unless it is the file of the message.
  const std::string which = file == path.string() ? "" : path.string() + ": ";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) throw InputError(file, key, which + "no such file");
    throw InputError(file, key, fmt::format("{}cannot read ({})", which, std::strerror(err)));
  }
  if (!S_ISREG(st.st_mode))
    throw InputError(file, key, fmt::format("{}{}: only a regular file is read", which, kind_of(st.st_mode)));
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InputError(file, key, fmt::format("{}too large: {} (at most {})", which,
                                            size_text(static_cast<std::uintmax_t>(st.st_size)), size_text(max_bytes)));
}

std::string case_name(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  if (stem.find_first_not_of('.') == std::string::npos || path.filename() == ".toml")
    throw InputError(path.string(), "-",
                     fmt::format("the file name \"{}\" has no stem to name the run directory runs/<stem> by "
                                 "(rename the file)", path.filename().string()));
  return stem;
}

long checked_integer(long long value, long lo, long hi, const std::string& file, const std::string& key) {
  if (value < lo || value > hi) throw InputError(file, key, fmt::format("must lie in [{}, {}] (got {})", lo, hi, value));
  return static_cast<long>(value);
}

long checked_integer(double value, long lo, long hi, const std::string& file, const std::string& key) {
  if (!(value >= static_cast<double>(lo) && value <= static_cast<double>(hi)))
    throw InputError(file, key, fmt::format("must lie in [{}, {}] (got {:g})", lo, hi, value));
  return static_cast<long>(value);
}

std::string toml_quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) out += fmt::format("\\u{:04X}", static_cast<unsigned>(c));
        else out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

}  // namespace aerobif
