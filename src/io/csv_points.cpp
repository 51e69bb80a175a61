#include "io/csv_points.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/case_file.hpp"

namespace sedsph {

std::string path_beside(const std::string& case_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(case_file).parent_path() / p).string();
}

namespace {
// "x, z" as two finite numbers (spaces around either allowed)
bool parse_row(const std::string& line, Vec& out) {
  const auto comma = line.find(',');
  if (comma == std::string::npos) return false;
  auto number = [](std::string s, double& v) {
    const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    if (a == std::string::npos) return false;
    s = s.substr(a, b - a + 1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
  };
  return number(line.substr(0, comma), out[0]) && number(line.substr(comma + 1), out[1]);
}
}  // namespace

std::vector<Vec> read_points_csv(const std::string& path, const std::string& named_by) {
  std::ifstream in(path);
  if (!in) throw CaseError(named_by + ": cannot read the file " + path);
  std::vector<Vec> pts;
  std::string line;
  bool first = true;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    Vec v;
    const bool ok = parse_row(line, v);
    if (!ok && first) {  // a header row
      first = false;
      continue;
    }
    first = false;
    if (!ok)
      throw CaseError(path + ":" + std::to_string(n) + ": expected two numbers x, z (m), got \"" +
                      line + "\" (the file of " + named_by + ")");
    pts.push_back(v);
  }
  if (pts.empty()) throw CaseError(named_by + ": the file " + path + " holds no x, z rows");
  return pts;
}

}  // namespace sedsph
