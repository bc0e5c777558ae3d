// Internal: readers of binary Gmsh .msh 4.1 and appended-data .vtu (raw or zlib), for
// `gearquad quality` on the binary files the writers produce (and on VTK's own).
#pragma once
#include "gearquad/mesh_readers.h"

#include <string>

namespace gearquad::detail {

/// A .msh file whose $MeshFormat says file-type 1 (binary, version 4.1).
Read_mesh read_msh_binary(const std::string& path);
/// A .vtu whose DataArrays are format="appended"; `text` is the whole file.
Read_mesh read_vtu_appended(const std::string& path, const std::string& text);

} // namespace gearquad::detail
