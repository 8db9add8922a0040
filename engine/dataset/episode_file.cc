#include "engine/dataset/episode_file.h"

#include <H5Cpp.h>
#include <atomic>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/dataset/output_dir.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

const H5::StrType& VarString() {
  static const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  return type;
}

void WriteStringAttr(H5::H5Object& obj, const char* name, const std::string& value) {
  H5::Attribute attr = obj.createAttribute(name, VarString(), H5::DataSpace(H5S_SCALAR));
  const char* c = value.c_str();
  attr.write(VarString(), &c);
}

void WriteStringListAttr(H5::H5Object& obj, const char* name,
                         const std::vector<std::string>& values) {
  const hsize_t n = values.size();
  H5::Attribute attr = obj.createAttribute(name, VarString(), H5::DataSpace(1, &n));
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (n > 0) attr.write(VarString(), ptrs.data());
}

template <typename T>
void WriteScalarAttr(H5::H5Object& obj, const char* name, const H5::PredType& type, T value) {
  H5::Attribute attr = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attr.write(type, &value);
}

void WriteIntListAttr(H5::H5Object& obj, const char* name, const std::vector<int>& values) {
  const hsize_t n = values.size();
  H5::Attribute attr = obj.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(1, &n));
  if (n > 0) attr.write(H5::PredType::NATIVE_INT, values.data());
}

void WriteDoubleListAttr(H5::H5Object& obj, const char* name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  H5::Attribute attr = obj.createAttribute(name, H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n));
  if (n > 0) attr.write(H5::PredType::NATIVE_DOUBLE, values.data());
}

std::vector<double> ReadDoubleListAttr(const H5::H5Object& obj, const char* name) {
  H5::Attribute attr = obj.openAttribute(name);
  std::vector<double> values(attr.getSpace().getSimpleExtentNpoints());
  if (!values.empty()) attr.read(H5::PredType::NATIVE_DOUBLE, values.data());
  return values;
}

void WriteMatrix(H5::Group& group, const char* name, const RowMatrix& m) {
  const hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
  H5::DataSet ds = group.createDataSet(name, H5::PredType::IEEE_F64LE, H5::DataSpace(2, dims));
  if (m.size() > 0) ds.write(m.data(), H5::PredType::NATIVE_DOUBLE);
}

void WriteVector(H5::Group& group, const char* name, const Eigen::VectorXd& v) {
  const hsize_t n = v.size();
  H5::DataSet ds = group.createDataSet(name, H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n));
  if (n > 0) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

std::string ReadStringAttr(const H5::H5Object& obj, const char* name) {
  H5::Attribute attr = obj.openAttribute(name);
  std::string value;
  attr.read(attr.getStrType(), value);
  return value;
}

std::vector<std::string> ReadStringListAttr(const H5::H5Object& obj, const char* name) {
  H5::Attribute attr = obj.openAttribute(name);
  const hssize_t n = attr.getSpace().getSimpleExtentNpoints();
  std::vector<char*> ptrs(n);
  if (n > 0) attr.read(VarString(), ptrs.data());
  std::vector<std::string> out(ptrs.begin(), ptrs.end());
  if (n > 0)
    H5Dvlen_reclaim(VarString().getId(), attr.getSpace().getId(), H5P_DEFAULT, ptrs.data());
  return out;
}

template <typename T>
T ReadScalarAttr(const H5::H5Object& obj, const char* name, const H5::PredType& type) {
  T value{};
  obj.openAttribute(name).read(type, &value);
  return value;
}

RowMatrix ReadMatrix(const H5::Group& group, const char* name) {
  H5::DataSet ds = group.openDataSet(name);
  hsize_t dims[2] = {0, 0};
  ds.getSpace().getSimpleExtentDims(dims);
  RowMatrix m(dims[0], dims[1]);
  if (m.size() > 0) ds.read(m.data(), H5::PredType::NATIVE_DOUBLE);
  return m;
}

