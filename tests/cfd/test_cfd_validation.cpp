// Validation of the steady Euler solver through `aerobif cfd` (issue 6; cfd/README.md "Validation"):
// a finite wing against lifting-surface theory (Helmbold with Prandtl-Glauert), the numerical drag
// of the NACA 0012 at M = 0.5 under refinement (exact CD = 0: it must fall at about second order),
// the Goland wing's geometry at M = 0.7, the transonic NACA 0012 on a fine slab (targets.md bands).
// The default case runs a coarse wing in ~25 s; the others are doctest cases marked skip, run by
// ctest -L long (tests/CMakeLists.txt) into BUILD/long-runs/.
// Run: build/tests/test_cfd -ts=cfd-validation            (long: -ts=cfd-validation-long --no-skip)
#include <doctest/doctest.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "tests/approx_rel.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct CaseRun {
  int code = -1;  ///< exit code: 0 converged, 3 stopped early
  json forces;    ///< DIR/forces.json
  fs::path dir;
};

/// Runs `aerobif cfd models/cases/CASE.toml --out DIR SETS --quiet`, DIR under the long-run directory.
CaseRun run_case(const std::string& case_name, const std::string& out_name, const std::string& sets = "") {
  CaseRun r;
  r.dir = fs::path(AEROBIF_LONG_RUNS_DIR) / out_name;
  fs::remove_all(r.dir);
  fs::create_directories(r.dir.parent_path());
  const std::string cmd = fmt::format("\"{}\" cfd \"{}/models/cases/{}.toml\" --out \"{}\" {} --quiet 2> \"{}\"",
                                      AEROBIF_CFD_BINARY, AEROBIF_SOURCE_DIR, case_name, r.dir.string(), sets,
                                      (r.dir.parent_path() / (out_name + ".stderr")).string());
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  r.code = WEXITSTATUS(status);
  REQUIRE(fs::exists(r.dir / "forces.json"));
  r.forces = json::parse(std::ifstream(r.dir / "forces.json"));
  return r;
}

/// Helmbold's lifting-surface formula with the Prandtl-Glauert factor, per radian:
/// CL_alpha = 2 pi A / (2 + sqrt(A^2 beta^2 + 4)), beta = sqrt(1 - M^2) (the section slope 2 pi).
double helmbold_cl_alpha(double aspect_ratio, double mach) {
  const double beta = std::sqrt(1 - mach * mach);
  return 2 * std::numbers::pi * aspect_ratio / (2 + std::sqrt(aspect_ratio * aspect_ratio * beta * beta + 4));
}

/// The span loading of a half wing: strips from the root to the tip that add up to the semi-span and
/// to CL (so the reference area is semi-span x chord), cl falling monotonically from the root to 90 %
/// of the semi-span, and the tip station (the half strip at the tip) below half the root's cl.
/// (Between 90 % and the tip the strip next to the tip can rise again: the suction of the flow
/// around the flat tip cap's sharp edge, on a strip a few hundredths of a chord wide.)
void check_span_loading(const json& j, double semi_span, double chord) {
  const json& s = j["span_loading"];
  REQUIRE(s.size() >= 3);
  double width = 0, lift = 0;
  for (const json& st : s) {
    width += st["width"].get<double>();
    lift += st["cl"].get<double>() * st["chord"].get<double>() * st["width"].get<double>();
    CHECK(st["chord"].get<double>() == doctest::Approx(chord).epsilon(1e-9));
  }
  CHECK(width == doctest::Approx(semi_span).epsilon(1e-9));
  CHECK(j["reference"]["area"].get<double>() == doctest::Approx(semi_span * chord).epsilon(1e-4));
  CHECK(lift / (semi_span * chord) == doctest::Approx(j["CL"].get<double>()).epsilon(1e-4));
  CHECK(s.front()["y"].get<double>() == 0.0);
  CHECK(s.back()["y"].get<double>() == doctest::Approx(semi_span).epsilon(1e-12));
  const double cl_root = s.front()["cl"].get<double>(), cl_tip = s.back()["cl"].get<double>();
  std::string loading;
  for (const json& st : s) loading += fmt::format(" {:.3f}:{:.4f}", st["y"].get<double>() / semi_span, st["cl"].get<double>());
  MESSAGE("span loading (y / semi-span: cl):" << loading);
  CHECK(cl_root > 0);
  CHECK(cl_tip < 0.5 * cl_root);
  for (std::size_t k = 1; k < s.size() && s[k]["y"].get<double>() <= 0.9 * semi_span; ++k)
    CHECK(s[k]["cl"].get<double>() < s[k - 1]["cl"].get<double>());
}

