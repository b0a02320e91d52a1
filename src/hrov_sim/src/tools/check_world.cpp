// rosrun hrov_sim check_world FILE [...]: loads world files with the simulator's own loader
// (World::loadFile) and prints a summary or the WorldError (key, value, bound, line).
// Exit 0 when every file loads, 1 otherwise, 2 on usage. run_scenario calls it before it
// starts anything, so a bad --world is refused with the world's own error.
#include <cstdio>
#include <iostream>

#include "hrov_sim/world.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: check_world WORLD_FILE [...]\n";
    return 2;
  }
  int bad = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      const hrov_sim::World w = hrov_sim::World::loadFile(argv[i]);
      std::printf("%s: ok, world '%s', %zu obstacles, %zu moving, %zu targets\n", argv[i],
                  w.name.c_str(), w.obstacles.size(), w.moving_obstacles.size(), w.targets.size());
    } catch (const hrov_sim::WorldError& e) {
      std::cerr << e.what() << "\n";
      ++bad;
    }
  }
  return bad ? 1 : 0;
}
