#pragma once

#include <sndfile.h>

#include <span>
#include <string>

#include "core/output_set.h"

namespace drillkit::acquisition {

// Writes a multichannel recording with libsndfile, 16-bit PCM, the container chosen by the
// extension: .flac (at most 8 channels, FLAC's limit), .wav, .w64, .rf64, .caf. Frames go to
// the temporary of an OutputSet: the writer's own, which Close() commits, or the caller's,
// so the recording appears together with the caller's other outputs when it commits. A
// writer destroyed without Close() leaves nothing at `path`.
class RecordingWriter {
 public:
  // Throws drillkit::InputError for an unknown extension or too many channels for it.
  RecordingWriter(const std::string& path,
                  int channels,
                  double sample_rate_hz,
                  OutputSet* outputs = nullptr);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Interleaved normalised samples in [-1, 1), frames x channels.
  void Write(std::span<const double> interleaved);
  void Close();

 private:
  std::string path_;
  OutputSet own_;
  OutputSet* outputs_;
  int channels_;
  SNDFILE* file_ = nullptr;
};

}  // namespace drillkit::acquisition
