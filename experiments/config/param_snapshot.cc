#include "experiments/config/param_snapshot.h"

namespace airpilot::config {

ParamSnapshot::ParamSnapshot(const std::vector<Section>& sections) {
  for (const Section& section : sections) {
    for (const Param& p : section.params.params()) {
      switch (p.kind) {
        case ParamKind::kDouble:
          saved_.emplace_back(p, *static_cast<double*>(p.ptr));
          break;
        case ParamKind::kInt:
          saved_.emplace_back(p, *static_cast<int*>(p.ptr));
          break;
        case ParamKind::kBool:
          saved_.emplace_back(p, *static_cast<bool*>(p.ptr));
          break;
        case ParamKind::kString:
        case ParamKind::kChoice:
          saved_.emplace_back(p, *static_cast<std::string*>(p.ptr));
          if (p.folder) {  // a path's folder goes back with it
            Param folder = p;
            folder.ptr = p.folder;
            saved_.emplace_back(folder, *p.folder);
          }
          break;
        case ParamKind::kVec3:
          saved_.emplace_back(p, *static_cast<Vec3Param*>(p.ptr));
          break;
      }
    }
  }
}

void ParamSnapshot::Restore() const {
  for (const auto& [param, value] : saved_) {
    std::visit([&param](const auto& v) { *static_cast<std::decay_t<decltype(v)>*>(param.ptr) = v; },
               value);
  }
}

}  // namespace airpilot::config
