// Errors of the command line and their exit codes (mission.md): 0 complete, 1 internal error,
// 2 bad input (one line: "FILE: KEY: reason"), 3 partial result.
#pragma once
#include <stdexcept>
#include <string>

namespace aerobif {

enum ExitCode : int { exit_ok = 0, exit_internal = 1, exit_bad_input = 2, exit_partial = 3 };

/// Bad input: names the file, the key and the reason. The message is one line whatever the parts
/// hold: a newline or other control character (from a case file's string) is shown escaped.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, std::string reason)
      : std::runtime_error(one_line(file) + ": " + one_line(key) + ": " + one_line(reason)),
        file_(std::move(file)), key_(std::move(key)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string one_line(const std::string& s) {
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (unsigned char c : s) {
      if (c == '\n') out += "\\n";
      else if (c == '\r') out += "\\r";
      else if (c == '\t') out += "\\t";
      else if (c < 0x20 || c == 0x7f) out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
      else out += static_cast<char>(c);
    }
    return out;
  }
  std::string file_, key_, reason_;
};

}  // namespace aerobif
