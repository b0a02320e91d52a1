// Distance from points to the closest obstacle surface of a world (static and moving obstacles
// at the points' times; the seabed does not count), with the simulator's own geometry
// (World::closestObstacleDistanceAt). Used by the scenario metrics (hrov_bringup
// metrics_avoidance.py) for the "minimum true distance" criterion.
//   world_distance --world FILE [--input points.csv] [--output out.csv]
// Input lines "t,north,east,depth" (NED, s and m; '#' comments and a header line starting with
// a letter are skipped); output lines "t,distance_m,obstacle". Exit 2 on bad arguments or input.
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "hrov_sim/world.h"

int main(int argc, char** argv) {
  std::string world_file, in_file, out_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--world" || a == "--input" || a == "--output") && i + 1 < argc) {
      (a == "--world" ? world_file : a == "--input" ? in_file : out_file) = argv[++i];
    } else if (a == "-h" || a == "--help") {
      std::cout << "usage: world_distance --world FILE [--input points.csv] [--output out.csv]\n"
                   "  input lines t,north,east,depth; output lines t,distance_m,obstacle\n";
      return 0;
    } else {
      std::cerr << "world_distance: unknown or incomplete argument '" << a << "'\n";
      return 2;
    }
  }
  if (world_file.empty()) {
    std::cerr << "world_distance: --world FILE is required\n";
    return 2;
  }
  hrov_sim::World world;
  try {
    world = hrov_sim::World::loadFile(world_file);
  } catch (const std::exception& e) {
    std::cerr << "world_distance: " << e.what() << "\n";
    return 2;
  }
  std::ifstream fin;
  if (!in_file.empty()) {
    fin.open(in_file);
    if (!fin) {
      std::cerr << "world_distance: cannot read " << in_file << "\n";
      return 2;
    }
  }
  std::istream& in = in_file.empty() ? std::cin : fin;
  std::ofstream fout;
  if (!out_file.empty()) {
    fout.open(out_file);
    if (!fout) {
      std::cerr << "world_distance: cannot write " << out_file << "\n";
      return 2;
    }
  }
  std::ostream& out = out_file.empty() ? std::cout : fout;
  out.precision(6);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0])))
      continue;
    std::stringstream ss(line);
    double v[4];
    char c[3];
    if (!(ss >> v[0] >> c[0] >> v[1] >> c[1] >> v[2] >> c[2] >> v[3]) || c[0] != ',' ||
        c[1] != ',' || c[2] != ',' || !std::isfinite(v[0]) || !std::isfinite(v[1]) ||
        !std::isfinite(v[2]) || !std::isfinite(v[3])) {
      std::cerr << "world_distance: line " << lineno
                << ": expected t,north,east,depth (finite numbers), got '" << line << "'\n";
      return 2;
    }
    std::string name;
    const double d =
        world.closestObstacleDistanceAt(Eigen::Vector3d(v[1], v[2], v[3]), v[0], &name);
    out << v[0] << ',' << d << ',' << name << '\n';
  }
  return 0;
}
