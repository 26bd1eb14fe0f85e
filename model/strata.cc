#include "model/strata.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"

namespace drillkit::model {
namespace {

constexpr int kMajorVersion = 1;
constexpr double kMetresPerFoot = 0.3048;

std::string Feet(double depth_ft) {
  std::ostringstream text;
  text << depth_ft << " ft";
  return text.str();
}

// The reason `layers` is not a valid column, or "" when it is. `index` gets the layer.
std::string ColumnProblem(const std::vector<Layer>& layers, std::size_t& index) {
  if (layers.empty()) {
    index = 0;
    return "expected at least one layer";
  }
  for (index = 0; index < layers.size(); ++index) {
    const Layer& layer = layers[index];
    if (layer.rock_id.empty()) return "expected a rock id";
    if (!(layer.bottom_ft > layer.top_ft)) {
      return "expected bottom_ft > top_ft, got top " + Feet(layer.top_ft) + " and bottom " +
             Feet(layer.bottom_ft);
    }
    if (index == 0) continue;
    const Layer& above = layers[index - 1];
    if (layer.top_ft < above.bottom_ft) {
      return layer.top_ft < above.top_ft
                 ? "layers out of order: top " + Feet(layer.top_ft) +
                       " lies above the previous layer's top " + Feet(above.top_ft)
                 : "overlaps the previous layer: top " + Feet(layer.top_ft) +
                       " is above its bottom " + Feet(above.bottom_ft);
    }
    if (layer.top_ft > above.bottom_ft) {
      return "gap above this layer: the previous layer ends at " + Feet(above.bottom_ft) +
             " and this one starts at " + Feet(layer.top_ft);
    }
  }
  return "";
}

}  // namespace

Strata::Strata(std::vector<Layer> layers, std::string description)
    : layers_(std::move(layers)), description_(std::move(description)) {
  std::size_t index = 0;
  const std::string problem = ColumnProblem(layers_, index);
  if (!problem.empty()) {
    throw Error("strata layer " + std::to_string(index) + ": " + problem);
  }
}

std::vector<std::string> Strata::RockIds() const {
  std::vector<std::string> rocks;
  for (const Layer& layer : layers_) {
    if (std::find(rocks.begin(), rocks.end(), layer.rock_id) == rocks.end()) {
      rocks.push_back(layer.rock_id);
    }
  }
  return rocks;
}

std::size_t Strata::LayerIndexAt(double depth_ft) const {
  const auto below =
      std::upper_bound(layers_.begin(), layers_.end(), depth_ft,
                       [](double depth, const Layer& layer) { return depth < layer.bottom_ft; });
  if (below == layers_.end()) return layers_.size() - 1;
  return static_cast<std::size_t>(below - layers_.begin());
}

Strata StrataFromJson(const nlohmann::json& document, const std::string& file) {
  return StrataFromJson(JsonNode(document, file));
}

Strata StrataFromJson(const JsonNode& root) {
  root.CheckSchema("strata", kMajorVersion);
  root.ExpectOnlyKeys({"schema", "description", "layers"});
  std::vector<Layer> layers;
  const JsonNode list = root.At("layers");
  list.ForEachElement([&](const JsonNode& node) {
    node.ExpectOnlyKeys(
        {"top_ft", "bottom_ft", "top_m", "bottom_m", "rock", "note", "confidence", "top_sd_ft"});
    Layer layer;
    if (const auto confidence = node.Find("confidence")) {
      layer.confidence = confidence->NumberIn(0.0, 1.0);
    }
    // Depths in ft or, as a layer's pair, in m. Blastholes are tens of feet deep; 1e5 ft is
    // deeper than any well drilled.
    const bool metres = node.Has("top_m") || node.Has("bottom_m");
    if (metres && (node.Has("top_ft") || node.Has("bottom_ft"))) {
      node.Fail("expected top_ft and bottom_ft or top_m and bottom_m, not both");
    }
    const double ft_per_unit = metres ? 1.0 / kMetresPerFoot : 1.0;
    const double limit = 1e5 / ft_per_unit;
    layer.top_ft = node.At(metres ? "top_m" : "top_ft").NumberIn(-limit, limit) * ft_per_unit;
    layer.bottom_ft =
        node.At(metres ? "bottom_m" : "bottom_ft").NumberIn(-limit, limit) * ft_per_unit;
    // A layer's top in one unit meets the bottom above in the other only to rounding
    // (3.048 m is 10.000000000000002 ft): within that, it is the same depth.
    if (!layers.empty() && std::abs(layer.top_ft - layers.back().bottom_ft) <=
                               1e-12 * std::max(1.0, std::abs(layer.top_ft))) {
      layer.top_ft = layers.back().bottom_ft;
    }
    if (const auto sd = node.Find("top_sd_ft")) layer.top_sd_ft = sd->NumberIn(0.0, 1e4);
    layer.rock_id = node.At("rock").String();
    if (layer.rock_id.empty()) node.At("rock").Fail("expected a rock id, got an empty string");
    layers.push_back(layer);
  });
  std::size_t index = 0;
  const std::string problem = ColumnProblem(layers, index);
  if (!problem.empty()) {
    list.Fail(problem, layers.empty() ? "" : "[" + std::to_string(index) + "]");
  }
  return Strata(std::move(layers), root.StringOr("description", ""));
}

Strata ReadStrataFile(const std::string& path) {
  return StrataFromJson(ReadJsonFile(path), path);
}

nlohmann::json StrataToJson(const Strata& strata) {
  nlohmann::json layers = nlohmann::json::array();
  for (const Layer& layer : strata.layers()) {
    nlohmann::json entry = {
        {"top_ft", layer.top_ft}, {"bottom_ft", layer.bottom_ft}, {"rock", layer.rock_id}};
    if (layer.top_sd_ft > 0.0) entry["top_sd_ft"] = layer.top_sd_ft;
    if (layer.confidence) entry["confidence"] = *layer.confidence;
    layers.push_back(entry);
  }
  nlohmann::json out = {{"schema", "drillkit.strata/" + std::to_string(kMajorVersion)}};
  if (!strata.description().empty()) out["description"] = strata.description();
  out["layers"] = layers;
  return out;
}

}  // namespace drillkit::model
