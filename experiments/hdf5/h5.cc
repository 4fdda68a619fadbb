#include "experiments/hdf5/h5.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "experiments/hdf5/h5_damage.h"
#include "experiments/hdf5/h5_detail.h"
#include "experiments/hdf5/h5_image.h"
#include "experiments/hdf5/h5_repair.h"
#include "experiments/hdf5/h5_seal.h"

namespace airpilot::h5 {
namespace {

Handle StringType() {
  Handle type(Check(H5Tcopy(H5T_C_S1), "cannot make a string type"));
  CheckStatus(H5Tset_size(type.get(), H5T_VARIABLE), "cannot make a string type");
  CheckStatus(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot make a string type");
  return type;
}

// Transfer properties for a scalar string: its conversion needs a buffer of one element, where
// HDF5's default buffer is 1 MB, zeroed per call (writing a run's file was then mostly memset).
Handle StringTransfer(const std::string& where) {
  Handle transfer(H5Pcreate(H5P_DATASET_XFER));
  CheckStatus(H5Pset_buffer(transfer.get(), 4096, nullptr, nullptr),
              "cannot set the transfer buffer of " + where);
  return transfer;
}

hsize_t Product(const std::vector<hsize_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), hsize_t{1}, std::multiplies<>());
}

// Chunks of about 64 KiB: whole rows of the trailing axes, as many leading rows as fit.
std::vector<hsize_t> ChunkShape(const std::vector<hsize_t>& shape, size_t element_size) {
  std::vector<hsize_t> chunk(shape);
  hsize_t row = 1;
  for (size_t i = 1; i < shape.size(); ++i) row *= std::max<hsize_t>(shape[i], 1);
  for (size_t i = 1; i < shape.size(); ++i) chunk[i] = std::max<hsize_t>(shape[i], 1);
  const hsize_t rows = std::max<hsize_t>(1, (64 * 1024) / (row * element_size));
  chunk[0] = std::clamp<hsize_t>(shape[0], 1, rows);
  return chunk;
}

}  // namespace

void Handle::Reset() {
  if (id_ < 0) return;
  Silence();
  H5Idec_ref(id_);
  id_ = H5I_INVALID_HID;
}

std::string Group::Where(const std::string& name) const {
  return file_ + ":" + (path_ == "/" ? "/" : path_ + "/") + name;
}

