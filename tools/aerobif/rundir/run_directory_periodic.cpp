// The periodic-branch part of the run directory: tables, orbit files.
#include <fmt/format.h>
#include <sstream>

#include "aerobif/rundir/run_directory.hpp"

namespace aerobif {
namespace fs = std::filesystem;

namespace {
constexpr int kLeadingMultipliers = 6;
constexpr int kSamplesPerInterval = 8;  ///< for extremes over the period: 8·NTST samples
}  // namespace

OrbitSummary summarize_orbit(const cont::po::Orbit& orbit, const ModelInstance& model, int free) {
  const cont::po::CollocationScheme cs(orbit.m);
  const cont::Mat S = cont::po::sample(orbit, cs, kSamplesPerInterval);
  OrbitSummary out;
  out.min = S.rowwise().minCoeff();
  out.max = S.rowwise().maxCoeff();
  cont::Vec params = model.params, mon;
  params[free] = orbit.p;
  const int nm = static_cast<int>(model.monitor_names.size());
  out.mon_min = cont::Vec::Constant(nm, std::numeric_limits<double>::infinity());
  out.mon_max = cont::Vec::Constant(nm, -std::numeric_limits<double>::infinity());
  for (int c = 0; c < S.cols() && nm > 0; ++c) {
    model.monitors(S.col(c), params, mon);
    out.mon_min = out.mon_min.cwiseMin(mon);
    out.mon_max = out.mon_max.cwiseMax(mon);
  }
  return out;
}

OutputFile& RunDirectory::periodic_table_for(const cont::po::PeriodicBranch& branch) {
  auto& slot = tables_[branch.id];
  if (!slot.is_open() && !written_.count(branch.id)) {
    slot = OutputFile(dir_ / "branches" / fmt::format("{}.csv", branch.id));
    OutputFile& out = slot;
    out << "step,label,type," << model_.param_names[free_] << ",period,arclength,n_unstable,stable";
    for (const auto& s : model_.state_names) out << ",min_" << s << ",max_" << s;
    for (const auto& m : model_.monitor_names) out << ",min_" << m << ",max_" << m;
    out << ",trivial_multiplier_error";
    for (int k = 1; k <= kLeadingMultipliers; ++k) out << ",abs_mu" << k;
    out << '\n';
    written_[branch.id] = 0;
  }
  return slot;
}

void RunDirectory::write_periodic_row(OutputFile& out, const cont::po::PeriodicBranch& branch,
                                      std::size_t row) {
  const cont::po::PeriodicPoint& pt = branch.points[row];
  const OrbitSummary sum = summarize_orbit(pt.orbit, model_, free_);
  out << row << ',' << pt.label << ',' << (pt.label.empty() ? "" : std::string(cont::to_string(pt.type)))
      << fmt::format(",{},{},{}", pt.orbit.p, pt.orbit.T, pt.arclength);
  // Where the multipliers are not accurate enough the stability is unknown: both fields empty.
  if (pt.stability_known) out << fmt::format(",{},{}", pt.n_unstable, pt.stable ? 1 : 0);
  else out << ",,";
  for (int i = 0; i < sum.min.size(); ++i) out << fmt::format(",{},{}", sum.min[i], sum.max[i]);
  for (int i = 0; i < sum.mon_min.size(); ++i) out << fmt::format(",{},{}", sum.mon_min[i], sum.mon_max[i]);
  out << fmt::format(",{}", pt.floquet.trivial_error);
  for (int k = 0; k < kLeadingMultipliers; ++k) {
    if (k < pt.floquet.multipliers.size()) out << fmt::format(",{}", std::abs(pt.floquet.multipliers[k]));
    else out << ',';
  }
  out << '\n';
  if (!pt.label.empty()) write_orbit_file(pt);
}

void RunDirectory::write_orbit_file(const cont::po::PeriodicPoint& pt) const {
  const cont::po::CollocationScheme cs(pt.orbit.m);
  cont::Vec t;
  const cont::Mat S = cont::po::sample(pt.orbit, cs, kSamplesPerInterval, &t);
  std::ostringstream out;
  // No comment line: the file is a plain table (pandas.read_csv reads it as it is); the orbit's
  // parameter and period are its special point's `p` and `period` in diagram.json.
  out << "t";
  for (const auto& s : model_.state_names) out << ',' << s;
  for (const auto& m : model_.monitor_names) out << ',' << m;
  out << '\n';
  cont::Vec params = model_.params, mon;
  params[free_] = pt.orbit.p;
  for (int c = 0; c < S.cols(); ++c) {
    out << fmt::format("{}", t[c] * pt.orbit.T);
    for (int i = 0; i < S.rows(); ++i) out << fmt::format(",{}", S(i, c));
    model_.monitors(S.col(c), params, mon);
    for (int i = 0; i < mon.size(); ++i) out << fmt::format(",{}", mon[i]);
    out << '\n';
  }
  write_atomically(dir_ / "orbits" / fmt::format("{}.csv", pt.label), out.str());
}

void RunDirectory::stream_periodic(const cont::po::PeriodicBranch& branch) {
  OutputFile& out = periodic_table_for(branch);
  std::size_t& done = written_[branch.id];
  for (; done + 1 < branch.points.size(); ++done) write_periodic_row(out, branch, done);
  out.flush();
}

void RunDirectory::finish_periodic(const cont::po::PeriodicBranch& branch) {
  OutputFile& out = periodic_table_for(branch);
  std::size_t& done = written_[branch.id];
  for (; done < branch.points.size(); ++done) write_periodic_row(out, branch, done);
  out.close();
}

}  // namespace aerobif
