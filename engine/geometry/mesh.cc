#include "engine/geometry/mesh.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "engine/common/random.h"

namespace automoma::geometry {
namespace {

namespace fs = std::filesystem;

// The longest a mesh import may take (assimp hangs on some malformed files).
constexpr std::chrono::seconds kMeshImportTimeout{60};

constexpr unsigned kImportFlags =
    aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;

// Assimp opens more than the file it is given: an OBJ's material library, a
// glTF's buffers and images, a Collada's external references. Those must lie
// in the mesh's own folder (or below it) and, with a resolver, pass it like
// the mesh itself, so a mesh inside the asset roots cannot make the server
// read a file outside them (meshes are reloaded later without the request's
// resolver, hence the folder rule on its own too).
class ConfinedIOSystem final : public Assimp::DefaultIOSystem {
 public:
  ConfinedIOSystem(const fs::path& mesh_path, const FileResolver* files)
      : folder_({fs::absolute(mesh_path).parent_path().string()}), files_(files) {}
  bool Exists(const char* file) const override {
    const std::optional<fs::path> allowed = Allowed(file);
    return allowed.has_value() && Assimp::DefaultIOSystem::Exists(allowed->c_str());
  }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    const std::string_view m(mode == nullptr ? "rb" : mode);
    if (m.find_first_of("wa+") != std::string_view::npos) return nullptr;  // read-only
    const std::optional<fs::path> allowed = Allowed(file);
    return allowed.has_value() ? Assimp::DefaultIOSystem::Open(allowed->c_str(), "rb") : nullptr;
  }

 private:
  std::optional<fs::path> Allowed(const char* file) const {
    if (file == nullptr) return std::nullopt;
    absl::StatusOr<fs::path> resolved = folder_.Resolve(file, "file referenced by a mesh");
    if (!resolved.ok()) return std::nullopt;
    if (files_ != nullptr && !files_->Resolve(*resolved, "file referenced by a mesh").ok()) {
      return std::nullopt;
    }
    return *std::move(resolved);
  }
  const RootedFileResolver folder_;  // the mesh's own folder
  const FileResolver* files_;
};

void ConfigureImporter(Assimp::Importer* importer) {
  importer->SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer->SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                               aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return out;
}

// Accumulates the triangles of `node` and its descendants, mapped by the
// product of node transforms from the root.
void CollectNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& T_parent,
                 std::vector<Eigen::Vector3d>* vertices, std::vector<Eigen::Vector3i>* triangles) {
  const Eigen::Matrix4d T = T_parent * ToEigen(node.mTransformation);
  const bool flip = T.topLeftCorner<3, 3>().determinant() < 0.0;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    const int base = static_cast<int>(vertices->size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      vertices->push_back((T * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      Eigen::Vector3i t(base + static_cast<int>(face.mIndices[0]),
                        base + static_cast<int>(face.mIndices[1]),
                        base + static_cast<int>(face.mIndices[2]));
      if (flip) std::swap(t[1], t[2]);
      triangles->push_back(t);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    CollectNode(scene, *node.mChildren[c], T, vertices, triangles);
  }
}

TriangleMesh CollectScene(const aiScene& scene) {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  CollectNode(scene, *scene.mRootNode, Eigen::Matrix4d::Identity(), &vertices, &triangles);
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) mesh.vertices.row(i) = vertices[i].transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t i = 0; i < triangles.size(); ++i) mesh.triangles.row(i) = triangles[i].transpose();
  return mesh;
}

// Whether the installed assimp already maps COLLADA <unit meter> into the
// scene (it did so in 5.2 through the root node; other versions differ).
// Probed once on an in-memory file with meter="0.5".
bool AssimpAppliesColladaUnit() {
  static const bool applies = [] {
    static constexpr char kProbe[] = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit name="probe" meter="0.5"/><up_axis>Z_UP</up_axis></asset>
 <library_geometries><geometry id="g"><mesh>
  <source id="p"><float_array id="pa" count="9">0 0 0 2 0 0 0 2 0</float_array>
   <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
   <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
  <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
  <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
 </mesh></geometry></library_geometries>
 <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node>
 </visual_scene></library_visual_scenes>
 <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)";
    Assimp::Importer importer;
    ConfigureImporter(&importer);
    const aiScene* scene =
        importer.ReadFileFromMemory(kProbe, sizeof(kProbe) - 1, kImportFlags, "dae");
    if (scene == nullptr || scene->mRootNode == nullptr) return false;
    const TriangleMesh mesh = CollectScene(*scene);
    if (mesh.vertices.rows() == 0) return false;
    const double extent = mesh.vertices.col(0).maxCoeff() - mesh.vertices.col(0).minCoeff();
    return std::abs(extent - 1.0) < 1e-6;
  }();
  return applies;
}