bool Group::Has(const std::string& name) const {
  Silence();
  return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> Group::Children() const {
  Silence();
  std::vector<std::string> names;
  CheckStatus(H5Literate(
                  id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
                  [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
                    static_cast<std::vector<std::string>*>(out)->push_back(name);
                    return 0;
                  },
                  &names),
              "cannot list " + file_ + ":" + path_);
  std::sort(names.begin(), names.end());
  return names;
}

bool Group::IsGroup(const std::string& name) const {
  if (!Has(name)) return false;
  H5O_info_t info;
  CheckStatus(H5Oget_info_by_name(id(), name.c_str(), &info, H5P_DEFAULT),
              "cannot inspect " + Where(name));
  return info.type == H5O_TYPE_GROUP;
}

Group Group::CreateGroup(const std::string& name) {
  Silence();
  Handle g(Check(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create group " + Where(name)));
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
}

Group Group::OpenGroup(const std::string& name) const {
  Silence();
  if (!IsGroup(name)) throw std::runtime_error("no group " + Where(name));
  Handle g(Check(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), "cannot open group " + Where(name)));
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
}

void Group::Remove(const std::string& name) {
  Silence();
  CheckStatus(H5Ldelete(id(), name.c_str(), H5P_DEFAULT), "cannot remove " + Where(name));
}

namespace {

void DeleteAttributeIfPresent(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) > 0) {
    CheckStatus(H5Adelete(object, name.c_str()), "cannot replace attribute " + name);
  }
}

void WriteScalarAttribute(hid_t object, const std::string& name, hid_t type, const void* value,
                          const std::string& where) {
  Silence();
  DeleteAttributeIfPresent(object, name);
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(Check(H5Acreate2(object, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                    "cannot create attribute " + where));
  CheckStatus(H5Awrite(attr.get(), type, value), "cannot write attribute " + where);
}

void WriteStringAttribute(hid_t object, const std::string& name, const std::string& value,
                          const std::string& where) {
  Handle type = StringType();
  const char* text = value.c_str();
  WriteScalarAttribute(object, name, type.get(), &text, where);
}

std::string ReadStringAttributeOf(hid_t object, const std::string& name, const std::string& where) {
  Silence();
  Handle attr(Check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "no attribute " + where));
  Handle file_type(H5Aget_type(attr.get()));
  if (H5Tget_class(file_type.get()) != H5T_STRING) {
    throw std::runtime_error("attribute " + where + " is not a string");
  }
  if (H5Tis_variable_str(file_type.get()) > 0) {
    Handle type = StringType();
    char* text = nullptr;
    CheckRead(H5Aread(attr.get(), type.get(), &text), "cannot read attribute " + where);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  // Fixed-length strings (as numpy's bytes attributes from h5py are written).
  const size_t size = H5Tget_size(file_type.get());
  std::string value(size, '\0');
  Handle type(Check(H5Tcopy(H5T_C_S1), "cannot make a string type for " + where));
  CheckStatus(H5Tset_size(type.get(), size), "cannot make a string type for " + where);
  CheckRead(H5Aread(attr.get(), type.get(), value.data()), "cannot read attribute " + where);
  value.resize(std::strlen(value.c_str()));
  return value;
}

}  // namespace

void Group::SetAttribute(const std::string& name, const std::string& value) {
  WriteStringAttribute(id(), name, value, Where("@" + name));
}

void Group::SetAttribute(const std::string& name, double value) {
  WriteScalarAttribute(id(), name, H5T_NATIVE_DOUBLE, &value, Where("@" + name));
}

void Group::SetAttribute(const std::string& name, int64_t value) {
  WriteScalarAttribute(id(), name, H5T_NATIVE_INT64, &value, Where("@" + name));
}

bool Group::HasAttribute(const std::string& name) const {
  Silence();
  return H5Aexists(id(), name.c_str()) > 0;
}

std::vector<std::string> Group::AttributeNames() const {
  return AttributeNamesOf(id(), file_ + ":" + path_);
}

std::string Group::StringAttribute(const std::string& name) const {
  return ReadStringAttributeOf(id(), name, Where("@" + name));
}

double Group::DoubleAttribute(const std::string& name) const {
  Silence();
  Handle attr(Check(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "no attribute " + Where("@" + name)));
  double value = 0;
  CheckRead(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value),
            "cannot read attribute " + Where("@" + name) + " as a number");
  return value;
}

int64_t Group::IntAttribute(const std::string& name) const {
  Silence();
  Handle attr(Check(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "no attribute " + Where("@" + name)));
  Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_INTEGER) {
    throw std::runtime_error("attribute " + Where("@" + name) + " is not an integer");
  }
  int64_t value = 0;
  CheckRead(H5Aread(attr.get(), H5T_NATIVE_INT64, &value),
            "cannot read attribute " + Where("@" + name));
  return value;
}

namespace {

void WriteNumeric(hid_t group, const std::string& name, hid_t type, const void* data,
                  size_t element_size, const std::vector<hsize_t>& shape, size_t count,
                  const std::string& where) {
  Silence();
  if (shape.empty() || Product(shape) != count) {
    throw std::logic_error("dataset " + where + ": shape does not match the values");
  }
  std::vector<hsize_t> max_shape(shape);
  max_shape[0] = H5S_UNLIMITED;
  Handle space(
      Check(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), max_shape.data()),
            "cannot make the dataspace of " + where));
  Handle props(H5Pcreate(H5P_DATASET_CREATE));
  const std::vector<hsize_t> chunk = ChunkShape(shape, element_size);
  CheckStatus(H5Pset_chunk(props.get(), static_cast<int>(chunk.size()), chunk.data()),
              "cannot chunk " + where);
  CheckStatus(H5Pset_shuffle(props.get()), "cannot shuffle " + where);
  CheckStatus(H5Pset_deflate(props.get(), 4), "cannot compress " + where);
  // Last, so the checksum covers the bytes as stored: a flipped chunk fails on read.
  CheckStatus(H5Pset_fletcher32(props.get()), "cannot checksum " + where);
  Handle set(Check(
      H5Dcreate2(group, name.c_str(), type, space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT),
      "cannot create dataset " + where));
  if (count > 0) {
    CheckStatus(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
                "cannot write dataset " + where);
  }
}

