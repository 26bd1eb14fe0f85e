#pragma once

#include <string>

namespace drillkit {

// Checks a settings struct's fields in order and throws drillkit::Error at the first that is
// out of range, naming it: "<what> setting <field>: expected <expected>, not <value>". Each
// settings struct's Validate() is one chain of these; a caller that read the settings from a
// file rethrows with the file's name.
class SettingsCheck {
 public:
  explicit SettingsCheck(std::string what) : what_(std::move(what)) {}

  const SettingsCheck& Positive(double value, const char* field) const;     // finite, > 0
  const SettingsCheck& NonNegative(double value, const char* field) const;  // finite, >= 0
  // finite, in [low, high]
  const SettingsCheck& Within(double value, double low, double high, const char* field) const;
  const SettingsCheck& That(bool ok, const char* field, const std::string& expected) const;

 private:
  std::string what_;
};

}  // namespace drillkit
