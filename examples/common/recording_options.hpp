#pragma once
// The recording options every example takes, and the glTF file they write:
//   --gltf FILE.glb   animated glTF 2.0 binary of the run (rigid/io/gltf_writer.hpp)
//   --fps F           its frame rate (default 60; every state if the step is longer)
//   --csv FILE        time series (world examples: world_csv.hpp; spin keeps its own columns)
// A build without tinygltf still accepts --gltf, and says why it cannot write it.

#include <string>

#include <CLI/CLI.hpp>

#include "rigid/io/recording.hpp"

namespace rigid::examples {

struct RecordingOptions {
  std::string gltf, csv;
  double fps = 60.0;
};

// Adds --gltf and --fps; --csv too unless the example has its own (csv_help empty).
inline void add_recording_options(CLI::App& app, RecordingOptions& opt, const std::string& csv_help) {
  auto* gltf = app.add_option("--gltf", opt.gltf, "write the run as an animated glTF 2.0 binary (.glb)");
  app.add_option("--fps", opt.fps, "frame rate of the --gltf animation (default 60)")->check(CLI::PositiveNumber)->needs(gltf);
  if (!csv_help.empty()) app.add_option("--csv", opt.csv, csv_help);
}

// Fails before the run, not after it, if the file cannot be written (or this build has no
// glTF export). Nothing to do for an empty path.
void require_gltf_writable(const std::string& path);

// Writes the recording as a .glb (rigid/io/gltf_writer.hpp). Compiled once, in
// recording_options.cpp, so that tinygltf's header is not parsed by every example.
void write_gltf(const io::Recording& recording, const std::string& path);

}  // namespace rigid::examples
