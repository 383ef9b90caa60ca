// The CPU path: rfa::Simulation (Eigen's CG); the rendered fields are float
// copies the solver keeps in host memory, which pbvr reads in place.
#include <cmath>

#include "rfa/arrhenius.hpp"
#include "rfa/eigen_cg.hpp"
#include "treatment.hpp"

namespace rfa::app {
namespace {

class CpuRun : public TreatmentRun {
 public:
  CpuRun(const Mesh& mesh, const Tissue& tissue, const Treatment& treatment)
      : points_(pointsByAxis(mesh)),
        tets_(mesh.tets),
        simulation_(mesh, tissue, treatment, solver_),
        temperatureC_(mesh.points.size() / 3),
        death_(mesh.points.size() / 3) {}

  SolveReport step() override {
    simulation_.step();
    return simulation_.lastSolve();
  }
  double time() const override { return simulation_.time(); }
  double maxTemperatureK() const override {
    double maximum = 0.0;
    for (const double t : simulation_.temperature()) maximum = std::max(maximum, t);
    return maximum;
  }
  std::vector<double> temperatureK() const override { return simulation_.temperature(); }
  std::vector<double> damage() const override { return simulation_.damage(); }
  RenderFields renderFields() override {
    const std::vector<double>& t = simulation_.temperature();
    const std::vector<double>& omega = simulation_.damage();
    for (std::size_t i = 0; i < t.size(); ++i) {
      temperatureC_[i] = static_cast<float>(t[i] - 273.15);
      death_[i] = static_cast<float>(deathProbability(omega[i]));
    }
    return {temperatureC_.data(), death_.data(), nullptr};
  }
  const float* pointsX() const override { return points_.data(); }
  const float* pointsY() const override { return points_.data() + points_.size() / 3; }
  const float* pointsZ() const override { return points_.data() + 2 * points_.size() / 3; }
  const std::int32_t* tets() const override { return tets_.data(); }
  const Potential& potential() const override { return simulation_.potential(); }
  std::string solverName() const override { return solver_.name(); }

 private:
  std::vector<float> points_;
  std::vector<std::int32_t> tets_;
  EigenCg solver_;
  Simulation simulation_;
  std::vector<float> temperatureC_, death_;
};

}  // namespace

std::vector<float> pointsByAxis(const Mesh& mesh) {
  const std::size_t n = static_cast<std::size_t>(mesh.pointCount());
  std::vector<float> axes(3 * n);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t axis = 0; axis < 3; ++axis)
      axes[axis * n + p] = static_cast<float>(mesh.points[3 * p + axis]);
  return axes;
}

std::unique_ptr<TreatmentRun> makeCpuRun(const Mesh& mesh, const Tissue& tissue,
                                         const Treatment& treatment) {
  return std::make_unique<CpuRun>(mesh, tissue, treatment);
}

}  // namespace rfa::app
