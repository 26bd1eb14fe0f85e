#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/standard_io.h"
#include "filters/spectrum.h"
#include "pipeline/spectra.h"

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

void RunSpectrum(const SpectrumOptions& o) {
  std::vector<Band> bands;
  for (const std::string& text : o.bands) bands.push_back(ParseBand(text));
  pipeline::SpectrumRequest request{o.log,       o.map_path, o.channels,
                                    o.segment_s, o.overlap,  *filters::WindowFromName(o.window)};
  const pipeline::LogSpectra result = pipeline::Spectra(request);
  const double fs = result.sample_rate_hz;
  const filters::WelchSettings& settings = result.settings;
  const filters::Spectrum& first = result.channels.front().spectrum;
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
  for (const pipeline::ChannelSpectrum& channel : result.channels) {
    std::vector<std::string> row = {channel.name, channel.unit};
    for (const Band& b : bands)
      row.push_back(Significant(filters::BandRms(channel.spectrum, b.from_hz, b.to_hz), 4));
    table.AddRow(row);
  }
  table.Print(std::cout);
  if (o.output_path.empty()) return;
  WriteFileAtomically(o.output_path, [&](std::ostream& out) {
    out << "frequency_hz";
    for (const pipeline::ChannelSpectrum& channel : result.channels) {
      out << ',' << channel.name << "_psd_" << channel.unit << "2_per_hz";
    }
    out << '\n' << std::setprecision(10);
    for (std::size_t k = 0; k < first.frequency_hz.size(); ++k) {
      out << first.frequency_hz[k];
      for (const pipeline::ChannelSpectrum& c : result.channels)
        out << ',' << c.spectrum.density[k];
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
