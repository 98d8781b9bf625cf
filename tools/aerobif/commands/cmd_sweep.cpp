// `aerobif sweep CASE.toml [--out DIR] [--set NAME=VALUE] [--jobs N] [--quiet] [--no-plot]`
//   aerobif sweep models/cases/bt-sweep.toml            # Bogdanov-Takens normal form: HB and LP curves, BT
//   aerobif sweep models/cases/hgw-sweep-betaeta.toml   # HGW flutter boundary V(beta_eta) for three alpha0
// Writes DIR/sweep.json (mission.md), DIR/curves/<id>.csv, DIR/diagrams/<k>/ (the one-parameter
// diagrams), manifest.toml, log.txt and sweep.png/.svg; a family puts each member's curves and
// diagrams under DIR/members/<index>/.
#include "aerobif/commands/cmd_sweep.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "aerobif/input/case_file.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/rundir/output_files.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/progress.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"
#include "aerobif/rundir/stop_signals.hpp"
#include "aerobif/rundir/run_directory.hpp"
#include "aerobif/campaigns/sweep_job.hpp"
#include "aerobif/campaigns/sweep_run.hpp"
#include "aerobif/version.hpp"

namespace aerobif {
namespace fs = std::filesystem;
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

void write_manifest(const SweepJob& job, const std::vector<std::string>& argv) {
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


std::string describe_curve(const cont::Curve& c, const SweepMember& m) {
  const std::string& na = m.model.param_names[m.pa];
  const std::string& nb = m.model.param_names[m.pb];
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
  for (const auto& pt : c.points) {
    a0 = std::min(a0, pt.pa), a1 = std::max(a1, pt.pa);
    b0 = std::min(b0, pt.pb), b1 = std::max(b1, pt.pb);
  }
  std::string from;
  for (const auto& f : c.from) from += (from.empty() ? "" : ", ") + f;
  const std::string unit = m.model.unit_of(na);
  std::string s = fmt::format("curve {:<2} {} from {}: {} points, {} in [{:.6g}, {:.6g}], {} in [{:.6g}, {:.6g}]{}",
                              c.id, cont::to_string(c.type), from, c.points.size(), nb, b0, b1, na, a0, a1,
                              unit == "-" ? "" : " " + unit);
  std::string sp;
  for (const auto& x : c.special)
    if (x.type != cont::PointType::EP)
      sp += fmt::format("{}{} at ({:.8g}, {:.8g})", sp.empty() ? "" : ", ", x.label, x.point.pa, x.point.pb);
  if (!sp.empty()) s += "; " + sp;
  if (!c.complete) s += " [stopped early: " + c.stop_reason + "]";
  return s;
}

}  // namespace

int run_sweep(const SweepOptions& opt) {
  SweepJob job = prepare_sweep(opt.case_file, opt.set, opt.out_dir);

  // The input is sound: from here on results are written as they come.
  const RunDirectoryLock dir_lock(job.dir, {{"sweep.json", "sweep.png", "sweep.svg", "manifest.toml", "log.txt"},
                                            {"curves", "diagrams", "members"}},
                                  opt.force, "--out", joined_command(opt.argv));
  write_manifest(job, opt.argv);
  OutputFile log(job.dir / "log.txt");
  std::mutex lock;  // the members' results, sweep.json, the log and the terminal
  Progress progress(opt.quiet);
  auto prefix = [&](const SweepMember& m) {
    return job.family ? fmt::format("[member {}/{}: {}] ", m.index, job.members.size(), m.name()) : std::string();
  };
  SweepObserver obs;
  obs.progress = [&](const SweepMember& m, const std::string& text) {
    std::lock_guard<std::mutex> g(lock);
    progress.update(prefix(m) + text);
  };
  obs.message = [&](const SweepMember& m, const std::string& text) {
    std::lock_guard<std::mutex> g(lock);
    log << prefix(m) << text << '\n';
    log.flush();
    progress.message(prefix(m) + text);
  };
  obs.commit = [&](const std::function<void()>& change) {
    std::lock_guard<std::mutex> g(lock);
    change();
    write_sweep_json(job);
  };
  // A result that cannot be written (a full disk) ends the whole sweep: the first such error is
  // raised again once the workers have returned.
  std::exception_ptr output_error;
  std::atomic<bool> output_failed{false};
  obs.interrupted = [&] { return stop_requested() || output_failed.load(); };

  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min<int>(jobs, static_cast<int>(job.members.size()));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next++;
      if (i >= job.members.size()) return;
      SweepMember& m = job.members[i];
      const auto t0 = std::chrono::steady_clock::now();
      obs.commit([&] { m.state = "running"; });
      try {
        run_member(m, opt.argv, obs);
      } catch (const OutputError&) {
        std::lock_guard<std::mutex> g(lock);
        if (!output_error) output_error = std::current_exception();
        output_failed = true;
        return;
      } catch (const std::exception& e) {
        obs.commit([&] {
          m.failed = true;
          m.complete = false;
          m.warnings.push_back(fmt::format("internal error: {}", e.what()));
        });
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      obs.commit([&] {
        m.state = "done";
        job.elapsed[i] = seconds;
      });
      if (job.family)
        obs.message(m, fmt::format("done: {} curve{} in {:.1f} s", m.curves.size(), m.curves.size() == 1 ? "" : "s", seconds));
    }
  };
  {
    const StopSignals stop_signals;  // Ctrl-C, SIGTERM, SIGHUP: the members stop at their next point
    if (jobs <= 1) {
      worker();
    } else {
      std::vector<std::thread> threads;
      for (int k = 0; k < jobs; ++k) threads.emplace_back(worker);
      for (auto& t : threads) t.join();
    }
  }
  progress.finish();
  if (output_error) std::rethrow_exception(output_error);
  job.ended = true;
  write_sweep_json(job);

