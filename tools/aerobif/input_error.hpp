// Errors of the command line and their exit codes (mission.md): 0 complete, 1 internal error,
// 2 bad input (one line: "FILE: KEY: reason"), 3 partial result.
#pragma once
#include <stdexcept>
#include <string>

namespace aerobif {

enum ExitCode : int { exit_ok = 0, exit_internal = 1, exit_bad_input = 2, exit_partial = 3 };

/// Bad input: names the file, the key and the reason.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, std::string reason)
      : std::runtime_error(file + ": " + key + ": " + reason),
        file_(std::move(file)), key_(std::move(key)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, key_, reason_;
};

}  // namespace aerobif
