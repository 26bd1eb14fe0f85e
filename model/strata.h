#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/json_reader.h"

namespace drillkit::model {

// The rock id of a layer recognised as a rock the model lacks (drillkit recognize): a believed
// column may hold it; a plant's may not.
inline constexpr const char* kUnknownRockId = "unknown";

// One rock layer, from top_ft (inclusive) down to bottom_ft (exclusive), depths below the
// collar in ft.
struct Layer {
  double top_ft = 0.0;
  double bottom_ft = 0.0;
  std::string rock_id;
  // The standard deviation of the interface at the top, in ft, where the column comes from
  // several holes (drillkit recognize over a bench's holes); 0 where not known.
  double top_sd_ft = 0.0;
  // How sure the column is of the layer's rock, in [0, 1], where recognition made it.
  std::optional<double> confidence = std::nullopt;
};

// A stratigraphic column: contiguous layers ordered by depth, no gaps, no overlaps.
class Strata {
 public:
  // Throws drillkit::Error when the layers are empty, unordered, overlapping or gapped, or a
  // layer is not thicker than zero.
  explicit Strata(std::vector<Layer> layers, std::string description = "");

  const std::vector<Layer>& layers() const { return layers_; }
  const std::string& description() const { return description_; }
  double top_ft() const { return layers_.front().top_ft; }
  double bottom_ft() const { return layers_.back().bottom_ft; }

  // Index of the layer holding `depth_ft`: the first layer above the top, the last below the
  // bottom (the bit is outside the column only when a caller lets it be).
  std::size_t LayerIndexAt(double depth_ft) const;
  const Layer& LayerAt(double depth_ft) const { return layers_[LayerIndexAt(depth_ft)]; }
  // Each rock of the column once, from the top down.
  std::vector<std::string> RockIds() const;

 private:
  std::vector<Layer> layers_;
  std::string description_;
};

// `drillkit.strata/1` (docs/formats.md). Errors name `file` and the JSON path.
Strata StrataFromJson(const nlohmann::json& document, const std::string& file);
// The same for a strata object inside another document (a scenario's inline strata).
Strata StrataFromJson(const JsonNode& node);
Strata ReadStrataFile(const std::string& path);
nlohmann::json StrataToJson(const Strata& strata);

}  // namespace drillkit::model
