#include "dynstab/version.hpp"
#ifndef DYNSTAB_VERSION
#define DYNSTAB_VERSION "unknown"
#endif
namespace dynstab {
std::string_view version() { return DYNSTAB_VERSION; }
}  // namespace dynstab
