#include "experiments/hdf5/h5_tree.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "experiments/hdf5/h5_detail.h"

namespace airpilot::h5 {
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

}  // namespace airpilot::h5
