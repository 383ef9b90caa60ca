// pbvr benchmarks: reading and converting VTK files through the adapter (its own
// executable, so that bench_render needs no VTK on the GPU machine).
//
// Wall time per iteration, median of the repetitions; the file is in the page
// cache after the first read, so the figures are VTK's parsing and the split.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "pbvr/error.hpp"
#include "pbvr/vtk/vtk_adapter.hpp"

namespace {

std::string dataFile(const std::string& name) {
  const char* fromEnv = std::getenv("PBVR_DATA_DIR");
  return std::string(fromEnv != nullptr && *fromEnv != '\0' ? fromEnv : PBVR_BENCH_DATA_DIR) + "/" +
         name;
}

// The reader's dataset only (VTK's XML parsing and decompression).
void BM_Read(benchmark::State& state, const std::string& name) {
  for (auto _ : state) benchmark::DoNotOptimize(pbvr::vtk::readDataObject(dataFile(name)));
}

// Only the conversion of a grid read once: the split, points shared, fields.
void BM_Convert(benchmark::State& state, const std::string& name) {
  const vtkSmartPointer<vtkDataObject> data = pbvr::vtk::readDataObject(dataFile(name));
  for (auto _ : state) benchmark::DoNotOptimize(pbvr::vtk::fromVtk(data));
}

// Read + convert, the view sharing VTK's arrays (pbvr::vtk::readVtkTetMesh).
void BM_ReadConvert(benchmark::State& state, const std::string& name) {
  for (auto _ : state) benchmark::DoNotOptimize(pbvr::vtk::readVtkTetMesh(dataFile(name)));
}

// Read + convert + copy into an owning double TetMesh, as pbvr-render does.
void BM_ReadConvertCopy(benchmark::State& state, const std::string& name) {
  for (auto _ : state) benchmark::DoNotOptimize(pbvr::vtk::readMesh(dataFile(name)));
}

void registerAll() {
  for (const char* name : {"bluntfin.vtu", "fire_ug_hex.vtu", "disk_out_ref.ex2"}) {
    for (const auto& [family, function] :
         {std::pair{"BM_Read", &BM_Read}, std::pair{"BM_Convert", &BM_Convert},
          std::pair{"BM_ReadConvert", &BM_ReadConvert},
          std::pair{"BM_ReadConvertCopy", &BM_ReadConvertCopy}}) {
      benchmark::RegisterBenchmark((std::string(family) + "/" + name).c_str(), function,
                                   std::string(name))
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->Repetitions(9)
          ->ReportAggregatesOnly(true)
          ->ComputeStatistics("min", [](const std::vector<double>& v) {
            return *std::min_element(v.begin(), v.end());
          });
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    registerAll();
    benchmark::RunSpecifiedBenchmarks();
  } catch (const pbvr::Error& error) {
    std::fprintf(stderr, "bench_vtk_read: %s\n", error.what());
    return 1;
  }
  benchmark::Shutdown();
  return 0;
}
