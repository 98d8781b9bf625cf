// The built-in Heavy Goland Wing model (`[model] builtin = "hgw"`) for the command line.
#pragma once
#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif {

/// Builds the HGW model from [model.options] and [model.parameters]; InputError on bad options.
ModelInstance make_hgw_model(const CaseSpec& spec);

}  // namespace aerobif
