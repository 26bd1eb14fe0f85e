#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace drillkit::acquisition {

// One row of a log: its index and its values.
struct IndexedRow {
  double index = 0.0;  // time in s (any origin), or a depth
  std::vector<double> values;
};

// Rows at uneven times as a uniform series: linearly interpolated onto t_k = t_0 + k step,
// the step given or the mean of the first 200 rows' regular intervals (those within 1 % of
// their median); rows more than two steps
// apart leave a gap of NaN frames. Checks every row as it comes: time increasing, rows at
// most 3600 s apart, at most kMaxSamplesPerChannel samples. Errors name `path` and the place
// `place()` gives for the row last read.
class RowResampler {
 public:
  using NextRow = std::function<bool(IndexedRow&)>;
  RowResampler(NextRow next,
               std::optional<double> rate_hz,
               std::string path,
               std::function<std::string()> place);

  double step_s() const { return step_s_; }
  // Up to `frames` frames of `width` values each into `values`, their time from the first
  // row into `index`; spans without data are added to `gaps`. Returns the frames made.
  std::size_t Read(std::size_t frames,
                   std::size_t width,
                   std::vector<double>& values,
                   std::vector<double>& index,
                   std::vector<std::pair<double, double>>& gaps);

 private:
  bool Pull(IndexedRow& row);
  bool EnsureBracket();

  NextRow next_;
  std::string path_;
  std::function<std::string()> place_;
  double step_s_ = 0.0;
  double origin_ = 0.0;
  std::int64_t grid_ = 0;
  std::deque<IndexedRow> pending_;
  bool have_previous_ = false;
  double previous_s_ = 0.0;
};

}  // namespace drillkit::acquisition
