#include "abcd/version.hpp"

namespace abcd {

const char* version() { return ABCD_VERSION_STRING; }

}  // namespace abcd