template <class T>
Array<T> ReadNumeric(hid_t set, hid_t type, const std::string& where) {
  Silence();
  Handle space(H5Dget_space(set));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Fail("cannot read the shape of " + where);
  Array<T> a;
  a.shape.resize(rank);
  H5Sget_simple_extent_dims(space.get(), a.shape.data(), nullptr);
  a.values.resize(rank == 0 ? 1 : Product(a.shape));
  Handle file_type(H5Dget_type(set));
  const H5T_class_t cls = H5Tget_class(file_type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) {
    throw std::runtime_error("dataset " + where + " is not numeric");
  }
  if (!a.values.empty()) {
    CheckRead(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()),
              "cannot read dataset " + where);
  }
  return a;
}

}  // namespace

void Group::WriteDoubles(const std::string& name, const std::vector<double>& values,
                         const std::vector<hsize_t>& shape, const std::string& units,
                         const std::string& doc) {
  WriteNumeric(id(), name, H5T_NATIVE_DOUBLE, values.data(), sizeof(double), shape, values.size(),
               Where(name));
  SetDatasetAttribute(name, "units", units.empty() ? "1" : units);
  if (!doc.empty()) SetDatasetAttribute(name, "doc", doc);
}

void Group::WriteInts(const std::string& name, const std::vector<int64_t>& values,
                      const std::vector<hsize_t>& shape, const std::string& units,
                      const std::string& doc) {
  WriteNumeric(id(), name, H5T_NATIVE_INT64, values.data(), sizeof(int64_t), shape, values.size(),
               Where(name));
  SetDatasetAttribute(name, "units", units.empty() ? "1" : units);
  if (!doc.empty()) SetDatasetAttribute(name, "doc", doc);
}

void Group::WriteString(const std::string& name, const std::string& text, const std::string& doc) {
  Silence();
  Handle type = StringType();
  Handle space(H5Screate(H5S_SCALAR));
  Handle set(Check(H5Dcreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                              H5P_DEFAULT),
                   "cannot create dataset " + Where(name)));
  const char* data = text.c_str();
  const Handle transfer = StringTransfer(Where(name));
  CheckStatus(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, transfer.get(), &data),
              "cannot write dataset " + Where(name));
  if (!doc.empty()) SetDatasetAttribute(name, "doc", doc);
}

Handle Group::OpenDataset(const std::string& name) const {
  Silence();
  if (!Has(name)) throw std::runtime_error("no dataset " + Where(name));
  return Handle(
      Check(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "cannot open dataset " + Where(name)));
}

Array<double> Group::ReadDoubles(const std::string& name) const {
  Handle set = OpenDataset(name);
  return ReadNumeric<double>(set.get(), H5T_NATIVE_DOUBLE, Where(name));
}

Array<int64_t> Group::ReadInts(const std::string& name) const {
  Handle set = OpenDataset(name);
  return ReadNumeric<int64_t>(set.get(), H5T_NATIVE_INT64, Where(name));
}

std::string Group::ReadString(const std::string& name) const {
  Handle set = OpenDataset(name);
  Handle file_type(H5Dget_type(set.get()));
  if (H5Tget_class(file_type.get()) != H5T_STRING || H5Tis_variable_str(file_type.get()) <= 0) {
    throw std::runtime_error("dataset " + Where(name) + " is not a variable-length string");
  }
  Handle type = StringType();
  char* text = nullptr;
  const Handle transfer = StringTransfer(Where(name));
  CheckRead(H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, transfer.get(), &text),
            "cannot read dataset " + Where(name));
  std::string value = text ? text : "";
  H5free_memory(text);
  return value;
}

