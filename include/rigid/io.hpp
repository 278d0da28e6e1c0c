#pragma once
/// @file
/// Mesh files and recordings (target rigid::io, needs tinyobjloader): OBJ and STL reading
/// (rigid::io::read_mesh) and recordings of a simulation for playback. glTF export,
/// rigid/io/gltf_writer.hpp, needs tinygltf as well and is included on its own (the target
/// defines RIGID_HAS_GLTF when rigid was built with it).

#include "rigid/io/mesh_reader.hpp"
#include "rigid/io/recording.hpp"
