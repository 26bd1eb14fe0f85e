#include "control/ensemble.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <set>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "core/number_format.h"

namespace drillkit::control {
namespace {

// SplitMix64 (Steele, Lea and Flood 2014): fully specified, so a seed draws the same plants
// on every platform and standard library.
class DrawStream {
 public:
  explicit DrawStream(std::uint64_t state) : state_(state) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), from the top 53 bits.
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double In(const Range& r) { return r.low + (r.high - r.low) * Unit(); }
  double LogIn(const Range& r) {
    return std::exp(std::log(r.low) + (std::log(r.high) - std::log(r.low)) * Unit());
  }

 private:
  std::uint64_t state_;
};

// The stream of draw `index` of `set`: the seed, the set and the index mixed through the
// generator itself, so neighbouring seeds and indices give unrelated plants.
DrawStream StreamOf(std::uint64_t seed, DrawSet set, std::size_t index) {
  DrawStream mix(seed);
  DrawStream by_set(mix.Next() ^ static_cast<std::uint64_t>(set));
  return DrawStream(by_set.Next() ^ (0xD1B54A32D192ED03ull * (index + 1)));
}

std::optional<double> Number(std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// LOW:HIGH, or with `symmetric` one number S for [centre - S, centre + S].
std::optional<Range> RangeText(std::string_view text, std::optional<double> centre) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    const std::optional<double> s = Number(text);
    if (!s || !centre || *s < 0.0) return std::nullopt;
    return Range{*centre - *s, *centre + *s};
  }
  const std::optional<double> low = Number(text.substr(0, colon));
  const std::optional<double> high = Number(text.substr(colon + 1));
  if (!low || !high || *low > *high) return std::nullopt;
  return Range{*low, *high};
}

void RequireWithin(const Range& r,
                   double lowest,
                   bool open_below,
                   const std::string& source,
                   const std::string& key,
                   const std::string& expected) {
  const bool above = open_below ? r.low > lowest : r.low >= lowest;
  if (!above || !(r.low <= r.high) || !std::isfinite(r.high)) {
    throw InputError(source, key, expected);
  }
}

std::string Signed(double value, int decimals) {
  return (value >= 0.0 ? "+" : "") + Fixed(value, decimals);
}

// The keys of a --perturb specification: what each reads (a symmetric S about `centre`, or
// LOW:HIGH) and where it goes.
struct KeyRange {
  const char* key;
  std::optional<double> centre;  // a single number S reads as [centre - S, centre + S]
  const char* expected;
  void (*assign)(PerturbRanges&, const Range&);
};
constexpr KeyRange kKeys[] = {
    {"K", std::nullopt, "expected factors LOW:HIGH",
     [](PerturbRanges& p, const Range& r) { p.k_factor = r; }},
    {"x", 0.0, "expected a shift S or LOW:HIGH",
     [](PerturbRanges& p, const Range& r) { p.x_shift = r; }},
    {"y", 0.0, "expected a shift S or LOW:HIGH",
     [](PerturbRanges& p, const Range& r) { p.y_shift = r; }},
    {"feed_delay_s", std::nullopt, "expected delays LOW:HIGH in s",
     [](PerturbRanges& p, const Range& r) { p.feed_delay_s = r; }},
    {"feed_tau_s", std::nullopt, "expected time constants LOW:HIGH in s",
     [](PerturbRanges& p, const Range& r) { p.feed_tau_s = r; }},
    {"rotary_wn", 1.0, "expected a fraction F or factors LOW:HIGH",
     [](PerturbRanges& p, const Range& r) { p.rotary_wn_factor = r; }},
    {"rotary_delay_s", std::nullopt, "expected delays LOW:HIGH in s",
     [](PerturbRanges& p, const Range& r) { p.rotary_delay_s = r; }},
    {"rpm", std::nullopt, "expected speeds LOW:HIGH in rev/min",
     [](PerturbRanges& p, const Range& r) { p.rpm = r; }},
};

}  // namespace

void PerturbRanges::Validate(const std::string& source) const {
  RequireWithin(k_factor, 0.0, true, source, "K", "expected factors LOW:HIGH with 0 < LOW <= HIGH");
  RequireWithin(x_shift, -1e300, false, source, "x", "expected shifts LOW:HIGH with LOW <= HIGH");
  RequireWithin(y_shift, -1e300, false, source, "y", "expected shifts LOW:HIGH with LOW <= HIGH");
  RequireWithin(feed_delay_s, 0.0, false, source, "feed_delay_s",
                "expected delays LOW:HIGH in s with 0 <= LOW <= HIGH");
  RequireWithin(feed_tau_s, 0.0, true, source, "feed_tau_s",
                "expected time constants LOW:HIGH in s with 0 < LOW <= HIGH");
  RequireWithin(rotary_wn_factor, 0.0, true, source, "rotary_wn",
                "expected a fraction F < 1 or factors LOW:HIGH with 0 < LOW <= HIGH");
  if (rotary_delay_s) {
    RequireWithin(*rotary_delay_s, 0.0, false, source, "rotary_delay_s",
                  "expected delays LOW:HIGH in s with 0 <= LOW <= HIGH");
  }
  if (rpm) {
    RequireWithin(*rpm, 0.0, false, source, "rpm",
                  "expected speeds LOW:HIGH in rev/min with 0 <= LOW <= HIGH");
  }
}

