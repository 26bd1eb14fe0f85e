#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/quantity.h"
#include "model/drill_model.h"

namespace drillkit::acquisition {

// From the recorded value (volts, or counts) to the channel's unit. One of:
//  - linear:  value = gain v + offset
//  - table:   value interpolated linearly in (volts[i], values[i]), volts strictly
//             increasing, held at the end values outside the table
//  - pulse:   a pick-up of `pulses_per_rev` teeth through a frequency-to-voltage converter
//             of `hz_per_volt` (section 4.2): rpm = 60 hz_per_volt v / pulses_per_rev
struct Calibration {
  enum class Kind { kLinear, kTable, kPulse };
  Kind kind = Kind::kLinear;
  double gain = 1.0;
  double offset = 0.0;
  std::vector<double> table_volts;
  std::vector<double> table_values;
  double hz_per_volt = 0.0;
  double pulses_per_rev = 0.0;

  double Apply(double volts) const;
  // The volts that give `value` (for writing recordings); linear and pulse invert exactly,
  // a table by interpolation (it must then be monotonic in value too).
  double Invert(double value) const;
};

// One recorded channel.
struct ChannelSpec {
  std::optional<int> index;           // channel index in a sound file, from 0
  std::optional<std::string> column;  // column name in a CSV export
  Quantity quantity = Quantity::kUnused;
  std::string name;  // as shown to users; defaults to the quantity's name
  std::string unit;  // the calibration's output unit
  Calibration calibration;
  std::optional<double> full_scale_volts;  // overrides the map's
  bool minus_retention = false;            // feed: W = P_a - retention pressure (eq. 4.5)
  std::string comment;  // why the channel is mapped so (a drafted map says); not read further
};

// Facts of the rig that turn channels into drilling quantities (sections 4.2, 4.5).
struct RigFacts {
  double rod_length_ft = 35.0;
  // Height of the bit above the collar with the head at the top of its travel and one rod
  // in the string: bit depth = head travel + (rods - 1) rod length - deck height.
  double deck_height_ft = 0.0;
  double bit_diameter_in = 12.25;
  double longest_insert_in = 0.5;
  double retention_pressure_psi = 200.0;  // eq. 4.5
  int initial_rods = 1;
  // How feed and rotation pressures become weight on bit and torque (eqs 4.9, 4.12): a
  // torque channel is read as rotation pressure through it, and a weight-on-bit model
  // fitted from the log carries it so that the simulator can run the model.
  std::optional<model::Hydraulics> hydraulics;
};

// How a CSV (or other delimited text) export is laid out.
struct CsvLayout {
  enum class Index {
    kSeconds,    // the index column holds seconds
    kTimestamp,  // ISO 8601 (or day-first) timestamps; time is counted from the first row
    kDepth,      // a depth-indexed log: rows kept as they are, not resampled
  };
  char delimiter = '\0';     // ',', ';' or '\t'; '\0': the most frequent of them in the header
  std::string header_after;  // the header is the line after this one (e.g. "[PARAMETER]")
  bool units_row = false;    // the line after the header holds units, not data
  std::string data_after;    // the data start after this line (e.g. "[DATA]")
  std::string data_until;    // and stop before this one (e.g. "[FOOTER]")
  std::string index_column = "time_s";
  Index index = Index::kSeconds;
  std::string index_unit = "s";  // for kDepth: a length unit; the index is kept in ft
};

// `drillkit.channels/1` (docs/formats.md): how to read one recording.
struct ChannelMap {
  std::string description;               // free text, kept as it is
  std::optional<double> sample_rate_hz;  // when given, must match the recording
  std::optional<int> channel_count;      // when given, must match the recording
  double full_scale_volts = 1.0;         // a normalised sample of 1.0 is this many volts
  bool samples_are_counts = false;       // read integer counts instead of normalised samples
  CsvLayout csv;
  RigFacts rig;
  std::vector<ChannelSpec> channels;

  // The channel of a quantity, or nullptr.
  const ChannelSpec* Find(Quantity quantity) const;
  // Throws drillkit::InputError naming `map_file` when `quantity` is missing, for `task`.
  const ChannelSpec& Require(Quantity quantity,
                             const std::string& task,
                             const std::string& map_file) const;
};

// Errors name `file` and the JSON path: unknown quantity, a channel with neither or both
// of index and column, duplicate indices or quantities, a table not strictly increasing.
ChannelMap ChannelMapFromJson(const nlohmann::json& document, const std::string& file);
ChannelMap ReadChannelMap(const std::string& path);
nlohmann::json ChannelMapToJson(const ChannelMap& map);
// The map as the text of a file, its members in the order a user reads them.
std::string ChannelMapText(const ChannelMap& map);
void WriteChannelMap(const std::string& path, const ChannelMap& map);

// The sidecar map of a recording: NAME.channels.json beside NAME.ext.
std::string SidecarMapPath(const std::string& recording_path);

// The channel map a recording is read with: `given`, or else its sidecar. Throws an
// InputError naming the recording when it does not exist ("no such file"), or when no map is
// given and none lies beside it (saying how to give one).
std::string ResolveChannelMap(const std::string& recording_path, const std::string& given);

}  // namespace drillkit::acquisition
