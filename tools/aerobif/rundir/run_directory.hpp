// The run directory a user gets on disk (STYLE.md §2.3):
//   manifest.toml  diagram.json  branches/<id>.csv  special_points.csv  diagram.png/.svg  log.txt
// Branch tables are written as points arrive (a crash or a stop loses nothing); diagram.json and
// special_points.csv are written at the start ("status": "running"), rewritten after every branch
// (still "running") and at the end ("complete" or "partial"): a run killed in any way leaves a
// diagram.json that says "running" and holds the branches that had ended.
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <cont/point.hpp>
#include <cont/po/periodic_branch.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/rundir/output_stream.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"

namespace aerobif {

/// Extremes of the states and monitors over one period (the orbit sampled finely).
struct OrbitSummary {
  cont::Vec min, max;          ///< per state
  cont::Vec mon_min, mon_max;  ///< per monitor
};
OrbitSummary summarize_orbit(const cont::po::Orbit& orbit, const ModelInstance& model, int free);

/// Participation of a critical eigenvector q by state group, as special_points.csv and
/// `aerobif describe` give it. The groups: the model's (the wing: "v", "w", "phi", each the
/// squared norm of that field's modal coordinates over the sum of the three, rates left out:
/// models::hgw::HgwModel::participation); a user model: one group per state, |q_i|^2 / |q|^2.
/// The shares are those of q normalised any way (they sum to 1).
std::vector<std::string> participation_groups(const ModelInstance& model);
std::vector<double> participation_shares(const ModelInstance& model, const cont::CVec& q);

/// The multiplier a periodic special point reports (diagram.json `multiplier`, special_points.csv
/// `multiplier_re`, `multiplier_im`): at LPC, PD, NS and BP the critical one, located there (near
/// +1, -1, on the unit circle, +1); at UZ and EP, which have none, the non-trivial multiplier of
/// largest modulus, the one that decides the orbit's stability. NaN without multipliers.
cont::Complex reported_multiplier(const cont::po::PeriodicSpecialPoint& sp);

/// The case as resolved, every default filled in ([model], [continuation], [plot]), as TOML text:
/// the body of manifest.toml (other commands append their own tables).
std::string resolved_case_text(const CaseSpec& spec, const ModelInstance& model);

/// What diagram.json says of the run: still going (or killed), ended, ended early.
enum class RunStatus { running, complete, partial };
const char* to_string(RunStatus s);

class RunDirectory {
 public:
  /// Takes `dir` (RunDirectoryLock: created, locked, an earlier run's files removed unless the
  /// directory is not aerobif's and `force` is false) and writes a "running" diagram.json.
  RunDirectory(std::filesystem::path dir, const CaseSpec& spec, const ModelInstance& model,
               int free_param, bool force, const std::vector<std::string>& argv);
  const std::filesystem::path& path() const { return dir_; }

  /// Appends the rows of `branch` not yet written, except the last (which may still gain a label).
  void stream_points(const cont::Branch& branch);
  /// Writes the remaining rows and closes the branch table.
  void finish_branch(const cont::Branch& branch);
  /// Periodic branches: table rows as they come (all but the last), then the rest and an orbit
  /// file orbits/<LABEL>.csv for every labelled point.
  void stream_periodic(const cont::po::PeriodicBranch& branch);
  void finish_periodic(const cont::po::PeriodicBranch& branch);
  /// diagram.json and special_points.csv for all branches so far.
  void write_results(const std::vector<cont::Branch>& branches,
                     const std::vector<cont::po::PeriodicBranch>& periodic, RunStatus status,
                     const std::vector<std::string>& warnings);
  /// manifest.toml: the case as resolved, every default filled in, tool version and date.
  void write_manifest(const std::vector<std::string>& argv);
  void log(const std::string& line);

 private:
  OutputFile& table_for(const cont::Branch& branch);
  void write_row(OutputFile& out, const cont::Branch& branch, std::size_t row);
  OutputFile& periodic_table_for(const cont::po::PeriodicBranch& branch);
  void write_periodic_row(OutputFile& out, const cont::po::PeriodicBranch& branch, std::size_t row);
  void write_orbit_file(const cont::po::PeriodicPoint& point) const;

  RunDirectoryLock lock_;
  std::filesystem::path dir_;
  const CaseSpec& spec_;
  const ModelInstance& model_;
  int free_;
  std::map<int, OutputFile> tables_;
  std::map<int, std::size_t> written_;
  OutputFile log_;
};

}  // namespace aerobif
