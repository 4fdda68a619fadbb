#include "experiments/hdf5/h5.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string_view>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace airpilot::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; we report through exceptions instead.
// The switch is per-thread state of the library, so it is set before each entry point.
void Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// The innermost message of HDF5's error stack, for the exception text.
std::string LastHdf5Message() {
  std::string message;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &message);
  H5Eclear2(H5E_DEFAULT);
  return message;
}

[[noreturn]] void Fail(const std::string& what) {
  const std::string detail = LastHdf5Message();
  throw std::runtime_error(detail.empty() ? what : what + " (" + detail + ")");
}

hid_t Check(hid_t id, const std::string& what) {
  if (id < 0) Fail(what);
  return id;
}

void CheckStatus(herr_t status, const std::string& what) {
  if (status < 0) Fail(what);
}

// A read that fails on a complete, sealed file means damaged bytes: bad input, not our error.
void CheckRead(herr_t status, const std::string& what) {
  if (status >= 0) return;
  const std::string detail = LastHdf5Message();
  throw CorruptFileError(what + " (" + (detail.empty() ? "damaged data" : detail) + ")");
}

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

namespace {

// The attribute names of a group or dataset, sorted.
std::vector<std::string> AttributeNamesOf(hid_t object, const std::string& where) {
  Silence();
  std::vector<std::string> names;
  hsize_t index = 0;
  CheckStatus(H5Aiterate2(
                  object, H5_INDEX_NAME, H5_ITER_INC, &index,
                  [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
                    static_cast<std::vector<std::string>*>(out)->push_back(name);
                    return 0;
                  },
                  &names),
              "cannot list attributes of " + where);
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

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

// The seal: 32 bytes after the end of the HDF5 data, which every HDF5 reader ignores: a magic,
// the sealed size and a CRC-32 (zlib) of everything before the seal. HDF5 truncates a file to
// its data when another program (h5py, say) changes it, so a changed file has no seal rather
// than a wrong one: only damage breaks a seal.
constexpr char kSealMagic[] = "airpilot-crc32\n";  // 15 characters + NUL: 16 bytes
constexpr size_t kSealSize = 32;                   // magic, u64 size, u32 crc, 4 zero bytes

uint32_t Crc32(std::string_view bytes) {
  const auto* data = reinterpret_cast<const Bytef*>(bytes.data());
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib's length is 32 bits: feed it in slices.
  for (size_t at = 0; at < bytes.size();) {
    const size_t n = std::min<size_t>(bytes.size() - at, size_t{1} << 30);
    crc = crc32(crc, data + at, static_cast<uInt>(n));
    at += n;
  }
  return static_cast<uint32_t>(crc);
}

bool HasSealMagic(std::string_view bytes) {
  return bytes.size() >= kSealSize &&
         std::memcmp(bytes.data() + bytes.size() - kSealSize, kSealMagic, 16) == 0;
}

SealState SealOf(std::string_view bytes) {
  if (!HasSealMagic(bytes)) return SealState::kNone;
  const char* seal = bytes.data() + bytes.size() - kSealSize;
  uint64_t size = 0;
  uint32_t crc = 0;
  std::memcpy(&size, seal + 16, 8);
  std::memcpy(&crc, seal + 24, 4);
  const bool ok = size == bytes.size() - kSealSize && crc == Crc32(bytes.substr(0, size)) &&
                  std::all_of(seal + 28, seal + 32, [](char c) { return c == 0; });
  return ok ? SealState::kMatches : SealState::kBroken;
}

// Appends the seal of `bytes` (which must not carry one).
void AppendSeal(std::string& bytes) {
  const uint64_t size = bytes.size();
  const uint32_t crc = Crc32(bytes);
  char seal[kSealSize] = {0};
  std::memcpy(seal, kSealMagic, 16);
  std::memcpy(seal + 16, &size, 8);
  std::memcpy(seal + 24, &crc, 4);
  bytes.append(seal, kSealSize);
}

// HDF5 1.10's H5Fget_file_image clears the superblock's status flags in the image without
// updating the superblock's checksum (version 2 and 3 superblocks), so the image would not open.
// The checksum is HDF5's own metadata checksum (Jenkins' lookup3), exported by the library.
extern "C" uint32_t H5_checksum_metadata(const void* data, size_t len, uint32_t initval);

void RepairSuperblockChecksum(std::string& image, const std::string& path) {
  if (image.size() < 12 || image.compare(0, 8, "\x89HDF\r\n\x1a\n") != 0) {
    throw std::runtime_error("the image of " + path + " does not start with an HDF5 superblock");
  }
  const int version = static_cast<unsigned char>(image[8]);
  if (version < 2) return;  // versions 0 and 1 carry no checksum
  const size_t offsets = static_cast<unsigned char>(image[9]);
  const size_t covered = 12 + 4 * offsets;  // signature .. root object header address
  if (image.size() < covered + 4) throw std::runtime_error("the image of " + path + " is short");
  const uint32_t sum = H5_checksum_metadata(image.data(), covered, 0);
  std::memcpy(image.data() + covered, &sum, 4);
}

// The in-memory ("core") driver without a backing file: HDF5 reads and writes only memory.
Handle MemoryAccess(const std::string& path) {
  Handle props(Check(H5Pcreate(H5P_FILE_ACCESS), "cannot make file properties for " + path));
  CheckStatus(H5Pset_fapl_core(props.get(), size_t{4} << 20, /*backing_store=*/0),
              "cannot choose the in-memory driver for " + path);
  // The 1.8 file format: readable by every HDF5 and h5py in use, and its metadata is
  // checksummed (version-2 object headers, B-trees and heaps).
  CheckStatus(H5Pset_libver_bounds(props.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST),
              "cannot set the format of " + path);
  return props;
}

// The core driver refuses an image under the name of a file that exists on disk, and takes two
// opens of one name for the same file: each in-memory file gets a name of its own, never on disk
// (our messages name `path`, kept by File and Group).
std::string MemoryName(const std::string& path) {
  static std::atomic<uint64_t> count{0};
  return path + ".in-memory-" + std::to_string(::getpid()) + "-" + std::to_string(count++);
}

Handle OpenBytes(const std::string& path, std::string bytes, unsigned flags) {
  Handle props = MemoryAccess(path);
  CheckStatus(H5Pset_file_image(props.get(), bytes.data(), bytes.size()),
              "cannot load " + path + " into memory");
  bytes = std::string();  // HDF5 keeps its own copy
  const hid_t id = H5Fopen(MemoryName(path).c_str(), flags, props.get());
  if (id < 0) {
    const std::string detail = LastHdf5Message();
    throw CorruptFileError(path + " is not an HDF5 file (or was cut short)" +
                           (detail.empty() ? "" : ": " + detail));
  }
  return Handle(id);
}

// Where a file whose seal is broken is damaged, as far as HDF5's own checksums tell.
std::string LocateDamage(const std::string& path, std::string bytes) {
  try {
    Handle id = OpenBytes(path, std::move(bytes), H5F_ACC_RDONLY);
    Handle g(Check(H5Gopen2(id.get(), "/", H5P_DEFAULT), "cannot open / of " + path));
    VerifyTree(Group(std::move(g), path, "/"));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "every dataset and attribute still reads back and passes its own checksum, so the "
         "damage is in a text or in unused space";
}

// LocateDamage in a child process: HDF5 trusts the lengths in its (unchecksummed) global heap,
// so walking damaged bytes can crash it; the child's crash then only means "not located".
std::string LocateDamageInChild(const std::string& path, std::string bytes) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return "the damaged object could not be located";
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(fds[0]);
    const std::string where = LocateDamage(path, std::move(bytes));
    [[maybe_unused]] const ssize_t n = ::write(fds[1], where.data(), where.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string where;
  if (child > 0) {
    // A bounded wait: a child stuck on a lock another thread held at the fork is killed.
    char buffer[4096];
    for (;;) {
      pollfd fd{fds[0], POLLIN, 0};
      if (::poll(&fd, 1, 10000) <= 0) {
        ::kill(child, SIGKILL);
        break;
      }
      const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      where.append(buffer, static_cast<size_t>(n));
    }
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) where.clear();
  }
  ::close(fds[0]);
  return where.empty() ? "the damage is in HDF5's own structure or a text, where HDF5 keeps no "
                         "checksum of its own"
                       : where;
}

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

namespace {

// Appends n bytes from p to out, after their count (so that concatenations cannot collide).
void AppendBytes(std::string& out, const void* p, size_t n) {
  out.append(reinterpret_cast<const char*>(&n), sizeof(n));
  out.append(static_cast<const char*>(p), n);
}

// Reads one attribute or dataset whole through its native type (strings and numbers are what we
// write; anything else another program added is read as raw bytes). With contents, appends what
// it holds there: its type's class and size, its shape and its values (variable-length strings
// and sequences by their bytes, not their addresses).
void ReadWhole(hid_t object, bool is_attribute, const std::string& where,
               std::string* contents = nullptr) {
  Handle type(is_attribute ? H5Aget_type(object) : H5Dget_type(object));
  Handle space(is_attribute ? H5Aget_space(object) : H5Dget_space(object));
  if (!type.valid() || !space.valid()) throw CorruptFileError("cannot inspect " + where);
  const hssize_t points = H5Sget_simple_extent_npoints(space.get());
  if (points < 0) throw CorruptFileError("cannot read the shape of " + where);
  if (contents) {
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> dims(std::max(rank, 0));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    const int64_t head[] = {H5Tget_class(type.get()), static_cast<int64_t>(H5Tget_size(type.get())),
                            H5Tis_variable_str(type.get()), rank};
    AppendBytes(*contents, head, sizeof(head));
    AppendBytes(*contents, dims.data(), dims.size() * sizeof(hsize_t));
  }
  if (points == 0) return;
  Handle native(H5Tget_native_type(type.get(), H5T_DIR_ASCEND));
  if (!native.valid()) throw CorruptFileError("cannot decode the type of " + where);
  const bool string = H5Tis_variable_str(native.get()) > 0;
  const bool sequence = H5Tget_class(native.get()) == H5T_VLEN;
  const size_t size = H5Tget_size(native.get());
  std::vector<char> buffer(static_cast<size_t>(points) * size);
  const herr_t status =
      is_attribute ? H5Aread(object, native.get(), buffer.data())
                   : H5Dread(object, native.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data());
  CheckRead(status, "cannot read " + where);
  if (contents) {
    if (string) {
      for (hssize_t i = 0; i < points; ++i) {
        const char* text = reinterpret_cast<char**>(buffer.data())[i];
        AppendBytes(*contents, text ? text : "", text ? std::strlen(text) : 0);
      }
    } else if (sequence) {
      Handle base(H5Tget_super(native.get()));
      const size_t element = base.valid() ? H5Tget_size(base.get()) : 0;
      for (hssize_t i = 0; i < points; ++i) {
        const hvl_t& v = reinterpret_cast<const hvl_t*>(buffer.data())[i];
        AppendBytes(*contents, v.p, v.len * element);
      }
    } else {
      AppendBytes(*contents, buffer.data(), buffer.size());
    }
  }
  if (string || sequence) H5Dvlen_reclaim(native.get(), space.get(), H5P_DEFAULT, buffer.data());
}

void VerifyAttributes(hid_t object, const std::string& where) {
  const int count = H5Aget_num_attrs(object);
  if (count < 0) throw CorruptFileError("cannot list the attributes of " + where);
  for (int i = 0; i < count; ++i) {
    Handle attr(
        H5Aopen_by_idx(object, ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT));
    if (!attr.valid())
      throw CorruptFileError("cannot open attribute " + std::to_string(i) + " of " + where);
    char name[256] = {0};
    H5Aget_name(attr.get(), sizeof(name), name);
    ReadWhole(attr.get(), true, where + "@" + name);
  }
}

void VerifyTreeOf(const Group& group) {
  Silence();
  const std::string where = group.file() + ":" + group.path();
  VerifyAttributes(group.id(), where);
  for (const std::string& name : group.Children()) {
    const std::string child =
        group.file() + ":" + (group.path() == "/" ? "/" : group.path() + "/") + name;
    H5O_info_t info;
    if (H5Oget_info_by_name(group.id(), name.c_str(), &info, H5P_DEFAULT) < 0) {
      CheckRead(-1, "cannot inspect " + child);
    }
    if (info.type == H5O_TYPE_GROUP) {
      VerifyTreeOf(group.OpenGroup(name));
    } else if (info.type == H5O_TYPE_DATASET) {
      Handle set(H5Dopen2(group.id(), name.c_str(), H5P_DEFAULT));
      if (!set.valid()) CheckRead(-1, "cannot open dataset " + child);
      VerifyAttributes(set.get(), child);
      ReadWhole(set.get(), false, child);
    }
  }
}

}  // namespace

void VerifyTree(const Group& group) {
  try {
    VerifyTreeOf(group);
  } catch (const CorruptFileError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw CorruptFileError(e.what());  // listing or opening failed: damaged structure
  }
}

namespace {

// What an attribute holds (ReadWhole's contents).
std::string AttributeContents(hid_t object, const std::string& name, const std::string& where) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  if (!attr.valid()) throw CorruptFileError("cannot open attribute " + where);
  std::string contents;
  ReadWhole(attr.get(), true, where, &contents);
  return contents;
}

// The first attribute that differs between two objects, "" if none.
std::string FirstAttributeDifference(hid_t a, hid_t b, const std::string& file_a,
                                     const std::string& file_b, const std::string& path,
                                     const std::set<std::string>& skip) {
  const std::vector<std::string> in_a = AttributeNamesOf(a, file_a + ":" + path);
  const std::vector<std::string> in_b = AttributeNamesOf(b, file_b + ":" + path);
  std::set<std::string> names(in_a.begin(), in_a.end());
  names.insert(in_b.begin(), in_b.end());
  for (const std::string& name : names) {
    if (skip.count(name)) continue;
    const std::string where = path + "@" + name;
    const bool has_a = std::binary_search(in_a.begin(), in_a.end(), name);
    const bool has_b = std::binary_search(in_b.begin(), in_b.end(), name);
    if (!has_a || !has_b) return where + " (in one only)";
    if (AttributeContents(a, name, file_a + ":" + where) !=
        AttributeContents(b, name, file_b + ":" + where)) {
      return where;
    }
  }
  return "";
}

std::string FirstDifferenceOf(const Group& a, const Group& b, const std::string& path,
                              const std::set<std::string>& skip, bool top) {
  Silence();
  std::string d = FirstAttributeDifference(a.id(), b.id(), a.file(), b.file(), path,
                                           top ? skip : std::set<std::string>{});
  if (!d.empty()) return d;
  const std::vector<std::string> in_a = a.Children(), in_b = b.Children();
  std::set<std::string> names(in_a.begin(), in_a.end());
  names.insert(in_b.begin(), in_b.end());
  for (const std::string& name : names) {
    const std::string child = (path == "/" ? "/" : path + "/") + name;
    if (!std::binary_search(in_a.begin(), in_a.end(), name) ||
        !std::binary_search(in_b.begin(), in_b.end(), name)) {
      return child + " (in one only)";
    }
    H5O_info_t ia, ib;
    if (H5Oget_info_by_name(a.id(), name.c_str(), &ia, H5P_DEFAULT) < 0 ||
        H5Oget_info_by_name(b.id(), name.c_str(), &ib, H5P_DEFAULT) < 0) {
      CheckRead(-1, "cannot inspect " + child);
    }
    if (ia.type != ib.type) return child + " (a group in one, not in the other)";
    if (ia.type == H5O_TYPE_GROUP) {
      d = FirstDifferenceOf(a.OpenGroup(name), b.OpenGroup(name), child, skip, false);
      if (!d.empty()) return d;
    } else if (ia.type == H5O_TYPE_DATASET) {
      Handle sa(H5Dopen2(a.id(), name.c_str(), H5P_DEFAULT));
      Handle sb(H5Dopen2(b.id(), name.c_str(), H5P_DEFAULT));
      if (!sa.valid() || !sb.valid()) CheckRead(-1, "cannot open dataset " + child);
      d = FirstAttributeDifference(sa.get(), sb.get(), a.file(), b.file(), child, {});
      if (!d.empty()) return d;
      std::string ca, cb;
      ReadWhole(sa.get(), false, a.file() + ":" + child, &ca);
      ReadWhole(sb.get(), false, b.file() + ":" + child, &cb);
      if (ca != cb) return child;
    }
  }
  return "";
}

}  // namespace

std::string FirstDifference(const Group& a, const Group& b,
                            const std::set<std::string>& skip_attributes) {
  try {
    return FirstDifferenceOf(a, b, a.path(), skip_attributes, true);
  } catch (const CorruptFileError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw CorruptFileError(e.what());  // listing or opening failed: damaged structure
  }
}

SealState CheckSeal(const std::string& path) { return SealOf(ReadFileBytes(path)); }

}  // namespace airpilot::h5
