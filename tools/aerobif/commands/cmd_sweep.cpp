// `aerobif sweep CASE.toml [--out DIR] [--set NAME=VALUE] [--jobs N] [--quiet] [--no-plot]`
//   aerobif sweep models/cases/bt-sweep.toml            # Bogdanov-Takens normal form: HB and LP curves, BT
//   aerobif sweep models/cases/hgw-sweep-betaeta.toml   # HGW flutter boundary V(beta_eta) for three alpha0
// Writes DIR/sweep.json (campaigns/sweep_report.cpp), DIR/curves/<id>.csv, DIR/diagrams/<k>/ (the one-parameter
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
#include "aerobif/campaigns/sweep_report.hpp"
#include "aerobif/campaigns/sweep_run.hpp"

namespace aerobif {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {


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
      // Named, in the order of the ranges above (p_b first): "BT1 at b2 = 0, b1 = 0".
      sp += fmt::format("{}{} at {} = {:.8g}, {} = {:.8g}", sp.empty() ? "" : ", ", x.label, nb, x.point.pb, na,
                        x.point.pa);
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
  write_sweep_manifest(job, opt.argv);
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