// assimp 5.2's PLY reader loops forever on a header it cannot parse (cut
// off before end_header, or a garbled element line: found by fuzz_mesh), so
// a PLY header is checked here first. Header grammar (PLY 1.0): "ply",
// "format <ascii|binary_little_endian|binary_big_endian> 1.0", "comment ...",
// "obj_info ...", "element <name> <count>", "property <type> <name>",
// "property list <count type> <item type> <name>", "end_header".
absl::Status CheckPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(64 << 10, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const bool ply_extension = absl::AsciiStrToLower(fs::path(path).extension().string()) == ".ply";
  if (!ply_extension && head.rfind("ply", 0) != 0) return absl::OkStatus();  // not a PLY file
  const size_t first_end = head.find_first_of("\r\n");
  if (first_end == std::string::npos || head.substr(0, first_end) != "ply") {
    return absl::InvalidArgumentError(
        absl::StrCat("PLY mesh ", path, ": the first line must be 'ply'"));
  }
  static const std::vector<std::string> kTypes = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  const auto is_type = [&](const std::string& t) {
    return std::find(kTypes.begin(), kTypes.end(), t) != kTypes.end();
  };
  const auto bad = [&](int line, const std::string& why) {
    return absl::InvalidArgumentError(
        absl::StrCat("PLY mesh ", path, ": header line ", line, ": ", why));
  };
  size_t begin = 0;
  for (int line = 1; begin < head.size(); ++line) {
    const size_t end = head.find('\n', begin);
    if (end == std::string::npos) break;
    std::string text = head.substr(begin, end - begin);
    begin = end + 1;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::vector<std::string> words =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (line == 1) continue;  // "ply"
    if (words.empty()) return bad(line, "empty line");
    const std::string& key = words[0];
    if (key == "end_header") return absl::OkStatus();
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (words.size() != 3 || (words[1] != "ascii" && words[1] != "binary_little_endian" &&
                                words[1] != "binary_big_endian")) {
        return bad(line, "expected 'format <ascii|binary_*> <version>'");
      }
    } else if (key == "element") {
      uint64_t count = 0;
      if (words.size() != 3 || !absl::SimpleAtoi(words[2], &count)) {
        return bad(line, "expected 'element <name> <count>'");
      }
    } else if (key == "property") {
      const bool list =
          words.size() == 5 && words[1] == "list" && is_type(words[2]) && is_type(words[3]);
      if (!list && !(words.size() == 3 && is_type(words[1]))) {
        return bad(line,
                   "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
    } else {
      return bad(line, absl::StrCat("unknown keyword '", key.substr(0, 32), "'"));
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat("PLY mesh ", path, ": no end_header in its first ", head.size(), " bytes"));
}

// The meter="..." of the first <unit> inside the document's <asset>, if any.
std::optional<double> ReadColladaUnitMeter(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  constexpr size_t kChunk = 1 << 16;
  constexpr size_t kMaxHeader = 1 << 22;
  while (text.size() < kMaxHeader) {
    const size_t old_size = text.size();
    text.resize(old_size + kChunk);
    in.read(text.data() + old_size, static_cast<std::streamsize>(kChunk));
    text.resize(old_size + static_cast<size_t>(in.gcount()));
    if (text.find("</asset>") != std::string::npos || !in) break;
  }
  const size_t asset = text.find("<asset");
  if (asset == std::string::npos) return std::nullopt;
  const size_t asset_end = text.find("</asset>", asset);
  size_t unit = text.find("<unit", asset);
  if (unit == std::string::npos || (asset_end != std::string::npos && unit > asset_end)) {
    return std::nullopt;
  }
  const size_t tag_end = text.find('>', unit);
  const std::string tag = text.substr(unit, tag_end == std::string::npos ? 256 : tag_end - unit);
  size_t pos = tag.find("meter");
  while (pos != std::string::npos) {
    size_t p = pos + 5;
    while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
    if (p < tag.size() && tag[p] == '=') {
      ++p;
      while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
      if (p < tag.size() && (tag[p] == '"' || tag[p] == '\'')) {
        const char quote = tag[p];
        const size_t close = tag.find(quote, p + 1);
        if (close == std::string::npos) return std::nullopt;
        const std::string value = tag.substr(p + 1, close - p - 1);
        char* end = nullptr;
        const double meter = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || !std::isfinite(meter) || meter <= 0.0) return std::nullopt;
        return meter;
      }
    }
    pos = tag.find("meter", pos + 5);
  }
  return std::nullopt;
}

bool IsColladaPath(const std::string& path) {
  const std::string ext = absl::AsciiStrToLower(fs::path(path).extension().string());
  return ext == ".dae";
}

void FlipOrientation(TriangleMesh* mesh) { mesh->triangles.col(1).swap(mesh->triangles.col(2)); }

// The assimp import itself, in this process.
absl::StatusOr<TriangleMesh> ImportWithAssimp(const std::string& path, const FileResolver* files) {
  Assimp::Importer importer;
  ConfigureImporter(&importer);
  importer.SetIOHandler(new ConfinedIOSystem(path, files));  // owned by the importer
  // Read with only assimp's structure validation, then post-process: the
  // post-processing steps assert (abort the process) on faces a broken file
  // leaves behind (an OFF file cut short: a face without indices, found by
  // fuzz_mesh), which the validation step reports as an error instead.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene != nullptr && scene->mRootNode != nullptr) {
    scene = importer.ApplyPostProcessing(kImportFlags);
  }
  if (scene == nullptr || scene->mRootNode == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot read mesh file ", path, ": ", importer.GetErrorString()));
  }
  TriangleMesh mesh = CollectScene(*scene);
  if (mesh.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("mesh file ", path, " holds no triangles"));
  }
  return mesh;
}

