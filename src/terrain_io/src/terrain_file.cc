#include "terrain_io/terrain_file.h"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "convex_polygon.h"

namespace terrain_io {
namespace {

using nlohmann::json;

// RFC 6901 escaping of one reference token.
std::string EscapePointerToken(const std::string& token) {
  std::string out;
  for (const char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// Drops nlohmann's "[json.exception.parse_error.101] " tag.
std::string StripExceptionTag(const std::string& what) {
  if (!what.empty() && what.front() == '[') {
    const std::size_t end = what.find("] ");
    if (end != std::string::npos) return what.substr(end + 2);
  }
  return what;
}

// A SAX handler that only tracks where in the document the parser is, so that a syntax error (or
// a number overflow such as 1e400) can be reported with a JSON path as well as a byte offset.
class ErrorLocator final : public nlohmann::json_sax<json> {
 public:
  bool null() override { return Scalar(); }
  bool boolean(bool /*val*/) override { return Scalar(); }
  bool number_integer(number_integer_t /*val*/) override { return Scalar(); }
  bool number_unsigned(number_unsigned_t /*val*/) override { return Scalar(); }
  bool number_float(number_float_t /*val*/, const string_t& /*s*/) override { return Scalar(); }
  bool string(string_t& /*val*/) override { return Scalar(); }
  bool binary(binary_t& /*val*/) override { return Scalar(); }
  bool start_object(std::size_t /*elements*/) override {
    Value();
    frames_.push_back(Frame{false, -1, "", false});
    return true;
  }
  bool key(string_t& val) override {
    frames_.back().key = val;
    frames_.back().value_pending = true;
    return true;
  }
  bool end_object() override {
    frames_.pop_back();
    ValueDone();
    return true;
  }
  bool start_array(std::size_t /*elements*/) override {
    Value();
    frames_.push_back(Frame{true, -1, "", false});
    return true;
  }
  bool end_array() override {
    frames_.pop_back();
    ValueDone();
    return true;
  }
  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const nlohmann::json::exception& ex) override {
    found_ = true;
    position_ = position;
    message_ = StripExceptionTag(ex.what());
    // The value being read when the error happened: the next element of the innermost array,
    // or the value of the current key.
    path_.clear();
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool innermost = i + 1 == frames_.size();
      if (f.is_array) {
        path_ += "/" + std::to_string(innermost ? f.index + 1 : f.index);
      } else if (!innermost || f.value_pending) {
        path_ += "/" + EscapePointerToken(f.key);
      }
    }
    return false;
  }

  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] std::size_t position() const { return position_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  struct Frame {
    bool is_array;
    long index;
    std::string key;
    bool value_pending;  // Objects: a key was read, its value is not complete yet.
  };
  // A value starts: scalars complete at once (ValueDone), containers at their end.
  bool Value() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
    return true;
  }
  void ValueDone() {
    if (!frames_.empty() && !frames_.back().is_array) frames_.back().value_pending = false;
  }
  bool Scalar() {
    Value();
    ValueDone();
    return true;
  }

  std::vector<Frame> frames_;
  bool found_{false};
  std::size_t position_{0};
  std::string path_;
  std::string message_;
};

[[noreturn]] void ThrowSyntaxError(const std::string& text, const std::string& file,
                                   const std::string& fallback_message) {
  ErrorLocator locator;
  json::sax_parse(text, &locator);
  const std::string message = locator.found() ? locator.message() : fallback_message;
  const std::size_t byte = std::min(locator.position(), text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i + 1 < byte; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  // A path into a 10^5-deep document is 200 kB: keep messages short.
  std::string path = locator.path();
  if (path.size() > 120) {
    path = path.substr(0, 100) + "... (" + std::to_string(path.size()) + " characters)";
  }
  throw TerrainError(file, path,
                     "invalid JSON at byte " + std::to_string(locator.position()) + " (line " +
                         std::to_string(line) + ", column " +
                         std::to_string(byte > line_start ? byte - line_start : 1) +
                         "): " + message);
}

// Reads the parsed document, naming every problem by file and JSON path.
class DocumentReader {
 public:
  explicit DocumentReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& problem) const {
    throw TerrainError(file_, path, problem);
  }

  void ExpectType(const json& j, const std::string& path, json::value_t type,
                  const std::string& what) const {
    if (j.type() != type) Fail(path, "expected " + what + ", got " + j.type_name());
  }

  const json& Member(const json& object, const std::string& path, const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) {
      Fail(path + "/" + EscapePointerToken(key), "missing required key \"" + key + "\"");
    }
    return *it;
  }

