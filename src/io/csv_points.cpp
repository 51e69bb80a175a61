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
// comma-separated finite numbers (spaces around each allowed)
bool parse_row(const std::string& line, std::vector<double>& out) {
  out.clear();
  std::size_t from = 0;
  while (true) {
    const auto comma = line.find(',', from);
    std::string s =
        line.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    if (a == std::string::npos) return false;
    s = s.substr(a, b - a + 1);
    double v;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return false;
    out.push_back(v);
    if (comma == std::string::npos) return true;
    from = comma + 1;
  }
}
}  // namespace

std::vector<std::vector<double>> read_rows_csv(const std::string& path, const std::string& named_by,
                                               std::size_t min_columns, std::size_t max_columns) {
  std::ifstream in(path);
  if (!in) throw CaseError(named_by + ": cannot read the file " + path);
  std::vector<std::vector<double>> rows;
  std::vector<double> row;
  std::string line;
  bool first = true;
  const std::string want = min_columns == max_columns
                               ? std::to_string(min_columns)
                               : std::to_string(min_columns) + " to " + std::to_string(max_columns);
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const bool ok = parse_row(line, row) && row.size() >= min_columns && row.size() <= max_columns;
    if (!ok && first) {  // a header row
      first = false;
      continue;
    }
    first = false;
    if (!ok)
      throw CaseError(path + ":" + std::to_string(n) + ": expected " + want +
                      " numbers separated by commas, got \"" + line + "\" (the file of " +
                      named_by + ")");
    rows.push_back(row);
  }
  if (rows.empty()) throw CaseError(named_by + ": the file " + path + " holds no rows");
  return rows;
}

std::vector<Vec> read_points_csv(const std::string& path, const std::string& named_by) {
  std::vector<Vec> pts;
  for (const auto& r : read_rows_csv(path, named_by, 2, 2)) pts.push_back(Vec{{r[0], r[1]}});
  return pts;
}

}  // namespace sedsph
