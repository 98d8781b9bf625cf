#include "aerobif/rundir/run_directory.hpp"
#include "aerobif/rundir/output_files.hpp"
#include "aerobif/rundir/manifest_model.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "aerobif/version.hpp"

namespace aerobif {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr int kLeadingEigenvalues = 6;



json complex_list(const cont::CVec& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back({v[i].real(), v[i].imag()});
  return a;
}

/// A warning of an equilibrium branch as the run's list (and stderr) words it.
std::string branch_warning(const cont::Branch& branch, const std::string& w) {
  return fmt::format("branch {}: {}", branch.id, w);
}

/// A CSV field: quoted (quotes doubled) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string r = "\"";
  for (char c : s) r += c == '"' ? std::string("\"\"") : std::string(1, c);
  return r + "\"";
}

/// A number for a CSV cell: shortest round-trip, empty when not finite (not computed there).
std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

}  // namespace

std::vector<std::string> participation_groups(const ModelInstance& model) {
  std::vector<std::string> groups;
  if (model.describe_mode) {
    const cont::CVec probe = cont::CVec::Ones(static_cast<int>(model.state_names.size()));
    for (const auto& [k, v] : model.describe_mode(probe))
      if (k.rfind("share_", 0) == 0) groups.push_back(k.substr(6));
    return groups;
  }
  return model.state_names;
}

std::vector<double> participation_shares(const ModelInstance& model, const cont::CVec& q) {
  std::vector<double> shares;
  if (model.describe_mode) {
    for (const auto& [k, v] : model.describe_mode(q))
      if (k.rfind("share_", 0) == 0) shares.push_back(v);
    return shares;
  }
  const double total = q.squaredNorm();
  for (int i = 0; i < q.size(); ++i) shares.push_back(total > 0 ? std::norm(q[i]) / total : std::nan(""));
  return shares;
}

cont::Complex reported_multiplier(const cont::po::PeriodicSpecialPoint& sp) {
  if (sp.type != cont::PointType::UZ && sp.type != cont::PointType::EP) return sp.multiplier;
  const cont::po::FloquetResult& f = sp.point.floquet;
  if (!f.ok) return {std::nan(""), std::nan("")};
  for (int i = 0; i < f.multipliers.size(); ++i)  // sorted by decreasing modulus: the first non-trivial
    if (i != f.trivial) return f.multipliers[i];
  return {std::nan(""), std::nan("")};
}

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::running: return "running";
    case RunStatus::complete: return "complete";
    case RunStatus::partial: return "partial";
  }
  return "partial";
}

/// Everything a diagram run writes: removed at the start of the next one.
const RunLayout kDiagramLayout{
    {"manifest.toml", "diagram.json", "special_points.csv", "diagram.png", "diagram.svg", "log.txt"},
    {"branches", "orbits"},
    {"verify-"}};  // the default homes of `aerobif verify RUN/LABEL`: they checked the old diagram

RunDirectory::RunDirectory(fs::path dir, const CaseSpec& spec, const ModelInstance& model,
                           int free_param, bool force, const std::vector<std::string>& argv)
    : lock_(dir, kDiagramLayout, force, "--out", joined_command(argv)),
      dir_(std::move(dir)), spec_(spec), model_(model), free_(free_param) {
  log_ = OutputFile(dir_ / "log.txt");
  write_results({}, {}, RunStatus::running, {});
}

void RunDirectory::log(const std::string& line) {
  log_ << line << '\n';
  log_.flush();
}

OutputFile& RunDirectory::table_for(const cont::Branch& branch) {
  auto& slot = tables_[branch.id];
  if (!slot.is_open() && !written_.count(branch.id)) {
    slot = OutputFile(dir_ / "branches" / fmt::format("{}.csv", branch.id));
    OutputFile& out = slot;
    out << "step,label,type," << model_.param_names[free_] << ",arclength";
    for (const auto& s : model_.state_names) out << ',' << s;
    for (const auto& m : model_.monitor_names) out << ',' << m;
    out << ",n_unstable,stable";
    for (int k = 1; k <= kLeadingEigenvalues; ++k) out << ",re_lambda" << k << ",im_lambda" << k;
    out << '\n';
    written_[branch.id] = 0;
  }
  return slot;
}