/// One NACA 0012 M = 0.5 slab of notebooks-data/cfd_refinement.sh: level k is 2^k times the
/// 96 x 12 O-grid (first height 4e-3 / 2^k, growth 1.15^(2 / 2^k), far-field triangles
/// 2 pi 25 / (24 2^k) chords); level 1 is the CI slab.
json refinement_level(int k) {
  const int r = 1 << k;
  const CaseRun run = run_case(
      "cfd-naca0012-m05", fmt::format("cfd-refinement-L{}", k),
      fmt::format("--set cfd.mesh.points_around={} --set cfd.mesh.o_grid_cells={} --set cfd.mesh.first_height={:.6g} "
                  "--set cfd.mesh.growth={:.6f} --set cfd.mesh.far_size={:.6g} "
                  "--set cfd.solver.max_iterations=40000 --set cfd.solver.residual_drop=1e-7",
                  96 * r, 12 * r, 4e-3 / r, std::pow(1.3225, 1.0 / r), 2 * std::numbers::pi * 25 / (24 * r)));
  CHECK(run.code == 0);
  MESSAGE(fmt::format("level {}: {} nodes, {} iterations ({:.0f} s) to {:.2e}: CL = {:.5f}, CD = {:.4e}", k,
                      run.forces["mesh"]["nodes"].get<int>(), run.forces["iterations"].get<int>(),
                      run.forces["seconds"].get<double>(), run.forces["residual_drop"].get<double>(),
                      run.forces["CL"].get<double>(), run.forces["CD"].get<double>()));
  return run.forces;
}

}  // namespace

TEST_CASE("cfd-validation: AR 6 wing at M 0.3 on a coarse mesh has CL within 5 percent of Helmbold" *
          doctest::test_suite("cfd-validation")) {
  // 64 x 10 O-grid, 8 + 4 layers, far field 15 chords: 24 589 nodes, ~1 000 iterations to 1e-5, ~25 s.
  // Measured CL = 0.1641, Helmbold 0.1632 (+0.6 %); the finer meshes of the long case give +1.7 % and -0.8 %.
  const CaseRun r = run_case("cfd-wing-ar6-m03", "cfd-wing-ar6-m03-coarse",
                             "--set cfd.mesh.points_around=64 --set cfd.mesh.o_grid_cells=10 "
                             "--set cfd.mesh.first_height=6e-3 --set cfd.mesh.growth=1.35 "
                             "--set cfd.mesh.far_field_radius=15 --set cfd.mesh.wing_layers=8 "
                             "--set cfd.mesh.beyond_layers=4 --set cfd.mesh.tip_clustering=0.5 --set cfd.solver.max_iterations=1500 "
                             "--set cfd.solver.residual_drop=1e-5");
  const double cl = r.forces["CL"].get<double>();
  const double helmbold = helmbold_cl_alpha(6, 0.3) * 2 * std::numbers::pi / 180;
  MESSAGE(fmt::format("{} iterations, drop {:.2e}: CL = {:.5f}, Helmbold {:.5f} ({:+.2f} %)", r.forces["iterations"].get<int>(),
                      r.forces["residual_drop"].get<double>(), cl, helmbold, 100 * (cl / helmbold - 1)));
  CHECK(r.code == 0);
  // 5 %: Helmbold's lifting-surface formula is itself a few percent from the exact inviscid wing, and this
  // coarse mesh adds its discretisation error (measured +0.36 %, CL 0.16380). Relative: Approx(...).epsilon(0.05) allowed ±36 %.
  CHECK_REL(cl, helmbold, 0.05);
  check_span_loading(r.forces, 3.0, 1.0);
}

// ---- long validation (ctest -L long; skipped in the default suite) ----

