// Points (x, z) from a CSV file named in a case file: a bed profile, a polygon, a wall polyline.
#pragma once
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace sedsph {

// The path as the case file names it, relative to the case file's folder (absolute as is).
std::string path_beside(const std::string& case_file, const std::string& path);

// The rows of `path`: lines starting with '#' and blank lines skipped, the first other line
// skipped if it is not two numbers (a header), then each line two finite numbers x, z separated
// by a comma. A file that cannot be read, or a bad row, is a CaseError naming the file and its
// line, and `named_by` (the case file's "FILE:LINE: key 'K'").
std::vector<Vec> read_points_csv(const std::string& path, const std::string& named_by);

// The same for rows of min_columns to max_columns numbers (a wall's motion: t, x, z[, angle]).
std::vector<std::vector<double>> read_rows_csv(const std::string& path, const std::string& named_by,
                                               std::size_t min_columns, std::size_t max_columns);

}  // namespace sedsph
