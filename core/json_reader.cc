#include "core/json_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace drillkit {
namespace {

// nlohmann reports a byte offset; users need a line and a column.
std::string LineAndColumn(std::string_view text, std::size_t byte) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string TypeName(const nlohmann::json& value) {
  if (value.is_number()) {
    std::ostringstream text;
    text << "the number " << value.dump();
    return text.str();
  }
  if (value.is_string()) return "the string " + value.dump();
  return std::string("a JSON ") + value.type_name();
}

// Refuses a key that an object already holds, naming the object, the key and both members'
// positions: nlohmann would keep the last silently (a model's rock given twice, say).
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& file) : file_(file) {}

  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        frames_.push_back({event == Event::array_start, Child(), 0, {}, ""});
        break;
      case Event::key: {
        Frame& frame = frames_.back();
        const std::string key = parsed.get<std::string>();
        ++frame.members;
        const auto [it, added] = frame.keys.emplace(key, frame.members);
        if (!added) {
          throw InputError(file_, frame.path.empty() ? "top level" : frame.path,
                           "expected each key once, got \"" + key + "\" as member " +
                               std::to_string(it->second) + " and member " +
                               std::to_string(frame.members));
        }
        frame.key = key;
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        ElementDone();
        break;
      case Event::value:
        ElementDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array = false;
    std::string path;
    std::size_t members = 0;  // keys seen (objects) or elements done (arrays)
    std::map<std::string, std::size_t> keys;
    std::string key;
  };

  // The path of the value about to be read, as JsonNode names it.
  std::string Child() const {
    if (frames_.empty()) return "";
    const Frame& parent = frames_.back();
    if (parent.array) return parent.path + "[" + std::to_string(parent.members) + "]";
    return parent.path.empty() ? parent.key : parent.path + "." + parent.key;
  }
  void ElementDone() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().members;
  }

  const std::string& file_;
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json ParseJson(std::string_view text, const std::string& file) {
  if (text.size() > kMaxJsonBytes) {
    throw InputError(file, "",
                     "expected a JSON document of at most " + std::to_string(kMaxJsonBytes) +
                         " bytes (drillkit's limit), got " + std::to_string(text.size()));
  }
  try {
    return nlohmann::json::parse(text.begin(), text.end(), DuplicateKeyCheck(file));
  } catch (const nlohmann::json::parse_error& error) {
    const std::string what = error.what();
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 1,
    // column 2: syntax error while parsing value - invalid literal; last read: 'x'".
    const auto detail = what.find(": ", what.find("parse error"));
    const std::string reason = detail == std::string::npos ? what : what.substr(detail + 2);
    throw InputError(file, LineAndColumn(text, error.byte == 0 ? 0 : error.byte - 1),
                     "expected valid JSON (" + reason + ")");
  } catch (const nlohmann::json::out_of_range& error) {
    // A number too large for a double ("number overflow parsing '1e999'"): nlohmann gives
    // no offset, so find the literal it quotes.
    const std::string what = error.what();
    const auto open = what.find('\'');
    const auto close = what.rfind('\'');
    const std::string literal =
        open == std::string::npos || close <= open ? "" : what.substr(open + 1, close - open - 1);
    const auto at = literal.empty() ? std::string_view::npos : text.find(literal);
    throw InputError(file, at == std::string_view::npos ? "" : LineAndColumn(text, at),
                     "expected a finite number, got " + (literal.empty() ? what : literal));
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) throw InputError(path, "", "no such file");
    throw InputError(path, "", "cannot open the file for reading");
  }
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxJsonBytes) {
    throw InputError(path, "",
                     "expected a JSON document of at most " + std::to_string(kMaxJsonBytes) +
                         " bytes (drillkit's limit), got " + std::to_string(size));
  }
  // Read to the limit and no further: a device or a pipe has no size to check first.
  std::string content;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    content.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (content.size() > kMaxJsonBytes) {
      throw InputError(path, "",
                       "expected a JSON document of at most " + std::to_string(kMaxJsonBytes) +
                           " bytes (drillkit's limit), got more");
    }
  }
  return ParseJson(content, path);
}

JsonNode::JsonNode(const nlohmann::json& value, const std::string& file, std::string path)
    : value_(&value), file_(file), path_(std::move(path)) {}

void JsonNode::Fail(const std::string& expected, const std::string& suffix) const {
  const std::string place = path_ + suffix;
  throw InputError(file_, place.empty() ? "top level" : place, expected);
}

std::string JsonNode::Describe() const {
  return TypeName(*value_);
}

const nlohmann::json& JsonNode::RequireObject() const {
  if (!value_->is_object()) Fail("expected a JSON object, got " + Describe());
  return *value_;
}

bool JsonNode::Has(const std::string& key) const {
  return RequireObject().contains(key);
}

