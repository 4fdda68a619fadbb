#include "experiments/hdf5/h5_detail.h"

#include <algorithm>
#include <stdexcept>

#include "experiments/hdf5/h5.h"

namespace airpilot::h5 {

void Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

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

void CheckRead(herr_t status, const std::string& what) {
  if (status >= 0) return;
  const std::string detail = LastHdf5Message();
  throw CorruptFileError(what + " (" + (detail.empty() ? "damaged data" : detail) + ")");
}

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

}  // namespace airpilot::h5
