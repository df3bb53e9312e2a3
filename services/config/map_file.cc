#include "services/config/map_file.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "services/config/scenario_config.h"  // ConfigError

namespace sigmaplan {
namespace {

struct Entry {
  std::string value;
  int line{0};
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// "key: value" lines (map_server's files are flat); '#' starts a comment.
std::map<std::string, Entry> ReadYaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the map file");
  std::map<std::string, Entry> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = Trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      throw ConfigError(path + ":" + std::to_string(n) + ": expected 'key: value', got '" + line +
                        "'");
    }
    std::string value = Trim(line.substr(colon + 1));
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') &&
        value.back() == value.front()) {
      value = value.substr(1, value.size() - 2);
    }
    out[Trim(line.substr(0, colon))] = {value, n};
  }
  return out;
}

class Yaml {
 public:
  explicit Yaml(std::string path) : path_(std::move(path)), entries_(ReadYaml(path_)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& why) const {
    const auto it = entries_.find(key);
    throw ConfigError(path_ + (it != entries_.end() ? ":" + std::to_string(it->second.line) : "") +
                      ": " + key + ": " + why);
  }
  bool Has(const std::string& key) const { return entries_.count(key) != 0; }
  const std::string& Text(const std::string& key) const {
    const auto it = entries_.find(key);
    if (it == entries_.end()) Fail(key, "must be set");
    return it->second.value;
  }
  double Number(const std::string& key, double fallback) const {
    if (!Has(key)) return fallback;
    return Parse(key, Text(key));
  }
  double Parse(const std::string& key, const std::string& text) const {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != 0 || !std::isfinite(v)) {
      Fail(key, "expected a finite number, got '" + text + "'");
    }
    return v;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, Entry> entries_;
};

/// The next header token of a PGM, skipping whitespace and comments.
std::string PgmToken(std::istream& in) {
  std::string token;
  for (int c = in.get(); c != EOF; c = in.get()) {
    if (c == '#') {
      while (c != EOF && c != '\n') c = in.get();
      continue;
    }
    if (std::isspace(c)) {
      if (!token.empty()) return token;
      continue;
    }
    token += static_cast<char>(c);
  }
  return token;
}

/// Width, height and the pixels (row 0 at the top) of a P5 or P2 image.
std::vector<int> ReadPgm(const std::string& path, int* width, int* height) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the map image");
  const std::string magic = PgmToken(in);
  if (magic != "P5" && magic != "P2") {
    throw ConfigError(path + ": not a PGM image (magic '" + magic + "'; expected P5 or P2)");
  }
  auto number = [&](const char* what, long lo, long hi) {
    const std::string t = PgmToken(in);
    char* end = nullptr;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end != 0 || v < lo || v > hi) {
      throw ConfigError(path + ": " + what + " '" + t + "' is not in [" + std::to_string(lo) +
                        ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(v);
  };
  *width = number("width", 2, 1 << 20);
  *height = number("height", 2, 1 << 20);
  if (static_cast<double>(*width) * *height > static_cast<double>(kMaxMapCells)) {
    throw ConfigError(path + ": " + std::to_string(*width) + " x " + std::to_string(*height) +
                      " pixels; at most " + std::to_string(kMaxMapCells));
  }
  const int maxval = number("maximum value", 1, 255);
  const auto n = static_cast<std::size_t>(*width) * static_cast<std::size_t>(*height);
  std::vector<int> pixels(n);
  if (magic == "P5") {
    std::vector<unsigned char> raw(n);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in.gcount()) != n) {
      throw ConfigError(path + ": " + std::to_string(in.gcount()) + " of " + std::to_string(n) +
                        " pixels");
    }
    for (std::size_t i = 0; i < n; ++i) pixels[i] = raw[i];
  } else {
    for (std::size_t i = 0; i < n; ++i) pixels[i] = number("pixel", 0, maxval);
  }
  if (maxval != 255) {
    for (int& p : pixels) p = static_cast<int>(std::lround(p * 255.0 / maxval));
  }
  return pixels;
}

}  // namespace

OccupancyGrid LoadMapFile(const std::string& yaml_path) {
  const Yaml yaml(yaml_path);
  const std::string mode = yaml.Has("mode") ? yaml.Text("mode") : "trinary";
  if (mode != "trinary" && mode != "scale") {
    yaml.Fail("mode", "must be trinary or scale, got '" + mode + "'");
  }
  OccupancyGrid grid;
  grid.resolution = yaml.Number("resolution", std::nan(""));
  if (!(grid.resolution > 0.0)) yaml.Fail("resolution", "must be > 0");
  std::string origin = yaml.Text("origin");
  if (origin.size() < 2 || origin.front() != '[' || origin.back() != ']') {
    yaml.Fail("origin", "expected [x, y, yaw], got '" + origin + "'");
  }
  std::vector<double> xyz;
  std::stringstream parts(origin.substr(1, origin.size() - 2));
  for (std::string part; std::getline(parts, part, ',');) {
    xyz.push_back(yaml.Parse("origin", Trim(part)));
  }
  if (xyz.size() != 3) yaml.Fail("origin", "expected [x, y, yaw], got '" + origin + "'");
  if (xyz[2] != 0.0) yaml.Fail("origin", "a rotated map (yaw != 0) is not supported");
  grid.origin = {xyz[0], xyz[1]};
  const double negate = yaml.Number("negate", 0.0);
  if (negate != 0.0 && negate != 1.0) yaml.Fail("negate", "must be 0 or 1");
  const double occupied = yaml.Number("occupied_thresh", 0.65);
  const double free = yaml.Number("free_thresh", 0.196);
  if (!(free >= 0.0 && free < occupied && occupied <= 1.0)) {
    yaml.Fail("free_thresh", "must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  }
  std::filesystem::path image = yaml.Text("image");
  if (image.is_relative()) image = std::filesystem::path(yaml_path).parent_path() / image;
  const std::vector<int> pixels = ReadPgm(image.string(), &grid.width, &grid.height);
  grid.cells.resize(pixels.size());
  for (int row = 0; row < grid.height; ++row) {
    const int j = grid.height - 1 - row;  // image row 0 is the top of the map
    for (int i = 0; i < grid.width; ++i) {
      const int value = pixels[static_cast<std::size_t>(row) * grid.width + i];
      const double p = negate != 0.0 ? value / 255.0 : (255 - value) / 255.0;
      std::int8_t cell = -1;
      if (p > occupied) {
        cell = 100;
      } else if (p < free) {
        cell = 0;
      } else if (mode == "scale") {
        cell = static_cast<std::int8_t>(std::lround(99.0 * (p - free) / (occupied - free)));
      }
      grid.cells[static_cast<std::size_t>(j) * grid.width + i] = cell;
    }
  }
  return grid;
}

std::shared_ptr<const DistanceField> MapDistanceField(OccupancyGrid* grid,
                                                      const std::vector<Wall>& walls) {
  DrawWalls(walls, grid);
  return std::make_shared<const DistanceField>(*grid);
}

}  // namespace sigmaplan
