#pragma once
// The table a validation prints (quantity, ED, DEM, expected, difference, error bar), also
// written to $SHAKER_VALIDATION_DIR/<name>.h5 (default: the working directory), one group
// per row, so that a reader can see the agreement, not only a pass.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "shaker/io/h5_file.hpp"

namespace shaker::testing {

struct ValidationRow {
  std::string quantity;
  double ed = NAN, ed_error = NAN;
  double dem = NAN, dem_error = NAN;
  double expected = NAN;  // an analytic or tabulated value, if any
};

inline void report_validation(const std::string& name, const std::vector<ValidationRow>& rows) {
  std::printf("%-32s %11s %9s %11s %9s %11s %9s\n", name.c_str(), "ED", "+-", "DEM", "+-", "expected", "DEM-ED");
  for (const auto& r : rows)
    std::printf("%-32s %11.5g %9.2g %11.5g %9.2g %11.5g %9.2g\n", r.quantity.c_str(), r.ed, r.ed_error, r.dem,
                r.dem_error, r.expected, r.dem - r.ed);
  const char* dir = std::getenv("SHAKER_VALIDATION_DIR");
  const std::filesystem::path folder = dir ? dir : ".";
  std::filesystem::create_directories(folder);
  const std::string path = (folder / (name + ".h5")).string();
  std::filesystem::remove(path);
  const h5::File f = h5::File::create(path);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    h5::Handle g = h5::group(f.id(), "/row" + std::to_string(k));
    h5::set_attribute(g.get(), "quantity", rows[k].quantity);
    h5::set_attribute(g.get(), "ed", rows[k].ed);
    h5::set_attribute(g.get(), "ed_error", rows[k].ed_error);
    h5::set_attribute(g.get(), "dem", rows[k].dem);
    h5::set_attribute(g.get(), "dem_error", rows[k].dem_error);
    h5::set_attribute(g.get(), "expected", rows[k].expected);
  }
  std::printf("validation table written to %s\n", path.c_str());
}

}  // namespace shaker::testing
