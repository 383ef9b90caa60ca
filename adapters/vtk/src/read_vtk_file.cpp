// readDataObject: VTK files through VTK's own readers, failures as one FileError.
#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include <vtkDataObject.h>
#include <vtkDataObjectTypes.h>
#include <vtkDataSetReader.h>
#include <vtkExodusIIReader.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkXMLPUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "allocation_failure.hpp"
#include "legacy_cells.hpp"
#include "netcdf_extent.hpp"
#include "pbvr/error.hpp"
#include "pbvr/vtk/io.hpp"
#include "vtk_messages.hpp"
#include "xml_appended.hpp"

namespace pbvr::vtk {
namespace {

enum class Format { None, Xml, ParallelXml, Legacy, Exodus };

bool hasSuffix(std::string_view path, std::string_view suffix) {
  if (path.size() < suffix.size()) return false;
  // `suffix` is lower case; the path may not be (MESH.VTU from Windows tools).
  return std::equal(
      suffix.begin(), suffix.end(), path.end() - suffix.size(),
      [](char lower, char c) { return std::tolower(static_cast<unsigned char>(c)) == lower; });
}

Format formatOf(std::string_view path) {
  if (hasSuffix(path, ".vtu")) return Format::Xml;
  if (hasSuffix(path, ".pvtu")) return Format::ParallelXml;
  if (hasSuffix(path, ".vtk")) return Format::Legacy;
  for (const std::string_view suffix : {".ex2", ".exo", ".e", ".exii"})
    if (hasSuffix(path, suffix)) return Format::Exodus;
  return Format::None;
}

class Failure {
 public:
  Failure(const std::string& path, const detail::MessageCapture& capture)
      : path_(path), capture_(capture) {}

  [[noreturn]] void operator()(const std::string& what) const {
    throw FileError("cannot read '" + path_ + "': " + what);
  }
  // Fails with VTK's first message when the reader failed or reported an
  // error (or, with `warningsFail`, a warning).
  void onVtkMessages(const std::string& fallback, bool failed, bool warningsFail = false) const {
    if (failed || !capture_.errors().empty() || (warningsFail && !capture_.warnings().empty()))
      (*this)(capture_.firstMessage(fallback));
  }

