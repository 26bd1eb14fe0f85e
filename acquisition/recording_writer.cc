#include "acquisition/recording_writer.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"

namespace drillkit::acquisition {
namespace {

int FormatFor(const std::string& path, int channels) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".flac") {
    if (channels > 8) {
      throw InputError(path, "file name",
                       "FLAC holds at most 8 channels, this recording has " +
                           std::to_string(channels) + ": use .w64, .rf64, .caf or .wav");
    }
    return SF_FORMAT_FLAC | SF_FORMAT_PCM_16;
  }
  if (extension == ".wav") return SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  if (extension == ".w64") return SF_FORMAT_W64 | SF_FORMAT_PCM_16;
  if (extension == ".rf64") return SF_FORMAT_RF64 | SF_FORMAT_PCM_16;
  if (extension == ".caf") return SF_FORMAT_CAF | SF_FORMAT_PCM_16;
  throw InputError(path, "file name",
                   "expected a recording ending in .flac, .wav, .w64, .rf64 or .caf");
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path,
                                 int channels,
                                 double sample_rate_hz,
                                 OutputSet* outputs)
    : path_(path), outputs_(outputs != nullptr ? outputs : &own_), channels_(channels) {
  if (channels < 1 || channels > 64) throw InputError(path, "", "expected 1 to 64 channels");
  SF_INFO info{};
  info.channels = channels;
  info.samplerate = static_cast<int>(sample_rate_hz);
  info.format = FormatFor(path, channels);
  if (static_cast<double>(info.samplerate) != sample_rate_hz || info.samplerate <= 0) {
    throw InputError(path, "", "expected a whole, positive number of samples per second");
  }
  const std::string temporary = outputs_->Reserve(path);
  file_ = sf_open(temporary.c_str(), SFM_WRITE, &info);
  if (file_ == nullptr) {
    throw InputError(path, "",
                     std::string("cannot create the recording (") + sf_strerror(nullptr) + ")");
  }
  sf_command(file_, SFC_SET_CLIPPING, nullptr, SF_TRUE);
}

RecordingWriter::~RecordingWriter() {
  if (file_ != nullptr) sf_close(file_);
}

void RecordingWriter::Write(std::span<const double> interleaved) {
  const sf_count_t frames = static_cast<sf_count_t>(interleaved.size()) / channels_;
  if (sf_writef_double(file_, interleaved.data(), frames) != frames) {
    throw InputError(path_, "", std::string("writing failed (") + sf_strerror(file_) + ")");
  }
}

void RecordingWriter::Close() {
  const int status = sf_close(file_);
  file_ = nullptr;
  if (status != 0)
    throw InputError(path_, "", "finishing the recording failed (is the disk full?)");
  if (outputs_ == &own_) own_.Commit();
}

}  // namespace drillkit::acquisition
