#include "hrov_fsm/logbook.h"

#include <cstdio>
#include <stdexcept>

namespace hrov_fsm {

std::string formatLogLine(double t, const std::string& category, const std::string& text) {
  char head[48];
  std::snprintf(head, sizeof(head), "%9.2f s  %-9s ", t, category.c_str());
  return std::string(head) + text;
}

LogbookFile::LogbookFile(const std::string& path) : out_(path, std::ios::out | std::ios::trunc) {
  if (!out_) throw std::runtime_error("logbook: cannot open '" + path + "' for writing");
}

void LogbookFile::write(double t, const std::string& category, const std::string& text) {
  if (!out_.is_open()) return;
  out_ << formatLogLine(t, category, text) << '\n';
  out_.flush();
}

}  // namespace hrov_fsm
