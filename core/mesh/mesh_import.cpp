#include "core/mesh/mesh_import.h"

#include "core/mesh/mesh_precheck.h"
#include "core/mesh/openmesh_traits.h"
#include "core/util/input_error.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace cw::core {
namespace {

using ReaderMesh = openmesh::PolyMesh;

/** Records vertices and faces exactly as the OpenMesh reader delivers them, before OpenMesh's
 *  own topology checks drop or rewrite any, so that validation can name the offending element. */
class RecordingImporter : public OpenMesh::IO::ImporterT<ReaderMesh> {
public:
  explicit RecordingImporter(ReaderMesh& mesh) : ImporterT<ReaderMesh>(mesh) {}
  PolygonSoup soup;

  // Readers add vertices with a point, or empty and set the point later (PLY). OpenMesh may
  // append duplicate vertices of its own while repairing a face, so keep a handle -> soup map.
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override { return record(ImporterT::add_vertex(p), p); }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override { return record(ImporterT::add_vertex(p), p); }
  OpenMesh::VertexHandle add_vertex() override { return record(ImporterT::add_vertex(), OpenMesh::Vec3d(0, 0, 0)); }
  void set_point(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f& p) override {
    ImporterT::set_point(vh, p);
    if (const int i = soupIndex(vh.idx()); i >= 0) soup.vertices[i] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  OpenMesh::FaceHandle add_face(const VHandles& indices) override {
    std::vector<int> poly;
    poly.reserve(indices.size());
    for (const auto& vh : indices) poly.push_back(vh.is_valid() ? soupIndex(vh.idx()) : vh.idx());
    soup.polygons.push_back(std::move(poly));
    return ImporterT::add_face(indices);
  }

private:
  template <typename P>
  OpenMesh::VertexHandle record(OpenMesh::VertexHandle vh, const P& p) {
    if (vh.idx() >= static_cast<int>(handleToSoup_.size())) handleToSoup_.resize(vh.idx() + 1, -1);
    handleToSoup_[vh.idx()] = static_cast<int>(soup.vertices.size());
    soup.vertices.emplace_back(p[0], p[1], p[2]);
    return vh;
  }
  /** Indices beyond what was read stay as they are, so validation reports them as out of range. */
  int soupIndex(int handle) const {
    if (handle >= 0 && handle < static_cast<int>(handleToSoup_.size()) && handleToSoup_[handle] >= 0)
      return handleToSoup_[handle];
    return handle >= static_cast<int>(handleToSoup_.size()) ? handle : -1;
  }
  std::vector<int> handleToSoup_;
};

/** Silences OpenMesh's console chatter (complex-edge warnings) while a file is read: our own
 *  validation reports problems, with element indices. */
class QuietOpenMesh {
public:
  QuietOpenMesh() { omerr().disable(); omlog().disable(); omout().disable(); }
  ~QuietOpenMesh() { omerr().enable(); omlog().enable(); omout().enable(); }
};

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool looksBinary(const std::string& bytes, const std::string& ext) {
  if (ext == "ply") return bytes.find("format ascii") == std::string::npos;
  if (ext == "off") return offIsBinary(bytes);
  if (ext == "stl") return bytes.compare(0, 5, "solid") != 0 || bytes.find("facet") == std::string::npos;
  return bytes.find('\0') != std::string::npos;
}

/** OpenMesh's text readers skip or misread non-finite numbers, which would shift every later
 *  vertex index, so find them first and report the line. */
void rejectNonFiniteTokens(const std::string& bytes, const std::string& file) {
  std::istringstream in(bytes);
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream tokens(line);
    std::string tok;
    while (tokens >> tok) {
      char* end = nullptr;
      const double value = std::strtod(tok.c_str(), &end);
      if (end != tok.c_str() && *end == '\0' && !std::isfinite(value))
        throw InputError(file + ": line " + std::to_string(lineNo) + ": non-finite number '" + tok +
                         "' (coordinates must be finite)");
    }
  }
}

/** OpenMesh's OBJ reader silently drops faces that repeat a vertex and offers no line numbers,
 *  so check face lines first: every index in range (negative ones count back from the end of
 *  the vertices read so far), none repeated unless repairing (then the faces that do, which the
 *  reader drops, are counted). The mesh itself is still read by OpenMesh. */
int checkObjFaceLines(const std::string& bytes, const std::string& file, bool allowRepeats) {
  std::istringstream in(bytes);
  std::string line;
  long vertices = 0;
  std::vector<std::pair<int, std::vector<long>>> faces;  // line number, resolved 1-based indices
  int repeating = 0;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    std::istringstream tokens(line);
    std::string tag;
    if (!(tokens >> tag)) continue;
    if (tag == "v") { ++vertices; continue; }
    if (tag != "f") continue;
    std::vector<long> idx;
    std::string tok;
    while (tokens >> tok) {
      char* end = nullptr;
      const long i = std::strtol(tok.c_str(), &end, 10);
      if (end == tok.c_str())
        throw InputError(file + ": line " + std::to_string(lineNo) + ": face index '" + tok + "' is not a number");
      idx.push_back(i < 0 ? vertices + i + 1 : i);
    }
    if (idx.size() < 3)
      throw InputError(file + ": line " + std::to_string(lineNo) + ": a face needs at least 3 vertices");
    faces.emplace_back(lineNo, std::move(idx));
  }
  for (const auto& [lineNo, idx] : faces) {
    for (long i : idx)
      if (i < 1 || i > vertices)
        throw InputError(file + ": line " + std::to_string(lineNo) + ": face refers to vertex " +
                         std::to_string(i) + ", but the file has " + std::to_string(vertices) + " vertices");
    std::vector<long> sorted = idx;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) continue;
    if (!allowRepeats)
      throw InputError(file + ": line " + std::to_string(lineNo) + ": face uses the same vertex more than once");
    ++repeating;
  }
  return repeating;
}

