// Geometry from data: each filled shape's particle count and mass against its exact area. A
// shape is filled on the lattice (i + 1/2) dx, a particle per cell whose centre lies inside, so
// the count times dx^2 differs from the area only by the cells the boundary cuts: at most
// perimeter x dx (the bound shrinks with dx; the error itself need not fall monotonically). A
// polygon with its corners on cell corners and edges along the lattice is filled exactly. Bad
// geometry is a case error naming the file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "io/case_file.hpp"
#include "solver/setup.hpp"

using namespace sedsph;

namespace {
const std::string kDir =
    (std::filesystem::temp_directory_path() / ("sedsph_geometry_" + std::to_string(::getpid())))
        .string();

// (the files the tests write, removed once they have run)
struct RemoveFiles : ::testing::Environment {
  void TearDown() override { std::filesystem::remove_all(kDir); }
};
const auto* const kRemoveFiles = ::testing::AddGlobalTestEnvironment(new RemoveFiles);

void write(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kDir);
  std::ofstream(kDir + "/" + name) << text;
}

Config with_regions(double dx, const std::string& regions) {
  std::ostringstream t;
  t << "[run]\nend_time = 1.0\noutput_interval = 0.1\n[domain]\nmin = [-0.1, -0.1]\n"
       "max = [1.1, 1.1]\n[numerics]\ndx = "
    << dx
    << "\nsound_speed = 20.0\n[[phase]]\nname = \"water\"\nrho0 = 1000.0\nnu = 1e-6\n"
       "[[phase]]\nname = \"sand\"\nrheology = \"hbp\"\nrho0 = 1900.0\nmu0 = 0.5\n"
       "friction_angle = 30.0\n"
    << regions;
  return parse_case(t.str(), kDir + "/case.toml");
}

struct Filled {
  std::size_t water = 0, sand = 0;
  double mass_water = 0, mass_sand = 0;
  double closest = HUGE_VAL;  // the smallest distance between two fluid particles
};
Filled fill(const Config& cfg) {
  std::vector<TaitEOS> eos;
  for (const auto& ph : cfg.phases) eos.emplace_back(ph.rho0, 20.0);
  const Particles p = create_particles(cfg, eos);
  Filled f;
  std::vector<Vec> at;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    (p.phase[i] == 0 ? f.water : f.sand)++;
    (p.phase[i] == 0 ? f.mass_water : f.mass_sand) += p.mass[i];
    at.push_back(p.pos[i]);
  }
  for (std::size_t a = 0; a < at.size(); ++a)
    for (std::size_t b = a + 1; b < at.size(); ++b)
      f.closest = std::min(f.closest, norm(at[a] - at[b]));
  return f;
}
}  // namespace

TEST(Geometry, LatticeAlignedPolygonIsFilledExactly) {
  // an L-shaped polygon of 0.07 m^2 with corners on multiples of dx = 0.01
  const Config cfg = with_regions(0.01, R"([[fluid]]
phase = "water"
shape = "polygon"
points = [[0.0, 0.0], [0.4, 0.0], [0.4, 0.1], [0.1, 0.1], [0.1, 0.4], [0.0, 0.4]]
)");
  const Filled f = fill(cfg);
  EXPECT_EQ(f.water, 700u);
  EXPECT_NEAR(f.mass_water, 1000.0 * 0.07, 1e-9);
}

