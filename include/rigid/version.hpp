#pragma once
/// @file
/// rigid's version. Semantic versioning (CHANGELOG.md): while the major version is 0, a new
/// minor version may change the API or behaviour, a new patch version only fixes; the CMake
/// package accepts the same major.minor (SameMinorVersion). Kept equal to project(VERSION) in
/// CMakeLists.txt by a test (`ctest -L package`).

/// The major version (0 until the API is declared stable).
#define RIGID_VERSION_MAJOR 0
/// The minor version: a change of it may break the API while the major version is 0.
#define RIGID_VERSION_MINOR 1
/// The patch version: fixes only.
#define RIGID_VERSION_PATCH 0
/// "MAJOR.MINOR.PATCH".
#define RIGID_VERSION_STRING "0.1.0"

namespace rigid {

/// The version as one number, MAJOR * 10000 + MINOR * 100 + PATCH, for comparisons.
inline constexpr int version_number = RIGID_VERSION_MAJOR * 10000 + RIGID_VERSION_MINOR * 100 + RIGID_VERSION_PATCH;

}  // namespace rigid
