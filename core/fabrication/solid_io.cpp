#include "core/fabrication/solid_io.h"

#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <Model/COM/NMR_DLLInterfaces.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace cw::core {
namespace {

template <class T>
char* put(char* at, const T& value) {
  std::memcpy(at, &value, sizeof(T));  // little endian on every platform we build for
  return at + sizeof(T);
}

char* putPoint(char* at, const Eigen::Vector3d& p) {
  for (int k = 0; k < 3; ++k) at = put(at, static_cast<float>(p[k]));
  return at;
}

// Binary records have fixed sizes, so every triangle is written at its own offset in parallel.
constexpr std::size_t kStlHeader = 84, kStlRecord = 50, kPlyVertex = 12, kPlyFace = 13;

std::string encodeStl(const SolidMesh& m, const std::string& name) {
  std::string out(kStlHeader + kStlRecord * m.triangles.size(), '\0');
  std::string header = "binary STL, millimetres: " + name;
  header.resize(80, ' ');
  std::memcpy(out.data(), header.data(), 80);
  put(out.data() + 80, static_cast<std::uint32_t>(m.triangles.size()));
  tbb::parallel_for(std::size_t{0}, m.triangles.size(), [&](std::size_t i) {
    const Eigen::Vector3i& t = m.triangles[i];
    const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    char* at = out.data() + kStlHeader + kStlRecord * i;
    at = putPoint(at, (b - a).cross(c - a).normalized());
    at = putPoint(putPoint(putPoint(at, a), b), c);
    put(at, std::uint16_t{0});
  });
  return out;
}

/** Text lines made in parallel chunks, then joined in order. */
template <class Line>
std::string joinLines(std::size_t count, const Line& line) {
  constexpr std::size_t kChunk = 1 << 16;
  std::vector<std::string> chunks((count + kChunk - 1) / kChunk);
  tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t c) {
    char buffer[128];
    for (std::size_t i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i) chunks[c].append(buffer, line(i, buffer));
  });
  std::string out;
  for (const std::string& c : chunks) out += c;
  return out;
}

