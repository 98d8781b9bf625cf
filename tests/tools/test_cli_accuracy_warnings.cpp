// End to end, issue 15 §5: where accuracy is lost the run says so and what to change. An LCO
// branch whose mesh does not resolve its orbits (NTST = 2) warns with a suggested NTST, which
// then resolves them; the terminal summary prints the dominant multiplier of UZ/EP points of LCO
// branches (as stored), and the parameter, ω and l1 with units, in the case's [plot] units.
#include <doctest/doctest.h>

#include <complex>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_cases.hpp"
#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
const std::string kBrusselator = clitest::kBrusselatorCase + "at        = [2.5]\n";

/// The warnings of the run's periodic branches, in one string.
std::string periodic_warnings(const json& doc) {
  std::string all;
  for (const json& br : doc["branches"])
    if (br["kind"] == "periodic" && br.contains("warnings"))
      for (const json& w : br["warnings"]) all += w.get<std::string>() + "\n";
  return all;
}
}  // namespace

TEST_CASE("ntst = 2 warns that the mesh does not resolve the LCOs and the suggested NTST resolves them") {
  Scratch s("acc-ntst");
  s.write("bru.toml", kBrusselator);
  const auto r = s.run("diagram bru.toml --out coarse --quiet --no-plot --set continuation.periodic.ntst=2");
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "coarse/diagram.json"));
  const std::string w = periodic_warnings(doc);
  std::smatch m;
  REQUIRE(std::regex_search(w, m, std::regex("not resolved by the mesh \\(NTST = 2, NCOL = 4\\).*set "
                                             "continuation\\.periodic\\.ntst = ([0-9]+)")));
  CHECK(r.err.find("set continuation.periodic.ntst = " + m[1].str()) != std::string::npos);  // on the terminal too
  const int suggested = std::stoi(m[1].str());
  CHECK(suggested > 2);
  CHECK(suggested <= 100);  // the order is measured: not an overshoot by orders of magnitude
  const auto again = s.run("diagram bru.toml --out fine --quiet --no-plot --set continuation.periodic.ntst=" + m[1].str());
  REQUIRE(again.code == 0);
  const json fine = json::parse(clitest::slurp(s.dir / "fine/diagram.json"));
  CHECK(periodic_warnings(fine).find("not resolved by the mesh") == std::string::npos);
  for (const json& pt : fine["branches"][1]["points"])
    if (!pt["trivial_multiplier_error"].is_null()) CHECK(pt["trivial_multiplier_error"].get<double>() <= 1e-4);
}

TEST_CASE("the default mesh gives no resolution warning on the Brusselator") {
  Scratch s("acc-default");
  s.write("bru.toml", kBrusselator);
  const auto r = s.run("diagram bru.toml --out run --quiet --no-plot");
  REQUIRE(r.code == 0);
  CHECK(r.err.find("not resolved") == std::string::npos);
}

TEST_CASE("summary: UZ and EP points of LCO branches print the stored dominant multiplier instead of zero") {
  Scratch s("acc-mult");
  s.write("bru.toml", kBrusselator);
  const auto r = s.run("diagram bru.toml --out run --no-plot");
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  const json* uz = nullptr;
  for (const json& sp : doc["branches"][1]["special"])
    if (sp["type"] == "UZ") uz = &sp;
  REQUIRE(uz != nullptr);
  // The stored multipliers, sorted by decreasing modulus: the trivial one (1) first, then the
  // dominant non-trivial one (a 2-state system has one).
  const json& mus = (*uz)["multipliers"];
  REQUIRE(mus.size() == 2);
  const double stored = mus[1][0].get<double>();
  CHECK(std::abs(stored) > 1e-3);  // 0.032 at b = 2.5
  std::smatch m;
  const std::string line_re = (*uz)["label"].get<std::string>() + R"( .*dominant multiplier = \(([-0-9.e+]+), ([-0-9.e+]+)\))";
  REQUIRE(std::regex_search(r.out, m, std::regex(line_re)));
  CHECK_REL(std::stod(m[1].str()), stored, 1e-5);  // printed with 6 significant digits
  CHECK(r.out.find("multiplier = (0, 0)") == std::string::npos);
}

TEST_CASE("summary: the HGW case asking for imperial units prints V in ft/s and omega in rad/s and l1 in 1/s") {
  Scratch s("acc-units");
  const std::string fig7a = std::string(AEROBIF_SOURCE_DIR) + "/models/cases/hgw-fig7a.toml";
  const auto r = s.run("diagram " + fig7a + " --out run --no-plot --set continuation.periodic.enabled=false");
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  REQUIRE(doc["plot_units"] == "imperial");
  const json* hb = nullptr;
  for (const json& sp : doc["branches"][0]["special"])
    if (sp["type"] == "HB" && !hb) hb = &sp;
  REQUIRE(hb != nullptr);
  std::smatch m;
  REQUIRE(std::regex_search(r.out, m, std::regex(R"(HB1 .* V = ([0-9.e+]+) ft/s +omega = [0-9.e+]+ rad/s l1 = [-0-9.e+]+ 1/s)")));
  CHECK_REL(std::stod(m[1].str()), (*hb)["p"].get<double>() / 0.3048, 1e-9);  // printed with 10 digits
}
