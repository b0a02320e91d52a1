// rosrun hrov_control check_mission FILE [...]: validates mission files; prints the sections
// or every error with its line number. Exit 0 when all files are valid, 1 otherwise.
#include <cstdio>
#include <iostream>

#include "hrov_control/mission.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: check_mission MISSION_FILE [...]\n";
    return 2;
  }
  int bad = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      const hrov_control::Mission m = hrov_control::loadMissionFile(argv[i]);
      double len = 0;
      for (const auto& s : m.sections) len += s.length();
      std::printf("%s: ok, %zu sections, %.1f m of path\n", argv[i], m.sections.size(), len);
    } catch (const hrov_control::MissionError& e) {
      std::cerr << argv[i] << ": " << e.what() << "\n";
      ++bad;
    }
  }
  return bad ? 1 : 0;
}
