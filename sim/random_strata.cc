#include "sim/random_strata.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/error.h"
#include "core/settings_check.h"

namespace drillkit::sim {
namespace {

// The operating point that ranks the model's rocks by hardness (the field tests' drilling).
constexpr double kRankFeedPsi = 1200.0;
constexpr double kRankRpm = 80.0;

model::Rock Varied(const model::Rock& rock, double sd_ln, std::mt19937_64& random) {
  std::normal_distribution<double> unit(0.0, 1.0);
  model::Rock out = rock;
  out.penetration_rate.K *= std::exp(sd_ln * unit(random));
  if (out.disturbance_pressure) out.disturbance_pressure->a *= std::exp(sd_ln * unit(random));
  if (out.warren) {
    const double scale = std::exp(sd_ln * unit(random));
    out.warren->K1 *= scale;
    out.warren->K2 *= scale;
  }
  return out;
}

model::Rock Foreign(const model::DrillModel& model) {
  const model::Rock* slowest = nullptr;
  double slowest_rate = std::numeric_limits<double>::infinity();
  for (const auto& [id, rock] : model.rocks) {
    const double rate = rock.penetration_rate.RateFtPerHr(kRankFeedPsi, kRankRpm);
    if (rate < slowest_rate) {
      slowest_rate = rate;
      slowest = &rock;
    }
  }
  model::Rock out = *slowest;
  out.display_name = "Foreign rock (not in the model)";
  out.penetration_rate.K *= 0.5;
  out.disturbance_pressure->a *= 1.3;
  out.warren.reset();
  return out;
}

}  // namespace

void RandomColumnSettings::Validate() const {
  SettingsCheck("random column")
      .That(min_layers >= 1, "min_layers", "at least 1")
      .That(max_layers >= min_layers && max_layers <= 1000, "max_layers",
            "at least min_layers and at most 1000")
      .Positive(min_thickness_ft, "min_thickness_ft")
      .That(max_thickness_ft >= min_thickness_ft && std::isfinite(max_thickness_ft),
            "max_thickness_ft", "at least min_thickness_ft")
      .NonNegative(top_ft, "top_ft")
      .Within(foreign_share, 0.0, 1.0, "foreign_share")
      .Within(layer_sd_ln, 0.0, 1.0, "layer_sd_ln");
}

RandomColumn DrawRandomColumn(const model::DrillModel& model,
                              const RandomColumnSettings& settings) {
  settings.Validate();
  if (model.rocks.size() < 2) {
    throw Error("a random column needs a model of at least two rocks, this one has " +
                std::to_string(model.rocks.size()));
  }
  std::vector<std::string> ids;
  for (const auto& [id, rock] : model.rocks) {
    if (!rock.disturbance_pressure) {
      throw Error("a random column needs every rock's P_dist law; rock " + id + " has none");
    }
    ids.push_back(id);
  }
  std::mt19937_64 random(settings.seed);
  std::uniform_int_distribution<int> layer_count(settings.min_layers, settings.max_layers);
  std::uniform_real_distribution<double> thickness(settings.min_thickness_ft,
                                                   settings.max_thickness_ft);
  std::bernoulli_distribution has_foreign(settings.foreign_share);
  const int layers = layer_count(random);
  int foreign_layer = -1;
  if (layers > 1 && has_foreign(random)) {
    foreign_layer = std::uniform_int_distribution<int>(1, layers - 1)(random);
  }
  const model::Rock foreign = Foreign(model);

  model::DrillModel plant_model = model;
  plant_model.rocks.clear();
  std::vector<model::Layer> truth;
  std::vector<model::Layer> plant;
  double top_ft = settings.top_ft;
  std::string previous;
  for (int l = 0; l < layers; ++l) {
    std::string rock_id;
    if (l == foreign_layer) {
      rock_id = kForeignRockId;
    } else {
      do {
        rock_id = ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(random)];
      } while (rock_id == previous);
    }
    const model::Rock& base = l == foreign_layer ? foreign : model.rocks.at(rock_id);
    const std::string plant_id = rock_id + "_l" + std::to_string(l);
    plant_model.rocks[plant_id] = Varied(base, settings.layer_sd_ln, random);
    const double bottom_ft = top_ft + thickness(random);
    truth.push_back({top_ft, bottom_ft, rock_id});
    plant.push_back({top_ft, bottom_ft, plant_id});
    top_ft = bottom_ft;
    previous = rock_id;
  }
  const std::string description = "SYNTHETIC random column, seed " + std::to_string(settings.seed) +
                                  ", " + std::to_string(layers) + " layers" +
                                  (foreign_layer >= 0 ? ", one of a rock the model lacks" : "");
  return {model::Strata(std::move(truth), description), std::move(plant_model),
          model::Strata(std::move(plant), description)};
}

model::Strata NeighbourColumn(const model::Strata& column, double sd_ft, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> shift(0.0, sd_ft);
  std::vector<model::Layer> layers = column.layers();
  for (std::size_t l = 1; l < layers.size(); ++l) {
    const double low = layers[l - 1].top_ft + 0.05, high = layers[l].bottom_ft - 0.05;
    layers[l].top_ft = std::clamp(layers[l].top_ft + shift(random), low, std::max(low, high));
    layers[l].top_sd_ft = sd_ft;
    layers[l - 1].bottom_ft = layers[l].top_ft;
  }
  return model::Strata(layers, column.description());
}

}  // namespace drillkit::sim
