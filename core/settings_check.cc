#include "core/settings_check.h"

#include <cmath>

#include "core/error.h"
#include "core/number_format.h"

namespace drillkit {
namespace {

[[noreturn]] void Fail(const std::string& what,
                       const char* field,
                       const std::string& expected,
                       double value) {
  throw Error(what + " setting " + field + ": expected " + expected + ", not " +
              Significant(value));
}

}  // namespace

const SettingsCheck& SettingsCheck::Positive(double value, const char* field) const {
  if (!(std::isfinite(value) && value > 0.0)) Fail(what_, field, "a positive number", value);
  return *this;
}

const SettingsCheck& SettingsCheck::NonNegative(double value, const char* field) const {
  if (!(std::isfinite(value) && value >= 0.0)) Fail(what_, field, "a number >= 0", value);
  return *this;
}

const SettingsCheck& SettingsCheck::Within(double value,
                                           double low,
                                           double high,
                                           const char* field) const {
  if (!(std::isfinite(value) && value >= low && value <= high)) {
    Fail(what_, field, "a number from " + Significant(low) + " to " + Significant(high), value);
  }
  return *this;
}

const SettingsCheck& SettingsCheck::That(bool ok,
                                         const char* field,
                                         const std::string& expected) const {
  if (!ok) throw Error(what_ + " setting " + field + ": expected " + expected);
  return *this;
}

}  // namespace drillkit