PerturbRanges ParsePerturbRanges(const std::string& spec, const std::string& source) {
  PerturbRanges ranges;
  if (spec == "default") return ranges;
  std::set<std::string> seen;
  std::istringstream entries(spec);
  std::string entry;
  while (std::getline(entries, entry, ',')) {
    const std::size_t equals = entry.find('=');
    const std::string key = entry.substr(0, equals);
    if (equals == std::string::npos) {
      throw InputError(source, "'" + entry + "'", "expected KEY=VALUE");
    }
    if (!seen.insert(key).second) throw InputError(source, key, "expected each key once");
    const std::string_view value = std::string_view(entry).substr(equals + 1);
    const auto entry_of = [&](const KeyRange& k) { return k.key == key; };
    const auto found = std::find_if(std::begin(kKeys), std::end(kKeys), entry_of);
    if (found == std::end(kKeys)) {
      std::string keys;
      for (const KeyRange& k : kKeys) keys += (keys.empty() ? "" : ", ") + std::string(k.key);
      throw InputError(source, "'" + key + "'", "expected one of " + keys);
    }
    const std::optional<Range> r = RangeText(value, found->centre);
    if (!r)
      throw InputError(source, key,
                       std::string(found->expected) + ", got '" + std::string(value) + "'");
    found->assign(ranges, *r);
  }
  if (seen.empty()) throw InputError(source, "the specification", "expected KEY=VALUE entries");
  ranges.Validate(source);
  return ranges;
}

std::vector<TuneCase> DrawEnsemble(const model::DrillModel& model,
                                   const std::vector<sim::Scenario>& scenarios,
                                   const PerturbRanges& ranges,
                                   std::uint64_t seed,
                                   DrawSet set,
                                   std::size_t count) {
  if (scenarios.empty()) throw Error("an ensemble needs at least one scenario");
  std::vector<TuneCase> cases;
  cases.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    DrawStream draw = StreamOf(seed, set, i);
    TuneCase c{scenarios[i % scenarios.size()], model, ""};
    std::ostringstream description;
    // Every rock is drawn, in the model's order, whether the scenario drills it or not, so a
    // plant does not depend on which scenario it is paired with.
    for (auto& [rock_id, rock] : c.plant.rocks) {
      model::PenetrationRateLaw& law = rock.penetration_rate;
      const double k_factor = draw.LogIn(ranges.k_factor);
      const double x_shift = draw.In(ranges.x_shift);
      const double y_shift = draw.In(ranges.y_shift);
      law.K *= k_factor;
      law.x += x_shift;
      law.y += y_shift;
      bool drilled = false;
      for (const model::Layer& layer : c.scenario.strata.layers()) {
        drilled = drilled || layer.rock_id == rock_id;
      }
      if (drilled) {
        description << rock_id << " K x" << Fixed(k_factor, 2) << " x " << Signed(x_shift, 3)
                    << " y " << Signed(y_shift, 3) << "; ";
      }
    }
    c.plant.feed_actuator.delay_s = draw.In(ranges.feed_delay_s);
    c.plant.feed_actuator.tau_s = draw.In(ranges.feed_tau_s);
    c.plant.rotary_actuator.wn_rad_per_s *= draw.In(ranges.rotary_wn_factor);
    if (ranges.rotary_delay_s) c.plant.rotary_actuator.delay_s = draw.In(*ranges.rotary_delay_s);
    description << "feed delay " << Fixed(c.plant.feed_actuator.delay_s, 3) << " s, tau "
                << Fixed(c.plant.feed_actuator.tau_s, 3) << " s; rotary wn "
                << Fixed(c.plant.rotary_actuator.wn_rad_per_s, 2) << " rad/s, delay "
                << Fixed(c.plant.rotary_actuator.delay_s, 3) << " s";
    const std::string base = c.scenario.name;
    if (ranges.rpm) {
      const double rpm = std::round(draw.In(*ranges.rpm));
      c.scenario.schedule = sim::OperatorSchedule(rpm);
    }
    const std::string prefix = set == DrawSet::kTuning ? "tune-" : "report-";
    c.scenario.name = prefix + std::to_string(i) + ": " + base + " at " +
                      Fixed(c.scenario.schedule.initial_rpm(), 0) + " rev/min";
    c.description = description.str();
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace drillkit::control
