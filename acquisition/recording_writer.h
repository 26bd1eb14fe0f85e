#pragma once

#include <sndfile.h>

#include <span>
#include <string>

namespace drillkit::acquisition {

// Writes a multichannel recording with libsndfile, 16-bit PCM, the container chosen by the
// extension: .flac (at most 8 channels, FLAC's limit), .wav, .w64, .rf64, .caf. Frames go to
// a temporary file in the same folder that Close() renames into place; a writer destroyed
// without Close() removes it, so nothing half-written is ever left at `path`.
class RecordingWriter {
 public:
  // Throws drillkit::InputError for an unknown extension or too many channels for it.
  RecordingWriter(const std::string& path, int channels, double sample_rate_hz);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Interleaved normalised samples in [-1, 1), frames x channels.
  void Write(std::span<const double> interleaved);
  void Close();

 private:
  std::string path_;
  std::string temporary_;
  int channels_;
  SNDFILE* file_ = nullptr;
};

}  // namespace drillkit::acquisition
