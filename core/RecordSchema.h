#pragma once
// The fields of a realization's record (RealizationResult) and of each of its tests, in one table: each
// field's path in the store, its type, its shape, its units and its description (the store's `units`
// and `description` attributes, as h5py users see them), and how it is read from and set on a record.
// The store (io/Store.cc) creates, writes and reads its per-task datasets as loops over this table, and
// the task checkpoints (saveResult, loadResult) keep a record through it. A new per-test quantity is
// one line of recordFields(), plus its computation.
//
// Nothing here knows HDF5: a type names the store's file type, a shape its dimensions per task.
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "RealizationResult.h"

namespace sgf {

/// A field's type in the store (little-endian; Text: a fixed-length, NUL-padded string).
enum class FieldType { F64, I64, U64, I32, U32, I8, U8, Text };

/// A field's cells per task: one (Task), one per sieve of the material (Sieves), one per value of the
/// task's parameter point (Parameters), one per test (Tests), one per cycle of each test (Cycles).
enum class FieldShape { Task, Sieves, Parameters, Tests, Cycles };

/// One cell's value: a text for Text fields, else a number. Every numeric type passes through double,
/// which holds integers exactly up to 2^53 (steps and counts stay far below).
using FieldValue = std::variant<double, std::string>;

struct RecordField {
  const char* path;         // the store's dataset, "/tests/nu"
  FieldType type;
  FieldShape shape;
  const char* units;
  const char* description;
  // Task, Tests, Cycles: the value of cell (test, cycle); an index the shape lacks is 0. Null get:
  // the store derives the field itself (a count that sizes the record, a test's outcome). Null set:
  // the field is not read back, because it is derived from fields that are.
  FieldValue (*get)(const RealizationResult&, std::size_t test, std::size_t cycle) = nullptr;
  void (*set)(RealizationResult&, std::size_t test, std::size_t cycle, const FieldValue&) = nullptr;
  // Sieves, Parameters: the record's row as it holds it (the store pads or cuts it to its width).
  std::vector<double> (*getRow)(const RealizationResult&) = nullptr;
  void (*setRow)(RealizationResult&, const std::vector<double>&) = nullptr;
  // One member of the record, round-tripped exactly by get and set: the checkpoints keep it through the
  // table. False for encodings that lose something (a code for a text, the first of several warnings).
  bool exact = true;
};

/// Every field, in the store's order: the order of creation and of the columns of /tasks/checksum
/// (each store names its own columns). A new field is a new store schema (kStoreSchemaVersion).
const std::vector<RecordField>& recordFields();

/// The field at `path`, or nullptr.
const RecordField* recordField(const std::string& path);

/// How a test stopped, as the store codes it (/tests/stop_reason).
enum class StopReason : std::int8_t { None = 0, BothCriteria = 1, AfterFirstCriterion = 2, CycleCap = 3, Other = 4 };
StopReason stopReasonCode(const std::string& reason);
std::string stopReasonText(StopReason code);

}  // namespace sgf
