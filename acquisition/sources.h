#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "acquisition/channel_map.h"

namespace drillkit::acquisition {

struct SourceInfo {
  std::string path;
  std::string format;           // e.g. "FLAC, PCM 16 bit" or "CSV, ';' separated"
  double sample_rate_hz = 0.0;  // 0 for a depth-indexed log
  std::int64_t frames = -1;     // -1 while unknown (text files are read as they stream)
  int channels = 0;
  bool depth_indexed = false;
  // Text files: every column of the header but the index, in order, and their units from
  // a units row (or empty). `channels` counts only the columns read.
  std::vector<std::string> column_names;
  std::vector<std::string> column_units;
  // Text and LAS: the index column or curve and its unit as the file gives it.
  std::string index_name;
  std::string index_unit;
};

// Frames as a source read them: doubles, or a 16-bit sound file's counts as they are in the
// file (a quarter of the bytes, which the reader's decoder thread hands to the thread that
// calibrates them), each `value_per_count` times the double Read gives for it, exactly.
struct RawFrames {
  std::vector<double> values;        // frames x channels, where `counts` is empty
  std::vector<std::int16_t> counts;  // frames x channels, of a 16-bit sound file
  double value_per_count = 1.0;
  std::vector<double> index;  // the time or depth of each frame
};

// A recording as raw frames: volts (normalised samples times nothing yet) or counts from
// a sound file, or the numeric columns of a text export. Read in blocks, so memory does not
// depend on the recording's length.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual const SourceInfo& info() const = 0;
  // Reads up to `frames` frames: `values` gets frames x channels interleaved, `index` the
  // time (s from the start) or depth (ft) of each frame. Returns the frames read, 0 at the
  // end. Throws drillkit::InputError on corrupt or truncated data, naming the place.
  virtual std::size_t Read(std::size_t frames,
                           std::vector<double>& values,
                           std::vector<double>& index) = 0;
  // Read into `raw`: counts where the source holds 16-bit ones, else values.
  virtual std::size_t ReadRaw(std::size_t frames, RawFrames& raw) {
    raw.counts.clear();
    return Read(frames, raw.values, raw.index);
  }
  // Index spans with no data (text rows further apart than twice the nominal interval);
  // frames inside them hold NaN.
  const std::vector<std::pair<double, double>>& gaps() const { return gaps_; }
  // What the reader took in a way a user should know (a LAS file's excess curves, run-on
  // values), each said once, as it was met.
  const std::vector<std::string>& warnings() const { return warnings_; }
  // A LAS source opened with text as missing: per parsed column, the cells that held text
  // and the first of them.
  const std::vector<std::int64_t>& text_cells() const { return text_cells_; }
  const std::vector<std::string>& first_texts() const { return first_texts_; }

 protected:
  std::vector<std::pair<double, double>> gaps_;
  std::vector<std::string> warnings_;
  std::vector<std::int64_t> text_cells_;
  std::vector<std::string> first_texts_;
};

// Any file libsndfile opens (WAV, W64, RF64, FLAC, CAF, AIFF, ...), up to 64 channels.
// Samples are normalised to [-1, 1) unless `counts` (integer counts of the file's format).
std::unique_ptr<SampleSource> OpenSoundFile(const std::string& path, bool counts);

// A delimited text export laid out as `layout` says. Time-indexed rows at uneven times are
// resampled linearly onto a uniform grid at `rate_hz` (or, when absent, the median interval
// of the first 200 rows); rows more than two intervals apart leave a gap of NaN frames.
// Depth-indexed rows are returned as they are. Only `columns` are parsed, in that order (the
// others may hold text); each must be in the header.
std::unique_ptr<SampleSource> OpenTextExport(const std::string& path,
                                             const CsvLayout& layout,
                                             std::optional<double> rate_hz,
                                             const std::vector<std::string>& columns);

// A LAS 1.2, 2.0 or 3.0 well log (of 3.0, the log definition and data, delimited as its DLM
// says): wrapped or not, the ~W NULL value (and
// "-", "ERR") read as NaN (a NULL that is not a number is refused), the first curve the index
// (depth in a length unit, kept in ft, or time in s, ms or a time of day HHMMSS). Values run
// together and rows narrower or wider than ~C are read as lasio reads them, with a warning.
// Only `curves` (mnemonics, duplicates named "GR:1", "GR:2") are parsed; a text value in one
// is refused, or read as missing and counted when `text_as_missing`.
// Depth steps are returned as they are.
std::unique_ptr<SampleSource> OpenLas(const std::string& path,
                                      const std::vector<std::string>& curves,
                                      bool text_as_missing = false);

// The measurement-while-drilling result of a DIGGS 2.6 XML document: its time domain
// (ISO 8601 positions or intervals in seconds) and its properties, each named by its
// propertyName (a name given twice gets ":2") with its uom, a nullValue read as NaN.
// Resampled onto a uniform grid as a text export's rows are, or `as_recorded` (one frame per
// tuple, at its time from the first). Only `properties` are kept.
std::unique_ptr<SampleSource> OpenDiggs(const std::string& path,
                                        const std::vector<std::string>& properties,
                                        std::optional<double> rate_hz,
                                        bool as_recorded = false);

// Throws an InputError when `path` is a file larger than kMaxWholeFileBytes (the readers
// that hold a file whole, LAS and DIGGS, call it first).
void RequireAtMostWholeFileBytes(const std::string& path);

// By extension: .xml is a DIGGS document; .las is a LAS log; .csv, .txt, .tsv and .guh are text
// exports; anything else a sound file. A text export reads the columns `map` gives to quantities
// other than unused and voice.
std::unique_ptr<SampleSource> OpenRecording(const std::string& path, const ChannelMap& map);
bool IsTextExport(const std::string& path);
bool IsLas(const std::string& path);
bool IsDiggs(const std::string& path);

}  // namespace drillkit::acquisition