std::string Group::DatasetStringAttribute(const std::string& dataset,
                                          const std::string& name) const {
  Handle set = OpenDataset(dataset);
  if (H5Aexists(set.get(), name.c_str()) <= 0) return "";
  return ReadStringAttributeOf(set.get(), name, Where(dataset + "@" + name));
}

void Group::SetDatasetAttribute(const std::string& dataset, const std::string& name,
                                const std::string& value) {
  Handle set = OpenDataset(dataset);
  WriteStringAttribute(set.get(), name, value, Where(dataset + "@" + name));
}

void Group::CopyFrom(const Group& source, const std::string& name, const std::string& as) {
  Silence();
  CheckStatus(H5Ocopy(source.id(), name.c_str(), id(), as.c_str(), H5P_DEFAULT, H5P_DEFAULT),
              "cannot copy " + source.Where(name) + " to " + Where(as));
}

namespace {

// `path`'s bytes, checked against their seal, opened in memory.
Handle OpenImage(const std::string& path, unsigned flags) {
  Silence();
  // What cannot be an HDF5 file at all is bad input (exit 2), named for what it is.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw BadInputError(path + ": no such file");
  if (!std::filesystem::is_regular_file(status)) {
    throw BadInputError(path +
                        " is not a regular file (a folder or a device), not an "
                        "HDF5 file");
  }
  std::string bytes = ReadFileBytes(path);
  if (bytes.empty()) throw BadInputError(path + " is empty (0 bytes), not an HDF5 file");
  if (SealOf(bytes) == SealState::kBroken) {
    throw CorruptFileError(path +
                           " is corrupt: its bytes do not match the checksum airpilot sealed it "
                           "with; " +
                           LocateDamageInChild(path, std::move(bytes)));
  }
  return OpenBytes(path, std::move(bytes), flags);
}

}  // namespace

File File::Create(const std::string& path) {
  Silence();
  const Handle access = MemoryAccess(path);
  Handle id(Check(H5Fcreate(MemoryName(path).c_str(), H5F_ACC_EXCL, H5P_DEFAULT, access.get()),
                  "cannot create HDF5 file " + path));
  return File(std::move(id), path, true);
}

File File::OpenForUpdate(const std::string& path) {
  return File(OpenImage(path, H5F_ACC_RDWR), path, true);
}

File File::OpenReadOnly(const std::string& path) {
  return File(OpenImage(path, H5F_ACC_RDONLY), path, false);
}

Group File::root() const {
  Silence();
  Handle g(Check(H5Gopen2(id_.get(), "/", H5P_DEFAULT), "cannot open / of " + path_));
  return Group(std::move(g), path_, "/");
}

void File::Commit() {
  if (!in_memory_) throw std::logic_error(path_ + " was opened read-only: nothing to commit");
  Silence();
  CheckStatus(H5Fflush(id_.get(), H5F_SCOPE_GLOBAL), "cannot flush " + path_);
  const ssize_t size = H5Fget_file_image(id_.get(), nullptr, 0);
  if (size < 0) Fail("cannot take the image of " + path_);
  std::string bytes(static_cast<size_t>(size), '\0');
  if (H5Fget_file_image(id_.get(), bytes.data(), bytes.size()) != size) {
    Fail("cannot take the image of " + path_);
  }
  Close();
  RepairSuperblockChecksum(bytes, path_);
  AppendSeal(bytes);
  WriteFileAtomically(path_, bytes);
}

void File::Close() {
  if (!id_.valid()) return;
  Silence();
  if (H5Fclose(id_.Release()) < 0) Fail("cannot close " + path_);
}

bool IsReadableHdf5(const std::string& path) {
  try {
    File f = File::OpenReadOnly(path);
    f.Close();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace airpilot::h5
