#pragma once

#include <string>
#include <vector>

#include "filters/fir.h"
#include "filters/spectrum.h"

namespace drillkit::pipeline {

// What `drillkit spectrum` asks of a recording: Welch spectra of its channels (those named
// by their map names, or every vibration axis), segments of segment_s with `overlap` of
// them shared.
struct SpectrumRequest {
  std::string log;
  std::string map_path;  // empty: the sidecar
  std::vector<std::string> channels;
  double segment_s = 1.0;
  double overlap = 0.5;  // a fraction of the segment
  filters::Window window = filters::Window::kHann;
};

struct ChannelSpectrum {
  std::string name;
  std::string unit;
  filters::Spectrum spectrum;
};

struct LogSpectra {
  double sample_rate_hz = 0.0;
  filters::WelchSettings settings;  // as applied, in samples
  std::vector<ChannelSpectrum> channels;
};

// Reads the log once (health not watched: a spectrum needs the samples, not their
// judgement). Throws drillkit::InputError for a depth-indexed log, a channel name the map
// lacks, no vibration channel when none is named, or a segment longer than the recording
// (or than 2^24 samples); drillkit::NoResultError when no whole segment could be averaged.
LogSpectra Spectra(const SpectrumRequest& request);

}  // namespace drillkit::pipeline