  double Number(const json& j, const std::string& path) const {
    if (!j.is_number()) Fail(path, std::string("expected a number, got ") + j.type_name());
    const double value = j.get<double>();
    if (!std::isfinite(value)) Fail(path, "number is not finite");
    return value;
  }

  Eigen::Vector2d Point(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 2) {
      Fail(path, std::string("expected a point [x, y] of 2 numbers, got ") +
                     (j.is_array() ? "an array of " + std::to_string(j.size()) + " elements"
                                   : std::string(j.type_name())));
    }
    return Eigen::Vector2d(Coordinate(j[0], path + "/0"), Coordinate(j[1], path + "/1"));
  }

  // A number within +-kMaxTerrainCoordinate (products of coordinates stay far from overflow).
  double Coordinate(const json& j, const std::string& path) const {
    const double value = Number(j, path);
    if (std::abs(value) > kMaxTerrainCoordinate) {
      Fail(path, "coordinate " + json(value).dump() + " is outside [-" +
                     json(kMaxTerrainCoordinate).dump() + ", " + json(kMaxTerrainCoordinate).dump() +
                     "] m");
    }
    return value;
  }

  std::vector<Eigen::Vector2d> Polygon(const json& j, const std::string& path,
                                       const std::string& what) const {
    ExpectType(j, path, json::value_t::array, "an array of points [[x, y], ...]");
    std::vector<Eigen::Vector2d> polygon;
    for (std::size_t i = 0; i < j.size(); ++i) {
      polygon.push_back(Point(j[i], path + "/" + std::to_string(i)));
    }
    if (const auto problem = internal::CheckConvexPolygon(polygon)) {
      Fail(problem->vertex >= 0 ? path + "/" + std::to_string(problem->vertex) : path,
           what + problem->message);
    }
    internal::MakeCounterClockwise(&polygon);
    return polygon;
  }

  std::vector<Stone> ReadStones(const json& doc) const {
    ExpectType(doc, "", json::value_t::object, "a JSON object at the top level");
    std::vector<Stone> result;

    const json& stones = Member(doc, "", "stones");
    ExpectType(stones, "/stones", json::value_t::array, "an array of stones");
    if (stones.empty()) Fail("/stones", "the stone list is empty");
    std::map<std::string, std::size_t> first_use;
    for (std::size_t i = 0; i < stones.size(); ++i) {
      const std::string path = "/stones/" + std::to_string(i);
      const json& stone = stones[i];
      ExpectType(stone, path, json::value_t::object, "a stone object");
      const json& name_json = Member(stone, path, "name");
      ExpectType(name_json, path + "/name", json::value_t::string, "a string");
      const std::string name = name_json.get<std::string>();
      if (const auto problem = StoneNameProblem(name)) Fail(path + "/name", *problem);
      const auto [it, inserted] = first_use.emplace(name, i);
      if (!inserted) {
        Fail(path + "/name", "duplicate stone name '" + name + "' (already used by /stones/" +
                                 std::to_string(it->second) + ")");
      }
      std::vector<Eigen::Vector2d> polygon =
          Polygon(Member(stone, path, "polygon"), path + "/polygon", "stone '" + name + "': ");
      double z = 0.0;
      if (const auto z_it = stone.find("z"); z_it != stone.end()) z = Coordinate(*z_it, path + "/z");
      try {
        result.emplace_back(name, std::move(polygon), z);
      } catch (const std::invalid_argument& e) {
        Fail(path, e.what());
      }
    }

    return result;
  }

  Terrain Read(const json& doc) const {
    Terrain terrain;
    terrain.stones = ReadStones(doc);

    const json& start = Member(doc, "", "start");
    ExpectType(start, "/start", json::value_t::object, "an object {\"left\": ..., \"right\": ...}");
    terrain.start.left = Point(Member(start, "/start", "left"), "/start/left");
    terrain.start.right = Point(Member(start, "/start", "right"), "/start/right");

    const json& goal = Member(doc, "", "goal");
    ExpectType(goal, "/goal", json::value_t::object, "an object {\"polygon\": ...}");
    terrain.goal = Polygon(Member(goal, "/goal", "polygon"), "/goal/polygon", "goal ");

    if (const auto it = doc.find("centerline"); it != doc.end()) {
      ExpectType(*it, "/centerline", json::value_t::array, "an array of points [[x, y], ...]");
      if (it->size() > kMaxCenterlinePoints) {
        Fail("/centerline", "a centreline may have at most " + std::to_string(kMaxCenterlinePoints) +
                                " points, got " + std::to_string(it->size()));
      }
      for (std::size_t i = 0; i < it->size(); ++i) {
        terrain.centerline.push_back(Point((*it)[i], "/centerline/" + std::to_string(i)));
      }
      if (terrain.centerline.empty()) Fail("/centerline", "the centreline is empty (leave the key out for none)");
    }

    ValidateTerrain(terrain, file_);
    return terrain;
  }

 private:
  std::string file_;
};