void RunDirectory::write_row(OutputFile& out, const cont::Branch& branch, std::size_t row) {
  const cont::Point& pt = branch.points[row];
  out << row << ',' << pt.label << ',' << (pt.label.empty() ? "" : std::string(cont::to_string(pt.type)))
      << ',' << fmt::format("{},{}", pt.p, pt.arclength);
  for (int i = 0; i < pt.u.size(); ++i) out << fmt::format(",{}", pt.u[i]);
  cont::Vec params = model_.params;
  params[free_] = pt.p;
  cont::Vec mon;
  model_.monitors(pt.u, params, mon);
  for (int i = 0; i < mon.size(); ++i) out << fmt::format(",{}", mon[i]);
  out << ',' << pt.n_unstable << ',' << (pt.stable ? 1 : 0);
  for (int k = 0; k < kLeadingEigenvalues; ++k) {
    if (k < pt.eigenvalues.size())
      out << fmt::format(",{},{}", pt.eigenvalues[k].real(), pt.eigenvalues[k].imag());
    else
      out << ",,";
  }
  out << '\n';
}

void RunDirectory::stream_points(const cont::Branch& branch) {
  OutputFile& out = table_for(branch);
  std::size_t& done = written_[branch.id];
  for (; done + 1 < branch.points.size(); ++done) write_row(out, branch, done);
  out.flush();
}

void RunDirectory::finish_branch(const cont::Branch& branch) {
  OutputFile& out = table_for(branch);
  std::size_t& done = written_[branch.id];
  for (; done < branch.points.size(); ++done) write_row(out, branch, done);
  out.close();
  // What the continuer noticed but did not report as a point (a test function that jumped without
  // vanishing): said once, as the branch ends, since the commands' own lists do not carry them.
  for (const std::string& w : branch.warnings) {
    log("warning: " + branch_warning(branch, w));
    fmt::print(stderr, "aerobif: warning: {}\n", branch_warning(branch, w));
  }
}