// Child → parent message of ImportIsolated: 'M', rows of vertices and
// triangles (int64 each), the vertices (doubles), the triangles (ints); or
// 'E', the status code (int32), the message.
std::string EncodeImport(const absl::StatusOr<TriangleMesh>& mesh) {
  std::string out;
  const auto put = [&out](const void* data, size_t n) {
    out.append(static_cast<const char*>(data), n);
  };
  if (!mesh.ok()) {
    out.push_back('E');
    const int32_t code = static_cast<int32_t>(mesh.status().code());
    put(&code, sizeof(code));
    out.append(mesh.status().message().data(), mesh.status().message().size());
    return out;
  }
  out.push_back('M');
  const int64_t rows[2] = {mesh->vertices.rows(), mesh->triangles.rows()};
  put(rows, sizeof(rows));
  put(mesh->vertices.data(), sizeof(double) * static_cast<size_t>(mesh->vertices.size()));
  put(mesh->triangles.data(), sizeof(int) * static_cast<size_t>(mesh->triangles.size()));
  return out;
}

absl::StatusOr<TriangleMesh> DecodeImport(const std::string& in, const std::string& path) {
  const auto truncated = [&] {
    return absl::InternalError(
        absl::StrCat("mesh importer for ", path, " sent a truncated answer"));
  };
  if (in.empty()) return truncated();
  if (in[0] == 'E') {
    int32_t code = 0;
    if (in.size() < 1 + sizeof(code)) return truncated();
    std::memcpy(&code, in.data() + 1, sizeof(code));
    return absl::Status(static_cast<absl::StatusCode>(code), in.substr(1 + sizeof(code)));
  }
  int64_t rows[2] = {0, 0};
  if (in[0] != 'M' || in.size() < 1 + sizeof(rows)) return truncated();
  std::memcpy(rows, in.data() + 1, sizeof(rows));
  if (rows[0] < 0 || rows[1] < 0) return truncated();
  const size_t vertex_bytes = sizeof(double) * 3 * static_cast<size_t>(rows[0]);
  const size_t triangle_bytes = sizeof(int) * 3 * static_cast<size_t>(rows[1]);
  if (in.size() != 1 + sizeof(rows) + vertex_bytes + triangle_bytes) return truncated();
  TriangleMesh mesh;
  mesh.vertices.resize(rows[0], 3);
  mesh.triangles.resize(rows[1], 3);
  std::memcpy(mesh.vertices.data(), in.data() + 1 + sizeof(rows), vertex_bytes);
  std::memcpy(mesh.triangles.data(), in.data() + 1 + sizeof(rows) + vertex_bytes, triangle_bytes);
  return mesh;
}

