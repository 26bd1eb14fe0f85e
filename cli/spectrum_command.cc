#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "acquisition/recording.h"
#include "cli/commands.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/standard_io.h"
#include "filters/spectrum.h"

namespace drillkit::cli {
namespace {

struct SpectrumOptions {
  std::string log;
  std::string map_path;
  std::vector<std::string> channels;
  double segment_s = 1.0;
  double overlap = 0.5;
  std::string window = "hann";
  std::vector<std::string> bands;
  std::string output_path;
};

struct Band {
  double from_hz, to_hz;
};

// "LO:HI" in Hz.
Band ParseBand(const std::string& text) {
  const auto colon = text.find(':');
  try {
    if (colon != std::string::npos) {
      std::size_t used_low = 0, used_high = 0;
      const double low = std::stod(text.substr(0, colon), &used_low);
      const double high = std::stod(text.substr(colon + 1), &used_high);
      if (used_low == colon && used_high == text.size() - colon - 1 && low >= 0.0 && high > low)
        return {low, high};
    }
  } catch (const std::exception&) {
  }
  throw InputError("--band", text, "expected LO:HI in Hz with 0 <= LO < HI");
}

bool IsVibration(acquisition::Quantity q) {
  using acquisition::Quantity;
  return q == Quantity::kVibrationAxial || q == Quantity::kVibrationTransverse ||
         q == Quantity::kVibrationLongitudinal;
}

void RunSpectrum(const SpectrumOptions& o) {
  std::vector<Band> bands;
  for (const std::string& text : o.bands) bands.push_back(ParseBand(text));
  const std::string map_path = acquisition::ResolveChannelMap(o.log, o.map_path);
  acquisition::ReaderOptions reader_options;
  reader_options.watch_health = false;  // a spectrum needs the samples, not their judgement
  acquisition::RecordingReader reader(o.log, acquisition::ReadChannelMap(map_path), map_path, {},
                                      "a spectrum", reader_options);
  const double fs = reader.info().sample_rate_hz;
  if (reader.info().depth_indexed) {
    throw InputError(o.log, "index", "expected a time-indexed recording for a spectrum");
  }
  // The channels: those named, or every vibration axis the map has.
  std::vector<std::size_t> picked;
  for (std::size_t c = 0; c < reader.channels().size(); ++c) {
    const auto& channel = reader.channels()[c];
    const bool named =
        std::find(o.channels.begin(), o.channels.end(), channel.name) != o.channels.end();
    if (o.channels.empty() ? IsVibration(channel.quantity) : named) picked.push_back(c);
  }
  for (const std::string& name : o.channels) {
    bool found = false;
    for (const auto& channel : reader.channels()) found = found || channel.name == name;
    if (!found) throw InputError(map_path, "channels", "expected a channel named " + name);
  }
  if (picked.empty()) {
    throw InputError(map_path, "channels",
                     "expected a vibration channel, or name the channels with --channel");
  }
  // A segment longer than the recording (or than 2^24 samples, a 128 MB FFT) leaves no whole
  // segment to average.
  const std::int64_t frames = reader.info().frames;
  if (!(o.segment_s * fs <= 16777216.0) ||
      (frames > 0 && o.segment_s * fs > static_cast<double>(frames))) {
    throw InputError("--segment-s", std::to_string(o.segment_s),
                     "expected a segment of at most the recording's length and 2^24 samples");
  }
  filters::WelchSettings settings;
  settings.segment_length = static_cast<std::size_t>(std::llround(o.segment_s * fs));
  settings.overlap = static_cast<std::size_t>(
      std::llround(o.overlap * static_cast<double>(settings.segment_length)));
  settings.window = *filters::WindowFromName(o.window);
  std::vector<filters::WelchEstimator> estimators;
  try {
    for (std::size_t i = 0; i < picked.size(); ++i) estimators.emplace_back(fs, settings);
  } catch (const Error& e) {
    throw InputError("--segment-s", std::to_string(o.segment_s),
                     std::string("expected ") + e.what());
  }
  acquisition::Block block;
  while (reader.Next(block)) {
    for (std::size_t i = 0; i < picked.size(); ++i) estimators[i].Add(block.channels[picked[i]]);
  }
  std::vector<filters::Spectrum> spectra;
  for (const auto& e : estimators) {
    try {
      spectra.push_back(e.Result());
    } catch (const Error& error) {
      throw NoResultError(o.log + ": " + error.what());
    }
  }
  const filters::Spectrum& first = spectra.front();
  std::cout << o.log << ": Welch PSD, " << settings.segment_length << "-sample " << o.window
            << " segments (" << Significant(first.resolution_hz) << " Hz bins), "
            << settings.overlap << " overlap, " << first.segments << " segments averaged";
  if (first.skipped) std::cout << ", " << first.skipped << " left out for a NaN";
  std::cout << "\n";
  if (bands.empty()) bands.push_back({0.0, 0.5 * fs});
  std::vector<std::string> header = {"channel", "unit"};
  for (const Band& b : bands)
    header.push_back(Significant(b.from_hz) + "-" + Significant(b.to_hz) + " Hz RMS");
  TextTable table(header);
  for (std::size_t i = 0; i < picked.size(); ++i) {
    const auto& channel = reader.channels()[picked[i]];
    std::vector<std::string> row = {channel.name, channel.unit};
    for (const Band& b : bands)
      row.push_back(Significant(filters::BandRms(spectra[i], b.from_hz, b.to_hz), 4));
    table.AddRow(row);
  }
  table.Print(std::cout);
  if (o.output_path.empty()) return;
  WriteFileAtomically(o.output_path, [&](std::ostream& out) {
    out << "frequency_hz";
    for (const std::size_t c : picked) {
      const auto& channel = reader.channels()[c];
      out << ',' << channel.name << "_psd_" << channel.unit << "2_per_hz";
    }
    out << '\n' << std::setprecision(10);
    for (std::size_t k = 0; k < first.frequency_hz.size(); ++k) {
      out << first.frequency_hz[k];
      for (const auto& s : spectra) out << ',' << s.density[k];
      out << '\n';
    }
  });
  std::cout << "Wrote " << DisplayPath(o.output_path) << "\n";
}

}  // namespace

void AddSpectrumCommand(CLI::App& app) {
  auto o = std::make_shared<SpectrumOptions>();
  CLI::App* spectrum = app.add_subcommand(
      "spectrum", "Welch power spectral density and band RMS of a recording's channels");
  spectrum->add_option("LOG", o->log, "Recording")->required();
  spectrum->add_option("--channels", o->map_path, "Channel map; default the sidecar");
  spectrum->add_option("--channel", o->channels,
                       "Channel by its map name (repeatable); default every vibration axis");
  spectrum->add_option("--segment-s", o->segment_s, "Segment length in seconds")
      ->capture_default_str()
      ->check(Positive());
  spectrum->add_option("--overlap", o->overlap, "Overlap as a fraction of the segment")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.95));
  spectrum->add_option("--window", o->window, "Segment window")
      ->capture_default_str()
      ->check(CLI::IsMember(filters::WindowNames()));
  spectrum->add_option("--band", o->bands, "LO:HI in Hz for a band RMS (repeatable)");
  spectrum->add_option("-o,--output", o->output_path, "PSD CSV to write");
  spectrum->callback([o] { RunSpectrum(*o); });
}

}  // namespace drillkit::cli
