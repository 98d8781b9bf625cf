#include "cfd/mesh/gmsh_mesher.hpp"

#include <fmt/core.h>
#include <fmt/format.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include <atomic>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <unordered_map>

namespace cfd::mesh {
namespace {

/// Size at each polyline point: the mean length of its two segments, so Gmsh's triangles start at
/// the spacing of the ring they attach to.
std::vector<double> local_sizes(const std::vector<Vec2>& c) {
  const int n = static_cast<int>(c.size());
  std::vector<double> h(n);
  for (int i = 0; i < n; ++i) h[i] = 0.5 * ((c[(i + 1) % n] - c[i]).norm() + (c[i] - c[(i + n - 1) % n]).norm());
  return h;
}

struct GeoWriter {
  fmt::memory_buffer out;
  int next_point = 1, next_curve = 1;
  int point(const Vec2& p, double lc) {
    fmt::format_to(std::back_inserter(out), "Point({}) = {{{:.17g}, {:.17g}, 0, {:.17g}}};\n", next_point, p.x(), p.y(), lc);
    return next_point++;
  }
  int line(int a, int b) {
    fmt::format_to(std::back_inserter(out), "Line({}) = {{{}, {}}};\n", next_curve, a, b);
    return next_curve++;
  }
  int arc(int a, int c, int b) {
    fmt::format_to(std::back_inserter(out), "Circle({}) = {{{}, {}, {}}};\n", next_curve, a, c, b);
    return next_curve++;
  }
  /// Lines through points [first, last] of c (closed: back to the first); every segment keeps its
  /// two end nodes only (Transfinite = 2), so the polyline's points are exactly the mesh nodes.
  std::vector<int> polyline(const std::vector<Vec2>& c, int first, int last, bool closed) {
    const auto h = local_sizes(c);
    std::vector<int> pts, lines;
    for (int i = first; i <= last; ++i) pts.push_back(point(c[i], h[i]));
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) lines.push_back(line(pts[k], pts[k + 1]));
    if (closed) lines.push_back(line(pts.back(), pts.front()));
    fmt::format_to(std::back_inserter(out), "Transfinite Curve{{{}:{}}} = 2;\n", lines.front(), lines.back());
    return lines;
  }
  void loop(int id, const std::vector<int>& curves) {
    fmt::format_to(std::back_inserter(out), "Curve Loop({}) = {{{}}};\n", id, fmt::join(curves, ", "));
  }
};

void check_ring(const std::vector<Vec2>& c, bool half, const char* what) {
  const int n = static_cast<int>(c.size());
  if (n < 8 || n % 2) throw MeshError(fmt::format("cfd mesh: gmsh domain: {} has {} points (even, >= 8 needed)", what, n));
  if (half && (c[0].y() != 0 || c[n / 2].y() != 0))
    throw MeshError(fmt::format("cfd mesh: gmsh domain: half mode needs {} points 0 and n/2 on z = 0", what));
}

/// Runs `command args...` with stdin from /dev/null and stdout and stderr into `log`, in its own
/// process group (a terminal's Ctrl-C reaches aerobif, which decides), and waits for it, polling
/// run.interrupted: when raised, the group gets SIGTERM (SIGKILL 2 s later) and MeshInterrupted is
/// thrown. Returns the exit code (127: not found, 126: not executable, -1: killed by a signal).
int run_gmsh(const GmshRun& run, const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> words{run.command};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  posix_spawnattr_init(&attr);
  sigset_t defaults;  // the caller's handlers are reset by exec anyway; an ignored SIGINT is not
  sigemptyset(&defaults);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, run.command.c_str(), &files, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  if (err == ENOENT) return 127;
  if (err == EACCES || err == ENOEXEC) return 126;
  if (err != 0) throw MeshError(fmt::format("cfd mesh: cannot run gmsh command '{}': {}", run.command, std::strerror(err)));
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) throw MeshError(fmt::format("cfd mesh: waiting for gmsh: {}", std::strerror(errno)));
    if (run.interrupted && run.interrupted->load()) {
      ::kill(-pid, SIGTERM);
      bool reaped = false;
      for (int k = 0; k < 100 && !reaped; ++k) {
        reaped = ::waitpid(pid, &status, WNOHANG) == pid;
        if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (!reaped) {
        ::kill(-pid, SIGKILL);
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
      }
      throw MeshInterrupted("cfd mesh: interrupted while Gmsh was meshing");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string gmsh_geo(const GmshDomain& d) {
  check_ring(d.ring, d.half, "ring");
  if (!d.interior.empty()) check_ring(d.interior, d.half, "interior curve");
  const double R = d.radius;
  const double lc_far = d.far_size > 0 ? d.far_size : 2 * std::numbers::pi * R / 48;
  for (const Vec2& p : d.ring)
    if ((p - d.center).norm() > 0.5 * R)
      throw MeshError(fmt::format("cfd mesh: gmsh domain: far field radius {} chords is too small for the O-grid (ring point at ({:.3g}, {:.3g}))", R, p.x(), p.y()));
  GeoWriter g;
  fmt::format_to(std::back_inserter(g.out),
                 "// aerobif layer mesh: fluid between the O-grid outer ring and the far field{}.\n"
                 "Mesh.MshFileVersion = 2.2;\nMesh.Algorithm = 6;  // Frontal-Delaunay\n"
                 "Mesh.MeshSizeFromCurvature = 0;\nMesh.MeshSizeExtendFromBoundary = 1;\nMesh.MeshSizeFromPoints = 1;\n"
                 "Mesh.Optimize = 1;\nGeneral.NumThreads = 1;\nGeometry.Tolerance = 1e-12;\n",
                 d.half ? " (upper half, mirrored by aerobif)" : "");
  const int n = static_cast<int>(d.ring.size());
  const int c = g.point(d.center, lc_far);
  if (!d.half) {
    const int e = g.point(d.center + Vec2(R, 0), lc_far), nn = g.point(d.center + Vec2(0, R), lc_far);
    const int w = g.point(d.center + Vec2(-R, 0), lc_far), s = g.point(d.center + Vec2(0, -R), lc_far);
    const std::vector<int> far{g.arc(e, c, nn), g.arc(nn, c, w), g.arc(w, c, s), g.arc(s, c, e)};
    g.loop(1, far);
    g.loop(2, g.polyline(d.ring, 0, n - 1, true));
    fmt::format_to(std::back_inserter(g.out), "Plane Surface(1) = {{1, 2}};\n");
  } else {
    // Loop: ring from TE (0) over the upper surface to LE (n/2), LE to the far field along z = 0,
    // the upper semicircle back to +x, then along z = 0 to the TE.
    auto ring = g.polyline(d.ring, 0, n / 2, false);
    const int w = g.point(d.center + Vec2(-R, 0), lc_far), nn = g.point(d.center + Vec2(0, R), lc_far);
    const int e = g.point(d.center + Vec2(R, 0), lc_far);
    const int te = 2, le = 2 + n / 2;  // point ids of the ring are 2 .. n/2 + 2 (1 is the centre)
    ring.push_back(g.line(le, w));
    ring.push_back(g.arc(w, c, nn));
    ring.push_back(g.arc(nn, c, e));
    ring.push_back(g.line(e, te));
    g.loop(1, ring);
    fmt::format_to(std::back_inserter(g.out), "Plane Surface(1) = {{1}};\n");
  }
  if (!d.interior.empty()) {
    const int m = static_cast<int>(d.interior.size());
    const int first_pt = g.next_point;
    if (!d.half) {
      g.loop(3, g.polyline(d.interior, 0, m - 1, true));
    } else {
      auto lines = g.polyline(d.interior, 0, m / 2, false);
      // Chord line LE -> TE, divided by Gmsh. Through points at quarter chords sized like the
      // surface above them: sized from its ends alone it would be as fine as the clustered edges.
      const auto h = local_sizes(d.interior);
      int prev = first_pt + m / 2;
      const Vec2 le = d.interior[m / 2], te = d.interior[0];
      for (double f : {0.25, 0.5, 0.75}) {
        const Vec2 p = le + f * (te - le);
        int near = 1;
        for (int i = 1; i < m / 2; ++i)
          if (std::abs(d.interior[i].x() - p.x()) < std::abs(d.interior[near].x() - p.x())) near = i;
        const int q = g.point(p, h[near]);
        lines.push_back(g.line(prev, q));
        prev = q;
      }
      lines.push_back(g.line(prev, first_pt));
      g.loop(3, lines);
    }
    fmt::format_to(std::back_inserter(g.out), "Plane Surface(2) = {{3}};\nPhysical Surface(2) = {{2}};\n");
  }
  fmt::format_to(std::back_inserter(g.out), "Physical Surface(1) = {{1}};\n");
  return fmt::to_string(g.out);
}

GmshTriangles read_msh22(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in) throw MeshError(fmt::format("cfd mesh: {}: cannot open the Gmsh output", where));
  std::string tok;
  GmshTriangles out;
  std::unordered_map<long, int> index;  // Gmsh node tag -> position in out.nodes
  bool have_format = false, have_nodes = false, have_elements = false;
  while (in >> tok) {
    if (tok == "$MeshFormat") {
      double version = 0;
      int binary = 1, dsize = 0;
      in >> version >> binary >> dsize;
      if (version < 2.0 || version >= 3.0 || binary != 0)
        throw MeshError(fmt::format("cfd mesh: {}: format {} {} is not ASCII .msh 2.2 (set Mesh.MshFileVersion = 2.2)", where, version, binary ? "binary" : "ASCII"));
      have_format = true;
    } else if (tok == "$Nodes") {
      long count = 0;
      in >> count;
      out.nodes.reserve(count);
      for (long k = 0; k < count; ++k) {
        long tag;
        double x, y, z;
        if (!(in >> tag >> x >> y >> z)) throw MeshError(fmt::format("cfd mesh: {}: truncated $Nodes section", where));
        index[tag] = static_cast<int>(out.nodes.size());
        out.nodes.emplace_back(x, y);
      }
      have_nodes = true;
    } else if (tok == "$Elements") {
      long count = 0;
      in >> count;
      std::string line;
      std::getline(in, line);
      for (long k = 0; k < count; ++k) {
        if (!std::getline(in, line)) throw MeshError(fmt::format("cfd mesh: {}: truncated $Elements section", where));
        std::istringstream ls(line);
        long tag;
        int type, ntags;
        ls >> tag >> type >> ntags;
        std::vector<long> tags(ntags);
        for (auto& t : tags) ls >> t;
        if (type != 2) continue;
        long a, b, cc;
        if (!(ls >> a >> b >> cc)) throw MeshError(fmt::format("cfd mesh: {}: element {} is a bad triangle", where, tag));
        std::array<int, 3> t{};
        const long ids[3] = {a, b, cc};
        for (int q = 0; q < 3; ++q) {
          const auto it = index.find(ids[q]);
          if (it == index.end()) throw MeshError(fmt::format("cfd mesh: {}: element {} uses unknown node {}", where, tag, ids[q]));
          t[q] = it->second;
        }
        const Vec2 &p = out.nodes[t[0]], &q = out.nodes[t[1]], &r = out.nodes[t[2]];
        if ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x() < 0) std::swap(t[1], t[2]);
        const int physical = ntags > 0 ? static_cast<int>(tags[0]) : 0;
        (physical == 2 ? out.interior : out.fluid).push_back(t);
      }
      have_elements = true;
    }
  }
  if (!have_format || !have_nodes || !have_elements)
    throw MeshError(fmt::format("cfd mesh: {}: missing $MeshFormat, $Nodes or $Elements", where));
  return out;
}

GmshTriangles gmsh_triangulate(const GmshDomain& domain, const GmshRun& run) {
  static std::atomic<int> counter{0};
  const bool temporary = run.work_dir.empty();
  const std::filesystem::path dir = temporary ? std::filesystem::temp_directory_path() /
                                                    fmt::format("aerobif-gmsh-{}-{}", ::getpid(), counter++)
                                              : run.work_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw MeshError(fmt::format("cfd mesh: {}: cannot create the Gmsh work directory: {}", dir.string(), ec.message()));
  // A temporary directory goes away on every path out, errors included.
  struct Cleanup {
    const std::filesystem::path& dir;
    bool active;
    ~Cleanup() {
      std::error_code e;
      if (active) std::filesystem::remove_all(dir, e);
    }
  } cleanup{dir, temporary};
  const auto geo = dir / "mesh.geo", msh = dir / "mesh.msh", log = dir / "gmsh.log";
  {
    std::ofstream f(geo);
    f << gmsh_geo(domain);
    if (!f) throw MeshError(fmt::format("cfd mesh: {}: cannot write the .geo file", geo.string()));
  }
  std::filesystem::remove(msh, ec);
  const int code = run_gmsh(run, {geo.string(), "-2", "-format", "msh22", "-o", msh.string()}, log);
  if (code == 127 || code == 126)
    throw MeshError(fmt::format("cfd mesh: gmsh command '{}' not found or not executable: install it (apt-get install gmsh, or tools/setup)", run.command));
  // Gmsh can exit 0 after a meshing error (and leave a partial mesh): its log decides too.
  std::string error_line, line;
  {
    std::ifstream lf(log);
    while (std::getline(lf, line))
      if (error_line.empty() && line.find("Error") != std::string::npos) error_line = line;
  }
  if (code != 0 || !std::filesystem::exists(msh) || !error_line.empty())
    throw MeshError(fmt::format("cfd mesh: gmsh failed on {} (exit {}){}{}", geo.string(), code, error_line.empty() ? "" : ": ", error_line));
  return read_msh22(msh);
}

}  // namespace cfd::mesh