absl::Status CheckRecord(const EpisodeRecord& e, size_t index) {
  const auto T = e.joint_pos.rows();
  auto fail = [&](const std::string& what) {
    return absl::InvalidArgumentError(absl::StrCat("episode ", index, ": ", what));
  };
  if (T < 1) return fail("no samples");
  if (e.joint_pos.cols() != static_cast<Eigen::Index>(e.joint_names.size())) {
    return fail(absl::StrCat("joint_pos has ", e.joint_pos.cols(), " columns for ",
                             e.joint_names.size(), " names"));
  }
  if (e.object_joint_pos.cols() != static_cast<Eigen::Index>(e.object_joint_names.size())) {
    return fail("object_joint_pos columns differ from object_joint_names");
  }
  const struct {
    const char* name;
    const RowMatrix* m;
    Eigen::Index cols;
  } checks[] = {{"object_joint_pos", &e.object_joint_pos, e.object_joint_pos.cols()},
                {"base_pose", &e.base_pose, 3},
                {"eef_pose", &e.eef_pose, 7},
                {"object_link_pose", &e.object_link_pose, 7},
                {"actions", &e.actions, e.joint_pos.cols()},
                {"joint_pos", &e.joint_pos, e.joint_pos.cols()}};
  for (const auto& c : checks) {
    if (c.m->rows() != T || c.m->cols() != c.cols) {
      return fail(absl::StrCat(c.name, " is ", c.m->rows(), "×", c.m->cols(), ", expected ", T, "×",
                               c.cols));
    }
    if (!c.m->allFinite()) return fail(absl::StrCat(c.name, " has non-finite values"));
  }
  if (e.timestamps.size() != T || !e.timestamps.allFinite())
    return fail("timestamps must have T finite values");
  if (e.object_pose.size() > 0 &&
      (e.object_pose.rows() != T || e.object_pose.cols() != 7 || !e.object_pose.allFinite())) {
    return fail(absl::StrCat("object_pose is ", e.object_pose.rows(), "×", e.object_pose.cols(),
                             ", expected ", T, "×7 finite"));
  }
  if ((e.goal_object_pose.size() != 0 && e.goal_object_pose.size() != 7) ||
      e.start_object_pose.size() != e.goal_object_pose.size()) {
    return fail("goal_object_pose / start_object_pose must both have 7 values or both be empty");
  }
  if (!e.grasp_names.empty() && e.grasp_names.size() != e.grasp_ids.size()) {
    return fail("grasp_names and grasp_ids differ in length");
  }
  if ((e.grasp_switch_index >= 0) != (e.transition_begin_index >= 0) ||
      (e.grasp_switch_index >= 0 &&
       !(e.transition_begin_index < e.grasp_switch_index && e.grasp_switch_index < T))) {
    return fail(absl::StrCat("transition [", e.transition_begin_index, ", ", e.grasp_switch_index,
                             "] is not inside the ", T, " samples"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::string> EncodeEpisodeFile(const DatasetFileInfo& info,
                                              const std::vector<EpisodeRecord>& episodes) {
  for (size_t i = 0; i < episodes.size(); ++i)
    AUTOMOMA_RETURN_IF_ERROR(CheckRecord(episodes[i], i));
  H5::Exception::dontPrint();
  try {
    // In memory only (backing_store = false): the name is never opened, but
    // HDF5 refuses a second open file of the same name, so each is unique.
    static std::atomic<uint64_t> images{0};
    H5::FileAccPropList access;
    access.setCore(1 << 20, false);
    H5::H5File file(absl::StrCat("automoma-episode-image-", images.fetch_add(1), ".hdf5"),
                    H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
    {
      H5::Group data = file.createGroup("data");
      WriteStringAttr(data, "job", info.job);
      WriteStringAttr(data, "robot", info.robot);
      WriteStringAttr(data, "software_version", info.software_version);
      WriteStringAttr(data, "env_args", info.env_args_json);
      WriteScalarAttr(data, "num_demos", H5::PredType::NATIVE_INT64,
                      static_cast<int64_t>(episodes.size()));
      for (size_t i = 0; i < episodes.size(); ++i) {
        const EpisodeRecord& e = episodes[i];
        H5::Group demo = data.createGroup(absl::StrCat("demo_", i));
        WriteStringAttr(demo, "scene", e.scene);
        WriteStringAttr(demo, "object", e.object);
        WriteStringAttr(demo, "task", e.task);
        WriteIntListAttr(demo, "grasp_ids", e.grasp_ids);
        WriteStringListAttr(demo, "grasp_names", e.grasp_names);
        WriteScalarAttr(demo, "grasp_switch_index", H5::PredType::NATIVE_INT, e.grasp_switch_index);
        WriteScalarAttr(demo, "transition_begin_index", H5::PredType::NATIVE_INT,
                        e.transition_begin_index);
        WriteScalarAttr(demo, "seed", H5::PredType::NATIVE_UINT64, e.seed);
        WriteScalarAttr(demo, "max_position_drift", H5::PredType::NATIVE_DOUBLE,
                        e.max_position_drift);
        WriteScalarAttr(demo, "max_rotation_drift", H5::PredType::NATIVE_DOUBLE,
                        e.max_rotation_drift);
        WriteScalarAttr(demo, "max_grasp_position_drift", H5::PredType::NATIVE_DOUBLE,
                        e.max_grasp_position_drift);
        WriteScalarAttr(demo, "max_grasp_rotation_drift", H5::PredType::NATIVE_DOUBLE,
                        e.max_grasp_rotation_drift);
        WriteScalarAttr(demo, "planning_time_s", H5::PredType::NATIVE_DOUBLE, e.planning_time_s);
        WriteScalarAttr(demo, "num_samples", H5::PredType::NATIVE_INT64,
                        static_cast<int64_t>(e.joint_pos.rows()));
        WriteStringListAttr(demo, "joint_names", e.joint_names);
        WriteStringListAttr(demo, "object_joint_names", e.object_joint_names);
        WriteStringAttr(demo, "task_kind", e.task_kind);
        if (!e.goal_object_pose.empty()) {
          WriteDoubleListAttr(demo, "goal_object_pose", e.goal_object_pose);
          WriteDoubleListAttr(demo, "start_object_pose", e.start_object_pose);
          WriteScalarAttr(demo, "goal_position_error", H5::PredType::NATIVE_DOUBLE,
                          e.goal_position_error);
          WriteScalarAttr(demo, "goal_rotation_error", H5::PredType::NATIVE_DOUBLE,
                          e.goal_rotation_error);
        }
        H5::Group obs = demo.createGroup("obs");
        WriteMatrix(obs, "joint_pos", e.joint_pos);
        WriteMatrix(obs, "object_joint_pos", e.object_joint_pos);
        WriteMatrix(obs, "base_pose", e.base_pose);
        WriteMatrix(obs, "eef_pose", e.eef_pose);
        WriteMatrix(obs, "object_link_pose", e.object_link_pose);
        if (e.object_pose.size() > 0) WriteMatrix(obs, "object_pose", e.object_pose);
        WriteVector(demo, "timestamps", e.timestamps);
        WriteMatrix(demo, "actions", e.actions);
      }
    }
    file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
    if (size < 0) return absl::InternalError("HDF5: cannot size the episode file image");
    std::string bytes(static_cast<size_t>(size), '\0');
    if (H5Fget_file_image(file.getId(), bytes.data(), bytes.size()) != size)
      return absl::InternalError("HDF5: cannot copy the episode file image");
    file.close();
    return bytes;
  } catch (const H5::Exception& e) {
    return absl::InternalError(absl::StrCat("building the episode file: HDF5: ", e.getDetailMsg()));
  }
}

absl::Status WriteEpisodeFile(const std::string& path, const DatasetFileInfo& info,
                              const std::vector<EpisodeRecord>& episodes) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string bytes, EncodeEpisodeFile(info, episodes));
  const fs::path p(path);
  auto dir =
      OutputDir::Open(p.parent_path().empty() ? "." : p.parent_path().string(), /*create=*/false);
  if (!dir.ok()) {
    return absl::InternalError(absl::StrCat("writing '", path, "': ", dir.status().message()));
  }
  return dir->WriteAtomically(p.filename().string(), bytes);
}

absl::StatusOr<std::vector<EpisodeRecord>> ReadEpisodeFile(const std::string& path,
                                                           DatasetFileInfo* info) {
  if (!fs::exists(path))
    return absl::NotFoundError(absl::StrCat("dataset file '", path, "' does not exist"));
  H5::Exception::dontPrint();
  std::vector<EpisodeRecord> episodes;
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    H5::Group data = file.openGroup("data");
    if (info) {
      info->job = ReadStringAttr(data, "job");
      info->robot = ReadStringAttr(data, "robot");
      info->software_version = ReadStringAttr(data, "software_version");
      info->env_args_json = ReadStringAttr(data, "env_args");
    }
    const auto n = ReadScalarAttr<int64_t>(data, "num_demos", H5::PredType::NATIVE_INT64);
    for (int64_t i = 0; i < n; ++i) {
      H5::Group demo = data.openGroup(absl::StrCat("demo_", i));
      EpisodeRecord e;
      e.scene = ReadStringAttr(demo, "scene");
      e.object = ReadStringAttr(demo, "object");
      e.task = ReadStringAttr(demo, "task");
      {
        H5::Attribute attr = demo.openAttribute("grasp_ids");
        e.grasp_ids.resize(attr.getSpace().getSimpleExtentNpoints());
        if (!e.grasp_ids.empty()) attr.read(H5::PredType::NATIVE_INT, e.grasp_ids.data());
      }
      if (demo.attrExists("grasp_names")) e.grasp_names = ReadStringListAttr(demo, "grasp_names");
      e.grasp_switch_index =
          ReadScalarAttr<int>(demo, "grasp_switch_index", H5::PredType::NATIVE_INT);
      if (demo.attrExists("transition_begin_index")) {
        e.transition_begin_index =
            ReadScalarAttr<int>(demo, "transition_begin_index", H5::PredType::NATIVE_INT);
      }
      e.seed = ReadScalarAttr<uint64_t>(demo, "seed", H5::PredType::NATIVE_UINT64);
      e.max_position_drift =
          ReadScalarAttr<double>(demo, "max_position_drift", H5::PredType::NATIVE_DOUBLE);
      e.max_rotation_drift =
          ReadScalarAttr<double>(demo, "max_rotation_drift", H5::PredType::NATIVE_DOUBLE);
      if (demo.attrExists(
              "max_grasp_position_drift")) {  // absent in files written before it existed
        e.max_grasp_position_drift =
            ReadScalarAttr<double>(demo, "max_grasp_position_drift", H5::PredType::NATIVE_DOUBLE);
        e.max_grasp_rotation_drift =
            ReadScalarAttr<double>(demo, "max_grasp_rotation_drift", H5::PredType::NATIVE_DOUBLE);
      }
      e.planning_time_s =
          ReadScalarAttr<double>(demo, "planning_time_s", H5::PredType::NATIVE_DOUBLE);
      e.joint_names = ReadStringListAttr(demo, "joint_names");
      e.object_joint_names = ReadStringListAttr(demo, "object_joint_names");
      if (demo.attrExists("task_kind")) e.task_kind = ReadStringAttr(demo, "task_kind");
      if (demo.attrExists("goal_object_pose")) {
        e.goal_object_pose = ReadDoubleListAttr(demo, "goal_object_pose");
        e.start_object_pose = ReadDoubleListAttr(demo, "start_object_pose");
        e.goal_position_error =
            ReadScalarAttr<double>(demo, "goal_position_error", H5::PredType::NATIVE_DOUBLE);
        e.goal_rotation_error =
            ReadScalarAttr<double>(demo, "goal_rotation_error", H5::PredType::NATIVE_DOUBLE);
      }
      H5::Group obs = demo.openGroup("obs");
      e.joint_pos = ReadMatrix(obs, "joint_pos");
      e.object_joint_pos = ReadMatrix(obs, "object_joint_pos");
      e.base_pose = ReadMatrix(obs, "base_pose");
      e.eef_pose = ReadMatrix(obs, "eef_pose");
      e.object_link_pose = ReadMatrix(obs, "object_link_pose");
      if (obs.nameExists("object_pose")) e.object_pose = ReadMatrix(obs, "object_pose");
      H5::DataSet ts = demo.openDataSet("timestamps");
      e.timestamps.resize(ts.getSpace().getSimpleExtentNpoints());
      if (e.timestamps.size() > 0) ts.read(e.timestamps.data(), H5::PredType::NATIVE_DOUBLE);
      e.actions = ReadMatrix(demo, "actions");
      episodes.push_back(std::move(e));
    }
  } catch (const H5::Exception& e) {
    return absl::DataLossError(
        absl::StrCat("dataset file '", path, "' is unreadable: ", e.getDetailMsg()));
  }
  return episodes;
}

}  // namespace automoma
