// What `aerobif sweep` writes of its campaign into the run directory: sweep.json
// (docs/schemas/sweep.schema.json) and manifest.toml.
#pragma once
#include <string>
#include <vector>

#include "aerobif/campaigns/sweep_job.hpp"

namespace aerobif {

/// job.dir/sweep.json as the job stands (written again as members finish; atomically).
void write_sweep_json(const SweepJob& job);
/// job.dir/manifest.toml: the case as resolved, every default filled in, and [sweep]; `argv`
/// the command line, in a comment.
void write_sweep_manifest(const SweepJob& job, const std::vector<std::string>& argv);

}  // namespace aerobif