void RunDirectory::write_results(const std::vector<cont::Branch>& branches,
                                 const std::vector<cont::po::PeriodicBranch>& periodic, RunStatus status,
                                 const std::vector<std::string>& warnings) {
  const std::string& pname = model_.param_names[free_];
  json doc;
  doc["parameter"] = pname;
  doc["states"] = model_.state_names;
  doc["monitors"] = model_.monitor_names;
  json units = json::object();
  units[pname] = model_.unit_of(pname);
  for (const auto& s : model_.state_names) units[s] = model_.unit_of(s);
  for (const auto& m : model_.monitor_names) units[m] = model_.unit_of(m);
  doc["units"] = units;
  doc["model"] = model_.kind;
  doc["default_measure"] = spec_.plot.measure.empty() ? model_.default_measure : spec_.plot.measure;
  doc["plot_units"] = spec_.plot.units;
  doc["status"] = to_string(status);
  // The run's list holds the equilibrium branches' warnings too (each also in its branch).
  std::vector<std::string> all_warnings = warnings;
  for (const cont::Branch& br : branches)
    for (const std::string& w : br.warnings)
      if (std::find(all_warnings.begin(), all_warnings.end(), branch_warning(br, w)) == all_warnings.end())
        all_warnings.push_back(branch_warning(br, w));
  doc["warnings"] = all_warnings;
  doc["aerobif_version"] = version();
  doc["aerobif_commit"] = git_commit();
  cont::Vec params = model_.params, mon;
  auto monitors_of = [&](const cont::Point& pt) {
    params[free_] = pt.p;
    model_.monitors(pt.u, params, mon);
    json m = json::object();
    for (std::size_t i = 0; i < model_.monitor_names.size(); ++i)
      m[model_.monitor_names[i]] = number_or_null(mon[static_cast<int>(i)]);
    return m;
  };
  json jbranches = json::array();
  // special_points.csv: one row per special point of every branch (docs/outputs.md).
  const std::vector<std::string> groups = participation_groups(model_);
  std::string sp_text = "label,type,branch,kind,row," + csv_field(pname) +
                        ",located,bracket_lo,bracket_hi,omega,period,first_lyapunov,criticality,n_unstable,"
                        "multiplier_re,multiplier_im";
  for (const std::string& g : groups) sp_text += ",share_" + csv_field(g);
  sp_text += ",reason\n";
  const std::string no_shares(groups.size(), ',');
  for (const cont::Branch& br : branches) {
    json jb;
    jb["id"] = br.id;
    jb["kind"] = br.kind;
    jb["from"] = br.from;
    // The equilibrium continuer counts its point budget a regular end; the branch goes on past it.
    jb["complete"] = br.complete && br.stop_reason != "max_points reached";
    jb["stop_reason"] = br.stop_reason;
    jb["warnings"] = br.warnings;
    json pts = json::array();
    for (const cont::Point& pt : br.points) {
      json jp;
      jp["p"] = pt.p;
      jp["u"] = vec_json(pt.u);
      jp["stable"] = pt.stable;
      jp["n_unstable"] = pt.n_unstable;
      jp["monitors"] = monitors_of(pt);
      if (!pt.label.empty()) jp["label"] = pt.label;
      pts.push_back(std::move(jp));
    }
    jb["points"] = std::move(pts);
    json specials = json::array();
    for (const cont::SpecialPoint& sp : br.special) {
      json js;
      js["label"] = sp.label;
      js["type"] = std::string(cont::to_string(sp.type));
      js["p"] = sp.point.p;
      js["u"] = vec_json(sp.point.u);
      js["row"] = sp.row;
      js["located"] = std::string(cont::to_string(sp.located));
      js["bracket"] = {number_or_null(sp.bracket.lo), number_or_null(sp.bracket.hi)};
      js["stable"] = sp.point.stable;
      js["n_unstable"] = sp.point.n_unstable;
      js["monitors"] = monitors_of(sp.point);
      js["eigenvalues"] = complex_list(sp.point.eigenvalues);
      if (sp.type == cont::PointType::HB) {
        js["omega"] = number_or_null(sp.omega);
        js["l1"] = number_or_null(sp.first_lyapunov);
        js["criticality"] = sp.criticality;
      }
      if (sp.critical_vectors.size() > 0) {
        json vs = json::array();
        for (int c = 0; c < sp.critical_vectors.cols(); ++c)
          vs.push_back({{"re", vec_json(sp.critical_vectors.col(c).real())},
                        {"im", vec_json(sp.critical_vectors.col(c).imag())}});
        js["critical_vectors"] = std::move(vs);
      }
      if (model_.describe_mode && sp.critical_vectors.cols() > 0 &&
          (sp.type == cont::PointType::HB || sp.type == cont::PointType::LP)) {
        json mode = json::object();
        for (const auto& [k, v] : model_.describe_mode(sp.critical_vectors.col(0))) mode[k] = v;
        js["critical_mode"] = std::move(mode);
      }
      if (sp.switch_tangent.size() > 0) js["switch_tangent"] = vec_json(sp.switch_tangent);
      if (!sp.note.empty()) js["note"] = sp.note;
      specials.push_back(std::move(js));
      const bool hopf = sp.type == cont::PointType::HB;
      sp_text += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},,", sp.label, cont::to_string(sp.type), br.id,
                             br.kind, sp.row, csv_number(sp.point.p), cont::to_string(sp.located),
                             csv_number(sp.bracket.lo), csv_number(sp.bracket.hi), hopf ? csv_number(sp.omega) : "",
                             hopf && sp.omega > 0 ? csv_number(2 * std::numbers::pi / sp.omega) : "",
                             hopf ? csv_number(sp.first_lyapunov) : "", csv_field(sp.criticality),
                             sp.point.n_unstable);
      // The critical eigenvector's shares (HB, LP): the columns' definition is the model's (docs/outputs.md).
      if ((hopf || sp.type == cont::PointType::LP) && sp.critical_vectors.cols() > 0) {
        for (double v : participation_shares(model_, sp.critical_vectors.col(0))) sp_text += "," + csv_number(v);
      } else {
        sp_text += no_shares;
      }
      sp_text += "," + csv_field(sp.note) + "\n";
    }
    jb["special"] = std::move(specials);
    jbranches.push_back(std::move(jb));
  }
  for (const cont::po::PeriodicBranch& br : periodic) {
    json jb;
    jb["id"] = br.id;
    jb["kind"] = "periodic";
    jb["from"] = br.from;
    jb["complete"] = br.complete;
    jb["stop_reason"] = br.stop_reason;
    jb["warnings"] = br.warnings;
    auto extremes = [&](const cont::po::PeriodicPoint& pt, json& into) {
      const OrbitSummary sum = summarize_orbit(pt.orbit, model_, free_);
      into["p"] = pt.orbit.p;
      into["period"] = pt.orbit.T;
      // null where the multipliers are too inaccurate to tell (the branch's warnings say where).
      into["stable"] = pt.stability_known ? json(pt.stable) : json(nullptr);
      into["n_unstable"] = pt.stability_known ? json(pt.n_unstable) : json(nullptr);
      into["min"] = vec_json(sum.min);
      into["max"] = vec_json(sum.max);
      json m = json::object();
      for (std::size_t i = 0; i < model_.monitor_names.size(); ++i)
        m[model_.monitor_names[i]] = {{"min", number_or_null(sum.mon_min[static_cast<int>(i)])},
                                      {"max", number_or_null(sum.mon_max[static_cast<int>(i)])}};
      into["monitors"] = std::move(m);
      json mods = json::array();
      for (int i = 0; i < pt.floquet.multipliers.size(); ++i) mods.push_back(number_or_null(std::abs(pt.floquet.multipliers[i])));
      into["multipliers_abs"] = std::move(mods);
      into["trivial_multiplier_error"] = number_or_null(pt.floquet.trivial_error);
    };
    json pts = json::array();
    for (const cont::po::PeriodicPoint& pt : br.points) {
      json jp;
      extremes(pt, jp);
      if (!pt.label.empty()) jp["label"] = pt.label;
      pts.push_back(std::move(jp));
    }
    jb["points"] = std::move(pts);
    json specials = json::array();
    for (const cont::po::PeriodicSpecialPoint& sp : br.special) {
      json js;
      js["label"] = sp.label;
      js["type"] = std::string(cont::to_string(sp.type));
      extremes(sp.point, js);
      js["row"] = sp.row;
      js["located"] = std::string(cont::to_string(sp.located));
      js["bracket"] = {number_or_null(sp.bracket.lo), number_or_null(sp.bracket.hi)};
      const cont::Complex mu = reported_multiplier(sp);
      js["multiplier"] = {number_or_null(mu.real()), number_or_null(mu.imag())};
      js["multipliers"] = complex_list(sp.point.floquet.multipliers);
      js["orbit_file"] = fmt::format("orbits/{}.csv", sp.label);
      // The collocation representation itself, so that a run can restart from this label.
      const cont::po::Orbit& o = sp.point.orbit;
      json nodes = json::array();
      for (int c = 0; c < o.nodes(); ++c) nodes.push_back(vec_json(o.U.col(c)));
      js["orbit"] = {{"mesh", vec_json(o.mesh)}, {"ncol", o.m}, {"period", o.T}, {"nodes", std::move(nodes)}};
      if (!sp.note.empty()) js["note"] = sp.note;
      specials.push_back(std::move(js));
      sp_text += fmt::format("{},{},{},periodic,{},{},{},{},{},,{},,,{},{},{}{},{}\n", sp.label, cont::to_string(sp.type),
                             br.id, sp.row, csv_number(sp.point.orbit.p), cont::to_string(sp.located),
                             csv_number(sp.bracket.lo), csv_number(sp.bracket.hi), csv_number(sp.point.orbit.T),
                             sp.point.stability_known ? std::to_string(sp.point.n_unstable) : std::string(),
                             csv_number(mu.real()), csv_number(mu.imag()), no_shares, csv_field(sp.note));
    }
    jb["special"] = std::move(specials);
    jbranches.push_back(std::move(jb));
  }
  doc["branches"] = std::move(jbranches);
  write_atomically(dir_ / "diagram.json", doc.dump(1));
  write_atomically(dir_ / "special_points.csv", sp_text);
}

