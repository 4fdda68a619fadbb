// TableWriter: a results-file table, a group with one 1-D column per field, all of `rows` rows,
// listed in its `columns` attribute in the order written. Finish() writes that list; the
// destructor only releases the group (no HDF5 write in a destructor, where an error could only
// end in std::terminate): a table destroyed unfinished, by an exception on the way, has no
// `columns`, and the file it is in is not committed then.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/hdf5/h5.h"
#include "experiments/results/record_fields.h"

namespace airpilot {

class TableWriter {
 public:
  TableWriter(h5::Group& parent, const std::string& name, size_t rows, const std::string& doc)
      : group_(parent.CreateGroup(name)), rows_(rows) {
    group_.SetAttribute("kind", "table");
    group_.SetAttribute("rows", static_cast<int64_t>(rows));
    if (!doc.empty()) group_.SetAttribute("doc", doc);
  }
  TableWriter(const TableWriter&) = delete;
  TableWriter& operator=(const TableWriter&) = delete;

  void Column(const std::string& name, const std::vector<double>& values, const std::string& units,
              const std::string& doc) {
    if (finished_) throw std::logic_error("table column " + name + " after Finish()");
    if (values.size() != rows_)
      throw std::logic_error("table column " + name + " has a wrong length");
    group_.WriteDoubles(name, values, {rows_}, units, doc);
    columns_ += (columns_.empty() ? "" : ",") + name;
  }

  template <class Record, class Row>
  void Fields(const std::vector<Field<Record>>& fields, const std::vector<Row>& rows,
              const Record& (*of)(const Row&), const std::string& prefix = "") {
    for (const Field<Record>& f : fields) {
      std::vector<double> column;
      column.reserve(rows.size());
      for (const Row& r : rows) column.push_back(f.get(of(r)));
      Column(prefix + f.name, column, f.units, f.doc);
    }
  }

  // Writes the column list; throws what the write throws (h5's std::runtime_error).
  void Finish() {
    group_.SetAttribute("columns", columns_);
    finished_ = true;
  }

  const h5::Group& group() const { return group_; }

 private:
  h5::Group group_;
  size_t rows_;
  std::string columns_;
  bool finished_ = false;
};

}  // namespace airpilot
