#pragma once
// Texture data sets (doc/formats.md "Texture data set"): a folder of recordings plus
// `manifest.json` naming, for each recording, its class label, split (train / val /
// test), trajectory, whether the pressure adjustment was on, the seed that produced it and
// the execution it belongs to. Splits are per execution: every recording of one execution
// lies on the same side, so windows of one execution never fall on both sides.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tactile/classify/series.hpp"

namespace tactile::classify {

enum class Split { Train, Val, Test };
const char* to_string(Split split);
// "train", "val" or "test"; throws InputError(where, ...) otherwise.
Split parse_split(const std::string& text, const std::string& where);

struct DatasetEntry {
  std::string file;   // relative to the data-set folder
  std::string label;  // class; empty = unlabelled (usable for classify only)
  Split split = Split::Train;
  std::string trajectory;                   // e.g. "t1"; empty when not known
  std::optional<bool> adjustment;           // pressure adjustment on/off; absent when not known
  std::optional<std::uint64_t> seed;        // simulator seed; absent for real recordings
  std::string execution;                    // execution id; defaults to `file` when empty
  std::map<std::string, std::string> tags;  // free key/value pairs (speed, force, ...)
};

struct DatasetManifest {
  // "sensor-recording-csv" (libsense's recording CSV) or "series-csv" (Series CSV).
  std::string recording_format = "sensor-recording-csv";
  std::vector<std::string> channels;  // classifier inputs, in order
  std::vector<std::string> classes;   // class list, in order (labels must be members)
  double rate_hz = 0.0;               // nominal sample rate; 0 = not stated
  std::string source;                 // free text: simulator, importer, ...
  std::vector<DatasetEntry> recordings;
};

struct Dataset {
  DatasetManifest manifest;
  std::vector<Series> recordings;  // one per manifest entry, same order
};

// Checks a manifest; `where` names it in errors. Throws InputError for: no channels or a
// repeated channel, a repeated class, a label not in `classes`, no recordings, an empty,
// absolute or repeated file name (or one containing ".."), an unknown recording format,
// and an execution whose recordings lie in different splits.
void validate_manifest(const DatasetManifest& manifest, const std::string& where);

// The execution id of an entry (`execution`, or `file` when that is empty).
std::string execution_of(const DatasetEntry& entry);

// The sorted distinct labels of the entries (empty labels left out).
std::vector<std::string> labels_in(const DatasetManifest& manifest);

DatasetManifest read_manifest(const std::string& path);
void write_manifest(const std::string& path, const DatasetManifest& manifest);

// Reads DIR/manifest.json and every recording it names, checking that each recording
// holds every channel of the manifest. Throws InputError naming the file at fault.
Dataset read_dataset(const std::string& dir);

// Writes every recording (series-csv only: recordings in libsense's format are written by
// their producer with write_recording_csv) and then DIR/manifest.json; creates
// DIR. Each file is written atomically; the manifest comes last, so a folder without a
// manifest is never mistaken for a complete data set.
void write_dataset(const std::string& dir, const Dataset& dataset);

// Returns a copy of `manifest` whose entries carry new splits: executions are shuffled
// with `seed` and the first `val_fraction` (rounded, at least one when the fraction is
// positive and there are two or more executions) of each class go to val, the next
// `test_fraction` to test, the rest to train. Execution ids keep their recordings together.
DatasetManifest assign_splits(const DatasetManifest& manifest, double val_fraction,
                              double test_fraction, std::uint64_t seed);

// Splitting within recordings (doc/texture.md, "Splitting within recordings"): each
// recording is cut into contiguous blocks in time, in the order train, val, test, with
// `gap` frames left out between two blocks (so that windows of neighbouring blocks are at
// least a gap apart; use at least the longest window, in frames). The fractions share
// the frames left after the gaps (rounded down at each cumulative boundary); a split with
// fraction 0 gets no block and no gap.
struct SplitWithin {
  double train = 0.6, val = 0.2, test = 0.2;
  int gap = 128;  // frames (of the recording, before filtering and decimation)
};

// "time:TRAIN,VAL,TEST" or "time:TRAIN,VAL,TEST,gap=N" (fractions >= 0, sum 1 +- 1e-6,
// train > 0). Throws InputError(where, ...) otherwise.
SplitWithin parse_split_within(const std::string& text, const std::string& where);

// Each recording (series-csv) becomes one entry per block: file `STEM.SPLIT.csv` (STEM:
// the file without its extension), the block's split, execution `EXECUTION#SPLIT`, the
// entry's label, trajectory and tags plus tags `source` (the original file) and `frames`
// ("FIRST-LAST", 0-based row indices in the original recording, inclusive). Throws
// InputError(recording name, ...) for a recording too short to give every block at
// least 2 frames, and InputError("split within", ...) for a data set that is not
// series-csv or bad fractions.
Dataset split_within(const Dataset& dataset, const SplitWithin& options);

}  // namespace tactile::classify
