#include <sndfile.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "acquisition/sources.h"
#include "core/error.h"

namespace drillkit::acquisition {
namespace {

std::string FormatName(int format) {
  SF_FORMAT_INFO major{};
  major.format = format & SF_FORMAT_TYPEMASK;
  sf_command(nullptr, SFC_GET_FORMAT_INFO, &major, sizeof(major));
  SF_FORMAT_INFO sub{};
  sub.format = format & SF_FORMAT_SUBMASK;
  sf_command(nullptr, SFC_GET_FORMAT_INFO, &sub, sizeof(sub));
  return std::string(major.name ? major.name : "unknown") + ", " +
         (sub.name ? sub.name : "unknown encoding");
}

class SoundFileSource final : public SampleSource {
 public:
  SoundFileSource(const std::string& path, bool counts) {
    info_.path = path;
    SF_INFO sf_info{};
    file_ = sf_open(path.c_str(), SFM_READ, &sf_info);
    if (file_ == nullptr) {
      const std::string reason = sf_strerror(nullptr);
      throw InputError(path, "",
                       std::filesystem::exists(path)
                           ? "expected a recording libsndfile reads (" + reason + ")"
                           : "cannot open the file for reading");
    }
    if (sf_info.channels < 1 || sf_info.channels > 64) {
      sf_close(file_);
      throw InputError(path, "header",
                       "expected 1 to 64 channels, got " + std::to_string(sf_info.channels));
    }
    // A container whose chunk sizes exceed the file was cut short: libsndfile reads what
    // is there and notes "data : N (should be M)" in its log.
    char log[8192] = {};
    sf_command(file_, SFC_GET_LOG_INFO, log, sizeof log);
    const std::string text(log);
    const auto should = text.find("(should be");
    if (should != std::string::npos) {
      const auto line_start = text.rfind('\n', should);
      const auto line_end = text.find('\n', should);
      const std::string line =
          text.substr(line_start == std::string::npos ? 0 : line_start + 1,
                      line_end - (line_start == std::string::npos ? 0 : line_start + 1));
      sf_close(file_);
      throw InputError(path, "header",
                       "the recording is truncated or corrupt: its header and "
                       "length disagree (libsndfile: " +
                           line + ")");
    }
    if (counts) sf_command(file_, SFC_SET_NORM_DOUBLE, nullptr, SF_FALSE);
    // libsndfile gives a 16-bit sample as a double by multiplying its count by 1 / 0x8000
    // when normalising, and by 1 when not (pcm.c, flac.c): a power of two, so the count
    // times it is that double exactly.
    sixteen_bit_ = (sf_info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_PCM_16;
    value_per_count_ = counts ? 1.0 : 1.0 / 0x8000;
    info_.format = FormatName(sf_info.format);
    info_.sample_rate_hz = sf_info.samplerate;
    info_.frames = sf_info.frames;
    info_.channels = sf_info.channels;
  }
  ~SoundFileSource() override { sf_close(file_); }
  SoundFileSource(const SoundFileSource&) = delete;
  SoundFileSource& operator=(const SoundFileSource&) = delete;

  const SourceInfo& info() const override { return info_; }

  std::size_t Read(std::size_t frames,
                   std::vector<double>& values,
                   std::vector<double>& index) override {
    return ReadAs(frames, values, index, sf_readf_double);
  }

  std::size_t ReadRaw(std::size_t frames, RawFrames& raw) override {
    if (!sixteen_bit_) return SampleSource::ReadRaw(frames, raw);
    raw.values.clear();
    raw.value_per_count = value_per_count_;
    return ReadAs(frames, raw.counts, raw.index, sf_readf_short);
  }

 private:
  // Up to `frames` frames into `samples` by `read` (sf_readf_double or sf_readf_short).
  template <typename Sample>
  std::size_t ReadAs(std::size_t frames,
                     std::vector<Sample>& samples,
                     std::vector<double>& index,
                     sf_count_t (*read)(SNDFILE*, Sample*, sf_count_t)) {
    // At most 2^31 - 1 frames a read, so that the index below is counted in 32-bit integers,
    // which vector lanes convert to doubles.
    const std::int64_t wanted = std::min<std::int64_t>(
        {static_cast<std::int64_t>(std::min<std::size_t>(frames, kMaxReadFrames)),
         info_.frames - position_});
    samples.resize(static_cast<std::size_t>(std::max<std::int64_t>(wanted, 0)) *
                   static_cast<std::size_t>(info_.channels));
    index.clear();
    if (wanted <= 0) return 0;
    const sf_count_t got = read(file_, samples.data(), wanted);
    if (got != wanted || sf_error(file_) != SF_ERR_NO_ERROR) {
      throw InputError(info_.path,
                       "sample " + std::to_string(position_ + std::max<sf_count_t>(got, 0)),
                       "the recording is truncated or corrupt: expected " +
                           std::to_string(info_.frames) + " frames (" + sf_strerror(file_) + ")");
    }
    index.resize(static_cast<std::size_t>(got));
    // Frame position_ + k's time: the sum of two whole numbers below 2^53 is exact, so each is
    // the quotient of the frame's number as a double.
    const double first = static_cast<double>(position_);
    const auto count = static_cast<std::int32_t>(got);
    for (std::int32_t k = 0; k < count; ++k) {
      index[static_cast<std::size_t>(k)] = (first + static_cast<double>(k)) / info_.sample_rate_hz;
    }
    position_ += got;
    return static_cast<std::size_t>(got);
  }

  static constexpr std::size_t kMaxReadFrames = std::numeric_limits<std::int32_t>::max();
  SNDFILE* file_ = nullptr;
  SourceInfo info_;
  std::int64_t position_ = 0;
  bool sixteen_bit_ = false;
  double value_per_count_ = 1.0;
};

}  // namespace

std::unique_ptr<SampleSource> OpenSoundFile(const std::string& path, bool counts) {
  return std::make_unique<SoundFileSource>(path, counts);
}

}  // namespace drillkit::acquisition
