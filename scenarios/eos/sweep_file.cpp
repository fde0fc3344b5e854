#include "sweep_file.hpp"

#include <algorithm>
#include <cmath>

namespace shaker::eos {

SweepFile::SweepFile(const std::string& out, bool resume, bool overwrite, const std::string& identity)
    : run_(out, resume, overwrite, identity) {
  if (resume) results_ = read_results(run_.output());
}

bool SweepFile::has(const SweepPoint& p, double n0) const {
  return std::any_of(results_.begin(), results_.end(), [&](const PointResult& r) {
    return r.seed == p.seed && std::abs(r.q - p.q) <= 1e-12 * p.q + 1e-15 && std::abs(r.n0 - n0) <= 1e-12;
  });
}

void SweepFile::add(const PointResult& r) {
  append_result(run_.output(), r);
  run_.commit();
  results_.push_back(r);
}

void SweepFile::add_all(const std::vector<PointResult>& rs) {
  for (const PointResult& r : rs) append_result(run_.output(), r);
  run_.commit();
  results_.insert(results_.end(), rs.begin(), rs.end());
}

}  // namespace shaker::eos
