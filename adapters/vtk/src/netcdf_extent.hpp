// How long a classic NetCDF file (the container of most Exodus II files) must be.
//
// The NetCDF library reads a truncated classic file without complaint and fills
// the missing data with zeros, so an Exodus file cut short would render as a
// silently wrong image. Its header says where every variable's data ends:
// comparing that with the file size finds the truncation.
#pragma once

#include <cstdint>
#include <string>

namespace pbvr::vtk::detail {

struct NetcdfExtent {
  bool classic = false;         // "CDF" 1, 2 or 5; false for HDF5 (NetCDF-4) files
  bool headerComplete = false;  // the header could be read to its end
  std::uint64_t dataEnd = 0;    // the end of the last variable's data, in bytes
};

/// Reads the header of the file at `path` (never more than the header).
NetcdfExtent classicNetcdfExtent(const std::string& path);

}  // namespace pbvr::vtk::detail