// assimp 5.2 aborts, crashes and hangs on malformed files (fuzz_mesh found
// a Collada null dereference, a triangulation assert and PLY loops), and a
// mesh is read while the server serves other calls. So the import runs in a
// forked child: a crash or a hang there is this mesh's error, never the
// server's. The child only imports and writes its answer to a pipe, then
// _exit()s (no destructors, no atexit handlers of the parent's state).
absl::StatusOr<TriangleMesh> ImportIsolated(const std::string& path, const FileResolver* files) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    return absl::InternalError(absl::StrCat("pipe for the mesh importer: ", std::strerror(errno)));
  }
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    return absl::InternalError(absl::StrCat("fork for the mesh importer: ", std::strerror(error)));
  }
  if (child == 0) {
    ::close(pipe_fds[0]);
    const std::string answer = EncodeImport(ImportWithAssimp(path, files));
    for (size_t sent = 0; sent < answer.size();) {
      const ssize_t n = ::write(pipe_fds[1], answer.data() + sent, answer.size() - sent);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(3);
      sent += static_cast<size_t>(n);
    }
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  std::string answer;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + kMeshImportTimeout;
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd poll_fd{pipe_fds[0], POLLIN, 0};
    const int ready = ::poll(&poll_fd, 1, static_cast<int>(std::min<int64_t>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child finished or died
    answer.append(buffer, static_cast<size_t>(n));
  }
  ::close(pipe_fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int wait_status = 0;
  while (::waitpid(child, &wait_status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot read mesh file ", path, ": the importer took longer than ",
                     std::chrono::duration_cast<std::chrono::seconds>(kMeshImportTimeout).count(),
                     " s and was stopped"));
  }
  if (WIFSIGNALED(wait_status)) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot read mesh file ", path, ": the importer crashed on it (signal ",
                     WTERMSIG(wait_status), ", ", strsignal(WTERMSIG(wait_status)), ")"));
  }
  if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
    return absl::InternalError(
        absl::StrCat("mesh importer for ", path, " exited with status ", WEXITSTATUS(wait_status)));
  }
  return DecodeImport(answer, path);
}

}  // namespace

absl::StatusOr<TriangleMesh> LoadMesh(const std::string& requested, const Eigen::Vector3d& scale,
                                      const FileResolver* files) {
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    return absl::InvalidArgumentError(absl::StrCat("mesh scale must be finite and nonzero, got (",
                                                   scale.x(), ", ", scale.y(), ", ", scale.z(),
                                                   ") for ", requested));
  }
  std::string path = requested;
  if (files != nullptr) {
    absl::StatusOr<fs::path> allowed = files->Resolve(requested, "mesh file");
    if (!allowed.ok()) return allowed.status();
    path = allowed->string();
  }
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) return absl::NotFoundError(absl::StrCat("mesh file not found: ", path));
  if (!fs::is_regular_file(status)) {
    return absl::InvalidArgumentError(absl::StrCat("mesh path is not a regular file: ", path));
  }

  // Only the formats robot and scene descriptions use: for any other name
  // assimp would guess the importer from the first bytes, and each importer
  // it can reach is more attack surface (they abort and hang on bad input).
  static const std::vector<std::string> kFormats = {".stl", ".obj", ".dae", ".ply",
                                                    ".off", ".glb", ".gltf"};
  const std::string ext = absl::AsciiStrToLower(fs::path(path).extension().string());
  if (std::find(kFormats.begin(), kFormats.end(), ext) == kFormats.end()) {
    return absl::InvalidArgumentError(
        absl::StrCat("mesh file ", path, ": unsupported format '", ext,
                     "' (supported: .stl, .obj, .dae, .ply, .off, .glb, .gltf)"));
  }
  if (absl::Status ply = CheckPlyHeader(path); !ply.ok()) return ply;
  absl::StatusOr<TriangleMesh> imported = ImportIsolated(path, files);
  if (!imported.ok()) return imported.status();
  TriangleMesh mesh = *std::move(imported);

  double unit = 1.0;
  if (IsColladaPath(path) && !AssimpAppliesColladaUnit()) {
    unit = ReadColladaUnitMeter(path).value_or(1.0);
  }
  const Eigen::RowVector3d s = unit * scale.transpose();
  mesh.vertices.array().rowwise() *= s.array();
  if (s.prod() < 0.0) FlipOrientation(&mesh);
  return mesh;
}