TEST_CASE("cfd-validation-long: AR 6 wing at M 0.3 has CL within 3 percent of Helmbold and the span loading falls to zero at the tip" *
          doctest::test_suite("cfd-validation-long") * doctest::skip()) {
  const CaseRun r = run_case("cfd-wing-ar6-m03", "cfd-wing-ar6-m03");
  const double cl = r.forces["CL"].get<double>();
  const double helmbold = helmbold_cl_alpha(6, 0.3) * 2 * std::numbers::pi / 180;  // 4.676 / rad: 0.16321
  MESSAGE(fmt::format("{} nodes, {} iterations ({:.0f} s), drop {:.2e}: CL = {:.5f}, Helmbold {:.5f} ({:+.2f} %), CD = {:.5f}",
                      r.forces["mesh"]["nodes"].get<int>(), r.forces["iterations"].get<int>(), r.forces["seconds"].get<double>(),
                      r.forces["residual_drop"].get<double>(), cl, helmbold, 100 * (cl / helmbold - 1), r.forces["CD"].get<double>()));
  CHECK(r.code == 0);
  CHECK(r.forces["residual_drop"].get<double>() <= 1e-8);  // the case's Newton finish (LU-SGS alone stalls at 1.4e-6)
  // 3 %: Helmbold's accuracy at AR 6 plus the mesh's (measured +1.7 % and -0.8 % on the finer meshes).
  // Relative: Approx(...).epsilon(0.03) allowed ±21 %.
  CHECK_REL(cl, helmbold, 0.03);
  check_span_loading(r.forces, 3.0, 1.0);
}

TEST_CASE("cfd-validation-long: NACA 0012 M 0.5 CD falls at second order on the coarsest slabs" *
          doctest::test_suite("cfd-validation-long") * doctest::skip()) {
  // Observed order p = log2(CD_k / CD_k+1) on the levels 0 -> 1 -> 2 of notebooks-data/cfd_refinement.md.
  // A second-order scheme gives p -> 2; on these coarse levels the limiter (frozen), the sharp trailing
  // edge and the fixed 25-chord far field move it by a few tenths, so p > 1.5 is what is asserted:
  // it separates second order from first order (p = 1) with room on both sides.
  const json l0 = refinement_level(0), l1 = refinement_level(1), l2 = refinement_level(2);
  const double p01 = std::log2(l0["CD"].get<double>() / l1["CD"].get<double>());
  const double p12 = std::log2(l1["CD"].get<double>() / l2["CD"].get<double>());
  MESSAGE(fmt::format("observed order of CD: {:.2f} (levels 0 -> 1), {:.2f} (1 -> 2)", p01, p12));
  CHECK(l0["CD"].get<double>() > l1["CD"].get<double>());
  CHECK(l1["CD"].get<double>() > l2["CD"].get<double>());
  CHECK(p01 > 1.5);
  CHECK(p12 > 1.5);
  for (const json* l : {&l1, &l2}) {  // CL stays in the published band (0.17-0.18)
    CHECK((*l)["CL"].get<double>() > 0.17);
    CHECK((*l)["CL"].get<double>() < 0.18);
  }
}

TEST_CASE("cfd-validation-long: Goland wing at M 0.7 converges with CL within 5 percent of Helmbold and the span loading falls to zero at the tip" *
          doctest::test_suite("cfd-validation-long") * doctest::skip()) {
  // 4 % parabolic arc, 6.096 m x 1.8288 m half wing (A = 6.67), alpha = 1 deg: Helmbold with
  // Prandtl-Glauert 5.847 / rad, CL = 0.10205. Measured 0.09901 (-3.0 %) at a drop of 1e-8 (Newton
  // from the limiter's freezing at ~2 050 iterations, 1e-8 by ~2 070; LU-SGS alone was at 4.2e-6
  // after 4 000). 5 %: the sharp leading edge on 96 points around loses some lift.
  const CaseRun r = run_case("cfd-goland-m07", "cfd-goland-m07");
  const double cl = r.forces["CL"].get<double>();
  const double helmbold = helmbold_cl_alpha(2 * 6.096 / 1.8288, 0.7) * std::numbers::pi / 180;
  MESSAGE(fmt::format("{} nodes, {} iterations ({:.0f} s), drop {:.2e}: CL = {:.5f}, Helmbold {:.5f} ({:+.2f} %), CD = {:.5f}",
                      r.forces["mesh"]["nodes"].get<int>(), r.forces["iterations"].get<int>(), r.forces["seconds"].get<double>(),
                      r.forces["residual_drop"].get<double>(), cl, helmbold, 100 * (cl / helmbold - 1), r.forces["CD"].get<double>()));
  CHECK(r.code == 0);
  CHECK(r.forces["converged"] == true);
  CHECK(r.forces["residual_drop"].get<double>() <= 1e-8);  // the case's Newton finish
  CHECK(cl > 0);
  CHECK_REL(cl, helmbold, 0.05);  // relative: Approx(...).epsilon(0.05) allowed ±54 %
  check_span_loading(r.forces, 6.096, 1.8288);
}
