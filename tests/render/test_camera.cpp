// Camera math: the documented basis and pixel conventions, auto-fitted views, spec parsing.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "io/generators.hpp"
#include "render/camera.hpp"
#include "util/error.hpp"

namespace vki {
namespace {

TEST(Camera, BasisFollowsGluLookAt) {
  Camera c;
  c.eye = {0, -5, 0};
  c.target = {0, 0, 0};
  c.up = {0, 0, 2};  // need not be unit or orthogonal
  c.fov_y_deg = 90;
  CameraBasis b = camera_basis(c, 200, 100);
  EXPECT_NEAR(glm::length(b.forward - glm::dvec3(0, 1, 0)), 0, 1e-15);
  EXPECT_NEAR(glm::length(b.right - glm::dvec3(1, 0, 0)), 0, 1e-15);  // forward x up
  EXPECT_NEAR(glm::length(b.up - glm::dvec3(0, 0, 1)), 0, 1e-15);     // right x forward
  EXPECT_NEAR(b.tan_y, 1.0, 1e-15);
  EXPECT_NEAR(b.tan_x, 2.0, 1e-15);  // horizontal extent = vertical * W/H
}

TEST(Camera, DegenerateCamerasAreRefused) {
  Camera c;
  c.eye = c.target = {1, 2, 3};
  EXPECT_THROW(camera_basis(c, 10, 10), UsageError);
  c.target = {1, 2, 4};  // looking along +z with +z up
  EXPECT_THROW(camera_basis(c, 10, 10), UsageError);
  c.up = {0, 1, 0};
  c.fov_y_deg = 0;
  EXPECT_THROW(camera_basis(c, 10, 10), UsageError);
  c.fov_y_deg = 180;
  EXPECT_THROW(camera_basis(c, 10, 10), UsageError);
  c.fov_y_deg = 60;
  EXPECT_NO_THROW(camera_basis(c, 10, 10));
}

TEST(Camera, ParseSpec) {
  Bounds unit{{0, 0, 0}, {1, 1, 1}, false};
  Camera c = parse_camera("eye=1,2,3:target=0.5,0.5,0:up=0,1,0:fov=30", unit);
  EXPECT_EQ(c.eye, glm::dvec3(1, 2, 3));
  EXPECT_EQ(c.target, glm::dvec3(0.5, 0.5, 0));
  EXPECT_EQ(c.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(c.fov_y_deg, 30);
  Camera d = parse_camera("eye=3,-4,5", unit);
  EXPECT_EQ(d.target, glm::dvec3(0.5, 0.5, 0.5));  // defaults to the bounds' center
  EXPECT_EQ(d.up, glm::dvec3(0, 0, 1));
  EXPECT_EQ(d.fov_y_deg, 40);
  // Double precision survives parsing: far-from-origin scenes depend on it.
  Camera far = parse_camera("eye=100000000.125,0,0:target=0,0,0", unit);
  EXPECT_EQ(far.eye.x, 100000000.125);
}

TEST(Camera, ParseErrorsNameTheProblem) {
  Bounds unit{{0, 0, 0}, {1, 1, 1}, false};
  auto message = [&](const std::string& spec) {
    try {
      parse_camera(spec, unit);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("target=0,0,0").find("eye"), std::string::npos);
  EXPECT_NE(message("eye=1,2").find("three numbers"), std::string::npos);
  EXPECT_NE(message("eye=1,2,x").find("not a number"), std::string::npos);
  EXPECT_NE(message("eye=1,2,3:zoom=2").find("unknown key 'zoom'"), std::string::npos);
  EXPECT_NE(message("eye=0.5,0.5,0.5").find("differ"), std::string::npos);
  EXPECT_NE(message("eye=0.5,0.5,3").find("parallel"), std::string::npos);
  EXPECT_NE(message("eye=1,2,3:fov=0").find("fov"), std::string::npos);
  EXPECT_NE(message("eye=1,2,3:fov=nan").find("fov"), std::string::npos);
  EXPECT_NE(message("eye=inf,2,3").find("finite"), std::string::npos);
  EXPECT_NE(message("eye").find("key=value"), std::string::npos);
}

// Projects a world point to continuous pixel coordinates with the documented conventions.
glm::dvec2 project(const Camera& c, uint32_t w, uint32_t h, glm::dvec3 p) {
  CameraBasis b = camera_basis(c, w, h);
  glm::dvec3 rel = p - c.eye;
  double z = glm::dot(rel, b.forward);
  double x = glm::dot(rel, b.right) / z / b.tan_x, y = glm::dot(rel, b.up) / z / b.tan_y;
  return {(x + 1) * 0.5 * w, (1 - y) * 0.5 * h};  // row 0 at the top
}

TEST(Camera, FittedViewsKeepTheWholeBoxInTheImage) {
  Bounds box{{-1, 2, 10}, {3, 2.5, 18}, false};
  for (View v : {View::Iso, View::Front, View::Top, View::Side}) {
    for (auto [w, h] : {std::pair{640u, 480u}, {100u, 400u}, {1u, 1u}}) {
      Camera c = fit_view(v, box, w, h);
      for (int corner = 0; corner < 8; ++corner) {
        glm::dvec3 p((corner & 1) ? box.hi.x : box.lo.x, (corner & 2) ? box.hi.y : box.lo.y,
                     (corner & 4) ? box.hi.z : box.lo.z);
        glm::dvec2 px = project(c, w, h, p);
        EXPECT_GE(px.x, 0);
        EXPECT_LE(px.x, w);
        EXPECT_GE(px.y, 0);
        EXPECT_LE(px.y, h);
      }
    }
  }
}

TEST(Camera, ViewDirections) {
  Bounds box{{0, 0, 0}, {1, 1, 1}, false};
  Camera top = fit_view(View::Top, box, 10, 10);
  EXPECT_GT(top.eye.z, 1);
  EXPECT_EQ(top.up, glm::dvec3(0, 1, 0));
  EXPECT_LT(fit_view(View::Front, box, 10, 10).eye.y, 0);
  EXPECT_GT(fit_view(View::Side, box, 10, 10).eye.x, 1);
  Camera iso = fit_view(View::Iso, box, 10, 10);
  EXPECT_GT(iso.eye.x, 1);
  EXPECT_LT(iso.eye.y, 0);
  EXPECT_GT(iso.eye.z, 1);
  EXPECT_EQ(parse_view("side"), View::Side);
  EXPECT_THROW(parse_view("diagonal"), UsageError);
}

TEST(Camera, PointAtImageCenterProjectsToCenterAndTopRowIsUp) {
  Camera c;
  c.eye = {0, -10, 0};
  c.target = {0, 0, 0};
  glm::dvec2 center = project(c, 101, 51, {0, 0, 0});
  EXPECT_NEAR(center.x, 50.5, 1e-12);
  EXPECT_NEAR(center.y, 25.5, 1e-12);
  EXPECT_LT(project(c, 101, 51, {0, 0, 1}).y, 25.5);  // +up is towards row 0
  EXPECT_GT(project(c, 101, 51, {1, 0, 0}).x, 50.5);  // +right is towards higher columns
}

TEST(Camera, BoundsIgnoreInvalidParticles) {
  Particles p;
  p.spheres = {{0, 0, 0, 1}, {NAN, 0, 0, 1}, {5, 5, 5, -1}, {2, 0, 0, 0.5}};
  Bounds b = particle_bounds(p);
  EXPECT_FALSE(b.empty);
  EXPECT_EQ(b.lo, glm::dvec3(-1, -1, -1));
  EXPECT_EQ(b.hi, glm::dvec3(2.5, 1, 1));
  EXPECT_TRUE(particle_bounds(Particles{}).empty);
}

}  // namespace
}  // namespace vki
