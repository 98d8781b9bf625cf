#include "cfd/solver/checkpoint.hpp"

#include <fmt/core.h>

#include <cstring>
#include <fstream>

namespace cfd::solver {

namespace {
constexpr char kMagic[] = "aerobif-cfd-checkpoint-3";
}

void write_checkpoint_file(const std::filesystem::path& file, const CheckpointData& d) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw CheckpointError(fmt::format("cfd solver: {}: cannot write the checkpoint", file.string()));
    const std::int64_t head[7] = {std::int64_t(d.w.size()), d.iteration, d.limiter_frozen, d.phi_valid, n_vars,
                                  d.explicit_finish, d.newton_finish};
    const double values[5] = {d.first_residual, d.last_drop, d.mach, d.alpha_deg, d.newton_switch_drop};
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(head), sizeof head);
    out.write(reinterpret_cast<const char*>(values), sizeof values);
    out.write(reinterpret_cast<const char*>(d.w.data()), std::streamsize(d.w.size() * sizeof(Conserved)));
    out.write(reinterpret_cast<const char*>(d.phi.data()), std::streamsize(d.phi.size() * sizeof(Primitive)));
    if (!out) throw CheckpointError(fmt::format("cfd solver: {}: write failed", file.string()));
  }
  std::filesystem::rename(tmp, file);
}

CheckpointData read_checkpoint_file(const std::filesystem::path& file, std::int64_t n_nodes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("{}: cannot open the checkpoint", file.string()));
  char magic[sizeof kMagic] = {};
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw CheckpointError(fmt::format("{}: not an aerobif cfd checkpoint", file.string()));
  std::int64_t head[7];
  double values[5];
  in.read(reinterpret_cast<char*>(head), sizeof head);
  in.read(reinterpret_cast<char*>(values), sizeof values);
  if (!in || head[4] != n_vars) throw CheckpointError(fmt::format("{}: truncated checkpoint header", file.string()));
  if (head[0] != n_nodes)
    throw CheckpointError(fmt::format("{}: checkpoint has {} nodes, the mesh has {}", file.string(), head[0], n_nodes));
  CheckpointData d;
  d.w.resize(n_nodes);
  d.phi.resize(n_nodes);
  in.read(reinterpret_cast<char*>(d.w.data()), std::streamsize(d.w.size() * sizeof(Conserved)));
  in.read(reinterpret_cast<char*>(d.phi.data()), std::streamsize(d.phi.size() * sizeof(Primitive)));
  if (!in) throw CheckpointError(fmt::format("{}: truncated checkpoint", file.string()));
  d.iteration = head[1];
  d.limiter_frozen = head[2] != 0;
  d.phi_valid = head[3] != 0;
  d.explicit_finish = head[5] != 0;
  d.newton_finish = head[6] != 0;
  d.newton_switch_drop = values[4];
  d.first_residual = values[0];
  d.last_drop = values[1];
  d.mach = values[2];
  d.alpha_deg = values[3];
  return d;
}

}  // namespace cfd::solver
