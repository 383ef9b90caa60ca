// Depth-key precision (issue 21): two particles 1e-6 of their depth apart
// along the view keep their order in the 64-bit keys (core/key.hpp), in the
// far half of a scene at the origin and of one 1e15 from it.
//
// The analysis. A key's high word is the bits of the float view depth, and
// a non-negative float's bits order as the float does, so two particles keep
// their order when their computed float depths do. The kernels compute
// (core/particle_math.inl, projectLanes) depth = fl(fl(fl(dx f0) + fl(dy f1))
// + fl(dz f2)) with d = fl(p - e), from the particle p, the eye e and the
// unit forward vector f, all float in the Scene's frame (relative to
// Scene::origin; the camera is moved with it in double). With u = 2^-24 and
// t = |p - e| the particle's distance from the eye:
//  * each fl(p_i - e_i) is off by at most u |d_i|, which moves the depth by
//    at most u sum |d_i f_i| <= u t (Cauchy-Schwarz, |f| = 1);
//  * three products and two sums add at most gamma_3 sum |d_i f_i| <= 3.0001 u t;
// so each depth is within 4.0001 u t of the exact (q - e) . f, with e and f
// shared by both particles, and the two are ordered when their exact depths
// differ by more than 8.0002 u t = 4.8e-7 t. Rounding the two particles'
// points to float (each coordinate by u |p_i|, |p| <= 2 R here, R the
// mesh's radius, and t >= 2.7 R with the framed camera) changes their depth
// difference by at most 2 sqrt(3) u 2 R <= 2.6 u t = 1.5e-7 t. A separation
// of 1e-6 t is above the sum, 6.3e-7 t: the order is kept for every pair,
// not just most.
//
// Far from the origin this holds because the Scene's frame is: in world
// coordinates as floats, a scene at 1e15 has points 6.7e7 apart (float's
// spacing there), and the same pairs tie.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/key.hpp"
#include "core/projection.hpp"
#include "core/rng.hpp"
#include "frame_plan.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/scene.hpp"
#include "support/scenes.hpp"

namespace pbvr {
namespace {

constexpr int kPairs = 20'000;

TetMesh boxAt(double offset) {
  TetMesh mesh = test::xRampBox(3);
  for (double& v : mesh.xyz) v = v * 1e4 + offset;  // R = 1.7e4, as FarOffset's 1e15 mesh
  return mesh;
}

struct PairsKept {
  int kept = 0, inView = 0;
};

// kPairs pairs on random rays inside the image: p at a depth in the far half
// of the mesh's bounding sphere, q 1e-6 of that depth beyond it along f.
// Built in double in the frame of `view` and `shift` (the Scene's origin
// when the view is in the Scene's frame), rounded to float, projected and
// keyed as the kernels do.
PairsKept keptPairs(const detail::ProjectionView& view, const Vec3& shift, const Vec3& eye,
                    double centreDepth, double radius) {
  PairsKept result;
  const double tanHalf = view.centerY / view.focal;
  for (int i = 0; i < kPairs; ++i) {
    const detail::RandomWords r = detail::randomWords(17, 0, i, detail::RandomPurpose::Particle);
    const double depth = centreDepth + radius * (0.5 + 0.5 * detail::unitDouble(r.w[0], r.w[1]));
    const double a = (2.0 * detail::unitDouble(r.w[2], r.w[3]) - 1.0) * 0.9 * tanHalf;
    const double b = (2.0 * detail::unitDouble(r.w[1], r.w[2]) - 1.0) * 0.9 * tanHalf;
    float p[3], q[3];
    for (int k = 0; k < 3; ++k) {
      const double direction = view.forward[k] + a * view.right[k] + b * view.up[k];
      const double at = eye[k] - shift[k] + depth * direction;
      p[k] = static_cast<float>(at);
      q[k] = static_cast<float>(at + 1e-6 * depth * view.forward[k]);
    }
    const detail::Projected near = detail::projectPoint(view, p[0], p[1], p[2]);
    const detail::Projected far = detail::projectPoint(view, q[0], q[1], q[2]);
    if (!near.inView || !far.inView) continue;
    ++result.inView;
    result.kept += detail::makeKey(near.depth, 0) < detail::makeKey(far.depth, 0);
  }
  return result;
}

TEST(NumericsDepthKeys, ParticlesOneMillionthOfTheirDepthApartKeepTheirOrder) {
  for (const double offset : {0.0, 1e15}) {
    SCOPED_TRACE(offset);
    const TetMesh mesh = boxAt(offset);
    const Scene scene(mesh.view(), "x");
    const Camera world = Camera::frame(scene.bounds(), 1.0, 30.0, 20.0);
    const double radius = scene.bounds().radius();
    const double centreDepth = world.distance();
    ASSERT_GE(centreDepth - radius, 2.7 * radius);  // t >= 2.7 R, as the analysis takes
    // The view the kernels get: in the Scene's frame, eye and points relative
    // to its origin.
    const detail::ProjectionView view =
        detail::makeProjection(detail::cameraInSceneFrame(world, scene), 512, 512);
    const PairsKept kept = keptPairs(view, scene.origin(), world.eye, centreDepth, radius);
    EXPECT_GT(kept.inView, kPairs * 9 / 10);
    EXPECT_EQ(kept.kept, kept.inView);
    if (offset == 0.0) continue;
    // The same pairs in world coordinates as floats: 6.7e7 apart, they tie
    // (or leave the view).
    const PairsKept worldFloats = keptPairs(detail::makeProjection(world, 512, 512),
                                            {0.0, 0.0, 0.0}, world.eye, centreDepth, radius);
    EXPECT_LT(worldFloats.kept, kPairs / 10);
  }
}

}  // namespace
}  // namespace pbvr
