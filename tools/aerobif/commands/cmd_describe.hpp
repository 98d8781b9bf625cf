// `aerobif describe MODEL_OR_CASE [--set NAME=VALUE ...] [--json]`: what a model is made of, before
// anything is run.
//
//   aerobif describe hgw                                   # the built-in wing with its default options
//   aerobif describe hgw --set model.options.preset=goland --set model.options.modes_v=2
//   aerobif describe models/cases/hgw-fig7a.toml           # the case's model, resolved, and its settings
//   aerobif describe models/cases/brusselator.toml --json  # the same as one JSON document
//
// For a model: every parameter with its meaning, unit, default (the preset's, for the wing), the
// case's value and the range the model checks; its options (built-in models) with their values and
// defaults; its states and monitors with units; the participation groups of special_points.csv;
// a user model's equations. For a case file, also its [continuation] (and [continuation.periodic],
// [sweep]) settings as resolved, every default filled in. The wing's descriptions come from
// models/hgw/descriptions.hpp. Exit codes: 0, or 2 for bad input (an unknown name, a bad case).
#pragma once
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace aerobif {

struct DescribeOptions {
  std::string target;            ///< a built-in model's name ("hgw") or a case file
  std::vector<std::string> set;  ///< --set NAME=VALUE: a parameter or a dotted key (model.options.modes_v=2)
  bool json = false;             ///< one JSON document on stdout instead of text
};

/// Registers the subcommand on `app` (main.cpp); its options fill `options`.
CLI::App* add_describe_command(CLI::App& app, DescribeOptions& options);

/// Prints the description; returns the exit code (InputError propagates to main, exit 2).
int run_describe(const DescribeOptions& options);

}  // namespace aerobif