/** OBJ lets a line go on after a backslash at its end (Rhino writes long faces so); OpenMesh's
 *  reader does not, so join such lines, moving each swallowed line break to the end of the joined
 *  line: later lines keep their numbers in messages. */
std::string joinObjContinuations(const std::string& bytes) {
  std::string out;
  out.reserve(bytes.size());
  int swallowed = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (bytes[i] == '\\') {
      std::size_t j = i + 1;
      if (j < bytes.size() && bytes[j] == '\r') ++j;
      if (j < bytes.size() && bytes[j] == '\n') {
        out += ' ';
        ++swallowed;
        i = j;
        continue;
      }
    }
    out += bytes[i];
    if (bytes[i] == '\n') out.append(static_cast<std::size_t>(std::exchange(swallowed, 0)), '\n');
  }
  return out;
}

/** STL stores every triangle with its own corners: merge exactly coincident corners so the
 *  surface is connected. */
void weldCoincidentVertices(PolygonSoup& soup, MeshBuildNotes& notes) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(soup.vertices.size());
  std::vector<Eigen::Vector3d> welded;
  for (std::size_t v = 0; v < soup.vertices.size(); ++v) {
    const auto& p = soup.vertices[v];
    auto [it, fresh] = index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(welded.size()));
    if (fresh) welded.push_back(p);
    remap[v] = it->second;
  }
  for (auto& poly : soup.polygons)
    for (int& i : poly)
      if (i >= 0 && static_cast<std::size_t>(i) < remap.size()) i = remap[i];
  const auto merged = soup.vertices.size() - welded.size();
  if (merged > 0)
    notes.messages.push_back("welded " + std::to_string(merged) + " coincident STL corners");
  soup.vertices = std::move(welded);
}

/** Welds an STL soup, repairs it if asked, then validates and triangulates. */
MeshImportResult finishImport(PolygonSoup soup, const std::string& ext, const std::string& file,
                              const MeshImportOptions& options) {
  MeshImportResult result;
  result.format = ext;
  if (ext == "stl") weldCoincidentVertices(soup, result.notes);
  const bool hadFaces = !soup.polygons.empty();
  try {
    if (options.repair) soup = repairSoup(soup, options.repairOptions, &result.repair);
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what());
  }
  if (options.repair && hadFaces && soup.polygons.empty())
    throw InputError(file + ": nothing is left after the repair (" + result.repair.summary() +
                     "): every face was degenerate or a duplicate");
  try {
    result.mesh = controlMeshFromSoup(soup, &result.notes);
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what() + (options.repair ? " (still, after the repair)" : ""));
  }
  return result;
}

}  // namespace

const std::vector<std::string>& supportedMeshFormats() {
  static const std::vector<std::string> formats{"obj", "off", "ply", "stl"};
  return formats;
}

MeshImportResult importMesh(const std::string& path, const MeshImportOptions& options) {
  const std::string file = std::filesystem::path(path).filename().string();
  const std::string ext = lowerExtension(path);
  const auto& formats = supportedMeshFormats();
  if (std::find(formats.begin(), formats.end(), ext) == formats.end())
    throw InputError(file + ": unknown mesh format '" + (ext.empty() ? std::string("(none)") : "." + ext) +
                     "' (supported: .obj, .off, .ply, .stl)");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a mesh file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(path + ": cannot be opened for reading (permissions?)");
  const std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  return importMeshBytes(bytes, ext, file, options);
}

MeshImportResult importMeshBytes(const std::string& raw, const std::string& ext, const std::string& file,
                                 const MeshImportOptions& options) {
  const bool continued =
      ext == "obj" && (raw.find("\\\n") != std::string::npos || raw.find("\\\r\n") != std::string::npos);
  const std::string joined = continued ? joinObjContinuations(raw) : std::string();
  const std::string& bytes = continued ? joined : raw;
  const auto& formats = supportedMeshFormats();
  if (std::find(formats.begin(), formats.end(), ext) == formats.end())
    throw InputError(file + ": unknown mesh format '." + ext + "' (supported: .obj, .off, .ply, .stl)");
  if (bytes.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(file + ": the file is empty");
  precheckMeshBytes(bytes, ext, file);
  const bool binary = looksBinary(bytes, ext);
  if (!binary) rejectNonFiniteTokens(bytes, file);
  const int droppedByReader = ext == "obj" ? checkObjFaceLines(bytes, file, options.repair) : 0;

  if (ext == "off") return finishImport(readOff(bytes, file), ext, file, options);  // ours: see mesh_precheck.cpp
  ReaderMesh readerMesh;
  RecordingImporter importer(readerMesh);
  bool ok = false;
  {
    QuietOpenMesh quiet;
    OpenMesh::IO::Options options;
    if (binary && ext != "obj") options += OpenMesh::IO::Options::Binary;  // a stream cannot be sniffed
    std::istringstream in(bytes, std::ios::binary);
    ok = OpenMesh::IO::IOManager().read(in, ext, importer, options);
  }
  if (!ok && importer.soup.vertices.empty())
    throw InputError(file + ": not a readable ." + ext + " file (the reader found no mesh data)");

  MeshImportResult result = finishImport(std::move(importer.soup), ext, file, options);
  result.repair.degenerateFaces += droppedByReader;
  return result;
}

}  // namespace cw::core
