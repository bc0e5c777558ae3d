// gearquad: the library's version (the CMake project version), as written into every JSON output.
#pragma once

namespace gearquad {

/// "MAJOR.MINOR.PATCH".
const char* version();

} // namespace gearquad