std::string resolved_case_text(const CaseSpec& spec, const ModelInstance& instance) {
  toml::table root;
  toml::table model;
  if (!spec.model.builtin.empty()) model.insert("builtin", spec.model.builtin);
  else {
    toml::array states;
    for (const auto& s : instance.state_names) states.push_back(s);
    model.insert("states", states);
  }
  toml::table params;
  for (std::size_t i = 0; i < instance.param_names.size(); ++i)
    params.insert(instance.param_names[i], instance.params[static_cast<int>(i)]);
  model.insert("parameters", params);
  if (spec.model.builtin.empty()) {
    toml::table eqs;
    for (const auto& [s, e] : spec.model.equations) eqs.insert(s, e);
    model.insert("equations", eqs);
    add_user_monitors_and_units(model, spec.model);
  } else {
    toml::table opts;
    for (const auto& [k, v] : instance.options) opts.insert(k, *toml::parse("v = " + v).get("v"));
    model.insert("options", opts);
  }
  root.insert("model", model);
  const auto& c = spec.continuation;
  const cont::Settings& s = c.settings;
  toml::table ct;
  ct.insert("parameter", c.parameter);
  ct.insert("range", toml::array{c.lo, c.hi});
  toml::table start;
  for (std::size_t i = 0; i < instance.state_names.size(); ++i) {
    double v = 0.0;
    for (const auto& [n, x] : c.start)
      if (n == instance.state_names[i]) v = x;
    start.insert(instance.state_names[i], v);
  }
  ct.insert("start", start);
  ct.insert("ds", s.ds);
  if (c.direction != 0) ct.insert("direction", c.direction > 0 ? "up" : "down");
  ct.insert("ds_min", s.ds_min);
  ct.insert("ds_max", s.ds_max);
  ct.insert("max_points", s.max_points);
  ct.insert("tolerance", s.tolerance);
  toml::array at;
  for (double v : s.at) at.push_back(v);
  ct.insert("at", at);
  toml::table per;
  per.insert("enabled", spec.periodic.enabled);
  per.insert("ntst", spec.periodic.ntst);
  per.insert("ncol", spec.periodic.ncol);
  per.insert("max_points", spec.periodic.max_points);
  // The steps' defaults depend on the starting period: written once resolved (see cmd_diagram).
  if (spec.periodic.ds) per.insert("ds", *spec.periodic.ds);
  if (spec.periodic.ds_min) per.insert("ds_min", *spec.periodic.ds_min);
  if (spec.periodic.ds_max) per.insert("ds_max", *spec.periodic.ds_max);
  if (spec.periodic.direction != 0) per.insert("direction", spec.periodic.direction > 0 ? "up" : "down");
  const auto range = spec.periodic.range.value_or(std::make_pair(c.lo, c.hi));
  per.insert("range", toml::array{range.first, range.second});
  ct.insert("periodic", per);
  root.insert("continuation", ct);
  root.insert("plot", plot_settings_table(spec.plot, instance.default_measure));
  std::ostringstream os;
  os << toml_text(root);
  return os.str();
}

void RunDirectory::write_manifest(const std::vector<std::string>& argv) {
  std::ostringstream os;
  os << "# Resolved case written by aerobif " << version() << " (commit " << git_commit() << ") on " << now_iso() << "\n";
  os << "# source: " << spec_.path << "\n# command:";
  for (const auto& a : argv) os << ' ' << a;
  os << "\n# Re-run exactly this case with: aerobif diagram manifest.toml\n\n"
     << resolved_case_text(spec_, model_) << "\n";
  write_atomically(dir_ / "manifest.toml", os.str());
}

}  // namespace aerobif