std::string encodeObj(const SolidMesh& m, const std::string& name) {
  std::string out = "# " + name + " (millimetres)\no solid\n";
  out += joinLines(m.vertices.size(), [&](std::size_t i, char* b) {
    const Eigen::Vector3d& v = m.vertices[i];
    return static_cast<std::size_t>(std::snprintf(b, 128, "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z()));
  });
  out += joinLines(m.triangles.size(), [&](std::size_t i, char* b) {
    const Eigen::Vector3i& t = m.triangles[i];
    return static_cast<std::size_t>(std::snprintf(b, 128, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1));
  });
  return out;
}

std::string encodePly(const SolidMesh& m, const std::string& name) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment " << name << " (millimetres)\n"
    << "element vertex " << m.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string header = h.str();
  std::string out(header.size() + kPlyVertex * m.vertices.size() + kPlyFace * m.triangles.size(), '\0');
  std::memcpy(out.data(), header.data(), header.size());
  char* vertices = out.data() + header.size();
  char* faces = vertices + kPlyVertex * m.vertices.size();
  tbb::parallel_for(std::size_t{0}, m.vertices.size(), [&](std::size_t i) { putPoint(vertices + kPlyVertex * i, m.vertices[i]); });
  tbb::parallel_for(std::size_t{0}, m.triangles.size(), [&](std::size_t i) {
    char* at = put(faces + kPlyFace * i, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) at = put(at, static_cast<std::int32_t>(m.triangles[i][k]));
  });
  return out;
}

/** Releases lib3mf handles on every path out. */
struct Lib3mfHandle {
  NMR::PLib3MFBase* p = nullptr;
  ~Lib3mfHandle() {
    if (p) NMR::lib3mf_release(p);
  }
};

void check3mf(LIB3MFRESULT r, NMR::PLib3MFBase* owner, const char* what) {
  if (r == 0) return;
  DWORD code = 0;
  LPCSTR message = nullptr;
  if (owner) NMR::lib3mf_getlasterror(owner, &code, &message);
  throw InputError(std::string("3MF: ") + what + " failed" + (message ? std::string(": ") + message : std::string()));
}

std::string encode3mf(const SolidMesh& m, const std::string& name) {
  std::vector<NMR::MODELMESHVERTEX> vertices(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vertices[i].m_fPosition[k] = static_cast<float>(m.vertices[i][k]);
  std::vector<NMR::MODELMESHTRIANGLE> triangles(m.triangles.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) triangles[i].m_nIndices[k] = static_cast<DWORD>(m.triangles[i][k]);
  Lib3mfHandle model, object, item, writer;
  check3mf(NMR::lib3mf_createmodel(&model.p), nullptr, "creating the model");
  check3mf(NMR::lib3mf_model_setunit(model.p, NMR::MODELUNIT_MILLIMETER), model.p, "setting the unit");
  check3mf(NMR::lib3mf_model_addmeshobject(model.p, &object.p), model.p, "adding the mesh");
  check3mf(NMR::lib3mf_object_setnameutf8(object.p, name.c_str()), object.p, "naming the mesh");
  check3mf(NMR::lib3mf_meshobject_setgeometry(object.p, vertices.data(), static_cast<DWORD>(vertices.size()),
                                              triangles.data(), static_cast<DWORD>(triangles.size())),
           object.p, "setting the geometry");
  check3mf(NMR::lib3mf_model_addbuilditem(model.p, object.p, nullptr, &item.p), model.p, "adding the build item");
  check3mf(NMR::lib3mf_model_querywriter(model.p, "3mf", &writer.p), model.p, "opening the writer");
  ULONG64 size = 0;
  check3mf(NMR::lib3mf_writer_getstreamsize(writer.p, &size), writer.p, "sizing the package");
  std::string out(static_cast<std::size_t>(size), '\0');
  check3mf(NMR::lib3mf_writer_writetobuffer(writer.p, reinterpret_cast<BYTE*>(out.data()), size), writer.p,
           "writing the package");
  return out;
}

}  // namespace

std::optional<SolidFormat> solidFormatFor(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return SolidFormat::Stl;
  if (ext == ".obj") return SolidFormat::Obj;
  if (ext == ".ply") return SolidFormat::Ply;
  if (ext == ".3mf") return SolidFormat::ThreeMf;
  return std::nullopt;
}

const char* solidFormatName(SolidFormat format) {
  switch (format) {
    case SolidFormat::Stl: return "STL";
    case SolidFormat::Obj: return "OBJ";
    case SolidFormat::Ply: return "PLY";
    case SolidFormat::ThreeMf: return "3MF";
  }
  return "?";
}

std::string encodeSolid(const SolidMesh& mesh, SolidFormat format, const std::string& name) {
  switch (format) {
    case SolidFormat::Stl: return encodeStl(mesh, name);
    case SolidFormat::Obj: return encodeObj(mesh, name);
    case SolidFormat::Ply: return encodePly(mesh, name);
    case SolidFormat::ThreeMf: return encode3mf(mesh, name);
  }
  throw InputError("unknown solid format");
}

void writeSolid(const SolidMesh& mesh, const std::string& path, const std::string& name) {
  const auto format = solidFormatFor(path);
  if (!format)
    throw InputError("'" + path + "': unknown extension (use .stl, .obj, .ply or .3mf)");
  writeFileAtomically(path, encodeSolid(mesh, *format, name));
}

SolidMesh read3mf(const std::string& path, bool* millimetres) {
  const std::string bytes = readWholeFile(path);
  Lib3mfHandle model, reader, objects, resource;
  check3mf(NMR::lib3mf_createmodel(&model.p), nullptr, "creating the model");
  check3mf(NMR::lib3mf_model_queryreader(model.p, "3mf", &reader.p), model.p, "opening the reader");
  check3mf(NMR::lib3mf_reader_readfrombuffer(reader.p, reinterpret_cast<BYTE*>(const_cast<char*>(bytes.data())),
                                             bytes.size()),
           reader.p, ("reading '" + path + "'").c_str());
  if (millimetres) {
    DWORD unit = 0;
    check3mf(NMR::lib3mf_model_getunit(model.p, &unit), model.p, "reading the unit");
    *millimetres = unit == NMR::MODELUNIT_MILLIMETER;
  }
  check3mf(NMR::lib3mf_model_getmeshobjects(model.p, &objects.p), model.p, "listing the meshes");
  BOOL more = false;
  check3mf(NMR::lib3mf_resourceiterator_movenext(objects.p, &more), objects.p, "listing the meshes");
  if (!more) throw InputError("'" + path + "' holds no mesh object");
  check3mf(NMR::lib3mf_resourceiterator_getcurrent(objects.p, &resource.p), objects.p, "reading the mesh");
  DWORD nv = 0, nt = 0;
  check3mf(NMR::lib3mf_meshobject_getvertexcount(resource.p, &nv), resource.p, "counting vertices");
  check3mf(NMR::lib3mf_meshobject_gettrianglecount(resource.p, &nt), resource.p, "counting triangles");
  std::vector<NMR::MODELMESHVERTEX> v(nv);
  std::vector<NMR::MODELMESHTRIANGLE> t(nt);
  check3mf(NMR::lib3mf_meshobject_getvertices(resource.p, v.data(), nv, nullptr), resource.p, "reading vertices");
  check3mf(NMR::lib3mf_meshobject_gettriangleindices(resource.p, t.data(), nt, nullptr), resource.p, "reading triangles");
  SolidMesh m;
  for (const auto& p : v) m.vertices.emplace_back(p.m_fPosition[0], p.m_fPosition[1], p.m_fPosition[2]);
  for (const auto& f : t)
    m.triangles.emplace_back(static_cast<int>(f.m_nIndices[0]), static_cast<int>(f.m_nIndices[1]),
                             static_cast<int>(f.m_nIndices[2]));
  return m;
}

}  // namespace cw::core