// ---------------------------------------------------------------------------

TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = 0.5 * size;
  TriangleMesh mesh;
  mesh.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.row(i) << ((i & 1) ? h.x() : -h.x()), ((i & 2) ? h.y() : -h.y()),
        ((i & 4) ? h.z() : -h.z());
  }
  // Vertex i has bit0 = +x, bit1 = +y, bit2 = +z. Two CCW triangles per face.
  mesh.triangles.resize(12, 3);
  mesh.triangles << 0, 2, 3, 0, 3, 1,  // -z
      4, 5, 7, 4, 7, 6,                // +z
      0, 1, 5, 0, 5, 4,                // -y
      2, 6, 7, 2, 7, 3,                // +y
      0, 4, 6, 0, 6, 2,                // -x
      1, 3, 7, 1, 7, 5;                // +x
  return mesh;
}

TriangleMesh MakeCylinderMesh(double radius, double length, int segments) {
  segments = std::max(segments, 3);
  TriangleMesh mesh;
  mesh.vertices.resize(2 * segments + 2, 3);
  mesh.triangles.resize(4 * segments, 3);
  const double hz = 0.5 * length;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    mesh.vertices.row(i) << radius * std::cos(a), radius * std::sin(a), -hz;
    mesh.vertices.row(segments + i) << radius * std::cos(a), radius * std::sin(a), hz;
  }
  const int bottom = 2 * segments;
  const int top = bottom + 1;
  mesh.vertices.row(bottom) << 0, 0, -hz;
  mesh.vertices.row(top) << 0, 0, hz;
  int t = 0;
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    mesh.triangles.row(t++) << bottom, j, i;
    mesh.triangles.row(t++) << top, segments + i, segments + j;
    mesh.triangles.row(t++) << i, j, segments + j;
    mesh.triangles.row(t++) << i, segments + j, segments + i;
  }
  return mesh;
}

TriangleMesh MakeSphereMesh(double radius, int subdivisions) {
  subdivisions = std::clamp(subdivisions, 0, 6);
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                    {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                    {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  for (auto& x : v) x.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const int id = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(f.size() * 4);
    for (const auto& t : f) {
      const int a = mid(t[0], t[1]), b = mid(t[1], t[2]), c = mid(t[2], t[0]);
      next.emplace_back(t[0], a, c);
      next.emplace_back(t[1], b, a);
      next.emplace_back(t[2], c, b);
      next.emplace_back(a, b, c);
    }
    f = std::move(next);
  }
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) mesh.vertices.row(i) = radius * v[i].transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) mesh.triangles.row(i) = f[i].transpose();
  return mesh;
}

