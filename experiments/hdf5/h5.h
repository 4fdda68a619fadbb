// A thin RAII layer over the HDF5 C library: File -> Group -> attributes and n-d datasets of
// doubles, integers and strings. Every id is closed by its owner; every failure is a
// std::runtime_error naming the file and the object path. Datasets are chunked, compressed
// (shuffle + deflate) and checksummed (Fletcher-32) with an unlimited first axis, so that empty
// and growing data both work. Files are written in memory and reach the disk only whole, through
// File::Commit: HDF5 itself never writes to disk, so a full disk cannot leave the library with a
// half-written file (or crash it at exit), and the committed file carries a CRC-32 of all its
// bytes after its end, which every open checks (docs/hdf5.md, "Integrity"; h5_seal.h). The
// room's other files: h5_seal (the seal), h5_repair (the superblock checksum), h5_image (the
// in-memory driver), h5_damage (locating damage), h5_tree (verifying and comparing trees).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/errors.h"

namespace airpilot::h5 {

// Owns one HDF5 id and releases it with the matching close call.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { Reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      Reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void Reset();
  hid_t Release() { return std::exchange(id_, H5I_INVALID_HID); }  // without closing

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// A file whose bytes fail their checksum or cannot be decoded: bad input (the CLI's exit 2).
class CorruptFileError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

// A dataset read back: its shape and its values in row-major order.
template <class T>
struct Array {
  std::vector<hsize_t> shape;
  std::vector<T> values;
};

class Group {
 public:
  Group(Handle id, std::string file, std::string path)
      : id_(std::move(id)), file_(std::move(file)), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  hid_t id() const { return id_.get(); }

  bool Has(const std::string& name) const;    // a direct child link
  std::vector<std::string> Children() const;  // names of direct children, sorted
  bool IsGroup(const std::string& name) const;
  Group CreateGroup(const std::string& name);
  Group OpenGroup(const std::string& name) const;
  void Remove(const std::string& name);

  // Attributes on this group (replaced if present).
  void SetAttribute(const std::string& name, const std::string& value);
  void SetAttribute(const std::string& name, const char* value) {
    SetAttribute(name, std::string(value));
  }
  void SetAttribute(const std::string& name, double value);
  void SetAttribute(const std::string& name, int64_t value);
  void SetAttribute(const std::string& name, int value) { SetAttribute(name, int64_t{value}); }
  bool HasAttribute(const std::string& name) const;
  std::vector<std::string> AttributeNames() const;  // sorted
  std::string StringAttribute(const std::string& name) const;
  double DoubleAttribute(const std::string& name) const;
  int64_t IntAttribute(const std::string& name) const;

  // Datasets: shape's product must equal values.size(); `units` and `doc` (if not empty) become
  // attributes of the same names.
  void WriteDoubles(const std::string& name, const std::vector<double>& values,
                    const std::vector<hsize_t>& shape, const std::string& units = "",
                    const std::string& doc = "");
  void WriteInts(const std::string& name, const std::vector<int64_t>& values,
                 const std::vector<hsize_t>& shape, const std::string& units = "",
                 const std::string& doc = "");
  void WriteString(const std::string& name, const std::string& text, const std::string& doc = "");
  Array<double> ReadDoubles(const std::string& name) const;
  Array<int64_t> ReadInts(const std::string& name) const;
  std::string ReadString(const std::string& name) const;
  // An attribute of a child dataset (its "units", say); empty if absent.
  std::string DatasetStringAttribute(const std::string& dataset, const std::string& name) const;
  void SetDatasetAttribute(const std::string& dataset, const std::string& name,
                           const std::string& value);

  // Copies the child `name` of `source` (a whole subtree) under this group as `as`.
  void CopyFrom(const Group& source, const std::string& name, const std::string& as);

 private:
  std::string Where(const std::string& name) const;
  Handle OpenDataset(const std::string& name) const;
  Handle id_;
  std::string file_;
  std::string path_;
};

class File {
 public:
  // A new, empty file in memory; Commit() writes it to `path`, destruction discards it.
  static File Create(const std::string& path);
  // The content of `path` in memory, to change and Commit() back (the file on disk is untouched
  // until then).
  static File OpenForUpdate(const std::string& path);
  // Reads `path` from disk; fails (CorruptFileError) on a file whose seal does not match its
  // bytes, or that is not a complete HDF5 file (e.g. one cut short by a kill).
  static File OpenReadOnly(const std::string& path);

  Group root() const;
  const std::string& path() const { return path_; }
  // Seals the in-memory file and replaces `path` with it atomically (common/atomic_file.h):
  // on any error the old file stays and nothing is left behind. Closes the file.
  void Commit();
  void Close();  // closes now and reports errors (the destructor closes silently)

 private:
  File(Handle id, std::string path, bool in_memory)
      : id_(std::move(id)), path_(std::move(path)), in_memory_(in_memory) {}
  Handle id_;
  std::string path_;
  bool in_memory_ = false;
};

// Whether path is an HDF5 file that opens cleanly (and its seal, if any, matches).
bool IsReadableHdf5(const std::string& path);

}  // namespace airpilot::h5
