// DIGGS 2.6 XML (diggsml.org), the interchange standard for geotechnical data: its
// measurement-while-drilling results, read as a SampleSource through pugixml.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <pugixml.hpp>
#include <sstream>

#include "acquisition/number_text.h"
#include "acquisition/row_resampler.h"
#include "acquisition/sources.h"
#include "acquisition/timestamp.h"
#include "core/error.h"
#include "core/suggest.h"

namespace drillkit::acquisition {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An element's name without its namespace prefix ("gml:name" -> "name").
std::string_view LocalName(const pugi::xml_node& node) {
  const std::string_view name = node.name();
  const std::size_t colon = name.find(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

pugi::xml_node FirstDescendant(const pugi::xml_node& from, std::string_view local) {
  return from.find_node([&](const pugi::xml_node& node) {
    return node.type() == pugi::node_element && LocalName(node) == local;
  });
}

pugi::xml_node Child(const pugi::xml_node& from, std::string_view local) {
  for (const pugi::xml_node& child : from.children()) {
    if (child.type() == pugi::node_element && LocalName(child) == local) return child;
  }
  return {};
}

std::string Text(const pugi::xml_node& node) {
  return std::string(TrimCell(node.child_value()));
}

std::vector<std::string> Words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  std::string word;
  while (in >> word) words.push_back(word);
  return words;
}

std::vector<std::string> Fields(const std::string& tuple, char separator) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = tuple.find(separator, start);
    fields.emplace_back(TrimCell(std::string_view(tuple).substr(start, end - start)));
    if (end == std::string::npos) return fields;
    start = end + 1;
  }
}

struct Property {
  std::string name;
  std::string unit;
  std::optional<double> null_value;
};

class DiggsSource final : public SampleSource {
 public:
  DiggsSource(const std::string& path,
              const std::vector<std::string>& wanted,
              std::optional<double> rate_hz,
              bool as_recorded)
      : as_recorded_(as_recorded) {
    info_.path = path;
    RequireAtMostWholeFileBytes(path);
    pugi::xml_document document;
    const pugi::xml_parse_result parsed = document.load_file(path.c_str());
    if (!parsed) {
      throw InputError(path, "byte " + std::to_string(parsed.offset),
                       std::string("expected an XML document: ") + parsed.description());
    }
    const pugi::xml_node root = document.document_element();
    if (LocalName(root) != "Diggs") {
      throw InputError(path, "<" + std::string(root.name()) + ">",
                       "expected a DIGGS document (root element Diggs)");
    }
    std::string version = "2.6";
    for (const pugi::xml_attribute& a : root.attributes()) {
      const std::string_view value = a.value();
      if (std::strcmp(a.name(), "xmlns") == 0 &&
          value.rfind("http://diggsml.org/schemas/", 0) == 0) {
        version = std::string(value.substr(std::strlen("http://diggsml.org/schemas/")));
      }
    }
    const pugi::xml_node result = FirstDescendant(root, "MWDResult");
    if (!result) {
      throw InputError(path, "<Diggs>",
                       "expected a measurement-while-drilling result (MWDResult) to read");
    }
    const std::vector<double> times = ReadTimes(result);
    ReadProperties(result);
    const pugi::xml_node values = FirstDescendant(result, "dataValues");
    if (!values) throw InputError(path, "<MWDResult>", "expected dataValues");
    ReadRows(values, times, wanted);
    info_.format = "DIGGS " + version + " XML, measurement while drilling, time-indexed";
    info_.channels = static_cast<int>(wanted_.size());
    info_.index_name = "time";
    info_.index_unit = "s";
    if (as_recorded_) return;
    resampler_.emplace(
        [this](IndexedRow& row) {
          if (next_row_ == rows_.size()) return false;
          row = std::move(rows_[next_row_++]);
          return true;
        },
        rate_hz, path, [this] { return "dataValues tuple " + std::to_string(next_row_); });
    info_.sample_rate_hz = 1.0 / resampler_->step_s();
  }

  const SourceInfo& info() const override { return info_; }

  std::size_t Read(std::size_t frames,
                   std::vector<double>& values,
                   std::vector<double>& index) override {
    if (resampler_) return resampler_->Read(frames, wanted_.size(), values, index, gaps_);
    values.clear();
    index.clear();
    for (; next_row_ < rows_.size() && index.size() < frames; ++next_row_) {
      index.push_back(rows_[next_row_].index - rows_.front().index);
      values.insert(values.end(), rows_[next_row_].values.begin(), rows_[next_row_].values.end());
    }
    return index.size();
  }

