#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace drillkit {

// The largest JSON document drillkit reads (models, scenarios, maps are kilobytes): a
// larger one is refused before it is parsed.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{16} << 20;

// Parses a JSON document; a key given twice in one object is refused, naming both members. A syntax
// error becomes an InputError naming `file`, the line and column of the error, and what the parser
// expected. `file` is only used in messages.
nlohmann::json ParseJson(std::string_view text, const std::string& file);

// Reads and parses a JSON file; an unreadable file is an InputError too.
nlohmann::json ReadJsonFile(const std::string& path);

// A read-only view of one value inside a parsed JSON document that knows where it is
// (the file and its JSON path, e.g. `rocks.sandy_shale.penetration_rate.K`), so every
// accessor can throw an InputError naming the exact place and what was expected.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, const std::string& file, std::string path = "");

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const nlohmann::json& raw() const { return *value_; }

  bool Has(const std::string& key) const;
  // The member `key` of this object; throws if this is not an object or `key` is absent.
  JsonNode At(const std::string& key) const;
  std::optional<JsonNode> Find(const std::string& key) const;

  // Typed values. Number() accepts finite numbers only.
  double Number() const;
  double PositiveNumber() const;
  double NonNegativeNumber() const;
  // A finite number in (low, high].
  double NumberInHalfOpen(double low, double high) const;
  // A finite number in [low, high]: the bounds are the message's.
  double NumberIn(double low, double high) const;
  std::int64_t Integer() const;
  std::string String() const;
  bool Boolean() const;

  // Convenience: At(key).Number() and the like, or `fallback` when the key is absent.
  double NumberOr(const std::string& key, double fallback) const;
  std::string StringOr(const std::string& key, const std::string& fallback) const;

  // Iteration over arrays (with index paths) and objects (with key paths).
  std::size_t ArraySize() const;
  void ForEachElement(const std::function<void(const JsonNode&)>& visit) const;
  void ForEachMember(const std::function<void(const std::string&, const JsonNode&)>& visit) const;

  // A string naming one of `choices`, mapped to its value; anything else is an error
  // listing the names.
  template <typename T>
  T Choice(std::initializer_list<std::pair<std::string_view, T>> choices) const {
    const std::string text = String();
    std::string names;
    for (const auto& [name, value] : choices) {
      if (text == name) return value;
      names += (names.empty() ? "\"" : " or \"") + std::string(name) + "\"";
    }
    Fail("expected " + names + ", got \"" + text + "\"");
  }

  // Rejects any member of this object not named in `allowed`, so a misspelt key is an error
  // instead of a silently used default.
  void ExpectOnlyKeys(std::initializer_list<std::string_view> allowed) const;

  // Checks `schema` against "drillkit.<kind>/<major>[.minor]": wrong kind or an unknown
  // major version is an error. Returns the minor version (0 when absent).
  int CheckSchema(std::string_view kind, int major) const;

  // Throws an InputError at this node with `expected`; `suffix` extends the path, e.g.
  // "[3]" for an element that has no node of its own yet.
  [[noreturn]] void Fail(const std::string& expected, const std::string& suffix = "") const;

 private:
  const nlohmann::json& RequireObject() const;
  std::string Describe() const;

  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace drillkit