 private:
  const std::string& path_;
  const detail::MessageCapture& capture_;
};

bool endsWithClosingTag(const std::string& path) {
  constexpr std::string_view kClosingTag = "</VTKFile>";
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = file.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 256);
  std::string end(static_cast<std::size_t>(tail), '\0');
  file.seekg(size - tail);
  file.read(end.data(), tail);
  while (!end.empty() && std::isspace(static_cast<unsigned char>(end.back()))) end.pop_back();
  return file && end.ends_with(kClosingTag);
}

template <typename Reader>
vtkSmartPointer<vtkDataObject> readXml(const std::string& path, const Failure& fail,
                                       const char* kind) {
  auto reader = vtkSmartPointer<Reader>::New();
  // CanReadFile parses only the root element: the cheap, quiet test of the suffix.
  if (!reader->CanReadFile(path.c_str()))
    fail(std::string("not a VTK XML ") + kind + " file (its suffix says it is one)");
  // The reader takes appended data by offset and never parses the end of the
  // file; a file cut within its closing tags would pass unnoticed.
  if (!endsWithClosingTag(path)) fail("truncated: it does not end with </VTKFile>");
  if (const std::string problem = detail::checkXmlAppended(path); !problem.empty()) fail(problem);
  reader->SetFileName(path.c_str());
  reader->Update();
  fail.onVtkMessages("the XML reader failed", reader->GetErrorCode() != 0);
  return reader->GetOutputDataObject(0);
}

vtkSmartPointer<vtkDataObject> readLegacy(const std::string& path, const Failure& fail) {
  auto reader = vtkSmartPointer<vtkUnstructuredGridReader>::New();
  reader->SetFileName(path.c_str());
  if (!reader->IsFileUnstructuredGrid()) {
    auto any = vtkSmartPointer<vtkDataSetReader>::New();
    any->SetFileName(path.c_str());
    const int type = any->ReadOutputType();
    if (type < 0) fail("not a legacy VTK file (its suffix says it is one)");
    fail(std::string("a legacy VTK file of a ") + vtkDataObjectTypes::GetClassNameFromTypeId(type) +
         "; only unstructured grids (DATASET UNSTRUCTURED_GRID) hold 3D cells");
  }
  // Without these the reader keeps only the first array of each attribute kind.
  reader->ReadAllScalarsOn();
  reader->ReadAllVectorsOn();
  reader->ReadAllTensorsOn();
  reader->ReadAllNormalsOn();
  reader->ReadAllTCoordsOn();
  reader->ReadAllColorScalarsOn();
  reader->ReadAllFieldsOn();
  if (const std::string problem = detail::checkLegacyCells(path); !problem.empty()) fail(problem);
  reader->Update();
  // A legacy file cut short in its data gives only a warning ("Error reading
  // binary data!") and zeros or a shorter array: warnings fail here too.
  fail.onVtkMessages("the legacy reader failed", reader->GetErrorCode() != 0, true);
  return reader->GetOutputDataObject(0);
}

// Exodus II files are NetCDF (classic, 64-bit offset, CDF-5) or HDF5 files.
// Checked first because the Exodus library reports a foreign file on stderr
// itself.
bool hasExodusSignature(const std::string& path) {
  std::array<char, 8> head{};
  std::ifstream file(path, std::ios::binary);
  file.read(head.data(), head.size());
  const std::string_view bytes(head.data(), static_cast<std::size_t>(file.gcount()));
  return bytes.starts_with("CDF\x01") || bytes.starts_with("CDF\x02") ||
         bytes.starts_with("CDF\x05") || bytes.starts_with("\x89HDF\r\n\x1a\n");
}

vtkSmartPointer<vtkDataObject> readExodus(const std::string& path, const Failure& fail) {
  if (!hasExodusSignature(path))
    fail("not an Exodus II file (neither NetCDF nor HDF5; its suffix says it is one)");
  const detail::NetcdfExtent extent = detail::classicNetcdfExtent(path);
  if (extent.classic) {
    if (!extent.headerComplete) fail("truncated or corrupt: its NetCDF header ends early");
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (size < extent.dataEnd) {
      fail("truncated: its NetCDF header describes " + std::to_string(extent.dataEnd) +
           " bytes, the file has " + std::to_string(size));
    }
  }
  auto reader = vtkSmartPointer<vtkExodusIIReader>::New();
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  fail.onVtkMessages("the Exodus II reader cannot open it", false);
  reader->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
  reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
  // Bookkeeping arrays of the reader, not fields of the simulation.
  reader->GenerateObjectIdCellArrayOff();
  reader->GenerateGlobalElementIdArrayOff();
  reader->GenerateGlobalNodeIdArrayOff();
  reader->GenerateImplicitElementIdArrayOff();
  reader->GenerateImplicitNodeIdArrayOff();
  reader->GenerateFileIdArrayOff();
  reader->Update();
  fail.onVtkMessages("the Exodus II reader failed", reader->GetErrorCode() != 0);
  return reader->GetOutputDataObject(0);
}

vtkSmartPointer<vtkDataObject> readFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw FileError("cannot read '" + path + "': no such file");
  if (!std::filesystem::is_regular_file(path, error))
    throw FileError("cannot read '" + path + "': not a regular file");
  const Format format = formatOf(path);
  if (format == Format::None) {
    throw FileError("cannot read '" + path +
                    "': unknown suffix (the VTK adapter reads .vtu, .pvtu, .vtk, .ex2, .exo, .e "
                    "and .exii)");
  }
  const detail::MessageCapture capture;
  const Failure fail(path, capture);
  vtkSmartPointer<vtkDataObject> data;
  switch (format) {
    case Format::Xml:
      data = readXml<vtkXMLUnstructuredGridReader>(path, fail, "UnstructuredGrid (.vtu)");
      break;
    case Format::ParallelXml:
      data = readXml<vtkXMLPUnstructuredGridReader>(path, fail, "PUnstructuredGrid (.pvtu)");
      break;
    case Format::Legacy:
      data = readLegacy(path, fail);
      break;
    case Format::Exodus:
      data = readExodus(path, fail);
      break;
    case Format::None:
      break;
  }
  if (data == nullptr) fail("the reader returned no data");
  return data;
}

}  // namespace

bool isVtkFile(std::string_view path) {
  return formatOf(path) != Format::None;
}

vtkSmartPointer<vtkDataObject> readDataObject(const std::string& path) {
  return pbvr::detail::convertAllocationFailure("the data read from '" + path + "'",
                                                [&] { return readFile(path); });
}

VtkTetMesh readVtkTetMesh(const std::string& path, const ConvertOptions& options) {
  const vtkSmartPointer<vtkDataObject> data = readDataObject(path);
  // The conversion's messages do not know the file: put its name in front.
  try {
    return fromVtk(data, options);
  } catch (const UnknownFieldError& error) {
    throw UnknownFieldError(path + ": " + error.what());
  } catch (const InvalidMeshError& error) {
    throw InvalidMeshError(path + ": " + error.what());
  } catch (const OutOfMemoryError& error) {
    throw OutOfMemoryError(path + ": " + error.what());
  }
}

TetMesh readMesh(const std::string& path, const ConvertOptions& options) {
  return readVtkTetMesh(path, options).toTetMesh();
}

}  // namespace pbvr::vtk
