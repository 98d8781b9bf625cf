// What `aerobif sweep` writes of its campaign: sweep.json (curves, their points and special
// points, every member of a family) and manifest.toml (the case as resolved plus [sweep]).
#include "aerobif/campaigns/sweep_report.hpp"

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include "aerobif/rundir/output_files.hpp"
#include "aerobif/rundir/run_directory.hpp"
#include "aerobif/version.hpp"

namespace aerobif {
using nlohmann::json;

namespace {

json complex_list(const cont::CVec& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back({v[i].real(), v[i].imag()});
  return a;
}

json point_json(const cont::CurvePoint& pt) {
  json j;
  j["p"] = {pt.pa, pt.pb};
  j["u"] = vec_json(pt.u);
  j["omega"] = number_or_null(pt.data.omega);
  j["l1"] = number_or_null(pt.data.l1);
  j["n_unstable_other"] = pt.data.n_unstable_other;
  j["stable_elsewhere"] = pt.data.n_unstable_other == 0;
  j["arclength"] = pt.arclength;
  if (std::isfinite(pt.data.period)) {  // fold-of-cycles (LPC) curves: the cycle's period and extremes
    j["period"] = pt.data.period;
    j["min"] = vec_json(pt.data.min);
    j["max"] = vec_json(pt.data.max);
  }
  if (!pt.label.empty()) j["label"] = pt.label;
  return j;
}

json curve_json(const cont::Curve& c, const SweepMember& m) {
  json j;
  j["id"] = c.id;
  // `kind`, as a branch's in diagram.json: what the curve is the locus of (HB, LP, LPC points).
  // `type` is the same word kept for the scripts written before `kind` (docs/outputs.md).
  j["kind"] = std::string(cont::to_string(c.type));
  j["type"] = j["kind"];
  j["from"] = c.from;
  j["complete"] = c.complete;
  j["closed"] = c.closed;
  j["stop_reason"] = c.stop_reason;
  j["csv"] = fmt::format("{}curves/{}.csv", m.rel, c.id);
  json pts = json::array();
  for (const auto& pt : c.points) pts.push_back(point_json(pt));
  j["points"] = std::move(pts);
  json sps = json::array();
  for (const auto& sp : c.special) {
    json s = point_json(sp.point);
    s.erase("arclength");
    s["label"] = sp.label;
    s["type"] = std::string(cont::to_string(sp.type));
    s["row"] = sp.row;
    s["located"] = std::string(cont::to_string(sp.located));
    s["bracket"] = {number_or_null(sp.bracket.lo), number_or_null(sp.bracket.hi)};
    s["eigenvalues"] = complex_list(sp.point.data.eigenvalues);
    if (!sp.note.empty()) s["note"] = sp.note;
    sps.push_back(std::move(s));
  }
  j["special"] = std::move(sps);
  // Test functions that changed sign (or counts that changed) where the point's defining
  // condition does not hold: a pole, a jump, eigenvalues colliding off the axis. Not points.
  json dis = json::array();
  for (const auto& d : c.discontinuities)
    dis.push_back({{"tested", std::string(cont::to_string(d.tested))},
                   {"p", {d.pa, d.pb}},
                   {"arclength", d.arclength},
                   {"note", d.note}});
  j["discontinuities"] = std::move(dis);
  return j;
}

/// The results of one member: diagrams and curves (the part "members" repeats per member).
json member_json(const SweepMember& m) {
  json j;
  json ds = json::array();
  for (const auto& d : m.diagrams)
    ds.push_back({{"dir", d.dir}, {"value", d.value}, {"seed", d.seed}, {"found", d.found}, {"complete", d.complete}});
  j["diagrams"] = std::move(ds);
  json cs = json::array();
  for (const auto& c : m.curves) cs.push_back(curve_json(c, m));
  j["curves"] = std::move(cs);
  return j;
}

std::string member_status(const SweepMember& m) {
  if (m.failed) return "failed";
  if (m.state != "done") return m.state;
  return m.complete ? "complete" : "partial";
}

}  // namespace

void write_sweep_json(const SweepJob& job) {
  const ModelInstance& m = job.probe;
  const SweepMember& first = job.members.front();
  const std::string& na = m.param_names[first.pa];
  const std::string& nb = m.param_names[first.pb];
  json doc;
  doc["parameters"] = {na, nb};
  // Every "p" of the file (points, special points, discontinuities) is a pair in this order:
  // [p_a, p_b] = [continuation.parameter, sweep.parameter].
  doc["p_order"] = {na, nb};
  doc["states"] = m.state_names;
  json units = json::object();
  units[na] = m.unit_of(na);
  units[nb] = m.unit_of(nb);
  for (const auto& s : m.state_names) units[s] = m.unit_of(s);
  doc["units"] = units;
  doc["ranges"] = {{job.spec.continuation.lo, job.spec.continuation.hi}, {job.spec.sweep.lo, job.spec.sweep.hi}};
  doc["model"] = m.kind;
  doc["plot_units"] = job.spec.plot.units;
  doc["aerobif_version"] = version();
  doc["aerobif_commit"] = git_commit();
  std::vector<std::string> warnings;
  bool complete = true, running = false;
  for (const auto& mem : job.members) {
    for (const auto& w : mem.warnings) warnings.push_back(job.family ? fmt::format("member {} ({}): {}", mem.index, mem.name(), w) : w);
    complete = complete && mem.complete && !mem.failed;
    running = running || mem.state != "done";
  }
  doc["status"] = running && !job.ended ? "running" : complete && !running ? "complete" : "partial";
  doc["warnings"] = warnings;
  if (job.family) {
    json fam = json::object();
    for (const auto& [name, values] : job.spec.sweep.family) fam[name] = values;
    doc["family"] = std::move(fam);
    json members = json::array();
    for (std::size_t i = 0; i < job.members.size(); ++i) {
      const SweepMember& mem = job.members[i];
      json jm = member_json(mem);
      json set = json::object();
      for (const auto& [k, v] : mem.set) set[k] = v;
      jm["set"] = std::move(set);
      jm["index"] = mem.index;
      jm["dir"] = mem.rel.empty() ? "." : mem.rel.substr(0, mem.rel.size() - 1);
      jm["status"] = member_status(mem);
      jm["warnings"] = mem.warnings;
      jm["seconds"] = number_or_null(job.elapsed[i]);
      members.push_back(std::move(jm));
    }
    doc["members"] = std::move(members);
  } else {
    const json jm = member_json(first);
    doc["diagrams"] = jm["diagrams"];
    doc["curves"] = jm["curves"];
    doc["seconds"] = number_or_null(job.elapsed[0]);
  }
  write_atomically(job.dir / "sweep.json", doc.dump(1));
}

void write_sweep_manifest(const SweepJob& job, const std::vector<std::string>& argv) {
  const SweepSpec& sw = job.spec.sweep;
  const cont::CurveSettings& cs = sw.curve;
  toml::table t;
  t.insert("parameter", sw.parameter);
  t.insert("range", toml::array{sw.lo, sw.hi});
  toml::array seeds;
  for (double v : sw.seeds) seeds.push_back(v);
  t.insert("seeds", seeds);
  if (!sw.family.empty()) {
    toml::table fam;
    for (const auto& [name, values] : sw.family) {
      toml::array a;
      for (double v : values) a.push_back(v);
      fam.insert(name, a);
    }
    t.insert("family", fam);
  }
  t.insert("ds", cs.ds);
  t.insert("ds_min", cs.ds_min);
  t.insert("ds_max", cs.ds_max);
  t.insert("max_points", cs.max_points);
  t.insert("tolerance", cs.tolerance);
  toml::table root;
  root.insert("sweep", t);
  std::ostringstream os;
  os << "# Resolved case written by aerobif " << version() << " (commit " << git_commit() << ") on " << now_iso() << "\n";
  os << "# source: " << job.spec.path << "\n# command:";
  for (const auto& a : argv) os << ' ' << a;
  os << "\n# Re-run exactly this sweep with: aerobif sweep manifest.toml\n\n"
     << resolved_case_text(job.spec, job.probe) << "\n\n" << toml_text(root) << "\n";
  write_atomically(job.dir / "manifest.toml", os.str());
}

}  // namespace aerobif
