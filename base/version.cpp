#include "base/version.hpp"

namespace fv {

const char* version() { return FV_VERSION; }

}  // namespace fv