 private:
  // The times of the results: ISO 8601 positions or intervals in seconds from the start.
  std::vector<double> ReadTimes(const pugi::xml_node& result) {
    const pugi::xml_node domain = Child(result, "timeDomain");
    if (!domain) {
      throw InputError(info_.path, "<MWDResult>",
                       "expected a timeDomain (TimePositionList or TimeIntervalList)");
    }
    std::vector<double> times;
    if (const pugi::xml_node positions = FirstDescendant(domain, "timePositionList")) {
      for (const std::string& word : Words(positions.child_value())) {
        const auto at = ParseTimestamp(word);
        if (!at) {
          throw InputError(info_.path, "timePositionList entry " + std::to_string(times.size() + 1),
                           "expected an ISO 8601 time, got \"" + word + "\"");
        }
        times.push_back(*at);
      }
    } else if (const pugi::xml_node list = FirstDescendant(domain, "TimeIntervalList")) {
      const std::string unit = list.attribute("unit").as_string("second");
      const double seconds = unit == "second" || unit == "s"     ? 1.0
                             : unit == "minute" || unit == "min" ? 60.0
                             : unit == "hour" || unit == "h"     ? 3600.0
                                                                 : 0.0;
      if (seconds == 0.0) {
        throw InputError(info_.path, "TimeIntervalList unit",
                         "expected second, minute or hour, got \"" + unit + "\"");
      }
      for (const std::string& word : Words(Child(list, "timeIntervalList").child_value())) {
        const auto value = ParseDecimal(word, false);
        if (!value || !std::isfinite(*value)) {
          throw InputError(info_.path, "timeIntervalList entry " + std::to_string(times.size() + 1),
                           "expected a number, got \"" + word + "\"");
        }
        times.push_back(*value * seconds);
      }
    } else {
      throw InputError(info_.path, "<timeDomain>",
                       "expected a TimePositionList or a TimeIntervalList");
    }
    return times;
  }

  void ReadProperties(const pugi::xml_node& result) {
    const pugi::xml_node properties = FirstDescendant(result, "properties");
    if (!properties)
      throw InputError(info_.path, "<MWDResult>", "expected the result's properties");
    for (const pugi::xml_node& node : properties.children()) {
      if (node.type() != pugi::node_element || LocalName(node) != "Property") continue;
      Property property;
      property.name = AsUtf8(Text(Child(node, "propertyName")));
      const std::string place = "Property " + std::to_string(properties_.size() + 1);
      if (property.name.empty()) throw InputError(info_.path, place, "expected a propertyName");
      // A name given twice gets ":2", ":3" as LAS mnemonics do.
      int copies = 1;
      for (const Property& seen : properties_) copies += seen.name == property.name ? 1 : 0;
      if (copies > 1) property.name += ":" + std::to_string(copies);
      property.unit = AsUtf8(Text(Child(node, "uom")));
      if (const pugi::xml_node null = Child(node, "nullValue")) {
        property.null_value = ParseDecimal(Text(null), false);
        if (!property.null_value) {
          throw InputError(info_.path, place + " (" + property.name + ") nullValue",
                           "expected a number, got \"" + Text(null) + "\"");
        }
      }
      properties_.push_back(std::move(property));
    }
    if (properties_.empty()) throw InputError(info_.path, "<properties>", "expected a Property");
    for (const Property& property : properties_) {
      info_.column_names.push_back(property.name);
      info_.column_units.push_back(property.unit);
    }
  }

  void ReadRows(const pugi::xml_node& node,
                const std::vector<double>& times,
                const std::vector<std::string>& wanted) {
    for (const std::string& name : wanted) {
      const auto it = std::find(info_.column_names.begin(), info_.column_names.end(), name);
      if (it == info_.column_names.end()) {
        throw InputError(
            info_.path, "<properties>",
            "expected a property \"" + name + "\"" + DidYouMean(name, info_.column_names));
      }
      wanted_.push_back(static_cast<std::size_t>(it - info_.column_names.begin()));
    }
    const std::string cs = node.attribute("cs").as_string(",");
    const std::string decimal = node.attribute("decimal").as_string(".");
    if (cs.size() != 1 || (decimal != "." && decimal != ",") || cs == decimal) {
      throw InputError(info_.path, "dataValues",
                       "expected a one-character cs and a decimal of \".\" or \",\", got cs \"" +
                           cs + "\", decimal \"" + decimal + "\"");
    }
    const std::vector<std::string> tuples = Words(node.child_value());
    if (tuples.size() != times.size()) {
      throw InputError(info_.path, "dataValues",
                       "expected one tuple per time of the timeDomain (" +
                           std::to_string(times.size()) + "), got " +
                           std::to_string(tuples.size()));
    }
    for (std::size_t t = 0; t < tuples.size(); ++t) {
      const std::vector<std::string> fields = Fields(tuples[t], cs[0]);
      const std::string place = "dataValues tuple " + std::to_string(t + 1);
      if (fields.size() != properties_.size()) {
        throw InputError(info_.path, place,
                         "expected " + std::to_string(properties_.size()) +
                             " values, one per Property, got " + std::to_string(fields.size()));
      }
      IndexedRow row;
      row.index = times[t];
      for (const std::size_t c : wanted_) {
        auto value = ParseDecimal(fields[c], decimal == ",");
        if (IsMissingValue(fields[c])) value = kNaN;
        if (!value) {
          throw InputError(
              info_.path,
              place + ", value " + std::to_string(c + 1) + " (" + properties_[c].name + ")",
              "expected a number, got \"" + fields[c] + "\"");
        }
        const auto& null = properties_[c].null_value;
        row.values.push_back(null && *value == *null ? kNaN : *value);
      }
      rows_.push_back(std::move(row));
    }
  }

  SourceInfo info_;
  std::vector<Property> properties_;
  std::vector<std::size_t> wanted_;
  std::vector<IndexedRow> rows_;
  std::size_t next_row_ = 0;
  bool as_recorded_ = false;
  std::optional<RowResampler> resampler_;
};

}  // namespace

std::unique_ptr<SampleSource> OpenDiggs(const std::string& path,
                                        const std::vector<std::string>& properties,
                                        std::optional<double> rate_hz,
                                        bool as_recorded) {
  return std::make_unique<DiggsSource>(path, properties, rate_hz, as_recorded);
}

}  // namespace drillkit::acquisition