TEST(Geometry, TriangleDiscAndBedCountsConvergeToTheirAreas) {
  write("triangle.csv",
        "# a right triangle, legs 0.6 and 0.35 m\nx,z\n0.05,0.05\n0.65,0.05\n0.05,0.4\n");
  // a bed profile: a dune on a floor at 0.1 m (trapezoid areas exact for the linear segments)
  write("bed.csv", "x,z_bed\n0.0,0.1\n0.3,0.1\n0.5,0.25\n0.7,0.1\n1.0,0.1\n");
  const double bed_area = 1.0 * (0.1 - 0.0) + 0.5 * 0.4 * 0.15;  // above bottom = 0
  const double water_area = 1.0 * 0.5 - bed_area;                // up to level 0.5
  const double tri = 0.5 * 0.6 * 0.35, tri_perimeter = 0.6 + 0.35 + std::hypot(0.6, 0.35);
  const double r = 0.12, disc = std::numbers::pi * r * r, disc_perimeter = 2 * std::numbers::pi * r;
  for (double dx : {0.02, 0.01, 0.005}) {
    const Filled t = fill(with_regions(dx, R"([[fluid]]
phase = "water"
shape = "polygon"
points_file = "triangle.csv"
)"));
    const double tri_err = std::fabs(t.water * dx * dx - tri);
    EXPECT_LT(tri_err, tri_perimeter * dx) << "dx = " << dx;
    EXPECT_NEAR(t.mass_water, 1000.0 * t.water * dx * dx, 1e-9);
    const Filled d = fill(with_regions(dx, R"([[fluid]]
phase = "sand"
shape = "circle"
centre = [0.5, 0.5]
radius = 0.12
)"));
    const double disc_err = std::fabs(d.sand * dx * dx - disc);
    EXPECT_LT(disc_err, disc_perimeter * dx) << "dx = " << dx;
    EXPECT_NEAR(d.mass_sand, 1900.0 * disc * 1.0, 1900.0 * disc_perimeter * dx);
    std::printf("dx = %g: triangle %.3f %% of its area off, disc %.3f %%\n", dx,
                100 * tri_err / tri, 100 * disc_err / disc);
    // the bed: sand from 0 to the profile, water above it to 0.5 m
    const Filled b = fill(with_regions(dx, R"([[bed]]
phase = "sand"
profile_file = "bed.csv"
bottom = 0.0
above_phase = "water"
level = 0.5
)"));
    EXPECT_LT(std::fabs(b.sand * dx * dx - bed_area), 2.2 * dx) << "dx = " << dx;
    EXPECT_LT(std::fabs(b.water * dx * dx - water_area), 2.2 * dx) << "dx = " << dx;
    EXPECT_GT(b.closest, 0.99 * dx);
  }
}

TEST(Geometry, LaterRegionsReplaceEarlierOnesAndHolesCutThem) {
  write("bed_flat.csv", "0.0,0.2\n1.0,0.2\n");
  const double dx = 0.01;
  // a flat bed of sand 0.2 deep with water to 0.4; a pipe of radius 0.05 at (0.5, 0.2) cut out of
  // both; a polygon of water replacing the sand in [0.8, 0.9] x [0.1, 0.2]
  const Filled f = fill(with_regions(dx, R"([[bed]]
phase = "sand"
profile_file = "bed_flat.csv"
bottom = 0.0
above_phase = "water"
level = 0.4
[[fluid]]
hole = true
shape = "circle"
centre = [0.5, 0.2]
radius = 0.05
[[fluid]]
phase = "water"
shape = "polygon"
points = [[0.8, 0.1], [0.9, 0.1], [0.9, 0.2], [0.8, 0.2]]
)"));
  // the disc's lattice count: the cells of centre (i + 1/2) dx within 0.05 of (0.5, 0.2)
  std::size_t disc = 0;
  for (int i = 30; i < 70; ++i)
    for (int k = 0; k < 50; ++k)
      disc += std::hypot((i + 0.5) * dx - 0.5, (k + 0.5) * dx - 0.2) < 0.05;
  EXPECT_EQ(f.sand + f.water, 100u * 40u - disc);
  EXPECT_EQ(f.sand, 100u * 20u - disc / 2 - 100u);
  EXPECT_GT(f.closest, 0.99 * dx);  // no particle left under its replacement
}

TEST(Geometry, BadGeometryIsACaseErrorNamingTheFileAndLine) {
  write("bad_row.csv", "x,z\n0.1,0.1\n0.5,abc\n0.3,0.4\n");
  write("crossing.csv", "0.1,0.1\n0.5,0.5\n0.5,0.1\n0.1,0.5\n");
  auto message = [](const std::string& regions) {
    try {
      with_regions(0.01, regions);
    } catch (const CaseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string polygon = "[[fluid]]\nphase = \"water\"\nshape = \"polygon\"\n";
  std::string m = message(polygon + "points_file = \"bad_row.csv\"\n");
  EXPECT_NE(m.find("bad_row.csv:3:"), std::string::npos) << m;
  EXPECT_NE(m.find("fluid.points_file"), std::string::npos) << m;
  m = message(polygon + "points_file = \"missing.csv\"\n");
  EXPECT_NE(m.find("cannot read the file"), std::string::npos) << m;
  EXPECT_NE(m.find("missing.csv"), std::string::npos) << m;
  m = message(polygon + "points_file = \"crossing.csv\"\n");
  EXPECT_NE(m.find("not simple"), std::string::npos) << m;
  m = message(polygon + "points = [[0.1, 0.1], [2.0, 0.1], [0.1, 0.5]]\n");
  EXPECT_NE(m.find("outside the [domain]"), std::string::npos) << m;
  m = message(polygon + "points = [[0.1, 0.1], [0.2, 0.1], [0.1, 0.5]]\npoints_file = \"x.csv\"\n");
  EXPECT_NE(m.find("not both"), std::string::npos) << m;
  m = message("[[bed]]\nphase = \"sand\"\nprofile = [[0.5, 0.1], [0.2, 0.2]]\nbottom = 0.0\n");
  EXPECT_NE(m.find("x must increase"), std::string::npos) << m;
  m = message("[[bed]]\nphase = \"sand\"\nprofile = [[0.1, 0.1], [0.5, 0.2]]\nbottom = 0.15\n");
  EXPECT_NE(m.find("at or below it"), std::string::npos) << m;
}

// The resolved config.toml holds the points read from files inline: it parses back (in another
// folder) to the same particles.
TEST(Geometry, ResolvedConfigurationKeepsTheShapes) {
  for (const char* name : {"pipeline_on_bed.toml", "sloping_beach.toml"}) {
    const Config a = load_case(std::string(SEDSPH_CASES_DIR) + "/" + name);
    const Config b = parse_case(to_toml(a), kDir + "/resolved.toml");
    std::vector<TaitEOS> eos;
    for (const auto& ph : a.phases) eos.emplace_back(ph.rho0, 20.0);
    const Particles pa = create_particles(a, eos), pb = create_particles(b, eos);
    ASSERT_EQ(pa.size(), pb.size()) << name;
    for (std::size_t i = 0; i < pa.size(); ++i) {
      ASSERT_EQ(pa.pos[i][0], pb.pos[i][0]) << name << " particle " << i;
      ASSERT_EQ(pa.pos[i][1], pb.pos[i][1]) << name << " particle " << i;
      ASSERT_EQ(pa.phase[i], pb.phase[i]) << name << " particle " << i;
    }
  }
}
