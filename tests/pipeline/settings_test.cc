// Every settings struct's Validate(): its defaults pass, and a value out of range is named
// with what was expected, before any work is done with it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "acquisition/instrument.h"
#include "acquisition/recording.h"
#include "control/tune.h"
#include "core/error.h"
#include "filters/spectrum.h"
#include "identification/steps.h"
#include "pipeline/fitted_model.h"
#include "regression/analysis_series.h"
#include "regression/depth_intervals.h"
#include "regression/rock_fits.h"
#include "regression/segmentation.h"
#include "sim/run_summary.h"
#include "sim/synth.h"

namespace drillkit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Case {
  const char* name;
  std::function<void()> defaults;  // Validate() on the defaults
  std::function<void()> bad;       // Validate() with one field out of range
  const char* message;
};

template <typename Settings>
Case Make(const char* name, std::function<void(Settings&)> spoil, const char* message) {
  return {name, [] { Settings{}.Validate(); },
          [spoil] {
            Settings s;
            spoil(s);
            s.Validate();
          },
          message};
}

TEST(Settings, DefaultsPassAndABadValueIsNamed) {
  const Case cases[] = {
      Make<acquisition::DepthSettings>(
          "DepthSettings", [](auto& s) { s.rod_change_fraction = 1.5; },
          "depth setting rod_change_fraction: expected a number from 0 to 1, not 1.5"),
      Make<acquisition::HealthSettings>(
          "HealthSettings", [](auto& s) { s.spike_factor = 0.5; },
          "health setting spike_factor: expected a factor above 1"),
      Make<acquisition::ReaderOptions>(
          "ReaderOptions", [](auto& s) { s.depth.pickup_ft = -1.0; },
          "depth setting pickup_ft: expected a positive number, not -1"),
      Make<acquisition::ReaderOptions>(
          "ReaderOptions share", [](auto& s) { s.decoder_share = -2; },
          "reader setting decoder_share: expected kBalanced (-1) or a share of 0 or more"),
      Make<acquisition::InstrumentSettings>(
          "InstrumentSettings", [](auto& s) { s.adc_bits = 0; },
          "instrument setting adc_bits: expected 1 to 32 bits"),
      Make<filters::WelchSettings>(
          "WelchSettings", [](auto& s) { s.overlap = s.segment_length; },
          "Welch setting overlap: expected fewer samples than segment_length"),
      Make<regression::SeriesSettings>(
          "SeriesSettings", [](auto& s) { s.anti_alias_hz = 6.0; },
          "series setting anti_alias_hz: expected a cut-off below the analysis rate's Nyquist "
          "frequency"),
      Make<regression::SegmentationSettings>(
          "SegmentationSettings", [](auto& s) { s.max_state_s = 20.0; },
          "segmentation setting max_state_s: expected at least min_state_s"),
      Make<regression::DepthIntervalSettings>(
          "DepthIntervalSettings", [](auto& s) { s.interval_ft = 0.0; },
          "depth interval setting interval_ft: expected a positive number, not 0"),
      Make<regression::FitSettings>(
          "FitSettings", [](auto& s) { s.huber_k = kNaN; },
          "fit setting huber_k: expected a positive number, not nan"),
      Make<identification::StepSettings>(
          "StepSettings", [](auto& s) { s.max_window_s = 0.0; },
          "step setting max_window_s: expected a positive number, not 0"),
      Make<sim::SummarySettings>(
          "SummarySettings", [](auto& s) { s.decay_ratio = 1.2; },
          "summary setting decay_ratio: expected a ratio between 0 and 1"),
      Make<sim::SynthSettings>(
          "SynthSettings", [](auto& s) { s.head_speed_ft_per_s = 0.0; },
          "synth setting head_speed_ft_per_s: expected a positive number, not 0"),
      Make<control::CostWeights>(
          "CostWeights", [](auto& s) { s.stall = -1.0; },
          "cost weight setting stall: expected a number >= 0, not -1"),
      Make<control::TuneSettings>(
          "TuneSettings", [](auto& s) { s.kp_grid.clear(); },
          "tune setting kp_grid: expected one or more gains >= 0"),
      Make<pipeline::ModelBuildSettings>(
          "ModelBuildSettings", [](auto& s) { s.outlier_sigma = 0.0; },
          "model build setting outlier_sigma: expected a positive number, not 0"),
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_NO_THROW(c.defaults());
    try {
      c.bad();
      ADD_FAILURE() << "expected an Error";
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), c.message);
    }
  }
}

// The stages check before they work: a fit with an outlier rule of 0 sigmas throws at once.
TEST(Settings, TheStagesValidateTheirSettingsFirst) {
  regression::FitSettings settings;
  settings.outlier_sigma = 0.0;
  EXPECT_THROW(regression::FitSteadyState({}, settings), Error);
  regression::DepthIntervalSettings intervals;
  intervals.interval_ft = -1.0;
  EXPECT_THROW(regression::ObserveByDepth({}, model::Strata({{0.0, 1.0, "x"}}), intervals), Error);
}

}  // namespace
}  // namespace drillkit
