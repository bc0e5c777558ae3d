#include "gearquad/version.h"

namespace gearquad {

const char* version() { return GEARQUAD_VERSION; }

} // namespace gearquad
