// The mission logbook: mode changes, alarms, task starts/ends, operator notes, with
// simulation-time stamps. One line per entry:  "  123.45 s  MODE      AUV-T -> ROV-T (operator)".
#pragma once
#include <fstream>
#include <string>

namespace hrov_fsm {

std::string formatLogLine(double t, const std::string& category, const std::string& text);

class LogbookFile {
 public:
  LogbookFile() = default;
  // Throws std::runtime_error naming the path when it cannot be opened.
  explicit LogbookFile(const std::string& path);
  void write(double t, const std::string& category, const std::string& text);
  bool isOpen() const { return out_.is_open(); }

 private:
  std::ofstream out_;
};

}  // namespace hrov_fsm
