#include "experiments/run/training_curves.h"

#include <stdexcept>

namespace airpilot {
namespace {

template <class T>
void WriteRecords(BinaryWriter& out, const std::vector<T>& records) {
  out.Scalar<int64_t>(static_cast<int64_t>(records.size()));
  for (const T& r : records) out.Field(r);
}

template <class T>
void ReadRecords(BinaryReader& in, std::vector<T>& records, const char* what) {
  const int64_t n = in.Scalar<int64_t>(what);
  if (n < 0 || n > (int64_t{1} << 32))
    throw std::runtime_error("checkpoint corrupt: " + std::string(what));
  records.resize(static_cast<size_t>(n));
  for (T& r : records) in.Field(r, what);
}

}  // namespace

void TrainingCurves::Write(BinaryWriter& out) const {
  out.Tag("CURV");
  WriteRecords(out, episodes);
  WriteRecords(out, legs);
  WriteRecords(out, evaluations);
  WriteRecords(out, updates);
}

void TrainingCurves::Read(BinaryReader& in) {
  in.Tag("CURV");
  ReadRecords(in, episodes, "episode records");
  ReadRecords(in, legs, "leg records");
  ReadRecords(in, evaluations, "evaluation records");
  ReadRecords(in, updates, "update records");
}

}  // namespace airpilot
