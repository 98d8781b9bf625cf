// The run-directory formats a script loads (issue 15 §3): orbit tables without a comment line,
// special_points.csv with typed columns instead of a free-text note, floats shortest-round-trip in
// manifest.toml and the CSVs, and sweep.json saying what its curves are and how its p pairs run.
#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {

/// A CSV without quoted commas, as rows of named fields.
struct Table {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ls(line);
  for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

Table read_table(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  t.header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    REQUIRE(f.size() == t.header.size());
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < f.size(); ++i) row[t.header[i]] = f[i];
    t.rows.push_back(std::move(row));
  }
  return t;
}

const std::string kBrusselator = clitest::kBrusselatorCase + "at        = [2.5]\nds_max = 0.1\n";

}  // namespace

TEST_SUITE("cli-formats") {

TEST_CASE("diagram formats: orbit CSVs are plain tables and special_points.csv has typed columns") {
  Scratch s("formats-diagram");
  s.write("bru.toml", kBrusselator);
  const auto r = s.run("diagram bru.toml --out run --quiet --no-plot");
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  const Table sp = read_table(clitest::slurp(s.dir / "run/special_points.csv"));
  CHECK(sp.header == std::vector<std::string>{"label", "type", "branch", "kind", "row", "b", "located", "bracket_lo",
                                              "bracket_hi", "omega", "period", "first_lyapunov", "criticality",
                                              "n_unstable", "multiplier_re", "multiplier_im", "share_x", "share_y",
                                              "reason"});

  SUBCASE("the Hopf point: period 2 pi / omega and the critical eigenvector's shares") {
    const auto hb = std::find_if(sp.rows.begin(), sp.rows.end(), [](const auto& row) { return row.at("label") == "HB1"; });
    REQUIRE(hb != sp.rows.end());
    CHECK(hb->at("kind") == "equilibrium");
    CHECK(hb->at("criticality") == "supercritical");
    CHECK_REL(std::stod(hb->at("period")), 2 * M_PI / std::stod(hb->at("omega")), 1e-15);  // printed exactly
    // At b = 2, a = 1 the Jacobian [[1, 1], [-2, -1]] has q = (1, i - 1) for lambda = i:
    // |q_x|^2 : |q_y|^2 = 1 : 2. 1e-8: the Hopf point's location tolerance.
    CHECK_REL(std::stod(hb->at("share_x")), 1.0 / 3.0, 1e-8);
    CHECK_REL(std::stod(hb->at("share_y")), 2.0 / 3.0, 1e-8);
    CHECK(hb->at("multiplier_re").empty());
  }

  SUBCASE("periodic UZ and EP rows report the orbit's non-trivial multiplier, exp of the divergence's integral") {
    int checked = 0;
    for (const auto& row : sp.rows) {
      if (row.at("kind") != "periodic") continue;
      if (row.at("type") != "UZ" && row.at("type") != "EP") continue;
      const std::string label = row.at("label");
      const std::string orbit = clitest::slurp(s.dir / "run/orbits" / (label + ".csv"));
      REQUIRE(orbit.rfind("t,x,y\n", 0) == 0);  // the header is the first line: no comment line
      const Table o = read_table(orbit);
      const double b = std::stod(row.at("b"));
      // The non-trivial multiplier of a planar cycle is exp of the integral over one period of
      // div f = d(x')/dx + d(y')/dy = (-(b + 1) + 2xy) + (-x^2) (Liouville's formula).
      double integral = 0;
      for (std::size_t i = 1; i < o.rows.size(); ++i) {
        auto div = [&](std::size_t k) {
          const double x = std::stod(o.rows[k].at("x")), y = std::stod(o.rows[k].at("y"));
          return -(b + 1) + 2 * x * y - x * x;
        };
        integral += 0.5 * (div(i) + div(i - 1)) * (std::stod(o.rows[i].at("t")) - std::stod(o.rows[i - 1].at("t")));
      }
      const double mu = std::stod(row.at("multiplier_re"));
      MESSAGE(label << ": multiplier " << mu << ", exp(int div f) " << std::exp(integral));
      CHECK(mu > 0);
      CHECK(mu < 1);  // the LCOs are stable
      CHECK(std::stod(row.at("multiplier_im")) == 0.0);
      // 1e-3: the trapezoidal rule on the orbit file's samples (8 per mesh interval).
      CHECK_REL(mu, std::exp(integral), 1e-3);
      CHECK_REL(std::stod(row.at("period")), std::stod(o.rows.back().at("t")), 1e-12);
      // The same value in diagram.json (it used to say (0, 0) there).
      for (const json& br : doc["branches"])
        for (const json& js : br["special"])
          if (js["label"] == label) CHECK(js["multiplier"][0].get<double>() == mu);
      ++checked;
    }
    CHECK(checked >= 2);  // UZ at b = 2.5 and the EP at the range's end
  }

  SUBCASE("the EP of the range says why in its reason") {
    bool found = false;
    for (const auto& row : sp.rows)
      if (row.at("kind") == "periodic" && row.at("type") == "EP") {
        found = true;
        CHECK(row.at("reason") == "left the parameter range");
      }
    CHECK(found);
  }

  SUBCASE("floats are written shortest-round-trip") {
    const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
    CHECK(manifest.find("ds_max = 0.1\n") != std::string::npos);
    CHECK(manifest.find("0000000") == std::string::npos);
    CHECK(manifest.find("9999999") == std::string::npos);
    // The first row of the equilibrium table starts at b = 1 and prints it as 1.
    const Table br = read_table(clitest::slurp(s.dir / "run/branches/1.csv"));
    CHECK(br.rows.front().at("b") == "1");
  }
}

TEST_CASE("sweep formats: curves have the kind of diagram branches and p_order names the p pairs") {
  Scratch s("formats-sweep");
  const std::string bt = clitest::slurp(std::string(AEROBIF_SOURCE_DIR) + "/models/cases/bt-sweep.toml");
  REQUIRE(!bt.empty());
  s.write("bt.toml", bt);
  const auto r = s.run("sweep bt.toml --out run --quiet --no-plot");
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/sweep.json"));
  CHECK(doc["p_order"] == doc["parameters"]);
  REQUIRE(doc["curves"].size() >= 2);
  for (const json& c : doc["curves"]) {
    CHECK((c["kind"] == "HB" || c["kind"] == "LP" || c["kind"] == "LPC"));
    CHECK(c["type"] == c["kind"]);
    CHECK(c["points"][0]["p"].size() == 2);
  }
  const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
  CHECK(manifest.find("0000000") == std::string::npos);
}

}  // TEST_SUITE
