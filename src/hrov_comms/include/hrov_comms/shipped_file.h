// Finding a file shipped in hrov_comms/config (the schema, the VQ codebook) from any binary
// of the package, in the devel space, the install space or the source tree.
#pragma once
#include <string>

namespace hrov_comms {

// Order: the environment variable env_var (an error if set but unreadable), then
// <exe dir>/../../share/hrov_comms/config/NAME (installed), <exe dir>/../config/NAME,
// the install share dir and the source dir compiled in. Throws std::runtime_error listing
// every place tried; the message suggests env_var or option.
std::string findShippedConfig(const std::string& name, const char* env_var, const char* option);

}  // namespace hrov_comms