std::string Number(double x) { return json(x).dump(); }

std::string PointJson(const Eigen::Vector2d& p) {
  return "[" + Number(p.x()) + ", " + Number(p.y()) + "]";
}

std::string PolygonJson(const std::vector<Eigen::Vector2d>& polygon) {
  std::string out = "[";
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (i > 0) out += ", ";
    out += PointJson(polygon[i]);
  }
  return out + "]";
}

// One line per stone, each ending in ",\n" except the last ("\n").
std::string StonesJsonLines(const std::vector<Stone>& stones) {
  std::string out;
  for (std::size_t i = 0; i < stones.size(); ++i) {
    const Stone& stone = stones[i];
    out += "    {\"name\": " + json(stone.name()).dump() +
           ", \"polygon\": " + PolygonJson(stone.vertices()) + ", \"z\": " + Number(stone.z()) +
           "}";
    out += i + 1 < stones.size() ? ",\n" : "\n";
  }
  return out;
}

// The stone-list rules of ValidateTerrain(): at least one stone, names non-empty and unique.
void CheckStones(const std::vector<Stone>& stones, const std::string& source_name) {
  if (stones.empty()) throw TerrainError(source_name, "/stones", "there are no stones");
  std::map<std::string, std::size_t> first_use;
  for (std::size_t i = 0; i < stones.size(); ++i) {
    const std::string& name = stones[i].name();
    const std::string path = "/stones/" + std::to_string(i) + "/name";
    if (const auto problem = StoneNameProblem(name)) throw TerrainError(source_name, path, *problem);
    const auto [it, inserted] = first_use.emplace(name, i);
    if (!inserted) {
      throw TerrainError(source_name, path,
                         "duplicate stone name '" + name + "' (already used by /stones/" +
                             std::to_string(it->second) + ")");
    }
  }
}

json ParseDocument(const std::string& text, const std::string& file_name_for_errors) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    ThrowSyntaxError(text, file_name_for_errors, StripExceptionTag(e.what()));
  }
}

}  // namespace

Terrain ParseTerrainJson(const std::string& text, const std::string& file_name_for_errors) {
  const json doc = ParseDocument(text, file_name_for_errors);
  try {
    return DocumentReader(file_name_for_errors).Read(doc);
  } catch (const json::exception& e) {
    // Not expected (every access is type-checked first), but never leak nlohmann's exceptions.
    throw TerrainError(file_name_for_errors, "", StripExceptionTag(e.what()));
  }
}

Terrain LoadTerrainFile(const std::string& path) {
  return ParseTerrainJson(internal::ReadWholeFile(path, "terrain file"), path);
}

std::vector<Stone> ParseStonesJson(const std::string& text, const std::string& file_name_for_errors) {
  const json doc = ParseDocument(text, file_name_for_errors);
  try {
    return DocumentReader(file_name_for_errors).ReadStones(doc);
  } catch (const json::exception& e) {
    throw TerrainError(file_name_for_errors, "", StripExceptionTag(e.what()));
  }
}

std::vector<Stone> LoadStonesFile(const std::string& path) {
  return ParseStonesJson(internal::ReadWholeFile(path, "terrain file"), path);
}

std::string TerrainToJson(const Terrain& terrain) {
  ValidateTerrain(terrain, "<terrain>");
  std::string out = "{\n  \"stones\": [\n" + StonesJsonLines(terrain.stones);
  out += "  ],\n";
  out += "  \"start\": {\"left\": " + PointJson(terrain.start.left) +
         ", \"right\": " + PointJson(terrain.start.right) + "},\n";
  out += "  \"goal\": {\"polygon\": " + PolygonJson(terrain.goal) + "}";
  if (!terrain.centerline.empty()) out += ",\n  \"centerline\": " + PolygonJson(terrain.centerline);
  out += "\n}\n";
  return out;
}

void SaveTerrainFile(const Terrain& terrain, const std::string& path) {
  ValidateTerrain(terrain, path);
  internal::WriteFileAtomically(path, TerrainToJson(terrain));
}

std::string StonesToJson(const std::vector<Stone>& stones) {
  CheckStones(stones, "<stones>");
  return "{\n  \"stones\": [\n" + StonesJsonLines(stones) + "  ]\n}\n";
}

void SaveStonesFile(const std::vector<Stone>& stones, const std::string& path) {
  CheckStones(stones, path);
  internal::WriteFileAtomically(path, StonesToJson(stones));
}

}  // namespace terrain_io
