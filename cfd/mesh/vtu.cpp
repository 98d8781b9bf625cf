#include "cfd/mesh/vtu.hpp"

#include <fmt/core.h>
#include <fmt/os.h>

#include <vector>

namespace cfd::mesh {
namespace {

constexpr int vtk_hexahedron = 12, vtk_wedge = 13, vtk_triangle = 5, vtk_quad = 9;

template <class Out>
void points(Out& out, std::span<const Vec3> x) {
  out.print("<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (const Vec3& p : x) out.print("{:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
  out.print("</DataArray></Points>\n");
}

template <class Out>
void cells(Out& out, const std::vector<std::vector<int>>& conn, const std::vector<int>& types) {
  out.print("<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (const auto& c : conn) {
    for (int v : c) out.print("{} ", v);
    out.print("\n");
  }
  out.print("</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  long off = 0;
  for (const auto& c : conn) out.print("{}\n", off += static_cast<long>(c.size()));
  out.print("</DataArray><DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int t : types) out.print("{}\n", t);
  out.print("</DataArray></Cells>\n");
}

fmt::ostream open(const std::filesystem::path& file) {
  try {
    return fmt::output_file(file.string());
  } catch (const std::exception& e) {
    throw MeshError(fmt::format("cfd mesh: {}: cannot write: {}", file.string(), e.what()));
  }
}

}  // namespace

void write_vtu(const std::filesystem::path& file, const EdgeMesh& mesh) {
  const MeshTopology& t = mesh.topology();
  std::vector<std::vector<int>> conn;
  std::vector<int> types;
  for (const auto& h : t.hexahedra) {
    conn.emplace_back(h.begin(), h.end());
    types.push_back(vtk_hexahedron);
  }
  // VTK_WEDGE wants the base triangle's normal pointing away from the top one.
  for (const auto& p : t.prisms) {
    conn.push_back({p[0], p[2], p[1], p[3], p[5], p[4]});
    types.push_back(vtk_wedge);
  }
  auto out = open(file);
  out.print("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            "<UnstructuredGrid><Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", t.n_nodes, conn.size());
  points(out, mesh.coordinates());
  cells(out, conn, types);
  out.print("<PointData><DataArray type=\"Int32\" Name=\"node_id\" format=\"ascii\">\n");
  for (int v = 0; v < t.n_nodes; ++v) out.print("{}\n", v);
  out.print("</DataArray><DataArray type=\"Int32\" Name=\"layer\" format=\"ascii\">\n");
  for (int v = 0; v < t.n_nodes; ++v) out.print("{}\n", t.node_layer[v]);
  out.print("</DataArray><DataArray type=\"Float64\" Name=\"dual_volume\" format=\"ascii\">\n");
  for (int v = 0; v < t.n_nodes; ++v) out.print("{:.9g}\n", mesh.volume(v));
  out.print("</DataArray></PointData>\n<CellData><DataArray type=\"Int32\" Name=\"slab\" format=\"ascii\">\n");
  for (int s : t.cell_slab) out.print("{}\n", s);
  out.print("</DataArray></CellData>\n</Piece></UnstructuredGrid></VTKFile>\n");
}

void write_boundary_vtu(const std::filesystem::path& file, const EdgeMesh& mesh) {
  const MeshTopology& t = mesh.topology();
  std::vector<std::vector<int>> conn;
  std::vector<int> types;
  for (const BoundaryFace& f : t.boundary_faces) {
    conn.emplace_back(f.nodes.begin(), f.nodes.begin() + f.vertex_count());
    types.push_back(f.vertex_count() == 3 ? vtk_triangle : vtk_quad);
  }
  auto out = open(file);
  out.print("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            "<UnstructuredGrid><Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", t.n_nodes, conn.size());
  points(out, mesh.coordinates());
  cells(out, conn, types);
  out.print("<PointData><DataArray type=\"Int32\" Name=\"node_id\" format=\"ascii\">\n");
  for (int v = 0; v < t.n_nodes; ++v) out.print("{}\n", v);
  out.print("</DataArray></PointData>\n<CellData><DataArray type=\"Int32\" Name=\"marker\" format=\"ascii\">\n");
  for (const BoundaryFace& f : t.boundary_faces) out.print("{}\n", static_cast<int>(f.marker));
  out.print("</DataArray></CellData>\n</Piece></UnstructuredGrid></VTKFile>\n");
}

void write_layer_vtu(const std::filesystem::path& file, const Layer& L) {
  std::vector<Vec3> x;
  for (const Vec2& p : L.points) x.emplace_back(p.x(), p.y(), 0.0);
  std::vector<std::vector<int>> conn;
  std::vector<int> types, region;
  for (const auto& q : L.quads) {
    conn.emplace_back(q.begin(), q.end());
    types.push_back(vtk_quad);
    region.push_back(0);
  }
  for (const auto& t : L.triangles) {
    conn.emplace_back(t.begin(), t.end());
    types.push_back(vtk_triangle);
    region.push_back(1);
  }
  for (const auto& t : L.interior_triangles) {
    conn.emplace_back(t.begin(), t.end());
    types.push_back(vtk_triangle);
    region.push_back(2);
  }
  auto out = open(file);
  out.print("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            "<UnstructuredGrid><Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", x.size(), conn.size());
  points(out, x);
  cells(out, conn, types);
  out.print("<PointData><DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n");
  for (NodeKind k : L.kind) out.print("{}\n", static_cast<int>(k));
  out.print("</DataArray></PointData>\n<CellData><DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n");
  for (int r : region) out.print("{}\n", r);
  out.print("</DataArray></CellData>\n</Piece></UnstructuredGrid></VTKFile>\n");
}

}  // namespace cfd::mesh
