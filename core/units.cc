#include "core/units.h"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <streambuf>
#include <vector>

#include "core/csv.h"

namespace drillkit {
namespace {

struct UnitSuffix {
  std::string_view drillkit;
  std::string_view si;
  double factor;
};

// Longest first, so that `_ft_per_hr` is not taken for `_hr` nor `_ft_lbf` for `_lbf`.
constexpr std::array<UnitSuffix, 7> kSuffixes = {{
    {"_ft_per_hr", "_m_per_hr", kMetresPerFoot},
    {"_in_per_rev", "_mm_per_rev", kMetresPerFoot / 12.0 * 1000.0},
    {"_ft_lbf", "_kn_m", kNewtonMetresPerFootPoundForce / 1000.0},
    {"_klbf", "_kn", kNewtonsPerPoundForce},
    {"_psi", "_kpa", kKilopascalsPerPsi},
    {"_ft", "_m", kMetresPerFoot},
    {"_in", "_mm", kMetresPerFoot / 12.0 * 1000.0},
}};

bool EndsWith(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

}  // namespace

std::optional<UnitSystem> UnitSystemFromName(std::string_view name) {
  if (name == "drillkit") return UnitSystem::kDrillkit;
  if (name == "si") return UnitSystem::kSi;
  return std::nullopt;
}

ConvertedColumn ColumnInSi(const std::string& name) {
  for (const UnitSuffix& s : kSuffixes) {
    if (EndsWith(name, s.drillkit)) {
      return {name.substr(0, name.size() - s.drillkit.size()) + std::string(s.si), s.factor};
    }
  }
  return {name, 1.0};
}

ConvertedColumn ColumnFromSi(const std::string& name) {
  const UnitSuffix* best = nullptr;
  for (const UnitSuffix& s : kSuffixes) {
    if (EndsWith(name, s.si) && (best == nullptr || s.si.size() > best->si.size())) best = &s;
  }
  if (best == nullptr) return {name, 1.0};
  return {name.substr(0, name.size() - best->si.size()) + std::string(best->drillkit),
          1.0 / best->factor};
}

namespace {

// Converts a CSV to SI as it is written, record by record, so that a long one is never held
// whole: the header's columns give the factors, and each complete record (a newline outside
// quotes ends one) goes out as soon as its buffer is drained.
class SiCsvBuffer final : public std::streambuf {
 public:
  explicit SiCsvBuffer(std::ostream& out) : out_(out) { setp(area_, area_ + sizeof area_); }
  // The rest, once the CSV is written: its last record may lack the newline.
  void Finish() {
    Drain();
    Convert(text_.size());
  }

 protected:
  int_type overflow(int_type c) override {
    Drain();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override {
    Drain();
    return 0;
  }

 private:
  void Drain() {
    const std::size_t from = text_.size();
    text_.append(pbase(), pptr());
    setp(area_, area_ + sizeof area_);
    for (std::size_t i = from; i < text_.size(); ++i) {
      if (text_[i] == '"') {
        quoted_ = !quoted_;
      } else if (text_[i] == '\n' && !quoted_) {
        complete_ = i + 1;
      }
    }
    Convert(complete_);
  }

  // The records in text_[0, end).
  void Convert(std::size_t end) {
    if (end == 0) return;
    std::istringstream records(text_.substr(0, end));
    text_.erase(0, end);
    complete_ = 0;
    CsvReader reader(records, "the CSV written");
    std::vector<std::string> fields;
    char number[32];
    while (reader.Next(fields)) {
      if (!header_done_) {
        for (std::string& field : fields) {
          const ConvertedColumn column = ColumnInSi(field);
          field = column.name;
          factors_.push_back(column.factor);
        }
        header_done_ = true;
        WriteCsvRecord(out_, fields);
        continue;
      }
      for (std::size_t i = 0; i < fields.size() && i < factors_.size(); ++i) {
        if (factors_[i] == 1.0 || fields[i].empty()) continue;
        char* end_of_number = nullptr;
        errno = 0;
        const double value = std::strtod(fields[i].c_str(), &end_of_number);
        if (end_of_number != fields[i].c_str() + fields[i].size() || errno != 0) continue;  // text
        std::snprintf(number, sizeof number, "%.10g", value * factors_[i]);
        fields[i] = number;
      }
      WriteCsvRecord(out_, fields);
    }
  }

  std::ostream& out_;
  char area_[1 << 16];
  std::string text_;          // drained, not yet converted
  std::size_t complete_ = 0;  // the end of text_'s last complete record
  bool quoted_ = false;
  bool header_done_ = false;
  std::vector<double> factors_;
};

}  // namespace

void WriteCsvIn(UnitSystem units,
                std::ostream& out,
                const std::function<void(std::ostream&)>& write) {
  if (units == UnitSystem::kDrillkit) {
    write(out);
    return;
  }
  SiCsvBuffer buffer(out);
  std::ostream csv(&buffer);
  write(csv);
  buffer.Finish();
}

}  // namespace drillkit
