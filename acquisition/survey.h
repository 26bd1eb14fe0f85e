#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/channel_map.h"
#include "acquisition/quantity.h"

namespace drillkit::acquisition {

// One column of a text log, curve of a LAS log or channel of a sound file, as found without a
// channel map, with a guess at what it measures.
struct ColumnSurvey {
  std::string name;            // the header cell, the LAS mnemonic, or "channel N"
  std::optional<int> channel;  // a sound file's channel index
  std::string unit;            // as the file writes it; empty when it gives none
  std::string unit_from;       // "units row", "header", "~C" or "sound file"; empty: none
  std::int64_t numbers = 0;    // cells that hold a number
  std::int64_t missing = 0;    // empty cells and null values
  std::int64_t text = 0;       // cells that hold anything else
  std::string first_text;      // the first of those, for the listing
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  // The guess, and what a drafted map gives it: the unit spelled as the map accepts it and a
  // linear calibration (a depth that runs negative downward gets gain -1).
  Quantity guess = Quantity::kUnused;
  std::string map_unit;
  double gain = 1.0;
  std::string why;  // why this guess, or why the column is left unused

  void Add(double value);
  double MissingShare() const;
};

struct FileSurvey {
  enum class Kind { kSound, kText, kLas, kDiggs };
  std::string path;
  Kind kind = Kind::kText;
  std::string format;
  CsvLayout layout;        // a text log's layout as found (the index fields included)
  bool has_index = false;  // false: a table whose rows are not a log (no time or depth)
  bool depth_indexed = false;
  std::string index_name;
  std::string index_unit;  // of first_index and last_index: "s" or a length unit
  std::int64_t rows = 0;
  double first_index = 0.0;  // s from the start of the log, or depth
  double last_index = 0.0;
  double median_step = 0.0;     // of the index, in its unit
  double sample_rate_hz = 0.0;  // a time log's (a sound file's own, a text log's 1 / step)
  std::optional<double> bit_diameter_in;  // from a bit-size column, when the log has one
  std::vector<ColumnSurvey> columns;      // every column but the index
  std::vector<std::string> notes;         // what the survey could not decide, said plainly
};

// Reads the whole file once, without a channel map: a sound file (any libsndfile format), a
// LAS log, or a delimited text log whose layout (delimiter, header, units row, [SECTION]
// markers, index column) is found from its first lines. Throws an InputError naming the
// file and the place when it cannot be read at all.
FileSurvey SurveyRecording(const std::string& path);

// A channel map drafted from a survey: every column (or channel) with its guessed quantity
// and a comment of why, the others unused with the reason. The map reads the file as it is;
// a user edits it rather than starting from nothing. Throws an InputError when the file has
// no index (a table, not a log).
ChannelMap DraftChannelMap(const FileSurvey& survey);

}  // namespace drillkit::acquisition
