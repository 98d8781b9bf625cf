// `aerobif cfd`: see cmd_cfd.hpp. The case file is read by cfd_case.cpp; this runs it.
#include "aerobif/cmd_cfd.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aerobif/cfd_case.hpp"
#include "aerobif/input_error.hpp"
#include "aerobif/output_files.hpp"
#include "aerobif/version.hpp"
#include "cfd/solver/forces.hpp"
#include "cfd/solver/output.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
namespace cm = cfd::mesh;
namespace cs = cfd::solver;

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint_cfd(int) { g_interrupted = true; }

json span_json(const cs::Forces& f) {
  json a = json::array();
  for (const cs::SpanStation& s : f.span)
    a.push_back({{"layer", s.layer}, {"y", s.y}, {"width", s.width}, {"chord", s.chord}, {"cl", s.cl},
                 {"cd", s.cd}, {"cm", s.cm}});
  return a;
}

}  // namespace

int run_cfd(const CfdOptions& opt) {
  const std::string& path = opt.case_file;
  std::string resolved;
  const CfdCase c = load_cfd_case(path, opt.set, &resolved);
  const fs::path dir = opt.out_dir.empty() ? fs::path("runs") / c.name : fs::path(opt.out_dir);
  const fs::path checkpoint = dir / "checkpoint.bin";
  if (opt.restart && !fs::exists(checkpoint))
    throw InputError(checkpoint.string(), "--restart", "no checkpoint to restart from");

  const auto t_start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };
  std::optional<cm::BuiltMesh> built;
  try {
    built.emplace(c.quasi_2d ? cm::build_slab_mesh(c.section, c.slab)
                             : cm::build_wing_mesh(c.section, cm::Planform(c.stations), c.wing));
  } catch (const cm::MeshError& e) {
    throw InputError(path, "cfd.mesh", e.what());
  }
  const double t_mesh = seconds();
  const cm::EdgeMesh& mesh = built->mesh;
  fs::create_directories(dir);
  write_atomically(dir / "case.toml", resolved);

  const cs::Level level(mesh);
  cs::SteadySolver solver(level, c.inf, c.residual, c.steady);
  solver.initialise_free_stream();
  if (opt.restart) {
    try {
      solver.read_checkpoint(checkpoint);
    } catch (const cs::CheckpointError& e) {
      throw InputError(checkpoint.string(), "--restart", e.what());
    }
  }
  if (!opt.quiet)
    fmt::print("{}: {} nodes, {} edges ({} layers), mesh {:.2f} s; M = {}, alpha = {} deg{}\n", c.name, mesh.n_nodes(),
               mesh.edges().size(), mesh.topology().layer_begin.size() - 1, t_mesh, c.inf.mach, c.inf.alpha_deg,
               opt.restart ? fmt::format(", restarted at iteration {}", solver.iteration()) : "");

  const bool append = opt.restart && fs::exists(dir / "history.csv");
  std::ofstream hist(dir / "history.csv", append ? std::ios::app : std::ios::trunc);
  if (!hist) throw InputError((dir / "history.csv").string(), "--out", "cannot write");
  if (!append) hist << "iteration,rho_l2,drop,CL,CD,CM,seconds\n";

  g_interrupted = false;
  std::signal(SIGINT, on_sigint_cfd);
  std::string stop_reason;
  int status = exit_ok;
  const double t_solve0 = seconds();
  const int it0 = solver.iteration();
  cs::Forces forces = cs::compute_forces(level, solver.state(), c.inf, c.ref);
  while (!solver.converged()) {
    if (solver.iteration() >= c.steady.max_iterations) {
      stop_reason = fmt::format("not converged: residual drop {:.3g} after max_iterations = {} (wanted {:.3g})",
                                solver.last_drop(), c.steady.max_iterations, c.steady.residual_drop);
      status = exit_partial;
      break;
    }
    if (g_interrupted) {
      stop_reason = fmt::format("interrupted at iteration {}", solver.iteration());
      status = exit_partial;
      break;
    }
    cs::IterationReport rep;
    try {
      rep = solver.iterate();
    } catch (const cs::DivergenceError& e) {
      stop_reason = fmt::format("{}; the last good checkpoint is kept ({})", e.what(),
                                fs::exists(checkpoint) ? checkpoint.string() : "none written yet");
      status = exit_partial;
      hist.flush();
      std::signal(SIGINT, SIG_DFL);
      fmt::print(stderr, "aerobif cfd: {}\n", stop_reason);
      return status;
    }
    forces = cs::compute_forces(level, solver.state(), c.inf, c.ref);
    hist << fmt::format("{},{:.9e},{:.9e},{:.9g},{:.9g},{:.9g},{:.4f}\n", rep.iteration, rep.rho_l2, rep.drop, forces.CL,
                        forces.CD, forces.CM, seconds() - t_solve0);
    hist.flush();
    if (!opt.quiet && (rep.iteration % c.print_every == 0 || rep.iteration == 1))
      fmt::print("  {:6d}  rho L2 {:.3e}  drop {:.3e}  CL {:.5f}  CD {:.5f}  CM {:.5f}{}\n", rep.iteration, rep.rho_l2,
                 rep.drop, forces.CL, forces.CD, forces.CM, rep.limiter_frozen ? "  (limiter frozen)" : "");
    if (!opt.quiet) std::fflush(stdout);
    if (rep.iteration % c.checkpoint_every == 0) solver.write_checkpoint(checkpoint);
  }
  std::signal(SIGINT, SIG_DFL);
  const double t_solve = seconds() - t_solve0;
  solver.write_checkpoint(checkpoint);
  cs::write_surface_cp(dir / "surface_cp.csv", level, solver.state(), c.inf);
  cs::write_solution_vtu(dir / "solution.vtu", level, solver.state(), c.inf);

  json j;
  j["case"] = path;
  j["aerobif_version"] = version();
  j["date"] = now_iso();
  j["mach"] = c.inf.mach;
  j["alpha_deg"] = c.inf.alpha_deg;
  j["CL"] = number_or_null(forces.CL);
  j["CD"] = number_or_null(forces.CD);
  j["CM"] = number_or_null(forces.CM);
  j["iterations"] = solver.iteration();
  j["residual_drop"] = number_or_null(solver.last_drop());
  j["converged"] = solver.converged();
  j["reference"] = {{"area", c.ref.area},
                    {"chord", c.ref.chord},
                    {"moment_center", {c.ref.moment_center.x(), c.ref.moment_center.y(), c.ref.moment_center.z()}}};
  j["mesh"] = {{"nodes", mesh.n_nodes()}, {"edges", mesh.edges().size()}, {"seconds", t_mesh}};
  j["seconds"] = t_solve;
  j["seconds_per_iteration"] = solver.iteration() > it0 ? t_solve / (solver.iteration() - it0) : 0.0;
  j["span_loading"] = span_json(forces);
  if (!stop_reason.empty()) j["stopped"] = stop_reason;
  write_atomically(dir / "forces.json", j.dump(2) + "\n");

  if (!opt.quiet)
    fmt::print("{} after {} iterations ({:.1f} s): CL = {:.5f}, CD = {:.5f}, CM = {:.5f}, residual drop {:.2e}\n"
               "written to {}\n",
               solver.converged() ? "converged" : "stopped", solver.iteration(), t_solve, forces.CL, forces.CD,
               forces.CM, solver.last_drop(), dir.string());
  if (!stop_reason.empty()) fmt::print(stderr, "aerobif cfd: warning: {}\n", stop_reason);
  return status;
}

}  // namespace aerobif
