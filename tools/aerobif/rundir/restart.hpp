// Restarting a run from a labelled point of an earlier one: `--from RUN_DIR/LABEL` (AUTO's
// r('HB1'), COCO's (run, lab)). The point is read from RUN_DIR/diagram.json.
#pragma once
#include <string>
#include <vector>

#include <cont/point.hpp>
#include <cont/po/collocation.hpp>

#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif {

struct RestartPoint {
  enum class Kind { equilibrium, hopf, periodic } kind = Kind::equilibrium;
  std::string run_dir, label;
  cont::PointType type = cont::PointType::EP;
  cont::Vec u;          ///< equilibrium state (equilibrium, hopf)
  double p = 0.0;       ///< the parameter value
  double omega = 0.0;   ///< hopf
  cont::CVec q;         ///< hopf: critical eigenvector
  cont::po::Orbit orbit;  ///< periodic
  /// Every label of the earlier run, so that new labels do not repeat them.
  std::vector<std::pair<cont::PointType, int>> used_labels;
};

/// Reads "RUN_DIR/LABEL"; InputError when the run, the label or its data are missing, or when
/// the saved point does not fit the model (state count) or the continuation parameter.
RestartPoint read_restart_point(const std::string& from, const ModelInstance& model,
                                const std::string& parameter);

}  // namespace aerobif
