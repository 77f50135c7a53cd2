// gmsh through the session: a meshed CAD block gives the same lubricated
// compression stiffness as the closed form, gmsh errors become MeshError,
// and sessions on several threads are serialised.
#include <gtest/gtest.h>

#include <thread>

#include <gmsh.h>

#include "solspace/fem/error.hpp"
#include "solspace/fem/gmsh_session.hpp"
#include "solspace/fem/static_problem.hpp"

using namespace solspace::fem;

namespace {
GmshVolumeMesh mesh_box(double lx, double ly, double lz, double size) {
  GmshSession session;
  session.run("meshing a box", [&] {
    gmsh::model::occ::addBox(0, 0, 0, lx, ly, lz);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMax", size);
    gmsh::option::setNumber("Mesh.MeshSizeMin", 0.0);
    gmsh::model::mesh::generate(3);
    gmsh::model::mesh::setOrder(2);
  });
  return session.volume_mesh(ElementType::tet10);
}
}  // namespace

TEST(GmshSession, MeshedBlockGivesEAOverL) {
  const auto g = mesh_box(4, 5, 12, 2.0);
  std::string why;
  ASSERT_TRUE(g.mesh.IsValid(&why)) << why;
  EXPECT_NEAR(g.mesh.volume(), 240.0, 1e-9);
  const IsotropicMaterial rubber{2.06, 0.422};
  StaticProblem p(g.mesh, rubber);
  auto at = [&](int axis, double v) {
    return select_nodes(g.mesh, [&](const Eigen::Vector3d& x) { return std::abs(x[axis] - v) < 1e-9; });
  };
  p.prescribe(at(2, 0.0), 2, 0.0);
  p.prescribe(at(0, 0.0), 0, 0.0);
  p.prescribe(at(1, 0.0), 1, 0.0);
  const auto top = at(2, 12.0);
  p.prescribe(top, 2, -0.06);
  const auto s = p.solve();
  double f = 0.0;
  for (int n : top) f += s.node_reaction(n).z();
  EXPECT_NEAR(-f, 2.06 * 20.0 * 0.06 / 12.0, 1e-8);
}

TEST(GmshSession, GmshErrorsBecomeMeshErrors) {
  GmshSession session;
  try {
    session.run("adding a disk", [] { gmsh::model::occ::addDisk(0, 0, 0, -1, -1); });
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("adding a disk"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)session.volume_mesh(ElementType::tet10), MeshError);  // nothing meshed yet
}

// An error raised inside gmsh's 2D mesher, which runs in an OpenMP region: a
// Delaunay triangulation without its random perturbation fails on the
// collinear and cocircular points of an L made of two rectangles. It must
// come back as MeshError instead of terminating the process.
TEST(GmshSession, MesherErrorsInsideOpenMpRegionsAreMeshErrors) {
  GmshSession session;
  try {
    session.run("meshing an L", [] {
      gmsh::vectorpair out;
      std::vector<gmsh::vectorpair> map;
      const int a = gmsh::model::occ::addRectangle(0, 0, 0, 10, 1);
      const int b = gmsh::model::occ::addRectangle(0, 0, 0, 1, 10);
      gmsh::model::occ::fuse({{2, a}}, {{2, b}}, out, map);
      gmsh::model::occ::synchronize();
      gmsh::option::setNumber("Mesh.RandomFactor", 0.0);
      gmsh::option::setNumber("Mesh.Algorithm", 6);
      gmsh::option::setNumber("Mesh.MeshSizeMax", 0.5);
      gmsh::model::mesh::generate(2);
    });
    ADD_FAILURE() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("meshing an L"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Error:"), std::string::npos) << e.what();
  }
  gmsh::option::setNumber("Mesh.RandomFactor", 1e-9);  // gmsh's default, for later sessions
}

TEST(GmshSession, ConcurrentSessionsAreSerialised) {
  std::vector<double> volumes(4, 0.0);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < volumes.size(); ++i)
    threads.emplace_back([&, i] { volumes[i] = mesh_box(1.0 + static_cast<double>(i), 2, 3, 1.0).mesh.volume(); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < volumes.size(); ++i) EXPECT_NEAR(volumes[i], 6.0 * (1.0 + static_cast<double>(i)), 1e-9);
}