absl::StatusOr<TriangleMesh> MeshFromGeometry(const Geometry& geometry,
                                              const TessellationOptions& options) {
  switch (geometry.kind) {
    case Geometry::Kind::kBox:
      if (!(geometry.box_size.array() > 0.0).all()) {
        return absl::InvalidArgumentError("box geometry needs positive extents");
      }
      return MakeBoxMesh(geometry.box_size);
    case Geometry::Kind::kCylinder:
      if (!(geometry.radius > 0.0 && geometry.length > 0.0)) {
        return absl::InvalidArgumentError("cylinder geometry needs positive radius and length");
      }
      return MakeCylinderMesh(geometry.radius, geometry.length, options.cylinder_segments);
    case Geometry::Kind::kSphere:
      if (!(geometry.radius > 0.0)) {
        return absl::InvalidArgumentError("sphere geometry needs a positive radius");
      }
      return MakeSphereMesh(geometry.radius, options.sphere_subdivisions);
    case Geometry::Kind::kMesh:
      return LoadMesh(geometry.mesh_path, geometry.mesh_scale);
  }
  return absl::InvalidArgumentError("unknown geometry kind");
}

// ---------------------------------------------------------------------------

TriangleMesh TransformMesh(const TriangleMesh& mesh_M, const Eigen::Isometry3d& X_AM) {
  TriangleMesh out;
  out.triangles = mesh_M.triangles;
  out.vertices.resize(mesh_M.vertices.rows(), 3);
  const Eigen::Matrix3d R = X_AM.linear();
  const Eigen::Vector3d t = X_AM.translation();
  for (Eigen::Index i = 0; i < mesh_M.vertices.rows(); ++i) {
    out.vertices.row(i) = (R * mesh_M.vertices.row(i).transpose() + t).transpose();
  }
  return out;
}

void AppendMesh(const TriangleMesh& src, TriangleMesh* dst) {
  const Eigen::Index nv = dst->vertices.rows();
  const Eigen::Index nt = dst->triangles.rows();
  dst->vertices.conservativeResize(nv + src.vertices.rows(), 3);
  dst->vertices.bottomRows(src.vertices.rows()) = src.vertices;
  dst->triangles.conservativeResize(nt + src.triangles.rows(), 3);
  dst->triangles.bottomRows(src.triangles.rows()) = src.triangles.array() + static_cast<int>(nv);
}

Eigen::AlignedBox3d BoundingBox(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    box.extend(mesh.vertices.row(i).transpose());
  }
  return box;
}

namespace {
Eigen::Vector3d Vertex(const TriangleMesh& mesh, int triangle, int corner) {
  return mesh.vertices.row(mesh.triangles(triangle, corner)).transpose();
}
}  // namespace

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d a = Vertex(mesh, t, 0);
    area += 0.5 * (Vertex(mesh, t, 1) - a).cross(Vertex(mesh, t, 2) - a).norm();
  }
  return area;
}

VolumeProperties ComputeVolumeProperties(const TriangleMesh& mesh) {
  // Tetrahedra from a reference point (the first vertex, for conditioning).
  VolumeProperties props;
  if (mesh.empty()) return props;
  const Eigen::Vector3d o = mesh.vertices.row(0).transpose();
  double six_volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // Σ 6V_t · (a+b+c)/4 relative to o
  double area = 0.0;
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d a = Vertex(mesh, t, 0) - o;
    const Eigen::Vector3d b = Vertex(mesh, t, 1) - o;
    const Eigen::Vector3d c = Vertex(mesh, t, 2) - o;
    const double v6 = a.dot(b.cross(c));
    six_volume += v6;
    moment += v6 * (a + b + c) / 4.0;
    const double at = 0.5 * (b - a).cross(c - a).norm();
    area += at;
    area_moment += at * (a + b + c) / 3.0;
  }
  props.volume = six_volume / 6.0;
  const Eigen::AlignedBox3d box = BoundingBox(mesh);
  const double diag = box.diagonal().norm();
  if (std::abs(props.volume) > 1e-9 * diag * diag * diag && std::abs(six_volume) > 0.0) {
    props.centroid = o + moment / six_volume;
  } else if (area > 0.0) {
    props.centroid = o + area_moment / area;
  } else {
    props.centroid = o;
  }
  return props;
}

