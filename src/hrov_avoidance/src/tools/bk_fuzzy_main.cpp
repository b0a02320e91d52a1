// rosrun hrov_avoidance bk_fuzzy --safety 4,4,4,2,1,2,4,4,2 --remoteness 1,2,3,4,3,2,1,1,1
#include <iostream>

#include "hrov_avoidance/bk_fuzzy_cli.h"

int main(int argc, char** argv) {
  return hrov_avoidance::runBkFuzzyCli(argc, argv, std::cout, std::cerr);
}
