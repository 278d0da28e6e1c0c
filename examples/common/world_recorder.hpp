#pragma once
// What the world examples record when asked (--gltf, --csv; recording_options.hpp): keyframes
// at the frame rate and a CSV row per step. Call after_step(world) after every step and
// finish(world) at the end. The time after_step spends is measured (seconds()), so a timed
// loop can leave it out; without --gltf and --csv it does nothing.

#include <chrono>
#include <optional>

#include "common/recording_options.hpp"
#include "common/world_csv.hpp"

namespace rigid::examples {

template <typename W>
class WorldRecorder {
 public:
  WorldRecorder(const RecordingOptions& opt, const W& world) : gltf_path_(opt.gltf) {
    require_gltf_writable(opt.gltf);
    if (!opt.gltf.empty()) {
      recording_.emplace(opt.fps);
      recording_->add_bodies(world);
      recording_->record(world);
    }
    if (!opt.csv.empty()) {
      csv_.emplace(opt.csv);
      csv_->start(world);
    }
  }

  void after_step(const W& world) {
    if (!recording_ && !csv_) return;
    const auto t0 = std::chrono::steady_clock::now();
    if (recording_) recording_->record(world);
    if (csv_) csv_->after_step(world);
    spent_ += std::chrono::steady_clock::now() - t0;
  }

  void finish(const W& world) {
    if (recording_) {
      recording_->record_final(world);
      write_gltf(*recording_, gltf_path_);
    }
    if (csv_) csv_->finish();
  }

  // Wall time spent in after_step so far.
  [[nodiscard]] double seconds() const { return std::chrono::duration<double>(spent_).count(); }

 private:
  std::string gltf_path_;
  std::optional<io::Recording> recording_;
  std::optional<WorldCsv> csv_;
  std::chrono::steady_clock::duration spent_{};
};

}  // namespace rigid::examples