SurfaceSamples SampleSurface(const TriangleMesh& mesh, int count, std::uint64_t seed) {
  SurfaceSamples samples;
  count = std::max(count, 0);
  samples.points.resize(count, 3);
  samples.normals.resize(count, 3);
  if (count == 0 || mesh.empty()) {
    samples.points.resize(0, 3);
    samples.normals.resize(0, 3);
    return samples;
  }
  std::vector<double> cumulative(mesh.num_triangles());
  double total = 0.0;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d a = Vertex(mesh, t, 0);
    total += 0.5 * (Vertex(mesh, t, 1) - a).cross(Vertex(mesh, t, 2) - a).norm();
    cumulative[t] = total;
  }
  Rng rng(seed);
  for (int i = 0; i < count; ++i) {
    const double u = rng.Uniform() * total;
    int t = static_cast<int>(std::upper_bound(cumulative.begin(), cumulative.end(), u) -
                             cumulative.begin());
    t = std::min(t, mesh.num_triangles() - 1);
    const Eigen::Vector3d a = Vertex(mesh, t, 0);
    const Eigen::Vector3d b = Vertex(mesh, t, 1);
    const Eigen::Vector3d c = Vertex(mesh, t, 2);
    const double r1 = std::sqrt(rng.Uniform());
    const double r2 = rng.Uniform();
    samples.points.row(i) = ((1.0 - r1) * a + r1 * (1.0 - r2) * b + r1 * r2 * c).transpose();
    samples.normals.row(i) = (b - a).cross(c - a).normalized().transpose();
  }
  return samples;
}

bool IsClosed(const TriangleMesh& mesh) {
  if (mesh.empty()) return false;
  // (min, max, +1 for min→max / −1 for max→min), summed per undirected edge.
  // Vertices at the same position are one vertex (OBJ and glTF split them
  // by normal or texture coordinate).
  const int n_vertices = mesh.num_vertices();
  std::vector<int> by_position(n_vertices);
  for (int i = 0; i < n_vertices; ++i) by_position[i] = i;
  auto less = [&](int a, int b) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.vertices(a, k) != mesh.vertices(b, k))
        return mesh.vertices(a, k) < mesh.vertices(b, k);
    }
    return false;
  };
  std::sort(by_position.begin(), by_position.end(), less);
  std::vector<int> weld(n_vertices);
  for (int i = 0; i < n_vertices; ++i) {
    const int v = by_position[i];
    weld[v] = (i > 0 && !less(by_position[i - 1], v)) ? weld[by_position[i - 1]] : v;
  }
  std::vector<std::pair<std::int64_t, int>> edges;
  edges.reserve(3 * mesh.triangles.rows());
  const std::int64_t n = n_vertices;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int e = 0; e < 3; ++e) {
      const int a = weld[mesh.triangles(t, e)];
      const int b = weld[mesh.triangles(t, (e + 1) % 3)];
      if (a == b) continue;
      edges.emplace_back(std::int64_t{std::min(a, b)} * n + std::max(a, b), a < b ? 1 : -1);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    int sum = 0;
    while (j < edges.size() && edges[j].first == edges[i].first) sum += edges[j++].second;
    if (sum != 0) return false;
    i = j;
  }
  return true;
}

double WindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p_MoQ_M) {
  double total = 0.0;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d a = Vertex(mesh, t, 0) - p_MoQ_M;
    const Eigen::Vector3d b = Vertex(mesh, t, 1) - p_MoQ_M;
    const Eigen::Vector3d c = Vertex(mesh, t, 2) - p_MoQ_M;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    if (numerator == 0.0 && denominator <= 0.0) continue;  // Q on the triangle's plane/edge
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

bool IsInside(const TriangleMesh& mesh, const Eigen::Vector3d& p_MoQ_M) {
  return std::abs(WindingNumber(mesh, p_MoQ_M)) >= 0.5;
}

namespace {

struct Point2 {
  double y, z;
};

// Edge function of P against the directed edge U→V: (V−U) × (P−U), evaluated
// in a canonical vertex order so that E(U,V,P) == −E(V,U,P) exactly.
double EdgeFunction(Point2 u, Point2 v, Point2 p) {
  const bool swap = (v.y < u.y) || (v.y == u.y && v.z < u.z);
  if (swap) std::swap(u, v);
  const double e = (v.y - u.y) * (p.z - u.z) - (v.z - u.z) * (p.y - u.y);
  return swap ? -e : e;
}

// Top-left rule for an edge of a positively oriented triangle: a point on
// the edge belongs to the triangle iff this is true. Antisymmetric in the
// edge direction, so exactly one of two triangles sharing an edge (with the
// same orientation) owns it.
bool TopLeft(Point2 u, Point2 v) {
  const double dy = v.y - u.y, dz = v.z - u.z;
  return dz < 0.0 || (dz == 0.0 && dy > 0.0);
}

struct Crossing {
  std::int64_t row;
  double x;
  int sign;
  bool operator<(const Crossing& o) const { return row != o.row ? row < o.row : x < o.x; }
};

}  // namespace

void MarkInsideLattice(const TriangleMesh& mesh, const Lattice& lattice,
                       std::span<std::uint8_t> out) {
  const int nx = lattice.dims.x(), ny = lattice.dims.y(), nz = lattice.dims.z();
  if (nx <= 0 || ny <= 0 || nz <= 0 || static_cast<std::int64_t>(out.size()) != lattice.size()) {
    return;
  }
  const double h = lattice.spacing;
  const Eigen::Vector3d& o = lattice.origin;
  std::vector<Crossing> crossings;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    Eigen::Vector3d A = Vertex(mesh, t, 0), B = Vertex(mesh, t, 1), C = Vertex(mesh, t, 2);
    Point2 a{A.y(), A.z()}, b{B.y(), B.z()}, c{C.y(), C.z()};
    const double area = EdgeFunction(a, b, c);
    if (area == 0.0 || !std::isfinite(area)) continue;
    const int sign = area > 0.0 ? 1 : -1;  // sign of the normal's x component
    if (area < 0.0) {
      std::swap(b, c);
      std::swap(B, C);
    }
    const Eigen::Vector3d n = (B - A).cross(C - A);
    const double ymin = std::min({a.y, b.y, c.y}), ymax = std::max({a.y, b.y, c.y});
    const double zmin = std::min({a.z, b.z, c.z}), zmax = std::max({a.z, b.z, c.z});
    const int j0 = std::max(0, static_cast<int>(std::ceil((ymin - o.y()) / h)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::floor((ymax - o.y()) / h)));
    const int k0 = std::max(0, static_cast<int>(std::ceil((zmin - o.z()) / h)));
    const int k1 = std::min(nz - 1, static_cast<int>(std::floor((zmax - o.z()) / h)));
    const bool tl_ab = TopLeft(a, b), tl_bc = TopLeft(b, c), tl_ca = TopLeft(c, a);
    for (int k = k0; k <= k1; ++k) {
      for (int j = j0; j <= j1; ++j) {
        const Point2 p{o.y() + j * h, o.z() + k * h};
        const double e0 = EdgeFunction(a, b, p);
        const double e1 = EdgeFunction(b, c, p);
        const double e2 = EdgeFunction(c, a, p);
        if (!((e0 > 0.0 || (e0 == 0.0 && tl_ab)) && (e1 > 0.0 || (e1 == 0.0 && tl_bc)) &&
              (e2 > 0.0 || (e2 == 0.0 && tl_ca)))) {
          continue;
        }
        const double x = A.x() - (n.y() * (p.y - A.y()) + n.z() * (p.z - A.z())) / n.x();
        crossings.push_back({std::int64_t{j} + std::int64_t{ny} * k, x, sign});
      }
    }
  }
  std::sort(crossings.begin(), crossings.end());
  for (size_t c0 = 0; c0 < crossings.size();) {
    size_t c1 = c0;
    while (c1 < crossings.size() && crossings[c1].row == crossings[c0].row) ++c1;
    const std::int64_t row = crossings[c0].row;
    std::uint8_t* line = out.data() + row * nx;
    // Winding along +x: entering through a face with n.x < 0 adds one.
    int winding = 0;
    size_t next = c0;
    for (int i = 0; i < nx; ++i) {
      const double x = o.x() + i * h;
      while (next < c1 && crossings[next].x < x) winding -= crossings[next++].sign;
      if (winding != 0) line[i] = 1;
    }
    c0 = c1;
  }
}

}  // namespace automoma::geometry
