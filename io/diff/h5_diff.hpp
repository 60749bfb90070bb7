// `geospar diff`: compares two geospar output files value by value, snapshot rows
// matched by gid so that runs on different rank counts compare equal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace geospar::io {

// What a compared item is; it says what DiffEntry::at holds.
enum class DiffItem {
  snapshot_column,    // a dataset of /snapshots/<entity>/<index>; at = gid
  timeseries_column,  // a dataset of /timeseries; at = row
  attribute,          // the `time` attribute of a snapshot group; no at
};

// One compared item and how much it differs.
struct DiffEntry {
  std::string path;  // "/timeseries/kinetic_energy", "/snapshots/discs/000001/position",
                     // "/snapshots/discs/000001@time"
  DiffItem item = DiffItem::snapshot_column;
  std::size_t values = 0;          // values compared
  std::size_t beyond_tol = 0;      // values whose difference exceeds tol (see diff_outputs)
  double max_abs_diff = 0.0;       // largest |a − b| over the values; +inf where a NaN meets another value
  std::optional<std::int64_t> at;  // gid or row of the largest difference (the first differing value
                                   // when all differences are 0, as for +0 and −0); empty when none differs
  bool within_tol() const { return beyond_tol == 0; }
};

struct DiffReport {
  double tol = 0.0;
  std::vector<DiffEntry> entries;  // time series in file order, then each entity's snapshots in index order

  std::size_t datasets() const;  // entries that are datasets (attributes excluded)
  double max_abs_diff() const;   // over every entry; 0 when there are none
  bool within_tol() const;       // every entry within tol
};

// Compares output files `a` and `b` (opened read-only, serially, by the calling process).
//
// Compared as values: every dataset under /timeseries (element-wise) and under
// /snapshots/<entity>/<index> (rows matched by the `gid` column; real columns of any component
// count and integer columns), and the `time` attribute of each snapshot group. Compared as text
// and required equal: every root attribute except those that legitimately differ between runs
// of one case (command_line, ranks, threads, deck_path, git_sha, version, resolved_deck).
// Not compared: /deck, and /xdmf (the XDMF's vertex index, derived; older outputs lack it).
//
// A pair of values is within tol when bitwise equal or, for tol > 0, when |a − b| <= tol; so tol 0
// demands bitwise equality, and a NaN only matches a bitwise-identical NaN. Integers compare by value.
//
// Throws std::invalid_argument when tol is negative or NaN, and std::runtime_error, with a
// sentence saying what differs, when a file cannot be opened or read or the files differ in
// structure: a root group, entity, snapshot, dataset or root attribute in one file only, a
// differing root attribute, snapshot count or step, column type or shape, gid set (or a
// repeated gid), or time-series length.
DiffReport diff_outputs(const std::string& a, const std::string& b, double tol);

// "<path> max_abs_diff=<x> gid=<g> beyond_tol=<k>/<n>": gid= for snapshot datasets, row= for
// time series (the location of max_abs_diff, "-" when no value differs), neither for attributes;
// x printed with %.6g.
std::string format_entry(const DiffEntry& entry);

// "diff: datasets=<n> max_abs_diff=<x> within_tol=<yes|no>".
std::string format_summary(const DiffReport& report);

}  // namespace geospar::io
