#include "cfd/solver/output.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "cfd/solver/forces.hpp"

namespace cfd::solver {
namespace {
/// A result file written through FILE.tmp: print() buffers, close() checks that every byte was
/// written (a full disk) and renames; a failure is a runtime_error naming the file, the temporary
/// removed. (fmt::ostream would throw from its destructor, during unwinding: a crash.)
class CheckedFile {
 public:
  explicit CheckedFile(const std::filesystem::path& file)
      : file_(file), tmp_(file.string() + ".tmp"), f_(std::fopen(tmp_.c_str(), "w")) {
    if (!f_) throw std::runtime_error(fmt::format("cfd solver: {}: cannot write: {}", tmp_.string(), std::strerror(errno)));
  }
  CheckedFile(const CheckedFile&) = delete;
  ~CheckedFile() {
    if (!f_) return;
    std::fclose(f_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  template <class... T>
  void print(fmt::format_string<T...> format, T&&... args) {
    fmt::format_to(std::back_inserter(buf_), format, std::forward<T>(args)...);
    if (buf_.size() > (1u << 16)) flush();
  }
  void close() {
    flush();
    const bool failed = failed_ || std::fclose(f_) != 0;
    f_ = nullptr;
    if (failed) {
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
      throw std::runtime_error(fmt::format("cfd solver: {}: write failed (disk full?)", file_.string()));
    }
    std::filesystem::rename(tmp_, file_);
  }

 private:
  void flush() {
    if (buf_.size() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) failed_ = true;
    buf_.clear();
  }
  std::filesystem::path file_, tmp_;
  std::FILE* f_;
  fmt::memory_buffer buf_;
  bool failed_ = false;
};
}  // namespace

void write_solution_vtu(const std::filesystem::path& file, const Level& level, std::span<const Conserved> w,
                        const FreeStream& inf) {
  const auto& m = *level.mesh;
  const auto& t = m.topology();
  constexpr int vtk_hexahedron = 12, vtk_wedge = 13;
  CheckedFile out(file);
  const std::size_t n_cells = t.hexahedra.size() + t.prisms.size();
  out.print("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
            "header_type=\"UInt64\">\n<UnstructuredGrid><Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
            t.n_nodes, n_cells);
  out.print("<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (const mesh::Vec3& p : m.coordinates()) out.print("{:.12g} {:.12g} {:.12g}\n", p.x(), p.y(), p.z());
  out.print("</DataArray></Points>\n<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (const auto& h : t.hexahedra) out.print("{} {} {} {} {} {} {} {}\n", h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7]);
  // VTK_WEDGE wants the base triangle's normal pointing away from the top one (ours points in).
  for (const auto& p : t.prisms) out.print("{} {} {} {} {} {}\n", p[0], p[2], p[1], p[3], p[5], p[4]);
  out.print("</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  long off = 0;
  for (std::size_t c = 0; c < t.hexahedra.size(); ++c) out.print("{}\n", off += 8);
  for (std::size_t c = 0; c < t.prisms.size(); ++c) out.print("{}\n", off += 6);
  out.print("</DataArray><DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (std::size_t c = 0; c < t.hexahedra.size(); ++c) out.print("{}\n", vtk_hexahedron);
  for (std::size_t c = 0; c < t.prisms.size(); ++c) out.print("{}\n", vtk_wedge);
  out.print("</DataArray></Cells>\n<PointData Scalars=\"Mach\" Vectors=\"velocity\">\n");
  auto scalar = [&](const char* name, auto f) {
    out.print("<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">\n", name);
    for (const Conserved& c : w) out.print("{:.9g}\n", f(c));
    out.print("</DataArray>\n");
  };
  scalar("density", [](const Conserved& c) { return c[0]; });
  out.print("<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (const Conserved& c : w) out.print("{:.9g} {:.9g} {:.9g}\n", c[1] / c[0], c[2] / c[0], c[3] / c[0]);
  out.print("</DataArray>\n");
  scalar("pressure", [](const Conserved& c) { return pressure(c); });
  scalar("Mach", [](const Conserved& c) {
    const Primitive q = to_primitive(c);
    return std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) / sound_speed(q);
  });
  scalar("Cp", [&](const Conserved& c) { return pressure_coefficient(c, inf); });
  out.print("</PointData>\n</Piece></UnstructuredGrid></VTKFile>\n");
  out.close();
}

void write_surface_cp(const std::filesystem::path& file, const Level& level, std::span<const Conserved> w,
                      const FreeStream& inf) {
  const auto& m = *level.mesh;
  const auto& t = m.topology();
  CheckedFile out(file);
  out.print("node,layer,x,y,z,cp\n");
  const auto bv = m.boundary_vertices();
  const auto x = m.coordinates();
  for (std::size_t v = 0; v < bv.size(); ++v) {
    if (bv[v].marker != mesh::Marker::wall) continue;
    const int i = bv[v].node;
    out.print("{},{},{:.9g},{:.9g},{:.9g},{:.9g}\n", i, t.node_layer[i], x[i].x(), x[i].y(), x[i].z(),
              pressure_coefficient(w[i], inf));
  }
  out.close();
}

}  // namespace cfd::solver
