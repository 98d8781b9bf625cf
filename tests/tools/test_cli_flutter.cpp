// `aerobif flutter`: an end-to-end run on an HGW case (2+2+2 modes; targets.md row 17) and the
// error paths of the [flutter] table (one line "FILE: KEY: reason", exit 2, nothing written).
#include <cmath>
#include <doctest/doctest.h>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using clitest::Scratch;

namespace {
const std::string kCase = R"([model]
builtin = "hgw"
[model.parameters]
zeta = 0.003
[model.options]
modes_v = 2
modes_w = 2
modes_phi = 2
[continuation]
parameter = "V"
range = [10.0, 25.0]
)";

void expect_bad(const std::string& name, const std::string& flutter_table, std::initializer_list<const char*> fragments,
                const std::string& extra = "") {
  CAPTURE(name);
  Scratch s("flutter-err-" + name);
  s.write("case.toml", kCase + flutter_table);
  const auto r = s.run("flutter case.toml --out run --quiet --no-plot " + extra);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const char* f : fragments) {
    CAPTURE(r.err);
    CHECK(r.err.find(f) != std::string::npos);
  }
  CHECK_FALSE(clitest::fs::exists(s.dir / "run"));
}
}  // namespace

TEST_SUITE("cli-flutter") {

TEST_CASE("flutter state_space on the HGW 2+2+2 case with zeta = 0.003 gives row 17: 18.18503 m/s omega 4.42662") {
  Scratch s("flutter-run");
  s.write("case.toml", kCase + "[flutter]\npoints = 61\n");
  const auto r = s.run("flutter case.toml --out run --no-plot");
  REQUIRE(r.code == 0);
  CHECK(r.out.find("18.18503") != std::string::npos);
  const auto doc = nlohmann::json::parse(clitest::slurp(s.dir / "run" / "flutter.json"));
  CHECK(doc["found"] == true);
  CHECK(std::abs(doc["V_F"].get<double>() - 18.18503) < 5e-6);
  CHECK(std::abs(doc["omega_F"].get<double>() - 4.42662) < 5e-6);
  CHECK(doc["flutter"]["mode_dominant"] == "phi");
  CHECK(doc["flutter"]["direction"] == "destabilising");
  CHECK(doc["modes"].size() == 6);
  CHECK(doc["flutter"]["participation"]["share_phi"].get<double>() > 0.9);
  // model_options typed as the case file types them, not as TOML text.
  CHECK(doc["model_options"]["modes_v"] == 2);
  CHECK(doc["model_options"]["trim"].is_boolean());
  CHECK(doc["model_options"]["preset"].is_string());
  // vg.csv in long form: one row per mode and speed, 6 modes x 61 speeds, after the header.
  const std::string csv = clitest::slurp(s.dir / "run" / "vg.csv");
  CHECK(clitest::line_count(csv) == 1 + 6 * 61);
  CHECK(csv.rfind("V,mode,g,f_hz,omega,k,dominant\n", 0) == 0);
  SUBCASE("the flutter mode's rows change the sign of g at V_F") {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    const int mode = doc["flutter"]["mode"];
    double g_below = NAN, g_above = NAN;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
      REQUIRE(f.size() == 7);
      if (std::stoi(f[1]) != mode) continue;
      CHECK(f[6] == "phi");
      const double V = std::stod(f[0]), g = std::stod(f[2]);
      if (V < doc["V_F"].get<double>()) g_below = g;
      else if (std::isnan(g_above)) g_above = g;
    }
    CHECK(g_below < 0);
    CHECK(g_above > 0);
  }
}

TEST_CASE("flutter --method k on the HGW case with 3+3+3 modes gives the full-Theodorsen 85.44 ft/s omega 3.38") {
  // targets.md, "Unsteady CFD ...": HGW L = 100 ft, beta_eta = 144, alpha0 = 0, full Theodorsen C(k),
  // k-method with 3+3 modes: 85.44 ft/s, 3.38 rad/s (the Spec's independent k-method). Measured:
  // 85.4438 ft/s, 3.38166 rad/s, k 0.118733 (2+2 modes: 85.4588 ft/s). Each to half a unit of its
  // last digit, the rounding of the reference.
  Scratch s("flutter-k");
  s.write("case.toml", kCase + "[flutter]\npoints = 80\nk_range = [0.05, 2.0]\n");
  const auto r = s.run("flutter case.toml --out run --no-plot --quiet --method k --set model.options.modes_v=3 "
                       "--set model.options.modes_w=3 --set model.options.modes_phi=3");
  REQUIRE(r.code == 0);
  const auto doc = nlohmann::json::parse(clitest::slurp(s.dir / "run" / "flutter.json"));
  CHECK(doc["method"] == "k");
  REQUIRE(doc["found"] == true);
  const double V = doc["V_F"].get<double>(), omega = doc["omega_F"].get<double>(), k = doc["k_F"].get<double>();
  MESSAGE("k-method 3+3+3: V_F " << V / 0.3048 << " ft/s, omega_F " << omega << " rad/s, k_F " << k);
  CHECK_REL(V / 0.3048, 85.44, aerobif_test::half_unit(85.44, 2));
  CHECK_REL(doc["V_F_ft_s"].get<double>(), V / 0.3048, 1e-12);
  CHECK_REL(omega, 3.38, aerobif_test::half_unit(3.38, 2));
  CHECK_REL(k, omega * 0.9144 / V, 1e-9);  // reduced frequency k = omega b / V, b = 0.9144 m
}

TEST_CASE("flutter table errors: unknown key and bad types and nonsense ranges exit 2") {
  expect_bad("unknown", "[flutter]\npointz = 3\n", {"case.toml", "flutter.pointz", "unknown key"});
  expect_bad("points-type", "[flutter]\npoints = \"many\"\n", {"flutter.points", "expected an integer"});
  expect_bad("points-small", "[flutter]\npoints = 1\n", {"flutter.points", "[2, 100000]"});
  expect_bad("range-empty", "[flutter]\nrange = [20.0, 10.0]\n", {"flutter.range", "lo < hi"});
  expect_bad("range-size", "[flutter]\nrange = [20.0]\n", {"flutter.range", "two numbers"});
  expect_bad("range-neg", "[flutter]\nrange = [-1.0, 10.0]\n", {"flutter.range", "> 0"});
  expect_bad("k-range", "[flutter]\nk_range = [0.0, 1.0]\n", {"flutter.k_range", "> 0"});
  expect_bad("range-type", "[flutter]\nrange = 3\n", {"case.toml", "flutter.range"});
  expect_bad("method", "", {"--method", "state_space"}, "--method z");
}

}  // TEST_SUITE