JsonNode JsonNode::At(const std::string& key) const {
  const nlohmann::json& object = RequireObject();
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  const auto it = object.find(key);
  if (it == object.end()) {
    throw InputError(file_, child_path, "required key is missing");
  }
  return JsonNode(*it, file_, child_path);
}

std::optional<JsonNode> JsonNode::Find(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return At(key);
}

double JsonNode::Number() const {
  // nlohmann parses 1e999 as infinity; JSON has no NaN, but a writer may emit strings.
  if (!value_->is_number()) Fail("expected a finite number, got " + Describe());
  const double number = value_->get<double>();
  if (!std::isfinite(number)) Fail("expected a finite number, got " + value_->dump());
  return number;
}

double JsonNode::PositiveNumber() const {
  const double number = Number();
  if (!(number > 0.0)) Fail("expected a positive number, got " + value_->dump());
  return number;
}

double JsonNode::NonNegativeNumber() const {
  const double number = Number();
  if (number < 0.0) Fail("expected a number >= 0, got " + value_->dump());
  return number;
}

double JsonNode::NumberInHalfOpen(double low, double high) const {
  const double number = Number();
  if (!(number > low && number <= high)) {
    std::ostringstream range;
    range << "expected a number in (" << low << ", " << high << "], got " << value_->dump();
    Fail(range.str());
  }
  return number;
}

double JsonNode::NumberIn(double low, double high) const {
  const double number = Number();
  if (!(number >= low && number <= high)) {
    std::ostringstream range;
    range << "expected a number from " << low << " to " << high << ", got " << value_->dump();
    Fail(range.str());
  }
  return number;
}

std::int64_t JsonNode::Integer() const {
  if (!value_->is_number_integer()) Fail("expected an integer, got " + Describe());
  return value_->get<std::int64_t>();
}

std::string JsonNode::String() const {
  if (!value_->is_string()) Fail("expected a string, got " + Describe());
  return value_->get<std::string>();
}

bool JsonNode::Boolean() const {
  if (!value_->is_boolean()) Fail("expected true or false, got " + Describe());
  return value_->get<bool>();
}

double JsonNode::NumberOr(const std::string& key, double fallback) const {
  const auto node = Find(key);
  return node ? node->Number() : fallback;
}

std::string JsonNode::StringOr(const std::string& key, const std::string& fallback) const {
  const auto node = Find(key);
  return node ? node->String() : fallback;
}

std::size_t JsonNode::ArraySize() const {
  if (!value_->is_array()) Fail("expected a JSON array, got " + Describe());
  return value_->size();
}

void JsonNode::ForEachElement(const std::function<void(const JsonNode&)>& visit) const {
  const std::size_t size = ArraySize();
  for (std::size_t i = 0; i < size; ++i) {
    visit(JsonNode((*value_)[i], file_, path_ + "[" + std::to_string(i) + "]"));
  }
}

void JsonNode::ForEachMember(
    const std::function<void(const std::string&, const JsonNode&)>& visit) const {
  for (const auto& [key, value] : RequireObject().items()) {
    visit(key, JsonNode(value, file_, path_.empty() ? key : path_ + "." + key));
  }
}

void JsonNode::ExpectOnlyKeys(std::initializer_list<std::string_view> allowed) const {
  for (const auto& [key, value] : RequireObject().items()) {
    bool known = false;
    for (const std::string_view name : allowed) known = known || key == name;
    if (!known) {
      std::string names;
      for (const std::string_view name : allowed) {
        names += (names.empty() ? "" : ", ") + std::string(name);
      }
      throw InputError(file_, path_.empty() ? key : path_ + "." + key,
                       "unknown key (expected one of: " + names + ")");
    }
  }
}

int JsonNode::CheckSchema(std::string_view kind, int major) const {
  const JsonNode schema = At("schema");
  const std::string text = schema.String();
  const std::string expected = "drillkit." + std::string(kind) + "/" + std::to_string(major);
  const std::string prefix = "drillkit." + std::string(kind) + "/";
  if (text.rfind(prefix, 0) != 0) {
    schema.Fail("expected the schema \"" + expected + "\", got \"" + text + "\"");
  }
  const std::string version = text.substr(prefix.size());
  const auto dot = version.find('.');
  const std::string major_text = version.substr(0, dot);
  const std::string minor_text = dot == std::string::npos ? "0" : version.substr(dot + 1);
  const auto is_digits = [](const std::string& s) {
    return !s.empty() && s.size() < 6 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!is_digits(major_text) || !is_digits(minor_text)) {
    schema.Fail("expected a version like \"" + expected + "\", got \"" + text + "\"");
  }
  if (std::stoi(major_text) != major) {
    schema.Fail("unsupported major version " + major_text + " of drillkit." + std::string(kind) +
                " (this drillkit reads \"" + expected + "\")");
  }
  return std::stoi(minor_text);
}

}  // namespace drillkit
