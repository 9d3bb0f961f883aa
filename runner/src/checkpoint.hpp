#pragma once
// Per-frame checkpoints of a run (docs/reliability.md, "Determinism, resume, failures, soak"):
// every detector's output on every evaluated frame, written in chunks of frames, each chunk
// atomically (checkpoint/frames_<first>.json), so a run stopped at any instant (SIGTERM, a
// crash, a power cut) can be resumed: `lidarbench run --resume --out DIR`.
//
// Only detector outputs are checkpointed: traffic, GNSS, ground truth and the evaluation
// records are re-simulated from t = 0 on resume (deterministic and cheap); the outputs of the
// detectors are what is expensive (the FCNN) and what carries wall-clock timings.
#include <cstdint>
#include <filesystem>
#include <lb/eval/metrics.hpp>
#include <map>
#include <string>
#include <vector>

namespace lb {

// Detector name -> its output on one frame.
using FrameDetections = std::map<std::string, eval::DetectorFrame>;

// The frames 0 .. frames.size()-1 of an earlier attempt (contiguous from 0).
struct RestoredCheckpoint {
  std::vector<FrameDetections> frames;
};

// Reads DIR/checkpoint/; frames after the first gap are dropped. Empty when none.
RestoredCheckpoint read_checkpoint(const std::filesystem::path& run_dir);

// Removes DIR/checkpoint/ (a fresh run, or a run that completed).
void clear_checkpoint(const std::filesystem::path& run_dir);

// Buffers frames and writes one chunk file per `chunk_frames` frames.
class CheckpointWriter {
 public:
  CheckpointWriter(const std::filesystem::path& run_dir, std::size_t chunk_frames);
  // Frames must arrive in index order; `index` below `first_new` is already on disk.
  void add(std::uint64_t index, const FrameDetections& frame);
  void flush();  // writes what is buffered (a partial chunk)

 private:
  std::filesystem::path dir_;
  std::size_t chunk_frames_;
  std::uint64_t first_ = 0;  // index of buffered_[0]
  std::vector<FrameDetections> buffered_;
};

// Exact JSON round trip of one detector's output on one frame (doubles are written with the
// shortest representation that reads back to the same value).
std::string detector_frame_json(const eval::DetectorFrame& d);
eval::DetectorFrame detector_frame_from_json(const std::string& text);

}  // namespace lb
