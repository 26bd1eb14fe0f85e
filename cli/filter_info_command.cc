#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/table.h"
#include "core/error.h"
#include "filters/fir.h"
#include "filters/iir.h"
#include "filters/response.h"

namespace drillkit::cli {
namespace {

struct FilterInfoOptions {
  std::string preset;
  std::string kind = "fir";
  int order = filters::kDepthFilterOrder;
  double cutoff_hz = filters::kDepthFilterCutoffHz;
  double rate_hz = 10.0;
  std::string window = "hamming";
  double kaiser_beta = 6.0;
};

void Print(const std::string& what,
           const filters::LowPassSummary& s,
           double rate_hz,
           std::ostream& out) {
  out << what << "\n"
      << "  sampled at   " << Significant(rate_hz) << " Hz (Nyquist " << Significant(0.5 * rate_hz)
      << " Hz)\n"
      << "  DC gain      " << Significant(s.dc_gain, 10) << "\n"
      << "  -3 dB at     " << Fixed(s.minus3db_hz, 4) << " Hz\n"
      << "  -6 dB at     " << Fixed(s.minus6db_hz, 4) << " Hz\n"
      << "  group delay  " << Fixed(s.group_delay_samples, 3) << " samples ("
      << Fixed(s.group_delay_samples / rate_hz, 4) << " s) at DC\n";
}

void RunFilterInfo(const FilterInfoOptions& o) {
  if (o.preset == "depth") {
    const auto taps =
        filters::FirLowPass(filters::kDepthFilterOrder, filters::kDepthFilterCutoffHz, 10.0);
    Print(
        "Depth filter of section 5.1: 32nd-order Hamming FIR, fir1(32, 0.1) reading (0.5 Hz at 10 "
        "Hz)",
        filters::Summarize(taps, 10.0), 10.0, std::cout);
    return;
  }
  if (o.preset == "anti-alias") {
    Print("Anti-alias filter of section 5.1: 2-pole Butterworth at 3.6 Hz, here at 1 kHz",
          filters::Summarize(filters::AntiAliasPreset(1000.0), 1000.0), 1000.0, std::cout);
    return;
  }
  if (o.preset == "dynamics") {
    Print(
        "Dynamics filter of section 6.2: 4-pole Butterworth at 50 Hz at 1 kHz, before decimating "
        "by 5",
        filters::Summarize(filters::DynamicsPreset(), 1000.0), 1000.0, std::cout);
    return;
  }
  try {
    if (o.kind == "butterworth") {
      Print("Butterworth low-pass, order " + std::to_string(o.order) + ", cutoff " +
                Significant(o.cutoff_hz) + " Hz",
            filters::Summarize(filters::ButterworthLowPass(o.order, o.cutoff_hz, o.rate_hz),
                               o.rate_hz),
            o.rate_hz, std::cout);
      return;
    }
    const filters::Window window = *filters::WindowFromName(o.window);
    const auto taps = filters::FirLowPass(o.order, o.cutoff_hz, o.rate_hz, window, o.kaiser_beta);
    Print("FIR low-pass by the window method (" + o.window + "), order " + std::to_string(o.order) +
              ", edge " + Significant(o.cutoff_hz) + " Hz",
          filters::Summarize(taps, o.rate_hz), o.rate_hz, std::cout);
  } catch (const InputError&) {
    throw;
  } catch (const Error& error) {
    throw InputError("filter-info", "options", error.what());
  }
}

}  // namespace

void AddFilterInfoCommand(CLI::App& app) {
  auto o = std::make_shared<FilterInfoOptions>();
  CLI::App* info = app.add_subcommand(
      "filter-info", "Report a filter's achieved -3 dB and -6 dB points and group delay");
  info->add_option("--preset", o->preset, "depth, anti-alias or dynamics (the thesis's filters)")
      ->check(CLI::IsMember({"depth", "anti-alias", "dynamics"}));
  info->add_option("--kind", o->kind, "fir or butterworth")
      ->check(CLI::IsMember({"fir", "butterworth"}));
  info->add_option("--order", o->order, "Filter order (FIR taps - 1)");
  info->add_option("--cutoff-hz", o->cutoff_hz, "Cutoff in Hz (FIR: the ideal edge)");
  info->add_option("--rate-hz", o->rate_hz, "Sample rate in Hz");
  info->add_option("--window", o->window,
                   "FIR window: hamming, hann, blackman, kaiser, rectangular")
      ->check(CLI::IsMember(filters::WindowNames()));
  info->add_option("--kaiser-beta", o->kaiser_beta, "Kaiser window beta");
  info->callback([o] { RunFilterInfo(*o); });
}

}  // namespace drillkit::cli