  bool complete = true, failed = false;
  std::vector<std::string> warnings;
  for (const SweepMember& m : job.members) {
    complete = complete && m.complete;
    failed = failed || m.failed;
    for (const auto& w : m.warnings) warnings.push_back(job.family ? fmt::format("member {} ({}): {}", m.index, m.name(), w) : w);
  }
  if (!opt.quiet) {
    std::size_t n = 0;
    for (const auto& m : job.members) n += m.curves.size();
    fmt::print("{} curve{} of {} in {}\n", n, n == 1 ? "" : "s", job.spec.name, job.dir.string());
    for (std::size_t i = 0; i < job.members.size(); ++i) {
      const SweepMember& m = job.members[i];
      std::string indent = "  ";
      if (job.family) {
        fmt::print("  member {} ({}): {:.1f} s\n", m.index, m.name(), job.elapsed[i]);
        indent = "    ";
      }
      for (const auto& d : m.diagrams) {
        std::string found;
        for (const auto& f : d.found) found += (found.empty() ? "" : ", ") + f;
        fmt::print("{}diagram {} at {} = {:g}: {}\n", indent, d.dir, m.model.param_names[m.pb], d.value,
                   found.empty() ? "no HB or LP" : found);
      }
      for (const auto& c : m.curves) fmt::print("{}{}\n", indent, describe_curve(c, m));
    }
  }
  for (const auto& m : job.members)
    for (const auto& c : m.curves) log << describe_curve(c, m) << '\n';
  if (opt.plot) {
    const std::string warn = run_plot_script("plot_sweep.py", plot_script_args(job.dir.string(), job.spec.plot, false));
    if (!warn.empty()) {
      warnings.push_back(warn);
      fmt::print(stderr, "aerobif: warning: {}\n", warn);
    } else if (!opt.quiet) {
      fmt::print("  plot: {}\n", (job.dir / "sweep.png").string());
    }
  }
  if (stop_requested()) {
    warnings.push_back(fmt::format("interrupted by {}: sweep.json holds the curves computed so far", stop_signal_name()));
    complete = false;
  }
  for (const auto& w : warnings) log << "warning: " << w << '\n';
  log.close();
  if (failed || !complete) {
    for (const auto& w : warnings)
      if (w.rfind("no plot", 0) != 0) fmt::print(stderr, "aerobif: warning: {}\n", w);
    return failed ? exit_internal : exit_partial;
  }
  return exit_ok;
}

}  // namespace aerobif
