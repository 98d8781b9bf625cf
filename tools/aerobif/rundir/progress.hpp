// Progress on stderr for long work: one self-overwriting line, shown only on a terminal, only
// after the first second, at most ten updates a second, and never with --quiet.
#pragma once
#include <chrono>
#include <string>

namespace aerobif {

class Progress {
 public:
  explicit Progress(bool quiet);
  ~Progress();
  /// Shows `text` if the throttle allows; cheap to call at every step.
  void update(const std::string& text);
  /// A line that stays (a special point found, a warning), printed through the progress line.
  void message(const std::string& text);
  void finish();

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace aerobif
