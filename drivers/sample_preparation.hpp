// Sample preparation (DESIGN §2.1, §3): after the deck placed each sample's first
// clusters, its procedure densifies it, it settles, its porosity is measured (and with
// a soil state, its bulk porosity beside the soil's, a warning when they differ by
// more than io::porosity_tolerance) and its solid density set from the target unit
// weight. Procedures, by keyword:
//   radius-growth  every length of the sample's clusters × f per step for growth_steps
//                  steps, f chosen so that the solid area reaches (1 − n)·region area
//                  exactly; then settle (the region's edge walls hold it)
//   deposition     settle under gravity; each further layer is inserted in a band just
//                  above the deposit and settles in turn, as a trench is backfilled; a
//                  soil's deposit is made again from the same start at the friction
//                  the search of preparation_friction.hpp proposes until its bulk
//                  porosity is the soil's (at most friction_trials deposits)
//   compaction     settle with the deck's (servo) walls closing on the loose sample; a
//                  soil's sample is compacted again from the same start as a soil's
//                  deposit is deposited again, until its bulk porosity is the soil's
//   none           settle
// With trim_above, the bodies reaching above that level are then removed (the surface
// levelled off) and the sample settles again. With an excavation, its trench is then dug
// (after the sample's measures): its discs overlapping the trench are taken away, a
// cluster straddling a face keeping its disc outside it. When a sample is prepared, the walls placed after it are
// placed, the formwork walls removed after it go and the sheets laid after it are laid.
// During its preparation a sample's grain contacts use the preparation friction (a soil's
// deposit is levelled off at its contact friction). All of it is collective: every rank
// calls it with the same samples.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/storage/byte_archive.hpp"
#include "core/system/engine.hpp"
#include "io/deck/sample_deck.hpp"
#include "io/deck/sample_placement.hpp"

namespace geospar::drivers {

struct PreparationReport {
  std::string name;
  std::string method;  // its keyword (outputs)
  std::int64_t clusters = 0;
  double porosity = 0.0;                       // 2D, in the sample's measuring window
  std::optional<double> bulk_porosity;         // with a soil: in its bulk (bulk_porosity())
  std::optional<double> target_porosity;       // the soil's
  std::optional<double> preparation_friction;  // a soil's sample: the contact friction it was prepared at, rad
  int friction_trials = 1;                     // deposits or compactions made to find it (preparation_friction.hpp)
  std::int64_t excavated = 0;                  // clusters removed by its excavation (SampleSpec::excavation)
  std::int64_t cut = 0;                        // clusters it cut: their discs outside the trench kept
  std::int64_t gid_first = 0, gid_last = 0;    // its bodies' and discs' gids lie in [gid_first, gid_last)
  double window_area = 0.0;                    // m²
  double density = 0.0;                        // solid density at the end, kg/m³
  double unit_weight = 0.0;                    // ρs·g·(1 − n), N/m³
  std::int64_t steps = 0;                      // preparation steps of this sample
  double unbalanced_force = 0.0;
  bool settled = false;  // the settle criterion was met
};

struct Settled {
  std::int64_t steps = 0;
  double unbalanced_force = 0.0;
  bool settled = false;
};

// Steps until the unbalanced-force ratio is below the criterion, every servo wall is on
// target and `also` (when given; collective) holds, checked every check_every steps,
// after at least min_steps, or max_steps.
Settled settle(core::Engine& engine, const io::SettleCriterion& criterion, std::int64_t min_steps = 0,
               const std::function<bool()>& also = {});

// Global Σ of the areas (mass over density) of the sample's bodies whose centroid is
// at or below `level`, m². Collective.
double solid_area(core::Engine& engine, const io::SampleSpec& sample,
                  double level = std::numeric_limits<double>::infinity());

// The report's name for the number of preparations a search made ("deposits", "compactions").
const char* trials_key(io::PreparationMethod method);

// Called when a sample is prepared (its walls placed, its formwork gone, its sheets laid,
// the servo walls given back: a point a checkpoint can be written at and gone on from),
// with the reports of the samples prepared so far. Returns true to stop the preparation
// there (a stop signal). Collective.
using SampleBoundary = std::function<bool(const std::vector<PreparationReport>& prepared)>;

// Prepares the samples in deck order, from samples[prepared.size()] on: `prepared` holds
// the reports of those a checkpoint's state has prepared already (a restart; their
// excavated regions are taken again). Returns the reports of every sample, or fewer when
// `after_sample` stopped it. `talk`: print one line per sample.
std::vector<PreparationReport> prepare_samples(core::Engine& engine, std::vector<io::SampleSpec>& samples, bool talk,
                                               std::vector<PreparationReport> prepared = {},
                                               const SampleBoundary& after_sample = {});

// The reports in a checkpoint's driver stream, and read back (throws core::ArchiveError).
void write_reports(core::ByteWriter& out, const std::vector<PreparationReport>& reports);
std::vector<PreparationReport> read_reports(core::ByteReader& in);

// Porosity of a sample now: its bodies in the measuring window (the region for
// radius-growth and none; for deposition, the region below the lowest point of the
// free surface (over columns two large-cluster lengths wide) minus two large-cluster
// diameters, by body centroid, or for a levelled deposition all its bodies in the
// region below its level; the bounding box of its discs for compaction).
// Collective.
double measure_porosity(core::Engine& engine, const io::SampleSpec& sample, double* window_area = nullptr);

// Porosity of a sample's bulk: its measuring window (the box of its discs for
// compaction; for deposition the region below the lowest point of its free surface,
// which a levelled deposit has at or below its level, and which an excavated one has
// round its trench; else the region), cut to
// y_lo ≤ y ≤ y_hi, without a band of one large-disc diameter along every edge (the
// layer a wall, a sheet or a free surface loosens), sampled on a square grid of a
// quarter of the small disc radius: the share of the grid points no disc covers (of
// this sample or another: a grain of the backfill that found its way down beside the
// foundation is soil there too). Area 0 (and porosity 0) when the cut window is empty.
// Collective.
struct BulkPorosity {
  double porosity = 0.0;
  double area = 0.0;  // m² of the points counted
};
BulkPorosity bulk_porosity(core::Engine& engine, const io::SampleSpec& sample,
                           double y_lo = -std::numeric_limits<double>::infinity(),
                           double y_hi = std::numeric_limits<double>::infinity());

// Prints a warning naming `deposit` when its porosity lies further than
// io::porosity_tolerance from its soil's. Rank 0 only.
void warn_porosity(const std::string& deposit, double porosity, double target);

// The contact table with a material `preparing` added (its row returned): `material`'s
// pairs, but tan μ with every disc material (itself and `material` included) replaced.
// A sample of `material` prepared as `preparing` slides at that friction on the grains
// prepared before it, which keep theirs among themselves.
core::ContactTable preparing_table(const core::ContactTable& table, int material, double tan_friction, int& preparing);

// The contact table with tan μ replaced for the pairs of `material` with disc
// materials (preparation friction; wall pairs keep theirs).
core::ContactTable with_friction(const core::ContactTable& table, int material, double tan_friction);

}  // namespace geospar::drivers
