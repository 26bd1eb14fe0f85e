#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "acquisition/recording.h"
#include "filters/fir.h"
#include "filters/iir.h"
#include "model/drill_model.h"
#include "regression/observation.h"

namespace drillkit::regression {

// The signal chain of section 5.1 that turns a recording into the 10 Hz analysis series.
struct SeriesSettings {
  // The recording's rate must be a whole multiple of it, or below it (down to 0.2 Hz): the
  // series is then at the recording's rate, the filter cut-offs scaled by the same ratio.
  double analysis_rate_hz = 10.0;
  int anti_alias_order = filters::kAntiAliasOrder;  // section 5.1's 2-pole filter at 3.6 Hz
  double anti_alias_hz = filters::kAntiAliasCutoffHz;
  int depth_fir_order = filters::kDepthFilterOrder;  // the fir1(32, 0.1) reading (docs/filters.md)
  double depth_fir_cutoff_hz = filters::kDepthFilterCutoffHz;
  // P_dist = P_rot - (offset + per_rpm N) (eq. 5.9); without it dist_psi is NaN.
  std::optional<model::RotationFriction> friction;
  double min_rpm_for_rn = 1.0;  // R/N is NaN below this speed (section 7.2.3's guard)
  // The other channels the rows keep, by what they measure; every one when unset. A stage
  // that needs only a few (validate: the set-points) keeps a long log's series smaller.
  std::optional<std::vector<acquisition::Quantity>> others;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// One 10 Hz row. NaN where a value is not known: R (and R/N) wherever the bit is off
// bottom within the depth FIR's reach (16 samples each side) and across rod changes.
struct SeriesRow {
  double time_s = 0.0;
  double depth_ft = 0.0;       // hole depth through the depth FIR, delay removed
  double hole_depth_ft = 0.0;  // hole depth at the instant, unfiltered (for depth intervals)
  double feed_psi = 0.0;
  double rpm = 0.0;
  double rot_psi = 0.0;
  double dist_psi = 0.0;
  double rate_ft_per_hr = 0.0;  // first-order difference of depth_ft, in ft/hr
  double rn_in_per_rev = 0.0;   // R / (5 N)
  bool on_bottom = false;
};

// What a series is, known before its first row.
struct SeriesLayout {
  double rate_hz = 10.0;
  acquisition::DepthSource depth_source = acquisition::DepthSource::kNone;
  // The achieved -3 dB points of the anti-alias filter and the depth FIR as designed.
  double anti_alias_minus3db_hz = 0.0;
  double depth_fir_minus3db_hz = 0.0;
  std::vector<std::string> other_names;                 // names of the other channels, in order
  std::vector<acquisition::Quantity> other_quantities;  // and what each measures; the
                                                        // vibration axes hold window RMS
  // The rows the log gives, from its length in frames (0 when not known): a consumer that
  // keeps them reserves this many.
  std::size_t expected_rows = 0;

  // The column of the other channels that holds `quantity`, or -1: channels are found by
  // what they measure, never by the name a channel map gave them.
  int OtherColumn(acquisition::Quantity quantity) const;
};

struct AnalysisSeries : SeriesLayout {
  std::vector<std::string> warnings;  // the reader's (RecordingReader::warnings), for the user
  std::vector<SeriesRow> rows;
  // The other mapped channels, anti-aliased and decimated, row after row in one array (a
  // long log's rows allocate nothing each): row m's column i is others[m * width + i], width
  // other_names.size().
  std::vector<double> others;

  // Row m's other channels, and one of them (NaN for column -1).
  std::span<const double> OthersOf(std::size_t m) const;
  double Other(std::size_t m, int column) const;
  // The first row at or after `time_s` (rows.size() when none), by bisection: the rows are
  // in time order.
  std::size_t FirstRowFrom(double time_s) const;
};

// Takes a series as it is made, some rows at a time, so that a stage need not hold a long
// log's series whole (derive writes its rows as they come).
class SeriesConsumer {
 public:
  virtual ~SeriesConsumer() = default;
  // Once, before any row.
  virtual void Begin(const SeriesLayout& layout) = 0;
  // The next rows, in time order, each final, and their other channels row after row
  // (layout.other_names.size() each).
  virtual void Take(std::span<const SeriesRow> rows, std::span<const double> others) = 0;
};

// A series row as an observation sample: the vibration axes' window RMS and the bailing
// air from the other channels where the series has them.
class SeriesSampler {
 public:
  explicit SeriesSampler(const SeriesLayout& layout);
  // A row and its other channels (layout.other_names.size() of them).
  ObservationSample Sample(const SeriesRow& row, std::span<const double> others) const;

 private:
  int axes_[3];
  int bailing_;
  int speed_setpoint_;
};

// Reads `reader` to the end: every channel through the anti-alias filter and decimated to
// the analysis rate (filters started in steady state at the first sample); hole depth
// through the delay-compensated depth FIR; R by first difference. Needs feed pressure,
// rotary speed and rotation pressure channels, and a depth source for R (the reader's:
// head position, bit or hole depth, penetration rate); throws drillkit::InputError naming
// the map when they are missing, and naming the recording when its rate is below 0.2 Hz or
// above the analysis rate and not a whole multiple of it.
// `also` is given each block as it is read, so that another stage (the dynamics series)
// makes its own from the same pass over the log.
using BlockObserver = std::function<void(const acquisition::Block&)>;
AnalysisSeries DeriveSeries(acquisition::RecordingReader& reader,
                            const std::string& map_path,
                            const SeriesSettings& settings = {},
                            const BlockObserver& also = {});

// The same, each row given to `consumer` once it is final, and none kept: a row is final once
// the depth FIR's look-ahead has come in and the reader's health can no longer find an
// invalid span over it (a flat run is found flat_min_s after it began), so a few seconds of
// rows are held (two minutes where a head position is among the other channels: its flat
// runs are judged over two minutes, for the rod changes). Returns the reader's warnings.
// Throws as DeriveSeries does, the depth's check once the log is read: the consumer has had
// rows by then, so a stage that writes them writes where an error leaves nothing
// (WriteFileAtomically).
std::vector<std::string> StreamSeries(acquisition::RecordingReader& reader,
                                      const std::string& map_path,
                                      const SeriesSettings& settings,
                                      SeriesConsumer& consumer,
                                      const BlockObserver& also = {});

// The same for a recording file: read through `map_path` (empty: the sidecar map beside it),
// the channels the series needs required, every channel's health watched so that the other
// channels are unknown (NaN) inside their invalid spans.
// The reader DeriveSeriesOfFile reads `recording_path` through: the channels the series needs
// required (InputError naming `map_file`), every channel's health watched.
std::unique_ptr<acquisition::RecordingReader> OpenSeriesReader(const std::string& recording_path,
                                                               const acquisition::ChannelMap& map,
                                                               const std::string& map_file);

AnalysisSeries DeriveSeriesOfFile(const std::string& recording_path,
                                  const std::string& map_path,
                                  const SeriesSettings& settings = {});

}  // namespace drillkit::regression
