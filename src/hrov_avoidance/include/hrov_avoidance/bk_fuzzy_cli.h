// The bk_fuzzy command-line tool, as a function so that tests can run it in-process.
#ifndef HROV_AVOIDANCE_BK_FUZZY_CLI_H
#define HROV_AVOIDANCE_BK_FUZZY_CLI_H

#include <ostream>

namespace hrov_avoidance {

// bk_fuzzy --safety x1,...,x9 --remoteness y1,...,y9 [--target-section N] [--json]
// Returns the process exit code: 0 success (also --help), 2 bad arguments (usage on err).
int runBkFuzzyCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_BK_FUZZY_CLI_H
